/*
 * Bounded nonlinear least squares: Levenberg-Marquardt with box bounds
 * (projected steps), a forward-difference Jacobian, standard errors from
 * s^2 (J^T J)^-1, the correlation matrix of the estimates, residuals per group
 * (a group is one logged trip) and a verdict on whether the data determine
 * every parameter. The model is a callback that fills the residual vector; it
 * knows nothing about the fitter.
 */
#ifndef EV_FIT_H
#define EV_FIT_H

#include <stddef.h>

#include "err.h"

#define FIT_MAXP 12

/*
 * Fills r[0..nr-1] with the residuals (model - data, in any consistent unit) at
 * parameters x. Returns 0, or -1 with err set (the fit stops with that error).
 */
typedef int (*fit_fn)(const double *x, double *r, void *ctx, struct ev_err *err);

struct fit_param {
	const char *name;	/* shown in the verdict: "cda" */
	double x0;		/* start, inside [lo, hi] */
	double lo, hi;		/* bounds (finite) */
};

struct fit_problem {
	int np;
	const struct fit_param *par;
	size_t nr;		/* residuals */
	fit_fn fn;
	void *ctx;
	const int *group;	/* group of each residual, or NULL (one group) */
	int ngroups;
	int max_iter;		/* 0: 100 */
	const char *data_noun;	/* "these trips" in the verdict; NULL: "these data" */
};

/* What the data say about the parameters (bits of fit_result.verdict). */
#define FIT_OK 0
#define FIT_SINGULAR 0x1	/* J^T J (scaled) near-singular */
#define FIT_CORRELATED 0x2	/* some |correlation| > FIT_CORR_MAX */
#define FIT_LOOSE 0x4		/* some relative SE > FIT_RELSE_MAX */
#define FIT_NOEFFECT 0x8	/* a parameter does not change the residuals */
#define FIT_ATBOUND 0x10	/* an estimate stopped on its bound */

#define FIT_CORR_MAX 0.95
#define FIT_RELSE_MAX 0.5

struct fit_group {
	size_t n;		/* residuals in the group */
	double mean, rms;	/* of its residuals at the estimate */
};

struct fit_result {
	int np;
	double x[FIT_MAXP];	/* estimates */
	double se[FIT_MAXP];	/* standard errors (NaN when not determined) */
	double corr[FIT_MAXP * FIT_MAXP];	/* row-major; NaN when singular */
	int at_bound[FIT_MAXP];
	double ssr;		/* sum of squared residuals */
	double s2;		/* ssr / (n - p) */
	double aic;		/* n ln(ssr/n) + 2p, corrected for small n (AICc) */
	size_t n, dof;
	int iters, converged;
	int ngroups;
	struct fit_group *groups;	/* ngroups entries */
	unsigned verdict;		/* FIT_* bits */
	char warning[512];		/* the verdict in words, "" when FIT_OK */
};

/*
 * Minimises the sum of squared residuals within the bounds. Returns 0 (read the
 * verdict), or -1 when the problem is malformed (bounds, start outside them, too
 * few residuals) or the model failed.
 */
int fit_run(const struct fit_problem *pb, struct fit_result *res, struct ev_err *err);
void fit_result_free(struct fit_result *res);

/*
 * Inverts the symmetric n x n matrix a (row-major) into inv with Gauss-Jordan and
 * partial pivoting after scaling to unit diagonal. Returns 0, or -1 when a pivot
 * of the scaled matrix falls below tol (near-singular).
 */
int fit_invert_sym(const double *a, int n, double *inv, double tol);

/* The auxiliary-load models fitted from logged heater + A/C power. */
enum aux_model {
	AUX_MODEL_V,		/* P = base + k |T - T_c| (the vehicle's aux model) */
	AUX_MODEL_TWO_SLOPE,	/* P = base + h (T_b - T)+ + c (T - T_b)+ */
};

#define AUX_DAIC_MIN 2.0	/* two slopes must lower AICc by more than this */

struct aux_fit {
	struct fit_result v, two;	/* both fits */
	enum aux_model best;		/* two-slope if daic > AUX_DAIC_MIN, else V */
	double daic;			/* AICc(V) - AICc(two-slope) */
	/*
	 * Heating minus cooling slope of the two-slope fit and its standard error
	 * (from both SEs and their correlation; NaN when either is undetermined):
	 * how far the data are from the V's equal slopes, in W/degC.
	 */
	double dslope, dslope_se;
	size_t n;			/* windows used */
	double t_min, t_max;		/* ambient range covered, degC */
};

/*
 * Fits both aux models to points (temp_C[i], power_W[i]) of group group[i]
 * (may be NULL) and picks one by AICc (two slopes only when they lower it by
 * more than AUX_DAIC_MIN). Parameters: V = base_W,
 * per_degc, t_comfort_C; two-slope = base_W, heat_per_degc, cool_per_degc,
 * t_balance_C. Refuses fewer than 8 points or an ambient range under 10 degC
 * (neither slope can be told from the other).
 */
int aux_fit_run(const double *temp_C, const double *power_W, const int *group,
    int ngroups, size_t n, struct aux_fit *af, struct ev_err *err);
void aux_fit_free(struct aux_fit *af);
/* Model value at temp (x as in the fit of that model). */
double aux_model_eval(enum aux_model m, const double *x, double temp_C);

#endif
