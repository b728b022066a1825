/*
 * DTE datasets and regression training (thesis Sec. 8.3): one random stream per
 * discharge, run on the thread pool.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dte-internal.h"
#include "pool.h"
#include "progress.h"
#include "xalloc.h"

/* ------------------------------------------------------- datasets, training */

void
dte_stream(struct ev_rng *r, uint64_t seed, int tag, uint64_t index)
{
	struct ev_rng t;

	/* A master seed per dataset, then one stream per discharge index. */
	ev_rng_stream(&t, seed, (uint64_t)tag);
	ev_rng_stream(r, ev_rng_u64(&t), index);
}

/* One discharge of a dataset at temperature temp from stream (seed, tag, index). */
int
dte_dataset_discharge(const struct dte_conf *c, const struct dte_source_kind *sk,
    struct ev_rng *rng, double temp, struct dte_trace *tr, struct ev_err *err)
{
	struct dte_source src;

	memset(&src, 0, sizeof src);
	if (sk->open(sk->cfg, rng, &src, err) != 0)
		return -1;
	if (dte_discharge(c, &src, temp, tr, err) != 0) {
		if (src.close)
			src.close(src.ctx);
		return -1;
	}
	return 0;
}

int
dte_make_history(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, struct dte_hist *h, struct ev_err *err)
{
	struct dte_trace *tr = NULL;
	const struct dte_trace **ptr = NULL;
	double total = 0;
	int n = 0, i, rc = 0;

	/* Whole discharges at hist_temp (recharged in between) until the window is full. */
	while (total < o->window && rc == 0) {
		struct ev_rng rng;

		tr = xrealloc(tr, sizeof *tr * (size_t)(n + 1));
		memset(&tr[n], 0, sizeof tr[n]);
		dte_stream(&rng, seed, DTE_TAG_HIST, (uint64_t)n);
		rc = dte_dataset_discharge(c, sk, &rng, o->hist_temp, &tr[n], err);
		total += tr[n].n ? tr[n].x[tr[n].n - 1] : 0;
		n++;
		if (n > 10000 && rc == 0)
			rc = ev_err_set(err, "history: discharges too short to cover %.0f km",
			    o->window / 1e3);
	}
	if (rc == 0) {
		ptr = xmalloc(sizeof *ptr * (size_t)n);
		for (i = 0; i < n; i++)
			ptr[i] = &tr[i];
		rc = dte_hist_build(h, ptr, n, o->window, 250, err);
	}
	for (i = 0; i < n; i++)
		dte_trace_free(&tr[i]);
	free(tr);
	free(ptr);
	return rc;
}

#define TRAIN_MARKS 100	/* SOC 100 % .. 1 %: one sample per 1 % (eq. 8.22) */

struct train_ctx {
	const struct dte_conf *c;
	const struct dte_source_kind *sk;
	const struct dte_opts *o;
	const struct dte_hist *h;
	uint64_t seed;
	struct worker_trace *ws;	/* one per worker */
	double *x, *y, *soc;
};

int
dte_samples(const struct dte_hist *h, const struct dte_opts *o, double window,
    double t_ref, const struct dte_trace *tr, double *x, double *y, double *soc)
{
	struct dte_evalctx ec;
	size_t k = 0;
	int lvl;

	dte_evalctx_init(&ec, h, tr, window, o->short_window);
	for (lvl = 0; lvl < DTE_SAMPLES; lvl++) {
		double level = 100 - lvl, xf = tr->x[tr->n - 1], *row = x + lvl * DTE_NX;
		struct dte_point pt;
		struct dte_xvars xv;

		/* t_i: the first point at or below SOC_i (eq. 8.22). */
		while (k + 1 < tr->n && 100 * tr->eb[k] / tr->e0 > level)
			k++;
		dte_eval_point(&ec, k, &pt);
		dte_xvars_of(&pt, t_ref, NULL, &xv);
		row[0] = 1;
		row[1] = xv.dT;
		row[2] = xv.didle;
		row[3] = xv.dv;
		/* eq. 8.19: y = p_f / p_long, p_f by eq. 7.2 */
		y[lvl] = tr->eb[k] / (xf - tr->x[k]) / pt.plong;
		soc[lvl] = 100 * tr->eb[k] / tr->e0;
	}
	return DTE_SAMPLES;
}

static int
train_task(void *ctx, int worker, size_t i, struct ev_err *err)
{
	struct train_ctx *tc = ctx;
	struct dte_trace *tr = &tc->ws[worker].tr;
	struct ev_rng rng;
	double temp;
	size_t r = i * TRAIN_MARKS;

	tr->no_breakdown = 1;	/* training reads no energy breakdown */
	dte_stream(&rng, tc->seed, DTE_TAG_TRAIN, i);
	temp = tc->o->train_lo + (tc->o->train_hi - tc->o->train_lo) * ev_rng_uniform(&rng);
	if (dte_dataset_discharge(tc->c, tc->sk, &rng, temp, tr, err) != 0)
		return -1;
	dte_samples(tc->h, tc->o, tc->o->window, tc->o->t_ref, tr, tc->x + r * DTE_NX,
	    tc->y + r, tc->soc + r);
	return 0;
}

/*
 * Keeps the training rows sampled above SOC soc_min % (row r of a discharge is its
 * level 100 - r % TRAIN_MARKS), in order; returns how many are left.
 */
static size_t
drop_soc_tail(double *x, double *y, double *soc, size_t n, double soc_min)
{
	size_t r, k = 0;

	for (r = 0; r < n; r++) {
		if (100 - (double)(r % TRAIN_MARKS) <= soc_min)
			continue;
		memmove(x + k * DTE_NX, x + r * DTE_NX, sizeof *x * DTE_NX);
		y[k] = y[r];
		soc[k] = soc[r];
		k++;
	}
	return k;
}

void
dte_model_free(struct dte_model *m)
{
	dte_hist_free(&m->hist);
	free(m->vehicle);
	free(m->settings);
	free(m->train_logs);
	free(m->history_logs);
	memset(m, 0, sizeof *m);
}

/* "A,B" as "A\nB\n" (empty words dropped, as the log lists drop them). */
static char *
name_lines(const char *list)
{
	struct ev_strbuf b = { 0 };
	const char *p = list;

	while (*p) {
		size_t k = strcspn(p, ",");

		if (k > 0)
			sb_printf(&b, "%.*s\n", (int)k, p);
		p += k + (p[k] == ',');
	}
	return b.s ? b.s : xstrdup("");
}

void
dte_model_set_logs(struct dte_model *m, const char *train, const char *history)
{
	free(m->train_logs);
	free(m->history_logs);
	m->origin = DTE_ORIGIN_LOGS;
	m->train_logs = name_lines(train);
	m->history_logs = name_lines(history);
}

int
dte_origin_count(const char *list)
{
	int n = 0;

	for (; list && *list; list++)
		n += *list == '\n';
	return n;
}

static void
name_list(struct ev_strbuf *b, const char *list)
{
	const char *p;

	for (p = list; *p; p += strcspn(p, "\n") + 1)
		sb_printf(b, "%s%.*s", p == list ? "" : ", ", (int)strcspn(p, "\n"), p);
}

void
dte_origin_text(const struct dte_model *m, struct ev_strbuf *b)
{
	if (m->origin == DTE_ORIGIN_SIMULATED) {
		sb_printf(b, "simulated discharges");
		return;
	}
	if (m->origin != DTE_ORIGIN_LOGS || !m->train_logs || !m->history_logs) {
		sb_printf(b, "not recorded (a model file from before the record)");
		return;
	}
	sb_printf(b, "%d logged trip%s (", dte_origin_count(m->train_logs),
	    dte_origin_count(m->train_logs) == 1 ? "" : "s");
	name_list(b, m->train_logs);
	sb_printf(b, "), history from %d (", dte_origin_count(m->history_logs));
	name_list(b, m->history_logs);
	sb_printf(b, ")");
}

void
dte_model_set_vehicle(struct dte_model *m, const char *name, const char *settings)
{
	free(m->vehicle);
	free(m->settings);
	m->vehicle = name ? xstrdup(name) : NULL;
	m->settings = settings ? xstrdup(settings) : NULL;
}

/*
 * The regression of training samples x, y, soc (n rows, TRAIN_MARKS per discharge
 * of ndis) into m (its history already built): both fits with train_soc_min, the
 * SOC-bin spreads, Cook's distances, and run's residual series (run may be NULL).
 */
int
dte_fit_samples(struct dte_model *m, const struct dte_opts *o, double *x, double *y,
    double *soc, size_t n, int ndis, struct ev_run *run, struct ev_err *err)
{
	double *resid, *lev, *cook, sq[DTE_NBINS] = { 0 };
	size_t r;
	int i, rc = 0;

	resid = xmalloc(sizeof *resid * n);
	lev = xmalloc(sizeof *lev * n);
	cook = xmalloc(sizeof *cook * n);
	if (o->train_soc_min > 0) {
		/* Both fits: every sample, then without the last train_soc_min %. */
		rc = ols_fit(x, y, (int)n, DTE_NX, &m->fit_all, resid, lev, err);
		m->has_fit_all = rc == 0;
		if (rc == 0)
			n = drop_soc_tail(x, y, soc, n, o->train_soc_min);
		if (rc == 0 && n <= DTE_NX)
			rc = ev_err_set(err, "dte.train_soc_min %g %% leaves too few samples",
			    o->train_soc_min);
	}
	if (rc == 0)
		rc = ols_fit(x, y, (int)n, DTE_NX, &m->fit, resid, lev, err);
	if (rc == 0) {
		m->window = o->window;
		m->t_ref = o->t_ref;
		m->n_discharges = ndis;
		m->train_soc_min = o->train_soc_min;
		m->t80 = st_t_quantile(0.90, m->fit.df);
		m->t95 = st_t_quantile(0.975, m->fit.df);
		for (r = 0; r < n; r++) {
			int b = dte_soc_bin(soc[r]);

			sq[b] += resid[r] * resid[r];
			m->n_bin[b] += 1;
		}
		for (i = 0; i < DTE_NBINS; i++)
			m->s_bin[i] = m->n_bin[i] > 1 ? sqrt(sq[i] / (m->n_bin[i] - 1)) : m->fit.rmse;
		m->cook_mean = ols_cook(&m->fit, resid, lev, cook);
		for (r = 0; r < n; r++)
			m->cook_outliers += cook[r] > 3 * m->cook_mean;
		m->trained = 1;
		if (run) {
			struct ev_series *sb, *sc, *sk2;
			double lo = -4 * m->fit.rmse, wdt = 8 * m->fit.rmse / 40, cnt[40] = { 0 };

			run_series(run, "bin", "1");
			run_series(run, "count", "");
			run_series(run, "cook", "1");
			sb = run_series_find(run, "bin");
			sc = run_series_find(run, "count");
			sk2 = run_series_find(run, "cook");
			for (r = 0; r < n; r++) {
				int b = wdt > 0 ? (int)floor((resid[r] - lo) / wdt) : 20;

				cnt[b < 0 ? 0 : b > 39 ? 39 : b]++;
				series_push(sk2, cook[r]);
			}
			for (i = 0; i < 40; i++) {
				series_push(sb, lo + (i + 0.5) * wdt);
				series_push(sc, cnt[i]);
			}
		}
	}
	free(resid);
	free(lev);
	free(cook);
	return rc;
}

int
dte_train(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, struct dte_model *m, struct ev_run *run,
    struct ev_err *err)
{
	struct train_ctx tc;
	int nt = dte_threads(o->threads), i, rc;
	size_t n;

	if (o->train_n < 1)
		return ev_err_set(err, "training needs at least one discharge");
	dte_model_free(m);
	if (dte_make_history(c, sk, o, seed, &m->hist, err) != 0)
		return -1;
	memset(&tc, 0, sizeof tc);
	tc.c = c;
	tc.sk = sk;
	tc.o = o;
	tc.h = &m->hist;
	tc.seed = seed;
	n = (size_t)o->train_n * TRAIN_MARKS;
	tc.ws = xcalloc((size_t)nt, sizeof *tc.ws);
	tc.x = xmalloc(sizeof *tc.x * n * DTE_NX);
	tc.y = xmalloc(sizeof *tc.y * n);
	tc.soc = xmalloc(sizeof *tc.soc * n);
	ev_progress_begin("training discharges", (uint64_t)o->train_n);
	rc = pool_for((size_t)o->train_n, nt, train_task, &tc, err);
	ev_progress_end();
	for (i = 0; i < nt; i++)
		dte_trace_free(&tc.ws[i].tr);
	free(tc.ws);
	if (rc == 0)
		rc = dte_fit_samples(m, o, tc.x, tc.y, tc.soc, n, o->train_n, run, err);
	if (rc == 0) {
		m->train_lo = o->train_lo;
		m->train_hi = o->train_hi;
		m->seed = seed;
		m->origin = DTE_ORIGIN_SIMULATED;
	}
	free(tc.x);
	free(tc.y);
	free(tc.soc);
	if (rc != 0)
		dte_model_free(m);
	return rc;
}
