/* A logged trip re-simulated with a vehicle, window by window (logmodel.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "logmodel.h"
#include "xalloc.h"

#define GRADE_WINDOW_M 100.0	/* grade from elevation over 100 m, as run log */
#define GAP_S 60.0		/* a longer interval is a gap, not driving */

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

static double
window_median(const double *y, size_t i0, size_t i1, double *tmp)
{
	size_t i, k = 0;

	for (i = i0; i <= i1; i++)
		if (isfinite(y[i]))
			tmp[k++] = y[i];
	if (k == 0)
		return NAN;
	qsort(tmp, k, sizeof *tmp, cmp_double);
	return k % 2 ? tmp[k / 2] : 0.5 * (tmp[k / 2 - 1] + tmp[k / 2]);
}

/* Closes window [i0, i1]: its logged power, or -1 when a cell is empty. */
static int
close_window(const struct ev_log *log, size_t i0, size_t i1, double *tmp,
    struct ev_logwin *w)
{
	double e = 0, dt = 0, ta = 0, el = 0;
	size_t i;
	int has_t = (log->has & LOG_HAS(LOG_AMBIENT)) != 0;
	int has_h = (log->has & LOG_HAS(LOG_ELEV)) != 0;

	for (i = i0; i < i1; i++) {
		double h = log->t_s[i + 1] - log->t_s[i];

		if (!isfinite(log->batt_W[i]) || !isfinite(log->batt_W[i + 1]) ||
		    !isfinite(log->speed_mps[i]) || !isfinite(log->speed_mps[i + 1]))
			return -1;
		e += 0.5 * (log->batt_W[i] + log->batt_W[i + 1]) * h;
		if (has_t)
			ta += 0.5 * (log->ambient_C[i] + log->ambient_C[i + 1]) * h;
		if (has_h)
			el += 0.5 * (log->elev_m[i] + log->elev_m[i + 1]) * h;
		dt += h;
	}
	w->i0 = i0;
	w->i1 = i1;
	w->dt = dt;
	w->p_log = e / dt;
	w->ambient_C = has_t && isfinite(ta) ? ta / dt : NAN;
	w->elev_m = has_h && isfinite(el) ? el / dt : NAN;
	w->hvac_w = (log->has & LOG_HAS(LOG_AUX)) ?
	    window_median(log->aux_W, i0, i1, tmp) : NAN;
	return 0;
}

int
ev_logmodel_init(struct ev_logmodel *m, const struct ev_log *log, double window_s,
    struct ev_err *err)
{
	size_t i0 = 0, i, cap;
	double *tmp;

	memset(m, 0, sizeof *m);
	if (!(log->has & LOG_HAS(LOG_POWER)))
		return ev_err_set(err, "%s has no battery power (neither a power column nor "
		    "voltage and current): nothing to compare the model with", log->name);
	if (log->n < 2 || log->t_s[log->n - 1] - log->t_s[0] < window_s)
		return ev_err_set(err, "%s lasts %.1f s, shorter than one %.0f s window",
		    log->name, log->n ? log->t_s[log->n - 1] - log->t_s[0] : 0, window_s);
	m->log = log;
	m->grade = xcalloc(log->n, sizeof *m->grade);
	if (ev_log_grade(log, GRADE_WINDOW_M, m->grade, &m->grade_why) != 0)
		memset(m->grade, 0, log->n * sizeof *m->grade);
	cap = (size_t)((log->t_s[log->n - 1] - log->t_s[0]) / window_s) + 2;
	m->w = xcalloc(cap, sizeof *m->w);
	tmp = xmalloc(log->n * sizeof *tmp);
	for (i = 1; i < log->n; i++) {
		int gap = log->t_s[i] - log->t_s[i - 1] > GAP_S;

		if (gap) {
			i0 = i;
			continue;
		}
		if (log->t_s[i] - log->t_s[i0] < window_s - 1e-9 && i + 1 < log->n)
			continue;
		/* The trip's last, partial window counts if it is half a window. */
		if (log->t_s[i] - log->t_s[i0] < 0.5 * window_s - 1e-9)
			m->dropped++;
		else if (m->nw < cap && close_window(log, i0, i, tmp, &m->w[m->nw]) == 0) {
			m->duration_s += m->w[m->nw].dt;
			m->nw++;
		} else {
			m->dropped++;
		}
		i0 = i;
	}
	free(tmp);
	if (m->nw == 0) {
		ev_logmodel_free(m);
		return ev_err_set(err, "%s: no %.0f s window with battery power and speed in "
		    "every sample", log->name, window_s);
	}
	return 0;
}

void
ev_logmodel_free(struct ev_logmodel *m)
{
	free(m->grade);
	free(m->w);
	memset(m, 0, sizeof *m);
}

double
ev_logmodel_aux(const struct ev_logmodel *m, size_t w, const struct ev_params *p)
{
	const struct ev_logwin *win = &m->w[w];
	double base = par(p, P_AUX_POWER);

	if (isfinite(win->hvac_w))
		return base + win->hvac_w;
	if (isfinite(win->ambient_C)) {
		struct ev_auxmodel am;

		ev_auxmodel_init(&am, p);
		return ev_aux_power(&am, win->ambient_C);
	}
	return base;
}

long
ev_logmodel_eval(const struct ev_logmodel *m, const struct ev_vehicle *veh,
    const struct ev_params *p, double *p_model)
{
	const struct ev_log *log = m->log;
	long bad = 0;
	size_t w, i;

	for (w = 0; w < m->nw; w++) {
		const struct ev_logwin *win = &m->w[w];
		const struct ev_vehicle *vw = veh;
		struct ev_vehicle at;
		double e = 0;

		if (ev_vehicle_at_ambient(veh, win->ambient_C, win->elev_m, &at))
			vw = &at;
		for (i = win->i0; i < win->i1; i++) {
			struct ev_bstep st;
			double dt = log->t_s[i + 1] - log->t_s[i];
			double soc = (log->has & LOG_HAS(LOG_SOC)) && isfinite(log->soc[i]) ?
			    log->soc[i] : 0.5;

			ev_backward_interval(vw, log->speed_mps[i], log->speed_mps[i + 1], dt,
			    m->grade[i], soc, 0, &st);
			e += st.p_batt * dt;
			bad += st.infeasible != 0;
		}
		p_model[w] = e / win->dt + ev_logmodel_aux(m, w, p);
	}
	return bad;
}
