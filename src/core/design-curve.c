/* Curves of a design: consumption against speed, terminal speed against grade. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design-internal.h"
#include "xalloc.h"

/* Battery energy per distance at constant speed v (J/m). */
static double
cons_at(const struct ev_vehicle *veh, double v, double grade, double soc, double aux,
    int *infeasible)
{
	struct ev_bstep st;

	ev_backward_eval(veh, v, 0, grade, soc, aux, &st);
	*infeasible += st.infeasible != 0;
	return st.p_bn / v;
}

static const struct run_schema_row consumption_rows[] = {
	{ "v_opt_kmh_aux_*W", "km/h", "speed of least energy per km at auxiliary load *" },
	{ "wh_per_km_min_aux_*W", "Wh/km", "the energy per km at that speed" },
	{ "infeasible_steps", "", "curve points the motor or battery could not deliver" },
	RUN_SCHEMA_END
};
const struct run_schema ev_consumption_schema = { "consumption", "energy per km over "
	"cruise speed for a family of auxiliary loads (curve consumption)", consumption_rows };

int
ev_curve_consumption(const struct ev_params *p, const double *aux, int naux,
    double v_from, double v_to, double v_step, const char *title, struct ev_run **out,
    struct ev_err *err)
{
	double grade = par(p, P_GRADE), soc = par(p, P_SOC_INIT);
	struct ev_series *sv, *sw;
	struct ev_vehicle veh;
	struct ev_run *r;
	int k, infeasible = 0;
	long n, i;

	*out = NULL;
	if (!(v_from > 0) || !(v_to > v_from) || !(v_step > 0))
		return ev_err_set(err, "speeds: expected 0 < from < to and step > 0");
	n = (long)floor((v_to - v_from) / v_step + 1e-9) + 1;
	if (n > 100000)
		return ev_err_set(err, "speeds: more than 100000 points");
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	r = run_new("consumption", title);
	run_use_schema(r, &ev_consumption_schema);
	ev_reserve_series(r, (size_t)naux + 1);
	sv = run_series(r, "v", "km/h");
	for (i = 0; i < n; i++)
		series_push(sv, (v_from + v_step * (double)i) * KMH);
	for (k = 0; k < naux; k++) {
		char name[96];
		double best = INFINITY, a, b, c1, c2, f1, f2;
		long ib = 0;

		snprintf(name, sizeof name, "wh_per_km_aux_%gW", aux[k]);
		sw = run_series(r, name, "Wh/km");
		for (i = 0; i < n; i++) {
			double w = cons_at(&veh, v_from + v_step * (double)i, grade, soc, aux[k],
			    &infeasible) / 3.6;

			series_push(sw, w);
			if (w < best) {
				best = w;
				ib = i;
			}
		}
		/* Golden-section refinement of the grid minimum. */
		a = v_from + v_step * (double)(ib > 0 ? ib - 1 : 0);
		b = v_from + v_step * (double)(ib + 1 < n ? ib + 1 : n - 1);
		c1 = b - (b - a) * 0.6180339887498949;
		c2 = a + (b - a) * 0.6180339887498949;
		f1 = cons_at(&veh, c1, grade, soc, aux[k], &infeasible);
		f2 = cons_at(&veh, c2, grade, soc, aux[k], &infeasible);
		for (i = 0; i < 200 && b - a > 1e-9 * b; i++) {
			if (f1 < f2) {
				b = c2;
				c2 = c1;
				f2 = f1;
				c1 = b - (b - a) * 0.6180339887498949;
				f1 = cons_at(&veh, c1, grade, soc, aux[k], &infeasible);
			} else {
				a = c1;
				c1 = c2;
				f1 = f2;
				c2 = a + (b - a) * 0.6180339887498949;
				f2 = cons_at(&veh, c2, grade, soc, aux[k], &infeasible);
			}
		}
		snprintf(name, sizeof name, "v_opt_kmh_aux_%gW", aux[k]);
		run_set(r, name, 0.5 * (a + b) * KMH, "km/h");
		snprintf(name, sizeof name, "wh_per_km_min_aux_%gW", aux[k]);
		run_set(r, name, cons_at(&veh, 0.5 * (a + b), grade, soc, aux[k],
		    &infeasible) / 3.6, "Wh/km");
	}
	run_set(r, "infeasible_steps", infeasible, "");
	ev_vehicle_free(&veh);
	*out = r;
	return 0;
}

double
ev_terminal_speed(const struct ev_params *p, double beta)
{
	double m = par(p, P_MASS), g = par(p, P_GRAVITY);
	double f = m * g * (sin(beta) - par(p, P_CRR) * cos(beta));
	double k = 0.5 * par(p, P_RHO) * par(p, P_CDA);

	/* Gravity along the road against rolling resistance and drag (2.2 with F_w = 0). */
	if (f <= 0 || k <= 0)
		return 0;
	return fmax(sqrt(f / k) - par(p, P_WIND), 0);
}

static const struct run_schema_row terminal_rows[] = {
	{ "onset_grade_deg", "deg", "the slope where coasting starts (atan crr)" },
	{ "v_terminal_5deg_kmh", "km/h", "coasting terminal speed down a 5 degree slope" },
	{ "v_terminal_10deg_kmh", "km/h", "coasting terminal speed down a 10 degree slope" },
	RUN_SCHEMA_END
};
const struct run_schema ev_terminal_schema = { "terminal", "coasting terminal speed "
	"over slope (curve terminal)", terminal_rows };

int
ev_curve_terminal(const struct ev_params *p, double deg_from, double deg_to,
    double deg_step, const char *title, struct ev_run **out, struct ev_err *err)
{
	struct ev_series *sg, *sv;
	struct ev_run *r;
	long n, i;

	*out = NULL;
	if (!(par(p, P_CDA) > 0))
		return ev_err_set(err, "cda is 0: the terminal velocity is unbounded");
	if (!(deg_from >= 0) || !(deg_to > deg_from) || deg_to >= 90 || !(deg_step > 0))
		return ev_err_set(err, "grades: expected 0 <= from < to < 90 degrees, step > 0");
	n = (long)floor((deg_to - deg_from) / deg_step + 1e-9) + 1;
	if (n > 100000)
		return ev_err_set(err, "grades: more than 100000 points");
	r = run_new("terminal", title);
	run_use_schema(r, &ev_terminal_schema);
	ev_reserve_series(r, 2);
	sg = run_series(r, "grade_deg", "deg");
	sv = run_series(r, "v_terminal", "km/h");
	for (i = 0; i < n; i++) {
		double d = deg_from + deg_step * (double)i;

		series_push(sg, d);
		series_push(sv, ev_terminal_speed(p, d * M_PI / 180) * KMH);
	}
	run_set(r, "onset_grade_deg", atan(par(p, P_CRR)) * 180 / M_PI, "deg");
	run_set(r, "v_terminal_5deg_kmh", ev_terminal_speed(p, 5 * M_PI / 180) * KMH, "km/h");
	run_set(r, "v_terminal_10deg_kmh", ev_terminal_speed(p, 10 * M_PI / 180) * KMH, "km/h");
	*out = r;
	return 0;
}
