/* export: series or scalar results of a run to CSV, written atomically. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"

/* A number as CSV text: %.17g (reads back exactly), "-0" as "0". */
static void
csv_num(struct ev_strbuf *b, double v)
{
	sb_printf(b, "%.17g", v == 0 ? 0.0 : v);
}

/* "v (km/h)" or "v": the header form that import reads back. */
static void
csv_head(struct ev_strbuf *b, const char *name, const char *unit)
{
	if (unit != NULL && unit[0])
		sb_printf(b, "%s (%s)", name, unit);
	else
		sb_printf(b, "%s", name);
}

static int
write_out(struct session *s, const char *file, struct ev_strbuf *b)
{
	int rc = ev_write_atomic(file, b->s, b->n, &s->err);

	sb_free(b);
	if (rc != 0)
		return sess_fail(s);
	sess_info(s, "wrote %s\n", file);
	return 0;
}

static int
export_results(struct session *s, const struct ev_run *r, const char *file)
{
	struct ev_strbuf b = { 0 };
	size_t i;

	sb_printf(&b, "name,value,unit\n");
	for (i = 0; i < r->nsc; i++) {
		sb_printf(&b, "%s,", r->sc[i].name);
		csv_num(&b, r->sc[i].v);
		sb_printf(&b, ",%s\n", r->sc[i].unit);
	}
	return write_out(s, file, &b);
}

static int
export_series(struct session *s, const struct ev_run *r, const char *file,
    char *const *names, int nnames)
{
	const struct ev_series **c;
	struct ev_strbuf b = { 0 };
	size_t i, n, k, nc;

	if (r->nse == 0)
		return sess_error(s, "run \"%s\" has no series (export results %s writes its results)",
		    r->name, file);
	nc = nnames > 0 ? (size_t)nnames : r->nse;
	c = xcalloc(nc, sizeof *c);
	for (k = 0; k < nc; k++) {
		c[k] = nnames > 0 ? run_series_find(r, names[k]) : &r->se[k];
		if (c[k] == NULL) {
			free(c);
			return sess_error(s, "run \"%s\" has no series \"%s\" (runs lists them)",
			    r->name, names[k]);
		}
		if (c[k]->n != c[0]->n) {
			sess_error(s, "series %s (%zu values) and %s (%zu values) differ in length; "
			    "export the series of one table together", c[0]->name, c[0]->n,
			    c[k]->name, c[k]->n);
			free(c);
			return -1;
		}
	}
	n = c[0]->n;
	for (k = 0; k < nc; k++) {
		if (k)
			sb_append(&b, ",", 1);
		csv_head(&b, c[k]->name, c[k]->unit);
	}
	sb_append(&b, "\n", 1);
	for (i = 0; i < n; i++) {
		for (k = 0; k < nc; k++) {
			if (!isfinite(c[k]->v[i])) {
				sess_error(s, "series %s holds a non-finite value at row %zu; nothing "
				    "written", c[k]->name, i + 1);
				sb_free(&b);
				free(c);
				return -1;
			}
			if (k)
				sb_append(&b, ",", 1);
			csv_num(&b, c[k]->v[i]);
		}
		sb_append(&b, "\n", 1);
	}
	free(c);
	return write_out(s, file, &b);
}

static int
cmd_export_exec(struct session *s, int argc, char **argv)
{
	const char *from = NULL;
	struct ev_run *r;
	int results = 0, first = 1, end = argc;

	if (argc >= 3 && strcmp(argv[argc - 2], "from") == 0) {
		from = argv[argc - 1];
		end = argc - 2;
	}
	if (strcmp(argv[1], "results") == 0) {
		results = 1;
		first = 2;
		if (end != 3)
			return sess_error(s, "usage: export results FILE.csv [from RUN]");
	}
	if (first >= end)
		return sess_error(s, "expected a file name; usage: export FILE.csv [SERIES ...] "
		    "[from RUN]");
	if (from != NULL) {
		if ((r = runs_find(&s->runs, from)) == NULL)
			return sess_error(s, "no run called \"%s\" (runs lists them)", from);
	} else if ((r = s->runs.last) == NULL)
		return sess_error(s, "no run yet to export (import FILE.csv loads one)");
	if (results)
		return export_results(s, r, argv[first]);
	return export_series(s, r, argv[first], argv + first + 1, end - first - 1);
}

const struct cmd_entry cmd_export_entry = {
	.name = "export",
	.usage = "FILE.csv [SERIES ...] [from RUN] | results FILE.csv [from RUN]",
	.summary = "write series (or the scalar results) of a run to a CSV file",
	.help = "Writes the named series of the last run, or of RUN, as columns (all series\n"
	    "when none is named; they must have equal lengths). The header names each column\n"
	    "with its unit in parentheses, \"t (s),v (km/h)\", the form import reads back;\n"
	    "numbers are written with 17 significant digits, so they read back exactly.\n"
	    "export results writes name,value,unit lines. The file is written to a\n"
	    "temporary name and renamed, so an existing file is replaced only by a complete\n"
	    "one and is left untouched when anything fails.",
	.minargs = 1, .maxargs = -1,
	.complete = { "results @file", "@series from @run @file" },
	.exec = cmd_export_exec,
};
