/* Unit tests of the range-optimal speed (src/core/vstar.c). */
#include <math.h>
#include <stdlib.h>

#include "params.h"
#include "preset.h"
#include "results.h"
#include "tap.h"
#include "tparams.h"
#include "vstar.h"
#include "xalloc.h"

/*
 * The closed form: drag and rolling only, a constant drivetrain efficiency eta
 * (no motor map, lossless battery), P = (1/2 rho CdA v^3 + Cr m g v) / eta + P_aux,
 * so P/v is least at v^3 = eta P_aux / (rho CdA), whatever Cr.
 */
static void
closed_form(void)
{
	static const double aux[] = { 300, 1000, 3000, 6000 };
	static const char *const crr[] = { "0.005", "0.012", "0.04" };
	struct ev_params p;
	struct ev_vehicle veh;
	struct ev_vstar vs;
	struct ev_err err;
	double eta, prev = 0;
	size_t i, j;

	params_init(&p);
	setp(&p, P_R_CELL, "0");
	setp(&p, P_WIND, "0");
	for (j = 0; j < sizeof crr / sizeof crr[0]; j++) {
		setp(&p, P_CRR, crr[j]);
		ok(ev_vehicle_init(&veh, &p, &err) == 0, "vehicle with crr %s", crr[j]);
		eta = veh.eta_d * veh.eta_m * veh.eta_mc;
		for (i = 0; i < sizeof aux / sizeof aux[0]; i++) {
			double want = cbrt(eta * aux[i] / (veh.rho * veh.cda));

			ok(ev_vstar(&veh, aux[i], 0.9, &vs, &err) == 0, "v* at %g W", aux[i]);
			near_rel(vs.v, want, 1e-7, "crr %s, aux %g W: v* %.4f km/h = (eta P/(rho CdA))^(1/3)",
			    crr[j], aux[i], vs.v * 3.6);
			/* The energy per metre at v*: 3/2 rho CdA v*^2 / eta + Cr m g / eta. */
			near_rel(vs.e_per_m, (1.5 * veh.rho * veh.cda * want * want +
			    veh.crr * veh.m * veh.g) / eta, 1e-9, "energy per metre at v*");
			if (i > 0)
				ok(vs.v > prev, "a larger load gives a faster optimum (%g > %g km/h)",
				    vs.v * 3.6, prev * 3.6);
			prev = vs.v;
			/* Lossless pack: the range is the usable energy over the energy per metre. */
			near_rel(vs.range, ev_pack_energy(&veh, veh.soc_min, 0.9) / vs.e_per_m, 1e-9,
			    "range at v* = usable energy / (P/v)");
		}
		ev_vehicle_free(&veh);
	}
	/* No load and no speed-independent loss: the optimum is to crawl; refused. */
	ok(ev_vehicle_init(&veh, &p, &err) == 0, "vehicle");
	ok(ev_vstar(&veh, 0, 0.9, &vs, &err) != 0 && strstr(err.msg, "crawl") != NULL,
	    "no auxiliary load: refused (%s)", err.msg);
	ev_vehicle_free(&veh);
	params_free(&p);
}

/* With pack resistance the range integral still matches a hand-summed discharge. */
static void
range_with_losses(void)
{
	struct ev_params p;
	struct ev_vehicle veh;
	struct ev_err err;
	struct ev_energy en;
	double v = 60 / 3.6, aux = 1500, x = 0, r;

	params_init(&p);
	ok(ev_vehicle_init(&veh, &p, &err) == 0, "default vehicle");
	r = ev_cruise_range(&veh, v, aux, veh.soc_min, 0.95);
	/* A 1 s Euler discharge by the vehicle model's own charge bookkeeping. */
	ev_energy_start(&en, 0.95);
	while (en.soc > veh.soc_min) {
		struct ev_bstep st;

		ev_backward_eval(&veh, v, 0, 0, en.soc, aux, &st);
		ev_energy_add(&en, &veh, &st, 1, v);
		x += v;
	}
	near_rel(r, x, 2e-4, "range integral %.1f m vs 1 s discharge %.1f m", r, x);
	ok(ev_cruise_energy(&veh, v, 0.5, aux, NULL) > ev_cruise_energy(&veh, v, 0.95, aux, NULL),
	    "a lower pack voltage costs more energy per metre (battery losses)");
	ev_vehicle_free(&veh);
	params_free(&p);
}

/* The run: its results and series, and the sedan preset gives a plausible v*. */
static void
run_results(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	struct ev_params p;
	struct ev_run *r;
	struct ev_err err;
	char *path;
	const struct ev_series *sa, *sv;
	size_t i;
	int mono = 1;

	params_init(&p);
	path = xasprintf("%s/data/vehicles/sedan-ev.evb", src);
	ok(params_load_preset(&p, path, &err) == 0, "sedan-ev preset loads");
	free(path);
	ok(ev_vstar_run(&p, 2000, 6000, 250, "t", &r, &err) == 0, "vstar run (%s)",
	    r ? "" : err.msg);
	sa = run_series_find(r, "aux");
	sv = run_series_find(r, "v_star");
	ok(sa && sv && sa->n == 24 && sv->n == 24,
	    "24 loads (250 W .. 6 kW; no load has no optimum)");
	for (i = 1; sv && i < sv->n; i++)
		mono &= sv->v[i] > sv->v[i - 1];
	ok(mono, "v* rises with the auxiliary load");
	ok(run_get(r, "v_star_kmh")->v > 30 && run_get(r, "v_star_kmh")->v < 90,
	    "sedan at 2 kW: v* %.1f km/h", run_get(r, "v_star_kmh")->v);
	ok(run_get(r, "v_star_kmh_0") == NULL && run_get(r, "v_star_kmh_3") != NULL,
	    "Fig. 7.5 family: no optimum at no load, one at the largest");
	run_free(r);
	params_free(&p);
}

/* The mean of a piecewise-linear curve up to one of its knots (was: the tail term of
 * "beyond the last knot" added, so the pack energy to 90 % SOC came out 11.6 % low). */
static void
curve_mean_at_knot(void)
{
	struct ev_curve c;
	struct ev_err err;

	ok(ev_curve_parse("0:2 50:3 100:5", 0.01, 1, &c, &err) == 0, "curve");
	near(ev_curve_mean(&c, 0, 0.5), 2.5, 1e-12, "mean over [0, knot 0.5]");
	near(ev_curve_mean(&c, 0.5, 1), 4, 1e-12, "mean over [knot 0.5, last knot]");
	near(ev_curve_mean(&c, 0.25, 0.5), 2.75, 1e-12, "mean over [0.25, knot 0.5]");
	near(ev_curve_mean(&c, 0, 0.75), (2.5 * 0.5 + 3.5 * 0.25) / 0.75, 1e-12,
	    "mean across a knot");
}

int
main(void)
{
	curve_mean_at_knot();
	closed_form();
	range_with_losses();
	run_results();
	return tap_done();
}
