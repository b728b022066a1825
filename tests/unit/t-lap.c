/* Course geometry, the lap simulation and the strategy. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "course.h"
#include "design.h"
#include "geom.h"
#include "lap.h"
#include "params.h"
#include "strategy.h"
#include "tap.h"
#include "vehicle.h"
#include "xalloc.h"

#define LANDMARKS "/work/shared/data/tt/tt_landmarks.csv"

static const char *src;

static char *
data(const char *rel)
{
	return xasprintf("%s/data/%s", src, rel);
}

static void
set(struct ev_params *p, const char *name, const char *v)
{
	struct ev_err err;

	if (params_set(p, param_find(name), v, NULL, &err) != 0) {
		printf("# set %s %s: %s\n", name, v, err.msg);
		abort();
	}
}

static double
sc(const struct ev_run *r, const char *name)
{
	const struct ev_scalar *s = run_get(r, name);

	return s ? s->v : NAN;
}

static int
segments(const char *table, struct course *c)
{
	struct ev_err err;
	int rc = geom_parse_segments(table, strlen(table), "t", c, &err);

	if (rc != 0)
		printf("# %s\n", err.msg);
	course_prepare(c, 0, 0);
	return rc;
}

/* A circle of radius R at the lean limit: v = sqrt(g R tan phi). */
static void
test_circle(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r;
	struct ev_err err;
	double R = 80, want;
	char *tab = xasprintf("type,length_m,radius_m\nleft,%.17g,%.17g\n", 2 * M_PI * R, R);

	params_init(&p);
	ok(segments(tab, &c) == 0, "a one-corner segment table loads");
	near(geom_kappa_at(&c, 15, 100), 1 / R, 1e-15, "segment curvature is exactly 1/R "
	    "(no smoothing of segment tables)");
	ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "lap round the circle");
	want = sqrt(9.81 * R * tan(48 * M_PI / 180));
	near_rel(sc(r, "vmax_kmh") / 3.6, want, 1e-9, "circle: v = sqrt(g R tan phi) to 1e-9");
	ok(sc(r, "t_corner_s") > 0, "time is spent at the corner limit");
	run_free(r);
	/* A car: the lateral acceleration limit instead of the lean angle. */
	set(&p, "lean_max_deg", "0");
	set(&p, "lat_accel_max", "7");
	ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "car round the circle");
	/* At the grip limit the ellipse leaves no grip against the drag: just below it. */
	ok(sc(r, "vmax_kmh") / 3.6 <= sqrt(7 * R) && sc(r, "vmax_kmh") / 3.6 > 0.98 * sqrt(7 * R),
	    "car: v %.4f m/s just below sqrt(a_y R) = %.4f m/s (friction ellipse)",
	    sc(r, "vmax_kmh") / 3.6, sqrt(7 * R));
	run_free(r);
	/* Grip below tan(phi): the tyres limit before the lean angle. */
	set(&p, "lat_accel_max", "0");
	set(&p, "lean_max_deg", "48");
	set(&p, "mu_tyre", "0.9");
	ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "low grip round the circle");
	ok(sc(r, "vmax_kmh") / 3.6 <= sqrt(0.9 * 9.81 * R) &&
	    sc(r, "vmax_kmh") / 3.6 > 0.98 * sqrt(0.9 * 9.81 * R),
	    "grip: v just below sqrt(mu g R): the tyres limit before the lean angle");
	run_free(r);
	course_free(&c);
	params_free(&p);
	free(tab);
}

/* The speed at distance xq of a run with series x (unit scale xs) and v (km/h). */
static double
v_at(const struct ev_run *r, double xq, double xs)
{
	const struct ev_series *x = run_series_find(r, "x"), *v = run_series_find(r, "v");
	size_t i;

	for (i = 1; i < x->n; i++)
		if (x->v[i] * xs >= xq) {
			double f = (xq - x->v[i - 1] * xs) / ((x->v[i] - x->v[i - 1]) * xs);

			return (v->v[i - 1] + f * (v->v[i] - v->v[i - 1])) / 3.6;
		}
	return NAN;
}

/* A straight is the full-throttle run. */
static void
test_straight(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r, *ft;
	struct ev_err err;
	double xs[] = { 100, 400, 1000, 2500 };
	size_t i;

	params_init(&p);
	set(&p, "dt", "0.002");
	set(&p, "lap.ds", "1");
	course_flat(3000, &c, &err);
	ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "lap of a straight");
	ok(ev_run_fullthrottle(&p, 120, "t", &ft, &err) == 0, "full throttle run");
	for (i = 0; i < 4; i++)
		near_rel(v_at(r, xs[i], 1e3), v_at(ft, xs[i], 1), 2e-3,
		    "straight: speed at %g m is the full-throttle run's", xs[i]);
	ok(sc(r, "t_motor_current_s") > 0 && sc(r, "t_motor_voltage_s") > 0,
	    "a straight is limited by the controller current, then the voltage");
	ok(sc(r, "e_brake_kWh") == 0, "no braking on a straight");
	run_free(r);
	run_free(ft);
	course_free(&c);
	params_free(&p);
}

/* Braking to a speed cap on the flat: v^2 - v_c^2 = 2 a d, for grip and stoppie. */
static void
test_braking(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r;
	struct ev_err err;
	const char *path = "t-lap-caps.csv";
	FILE *f = fopen(path, "w");
	double vc = 5, x1 = 1500, a, d;
	int k;

	fprintf(f, "distance_m,max_speed_mps\n%g,%g\n", x1, vc);
	fclose(f);
	for (k = 0; k < 2; k++) {
		params_init(&p);
		set(&p, "cda", "0");
		set(&p, "crr", "0");
		set(&p, "wheel_mass", "0");
		if (k == 0) {
			/* Low: the tyres slide before the rear lifts. */
			set(&p, "cog_height", "0.3");
			a = 1.2 * 9.81;
		} else
			a = 9.81 * (1 - 0.5048) * 1.43 / 0.60;	/* stoppie: g l_f / h */
		course_flat(2000, &c, &err);
		ok(geom_load_caps(path, &c, &err) == 0, "speed cap file loads");
		ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "lap with a speed cap");
		d = 60;
		near_rel(pow(v_at(r, x1 - d, 1e3), 2) - vc * vc, 2 * a * d, 1e-9,
		    "braking (%s): v^2 - v_c^2 = 2 a d on the flat", k ? "stoppie" : "grip");
		ok(sc(r, k ? "t_stoppie_s" : "t_brake_grip_s") > 0, "braking limited by %s",
		    k ? "the stoppie" : "the grip");
		ok(sc(r, "e_brake_kWh") > 0, "friction braking is an outcome");
		run_free(r);
		course_free(&c);
		params_free(&p);
	}
	remove(path);
}

/* A course without corners at a constant-power cap is run constpower. */
static void
test_constpower(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r, *cp;
	struct ev_err err;
	struct lap_policy pol = { 15e3, NULL };
	char *tt = data("courses/tt-mountain.csv");
	int k;

	params_init(&p);
	set(&p, "lap.ds", "2");
	set(&p, "dt", "0.02");
	for (k = 0; k < 2; k++) {
		if (k == 0)
			course_flat(20e3, &c, &err);
		else {
			ok(course_load(tt, &c, &err) == 0, "tt-mountain profile without geometry");
			/*
			 * run constpower gives 15 kW at any speed; the real motor cannot above
			 * its back-EMF speed (about 140 km/h at 53/16), which the TT's descents
			 * pass. A lower ratio keeps the whole lap below that speed.
			 */
			set(&p, "sprocket", "2");
		}
		course_prepare(&c, par(&p, P_COURSE_SMOOTH), par(&p, P_COURSE_GRADE_MAX));
		ok(ev_run_lap(&p, &c, &pol, "t", &r, &err) == 0 &&
		    ev_run_constpower(&p, &c, 15e3, "t", &cp, &err) == 0, "lap and constpower");
		near_rel(sc(r, "lap_time_s"), sc(cp, "time_s"), 2e-4,
		    "%s: lap at a 15 kW cap takes the constpower time", k ? "tt" : "flat");
		near_rel(sc(r, "energy_kWh"), sc(cp, "energy_kWh"), 5e-4,
		    "%s: ... and the constpower energy", k ? "tt" : "flat");
		near_rel(sc(r, "psi_lap"), 1, 1e-12, "no corners: psi = 1");
		run_free(r);
		run_free(cp);
		course_free(&c);
	}
	params_free(&p);
	free(tt);
}

static int
load_tt(struct course *c, const struct ev_params *p)
{
	struct ev_err err;
	char *e = data("courses/tt-mountain.csv"), *t = data("courses/tt-mountain.track.csv");
	char *s = data("courses/tt-mountain.sectors.csv");
	int rc = course_load(e, c, &err) || geom_attach_track(t, c, &err) ||
	    geom_load_sectors(s, c, &err);

	if (rc)
		printf("# %s\n", err.msg);
	else
		course_prepare(c, par(p, P_COURSE_SMOOTH), par(p, P_COURSE_GRADE_MAX));
	free(e);
	free(t);
	free(s);
	return rc;
}

/* The TT lap: the breakdown sums to the battery energy; the sectors to the lap. */
static void
test_tt_energy(void)
{
	static const char *const terms[] = {
		"e_aero_kWh", "e_roll_kWh", "e_grade_kWh", "e_inertia_kWh", "e_brake_kWh",
		"e_drive_loss_kWh", "e_motor_loss_kWh", "e_ctrl_loss_kWh", "e_batt_loss_kWh",
		"e_aux_kWh",
	};
	struct ev_params p;
	struct course c;
	struct ev_run *r;
	struct ev_err err;
	double sum = 0, tsec = 0, tlim = 0;
	size_t i;
	char nm[32];

	params_init(&p);
	ok(load_tt(&c, &p) == 0, "tt-mountain with its track and sectors");
	ok(ev_run_lap(&p, &c, NULL, "t", &r, &err) == 0, "TT lap");
	for (i = 0; i < sizeof terms / sizeof terms[0]; i++)
		sum += sc(r, terms[i]);
	near_rel(sum, sc(r, "energy_kWh"), 1e-9, "TT lap: the breakdown sums to the battery energy");
	for (i = 1; i <= 6; i++) {
		snprintf(nm, sizeof nm, "sector%zu_s", i);
		tsec += sc(r, nm);
	}
	near_rel(tsec, sc(r, "lap_time_s"), 1e-12, "the six sector times sum to the lap");
	for (i = 0; i < LIM__COUNT; i++) {
		snprintf(nm, sizeof nm, "t_%s_s", lap_limit_name[i]);
		tlim += sc(r, nm);
	}
	near_rel(tlim, sc(r, "lap_time_s"), 1e-12, "time limited by each constraint sums to the lap");
	ok(sc(r, "psi_lap") < 1 && sc(r, "psi_lap") > 0.5, "corners slow the lap: psi %.3f",
	    sc(r, "psi_lap"));
	printf("# TT lap %.1f s, %.2f km/h, %.3f kWh, vmax %.1f km/h\n", sc(r, "lap_time_s"),
	    sc(r, "avg_speed_kmh"), sc(r, "energy_kWh"), sc(r, "vmax_kmh"));
	run_free(r);
	course_free(&c);
	params_free(&p);
}

/* Curvature against named corners of tt_landmarks.csv. */
static void
test_landmarks(void)
{
	static const struct { const char *name; double r_max, turn_min; int right; } want[] = {
		{ "Quarter Bridge", 25, 90, 1 },	/* a right-hand hairpin at a roundabout */
		{ "Ramsey Hairpin", 25, 120, 0 },	/* the left-hand hairpin */
		{ "Governor's Bridge", 25, 0, 1 },	/* the tightest hairpin of the lap */
		{ "Windy Corner", 250, 40, 1 },	/* a long right-hander */
	};
	struct ev_params p;
	struct course c;
	FILE *f = fopen(LANDMARKS, "r");
	char line[512];
	size_t i, found = 0;

	if (f == NULL) {
		ok(1, "# SKIP %s not present", LANDMARKS);
		return;
	}
	params_init(&p);
	load_tt(&c, &p);
	near(c.geom->total_turn * 180 / M_PI, -360, 1, "a clockwise lap turns -360 deg");
	while (fgets(line, sizeof line, f) != NULL) {
		double x = atof(line), kmax = 0, turn = 0, s, reach;

		for (i = 0; i < sizeof want / sizeof want[0]; i++)
			if (strstr(line, want[i].name) != NULL)
				break;
		if (i == sizeof want / sizeof want[0])
			continue;
		found++;
		/* Approximate rows are good to about 0.3 mi: search wider there. */
		reach = strstr(line, "approx") ? 400 : 150;
		for (s = x - reach; s <= x + reach; s += 1) {
			double k = geom_kappa_at(&c, par(&p, P_CURVE_SMOOTH), s);

			kmax = fmax(kmax, fabs(k));
			if (fabs(s - x) <= 150)
				turn += k;
		}
		ok(1 / kmax < want[i].r_max, "%s: radius %.1f m below %g m", want[i].name,
		    1 / kmax, want[i].r_max);
		if (want[i].turn_min > 0)
			ok((want[i].right ? -turn : turn) * 180 / M_PI > want[i].turn_min,
			    "%s: turns %.0f deg %s", want[i].name, fabs(turn) * 180 / M_PI,
			    want[i].right ? "right" : "left");
	}
	fclose(f);
	ok(found == 4, "four named corners found in the landmarks");
	{
		struct geom_sharp sh[16];
		size_t n = geom_sharp_corners(&c, sh, 16), j, bc = 0;

		for (j = 0; j < n && j < 16; j++)
			bc += fabs(sh[j].x - 12395) < 100;
		ok(bc == 1, "Ballacraine's right angle between 72 m half-chords is listed as "
		    "under-resolved");
	}
	course_free(&c);
	params_free(&p);
}

/* The strategy: on the budget, never slower than the best single cap. */
static void
test_strategy(void)
{
	struct ev_params p;
	struct course c;
	struct lap_ctx *x;
	struct strat_result o;
	struct lap_sum s;
	struct lap_policy pol;
	struct ev_err err;
	double budget = 7.5 * 3.6e6;

	params_init(&p);
	set(&p, "lap.ds", "20");
	load_tt(&c, &p);
	x = lap_ctx_new(&p, &c, 1, &err);
	ok(strat_solve(x, budget, 1, 10, &o, &err) == 0 && o.feasible, "strategy for 7.5 kWh");
	ok(o.single.energy <= budget && o.single.energy > budget * (1 - 1e-5),
	    "single cap: energy %.6f kWh meets the budget", o.single.energy / 3.6e6);
	pol.cap = o.cap * 1.001;
	pol.sector_cap = NULL;
	lap_run(x, &pol, &s);
	ok(s.energy > budget, "a cap 0.1 %% higher exceeds the budget: the cap is the best single one");
	ok(o.sectors.time <= o.single.time && o.sectors.energy <= budget,
	    "per-sector caps: %.1f s, never slower than the single cap's %.1f s",
	    o.sectors.time, o.single.time);
	ok(strat_solve(x, 1 * 3.6e6, 0, 0, &o, &err) == 0 && !o.feasible, "1 kWh is infeasible");
	near_rel(o.missing, o.e_min - 1 * 3.6e6, 1e-12, "the missing energy is reported (%.3f kWh)",
	    o.missing / 3.6e6);
	lap_ctx_free(x);
	course_free(&c);
	params_free(&p);
}

static void
test_bad_input(void)
{
	struct course c;
	struct ev_err err;

	ok(geom_parse_segments("type,length_m,radius_m\nleft,10,0\n", 34, "s", &c, &err) != 0 &&
	    strstr(err.msg, "s:2: column radius_m") != NULL, "a corner without a radius: %s", err.msg);
	ok(geom_parse_segments("type,length_m,radius_m\nup,10,5\n", 31, "s", &c, &err) != 0 &&
	    strstr(err.msg, "expected straight, left or right") != NULL, "unknown type: %s",
	    err.msg);
}

int
main(void)
{
	src = getenv("srcdir") ? getenv("srcdir") : ".";
	test_circle();
	test_straight();
	test_braking();
	test_constpower();
	test_tt_energy();
	test_landmarks();
	test_strategy();
	test_bad_input();
	return tap_done();
}
