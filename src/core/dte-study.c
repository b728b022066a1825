/* Actual discharges and the Monte Carlo study (thesis Ch. 9): records, sums, results. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cancel.h"
#include "dte-internal.h"
#include "pool.h"
#include "progress.h"
#include "xalloc.h"

/* ------------------------------------------------------ actual discharges */

int
dte_actual(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed,
    uint64_t index, const double *temp, struct dte_trace *tr, struct dte_rec *rec,
    struct ev_run *run, struct ev_err *err)
{
	struct ev_rng rng;
	double t, noise[3];

	/* Fixed draw order: temperature, three forecast errors, then the profile. */
	dte_stream(&rng, seed, DTE_TAG_ACTUAL, index);
	t = o->temp_lo + (o->temp_hi - o->temp_lo) * ev_rng_uniform(&rng);
	noise[0] = o->noise_temp * ev_rng_normal(&rng);
	noise[1] = o->noise_idle * ev_rng_normal(&rng);
	noise[2] = o->noise_speed * ev_rng_normal(&rng);
	if (temp)
		t = *temp;
	if (dte_dataset_discharge(c, sk, &rng, t, tr, err) != 0)
		return -1;
	if (m == NULL)
		return 0;
	return dte_evaluate(m, o, tr, noise, rec, run, err);
}

struct study_ctx {
	const struct dte_conf *c;
	const struct dte_source_kind *sk;
	const struct dte_model *m;
	const struct dte_opts *o;
	uint64_t seed;
	uint64_t base;
	struct worker_trace *ws;
	struct dte_rec *rec;
};

static int
study_task(void *ctx, int worker, size_t i, struct ev_err *err)
{
	struct study_ctx *sc = ctx;

	sc->ws[worker].tr.no_breakdown = 1;	/* a study reads no energy breakdown */
	return dte_actual(sc->c, sc->sk, sc->m, sc->o, sc->seed, sc->base + i, NULL,
	    &sc->ws[worker].tr, &sc->rec[i], NULL, err);
}

/* The study's sums, updated in index order. */
struct dte_acc {
	struct st_moments keyon[DTE_NEST], abskeyon[DTE_NEST], diff_abs, diff_signed;
	struct st_moments reduction;
	struct st_slope slope[DTE_NEST][3];
	double better, strand[DTE_NEST], strand_dist[DTE_NEST], dist, in80, in95;
	double in80_dist, in95_dist, n, reduction_skipped, infeasible;
	size_t cap;
};

struct dte_acc *
dte_acc_new(size_t series_cap)
{
	struct dte_acc *s = xcalloc(1, sizeof *s);

	s->cap = series_cap;
	return s;
}

void
dte_acc_free(struct dte_acc *s)
{
	free(s);
}

void
dte_acc_add(struct dte_acc *s, const struct dte_rec *r, struct ev_run *run)
{
	double eb = fabs(r->keyon[DTE_BLEND]), er = fabs(r->keyon[DTE_REGR]), red = 0;
	int j;

	s->n += 1;
	for (j = 0; j < DTE_NEST; j++) {
		st_push(&s->keyon[j], r->keyon[j] / 1e3);
		st_push(&s->abskeyon[j], fabs(r->keyon[j]) / 1e3);
		st_slope_push(&s->slope[j][0], r->xv.dT, r->keyon[j] / 1e3);
		st_slope_push(&s->slope[j][1], r->xv.didle, r->keyon[j] / 1e3);
		st_slope_push(&s->slope[j][2], r->xv.dv, r->keyon[j] / 1e3);
		s->strand[j] += r->strand[j];
		s->strand_dist[j] += r->strand_dist[j];
	}
	s->dist += r->x_f;
	st_push(&s->diff_abs, (eb - er) / 1e3);
	st_push(&s->diff_signed, (r->keyon[DTE_BLEND] - r->keyon[DTE_REGR]) / 1e3);
	s->better += er < eb;
	if (eb > 0) {
		red = (er - eb) / eb * 100;				/* eq. 9.3 */
		st_push(&s->reduction, red);
	} else {
		s->reduction_skipped++;
	}
	s->in80 += r->in80;
	s->in95 += r->in95;
	s->in80_dist += r->in80_dist;
	s->in95_dist += r->in95_dist;
	s->infeasible += r->infeasible;
	if (s->n <= (double)s->cap) {
		series_push(run_series(run, "keyon_err_blend", "km"), r->keyon[DTE_BLEND] / 1e3);
		series_push(run_series(run, "keyon_err_regr", "km"), r->keyon[DTE_REGR] / 1e3);
		series_push(run_series(run, "reduction_pct", "%"), red);
		series_push(run_series(run, "dT", "degC"), r->xv.dT);
		series_push(run_series(run, "didle", "%"), r->xv.didle);
		series_push(run_series(run, "dv", "km/h"), r->xv.dv);
	}
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/*
 * The results of a study (dte study, and dte merge of its shards): dte_acc_results
 * sets all but the last four, which the command adds. * is an estimator
 * (dte_est_name).
 */
static const struct run_schema_row dte_study_rows[] = {
	{ "discharges", "", "discharges in the study" },
	{ "keyon_err_*_km", "km", "mean key-on error of estimator * (estimate minus truth)" },
	{ "keyon_err_sd_*_km", "km", "its standard deviation" },
	{ "keyon_abs_err_*_km", "km", "mean |key-on error|" },
	{ "keyon_abs_err_sd_*_km", "km", "its standard deviation" },
	{ "strand_share_*", "", "fraction of discharges where * overestimates by more than "
	  "dte.strand at some point" },
	{ "strand_dist_share_*", "", "fraction of the distance driven so overestimated" },
	{ "slope_temp_*", "km/degC", "slope of *'s key-on error against dT" },
	{ "slope_idle_*", "km/%", "slope against dt_idle" },
	{ "slope_speed_*", "km/(km/h)", "slope against dv" },
	{ "slope_se_temp_*", "km/degC", "standard error of the slope against dT" },
	{ "slope_se_idle_*", "km/%", "... against dt_idle" },
	{ "slope_se_speed_*", "km/(km/h)", "... against dv" },
	{ "slope_diff_p_*", "", "p-value that blend's and regr's slopes differ (temp, idle, speed)" },
	{ "paired_t_p", "", "paired t-test of |key-on error|, regression vs blend: p-value" },
	{ "paired_t", "", "its t statistic" },
	{ "paired_t_p_signed", "", "the same test on the signed errors: p-value" },
	{ "regr_better_frac", "", "fraction of discharges where the regression is closer" },
	{ "reduction_mean_pct", "%", "mean change of |key-on error|, regression vs blend" },
	{ "reduction_sd_pct", "%", "its standard deviation" },
	{ "reduction_of_means_pct", "%", "change of the mean |key-on error|" },
	{ "reduction_median_pct", "%", "median change (when the discharges are kept)" },
	{ "coverage80", "", "fraction of key-on true ranges in the 80 % interval" },
	{ "coverage95", "", "the same for the 95 % interval" },
	{ "coverage80_dist", "", "fraction of the distance inside the 80 % interval" },
	{ "coverage95_dist", "", "the same for the 95 % interval" },
	{ "distance_mean_km", "km", "mean true range" },
	{ "infeasible_steps", "", "steps the vehicle could not follow, all discharges" },
	{ "seed", "", "the study's seed" },
	{ "temp_lo_degC", "degC", "lowest ambient temperature drawn" },
	{ "temp_hi_degC", "degC", "highest ambient temperature drawn" },
	{ "model_vehicle_match", "", "dte study: 1 model trained for these settings, 0 "
	  "other, -1 unknown; dte merge: the same for the shards' model" },
	RUN_SCHEMA_END
};
const struct run_schema dte_study_schema = { "dtestudy", "a Monte Carlo study of DTE "
	"discharges (dte study N, dte merge of its shards; Sec. 9.2)", dte_study_rows };

void
dte_acc_results(const struct dte_acc *s, struct ev_run *run)
{
	static const char *const var[3] = { "temp", "idle", "speed" };
	static const char *const vunit[3] = { "km/degC", "km/%", "km/(km/h)" };
	char name[96];
	double t, b, se;
	int j, v;

	run_set(run, "discharges", s->n, "");
	for (j = 0; j < DTE_NEST; j++) {
		snprintf(name, sizeof name, "keyon_err_%s_km", dte_est_name[j]);
		run_set(run, name, s->keyon[j].mean, "km");
		snprintf(name, sizeof name, "keyon_err_sd_%s_km", dte_est_name[j]);
		run_set(run, name, st_sd(&s->keyon[j]), "km");
		snprintf(name, sizeof name, "keyon_abs_err_%s_km", dte_est_name[j]);
		run_set(run, name, s->abskeyon[j].mean, "km");
		snprintf(name, sizeof name, "keyon_abs_err_sd_%s_km", dte_est_name[j]);
		run_set(run, name, st_sd(&s->abskeyon[j]), "km");
		snprintf(name, sizeof name, "strand_share_%s", dte_est_name[j]);
		run_set(run, name, s->strand[j] / s->n, "");
		snprintf(name, sizeof name, "strand_dist_share_%s", dte_est_name[j]);
		run_set(run, name, s->dist > 0 ? s->strand_dist[j] / s->dist : 0, "");
		for (v = 0; v < 3; v++)
			if (st_slope_get(&s->slope[j][v], &b, &se) == 0) {
				snprintf(name, sizeof name, "slope_%s_%s", var[v], dte_est_name[j]);
				run_set(run, name, b, vunit[v]);
				snprintf(name, sizeof name, "slope_se_%s_%s", var[v], dte_est_name[j]);
				run_set(run, name, se, vunit[v]);
			}
	}
	for (v = 0; v < 3; v++) {
		snprintf(name, sizeof name, "slope_diff_p_%s", var[v]);
		run_set(run, name, st_slopes_differ_p(&s->slope[DTE_BLEND][v],
		    &s->slope[DTE_REGR][v]), "");
	}
	run_set(run, "paired_t_p", st_paired_t(&s->diff_abs, &t), "");
	run_set(run, "paired_t", t, "");
	run_set(run, "paired_t_p_signed", st_paired_t(&s->diff_signed, &t), "");
	run_set(run, "regr_better_frac", s->better / s->n, "");
	run_set(run, "reduction_mean_pct", s->reduction.mean, "%");
	run_set(run, "reduction_sd_pct", st_sd(&s->reduction), "%");
	/* The mean of eq. 9.3 is dominated by small blend errors: give robust forms too. */
	if (s->abskeyon[DTE_BLEND].mean > 0)
		run_set(run, "reduction_of_means_pct", 100 * (s->abskeyon[DTE_REGR].mean -
		    s->abskeyon[DTE_BLEND].mean) / s->abskeyon[DTE_BLEND].mean, "%");
	{
		struct ev_series *rs = run_series_find(run, "reduction_pct");

		if (rs != NULL && (double)rs->n == s->n && rs->n > 0) {
			double *w = xmalloc(sizeof *w * rs->n);

			memcpy(w, rs->v, sizeof *w * rs->n);
			qsort(w, rs->n, sizeof *w, cmp_double);
			run_set(run, "reduction_median_pct", rs->n % 2 ? w[rs->n / 2] :
			    0.5 * (w[rs->n / 2 - 1] + w[rs->n / 2]), "%");
			free(w);
		}
	}
	run_set(run, "coverage80", s->in80 / s->n, "");
	run_set(run, "coverage95", s->in95 / s->n, "");
	run_set(run, "coverage80_dist", s->dist > 0 ? s->in80_dist / s->dist : 0, "");
	run_set(run, "coverage95_dist", s->dist > 0 ? s->in95_dist / s->dist : 0, "");
	run_set(run, "distance_mean_km", s->dist / s->n / 1e3, "km");
	run_set(run, "infeasible_steps", s->infeasible, "");
}

#define STUDY_BLOCK 512	/* records per reduction block: memory does not grow with n */

int
dte_study_range(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed, uint64_t first,
    uint64_t count, dte_rec_fn fn, void *arg, struct ev_err *err)
{
	struct study_ctx sc;
	int nt = dte_threads(o->threads), i, rc = 0;
	uint64_t b;
	size_t k;

	memset(&sc, 0, sizeof sc);
	sc.c = c;
	sc.sk = sk;
	sc.m = m;
	sc.o = o;
	sc.seed = seed;
	sc.ws = xcalloc((size_t)nt, sizeof *sc.ws);
	sc.rec = xmalloc(sizeof *sc.rec * STUDY_BLOCK);
	/* Blocks of discharges on the pool, each handed on in index order. */
	ev_progress_begin("discharges", count);
	for (b = 0; b < count && rc == 0; b += STUDY_BLOCK) {
		size_t len = count - b < STUDY_BLOCK ? (size_t)(count - b) : STUDY_BLOCK;

		sc.base = first + b;
		rc = pool_for(len, nt, study_task, &sc, err);
		if (rc != 0 && sc.base > 0 && !ev_cancelled())
			ev_err_prefix(err, "discharge %llu..", (unsigned long long)sc.base);
		for (k = 0; k < len && rc == 0; k++)
			rc = fn(arg, sc.base + k, &sc.rec[k], err);
	}
	ev_progress_end();
	for (i = 0; i < nt; i++)
		dte_trace_free(&sc.ws[i].tr);
	free(sc.ws);
	free(sc.rec);
	return rc;
}

struct acc_arg {
	struct dte_acc *acc;
	struct ev_run *run;
};

static int
acc_fn(void *arg, uint64_t index, const struct dte_rec *rec, struct ev_err *err)
{
	struct acc_arg *a = arg;

	(void)index;
	(void)err;
	dte_acc_add(a->acc, rec, a->run);
	return 0;
}

int
dte_study(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed, size_t n,
    struct ev_run *run, struct ev_err *err)
{
	struct acc_arg a;
	int rc;

	if (n < 2)
		return ev_err_set(err, "a study needs at least 2 discharges");
	a.acc = dte_acc_new(o->series_cap);
	a.run = run;
	rc = dte_study_range(c, sk, m, o, seed, 0, n, acc_fn, &a, err);
	if (rc == 0)
		dte_acc_results(a.acc, run);
	dte_acc_free(a.acc);
	return rc;
}
