/*
 * run cycle: a speed trace evaluated backward, interval by interval (thesis Sec.
 * 2.2), on the fast kernel (fastloop.h) in chunks, so memory does not grow with the
 * trace: the prepared steps of one chunk, and the series the run keeps.
 */
#include <math.h>
#include <stdlib.h>

#include "cancel.h"
#include "design-internal.h"
#include "fastloop.h"
#include "progress.h"
#include "vehicle.h"
#include "xalloc.h"

/* Steps per kernel call: a multiple of EV_FAST_BLOCK, so blocks fall as in one call. */
#define CYCLE_CHUNK (64 * EV_FAST_BLOCK)
/*
 * Series rows a cycle run keeps: every row of a trace up to this (5.5 h at 1 Hz),
 * every k-th row (and the last) of a longer one, so that plots and exports stay
 * the trace's shape while memory is bounded by the output, not the input.
 */
#define CYCLE_SERIES_ROWS 20000

/* The run's series, as bs_init in design.c names them. */
struct cycle_series {
	struct ev_series *t, *x, *v, *elev, *fw, *pw, *pb, *eb, *soc;
};

static void
cs_init(struct cycle_series *s, struct ev_run *r, size_t rows)
{
	struct ev_series **all[] = { &s->t, &s->x, &s->v, &s->elev, &s->fw, &s->pw, &s->pb,
	    &s->eb, &s->soc };
	static const char *const names[][2] = { { "t", "s" }, { "x", "km" }, { "v", "km/h" },
	    { "elev", "m" }, { "f_w", "N" }, { "p_wheel", "kW" }, { "p_b", "kW" },
	    { "e_b", "kWh" }, { "soc", "%" } };
	size_t i;

	ev_reserve_series(r, 9);
	for (i = 0; i < 9; i++) {
		*all[i] = run_series(r, names[i][0], names[i][1]);
		series_reserve(*all[i], rows);
	}
}

/* One row of the series: the state after a step (SI in, display units out). */
struct cycle_row {
	double t, x, v, elev, f_w, p_wheel, p_bn, e_bn, soc;
};

static void
cs_push(struct cycle_series *s, const struct cycle_row *w)
{
	series_push(s->t, w->t);
	series_push(s->x, w->x / 1e3);
	series_push(s->v, w->v * KMH);
	series_push(s->elev, w->elev);
	series_push(s->fw, w->f_w);
	series_push(s->pw, w->p_wheel / 1e3);
	series_push(s->pb, w->p_bn / 1e3);
	series_push(s->eb, w->e_bn / 3.6e6);
	series_push(s->soc, w->soc * 100);
}

/* Refuses a trace without the columns or rows run cycle needs. */
static int
check_shape(const struct col_data *cyc, const char *name, struct ev_err *err)
{
	if (cyc->v[COL_TIME] == NULL || cyc->v[COL_SPEED] == NULL)
		return ev_err_set(err, "%s: expected a time and a speed column (time_s,speed_mps; "
		    "optionally grade)", name);
	if (cyc->n < 2)
		return ev_err_set(err, "%s: a speed trace needs at least 2 rows", name);
	return 0;
}

/*
 * Refuses speeds, grades and times of rows [a, b) run cycle cannot use, naming the
 * line. The run checks each chunk's rows as it prepares them (while they are in
 * the cache), so the first bad row is the one named, as if checked before.
 */
static int
check_rows(const struct col_data *cyc, const char *name, size_t a, size_t b,
    struct ev_err *err)
{
	const double *ct = cyc->v[COL_TIME], *cv = cyc->v[COL_SPEED], *cg = cyc->v[COL_GRADE];
	size_t i;
	int bad = 0;

	/* A look for any bad row first, without a branch per test. */
	for (i = a > 0 ? a : 1; i < b; i++)
		bad |= !(cv[i] >= 0) | (cv[i] > 300) | !(ct[i] > ct[i - 1]);
	for (i = a; cg != NULL && i < b; i++)
		bad |= fabs(cg[i]) > 1;
	if (!bad && a > 0)
		return 0;
	for (i = a; i < b; i++) {
		double v = cv[i], g = cg ? cg[i] : 0;

		if (!(v >= 0) || v > 300)
			return ev_err_set(err, "%s:%zu: speed %g m/s is not in [0, 300] m/s", name,
			    col_data_line(cyc, i), v);
		if (fabs(g) > 1)
			return ev_err_set(err, "%s:%zu: grade %g is steeper than 100 %%", name,
			    col_data_line(cyc, i), g);
		if (i > 0 && !(ct[i] > ct[i - 1]))
			return ev_err_set(err, "%s:%zu: time must increase", name,
			    col_data_line(cyc, i));
	}
	return 0;
}

/* The grade angle's sine and cosine, computed when the grade changes. */
static inline void
grade_trig(double g, double *last_g, double *sb, double *cb)
{
	if (!(g == *last_g && signbit(g) == signbit(*last_g))) {
		double beta = atan(g);

		*sb = sin(beta);
		*cb = cos(beta);
		*last_g = g;
	}
}

/*
 * Steps [i0, i0 + m) of the trace into tr (room for m reserved), as
 * ev_backward_interval evaluates them: mean speed, acceleration, length. The
 * grade's sine and cosine are computed when the grade changes, not per step (the
 * same libm calls on the same value: the same bits).
 */
static void
prepare_chunk(const struct col_data *cyc, double grade, size_t i0, size_t m,
    struct ev_fast_trace *tr, double *last_g, double *sb, double *cb)
{
	const double *ct = cyc->v[COL_TIME] + i0, *cv = cyc->v[COL_SPEED] + i0;
	const double *cg = cyc->v[COL_GRADE];
	double *tv = tr->v, *ta = tr->a, *tdt = tr->dt, *ts = tr->sin_b, *tc = tr->cos_b;
	size_t j;

	for (j = 0; j < m; j++) {
		double dt = ct[j + 1] - ct[j];

		tv[j] = 0.5 * (cv[j] + cv[j + 1]);
		ta[j] = (cv[j + 1] - cv[j]) / dt;
		tdt[j] = dt;
	}
	if (cg == NULL)
		grade_trig(grade, last_g, sb, cb);
	for (j = 0; j < m; j++) {
		if (cg != NULL)
			grade_trig(cg[i0 + j], last_g, sb, cb);
		ts[j] = *sb;
		tc[j] = *cb;
	}
	tr->n = m;
}

static const struct run_schema_row cycle_rows[] = {
	ENERGY_ROWS,
	EMPTY_ROWS,
	{ "beyond_full_throttle_steps", "", "of infeasible_steps, those beyond the motor's "
	    "full-throttle torque or top speed" },
	{ "series_row_stride", "", "the series keep every Nth row of a long cycle" },
	RUN_SCHEMA_END
};
const struct run_schema ev_cycle_schema = { "cycle", "a drive cycle followed "
	"(run cycle)", cycle_rows };

int
ev_run_cycle(const struct ev_params *p, const struct col_data *cyc, const char *name,
    const char *title, struct ev_run **out, struct ev_err *err)
{
	struct ev_fast_trace tr;
	struct cycle_series cs;
	struct cycle_row w = { 0 };
	struct ev_vehicle veh;
	struct ev_energy e;
	struct ev_err verr;
	struct ev_run *r;
	double *pbn, *soc, empty_x = -1, last_g = NAN, sb = 0, cb = 1;
	double grade = par(p, P_GRADE);
	long beyond = 0;
	size_t steps, stride, rows, i0, keep, last = cyc->n - 1;
	char *t;
	int bad = 0;

	*out = NULL;
	if (check_shape(cyc, name, err) != 0)
		return -1;
	if (ev_vehicle_init(&veh, p, &verr) != 0) {
		/* A bad row is named first, as when the trace was checked before the car. */
		if (check_rows(cyc, name, 0, cyc->n, err) == 0 && err != NULL)
			*err = verr;
		return -1;
	}
	if (check_rows(cyc, name, 0, 1, err) != 0) {
		ev_vehicle_free(&veh);
		return -1;
	}
	t = xasprintf("%s, %s", title ? title : "evbench", name);
	r = run_new("cycle", t);
	run_use_schema(r, &ev_cycle_schema);
	free(t);
	steps = cyc->n - 1;
	stride = steps + 1 <= CYCLE_SERIES_ROWS ? 1 :
	    (steps + CYCLE_SERIES_ROWS - 1) / (CYCLE_SERIES_ROWS - 1);
	rows = 1 + steps / stride + (steps % stride != 0);
	cs_init(&cs, r, rows);
	ev_energy_start(&e, par(p, P_SOC_INIT));
	w.v = cyc->v[COL_SPEED][0];
	w.soc = e.soc;
	cs_push(&cs, &w);
	keep = stride;	/* the next row the series keep (and the last) */
	ev_fast_trace_init(&tr);
	ev_fast_trace_reserve(&tr, CYCLE_CHUNK);
	pbn = xmalloc(CYCLE_CHUNK * sizeof *pbn);
	soc = xmalloc(CYCLE_CHUNK * sizeof *soc);
	/* Counted per chunk: a 1.2 M-step trace runs for a second or two. */
	ev_progress_begin("steps", steps);
	for (i0 = 0; i0 < steps && !ev_cancelled(); i0 += CYCLE_CHUNK) {
		size_t m = steps - i0 < CYCLE_CHUNK ? steps - i0 : CYCLE_CHUNK, j;

		double soc0 = e.soc;

		if ((bad = check_rows(cyc, name, i0 + 1, i0 + m + 1, err)) != 0)
			break;
		prepare_chunk(cyc, grade, i0, m, &tr, &last_g, &sb, &cb);
		ev_fast_run_steps(&veh, &tr, 0, m, veh.aux_w, INFINITY, EV_FAST_BREAKDOWN, &e,
		    NULL, pbn, soc);
		/*
		 * The rows between: the kernel's per-step P_bn and soc, summed in order
		 * (in locals: w's address is taken, its fields would go through memory).
		 */
		double st_t = w.t, st_x = w.x, st_e = w.e_bn, st_elev = w.elev;

		for (j = 0; j < m; j++) {
			size_t k = i0 + j + 1;	/* the row this step ends on */
			double dx = tr.v[j] * tr.dt[j];
			struct ev_bstep st;

			/* The torque check, at the soc the step starts from, where it can fail. */
			if (ev_may_pass_full_throttle(&veh, tr.v[j], ev_backward_torque(&veh, tr.v[j],
			    tr.a[j], tr.sin_b[j], tr.cos_b[j]))) {
				double s_at = j > 0 ? soc[j - 1] : soc0;

				ev_backward_eval_trig(&veh, tr.v[j], tr.a[j], tr.sin_b[j], tr.cos_b[j],
				    s_at, veh.aux_w, &st);
				beyond += ev_beyond_full_throttle(&veh, &st, tr.v[j], s_at);
			}

			st_t += tr.dt[j];
			st_x += dx;
			st_e += pbn[j] * tr.dt[j];
			st_elev += tr.sin_b[j] * dx;
			if (empty_x < 0 && soc[j] < veh.soc_min)
				empty_x = st_x;
			if (k != keep && k != last)
				continue;
			if (k == keep)
				keep += stride;
			if (j + 1 == m) {
				/* A chunk's end: the kernel's sums themselves. */
				st_t = e.t;
				st_x = e.x;
				st_e = e.e_bn;
			}
			w.t = st_t;
			w.x = st_x;
			w.e_bn = st_e;
			w.elev = st_elev;
			/* Force and wheel power do not depend on the state of charge. */
			ev_backward_eval_trig(&veh, tr.v[j], tr.a[j], tr.sin_b[j], tr.cos_b[j], soc[j],
			    veh.aux_w, &st);
			w.f_w = st.f_w;
			w.p_wheel = st.p_wheel;
			w.v = cyc->v[COL_SPEED][k];
			w.p_bn = pbn[j];
			w.soc = soc[j];
			cs_push(&cs, &w);
		}
		w.elev = st_elev;
		w.t = e.t;
		w.x = e.x;
		w.e_bn = e.e_bn;
		ev_progress_add(m);
	}
	ev_progress_end();
	free(pbn);
	free(soc);
	ev_fast_trace_free(&tr);
	if (bad || ev_cancelled()) {
		run_free(r);
		ev_vehicle_free(&veh);
		return bad ? -1 : ev_err_set(err, "interrupted");
	}
	/* Counted as run log counts them: into infeasible_steps, and on their own. */
	e.infeasible += beyond;
	ev_set_energy_results(r, &e);
	run_set(r, "beyond_full_throttle_steps", (double)beyond, "");
	run_set(r, "battery_empty", empty_x >= 0, "");
	if (empty_x >= 0)
		run_set(r, "battery_empty_km", empty_x / 1e3, "km");
	if (stride > 1)
		run_set(r, "series_row_stride", (double)stride, "");
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}
