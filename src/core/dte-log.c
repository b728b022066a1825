/*
 * A logged trip as a DTE discharge (dte replay): the logged battery energy, not a
 * simulated one, along the log's own distance. The trip rarely empties the pack, so
 * it is taken as the pack holding exactly the trip's energy: the remaining energy at
 * each point is what the rest of the trip used, and an estimator's DTE error there
 * is its error in the rest of the trip's energy per km, in km (eqs. 7.3, 7.9, 7.19).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dte.h"
#include "evlog.h"
#include "xalloc.h"

int
dte_trace_from_log(const struct ev_log *log, double idle_v, double temp_default,
    struct dte_trace *tr, struct ev_err *err)
{
	double *used, e_total, tsum = 0, tw = 0;
	size_t i, n = log->n;

	if (!(log->has & LOG_HAS(LOG_POWER)))
		return ev_err_set(err, "log %s has no battery power (nor voltage and current): "
		    "dte replay needs the logged energy", log->name);
	if (n < 2)
		return ev_err_set(err, "log %s: needs at least 2 samples", log->name);
	used = xmalloc(n * sizeof *used);
	ev_log_cumtrapz(log->t_s, log->batt_W, n, used);
	e_total = used[n - 1];
	if (!(e_total > 0)) {
		free(used);
		return ev_err_set(err, "log %s: the trip used no battery energy (%.4g kWh): "
		    "nothing to estimate", log->name, e_total / 3.6e6);
	}
	dte_trace_free(tr);
	tr->cap = tr->n = n;
	tr->t = xmalloc(n * sizeof(double));
	tr->x = xmalloc(n * sizeof(double));
	tr->eb = xmalloc(n * sizeof(double));
	tr->idle = xmalloc(n * sizeof(double));
	tr->tint = xmalloc(n * sizeof(double));
	tr->v_s = xmalloc(n * sizeof(double));
	tr->pb_s = xmalloc(n * sizeof(double));
	tr->paux_s = xmalloc(n * sizeof(double));
	tr->socq_s = xmalloc(n * sizeof(double));
	tr->mode_s = xcalloc(n, sizeof(double));
	tr->seg_s = xcalloc(n, sizeof(double));
	tr->record = 1;
	tr->e0 = e_total;
	tr->city_frac = -1;
	for (i = 0; i < n; i++) {
		double amb = isfinite(log->ambient_C[i]) ? log->ambient_C[i] : temp_default;

		tr->t[i] = log->t_s[i];
		tr->eb[i] = e_total - used[i];
		tr->v_s[i] = log->speed_mps[i];
		tr->pb_s[i] = isfinite(log->batt_W[i]) ? log->batt_W[i] : 0;
		tr->paux_s[i] = isfinite(log->aux_W[i]) ? log->aux_W[i] : 0;
		tr->socq_s[i] = isfinite(log->soc[i]) ? log->soc[i] : 0;
		tr->seg_s[i] = -1;	/* a log knows no Markov segment: the dashboard shows "-" */
		if (i == 0) {
			tr->x[0] = tr->idle[0] = tr->tint[0] = 0;
			continue;
		}
		{
			double dt = log->t_s[i] - log->t_s[i - 1];
			double va = 0.5 * (log->speed_mps[i] + log->speed_mps[i - 1]);
			double pa = isfinite(log->ambient_C[i - 1]) ? log->ambient_C[i - 1] :
			    temp_default;

			tr->x[i] = tr->x[i - 1] + va * dt;
			tr->idle[i] = tr->idle[i - 1] + (va < idle_v ? dt : 0);
			tr->tint[i] = tr->tint[i - 1] + 0.5 * (amb + pa) * dt;
			tsum += 0.5 * (amb + pa) * dt;
			tw += dt;
		}
	}
	free(used);
	tr->temp = tw > 0 ? tsum / tw : temp_default;
	if (!(tr->x[n - 1] > 0))
		return ev_err_set(err, "log %s: the vehicle did not move", log->name);
	return 0;
}

int
dte_train_traces(const struct dte_trace *const *hist, int nh,
    const struct dte_trace *const *train, int nt, const struct dte_opts *o,
    struct dte_model *m, struct ev_run *run, struct ev_err *err)
{
	size_t n = (size_t)nt * DTE_SAMPLES, r;
	double *x, *y, *soc, lo = HUGE_VAL, hi = -HUGE_VAL, cover = 0;
	int i, rc = 0;

	if (nt < DTE_LOG_MIN_TRIPS)
		return ev_err_set(err, "training on logs needs at least %d trips (%d samples, "
		    "one per 1 %% of each trip's energy), got %d", DTE_LOG_MIN_TRIPS,
		    DTE_LOG_MIN_TRIPS * DTE_SAMPLES, nt);
	for (i = 0; i < nh; i++)
		cover += hist[i]->x[hist[i]->n - 1];
	if (cover < o->window)
		return ev_err_set(err, "the history logs cover %.1f km, the long-term window "
		    "(dte.long_window) is %.1f km: set dte.long_window %.1f km or less, or give "
		    "more history", cover / 1e3, o->window / 1e3, floor(cover / 100) / 10);
	dte_model_free(m);
	if (dte_hist_build(&m->hist, hist, nh, o->window, 250, err) != 0)
		return -1;
	x = xmalloc(sizeof *x * n * DTE_NX);
	y = xmalloc(sizeof *y * n);
	soc = xmalloc(sizeof *soc * n);
	for (i = 0; i < nt && rc == 0; i++) {
		struct dte_trace tr = *train[i];
		size_t k, last = 0;

		/*
		 * The trip as driven: up to its last movement (what a parked car's heater
		 * uses afterwards has no distance left to divide, eq. 8.19's p_f).
		 */
		for (k = 1; k < tr.n; k++)
			if (tr.x[k] > tr.x[k - 1])
				last = k;
		tr.n = last + 1;
		tr.eb = xmalloc(sizeof *tr.eb * tr.n);
		for (k = 0; k < tr.n; k++)
			tr.eb[k] = train[i]->eb[k] - train[i]->eb[last];
		tr.e0 = tr.eb[0];
		if (tr.n < 3 || !(tr.e0 > 0))
			rc = ev_err_set(err, "training trip %d: no energy used while moving", i + 1);
		else
			dte_samples(&m->hist, o, o->window, o->t_ref, &tr, x + (size_t)i *
			    DTE_SAMPLES * DTE_NX, y + (size_t)i * DTE_SAMPLES, soc + (size_t)i *
			    DTE_SAMPLES);
		free(tr.eb);
		lo = fmin(lo, train[i]->temp);
		hi = fmax(hi, train[i]->temp);
	}
	for (r = 0; r < n && rc == 0; r++)
		if (!isfinite(y[r]) || !isfinite(x[r * DTE_NX + 1]))
			rc = ev_err_set(err, "training trip %zu: sample at %.0f %% of its energy "
			    "is not a number (p_f or a regressor undefined)", r / DTE_SAMPLES + 1,
			    soc[r]);
	if (rc == 0)
		rc = dte_fit_samples(m, o, x, y, soc, n, nt, run, err);
	if (rc == 0) {
		m->train_lo = lo;
		m->train_hi = hi;
		m->seed = 0;
		m->hist_logs = nh;
		/* The trips' names come from the caller (dte_model_set_logs). */
		m->origin = DTE_ORIGIN_LOGS;
	}
	free(x);
	free(y);
	free(soc);
	if (rc != 0)
		dte_model_free(m);
	return rc;
}
