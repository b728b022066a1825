/* Recipes of the Markov model: a generated speed profile, the transition matrices. */
#include <math.h>
#include <stdlib.h>

#include "plotscript.h"
#include "plotscript-internal.h"

/* A generated speed profile, coloured by segment when the run has one (Sec. 6.2.5). */
int
ps_rec_profile(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[3];

	if (!(c[0] = ps_need(r, "t", err)) || !(c[1] = ps_need(r, "v", err)) ||
	    ps_same_length(r, c[0], c[1], err))
		return -1;
	c[2] = run_series_find(r, "segment");
	if (c[2] != NULL && c[2]->n != c[0]->n)
		c[2] = NULL;
	ps_datablock(b, "profile", c, c[2] ? 3 : 2);
	ps_preamble(b);
	ps_set_title(b, r, "Speed profile", context);
	ps_set_label(b, "x", c[0]);
	ps_set_label(b, "y", c[1]);
	if (c[2] != NULL) {
		/* lc variable picks line type 1, 2, ... by segment (0-based in the run). */
		sb_printf(b, "plot $profile using 1:2:($3 + 1) with lines lw 1.5 lc variable");
		ps_elem_title(b, "speed (colour: segment)");
	} else {
		sb_printf(b, "plot $profile using 1:2 with lines lw 1.5");
		ps_elem_title(b, "speed");
	}
	sb_printf(b, "\n");
	return 0;
}

/*
 * Transition matrix heat maps from the long format (matrix, from, to, p): each
 * matrix is written as a dense grid (missing cells are 0) and drawn with image,
 * all of them in one multiplot.
 */
int
ps_rec_tpm(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *m, *fr, *to, *p;
	double mats[16];
	size_t nm = 0, i, k, rows, cols;
	char *title;

	if (!(m = ps_need(r, "matrix", err)) || !(fr = ps_need(r, "from", err)) ||
	    !(to = ps_need(r, "to", err)) || !(p = ps_need(r, "p", err)))
		return -1;
	if (ps_same_length(r, m, fr, err) || ps_same_length(r, m, to, err) ||
	    ps_same_length(r, m, p, err))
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
				ps_put_num(b, grid[a * n + c]);
				sb_append(b, "\n", 1);
			}
			sb_append(b, "\n", 1);
		}
		sb_append(b, "EOD\n", 4);
		free(grid);
	}
	ps_layout(nm, &rows, &cols);
	title = ps_title(r, "Transition probabilities", context);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	sb_printf(b, "\nset palette defined (0 \"white\", 0.3 \"#6baed6\", 1 \"#08306b\")\n"
	    "set cbrange [0:1]\nset size ratio -1\nunset key\n");
	ps_cmd_str(b, "set xlabel", "to state");
	ps_ylabels(b, "from state", NULL);
	for (k = 0; k < nm; k++) {
		char *t = xasprintf("matrix %g", mats[k]);

		ps_cmd_str(b, "set title", t);
		free(t);
		sb_printf(b, "plot $tpm%zu using 1:2:3 with image\n", k);
	}
	sb_printf(b, "unset multiplot\n");
	return 0;
}
