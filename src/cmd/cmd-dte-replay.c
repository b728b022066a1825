/*
 * dte replay LOG and dte live log=FILE: every DTE estimator along a logged trip, on
 * the logged energy (dte_trace_from_log: the pack taken to hold exactly the trip's
 * energy), scored as dte run scores a simulated discharge.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte-session.h"
#include "frontend.h"
#include "log-session.h"
#include "results-fmt.h"

static const char *const third_name[3] = { "start", "middle", "end" };

/* The key-on error in the rest of the trip's energy per km, from the DTE error. */
static double
pf_err_pct(double x_f, double keyon)
{
	/* est = E/p_f, truth = x_f = E/p_true: p_f/p_true = x_f/(x_f + err). */
	return (x_f / (x_f + keyon) - 1) * 100;
}

static void
replay_results(struct session *s, struct ev_run *run, const struct dte_rec *rec,
    const struct ev_log *log, double e_trip)
{
	int has_t = (log->has & LOG_HAS(LOG_AMBIENT)) != 0;
	int j, k, n = rec->n_third[0] + rec->n_third[1] + rec->n_third[2];
	char name[80];

	run_set(run, "distance_km", rec->x_f / 1e3, "km");
	run_set(run, "log_energy_kWh", e_trip / 3.6e6, "kWh");
	run_set(run, "log_wh_per_km", e_trip / 3.6 / rec->x_f, "Wh/km");
	run_set(run, "temp_degC", rec->temp, "degC");
	run_set(run, "yhat_keyon", rec->yhat0, "");
	run_set(run, "points", n, "");
	run_set(run, "temp_assumed", !has_t, "");
	sess_out(s, "dte replay of log %s (%s): %.2f km, %.3f kWh logged (%.1f Wh/km), %s "
	    "ambient %.1f degC\n", log->name, log->format, rec->x_f / 1e3, e_trip / 3.6e6,
	    e_trip / 3.6 / rec->x_f, has_t ? "mean" : "assumed (dte.hist_temp)", rec->temp);
	sess_out(s, "the pack taken to hold the trip's energy: errors (km) are those of the "
	    "rest of the trip's energy per km\n");
	sess_out(s, "%-9s %9s %10s %9s %17s %17s %17s\n", "estimator", "key-on", "p_f err",
	    "MAE", "start", "middle", "end");
	for (j = 0; j < DTE_NEST; j++) {
		char fk[16], fp[16], fm[16], fo[16], fu[16];
		double mae = 0;

		for (k = 0; k < 3; k++)
			mae += rec->abs_err[j][k];
		mae = n > 0 ? mae / n : 0;
		snprintf(name, sizeof name, "keyon_err_%s_km", dte_est_name[j]);
		run_set(run, name, rec->keyon[j] / 1e3, "km");
		snprintf(name, sizeof name, "keyon_pf_err_%s_pct", dte_est_name[j]);
		run_set(run, name, pf_err_pct(rec->x_f, rec->keyon[j]), "%");
		snprintf(name, sizeof name, "mae_%s_km", dte_est_name[j]);
		run_set(run, name, mae / 1e3, "km");
		rfmt_fit(fk, 9, 3, 0, rec->keyon[j] / 1e3);
		rfmt_fit(fp, 9, 1, 0, pf_err_pct(rec->x_f, rec->keyon[j]));
		rfmt_fit(fm, 9, 3, 0, mae / 1e3);
		sess_out(s, "%-9s %s %s%% %s", dte_est_name[j], fk, fp, fm);
		for (k = 0; k < 3; k++) {
			double ov = rec->n_over[j][k] ? rec->over[j][k] / rec->n_over[j][k] / 1e3 : 0;
			double un = rec->n_under[j][k] ? rec->under[j][k] / rec->n_under[j][k] /
			    1e3 : 0;

			snprintf(name, sizeof name, "over_%s_%s_km", dte_est_name[j], third_name[k]);
			run_set(run, name, ov, "km");
			snprintf(name, sizeof name, "under_%s_%s_km", dte_est_name[j], third_name[k]);
			run_set(run, name, un, "km");
			rfmt_fit(fo, 7, 3, 1, ov);
			rfmt_fit(fu, 7, 3, 1, un);
			sess_out(s, "  %s/%s", fo, fu);
		}
		sess_out(s, "\n");
	}
}

/*
 * A stretch that gave back energy (a descent with regeneration) leaves an estimate
 * of the future consumption at 0 or below, mostly the 1 km average's: the DTE there
 * is the energy over a floor of 1e-3 J/m, millions of km, and it swamps that
 * estimator's MAE and over-estimates. Said, with where, rather than left as numbers.
 */
static void
warn_unbounded(struct session *s, const struct dte_rec *rec)
{
	int j, n = rec->n_third[0] + rec->n_third[1] + rec->n_third[2];

	for (j = 0; j < DTE_NEST; j++)
		if (rec->n_floor[j] > 0)
			sess_info(s, "warning: %s: at %d of %d points the estimated consumption "
			    "was 0 or less (the stretch behind gave back energy): its DTE there "
			    "is unbounded (the energy left over a floor of 1e-3 J/m), so its MAE "
			    "and over-estimates mean nothing\n", dte_est_name[j], rec->n_floor[j], n);
}

#define SPEED_FAR_ABOVE 1.5	/* trip mean speed over the history's: outside training */

/*
 * The regression is trained on discharges at dte.temp_lo..hi-like temperatures
 * and on the Markov profiles (their pace is the history's): a trip outside either
 * is an extrapolation, so its numbers get a caveat naming the range.
 */
static void
warn_out_of_range(struct session *s, struct ev_run *run, const struct dte_model *m,
    const struct ev_log *log, const struct dte_trace *tr)
{
	const struct dte_hist *h = &m->hist;
	double t_trip = tr->t[tr->n - 1] - tr->t[0], v_trip, v_hist;
	int out = 0;

	if (!(log->has & LOG_HAS(LOG_AMBIENT)))
		sess_info(s, "note: %s has no ambient channel: its temperature is assumed, "
		    "dte.hist_temp %.1f degC\n", log->name, tr->temp);
	if (m->train_hi >= m->train_lo && (tr->temp < m->train_lo - 0.5 ||
	    tr->temp > m->train_hi + 0.5)) {
		sess_info(s, "warning: the trip's ambient %.1f degC is outside the regression's "
		    "training temperatures %.1f..%.1f degC: its estimates extrapolate\n",
		    tr->temp, m->train_lo, m->train_hi);
		out = 1;
	}
	if (h->n > 1 && t_trip > 0 && h->t[h->n - 1] - h->t[0] > 0) {
		v_trip = tr->x[tr->n - 1] / t_trip;
		v_hist = (h->n - 1) * h->dx / (h->t[h->n - 1] - h->t[0]);
		if (v_trip > SPEED_FAR_ABOVE * v_hist) {
			sess_info(s, "warning: the trip's mean speed %.1f km/h is far above the "
			    "training profiles' %.1f km/h (the model's history): its estimates "
			    "extrapolate\n", v_trip * 3.6, v_hist * 3.6);
			out = 1;
		}
	}
	run_set(run, "out_of_range", out, "");
}

/* One log's replay into a stored run (kind "dte": plot dte and the live view work). */
static int
replay(struct session *s, const char *word, const char *as)
{
	const struct ev_log *log;
	struct dte_state *st;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_trace tr;
	struct dte_rec rec;
	struct ev_run *run;
	char *title;
	int rc;

	if ((log = log_session_get(s, word, &s->err)) == NULL)
		return sess_fail(s);
	if (dte_ensure_model(s) != 0 || dte_session_conf(s, &c, &o) != 0)
		return -1;
	st = dte_state_get(s);
	memset(&tr, 0, sizeof tr);
	rc = dte_trace_from_log(log, c.idle_v, o.hist_temp, &tr, &s->err);
	ev_vehicle_free(&c.veh);
	if (rc != 0) {
		dte_trace_free(&tr);
		return sess_fail(s);
	}
	title = xasprintf("%s, log %s", sess_title(s), log->name);
	run = run_new("dte", title);
	run_use_schema(run, &dte_run_schema);
	free(title);
	if (dte_evaluate(&st->model, &o, &tr, NULL, &rec, run, &s->err) != 0) {
		dte_trace_free(&tr);
		run_free(run);
		return sess_fail(s);
	}
	log_vehicle_check(s, &log, 1, run);
	replay_results(s, run, &rec, log, tr.e0);
	warn_unbounded(s, &rec);
	warn_out_of_range(s, run, &st->model, log, &tr);
	if (tr.x[tr.n - 1] < o.eval_dx * 3)
		sess_info(s, "note: a %.2f km trip holds only %d evaluation points (dte.eval_dx "
		    "%.0f m)\n", tr.x[tr.n - 1] / 1e3, rec.n_third[0] + rec.n_third[1] +
		    rec.n_third[2], o.eval_dx);
	if (st->model.hist_logs > 0)
		sess_info(s, "note: the long-term and regression estimators start from the model's "
		    "history (%.0f km of %d logged trips)\n", st->model.window / 1e3,
		    st->model.hist_logs);
	else
		sess_info(s, "note: the long-term and regression estimators start from the model's "
		    "history (%.0f km simulated with the current vehicle at %.0f degC; dte train "
		    "logs= takes logged trips)\n", st->model.window / 1e3, o.hist_temp);
	dte_trace_free(&tr);
	return sess_put_run(s, run, as);
}

void
dte_log_traces_free(struct dte_trace *tr, int n)
{
	int i;

	for (i = 0; i < n; i++)
		dte_trace_free(&tr[i]);
	free(tr);
}

int
dte_log_traces(struct session *s, const char *list, double idle_v, double temp,
    struct dte_trace **out, int *nout)
{
	char *buf = xstrdup(list), *save = NULL, *w;
	struct dte_trace *tr = NULL;
	const struct ev_log *log, **seen = NULL;
	int n = 0, rc = 0, j;

	for (w = strtok_r(buf, ",", &save); w != NULL && rc == 0; w = strtok_r(NULL, ",", &save)) {
		tr = xrealloc(tr, sizeof *tr * (size_t)(n + 1));
		seen = xrealloc(seen, sizeof *seen * (size_t)(n + 1));
		memset(&tr[n], 0, sizeof tr[n]);
		seen[n] = log = log_session_get(s, w, &s->err);
		/* A trip named twice would count its samples twice (smaller errors). */
		for (j = 0; log != NULL && j < n; j++)
			if (seen[j] == log) {
				rc = sess_error(s, "%s is named twice (log %s): name each trip once",
				    w, log->name);
				break;
			}
		if (rc == 0 && (log == NULL ||
		    dte_trace_from_log(log, idle_v, temp, &tr[n], &s->err) != 0))
			rc = sess_fail(s);
		n++;
	}
	free(seen);
	free(buf);
	if (rc != 0) {
		dte_log_traces_free(tr, n);
		return -1;
	}
	*out = tr;
	*nout = n;
	return 0;
}

int
dte_replay_run(struct session *s, const struct args *a)
{
	return replay(s, a->npos ? a->pos[0] : NULL, a->as);
}

int
dte_live_log(struct session *s, const char *file, const char *as, double speed)
{
	if (sess_live_ready(s) != 0)
		return -1;
	if (replay(s, file, as) != 0)
		return -1;
	return sess_live(s, s->runs.last, speed);
}
