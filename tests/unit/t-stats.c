/* Unit tests of stats.c: t and F tails against reference values, OLS, t-tests. */
#include <math.h>
#include <stdlib.h>

#include "rng.h"
#include "stats.h"
#include "tap.h"

int
main(void)
{
	struct ev_err err;
	struct ols_fit f;
	struct ev_rng r;
	struct st_moments a = { 0 }, b = { 0 }, d = { 0 };
	struct st_slope s1 = { 0 }, s2 = { 0 };
	double *x, *y, *res, *lev, *cook, t, df, sl, se;
	int i, n = 2000;

	/*
	 * References: the integral of the t density, and mpmath 1.3.0 betainc at 30
	 * digits (computed independently by quadrature too): P(|T10| >= 2) =
	 * 0.0733880347707; table t(0.975, 10) = 2.228138852 gives p = 0.05.
	 */
	near(st_t_p2(2.0, 10), 0.0733880347707404, 1e-12, "t=2, df=10: two-sided p 0.07339");
	near(st_t_p2(-2.0, 10), 0.0733880347707404, 1e-12, "p is symmetric in t");
	near(st_t_p2(2.228138851986, 10), 0.05, 1e-11, "t(0.975, 10) = 2.228139 gives p 0.05");
	near(st_t_p2(1.5, 30), 0.144065929128646, 1e-12, "t=1.5, df=30: p 0.144066 (mpmath)");
	/* Closed forms: df 1 is Cauchy, df 2 has P(|T| > t) = 1 - t / sqrt(2 + t^2). */
	near(st_t_p2(3.0, 1), 1 - 2 / M_PI * atan(3.0), 1e-13, "df=1: 1 - 2/pi atan(t)");
	near(st_t_p2(1.7, 2), 1 - 1.7 / sqrt(2 + 1.7 * 1.7), 1e-13, "df=2 closed form");
	near(st_t_p2(0, 7), 1, 1e-15, "t=0: p = 1");
	/* F: mpmath and quadrature; F(2, d2) tail is (1 + 2f/d2)^(-d2/2) exactly. */
	near(st_f_p(2.7, 3, 96), 0.0499621645786899, 1e-12, "F(3,96) at 2.7: p 0.04996 (table F.05 = 2.70)");
	near(st_f_p(4.0, 5, 20), 0.0111837518552656, 1e-12, "F(5,20) at 4.0: p 0.011184 (mpmath)");
	near(st_f_p(3.0, 2, 17), pow(1 + 2 * 3.0 / 17, -17 / 2.0), 1e-13, "F(2,17) closed form");
	near(st_t_quantile(0.975, 10), 2.228138851986, 1e-9, "t quantile 0.975, df 10");
	near(st_t_quantile(0.025, 10), -2.228138851986, 1e-9, "lower quantile is negative");
	near(exp(st_lgamma(5)), 24, 1e-12, "Gamma(5) = 24");
	near(st_lgamma(0.5), 0.5 * log(M_PI), 1e-14, "Gamma(1/2) = sqrt(pi)");
	near(st_betainc(0.3, 1, 1), 0.3, 1e-15, "I_x(1,1) = x");
	near(st_betainc(0.3, 2, 1), 0.09, 1e-15, "I_x(2,1) = x^2");

	/* OLS recovers known coefficients from synthetic data with noise sd 0.01. */
	x = malloc(sizeof *x * n * 4);
	y = malloc(sizeof *y * n);
	res = malloc(sizeof *res * n);
	lev = malloc(sizeof *lev * n);
	cook = malloc(sizeof *cook * n);
	ev_rng_seed(&r, 7);
	for (i = 0; i < n; i++) {
		x[i * 4] = 1;
		x[i * 4 + 1] = 20 * ev_rng_uniform(&r) - 5;
		x[i * 4 + 2] = 10 * ev_rng_uniform(&r);
		x[i * 4 + 3] = 40 * ev_rng_uniform(&r) - 20;
		y[i] = 1.02 + 0.015 * x[i * 4 + 1] + 0.04 * x[i * 4 + 2] - 0.012 * x[i * 4 + 3] +
		    0.01 * ev_rng_normal(&r);
	}
	ok(ols_fit(x, y, n, 4, &f, res, lev, &err) == 0, "ols_fit succeeds");
	near(f.beta[0], 1.02, 4 * f.se[0], "beta0 within 4 se of 1.02 (se %.2g)", f.se[0]);
	near(f.beta[1], 0.015, 4 * f.se[1], "beta1 within 4 se of 0.015");
	near(f.beta[2], 0.04, 4 * f.se[2], "beta2 within 4 se of 0.04");
	near(f.beta[3], -0.012, 4 * f.se[3], "beta3 within 4 se of -0.012");
	near(f.beta[1], 0.015, 1e-4, "beta1 to 1e-4");
	near(f.rmse, 0.01, 0.0005, "RMSE near the noise sd 0.01");
	ok(f.r2 > 0.99, "R^2 %.5f > 0.99", f.r2);
	ok(f.f_p < 1e-100 && f.pval[1] < 1e-100, "strong effects have tiny p-values");
	{
		double sumlev = 0, sr = 0;

		for (i = 0; i < n; i++) {
			sumlev += lev[i];
			sr += res[i] * x[i * 4 + 2];
		}
		near(sumlev, 4, 1e-9, "leverages sum to p = 4");
		near(sr, 0, 1e-9, "residuals are orthogonal to the columns");
	}
	/* Cook's distance of point 0 by its definition: refit without it. */
	{
		struct ols_fit g;
		double sum = 0;

		ols_cook(&f, res, lev, cook);
		ok(ols_fit(x + 4, y + 1, n - 1, 4, &g, NULL, NULL, &err) == 0, "refit without point 0");
		for (i = 0; i < n; i++) {
			double dy = 0;
			int j;

			for (j = 0; j < 4; j++)
				dy += x[i * 4 + j] * (f.beta[j] - g.beta[j]);
			sum += dy * dy;
		}
		near_rel(cook[0], sum / (4 * f.sse / f.df), 1e-8, "Cook's D_0 equals the refit definition");
	}
	/* Exact fit: 3 points, line y = 1 + 2x, no residual. */
	{
		double xx[6] = { 1, 0, 1, 1, 1, 2 }, yy[3] = { 1, 3, 5 };

		ok(ols_fit(xx, yy, 3, 2, &f, NULL, NULL, &err) == 0, "exact line fits");
		near(f.beta[0], 1, 1e-14, "intercept 1");
		near(f.beta[1], 2, 1e-14, "slope 2");
	}
	/* Collinear columns are refused, not inverted. */
	for (i = 0; i < n; i++)
		x[i * 4 + 3] = 2 * x[i * 4 + 1];
	ok(ols_fit(x, y, n, 4, &f, NULL, NULL, &err) != 0, "collinear columns refused: %s",
	    err.msg);
	ok(ols_fit(x, y, 3, 4, &f, NULL, NULL, &err) != 0, "n <= p refused");

	/* Paired and Welch t-tests by hand: differences 1,2,3,4,5 (mean 3, sd 1.5811). */
	for (i = 1; i <= 5; i++) {
		st_push(&d, i);
		st_push(&a, i);
		st_push(&b, i + 2);
	}
	near(st_sd(&d), sqrt(2.5), 1e-14, "Welford sd");
	near(st_paired_t(&d, &t), st_t_p2(3 / (sqrt(2.5) / sqrt(5)), 4), 1e-15, "paired p");
	near(t, 3 / (sqrt(2.5) / sqrt(5)), 1e-12, "paired t = mean / (sd / sqrt n)");
	st_welch_t(&a, &b, &t, &df);
	near(t, -2 / sqrt(2 * 2.5 / 5), 1e-12, "Welch t");
	near(df, 8, 1e-12, "Welch df for equal variances and sizes: 8");

	/* Slopes: y = 2 x + noise and y = 2.5 x + noise differ clearly. */
	for (i = 0; i < 200; i++) {
		double xi = i / 10.0;

		st_slope_push(&s1, xi, 2 * xi + 0.1 * ev_rng_normal(&r));
		st_slope_push(&s2, xi, 2.5 * xi + 0.1 * ev_rng_normal(&r));
	}
	ok(st_slope_get(&s1, &sl, &se) == 0, "slope defined");
	near(sl, 2, 4 * se, "slope within 4 se of 2");
	ok(st_slopes_differ_p(&s1, &s2) < 1e-10, "different slopes: tiny p");
	ok(st_slopes_differ_p(&s1, &s1) == 1, "same slope: p = 1");
	free(x);
	free(y);
	free(res);
	free(lev);
	free(cook);
	return tap_done();
}
