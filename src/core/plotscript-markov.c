/* Recipes of the Markov model: a generated speed profile, the transition matrices. */
#include <math.h>
#include <stdlib.h>

#include "plotscript.h"
#include "plotscript-internal.h"

/*
 * The generator's segment numbers (markov_gen_next: 0..3) in words; a four-matrix
 * model has one transition matrix per segment in the same order.
 */
static const char *const segment_words[4] = {
	"city", "city, less aggressive", "highway", "highway, less aggressive",
};

/*
 * A generated speed profile, coloured by segment when the run has one (Sec. 6.2.5):
 * one continuous line coloured by segment type, the key naming each colour. The
 * text terminal has no colours to spare, so there each segment type is a line of
 * its own character.
 */
int
ps_rec_profile(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[3];
	int seen[4] = { 0, 0, 0, 0 }, k, first;
	size_t i;

	if (!(c[0] = ps_need(r, "t", err)) || !(c[1] = ps_need(r, "v", err)) ||
	    ps_same_length(r, c[0], c[1], err))
		return -1;
	c[2] = run_series_find(r, "segment");
	if (c[2] != NULL && c[2]->n != c[0]->n)
		c[2] = NULL;
	for (i = 0; c[2] != NULL && i < c[2]->n; i++) {
		double sg = c[2]->v[i];

		if (!(sg >= 0 && sg <= 3 && sg == floor(sg))) {
			c[2] = NULL;	/* not the generator's numbering: no key to give */
			break;
		}
		seen[(int)sg] = 1;
	}
	ps_datablock(b, "profile", c, c[2] ? 3 : 2);
	ps_preamble(b);
	ps_set_title(b, r, "Speed profile", context);
	ps_set_label(b, "x", c[0]);
	ps_set_label(b, "y", c[1]);
	if (c[2] == NULL) {
		sb_printf(b, "plot $profile using 1:2 with lines lw 1.5");
		ps_elem_title(b, "speed");
		sb_printf(b, "\n");
		return 0;
	}
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") {\n  unset grid\n  plot");
	for (k = 0, first = 1; k < 4; k++)
		if (seen[k]) {
			sb_printf(b, "%s $profile using 1:($3 == %d ? $2 : NaN) with lines",
			    first ? "" : ",", k);
			ps_elem_title(b, segment_words[k]);
			first = 0;
		}
	/* lc variable picks line type 1, 2, ... by segment; the NaN lines are the key. */
	sb_printf(b, "\n} else {\n  plot $profile using 1:2:($3 + 1) with lines lw 1.5 "
	    "lc variable notitle");
	for (k = 0; k < 4; k++)
		if (seen[k]) {
			sb_printf(b, ", NaN with lines lw 3 lt %d", k + 1);
			ps_elem_title(b, segment_words[k]);
		}
	sb_printf(b, "\n}\n");
	return 0;
}

/* The shade of a probability on the text terminal: ' ' for 0, then . : - = + * # % @. */
static char
shade(double p)
{
	static const char ramp[] = " .:-=+*#%@";
	int k;

	if (!(p > 0))
		return ' ';
	k = 1 + (int)floor(p * 9);
	return ramp[k > 9 ? 9 : k];
}

/* The panel title of matrix k of nm: the segment type for a four-matrix model. */
static char *
tpm_title(const struct ev_run *r, size_t nm, double mk)
{
	if (nm == 4 && mk >= 0 && mk <= 3 && mk == floor(mk))
		return xstrdup(segment_words[(int)mk]);
	if (nm == 1 && r->title != NULL && *r->title)
		return xstrdup(r->title);
	return xasprintf("matrix %g", mk);
}

#define TPM_TEXT_MAX 12	/* states per matrix that a character heat map can show */

/*
 * The text terminal cannot draw an image: the matrices as character heat maps, two
 * side by side (40 columns each), rows "from", columns "to", with the shade scale.
 */
static void
tpm_text(struct ev_strbuf *b, const struct ev_run *r, const double *mats, size_t nm,
    double *const *grid, const size_t *dim, const double *lo)
{
	size_t k, a, c;

	for (k = 0; k < nm; k += 2) {
		size_t pair = k + 1 < nm ? 2 : 1, q;
		struct ev_strbuf line = { 0 };

		for (q = 0; q < pair; q++) {
			char *tt = tpm_title(r, nm, mats[k + q]);

			sb_printf(&line, "%-40.40s", tt);
			free(tt);
		}
		sb_printf(b, "print ");
		ps_quote(b, line.s);
		line.n = 0;
		for (q = 0; q < pair; q++) {
			sb_printf(&line, "%-9s", "from\\to");
			for (c = 0; c < dim[k + q] && c < TPM_TEXT_MAX; c++)
				sb_printf(&line, "%3.0f", lo[k + q] + (double)c);
			sb_printf(&line, "%*s", (int)(31 - 3 * (c < TPM_TEXT_MAX ? c : TPM_TEXT_MAX)), "");
		}
		sb_printf(b, "\nprint ");
		ps_quote(b, line.s);
		sb_printf(b, "\n");
		for (a = 0; a < TPM_TEXT_MAX; a++) {
			int any = 0;

			line.n = 0;
			line.s[0] = '\0';
			for (q = 0; q < pair; q++) {
				size_t n = dim[k + q];

				if (a >= n || n > TPM_TEXT_MAX) {
					sb_printf(&line, "%40s", "");
					continue;
				}
				any = 1;
				sb_printf(&line, "%7.0f |", lo[k + q] + (double)a);
				for (c = 0; c < n; c++) {
					char ch = shade(grid[k + q][a * n + c]);

					sb_printf(&line, " %c%c", ch, ch);
				}
				sb_printf(&line, "%*s", (int)(31 - 3 * n), "");
			}
			if (!any)
				break;
			while (line.n > 0 && line.s[line.n - 1] == ' ')
				line.s[--line.n] = '\0';
			sb_printf(b, "print ");
			ps_quote(b, line.s);
			sb_printf(b, "\n");
		}
		for (q = 0; q < pair; q++)
			if (dim[k + q] > TPM_TEXT_MAX)
				sb_printf(b, "print '(%s: %zu states, too many for text; plot to a "
				    "file)'\n", q ? "right" : "left", dim[k + q]);
		sb_printf(b, "print ''\n");
		sb_free(&line);
	}
	sb_printf(b, "print 'probability: \" \" 0, \".\" up to 0.11, \":\" 0.22, \"-\" 0.33, "
	    "\"=\" 0.44, \"+\" 0.56, \"*\" 0.67, \"#\" 0.78, \"%%\" 0.89, \"@\" 1'\n");
}

/*
 * Transition matrix heat maps from the long format (matrix, from, to, p): each
 * matrix is written as a dense grid (missing cells are 0) and drawn with image,
 * all of them in one multiplot, the first state at the top as the matrix is
 * printed. A four-matrix model's panels are named by segment type (city, highway).
 */
int
ps_rec_tpm(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *m, *fr, *to, *p;
	double mats[16], lo[16], *grid[16];
	size_t nm = 0, i, k, rows, cols, dim[16];
	char *title;
	const char *unit;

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
		double hi = -INFINITY;
		size_t n, a, c;

		lo[k] = INFINITY;
		for (i = 0; i < m->n; i++)
			if (m->v[i] == mats[k]) {
				lo[k] = fmin(lo[k], fmin(fr->v[i], to->v[i]));
				hi = fmax(hi, fmax(fr->v[i], to->v[i]));
			}
		if (!(hi - lo[k] < 2000)) {
			while (k-- > 0)
				free(grid[k]);
			return ev_err_set(err, "matrix %g of run \"%s\" spans more than 2000 states",
			    mats[nm > 0 ? nm - 1 : 0], r->name);
		}
		n = dim[k] = (size_t)(hi - lo[k]) + 1;
		grid[k] = xcalloc(n * n, sizeof *grid[k]);
		for (i = 0; i < m->n; i++)
			if (m->v[i] == mats[k] && isfinite(p->v[i])) {
				a = (size_t)(fr->v[i] - lo[k]);
				c = (size_t)(to->v[i] - lo[k]);
				grid[k][a * n + c] = p->v[i];
			}
		sb_printf(b, "$tpm%zu << EOD\n", k);
		for (a = 0; a < n; a++) {
			for (c = 0; c < n; c++) {
				sb_printf(b, "%.17g %.17g ", lo[k] + (double)c, lo[k] + (double)a);
				ps_put_num(b, grid[k][a * n + c]);
				sb_append(b, "\n", 1);
			}
			sb_append(b, "\n", 1);
		}
		sb_append(b, "EOD\n", 4);
	}
	title = ps_title(r, "Transition probabilities", context);
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") {\nset print \"-\"\nprint ");
	ps_quote(b, title);
	sb_printf(b, "\nprint ''\n");
	tpm_text(b, r, mats, nm, grid, dim, lo);
	sb_printf(b, "} else {\n");
	ps_layout(nm, &rows, &cols);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	sb_printf(b, "\nset palette defined (0 \"white\", 0.3 \"#6baed6\", 1 \"#08306b\")\n"
	    "set cbrange [0:1]\nset cblabel 'transition probability'\nset size ratio -1\n"
	    "unset key\nunset grid\nset xtics 1 out\nset ytics 1 out\n");
	unit = fr->unit != NULL && *fr->unit ? fr->unit : "state";
	{
		char *lx = xasprintf("to %s", unit), *ly = xasprintf("from %s", unit);

		ps_cmd_str(b, "set xlabel", lx);
		ps_cmd_str(b, "set ylabel", ly);
		free(lx);
		free(ly);
	}
	for (k = 0; k < nm; k++) {
		char *tt = tpm_title(r, nm, mats[k]);

		ps_cmd_str(b, "set title", tt);
		free(tt);
		sb_printf(b, "set xrange [%.17g:%.17g]\nset yrange [%.17g:%.17g]\n",
		    lo[k] - 0.5, lo[k] + (double)dim[k] - 0.5, lo[k] + (double)dim[k] - 0.5,
		    lo[k] - 0.5);
		sb_printf(b, "plot $tpm%zu using 1:2:3 with image\n", k);
		free(grid[k]);
	}
	sb_printf(b, "unset multiplot\n}\n");
	return 0;
}
