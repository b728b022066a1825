/*
 * dte: train, save/load, run, errcurve and live of the DTE algorithms (thesis Ch.
 * 7-9); study and merge are in cmd-dte-study.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "args.h"
#include "cmd.h"
#include "frontend.h"
#include "dte-session.h"
#include "log-session.h"
#include "clock.h"
#include "results-fmt.h"

static const char *const coef_name[DTE_NX] = { "beta0", "beta_temp", "beta_idle",
    "beta_speed" };
static const char *const coef_unit[DTE_NX] = { "", "1/degC", "1/%", "1/(km/h)" };

/* Fewer discharges than this: the regression's statistics are flagged. */
#define DTE_MIN_DISCHARGES 20

static void
print_model(struct session *s, const struct dte_model *m)
{
	static const char *const label[DTE_NX] = { "(intercept)", "dT [degC]",
	    "dt_idle [%]", "dv [km/h]" };
	const struct ols_fit *f = &m->fit;
	/*
	 * The samples along one discharge share its temperature, driver and route:
	 * not independent. With no more discharges than coefficients the standard
	 * errors (and t, p) counted on the samples mean nothing: not shown.
	 */
	int nd = m->n_discharges, few = nd > 0 && nd <= DTE_NX, j;

	sess_out(s, "%-14s %12s %12s %10s %10s\n", "coefficient", "estimate", "std error",
	    "t", "p-value");
	for (j = 0; j < DTE_NX; j++) {
		char pv[32];

		if (few)
			sess_out(s, "%-14s %12.6g %12s %10s %10s\n", label[j], f->beta[j], "-",
			    "-", "-");
		else
			sess_out(s, "%-14s %12.6g %12.4g %10.4g %10s\n", label[j], f->beta[j],
			    f->se[j], f->t[j], dte_pval_str(pv, sizeof pv, f->pval[j]));
	}
	sess_out(s, "observations %d, error df %d, RMSE %.5g, R^2 %.4f (adjusted %.4f)\n",
	    f->n, f->df, f->rmse, f->r2, f->r2_adj);
	if (few)
		sess_out(s, "warning: the %d observations come from %d discharge%s, no more than "
		    "the %d coefficients: samples along a discharge are not independent, so "
		    "error df %d overstates what was learnt; no std errors, t or p-values "
		    "(train on at least %d discharges, dte.train_n)\n", f->n, nd,
		    nd == 1 ? "" : "s", DTE_NX, f->df, DTE_MIN_DISCHARGES);
	else if (nd > 0 && nd < DTE_MIN_DISCHARGES)
		sess_out(s, "warning: only %d discharges: samples along a discharge are not "
		    "independent, so the std errors, t and p-values (error df %d counts "
		    "samples) are optimistic; train on at least %d (dte.train_n)\n", nd, f->df,
		    DTE_MIN_DISCHARGES);
	if (!few) {
		char pv[32];

		sess_out(s, "F statistic vs constant model %.5g, p-value %s\n", f->f_stat,
		    dte_pval_str(pv, sizeof pv, f->f_p));
	}
	sess_out(s, "Cook's distance > 3 x mean: %d of %d (%.2f %%)\n", m->cook_outliers, f->n,
	    100.0 * m->cook_outliers / f->n);
	if (m->has_fit_all) {
		const struct ols_fit *a = &m->fit_all;

		sess_out(s, "the fit above leaves out the samples at SOC <= %g %%; on all %d "
		    "samples: RMSE %.5g, R^2 %.4f, beta_temp %.6g, beta_idle %.6g, "
		    "beta_speed %.6g\n", m->train_soc_min, a->n, a->rmse, a->r2,
		    a->beta[1], a->beta[2], a->beta[3]);
	}
}

/*
 * The results of dte train: the regression p_f/p_long = beta0 + beta_temp dT +
 * beta_idle dt_idle + beta_speed dv (eq. 8.16), one group of rows per coefficient
 * (coef_name, coef_unit), the fit's statistics, and with seeds=K each statistic's
 * mean and sd over the seeds.
 */
#define COEF_ROWS(c, u, what) \
	{ c, u, what " (eq. 8.16)" }, \
	{ "se_" c, u, "its standard error" }, \
	{ "t_" c, "", "its t statistic" }, \
	{ "p_" c, "", "its p-value" }, \
	{ c "_all", u, "the same fitted on all samples (when SOC-low ones are left out)" }, \
	{ c "_mean", u, "seeds=K: its mean over the K seeds" }, \
	{ c "_sd", u, "seeds=K: its sample sd over the seeds" }
static const struct run_schema_row dte_train_rows[] = {
	COEF_ROWS("beta0", "", "the regression's constant"),
	COEF_ROWS("beta_temp", "1/degC", "the coefficient of dT"),
	COEF_ROWS("beta_idle", "1/%", "the coefficient of dt_idle"),
	COEF_ROWS("beta_speed", "1/(km/h)", "the coefficient of dv"),
	{ "r2", "", "R^2 of the fit" },
	{ "r2_adj", "", "adjusted R^2" },
	{ "rmse", "", "root mean square residual (of p_f/p_long)" },
	{ "f_stat", "", "F statistic against the constant model" },
	{ "f_p", "", "its p-value" },
	{ "cook_outliers", "", "samples with Cook's distance over 3 x the mean" },
	{ "observations", "", "samples in the fit" },
	{ "cond", "", "condition number of the design matrix" },
	{ "history_wh_per_km", "Wh/km", "consumption of the model's long-term history" },
	{ "seed", "", "the training seed (0 when trained on logs)" },
	{ "trained_on_logs", "", "1 when trained on logged trips, 0 on simulated drives" },
	{ "train_logs", "", "trained on logs: how many training trips" },
	{ "history_logs", "", "trained on logs: how many history trips" },
	{ "r2_all", "", "R^2 on all samples" },
	{ "rmse_all", "", "RMSE on all samples" },
	{ "observations_all", "", "all samples" },
	{ "r2_mean", "", "seeds=K: mean R^2 over the seeds" },
	{ "r2_sd", "", "seeds=K: its sd" },
	{ "rmse_mean", "", "seeds=K: mean RMSE over the seeds" },
	{ "rmse_sd", "", "seeds=K: its sd" },
	{ "seeds", "", "seeds=K: K, the seeds trained" },
	RUN_SCHEMA_END
};
#undef COEF_ROWS
const struct run_schema dte_train_schema = { "dtetrain", "the DTE regression model "
	"trained on simulated discharges or logged trips (dte train)", dte_train_rows };

static void
model_results(struct ev_run *run, const struct dte_model *m)
{
	const struct ols_fit *f = &m->fit;
	char name[64];
	int j;

	for (j = 0; j < DTE_NX; j++) {
		run_set(run, coef_name[j], f->beta[j], coef_unit[j]);
		snprintf(name, sizeof name, "se_%s", coef_name[j]);
		run_set(run, name, f->se[j], coef_unit[j]);
		snprintf(name, sizeof name, "t_%s", coef_name[j]);
		run_set(run, name, f->t[j], "");
		snprintf(name, sizeof name, "p_%s", coef_name[j]);
		run_set(run, name, f->pval[j], "");
	}
	run_set(run, "r2", f->r2, "");
	run_set(run, "r2_adj", f->r2_adj, "");
	run_set(run, "rmse", f->rmse, "");
	run_set(run, "f_stat", f->f_stat, "");
	run_set(run, "f_p", f->f_p, "");
	run_set(run, "cook_outliers", m->cook_outliers, "");
	run_set(run, "observations", f->n, "");
	run_set(run, "cond", f->cond, "");
	run_set(run, "history_wh_per_km", m->hist.e[m->hist.n - 1] /
	    (m->hist.dx * (m->hist.n - 1)) / 3.6, "Wh/km");
	run_set(run, "seed", (double)m->seed, "");
	if (m->origin != DTE_ORIGIN_UNKNOWN)
		run_set(run, "trained_on_logs", m->origin == DTE_ORIGIN_LOGS, "");
	if (m->origin == DTE_ORIGIN_LOGS) {
		run_set(run, "train_logs", dte_origin_count(m->train_logs), "");
		run_set(run, "history_logs", dte_origin_count(m->history_logs), "");
	}
	if (m->has_fit_all) {
		for (j = 0; j < DTE_NX; j++) {
			snprintf(name, sizeof name, "%s_all", coef_name[j]);
			run_set(run, name, m->fit_all.beta[j], coef_unit[j]);
		}
		run_set(run, "r2_all", m->fit_all.r2, "");
		run_set(run, "rmse_all", m->fit_all.rmse, "");
		run_set(run, "observations_all", m->fit_all.n, "");
	}
}

/* The statistics a seed study reports: the coefficients, R^2 and RMSE. */
#define SEED_NSTAT (DTE_NX + 2)

static void
seed_stats(const struct ols_fit *f, double *v)
{
	int j;

	for (j = 0; j < DTE_NX; j++)
		v[j] = f->beta[j];
	v[DTE_NX] = f->r2;
	v[DTE_NX + 1] = f->rmse;
}

/*
 * dte train seeds=K: the same training with seeds S, S+1, ..., S+K-1 (the first is
 * the kept model); mean and sample standard deviation of each statistic, since one
 * seed's numbers move by more than their standard errors.
 */
static int
seed_study(struct session *s, const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, int k, struct ev_run *run)
{
	static const char *const extra[2] = { "r2", "rmse" };
	double mean[SEED_NSTAT] = { 0 }, m2[SEED_NSTAT] = { 0 }, v[SEED_NSTAT];
	struct dte_model tmp;
	char name[64];
	int i, j;

	memset(&tmp, 0, sizeof tmp);
	for (i = 0; i < k; i++) {
		const struct ols_fit *f = &dte_state_get(s)->model.fit;

		if (i > 0) {
			if (sess_interrupted(s) || dte_train(c, sk, o, seed + (uint64_t)i, &tmp,
			    NULL, &s->err) != 0) {
				dte_model_free(&tmp);
				if (sess_interrupted(s))
					return sess_error(s, "dte train seeds: interrupted");
				return sess_fail_prefix(s, "dte train seeds");
			}
			f = &tmp.fit;
		}
		seed_stats(f, v);
		/* Welford's update: no cancellation when the spread is small. */
		for (j = 0; j < SEED_NSTAT; j++) {
			double d = v[j] - mean[j];

			mean[j] += d / (i + 1);
			m2[j] += d * (v[j] - mean[j]);
		}
	}
	dte_model_free(&tmp);
	for (j = 0; j < SEED_NSTAT; j++) {
		double sd = k > 1 ? sqrt(m2[j] / (k - 1)) : 0;
		const char *nm = j < DTE_NX ? coef_name[j] : extra[j - DTE_NX];
		const char *unit = j < DTE_NX ? coef_unit[j] : "";

		snprintf(name, sizeof name, "%s_mean", nm);
		run_set(run, name, mean[j], unit);
		snprintf(name, sizeof name, "%s_sd", nm);
		run_set(run, name, sd, unit);
	}
	run_set(run, "seeds", k, "");
	return 0;
}

static void
print_seed_stats(struct session *s, const struct ev_run *run, uint64_t seed, int k)
{
	static const char *const nm[SEED_NSTAT] = { "beta0", "beta_temp", "beta_idle",
	    "beta_speed", "r2", "rmse" };
	char name[64];
	int j;

	sess_out(s, "over %d seeds %llu..%llu, mean (sd):", k, (unsigned long long)seed,
	    (unsigned long long)(seed + (uint64_t)k - 1));
	for (j = 0; j < SEED_NSTAT; j++) {
		const struct ev_scalar *mean, *sd;

		snprintf(name, sizeof name, "%s_mean", nm[j]);
		mean = run_get(run, name);
		snprintf(name, sizeof name, "%s_sd", nm[j]);
		sd = run_get(run, name);
		if (mean && sd)
			sess_out(s, "%s %s %.4g (%.2g)", j ? "," : "", nm[j], mean->v, sd->v);
	}
	sess_out(s, "\n");
}

/*
 * What every way of training does with a freshly trained model: record the vehicle
 * it was trained for, restart the adaptive estimator on it, and put the model's
 * figures in the run. Frees run on failure.
 */
static int
adopt_model(struct session *s, struct ev_run *run)
{
	struct dte_state *st = dte_state_get(s);
	char *settings = dte_session_settings(s);

	dte_model_set_vehicle(&st->model, s->vehicle ? s->vehicle : "(unnamed)", settings);
	free(settings);
	if (dte_session_adapt_reset(s) != 0) {
		run_free(run);
		return -1;
	}
	model_results(run, &st->model);
	return 0;
}

static int
do_train(struct session *s, int n, const double *lo, const double *hi,
    const struct cmd_optval *seedopt, int seeds, const char *as, int quiet)
{
	struct dte_state *st = dte_state_get(s);
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct ev_run *run;
	uint64_t seed;

	dte_session_seed(s, seedopt, &seed);
	if (dte_session_conf(s, &c, &o) != 0 || dte_open_source(s, &sk) != 0)
		return -1;
	if (n > 0)
		o.train_n = n;
	if (lo) {
		o.train_lo = *lo;
		o.train_hi = *hi;
	}
	if (o.train_lo > o.train_hi)
		return sess_error(s, "dte.train_lo is above dte.train_hi");
	run = run_new("dtetrain", sess_title(s));
	run_use_schema(run, &dte_train_schema);
	if (dte_train(&c, &sk, &o, seed, &st->model, run, &s->err) != 0) {
		run_free(run);
		return sess_fail_prefix(s, "dte train");
	}
	if (adopt_model(s, run) != 0)
		return -1;
	if (seeds > 1 && seed_study(s, &c, &sk, &o, seed, seeds, run) != 0) {
		run_free(run);
		return -1;
	}
	if (!quiet) {
		sess_out(s, "trained on %d discharges at %g..%g degC (seed %llu, %s source), "
		    "history %.0f km at %g degC, %.1f Wh/km\n", o.train_n, o.train_lo, o.train_hi,
		    (unsigned long long)seed, sk.name, o.window / 1e3, o.hist_temp,
		    dte_result_or_nan(run, "history_wh_per_km"));
		print_model(s, &st->model);
		if (seeds > 1)
			print_seed_stats(s, run, seed, seeds);
	}
	return sess_put_run(s, run, as);
}

/* dte run and dte study train with the defaults first when there is no model. */
int
dte_ensure_model(struct session *s)
{
	struct dte_state *st = dte_state_get(s);

	if (st->model.trained)
		return 0;
	sess_info(s, "no trained model: training with the defaults first (dte train)\n");
	return do_train(s, 0, NULL, NULL, NULL, 1, NULL, 1);
}

/* dte train logs=A,B,... [history=C,...]: the regression from logged trips. */
static int
train_on_logs(struct session *s, const char *train, const char *hist, const char *as)
{
	struct dte_state *st = dte_state_get(s);
	struct dte_trace *tt = NULL, *ht = NULL;
	const struct dte_trace **tp, **hp;
	int nt = 0, nh = 0, i, rc;
	struct dte_conf c;
	struct dte_opts o;
	struct ev_run *run;

	if (dte_session_conf(s, &c, &o) != 0)
		return -1;
	ev_vehicle_free(&c.veh);
	if (dte_log_traces(s, train, c.idle_v, o.hist_temp, &tt, &nt) != 0)
		return -1;
	if (dte_log_traces(s, hist ? hist : train, c.idle_v, o.hist_temp, &ht, &nh) != 0) {
		dte_log_traces_free(tt, nt);
		return -1;
	}
	tp = xmalloc(sizeof *tp * (size_t)nt);
	hp = xmalloc(sizeof *hp * (size_t)nh);
	for (i = 0; i < nt; i++)
		tp[i] = &tt[i];
	for (i = 0; i < nh; i++)
		hp[i] = &ht[i];
	run = run_new("dtetrain", sess_title(s));
	run_use_schema(run, &dte_train_schema);
	rc = dte_train_traces(hp, nh, tp, nt, &o, &st->model, run, &s->err);
	free(tp);
	free(hp);
	dte_log_traces_free(tt, nt);
	dte_log_traces_free(ht, nh);
	if (rc != 0) {
		run_free(run);
		return sess_fail_prefix(s, "dte train");
	}
	dte_model_set_logs(&st->model, train, hist ? hist : train);
	if (adopt_model(s, run) != 0)
		return -1;
	sess_out(s, "trained on %d logged trips at %.1f..%.1f degC, history %.1f km from %d "
	    "logged trip%s\n", nt, st->model.train_lo, st->model.train_hi, o.window / 1e3, nh,
	    nh == 1 ? "" : "s");
	print_model(s, &st->model);
	return sess_put_run(s, run, as);
}

static int
dte_train_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *lg = args_opt(a, "logs"), *hi = args_opt(a, "history");

	if (hi != NULL && lg == NULL)
		return sess_error(s, "history= goes with logs= (the simulated history is "
		    "dte.long_window km at dte.hist_temp)");
	if (lg != NULL) {
		if (a->npos > 0 || args_opt(a, "temps") || args_opt(a, "seed") ||
		    args_opt(a, "seeds"))
			return sess_error(s, "logs=: N, temps=, seed= and seeds= are for "
			    "simulated training");
		return train_on_logs(s, lg->text, hi ? hi->text : NULL, a->as);
	}
	const struct cmd_optval *t = args_opt(a, "temps");
	unsigned long long n = 0;

	if (a->npos == 1 && (args_u64(s, a->pos[0], "N (training discharges)", &n) != 0))
		return -1;
	if (a->npos == 1 && (n < 1 || n > 100000))
		return sess_error(s, "N: expected 1 to 100000 training discharges, got %llu", n);
	const struct cmd_optval *k = args_opt(a, "seeds");

	if (k && k->v != floor(k->v))
		return sess_error(s, "seeds=%s: expected a whole number of seeds", k->text);

	return do_train(s, (int)n, t ? &t->v : NULL, t ? &t->v2 : NULL, args_opt(a, "seed"),
	    k ? (int)k->v : 1, a->as, 0);
}

/* The results of dte run (and dte live), one discharge; * is an estimator or a third. */
static const struct run_schema_row dte_run_rows[] = {
	{ "seed", "", "the discharge's seed" },
	{ "temp_degC", "degC", "ambient temperature" },
	{ "distance_km", "km", "the true range: distance driven to soc_min" },
	{ "yhat_keyon", "", "the regression's p_f/p_long at key-on (eq. 8.16)" },
	{ "dT_keyon", "degC", "its regressor dT at key-on" },
	{ "didle_keyon", "%", "its regressor dt_idle at key-on" },
	{ "dv_keyon", "km/h", "its regressor dv at key-on" },
	{ "keyon_in80", "", "1 when the true range is in the 80 % interval at key-on" },
	{ "keyon_in95", "", "the same for the 95 % interval" },
	{ "infeasible_steps", "", "steps the vehicle could not follow" },
	{ "keyon_err_*_km", "km", "key-on error of estimator * (eq. 7.9)" },
	{ "over_*_km", "km", "mean overestimation of an estimator in a third (eq. 9.1)" },
	{ "under_*_km", "km", "mean underestimation in a third (eq. 9.2)" },
	{ "model_vehicle_match", "", "1 model trained for these settings, 0 other, -1 unknown" },
	/* dte replay (cmd-dte-replay.c): a logged trip as the discharge */
	{ "log_energy_kWh", "kWh", "dte replay: the trip's logged energy" },
	{ "log_wh_per_km", "Wh/km", "dte replay: its energy per km" },
	{ "points", "", "dte replay: evaluation points along the trip" },
	{ "temp_assumed", "", "dte replay: 1 when the log has no ambient (dte.hist_temp)" },
	{ "keyon_pf_err_*_pct", "%", "dte replay: key-on error of estimator * in p_f" },
	{ "mae_*_km", "km", "dte replay: mean absolute error of estimator * over the trip" },
	{ "out_of_range", "", "dte replay: 1 when the trip lies outside the training" },
	{ "vehicle_matches_log", "", "dte replay: 1 when the log's vehicle is the current one" },
	RUN_SCHEMA_END
};
const struct run_schema dte_run_schema = { "dte", "one DTE discharge (dte run, dte live) "
	"or a logged trip replayed as one (dte replay)", dte_run_rows };

static int
dte_run_run(struct session *s, const struct args *a)
{
	static const char *const third[3] = { "start", "middle", "end" };
	const struct cmd_optval *topt = args_opt(a, "temp");
	struct dte_state *st;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct dte_trace tr;
	struct dte_rec rec;
	struct ev_run *run;
	double temp = topt ? topt->v : 0;
	int have_temp = topt != NULL, j, k;
	uint64_t seed;
	char name[64];

	dte_session_seed(s, args_opt(a, "seed"), &seed);
	if (dte_ensure_model(s) != 0 || dte_session_conf(s, &c, &o) != 0 ||
	    dte_open_source(s, &sk) != 0)
		return -1;
	st = dte_state_get(s);
	memset(&tr, 0, sizeof tr);
	tr.record = 1;		/* t, v, soc ... beside the estimators, for the dashboard */
	run = run_new("dte", sess_title(s));
	run_use_schema(run, &dte_run_schema);
	if (dte_actual(&c, &sk, &st->model, &o, seed, 0, have_temp ? &temp : NULL, &tr, &rec,
	    run, &s->err) != 0) {
		dte_trace_free(&tr);
		run_free(run);
		return sess_fail_prefix(s, "dte run");
	}
	run_set(run, "seed", (double)seed, "");
	run_set(run, "temp_degC", rec.temp, "degC");
	run_set(run, "distance_km", rec.x_f / 1e3, "km");
	run_set(run, "yhat_keyon", rec.yhat0, "");
	run_set(run, "dT_keyon", rec.xv.dT, "degC");
	run_set(run, "didle_keyon", rec.xv.didle, "%");
	run_set(run, "dv_keyon", rec.xv.dv, "km/h");
	run_set(run, "keyon_in80", rec.in80, "");
	run_set(run, "keyon_in95", rec.in95, "");
	run_set(run, "infeasible_steps", (double)rec.infeasible, "");
	sess_out(s, "dte run at %.1f degC (seed %llu%s): true range %.1f km; errors in km are "
	    "estimate minus truth\n(positive: an overestimate, the car gets less far than "
	    "shown); key-on error, then the mean\noverestimate/underestimate in each third of "
	    "the discharge\n", rec.temp, (unsigned long long)seed,
	    dte_seed_origin(s, args_opt(a, "seed")), rec.x_f / 1e3);
	sess_out(s, "%-9s %9s %17s %17s %17s\n", "estimator", "key-on", "start", "middle", "end");
	for (j = 0; j < DTE_NEST; j++) {
		char fk[16], fo[16], fu[16];

		snprintf(name, sizeof name, "keyon_err_%s_km", dte_est_name[j]);
		run_set(run, name, rec.keyon[j] / 1e3, "km");
		rfmt_fit(fk, 9, 2, 0, rec.keyon[j] / 1e3);
		sess_out(s, "%-9s %s", dte_est_name[j], fk);
		for (k = 0; k < 3; k++) {
			double ov = rec.n_over[j][k] ? rec.over[j][k] / rec.n_over[j][k] / 1e3 : 0;
			double un = rec.n_under[j][k] ? rec.under[j][k] / rec.n_under[j][k] / 1e3 : 0;

			snprintf(name, sizeof name, "over_%s_%s_km", dte_est_name[j], third[k]);
			run_set(run, name, ov, "km");
			snprintf(name, sizeof name, "under_%s_%s_km", dte_est_name[j], third[k]);
			run_set(run, name, un, "km");
			rfmt_fit(fo, 7, 2, 1, ov);
			rfmt_fit(fu, 7, 2, 1, un);
			sess_out(s, "  %s/%s", fo, fu);
		}
		sess_out(s, "\n");
	}
	{
		struct ev_series *lo = run_series_find(run, "dte_regr_lo80");
		struct ev_series *hi = run_series_find(run, "dte_regr_hi80");
		struct ev_series *rg = run_series_find(run, "dte_regr");

		if (rg && rg->n > 0)
			sess_out(s, "regression DTE at key-on %.1f km, 80 %% interval %.1f..%.1f km\n",
			    rg->v[0], lo->v[0], hi->v[0]);
	}
	dte_trace_free(&tr);
	dte_model_vehicle_note(s, NULL, run);
	return sess_put_run(s, run, a->as);
}

/* The results of dte errcurve (eq. 7.15; the curve is the series e_pf, e_dte). */
static const struct run_schema_row errcurve_rows[] = {
	{ "e_dte_at_minus30_pct", "%", "DTE error when p_f is underestimated by 30 %" },
	{ "e_dte_at_plus30_pct", "%", "DTE error when p_f is overestimated by 30 %" },
	RUN_SCHEMA_END
};
const struct run_schema errcurve_schema = { "errcurve", "DTE error against the error "
	"in the future average power (dte errcurve, eq. 7.15)", errcurve_rows };

static int
dte_errcurve_run(struct session *s, const struct args *a)
{
	struct ev_run *run;
	struct ev_series *x, *y;
	int i;

	run = run_new("errcurve", "eq. 7.15");
	run_use_schema(run, &errcurve_schema);
	run_series(run, "e_pf", "%");
	run_series(run, "e_dte", "%");
	x = run_series_find(run, "e_pf");	/* after both exist: the array may move */
	y = run_series_find(run, "e_dte");
	for (i = -50; i <= 100; i++) {
		series_push(x, i);
		series_push(y, 100 * dte_err_frac(i / 100.0));
	}
	run_set(run, "e_dte_at_minus30_pct", 100 * dte_err_frac(-0.3), "%");
	run_set(run, "e_dte_at_plus30_pct", 100 * dte_err_frac(0.3), "%");
	sess_out(s, "future consumption p_f underestimated by 30 %% -> DTE error %+.3f %% "
	    "(an overestimate); overestimated by 30 %% -> %+.3f %%\n", 100 * dte_err_frac(-0.3),
	    100 * dte_err_frac(0.3));
	return sess_put_run(s, run, a->as);
}

/* dte live: a dte run, then its replay in the full-screen dashboard. */
static int
dte_live_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *speed = args_opt(a, "speed"), *log = args_opt(a, "log");

	if (log != NULL) {
		if (args_opt(a, "temp") != NULL || args_opt(a, "seed") != NULL)
			return sess_error(s, "log=%s: a logged trip has its own temperature and no "
			    "seed (temp= and seed= are for simulated discharges)", log->text);
		return dte_live_log(s, log->text, a->as, speed ? speed->v : 10);
	}
	/* Refuse before the discharge is computed, not after. */
	if (sess_live_ready(s) != 0)
		return -1;
	if (dte_run_run(s, a) != 0)
		return -1;
	return sess_live(s, s->runs.last, speed ? speed->v : 10);
}

/*
 * "trained on: ..." (dte show's output, dte load's information beside "loaded
 * FILE"): simulated, which logs, or not recorded.
 */
static void
print_origin(struct session *s, const struct dte_model *m, int info)
{
	struct ev_strbuf b = { 0 };

	dte_origin_text(m, &b);
	if (info)
		sess_info(s, "trained on: %s\n", b.s);
	else
		sess_out(s, "trained on: %s\n", b.s);
	sb_free(&b);
}

static int
dte_show_run(struct session *s, const struct args *a)
{
	struct dte_state *st = dte_state_get(s);
	struct ev_run *run;

	if (!st->model.trained)
		return sess_error(s, "no trained model (dte train or dte load FILE)");
	print_origin(s, &st->model, 0);
	print_model(s, &st->model);
	/* The same results as dte train's run: one schema for the model however it came. */
	run = run_new("dtetrain", sess_title(s));
	run_use_schema(run, &dte_train_schema);
	model_results(run, &st->model);
	return sess_put_run(s, run, a->as);
}

static int
dte_save_run(struct session *s, const struct args *a)
{
	struct dte_state *st = dte_state_get(s);

	if (dte_model_save(&st->model, a->pos[0], &s->err) != 0)
		return sess_fail(s);
	sess_info(s, "saved %s\n", a->pos[0]);
	return 0;
}

static int
dte_load_run(struct session *s, const struct args *a)
{
	struct dte_state *st = dte_state_get(s);

	if (dte_model_load(&st->model, a->pos[0], &s->err) != 0)
		return sess_fail(s);
	dte_model_vehicle_note(s, a->pos[0], NULL);
	if (dte_session_adapt_reset(s) != 0)
		return -1;
	if (fabs(st->model.window - par(&s->par, P_DTE_LONG_WINDOW)) > 1e-6)
		sess_info(s, "the model's long-term window is %g km (dte.long_window %g km "
		    "is used only when training)\n", st->model.window / 1e3,
		    par(&s->par, P_DTE_LONG_WINDOW) / 1e3);
	sess_info(s, "loaded %s\n", a->pos[0]);
	print_origin(s, &st->model, 1);
	return 0;
}

/* The options templates: one per sub-command, parsed by cmd_exec before the handler. */
static const struct cmd_opt train_opts[] = {
	DTE_OPT_TEMPS, CMD_OPT_SEED,
	{ .key = "seeds", .meta = "K", .type = OPT_NUMBER, .lo = 1, .hi = 1000,
	  .what = "train on seeds S..S+K-1: mean and sd of beta, R^2, RMSE", .complete = "5|10" },
	{ .key = "logs", .meta = "A,B,...", .type = OPT_LOGS,
	  .what = "train on logged trips (loaded names or files; patterns expand) instead of "
	  "simulated ones" },
	{ .key = "history", .meta = "A,B,...", .type = OPT_LOGS,
	  .what = "with logs=: the logged trips of the long-term history (default: the logs=)" },
	CMD_OPT_END
};
static const struct cmd_opt run_opts[] = { DTE_OPT_TEMP, CMD_OPT_SEED, CMD_OPT_END };
static const struct cmd_opt live_opts[] = {
	DTE_OPT_TEMP, CMD_OPT_SEED,
	{ .key = "speed", .meta = "X", .type = OPT_NUMBER, .lo = 1, .hi = 1000,
	  .what = "a time scale", .complete = "1|10|100" },
	{ .key = "log", .meta = "FILE", .type = OPT_WORD,
	  .what = "replay a logged trip (a file, or a log loaded by log load) instead of a "
	  "simulated discharge, as dte replay" },
	CMD_OPT_END
};
static const struct cmd_opt study_opts[] = {
	DTE_OPT_TEMPS, CMD_OPT_SEED,
	{ .key = "shard", .meta = "I/K", .type = OPT_WORD,
	  .what = "only shard I of K, 0 <= I < K (with out=)" },
	{ .key = "out", .meta = "FILE", .type = OPT_WORD,
	  .what = "the shard's records, for dte merge (with shard=)" },
	CMD_OPT_END
};

/*
 * The sub-commands of dte. A new one (dte score ...) is one more row here and its
 * handler above: cmd_exec parses its options, `help dte score`, completion and the
 * man page read the row.
 */
static const struct cmd_entry dte_sub[] = {
	{ .name = "train", .usage = "[N]", .minargs = 0, .maxargs = 1,
	  .opts = train_opts, .flags = CMD_AS, .run = dte_train_run,
	  .summary = "train the regression DTE on N discharges (Ch. 8)",
	  .help = "The historical dataset (dte.long_window km at dte.hist_temp), then\n"
	    "N (dte.train_n) training discharges at random temperatures in LO:HI, sampled\n"
	    "at every 1 % SOC; fits y = p_f/p_long = b0 + b1 dT + b2 dt_idle + b3 dv\n"
	    "(eqs. 8.16-8.19) by Householder QR and prints the coefficient table (Tables\n"
	    "8.2-8.3). Series: bin, count (residual histogram), cook. The samples of a\n"
	    "discharge are not independent: with at most 4 discharges (or trips) the table\n"
	    "shows no std error, t or p-value, and below 20 a warning calls them optimistic.\n"
	    "With dte.train_soc_min N the samples at SOC <= N % (where p_f spans a few\n"
	    "hundred metres) are left out of the fit; the fit on all samples is reported\n"
	    "too (results *_all). seeds=K trains again with seeds S+1..S+K-1 and reports\n"
	    "the mean and sample sd of beta, R^2 and RMSE (results *_mean, *_sd); the\n"
	    "model kept is seed S's.\n"
	    "logs=A,B,... trains on logged trips instead (Sec. 8.4 with real drives;\n"
	    "loaded names or files, at least 3): each trip, up to its last movement, is a\n"
	    "discharge of exactly the energy it logged, sampled at every 1 % of it at its\n"
	    "own mean ambient; the history (the long-term window) comes from the logs of\n"
	    "history=C,D,... (default: the same logs), which must cover dte.long_window.\n"
	    "A * ? [ pattern in either list expands to the files it matches (logs=tum/A*.csv).\n"
	    "  dte train logs=TripA01,TripA04,TripA17 history=TripA32,TripB29\n" },
	{ .name = "run", .minargs = 0, .maxargs = 0, .opts = run_opts, .flags = CMD_AS,
	  .run = dte_run_run,
	  .summary = "one actual discharge, every estimator against the true DTE",
	  .help = "Drives one discharge from a full pack to empty and runs every estimator\n"
	    "along it (1 km, running, long-term, blended, regression with its 80 % and\n"
	    "95 % prediction intervals, adaptive). The table gives per estimator the\n"
	    "key-on error and, in each third of the discharge, the mean overestimate and\n"
	    "the mean underestimate (eq. 9.1, 9.2). Errors are estimate minus truth, in km\n"
	    "(eq. 7.9): positive: an overestimate, the car gets less far than shown (the\n"
	    "stranding side); negative: an underestimate. Results keyon_err_EST_km,\n"
	    "over_EST_THIRD_km, under_EST_THIRD_km; series x, dte_true, dte_EST, err_EST\n"
	    "and the intervals. The regression's future temperature, idle share and mean\n"
	    "speed are known exactly unless dte.noise_temp, dte.noise_idle or\n"
	    "dte.noise_speed are set. seed=N repeats a discharge (the header prints the\n"
	    "seed used; help seed). Trains with the "
	    "defaults first if no model is trained." },
	{ .name = "live", .minargs = 0, .maxargs = 0, .opts = live_opts, .flags = CMD_AS,
	  .run = dte_live_run,
	  .summary = "dte run, replayed full screen as a dashboard",
	  .help = "The dte run of the same temp and seed, replayed full screen as a\n"
	    "dashboard (speed, power, SOC, energy, every estimator beside the true DTE,\n"
	    "a DTE strip chart) at speed=X times real time (default 10, 1 to 1000). Keys:\n"
	    "space pause, n or right one step, N one km, + and - time scale, a cycles the\n"
	    "estimators shown (and names them), p plots the run through plot.terminal and\n"
	    "plot.dir (a file, a window, or the text plot in the view) and says where it\n"
	    "went, ? help, q back to the prompt with the run kept. Needs a terminal of at\n"
	    "least 80x24 (any resize redraws); elsewhere use dte run." },
	{ .name = "replay", .usage = "[LOG]", .minargs = 0, .maxargs = 1, .flags = CMD_AS,
	  .complete = { "@log @file" }, .run = dte_replay_run,
	  .summary = "every estimator along a logged trip, on the logged energy",
	  .help = "LOG is a log loaded by log load, or a file (default: the last loaded). The\n"
	    "trip's logged battery energy (not a simulated one) is taken as all the pack\n"
	    "holds, so at each point the true DTE is the rest of the trip and an\n"
	    "estimator's error (7.9), in km, is its error in the rest of the trip's energy\n"
	    "per km scaled by the distance left. Prints per estimator the key-on error, the\n"
	    "key-on error of the future consumption p_f (%), the mean absolute error and\n"
	    "the over/under-estimation by third (9.1-9.2): results keyon_err_EST_km,\n"
	    "keyon_pf_err_EST_pct, mae_EST_km, over_/under_EST_THIRD_km; the series of dte\n"
	    "run (plot dte). The long-term window starts in the model's history (simulated\n"
	    "with the current vehicle); the regression's future temperature, idle share\n"
	    "and mean speed are the trip's own (a log without ambient takes dte.hist_temp,\n"
	    "said as assumed: temp_assumed 1). A trip outside the training (ambient outside\n"
	    "its temperatures, mean speed over 1.5 x its profiles') is warned of:\n"
	    "out_of_range 1. Trains with the defaults first if no model is trained. Warns,\n"
	    "as run log does, when the log's format names another vehicle than the\n"
	    "current one (result vehicle_matches_log). Where a stretch gave energy back\n"
	    "(a descent), an estimate of p_f can be 0 or less (mostly the 1 km average's):\n"
	    "its DTE there is unbounded, and the points are counted in a warning." },
	{ .name = "study", .usage = "N", .minargs = 1, .maxargs = 1, .opts = study_opts,
	  .flags = CMD_AS, .run = dte_study_run,
	  .summary = "N actual discharges: key-on error statistics (Ch. 9)",
	  .help = "N actual discharges at random temperatures (default 0:22); key-on error\n"
	    "statistics per estimator, paired t-test blend vs regression, reduction (9.3),\n"
	    "slopes against dT, didle, dv with a test that blend and regression slopes\n"
	    "differ, interval coverage and stranding risk (overestimate > dte.strand).\n"
	    "Runs on `threads` threads; results are identical for any thread count.\n"
	    "Ctrl-C stops a study (nothing is stored; the session and model stay).\n"
	    "With shard=I/K out=FILE: only discharges floor(I N/K) .. floor((I+1) N/K)-1\n"
	    "(I from 0 to K-1), their per-discharge records written to FILE (exact hex\n"
	    "floats; header with N, seed, I/K and fingerprints of the model, source and\n"
	    "parameters). Every shard needs the same model: the same session (training is\n"
	    "deterministic from the seed) or, simpler, dte load of one saved model.\n"
	    "Trains with the defaults first if no model is trained." },
	{ .name = "merge", .usage = "FILE ...", .minargs = 1, .maxargs = -1,
	  .flags = CMD_AS, .complete = { "@file" }, .run = dte_merge_run,
	  .summary = "merge the shard files of dte study N shard=I/K out=FILE",
	  .help = "The K shard files (any order; * ? [ patterns expanded) into exactly the\n"
	    "results dte study N gives; refuses missing, duplicate, truncated or\n"
	    "mismatched shards. Each shard carries its model's vehicle record, so the\n"
	    "merged study warns, as dte study does, when that model was trained for other\n"
	    "settings than the session's, and sets model_vehicle_match (-1 for shards of\n"
	    "a model without a record, or written by an evbench before shards had one)." },
	{ .name = "errcurve", .minargs = 0, .maxargs = 0, .flags = CMD_AS,
	  .run = dte_errcurve_run,
	  .summary = "DTE error versus power error, eq. 7.15, as a series" },
	{ .name = "save", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = dte_save_run,
	  .summary = "write the trained model as exact text",
	  .help = "The file also records the vehicle the model was trained for: its name,\n"
	    "every setting that changes a discharge's numbers (param lines, as in shards)\n"
	    "and their fingerprint (vehicle_hash); and what it was trained on (origin\n"
	    "simulated, or origin logs with a train_log and history_log line per trip).\n"
	    "dte load and dte show print it; older files load with it not recorded.\n" },
	{ .name = "load", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = dte_load_run,
	  .summary = "read a model written by dte save",
	  .help = "Warns when the model was trained for other settings than the session's,\n"
	    "naming each (trained vs now), and \"trained vehicle unknown\" for a file\n"
	    "without the vehicle record; an edited record is refused. dte run, study,\n"
	    "merge, score and adapt repeat the warning and set the result\n"
	    "model_vehicle_match:\n"
	    "  1   trained for these settings\n"
	    "  0   trained for other settings\n"
	    "  -1  not known (an older model file)\n" },
	/* issue 20 (cmd-dte-score.c) */
	{ .name = "score", .usage = "[N]", .minargs = 0, .maxargs = 1, .opts = dte_score_opts,
	  .flags = CMD_AS, .run = dte_score_run,
	  .summary = "rank every estimator on the same N seeded discharges (default 200)",
	  .help = "The discharges of dte study N with the same seed, each scored for every\n"
	    "estimator of the table (paired): key-on error (mean, |mean|, sd), mean absolute\n"
	    "error over the start, middle and end thirds of the distance (Sec. 9.1), the\n"
	    "worst overestimate in the last 20 km (mean over discharges, and the largest:\n"
	    "stranding risk), jitter (how far the displayed estimate moves beyond the\n"
	    "distance driven, m per km), key-on coverage of the 80 % interval where an\n"
	    "estimator has one (regr, adapt), and a rank by the mean of its ranks over\n"
	    "|key-on|, the three MAEs, worst end and jitter. Results <column>_<estimator>;\n"
	    "one series per column over the estimators (plot score); out=FILE.csv or\n"
	    "FILE.json writes the table. Identical for any thread count." },
	{ .name = "adapt", .usage = "[N]", .minargs = 0, .maxargs = 1, .opts = dte_adapt_opts,
	  .flags = CMD_AS, .run = dte_adapt_run,
	  .summary = "offline vs adaptive regression as a different driver drives N discharges",
	  .help = "A driver unlike the training data (temps=LO:HI: another season;\n"
	    "mass=M: a heavier vehicle; aggressive: aggressive driving throughout) drives N\n"
	    "discharges in a row (default 20). Before each, the offline regression and the\n"
	    "adaptive one (recursive least squares, forgetting factor dte.rls_lambda,\n"
	    "started from the offline model or from=nothing) are scored on it; after it,\n"
	    "the adaptive one learns the discharge's 100 samples (one per 1 % SOC, known\n"
	    "once the discharge has ended). Mean over reps=R replications (default 20):\n"
	    "series discharge, keyon_abs_offline, keyon_abs_adapt, mae_offline, mae_adapt,\n"
	    "confidence (plot adapt). The confidence is the SOC-weighted recent share of\n"
	    "its forecasts of the future consumption within dte.rls_tol. Afterwards the\n"
	    "session's adaptive estimator is replication 1's. The long-term average stays\n"
	    "the model's history: the study isolates what the coefficients learn." },
	{ .name = "show", .minargs = 0, .maxargs = 0, .flags = CMD_AS, .run = dte_show_run,
	  .summary = "print the trained model's source and coefficient table",
	  .help = "Prints what the model was trained on (simulated discharges, the logged\n"
	    "trips of dte train logs= and of its history, or not recorded for a model\n"
	    "file written before the record) and its coefficient table. Results: the\n"
	    "coefficients as dte train's, trained_on_logs (1 or 0), and with logs\n"
	    "train_logs and history_logs (how many trips).\n" },
	CMD_SUB_END
};

const struct cmd_entry cmd_dte_entry = {
	.name = "dte",
	.summary = "train, run and compare the Distance-to-Empty algorithms",
	.help = "The DTE algorithms of thesis Ch. 7-9 on discharges of the current vehicle\n"
	    "(vehicle use sedan-ev). dte run and dte study train with the defaults first\n"
	    "if no model is trained.",
	.sub = dte_sub,
};
