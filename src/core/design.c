/* The design runs of thesis Chapter 2 (full throttle, constant speed and power, sizing). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cancel.h"
#include "design-internal.h"
#include "fastloop.h"
#include "vehicle.h"
#include "xalloc.h"

/*
 * Whether a cruise at v (m/s) is within the full-throttle top speed on the flat
 * (the `grade` parameter): results top_speed_kmh and cruise_ok.
 */
static void
set_cruise_results(struct ev_run *r, const struct ev_vehicle *veh,
    const struct ev_params *p, double v)
{
	double soc = par(p, P_SOC_INIT);
	double top = ev_top_speed(veh, ev_noload_speed(veh, soc), par(p, P_THROTTLE), soc,
	    par(p, P_GRADE));

	run_set(r, "top_speed_kmh", top * KMH, "km/h");
	run_set(r, "cruise_ok", v <= top, "");
}

double
ev_braking_ke(double m, double n, double v1, double v2)
{
	return n * 0.5 * m * (v1 * v1 - v2 * v2);			/* 2.61 */
}

/* Scalars every energy run reports, and the breakdown that sums to energy_kWh. */
static void
set_energy_results(struct ev_run *r, const struct ev_energy *e)
{
	run_set(r, "energy_kWh", e->e_bn / 3.6e6, "kWh");
	if (e->x > 0)
		run_set(r, "wh_per_km", e->e_bn / 3.6 / e->x, "Wh/km");
	run_set(r, "distance_km", e->x / 1e3, "km");
	run_set(r, "time_s", e->t, "s");
	if (e->t > 0) {
		run_set(r, "avg_speed_kmh", e->x / e->t * KMH, "km/h");
		run_set(r, "avg_battery_power_kW", e->e_bn / e->t / 1e3, "kW");
	}
	if (e->steps > 0)
		run_set(r, "peak_battery_power_kW", e->p_bn_peak / 1e3, "kW");
	run_set(r, "infeasible_steps", (double)e->infeasible, "");
	run_set(r, "outside_map_steps", (double)e->outside_map, "");
	run_set(r, "soc_end_pct", e->soc * 100, "%");
	run_set(r, "e_aero_kWh", e->e_aero / 3.6e6, "kWh");
	run_set(r, "e_roll_kWh", e->e_roll / 3.6e6, "kWh");
	run_set(r, "e_grade_kWh", e->e_grade / 3.6e6, "kWh");
	run_set(r, "e_inertia_kWh", e->e_inertia / 3.6e6, "kWh");
	run_set(r, "e_brake_kWh", e->e_brake / 3.6e6, "kWh");
	run_set(r, "e_drive_loss_kWh", e->e_drive / 3.6e6, "kWh");
	run_set(r, "e_motor_loss_kWh", e->e_motor / 3.6e6, "kWh");
	run_set(r, "e_ctrl_loss_kWh", e->e_ctrl / 3.6e6, "kWh");
	run_set(r, "e_batt_loss_kWh", e->e_batt / 3.6e6, "kWh");
	run_set(r, "e_aux_kWh", e->e_aux / 3.6e6, "kWh");
	/* Not a summand: the braking energy that went back into the pack. */
	run_set(r, "regen_kWh", e->e_regen / 3.6e6, "kWh");
}

/* The series of backward-looking runs, in display units, thinned to ~SERIES_ROWS. */
struct bseries {
	struct ev_series *t, *x, *v, *elev, *fw, *pw, *pb, *eb, *soc;
	double next_x, every;
};

/*
 * Makes room for n more series, so pointers to series taken now stay valid while
 * the next n are created (run_series grows one array).
 */
void
ev_reserve_series(struct ev_run *r, size_t n)
{
	r->se = xgrow(r->se, &r->capse, r->nse + n, sizeof *r->se);
}

static void
bs_init(struct bseries *b, struct ev_run *r, double length)
{
	ev_reserve_series(r, 9);
	b->t = run_series(r, "t", "s");
	b->x = run_series(r, "x", "km");
	b->v = run_series(r, "v", "km/h");
	b->elev = run_series(r, "elev", "m");
	b->fw = run_series(r, "f_w", "N");
	b->pw = run_series(r, "p_wheel", "kW");
	b->pb = run_series(r, "p_b", "kW");
	b->eb = run_series(r, "e_b", "kWh");
	b->soc = run_series(r, "soc", "%");
	b->every = length / SERIES_ROWS;
	b->next_x = -1;
}

static void
bs_push(struct bseries *b, const struct ev_energy *e, double v, double elev,
    const struct ev_bstep *st, int force)
{
	if (b == NULL || (!force && e->x < b->next_x))
		return;
	b->next_x = e->x + b->every;
	series_push(b->t, e->t);
	series_push(b->x, e->x / 1e3);
	series_push(b->v, v * KMH);
	series_push(b->elev, elev);
	series_push(b->fw, st ? st->f_w : 0);
	series_push(b->pw, st ? st->p_wheel / 1e3 : 0);
	series_push(b->pb, st ? st->p_bn / 1e3 : 0);
	series_push(b->eb, e->e_bn / 3.6e6);
	series_push(b->soc, e->soc * 100);
}

/* Cumulative battery energy versus distance, for the sizing plot (Fig. 2.12). */
struct etrace {
	struct ev_series x, e;
};

static void
et_push(struct etrace *tr, const struct ev_energy *e)
{
	if (tr == NULL)
		return;
	series_push(&tr->x, e->x);
	series_push(&tr->e, e->e_bn);
}

static void
et_free(struct etrace *tr)
{
	free(tr->x.v);
	free(tr->e.v);
}

static double
et_at(const struct etrace *tr, double x)
{
	size_t lo = 0, hi;

	if (tr->x.n == 0)
		return 0;
	hi = tr->x.n - 1;
	if (x <= tr->x.v[0])
		return tr->e.v[0];
	if (x >= tr->x.v[hi])
		return tr->e.v[hi];
	while (hi - lo > 1) {
		size_t mid = (lo + hi) / 2;

		if (tr->x.v[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	if (tr->x.v[hi] <= tr->x.v[lo])
		return tr->e.v[hi];
	return tr->e.v[lo] + (tr->e.v[hi] - tr->e.v[lo]) * (x - tr->x.v[lo]) /
	    (tr->x.v[hi] - tr->x.v[lo]);
}

static void
set_empty_results(struct ev_run *r, double empty_x)
{
	run_set(r, "battery_empty", empty_x >= 0, "");
	if (empty_x >= 0)
		run_set(r, "battery_empty_km", empty_x / 1e3, "km");
}

/*
 * The bounds' energy at the pack terminals, E_b minus the I^2 R_b loss: what the
 * race's shunt measured ("internal battery losses were not included", Sec. 4.2).
 */
static void
set_terminal_results(struct ev_run *r, const struct ev_energy *lo, const struct ev_energy *hi)
{
	double tlo = lo->e_bn - lo->e_batt, thi = hi->e_bn - hi->e_batt;

	run_set(r, "terminal_low_kWh", tlo / 3.6e6, "kWh");
	run_set(r, "terminal_high_kWh", thi / 3.6e6, "kWh");
	run_set(r, "terminal_mean_kWh", 0.5 * (tlo + thi) / 3.6e6, "kWh");
}

/* How much more energy a run needs than the pack holds (0 when it fits), kWh. */
static void
set_short_results(struct ev_run *r, double pack, double need)
{
	run_set(r, "pack_short_kWh", fmax(need - pack, 0) / 3.6e6, "kWh");
}

/* A prepared copy of the course with the smoothing and clamp parameters applied. */
static void
prepare(const struct ev_params *p, const struct course *c)
{
	/* The derived arrays are a cache of (smooth, grade_max): refresh them when stale. */
	if (c->zs == NULL || c->smooth != par(p, P_COURSE_SMOOTH) ||
	    c->grade_max != par(p, P_COURSE_GRADE_MAX))
		course_prepare((struct course *)c, par(p, P_COURSE_SMOOTH),
		    par(p, P_COURSE_GRADE_MAX));
}

/*
 * The energy of a course run on the fast kernel (fastloop.h). The run's loop finds
 * the steps (speeds, step lengths, grades: none depends on the battery) and hands
 * them over one by one; every WALK_CHUNK steps (a multiple of the kernel's block,
 * so blocks fall as in one call) the kernel evaluates them, and its per-step P_bn
 * and soc give the series rows, the energy-versus-distance trace and where the
 * pack first reached soc_min, as the step-by-step loop did. Time and distance are
 * the loop's own sums (the integrator's dx, not speed x dt).
 */
#define WALK_CHUNK (16 * EV_FAST_BLOCK)

/*
 * The first step of a run beyond the motor's power (p_motor_max) or the pack's
 * (its current held at V_bn / 2 R_b), to say where and by how much when the run
 * is refused.
 */
struct infeas {
	int found, why;		/* why: EV_INFEASIBLE_MOTOR or EV_INFEASIBLE_BATTERY */
	double x, v, grade, need, limit;	/* m, m/s, rise/run, W */
};

struct walk {
	const struct ev_vehicle *veh;
	const struct course *c;
	struct ev_energy e;		/* the kernel's sums */
	double t, x, e_bn;		/* the rows' running sums */
	struct bseries *bs;
	struct etrace *tr;
	double *empty_x;
	struct ev_fast_trace ft;
	double dx[WALK_CHUNK], vend[WALK_CHUNK], pbn[WALK_CHUNK], soc[WALK_CHUNK];
	unsigned char mark[WALK_CHUNK];	/* WALK_FORCE: keep the row; WALK_TRACE: et_push */
	double last_g, sb, cb;
	struct infeas *inf;		/* NULL: not checked (size's bounds) */
};

#define WALK_FORCE 1
#define WALK_TRACE 2

static void
walk_init(struct walk *w, const struct ev_vehicle *veh, const struct course *c, double soc,
    struct bseries *bs, struct etrace *tr, double *empty_x)
{
	w->veh = veh;
	w->c = c;
	ev_energy_start(&w->e, soc);
	w->t = w->x = w->e_bn = 0;
	w->bs = bs;
	w->tr = tr;
	w->empty_x = empty_x;
	ev_fast_trace_init(&w->ft);
	ev_fast_trace_reserve(&w->ft, WALK_CHUNK);
	w->last_g = NAN;
	w->sb = 0;
	w->cb = 1;
	w->inf = NULL;
}

/* Notes step j of the chunk (at distance x from the start) if the vehicle cannot give it. */
static void
walk_check(struct walk *w, size_t j, double soc0, double x)
{
	const struct ev_fast_trace *f = &w->ft;
	struct infeas *inf = w->inf;
	struct ev_bstep st;

	ev_backward_eval_trig(w->veh, f->v[j], f->a[j], f->sin_b[j], f->cos_b[j],
	    j ? w->soc[j - 1] : soc0, w->veh->aux_w, &st);
	if (!st.infeasible)
		return;
	inf->found = 1;
	inf->x = x;
	inf->v = f->v[j];
	inf->grade = f->sin_b[j] / f->cos_b[j];
	if (st.infeasible & EV_INFEASIBLE_BATTERY) {
		inf->why = EV_INFEASIBLE_BATTERY;
		inf->need = st.p_batt;
		inf->limit = st.v_bn * st.v_bn / (4 * w->veh->r_b);
	} else {
		inf->why = EV_INFEASIBLE_MOTOR;
		inf->need = st.p_motor_out;
		inf->limit = w->veh->p_motor_max;
	}
}

/* Evaluates the steps held and passes their rows on. */
static void
walk_flush(struct walk *w)
{
	const struct ev_fast_trace *f = &w->ft;
	double soc0 = w->e.soc;
	long inf0 = w->e.infeasible;
	size_t j;

	ev_fast_run_steps(w->veh, f, 0, f->n, w->veh->aux_w, INFINITY, EV_FAST_BREAKDOWN,
	    &w->e, NULL, w->pbn, w->soc);
	for (j = 0; j < f->n; j++) {
		struct ev_energy at;	/* the state after step j, for the rows */
		int row;

		/* The first step the kernel counted: where, and by how much. */
		if (w->inf != NULL && !w->inf->found && w->e.infeasible > inf0)
			walk_check(w, j, soc0, w->x);
		w->t += f->dt[j];
		w->x += w->dx[j];
		w->e_bn += w->pbn[j] * f->dt[j];
		if (*w->empty_x < 0 && w->soc[j] < w->veh->soc_min)
			*w->empty_x = w->x;
		row = w->bs != NULL && (w->x >= w->bs->next_x || (w->mark[j] & WALK_FORCE));
		if (!row && !(w->mark[j] & WALK_TRACE))
			continue;
		at = w->e;
		at.t = w->t;
		at.x = w->x;
		at.e_bn = j + 1 == f->n ? w->e.e_bn : w->e_bn;
		at.soc = w->soc[j];
		if (row) {
			struct ev_bstep st;

			ev_backward_eval_trig(w->veh, f->v[j], f->a[j], f->sin_b[j], f->cos_b[j],
			    j ? w->soc[j - 1] : soc0, w->veh->aux_w, &st);
			st.p_bn = w->pbn[j];
			bs_push(w->bs, &at, w->vend[j], course_elev(w->c, w->x), &st, 1);
		}
		if (w->mark[j] & WALK_TRACE)
			et_push(w->tr, &at);
	}
	w->e_bn = w->e.e_bn;
	w->ft.n = 0;
}

/* A step at mean speed v, acceleration a, for dt seconds over dx metres on grade g. */
static void
walk_step(struct walk *w, double v, double a, double dt, double dx, double g, double vend,
    int mark)
{
	size_t j = w->ft.n;

	if (!(g == w->last_g && signbit(g) == signbit(w->last_g))) {
		double beta = atan(g);	/* as ev_backward_eval: the same bits */

		w->sb = sin(beta);
		w->cb = cos(beta);
		w->last_g = g;
	}
	ev_fast_trace_push_trig(&w->ft, v, a, dt, w->sb, w->cb);
	w->dx[j] = dx;
	w->vend[j] = vend;
	w->mark[j] = (unsigned char)mark;
	if (w->ft.n == WALK_CHUNK)
		walk_flush(w);
}

/* The run's sums: the kernel's energies with the loop's time and distance. */
static void
walk_end(struct walk *w, struct ev_energy *e)
{
	walk_flush(w);
	*e = w->e;
	e->t = w->t;
	e->x = w->x;
	ev_fast_trace_free(&w->ft);
}

/* Sec. 2.3: constant speed v over the course, stepping within the course segments. */
static void
sim_constspeed(const struct ev_vehicle *veh, const struct ev_params *p,
    const struct course *c, double v, struct ev_energy *e, struct bseries *bs,
    struct etrace *tr, double *empty_x, struct infeas *inf)
{
	double dt = par(p, P_DT);
	struct walk *w = xmalloc(sizeof *w);
	size_t k;

	ev_energy_start(e, par(p, P_SOC_INIT));
	*empty_x = -1;
	bs_push(bs, e, v, c->zs[0], NULL, 1);
	et_push(tr, e);
	walk_init(w, veh, c, e->soc, bs, tr, empty_x);
	w->inf = inf;
	/* Ctrl-C stops the walk; the caller discards the partial run. */
	for (k = 0; k + 1 < c->n && !ev_cancelled(); k++) {
		double len = c->x[k + 1] - c->x[k], g = course_seg_grade(c, k);
		long m = (long)ceil(len / (v * dt)), j;
		double ds, dts;

		if (m < 1)
			m = 1;
		ds = len / (double)m;
		dts = ds / v;
		/* 2.3 with a = 0: the grade is constant within a segment. */
		for (j = 0; j < m && !ev_cancelled(); j++)
			walk_step(w, v, 0, dts, ds, g, v, (j + 1 == m ? WALK_TRACE : 0) |
			    (k + 2 == c->n && j + 1 == m ? WALK_FORCE : 0));
	}
	walk_end(w, e);
	free(w);
}

/* Traction force of constant motor power (eq. 2.53), capped at low speed. */
static double
cp_force(const struct ev_vehicle *veh, double power, double v)
{
	/* The controller's current limit bounds the torque, so v = 0 needs no division. */
	double f_cap = veh->z * veh->eta_d * veh->k_tau * veh->i_limit / veh->r_w;

	return v * f_cap > power * veh->eta_d ? power * veh->eta_d / v : f_cap;
}

/*
 * Sec. 2.4: constant motor output power over the course, integrated as eqs.
 * 2.25-2.26 (or explicitly); each step's energy is evaluated backward over it, so
 * the breakdown sums to the battery energy. Returns -1 if the vehicle stalls.
 */
static int
sim_constpower(const struct ev_vehicle *veh, const struct ev_params *p,
    const struct course *c, double power, struct ev_energy *e, struct bseries *bs,
    struct etrace *tr, double *empty_x, double *vmax, struct infeas *inf)
{
	double dt = par(p, P_DT), len = course_length(c), v = par(p, P_START_SPEED);
	double mass = veh->m + veh->m_w / 2;
	int semi = (int)par(p, P_INTEGRATOR) == PC_INTEGRATOR_SEMI_IMPLICIT;
	/* empty_x NULL: only the speeds and times are wanted (size's search). */
	struct walk *w = empty_x != NULL ? xmalloc(sizeof *w) : NULL;
	size_t k = 0;
	int rc = 0;

	ev_energy_start(e, par(p, P_SOC_INIT));
	if (w != NULL) {
		*empty_x = -1;
		walk_init(w, veh, c, e->soc, bs, tr, empty_x);
		w->inf = inf;
	}
	*vmax = v;
	bs_push(bs, e, v, c->zs[0], NULL, 1);
	et_push(tr, e);
	/* The motion does not depend on the battery: the energy is evaluated after it. */
	while (e->x < len) {
		double g, a, v1, dx, h = dt;

		if (e->steps > MAX_STEPS || ev_cancelled()) {
			rc = -1;
			break;
		}
		while (k + 2 < c->n && c->x[k + 1] <= e->x)
			k++;
		g = course_seg_grade(c, k);
		a = (cp_force(veh, power, v) - ev_road_force(veh, v, g)) / mass;	/* 2.2, 2.53 */
		if (v <= 0 && a <= 0) {
			rc = -1;
			break;
		}
		v1 = fmax(v + a * h, 0);					/* 2.25 */
		dx = (semi ? v1 : v) * h;					/* 2.26 */
		if (e->x + dx >= len) {
			/* The last step ends on the line: shorten it. */
			h *= (len - e->x) / dx;
			v1 = fmax(v + a * h, 0);
			dx = len - e->x;
		}
		if (!(h > 0))
			break;
		e->t += h;
		e->x += dx;
		e->steps++;
		/* Evaluated as ev_backward_interval: mean speed, (v1 - v) / h. */
		if (w != NULL)
			walk_step(w, 0.5 * (v + v1), (v1 - v) / h, h, dx, g, v1,
			    WALK_TRACE | (e->x >= len ? WALK_FORCE : 0));
		v = v1;
		*vmax = fmax(*vmax, v);
	}
	if (w != NULL) {
		double x = e->x, t = e->t;

		walk_end(w, e);
		/* Stalled or stopped: the caller reports where (the loop's position). */
		e->x = x;
		e->t = t;
		free(w);
	}
	return rc;
}

/* Braking results of Sec. 2.5 for a run of average speed avg (m/s). */
static void
set_braking_results(struct ev_run *r, const struct ev_params *p, double psi, double avg,
    double len)
{
	double ke = ev_braking_ke(par(p, P_MASS), par(p, P_TURNS), par(p, P_TURN_ENTRY),
	    par(p, P_TURN_EXIT));

	run_set(r, "psi", psi, "");
	if (avg > 0) {
		run_set(r, "avg_speed_braking_kmh", psi * avg * KMH, "km/h");	/* 2.57 */
		run_set(r, "time_braking_s", len / (psi * avg), "s");		/* 2.58 */
	}
	run_set(r, "braking_ke_kWh", ke / 3.6e6, "kWh");			/* 2.61 */
}

static char *
course_title(const char *title, const struct course *c)
{
	return xasprintf("%s, %s", title ? title : "evbench", c->name);
}

static const struct run_schema_row constspeed_rows[] = {
	{ "speed_kmh", "km/h", "the cruise speed asked for" },
	ENERGY_ROWS,
	BRAKING_ROWS,
	EMPTY_ROWS,
	{ "terminal_kWh", "kWh", "energy at the pack terminals (E_b less the battery loss)" },
	{ "pack_energy_kWh", "kWh", "usable pack energy from soc_init to soc_min" },
	{ "pack_short_kWh", "kWh", "how much more the run needs than the pack holds" },
	{ "top_speed_kmh", "km/h", "top speed on the grade parameter's slope" },
	{ "cruise_ok", "", "1 if the cruise speed is within the top speed" },
	RUN_SCHEMA_END
};
const struct run_schema ev_constspeed_schema = { "constspeed", "a run at constant "
	"speed (run constspeed)", constspeed_rows };

static const struct run_schema_row constpower_rows[] = {
	{ "motor_power_kW", "kW", "the motor power asked for" },
	ENERGY_ROWS,
	{ "max_speed_kmh", "km/h", "highest speed reached" },
	BRAKING_ROWS,
	EMPTY_ROWS,
	RUN_SCHEMA_END
};
const struct run_schema ev_constpower_schema = { "constpower", "a run at constant "
	"motor power (run constpower)", constpower_rows };

/*
 * A run with steps the vehicle cannot follow is refused: its energy would be that
 * of the steps held at the motor's or pack's limit, not of the run asked for.
 * Returns -1 with the count, the first such step and by how much, or 0.
 */
static int
refuse_infeasible(const struct infeas *inf, const struct ev_energy *e, struct ev_err *err)
{
	if (e->infeasible == 0)
		return 0;
	ev_err_set(err, "this vehicle cannot give it: %ld of %ld steps ask more than the "
	    "motor or pack can; the first at %.3f km (%.1f km/h, %.1f %% grade) needs ",
	    e->infeasible, e->steps, inf->x / 1e3, inf->v * KMH, 100 * inf->grade);
	if (inf->why == EV_INFEASIBLE_BATTERY)
		ev_err_append(err, "%.4g kW of the pack, above the %.4g kW it can give "
		    "(V_bn^2 / 4 R_b)", inf->need / 1e3, inf->limit / 1e3);
	else
		ev_err_append(err, "%.4g kW of the motor, above p_motor_max %.4g kW",
		    inf->need / 1e3, inf->limit / 1e3);
	ev_err_append(err, "; no energy is reported: it would be that of a run held at "
	    "those limits, not of this one");
	return EV_RUN_INFEASIBLE;
}

int
ev_run_constspeed(const struct ev_params *p, const struct course *c, double speed,
    const char *title, struct ev_run **out, struct ev_err *err)
{
	struct ev_vehicle veh;
	struct ev_energy e;
	struct bseries bs;
	struct ev_run *r;
	struct infeas inf = { 0 };
	double empty_x;
	int rc = 0;
	char *t;

	*out = NULL;
	if (!(speed > 0.01) || !isfinite(speed))
		return ev_err_set(err, "speed: expected more than 0.01 m/s");
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	prepare(p, c);
	t = course_title(title, c);
	r = run_new("constspeed", t);
	run_use_schema(r, &ev_constspeed_schema);
	free(t);
	bs_init(&bs, r, course_length(c));
	sim_constspeed(&veh, p, c, speed, &e, &bs, NULL, &empty_x, &inf);
	if (ev_cancelled() || (rc = refuse_infeasible(&inf, &e, err)) != 0) {
		run_free(r);
		ev_vehicle_free(&veh);
		return ev_cancelled() ? ev_err_set(err, "interrupted") : rc;
	}
	run_set(r, "speed_kmh", speed * KMH, "km/h");
	set_energy_results(r, &e);
	set_braking_results(r, p, par(p, P_PSI_SPEED), speed, course_length(c));
	set_empty_results(r, empty_x);
	run_set(r, "terminal_kWh", (e.e_bn - e.e_batt) / 3.6e6, "kWh");
	run_set(r, "pack_energy_kWh", ev_pack_energy(&veh, veh.soc_min, par(p, P_SOC_INIT)) /
	    3.6e6, "kWh");
	set_short_results(r, ev_pack_energy(&veh, veh.soc_min, par(p, P_SOC_INIT)), e.e_bn);
	set_cruise_results(r, &veh, p, speed);
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}

int
ev_run_constpower(const struct ev_params *p, const struct course *c, double power,
    const char *title, struct ev_run **out, struct ev_err *err)
{
	struct ev_vehicle veh;
	struct ev_energy e;
	struct bseries bs;
	struct ev_run *r;
	struct infeas inf = { 0 };
	double empty_x, vmax;
	int stalled, rc = 0;
	char *t;

	*out = NULL;
	if (!(power > 0) || !isfinite(power))
		return ev_err_set(err, "power: expected a motor power > 0");
	/* Not a run of this vehicle: its energy would be of a force capped below POWER. */
	if (power > par(p, P_P_MOTOR_MAX))
		return ev_err_set(err, "power: %.4g kW is above the motor's p_motor_max %.4g kW",
		    power / 1e3, par(p, P_P_MOTOR_MAX) / 1e3);
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	prepare(p, c);
	t = course_title(title, c);
	r = run_new("constpower", t);
	run_use_schema(r, &ev_constpower_schema);
	free(t);
	bs_init(&bs, r, course_length(c));
	if ((stalled = sim_constpower(&veh, p, c, power, &e, &bs, NULL, &empty_x, &vmax,
	    &inf) != 0) || (rc = refuse_infeasible(&inf, &e, err)) != 0) {
		if (ev_cancelled())
			ev_err_set(err, "interrupted");
		else if (stalled)
			ev_err_set(err, "%.4g kW cannot move the vehicle at %.3f km (it stalls on a "
		    "%.1f %% grade)", power / 1e3, e.x / 1e3,
		    100 * course_seg_grade(c, course_segment(c, e.x)));
		run_free(r);
		ev_vehicle_free(&veh);
		return stalled || ev_cancelled() ? -1 : rc;
	}
	run_set(r, "motor_power_kW", power / 1e3, "kW");
	set_energy_results(r, &e);
	run_set(r, "max_speed_kmh", vmax * KMH, "km/h");
	set_braking_results(r, p, par(p, P_PSI_POWER), e.t > 0 ? e.x / e.t : 0,
	    course_length(c));
	set_empty_results(r, empty_x);
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}

/* Average speed of a constant-power run, m/s (0 if it stalls). */
static double
cp_avg(const struct ev_vehicle *veh, const struct ev_params *p, const struct course *c,
    double power)
{
	struct ev_energy e;
	double vmax;

	/* Only the average speed: no energy evaluation (empty_x NULL). */
	if (sim_constpower(veh, p, c, power, &e, NULL, NULL, NULL, &vmax, NULL) != 0)
		return 0;
	return e.t > 0 ? e.x / e.t : 0;
}

/* The results of ev_run_size (size SPEED|TIME), thesis Sec. 2.6. */
static const struct run_schema_row size_rows[] = {
	{ "target_speed_kmh", "km/h", "the race average speed asked for (with braking)" },
	{ "avg_speed_kmh", "km/h", "the same, the average speed of the sizing" },
	{ "time_s", "s", "the race time at that average (eq. 2.58)" },
	{ "distance_km", "km", "the course's length" },
	{ "psi_speed", "", "average over cruise speed of the constant-speed bound (psi_speed)" },
	{ "psi_power", "", "average over cruise speed of the constant-power bound (psi_power)" },
	{ "speed_low_kmh", "km/h", "the constant speed of the lower bound (eq. 2.60)" },
	{ "speed_high_avg_kmh", "km/h", "the average speed of the constant-power run" },
	{ "energy_low_kWh", "kWh", "battery energy of the constant-speed run (lower bound)" },
	{ "energy_high_kWh", "kWh", "battery energy of the constant-power run (upper bound)" },
	{ "energy_mean_kWh", "kWh", "the mean of the two bounds" },
	{ "motor_power_kW", "kW", "the constant motor power whose average is the target" },
	{ "avg_battery_power_kW", "kW", "average battery power of the constant-power run" },
	{ "peak_battery_power_kW", "kW", "peak battery power of either bound" },
	{ "max_speed_high_kmh", "km/h", "top speed reached in the constant-power run" },
	{ "infeasible_steps", "", "steps the vehicle could not follow, both bounds" },
	{ "braking_ke_kWh", "kWh", "kinetic energy braked away in the turns (eq. 2.61)" },
	{ "pack_energy_kWh", "kWh", "usable pack energy, soc_init to soc_min" },
	{ "battery_empty", "", "1 when either bound empties the pack" },
	{ "terminal_low_kWh", "kWh", "lower bound at the pack terminals (without I^2 R_b)" },
	{ "terminal_high_kWh", "kWh", "upper bound at the pack terminals" },
	{ "terminal_mean_kWh", "kWh", "their mean" },
	{ "top_speed_kmh", "km/h", "full-throttle top speed on the grade parameter" },
	{ "cruise_ok", "", "1 when the lower bound's speed is below that top speed" },
	{ "pack_short_kWh", "kWh", "energy the pack lacks for the upper bound (0: it fits)" },
	{ "ft_vmax_kmh", "km/h", "top speed of the full-throttle check" },
	{ "speed_ok", "", "1 when max_speed_high_kmh is within ft_vmax_kmh" },
	{ "ft_max_motor_power_kW", "kW", "peak motor power of the full-throttle check" },
	{ "power_ok", "", "1 when motor_power_kW is within ft_max_motor_power_kW" },
	RUN_SCHEMA_END
};
const struct run_schema ev_size_schema = { "size", "motor power and energy sizing "
	"(size SPEED|TIME, thesis Sec. 2.6)", size_rows };

int
ev_run_size(const struct ev_params *p, const struct course *c, double avg_b,
    const char *title, struct ev_run **out, struct ev_err *err)
{
	/* size.psi none: the target already is the simulation's average (Table 4.2). */
	int psi_on = (int)par(p, P_SIZE_PSI) == PC_SIZE_PSI_APPLY;
	double psi_s = psi_on ? par(p, P_PSI_SPEED) : 1, psi_p = psi_on ? par(p, P_PSI_POWER) : 1;
	double len, v_cs = avg_b / psi_s, v_cp = avg_b / psi_p;
	double plo = 0, phi = 10e3, flo, fhi, pm, empty_lo, empty_hi, vmax;
	double pmax_search = fmax(10e6, 4 * par(p, P_P_MOTOR_MAX));
	struct etrace tlo = { 0 }, thi = { 0 };
	struct ev_energy elo, ehi;
	struct ev_vehicle veh;
	struct ev_run *r, *ft;
	struct ev_series *sx, *sl, *sh, *sm;
	const struct ev_scalar *sc;
	int i, side = 0;
	char *t;

	*out = NULL;
	if (!(avg_b > 0.1) || !isfinite(avg_b))
		return ev_err_set(err, "target: expected an average speed above 0.1 m/s");
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	prepare(p, c);
	len = course_length(c);
	/* Step 3: the motor power whose constant-power average speed is avg_b / psi. */
	flo = -v_cp;
	while ((fhi = cp_avg(&veh, p, c, phi) - v_cp) < 0) {
		plo = phi;
		flo = fhi;
		phi *= 2;
		if (ev_cancelled()) {
			ev_vehicle_free(&veh);
			return ev_err_set(err, "interrupted");
		}
		if (phi > pmax_search) {
			ev_vehicle_free(&veh);
			return ev_err_set(err, "an average of %.4g km/h (%.4g km/h before braking, "
			    "psi_power %.3g) needs more than %.4g kW of motor power", avg_b * KMH,
			    v_cp * KMH, psi_p, pmax_search / 1e3);
		}
	}
	/* Illinois regula falsi: a bracket that keeps shrinking from both sides. */
	pm = phi;
	for (i = 0; i < 200 && phi - plo > 1e-9 * phi; i++) {
		double f;

		if (ev_cancelled()) {
			ev_vehicle_free(&veh);
			return ev_err_set(err, "interrupted");
		}
		pm = (plo * fhi - phi * flo) / (fhi - flo);
		if (!(pm > plo && pm < phi))
			pm = 0.5 * (plo + phi);
		f = cp_avg(&veh, p, c, pm) - v_cp;
		if (fabs(f) < 1e-10 * v_cp)
			break;
		if (f < 0) {
			plo = pm;
			flo = f;
			if (side == -1)
				fhi /= 2;
			side = -1;
		} else {
			phi = pm;
			fhi = f;
			if (side == 1)
				flo /= 2;
			side = 1;
		}
	}
	sim_constspeed(&veh, p, c, v_cs, &elo, NULL, &tlo, &empty_lo, NULL);
	if (sim_constpower(&veh, p, c, pm, &ehi, NULL, &thi, &empty_hi, &vmax, NULL) != 0 ||
	    ev_cancelled()) {
		et_free(&tlo);
		et_free(&thi);
		ev_vehicle_free(&veh);
		return ev_err_set(err, ev_cancelled() ? "interrupted" :
		    "the constant-power run stalled");
	}
	t = course_title(title, c);
	r = run_new("size", t);
	run_use_schema(r, &ev_size_schema);
	free(t);
	run_set(r, "target_speed_kmh", avg_b * KMH, "km/h");
	run_set(r, "avg_speed_kmh", avg_b * KMH, "km/h");
	run_set(r, "time_s", len / avg_b, "s");				/* 2.58 */
	run_set(r, "distance_km", len / 1e3, "km");
	run_set(r, "psi_speed", psi_s, "");
	run_set(r, "psi_power", psi_p, "");
	run_set(r, "speed_low_kmh", v_cs * KMH, "km/h");			/* 2.60 */
	run_set(r, "speed_high_avg_kmh", ehi.x / ehi.t * KMH, "km/h");
	run_set(r, "energy_low_kWh", elo.e_bn / 3.6e6, "kWh");
	run_set(r, "energy_high_kWh", ehi.e_bn / 3.6e6, "kWh");
	run_set(r, "energy_mean_kWh", 0.5 * (elo.e_bn + ehi.e_bn) / 3.6e6, "kWh");
	run_set(r, "motor_power_kW", pm / 1e3, "kW");
	run_set(r, "avg_battery_power_kW", ehi.e_bn / ehi.t / 1e3, "kW");
	run_set(r, "peak_battery_power_kW", fmax(elo.p_bn_peak, ehi.p_bn_peak) / 1e3, "kW");
	run_set(r, "max_speed_high_kmh", vmax * KMH, "km/h");
	run_set(r, "infeasible_steps", (double)(elo.infeasible + ehi.infeasible), "");
	run_set(r, "braking_ke_kWh", ev_braking_ke(par(p, P_MASS), par(p, P_TURNS),
	    par(p, P_TURN_ENTRY), par(p, P_TURN_EXIT)) / 3.6e6, "kWh");
	run_set(r, "pack_energy_kWh", ev_pack_energy(&veh, veh.soc_min,
	    par(p, P_SOC_INIT)) / 3.6e6, "kWh");
	run_set(r, "battery_empty", empty_lo >= 0 || empty_hi >= 0, "");
	set_terminal_results(r, &elo, &ehi);
	/* The lower bound's cruise must itself be reachable at full throttle. */
	set_cruise_results(r, &veh, p, v_cs);
	set_short_results(r, ev_pack_energy(&veh, veh.soc_min, par(p, P_SOC_INIT)),
	    0.5 * (elo.e_bn + ehi.e_bn));
	/* Step 4: the full-throttle check. */
	if (ev_run_fullthrottle(p, 0, title, &ft, err) != 0) {
		run_free(r);
		et_free(&tlo);
		et_free(&thi);
		ev_vehicle_free(&veh);
		return -1;
	}
	if ((sc = run_get(ft, "vmax_kmh")) != NULL) {
		run_set(r, "ft_vmax_kmh", sc->v, "km/h");
		run_set(r, "speed_ok", vmax * KMH <= sc->v, "");
	}
	if ((sc = run_get(ft, "max_motor_power_kW")) != NULL) {
		run_set(r, "ft_max_motor_power_kW", sc->v, "kW");
		run_set(r, "power_ok", pm / 1e3 <= sc->v, "");
	}
	run_free(ft);
	/* Fig. 2.12: cumulative energy of both bounds on one distance grid. */
	ev_reserve_series(r, 4);
	sx = run_series(r, "x", "km");
	sl = run_series(r, "e_low", "kWh");
	sh = run_series(r, "e_high", "kWh");
	sm = run_series(r, "e_mean", "kWh");
	for (i = 0; i <= 500; i++) {
		double x = len * i / 500, a = et_at(&tlo, x), b = et_at(&thi, x);

		series_push(sx, x / 1e3);
		series_push(sl, a / 3.6e6);
		series_push(sh, b / 3.6e6);
		series_push(sm, 0.5 * (a + b) / 3.6e6);
	}
	et_free(&tlo);
	et_free(&thi);
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}

/* The energy scalars every run reports, for other runs of the core (lap.c). */
void
ev_set_energy_results(struct ev_run *r, const struct ev_energy *e)
{
	set_energy_results(r, e);
}
