/*
 * run cycle on the fast kernel: the same numbers as the step-by-step model
 * (ev_backward_interval + ev_energy_add per row, what run cycle did before), and
 * series bounded by the output.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "design.h"
#include "params.h"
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
	return tap_done();
}
