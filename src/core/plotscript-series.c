/* plot Y ... vs X: series of one run, and series of several runs overlaid. */
#include <stdlib.h>
#include <string.h>

#include "plotscript.h"
#include "plotscript-internal.h"

/* A series in words, else its name. */
static const char *
words(const char *name)
{
	const char *w = ps_words(name);

	return w != NULL ? w : name;
}

/* "Y vs X", and how many points lack each series that some points lack. */
static char *
missing_note(const char *names, const char *x, const struct ev_series *const *ys, int ny)
{
	struct ev_strbuf t = { 0 };
	int i, n = 0;

	sb_printf(&t, "%s vs %s", names, x);
	for (i = 0; i < ny; i++)
		if (ys[i]->missing > 0)
			sb_printf(&t, "%s%zu of %zu points lack %s", n++ ? ", " : " (",
			    ys[i]->missing, ys[i]->n, ny == 1 ? "it" : ys[i]->name);
	if (n > 0)
		sb_printf(&t, ")");
	return t.s;
}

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
	if (ps_is_grid(r)) {
		/* One line through a grid would mix the values of the other parameter. */
		if (ny > 1)
			return ev_err_set(err, "run \"%s\" is a grid over %s and %s: plot one "
			    "result at a time (a line per value of the other parameter)", r->name,
			    r->se[0].name, r->se[1].name);
		return ps_grid_plot(b, r, ys[0], x, context, err);
	}
	if ((xs = ps_need(r, x, err)) == NULL)
		return -1;
	cols = xcalloc((size_t)ny + 1, sizeof *cols);
	cols[0] = xs;
	for (i = 0; i < ny; i++) {
		const struct ev_series *y = ps_need(r, ys[i], err);

		if (y == NULL || ps_same_length(r, xs, y, err) != 0) {
			free(cols);
			return -1;
		}
		cols[i + 1] = y;
		if (u1 == NULL || ps_unit_eq(u1, y->unit))
			u1 = y->unit;
		else if (u2 == NULL || ps_unit_eq(u2, y->unit))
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
	ps_preamble(b);
	for (i = 0; i < ny; i++)
		sb_printf(&names1, "%s%s", i ? ", " : "", ys[i]);
	what = missing_note(names1.s, x, cols + 1, ny);
	names1.n = 0;
	names1.s[0] = '\0';
	ps_set_title(b, r, what, context);
	free(what);
	ps_set_label(b, "x", xs);
	for (i = 0; i < ny; i++) {
		struct ev_strbuf *nb = ps_unit_eq(cols[i + 1]->unit, u1) ? &names1 : &names2;

		sb_printf(nb, "%s%s", nb->n ? ", " : "", words(cols[i + 1]->name));
	}
	{
		char *l1 = u1[0] ? xasprintf("%s (%s)", names1.s, u1) : xstrdup(names1.s);
		char *l2 = u2 == NULL ? NULL : u2[0] ? xasprintf("%s (%s)", names2.s, u2) :
		    xstrdup(names2.s);

		ps_ylabels(b, l1, l2);
		if (l2 != NULL)
			sb_printf(b, "set ytics nomirror\nset y2tics\n");
		free(l1);
		free(l2);
	}
	sb_free(&names1);
	sb_free(&names2);
	sb_printf(b, "plot");
	for (i = 0; i < ny; i++) {
		char *l = ps_label(cols[i + 1]);

		/* Points alone between gaps would vanish from a line: mark every point. */
		sb_printf(b, "%s $evb using 1:%d with %s lw 2 axes x1y%d", i ? ", \\\n " : "",
		    i + 2, cols[i + 1]->missing ? "linespoints pt 7" : "lines",
		    ps_unit_eq(cols[i + 1]->unit, u1) ? 1 : 2);
		ps_elem_title(b, l);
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
		if ((xs[i] = ps_need(runs[i], x, err)) == NULL || (y[i] = ps_need(runs[i], ys[i], err)) == NULL ||
		    ps_same_length(runs[i], xs[i], y[i], err) != 0)
			goto fail;
		if (u1 == NULL || ps_unit_eq(u1, y[i]->unit))
			u1 = y[i]->unit;
		else if (u2 == NULL || ps_unit_eq(u2, y[i]->unit))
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
	ps_preamble(b);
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
			sb_printf(ps_unit_eq(y[i]->unit, u1) ? &l1 : &l2, "%s%s",
			    (ps_unit_eq(y[i]->unit, u1) ? l1.n : l2.n) ? ", " : "", words(ys[i]));
	}
	what = xasprintf("%s%s%s vs %s: %s (runs %s)", l1.s, l2.n ? ", " : "",
	    l2.n ? l2.s : "", words(x), context && *context ? context : "evbench", names.s);
	ps_cmd_str(b, "set title", what);
	free(what);
	ps_set_label(b, "x", xs[0]);
	{
		char *a = u1[0] ? xasprintf("%s (%s)", l1.s, u1) : xstrdup(l1.s);
		char *c2 = u2 == NULL ? NULL : u2[0] ? xasprintf("%s (%s)", l2.s, u2) : xstrdup(l2.s);

		ps_ylabels(b, a, c2);
		if (c2 != NULL)
			sb_printf(b, "set ytics nomirror\nset y2tics\n");
		free(a);
		free(c2);
	}
	sb_printf(b, "plot");
	for (i = 0; i < ny; i++) {
		char *t = xasprintf("%s: %s", runs[i]->name, words(ys[i]));

		sb_printf(b, "%s $evb%d using 1:2 with lines lw 2 axes x1y%d", i ? ", \\\n " : "",
		    i, ps_unit_eq(y[i]->unit, u1) ? 1 : 2);
		ps_elem_title(b, t);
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
