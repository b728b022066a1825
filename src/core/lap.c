/* The quasi-steady-state lap simulation: forward and backward passes on a grid. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cancel.h"
#include "design.h"
#include "geom.h"
#include "lap.h"
#include "vehicle.h"
#include "xalloc.h"

#define KMH 3.6
#define SOC_PASSES 2	/* passes with the SOC of the previous pass's lap */
#define V_EPS 1e-9	/* relative: "at the limit" */

const char *const lap_limit_name[LIM__COUNT] = {
	"corner", "speed_cap", "brake_grip", "stoppie", "motor_current", "motor_voltage",
	"power_cap", "traction_grip", "wheelie",
};

struct lap_ctx {
	struct ev_vehicle veh;
	const struct course *c;
	size_t n;		/* cells; points 0..n */
	double ds, len;
	double *x, *kappa, *vlim;	/* per point */
	unsigned char *capped;		/* per point: vlim is a speed cap */
	double *grade, *sinb, *cosb;	/* per cell */
	unsigned short *sec;		/* per cell */
	size_t nsec;
	double sec_x[LAP_MAX_SECTORS];
	/* chassis */
	double mu, ay_grip, h_over_l, lam_f, lam_r, g, m_eff, v0;
	int all_wheel, lean;
	double soc0;
	/* work arrays */
	double *vf, *vb, *v, *soc;
	unsigned char *lf, *lb;
};

size_t
lap_nsectors(const struct lap_ctx *x)
{
	return x->nsec;
}

const char *
lap_sector_name(const struct lap_ctx *x, size_t k)
{
	const struct course_geom *g = x->c->geom;

	if (g != NULL && g->nsector == x->nsec && k < g->nsector)
		return g->sector[k].name;
	return "lap";
}

double
lap_pack_energy(const struct lap_ctx *x)
{
	return ev_pack_energy(&x->veh, x->veh.soc_min, x->soc0);
}

void
lap_ctx_free(struct lap_ctx *x)
{
	if (x == NULL)
		return;
	ev_vehicle_free(&x->veh);
	free(x->x);
	free(x->kappa);
	free(x->vlim);
	free(x->capped);
	free(x->grade);
	free(x->sinb);
	free(x->cosb);
	free(x->sec);
	free(x->vf);
	free(x->vb);
	free(x->v);
	free(x->soc);
	free(x->lf);
	free(x->lb);
	free(x);
}

/* Speed limits of the points: cornering (lean, grip, lateral limit) and caps. */
static void
set_limits(struct lap_ctx *x, const struct ev_params *p, int corners)
{
	double ay = x->ay_grip, tanphi = tan(par(p, P_LEAN_MAX) * M_PI / 180);
	const struct course_geom *g = x->c->geom;
	size_t i;

	if (x->lean)
		ay = fmin(ay, x->g * tanphi);
	for (i = 0; i <= x->n; i++) {
		double k = corners ? fabs(x->kappa[i]) : 0;

		x->vlim[i] = k > 0 ? sqrt(ay / k) : INFINITY;
	}
	if (g == NULL || !corners)
		return;
	for (i = 0; i < g->ncap; i++) {
		size_t j = (size_t)floor(g->cap[i].x / x->ds + 0.5);

		if (j > x->n)
			j = x->n;
		if (g->cap[i].v < x->vlim[j]) {
			x->vlim[j] = g->cap[i].v;
			x->capped[j] = 1;
		}
	}
}

struct lap_ctx *
lap_ctx_new(const struct ev_params *p, const struct course *c, int corners,
    struct ev_err *err)
{
	struct lap_ctx *x = xcalloc(1, sizeof *x);
	const struct course_geom *g = c->geom;
	double ds = par(p, P_LAP_DS), lf;
	size_t i, k;

	if (ev_vehicle_init(&x->veh, p, err) != 0) {
		free(x);
		return NULL;
	}
	x->c = c;
	x->len = course_length(c);
	x->n = (size_t)ceil(x->len / ds - 1e-9);
	if (x->n < 2)
		x->n = 2;
	if (x->n > 50000000) {
		lap_ctx_free(x);
		ev_err_set(err, "lap.ds %g m makes %.3g steps of a %.4g km course; expected "
		    "at most 5e7", ds, x->len / ds, x->len / 1e3);
		return NULL;
	}
	x->ds = x->len / (double)x->n;
	x->x = xcalloc(x->n + 1, sizeof *x->x);
	x->kappa = xcalloc(x->n + 1, sizeof *x->kappa);
	x->vlim = xcalloc(x->n + 1, sizeof *x->vlim);
	x->capped = xcalloc(x->n + 1, 1);
	x->grade = xcalloc(x->n, sizeof *x->grade);
	x->sinb = xcalloc(x->n, sizeof *x->sinb);
	x->cosb = xcalloc(x->n, sizeof *x->cosb);
	x->sec = xcalloc(x->n, sizeof *x->sec);
	x->vf = xcalloc(x->n + 1, sizeof *x->vf);
	x->vb = xcalloc(x->n + 1, sizeof *x->vb);
	x->v = xcalloc(x->n + 1, sizeof *x->v);
	x->soc = xcalloc(x->n + 1, sizeof *x->soc);
	x->lf = xcalloc(x->n + 1, 1);
	x->lb = xcalloc(x->n + 1, 1);
	for (i = 0; i <= x->n; i++)
		x->x[i] = (double)i * x->ds;
	geom_kappa_grid(c, par(p, P_CURVE_SMOOTH), x->n + 1, x->ds, x->kappa);
	x->nsec = 1;
	x->sec_x[0] = 0;
	if (g != NULL && g->nsector > 0 && g->nsector <= LAP_MAX_SECTORS) {
		x->nsec = g->nsector;
		for (k = 0; k < g->nsector; k++)
			x->sec_x[k] = g->sector[k].x;
		x->sec_x[0] = 0;
	}
	for (i = 0, k = 0; i < x->n; i++) {
		double mid = (x->x[i] + x->x[i + 1]) / 2;
		size_t seg = course_segment(c, mid);

		while (k + 1 < x->nsec && x->sec_x[k + 1] <= mid)
			k++;
		x->sec[i] = (unsigned short)k;
		x->grade[i] = course_seg_grade(c, seg);
		x->sinb[i] = c->sinb[seg];
		x->cosb[i] = sqrt(1 - c->sinb[seg] * c->sinb[seg]);
	}
	x->g = x->veh.g;
	x->mu = par(p, P_MU_TYRE);
	x->lean = par(p, P_LEAN_MAX) > 0;
	x->ay_grip = x->mu * x->g;
	if (par(p, P_LAT_ACCEL_MAX) > 0)
		x->ay_grip = fmin(x->ay_grip, par(p, P_LAT_ACCEL_MAX));
	x->h_over_l = par(p, P_COG_HEIGHT) / par(p, P_WHEELBASE);
	lf = par(p, P_WEIGHT_FRONT);
	x->lam_f = lf;		/* static load share on the front wheel */
	x->lam_r = 1 - lf;
	x->all_wheel = (int)par(p, P_LAP_DRIVEN) == PC_LAP_DRIVEN_ALL;
	x->m_eff = x->veh.m + x->veh.m_w / 2;
	x->v0 = par(p, P_START_SPEED);
	x->soc0 = par(p, P_SOC_INIT);
	set_limits(x, p, corners);
	return x;
}

/* Aerodynamic plus rolling resistance, N (the grade comes separately). */
static double
drag0(const struct lap_ctx *x, double v, size_t cell)
{
	double va = v + x->veh.wind;

	return 0.5 * x->veh.rho * x->veh.cda * va * fabs(va) +
	    x->veh.m * x->g * x->veh.crr * x->cosb[cell];
}

/* The share of longitudinal grip the lateral demand leaves (friction ellipse). */
static double
ellipse(const struct lap_ctx *x, double v, size_t pt)
{
	double r = v * v * fabs(x->kappa[pt]) / x->ay_grip;

	return r >= 1 ? 0 : sqrt(1 - r * r);
}

/* Forward: the largest acceleration at speed v, point pt, in cell `cell`. */
static double
accel_max(const struct lap_ctx *x, double v, size_t pt, size_t cell, double cap,
    double soc, unsigned char *lim)
{
	const struct ev_vehicle *veh = &x->veh;
	double e = ellipse(x, v, pt), f0 = drag0(x, v, cell), m = veh->m, w;
	double cosb = x->cosb[cell], f, fg, fw = INFINITY;
	struct ev_fstep fs;

	ev_forward_motor(veh, v, 1, soc, &fs);
	f = fs.f_trac;
	/* The speed limiter (mode 4) counts as the motor's top speed, as the voltage does. */
	*lim = fs.mode == 2 || fs.mode == 4 ? LIM_VOLTAGE : fs.mode == 3 ? LIM_POWER :
	    LIM_CURRENT;
	if (cap < INFINITY && v > 0 && cap * veh->eta_d / v < f) {
		f = cap * veh->eta_d / v;					/* 2.53 */
		*lim = LIM_POWER;
	}
	if (x->all_wheel)
		fg = e * x->mu * m * x->g * cosb;
	else {
		/* F <= e mu N_rear, N_rear = m g cos(b) lam_r + (h/L)(F - f0). */
		w = e * x->mu * x->h_over_l;
		fg = w < 1 ? e * x->mu * (m * x->g * cosb * x->lam_r - x->h_over_l * f0) /
		    (1 - w) : INFINITY;
		/* N_front = m g cos(b) lam_f - (h/L)(F - f0) >= 0. */
		fw = f0 + m * x->g * cosb * x->lam_f / x->h_over_l;
	}
	if (fg < f) {
		f = fg;
		*lim = LIM_GRIP;
	}
	if (fw < f) {
		f = fw;
		*lim = LIM_WHEELIE;
	}
	return (f - f0 - m * x->g * x->sinb[cell]) / x->m_eff;
}

/* Backward: the largest deceleration (> 0 slows) at speed v, point pt, cell. */
static double
decel_max(const struct lap_ctx *x, double v, size_t pt, size_t cell, unsigned char *lim)
{
	double e = ellipse(x, v, pt), f0 = drag0(x, v, cell), m = x->veh.m;
	double fb = e * x->mu * m * x->g * x->cosb[cell];

	*lim = LIM_BRAKE_GRIP;
	if (!x->all_wheel) {
		/* N_rear = m g cos(b) lam_r - (h/L)(F_b + f0) >= 0. */
		double fs = m * x->g * x->cosb[cell] * x->lam_r / x->h_over_l - f0;

		if (fs < fb) {
			fb = fmax(fs, 0);
			*lim = LIM_STOPPIE;
		}
	}
	return (fb + f0 + m * x->g * x->sinb[cell]) / x->m_eff;
}

static double
cell_cap(const struct lap_ctx *x, const struct lap_policy *pol, size_t cell)
{
	double cap = INFINITY;

	if (pol == NULL)
		return cap;
	cap = pol->cap;
	if (pol->sector_cap != NULL)
		cap = fmin(cap, pol->sector_cap[x->sec[cell]]);
	return cap;
}

/* The forward pass; returns -1 where the vehicle stalls (*stall_x). */
static int
pass_forward(struct lap_ctx *x, const struct lap_policy *pol, double *stall_x)
{
	size_t i;

	x->vf[0] = fmin(x->v0, x->vlim[0]);
	for (i = 0; i < x->n; i++) {
		double v = x->vf[i], cap = cell_cap(x, pol, i), a1, a2, v2, vm2;
		unsigned char l1, l2;

		a1 = accel_max(x, v, i, i, cap, x->soc[i], &l1);
		vm2 = v * v + 2 * a1 * x->ds;
		if (vm2 <= 0) {
			*stall_x = x->x[i];
			return -1;
		}
		a2 = accel_max(x, sqrt(vm2), i + 1, i, cap, x->soc[i + 1], &l2);
		v2 = v * v + (a1 + a2) * x->ds;				/* Heun */
		if (v2 <= 0) {
			*stall_x = x->x[i];
			return -1;
		}
		x->vf[i + 1] = fmin(sqrt(v2), x->vlim[i + 1]);
		x->lf[i] = l1;
	}
	return 0;
}

static void
pass_backward(struct lap_ctx *x)
{
	size_t i;

	x->vb[x->n] = x->vlim[x->n];
	for (i = x->n; i-- > 0;) {
		double v = x->vb[i + 1], d1, d2, v2, vm2;
		unsigned char l1, l2;

		if (isinf(v)) {
			x->vb[i] = x->vlim[i];
			x->lb[i] = LIM_BRAKE_GRIP;
			continue;
		}
		d1 = decel_max(x, v, i + 1, i, &l1);
		vm2 = fmax(v * v + 2 * d1 * x->ds, 0);
		d2 = decel_max(x, sqrt(vm2), i, i, &l2);
		v2 = fmax(v * v + (d1 + d2) * x->ds, 0);
		x->vb[i] = fmin(sqrt(v2), x->vlim[i]);
		x->lb[i] = l1;
	}
}

/* What limited cell i of the final lap. */
static enum lap_limit
cell_limit(const struct lap_ctx *x, size_t i)
{
	if (x->vb[i] < x->vf[i] * (1 - V_EPS) || x->vb[i + 1] < x->vf[i + 1] * (1 - V_EPS))
		return (enum lap_limit)x->lb[i];
	if (x->v[i + 1] >= x->vlim[i + 1] * (1 - V_EPS) && x->v[i] >= x->vlim[i] * (1 - V_EPS))
		return x->capped[i + 1] ? LIM_CAP : LIM_CORNER;
	return (enum lap_limit)x->lf[i];
}

/* Per-point output of the final evaluation (NULL: none). */
struct lap_trace {
	struct ev_series *t, *xs, *v, *vlim, *elev, *kappa, *pb, *ib, *eb, *soc, *lim;
	double ib_peak, ib_sum_t;
	/* braking events, for eq. 2.61 */
	long nbrake;
	double v1_sum, v2_sum, ke_sum, v_entry;
	int braking;
};

static void
trace_point(struct lap_trace *tr, const struct lap_ctx *x, size_t i, double t,
    const struct ev_energy *e, const struct ev_bstep *st, int lim)
{
	double vl = x->vlim[i];

	series_push(tr->t, t);
	series_push(tr->xs, x->x[i] / 1e3);
	series_push(tr->v, x->v[i] * KMH);
	series_push(tr->vlim, fmin(vl * KMH, LAP_NO_LIMIT_KMH));
	series_push(tr->elev, course_elev(x->c, x->x[i]));
	series_push(tr->kappa, x->kappa[i] * 1e3);
	series_push(tr->pb, st ? st->p_bn / 1e3 : 0);
	series_push(tr->ib, st ? st->i_b : 0);
	series_push(tr->eb, e->e_bn / 3.6e6);
	series_push(tr->soc, e->soc * 100);
	series_push(tr->lim, lim);
}

/* Counts a braking event from entry speed to the speed where braking stops. */
static void
trace_brake(struct lap_trace *tr, const struct lap_ctx *x, size_t i, int braking)
{
	if (braking && !tr->braking)
		tr->v_entry = x->v[i];
	if (!braking && tr->braking && tr->v_entry > x->v[i]) {
		tr->nbrake++;
		tr->v1_sum += tr->v_entry;
		tr->v2_sum += x->v[i];
		tr->ke_sum += 0.5 * x->veh.m * (tr->v_entry * tr->v_entry - x->v[i] * x->v[i]);
	}
	tr->braking = braking;
}

/* Times and energies of the final profile x->v; SOC of each point into x->soc. */
static void
evaluate(struct lap_ctx *x, struct lap_sum *sum, struct ev_energy *e, struct lap_trace *tr)
{
	const struct ev_vehicle *veh = &x->veh;
	struct ev_bstep st;
	size_t i;

	ev_energy_start(e, x->soc0);
	memset(sum->t_lim, 0, sizeof sum->t_lim);
	memset(sum->t_sec, 0, sizeof sum->t_sec);
	memset(sum->e_sec, 0, sizeof sum->e_sec);
	sum->nsec = x->nsec;
	sum->vmax = 0;
	x->soc[0] = x->soc0;
	if (tr)
		trace_point(tr, x, 0, 0, e, NULL, LIM_CURRENT);
	for (i = 0; i < x->n; i++) {
		double v0 = x->v[i], v1 = x->v[i + 1], dt = 2 * x->ds / (v0 + v1), eb = e->e_bn;
		enum lap_limit lim = cell_limit(x, i);

		ev_backward_interval(veh, v0, v1, dt, x->grade[i], e->soc, veh->aux_w, &st);
		ev_energy_add(e, veh, &st, dt, x->ds);
		x->soc[i + 1] = e->soc;
		sum->t_lim[lim] += dt;
		sum->t_sec[x->sec[i]] += dt;
		sum->e_sec[x->sec[i]] += e->e_bn - eb;
		sum->vmax = fmax(sum->vmax, v1);
		if (tr) {
			tr->ib_peak = fmax(tr->ib_peak, st.i_b);
			tr->ib_sum_t += st.i_b * dt;
			trace_brake(tr, x, i, lim == LIM_BRAKE_GRIP || lim == LIM_STOPPIE);
			trace_point(tr, x, i + 1, e->t, e, &st, lim);
		}
	}
	sum->vmax = fmax(sum->vmax, x->v[0]);
	sum->time = e->t;
	sum->energy = e->e_bn;
	sum->soc_end = e->soc;
}

static int
lap_run_e(struct lap_ctx *x, const struct lap_policy *pol, struct lap_sum *sum,
    struct ev_energy *e, struct lap_trace *tr)
{
	size_t i;
	int pass;

	memset(sum, 0, sizeof *sum);
	for (i = 0; i <= x->n; i++)
		x->soc[i] = x->soc0;
	pass_backward(x);
	/* The motor's voltage limit depends on the SOC, which depends on the lap. */
	for (pass = 0; pass < SOC_PASSES; pass++) {
		if (ev_cancelled())
			return -1;
		if (pass_forward(x, pol, &sum->stall_x) != 0) {
			sum->ok = 0;
			return 0;
		}
		for (i = 0; i <= x->n; i++)
			x->v[i] = fmin(x->vf[i], x->vb[i]);
		if (!(x->v[1] > 0 || x->v[0] > 0)) {
			sum->ok = 0;
			sum->stall_x = 0;
			return 0;
		}
		evaluate(x, sum, e, pass + 1 == SOC_PASSES ? tr : NULL);
	}
	sum->ok = 1;
	return 0;
}

int
lap_run(struct lap_ctx *x, const struct lap_policy *pol, struct lap_sum *sum)
{
	struct ev_energy e;

	return lap_run_e(x, pol, sum, &e, NULL);
}

static struct lap_trace
trace_new(struct ev_run *r)
{
	struct lap_trace tr;

	memset(&tr, 0, sizeof tr);
	r->se = xgrow(r->se, &r->capse, r->nse + 11, sizeof *r->se);
	tr.t = run_series(r, "t", "s");
	tr.xs = run_series(r, "x", "km");
	tr.v = run_series(r, "v", "km/h");
	tr.vlim = run_series(r, "v_limit", "km/h");
	tr.elev = run_series(r, "elev", "m");
	tr.kappa = run_series(r, "kappa", "1/km");
	tr.pb = run_series(r, "p_b", "kW");
	tr.ib = run_series(r, "i_b", "A");
	tr.eb = run_series(r, "e_b", "kWh");
	tr.soc = run_series(r, "soc", "%");
	tr.lim = run_series(r, "limit", "");
	return tr;
}

static void
set_lap_results(struct ev_run *r, const struct lap_ctx *x, const struct lap_sum *s,
    const struct ev_energy *e, const struct lap_trace *tr, const struct lap_policy *pol)
{
	size_t k;
	int j;

	run_set(r, "lap_time_s", s->time, "s");
	ev_set_energy_results(r, e);
	run_set(r, "vmax_kmh", s->vmax * KMH, "km/h");
	if (s->time > 0)
		run_set(r, "avg_battery_current_A", tr->ib_sum_t / s->time, "A");
	run_set(r, "peak_battery_current_A", tr->ib_peak, "A");
	run_set(r, "motor_power_cap_kW", pol && pol->cap < INFINITY ? pol->cap / 1e3 : 0, "kW");
	for (j = 0; j < LIM__COUNT; j++) {
		char nm[64];

		snprintf(nm, sizeof nm, "t_%s_s", lap_limit_name[j]);
		run_set(r, nm, s->t_lim[j], "s");
	}
	run_set(r, "sectors", (double)x->nsec, "");
	for (k = 0; k < x->nsec; k++) {
		char nm[64];

		snprintf(nm, sizeof nm, "sector%zu_s", k + 1);
		run_set(r, nm, s->t_sec[k], "s");
		snprintf(nm, sizeof nm, "sector%zu_kWh", k + 1);
		run_set(r, nm, s->e_sec[k] / 3.6e6, "kWh");
		if (pol && pol->sector_cap) {
			snprintf(nm, sizeof nm, "sector%zu_cap_kW", k + 1);
			run_set(r, nm, pol->sector_cap[k] < INFINITY ? pol->sector_cap[k] / 1e3 : 0,
			    "kW");
		}
	}
	/* Eq. 2.61 with the lap's own braking events (n, mean entry and exit speeds). */
	run_set(r, "braking_events", (double)tr->nbrake, "");
	if (tr->nbrake > 0) {
		run_set(r, "brake_entry_kmh", tr->v1_sum / (double)tr->nbrake * KMH, "km/h");
		run_set(r, "brake_exit_kmh", tr->v2_sum / (double)tr->nbrake * KMH, "km/h");
	}
	run_set(r, "braking_ke_lap_kWh", tr->ke_sum / 3.6e6, "kWh");
}

/* The results of ev_run_lap (lap, and the lap of strategy), with the energy breakdown. */
static const struct run_schema_row lap_rows[] = {
	{ "lap_time_s", "s", "the lap time" },
	{ "energy_kWh", "kWh", "battery energy over the lap" },
	{ "wh_per_km", "Wh/km", "battery energy per distance" },
	{ "distance_km", "km", "the lap's length" },
	{ "time_s", "s", "the lap time (as every energy run reports it)" },
	{ "avg_speed_kmh", "km/h", "average speed" },
	{ "avg_battery_power_kW", "kW", "average battery power" },
	{ "peak_battery_power_kW", "kW", "peak battery power" },
	{ "infeasible_steps", "", "steps the vehicle could not follow" },
	{ "outside_map_steps", "", "steps outside the motor map" },
	{ "soc_end_pct", "%", "state of charge at the end of the lap" },
	{ "e_aero_kWh", "kWh", "energy breakdown: aerodynamic drag" },
	{ "e_roll_kWh", "kWh", "rolling resistance" },
	{ "e_grade_kWh", "kWh", "climbing (net)" },
	{ "e_inertia_kWh", "kWh", "acceleration (net)" },
	{ "e_brake_kWh", "kWh", "friction braking" },
	{ "e_drive_loss_kWh", "kWh", "drivetrain losses" },
	{ "e_motor_loss_kWh", "kWh", "motor losses" },
	{ "e_ctrl_loss_kWh", "kWh", "controller losses" },
	{ "e_batt_loss_kWh", "kWh", "battery I^2 R losses" },
	{ "e_aux_kWh", "kWh", "auxiliary loads" },
	{ "regen_kWh", "kWh", "braking energy back into the pack (not a summand)" },
	{ "vmax_kmh", "km/h", "top speed on the lap" },
	{ "avg_battery_current_A", "A", "average battery current" },
	{ "peak_battery_current_A", "A", "peak battery current" },
	{ "motor_power_cap_kW", "kW", "the power= cap (0: none)" },
	{ "t_*_s", "s", "time limited by each constraint (corner, speed_cap, brake_grip, ...)" },
	{ "sectors", "", "number of the course's sectors" },
	{ "sector*_s", "s", "time in sector N" },
	{ "sector*_kWh", "kWh", "battery energy in sector N" },
	{ "sector*_cap_kW", "kW", "the sector's power cap (strategy; 0: none)" },
	{ "braking_events", "", "braking events on the lap" },
	{ "brake_entry_kmh", "km/h", "mean speed at the start of braking" },
	{ "brake_exit_kmh", "km/h", "mean speed at the end of braking" },
	{ "braking_ke_lap_kWh", "kWh", "kinetic energy of the lap's braking events (eq. 2.61)" },
	{ "avg_speed_no_corners_kmh", "km/h", "average speed of the lap without corners" },
	{ "psi_lap", "", "average speed with corners over that without (eq. 2.56)" },
	{ "energy_no_corners_kWh", "kWh", "battery energy of the lap without corners" },
	{ "braking_ke_kWh", "kWh", "eq. 2.61 with turns, turn_entry, turn_exit" },
	RUN_SCHEMA_END
};
const struct run_schema ev_lap_schema = { "lap", "quasi-steady-state lap (lap, strategy)",
	lap_rows };

int
ev_run_lap(const struct ev_params *p, const struct course *c,
    const struct lap_policy *pol, const char *title, struct ev_run **out,
    struct ev_err *err)
{
	struct lap_ctx *x, *flat;
	struct lap_trace tr;
	struct lap_sum s, sf;
	struct ev_energy e;
	struct ev_run *r;
	char *t;

	*out = NULL;
	if ((x = lap_ctx_new(p, c, 1, err)) == NULL)
		return -1;
	t = xasprintf("%s, %s", title ? title : "evbench", c->name);
	r = run_new("lap", t);
	run_use_schema(r, &ev_lap_schema);
	free(t);
	tr = trace_new(r);
	if (lap_run_e(x, pol, &s, &e, &tr) != 0 || !s.ok) {
		if (ev_cancelled())
			ev_err_set(err, "interrupted");
		else
			ev_err_set(err, "the vehicle stalls at %.3f km (%.1f %% grade): the motor%s "
			    "cannot climb it", s.stall_x / 1e3,
			    100 * course_seg_grade(c, course_segment(c, s.stall_x)),
			    pol && pol->cap < INFINITY ? " at this power cap" : "");
		run_free(r);
		lap_ctx_free(x);
		return -1;
	}
	set_lap_results(r, x, &s, &e, &tr, pol);
	/* Eq. 2.56: psi = average speed with the corners / without them, same policy. */
	if ((flat = lap_ctx_new(p, c, 0, err)) != NULL) {
		if (lap_run(flat, pol, &sf) == 0 && sf.ok && sf.time > 0) {
			run_set(r, "avg_speed_no_corners_kmh", x->len / sf.time * KMH, "km/h");
			run_set(r, "psi_lap", sf.time / s.time, "");
			run_set(r, "energy_no_corners_kWh", sf.energy / 3.6e6, "kWh");
		}
		lap_ctx_free(flat);
	}
	run_set(r, "braking_ke_kWh", ev_braking_ke(par(p, P_MASS), par(p, P_TURNS),
	    par(p, P_TURN_ENTRY), par(p, P_TURN_EXIT)) / 3.6e6, "kWh");
	lap_ctx_free(x);
	*out = r;
	return 0;
}
