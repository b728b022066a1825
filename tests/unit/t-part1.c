/* Unit tests of part1: vehicle models, forward motor, courses, maps and design runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "course.h"
#include "design.h"
#include "motormap.h"
#include "params.h"
#include "results.h"
#include "tap.h"
#include "tparams.h"
#include "vehicle.h"

static double
res(const struct ev_run *r, const char *name)
{
	const struct ev_scalar *s = run_get(r, name);

	if (s == NULL) {
		printf("# no result %s\n", name);
		return NAN;
	}
	return s->v;
}

/* The e_* terms of a run, added up. */
static double
breakdown(const struct ev_run *r)
{
	static const char *const t[] = { "e_aero_kWh", "e_roll_kWh", "e_grade_kWh",
		"e_inertia_kWh", "e_brake_kWh", "e_drive_loss_kWh", "e_motor_loss_kWh",
		"e_ctrl_loss_kWh", "e_batt_loss_kWh", "e_aux_kWh", NULL };
	double s = 0;
	int i;

	for (i = 0; t[i]; i++)
		s += res(r, t[i]);
	return s;
}

/* 2.18 solved directly by Newton's method from zero current. */
static double
newton_current(double vbn, double rb, double p)
{
	double i = 0;
	int k;

	for (k = 0; k < 100; k++)
		i -= (vbn * i - i * i * rb - p) / (vbn - 2 * i * rb);
	return i;
}

static void
test_battery(void)
{
	double i, vbn = 99, rb = 0.01;

	ok(ev_battery_current(vbn, rb, 30e3, &i) == 0, "2.19: 30 kW from 99 V, 10 mohm is feasible");
	near_rel(i, newton_current(vbn, rb, 30e3), 1e-12, "2.19 equals a direct solve of 2.18");
	/* The textbook form of 2.19. */
	near_rel(i, vbn / (2 * rb) - sqrt(vbn * vbn - 4 * rb * 30e3) / (2 * rb), 1e-9,
	    "2.19 textbook form agrees");
	near_rel(vbn * i - i * i * rb, 30e3, 1e-12, "the current satisfies 2.18");
	ok(ev_battery_current(vbn, rb, -5e3, &i) == 0 && i < 0, "charging gives a negative current");
	near_rel(vbn * i - i * i * rb, -5e3, 1e-12, "charging current satisfies 2.18");
	ok(ev_battery_current(vbn, rb, vbn * vbn / (4 * rb) * 1.01, &i) == -1,
	    "a demand above V^2/4R is infeasible");
	near(i, vbn / (2 * rb), 1e-9, "infeasible: the current of maximum power, V/2R");
}

static void
test_backward_step(void)
{
	struct ev_params p;
	struct ev_vehicle v;
	struct ev_bstep s;
	struct ev_err e;
	double m = 311, mw = 20, rw = 0.315, z = 53.0 / 16, g = 9.81, beta = atan(0.05);
	double fw, tau, om, pe, ib, vbn = 30 * 3.3;

	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	ok(ev_vehicle_init(&v, &p, &e) == 0, "vehicle init");
	ev_backward_eval(&v, 20, 0.5, 0.05, 0.9, 100, &s);
	/* By hand: eq. 2.3, 2.12, 2.13, 2.15, 2.19 with the ttzero2011 values. */
	fw = m * 0.5 + 0.5 * 1.225 * 0.41 * 400 + m * g * 0.025 * cos(beta) + m * g * sin(beta);
	tau = (mw / 2 * 0.5 + fw) * rw / (z * 0.95);
	om = z * 20 / rw;
	pe = (mw / 2 * 0.5 + fw) * 20 / (0.95 * 0.90 * 0.95);
	ib = (vbn - sqrt(vbn * vbn - 4 * (30.0 / 6 * 0.002) * (pe + 100))) / (2 * 30.0 / 6 * 0.002);
	near_rel(s.f_w, fw, 1e-12, "backward step: F_w (2.3) = %.6g N", fw);
	near_rel(s.tau_m, tau, 1e-12, "backward step: tau_m (2.12) = %.6g N m", tau);
	near_rel(s.omega_m, om, 1e-12, "backward step: omega_m (2.13)");
	near_rel(s.p_elec, pe, 1e-12, "backward step: P_b (2.15) = %.6g W", pe);
	near_rel(s.i_b, ib, 1e-9, "backward step: I_b (2.19) = %.6g A", ib);
	near_rel(s.p_bn, vbn * ib, 1e-9, "backward step: P_bn (2.20)");
	ev_vehicle_free(&v);
	params_free(&p);
}

static void
test_forward_motor(void)
{
	struct ev_params p;
	struct ev_vehicle v;
	struct ev_fstep f;
	double speeds[] = { 0, 10, 30, 39 }, emf;
	int k;

	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	vehicle(&p, &v);
	for (k = 0; k < 4; k++) {
		ev_forward_motor(&v, speeds[k], 1, 0.9, &f);
		emf = 53.0 / 16 * speeds[k] / 0.315 / (42 * 2 * M_PI / 60);
		near_rel(0.95 * f.v_b * f.i_b, f.v_m * f.i_m, 1e-9, "v=%g: 2.30 holds", speeds[k]);
		near(f.v_m - f.i_m * 0.0075, emf, 1e-9, "v=%g: 2.32 holds", speeds[k]);
		near(99 - f.i_b * 0.01, f.v_b, 1e-9, "v=%g: 2.33 holds", speeds[k]);
		if (f.mode == 1)
			near(f.i_m, 540, 1e-9, "v=%g: current-limited at I_limit (2.34)", speeds[k]);
		else
			near(f.i_m, f.i_b, 1e-9, "v=%g: voltage-limited I_m = I_b (2.35)", speeds[k]);
	}
	ev_forward_motor(&v, 0, 1, 0.9, &f);
	ok(f.mode == 1, "at rest the drive is current-limited");
	ev_forward_motor(&v, 39, 1, 0.9, &f);
	ok(f.mode == 2, "at 39 m/s it is voltage-limited");
	/* Voltage-limited closed form at 39 m/s. */
	emf = 53.0 / 16 * 39 / 0.315 / (42 * 2 * M_PI / 60);
	near_rel(f.i_m, (0.95 * 99 - emf) / (0.95 * 0.01 + 0.0075), 1e-12,
	    "voltage-limited current (eta V_bn - E)/(eta R_b + R_m)");
	ev_forward_motor(&v, 20, 0.5, 0.9, &f);
	near(f.i_m, 270, 1e-9, "throttle 0.5 halves the current limit");
	ev_vehicle_free(&v);
	/*
	 * p_motor_max 20 kW: at 20 m/s, omega = 53/16 20 / 0.315 = 210.3 rad/s, and the
	 * current limit would give 0.207 540 omega = 23.5 kW; the controller holds
	 * 20 kW with I = 20e3 / (0.207 omega). At 5 m/s (5.9 kW) it is not reached.
	 */
	setp(&p, P_P_MOTOR_MAX, "20");
	vehicle(&p, &v);
	ev_forward_motor(&v, 20, 1, 0.9, &f);
	ok(f.mode == 3, "p_motor_max 20 kW: at 20 m/s power-limited (mode 3)");
	near_rel(f.i_m, 20e3 / (0.207 * 53.0 / 16 * 20 / 0.315), 1e-12,
	    "power-limited current P_max / (K_tau omega)");
	near_rel(f.p_motor_out, 20e3, 1e-12, "power-limited: shaft power is p_motor_max");
	near_rel(0.95 * f.v_b * f.i_b, f.v_m * f.i_m, 1e-9, "power-limited: 2.30 holds");
	near(99 - f.i_b * 0.01, f.v_b, 1e-9, "power-limited: 2.33 holds");
	ev_forward_motor(&v, 20, 0.5, 0.9, &f);
	ok(f.mode == 1 && fabs(f.i_m - 270) < 1e-9,
	    "throttle 0.5 (11.8 kW) stays below the power limit: current-limited at 270 A");
	ev_forward_motor(&v, 5, 1, 0.9, &f);
	ok(f.mode == 1 && fabs(f.i_m - 540) < 1e-9, "at 5 m/s (5.9 kW) current-limited at 540 A");
	ev_forward_motor(&v, 39, 1, 0.9, &f);
	/* Back-EMF 93.3 V of 94.05: (94.05 - 93.3) / 0.017 = 47 A, 4 kW. */
	ok(f.mode == 2 && f.p_motor_out < 5e3,
	    "at 39 m/s the pack voltage binds before the power limit (%.3g kW)",
	    f.p_motor_out / 1e3);
	ev_vehicle_free(&v);
	setp(&p, P_P_MOTOR_MAX, "1000");
	/*
	 * motor_rpm_max 3000 rpm (314.16 rad/s): the limiter's current falls from 540 A
	 * at 98 % (307.88 rad/s) to 0 at the limit. omega = 53/16 v / 0.315, so 99 % is
	 * v = 0.99 314.16 0.315 / 3.3125 = 29.576 m/s: half the current, 270 A.
	 */
	setp(&p, P_MOTOR_RPM_MAX, "3000");
	vehicle(&p, &v);
	ev_forward_motor(&v, 0.99 * 3000 * 2 * M_PI / 60 * 0.315 / (53.0 / 16), 1, 0.9, &f);
	ok(f.mode == 4, "motor_rpm_max 3000: at 99 %% of it speed-limited (mode 4)");
	near(f.i_m, 270, 1e-6, "at 99 %% of the limit half of I_limit (%.6g A)", f.i_m);
	ev_forward_motor(&v, 3000 * 2 * M_PI / 60 * 0.315 / (53.0 / 16), 1, 0.9, &f);
	ok(f.i_m == 0 && f.tau_m == 0, "at the limit no current, no torque");
	ev_forward_motor(&v, 0.97 * 3000 * 2 * M_PI / 60 * 0.315 / (53.0 / 16), 1, 0.9, &f);
	ok(f.mode == 1 && fabs(f.i_m - 540) < 1e-9, "at 97 %% of the limit current-limited, 540 A");
	ev_vehicle_free(&v);
	setp(&p, P_MOTOR_RPM_MAX, "100000");
	/*
	 * mc_allon drop (Sec. 2.1.2 footnote 1): all on, V_m = V_b - V_d and I_m = I_b,
	 * so with 2.32-2.33 I = (V_bn - V_d - E) / (R_b + R_m); the drop's loss V_d I
	 * is the controller's.
	 */
	setp(&p, P_MC_ALLON, "drop");
	setp(&p, P_MC_VDROP, "1.5");
	vehicle(&p, &v);
	ev_forward_motor(&v, 39, 1, 0.9, &f);
	ok(f.mode == 2, "drop: at 39 m/s voltage-limited");
	near_rel(f.i_m, (99 - 1.5 - emf) / (0.01 + 0.0075), 1e-12,
	    "drop: voltage-limited current (V_bn - V_d - E)/(R_b + R_m)");
	near(f.v_m, f.v_b - 1.5, 1e-9, "drop: V_m = V_b - V_d");
	near(f.i_m, f.i_b, 1e-12, "drop: I_m = I_b");
	near_rel(ev_allon_voltage(&v, 99), 97.5, 1e-15, "drop: all-on voltage of 99 V is 97.5 V");
	ev_forward_motor(&v, 0, 1, 0.9, &f);
	near_rel(0.95 * f.v_b * f.i_b, f.v_m * f.i_m, 1e-9,
	    "drop: current-limited, eta_mc still the switching efficiency (2.30)");
	ev_vehicle_free(&v);
	params_free(&p);
}

/* Independent top speed: voltage-limited wheel force meets road load (bisection). */
static double
hand_vmax(void)
{
	double lo = 1, hi = 60;
	int k;

	for (k = 0; k < 200; k++) {
		double v = 0.5 * (lo + hi), emf = 53.0 / 16 * v / 0.315 / (42 * 2 * M_PI / 60);
		double i = fmin(540, (0.95 * 99 - emf) / (0.95 * 0.01 + 0.0075));
		double f = 53.0 / 16 * 0.95 * 0.207 * i / 0.315;
		double d = 0.5 * 1.225 * 0.41 * v * v + 311 * 9.81 * 0.025;

		if (f > d)
			lo = v;
		else
			hi = v;
	}
	return lo * 3.6;
}

static void
test_fullthrottle(void)
{
	struct ev_params p;
	struct ev_run *r, *r2;
	struct ev_err e;
	double vm;

	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	ok(ev_run_fullthrottle(&p, 0, "t", &r, &e) == 0, "full throttle runs");
	vm = hand_vmax();
	near_rel(res(r, "vmax_kmh"), vm, 0.005, "full-throttle top speed %.2f km/h within 0.5 %% "
	    "of the power balance", vm);
	near_rel(res(r, "vmax_curve_kmh"), vm, 1e-6, "curve intersection = hand power balance");
	near_rel(res(r, "energy_kWh"), breakdown(r), 1e-9, "full-throttle breakdown sums to energy");
	ok(run_series_find(r, "curve_v")->n == run_series_find(r, "curve_p_drag")->n,
	    "curve series have equal lengths");
	/* Halving the time step (default pack, LiFePO4 curve). */
	run_free(r);
	params_free(&p);
	params_init(&p);
	ev_run_fullthrottle(&p, 0, "t", &r, &e);
	p.v[P_DT] /= 2;
	ev_run_fullthrottle(&p, 0, "t", &r2, &e);
	near_rel(res(r2, "vmax_kmh"), res(r, "vmax_kmh"), 0.005, "dt/2 changes vmax < 0.5 %%");
	near_rel(res(r2, "t_0_60mph_s"), res(r, "t_0_60mph_s"), 0.005,
	    "dt/2 changes t_0_60mph_s < 0.5 %% (%.3f s)", res(r, "t_0_60mph_s"));
	ok(run_get(r, "t_0_90mph_s") == NULL, "90 mph is above vmax: not reported");
	/* The 1000 kW default is never reached: the numbers of the thesis' bike stand. */
	near_rel(res(r, "t_0_60mph_s"), 8.806845326, 1e-9,
	    "p_motor_max not reached: t_0_60mph_s 8.806845326 s as before the power limit");
	near(res(r, "power_limited_s"), 0, 0, "p_motor_max not reached: power_limited_s 0");
	near(res(r, "speed_limited_s"), 0, 0, "motor_rpm_max not reached: speed_limited_s 0");
	run_free(r);
	run_free(r2);
	/* A 3000 rpm limit: 3000 rpm is 29.875 m/s = 107.55 km/h at the wheel. */
	setp(&p, P_MOTOR_RPM_MAX, "3000");
	ev_run_fullthrottle(&p, 0, "t", &r2, &e);
	ok(res(r2, "vmax_kmh") < 107.55 && res(r2, "vmax_kmh") > 0.98 * 107.55,
	    "motor_rpm_max 3000: vmax %.3f km/h within the limiter's 2 %% band below 107.55",
	    res(r2, "vmax_kmh"));
	near_rel(res(r2, "vmax_curve_kmh"), res(r2, "vmax_kmh"), 1e-3,
	    "the curve's top speed agrees (%.3f km/h)", res(r2, "vmax_curve_kmh"));
	ok(res(r2, "speed_limited_s") > 0, "and the run reaches the limiter");
	near_rel(res(r2, "energy_kWh"), breakdown(r2), 1e-9, "speed-limited breakdown sums to energy");
	run_free(r2);
	setp(&p, P_MOTOR_RPM_MAX, "100000");
	/* A 20 kW cap: the peak is 20 kW and the run is slower to 60 mph. */
	setp(&p, P_P_MOTOR_MAX, "20");
	ev_run_fullthrottle(&p, 0, "t", &r, &e);
	near_rel(res(r, "peak_motor_power_kW"), 20, 1e-12,
	    "p_motor_max 20 kW: peak_motor_power_kW 20 (was 43)");
	ok(res(r, "max_motor_power_kW") <= 20 * (1 + 1e-12),
	    "p_motor_max 20 kW: the power curve stays at or below 20 kW");
	ok(res(r, "power_limited_s") > 5, "p_motor_max 20 kW: power-limited for %.2f s",
	    res(r, "power_limited_s"));
	ok(res(r, "t_0_60mph_s") > 8.806845326 + 1, "p_motor_max 20 kW: 0-60 mph slower "
	    "(%.3f s)", res(r, "t_0_60mph_s"));
	near_rel(res(r, "energy_kWh"), breakdown(r), 1e-9, "power-limited breakdown sums to energy");
	run_free(r);
	params_free(&p);
}

static void
test_constspeed_flat(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r;
	struct ev_err e;
	double v = 100 / 3.6, f, pb, rb = 30.0 / 6 * 0.002, vbn = 99, i, want;

	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	setp(&p, P_AUX_POWER, "300");
	ok(course_flat(10e3, &c, &e) == 0, "flat course");
	ok(ev_run_constspeed(&p, &c, v, "t", &r, &e) == 0, "constant speed runs");
	/* Closed form: road force x distance through the efficiencies, plus battery loss. */
	f = 0.5 * 1.225 * 0.41 * v * v + 311 * 9.81 * 0.025;
	pb = f * v / (0.95 * 0.90 * 0.95) + 300;
	i = (vbn - sqrt(vbn * vbn - 4 * rb * pb)) / (2 * rb);
	want = vbn * i * (10e3 / v) / 3.6e6;
	near_rel(res(r, "energy_kWh"), want, 1e-9, "flat constant speed = closed form %.6f kWh", want);
	near_rel(res(r, "energy_kWh"), breakdown(r), 1e-9, "breakdown sums to energy (1e-9)");
	near_rel(res(r, "e_batt_loss_kWh"), i * i * rb * (10e3 / v) / 3.6e6, 1e-9,
	    "battery loss I^2 R t");
	near_rel(res(r, "time_s"), 360, 1e-12, "10 km at 100 km/h takes 360 s");
	near_rel(res(r, "avg_speed_braking_kmh"), 82, 1e-12, "psi_speed 0.82: 82 km/h (2.57)");
	near_rel(res(r, "braking_ke_kWh"), 50 * 0.5 * 311 * (pow(150 / 3.6, 2) -
	    pow(100 / 3.6, 2)) / 3.6e6, 1e-12, "braking KE (2.61)");
	near_rel(ev_braking_ke(300, 50, 150 / 3.6, 100 / 3.6) / 3.6e6, 2.00939, 1e-5,
	    "2.61 with the thesis' n=50, m=300: 2.009 kWh");
	run_free(r);
	course_free(&c);
	params_free(&p);
}

/* A closed lap with regen 1 and lossless drivetrain equals the flat course. */
static void
test_closed_lap(void)
{
	struct ev_params p;
	struct course lap, flat;
	struct ev_run *r1, *r2;
	struct ev_err e;
	double *x = malloc(401 * sizeof *x), *zz = malloc(401 * sizeof *zz);
	char *csv, *q;
	size_t k;

	q = csv = malloc(401 * 40 + 40);
	q += sprintf(q, "distance_m,elevation_m\n");
	for (k = 0; k <= 400; k++)
		q += sprintf(q, "%zu,%.6f\n", k * 25, 100 + 40 * sin(2 * M_PI * (double)k / 400) +
		    15 * sin(6 * M_PI * (double)k / 400));
	ok(course_parse_csv(csv, strlen(csv), "lap.csv", &lap, &e) == 0, "lap CSV parses");
	ok(lap.closed, "the lap is closed");
	course_flat(10e3, &flat, &e);
	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	setp(&p, P_ETA_D, "1");
	setp(&p, P_ETA_M, "1");
	setp(&p, P_ETA_MC, "1");
	setp(&p, P_REGEN_EFF, "1");
	setp(&p, P_R_CELL, "0");
	setp(&p, P_CRR, "0");
	setp(&p, P_COURSE_GRADE_MAX, "0");
	setp(&p, P_SOC_INIT, "90");
	ev_run_constspeed(&p, &lap, 15, "t", &r1, &e);
	ev_run_constspeed(&p, &flat, 15, "t", &r2, &e);
	near_rel(res(r1, "energy_kWh"), res(r2, "energy_kWh"), 1e-9,
	    "closed lap = flat course energy (%.6f kWh)", res(r2, "energy_kWh"));
	ok(res(r1, "regen_kWh") > 0.01, "the lap regenerated on its descents");
	near_rel(res(r1, "energy_kWh"), breakdown(r1), 1e-9, "lap breakdown sums to energy");
	/* With rolling resistance cos(beta) < 1 makes the lap a little cheaper. */
	run_free(r1);
	run_free(r2);
	setp(&p, P_CRR, "0.025");
	ev_run_constspeed(&p, &lap, 25, "t", &r1, &e);
	ev_run_constspeed(&p, &flat, 25, "t", &r2, &e);
	ok(res(r1, "energy_kWh") < res(r2, "energy_kWh") &&
	    res(r1, "energy_kWh") > res(r2, "energy_kWh") * 0.999, "with C_rr: lap within 0.1 %% below flat");
	run_free(r1);
	run_free(r2);
	course_free(&lap);
	course_free(&flat);
	params_free(&p);
	free(csv);
	free(x);
	free(zz);
}

static void
test_course(void)
{
	const char *gpx = "<?xml version=\"1.0\"?><gpx><trk><trkseg>\n"
	    "<trkpt lat=\"54.0\" lon=\"-4.5\"><ele>10</ele></trkpt>\n"
	    "<trkpt lat=\"54.001\" lon=\"-4.5\"><ele>20</ele></trkpt>\n"
	    "<trkpt lon=\"-4.499\" lat=\"54.001\"><ele>15.5</ele></trkpt>\n"
	    "</trkseg></trk></gpx>\n";
	const char *badcsv = "distance_m,elevation_m\n0,1\n5,2\n5,3\n";
	const char *ramp = "distance_m,elevation_m\n0,0\n100,5\n200,10\n300,15\n400,20\n";
	const char *noele = "<gpx><trkpt lat=\"1\" lon=\"2\"></trkpt></gpx>";
	struct course c;
	struct course_stats st;
	struct ev_err e;
	double d1 = 6371000 * 0.001 * M_PI / 180;
	double d2 = 2 * 6371000 * asin(cos(54.001 * M_PI / 180) * sin(0.0005 * M_PI / 180));

	ok(course_parse_gpx(gpx, strlen(gpx), "t.gpx", &c, &e) == 0, "GPX parses");
	ok(c.n == 3, "GPX: 3 points");
	near_rel(c.x[1], d1, 1e-9, "haversine north 0.001 deg = %.4f m", d1);
	near_rel(c.x[2] - c.x[1], d2, 1e-9, "haversine east along 54.001 N = %.4f m", d2);
	near(c.z[2], 15.5, 1e-12, "GPX elevation");
	course_free(&c);
	ok(course_parse_gpx(noele, strlen(noele), "x.gpx", &c, &e) == -1 &&
	    strstr(e.msg, "no <ele>") != NULL, "GPX without <ele> refused: %s", e.msg);
	ok(course_parse_csv(ramp, strlen(ramp), "r.csv", &c, &e) == 0, "ramp CSV parses");
	course_prepare(&c, 100, 0);
	near(course_seg_grade(&c, 1), 0.05 / sqrt(1 - 0.05 * 0.05), 1e-12,
	    "smoothing keeps an interior ramp's grade");
	course_stats(&c, &st);
	near(st.length, 400, 1e-12, "ramp length");
	course_prepare(&c, 0, 0.03);
	near(course_seg_grade(&c, 0), 0.03, 1e-12, "grade clamp at 3 %%");
	course_free(&c);
	ok(course_parse_csv(badcsv, strlen(badcsv), "b.csv", &c, &e) == -1 &&
	    strstr(e.msg, "b.csv:4") != NULL, "non-increasing distance names the line: %s", e.msg);
}

static void
test_motor_map(void)
{
	const char *badmap = "t,0,1000\n0,0.5,1.5\n1,0.5,0.5\n";
	const char *txt = "torque_Nm,0,1000,2000\n0,0.5,0.6,0.7\n100,0.7,0.8,0.9\n";
	struct ev_motor_map m;
	struct ev_err e;
	double eta;

	ok(ev_motor_map_parse(txt, strlen(txt), "m.csv", &m, &e) == 0, "motor map parses");
	ok(ev_motor_map_eval(&m, 50, 500 * 2 * M_PI / 60, &eta, &e) == 0, "inside the map");
	near(eta, 0.65, 1e-12, "bilinear at the cell centre: 0.65");
	ev_motor_map_eval(&m, 25, 1500 * 2 * M_PI / 60, &eta, &e);
	/* ft = 0.25, fw = 0.5 in the cell 1000-2000 rpm, 0-100 N m. */
	near(eta, 0.75 * 0.5 * 0.6 + 0.75 * 0.5 * 0.7 + 0.25 * 0.5 * 0.8 + 0.25 * 0.5 * 0.9, 1e-12,
	    "bilinear at (25 N m, 1500 rpm)");
	ok(ev_motor_map_eval(&m, 150, 100, &eta, &e) == -1 && strstr(e.msg, "outside") != NULL,
	    "outside the table is an error: %s", e.msg);
	near(eta, 0.7 + (0.8 - 0.7) * (100 / (1000 * 2 * M_PI / 60)), 1e-12, "edge value outside");
	ev_motor_map_free(&m);
	ok(ev_motor_map_parse(badmap, strlen(badmap), "bad.csv", &m, &e) == -1 &&
	    strstr(e.msg, "bad.csv:2") != NULL, "efficiency > 1 refused: %s", e.msg);
}

static void
test_constpower_size(void)
{
	struct ev_params p;
	struct course c;
	struct ev_run *r, *cp;
	struct ev_err e;
	const char *hill = "distance_m,elevation_m\n0,0\n2000,60\n4000,0\n6000,30\n8000,0\n";

	params_init(&p);
	course_parse_csv(hill, strlen(hill), "hill.csv", &c, &e);
	ok(ev_run_constpower(&p, &c, 30e3, "t", &cp, &e) == 0, "constant power from rest runs");
	ok(res(cp, "time_s") > 0 && isfinite(res(cp, "energy_kWh")), "no NaN from the standing start");
	near_rel(res(cp, "energy_kWh"), breakdown(cp), 1e-9, "constant-power breakdown sums");
	run_free(cp);
	ok(ev_run_size(&p, &c, 120 / 3.6, "t", &r, &e) == 0, "size 120 km/h runs: %s",
	    r ? "" : e.msg);
	ok(res(r, "energy_low_kWh") < res(r, "energy_high_kWh"), "lower bound below upper bound");
	near_rel(res(r, "energy_mean_kWh"), 0.5 * (res(r, "energy_low_kWh") +
	    res(r, "energy_high_kWh")), 1e-12, "mean of the bounds");
	near_rel(res(r, "speed_low_kmh"), 120 / 0.82, 1e-12, "constant speed 120/psi_speed (2.60)");
	ev_run_constpower(&p, &c, res(r, "motor_power_kW") * 1e3, "t", &cp, &e);
	near_rel(res(cp, "avg_speed_kmh"), 120 / 0.80, 1e-6,
	    "the solved motor power gives average 120/psi_power");
	run_free(cp);
	run_free(r);
	course_free(&c);
	params_free(&p);
}

static void
test_curves(void)
{
	struct ev_params p;
	struct ev_run *r;
	struct ev_err e;
	double aux[2] = { 0, 2000 }, b = 10 * M_PI / 180, vt;

	params_init(&p);
	ok(ev_curve_terminal(&p, 0, 20, 1, "t", &r, &e) == 0, "terminal curve");
	vt = sqrt(311 * 9.81 * (sin(b) - 0.025 * cos(b)) / (0.5 * 1.225 * 0.41)) * 3.6;
	near_rel(res(r, "v_terminal_10deg_kmh"), vt, 1e-12, "terminal speed at 10 deg = %.2f km/h", vt);
	near(run_series_find(r, "v_terminal")->v[1], 0, 0, "1 deg is below the rolling onset: 0");
	run_free(r);
	setp(&p, P_OCV_CURVE, "0:3.3");
	ok(ev_curve_consumption(&p, aux, 2, 10 / 3.6, 150 / 3.6, 1 / 3.6, "t", &r, &e) == 0,
	    "consumption curve");
	/* Without battery loss the optimum of (F v / eta + P_a) / v is sqrt(P_a eta / (k)). */
	ok(run_series_find(r, "wh_per_km_aux_2000W") != NULL, "series per aux load");
	{
		double k = 0.5 * 1.225 * 0.41, eta = 0.95 * 0.90 * 0.95;
		double vopt = cbrt(2000 * eta / (2 * k)) * 3.6;

		near_rel(res(r, "v_opt_kmh_aux_2000W"), vopt, 0.01,
		    "range-optimal speed with 2 kW aux ~ cbrt(P_a eta / 2k) = %.1f km/h", vopt);
	}
	run_free(r);
	params_free(&p);
}

int
main(void)
{
	test_battery();
	test_backward_step();
	test_forward_motor();
	test_fullthrottle();
	test_constspeed_flat();
	test_closed_lap();
	test_course();
	test_motor_map();
	test_constpower_size();
	test_curves();
	return tap_done();
}
