/*
 * The DTE estimators over a discharge: the conventional ones of thesis Sec. 7.4 and
 * the regression of Ch. 8, and the consumption history they read.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dte-internal.h"
#include "xalloc.h"


/* ---------------------------------------------------------------- history */

void
dte_hist_free(struct dte_hist *h)
{
	free(h->e);
	free(h->t);
	free(h->idle);
	free(h->tint);
	memset(h, 0, sizeof *h);
}

void
dte_hist_alloc(struct dte_hist *h, int n, double dx)
{
	h->n = n;
	h->dx = dx;
	h->e = xcalloc((size_t)n, sizeof *h->e);
	h->t = xcalloc((size_t)n, sizeof *h->t);
	h->idle = xcalloc((size_t)n, sizeof *h->idle);
	h->tint = xcalloc((size_t)n, sizeof *h->tint);
}

int
dte_hist_build(struct dte_hist *h, const struct dte_trace *const *tr, int ntr,
    double len, double dx, struct ev_err *err)
{
	double total = 0, start, X = 0, E = 0, T = 0, I = 0, TI = 0, base[4] = { 0 };
	int i, n, row = 0;

	for (i = 0; i < ntr; i++)
		total += tr[i]->x[tr[i]->n - 1];
	if (total < len)
		return ev_err_set(err, "history: %.1f km driven, %.1f km needed",
		    total / 1e3, len / 1e3);
	n = (int)lround(len / dx) + 1;
	if (n < 2)
		n = 2;
	dx = len / (n - 1);
	dte_hist_alloc(h, n, dx);
	start = total - len;
	/* Walk the concatenated steps; interpolate the sums at start + row dx. */
	for (i = 0; i < ntr && row < n; i++) {
		const struct dte_trace *r = tr[i];
		size_t k;

		for (k = 1; k < r->n && row < n; k++) {
			double dX = r->x[k] - r->x[k - 1], dE = r->eb[k - 1] - r->eb[k];
			double dT = r->t[k] - r->t[k - 1], dI = r->idle[k] - r->idle[k - 1];
			double dTI = r->tint[k] - r->tint[k - 1];

			while (row < n && start + row * dx <= X + dX + 1e-9) {
				double s = start + row * dx, f = dX > 0 ? (s - X) / dX : 1;

				if (f < 0)
					f = 0;
				if (f > 1)
					f = 1;
				h->e[row] = E + f * dE;
				h->t[row] = T + f * dT;
				h->idle[row] = I + f * dI;
				h->tint[row] = TI + f * dTI;
				if (row == 0) {
					base[0] = h->e[0];
					base[1] = h->t[0];
					base[2] = h->idle[0];
					base[3] = h->tint[0];
				}
				h->e[row] -= base[0];
				h->t[row] -= base[1];
				h->idle[row] -= base[2];
				h->tint[row] -= base[3];
				row++;
			}
			X += dX;
			E += dE;
			T += dT;
			I += dI;
			TI += dTI;
		}
	}
	for (; row < n; row++) {	/* rounding at the very end */
		h->e[row] = E - base[0];
		h->t[row] = T - base[1];
		h->idle[row] = I - base[2];
		h->tint[row] = TI - base[3];
	}
	return 0;
}

/* ------------------------------------------------------------- estimators */

/* The sums of the past driving from the start of the history to s (m). */
static void
hist_at(const struct dte_hist *h, double s, struct dte_cum *c)
{
	double q = s / h->dx, f;
	int k;

	if (q <= 0) {
		c->e = c->t = c->idle = c->tint = 0;
		return;
	}
	k = (int)q;
	if (k >= h->n - 1) {
		k = h->n - 1;
		c->e = h->e[k];
		c->t = h->t[k];
		c->idle = h->idle[k];
		c->tint = h->tint[k];
		return;
	}
	f = q - k;
	c->e = h->e[k] + f * (h->e[k + 1] - h->e[k]);
	c->t = h->t[k] + f * (h->t[k + 1] - h->t[k]);
	c->idle = h->idle[k] + f * (h->idle[k + 1] - h->idle[k]);
	c->tint = h->tint[k] + f * (h->tint[k + 1] - h->tint[k]);
}

/*
 * The first j >= k with !(x[j] < s), else n: what a scan one by one finds. With x
 * sorted (non-decreasing; a NaN only in a tail, as a running sum), the j with x[j] < s
 * are a prefix: skip 8 at a time while x[k + 8] < s, then halve the last 8 without
 * branches, whose ends the processor could not predict.
 */
static inline size_t
first_not_below(const double *x, size_t n, size_t k, double s, int sorted)
{
	if (sorted) {
		while (k + 8 < n && x[k + 8] < s)
			k += 8;
		if (k + 8 < n) {	/* x[k + 8] >= s: the answer is in k .. k + 8 */
			k += (size_t)(x[k + 4] < s) * 4;
			k += (size_t)(x[k + 2] < s) * 2;
			k += (size_t)(x[k + 1] < s);
		}
	}
	while (k < n && x[k] < s)
		k++;
	return k;
}

/* Sums from the start of the history to s metres into the discharge (s may be < 0). */
static void
past_at(struct dte_evalctx *ec, struct dte_window *w, double s, struct dte_cum *c)
{
	const struct dte_trace *tr = ec->tr;
	size_t k;
	double f, dx;

	if (s < 0) {
		hist_at(ec->h, ec->hlen + s, c);
		return;
	}
	/* The last k >= cur with x[cur + 1 .. k] all < s, as a scan one by one. */
	k = first_not_below(tr->x, tr->n, w->cur + 1, s, tr->x_sorted) - 1;
	w->cur = k;
	/* The next point's window starts about eval_dx further: fetch its rows early. */
	if (k + 24 < tr->n) {
		__builtin_prefetch(tr->eb + k + 24);
		__builtin_prefetch(tr->t + k + 24);
		__builtin_prefetch(tr->idle + k + 24);
		__builtin_prefetch(tr->tint + k + 24);
	}
	if (k + 1 >= tr->n) {
		f = 0;
	} else {
		dx = tr->x[k + 1] - tr->x[k];
		f = dx > 0 ? (s - tr->x[k]) / dx : 1;
		if (f < 0)
			f = 0;
	}
	if (k + 1 >= tr->n) {
		c->e = tr->e0 - tr->eb[k];
		c->t = tr->t[k];
		c->idle = tr->idle[k];
		c->tint = tr->tint[k];
	} else {
		c->e = tr->e0 - (tr->eb[k] + f * (tr->eb[k + 1] - tr->eb[k]));
		c->t = tr->t[k] + f * (tr->t[k + 1] - tr->t[k]);
		c->idle = tr->idle[k] + f * (tr->idle[k + 1] - tr->idle[k]);
		c->tint = tr->tint[k] + f * (tr->tint[k + 1] - tr->tint[k]);
	}
	c->e += ec->htot.e;
	c->t += ec->htot.t;
	c->idle += ec->htot.idle;
	c->tint += ec->htot.tint;
}

/* The sums over the window [x_k - len, x_k] ending at trace point k. */
static void
window_sums(struct dte_evalctx *ec, struct dte_window *w, size_t k, struct dte_cum *out)
{
	const struct dte_trace *tr = ec->tr;
	struct dte_cum a;

	past_at(ec, w, tr->x[k] - w->len, &a);
	out->e = ec->htot.e + tr->e0 - tr->eb[k] - a.e;
	out->t = ec->htot.t + tr->t[k] - a.t;
	out->idle = ec->htot.idle + tr->idle[k] - a.idle;
	out->tint = ec->htot.tint + tr->tint[k] - a.tint;
}

void
dte_evalctx_init(struct dte_evalctx *ec, const struct dte_hist *h, const struct dte_trace *tr,
    double wlong, double wshort)
{
	memset(ec, 0, sizeof *ec);
	ec->h = h;
	ec->tr = tr;
	ec->hlen = h->dx * (h->n - 1);
	hist_at(h, ec->hlen, &ec->htot);
	ec->w1.len = 1000;
	ec->wl.len = wlong;
	ec->ws.len = wshort;
}

void
dte_eval_point(struct dte_evalctx *ec, size_t k, struct dte_point *pt)
{
	const struct dte_trace *tr = ec->tr;
	size_t f = tr->n - 1;
	struct dte_cum wl, w1, ws;
	double ft;

	window_sums(ec, &ec->wl, k, &wl);
	window_sums(ec, &ec->w1, k, &w1);
	window_sums(ec, &ec->ws, k, &ws);
	pt->plong = wl.e / ec->wl.len;
	pt->p1 = w1.e / ec->w1.len;
	pt->pshort = ws.e / ec->ws.len;
	pt->tp = wl.t > 0 ? wl.tint / wl.t : tr->temp;
	pt->idlep = wl.t > 0 ? 100 * wl.idle / wl.t : 0;
	pt->vp = wl.t > 0 ? ec->wl.len / wl.t : 0;
	ft = tr->t[f] - tr->t[k];
	if (ft > 0) {
		pt->tf = (tr->tint[f] - tr->tint[k]) / ft;
		pt->idlef = 100 * (tr->idle[f] - tr->idle[k]) / ft;
		pt->vf = (tr->x[f] - tr->x[k]) / ft;
	} else {
		pt->tf = tr->temp;
		pt->idlef = pt->idlep;
		pt->vf = pt->vp;
	}
}

/* Eqs. 8.16-8.18 from the past and the (estimated) future. */
void
dte_xvars_of(const struct dte_point *pt, double t_ref, const double *noise, struct dte_xvars *xv)
{
	double tf = pt->tf, idlef = pt->idlef, vf = pt->vf;

	if (noise) {
		tf += noise[0];
		idlef = ev_fmin(100, ev_fmax(0, idlef + noise[1]));
		vf = ev_fmax(0, vf + noise[2]);
	}
	xv->dT = fabs(tf - t_ref) - fabs(pt->tp - t_ref);
	xv->didle = idlef - pt->idlep;
	xv->dv = (vf - pt->vp) * 3.6;
}

static double
yhat_of(const struct dte_model *m, const struct dte_xvars *xv, double *x4)
{
	double x[DTE_NX] = { 1, xv->dT, xv->didle, xv->dv }, y = 0;
	int j;

	for (j = 0; j < DTE_NX; j++) {
		y += m->fit.beta[j] * x[j];
		if (x4)
			x4[j] = x[j];
	}
	return y;
}

#define YHAT_MIN DTE_YHAT_MIN
#define P_MIN DTE_P_MIN

void
dte_opts_init(struct dte_opts *o, const struct ev_params *p)
{
	memset(o, 0, sizeof *o);
	o->window = par(p, P_DTE_LONG_WINDOW);
	o->short_window = par(p, P_DTE_SHORT_WINDOW);
	o->t_ref = par(p, P_DTE_T_REF);
	o->eval_dx = par(p, P_DTE_EVAL_DX);
	o->noise_temp = par(p, P_DTE_NOISE_TEMP);
	o->noise_idle = par(p, P_DTE_NOISE_IDLE) * 100;
	o->noise_speed = par(p, P_DTE_NOISE_SPEED);
	o->strand = par(p, P_DTE_STRAND);
	o->temp_lo = par(p, P_DTE_TEMP_LO);
	o->temp_hi = par(p, P_DTE_TEMP_HI);
	o->hist_temp = par(p, P_DTE_HIST_TEMP);
	o->train_lo = par(p, P_DTE_TRAIN_LO);
	o->train_hi = par(p, P_DTE_TRAIN_HI);
	o->train_n = (int)par(p, P_DTE_TRAIN_N);
	o->train_soc_min = par(p, P_DTE_TRAIN_SOC_MIN) * 100;
	o->threads = (int)par(p, P_THREADS);
	o->series_cap = (size_t)par(p, P_DTE_SERIES_CAP);
}

#define EVAL_BLOCK 32	/* evaluation points per block */

int
dte_evaluate(const struct dte_model *m, const struct dte_opts *o,
    const struct dte_trace *tr, const double *noise, struct dte_rec *rec,
    struct ev_run *run, struct ev_err *err)
{
	const char *const *en = dte_est_name;
	struct ev_series *s_x = NULL, *s_true = NULL, *s_est[DTE_NEST], *s_err[DTE_NEST];
	struct ev_series *s_lo80 = NULL, *s_hi80 = NULL, *s_lo95 = NULL, *s_hi95 = NULL;
	enum { NREC = 9 };
	static const char *const rec_name[NREC] = { "t", "v", "soc", "e_b", "p_b", "p_aux",
	    "temp", "mode", "segment" };
	static const char *const rec_unit[NREC] = { "s", "km/h", "%", "kWh", "kW", "kW",
	    "degC", "1", "1" };
	struct ev_series *s_rec[NREC];
	struct ev_series *s_conf = NULL, *s_alo = NULL, *s_ahi = NULL;
	struct dte_evalctx ec;
	struct dte_fixed fx;
	double xf = tr->x[tr->n - 1], next = 0, last_est[DTE_NEST], last_x = 0;
	double next_km = 1;	/* floor(last_x / 1000) + 1, kept with last_x */
	size_t k;
	int j;

	if (!m->trained)
		return ev_err_set(err, "no trained model (dte train)");
	if (m->hist.n < 2 || m->hist.dx * (m->hist.n - 1) < m->window - 1e-6)
		return ev_err_set(err, "the model's history is shorter than its window");
	if (o->short_window > m->window)
		return ev_err_set(err, "dte.short_window (%g km) is longer than the model's "
		    "long-term window (%g km)", o->short_window / 1e3, m->window / 1e3);
	memset(rec, 0, sizeof *rec);
	rec->temp = tr->temp;
	rec->x_f = xf;
	rec->infeasible = tr->infeasible;
	dte_evalctx_init(&ec, &m->hist, tr, m->window, o->short_window);
	dte_fixed_init(&fx, m);
	if (run) {
		char name[64];

		run_series(run, "x", "km");
		run_series(run, "dte_true", "km");
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "dte_%s", en[j]);
			run_series(run, name, "km");
		}
		run_series(run, "dte_regr_lo80", "km");
		run_series(run, "dte_regr_hi80", "km");
		run_series(run, "dte_regr_lo95", "km");
		run_series(run, "dte_regr_hi95", "km");
		run_series(run, "dte_adapt_lo80", "km");
		run_series(run, "dte_adapt_hi80", "km");
		run_series(run, "adapt_conf", "%");
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "err_%s", en[j]);
			run_series(run, name, "km");
		}
		if (tr->record)
			for (j = 0; j < NREC; j++)
				run_series(run, rec_name[j], rec_unit[j]);
		/* Creating series may move the array: take the pointers afterwards. */
		s_x = run_series_find(run, "x");
		s_true = run_series_find(run, "dte_true");
		s_lo80 = run_series_find(run, "dte_regr_lo80");
		s_hi80 = run_series_find(run, "dte_regr_hi80");
		s_lo95 = run_series_find(run, "dte_regr_lo95");
		s_hi95 = run_series_find(run, "dte_regr_hi95");
		s_alo = run_series_find(run, "dte_adapt_lo80");
		s_ahi = run_series_find(run, "dte_adapt_hi80");
		s_conf = run_series_find(run, "adapt_conf");
		for (j = 0; tr->record && j < NREC; j++)
			s_rec[j] = run_series_find(run, rec_name[j]);
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "dte_%s", en[j]);
			s_est[j] = run_series_find(run, name);
			snprintf(name, sizeof name, "err_%s", en[j]);
			s_err[j] = run_series_find(run, name);
		}
	}
	/*
	 * The points in blocks of EVAL_BLOCK: first the indices, then each stage for the
	 * whole block (window sums, explanatory variables, every estimator), then the
	 * bookkeeping point by point in order. Each point's values are the same
	 * operations as one point at a time and the sums run in the same order; the
	 * stages' loops only let the processor overlap independent points (their
	 * divisions and unpredictable scan ends) instead of waiting on one at a time.
	 */
	k = 0;
	for (int first = 1, end = 0; !end;) {
		size_t kk[EVAL_BLOCK];
		struct dte_point pts[EVAL_BLOCK];
		struct dte_view views[EVAL_BLOCK];
		double ys[EVAL_BLOCK];
		double P[EVAL_BLOCK][DTE_NEST], PLO[EVAL_BLOCK][DTE_NEST];
		double PHI[EVAL_BLOCK][DTE_NEST], CONF[EVAL_BLOCK][DTE_NEST];
		int nb = 0, i;

		while (nb < EVAL_BLOCK) {
			double x;

			/* The next point eval_dx on: skip the samples before it in one tight loop. */
			if (!first) {
				if (++k >= tr->n) {
					end = 1;
					break;
				}
				k = first_not_below(tr->x, tr->n, k, next, tr->x_sorted);
				if (k == tr->n) {
					end = 1;
					break;
				}
			}
			first = 0;
			x = tr->x[k];
			if (x >= xf) {
				end = 1;
				break;
			}
			while (next <= x)
				next += o->eval_dx;
			kk[nb++] = k;
			/* Its rows are read a block later (window sums): fetch them now. */
			__builtin_prefetch(tr->eb + k);
			__builtin_prefetch(tr->t + k);
			__builtin_prefetch(tr->idle + k);
			__builtin_prefetch(tr->tint + k);
		}
		for (i = 0; i < nb; i++)
			dte_eval_point(&ec, kk[i], &pts[i]);
		for (i = 0; i < nb; i++) {
			struct dte_view *vw = &views[i];
			double x4[DTE_NX], e = tr->eb[kk[i]];

			dte_xvars_of(&pts[i], m->t_ref, noise, &vw->xv);
			vw->e = e;
			vw->e0 = tr->e0;
			vw->x = tr->x[kk[i]];
			vw->soc = 100 * e / tr->e0;
			vw->p1 = pts[i].p1;
			vw->plong = pts[i].plong;
			vw->pshort = pts[i].pshort;
			vw->m = m;
			vw->fx = &fx;
			/*
			 * Eq. 8.6 as the regression estimator computed it: 0 + beta0 in
			 * yhat_of can only differ from beta0 in the sign of a zero, which
			 * the floor YHAT_MIN > 0 removes.
			 */
			ys[i] = vw->y_ols = ev_fmax(YHAT_MIN, yhat_of(m, &vw->xv, x4));
			vw->h_ols = ols_leverage(&m->fit, x4);
			vw->sq_ols = sqrt(1 + vw->h_ols);
		}
		/* Every estimator of the table (dte-estimators.def) at these points. */
		for (i = 0; i < nb; i++)
			dte_estimate_all(&views[i], P[i], PLO[i], PHI[i], CONF[i]);
		for (i = 0; i < nb; i++) {
			const struct dte_point *ptp = &pts[i];
			const double *p = P[i], *plo = PLO[i], *phi = PHI[i], *conf = CONF[i];
			struct dte_xvars xv_true;
			double e = views[i].e, x = views[i].x, soc = views[i].soc, y = ys[i];
			double truth, sb, d80, d95, lo80, hi80, lo95, hi95, w, sq;
			int third, km_mark, bin;

			k = kk[i];
			truth = xf - x;						/* eq. 7.3 */
			third = (int)(3 * x / xf);
			if (third > 2)
				third = 2;
			rec->n_third[third]++;
			/* The first point of each new km: where the jitter compares the estimates. */
			/* floor(q) > L for an integer L is q >= L + 1 (and false for a NaN q). */
			km_mark = k > 0 && x / 1000 >= next_km;
			/* Prediction interval of y from the residual spread at this SOC. */
			bin = dte_soc_bin(soc);
			sb = m->n_bin[bin] > 0 ? m->s_bin[bin] : m->fit.rmse;
			sq = views[i].sq_ols;	/* sqrt(1 + h_ols) */
			d80 = m->t80 * sb * sq;
			d95 = m->t95 * sb * sq;
			lo80 = e / ((y + d80) * ptp->plong);
			hi80 = e / (ev_fmax(YHAT_MIN, y - d80) * ptp->plong);
			lo95 = e / ((y + d95) * ptp->plong);
			hi95 = e / (ev_fmax(YHAT_MIN, y - d95) * ptp->plong);
			w = ev_fmin(o->eval_dx, xf - x);
			if (k == 0) {
				dte_xvars_of(ptp, m->t_ref, NULL, &xv_true);
				rec->xv = xv_true;
				rec->yhat0 = y;
				rec->conf0 = conf[DTE_ADAPT];
				for (j = 0; j < DTE_NEST; j++)
					rec->worst_end[j] = -INFINITY;
				rec->in80 = lo80 <= truth && truth <= hi80;
				rec->in95 = lo95 <= truth && truth <= hi95;
			}
			if (lo80 <= truth && truth <= hi80)
				rec->in80_dist += w;
			if (lo95 <= truth && truth <= hi95)
				rec->in95_dist += w;
			for (j = 0; j < DTE_NEST; j++) {
				double est = e / ev_fmax(P_MIN, p[j]), er = est - truth;	/* 7.19, 7.9 */
				int band = isfinite(plo[j]) & isfinite(phi[j]), in_band = 0;

				if (band) {
					double blo = e / ev_fmax(P_MIN, phi[j]), bhi = e / ev_fmax(P_MIN, plo[j]);

					in_band = blo <= truth && truth <= bhi;
				}
				if (!(p[j] > P_MIN))
					rec->n_floor[j]++;
				if (k == 0) {
					rec->keyon[j] = er;
					rec->cov80[j] = band ? in_band : -1;
				} else if (km_mark) {
					/* From km to km the estimate should fall by the distance driven. */
					rec->jitter[j] += fabs(est - last_est[j] + (x - last_x));
				}
				if (k == 0 || km_mark)
					last_est[j] = est;
				if (in_band)
					rec->cov80_dist[j] += w;
				rec->abs_err[j][third] += fabs(er);
				if (truth <= DTE_END_WINDOW && er > rec->worst_end[j])
					rec->worst_end[j] = er;
				if (er > o->strand) {
					rec->strand[j] = 1;
					rec->strand_dist[j] += w;
				}
				if (er > 0) {						/* 9.1 */
					rec->over[j][third] += er;
					rec->n_over[j][third]++;
				} else if (er < 0) {					/* 9.2 */
					rec->under[j][third] += er;
					rec->n_under[j][third]++;
				}
				if (run) {
					series_push(s_est[j], est / 1e3);
					series_push(s_err[j], er / 1e3);
				}
			}
			if (km_mark) {
				rec->jitter_dx += x - last_x;
				last_x = x;
				next_km = floor(last_x / 1000) + 1;
			}
			if (run) {
				series_push(s_x, x / 1e3);
				series_push(s_conf, 100 * conf[DTE_ADAPT]);
				series_push(s_alo, isfinite(phi[DTE_ADAPT]) ? e / phi[DTE_ADAPT] / 1e3 : NAN);
				series_push(s_ahi, isfinite(plo[DTE_ADAPT]) ? e / plo[DTE_ADAPT] / 1e3 : NAN);
				series_push(s_true, truth / 1e3);
				series_push(s_lo80, lo80 / 1e3);
				series_push(s_hi80, hi80 / 1e3);
				series_push(s_lo95, lo95 / 1e3);
				series_push(s_hi95, hi95 / 1e3);
			}
			if (run && tr->record) {
				series_push(s_rec[0], tr->t[k]);
				series_push(s_rec[1], tr->v_s[k] * 3.6);
				series_push(s_rec[2], soc);
				series_push(s_rec[3], e / 3.6e6);
				series_push(s_rec[4], tr->pb_s[k] / 1e3);
				series_push(s_rec[5], tr->paux_s[k] / 1e3);
				series_push(s_rec[6], tr->temp);
				series_push(s_rec[7], tr->mode_s[k]);
				series_push(s_rec[8], tr->seg_s[k]);
			}
		}
	}
	return 0;
}

double
dte_err_frac(double e_pf)
{
	return -(e_pf / (e_pf + 1));	/* eq. 7.15 */
}

uint64_t
dte_opts_hash(uint64_t h, const struct dte_opts *o)
{
	/* What dte_actual and dte_evaluate read (the rest is training's). */
	h = ev_hash_double(h, o->short_window);
	h = ev_hash_double(h, o->eval_dx);
	h = ev_hash_double(h, o->noise_temp);
	h = ev_hash_double(h, o->noise_idle);
	h = ev_hash_double(h, o->noise_speed);
	h = ev_hash_double(h, o->strand);
	h = ev_hash_double(h, o->temp_lo);
	return ev_hash_double(h, o->temp_hi);
}
