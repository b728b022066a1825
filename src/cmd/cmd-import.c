/* import: a CSV table (logged data, another tool's output) as a run of series. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "columns.h"
#include "csv.h"
#include "result-schemas.h"

/*
 * Splits header cell col into series name and unit through the column vocabulary
 * (columns.h): "v (km/h)" and "v [km/h]" give v and km/h; "speed_kmh" keeps its
 * name with unit km/h; an unknown name may still end in a unit symbol (motor_rpm).
 * Blanks inside a name become '_' so the name can be typed as one word. A known
 * physical column with an unreadable unit is refused (-1, err set); *known is 1
 * for a column of the vocabulary with its unit, 0 for a name outside it, -1 for a
 * known column without a unit (rq may give it).
 */
static int
split_header(const char *path, int col, const char *h, const struct col_request *rq,
    char **name, char **unit, int *known, struct ev_err *err)
{
	const char *open = strpbrk(h, "([");
	const struct ev_unit *u;
	struct col_header ch;
	size_t n;
	char *p;

	*unit = NULL;
	columns_classify(h, &ch);
	*known = ch.kind >= 0;
	/*
	 * A unit that is written must be readable. A known column without one is
	 * imported as it is, numbers without a unit (a note says so): import computes
	 * nothing from them.
	 */
	if (ch.kind >= 0 && columns_unit_of(&ch, rq, &u) != 0) {
		if (ch.unit[0] != '\0')
			return columns_unit_error(path, col, h, &ch, err);
		*known = -1;
		ch.kind = -1;
	}
	if (open != NULL && open > h) {
		char close = *open == '(' ? ')' : ']';
		const char *end = strrchr(open, close);

		if (end != NULL && end[1] == '\0') {
			n = (size_t)(open - h);
			while (n > 0 && (h[n - 1] == ' ' || h[n - 1] == '\t'))
				n--;
			*name = xasprintf("%.*s", (int)n, h);
			*unit = xasprintf("%.*s", (int)(end - open - 1), open + 1);
		}
	}
	if (*unit == NULL) {
		const char *us = strrchr(h, '_');

		*name = xstrdup(h);
		if (us != NULL && us > h && units_find(us + 1) != NULL)
			*unit = xstrdup(units_canonical(units_find(us + 1))->name);
	}
	if (ch.kind >= 0) {
		free(*unit);
		*unit = xstrdup(units_canonical(u)->name);
	}
	if (*unit == NULL)
		*unit = xstrdup("");
	for (p = *name; *p; p++)
		if (*p == ' ' || *p == '\t')
			*p = '_';
	return 0;
}

/* A time column in seconds whose first value is a Unix time (after 1973). */
static int
is_unix_time(const char *header, double first)
{
	struct col_header ch;

	columns_classify(header, &ch);
	return ch.kind == COL_TIME && ch.u != NULL && ch.u->factor == 1 && first >= 1e8;
}

/* The run name for a file: its base name without the extension. */
static char *
base_name(const char *path)
{
	const char *sl = strrchr(path, '/');
	char *n = xstrdup(sl ? sl + 1 : path), *dot = strrchr(n, '.');

	if (dot != NULL && dot != n)
		*dot = '\0';
	return n;
}

/*
 * KEY=UNIT for a known column whose header names no unit: one row per key of the
 * column vocabulary (columns.h), in its order; tests/unit/t-cmd-link checks that
 * the two lists agree.
 */
#define COL_UNIT_OPT(k) { .key = k, .meta = "UNIT", .type = OPT_WORD, \
	.what = "unit of the " k " column when its header names none" }
const struct cmd_opt import_opts[] = {
	COL_UNIT_OPT("time"), COL_UNIT_OPT("speed"), COL_UNIT_OPT("grade"),
	COL_UNIT_OPT("elevation"), COL_UNIT_OPT("distance"), COL_UNIT_OPT("soc"),
	COL_UNIT_OPT("power"), COL_UNIT_OPT("voltage"), COL_UNIT_OPT("current"),
	COL_UNIT_OPT("temp"), COL_UNIT_OPT("accel"), COL_UNIT_OPT("energy"),
	COL_UNIT_OPT("lat"), COL_UNIT_OPT("lon"),
	CMD_OPT_END
};

static const struct run_schema_row import_rows[] = {
	{ "rows", "", "data rows read" },
	{ "columns", "", "columns read (each a series)" },
	RUN_SCHEMA_END
};
const struct run_schema import_schema = { "import", "a CSV file's columns as "
	"series (import)", import_rows };

static int
cmd_import_run(struct session *s, const struct args *a)
{
	struct ev_csv c;
	struct ev_run *r;
	struct col_request rq = { 0 };
	struct ev_strbuf unknown = { 0 };
	char *path, *name, *title;
	size_t i;
	int col, known;
	double t0;

	for (col = 0; import_opts[col].key != NULL; col++)
		if (a->opt[col].text != NULL &&
		    columns_unit_option(import_opts[col].key, a->opt[col].text, &rq, &s->err) < 0)
			return sess_fail(s);
	/* A relative name not found here may be shipped data ("logs/trip.csv"). */
	path = xstrdup(a->pos[0]);
	if (access(path, F_OK) != 0 && path[0] != '/') {
		char *d = sess_datapath(path);

		if (access(d, F_OK) == 0) {
			free(path);
			path = d;
		} else
			free(d);
	}
	if (ev_csv_load_opts(path, CSV_STAMPS_OK, &c, &s->err) != 0) {
		free(path);
		return sess_fail(s);
	}
	name = base_name(a->pos[0]);
	title = xasprintf("imported %s", name);
	r = run_new("import", title);
	run_use_schema(r, &import_schema);
	free(title);
	for (col = 0; col < c.ncols; col++) {
		char *sn = NULL, *su = NULL;
		struct ev_series *se;

		if (split_header(path, col, c.header[col], &rq, &sn, &su, &known, &s->err) != 0) {
			sess_fail(s);
			sb_free(&unknown);
			free(name);
			free(path);
			run_free(r);
			ev_csv_free(&c);
			return -1;
		}
		if (known <= 0)
			sb_printf(&unknown, "%s%s%s", unknown.n ? ", " : "", c.header[col],
			    known < 0 ? " (no unit)" : "");
		if (run_series_find(r, sn) != NULL) {
			sb_free(&unknown);
			sess_error(s, "%s: column %d repeats the name \"%s\"", path, col + 1, sn);
			free(sn);
			free(su);
			free(name);
			free(path);
			run_free(r);
			ev_csv_free(&c);
			return -1;
		}
		se = run_series(r, sn, su);
		series_reserve(se, c.nrows);
		/* Timestamps and Unix seconds become seconds from the first row. */
		t0 = 0;
		if (c.stamp[col] || (known > 0 && is_unix_time(c.header[col],
		    ev_csv_at(&c, 0, col)))) {
			t0 = ev_csv_at(&c, 0, col);
			sess_info(s, "note: %s: column %s read as seconds from the first row\n",
			    path, c.header[col]);
		}
		for (i = 0; i < c.nrows; i++)
			series_push(se, ev_csv_at(&c, i, col) - t0);
		free(sn);
		free(su);
	}
	run_set(r, "rows", (double)c.nrows, "");
	run_set(r, "columns", (double)c.ncols, "");
	if (unknown.n)
		sess_info(s, "note: %s: imported without a known unit (help files; KEY=UNIT "
		    "gives one): %s\n", path, unknown.s);
	sb_free(&unknown);
	sess_info(s, "imported %zu rows of %d series from %s as run %s\n", c.nrows, c.ncols,
	    path, a->as ? a->as : name);
	free(r->name);
	r->name = name;
	ev_csv_free(&c);
	free(path);
	return sess_put_run(s, r, a->as);
}

const struct cmd_entry cmd_import_entry = {
	.name = "import",
	.usage = "FILE.csv",
	.summary = "load a CSV table (logged data, another tool's output) as a run",
	.help = "The first row names the columns; each column becomes a series of a run of\n"
	    "kind import, named after the file (or NAME). A header \"v (km/h)\" or\n"
	    "\"v [km/h]\" gives series v with unit km/h (the form export writes); a name\n"
	    "ending in a unit suffix such as speed_mps or time_s keeps its name and gets\n"
	    "the unit (m/s, s). Names and units are read as help files describes; a known\n"
	    "column (speed, time, ...) without a unit is noted, and KEY=UNIT gives it\n"
	    "(import log.csv speed=km/h); an unreadable unit is refused. ISO 8601 timestamps become seconds from\n"
	    "the first row. A relative FILE that does not exist is looked for in the\n"
	    "data folder (import logs/tsdc_trip42648.csv). Then plot and export it like any\n"
	    "run, e.g. against a simulation kept with as NAME.",
	.minargs = 1, .maxargs = 1, .opts = import_opts, .flags = CMD_AS,
	.complete = { "@file" },
	.run = cmd_import_run,
};
