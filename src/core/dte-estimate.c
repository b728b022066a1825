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
	k = w->cur;
	while (k + 1 < tr->n && tr->x[k + 1] < s)
		k++;
	w->cur = k;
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
		idlef = fmin(100, dte_fmax(0, idlef + noise[1]));
		vf = dte_fmax(0, vf + noise[2]);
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

int
dte_soc_bin(double soc)
{
	int b = (int)((100 - soc) / 10);

	return b < 0 ? 0 : b >= DTE_NBINS ? DTE_NBINS - 1 : b;
}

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
	for (k = 0; k < tr->n; k++) {
		struct dte_point pt;
		struct dte_xvars xv, xv_true;
		struct dte_view view;
		double p[DTE_NEST], plo[DTE_NEST], phi[DTE_NEST], conf[DTE_NEST];
		double e, x, soc, y, truth, x4[DTE_NX];
		double h0, sb, d80, d95, lo80, hi80, lo95, hi95, w;
		int third, km_mark;

		/* The next point eval_dx on: skip the samples before it in one tight loop. */
		if (k > 0) {
			while (k < tr->n && tr->x[k] < next)
				k++;
			if (k == tr->n)
				break;
		}
		e = tr->eb[k];
		x = tr->x[k];
		if (x >= xf)
			break;
		while (next <= x)
			next += o->eval_dx;
		dte_eval_point(&ec, k, &pt);
		dte_xvars_of(&pt, m->t_ref, noise, &xv);
		soc = 100 * e / tr->e0;
		view.e = e;
		view.e0 = tr->e0;
		view.x = x;
		view.soc = soc;
		view.p1 = pt.p1;
		view.plong = pt.plong;
		view.pshort = pt.pshort;
		view.xv = xv;
		view.m = m;
		view.fx = &fx;
		y = dte_fmax(YHAT_MIN, yhat_of(m, &xv, x4));		/* eq. 8.6 */
		h0 = ols_leverage(&m->fit, x4);
		view.h_ols = h0;
		/* Every estimator of the table (dte-estimators.def) at this point. */
		for (j = 0; j < DTE_NEST; j++)
			p[j] = dte_estimators[j].p_future(&view, &plo[j], &phi[j], &conf[j]);
		truth = xf - x;						/* eq. 7.3 */
		third = (int)(3 * x / xf);
		if (third > 2)
			third = 2;
		rec->n_third[third]++;
		/* The first point of each new km: where the jitter compares the estimates. */
		km_mark = k > 0 && floor(x / 1000) > floor(last_x / 1000);
		/* Prediction interval of y from the residual spread at this SOC. */
		sb = m->n_bin[dte_soc_bin(soc)] > 0 ? m->s_bin[dte_soc_bin(soc)] : m->fit.rmse;
		d80 = m->t80 * sb * sqrt(1 + h0);
		d95 = m->t95 * sb * sqrt(1 + h0);
		lo80 = e / ((y + d80) * pt.plong);
		hi80 = e / (dte_fmax(YHAT_MIN, y - d80) * pt.plong);
		lo95 = e / ((y + d95) * pt.plong);
		hi95 = e / (dte_fmax(YHAT_MIN, y - d95) * pt.plong);
		w = fmin(o->eval_dx, xf - x);
		if (k == 0) {
			dte_xvars_of(&pt, m->t_ref, NULL, &xv_true);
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
			double est = e / dte_fmax(P_MIN, p[j]), er = est - truth;	/* 7.19, 7.9 */

			double blo = e / dte_fmax(P_MIN, phi[j]), bhi = e / dte_fmax(P_MIN, plo[j]);
			int band = isfinite(plo[j]) && isfinite(phi[j]);

			if (!(p[j] > P_MIN))
				rec->n_floor[j]++;
			if (k == 0) {
				rec->keyon[j] = er;
				rec->cov80[j] = band ? blo <= truth && truth <= bhi : -1;
			} else if (km_mark) {
				/* From km to km the estimate should fall by the distance driven. */
				rec->jitter[j] += fabs(est - last_est[j] + (x - last_x));
			}
			if (k == 0 || km_mark)
				last_est[j] = est;
			if (band && blo <= truth && truth <= bhi)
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
