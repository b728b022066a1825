/* plot: series of a run, or a named recipe for a thesis figure, through gnuplot. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd.h"
#include "frontend.h"
#include "plotscript.h"

#define PLOT_MAX_Y 16

/* The most recent run of the given kind (the last run first). */
static struct ev_run *
latest_of_kind(struct session *s, const char *kind)
{
	size_t i;

	if (s->runs.last != NULL && strcmp(s->runs.last->kind, kind) == 0)
		return s->runs.last;
	for (i = s->runs.n; i-- > 0;)
		if (strcmp(s->runs.v[i]->kind, kind) == 0)
			return s->runs.v[i];
	return NULL;
}

/* A file name made of a plot's words: "v-p-vs-t". */
static char *
file_name(const char *a, const char *b)
{
	char *n = b ? xasprintf("%s-%s", a, b) : xstrdup(a), *p;

	for (p = n; *p; p++)
		if (!isalnum((unsigned char)*p) && *p != '-' && *p != '_' && *p != '.')
			*p = '_';
	return n;
}

/*
 * A figure to its destination: FILE.gp saves the script and its data (no gnuplot
 * needed), anything else goes to the front end's gnuplot.
 */
static int
plot_out(struct session *s, const char *body, const char *to, const char *name)
{
	size_t n = to != NULL ? strlen(to) : 0;
	struct ev_strbuf wrote = { 0 };
	char *what;
	int rc;

	if (n < 4 || strcasecmp(to + n - 3, ".gp") != 0)
		return sess_plot(s, body, to, name);
	what = xasprintf("evbench figure %s", name);
	rc = ps_save(body, to, what, &wrote, &s->err);
	free(what);
	if (rc != 0)
		rc = sess_fail(s);
	else
		sess_info(s, "wrote %s\n", wrote.s);
	sb_free(&wrote);
	return rc;
}

static int
plot_recipe(struct session *s, const struct ps_recipe *rc, const char *from,
    const char *to)
{
	struct ev_strbuf b = { 0 };
	struct ev_run *r;
	char *name;
	int ret;

	if (from != NULL) {
		r = runs_find(&s->runs, from);
		if (r == NULL)
			return sess_error(s, "no run called \"%s\" (runs lists them)", from);
		if (strcmp(r->kind, rc->kind) != 0)
			return sess_error(s, "%s: run \"%s\" is a %s run; this plot needs a %s run "
			    "(try: %s)", rc->name, r->name, r->kind, rc->kind, rc->hint);
	} else if ((r = latest_of_kind(s, rc->kind)) == NULL)
		return sess_error(s, "%s: no %s run (try: %s)", rc->name, rc->kind, rc->hint);
	if (rc->write(&b, r, sess_title(s), &s->err) != 0) {
		sb_free(&b);
		return sess_fail_prefix(s, "%s", rc->name);
	}
	name = file_name(rc->name, from);
	ret = plot_out(s, b.s, to, name);
	free(name);
	sb_free(&b);
	return ret;
}

/* plot RUN:Y RUN2:Y ... [vs X]: series of several runs on one plot. */
static int
plot_overlay(struct session *s, struct ev_run *deflt, const char *const *ys, int ny,
    const char *x, const char *to)
{
	const struct ev_run *runs[PLOT_MAX_Y];
	const char *names[PLOT_MAX_Y];
	char *words[PLOT_MAX_Y];
	struct ev_strbuf b = { 0 }, nm = { 0 };
	int i, ret = -1;

	memset(words, 0, sizeof words);
	for (i = 0; i < ny; i++) {
		const char *colon = strchr(ys[i], ':');

		runs[i] = deflt;
		names[i] = ys[i];
		if (colon != NULL) {
			words[i] = xasprintf("%.*s", (int)(colon - ys[i]), ys[i]);
			if ((runs[i] = runs_find(&s->runs, words[i])) == NULL) {
				sess_error(s, "no run called \"%s\" (runs lists them)", words[i]);
				goto out;
			}
			names[i] = colon + 1;
		}
		sb_printf(&nm, "%s%s-%s", i ? "-" : "", runs[i]->name, names[i]);
	}
	if (ps_overlay_plot(&b, runs, names, ny, x, sess_title(s), &s->err) != 0) {
		sess_fail(s);
		goto out;
	}
	{
		char *name = file_name(nm.s, NULL);

		ret = plot_out(s, b.s, to, name);
		free(name);
	}
out:
	for (i = 0; i < ny; i++)
		free(words[i]);
	sb_free(&b);
	sb_free(&nm);
	return ret;
}

/*
 * The X of "plot Y..." when none is named: t when it is in Y's table, else the
 * first series of Y's table (the series as long as Y) that is not itself plotted;
 * NULL leaves the choice (and any refusal) to the plot script. Says a choice
 * other than the run's first table.
 */
static const char *
default_x(struct session *s, const struct ev_run *r, const char *const *ys, int ny)
{
	const struct ev_series *y = run_series_find(r, ys[0]), *t = run_series_find(r, "t");
	size_t k;
	int i;

	if (y == NULL || r->nse == 0)
		return NULL;
	if (t != NULL && t->n == y->n)
		return "t";
	if (t == NULL && r->se[0].n == y->n)
		return NULL;
	for (k = 0; k < r->nse; k++) {
		if (r->se[k].n != y->n)
			continue;
		for (i = 0; i < ny && strcmp(ys[i], r->se[k].name) != 0; i++)
			;
		if (i < ny)
			continue;
		sess_info(s, "note: %s is not in the table of %s (%zu rows against %zu); plotted "
		    "against %s, the first series of its own table\n", ys[0],
		    t ? "t" : r->se[0].name, y->n, t ? t->n : r->se[0].n, r->se[k].name);
		return r->se[k].name;
	}
	return NULL;
}

static int
cmd_plot_exec(struct session *s, int argc, char **argv)
{
	const char *ys[PLOT_MAX_Y], *x = NULL, *from = NULL, *to = NULL;
	const struct ps_recipe *rc;
	struct ev_strbuf b = { 0 }, nm = { 0 };
	struct ev_run *r;
	int ny = 0, i, ret;

	for (i = 1; i < argc; i++) {
		const char **slot = strcmp(argv[i], "vs") == 0 ? &x :
		    strcmp(argv[i], "from") == 0 ? &from : strcmp(argv[i], "to") == 0 ? &to : NULL;

		if (slot != NULL) {
			if (i + 1 >= argc)
				return sess_error(s, "\"%s\" needs a %s after it", argv[i],
				    slot == &to ? "file name" : slot == &from ? "run name" : "series name");
			if (*slot != NULL)
				return sess_error(s, "\"%s\" given twice", argv[i]);
			*slot = argv[++i];
		} else if (ny == PLOT_MAX_Y)
			return sess_error(s, "at most %d series in one plot", PLOT_MAX_Y);
		else
			ys[ny++] = argv[i];
	}
	if (ny == 0)
		return sess_error(s, "name a series or a recipe; usage: plot Y [Y2 ...] [vs X] "
		    "[from RUN] [to FILE] or plot RECIPE (help plot lists them)");
	/* A recipe never takes "vs": "plot energy vs x" plots a series called energy. */
	if (ny == 1 && x == NULL && (rc = ps_recipe_find(ys[0])) != NULL)
		return plot_recipe(s, rc, from, to);
	if (from != NULL) {
		if ((r = runs_find(&s->runs, from)) == NULL)
			return sess_error(s, "no run called \"%s\" (runs lists them)", from);
	} else if ((r = s->runs.last) == NULL)
		return sess_error(s, "no run yet to plot (import FILE.csv loads one; runs lists them)");
	for (i = 0; i < ny && strchr(ys[i], ':') == NULL; i++)
		;
	if (i < ny)
		return plot_overlay(s, r, ys, ny, x, to);
	if (x == NULL)
		x = default_x(s, r, ys, ny);
	if (ps_series_plot(&b, r, ys, ny, x, sess_title(s), &s->err) != 0) {
		sb_free(&b);
		return sess_fail(s);
	}
	for (i = 0; i < ny; i++)
		sb_printf(&nm, "%s%s", i ? "-" : "", ys[i]);
	sb_printf(&nm, "-vs-%s", x ? x : run_series_find(r, "t") ? "t" : r->se[0].name);
	{
		char *name = file_name(nm.s, from);

		ret = plot_out(s, b.s, to, name);
		free(name);
	}
	sb_free(&nm);
	sb_free(&b);
	return ret;
}

const struct cmd_entry cmd_plot_entry = {
	.name = "plot",
	.usage = "Y [Y2 ...] [vs X] [from RUN] [to FILE] | RECIPE [from RUN] [to FILE]",
	.summary = "plot series of a run, or a thesis figure, with gnuplot",
	.help = "Y and X name series of the last run, or of RUN (runs lists them); X defaults\n"
	    "to t when the run has it, else to its first series; when Y belongs to another\n"
	    "table of the run (fullthrottle's curve_p_motor), to the first series of that\n"
	    "table (curve_v), with a note. The series must have equal lengths; a second\n"
	    "unit among the Y series gets the right-hand axis. Axis labels and keys name\n"
	    "the quantities in words with units (v: speed (km/h)), the key below the\n"
	    "axes; the title names the vehicle, course and run. RUN:Y names a\n"
	    "series of another run, for overlays (each against its own run's X):\n"
	    "  run constspeed 100 km/h as cs; run constpower 20 kW as cp\n"
	    "  plot cs:e_b cp:e_b vs x\n"
	    "Recipes (each takes the most recent run of its kind, or RUN):\n"
	    "  fullthrottle  motor and drag power vs speed, speed vs time (run fullthrottle)\n"
	    "  energy        energy bounds and mean vs distance, the pack's capacity (size)\n"
	    "  sweep         every result column vs the swept parameter; a grid: the\n"
	    "                first shown result, a line per value of the second (sweep)\n"
	    "  profile       generated speed profile, keyed by segment type (generate)\n"
	    "  tpm           transition matrices as heat maps by segment type, modes 1-10;\n"
	    "                on the text terminal as character heat maps (markov build)\n"
	    "  dte           true and estimated DTE vs distance (dte run)\n"
	    "  keyon         key-on error histograms (dte study)\n"
	    "  errcurve      DTE error vs power error, eq. 7.15 (dte errcurve)\n"
	    "  score         the DTE scoreboard per estimator, log axis (dte score)\n"
	    "  adapt         offline vs adaptive error vs discharges driven (dte adapt)\n"
	    "  reach         probability of arriving vs distance, 95 % band (reach)\n"
	    "  vstar         Wh/km vs speed at four loads; v* and range vs load (vstar)\n"
	    "  lap           lap speed and corner limit vs distance with elevation (lap)\n"
	    "  course        elevation and corner speed limit vs distance (course show)\n"
	    "  budget        lap time vs energy budget (strategy curve)\n"
	    "  sprocket      lap time, power cap and energy vs sprocket ratio (strategy\n"
	    "                sprocket)\n"
	    "to FILE writes FILE by its extension: .png (pngcairo), .svg or .pdf, sized by\n"
	    "plot.size, and says \"wrote FILE\" once gnuplot has finished it. FILE.gp saves\n"
	    "the gnuplot script instead, its data beside it as FILE-NAME.dat (read by\n"
	    "relative names: run gnuplot FILE.gp from that folder), to restyle the figure\n"
	    "outside evbench; gnuplot is not needed for it. Without to FILE\n"
	    "the plot follows plot.terminal: a window when DISPLAY is set (qt, wxt or x11),\n"
	    "else text in the terminal (dumb), or files named after the plot in plot.dir.\n"
	    "gnuplot is found through $EVBENCH_GNUPLOT, then PATH; one gnuplot serves the\n"
	    "session, and a new one is started if it dies. Its error messages are reported.",
	.minargs = 1, .maxargs = -1,
	.complete = { "@series fullthrottle energy sweep profile tpm dte keyon errcurve score adapt reach vstar lap course budget sprocket",
	    "@series vs from to @run @file" },
	.exec = cmd_plot_exec,
};
