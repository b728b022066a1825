/*
 * The auxiliary-load model fitted from logged heater + A/C power (fit.h). Two
 * shapes are fitted to the same points: the vehicle's V (thesis Fig. 6.13:
 * heating and cooling cost the same per degree away from a comfort temperature)
 * and a two-slope model (a heating slope below a balance temperature, a cooling
 * slope above it). The V is the two-slope model with equal slopes, so the extra
 * parameter has to pay for itself: the choice is by AICc, and the two-slope
 * model must lower it by more than AUX_DAIC_MIN (the usual "substantial
 * support" margin of 2), else the vehicle's simpler shape is kept.
 */
#include <math.h>
#include <string.h>

#include "fit.h"
#include "vehicle.h"

struct aux_ctx {
	enum aux_model m;
	const double *t, *p;
	size_t n;
};

double
aux_model_eval(enum aux_model m, const double *x, double t)
{
	/* The vehicle's own model function (vehicle.c), so a fit means what it sets. */
	if (m == AUX_MODEL_V)
		return x[0] + ev_aux_climate(x[1], x[1], x[2], t);
	return x[0] + ev_aux_climate(x[1], x[2], x[3], t);
}

static int
aux_resid(const double *x, double *r, void *ctx, struct ev_err *err)
{
	const struct aux_ctx *c = ctx;
	size_t i;

	(void)err;
	for (i = 0; i < c->n; i++)
		r[i] = aux_model_eval(c->m, x, c->t[i]) - c->p[i];
	return 0;
}

/*
 * The kink makes the sum of squares piecewise in the comfort/balance
 * temperature, with a local minimum between each pair of data temperatures:
 * start from several and keep the best.
 */
static int
fit_multistart(struct aux_ctx *c, struct fit_param *par, int np, int ti,
    const int *group, int ngroups, double tlo, double thi, struct fit_result *best,
    struct ev_err *err)
{
	struct fit_problem pb = {
		.np = np, .par = par, .nr = c->n, .fn = aux_resid, .ctx = c,
		.group = group, .ngroups = ngroups, .max_iter = 200,
		.data_noun = "these logs",
	};
	int k, have = 0;

	for (k = 0; k <= 8; k++) {
		struct fit_result r;

		par[ti].x0 = tlo + (thi - tlo) * (k + 0.5) / 9;
		if (fit_run(&pb, &r, err) != 0) {
			if (have)
				fit_result_free(best);
			return -1;
		}
		if (!have || r.ssr < best->ssr) {
			if (have)
				fit_result_free(best);
			*best = r;
			have = 1;
		} else {
			fit_result_free(&r);
		}
	}
	return 0;
}

int
aux_fit_run(const double *temp_C, const double *power_W, const int *group,
    int ngroups, size_t n, struct aux_fit *af, struct ev_err *err)
{
	struct aux_ctx c = { .t = temp_C, .p = power_W, .n = n };
	double tlo = INFINITY, thi = -INFINITY, pmin = INFINITY, pmax = 0;
	size_t i;

	memset(af, 0, sizeof *af);
	for (i = 0; i < n; i++) {
		if (!isfinite(temp_C[i]) || !isfinite(power_W[i]))
			return ev_err_set(err, "aux fit: point %zu is not a number", i + 1);
		tlo = fmin(tlo, temp_C[i]);
		thi = fmax(thi, temp_C[i]);
		pmin = fmin(pmin, power_W[i]);
		pmax = fmax(pmax, power_W[i]);
	}
	if (n < 8)
		return ev_err_set(err, "aux fit: %zu points of heater/A-C power against "
		    "ambient temperature; need at least 8", n);
	if (!(thi - tlo >= 10))
		return ev_err_set(err, "aux fit: the logs cover ambient %.1f to %.1f degC; "
		    "a heating and a cooling slope need at least 10 degC of spread", tlo, thi);
	af->n = n;
	af->t_min = tlo;
	af->t_max = thi;
	{
		double pspan = fmax(pmax, 1000);
		struct fit_param pv[3] = {
			{ "base_W", fmax(pmin, 0), 0, pspan },
			{ "per_degc", 50, 0, 10 * pspan / (thi - tlo) },
			{ "t_comfort_C", 0, tlo, thi },
		};
		struct fit_param p2[4] = {
			{ "base_W", fmax(pmin, 0), 0, pspan },
			{ "heat_per_degc", 50, 0, 10 * pspan / (thi - tlo) },
			{ "cool_per_degc", 50, 0, 10 * pspan / (thi - tlo) },
			{ "t_balance_C", 0, tlo, thi },
		};

		c.m = AUX_MODEL_V;
		if (fit_multistart(&c, pv, 3, 2, group, ngroups, tlo, thi, &af->v, err) != 0)
			return -1;
		c.m = AUX_MODEL_TWO_SLOPE;
		if (fit_multistart(&c, p2, 4, 3, group, ngroups, tlo, thi, &af->two,
		    err) != 0) {
			fit_result_free(&af->v);
			return -1;
		}
	}
	af->daic = af->v.aic - af->two.aic;
	{
		const struct fit_result *r = &af->two;
		double sh = r->se[1], sc = r->se[2], rho = r->corr[1 * r->np + 2];
		double var = sh * sh + sc * sc - 2 * rho * sh * sc;

		af->dslope = r->x[1] - r->x[2];
		af->dslope_se = isfinite(var) && var >= 0 ? sqrt(var) : NAN;
	}
	af->best = af->daic > AUX_DAIC_MIN ? AUX_MODEL_TWO_SLOPE : AUX_MODEL_V;
	return 0;
}

void
aux_fit_free(struct aux_fit *af)
{
	fit_result_free(&af->v);
	fit_result_free(&af->two);
}
