/* Unit tests of the fast backward-looking kernel against the step-by-step library loop. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curve.h"
#include "fastloop.h"
#include "preset.h"
#include "tap.h"
#include "vehicle.h"

#define LEAF_OCV "0:3.00 8:3.531 19:3.723 29:3.802 39:3.869 49:3.909 59:3.949 " \
	"69:3.984 80:4.048 90:4.086 100:4.182"

/*
 * The shipped sedan-ev preset (data/vehicles/sedan-ev.evb, read by the core), with
 * an OCV table of the test's choosing.
 */
static void
sedan(struct ev_vehicle *v, const char *ocv)
{
	const char *src = getenv("srcdir");
	struct ev_params p;
	struct ev_err err;
	char path[4096];

	params_init(&p);
	snprintf(path, sizeof path, "%s/data/vehicles/sedan-ev.evb", src ? src : ".");
	if (params_load_preset(&p, path, &err) != 0 ||
	    params_set(&p, P_OCV_CURVE, ocv, NULL, &err) != 0 ||
	    ev_vehicle_init(v, &p, &err) != 0) {
		printf("Bail out! %s\n", err.msg);
		exit(1);
	}
	params_free(&p);
}

/* ECE-15 (UN R83 urban cycle): corner points (s, km/h) of its 195 s, linear between. */
static const double ece[][2] = {
	{0, 0}, {11, 0}, {15, 15}, {23, 15}, {25, 10}, {28, 0}, {49, 0}, {54, 15},
	{56, 15}, {61, 32}, {85, 32}, {93, 10}, {96, 0}, {117, 0}, {122, 15}, {124, 15},
	{133, 35}, {135, 35}, {143, 50}, {155, 50}, {163, 35}, {176, 35}, {185, 10},
	{188, 0}, {195, 0},
};

static double
ece_speed(int t)
{
	size_t i;

	for (i = 0; i + 1 < sizeof ece / sizeof ece[0]; i++)
		if (t <= ece[i + 1][0])
			return (ece[i][1] + (ece[i + 1][1] - ece[i][1]) * (t - ece[i][0]) /
			    (ece[i + 1][0] - ece[i][0])) / 3.6;
	return 0;
}

/* Speeds (1 Hz) of the cycle repeated reps times, and a grade per step. */
struct cyc {
	size_t n;	/* samples */
	double *v, *g;
};

static void
make_cycle(struct cyc *c, int reps, double grade_amp)
{
	size_t i;

	c->n = (size_t)reps * 195 + 1;
	c->v = malloc(c->n * sizeof(double));
	c->g = malloc(c->n * sizeof(double));
	for (i = 0; i < c->n; i++) {
		c->v[i] = ece_speed((int)(i % 195));
		/* A rolling road: +-grade_amp with a 700 s period. */
		c->g[i] = grade_amp * sin(2 * M_PI * (double)i / 700);
	}
}

static void
to_trace(const struct cyc *c, struct ev_fast_trace *tr)
{
	size_t i;

	ev_fast_trace_init(tr);
	for (i = 0; i + 1 < c->n; i++)
		ev_fast_trace_push_interval(tr, c->v[i], c->v[i + 1], 1, c->g[i]);
}

/* The library's loop: ev_backward_interval and ev_energy_add, step by step. */
static void
lib_loop(const struct ev_vehicle *veh, const struct cyc *c, double soc, struct ev_energy *e)
{
	size_t i;

	ev_energy_start(e, soc);
	for (i = 0; i + 1 < c->n; i++) {
		struct ev_bstep st;
		double dx = ev_backward_interval(veh, c->v[i], c->v[i + 1], 1, c->g[i], e->soc,
		    veh->aux_w, &st);

		ev_energy_add(e, veh, &st, 1, dx);
	}
}

static void
fast(const struct ev_vehicle *veh, const struct ev_fast_trace *tr, double soc, int flags,
    struct ev_energy *e, struct ev_fast_stats *st)
{
	ev_energy_start(e, soc);
	memset(st, 0, sizeof *st);
	ev_fast_run(veh, tr, 0, tr->n, veh->aux_w, INFINITY, flags, e, st);
}

/* All sums of e agree with ref: e_bn and breakdown to rel, soc to 1e-12. */
static void
agree(const struct ev_energy *e, const struct ev_energy *ref, double rel, const char *what)
{
	double scale = fabs(ref->e_bn);

	near_rel(e->e_bn, ref->e_bn, rel, "%s: e_bn", what);
	near(e->soc, ref->soc, 1e-12, "%s: final soc", what);
	/* The library adds them one by one: 1e-12 covers its rounding over 50000 steps. */
	near_rel(e->x, ref->x, 1e-12, "%s: distance", what);
	near_rel(e->t, ref->t, 1e-12, "%s: time", what);
	near_rel(e->p_bn_peak, ref->p_bn_peak, 1e-11, "%s: peak battery power", what);
	near_rel(e->p_bn_min, ref->p_bn_min, 1e-11, "%s: least battery power", what);
	ok(e->steps == ref->steps, "%s: %ld steps", what, e->steps);
	ok(e->infeasible == ref->infeasible, "%s: infeasible %ld = %ld", what,
	    e->infeasible, ref->infeasible);
	/* Breakdown terms to rel of the battery energy (some are small or zero). */
	near(e->e_aero, ref->e_aero, rel * scale, "%s: e_aero", what);
	near(e->e_roll, ref->e_roll, rel * scale, "%s: e_roll", what);
	near(e->e_grade, ref->e_grade, rel * scale, "%s: e_grade", what);
	near(e->e_inertia, ref->e_inertia, rel * scale, "%s: e_inertia", what);
	near(e->e_drive + e->e_motor + e->e_ctrl, ref->e_drive + ref->e_motor + ref->e_ctrl,
	    rel * scale, "%s: conversion losses", what);
	near(e->e_brake, ref->e_brake, rel * scale, "%s: e_brake", what);
	near(e->e_regen, ref->e_regen, rel * scale, "%s: e_regen", what);
	near(e->e_batt, ref->e_batt, rel * scale, "%s: e_batt", what);
	near(e->e_aux, ref->e_aux, rel * scale, "%s: e_aux", what);
	/* (Clamped infeasible steps break the balance in the library too.) */
	near(ev_energy_sum(e) - e->e_bn, ev_energy_sum(ref) - ref->e_bn, rel * scale,
	    "%s: breakdown balance as in the library", what);
}

int
main(void)
{
	struct ev_vehicle veh;
	struct ev_energy e, e2, ref;
	struct ev_fast_stats st;
	struct ev_fast_trace tr;
	struct cyc c;

	/* (a) A full discharge: ECE-15 x 230 on the flat, soc 1 to about 0.1. */
	sedan(&veh, LEAF_OCV);
	make_cycle(&c, 230, 0);
	to_trace(&c, &tr);
	lib_loop(&veh, &c, 1, &ref);
	ok(ref.soc < 0.15 && ref.soc > 0.05, "the discharge ends at soc %.3f", ref.soc);
	fast(&veh, &tr, 1, EV_FAST_BREAKDOWN, &e, &st);
	agree(&e, &ref, 1e-11, "ECE-15 x 230");
	printf("# ECE-15 x 230: e_bn relative difference %.2e, soc %.2e, %ld blocks, "
	    "%.2f corrections per block, %ld exact steps\n", fabs(e.e_bn - ref.e_bn) /
	    ref.e_bn, fabs(e.soc - ref.soc), st.blocks, (double)st.iterations /
	    (double)st.blocks, st.exact_steps);
	ok(st.blocks > 300 && st.exact_steps < 20 * EV_FAST_BLOCK,
	    "most blocks take the fast path (%ld exact steps)", st.exact_steps);

	/* Bit-identical repeats, and the same bits from every kernel. */
	fast(&veh, &tr, 1, EV_FAST_BREAKDOWN, &e2, &st);
	ok(memcmp(&e, &e2, sizeof e) == 0, "a repeat run gives the same bits");
	{
		static const char *const kn[] = { "default", "avx2", "avx512" };
		int i;

		for (i = 0; i < 3; i++) {
			if (ev_fast_select(kn[i]) != 0) {
				ok(1, "# SKIP the CPU has no %s", kn[i]);
				continue;
			}
			fast(&veh, &tr, 1, EV_FAST_BREAKDOWN, &e2, &st);
			ok(memcmp(&e, &e2, sizeof e) == 0, "the %s kernel gives the same bits",
			    kn[i]);
		}
		ok(ev_fast_select("auto") == 0, "auto selects %s", ev_fast_kernel());
	}
	ok(ev_fast_select("nonsense") == -1, "an unknown kernel is refused");

	/* Without the breakdown flag: the same battery energy, breakdown untouched. */
	fast(&veh, &tr, 1, 0, &e2, &st);
	near_rel(e2.e_bn, e.e_bn, 1e-15, "no breakdown: same e_bn");
	ok(e2.e_aero == 0 && e2.e_batt == 0, "no breakdown: the sums stay zero");

	/* The exact path is the library's loop, bit for bit. */
	fast(&veh, &tr, 1, EV_FAST_BREAKDOWN | EV_FAST_EXACT, &e2, &st);
	ok(e2.e_bn == ref.e_bn && e2.soc == ref.soc && e2.e_regen == ref.e_regen,
	    "EV_FAST_EXACT: bit-identical to the library loop");

	/* Chunks: the energy limit stops before the step that would reach it. */
	{
		double lim = 0.5 * ref.e_bn, eb = 0;
		size_t k, i;
		struct ev_energy ec;

		ev_energy_start(&ec, 1);
		k = ev_fast_run(&veh, &tr, 0, tr.n, veh.aux_w, lim, 0, &ec, NULL);
		ok(k > 0 && k < tr.n, "e_limit: stopped at step %zu of %zu", k, tr.n);
		ok(ec.e_bn < lim && ec.steps == (long)k, "e_limit: below the limit after %zu steps", k);
		ev_energy_start(&e2, 1);
		for (i = 0; i <= k; i++) {
			struct ev_bstep s;
			double dx = ev_backward_interval(&veh, c.v[i], c.v[i + 1], 1, c.g[i],
			    e2.soc, veh.aux_w, &s);

			eb = e2.e_bn;
			ev_energy_add(&e2, &veh, &s, 1, dx);
		}
		ok(eb < lim && e2.e_bn >= lim, "e_limit: step %zu is the one that reaches it", k);
		near_rel(ec.e_bn, eb, 1e-11, "e_limit: energy up to there");
		/* Continuing from there in chunks gives the whole run. */
		ev_fast_run(&veh, &tr, k, k + 1000, veh.aux_w, INFINITY, 0, &ec, NULL);
		ev_fast_run(&veh, &tr, k + 1000, tr.n, veh.aux_w, INFINITY, 0, &ec, NULL);
		near_rel(ec.e_bn, ref.e_bn, 1e-11, "chunks add up to the whole run");
	}

	/* Per-step outputs: the same sums, and each step as the library's loop gives it. */
	{
		double *pb = malloc(tr.n * sizeof(double)), *sc = malloc(tr.n * sizeof(double));
		double worst_p = 0, worst_s = 0, sum = 0, scale = 0;
		struct ev_energy eo, el;
		size_t i;

		ev_energy_start(&eo, 1);
		ev_fast_run_steps(&veh, &tr, 0, tr.n, veh.aux_w, INFINITY, EV_FAST_BREAKDOWN, &eo,
		    NULL, pb, sc);
		ok(memcmp(&eo, &e, sizeof e) == 0, "per-step outputs: the sums are the same bits");
		ev_energy_start(&el, 1);
		for (i = 0; i < tr.n; i++) {
			struct ev_bstep s;
			double dx = ev_backward_interval(&veh, c.v[i], c.v[i + 1], 1, c.g[i],
			    el.soc, veh.aux_w, &s);

			ev_energy_add(&el, &veh, &s, 1, dx);
			worst_p = fmax(worst_p, fabs(pb[i] - s.p_bn));
			scale = fmax(scale, fabs(s.p_bn));
			worst_s = fmax(worst_s, fabs(sc[i] - el.soc));
			sum += pb[i];
		}
		ok(worst_p <= 1e-11 * scale, "per-step P_bn as the library's within %.1e W "
		    "(peak %.0f W)", worst_p, scale);
		ok(worst_s <= 1e-12, "per-step soc as the library's within %.1e", worst_s);
		ok(sc[tr.n - 1] == eo.soc, "the last step's soc is the final soc");
		near_rel(sum, eo.e_bn, 1e-12, "per-step P_bn dt add up to e_bn");
		free(pb);
		free(sc);
	}
	ev_fast_trace_free(&tr);

	/* A rolling road (+-6 %): traction, regeneration and grade terms. */
	free(c.v);
	free(c.g);
	make_cycle(&c, 100, 0.06);
	to_trace(&c, &tr);
	lib_loop(&veh, &c, 0.95, &ref);
	fast(&veh, &tr, 0.95, EV_FAST_BREAKDOWN, &e, &st);
	ok(ref.e_regen > 0.05 * ref.e_bn, "rolling road regenerates %.0f kJ", ref.e_regen / 1e3);
	agree(&e, &ref, 1e-11, "rolling road");
	ev_fast_trace_free(&tr);
	free(c.v);
	free(c.g);

	/* (b) Constant speed on the flat with a constant OCV: the closed form. */
	{
		double v = 25, V, P, I, T = 20000;
		size_t i;

		sedan(&veh, "0:3.7");
		ev_fast_trace_init(&tr);
		for (i = 0; i < (size_t)T; i++)
			ev_fast_trace_push(&tr, v, 0, 1, 0);
		fast(&veh, &tr, 0.9, EV_FAST_BREAKDOWN, &e, &st);
		V = 96 * 3.7;
		P = (0.5 * 1.2 * 0.67 * v * v * v + 1613 * 9.81 * 0.008 * v) /
		    (0.98 * 0.92 * 0.97) + 300;
		I = (V - sqrt(V * V - 4 * veh.r_b * P)) / (2 * veh.r_b);	/* eq. 2.19 */
		near_rel(e.e_bn, V * I * T, 1e-12, "constant speed: e_bn = V I t");
		near(e.soc, 0.9 - I * T / veh.q_pack, 1e-12, "constant speed: soc = soc0 - I t / q");
		near_rel(e.x, v * T, 1e-14, "constant speed: distance v t");
		near_rel(e.e_batt, I * I * veh.r_b * T, 1e-12, "constant speed: I^2 R t");
		near_rel(e.p_bn_peak, V * I, 1e-13, "constant speed: peak = V I");
		ok(st.exact_steps == 0, "constant speed: all blocks fast");
		/* The same with the Leaf table (soc feedback) against the library loop. */
		sedan(&veh, LEAF_OCV);
		fast(&veh, &tr, 0.9, EV_FAST_BREAKDOWN, &e, &st);
		fast(&veh, &tr, 0.9, EV_FAST_BREAKDOWN | EV_FAST_EXACT, &ref, &st);
		agree(&e, &ref, 1e-11, "constant speed, Leaf OCV");
		ev_fast_trace_free(&tr);
	}

	/* (c) Downhill at 8 %: regeneration charges the pack to full, where it stops. */
	{
		size_t i;

		sedan(&veh, LEAF_OCV);
		make_cycle(&c, 30, 0);
		for (i = 0; i < c.n; i++)
			c.g[i] = -0.08;
		to_trace(&c, &tr);
		lib_loop(&veh, &c, 0.9, &ref);
		fast(&veh, &tr, 0.9, EV_FAST_BREAKDOWN, &e, &st);
		ok(ref.soc > 0.99 && ref.e_bn < 0, "downhill: the pack charges to %.4f", ref.soc);
		agree(&e, &ref, 1e-11, "downhill regeneration");
		ok(e.soc <= 1 + 1e-3, "downhill: soc stays near 1 (%.6f)", e.soc);
		ev_fast_trace_free(&tr);
		free(c.v);
		free(c.g);
	}

	/* (c) Infeasible: a pack of 0.4 ohm cells (1.2 kW maximum) and a 15 kW motor. */
	sedan(&veh, LEAF_OCV);
	veh.r_cell = 0.4;
	veh.r_b = veh.k_series / veh.l_parallel * veh.r_cell;
	veh.p_motor_max = 15e3;
	make_cycle(&c, 20, 0.02);
	to_trace(&c, &tr);
	lib_loop(&veh, &c, 0.8, &ref);
	memset(&st, 0, sizeof st);
	fast(&veh, &tr, 0.8, EV_FAST_BREAKDOWN, &e, &st);
	ok(ref.infeasible > 100, "weak pack: %ld infeasible steps", ref.infeasible);
	agree(&e, &ref, 1e-11, "weak pack");
	ok(st.infeasible_batt > 0 && st.infeasible_motor > 0,
	    "weak pack: %ld battery and %ld motor infeasibilities", st.infeasible_batt,
	    st.infeasible_motor);
	ok(isfinite(e.e_bn) && isfinite(e.soc), "weak pack: finite results");
	ev_fast_trace_free(&tr);
	/* Motor-only infeasibility is counted by the fast blocks too. */
	sedan(&veh, LEAF_OCV);
	veh.p_motor_max = 15e3;
	to_trace(&c, &tr);
	lib_loop(&veh, &c, 0.8, &ref);
	fast(&veh, &tr, 0.8, EV_FAST_BREAKDOWN, &e, &st);
	ok(ref.infeasible > 10 && st.exact_steps < (long)tr.n / 2,
	    "15 kW motor: %ld infeasible steps, mostly in fast blocks", ref.infeasible);
	agree(&e, &ref, 1e-11, "15 kW motor");
	ev_fast_trace_free(&tr);
	free(c.v);
	free(c.g);
	return tap_done();
}
