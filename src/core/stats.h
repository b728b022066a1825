/*
 * Statistics for the DTE work (thesis Sec. 8.1, 8.5, 9.2): ordinary least squares by
 * Householder QR with its inference table, Student t and F tail probabilities from
 * the regularised incomplete beta function, t-tests, streaming moments and slopes.
 */
#ifndef EV_STATS_H
#define EV_STATS_H

#include <stddef.h>

#include "err.h"

#define OLS_MAXP 8

/* Result of an OLS fit y = X beta + e (eqs. 8.6-8.15, solved by QR, not 8.15). */
struct ols_fit {
	int n, p;
	double beta[OLS_MAXP], se[OLS_MAXP], t[OLS_MAXP], pval[OLS_MAXP];
	double r[OLS_MAXP][OLS_MAXP];	/* upper-triangular R of X = QR */
	double sse, sst, rmse, r2, r2_adj;
	double f_stat, f_p;		/* regression versus the constant model */
	double cond;			/* 1-norm condition number of R (= of X) */
	int df;				/* n - p */
};

/*
 * Fits by Householder QR of the n x p row-major matrix x (first column the
 * intercept, if wanted). Refuses n <= p and a condition number above 1e12
 * (collinear explanatory variables). resid (n, may be NULL) receives y - X beta,
 * lev (n, may be NULL) the leverages h_ii.
 */
int ols_fit(const double *x, const double *y, int n, int p, struct ols_fit *f,
    double *resid, double *lev, struct ev_err *err);
/* x0' (X'X)^-1 x0 by two triangular solves with R. */
double ols_leverage(const struct ols_fit *f, const double *x0);
/* Cook's distances from residuals and leverages; returns their mean. */
double ols_cook(const struct ols_fit *f, const double *resid, const double *lev,
    double *cook);

/* log Gamma(x), x > 0 (Lanczos; thread-safe, unlike lgamma's signgam). */
double st_lgamma(double x);
/* Regularised incomplete beta I_x(a, b) by its continued fraction. */
double st_betainc(double x, double a, double b);
/* Two-sided P(|T| >= |t|) for Student t with df degrees of freedom. */
double st_t_p2(double t, double df);
/* Upper tail P(F >= f) for F(d1, d2). */
double st_f_p(double f, double d1, double d2);
/* Quantile: t such that P(T <= t) = q, 0 < q < 1. */
double st_t_quantile(double q, double df);

/* Streaming mean/variance (Welford); updates in a fixed order are reproducible. */
struct st_moments {
	double n, mean, m2;
};
void st_push(struct st_moments *m, double x);
double st_var(const struct st_moments *m);
double st_sd(const struct st_moments *m);

/* Streaming simple regression y = a + b x (co-moments, Welford style). */
struct st_slope {
	double n, mx, my, sxx, sxy, syy;
};
void st_slope_push(struct st_slope *s, double x, double y);
/* Least-squares slope and its standard error; -1 when undefined (n < 3, sxx = 0). */
int st_slope_get(const struct st_slope *s, double *b, double *se);
/* Two-sided p that two independent slopes differ (t with n1 + n2 - 4 df). */
double st_slopes_differ_p(const struct st_slope *a, const struct st_slope *b);

/* Paired t-test on the differences' moments: two-sided p (df n - 1). */
double st_paired_t(const struct st_moments *diff, double *t);
/* Welch two-sample t-test: two-sided p; *t and *df out. */
double st_welch_t(const struct st_moments *a, const struct st_moments *b, double *t,
    double *df);

#endif
