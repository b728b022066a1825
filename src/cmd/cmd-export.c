/* export: series or scalar results of a run to CSV, written atomically. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"
#include "results-fmt.h"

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
export_results(struct session *s, struct ev_run *const *runs, size_t n, const char *file)
{
	struct ev_strbuf b = { 0 };

	rfmt_runs(&b, runs, n, rfmt_for_file(file));
	return write_out(s, file, &b);
}

/*
 * The run's main table: the series as long as its first one. Says which series
 * were written and which were left out (they belong to another table).
 */
static size_t
main_table(struct session *s, const struct ev_run *r, const struct ev_series **c)
{
	struct ev_strbuf out = { 0 };
	size_t k, nc = 0;

	for (k = 0; k < r->nse; k++)
		if (r->se[k].n == r->se[0].n)
			c[nc++] = &r->se[k];
		else
			sb_printf(&out, "%s%s[%zu]", out.n ? ", " : "", r->se[k].name, r->se[k].n);
	if (out.n > 0)
		sess_info(s, "note: run \"%s\" holds series of different lengths; this is its main "
		    "table (%zu series of %zu rows, from %s); left out: %s (name them to export "
		    "them)\n", r->name, nc, r->se[0].n, r->se[0].name, out.s);
	sb_free(&out);
	return nc;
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
	if (nnames == 0)
		nc = main_table(s, r, c);
	for (k = 0; k < nc; k++) {
		if (nnames > 0)
			c[k] = run_series_find(r, names[k]);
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
		rfmt_csv_head(&b, c[k]->name, c[k]->unit);
	}
	sb_append(&b, "\n", 1);
	for (i = 0; i < n; i++) {
		for (k = 0; k < nc; k++) {
			if (k)
				sb_append(&b, ",", 1);
			/* A point that did not produce the value: an empty cell, as sweep to FILE.csv. */
			if (c[k]->missing > 0 && isnan(c[k]->v[i]))
				continue;
			if (!isfinite(c[k]->v[i])) {
				sess_error(s, "series %s holds a non-finite value at row %zu; nothing "
				    "written", c[k]->name, i + 1);
				sb_free(&b);
				free(c);
				return -1;
			}
			rfmt_exact_num(&b, c[k]->v[i]);
		}
		sb_append(&b, "\n", 1);
	}
	free(c);
	return write_out(s, file, &b);
}

/* export results FILE [[from] RUN...]: the runs' results, CSV or (FILE.json) JSON. */
static int
export_results_exec(struct session *s, int argc, char **argv)
{
	struct ev_run *runs[64];
	size_t n = 0;
	int i;

	if (argc < 3)
		return sess_error(s, "usage: export results FILE.csv|FILE.json [[from] RUN...]");
	for (i = 3; i < argc; i++) {
		if (strcmp(argv[i], "from") == 0)
			continue;
		if (n == sizeof runs / sizeof runs[0])
			return sess_error(s, "at most %zu runs", n);
		if ((runs[n] = runs_find(&s->runs, argv[i])) == NULL)
			return sess_error(s, "no run called \"%s\" (runs lists them)", argv[i]);
		n++;
	}
	if (n == 0 && (runs[n++] = s->runs.last) == NULL)
		return sess_error(s, "no run yet to export (import FILE.csv loads one)");
	return export_results(s, runs, n, argv[2]);
}

static int
cmd_export_exec(struct session *s, int argc, char **argv)
{
	const char *from = NULL;
	struct ev_run *r;
	int first = 1, end = argc;

	if (strcmp(argv[1], "results") == 0)
		return export_results_exec(s, argc, argv);
	if (argc >= 3 && strcmp(argv[argc - 2], "from") == 0) {
		from = argv[argc - 1];
		end = argc - 2;
	}
	if (first >= end)
		return sess_error(s, "expected a file name; usage: export FILE.csv [SERIES ...] "
		    "[from RUN]");
	if (from != NULL) {
		if ((r = runs_find(&s->runs, from)) == NULL)
			return sess_error(s, "no run called \"%s\" (runs lists them)", from);
	} else if ((r = s->runs.last) == NULL)
		return sess_error(s, "no run yet to export (import FILE.csv loads one)");
	return export_series(s, r, argv[first], argv + first + 1, end - first - 1);
}

const struct cmd_entry cmd_export_entry = {
	.name = "export",
	.usage = "FILE.csv [SERIES ...] [from RUN] | results FILE.csv|FILE.json [[from] RUN...]",
	.summary = "write series (or the scalar results) of a run to a CSV or JSON file",
	.help = "Writes the named series of the last run, or of RUN, as columns. With no\n"
	    "series named it writes the run's main table: every series as long as its first\n"
	    "one (a run whose series differ in length, such as a dte run, says which were\n"
	    "left out; name them to export them). The header names each column\n"
	    "with its unit in parentheses, \"t (s),v (km/h)\", the form import reads back;\n"
	    "numbers are written with 17 significant digits, so they read back exactly.\n"
	    "export results writes name,value,unit lines, or with FILE.json the JSON of\n"
	    "`results format=json`; given several runs, their results side by side\n"
	    "(name,unit,RUN... in CSV, empty where a run lacks a result; a JSON array).\n"
	    "The file is written to a temporary name and renamed, so an existing file is\n"
	    "replaced only by a complete one and is left untouched when anything fails.",
	.minargs = 1, .maxargs = -1,
	.complete = { "results @file", "@series from @run @file", "@run", "@run" },
	.exec = cmd_export_exec,
};
