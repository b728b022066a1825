/* Unit tests of recursive least squares with forgetting (src/core/rls.c). */
#include <math.h>
#include <stdlib.h>

#include "rls.h"
#include "rng.h"
#include "stats.h"
#include "tap.h"

#define P 4
#define N 2000

/* Rows like the DTE regression's: 1, dT (degC), didle (%), dv (km/h). */
static void
make_row(struct ev_rng *g, double *x)
{
	x[0] = 1;
	x[1] = 20 * ev_rng_uniform(g) - 8;
	x[2] = 30 * ev_rng_uniform(g) - 15;
	x[3] = 40 * ev_rng_uniform(g) - 20;
}

static double
dot(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

/* lambda = 1: the recursive estimate is the batch OLS of the same rows. */
static void
equals_ols(void)
{
	static double x[N * P], y[N];
	const double beta[P] = { 1.01, 0.024, 0.0227, 0.0115 };
	struct ev_rng g;
	struct ev_err err;
	struct ols_fit f, half;
	struct rls r, r2;
	double b[P], se[P], worst = 0, worst_se = 0;
	int i, j;

	ev_rng_seed(&g, 20);
	for (i = 0; i < N; i++) {
		make_row(&g, x + i * P);
		y[i] = dot(beta, x + i * P) + 0.15 * ev_rng_normal(&g);
	}
	ok(ols_fit(x, y, N, P, &f, NULL, NULL, &err) == 0, "batch OLS");
	ok(rls_init(&r, P, 1, 0.1, &err) == 0, "rls from nothing");
	ok(rls_beta(&r, b) != 0 && isnan(rls_predict(&r, x)), "no estimate before any data");
	for (i = 0; i < N; i++) {
		rls_add(&r, x + i * P, y[i], 1);
		if (i == 2)
			ok(rls_beta(&r, b) != 0, "three rows for four coefficients: still singular");
	}
	ok(rls_beta(&r, b) == 0 && rls_se(&r, se) == 0, "estimate after %d rows", N);
	for (j = 0; j < P; j++) {
		worst = fmax(worst, fabs(b[j] - f.beta[j]));
		worst_se = fmax(worst_se, fabs(se[j] - f.se[j]) / f.se[j]);
	}
	ok(worst <= 1e-9, "beta equals OLS to 1e-9 (worst %.3g)", worst);
	ok(worst_se <= 1e-9, "standard errors equal OLS to 1e-9 relative (worst %.3g)", worst_se);
	near_rel(r.sse, f.sse, 1e-9, "residual sum of squares equals OLS");
	near(r.w, N, 0, "effective samples = n");
	/* Starting from the offline fit of the first half at its full weight. */
	ok(ols_fit(x, y, N / 2, P, &half, NULL, NULL, &err) == 0, "OLS of the first half");
	ok(rls_init_fit(&r2, &half, 1, 0.1, N / 2, &err) == 0, "rls from the offline fit");
	for (i = N / 2; i < N; i++)
		rls_add(&r2, x + i * P, y[i], 1);
	rls_beta(&r2, b);
	worst = 0;
	for (j = 0; j < P; j++)
		worst = fmax(worst, fabs(b[j] - f.beta[j]));
	ok(worst <= 1e-9, "offline fit + the second half recursively = OLS of all (%.3g)", worst);
	ok(rls_init_fit(&r2, &half, 1, 0.1, N, &err) != 0, "prior weight above its n refused: %s",
	    err.msg);
	ok(rls_init(&r2, P, 1.5, 0.1, &err) != 0, "forgetting factor 1.5 refused: %s", err.msg);
}

/* lambda < 1: the weighted least squares with weights lambda^(n-i), done in batch. */
static void
equals_weighted(void)
{
	static double x[N * P], y[N], xw[N * P], yw[N];
	const double beta[P] = { 0.9, 0.01, 0.03, 0.02 }, lambda = 0.995;
	struct ev_rng g;
	struct ev_err err;
	struct ols_fit f;
	struct rls r;
	double b[P], worst = 0;
	int i, j;

	ev_rng_seed(&g, 21);
	rls_init(&r, P, lambda, 0.1, &err);
	for (i = 0; i < N; i++) {
		make_row(&g, x + i * P);
		y[i] = dot(beta, x + i * P) + 0.1 * ev_rng_normal(&g);
		rls_add(&r, x + i * P, y[i], 1);
	}
	for (i = 0; i < N; i++) {
		double s = sqrt(pow(lambda, N - 1 - i));

		for (j = 0; j < P; j++)
			xw[i * P + j] = s * x[i * P + j];
		yw[i] = s * y[i];
	}
	ols_fit(xw, yw, N, P, &f, NULL, NULL, &err);
	rls_beta(&r, b);
	for (j = 0; j < P; j++)
		worst = fmax(worst, fabs(b[j] - f.beta[j]));
	ok(worst <= 1e-9, "lambda %.3f: beta equals the batch weighted LS (%.3g)", lambda, worst);
	near_rel(r.sse, f.sse, 1e-9, "weighted residual sum of squares");
	near_rel(r.w, (1 - pow(lambda, N)) / (1 - lambda), 1e-12,
	    "effective samples (1 - lambda^n) / (1 - lambda)");
}

/*
 * A step in the true coefficients: the old data's share of the information falls
 * as lambda^k, so the error after k samples is about lambda^k of the step.
 */
static void
step_change(void)
{
	const double lambda = 0.99, a[P] = { 1.0, 0.02, 0.02, 0.01 }, bb[P] = { 1.3, 0.01,
	    0.03, 0.02 };
	const int mem = (int)lround(1 / (1 - lambda));	/* 100 samples */
	struct ev_rng g;
	struct ev_err err;
	struct rls r;
	double x[P], b[P], t[20 * P], e_half = 0, e_3 = 0, e_46 = 0, c_before, c_after = 0, c_end;
	int i, j;

	ev_rng_seed(&g, 22);
	for (j = 0; j < 20; j++)
		make_row(&g, t + j * P);
	rls_init(&r, P, lambda, 0.05, &err);
	for (i = 0; i < 10 * mem; i++) {
		make_row(&g, x);
		rls_add(&r, x, dot(a, x), 1);
	}
	rls_beta(&r, b);
	near(b[0], a[0], 1e-9, "noise-free: the old coefficients exactly");
	c_before = rls_confidence(&r);
	for (i = 1; i <= 5 * mem; i++) {
		make_row(&g, x);
		rls_add(&r, x, dot(bb, x), 1);
		if (i == mem / 2 || i == 3 * mem || i == (int)ceil(log(100) * mem)) {
			double num = 0, den = 0, e;

			/* RMS prediction error over fixed rows, as a share of the step's. */
			rls_beta(&r, b);
			for (j = 0; j < 20; j++) {
				double d[P], s0[P];
				int k;

				for (k = 0; k < P; k++) {
					d[k] = b[k] - bb[k];
					s0[k] = a[k] - bb[k];
				}
				num += dot(d, t + j * P) * dot(d, t + j * P);
				den += dot(s0, t + j * P) * dot(s0, t + j * P);
			}
			e = sqrt(num / den);
			if (i == mem / 2)
				e_half = e;
			else if (i == 3 * mem)
				e_3 = e;
			else
				e_46 = e;
		}
		if (i == 10)
			c_after = rls_confidence(&r);
	}
	c_end = rls_confidence(&r);
	ok(e_half > 0.45 && e_half < 0.8, "after 1/2 memory (%d samples) %.0f %% of the step "
	    "left in the predictions (lambda^50 = 61 %%)", mem / 2, 100 * e_half);
	ok(e_3 < 0.08, "after 3 memories (%d samples) %.1f %% left (lambda^300 = 4.9 %%)",
	    3 * mem, 100 * e_3);
	ok(e_46 < 0.015, "after ln(100) memories (%d samples) %.2f %% left (1 %%)",
	    (int)ceil(log(100) * mem), 100 * e_46);
	ok(c_before > 0.999, "calibrated before the step (confidence %.3f)", c_before);
	ok(c_after < c_before - 0.05, "confidence drops after the step (%.3f)", c_after);
	ok(c_end > 0.95, "and recovers once adapted (%.3f)", c_end);
}

int
main(void)
{
	equals_ols();
	equals_weighted();
	step_change();
	return tap_done();
}
