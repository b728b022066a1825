/* The recipe of a parameter sweep: every varying result vs the swept parameter. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plotscript.h"
#include "plotscript-internal.h"

#define SWEEP_MAX_PANELS 6

/*
 * The result columns of a sweep against the swept parameter (Fig. 2.9b-c): those
 * that vary, at most six panels so each stays readable; the title says how many
 * more there are (plot NAME vs PARAM from the run shows any of them).
 */
int
ps_rec_sweep(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series **c;
	size_t i, rows, cols, np = 0, nvary = 0;
	char *title, *what;

	if (r->nse < 2)
		return ev_err_set(err, "sweep run \"%s\" has no result columns", r->name);
	if (ps_is_grid(r)) {
		/* The first shown result, a line per value of the second parameter. */
		if (r->nse < 3)
			return ev_err_set(err, "grid run \"%s\" has no result columns", r->name);
		return ps_grid_plot(b, r, r->se[2].name, r->se[0].name, context, err);
	}
	c = xcalloc(r->nse, sizeof *c);
	c[0] = &r->se[0];
	for (i = 1; i < r->nse; i++) {
		if (ps_same_length(r, c[0], &r->se[i], err)) {
			free(c);
			return -1;
		}
		if (!ps_varies(&r->se[i]))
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
	ps_layout(np, &rows, &cols);
	what = nvary > np ? xasprintf("Sweep of %s (%zu of %zu varying results)", c[0]->name,
	    np, nvary) : xasprintf("Sweep of %s", c[0]->name);
	title = ps_title(r, what, context);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	free(what);
	sb_printf(b, "\n");
	ps_preamble(b);
	sb_printf(b, "unset key\nunset ylabel\n");
	ps_set_label(b, "x", c[0]);
	for (i = 1; i <= np; i++) {
		char *l = ps_label(c[i]);

		/* The panel title names the result and its unit; no room for a y label. */
		ps_cmd_str(b, "set title", l);
		sb_printf(b, "plot $sweep using 1:%zu with linespoints lw 2 pt 7\n", i + 1);
		free(l);
	}
	sb_printf(b, "unset multiplot\n");
	free(c);
	return 0;
}

int
ps_is_grid(const struct ev_run *r)
{
	const struct ev_scalar *sc = run_get(r, "swept_params");

	return sc != NULL && sc->v == 2 && r->nse >= 2;
}

/* "mass 1200 kg": one value of a parameter, for a legend. */
static char *
value_label(const struct ev_series *p, double v)
{
	if (p->unit != NULL && p->unit[0])
		return xasprintf("%s %.6g %s", p->name, v, p->unit);
	return xasprintf("%s %.6g", p->name, v);
}

/* Whether y has a value at some point where the other parameter is v. */
static int
has_value(const struct ev_series *xs, const struct ev_series *ys, const struct ev_series *os,
    double v)
{
	size_t i;

	for (i = 0; i < xs->n; i++)
		if (os->v[i] == v && isfinite(ys->v[i]))
			return 1;
	return 0;
}

/*
 * Result y of a 2-D sweep vs one swept parameter x: one line per value of the
 * other parameter, so that no line mixes them. Points that lack y are skipped, and
 * values of the other parameter where no point has y draw no line.
 */
int
ps_grid_plot(struct ev_strbuf *b, const struct ev_run *r, const char *y, const char *x,
    const char *context, struct ev_err *err)
{
	const struct ev_series *xs, *ys, *os, *c[2];
	struct ev_series gx = { 0 }, gy = { 0 };
	double *vals;
	size_t i, k, nv = 0;
	char *what, *l;

	if (strcmp(x, r->se[0].name) == 0)
		os = &r->se[1];
	else if (strcmp(x, r->se[1].name) == 0)
		os = &r->se[0];
	else
		return ev_err_set(err, "run \"%s\" is a grid over %s and %s: plot RESULT vs %s "
		    "or vs %s from %s (a line per value of the other)", r->name, r->se[0].name,
		    r->se[1].name, r->se[0].name, r->se[1].name, r->name);
	if ((xs = ps_need(r, x, err)) == NULL || (ys = ps_need(r, y, err)) == NULL ||
	    ps_same_length(r, xs, ys, err) != 0 || ps_same_length(r, xs, os, err) != 0)
		return -1;
	vals = xcalloc(os->n ? os->n : 1, sizeof *vals);
	for (i = 0; i < os->n; i++) {
		for (k = 0; k < nv && vals[k] != os->v[i]; k++)
			;
		if (k == nv && has_value(xs, ys, os, os->v[i]))
			vals[nv++] = os->v[i];
	}
	gx.name = xs->name;
	gx.unit = xs->unit;
	gy.name = ys->name;
	gy.unit = ys->unit;
	c[0] = &gx;
	c[1] = &gy;
	for (k = 0; k < nv; k++) {
		char *nm = xasprintf("grid%zu", k);

		gx.n = gy.n = 0;
		for (i = 0; i < xs->n; i++)
			if (os->v[i] == vals[k]) {
				series_push(&gx, xs->v[i]);
				series_push(&gy, ys->v[i]);
			}
		ps_datablock(b, nm, c, 2);
		free(nm);
	}
	free(gx.v);
	free(gy.v);
	ps_preamble(b);
	what = ys->missing > 0 ? xasprintf("%s vs %s by %s (%zu of %zu points lack it)", y, x,
	    os->name, ys->missing, ys->n) : xasprintf("%s vs %s by %s", y, x, os->name);
	ps_set_title(b, r, what, context);
	free(what);
	ps_set_label(b, "x", xs);
	l = ps_label(ys);
	ps_ylabels(b, l, NULL);
	free(l);
	sb_printf(b, "plot");
	for (k = 0; k < nv; k++) {
		sb_printf(b, "%s $grid%zu using 1:2 with linespoints lw 2 pt 7", k ? ", \\\n " : "", k);
		l = value_label(os, vals[k]);
		ps_elem_title(b, l);
		free(l);
	}
	sb_printf(b, "\n");
	free(vals);
	return 0;
}
