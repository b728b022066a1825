/* The full-throttle run of thesis Sec. 2.2 (forward-looking) and its top speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cancel.h"
#include "design-internal.h"
#include "xalloc.h"

/* Motor output power available at full throttle s at speed v, W. */
static double
avail_power(const struct ev_vehicle *veh, double v, double s, double soc,
    struct ev_fstep *f)
{
	ev_forward_motor(veh, v, s, soc, f);
	return f->p_motor_out;
}

/* Crossing time of speed target between samples (t0, v0) and (t1, v1). */
static double
cross_time(double t0, double v0, double t1, double v1, double target)
{
	return v1 > v0 ? t0 + (t1 - t0) * (target - v0) / (v1 - v0) : t1;
}

/*
 * Top speed at throttle s where the traction force meets the road load on grade,
 * by bisection below the no-load speed v_noload (m/s).
 */
double
ev_top_speed(const struct ev_vehicle *veh, double v_noload, double s, double soc,
    double grade)
{
	double lo = 0, hi = v_noload;
	struct ev_fstep f;
	int i;

	for (i = 0; i < 200 && hi - lo > 1e-12 * v_noload; i++) {
		double mid = 0.5 * (lo + hi);

		avail_power(veh, mid, s, soc, &f);
		if (f.f_trac > ev_road_force(veh, mid, grade))
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

/*
 * Speed with no load at all on the motor: the all-on voltage times K_theta, or the
 * speed limit (motor_rpm_max) if lower, m/s.
 */
double
ev_noload_speed(const struct ev_vehicle *veh, double soc)
{
	return fmin(ev_allon_voltage(veh, ev_pack_ocv(veh, soc)) * veh->k_theta,
	    veh->omega_max) * veh->r_w / veh->z;
}

static const struct run_schema_row fullthrottle_rows[] = {
	{ "vmax_kmh", "km/h", "highest speed reached" },
	{ "vmax_curve_kmh", "km/h", "top speed where drive and road force meet" },
	{ "v_noload_kmh", "km/h", "the motor's no-load speed at the wheels" },
	{ "t_0_*_s", "s", "time from standstill to 60/90/100 mph, 100/144 km/h" },
	{ "peak_motor_power_kW", "kW", "highest motor power of the run" },
	{ "max_motor_power_kW", "kW", "highest motor power available on the way" },
	{ "peak_motor_current_A", "A", "highest motor current" },
	{ "peak_battery_current_A", "A", "highest battery current" },
	{ "current_limited_s", "s", "time spent at the current limit" },
	{ "power_limited_s", "s", "time spent at the motor-power limit (p_motor_max)" },
	{ "speed_limited_s", "s", "time spent at the motor's speed limiter (motor_rpm_max)" },
	ENERGY_ROWS,
	RUN_SCHEMA_END
};
const struct run_schema ev_fullthrottle_schema = { "fullthrottle", "acceleration at full "
	"throttle from standstill (run fullthrottle)", fullthrottle_rows };

int
ev_run_fullthrottle(const struct ev_params *p, double duration, const char *title,
    struct ev_run **out, struct ev_err *err)
{
	static const struct { const char *name; double v; } marks[] = {
		{ "t_0_60mph_s", 60 * MPH }, { "t_0_90mph_s", 90 * MPH },
		{ "t_0_100kmh_s", 100 / KMH }, { "t_0_100mph_s", 100 * MPH },
		{ "t_0_144kmh_s", 144 / KMH },	/* Table 4.2's row */
	};
	struct ev_series *s_t, *s_x, *s_v, *s_a, *s_im, *s_ib, *s_vb, *s_pb, *s_pm, *s_pd,
	    *s_mode, *c_v, *c_pm, *c_pw, *c_pd;
	double t_mark[sizeof marks / sizeof marks[0]];
	double dt = par(p, P_DT), s = par(p, P_THROTTLE), grade = par(p, P_GRADE);
	double tmax = duration > 0 ? duration : par(p, P_FT_DURATION);
	double amin = par(p, P_FT_ACCEL_MIN), v = 0, vmax = 0, pm_peak = 0;
	double im_peak = 0, ib_peak = 0, v_noload, lo, avail_max = 0;
	int semi = (int)par(p, P_INTEGRATOR) == PC_INTEGRATOR_SEMI_IMPLICIT, cl_steps = 0;
	int pl_steps = 0, sl_steps = 0;
	int slowed = 0;	/* steps slowing down at full throttle after the first second */
	struct ev_vehicle veh;
	struct ev_energy e;
	struct ev_fstep f;
	struct ev_run *r;
	size_t i, j;

	*out = NULL;
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	if (ev_forward_check(&veh, err) != 0) {
		ev_vehicle_free(&veh);
		return -1;
	}
	r = run_new("fullthrottle", title);
	run_use_schema(r, &ev_fullthrottle_schema);
	ev_reserve_series(r, 15);
	s_t = run_series(r, "t", "s");
	s_x = run_series(r, "x", "m");
	s_v = run_series(r, "v", "km/h");
	s_a = run_series(r, "a", "m/s^2");
	s_im = run_series(r, "i_m", "A");
	s_ib = run_series(r, "i_b", "A");
	s_vb = run_series(r, "v_b", "V");
	s_pb = run_series(r, "p_b", "kW");
	s_pm = run_series(r, "p_m", "kW");
	s_pd = run_series(r, "p_drag", "kW");
	s_mode = run_series(r, "mode", "");
	for (j = 0; j < sizeof marks / sizeof marks[0]; j++)
		t_mark[j] = -1;
	ev_energy_start(&e, par(p, P_SOC_INIT));
	for (;;) {
		struct ev_bstep b;
		double a, v1, pd;

		ev_forward_motor(&veh, v, s, e.soc, &f);
		a = ev_forward_accel(&veh, &f, v, grade);			/* 2.24 */
		if (v <= 0 && a < 0)
			a = 0;	/* at rest the brakes (or the ground) hold it */
		pd = ev_road_force(&veh, v, grade) * v;
		series_push(s_t, e.t);
		series_push(s_x, e.x);
		series_push(s_v, v * KMH);
		series_push(s_a, a);
		series_push(s_im, f.i_m);
		series_push(s_ib, f.i_b);
		series_push(s_vb, f.v_b);
		series_push(s_pb, f.v_bn * f.i_b / 1e3);
		series_push(s_pm, f.p_motor_out / 1e3);
		series_push(s_pd, pd / 1e3);
		series_push(s_mode, f.mode);
		cl_steps += f.mode == 1;
		pl_steps += f.mode == 3;
		sl_steps += f.mode == 4;
		pm_peak = fmax(pm_peak, f.p_motor_out);
		im_peak = fmax(im_peak, f.i_m);
		ib_peak = fmax(ib_peak, f.i_b);
		slowed += duration <= 0 && e.t > 1 && a < -amin;
		if (e.t >= tmax - 1e-9 || (duration <= 0 && e.t > 1 && fabs(a) < amin) ||
		    e.steps > MAX_STEPS)
			break;
		/* This step's power flow, so the energy breakdown sums to V_bn I_b (2.36). */
		memset(&b, 0, sizeof b);
		b.p_aero = 0.5 * veh.rho * veh.cda * (v + veh.wind) * fabs(v + veh.wind) * v;
		b.p_roll = veh.m * veh.g * veh.crr * cos(atan(grade)) * v;
		b.p_grade = veh.m * veh.g * sin(atan(grade)) * v;
		b.p_inertia = f.f_trac * v - b.p_aero - b.p_roll - b.p_grade;
		b.p_wheel = f.f_trac * v;
		b.p_motor_out = f.p_motor_out;
		b.loss_drive = f.p_motor_out - b.p_wheel;
		b.loss_motor = f.v_m * f.i_m - f.p_motor_out;
		b.loss_ctrl = f.v_b * f.i_b - f.v_m * f.i_m;
		b.loss_batt = f.i_b * f.i_b * veh.r_b;
		b.p_bn = f.v_bn * f.i_b;
		b.i_b = f.i_b;
		b.infeasible = f.infeasible;
		v1 = fmax(v + a * dt, 0);					/* 2.25 */
		ev_energy_add(&e, &veh, &b, dt, (semi ? v1 : v) * dt);		/* 2.26 */
		for (j = 0; j < sizeof marks / sizeof marks[0]; j++)
			if (t_mark[j] < 0 && v < marks[j].v && v1 >= marks[j].v)
				t_mark[j] = cross_time(e.t - dt, v, e.t, v1, marks[j].v);
		v = v1;
		vmax = fmax(vmax, v);
	}
	/* Fig. 2.9a: available motor power and drag power versus speed, at the start SOC. */
	c_v = run_series(r, "curve_v", "km/h");
	c_pm = run_series(r, "curve_p_motor", "kW");
	c_pw = run_series(r, "curve_p_wheel", "kW");
	c_pd = run_series(r, "curve_p_drag", "kW");
	v_noload = ev_noload_speed(&veh, par(p, P_SOC_INIT));
	for (i = 0; i <= 200; i++) {
		double vc = v_noload * (double)i / 200;
		double pm = avail_power(&veh, vc, s, par(p, P_SOC_INIT), &f);

		series_push(c_v, vc * KMH);
		series_push(c_pm, pm / 1e3);
		series_push(c_pw, veh.eta_d * pm / 1e3);
		series_push(c_pd, ev_road_force(&veh, vc, grade) * vc / 1e3);
		avail_max = fmax(avail_max, pm);
	}
	lo = ev_top_speed(&veh, v_noload, s, par(p, P_SOC_INIT), grade);
	/*
	 * From rest at full throttle the speed rises to the top speed and settles,
	 * stopping where |a| < fullthrottle.accel_min. A dt too large for the vehicle's
	 * time constant either overshoots the top speed (dt 2 s: 144 km/h against 140)
	 * or steps over that window from a > accel_min to a < -accel_min, and the run
	 * then slows on as the pack's voltage falls, for minutes (dt 1 s: 196 s, eight
	 * times the energy): its end, times, distance and energy would be artefacts of
	 * dt, not of the vehicle. (A run of a given DURATION goes on past the top speed
	 * and may slow down: that is not checked.)
	 */
	if (vmax > lo * 1.005 || slowed > 0) {
		char why[160];

		if (vmax > lo * 1.005)
			snprintf(why, sizeof why, "the speed overshoots the top speed (%.1f km/h "
			    "against %.1f km/h)", vmax * KMH, lo * KMH);
		else
			snprintf(why, sizeof why, "the speed passed the top speed without the "
			    "acceleration settling within fullthrottle.accel_min (%d steps slowed "
			    "down)", slowed);
		ev_vehicle_free(&veh);
		run_free(r);
		return ev_err_set(err, "dt %g s is too coarse for the full-throttle run: %s, so "
		    "its times, distance and energy would depend on dt; set a smaller dt (0.05 s "
		    "is the default)", dt, why);
	}
	run_set(r, "vmax_kmh", vmax * KMH, "km/h");
	run_set(r, "vmax_curve_kmh", lo * KMH, "km/h");
	run_set(r, "v_noload_kmh", v_noload * KMH, "km/h");
	for (j = 0; j < sizeof marks / sizeof marks[0]; j++)
		if (t_mark[j] >= 0)
			run_set(r, marks[j].name, t_mark[j], "s");
	run_set(r, "peak_motor_power_kW", pm_peak / 1e3, "kW");
	run_set(r, "max_motor_power_kW", avail_max / 1e3, "kW");
	run_set(r, "peak_motor_current_A", im_peak, "A");
	run_set(r, "peak_battery_current_A", ib_peak, "A");
	run_set(r, "current_limited_s", cl_steps * dt, "s");
	run_set(r, "power_limited_s", pl_steps * dt, "s");
	run_set(r, "speed_limited_s", sl_steps * dt, "s");
	ev_set_energy_results(r, &e);
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}
