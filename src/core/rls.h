/*
 * Recursive least squares with a forgetting factor: the regression of
 * thesis Ch. 8 (y = p_f / p_long on 1, dT, dt_idle, dv) learnt sample by sample as a
 * vehicle is driven, so it adapts to this car and this driver.
 *
 * Square-root information form: an upper-triangular R and z with R beta = z, where
 * R'R = sum_i lambda^(n-i) x_i x_i'. Each sample scales R, z by sqrt(lambda) and
 * rotates the row [x' y] in by Givens rotations; what is left of y is the sample's
 * exact contribution to the weighted residual sum of squares. With lambda = 1 this
 * is the Householder QR of the whole data set (the OLS of stats.c) built one row
 * at a time; with lambda < 1 a sample's weight falls by e after 1/(1 - lambda)
 * further samples, the memory of the estimate. No terminal I/O.
 */
#ifndef EV_RLS_H
#define EV_RLS_H

#include "err.h"
#include "stats.h"

#define RLS_MAXP OLS_MAXP

struct rls {
	int p;
	double lambda;		/* forgetting factor, 0 < lambda <= 1 */
	double r[RLS_MAXP][RLS_MAXP], z[RLS_MAXP];
	double sse;		/* weighted residual sum of squares at the current beta */
	double w;		/* sum of the weights lambda^(n-i): the effective sample count */
	long n;			/* samples added (the prior excluded) */
	/* Calibration: weighted share of a-priori predictions within tol of the truth. */
	double tol;		/* relative, e.g. 0.1 */
	double cal_hit, cal_w;
};

/* An empty estimator ("from nothing"): p coefficients, forgetting factor lambda. */
int rls_init(struct rls *r, int p, double lambda, double tol, struct ev_err *err);

/*
 * Starts from an offline fit (its R, beta and SSE) counted as `weight` samples
 * (weight <= f->n; the caller picks e.g. one memory, 1/(1 - lambda)): the prior
 * then fades like any old data. The calibration starts at the share of a normal
 * residual of sd f->rmse within tol, at the same weight.
 */
int rls_init_fit(struct rls *r, const struct ols_fit *f, double lambda, double tol,
    double weight, struct ev_err *err);

/*
 * Adds one sample. cal_weight (>= 0) is the weight of this sample in the
 * calibration figure (the DTE estimator passes the SOC fraction: an error near
 * empty costs little range); the a-priori prediction is checked before the update.
 */
void rls_add(struct rls *r, const double *x, double y, double cal_weight);

/* Coefficients; -1 while R is singular (fewer independent samples than p). */
int rls_beta(const struct rls *r, double *beta);
/* x' beta, or NAN while singular. */
double rls_predict(const struct rls *r, const double *x);
/* Residual variance sse / (w - p); NAN while w <= p. */
double rls_s2(const struct rls *r);
/* Standard errors sqrt(s2 (R'R)^-1_jj); -1 while singular or w <= p. */
int rls_se(const struct rls *r, double *se);
/* x' (R'R)^-1 x (the leverage of a new point); NAN while singular. */
double rls_leverage(const struct rls *r, const double *x);
/* rls_leverage of a fit known not to be singular (rls_beta succeeded on it, unchanged). */
double rls_leverage_regular(const struct rls *r, const double *x);
/* The calibration-confidence figure in [0, 1]; NAN before any weighted sample. */
double rls_confidence(const struct rls *r);

#endif
