/*
 * run cycle and the course runs (constspeed, constpower, size) on the fast kernel:
 * the same numbers as the step-by-step model (ev_backward_interval or
 * ev_backward_eval + ev_energy_add per step, what the runs did before), and series
 * bounded by the output.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "course.h"
#include "design.h"
#include "params.h"
#include "progress.h"
#include "cancel.h"
#include "results.h"
#include "tap.h"
#include "vehicle.h"
#include "xalloc.h"

static void
setp(struct ev_params *p, const char *name, const char *v)
{
	struct ev_err e;

	if (params_set(p, param_find(name), v, NULL, &e) != 0) {
		printf("# set %s %s: %s\n", name, v, e.msg);
		exit(1);
	}
}

static double
res(const struct ev_run *r, const char *name)
{
	const struct ev_scalar *s = run_get(r, name);

	return s != NULL ? s->v : NAN;
}

/* A drive of n rows at 1 Hz (or dt), with stops, and a grade column if hilly. */
static void
make_trace(size_t n, double dt, int hilly, struct col_data *d)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	struct ev_strbuf b = { 0 };
	struct ev_err e;
	size_t i;

	sb_printf(&b, "time_s,speed_mps%s\n", hilly ? ",grade" : "");
	for (i = 0; i < n; i++) {
		double x = (double)i * dt;
		double v = fmax(0, 14 + 12 * sin(x / 37) + 5 * sin(x / 7.3));

		if ((i / 400) % 5 == 4)
			v = 0;	/* a stop */
		sb_printf(&b, "%.3f,%.2f", x, v);
		if (hilly)
			sb_printf(&b, ",%.4f", 0.06 * sin(x / 300));
		sb_printf(&b, "\n");
	}
	if (columns_read(b.s, b.n, "t.csv", &rq, d, &e) != 0) {
		printf("# %s\n", e.msg);
		exit(1);
	}
	sb_free(&b);
}

/* The step-by-step model: what ev_run_cycle computed row by row. */
static void
step_by_step(const struct ev_params *p, const struct col_data *c, struct ev_energy *e,
    double *empty_x, double *eb, double *soc)
{
	const double *ct = c->v[COL_TIME], *cv = c->v[COL_SPEED], *cg = c->v[COL_GRADE];
	struct ev_vehicle veh;
	struct ev_err err;
	size_t i;

	ev_vehicle_init(&veh, p, &err);
	ev_energy_start(e, par(p, P_SOC_INIT));
	*empty_x = -1;
	eb[0] = 0;
	soc[0] = e->soc;
	for (i = 0; i + 1 < c->n; i++) {
		struct ev_bstep st;
		double dt = ct[i + 1] - ct[i], g = cg ? cg[i] : par(p, P_GRADE);
		double dx = ev_backward_interval(&veh, cv[i], cv[i + 1], dt, g, e->soc, veh.aux_w,
		    &st);

		/* The full-throttle torque check at the soc the step starts from. */
		e->infeasible += ev_beyond_full_throttle(&veh, &st, 0.5 * (cv[i] + cv[i + 1]),
		    e->soc);
		ev_energy_add(e, &veh, &st, dt, dx);
		if (*empty_x < 0 && e->soc < veh.soc_min)
			*empty_x = e->x;
		eb[i + 1] = e->e_bn;
		soc[i + 1] = e->soc;
	}
	ev_vehicle_free(&veh);
}

static double
rel(double a, double b)
{
	return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* One trace: every result against the step-by-step model. */
static void
compare(const char *what, struct ev_params *p, size_t n, double dt, int hilly)
{
	static const char *const terms[] = { "e_aero_kWh", "e_roll_kWh", "e_grade_kWh",
	    "e_inertia_kWh", "e_brake_kWh", "e_drive_loss_kWh", "e_motor_loss_kWh",
	    "e_ctrl_loss_kWh", "e_batt_loss_kWh", "e_aux_kWh", "regen_kWh", NULL };
	struct col_data c;
	struct ev_energy e;
	struct ev_run *r = NULL;
	struct ev_err err;
	const struct ev_series *seb, *ssoc;
	double empty_x, worst = 0, *eb = xcalloc(n, sizeof *eb), *soc = xcalloc(n, sizeof *soc);
	size_t i;
	int k;

	make_trace(n, dt, hilly, &c);
	step_by_step(p, &c, &e, &empty_x, eb, soc);
	ok(ev_run_cycle(p, &c, "t.csv", NULL, &r, &err) == 0, "%s: run", what);
	if (r == NULL)
		return;
	ok(rel(res(r, "energy_kWh"), e.e_bn / 3.6e6) <= 1e-9,
	    "%s: energy_kWh %.12g as step by step %.12g (rel %.1e, bound 1e-9)", what,
	    res(r, "energy_kWh"), e.e_bn / 3.6e6, rel(res(r, "energy_kWh"), e.e_bn / 3.6e6));
	ok(e.e_bn > 0 && rel(res(r, "soc_end_pct"), e.soc * 100) <= 1e-9,
	    "%s: soc_end_pct %.10g (step by step %.10g)", what, res(r, "soc_end_pct"),
	    e.soc * 100);
	ok(rel(res(r, "distance_km"), e.x / 1e3) <= 1e-12 && rel(res(r, "time_s"), e.t) <= 1e-12,
	    "%s: distance and time", what);
	ok(rel(res(r, "peak_battery_power_kW"), e.p_bn_peak / 1e3) <= 1e-9,
	    "%s: peak battery power %.6g kW", what, e.p_bn_peak / 1e3);
	ok(res(r, "infeasible_steps") == (double)e.infeasible,
	    "%s: %ld infeasible steps", what, e.infeasible);
	for (k = 0; terms[k]; k++) {
		const struct ev_scalar *s = run_get(r, terms[k]);
		struct ev_run *tmp = run_new("x", "x");
		double want;

		ev_set_energy_results(tmp, &e);
		want = res(tmp, terms[k]);
		run_free(tmp);
		if (s == NULL || fabs(s->v - want) > 1e-9 * fmax(fabs(want), e.e_bn / 3.6e6))
			worst = INFINITY;
	}
	ok(worst == 0, "%s: every breakdown term within 1e-9 of the energy", what);
	ok((empty_x < 0 && res(r, "battery_empty") == 0) ||
	    (empty_x >= 0 && fabs(res(r, "battery_empty_km") - empty_x / 1e3) < 1e-9),
	    "%s: battery empty at %.4f km (step by step %.4f)", what, res(r, "battery_empty_km"),
	    empty_x / 1e3);
	seb = run_series_find(r, "e_b");
	ssoc = run_series_find(r, "soc");
	if (n <= 20000) {
		worst = 0;
		for (i = 0; seb && ssoc && i < n && i < seb->n; i++)
			worst = fmax(worst, fmax(fabs(seb->v[i] - eb[i] / 3.6e6) /
			    fmax(e.e_bn / 3.6e6, 1e-30), fabs(ssoc->v[i] - soc[i] * 100) / 100));
		ok(seb && ssoc && seb->n == n && worst <= 1e-9,
		    "%s: every row in the series, e_b and soc as step by step (%.1e)", what, worst);
	} else {
		ok(seb && seb->n <= 20000 && res(r, "series_row_stride") > 1,
		    "%s: a long trace's series are thinned to %zu rows (every %g)", what,
		    seb ? seb->n : 0, res(r, "series_row_stride"));
	}
	ok(seb && seb->v[seb->n - 1] == res(r, "energy_kWh") &&
	    run_series_find(r, "t")->v[seb->n - 1] == res(r, "time_s"),
	    "%s: the last row is the run's end", what);
	run_free(r);
	col_data_free(&c);
	free(eb);
	free(soc);
}


/* A rolling course of n points, 25 m apart. */
static void
make_course(size_t n, struct course *c)
{
	struct ev_strbuf b = { 0 };
	struct ev_err e;
	size_t i;

	sb_printf(&b, "distance_m,elevation_m\n");
	for (i = 0; i < n; i++)
		sb_printf(&b, "%zu,%.2f\n", i * 25, 40 * sin((double)i / 30) + 8 * sin((double)i / 4));
	if (course_parse_csv(b.s, b.n, "c.csv", c, &e) != 0) {
		printf("# %s\n", e.msg);
		exit(1);
	}
	sb_free(&b);
}

/* What sim_constspeed did: each segment in whole steps of at most v dt. */
static void
ref_constspeed(const struct ev_params *p, const struct course *c, double v,
    struct ev_energy *e, double *empty_x)
{
	struct ev_vehicle veh;
	struct ev_err err;
	size_t k;

	ev_vehicle_init(&veh, p, &err);
	ev_energy_start(e, par(p, P_SOC_INIT));
	*empty_x = -1;
	for (k = 0; k + 1 < c->n; k++) {
		double len = c->x[k + 1] - c->x[k], g = course_seg_grade(c, k);
		long m = (long)ceil(len / (v * par(p, P_DT))), j;
		double ds, dts;

		if (m < 1)
			m = 1;
		ds = len / (double)m;
		dts = ds / v;
		for (j = 0; j < m; j++) {
			struct ev_bstep st;

			ev_backward_eval(&veh, v, 0, g, e->soc, veh.aux_w, &st);
			ev_energy_add(e, &veh, &st, dts, ds);
			if (*empty_x < 0 && e->soc < veh.soc_min)
				*empty_x = e->x;
		}
	}
	ev_vehicle_free(&veh);
}

/* What sim_constpower did: eqs. 2.25-2.26 and the backward energy per step. */
static void
ref_constpower(const struct ev_params *p, const struct course *c, double power,
    struct ev_energy *e, double *vmax)
{
	struct ev_vehicle veh;
	struct ev_err err;
	double dt = par(p, P_DT), len = course_length(c), v = par(p, P_START_SPEED), mass;
	size_t k = 0;

	ev_vehicle_init(&veh, p, &err);
	mass = veh.m + veh.m_w / 2;
	ev_energy_start(e, par(p, P_SOC_INIT));
	*vmax = v;
	while (e->x < len) {
		double f_cap = veh.z * veh.eta_d * veh.k_tau * veh.i_limit / veh.r_w, g, a, v1, dx;
		double h = dt, f;
		struct ev_bstep st;

		while (k + 2 < c->n && c->x[k + 1] <= e->x)
			k++;
		g = course_seg_grade(c, k);
		f = v * f_cap > power * veh.eta_d ? power * veh.eta_d / v : f_cap;
		a = (f - ev_road_force(&veh, v, g)) / mass;
		v1 = fmax(v + a * h, 0);
		dx = v1 * h;	/* semi-implicit, the default integrator */
		if (e->x + dx >= len) {
			h *= (len - e->x) / dx;
			v1 = fmax(v + a * h, 0);
			dx = len - e->x;
		}
		if (!(h > 0))
			break;
		ev_backward_interval(&veh, v, v1, h, g, e->soc, veh.aux_w, &st);
		ev_energy_add(e, &veh, &st, h, dx);
		v = v1;
		*vmax = fmax(*vmax, v);
	}
	ev_vehicle_free(&veh);
}

static void
test_courses(void)
{
	struct ev_params p;
	struct course c;
	struct ev_energy e;
	struct ev_run *r = NULL;
	struct ev_err err;
	double empty_x, vmax, pm;

	params_init(&p);
	setp(&p, "soc_init", "30");
	make_course(2000, &c);
	ok(ev_run_constspeed(&p, &c, 25, NULL, &r, &err) == 0, "constspeed 90 km/h runs");
	ref_constspeed(&p, &c, 25, &e, &empty_x);
	ok(rel(res(r, "energy_kWh"), e.e_bn / 3.6e6) <= 1e-9 &&
	    rel(res(r, "soc_end_pct"), e.soc * 100) <= 1e-9,
	    "constspeed: energy_kWh %.12g, step by step %.12g (rel %.1e)", res(r, "energy_kWh"),
	    e.e_bn / 3.6e6, rel(res(r, "energy_kWh"), e.e_bn / 3.6e6));
	ok(res(r, "distance_km") == e.x / 1e3 && res(r, "time_s") == e.t,
	    "constspeed: distance and time are the same bits");
	ok(rel(res(r, "e_grade_kWh"), e.e_grade / 3.6e6) <= 1e-9 &&
	    rel(res(r, "e_batt_loss_kWh"), e.e_batt / 3.6e6) <= 1e-9, "constspeed: breakdown");
	ok(empty_x >= 0 && fabs(res(r, "battery_empty_km") - empty_x / 1e3) < 1e-9,
	    "constspeed: empty at %.4f km, step by step %.4f", res(r, "battery_empty_km"),
	    empty_x / 1e3);
	ok(run_series_find(r, "e_b")->n <= 4100 &&
	    run_series_find(r, "e_b")->v[run_series_find(r, "e_b")->n - 1] == res(r, "energy_kWh"),
	    "constspeed: series thinned (%zu rows), the last row the run's end",
	    run_series_find(r, "e_b")->n);
	run_free(r);
	ok(ev_run_constpower(&p, &c, 30e3, NULL, &r, &err) == 0, "constpower 30 kW runs");
	ref_constpower(&p, &c, 30e3, &e, &vmax);
	ok(rel(res(r, "energy_kWh"), e.e_bn / 3.6e6) <= 1e-9 &&
	    res(r, "time_s") == e.t && res(r, "max_speed_kmh") == vmax * 3.6,
	    "constpower: energy_kWh %.12g, step by step %.12g (rel %.1e); time, top speed",
	    res(r, "energy_kWh"), e.e_bn / 3.6e6, rel(res(r, "energy_kWh"), e.e_bn / 3.6e6));
	run_free(r);
	ok(ev_run_size(&p, &c, 20, NULL, &r, &err) == 0, "size for 72 km/h runs");
	pm = res(r, "motor_power_kW") * 1e3;
	ref_constpower(&p, &c, pm, &e, &vmax);
	ok(rel(res(r, "energy_high_kWh"), e.e_bn / 3.6e6) <= 1e-9 &&
	    rel(res(r, "speed_high_avg_kmh"), e.x / e.t * 3.6) <= 1e-15,
	    "size: the upper bound at %.4g kW as step by step (rel %.1e)", pm / 1e3,
	    rel(res(r, "energy_high_kWh"), e.e_bn / 3.6e6));
	ref_constspeed(&p, &c, res(r, "speed_low_kmh") / 3.6, &e, &empty_x);
	ok(rel(res(r, "energy_low_kWh"), e.e_bn / 3.6e6) <= 1e-9, "size: the lower bound too");
	run_free(r);
	course_free(&c);
	params_free(&p);
}

/* What the progress sink heard: the phase's unit and total, the last count, the calls. */
static struct {
	char unit[32];
	uint64_t total, last;
	int opens, closes, adds, backwards;
} heard;

static void
listen(void *arg, const char *unit, uint64_t done, uint64_t total)
{
	(void)arg;
	if (unit == NULL) {
		heard.closes++;
		return;
	}
	if (done == 0) {
		heard.opens++;
		snprintf(heard.unit, sizeof heard.unit, "%s", unit);
		heard.total = total;
	} else
		heard.adds++;
	if (done < heard.last)
		heard.backwards++;
	heard.last = done;
}

/* A cancel flag raised by the sink at the first count: the interrupted return path. */
static void
listen_cancel(void *arg, const char *unit, uint64_t done, uint64_t total)
{
	listen(arg, unit, done, total);
	if (unit != NULL && done > 0)
		ev_cancel();
}

/* Forgets what was heard and hands the progress line to sink. */
static void
listen_with(ev_progress_fn sink)
{
	memset(&heard, 0, sizeof heard);
	ev_progress_sink(sink, NULL);
}

/* The default vehicle and a long 1 Hz trace of n rows, its progress heard by listen. */
static void
long_run(struct ev_params *p, struct col_data *c, size_t n, int hilly)
{
	params_init(p);
	make_trace(n, 1, hilly, c);
	listen_with(listen);
}

/*
 * The progress line of a long run cycle: one phase of "steps", counted per chunk up
 * to the trace's steps, closed on every way out (done, interrupted, refused).
 */
static void
test_progress(void)
{
	struct ev_params p;
	struct col_data c;
	struct ev_run *r = NULL;
	struct ev_err err;
	size_t n = 70000;

	long_run(&p, &c, n, 0);
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) == 0, "progress: run");
	ok(heard.opens == 1 && strcmp(heard.unit, "steps") == 0 && heard.total == n - 1,
	    "progress: one phase of %llu steps (%d opened, unit %s)",
	    (unsigned long long)heard.total, heard.opens, heard.unit);
	ok(heard.last == n - 1 && heard.adds >= 2 && heard.adds < 100 && heard.backwards == 0,
	    "progress: counted to %llu in %d chunks, never backwards",
	    (unsigned long long)heard.last, heard.adds);
	ok(heard.closes == 1, "progress: closed once");
	run_free(r);
	listen_with(listen_cancel);
	r = NULL;
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 && r == NULL &&
	    strstr(err.msg, "interrupted") != NULL, "progress: an interrupted run fails");
	ok(heard.opens == 1 && heard.closes == 1 && heard.last < n - 1,
	    "progress: interrupted at %llu of %llu, the phase closed",
	    (unsigned long long)heard.last, (unsigned long long)(n - 1));
	ev_cancel_reset();
	col_data_free(&c);
	/* Refused before it starts: no phase at all (nothing left open). */
	make_trace(1, 1, 0, &c);
	listen_with(listen);
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 && heard.opens == 0 &&
	    heard.closes == 0, "progress: a refused trace opens no phase");
	ev_progress_begin("probe", 1);
	ok(heard.opens == 1, "progress: a later phase is the outermost again");
	ev_progress_end();
	ev_progress_sink(NULL, NULL);
	col_data_free(&c);
	params_free(&p);
}

/*
 * Beyond full throttle: the default bike (ttzero2011) at full throttle gives at most
 * 0.207 Nm/A x 540 A = 111.8 Nm, F = 53/16 0.95 111.8 / 0.315 = 1117 N, so about
 * 3.2 m/s^2 from rest. A trace that speeds up 0 -> 20 m/s at 5 m/s^2 (4 steps), then
 * cruises (5 steps), then 20 -> 22 m/s at 1 m/s^2 (2 steps) has exactly 4 steps
 * beyond it; run cycle counts them in infeasible_steps, as run log does.
 */
static void
test_beyond_full_throttle(void)
{
	static const double v[] = { 0, 5, 10, 15, 20, 20, 20, 20, 20, 20, 21, 22 };
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED), .use = 0 };
	struct ev_strbuf b = { 0 };
	struct ev_params p;
	struct col_data c;
	struct ev_run *r = NULL;
	struct ev_err e;
	size_t i;

	params_init(&p);
	sb_printf(&b, "time_s,speed_mps\n");
	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		sb_printf(&b, "%zu,%g\n", i, v[i]);
	if (columns_read(b.s, b.n, "ft.csv", &rq, &c, &e) != 0) {
		printf("# %s\n", e.msg);
		exit(1);
	}
	sb_free(&b);
	ok(ev_run_cycle(&p, &c, "ft.csv", NULL, &r, &e) == 0, "beyond full throttle: run");
	if (r != NULL) {
		ok(res(r, "beyond_full_throttle_steps") == 4,
		    "run cycle: the 4 steps at 5 m/s^2 are beyond full throttle (%g)",
		    res(r, "beyond_full_throttle_steps"));
		ok(res(r, "infeasible_steps") == 4, "run cycle: and counted in infeasible_steps (%g)",
		    res(r, "infeasible_steps"));
		run_free(r);
	}
	col_data_free(&c);
	params_free(&p);
}

/*
 * Rows are checked chunk by chunk as the run goes: a bad row far into a long trace
 * is named by its line (the first of two), the run is not kept and the progress
 * phase is closed; with a vehicle that cannot be built as well, the row is still
 * what is named (as when the trace was checked first).
 */
static void
test_bad_rows(void)
{
	struct ev_params p;
	struct col_data c;
	struct ev_run *r = NULL;
	struct ev_err err;
	size_t n = 70000;

	long_run(&p, &c, n, 1);
	c.v[COL_TIME][9000] = c.v[COL_TIME][8999];
	c.v[COL_SPEED][50000] = 400;
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 && r == NULL &&
	    strcmp(err.msg, "t.csv:9002: time must increase") == 0,
	    "a repeated time in the third chunk: %s", err.msg);
	ok(heard.opens == heard.closes, "the progress phase is closed (%d opened, %d closed)",
	    heard.opens, heard.closes);
	c.v[COL_TIME][9000] = c.v[COL_TIME][8999] + 1;
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 && r == NULL &&
	    strcmp(err.msg, "t.csv:50002: speed 400 m/s is not in [0, 300] m/s") == 0,
	    "a speed of 400 m/s in row 50000: %s", err.msg);
	c.v[COL_GRADE][69999] = 1.5;
	c.v[COL_SPEED][50000] = 10;
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 && r == NULL &&
	    strcmp(err.msg, "t.csv:70001: grade 1.5 is steeper than 100 %") == 0,
	    "a grade of 150 %% in the last row: %s", err.msg);
	free(p.s[P_MOTOR_MAP]);
	p.s[P_MOTOR_MAP] = xstrdup("/nonexistent/evbench-motor-map.csv");
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 &&
	    strstr(err.msg, "t.csv:70001: grade") != NULL,
	    "a bad row is named before a vehicle that cannot be built: %s", err.msg);
	c.v[COL_GRADE][69999] = 0;
	ok(ev_run_cycle(&p, &c, "t.csv", NULL, &r, &err) != 0 &&
	    strstr(err.msg, "motor_map") != NULL, "then the vehicle: %s", err.msg);
	ev_progress_sink(NULL, NULL);
	col_data_free(&c);
	params_free(&p);
}

int
main(void)
{
	struct ev_params p;

	params_init(&p);
	compare("flat, default vehicle", &p, 3000, 1, 0);
	compare("hilly, to empty", &p, 20000, 1, 1);
	compare("hilly, 0.2 s rows, thinned", &p, 60000, 0.2, 1);
	/* A weak pack: steps near its maximum power go step by step, some infeasible. */
	setp(&p, "r_cell", "60");
	setp(&p, "grade", "8");
	compare("weak pack on 8 % (grade parameter)", &p, 5000, 1, 0);
	params_free(&p);
	params_init(&p);
	setp(&p, "ocv_curve", "50:3.75");
	compare("constant OCV", &p, 8000, 1, 1);
	params_free(&p);
	test_courses();
	test_progress();
	test_beyond_full_throttle();
	test_bad_rows();
	return tap_done();
}
