/*
 * dte adapt and dte score (issue 20): the adaptive regression against the offline
 * one for a driver unlike the training data, and the scoreboard that ranks every
 * estimator of the table (dte-estimators.def) on the same seeded discharges.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "dte-adapt.h"
#include "dte-session.h"
#include "fileio.h"

int
dte_session_adapt_reset(struct session *s)
{
	struct dte_state *st = dte_state_get(s);

	if (dte_adapt_reset(&st->model, par(&s->par, P_DTE_RLS_LAMBDA), par(&s->par,
	    P_DTE_RLS_TOL), par(&s->par, P_DTE_RLS_START) == 0, &s->err) != 0)
		return sess_fail(s);
	return 0;
}

/* ------------------------------------------------------------- dte adapt */

const struct cmd_opt dte_adapt_opts[] = {
	{ .key = "reps", .meta = "R", .type = OPT_UINT,
	  .what = "independent replications averaged, 1 to 10000 (default 20)" },
	DTE_OPT_TEMPS,
	{ .key = "mass", .meta = "M", .type = OPT_QUANTITY, .q = Q_MASS, .unit = "kg",
	  .what = "the driver's vehicle mass (default the mass parameter)" },
	{ .key = "aggressive", .type = OPT_FLAG,
	  .what = "aggressive driving throughout (Markov source)" },
	{ .key = "from", .meta = "offline|nothing", .type = OPT_WORD,
	  .what = "start the adaptive regression from the offline model or from nothing",
	  .complete = "offline|nothing" },
	CMD_OPT_SEED,
	CMD_OPT_END
};

/* The results of dte adapt (the sequence itself is the series, plot adapt). */
static const struct run_schema_row dte_adapt_rows[] = {
	{ "keyon_abs_offline_late_km", "km", "mean |key-on error| of the offline regression "
	  "over the last half of the discharges" },
	{ "keyon_abs_adapt_late_km", "km", "the same for the adaptive regression" },
	{ "keyon_abs_offline_first_km", "km", "|key-on error| of the offline regression, first "
	  "discharge" },
	{ "keyon_abs_adapt_first_km", "km", "the same for the adaptive regression" },
	{ "confidence_last_pct", "%", "the adaptive regression's confidence after the last" },
	{ "discharges", "", "discharges in each sequence" },
	{ "reps", "", "replications of the sequence" },
	{ "seed", "", "the seed" },
	{ "lambda", "", "the RLS forgetting factor" },
	{ "model_vehicle_match", "", "1 model trained for these settings, 0 other, -1 unknown" },
	RUN_SCHEMA_END
};
const struct run_schema dte_adapt_schema = { "dteadapt", "offline against adaptive "
	"regression over a sequence of discharges (dte adapt)", dte_adapt_rows };

int
dte_adapt_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *v;
	struct dte_state *st;
	struct dte_adapt_opts ao;
	struct dte_adapt_rec *out;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct ev_series *se[6];
	struct ev_run *run;
	struct rls final;
	unsigned long long n = 20;
	uint64_t seed;
	double mass = 0;
	int j, r, rc;
	static const char *const sname[6] = { "discharge", "keyon_abs_offline",
	    "keyon_abs_adapt", "mae_offline", "mae_adapt", "confidence" };
	static const char *const sunit[6] = { "", "km", "km", "km", "km", "%" };

	if (a->npos == 1 && args_u64(s, a->pos[0], "N (discharges)", &n) != 0)
		return -1;
	if (n < 1 || n > 10000)
		return sess_error(s, "N: expected 1 to 10000 discharges, got %llu", n);
	memset(&ao, 0, sizeof ao);
	ao.n = (int)n;
	ao.reps = (v = args_opt(a, "reps")) ? (int)fmin(v->u, 1e6) : 20;
	if (ao.reps < 1 || ao.reps > 10000)
		return sess_error(s, "reps: expected 1 to 10000 replications");
	ao.lambda = par(&s->par, P_DTE_RLS_LAMBDA);
	ao.tol = par(&s->par, P_DTE_RLS_TOL);
	ao.from_fit = par(&s->par, P_DTE_RLS_START) == 0;
	if ((v = args_opt(a, "from")) != NULL) {
		if (strcmp(v->text, "offline") != 0 && strcmp(v->text, "nothing") != 0)
			return sess_error(s, "from=%s: expected offline or nothing", v->text);
		ao.from_fit = strcmp(v->text, "offline") == 0;
	}
	dte_session_seed(s, args_opt(a, "seed"), &seed);
	if (dte_ensure_model(s) != 0 || dte_session_conf(s, &c, &o) != 0)
		return -1;
	rc = args_opt(a, "aggressive") ? dte_open_source_aggressive(s, &sk) :
	    dte_open_source(s, &sk);
	if (rc != 0)
		return -1;
	ao.temp_lo = o.temp_lo;
	ao.temp_hi = o.temp_hi;
	if ((v = args_opt(a, "temps")) != NULL) {
		ao.temp_lo = v->v;
		ao.temp_hi = v->v2;
	}
	if ((v = args_opt(a, "mass")) != NULL) {
		if (!(v->v >= 1 && v->v <= 100000))
			return sess_error(s, "mass: expected 1 to 100000 kg");
		mass = v->v;
		c.veh.m = mass;		/* a heavier (or lighter) vehicle than the one trained */
	}
	st = dte_state_get(s);
	out = xcalloc((size_t)ao.n * (size_t)ao.reps, sizeof *out);
	if (dte_adapt_study(&c, &sk, &st->model, &o, &ao, seed, out, &final, &s->err) != 0) {
		free(out);
		return sess_fail_prefix(s, "dte adapt");
	}
	run = run_new("dteadapt", sess_title(s));
	run_use_schema(run, &dte_adapt_schema);
	for (j = 0; j < 6; j++)
		run_series(run, sname[j], sunit[j]);
	for (j = 0; j < 6; j++)
		se[j] = run_series_find(run, sname[j]);
	sess_out(s, "dte adapt: %d discharges in a row at %g..%g degC%s%s (seed %llu, %s "
	    "source), %d replications; adaptive regression from %s, lambda %g\n", ao.n,
	    ao.temp_lo, ao.temp_hi, mass > 0 ? ", mass " : "", mass > 0 ? "changed" : "",
	    (unsigned long long)seed, sk.name, ao.reps, ao.from_fit ? "the offline model" :
	    "nothing", ao.lambda);
	sess_out(s, "%9s %13s %13s %13s %13s %11s\n", "discharge", "|key-on| off", "|key-on| "
	    "adapt", "MAE offline", "MAE adapt", "confidence");
	for (j = 0; j < ao.n; j++) {
		double m[5] = { 0 };

		for (r = 0; r < ao.reps; r++) {
			const struct dte_adapt_rec *q = &out[(size_t)r * (size_t)ao.n + (size_t)j];

			m[0] += fabs(q->keyon_off) / 1e3 / ao.reps;
			m[1] += fabs(q->keyon_ad) / 1e3 / ao.reps;
			m[2] += q->mae_off / 1e3 / ao.reps;
			m[3] += q->mae_ad / 1e3 / ao.reps;
			m[4] += 100 * q->conf / ao.reps;
		}
		series_push(se[0], j + 1);
		for (r = 0; r < 5; r++)
			series_push(se[r + 1], m[r]);
		if (j < 5 || j == ao.n - 1 || (j + 1) % 10 == 0)
			sess_out(s, "%9d %13.2f %13.2f %13.2f %13.2f %10.1f%%\n", j + 1, m[0], m[1],
			    m[2], m[3], m[4]);
	}
	{
		/* The last half of the sequence: what adaptation buys once it has settled. */
		double off = 0, ad = 0;
		int k0 = ao.n / 2, cnt = 0;

		for (j = k0; j < ao.n; j++, cnt++) {
			off += se[1]->v[j];
			ad += se[2]->v[j];
		}
		run_set(run, "keyon_abs_offline_late_km", off / cnt, "km");
		run_set(run, "keyon_abs_adapt_late_km", ad / cnt, "km");
		run_set(run, "keyon_abs_offline_first_km", se[1]->v[0], "km");
		run_set(run, "keyon_abs_adapt_first_km", se[2]->v[0], "km");
		run_set(run, "confidence_last_pct", se[5]->v[ao.n - 1], "%");
		sess_out(s, "mean |key-on error| over discharges %d..%d: offline %.2f km, adaptive "
		    "%.2f km\n", k0 + 1, ao.n, off / cnt, ad / cnt);
	}
	run_set(run, "discharges", ao.n, "");
	run_set(run, "reps", ao.reps, "");
	run_set(run, "seed", (double)seed, "");
	run_set(run, "lambda", ao.lambda, "");
	free(out);
	/* Replication 0's regression is now the session's adaptive estimator. */
	st->model.adapt = final;
	sess_info(s, "the adaptive estimator now holds replication 1's regression after %d "
	    "discharges (dte run, dte score and dte live use it)\n", ao.n);
	dte_model_vehicle_note(s, NULL, run);
	return sess_put_run(s, run, a->as);
}

/* ------------------------------------------------------------- dte score */

/* Per-estimator sums over discharges, fed in index order (any thread count). */
struct score_acc {
	struct st_moments keyon[DTE_NEST], abskeyon[DTE_NEST], mae[DTE_NEST][3];
	struct st_moments worst[DTE_NEST];
	double worst_max[DTE_NEST], jitter[DTE_NEST], jitter_dx, cov[DTE_NEST], cov_n[DTE_NEST];
	double cov_dist[DTE_NEST], dist;
	uint64_t n;
};

static int
score_fn(void *arg, uint64_t index, const struct dte_rec *r, struct ev_err *err)
{
	struct score_acc *sa = arg;
	int j, k;

	(void)index;
	(void)err;
	for (j = 0; j < DTE_NEST; j++) {
		st_push(&sa->keyon[j], r->keyon[j] / 1e3);
		st_push(&sa->abskeyon[j], fabs(r->keyon[j]) / 1e3);
		for (k = 0; k < 3; k++)
			if (r->n_third[k] > 0)
				st_push(&sa->mae[j][k], r->abs_err[j][k] / r->n_third[k] / 1e3);
		if (isfinite(r->worst_end[j])) {
			st_push(&sa->worst[j], r->worst_end[j] / 1e3);
			if (sa->n == 0 || r->worst_end[j] / 1e3 > sa->worst_max[j])
				sa->worst_max[j] = r->worst_end[j] / 1e3;
		}
		sa->jitter[j] += r->jitter[j];
		if (r->cov80[j] >= 0) {
			sa->cov[j] += r->cov80[j];
			sa->cov_n[j] += 1;
			sa->cov_dist[j] += r->cov80_dist[j];
		}
	}
	sa->jitter_dx += r->jitter_dx;
	sa->dist += r->x_f;
	sa->n++;
	return 0;
}

/* The criteria of the rank, each the smaller the better. */
enum { C_KEYON, C_MAE0, C_MAE1, C_MAE2, C_WORST, C_JITTER, NCRIT };

static double
crit(const struct score_acc *sa, int j, int c)
{
	switch (c) {
	case C_KEYON: return sa->abskeyon[j].mean;
	case C_MAE0: case C_MAE1: case C_MAE2: return sa->mae[j][c - C_MAE0].mean;
	case C_WORST: return fmax(0, sa->worst[j].mean);	/* underestimates do not strand */
	default: return sa->jitter_dx > 0 ? sa->jitter[j] / sa->jitter_dx : 0;
	}
}

/* Mean rank over the criteria (ties share the better rank); the rank orders by it. */
static void
ranks(const struct score_acc *sa, double *mean_rank, int *rank)
{
	int j, k, c;

	for (j = 0; j < DTE_NEST; j++) {
		mean_rank[j] = 0;
		for (c = 0; c < NCRIT; c++) {
			int better = 0;

			/* Differences of rounding (adapt before it learns = regr) are ties. */
			for (k = 0; k < DTE_NEST; k++)
				better += crit(sa, k, c) < crit(sa, j, c) - 1e-9 * fabs(crit(sa, j, c));
			mean_rank[j] += (1.0 + better) / NCRIT;
		}
	}
	for (j = 0; j < DTE_NEST; j++) {
		rank[j] = 1;
		for (k = 0; k < DTE_NEST; k++)
			rank[j] += mean_rank[k] < mean_rank[j] - 1e-12 ||
			    (fabs(mean_rank[k] - mean_rank[j]) <= 1e-12 && k < j);
	}
}

static const char *const col_name[] = { "keyon_mean", "keyon_abs_mean", "keyon_sd",
    "mae_start", "mae_middle", "mae_end", "worst_end_mean", "worst_end_max", "jitter",
    "cover80_keyon", "cover80_dist", "mean_rank", "rank" };
#define NCOL (sizeof col_name / sizeof col_name[0])
static const char *const col_unit[NCOL] = { "km", "km", "km", "km", "km", "km", "km", "km",
    "m/km", "%", "%", "", "" };

/* The results of dte score: a cell per column (col_name) and estimator (*). */
static const struct run_schema_row dte_score_rows[] = {
	{ "keyon_mean_*", "km", "mean key-on error of estimator * (estimate minus truth)" },
	{ "keyon_abs_mean_*", "km", "mean |key-on error|" },
	{ "keyon_sd_*", "km", "standard deviation of the key-on error" },
	{ "mae_start_*", "km", "mean absolute error in the first third of the discharge" },
	{ "mae_middle_*", "km", "... in the middle third" },
	{ "mae_end_*", "km", "... in the last third" },
	{ "worst_end_mean_*", "km", "mean worst overestimate in the last 20 km" },
	{ "worst_end_max_*", "km", "largest overestimate in the last 20 km, all discharges" },
	{ "jitter_*", "m/km", "how much the estimate moves per km beyond the distance driven" },
	{ "cover80_keyon_*", "%", "key-on true ranges in the 80 % interval (estimators with one)" },
	{ "cover80_dist_*", "%", "distance inside the 80 % interval" },
	{ "mean_rank_*", "", "mean rank over the columns" },
	{ "rank_*", "", "place on the scoreboard (1 best)" },
	{ "discharges", "", "discharges scored" },
	{ "seed", "", "the seed (the discharges of dte study N seed=S)" },
	{ "model_vehicle_match", "", "1 model trained for these settings, 0 other, -1 unknown" },
	RUN_SCHEMA_END
};
const struct run_schema dte_score_schema = { "dtescore", "every DTE estimator on the "
	"same discharges (dte score)", dte_score_rows };

static int
is_cov(size_t col)
{
	return strncmp(col_name[col], "cover80", 7) == 0;
}

/* A table cell: two decimals, or an exponent for the wild (the 1 km estimator). */
static const char *
cell(char *buf, size_t n, double v)
{
	snprintf(buf, n, fabs(v) < 1e4 ? "%6.2f" : "%6.0e", v);
	return buf;
}

/* The scoreboard's values of estimator j, in col_name's order (NAN: no interval). */
static void
row_values(const struct score_acc *sa, const double *mr, const int *rk, int j, double *v)
{
	v[0] = sa->keyon[j].mean;
	v[1] = sa->abskeyon[j].mean;
	v[2] = st_sd(&sa->keyon[j]);
	v[3] = sa->mae[j][0].mean;
	v[4] = sa->mae[j][1].mean;
	v[5] = sa->mae[j][2].mean;
	v[6] = sa->worst[j].mean;
	v[7] = sa->worst_max[j];
	v[8] = 1e3 * crit(sa, j, C_JITTER);
	v[9] = sa->cov_n[j] > 0 ? 100 * sa->cov[j] / sa->cov_n[j] : NAN;
	v[10] = sa->cov_n[j] > 0 && sa->dist > 0 ? 100 * sa->cov_dist[j] / sa->dist : NAN;
	v[11] = mr[j];
	v[12] = rk[j];
}

/* CSV or JSON by the file's extension, written atomically. */
static int
write_score(struct session *s, const char *path, const struct score_acc *sa,
    const double *mr, const int *rk)
{
	struct ev_strbuf b = { 0 };
	const char *dot = strrchr(path, '.');
	int json = dot && strcmp(dot, ".json") == 0, j;
	size_t c;

	if (!json && !(dot && strcmp(dot, ".csv") == 0))
		return sess_error(s, "out=%s: expected a .csv or .json file", path);
	if (json)
		sb_printf(&b, "{\"discharges\": %llu, \"estimators\": [\n",
		    (unsigned long long)sa->n);
	else {
		sb_printf(&b, "estimator");
		for (c = 0; c < NCOL; c++)
			sb_printf(&b, ",%s%s%s%s", col_name[c], col_unit[c][0] ? " (" : "",
			    col_unit[c], col_unit[c][0] ? ")" : "");
		sb_printf(&b, "\n");
	}
	for (j = 0; j < DTE_NEST; j++) {
		double v[NCOL];

		row_values(sa, mr, rk, j, v);
		sb_printf(&b, json ? "  {\"estimator\": \"%s\"" : "%s", dte_est_name[j]);
		for (c = 0; c < NCOL; c++) {
			if (json)
				sb_printf(&b, ", \"%s\": ", col_name[c]);
			else
				sb_printf(&b, ",");
			if (isfinite(v[c]))
				sb_printf(&b, "%.17g", v[c]);
			else
				sb_printf(&b, json ? "null" : "");
		}
		sb_printf(&b, json ? "}%s\n" : "\n", json && j + 1 < DTE_NEST ? "," : "");
	}
	if (json)
		sb_printf(&b, "]}\n");
	if (ev_write_atomic(path, b.s, b.n, &s->err) != 0) {
		sb_free(&b);
		return sess_fail(s);
	}
	sb_free(&b);
	return 0;
}

const struct cmd_opt dte_score_opts[] = {
	DTE_OPT_TEMPS, CMD_OPT_SEED,
	{ .key = "out", .meta = "FILE", .type = OPT_WORD,
	  .what = "the table as FILE.csv or FILE.json" },
	CMD_OPT_END
};

int
dte_score_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *v;
	struct dte_state *st;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct score_acc *sa;
	struct ev_run *run;
	unsigned long long n = 200;
	double mr[DTE_NEST];
	int rk[DTE_NEST], j, order[DTE_NEST];
	uint64_t seed;
	size_t col;

	if (a->npos == 1 && args_u64(s, a->pos[0], "N (discharges)", &n) != 0)
		return -1;
	if (n < 2 || n > 10000000)
		return sess_error(s, "N: expected 2 to 10000000 discharges, got %llu", n);
	if ((v = args_opt(a, "out")) != NULL) {
		const char *dot = strrchr(v->text, '.');

		/* Refused before the discharges are driven, not after. */
		if (!(dot && (strcmp(dot, ".csv") == 0 || strcmp(dot, ".json") == 0)))
			return sess_error(s, "out=%s: expected a .csv or .json file", v->text);
	}
	dte_session_seed(s, args_opt(a, "seed"), &seed);
	if (dte_ensure_model(s) != 0 || dte_session_conf(s, &c, &o) != 0 ||
	    dte_open_source(s, &sk) != 0)
		return -1;
	if ((v = args_opt(a, "temps")) != NULL) {
		o.temp_lo = v->v;
		o.temp_hi = v->v2;
	}
	st = dte_state_get(s);
	sa = xcalloc(1, sizeof *sa);
	/* The discharges of dte study N with this seed: every estimator on the same ones. */
	if (dte_study_range(&c, &sk, &st->model, &o, seed, 0, n, score_fn, sa, &s->err) != 0) {
		free(sa);
		return sess_fail_prefix(s, "dte score");
	}
	ranks(sa, mr, rk);
	run = run_new("dtescore", sess_title(s));
	run_use_schema(run, &dte_score_schema);
	run_series(run, "estimator", "");
	for (col = 0; col < NCOL; col++)
		if (!is_cov(col))
			run_series(run, col_name[col], col_unit[col]);
	for (j = 0; j < DTE_NEST; j++) {
		double vals[NCOL];
		char name[96];

		row_values(sa, mr, rk, j, vals);
		series_push(run_series_find(run, "estimator"), j + 1);
		for (col = 0; col < NCOL; col++) {
			/* Coverage only where there is an interval: results, not series. */
			if (!is_cov(col))
				series_push(run_series_find(run, col_name[col]), vals[col]);
			if (!isfinite(vals[col]))
				continue;
			snprintf(name, sizeof name, "%s_%s", col_name[col], dte_est_name[j]);
			run_set(run, name, vals[col], col_unit[col]);
		}
		order[rk[j] - 1] = j;
	}
	run_set(run, "discharges", (double)n, "");
	run_set(run, "seed", (double)seed, "");
	sess_out(s, "dte score: %llu discharges at %g..%g degC (seed %llu, %s source); every "
	    "estimator on the same discharges, km\n", n, o.temp_lo, o.temp_hi,
	    (unsigned long long)seed, sk.name);
	sess_out(s, "key-on error = estimate minus true range (positive: an overestimate)\n");
	sess_out(s, "%-8s %17s %6s  %-17s %13s %7s %8s %4s\n", "", "key-on error", "",
	    "MAE by third", "worst end", "jitter", "cover80", "");
	sess_out(s, "%-8s %6s %6s %6s %6s %6s %6s %6s %6s %7s %8s %4s\n", "estimator", "mean",
	    "|mean|", "sd", "start", "middle", "end", "mean", "max", "m/km", "key-on", "rank");
	for (j = 0; j < DTE_NEST; j++) {
		int e = order[j];
		double vals[NCOL];
		char cov[16];

		row_values(sa, mr, rk, e, vals);
		if (isfinite(vals[9]))
			snprintf(cov, sizeof cov, "%.1f%%", vals[9]);
		else
			snprintf(cov, sizeof cov, "-");
		char cl[9][24];
		int q;

		for (q = 0; q < 8; q++)
			cell(cl[q], sizeof cl[q], vals[q]);
		snprintf(cl[8], sizeof cl[8], fabs(vals[8]) < 1e5 ? "%7.1f" : "%7.0e", vals[8]);
		sess_out(s, "%-8s %s %s %s %s %s %s %s %s %s %8s %4d\n", dte_est_name[e], cl[0],
		    cl[1], cl[2], cl[3], cl[4], cl[5], cl[6], cl[7], cl[8], cov, rk[e]);
	}
	sess_out(s, "worst end: the largest overestimate in the last %.0f km (stranding risk); "
	    "jitter: the displayed estimate's moves beyond the distance driven, per km; rank: "
	    "by the mean rank over |key-on|, the three MAEs, worst end and jitter\n",
	    DTE_END_WINDOW / 1e3);
	if (isfinite(st->model.adapt.w) && st->model.adapt.p > 0)
		sess_out(s, "adaptive regression: %ld samples learnt, confidence %.1f %%\n",
		    st->model.adapt.n, 100 * rls_confidence(&st->model.adapt));
	if ((v = args_opt(a, "out")) != NULL && write_score(s, v->text, sa, mr, rk) != 0) {
		free(sa);
		run_free(run);
		return -1;
	}
	free(sa);
	dte_model_vehicle_note(s, NULL, run);
	return sess_put_run(s, run, a->as);
}
