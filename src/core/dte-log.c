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
