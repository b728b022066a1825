/* Recipes of the DTE runs: estimators vs distance, key-on errors, eq. 7.15. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plotscript.h"
#include "plotscript-internal.h"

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
int
ps_rec_dte(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series **c, *lo, *hi;
	size_t i, n = 0;
	int col_lo = 0, col_hi = 0, k;

	c = xcalloc(r->nse + 2, sizeof *c);
	if (!(c[n++] = ps_need(r, "x", err)) || !(c[n++] = ps_need(r, "dte_true", err))) {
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
		if (ps_same_length(r, c[0], c[i], err)) {
			free(c);
			return -1;
		}
	ps_datablock(b, "dte", c, n);
	ps_preamble(b);
	ps_set_title(b, r, "Distance to empty", context);
	ps_set_label(b, "x", c[0]);
	ps_label_unit(b, "y", "distance to empty", c[1]->unit);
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
		ps_elem_title(b, "regression 80 % band");
		sb_printf(b, ", \\\n");
	}
	sb_printf(b, " $dte using 1:2 with lines lw 3 lc \"black\"");
	ps_elem_title(b, "true DTE");
	for (k = 2; k < (int)n - (col_lo ? 2 : 0); k++) {
		const char *w = ps_words(c[k]->name);

		sb_printf(b, ", \\\n $dte using 1:%d with lines lw 2", k + 1);
		ps_elem_title(b, w != NULL ? w : c[k]->name + 4);
	}
	sb_printf(b, "\n");
	free(c);
	return 0;
}

int
ps_rec_keyon(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *a, *g;
	double *centre, *ca, *cb, w;
	int nb, i;

	if (!(a = ps_need(r, "keyon_err_blend", err)) || !(g = ps_need(r, "keyon_err_regr", err)))
		return -1;
	nb = ps_histogram(a, g, 0, &centre, &ca, &cb);
	if (nb < 0)
		return ev_err_set(err, "run \"%s\": key-on errors have no finite values", r->name);
	sb_printf(b, "$keyon << EOD\n");
	for (i = 0; i < nb; i++) {
		ps_put_num(b, centre[i]);
		sb_printf(b, " %.17g %.17g\n", ca[i], cb[i]);
	}
	sb_printf(b, "EOD\n");
	w = nb > 1 ? centre[1] - centre[0] : 1;
	ps_preamble(b);
	ps_set_title(b, r, "Key-on DTE error", context);
	ps_label_unit(b, "x", "key-on error", a->unit);
	ps_ylabels(b, "discharges", NULL);
	sb_printf(b, "set yrange [0:*]\nset boxwidth %.17g absolute\n"
	    "set style fill transparent solid 0.5 noborder\n", w);
	sb_printf(b, "plot $keyon using 1:2 with boxes");
	ps_elem_title(b, "blended");
	sb_printf(b, ", $keyon using 1:3 with boxes");
	ps_elem_title(b, "regression");
	sb_printf(b, "\n");
	free(centre);
	free(ca);
	free(cb);
	return 0;
}

/* DTE error against the error in the future average power, eq. 7.15 (Fig. 7.2). */
int
ps_rec_errcurve(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[2];

	if (!(c[0] = ps_need(r, "e_pf", err)) || !(c[1] = ps_need(r, "e_dte", err)) ||
	    ps_same_length(r, c[0], c[1], err))
		return -1;
	ps_datablock(b, "errcurve", c, 2);
	ps_preamble(b);
	ps_set_title(b, r, "DTE error from power error (eq. 7.15)", context);
	ps_set_label(b, "x", c[0]);
	ps_set_label(b, "y", c[1]);
	sb_printf(b, "unset key\nplot $errcurve using 1:2 with lines lw 2\n");
	return 0;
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
