/*
 * The result schemas of the producers that declare one (each beside its code), for
 * `help results KIND`. A producer that gains a schema adds a line here.
 */
#include <string.h>

#include "design.h"
#include "dte-session.h"
#include "lap.h"
#include "result-schemas.h"

static const struct run_schema *const schemas[] = {
	&ev_size_schema,
	&ev_lap_schema,
	&dte_run_schema,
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

int
result_schema_help(struct session *s, const char *kind)
{
	const struct run_schema *sc = result_schema_find(kind);
	const struct run_schema_row *row;
	char kinds[256];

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
