/*
 * The least-squares fitter (src/core/fit.c) and the auxiliary-load fit
 * (auxfit.c), against answers worked out by hand: ordinary least squares in
 * closed form, an exponential decay from exact data, a pair of parameters the
 * data cannot separate, a bound that binds, and aux data of known shape.
 */
#include <math.h>
#include <string.h>

#include "../../src/core/fit.h"
#include "tap.h"

struct xy {
	const double *x, *y;
	size_t n;
};

static int
line(const double *p, double *r, void *ctx, struct ev_err *err)
{
	const struct xy *d = ctx;
	size_t i;

	(void)err;
	for (i = 0; i < d->n; i++)
		r[i] = p[0] + p[1] * d->x[i] - d->y[i];
	return 0;
}

static int
decay(const double *p, double *r, void *ctx, struct ev_err *err)
{
	const struct xy *d = ctx;
	size_t i;

	(void)err;
	for (i = 0; i < d->n; i++)
		r[i] = p[0] * exp(-p[1] * d->x[i]) - d->y[i];
	return 0;
}

/* Road-load power cda v^3-like and crr v-like terms over a narrow speed band. */
static int
roadload(const double *p, double *r, void *ctx, struct ev_err *err)
{
	const struct xy *d = ctx;
	size_t i;

	(void)err;
	for (i = 0; i < d->n; i++) {
		double v = d->x[i];

		r[i] = 0.6 * p[0] * v * v * v + 1500 * 9.81 * p[1] * v - d->y[i];
	}
	return 0;
}

/* Only the product a b reaches the data. */
static int
product(const double *p, double *r, void *ctx, struct ev_err *err)
{
	const struct xy *d = ctx;
	size_t i;

	(void)err;
	for (i = 0; i < d->n; i++)
		r[i] = p[0] * p[1] * d->x[i] - d->y[i];
	return 0;
}

static int
failing(const double *p, double *r, void *ctx, struct ev_err *err)
{
	(void)p;
	(void)r;
	(void)ctx;
	return ev_err_set(err, "model broke");
}

static void
test_invert(void)
{
	double a[4] = { 4, 2, 2, 3 }, inv[4], s[4] = { 1, 1, 1, 1 };

	ok(fit_invert_sym(a, 2, inv, 1e-12) == 0, "2x2 inverts");
	/* det 8: inverse [3 -2; -2 4] / 8 */
	near(inv[0], 0.375, 1e-14, "inv[0][0] = 3/8");
	near(inv[1], -0.25, 1e-14, "inv[0][1] = -2/8");
	near(inv[3], 0.5, 1e-14, "inv[1][1] = 4/8");
	ok(fit_invert_sym(s, 2, inv, 1e-10) == -1, "singular [1 1; 1 1] refused");
}

static void
test_linear(void)
{
	static const double x[] = { 0, 1, 2, 3, 4 }, y[] = { 1, 3, 7, 9, 11 };
	struct xy d = { x, y, 5 };
	struct fit_param par[2] = { { "a", 0, -100, 100 }, { "b", 0, -100, 100 } };
	int grp[5] = { 0, 0, 0, 1, 1 };
	struct fit_problem pb = { .np = 2, .par = par, .nr = 5, .fn = line, .ctx = &d,
		.group = grp, .ngroups = 2 };
	struct fit_result r;
	struct ev_err err;

	ok(fit_run(&pb, &r, &err) == 0, "linear fit runs");
	/* OLS: b = Sxy/Sxx = 26/10, a = 6.2 - 2.6 * 2; SSR 1.2, s^2 0.4 */
	near(r.x[0], 1.0, 1e-8, "intercept 1.0");
	near(r.x[1], 2.6, 1e-8, "slope 2.6");
	near(r.ssr, 1.2, 1e-9, "SSR 1.2");
	near(r.s2, 0.4, 1e-9, "s^2 = 1.2 / 3");
	near(r.se[1], 0.2, 1e-7, "SE(b) = sqrt(0.4 / 10)");
	near(r.se[0], sqrt(0.24), 1e-7, "SE(a) = sqrt(0.4 (1/5 + 4/10))");
	near(r.corr[1], -0.08 / (0.2 * sqrt(0.24)), 1e-7, "corr(a, b) = -0.8165");
	near(r.corr[0], 1, 1e-12, "corr(a, a) = 1");
	ok(r.verdict == FIT_OK, "verdict ok (%u: %s)", r.verdict, r.warning);
	/* model - data: 0, 0.6, -0.8 | -0.2, 0.4 */
	near(r.groups[0].mean, -0.2 / 3, 1e-8, "group 0 mean residual (model - data)");
	near(r.groups[1].rms, sqrt(0.1), 1e-8, "group 1 rms residual");
	ok(r.groups[0].n == 3 && r.groups[1].n == 2, "group sizes 3 and 2");
	/* AICc: 5 ln(1.2/5) + 4 + 12/2 */
	near(r.aic, 5 * log(0.24) + 4 + 6, 1e-8, "AICc");
	fit_result_free(&r);

	/* The slope capped below its least-squares value: the intercept follows. */
	par[1].hi = 2;
	ok(fit_run(&pb, &r, &err) == 0, "bounded fit runs");
	near(r.x[1], 2, 1e-12, "slope held at its bound 2");
	near(r.x[0], 2.2, 1e-7, "intercept mean(y) - 2 mean(x) = 2.2");
	ok(r.at_bound[1] && !r.at_bound[0], "b flagged at bound, a not");
	ok(r.verdict & FIT_ATBOUND, "verdict has ATBOUND");
	ok(strstr(r.warning, "b stopped at its bound 2") != NULL, "warning: %s", r.warning);
	fit_result_free(&r);

	par[1].x0 = 5;
	ok(fit_run(&pb, &r, &err) == -1, "start outside bounds refused");
	ok(strstr(err.msg, "outside [-100, 2]") != NULL, "says so: %s", err.msg);
	par[1].x0 = 0;
	pb.nr = 2;
	ok(fit_run(&pb, &r, &err) == -1, "2 points for 2 parameters refused");
	pb.nr = 5;
	pb.fn = failing;
	ok(fit_run(&pb, &r, &err) == -1 && strcmp(err.msg, "model broke") == 0,
	    "model error passed through");
}

static void
test_decay(void)
{
	double x[10], y[10];
	struct xy d = { x, y, 10 };
	struct fit_param par[2] = { { "A", 1, 0, 100 }, { "k", 1, 0, 10 } };
	struct fit_problem pb = { .np = 2, .par = par, .nr = 10, .fn = decay, .ctx = &d };
	struct fit_result r;
	struct ev_err err;
	int i;

	for (i = 0; i < 10; i++) {
		x[i] = i;
		y[i] = 5 * exp(-0.3 * i);
	}
	ok(fit_run(&pb, &r, &err) == 0, "decay fit runs");
	near(r.x[0], 5, 1e-6, "A = 5 from exact data");
	near(r.x[1], 0.3, 1e-7, "k = 0.3");
	ok(r.ssr < 1e-12, "SSR %g ~ 0", r.ssr);
	ok(r.converged, "converged in %d iterations", r.iters);
	fit_result_free(&r);
}

static void
test_unidentifiable(void)
{
	double v[40], p[40];
	struct xy d = { v, p, 40 };
	struct fit_param par[2] = { { "cda", 0.3, 0, 5 }, { "crr", 0.02, 0, 0.1 } };
	struct fit_param pp[2] = { { "a", 1, 0.1, 10 }, { "b", 1, 0.1, 10 } };
	struct fit_problem pb = { .np = 2, .par = par, .nr = 40, .fn = roadload, .ctx = &d,
		.data_noun = "these trips" };
	struct fit_result r;
	struct ev_err err;
	int i;

	/* City-only speeds 8-9 m/s: v^3 and v look alike over so narrow a band. */
	for (i = 0; i < 40; i++) {
		v[i] = 8 + i / 39.0;
		p[i] = 0.6 * 0.6 * v[i] * v[i] * v[i] + 1500 * 9.81 * 0.01 * v[i] +
		    (i % 2 ? 40 : -40);
	}
	ok(fit_run(&pb, &r, &err) == 0, "narrow-band road-load fit runs");
	ok(r.verdict & FIT_CORRELATED, "flagged correlated (verdict %u)", r.verdict);
	ok(fabs(r.corr[1]) > 0.95, "|corr(cda, crr)| %.4f > 0.95", r.corr[1]);
	ok(strstr(r.warning, "cda and crr cannot be told apart from these trips "
	    "(correlation -") != NULL, "warning names both: %s", r.warning);
	fit_result_free(&r);

	/* Data that want crr below 0: held on the bound, yet named with cda. */
	for (i = 0; i < 40; i++)
		p[i] = 0.6 * 0.6 * v[i] * v[i] * v[i] - 1500 * 9.81 * 0.0002 * v[i] +
		    (i % 2 ? 40 : -40);
	ok(fit_run(&pb, &r, &err) == 0, "road-load fit with crr pushed below 0 runs");
	ok(r.at_bound[1] && r.x[1] == 0, "crr held at 0");
	ok(isnan(r.se[1]) && r.se[0] > 0, "no SE for crr, one for cda");
	ok(strstr(r.warning, "cda and crr cannot be told apart from these trips "
	    "(correlation -1.00 with both free)") != NULL, "pair named: %s", r.warning);
	fit_result_free(&r);

	/* The same two parameters over 5-35 m/s are told apart. */
	for (i = 0; i < 40; i++) {
		v[i] = 5 + 30 * i / 39.0;
		p[i] = 0.6 * 0.6 * v[i] * v[i] * v[i] + 1500 * 9.81 * 0.01 * v[i] +
		    (i % 2 ? 40 : -40);
	}
	ok(fit_run(&pb, &r, &err) == 0, "wide-band road-load fit runs");
	ok(r.verdict == FIT_OK, "verdict ok: %s", r.warning);
	near(r.x[0], 0.6, 0.01, "cda 0.6 recovered");
	near(r.x[1], 0.01, 0.0005, "crr 0.01 recovered");
	ok(r.se[0] < 0.01 && r.se[0] > 0, "SE(cda) %.5f small and positive", r.se[0]);
	fit_result_free(&r);

	pb.par = pp;
	pb.fn = product;
	pb.data_noun = NULL;
	for (i = 0; i < 40; i++)
		p[i] = 2 * v[i];
	ok(fit_run(&pb, &r, &err) == 0, "product fit runs");
	near(r.x[0] * r.x[1], 2, 1e-6, "the product a b = 2 is found");
	ok(r.verdict & FIT_SINGULAR, "exactly unidentifiable: singular (%u)", r.verdict);
	ok(strstr(r.warning, "a and b cannot be told apart from these data") != NULL,
	    "warning: %s", r.warning);
	ok(isnan(r.se[0]) && isnan(r.se[1]), "no standard errors claimed");
	fit_result_free(&r);
}

static void
test_aux(void)
{
	double t[41], p[41];
	struct aux_fit af;
	struct ev_err err;
	int i;

	/* Two slopes: 300 W + 120 W/degC below 18 degC, 60 W/degC above; +-30 W. */
	for (i = 0; i < 41; i++) {
		t[i] = -5 + i;
		p[i] = 300 + 120 * fmax(18 - t[i], 0) + 60 * fmax(t[i] - 18, 0) +
		    (i % 2 ? 30 : -30);
	}
	ok(aux_fit_run(t, p, NULL, 0, 41, &af, &err) == 0, "aux fit runs: %s", err.msg);
	ok(af.best == AUX_MODEL_TWO_SLOPE, "two-slope chosen (dAICc %.1f)", af.daic);
	near(af.two.x[1], 120, 3, "heating slope 120 W/degC");
	near(af.two.x[2], 60, 4, "cooling slope 60 W/degC");
	near(af.two.x[3], 18, 0.5, "balance 18 degC");
	ok(af.two.se[1] > 0 && af.two.se[1] < 5, "SE(heat) %.2f W/degC", af.two.se[1]);
	near(aux_model_eval(AUX_MODEL_TWO_SLOPE, af.two.x, -5), 300 + 120 * 23, 60,
	    "model at -5 degC");
	aux_fit_free(&af);

	/* A true V: 300 W + 100 W/degC |T - 20|. */
	for (i = 0; i < 41; i++)
		p[i] = 300 + 100 * fabs(t[i] - 20) + (i % 2 ? 30 : -30);
	ok(aux_fit_run(t, p, NULL, 0, 41, &af, &err) == 0, "aux fit on a V runs");
	ok(af.best == AUX_MODEL_V, "V chosen (dAICc %.1f)", af.daic);
	near(af.v.x[1], 100, 2, "slope 100 W/degC");
	near(af.v.x[2], 20, 0.5, "comfort 20 degC");
	near(aux_model_eval(AUX_MODEL_V, af.v.x, 35), 1800, 40, "model at 35 degC");
	aux_fit_free(&af);

	ok(aux_fit_run(t, p, NULL, 0, 5, &af, &err) == -1 &&
	    strstr(err.msg, "need at least 8") != NULL, "5 points refused: %s", err.msg);
	ok(aux_fit_run(t, p, NULL, 0, 9, &af, &err) == -1 &&
	    strstr(err.msg, "at least 10 degC") != NULL, "8 degC of spread refused: %s",
	    err.msg);
}

int
main(void)
{
	test_invert();
	test_linear();
	test_decay();
	test_unidentifiable();
	test_aux();
	return tap_done();
}
