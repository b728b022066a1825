/* DTE drive sources: a mix of recorded cycles, and constant speed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "dte-internal.h"
#include "xalloc.h"

/* ---------------------------------------------------------------- sources */

int
dte_cyclemix_add(struct dte_cyclemix *m, const char *path, const char *name, int cls,
    struct ev_err *err)
{
	static const struct col_request rq = {
		.need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED)
	};
	struct col_data d;
	struct dte_cycle *c;
	const double *t, *v;
	size_t i;

	/* Any cycle file run cycle reads (columns.h), at 1 Hz. */
	if (columns_load(path, &rq, &d, err) != 0)
		return -1;
	t = d.v[COL_TIME];
	v = d.v[COL_SPEED];
	if (d.n < 2) {
		col_data_free(&d);
		return ev_err_set(err, "%s: a cycle needs at least two rows", path);
	}
	for (i = 0; i < d.n; i++)
		if (fabs(t[i] - (double)i - t[0]) > 1e-6 || v[i] < 0 || v[i] > 100) {
			size_t line = col_data_line(&d, i);

			col_data_free(&d);
			return ev_err_set(err, "%s:%zu: expected 1 Hz samples with speed in "
			    "[0, 100] m/s", path, line);
		}
	m->c = xgrow(m->c, &m->cap, (size_t)m->n + 1, sizeof *m->c);
	c = &m->c[m->n++];
	c->name = xstrdup(name);
	c->n = d.n;
	c->cls = cls;
	c->v = d.v[COL_SPEED];
	d.v[COL_SPEED] = NULL;	/* the cycle keeps it */
	col_data_free(&d);
	return 0;
}

int
dte_cyclemix_check(const struct dte_cyclemix *m, struct ev_err *err)
{
	int i, have[DTE_NCLASS] = { 0 };

	for (i = 0; i < m->n; i++)
		have[m->c[i].cls]++;
	if (!have[DTE_CITY] || !have[DTE_HIGHWAY])
		return ev_err_set(err, "cycle mix: need at least one city and one highway "
		    "cycle (have %d city, %d highway)", have[DTE_CITY], have[DTE_HIGHWAY]);
	return 0;
}

void
dte_cyclemix_free(struct dte_cyclemix *m)
{
	int i;

	for (i = 0; i < m->n; i++) {
		free(m->c[i].name);
		free(m->c[i].v);
	}
	free(m->c);
	memset(m, 0, sizeof *m);
}

struct cm_ctx {
	const struct dte_cyclemix *m;
	struct ev_rng *rng;
	double city_frac, aggr_frac, prev;
	int cur;
	size_t pos;
};

static int
cm_pick(struct cm_ctx *x)
{
	const struct dte_cyclemix *m = x->m;
	int cls, i, k = 0, cnt = 0;

	if (ev_rng_uniform(x->rng) < x->aggr_frac)
		cls = DTE_AGGRESSIVE;
	else
		cls = ev_rng_uniform(x->rng) < x->city_frac ? DTE_CITY : DTE_HIGHWAY;
	for (i = 0; i < m->n; i++)
		cnt += m->c[i].cls == cls;
	if (cnt == 0) {		/* no aggressive cycle loaded: highway instead */
		cls = DTE_HIGHWAY;
		for (i = 0; i < m->n; i++)
			cnt += m->c[i].cls == cls;
	}
	k = (int)ev_rng_below(x->rng, (uint64_t)cnt);
	for (i = 0; i < m->n; i++)
		if (m->c[i].cls == cls && k-- == 0)
			return i;
	return 0;
}

static int
cm_next(void *ctx, double *v, int *mode, int *segment, struct ev_err *err)
{
	struct cm_ctx *x = ctx;
	const struct dte_cycle *c;

	(void)err;
	if (x->cur < 0 || x->pos >= x->m->c[x->cur].n) {
		/* Cycles start and end at rest; skip the repeated zero when joining. */
		x->pos = x->cur < 0 ? 0 : 1;
		x->cur = cm_pick(x);
	}
	c = &x->m->c[x->cur];
	*v = c->v[x->pos++];
	/* Mode by the fractional speed change of eq. 6.1 and Table 6.1. */
	if (*v < 0.05)
		*mode = 10;
	else if (x->prev > 0 && (*v - x->prev) / x->prev <= -0.01)
		*mode = 2;
	else if (x->prev <= 0 || (*v - x->prev) / x->prev >= 0.01)
		*mode = 7;
	else
		*mode = 5;
	*segment = c->cls == DTE_CITY ? 0 : 2;
	x->prev = *v;
	return 0;
}

int
dte_cyclemix_open(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err)
{
	struct cm_ctx *x;

	if (dte_cyclemix_check(cfg, err) != 0)
		return -1;
	x = xcalloc(1, sizeof *x);
	x->m = cfg;
	x->rng = rng;
	/* A random city/highway mix and aggressiveness per discharge (Sec. 6.2.5). */
	x->city_frac = ev_rng_uniform(rng);
	x->aggr_frac = ev_rng_uniform(rng) * x->m->aggr_max;
	x->cur = -1;
	src->ctx = x;
	src->next = cm_next;
	src->close = free;
	src->city_frac = x->city_frac;
	return 0;
}

static int
const_next(void *ctx, double *v, int *mode, int *segment, struct ev_err *err)
{
	(void)err;
	*v = *(const double *)ctx;
	*mode = *v > 0 ? 5 : 10;
	*segment = 2;
	return 0;
}

int
dte_const_open(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err)
{
	(void)rng;
	(void)err;
	src->ctx = (void *)(uintptr_t)cfg;
	src->next = const_next;
	src->close = NULL;
	src->city_frac = -1;
	return 0;
}
