/*
 * The DTE estimators of dte-estimators.def: each estimates the future consumption
 * p_f from what is known at one point of a discharge (struct dte_view).
 */
#include <math.h>

#include "dte-internal.h"

/* The factor y of eq. 8.6 for explanatory variables xv and coefficients beta. */
static double
factor(const double *beta, const struct dte_xvars *xv, double *x4)
{
	x4[0] = 1;
	x4[1] = xv->dT;
	x4[2] = xv->didle;
	x4[3] = xv->dv;
	return beta[0] + beta[1] * x4[1] + beta[2] * x4[2] + beta[3] * x4[3];
}

static double
no_band(double *lo80, double *hi80, double *conf)
{
	*lo80 = *hi80 = *conf = NAN;
	return 0;
}

static double
dte_est_1km(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	no_band(lo80, hi80, conf);
	return v->p1;						/* eq. 7.20 */
}

static double
dte_est_running(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	no_band(lo80, hi80, conf);
	/* eq. 7.21; the first km falls back to the 1 km average */
	return v->x >= 1000 ? (v->e0 - v->e) / v->x : v->p1;
}

static double
dte_est_long(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	no_band(lo80, hi80, conf);
	return v->plong;
}

static double
dte_est_blend(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	double b = 1 - v->soc / 100;				/* eq. 7.23 */

	no_band(lo80, hi80, conf);
	return v->plong - b * (v->plong - v->pshort);		/* eq. 7.22 */
}

static double
dte_est_regr(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	const struct dte_model *m = v->m;
	double y = v->y_ols, sb, d80;	/* eq. 8.6 with the fit's beta, computed once */
	int bin = dte_soc_bin(v->soc);

	/* The 80 % prediction interval of y from the residual spread at this SOC. */
	sb = m->n_bin[bin] > 0 ? m->s_bin[bin] : m->fit.rmse;
	d80 = m->t80 * sb * v->sq_ols;	/* sqrt(1 + leverage of x), computed once */
	*lo80 = ev_fmax(DTE_YHAT_MIN, y - d80) * v->plong;
	*hi80 = (y + d80) * v->plong;
	*conf = NAN;
	return y * v->plong;					/* eq. 8.1 */
}

/* The recursive regression; before it has an estimate, the long-term average (y = 1). */
static double
dte_est_adapt(const struct dte_view *v, double *lo80, double *hi80, double *conf)
{
	const struct dte_fixed *fx = v->fx;
	double x4[DTE_NX], y, d80;

	*conf = fx->adapt_conf;
	if (!fx->adapt_ok) {
		*lo80 = *hi80 = NAN;
		if (!isfinite(*conf))
			*conf = 0;
		return v->plong;
	}
	y = ev_fmax(DTE_YHAT_MIN, factor(fx->adapt_beta, &v->xv, x4));
	if (isfinite(fx->adapt_s2)) {
		/* 80 %: the normal quantile 1.2816; the effective sample count is large. */
		d80 = 1.2815515655446004 * sqrt(fx->adapt_s2 *
		    (1 + rls_leverage_regular(&v->m->adapt, x4)));
		*lo80 = ev_fmax(DTE_YHAT_MIN, y - d80) * v->plong;
		*hi80 = (y + d80) * v->plong;
	} else
		*lo80 = *hi80 = NAN;
	if (!isfinite(*conf))
		*conf = 0;
	return y * v->plong;
}

void
dte_fixed_init(struct dte_fixed *fx, const struct dte_model *m)
{
	const struct rls *r = &m->adapt;

	fx->adapt_conf = r->p == DTE_NX ? rls_confidence(r) : NAN;
	fx->adapt_ok = r->p == DTE_NX && rls_beta(r, fx->adapt_beta) == 0;
	fx->adapt_s2 = rls_s2(r);
}

#define DTE_EST(id, name, label, summary, fn) name,
const char *const dte_est_name[DTE_NEST] = {
#include "dte-estimators.def"
};
#undef DTE_EST

#define DTE_EST(id, name, label, summary, fn) { name, label, summary, fn },
const struct dte_estimator dte_estimators[DTE_NEST] = {
#include "dte-estimators.def"
};
#undef DTE_EST

void
dte_estimate_all(const struct dte_view *v, double *p, double *lo80, double *hi80,
    double *conf)
{
#define DTE_EST(id, name, label, summary, fn) \
	p[DTE_##id] = fn(v, &lo80[DTE_##id], &hi80[DTE_##id], &conf[DTE_##id]);
#include "dte-estimators.def"
#undef DTE_EST
}

int
dte_adapt_reset(struct dte_model *m, double lambda, double tol, int from_fit,
    struct ev_err *err)
{
	double mem = lambda < 1 ? 1 / (1 - lambda) : m->fit.n;

	if (!from_fit)
		return rls_init(&m->adapt, DTE_NX, lambda, tol, err);
	if (!m->trained)
		return ev_err_set(err, "no trained model to start the adaptive regression from");
	/* The offline data count as one memory, so they fade like any old sample. */
	return rls_init_fit(&m->adapt, &m->fit, lambda, tol, fmin(mem, m->fit.n), err);
}
