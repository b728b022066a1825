/* gnuplot script writing: datablocks, labels, series plots and the figure recipes. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plotscript.h"
#include "plotscript-lap.h"

/*
 * The one place a string becomes gnuplot text. gnuplot substitutes `command`
 * inside double-quoted strings (and runs it); inside single quotes nothing is
 * substituted and the only escape is '' for a quote, so every string is written
 * single-quoted. A line break would end the command, so control bytes (C0 and DEL)
 * become spaces: a label is still readable and no text can reach the next line.
 */
void
ps_quote(struct ev_strbuf *b, const char *s)
{
	sb_append(b, "'", 1);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '\'')
			sb_append(b, "''", 2);
		else if (c < 0x20 || c == 0x7f)
			sb_append(b, " ", 1);
		else
			sb_append(b, s, 1);
	}
	sb_append(b, "'", 1);
}

int
ps_has_ctrl(const char *s)
{
	for (; *s; s++)
		if ((unsigned char)*s < 0x20 || (unsigned char)*s == 0x7f)
			return 1;
	return 0;
}

int
ps_file_complete(const char *path, const char *ext, struct ev_err *err)
{
	static const unsigned char iend[12] = { 0, 0, 0, 0, 'I', 'E', 'N', 'D',
		0xae, 0x42, 0x60, 0x82 };
	unsigned char tail[1025];
	size_t n;
	long size;
	FILE *f = fopen(path, "rb");
	int ok;

	if (f == NULL)
		return ev_err_set(err, "gnuplot wrote nothing (%s)", strerror(errno));
	if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0) {
		fclose(f);
		return ev_err_set(err, "cannot read back the plot");
	}
	if (size == 0) {
		fclose(f);
		return ev_err_set(err, "gnuplot wrote nothing");
	}
	n = size > 1024 ? 1024 : (size_t)size;
	fseek(f, size - (long)n, SEEK_SET);
	n = fread(tail, 1, n, f);
	fclose(f);
	tail[n] = '\0';
	if (strcmp(ext, ".png") == 0)
		ok = n >= 12 && memcmp(tail + n - 12, iend, 12) == 0;
	else if (strcmp(ext, ".svg") == 0) {
		while (n > 0 && (tail[n - 1] == '\n' || tail[n - 1] == '\r' ||
		    tail[n - 1] == ' '))
			tail[--n] = '\0';
		ok = n >= 6 && memcmp(tail + n - 6, "</svg>", 6) == 0;
	} else if (strcmp(ext, ".pdf") == 0) {
		size_t i;

		for (ok = 0, i = 0; i + 5 <= n && !ok; i++)
			ok = memcmp(tail + i, "%%EOF", 5) == 0;
	} else
		ok = 1;
	return ok ? 0 : ev_err_set(err, "the %s file gnuplot wrote is truncated (no %s); "
	    "disk full or file size limit?", ext + 1, strcmp(ext, ".png") == 0 ? "IEND chunk" :
	    strcmp(ext, ".svg") == 0 ? "</svg>" : "%%EOF");
}

char *
ps_label(const struct ev_series *s)
{
	if (s->unit == NULL || s->unit[0] == '\0')
		return xstrdup(s->name);
	return xasprintf("%s (%s)", s->name, s->unit);
}

static void
put_num(struct ev_strbuf *b, double v)
{
	if (isfinite(v))
		sb_printf(b, "%.17g", v == 0 ? 0.0 : v);
	else
		sb_append(b, "NaN", 3);
}

void
ps_datablock(struct ev_strbuf *b, const char *name,
    const struct ev_series *const *cols, size_t ncols)
{
	size_t i, j, n = ncols > 0 ? cols[0]->n : 0;

	sb_printf(b, "$%s << EOD\n", name);
	for (i = 0; i < n; i++) {
		for (j = 0; j < ncols; j++) {
			if (j > 0)
				sb_append(b, " ", 1);
			put_num(b, i < cols[j]->n ? cols[j]->v[i] : NAN);
		}
		sb_append(b, "\n", 1);
	}
	sb_append(b, "EOD\n", 4);
}

char *
ps_title(const struct ev_run *r, const char *what, const char *context)
{
	/* A run made by a command carries "vehicle, course" as its title. */
	const char *ctx = r->title != NULL && r->title[0] != '\0' &&
	    strcmp(r->title, r->kind) != 0 ? r->title : context;

	if (ctx == NULL || ctx[0] == '\0')
		return xasprintf("%s (run %s)", what, r->name);
	return xasprintf("%s: %s (run %s)", what, ctx, r->name);
}

/* ---- helpers for the plot scripts ---- */

static void
cmd_str(struct ev_strbuf *b, const char *cmd, const char *text)
{
	sb_printf(b, "%s ", cmd);
	ps_quote(b, text);
	sb_append(b, "\n", 1);
}

/*
 * The y labels (y2 may be NULL). Text terminals cannot rotate text, so on dumb the
 * labels go above the ends of the axes instead, where they stay readable.
 */
static void
ylabels(struct ev_strbuf *b, const char *y1, const char *y2)
{
	cmd_str(b, "set ylabel", y1);
	if (y2 != NULL)
		cmd_str(b, "set y2label", y2);
	else
		sb_printf(b, "unset y2label\n");
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") {\n  unset ylabel; unset y2label; "
	    "set title offset 0,1\n  set label 901 ");
	ps_quote(b, y1);
	sb_printf(b, " at graph 0, graph 1 offset character -3, character 1 left\n");
	if (y2 != NULL) {
		sb_printf(b, "  set label 902 ");
		ps_quote(b, y2);
		sb_printf(b, " at graph 1, graph 1 offset character 3, character 1 right\n");
	} else
		sb_printf(b, "  unset label 902\n");
	sb_printf(b, "}\n");
}

static void
set_label(struct ev_strbuf *b, const char *axis, const struct ev_series *s)
{
	char *l = ps_label(s);
	char *cmd = xasprintf("set %slabel", axis);

	if (strcmp(axis, "y") == 0)
		ylabels(b, l, NULL);
	else
		cmd_str(b, cmd, l);
	free(cmd);
	free(l);
}

/* "set ylabel "power (kW)"": a label of what is shown, with the unit. */
static void
label_unit(struct ev_strbuf *b, const char *axis, const char *what, const char *unit)
{
	char *l = unit != NULL && unit[0] ? xasprintf("%s (%s)", what, unit) : xstrdup(what);

	if (strcmp(axis, "y") == 0)
		ylabels(b, l, NULL);
	else {
		sb_printf(b, "set %slabel ", axis);
		ps_quote(b, l);
		sb_append(b, "\n", 1);
	}
	free(l);
}

static void
set_title(struct ev_strbuf *b, const struct ev_run *r, const char *what,
    const char *context)
{
	char *t = ps_title(r, what, context);

	cmd_str(b, "set title", t);
	free(t);
}

/* "lines title "v (km/h)"" as one plot element's title. */
static void
elem_title(struct ev_strbuf *b, const char *t)
{
	sb_append(b, " title ", 7);
	ps_quote(b, t);
}

static const struct ev_series *
need(const struct ev_run *r, const char *name, struct ev_err *err)
{
	const struct ev_series *s = run_series_find(r, name);

	if (s == NULL)
		ev_err_set(err, "run \"%s\" has no series \"%s\"", r->name, name);
	else if (s->n == 0) {
		ev_err_set(err, "series \"%s\" of run \"%s\" is empty", name, r->name);
		s = NULL;
	}
	return s;
}

static int
same_length(const struct ev_run *r, const struct ev_series *a, const struct ev_series *b,
    struct ev_err *err)
{
	if (a->n == b->n)
		return 0;
	return ev_err_set(err, "series %s (%zu values) and %s (%zu values) of run \"%s\" "
	    "differ in length; plot series of one table together", a->name, a->n,
	    b->name, b->n, r->name);
}

static int
unit_eq(const char *a, const char *b)
{
	return strcmp(a ? a : "", b ? b : "") == 0;
}

static void
preamble(struct ev_strbuf *b)
{
	sb_printf(b, "set grid\nset key top right opaque\nset autoscale fix\nset offsets 0, 0, graph 0.05, graph 0.05\n");
}

/* ---- plot Y ... vs X ---- */

int
ps_series_plot(struct ev_strbuf *b, const struct ev_run *r, const char *const *ys,
    int ny, const char *x, const char *context, struct ev_err *err)
{
	const struct ev_series **cols, *xs;
	const char *u1 = NULL, *u2 = NULL;
	struct ev_strbuf names1 = { 0 }, names2 = { 0 };
	char *what;
	int i;

	if (ny < 1)
		return ev_err_set(err, "name at least one series to plot");
	if (r->nse == 0)
		return ev_err_set(err, "run \"%s\" has no series", r->name);
	if (x == NULL)
		x = run_series_find(r, "t") ? "t" : r->se[0].name;
	if ((xs = need(r, x, err)) == NULL)
		return -1;
	cols = xcalloc((size_t)ny + 1, sizeof *cols);
	cols[0] = xs;
	for (i = 0; i < ny; i++) {
		const struct ev_series *y = need(r, ys[i], err);

		if (y == NULL || same_length(r, xs, y, err) != 0) {
			free(cols);
			return -1;
		}
		cols[i + 1] = y;
		if (u1 == NULL || unit_eq(u1, y->unit))
			u1 = y->unit;
		else if (u2 == NULL || unit_eq(u2, y->unit))
			u2 = y->unit;
		else {
			ev_err_set(err, "at most two different units can share a plot (%s, %s "
			    "and %s); plot them separately", u1[0] ? u1 : "none",
			    u2[0] ? u2 : "none", y->unit[0] ? y->unit : "none");
			free(cols);
			return -1;
		}
	}
	ps_datablock(b, "evb", cols, (size_t)ny + 1);
	preamble(b);
	for (i = 0; i < ny; i++)
		sb_printf(&names1, "%s%s", i ? ", " : "", ys[i]);
	what = xasprintf("%s vs %s", names1.s, x);
	names1.n = 0;
	names1.s[0] = '\0';
	set_title(b, r, what, context);
	free(what);
	set_label(b, "x", xs);
	for (i = 0; i < ny; i++) {
		struct ev_strbuf *nb = unit_eq(cols[i + 1]->unit, u1) ? &names1 : &names2;

		sb_printf(nb, "%s%s", nb->n ? ", " : "", cols[i + 1]->name);
	}
	{
		char *l1 = u1[0] ? xasprintf("%s (%s)", names1.s, u1) : xstrdup(names1.s);
		char *l2 = u2 == NULL ? NULL : u2[0] ? xasprintf("%s (%s)", names2.s, u2) :
		    xstrdup(names2.s);

		ylabels(b, l1, l2);
		if (l2 != NULL)
			sb_printf(b, "set ytics nomirror\nset y2tics\n");
		free(l1);
		free(l2);
	}
	/* Inside the plot a text key would be drawn over by the curves. */
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") { set key below }\n");
	sb_free(&names1);
	sb_free(&names2);
	sb_printf(b, "plot");
	for (i = 0; i < ny; i++) {
		char *l = ps_label(cols[i + 1]);

		sb_printf(b, "%s $evb using 1:%d with lines lw 2 axes x1y%d", i ? ", \\\n " : "",
		    i + 2, unit_eq(cols[i + 1]->unit, u1) ? 1 : 2);
		elem_title(b, l);
		free(l);
	}
	sb_printf(b, "\n");
	free(cols);
	return 0;
}

int
ps_overlay_plot(struct ev_strbuf *b, const struct ev_run *const *runs,
    const char *const *ys, int ny, const char *x, const char *context,
    struct ev_err *err)
{
	const struct ev_series **xs, **y;
	const char *u1 = NULL, *u2 = NULL;
	struct ev_strbuf names = { 0 }, l1 = { 0 }, l2 = { 0 };
	char *what;
	int i, k;

	if (ny < 1)
		return ev_err_set(err, "name at least one series to plot");
	if (x == NULL)
		x = run_series_find(runs[0], "t") ? "t" : runs[0]->nse ? runs[0]->se[0].name : "t";
	xs = xcalloc((size_t)ny, sizeof *xs);
	y = xcalloc((size_t)ny, sizeof *y);
	for (i = 0; i < ny; i++) {
		if ((xs[i] = need(runs[i], x, err)) == NULL || (y[i] = need(runs[i], ys[i], err)) == NULL ||
		    same_length(runs[i], xs[i], y[i], err) != 0)
			goto fail;
		if (u1 == NULL || unit_eq(u1, y[i]->unit))
			u1 = y[i]->unit;
		else if (u2 == NULL || unit_eq(u2, y[i]->unit))
			u2 = y[i]->unit;
		else {
			ev_err_set(err, "at most two different units can share a plot (%s, %s "
			    "and %s); plot them separately", u1[0] ? u1 : "none",
			    u2[0] ? u2 : "none", y[i]->unit[0] ? y[i]->unit : "none");
			goto fail;
		}
	}
	for (i = 0; i < ny; i++) {
		const struct ev_series *c[2] = { xs[i], y[i] };
		char *nm = xasprintf("evb%d", i);

		ps_datablock(b, nm, c, 2);
		free(nm);
	}
	preamble(b);
	for (i = 0; i < ny; i++) {
		/* Each run once, in order: "runs cs, cp". */
		for (k = 0; k < i && runs[k] != runs[i]; k++)
			;
		if (k == i)
			sb_printf(&names, "%s%s", names.n ? ", " : "", runs[i]->name);
		/* Each series name once: "e_b" for cs:e_b and cp:e_b. */
		for (k = 0; k < i && strcmp(ys[k], ys[i]) != 0; k++)
			;
		if (k == i)
			sb_printf(unit_eq(y[i]->unit, u1) ? &l1 : &l2, "%s%s",
			    (unit_eq(y[i]->unit, u1) ? l1.n : l2.n) ? ", " : "", ys[i]);
	}
	what = xasprintf("%s%s%s vs %s: %s (runs %s)", l1.s, l2.n ? ", " : "",
	    l2.n ? l2.s : "", x, context && *context ? context : "evbench", names.s);
	cmd_str(b, "set title", what);
	free(what);
	set_label(b, "x", xs[0]);
	{
		char *a = u1[0] ? xasprintf("%s (%s)", l1.s, u1) : xstrdup(l1.s);
		char *c2 = u2 == NULL ? NULL : u2[0] ? xasprintf("%s (%s)", l2.s, u2) : xstrdup(l2.s);

		ylabels(b, a, c2);
		if (c2 != NULL)
			sb_printf(b, "set ytics nomirror\nset y2tics\n");
		free(a);
		free(c2);
	}
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") { set key below }\nplot");
	for (i = 0; i < ny; i++) {
		char *t = xasprintf("%s:%s", runs[i]->name, ys[i]);

		sb_printf(b, "%s $evb%d using 1:2 with lines lw 2 axes x1y%d", i ? ", \\\n " : "",
		    i, unit_eq(y[i]->unit, u1) ? 1 : 2);
		elem_title(b, t);
		free(t);
	}
	sb_printf(b, "\n");
	sb_free(&names);
	sb_free(&l1);
	sb_free(&l2);
	free(xs);
	free(y);
	return 0;
fail:
	free(xs);
	free(y);
	return -1;
}

/* ---- recipes ---- */

/* Power available from the motor and drag power vs speed; speed vs time (Fig. 2.8). */
static int
rec_fullthrottle(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *cv, *pm, *pd, *t, *v;
	const struct ev_series *c1[3], *c2[2];

	if (!(cv = need(r, "curve_v", err)) || !(pm = need(r, "curve_p_motor", err)) ||
	    !(pd = need(r, "curve_p_drag", err)) || !(t = need(r, "t", err)) ||
	    !(v = need(r, "v", err)))
		return -1;
	if (same_length(r, cv, pm, err) || same_length(r, cv, pd, err) ||
	    same_length(r, t, v, err))
		return -1;
	c1[0] = cv, c1[1] = pm, c1[2] = pd;
	c2[0] = t, c2[1] = v;
	ps_datablock(b, "curve", c1, 3);
	ps_datablock(b, "run", c2, 2);
	{
		char *title = ps_title(r, "Full throttle", context);

		sb_printf(b, "set multiplot layout 1,2 title ");
		ps_quote(b, title);
		sb_printf(b, "\n");
		free(title);
	}
	preamble(b);
	cmd_str(b, "set title", "Power vs speed");
	set_label(b, "x", cv);
	label_unit(b, "y", "power", pm->unit);
	sb_printf(b, "plot $curve using 1:2 with lines lw 2");
	elem_title(b, "available motor power");
	sb_printf(b, ", $curve using 1:3 with lines lw 2");
	elem_title(b, "drag power");
	sb_printf(b, "\n");
	cmd_str(b, "set title", "Speed vs time");
	set_label(b, "x", t);
	set_label(b, "y", v);
	sb_printf(b, "plot $run using 1:2 with lines lw 2");
	elem_title(b, "speed");
	sb_printf(b, "\nunset multiplot\n");
	return 0;
}

/* Cumulative energy: constant-speed lower and constant-power upper bound (Fig. 2.12). */
static int
rec_energy(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4];
	const char *names[] = { "x", "e_low", "e_high", "e_mean" };
	int i;

	for (i = 0; i < 4; i++) {
		if (!(c[i] = need(r, names[i], err)))
			return -1;
		if (i > 0 && same_length(r, c[0], c[i], err))
			return -1;
	}
	ps_datablock(b, "energy", c, 4);
	preamble(b);
	set_title(b, r, "Energy bounds", context);
	set_label(b, "x", c[0]);
	label_unit(b, "y", "cumulative energy", c[1]->unit);
	sb_printf(b, "set key top left\n");
	sb_printf(b, "plot $energy using 1:2:3 with filledcurves fillcolor \"#d0d8e8\" fillstyle solid 1.0 noborder");
	elem_title(b, "bounds");
	sb_printf(b, ", \\\n $energy using 1:2 with lines lw 2");
	elem_title(b, "lower bound (constant speed)");
	sb_printf(b, ", \\\n $energy using 1:3 with lines lw 2");
	elem_title(b, "upper bound (constant power)");
	sb_printf(b, ", \\\n $energy using 1:4 with lines lw 2 dashtype 2");
	elem_title(b, "mean");
	sb_printf(b, "\n");
	return 0;
}

/* A multiplot grid big enough for n panels: rows and columns. */
static void
layout(size_t n, size_t *rows, size_t *cols)
{
	*cols = n <= 1 ? 1 : n <= 4 ? 2 : 3;
	*rows = (n + *cols - 1) / *cols;
}

/* More than round-off: a spread above one part in 10^6 of the values' size. */
static int
varies(const struct ev_series *s)
{
	double lo = s->n ? s->v[0] : 0, hi = lo;
	size_t i;

	for (i = 1; i < s->n; i++) {
		lo = fmin(lo, s->v[i]);
		hi = fmax(hi, s->v[i]);
	}
	return hi - lo > 1e-6 * fmax(fabs(lo), fabs(hi));
}

#define SWEEP_MAX_PANELS 6

/*
 * The result columns of a sweep against the swept parameter (Fig. 2.9b-c): those
 * that vary, at most six panels so each stays readable; the title says how many
 * more there are (plot NAME vs PARAM from the run shows any of them).
 */
static int
rec_sweep(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series **c;
	const struct ev_scalar *sc;
	size_t i, rows, cols, np = 0, nvary = 0;
	char *title, *what;

	if (r->nse < 2)
		return ev_err_set(err, "sweep run \"%s\" has no result columns", r->name);
	if ((sc = run_get(r, "swept_params")) != NULL && sc->v == 2)
		return ev_err_set(err, "run \"%s\" is a grid over %s and %s; plot RESULT vs "
		    "%s from %s draws one result (export writes it for a surface plot)", r->name,
		    r->se[0].name, r->se[1].name, r->se[0].name, r->name);
	c = xcalloc(r->nse, sizeof *c);
	c[0] = &r->se[0];
	for (i = 1; i < r->nse; i++) {
		if (same_length(r, c[0], &r->se[i], err)) {
			free(c);
			return -1;
		}
		if (!varies(&r->se[i]))
			continue;
		nvary++;
		if (np < SWEEP_MAX_PANELS)
			c[++np] = &r->se[i];
	}
	if (np == 0) {
		/* Nothing varies: show the first result rather than nothing. */
		c[++np] = &r->se[1];
		nvary = 1;
	}
	ps_datablock(b, "sweep", c, np + 1);
	layout(np, &rows, &cols);
	what = nvary > np ? xasprintf("Sweep of %s (%zu of %zu varying results)", c[0]->name,
	    np, nvary) : xasprintf("Sweep of %s", c[0]->name);
	title = ps_title(r, what, context);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	free(what);
	sb_printf(b, "\n");
	preamble(b);
	sb_printf(b, "unset key\nunset ylabel\n");
	set_label(b, "x", c[0]);
	for (i = 1; i <= np; i++) {
		char *l = ps_label(c[i]);

		/* The panel title names the result and its unit; no room for a y label. */
		cmd_str(b, "set title", l);
		sb_printf(b, "plot $sweep using 1:%zu with linespoints lw 2 pt 7\n", i + 1);
		free(l);
	}
	sb_printf(b, "unset multiplot\n");
	free(c);
	return 0;
}

/* A generated speed profile, coloured by segment when the run has one (Sec. 6.2.5). */
static int
rec_profile(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[3];

	if (!(c[0] = need(r, "t", err)) || !(c[1] = need(r, "v", err)) ||
	    same_length(r, c[0], c[1], err))
		return -1;
	c[2] = run_series_find(r, "segment");
	if (c[2] != NULL && c[2]->n != c[0]->n)
		c[2] = NULL;
	ps_datablock(b, "profile", c, c[2] ? 3 : 2);
	preamble(b);
	set_title(b, r, "Speed profile", context);
	set_label(b, "x", c[0]);
	set_label(b, "y", c[1]);
	if (c[2] != NULL) {
		/* lc variable picks line type 1, 2, ... by segment (0-based in the run). */
		sb_printf(b, "plot $profile using 1:2:($3 + 1) with lines lw 1.5 lc variable");
		elem_title(b, "speed (colour: segment)");
	} else {
		sb_printf(b, "plot $profile using 1:2 with lines lw 1.5");
		elem_title(b, "speed");
	}
	sb_printf(b, "\n");
	return 0;
}

/*
 * Transition matrix heat maps from the long format (matrix, from, to, p): each
 * matrix is written as a dense grid (missing cells are 0) and drawn with image,
 * all of them in one multiplot.
 */
static int
rec_tpm(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *m, *fr, *to, *p;
	double mats[16];
	size_t nm = 0, i, k, rows, cols;
	char *title;

	if (!(m = need(r, "matrix", err)) || !(fr = need(r, "from", err)) ||
	    !(to = need(r, "to", err)) || !(p = need(r, "p", err)))
		return -1;
	if (same_length(r, m, fr, err) || same_length(r, m, to, err) ||
	    same_length(r, m, p, err))
		return -1;
	for (i = 0; i < m->n; i++) {
		for (k = 0; k < nm && mats[k] != m->v[i]; k++)
			;
		if (k == nm && nm < 16 && isfinite(m->v[i]))
			mats[nm++] = m->v[i];
	}
	if (nm > 9)
		nm = 9;	/* a 3x3 grid is the most that stays readable */
	for (k = 0; k < nm; k++) {
		double lo = INFINITY, hi = -INFINITY, *grid;
		size_t n, a, c;

		for (i = 0; i < m->n; i++)
			if (m->v[i] == mats[k]) {
				lo = fmin(lo, fmin(fr->v[i], to->v[i]));
				hi = fmax(hi, fmax(fr->v[i], to->v[i]));
			}
		if (!(hi - lo < 2000))
			return ev_err_set(err, "matrix %g of run \"%s\" spans more than 2000 states",
			    mats[k], r->name);
		n = (size_t)(hi - lo) + 1;
		grid = xcalloc(n * n, sizeof *grid);
		for (i = 0; i < m->n; i++)
			if (m->v[i] == mats[k] && isfinite(p->v[i])) {
				a = (size_t)(fr->v[i] - lo);
				c = (size_t)(to->v[i] - lo);
				grid[a * n + c] = p->v[i];
			}
		sb_printf(b, "$tpm%zu << EOD\n", k);
		for (a = 0; a < n; a++) {
			for (c = 0; c < n; c++) {
				sb_printf(b, "%.17g %.17g ", lo + (double)c, lo + (double)a);
				put_num(b, grid[a * n + c]);
				sb_append(b, "\n", 1);
			}
			sb_append(b, "\n", 1);
		}
		sb_append(b, "EOD\n", 4);
		free(grid);
	}
	layout(nm, &rows, &cols);
	title = ps_title(r, "Transition probabilities", context);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	sb_printf(b, "\nset palette defined (0 \"white\", 0.3 \"#6baed6\", 1 \"#08306b\")\n"
	    "set cbrange [0:1]\nset size ratio -1\nunset key\n");
	cmd_str(b, "set xlabel", "to state");
	ylabels(b, "from state", NULL);
	for (k = 0; k < nm; k++) {
		char *t = xasprintf("matrix %g", mats[k]);

		cmd_str(b, "set title", t);
		free(t);
		sb_printf(b, "plot $tpm%zu using 1:2:3 with image\n", k);
	}
	sb_printf(b, "unset multiplot\n");
	return 0;
}

/* An interval edge rather than an estimator: ..._lo, ..._hi, ..._lo80, ..._hi95. */
static int
is_band(const char *s)
{
	const char *u = strrchr(s, '_');

	if (u == NULL || (strncmp(u, "_lo", 3) != 0 && strncmp(u, "_hi", 3) != 0))
		return 0;
	return strspn(u + 3, "0123456789") == strlen(u + 3);
}

/* True DTE and every estimator vs distance, with the regression's 80 % band (Ch. 9). */
static int
rec_dte(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series **c, *lo, *hi;
	size_t i, n = 0;
	int col_lo = 0, col_hi = 0, k;

	c = xcalloc(r->nse + 2, sizeof *c);
	if (!(c[n++] = need(r, "x", err)) || !(c[n++] = need(r, "dte_true", err))) {
		free(c);
		return -1;
	}
	for (i = 0; i < r->nse; i++) {
		const char *nm = r->se[i].name;

		if (strncmp(nm, "dte_", 4) != 0 || strcmp(nm, "dte_true") == 0 ||
		    is_band(nm))
			continue;
		c[n++] = &r->se[i];
	}
	/* The 80 % prediction interval of the regression estimator (dte_regr_lo80/hi80). */
	lo = run_series_find(r, "dte_regr_lo80");
	hi = run_series_find(r, "dte_regr_hi80");
	if (lo == NULL || hi == NULL) {
		lo = run_series_find(r, "dte_regr_lo");
		hi = run_series_find(r, "dte_regr_hi");
	}
	if (lo != NULL && hi != NULL) {
		c[n] = lo;
		col_lo = (int)++n;
		c[n] = hi;
		col_hi = (int)++n;
	}
	for (i = 1; i < n; i++)
		if (same_length(r, c[0], c[i], err)) {
			free(c);
			return -1;
		}
	ps_datablock(b, "dte", c, n);
	preamble(b);
	set_title(b, r, "Distance to empty", context);
	set_label(b, "x", c[0]);
	label_unit(b, "y", "DTE", c[1]->unit);
	{
		/* A noisy estimator (1 km) spikes far above; keep the true DTE readable. */
		double top = 0;

		for (i = 0; i < c[1]->n; i++)
			if (isfinite(c[1]->v[i]))
				top = fmax(top, c[1]->v[i]);
		if (top > 0)
			sb_printf(b, "set yrange [0:%.17g]\n", 1.5 * top);
	}
	sb_printf(b, "plot");
	if (col_lo) {
		sb_printf(b, " $dte using 1:%d:%d with filledcurves fillcolor \"#dde6f0\" fillstyle solid 1.0 noborder",
		    col_lo, col_hi);
		elem_title(b, "regression 80 % band");
		sb_printf(b, ", \\\n");
	}
	sb_printf(b, " $dte using 1:2 with lines lw 3 lc \"black\"");
	elem_title(b, "true");
	for (k = 2; k < (int)n - (col_lo ? 2 : 0); k++) {
		sb_printf(b, ", \\\n $dte using 1:%d with lines lw 2", k + 1);
		elem_title(b, c[k]->name + 4);
	}
	sb_printf(b, "\n");
	free(c);
	return 0;
}

static int
rec_keyon(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *a, *g;
	double *centre, *ca, *cb, w;
	int nb, i;

	if (!(a = need(r, "keyon_err_blend", err)) || !(g = need(r, "keyon_err_regr", err)))
		return -1;
	nb = ps_histogram(a, g, 0, &centre, &ca, &cb);
	if (nb < 0)
		return ev_err_set(err, "run \"%s\": key-on errors have no finite values", r->name);
	sb_printf(b, "$keyon << EOD\n");
	for (i = 0; i < nb; i++) {
		put_num(b, centre[i]);
		sb_printf(b, " %.17g %.17g\n", ca[i], cb[i]);
	}
	sb_printf(b, "EOD\n");
	w = nb > 1 ? centre[1] - centre[0] : 1;
	preamble(b);
	set_title(b, r, "Key-on DTE error", context);
	label_unit(b, "x", "key-on error", a->unit);
	ylabels(b, "discharges", NULL);
	sb_printf(b, "set yrange [0:*]\nset boxwidth %.17g absolute\n"
	    "set style fill transparent solid 0.5 noborder\n", w);
	sb_printf(b, "plot $keyon using 1:2 with boxes");
	elem_title(b, "blended");
	sb_printf(b, ", $keyon using 1:3 with boxes");
	elem_title(b, "regression");
	sb_printf(b, "\n");
	free(centre);
	free(ca);
	free(cb);
	return 0;
}

/* DTE error against the error in the future average power, eq. 7.15 (Fig. 7.2). */
static int
rec_errcurve(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[2];

	if (!(c[0] = need(r, "e_pf", err)) || !(c[1] = need(r, "e_dte", err)) ||
	    same_length(r, c[0], c[1], err))
		return -1;
	ps_datablock(b, "errcurve", c, 2);
	preamble(b);
	set_title(b, r, "DTE error from power error (eq. 7.15)", context);
	set_label(b, "x", c[0]);
	set_label(b, "y", c[1]);
	sb_printf(b, "unset key\nplot $errcurve using 1:2 with lines lw 2\n");
	return 0;
}

const struct ps_recipe ps_recipes[] = {
	{ "fullthrottle", "available motor power and drag power vs speed; speed vs time",
	    "fullthrottle", "run fullthrottle", rec_fullthrottle },
	{ "energy", "cumulative energy bounds (constant speed, constant power) and mean vs distance",
	    "size", "course use tt-mountain; size 137 km/h", rec_energy },
	{ "sweep", "every result column vs the swept parameter",
	    "sweep", "sweep sprocket 3 6 0.25 run fullthrottle", rec_sweep },
	{ "profile", "generated speed profile, coloured by segment",
	    "profile", "markov build; generate 50 km", rec_profile },
	{ "tpm", "transition probability matrices as heat maps",
	    "tpm", "markov build", rec_tpm },
	{ "dte", "true DTE and every estimator vs distance",
	    "dte", "dte run", rec_dte },
	{ "keyon", "histograms of the key-on errors, blended and regression",
	    "dtestudy", "dte study 200", rec_keyon },
	{ "errcurve", "DTE error vs error in the future average power (eq. 7.15)",
	    "errcurve", "dte errcurve", rec_errcurve },
	/* DTE extensions (plotscript-dtex.c) */
	{ "vstar", "energy per km vs speed at four loads (Fig. 7.5); v* and range vs auxiliary load",
	    "vstar", "vstar", ps_rec_vstar },
	{ "reach", "probability of arriving against distance, with its 95 % interval",
	    "reach", "reach 100 km", ps_rec_reach },
	{ "score", "the DTE scoreboard: |key-on|, MAE by third and worst end per estimator",
	    "dtescore", "dte score 200", ps_rec_score },
	{ "adapt", "offline vs adaptive regression error against discharges driven",
	    "dteadapt", "dte adapt 20 mass=2000kg", ps_rec_adapt },
	/* logged trips (plotscript-log.c) */
	{ "logpower", "logged and modelled battery power and cumulative energy vs time",
	    "log", "log load FILE; run log", ps_rec_logpower },
	/* lap simulation (plotscript-lap.c) */
	{ "lap", "lap speed and corner limit vs distance, with the elevation (Fig. 4.2)",
	    "lap", "lap", ps_rec_lap },
	{ "course", "course elevation and corner speed limit vs distance",
	    "course", "course show", ps_rec_course },
	{ "budget", "lap time vs energy budget, single and per-sector power caps",
	    "budget", "strategy curve 6 12 1", ps_rec_budget },
};
const size_t ps_nrecipes = sizeof ps_recipes / sizeof ps_recipes[0];

const struct ps_recipe *
ps_recipe_find(const char *name)
{
	size_t i;

	for (i = 0; i < ps_nrecipes; i++)
		if (strcmp(ps_recipes[i].name, name) == 0)
			return &ps_recipes[i];
	return NULL;
}

int
ps_histogram(const struct ev_series *a, const struct ev_series *b, int nbins,
    double **centre, double **ca, double **cb)
{
	const struct ev_series *s2[2] = { a, b };
	double lo = INFINITY, hi = -INFINITY, w;
	size_t i, nmax = 0, cnt[2] = { 0, 0 };
	int k, j;

	for (k = 0; k < 2; k++)
		for (i = 0; i < s2[k]->n; i++)
			if (isfinite(s2[k]->v[i])) {
				lo = fmin(lo, s2[k]->v[i]);
				hi = fmax(hi, s2[k]->v[i]);
				cnt[k]++;
			}
	nmax = cnt[0] > cnt[1] ? cnt[0] : cnt[1];
	if (nmax == 0)
		return -1;
	if (nbins <= 0) {
		nbins = (int)ceil(sqrt((double)nmax));
		nbins = nbins < 5 ? 5 : nbins > 50 ? 50 : nbins;
	}
	if (hi == lo) {
		/* One value: a unit-wide bin around it. */
		lo -= 0.5;
		hi += 0.5;
	}
	w = (hi - lo) / nbins;
	*centre = xcalloc((size_t)nbins, sizeof **centre);
	*ca = xcalloc((size_t)nbins, sizeof **ca);
	*cb = xcalloc((size_t)nbins, sizeof **cb);
	for (j = 0; j < nbins; j++)
		(*centre)[j] = lo + (j + 0.5) * w;
	for (k = 0; k < 2; k++)
		for (i = 0; i < s2[k]->n; i++) {
			double v = s2[k]->v[i];

			if (!isfinite(v))
				continue;
			/* Bins are [lo + j w, lo + (j+1) w); the largest value goes in the last. */
			j = (int)floor((v - lo) / w);
			if (j >= nbins)
				j = nbins - 1;
			if (j < 0)
				j = 0;
			(k == 0 ? *ca : *cb)[j] += 1;
		}
	return nbins;
}
