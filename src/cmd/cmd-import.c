/* import: a CSV table (logged data, another tool's output) as a run of series. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "csv.h"

/* Column-name suffixes read as units ("speed_mps" is in m/s); the name is kept whole. */
static const char *const suffix_units[][2] = {
	{ "s", "s" }, { "mps", "m/s" }, { "kmh", "km/h" }, { "kph", "km/h" },
	{ "mph", "mph" }, { "m", "m" }, { "km", "km" }, { "W", "W" }, { "kW", "kW" },
	{ "Wh", "Wh" }, { "kWh", "kWh" }, { "V", "V" }, { "A", "A" }, { "Ah", "Ah" },
	{ "degC", "degC" }, { "pct", "%" }, { "rpm", "rpm" }, { "N", "N" }, { "Nm", "Nm" },
};

/*
 * Splits a header cell into series name and unit: "v (km/h)" and "v [km/h]" give
 * v and km/h; "speed_mps" keeps its name with unit m/s; otherwise no unit. Blanks
 * inside a name become '_' so the name can be typed as one word.
 */
static void
split_header(const char *h, char **name, char **unit)
{
	const char *open = strpbrk(h, "([");
	size_t i, n;
	char *p;

	*unit = NULL;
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
		if (us != NULL && us > h)
			for (i = 0; i < sizeof suffix_units / sizeof suffix_units[0]; i++)
				if (strcmp(us + 1, suffix_units[i][0]) == 0) {
					*unit = xstrdup(suffix_units[i][1]);
					break;
				}
		if (*unit == NULL)
			*unit = xstrdup("");
	}
	for (p = *name; *p; p++)
		if (*p == ' ' || *p == '\t')
			*p = '_';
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

static int
cmd_import_exec(struct session *s, int argc, char **argv)
{
	struct args a;
	struct ev_csv c;
	struct ev_err err;
	struct ev_run *r;
	char *path, *name, *title;
	size_t i;
	int col;

	if (args_parse(s, argc, argv, "", &a) != 0)
		return -1;
	if (a.npos != 1)
		return sess_error(s, "usage: import FILE.csv [as NAME]");
	/* A relative name not found here may be shipped data ("logs/trip.csv"). */
	path = xstrdup(a.pos[0]);
	if (access(path, F_OK) != 0 && path[0] != '/') {
		char *d = sess_datapath(path);

		if (access(d, F_OK) == 0) {
			free(path);
			path = d;
		} else
			free(d);
	}
	if (ev_csv_load(path, &c, &err) != 0) {
		free(path);
		return sess_error(s, "%s", err.msg);
	}
	name = base_name(a.pos[0]);
	title = xasprintf("imported %s", name);
	r = run_new("import", title);
	free(title);
	for (col = 0; col < c.ncols; col++) {
		char *sn, *su;
		struct ev_series *se;

		split_header(c.header[col], &sn, &su);
		if (run_series_find(r, sn) != NULL) {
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
		for (i = 0; i < c.nrows; i++)
			series_push(se, ev_csv_at(&c, i, col));
		free(sn);
		free(su);
	}
	run_set(r, "rows", (double)c.nrows, "");
	run_set(r, "columns", (double)c.ncols, "");
	sess_info(s, "imported %zu rows of %d series from %s as run %s\n", c.nrows, c.ncols,
	    path, a.as ? a.as : name);
	free(r->name);
	r->name = name;
	ev_csv_free(&c);
	free(path);
	return sess_put_run(s, r, a.as);
}

const struct cmd_entry cmd_import_entry = {
	.name = "import",
	.usage = "FILE.csv [as NAME]",
	.summary = "load a CSV table (logged data, another tool's output) as a run",
	.help = "The first row names the columns; each column becomes a series of a run of\n"
	    "kind import, named after the file (or NAME). A header \"v (km/h)\" or\n"
	    "\"v [km/h]\" gives series v with unit km/h (the form export writes); a name\n"
	    "ending in a unit suffix such as speed_mps or time_s keeps its name and gets\n"
	    "the unit (m/s, s). A relative FILE that does not exist is looked for in the\n"
	    "data folder (import logs/tsdc_trip42648.csv). Then plot and export it like any\n"
	    "run, e.g. against a simulation kept with as NAME.",
	.minargs = 1, .maxargs = 3,
	.complete = { "@file", "as" },
	.exec = cmd_import_exec,
};
