/*
 * The result schemas of every producer (each beside its code), for `help results
 * KIND`, the man page's RESULTS list and sess_put_run's check. A new producer adds a
 * line here (EVBENCH_CHECK_RESULTS refuses a run whose kind has none).
 */
#include <stdio.h>
#include <string.h>

#include "design.h"
#include "dte-session.h"
#include "evlog.h"
#include "lap.h"
#include "result-schemas.h"
#include "vstar.h"

static const struct run_schema *const schemas[] = {
	&ev_fullthrottle_schema,
	&ev_constspeed_schema,
	&ev_constpower_schema,
	&ev_cycle_schema,
	&ev_log_schema,
	&ev_consumption_schema,
	&ev_terminal_schema,
	&ev_vstar_schema,
	&ev_size_schema,
	&ev_lap_schema,
	&dte_run_schema,
	&discharge_schema,
	&reach_schema,
	&profile_schema,
	&tpm_schema,
	&compare_schema,
	&import_schema,
	&dte_train_schema,
	&dte_study_schema,
	&dte_shard_schema,
	&errcurve_schema,
	&dte_score_schema,
	&dte_adapt_schema,
	&fit_schema,
	&aux_fit_schema,
	&sweep_schema,
	&strategy_schema,
	&sprocket_schema,
	&budget_schema,
	&course_schema,
	NULL
};

const struct run_schema *
result_schema_find(const char *kind)
{
	size_t i;

	for (i = 0; schemas[i] != NULL; i++)
		if (strcmp(schemas[i]->kind, kind) == 0)
			return schemas[i];
	return NULL;
}

void
result_schema_kinds(char *buf, size_t n)
{
	size_t i, used = 0;

	buf[0] = '\0';
	for (i = 0; schemas[i] != NULL && used < n; i++)
		used += (size_t)snprintf(buf + used, n - used, "%s%s", i ? ", " : "",
		    schemas[i]->kind);
}

void
result_schema_list(struct session *s)
{
	size_t i;

	sess_out(s, "Kinds of run (help results KIND lists the results of one):\n");
	for (i = 0; schemas[i] != NULL; i++)
		sess_out(s, "  %-13s %s\n", schemas[i]->kind, schemas[i]->summary);
}

int
result_schema_help(struct session *s, const char *kind)
{
	const struct run_schema *sc = result_schema_find(kind);
	const struct run_schema_row *row;
	char kinds[1024];

	if (sc == NULL) {
		result_schema_kinds(kinds, sizeof kinds);
		return sess_error(s, "no result schema for \"%s\" runs; declared for: %s", kind,
		    kinds);
	}
	sess_out(s, "results of %s runs: %s\n", sc->kind, sc->summary);
	for (row = sc->rows; row->name != NULL; row++)
		sess_out(s, "  %-26s %-6s %s\n", row->name, row->unit[0] ? row->unit : "-",
		    row->help);
	return 0;
}

/* Text for an mdoc line: a backslash printed as itself. */
static void
man_put(FILE *f, const char *s)
{
	for (; *s; s++)
		if (*s == '\\')
			fputs("\\e", f);
		else
			fputc(*s, f);
}

void
result_schema_man(FILE *f)
{
	const struct run_schema_row *row;
	size_t i;

	fputs(".Bl -tag -width Ds\n", f);
	for (i = 0; schemas[i] != NULL; i++) {
		fprintf(f, ".It Cm %s\n", schemas[i]->kind);
		man_put(f, schemas[i]->summary);
		fputs(":\n.Bl -tag -width Ds -compact\n", f);
		for (row = schemas[i]->rows; row->name != NULL; row++) {
			fprintf(f, ".It Cm %s", row->name);
			if (row->unit[0])
				fprintf(f, " Pq %s", row->unit);
			fputc('\n', f);
			man_put(f, row->help);
			fputc('\n', f);
		}
		fputs(".El\n", f);
	}
	fputs(".El\n", f);
}
