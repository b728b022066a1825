/* The range-optimal cruising speed v* and the range at it. */
#include <math.h>
#include <stdio.h>

#include "vstar.h"

#define GOLD 0.6180339887498949
#define KMH 3.6

double
ev_cruise_energy(const struct ev_vehicle *veh, double v, double soc, double aux,
    int *infeasible)
{
	struct ev_bstep st;

	/* On the flat: the road's grade is a course property, not the cruise's. */
	ev_backward_eval(veh, v, 0, 0, soc, aux, &st);
	if (infeasible)
		*infeasible |= st.infeasible;
	return st.p_bn / v;
}

/* 1 / I_b at charge state soc for the terminal power p (the integrand of the range). */
static double
inv_current(const struct ev_vehicle *veh, double p, double soc)
{
	double i;

	ev_battery_current(ev_pack_ocv(veh, soc), veh->r_b, p, &i);
	return i > 0 ? 1 / i : 0;
}

/* Simpson's rule for 1 / I over [a, b], where the OCV is linear. */
static double
simpson(const struct ev_vehicle *veh, double p, double a, double b)
{
	enum { PANELS = 32 };
	double h = (b - a) / PANELS, s;
	int k;

	s = inv_current(veh, p, a) + inv_current(veh, p, b);
	for (k = 1; k < PANELS; k++)
		s += (k % 2 ? 4 : 2) * inv_current(veh, p, a + k * h);
	return s * h / 3;
}

double
ev_cruise_range(const struct ev_vehicle *veh, double v, double aux, double soc_lo,
    double soc_hi)
{
	struct ev_bstep st;
	double s = 0, a = soc_lo;
	int k;

	if (!(soc_hi > soc_lo) || !(v > 0))
		return 0;
	/* At constant speed the terminal power does not depend on the charge state. */
	ev_backward_eval(veh, v, 0, 0, soc_hi, aux, &st);
	if (!(st.p_batt > 0))
		return INFINITY;
	/* Piece by piece between the OCV knots: smooth pieces, so Simpson converges fast. */
	for (k = 0; k < veh->ocv.n; k++)
		if (veh->ocv.x[k] > a && veh->ocv.x[k] < soc_hi) {
			s += simpson(veh, st.p_batt, a, veh->ocv.x[k]);
			a = veh->ocv.x[k];
		}
	s += simpson(veh, st.p_batt, a, soc_hi);
	/* dt = q dsoc / I, dx = v dt. */
	return v * veh->q_pack * s;
}

int
ev_vstar(const struct ev_vehicle *veh, double aux, double soc, struct ev_vstar *out,
    struct ev_err *err)
{
	double best = INFINITY, a, b, c1, c2, f1, f2, v;
	int n = (int)floor((VSTAR_V_HI - VSTAR_V_LO) * KMH + 1e-9), i, ib = 0, inf = 0;

	/* A scan first: with a motor map the curve need not be unimodal. */
	for (i = 0; i <= n; i++) {
		double e = ev_cruise_energy(veh, VSTAR_V_LO + i / KMH, soc, aux, NULL);

		if (e < best) {
			best = e;
			ib = i;
		}
	}
	if (!isfinite(best))
		return ev_err_set(err, "vstar: the energy per distance is not finite");
	if (ib == 0 || ib == n)
		return ev_err_set(err, "vstar: the least energy per distance is at %g km/h, the "
		    "end of the range searched (%g..%g km/h): %s", (VSTAR_V_LO + ib / KMH) * KMH,
		    VSTAR_V_LO * KMH, VSTAR_V_HI * KMH, ib == 0 ? "with no auxiliary load and no "
		    "speed-independent loss the optimum is to crawl" : "check the vehicle");
	a = VSTAR_V_LO + (ib - 1) / KMH;
	b = VSTAR_V_LO + (ib + 1) / KMH;
	c1 = b - (b - a) * GOLD;
	c2 = a + (b - a) * GOLD;
	f1 = ev_cruise_energy(veh, c1, soc, aux, NULL);
	f2 = ev_cruise_energy(veh, c2, soc, aux, NULL);
	for (i = 0; i < 200 && b - a > 1e-10 * b; i++) {
		if (f1 < f2) {
			b = c2;
			c2 = c1;
			f2 = f1;
			c1 = b - (b - a) * GOLD;
			f1 = ev_cruise_energy(veh, c1, soc, aux, NULL);
		} else {
			a = c1;
			c1 = c2;
			f1 = f2;
			c2 = a + (b - a) * GOLD;
			f2 = ev_cruise_energy(veh, c2, soc, aux, NULL);
		}
	}
	v = 0.5 * (a + b);
	out->v = v;
	out->e_per_m = ev_cruise_energy(veh, v, soc, aux, &inf);
	out->range = ev_cruise_range(veh, v, aux, veh->soc_min, soc);
	out->infeasible = inf;
	return 0;
}

/* Adds the results of one load under names with the suffix sfx. */
static void
put_point(struct ev_run *r, const char *sfx, double aux, const struct ev_vstar *vs)
{
	char name[80];

	snprintf(name, sizeof name, "aux%s_W", sfx);
	run_set(r, name, aux, "W");
	snprintf(name, sizeof name, "v_star%s_kmh", sfx);
	run_set(r, name, vs->v * KMH, "km/h");
	snprintf(name, sizeof name, "range%s_km", sfx);
	run_set(r, name, vs->range / 1e3, "km");
	snprintf(name, sizeof name, "wh_per_km%s", sfx);
	run_set(r, name, vs->e_per_m / 3.6, "Wh/km");
}

static const struct run_schema_row vstar_rows[] = {
	{ "aux*_W", "W", "the auxiliary load of the point" },
	{ "v_star*_kmh", "km/h", "the cruise speed of longest range at that load" },
	{ "range*_km", "km", "the range at that speed" },
	{ "wh_per_km*", "Wh/km", "the energy per km at that speed" },
	{ "v_star_kmh_*", "km/h", "the same for load N of the plotted family (aux_N_W)" },
	{ "infeasible_points", "", "curve points the motor or battery could not deliver" },
	{ "temp_degC", "degC", "the outside temperature asked for (vstar temp=)" },
	RUN_SCHEMA_END
};
const struct run_schema ev_vstar_schema = { "vstar", "the speed of longest range "
	"for an auxiliary load (vstar)", vstar_rows };

int
ev_vstar_run(const struct ev_params *p, double aux, double aux_to, double aux_step,
    const char *title, struct ev_run **out, struct ev_err *err)
{
	struct ev_series *sa, *sv, *sr, *sw;
	struct ev_vehicle veh;
	struct ev_vstar vs;
	struct ev_run *r;
	double soc = par(p, P_SOC_INIT), fam[4];
	long n, i;
	int k, infeasible = 0;

	*out = NULL;
	if (!(aux >= 0) || !(aux_to > 0) || !(aux_step > 0))
		return ev_err_set(err, "vstar: expected aux >= 0, to > 0 and step > 0");
	n = (long)floor(aux_to / aux_step + 1e-9) + 1;
	if (n > 10000)
		return ev_err_set(err, "vstar: more than 10000 loads (to/step)");
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	r = run_new("vstar", title);
	run_use_schema(r, &ev_vstar_schema);
	if (ev_vstar(&veh, aux, soc, &vs, err) != 0)
		goto fail;
	put_point(r, "", aux, &vs);
	infeasible += vs.infeasible != 0;
	/* v* against the auxiliary load; the series are created before any pointer is kept. */
	run_series(r, "aux", "kW");
	run_series(r, "v_star", "km/h");
	run_series(r, "range", "km");
	run_series(r, "wh_per_km", "Wh/km");
	sa = run_series_find(r, "aux");
	sv = run_series_find(r, "v_star");
	sr = run_series_find(r, "range");
	sw = run_series_find(r, "wh_per_km");
	for (i = 0; i < n; i++) {
		double a = aux_step * (double)i;

		if (ev_vstar(&veh, a, soc, &vs, err) != 0) {
			if (i == 0)
				continue;	/* no load: an optimum at the crawl is expected */
			goto fail;
		}
		series_push(sa, a / 1e3);
		series_push(sv, vs.v * KMH);
		series_push(sr, vs.range / 1e3);
		series_push(sw, vs.e_per_m / 3.6);
		infeasible += vs.infeasible != 0;
	}
	/* Fig. 7.5's form: energy per distance against speed at four loads. */
	fam[0] = 0;
	fam[1] = aux_to / 4;
	fam[2] = aux_to / 2;
	fam[3] = aux_to;
	run_series(r, "v", "km/h");
	for (k = 0; k < 4; k++) {
		char name[48];

		snprintf(name, sizeof name, "wh_per_km_%d", k);
		run_series(r, name, "Wh/km");
	}
	sv = run_series_find(r, "v");
	for (i = 5; i <= 200; i++)
		series_push(sv, (double)i);
	for (k = 0; k < 4; k++) {
		char name[48];

		snprintf(name, sizeof name, "wh_per_km_%d", k);
		sw = run_series_find(r, name);
		for (i = 5; i <= 200; i++)
			series_push(sw, ev_cruise_energy(&veh, i / KMH, soc, fam[k], NULL) / 3.6);
		snprintf(name, sizeof name, "aux_%d_W", k);
		run_set(r, name, fam[k], "W");
		/* No optimum (no load: crawl) gives no result rather than a guess. */
		if (ev_vstar(&veh, fam[k], soc, &vs, err) != 0)
			continue;
		snprintf(name, sizeof name, "v_star_kmh_%d", k);
		run_set(r, name, vs.v * KMH, "km/h");
		snprintf(name, sizeof name, "wh_per_km_min_%d", k);
		run_set(r, name, vs.e_per_m / 3.6, "Wh/km");
	}
	run_set(r, "infeasible_points", infeasible, "");
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
fail:
	run_free(r);
	ev_vehicle_free(&veh);
	return -1;
}
