/* Discharges, DTE estimators, regression training and the Monte Carlo study. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "dte.h"
#include "fastloop.h"
#include "fileio.h"
#include "xalloc.h"

const char *const dte_est_name[DTE_NEST] = { "1km", "running", "long", "blend", "regr" };

/* ---------------------------------------------------------------- sources */

int
dte_cyclemix_add(struct dte_cyclemix *m, const char *path, const char *name, int cls,
    struct ev_err *err)
{
	static const char *const tcol[] = { "time_s", NULL };
	static const char *const vcol[] = { "speed_mps", NULL };
	struct ev_csv csv;
	struct dte_cycle *c;
	int it, iv;
	size_t i;

	if (ev_csv_load(path, &csv, err) != 0)
		return -1;
	it = ev_csv_col(&csv, tcol);
	iv = ev_csv_col(&csv, vcol);
	if (it < 0 || iv < 0 || csv.nrows < 2) {
		ev_csv_free(&csv);
		return ev_err_set(err, "%s: expected columns time_s,speed_mps and at least "
		    "two rows", path);
	}
	for (i = 0; i < csv.nrows; i++) {
		double t = ev_csv_at(&csv, i, it), v = ev_csv_at(&csv, i, iv);

		if (fabs(t - (double)i - ev_csv_at(&csv, 0, it)) > 1e-6 || v < 0 || v > 100) {
			size_t line = csv.lineno[i];

			ev_csv_free(&csv);
			return ev_err_set(err, "%s:%zu: expected 1 Hz samples with speed in "
			    "[0, 100] m/s", path, line);
		}
	}
	m->c = xgrow(m->c, &m->cap, (size_t)m->n + 1, sizeof *m->c);
	c = &m->c[m->n++];
	c->name = xstrdup(name);
	c->n = csv.nrows;
	c->cls = cls;
	c->v = xmalloc(sizeof *c->v * c->n);
	for (i = 0; i < c->n; i++)
		c->v[i] = ev_csv_at(&csv, i, iv);
	ev_csv_free(&csv);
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

/* -------------------------------------------------------------- discharge */

int
dte_conf_init(struct dte_conf *c, const struct ev_params *p, struct ev_err *err)
{
	memset(c, 0, sizeof *c);
	if (ev_vehicle_init(&c->veh, p, err) != 0)
		return -1;
	c->aux_base = par(p, P_AUX_POWER);
	c->aux_per_degc = par(p, P_AUX_PER_DEGC);
	c->aux_t_comfort = par(p, P_AUX_T_COMFORT);
	c->idle_v = 0.05;
	c->max_time = 7 * 86400.0;
	if (ev_pack_energy(&c->veh, c->veh.soc_min, 1) <= 0)
		return ev_err_set(err, "the battery holds no usable energy above soc_min");
	return 0;
}

double
dte_aux_power(const struct dte_conf *c, double temp)
{
	/* Fig. 6.13: minimum at the comfort temperature, heating and cooling alike. */
	return c->aux_base + c->aux_per_degc * fabs(temp - c->aux_t_comfort);
}

void
dte_trace_free(struct dte_trace *tr)
{
	free(tr->t);
	free(tr->x);
	free(tr->eb);
	free(tr->idle);
	free(tr->tint);
	free(tr->v_s);
	free(tr->pb_s);
	free(tr->paux_s);
	free(tr->socq_s);
	free(tr->mode_s);
	free(tr->seg_s);
	memset(tr, 0, sizeof *tr);
}

static void
trace_grow(struct dte_trace *tr)
{
	size_t cap = tr->cap ? tr->cap * 2 : 16384, sz = sizeof(double) * cap;

	tr->t = xrealloc(tr->t, sz);
	tr->x = xrealloc(tr->x, sz);
	tr->eb = xrealloc(tr->eb, sz);
	tr->idle = xrealloc(tr->idle, sz);
	tr->tint = xrealloc(tr->tint, sz);
	if (tr->record) {
		tr->v_s = xrealloc(tr->v_s, sz);
		tr->pb_s = xrealloc(tr->pb_s, sz);
		tr->paux_s = xrealloc(tr->paux_s, sz);
		tr->socq_s = xrealloc(tr->socq_s, sz);
		tr->mode_s = xrealloc(tr->mode_s, sz);
		tr->seg_s = xrealloc(tr->seg_s, sz);
	}
	tr->cap = cap;
}

/* Samples pulled from the source at a time: chunk j is steps 1 + j DTE_CHUNK onwards. */
#define DTE_CHUNK 256

/* The speeds of one chunk: w[0] is the last sample of the previous chunk. */
struct dte_chunk {
	double w[DTE_CHUNK + 1];
	int mode[DTE_CHUNK + 1], seg[DTE_CHUNK + 1];
	int m;			/* steps available: w[1 .. m] */
	int failed;		/* the source failed after w[m] (its error is in err) */
};

/* Grows the trace until points k .. k + DTE_CHUNK fit. */
static void
trace_fit(struct dte_trace *tr, size_t k)
{
	while (k + DTE_CHUNK >= tr->cap)
		trace_grow(tr);
}

/*
 * Step k of the discharge, exactly: from speed v0 to v1 at the pack's soc, the
 * last, partial second emptying the battery (fraction f). Returns 1 when empty.
 */
static int
dte_step_exact(const struct dte_conf *c, struct dte_trace *tr, size_t k, double v0,
    double v1, int mode, int seg, double aux, double *eb)
{
	const struct ev_vehicle *veh = &c->veh;
	struct ev_bstep st;
	double dx, de, f = 1, temp = tr->temp;
	int idle;

	dx = ev_backward_interval(veh, v0, v1, 1, 0, tr->en.soc, aux, &st);
	de = st.p_bn;
	idle = 0.5 * (v0 + v1) < c->idle_v;
	if (de > 0 && de >= *eb)
		f = *eb / de;	/* the last, partial second empties the battery */
	ev_energy_add(&tr->en, veh, &st, f, dx * f);
	tr->t[k] = tr->t[k - 1] + f;
	tr->x[k] = tr->x[k - 1] + dx * f;
	*eb = f < 1 || de >= *eb ? 0 : *eb - de;
	tr->eb[k] = *eb;
	tr->idle[k] = tr->idle[k - 1] + (idle ? f : 0);
	tr->tint[k] = tr->tint[k - 1] + temp * f;
	if (tr->record) {
		tr->v_s[k] = v1;
		tr->pb_s[k] = st.p_bn;
		tr->paux_s[k] = aux;
		tr->socq_s[k] = tr->en.soc;
		tr->mode_s[k] = mode;
		tr->seg_s[k] = seg;
	}
	return *eb <= 0;
}

/*
 * Steps k + 1 .. k + m of a chunk by the fast kernel (fastloop.h), stopping before
 * the step that would empty the battery. Fills the per-step arrays from the
 * kernel's per-step P_bn (and soc when recording). Returns the steps done; 0 when
 * a step inside an accepted block would have emptied the battery (regeneration
 * later in the block hid it from the kernel's limit): then nothing is changed and
 * the caller does the chunk exactly.
 */
static int
dte_chunk_fast(const struct dte_conf *c, struct dte_trace *tr, size_t k,
    const struct dte_chunk *ch, double aux, double *eb)
{
	double v[DTE_CHUNK], a[DTE_CHUNK], sb[DTE_CHUNK], cb[DTE_CHUNK], dt[DTE_CHUNK];
	double pbn[DTE_CHUNK], soc[DTE_CHUNK], e = *eb, temp = tr->temp;
	struct ev_fast_trace ft;
	struct ev_energy keep = tr->en;
	int j, n;

	for (j = 0; j < ch->m; j++) {
		/* As ev_backward_interval on the flat: mean speed, dv / 1 s, sin 0, cos 1. */
		v[j] = 0.5 * (ch->w[j] + ch->w[j + 1]);
		a[j] = (ch->w[j + 1] - ch->w[j]) / 1;
		sb[j] = 0;
		cb[j] = 1;
		dt[j] = 1;
	}
	ft.n = ft.cap = (size_t)ch->m;
	ft.v = v;
	ft.a = a;
	ft.sin_b = sb;
	ft.cos_b = cb;
	ft.dt = dt;
	n = (int)ev_fast_run_steps(&c->veh, &ft, 0, ft.n, aux, tr->en.e_bn + e,
	    EV_FAST_BREAKDOWN, &tr->en, NULL, pbn,
	    tr->record ? soc : NULL);
	for (j = 0; j < n; j++) {
		double de = pbn[j];

		if (de > 0 && de >= e) {
			tr->en = keep;
			return 0;
		}
		e -= de;
	}
	e = *eb;
	for (j = 0; j < n; j++) {
		size_t q = k + 1 + (size_t)j;

		tr->t[q] = tr->t[q - 1] + 1;
		tr->x[q] = tr->x[q - 1] + v[j];
		e -= pbn[j];
		tr->eb[q] = e;
		tr->idle[q] = tr->idle[q - 1] + (v[j] < c->idle_v ? 1 : 0);
		tr->tint[q] = tr->tint[q - 1] + temp;
		if (tr->record) {
			tr->v_s[q] = ch->w[j + 1];
			tr->pb_s[q] = pbn[j];
			tr->paux_s[q] = aux;
			tr->socq_s[q] = soc[j];
			tr->mode_s[q] = ch->mode[j + 1];
			tr->seg_s[q] = ch->seg[j + 1];
		}
	}
	*eb = e;
	return n;
}

int
dte_discharge(const struct dte_conf *c, struct dte_source *src, double temp,
    struct dte_trace *tr, struct ev_err *err)
{
	const struct ev_vehicle *veh = &c->veh;
	struct dte_chunk ch;
	double aux = dte_aux_power(c, temp), eb;
	int fast = 1, j;
	size_t k = 0;

	if (tr->record && tr->cap > 0 && tr->v_s == NULL) {
		tr->cap = 0;	/* regrow with the recording arrays */
	}
	if (tr->cap < 2)
		trace_grow(tr);
	tr->e0 = eb = ev_pack_energy(veh, veh->soc_min, 1);
	tr->temp = temp;
	tr->city_frac = src->city_frac;
	ev_energy_start(&tr->en, 1);
	tr->t[0] = tr->x[0] = tr->idle[0] = tr->tint[0] = 0;
	tr->eb[0] = eb;
	if (src->next(src->ctx, &ch.w[0], &ch.mode[0], &ch.seg[0], err) != 0)
		return -1;
	if (tr->record) {
		tr->v_s[0] = ch.w[0];
		tr->pb_s[0] = 0;
		tr->paux_s[0] = aux;
		tr->socq_s[0] = 1;
		tr->mode_s[0] = ch.mode[0];
		tr->seg_s[0] = ch.seg[0];
	}
	/*
	 * Chunks of DTE_CHUNK steps, their boundaries fixed by the sample index alone
	 * (so any thread count gives the same bits): the fast kernel up to the step
	 * that would empty the battery, then step by step as before to the end. A
	 * source may be read up to a chunk beyond the end; it is per discharge.
	 */
	for (;;) {
		int done = 0, empty = 0;

		trace_fit(tr, k);
		ch.failed = 0;
		for (ch.m = 0; ch.m < DTE_CHUNK; ch.m++)
			if (src->next(src->ctx, &ch.w[ch.m + 1], &ch.mode[ch.m + 1],
			    &ch.seg[ch.m + 1], err) != 0) {
				ch.failed = 1;
				break;
			}
		if (fast && ch.m > 0) {
			done = dte_chunk_fast(c, tr, k, &ch, aux, &eb);
			if (done < ch.m)
				fast = 0;	/* the end is near: the rest exactly */
		}
		for (j = done; j < ch.m && !empty; j++)
			empty = dte_step_exact(c, tr, k + 1 + (size_t)j, ch.w[j], ch.w[j + 1],
			    ch.mode[j + 1], ch.seg[j + 1], aux, &eb);
		k += (size_t)j;
		if (empty) {
			tr->n = k + 1;
			break;
		}
		if (ch.failed)
			return -1;
		if (tr->t[k] > c->max_time)
			return ev_err_set(err, "discharge: the battery was not empty after %.0f h "
			    "(does the vehicle use any energy?)", c->max_time / 3600);
		ch.w[0] = ch.w[ch.m];
		ch.mode[0] = ch.mode[ch.m];
		ch.seg[0] = ch.seg[ch.m];
	}
	tr->infeasible = tr->en.infeasible;
	if (src->close)
		src->close(src->ctx);
	src->close = NULL;
	return 0;
}

/* ---------------------------------------------------------------- history */

void
dte_hist_free(struct dte_hist *h)
{
	free(h->e);
	free(h->t);
	free(h->idle);
	free(h->tint);
	memset(h, 0, sizeof *h);
}

static void
hist_alloc(struct dte_hist *h, int n, double dx)
{
	h->n = n;
	h->dx = dx;
	h->e = xcalloc((size_t)n, sizeof *h->e);
	h->t = xcalloc((size_t)n, sizeof *h->t);
	h->idle = xcalloc((size_t)n, sizeof *h->idle);
	h->tint = xcalloc((size_t)n, sizeof *h->tint);
}

int
dte_hist_build(struct dte_hist *h, const struct dte_trace *const *tr, int ntr,
    double len, double dx, struct ev_err *err)
{
	double total = 0, start, X = 0, E = 0, T = 0, I = 0, TI = 0, base[4] = { 0 };
	int i, n, row = 0;

	for (i = 0; i < ntr; i++)
		total += tr[i]->x[tr[i]->n - 1];
	if (total < len)
		return ev_err_set(err, "history: %.1f km driven, %.1f km needed",
		    total / 1e3, len / 1e3);
	n = (int)lround(len / dx) + 1;
	if (n < 2)
		n = 2;
	dx = len / (n - 1);
	hist_alloc(h, n, dx);
	start = total - len;
	/* Walk the concatenated steps; interpolate the sums at start + row dx. */
	for (i = 0; i < ntr && row < n; i++) {
		const struct dte_trace *r = tr[i];
		size_t k;

		for (k = 1; k < r->n && row < n; k++) {
			double dX = r->x[k] - r->x[k - 1], dE = r->eb[k - 1] - r->eb[k];
			double dT = r->t[k] - r->t[k - 1], dI = r->idle[k] - r->idle[k - 1];
			double dTI = r->tint[k] - r->tint[k - 1];

			while (row < n && start + row * dx <= X + dX + 1e-9) {
				double s = start + row * dx, f = dX > 0 ? (s - X) / dX : 1;

				if (f < 0)
					f = 0;
				if (f > 1)
					f = 1;
				h->e[row] = E + f * dE;
				h->t[row] = T + f * dT;
				h->idle[row] = I + f * dI;
				h->tint[row] = TI + f * dTI;
				if (row == 0) {
					base[0] = h->e[0];
					base[1] = h->t[0];
					base[2] = h->idle[0];
					base[3] = h->tint[0];
				}
				h->e[row] -= base[0];
				h->t[row] -= base[1];
				h->idle[row] -= base[2];
				h->tint[row] -= base[3];
				row++;
			}
			X += dX;
			E += dE;
			T += dT;
			I += dI;
			TI += dTI;
		}
	}
	for (; row < n; row++) {	/* rounding at the very end */
		h->e[row] = E - base[0];
		h->t[row] = T - base[1];
		h->idle[row] = I - base[2];
		h->tint[row] = TI - base[3];
	}
	return 0;
}

/* ------------------------------------------------------------- estimators */

struct cum {
	double e, t, idle, tint;
};

/* The sums of the past driving from the start of the history to s (m). */
static void
hist_at(const struct dte_hist *h, double s, struct cum *c)
{
	double q = s / h->dx, f;
	int k;

	if (q <= 0) {
		c->e = c->t = c->idle = c->tint = 0;
		return;
	}
	k = (int)q;
	if (k >= h->n - 1) {
		k = h->n - 1;
		c->e = h->e[k];
		c->t = h->t[k];
		c->idle = h->idle[k];
		c->tint = h->tint[k];
		return;
	}
	f = q - k;
	c->e = h->e[k] + f * (h->e[k + 1] - h->e[k]);
	c->t = h->t[k] + f * (h->t[k + 1] - h->t[k]);
	c->idle = h->idle[k] + f * (h->idle[k + 1] - h->idle[k]);
	c->tint = h->tint[k] + f * (h->tint[k + 1] - h->tint[k]);
}

/* A window over the past that only moves forward (a cursor into the trace). */
struct window {
	double len;
	size_t cur;
};

struct evalctx {
	const struct dte_hist *h;
	const struct dte_trace *tr;
	double hlen;		/* history length, m */
	struct cum htot;	/* sums over the whole history */
	struct window w1, wl, ws;
};

/* Sums from the start of the history to s metres into the discharge (s may be < 0). */
static void
past_at(struct evalctx *ec, struct window *w, double s, struct cum *c)
{
	const struct dte_trace *tr = ec->tr;
	size_t k;
	double f, dx;

	if (s < 0) {
		hist_at(ec->h, ec->hlen + s, c);
		return;
	}
	k = w->cur;
	while (k + 1 < tr->n && tr->x[k + 1] < s)
		k++;
	w->cur = k;
	if (k + 1 >= tr->n) {
		f = 0;
	} else {
		dx = tr->x[k + 1] - tr->x[k];
		f = dx > 0 ? (s - tr->x[k]) / dx : 1;
		if (f < 0)
			f = 0;
	}
	if (k + 1 >= tr->n) {
		c->e = tr->e0 - tr->eb[k];
		c->t = tr->t[k];
		c->idle = tr->idle[k];
		c->tint = tr->tint[k];
	} else {
		c->e = tr->e0 - (tr->eb[k] + f * (tr->eb[k + 1] - tr->eb[k]));
		c->t = tr->t[k] + f * (tr->t[k + 1] - tr->t[k]);
		c->idle = tr->idle[k] + f * (tr->idle[k + 1] - tr->idle[k]);
		c->tint = tr->tint[k] + f * (tr->tint[k + 1] - tr->tint[k]);
	}
	c->e += ec->htot.e;
	c->t += ec->htot.t;
	c->idle += ec->htot.idle;
	c->tint += ec->htot.tint;
}

/* The sums over the window [x_k - len, x_k] ending at trace point k. */
static void
window_sums(struct evalctx *ec, struct window *w, size_t k, struct cum *out)
{
	const struct dte_trace *tr = ec->tr;
	struct cum a;

	past_at(ec, w, tr->x[k] - w->len, &a);
	out->e = ec->htot.e + tr->e0 - tr->eb[k] - a.e;
	out->t = ec->htot.t + tr->t[k] - a.t;
	out->idle = ec->htot.idle + tr->idle[k] - a.idle;
	out->tint = ec->htot.tint + tr->tint[k] - a.tint;
}

static void
evalctx_init(struct evalctx *ec, const struct dte_hist *h, const struct dte_trace *tr,
    double wlong, double wshort)
{
	memset(ec, 0, sizeof *ec);
	ec->h = h;
	ec->tr = tr;
	ec->hlen = h->dx * (h->n - 1);
	hist_at(h, ec->hlen, &ec->htot);
	ec->w1.len = 1000;
	ec->wl.len = wlong;
	ec->ws.len = wshort;
}

/* The state of the past and the future at trace point k. */
struct point {
	double plong, p1, pshort;	/* J/m */
	double tp, idlep, vp;		/* past window: degC, %, m/s */
	double tf, idlef, vf;		/* future: degC, %, m/s */
};

static void
eval_point(struct evalctx *ec, size_t k, struct point *pt)
{
	const struct dte_trace *tr = ec->tr;
	size_t f = tr->n - 1;
	struct cum wl, w1, ws;
	double ft;

	window_sums(ec, &ec->wl, k, &wl);
	window_sums(ec, &ec->w1, k, &w1);
	window_sums(ec, &ec->ws, k, &ws);
	pt->plong = wl.e / ec->wl.len;
	pt->p1 = w1.e / ec->w1.len;
	pt->pshort = ws.e / ec->ws.len;
	pt->tp = wl.t > 0 ? wl.tint / wl.t : tr->temp;
	pt->idlep = wl.t > 0 ? 100 * wl.idle / wl.t : 0;
	pt->vp = wl.t > 0 ? ec->wl.len / wl.t : 0;
	ft = tr->t[f] - tr->t[k];
	if (ft > 0) {
		pt->tf = (tr->tint[f] - tr->tint[k]) / ft;
		pt->idlef = 100 * (tr->idle[f] - tr->idle[k]) / ft;
		pt->vf = (tr->x[f] - tr->x[k]) / ft;
	} else {
		pt->tf = tr->temp;
		pt->idlef = pt->idlep;
		pt->vf = pt->vp;
	}
}

/* Eqs. 8.16-8.18 from the past and the (estimated) future. */
static void
xvars(const struct point *pt, double t_ref, const double *noise, struct dte_xvars *xv)
{
	double tf = pt->tf, idlef = pt->idlef, vf = pt->vf;

	if (noise) {
		tf += noise[0];
		idlef = fmin(100, fmax(0, idlef + noise[1]));
		vf = fmax(0, vf + noise[2]);
	}
	xv->dT = fabs(tf - t_ref) - fabs(pt->tp - t_ref);
	xv->didle = idlef - pt->idlep;
	xv->dv = (vf - pt->vp) * 3.6;
}

static double
yhat_of(const struct dte_model *m, const struct dte_xvars *xv, double *x4)
{
	double x[DTE_NX] = { 1, xv->dT, xv->didle, xv->dv }, y = 0;
	int j;

	for (j = 0; j < DTE_NX; j++) {
		y += m->fit.beta[j] * x[j];
		if (x4)
			x4[j] = x[j];
	}
	return y;
}

#define YHAT_MIN 0.05	/* the adjustment factor is kept above this (eq. 8.5) */
#define P_MIN 1e-3	/* J/m: a consumption estimate is kept above this */

static int
soc_bin(double soc)
{
	int b = (int)((100 - soc) / 10);

	return b < 0 ? 0 : b >= DTE_NBINS ? DTE_NBINS - 1 : b;
}

void
dte_opts_init(struct dte_opts *o, const struct ev_params *p)
{
	memset(o, 0, sizeof *o);
	o->window = par(p, P_DTE_LONG_WINDOW);
	o->short_window = par(p, P_DTE_SHORT_WINDOW);
	o->t_ref = par(p, P_DTE_T_REF);
	o->eval_dx = par(p, P_DTE_EVAL_DX);
	o->noise_temp = par(p, P_DTE_NOISE_TEMP);
	o->noise_idle = par(p, P_DTE_NOISE_IDLE) * 100;
	o->noise_speed = par(p, P_DTE_NOISE_SPEED);
	o->strand = par(p, P_DTE_STRAND);
	o->temp_lo = par(p, P_DTE_TEMP_LO);
	o->temp_hi = par(p, P_DTE_TEMP_HI);
	o->hist_temp = par(p, P_DTE_HIST_TEMP);
	o->train_lo = par(p, P_DTE_TRAIN_LO);
	o->train_hi = par(p, P_DTE_TRAIN_HI);
	o->train_n = (int)par(p, P_DTE_TRAIN_N);
	o->threads = (int)par(p, P_THREADS);
	o->series_cap = (size_t)par(p, P_DTE_SERIES_CAP);
}

int
dte_evaluate(const struct dte_model *m, const struct dte_opts *o,
    const struct dte_trace *tr, const double *noise, struct dte_rec *rec,
    struct ev_run *run, struct ev_err *err)
{
	static const char *const en[DTE_NEST] = { "1km", "running", "long", "blend", "regr" };
	struct ev_series *s_x = NULL, *s_true = NULL, *s_est[DTE_NEST], *s_err[DTE_NEST];
	struct ev_series *s_lo80 = NULL, *s_hi80 = NULL, *s_lo95 = NULL, *s_hi95 = NULL;
	enum { NREC = 9 };
	static const char *const rec_name[NREC] = { "t", "v", "soc", "e_b", "p_b", "p_aux",
	    "temp", "mode", "segment" };
	static const char *const rec_unit[NREC] = { "s", "km/h", "%", "kWh", "kW", "kW",
	    "degC", "1", "1" };
	struct ev_series *s_rec[NREC];
	struct evalctx ec;
	double xf = tr->x[tr->n - 1], next = 0;
	size_t k;
	int j;

	if (!m->trained)
		return ev_err_set(err, "no trained model (dte train)");
	if (m->hist.n < 2 || m->hist.dx * (m->hist.n - 1) < m->window - 1e-6)
		return ev_err_set(err, "the model's history is shorter than its window");
	if (o->short_window > m->window)
		return ev_err_set(err, "dte.short_window (%g km) is longer than the model's "
		    "long-term window (%g km)", o->short_window / 1e3, m->window / 1e3);
	memset(rec, 0, sizeof *rec);
	rec->temp = tr->temp;
	rec->x_f = xf;
	rec->infeasible = tr->infeasible;
	evalctx_init(&ec, &m->hist, tr, m->window, o->short_window);
	if (run) {
		char name[64];

		run_series(run, "x", "km");
		run_series(run, "dte_true", "km");
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "dte_%s", en[j]);
			run_series(run, name, "km");
		}
		run_series(run, "dte_regr_lo80", "km");
		run_series(run, "dte_regr_hi80", "km");
		run_series(run, "dte_regr_lo95", "km");
		run_series(run, "dte_regr_hi95", "km");
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "err_%s", en[j]);
			run_series(run, name, "km");
		}
		if (tr->record)
			for (j = 0; j < NREC; j++)
				run_series(run, rec_name[j], rec_unit[j]);
		/* Creating series may move the array: take the pointers afterwards. */
		s_x = run_series_find(run, "x");
		s_true = run_series_find(run, "dte_true");
		s_lo80 = run_series_find(run, "dte_regr_lo80");
		s_hi80 = run_series_find(run, "dte_regr_hi80");
		s_lo95 = run_series_find(run, "dte_regr_lo95");
		s_hi95 = run_series_find(run, "dte_regr_hi95");
		for (j = 0; tr->record && j < NREC; j++)
			s_rec[j] = run_series_find(run, rec_name[j]);
		for (j = 0; j < DTE_NEST; j++) {
			snprintf(name, sizeof name, "dte_%s", en[j]);
			s_est[j] = run_series_find(run, name);
			snprintf(name, sizeof name, "err_%s", en[j]);
			s_err[j] = run_series_find(run, name);
		}
	}
	for (k = 0; k < tr->n; k++) {
		struct point pt;
		struct dte_xvars xv, xv_true;
		double p[DTE_NEST], e = tr->eb[k], x = tr->x[k], soc, b, y, truth, x4[DTE_NX];
		double h0, sb, d80, d95, lo80, hi80, lo95, hi95, w;
		int third;

		if (x < next && k > 0)
			continue;
		if (x >= xf)
			break;
		while (next <= x)
			next += o->eval_dx;
		eval_point(&ec, k, &pt);
		xvars(&pt, m->t_ref, noise, &xv);
		soc = 100 * e / tr->e0;
		b = 1 - soc / 100;					/* eq. 7.23 */
		p[DTE_1KM] = pt.p1;					/* eq. 7.20 */
		p[DTE_RUNNING] = x >= 1000 ? (tr->e0 - e) / x : pt.p1;	/* eq. 7.21 */
		p[DTE_LONG] = pt.plong;
		p[DTE_BLEND] = pt.plong - b * (pt.plong - pt.pshort);	/* eq. 7.22 */
		y = fmax(YHAT_MIN, yhat_of(m, &xv, x4));		/* eq. 8.6 */
		p[DTE_REGR] = y * pt.plong;				/* eq. 8.1 */
		truth = xf - x;						/* eq. 7.3 */
		third = (int)(3 * x / xf);
		if (third > 2)
			third = 2;
		/* Prediction interval of y from the residual spread at this SOC. */
		sb = m->n_bin[soc_bin(soc)] > 0 ? m->s_bin[soc_bin(soc)] : m->fit.rmse;
		h0 = ols_leverage(&m->fit, x4);
		d80 = m->t80 * sb * sqrt(1 + h0);
		d95 = m->t95 * sb * sqrt(1 + h0);
		lo80 = e / ((y + d80) * pt.plong);
		hi80 = e / (fmax(YHAT_MIN, y - d80) * pt.plong);
		lo95 = e / ((y + d95) * pt.plong);
		hi95 = e / (fmax(YHAT_MIN, y - d95) * pt.plong);
		w = fmin(o->eval_dx, xf - x);
		if (k == 0) {
			xvars(&pt, m->t_ref, NULL, &xv_true);
			rec->xv = xv_true;
			rec->yhat0 = y;
			rec->in80 = lo80 <= truth && truth <= hi80;
			rec->in95 = lo95 <= truth && truth <= hi95;
		}
		if (lo80 <= truth && truth <= hi80)
			rec->in80_dist += w;
		if (lo95 <= truth && truth <= hi95)
			rec->in95_dist += w;
		for (j = 0; j < DTE_NEST; j++) {
			double est = e / fmax(P_MIN, p[j]), er = est - truth;	/* 7.19, 7.9 */

			if (k == 0)
				rec->keyon[j] = er;
			if (er > o->strand) {
				rec->strand[j] = 1;
				rec->strand_dist[j] += w;
			}
			if (er > 0) {						/* 9.1 */
				rec->over[j][third] += er;
				rec->n_over[j][third]++;
			} else if (er < 0) {					/* 9.2 */
				rec->under[j][third] += er;
				rec->n_under[j][third]++;
			}
			if (run) {
				series_push(s_est[j], est / 1e3);
				series_push(s_err[j], er / 1e3);
			}
		}
		if (run) {
			series_push(s_x, x / 1e3);
			series_push(s_true, truth / 1e3);
			series_push(s_lo80, lo80 / 1e3);
			series_push(s_hi80, hi80 / 1e3);
			series_push(s_lo95, lo95 / 1e3);
			series_push(s_hi95, hi95 / 1e3);
		}
		if (run && tr->record) {
			series_push(s_rec[0], tr->t[k]);
			series_push(s_rec[1], tr->v_s[k] * 3.6);
			series_push(s_rec[2], soc);
			series_push(s_rec[3], e / 3.6e6);
			series_push(s_rec[4], tr->pb_s[k] / 1e3);
			series_push(s_rec[5], tr->paux_s[k] / 1e3);
			series_push(s_rec[6], tr->temp);
			series_push(s_rec[7], tr->mode_s[k]);
			series_push(s_rec[8], tr->seg_s[k]);
		}
	}
	return 0;
}

double
dte_err_frac(double e_pf)
{
	return -(e_pf / (e_pf + 1));	/* eq. 7.15 */
}

/* ------------------------------------------------------------ thread pool */

int
dte_threads(int threads)
{
	long n;

	if (threads > 0)
		return threads;
	n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

typedef int (*task_fn)(void *ctx, int worker, size_t index, struct ev_err *err);

struct pool {
	size_t n;
	atomic_size_t next;
	task_fn fn;
	void *ctx;
	pthread_mutex_t mu;
	int failed;
	size_t err_index;
	struct ev_err err;
	volatile int *stop;
};

struct worker {
	struct pool *p;
	int id;
};

static void *
pool_run(void *arg)
{
	struct worker *w = arg;
	struct pool *p = w->p;
	size_t i;

	while ((i = atomic_fetch_add(&p->next, 1)) < p->n) {
		struct ev_err e;

		if (p->stop && *p->stop)
			break;
		if (p->fn(p->ctx, w->id, i, &e) != 0) {
			pthread_mutex_lock(&p->mu);
			/* Report the lowest failing index: the same error for any thread count. */
			if (!p->failed || i < p->err_index) {
				p->failed = 1;
				p->err_index = i;
				p->err = e;
			}
			pthread_mutex_unlock(&p->mu);
		}
	}
	return NULL;
}

/* Runs fn for every index in [0, n) on nthreads workers; results go by index. */
static int
parallel_for(size_t n, int nthreads, task_fn fn, void *ctx, volatile int *stop,
    struct ev_err *err)
{
	struct pool p;
	struct worker *w;
	pthread_t *th;
	int i, started = 0;

	memset(&p, 0, sizeof p);
	p.n = n;
	atomic_init(&p.next, 0);
	p.fn = fn;
	p.ctx = ctx;
	p.stop = stop;
	pthread_mutex_init(&p.mu, NULL);
	w = xcalloc((size_t)nthreads, sizeof *w);
	th = xcalloc((size_t)nthreads, sizeof *th);
	for (i = 0; i < nthreads; i++) {
		w[i].p = &p;
		w[i].id = i;
	}
	for (i = 1; i < nthreads; i++)
		if (pthread_create(&th[i], NULL, pool_run, &w[i]) == 0)
			started = i;
		else
			break;
	pool_run(&w[0]);
	for (i = 1; i <= started; i++)
		pthread_join(th[i], NULL);
	pthread_mutex_destroy(&p.mu);
	free(w);
	free(th);
	if (p.failed) {
		*err = p.err;
		return -1;
	}
	if (stop && *stop)
		return ev_err_set(err, "interrupted");
	return 0;
}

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
static int
dataset_discharge(const struct dte_conf *c, const struct dte_source_kind *sk,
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
		rc = dataset_discharge(c, sk, &rng, o->hist_temp, &tr[n], err);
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

/*
 * One worker's trace with a gap after it: its energy accumulators are written every
 * step, and sharing a cache line with the next worker's trace (read every step)
 * made two threads slower than one.
 */
struct worker_trace {
	struct dte_trace tr;
	char gap[128];
};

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

static int
train_task(void *ctx, int worker, size_t i, struct ev_err *err)
{
	struct train_ctx *tc = ctx;
	struct dte_trace *tr = &tc->ws[worker].tr;
	struct ev_rng rng;
	struct evalctx ec;
	double temp;
	size_t k = 0;
	int lvl;

	dte_stream(&rng, tc->seed, DTE_TAG_TRAIN, i);
	temp = tc->o->train_lo + (tc->o->train_hi - tc->o->train_lo) * ev_rng_uniform(&rng);
	if (dataset_discharge(tc->c, tc->sk, &rng, temp, tr, err) != 0)
		return -1;
	evalctx_init(&ec, tc->h, tr, tc->o->window, tc->o->short_window);
	for (lvl = 0; lvl < TRAIN_MARKS; lvl++) {
		double level = 100 - lvl, xf = tr->x[tr->n - 1], *row;
		size_t r = i * TRAIN_MARKS + (size_t)lvl;
		struct point pt;
		struct dte_xvars xv;

		/* t_i: the first point at or below SOC_i (eq. 8.22). */
		while (k + 1 < tr->n && 100 * tr->eb[k] / tr->e0 > level)
			k++;
		eval_point(&ec, k, &pt);
		xvars(&pt, tc->o->t_ref, NULL, &xv);
		row = tc->x + r * DTE_NX;
		row[0] = 1;
		row[1] = xv.dT;
		row[2] = xv.didle;
		row[3] = xv.dv;
		/* eq. 8.19: y = p_f / p_long, p_f by eq. 7.2 */
		tc->y[r] = tr->eb[k] / (xf - tr->x[k]) / pt.plong;
		tc->soc[r] = 100 * tr->eb[k] / tr->e0;
	}
	return 0;
}

void
dte_model_free(struct dte_model *m)
{
	dte_hist_free(&m->hist);
	memset(m, 0, sizeof *m);
}

int
dte_train(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, struct dte_model *m, struct ev_run *run,
    struct ev_err *err)
{
	struct train_ctx tc;
	int nt = dte_threads(o->threads), i, rc;
	size_t n, r;
	double *resid, *lev, *cook, sq[DTE_NBINS] = { 0 };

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
	rc = parallel_for((size_t)o->train_n, nt, train_task, &tc, NULL, err);
	for (i = 0; i < nt; i++)
		dte_trace_free(&tc.ws[i].tr);
	free(tc.ws);
	resid = xmalloc(sizeof *resid * n);
	lev = xmalloc(sizeof *lev * n);
	cook = xmalloc(sizeof *cook * n);
	if (rc == 0)
		rc = ols_fit(tc.x, tc.y, (int)n, DTE_NX, &m->fit, resid, lev, err);
	if (rc == 0) {
		m->window = o->window;
		m->t_ref = o->t_ref;
		m->n_discharges = o->train_n;
		m->train_lo = o->train_lo;
		m->train_hi = o->train_hi;
		m->seed = seed;
		m->t80 = st_t_quantile(0.90, m->fit.df);
		m->t95 = st_t_quantile(0.975, m->fit.df);
		for (r = 0; r < n; r++) {
			int b = soc_bin(tc.soc[r]);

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
	free(tc.x);
	free(tc.y);
	free(tc.soc);
	if (rc != 0)
		dte_model_free(m);
	return rc;
}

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
	if (dataset_discharge(c, sk, &rng, t, tr, err) != 0)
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
    uint64_t count, dte_rec_fn fn, void *arg, volatile int *stop, struct ev_err *err)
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
	for (b = 0; b < count && rc == 0; b += STUDY_BLOCK) {
		size_t len = count - b < STUDY_BLOCK ? (size_t)(count - b) : STUDY_BLOCK;

		sc.base = first + b;
		rc = parallel_for(len, nt, study_task, &sc, stop, err);
		if (rc != 0 && sc.base > 0 && !(stop && *stop))
			ev_err_prefix(err, "discharge %llu..", (unsigned long long)sc.base);
		for (k = 0; k < len && rc == 0; k++)
			rc = fn(arg, sc.base + k, &sc.rec[k], err);
	}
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
    struct ev_run *run, volatile int *stop, struct ev_err *err)
{
	struct acc_arg a;
	int rc;

	if (n < 2)
		return ev_err_set(err, "a study needs at least 2 discharges");
	a.acc = dte_acc_new(o->series_cap);
	a.run = run;
	rc = dte_study_range(c, sk, m, o, seed, 0, n, acc_fn, &a, stop, err);
	if (rc == 0)
		dte_acc_results(a.acc, run);
	dte_acc_free(a.acc);
	return rc;
}

/* ----------------------------------------------------------------- shards */

static int get_vec(char **p, double *v, int n);

uint64_t
dte_hash(uint64_t h, const void *data, size_t n)
{
	const unsigned char *p = data;
	size_t i;

	/* FNV-1a, 64 bit: a fingerprint to refuse mismatched shards, not a checksum. */
	for (i = 0; i < n; i++) {
		h ^= p[i];
		h *= 0x100000001b3ULL;
	}
	return h;
}

uint64_t
dte_hash_double(uint64_t h, double x)
{
	uint64_t u;

	memcpy(&u, &x, sizeof u);
	return dte_hash(h, &u, sizeof u);
}

uint64_t
dte_opts_hash(uint64_t h, const struct dte_opts *o)
{
	/* What dte_actual and dte_evaluate read (the rest is training's). */
	h = dte_hash_double(h, o->short_window);
	h = dte_hash_double(h, o->eval_dx);
	h = dte_hash_double(h, o->noise_temp);
	h = dte_hash_double(h, o->noise_idle);
	h = dte_hash_double(h, o->noise_speed);
	h = dte_hash_double(h, o->strand);
	h = dte_hash_double(h, o->temp_lo);
	return dte_hash_double(h, o->temp_hi);
}

void
dte_shard_range(uint64_t n, uint64_t k, uint64_t i, uint64_t *first, uint64_t *count)
{
	/* Contiguous blocks: shard i has indices [floor(i n / k), floor((i + 1) n / k)). */
	uint64_t a = i * n / k, b = (i + 1) * n / k;

	*first = a;
	*count = b - a;
}

/*
 * Shard file, text, one item per line ('#' lines are comments):
 *   # evbench dte shard 1 ...      first line, the format and its version
 *   n N                            discharges of the whole study
 *   seed S                         the study's seed (streams seed/ACTUAL/index)
 *   shard I/K                      this file is block I (0-based) of K
 *   range FIRST COUNT              its indices, FIRST = floor(I N/K)
 *   temps LO HI                    degC, C99 hex floats
 *   hash_params|hash_model|hash_source HEX   FNV-1a fingerprints (see dte.h)
 *   param NAME VALUE               each setting that changes the numbers
 *   r INDEX f1 .. f26              one per discharge, in index order (rec_line)
 *   end COUNT                      a file without it is truncated
 *   digest HEX                     FNV-1a of every line above but comments: an
 *                                  edited record or header is refused
 * Reals are C99 hex floats (%a), so every record reads back to the same bits and
 * the merged sums are those of one study.
 */
#define SHARD_MAGIC "# evbench dte shard 2"

/* One record line: exact numbers as C99 hex floats. */
static void
rec_line(struct ev_strbuf *b, uint64_t index, const struct dte_rec *r)
{
	int j;

	b->n = 0;
	sb_printf(b, "r %llu %a %a %a %a %a", (unsigned long long)index, r->temp, r->x_f,
	    r->xv.dT, r->xv.didle, r->xv.dv);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %a", r->keyon[j]);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %a", r->strand_dist[j]);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %d", r->strand[j]);
	sb_printf(b, " %d %d %a %a %a %ld\n", r->in80, r->in95, r->in80_dist, r->in95_dist,
	    r->yhat0, r->infeasible);
}

/* Writes a line of the shard and adds it to the digest. */
static void
shard_put(FILE *f, uint64_t *digest, const char *line, size_t n)
{
	fwrite(line, 1, n, f);
	*digest = dte_hash(*digest, line, n);
}

struct shard_out {
	FILE *f;
	uint64_t digest;
	struct ev_strbuf line;
	uint64_t next, written;
	struct dte_acc *acc;
	struct ev_run *run;
};

static int
shard_fn(void *arg, uint64_t index, const struct dte_rec *rec, struct ev_err *err)
{
	struct shard_out *so = arg;

	if (index != so->next)
		return ev_err_set(err, "internal: record %llu out of order",
		    (unsigned long long)index);
	rec_line(&so->line, index, rec);
	shard_put(so->f, &so->digest, so->line.s, so->line.n);
	if (so->acc)
		dte_acc_add(so->acc, rec, so->run);
	so->next++;
	so->written++;
	return ferror(so->f) ? ev_err_set(err, "write error: %s", strerror(errno ? errno : EIO)) : 0;
}

int
dte_shard_run(const char *path, const struct dte_shard_hdr *h, const struct dte_conf *c,
    const struct dte_source_kind *sk, const struct dte_model *m, const struct dte_opts *o,
    struct ev_run *run, volatile int *stop, struct ev_err *err)
{
	struct shard_out so;
	struct ev_atomic tmp;
	uint64_t first, count;
	int rc;

	if (h->n < 2 || h->k < 1 || h->i >= h->k || h->k > h->n)
		return ev_err_set(err, "shard %llu/%llu of %llu discharges: expected 0 <= I < K <= N",
		    (unsigned long long)h->i, (unsigned long long)h->k,
		    (unsigned long long)h->n);
	dte_shard_range(h->n, h->k, h->i, &first, &count);
	/* Streamed to a temporary beside the target, then renamed: never a half file. */
	memset(&so, 0, sizeof so);
	if ((so.f = ev_atomic_fopen(&tmp, path, err)) == NULL)
		return -1;
	fprintf(so.f, SHARD_MAGIC ": per-discharge records of dte study (exact: C99 hex "
	    "floats)\n# shard I/K holds discharges [floor(I N/K), floor((I+1) N/K)); "
	    "dte merge FILE ... combines all K\n"
	    "# r index temp_degC x_f_m dT_degC didle_pct dv_kmh keyon_m[%s %s %s %s %s] "
	    "strand_dist_m[5] strand[5] in80 in95 in80_dist_m in95_dist_m yhat0 infeasible\n",
	    dte_est_name[0], dte_est_name[1], dte_est_name[2], dte_est_name[3],
	    dte_est_name[4]);
	so.digest = DTE_HASH_INIT;
	sb_printf(&so.line, "n %llu\nseed %llu\nshard %llu/%llu\nrange %llu %llu\ntemps %a %a\n"
	    "hash_params %016llx\nhash_model %016llx\nhash_source %016llx\n",
	    (unsigned long long)h->n, (unsigned long long)h->seed, (unsigned long long)h->i,
	    (unsigned long long)h->k, (unsigned long long)first, (unsigned long long)count,
	    h->temp_lo, h->temp_hi, (unsigned long long)h->h_params,
	    (unsigned long long)h->h_model, (unsigned long long)h->h_source);
	if (h->settings != NULL) {
		const char *p, *e;

		for (p = h->settings; *p; p = *e ? e + 1 : e) {
			e = p + strcspn(p, "\n");
			sb_printf(&so.line, "param %.*s\n", (int)(e - p), p);
		}
	}
	shard_put(so.f, &so.digest, so.line.s, so.line.n);
	so.next = first;
	if (run && count >= 2)
		so.acc = dte_acc_new(o->series_cap);
	so.run = run;
	rc = dte_study_range(c, sk, m, o, h->seed, first, count, shard_fn, &so, stop, err);
	if (rc == 0) {
		so.line.n = 0;
		sb_printf(&so.line, "end %llu\n", (unsigned long long)so.written);
		shard_put(so.f, &so.digest, so.line.s, so.line.n);
		fprintf(so.f, "digest %016llx\n", (unsigned long long)so.digest);
		rc = ev_atomic_commit(&tmp, err);
	} else
		ev_atomic_abort(&tmp);
	if (rc == 0 && so.acc)
		dte_acc_results(so.acc, run);
	dte_acc_free(so.acc);
	sb_free(&so.line);
	return rc;
}

/* A shard file being read: its header, then records one line at a time. */
struct shard_in {
	const char *path;
	FILE *f;
	char *line;
	size_t cap;
	long lineno;
	struct dte_shard_hdr h;
	uint64_t first, count;
	uint64_t digest, prev_digest;	/* of the lines read so far (and before the last) */
	struct ev_strbuf settings;	/* the param lines, "NAME VALUE\n" each */
};

static int
shard_getline(struct shard_in *s)
{
	ssize_t n = getline(&s->line, &s->cap, s->f);

	if (n < 0)
		return -1;
	s->lineno++;
	s->prev_digest = s->digest;
	if (s->line[0] != '#' && strncmp(s->line, "digest ", 7) != 0)
		s->digest = dte_hash(s->digest, s->line, (size_t)n);
	if (n > 0 && s->line[n - 1] == '\n')
		s->line[n - 1] = '\0';
	return 0;
}

static int
shard_fail(struct shard_in *s, struct ev_err *err, const char *what)
{
	return ev_err_set(err, "%s:%ld: %s", s->path, s->lineno, what);
}

/* Parses an unsigned decimal; *p moves past it. */
static int
get_u64(char **p, uint64_t *v)
{
	char *end;

	while (**p == ' ')
		(*p)++;
	if (!(**p >= '0' && **p <= '9'))
		return -1;
	errno = 0;
	*v = strtoull(*p, &end, 10);
	if (errno != 0)
		return -1;
	*p = end;
	return 0;
}

static int
get_hex64(char **p, uint64_t *v)
{
	char *end;

	while (**p == ' ')
		(*p)++;
	errno = 0;
	*v = strtoull(*p, &end, 16);
	if (end == *p || errno != 0)
		return -1;
	*p = end;
	return 0;
}

static int
at_end(const char *p)
{
	while (*p == ' ' || *p == '\t' || *p == '\r')
		p++;
	return *p == '\0';
}

/* Opens path and reads its header, up to (not including) the first record. */
static int
shard_open(struct shard_in *s, const char *path, struct ev_err *err)
{
	int seen = 0;

	memset(s, 0, sizeof *s);
	s->path = path;
	if (ev_check_regular(path, err) != 0)
		return -1;
	if ((s->f = fopen(path, "r")) == NULL)
		return ev_err_set(err, "%s: %s", path, strerror(errno));
	if (shard_getline(s) != 0 || strncmp(s->line, SHARD_MAGIC, strlen(SHARD_MAGIC)) != 0)
		return ev_err_set(err, "%s: not a dte shard file (expected a first line "
		    "\"%s\", written by dte study N shard=I/K out=FILE%s)", path, SHARD_MAGIC,
		    strncmp(s->line ? s->line : "", "# evbench dte shard 1", 21) == 0 ?
		    "; this one is from an older evbench, without a digest of its records: "
		    "run its shard again" : "");
	s->digest = DTE_HASH_INIT;
	for (;;) {
		long pos = ftell(s->f);
		char *p;
		int ok = 0;

		if (shard_getline(s) != 0)
			return shard_fail(s, err, "the file ends inside its header");
		p = s->line;
		if (p[0] == '#' || p[0] == '\0')
			continue;
		if (strncmp(p, "r ", 2) == 0 || strncmp(p, "end", 3) == 0) {
			fseek(s->f, pos, SEEK_SET);	/* the records start here */
			s->lineno--;
			s->digest = s->prev_digest;
			break;
		}
		if (strncmp(p, "param ", 6) == 0 && strchr(p + 6, ' ') != NULL) {
			sb_printf(&s->settings, "%s\n", p + 6);
			continue;
		}
		if (strncmp(p, "n ", 2) == 0) {
			p += 2;
			ok = get_u64(&p, &s->h.n) == 0 && at_end(p);
			seen |= 1;
		} else if (strncmp(p, "seed ", 5) == 0) {
			p += 5;
			ok = get_u64(&p, &s->h.seed) == 0 && at_end(p);
			seen |= 2;
		} else if (strncmp(p, "shard ", 6) == 0) {
			p += 6;
			ok = get_u64(&p, &s->h.i) == 0 && *p++ == '/' && get_u64(&p, &s->h.k) == 0 &&
			    at_end(p);
			seen |= 4;
		} else if (strncmp(p, "range ", 6) == 0) {
			p += 6;
			ok = get_u64(&p, &s->first) == 0 && get_u64(&p, &s->count) == 0 && at_end(p);
			seen |= 8;
		} else if (strncmp(p, "temps ", 6) == 0) {
			double v[2];

			p += 6;
			ok = get_vec(&p, v, 2) == 0;
			s->h.temp_lo = v[0];
			s->h.temp_hi = v[1];
			seen |= 16;
		} else if (strncmp(p, "hash_params ", 12) == 0) {
			p += 12;
			ok = get_hex64(&p, &s->h.h_params) == 0 && at_end(p);
			seen |= 32;
		} else if (strncmp(p, "hash_model ", 11) == 0) {
			p += 11;
			ok = get_hex64(&p, &s->h.h_model) == 0 && at_end(p);
			seen |= 64;
		} else if (strncmp(p, "hash_source ", 12) == 0) {
			p += 12;
			ok = get_hex64(&p, &s->h.h_source) == 0 && at_end(p);
			seen |= 128;
		}
		if (!ok)
			return shard_fail(s, err, "malformed or unexpected header line (expected n, "
			    "seed, shard I/K, range, temps and hash_* lines)");
	}
	if (seen != 255)
		return shard_fail(s, err, "incomplete header (expected n, seed, shard I/K, "
		    "range, temps, hash_params, hash_model and hash_source)");
	if (s->h.k < 1 || s->h.i >= s->h.k || s->h.k > s->h.n || s->h.n < 2) {
		return ev_err_set(err, "%s: shard %llu/%llu of %llu discharges is impossible",
		    path, (unsigned long long)s->h.i, (unsigned long long)s->h.k,
		    (unsigned long long)s->h.n);
	}
	{
		uint64_t a, c;

		dte_shard_range(s->h.n, s->h.k, s->h.i, &a, &c);
		if (a != s->first || c != s->count)
			return ev_err_set(err, "%s: range %llu+%llu is not that of shard %llu/%llu "
			    "of %llu", path, (unsigned long long)s->first,
			    (unsigned long long)s->count, (unsigned long long)s->h.i,
			    (unsigned long long)s->h.k, (unsigned long long)s->h.n);
	}
	return 0;
}

static void
shard_close(struct shard_in *s)
{
	if (s->f)
		fclose(s->f);
	sb_free(&s->settings);
	free(s->line);
	s->f = NULL;
	s->line = NULL;
}

/* Reads the next record, which must have index want. */
static int
shard_rec(struct shard_in *s, uint64_t want, struct dte_rec *r, struct ev_err *err)
{
	uint64_t index;
	double v[26];
	char *p;
	int j;

	if (shard_getline(s) != 0)
		return shard_fail(s, err, "the file ends before its last record (truncated?)");
	p = s->line;
	if (strncmp(p, "r ", 2) != 0) {
		char what[96];

		snprintf(what, sizeof what, "expected the record of discharge %llu",
		    (unsigned long long)want);
		return shard_fail(s, err, what);
	}
	p += 2;
	if (get_u64(&p, &index) != 0 || index != want) {
		char what[96];

		snprintf(what, sizeof what, "expected the record of discharge %llu",
		    (unsigned long long)want);
		return shard_fail(s, err, what);
	}
	if (get_vec(&p, v, 26) != 0)
		return shard_fail(s, err, "expected 26 numbers after the index (truncated or "
		    "edited?)");
	/* Flags are 0 or 1 and the count a whole number: edited files must not reach a cast. */
	for (j = 0; j < DTE_NEST; j++)
		if (v[15 + j] != 0 && v[15 + j] != 1)
			return shard_fail(s, err, "expected a 0/1 stranding flag");
	if ((v[20] != 0 && v[20] != 1) || (v[21] != 0 && v[21] != 1) || !(v[25] >= 0) ||
	    v[25] > 1e15 || v[25] != floor(v[25]))
		return shard_fail(s, err, "expected 0/1 interval flags and an infeasible-step count");
	/* Reals in physical range: no edited value may overflow the sums of the study. */
	if (!(v[0] >= s->h.temp_lo - 1e-9 && v[0] <= s->h.temp_hi + 1e-9))
		return shard_fail(s, err, "the ambient temperature is outside the shard's temps");
	if (!(v[1] > 0 && v[1] <= 1e7))
		return shard_fail(s, err, "the discharge distance is outside (0, 10000] km");
	for (j = 2; j < 25; j++)
		if (!(fabs(v[j]) <= 1e7) && !(j >= 15 && j <= 21))
			return shard_fail(s, err, "a value is not finite or outside +-1e7 "
			    "(edited?)");
	memset(r, 0, sizeof *r);
	r->temp = v[0];
	r->x_f = v[1];
	r->xv.dT = v[2];
	r->xv.didle = v[3];
	r->xv.dv = v[4];
	for (j = 0; j < DTE_NEST; j++) {
		r->keyon[j] = v[5 + j];
		r->strand_dist[j] = v[10 + j];
		r->strand[j] = (int)v[15 + j];
	}
	r->in80 = (int)v[20];
	r->in95 = (int)v[21];
	r->in80_dist = v[22];
	r->in95_dist = v[23];
	r->yhat0 = v[24];
	r->infeasible = (long)v[25];
	return 0;
}

static int
shard_finish(struct shard_in *s, struct ev_err *err)
{
	uint64_t n;
	char *p;

	if (shard_getline(s) != 0)
		return shard_fail(s, err, "the file ends without its \"end\" line (truncated?)");
	p = s->line;
	if (strncmp(p, "end", 3) != 0)
		return shard_fail(s, err, "expected \"end COUNT\" after the last record");
	p += 3;
	if (get_u64(&p, &n) != 0 || !at_end(p) || n != s->count)
		return shard_fail(s, err, "the record count of the end line does not match");
	{
		uint64_t want = s->digest, got;

		if (shard_getline(s) != 0 || strncmp(s->line, "digest ", 7) != 0)
			return shard_fail(s, err, "expected \"digest HEX\" after the end line");
		p = s->line + 7;
		if (get_hex64(&p, &got) != 0 || !at_end(p))
			return shard_fail(s, err, "malformed digest line");
		if (got != want)
			return shard_fail(s, err, "the digest does not match the records and "
			    "header: the file was edited or damaged; refused");
	}
	return 0;
}

static const struct dte_shard_hdr *sort_hdrs;

static int
by_shard(const void *a, const void *b)
{
	uint64_t x = sort_hdrs[*(const int *)a].i, y = sort_hdrs[*(const int *)b].i;

	return x < y ? -1 : x > y;
}

/* What differs between two shard headers (NULL: they belong together). */
static const char *
hdr_mismatch(const struct dte_shard_hdr *a, const struct dte_shard_hdr *b)
{
	if (a->n != b->n)
		return "a different number of discharges N";
	if (a->k != b->k)
		return "a different shard count K";
	if (a->seed != b->seed)
		return "a different seed";
	if (memcmp(&a->temp_lo, &b->temp_lo, sizeof a->temp_lo) != 0 ||
	    memcmp(&a->temp_hi, &b->temp_hi, sizeof a->temp_hi) != 0)
		return "different temps=LO:HI";
	if (a->h_model != b->h_model)
		return "a different trained model (dte train / dte load)";
	if (a->h_source != b->h_source)
		return "a different speed source (Markov model or cycle mix)";
	if (a->h_params != b->h_params)
		return "different vehicle or dte parameters";
	return NULL;
}

/* The value of setting name in "NAME VALUE\n" lines (length in *n), or NULL. */
static const char *
setting_find(const char *set, const char *name, size_t nl, size_t *n)
{
	const char *p;

	for (p = set; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n");

		if (k == nl && strncmp(p, name, nl) == 0 && p[k] == ' ') {
			*n = strcspn(p + k + 1, "\n");
			return p + k + 1;
		}
	}
	return NULL;
}

/* Appends "NAME (A vs B)" to b (the first 8); counts it in *nd. */
static void
diff_one(struct ev_strbuf *b, int *nd, const char *name, size_t nl, const char *va,
    size_t na, const char *vb, size_t nb)
{
	if (*nd < 8)
		sb_printf(b, "%s%.*s (%.*s vs %.*s)", *nd ? ", " : "", (int)nl, name,
		    va ? (int)na : 6, va ? va : "absent", vb ? (int)nb : 6, vb ? vb : "absent");
	(*nd)++;
}

/* Appends to b each setting that differs between a and b0, "NAME (A vs B0)". */
static int
settings_diff(const char *a, const char *b0, struct ev_strbuf *b)
{
	const char *p;
	int nd = 0;

	for (p = a; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n"), nv = strcspn(p + k + 1, "\n"), no = 0;
		const char *o = setting_find(b0, p, k, &no);

		if (o == NULL || no != nv || strncmp(o, p + k + 1, nv) != 0)
			diff_one(b, &nd, p, k, p + k + 1, nv, o, no);
	}
	for (p = b0; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n"), nv = strcspn(p + k + 1, "\n"), no;

		if (setting_find(a, p, k, &no) == NULL)
			diff_one(b, &nd, p, k, NULL, 0, p + k + 1, nv);
	}
	if (nd > 8)
		sb_printf(b, " and %d more", nd - 8);
	return nd;
}

int
dte_merge(char *const *paths, int npaths, size_t series_cap, struct dte_shard_hdr *hdr,
    struct ev_run *run, struct ev_err *err)
{
	struct shard_in s;
	struct dte_shard_hdr *h;
	struct dte_acc *acc = NULL;
	int *ord, i, rc = -1;
	uint64_t j;

	char *set0 = NULL;

	if (npaths < 1)
		return ev_err_set(err, "expected shard files");
	h = xcalloc((size_t)npaths, sizeof *h);
	ord = xcalloc((size_t)npaths, sizeof *ord);
	/* Pass 1: every header, checked against the first; then by shard index. */
	for (i = 0; i < npaths; i++) {
		const char *what;
		struct ev_strbuf d = { 0 };

		rc = shard_open(&s, paths[i], err);
		if (rc == 0 && i == 0)
			set0 = xstrdup(s.settings.s ? s.settings.s : "");
		if (rc == 0 && i > 0 &&
		    settings_diff(s.settings.s ? s.settings.s : "", set0, &d) > 0) {
			ev_err_set(err, "%s does not belong with %s: it was made with different "
			    "settings: %s", paths[i], paths[0], d.s);
			rc = -1;
		}
		sb_free(&d);
		shard_close(&s);
		if (rc != 0)
			goto out;
		rc = -1;
		h[i] = s.h;
		h[i].settings = NULL;
		ord[i] = i;
		if (i > 0 && (what = hdr_mismatch(&h[i], &h[0])) != NULL) {
			ev_err_set(err, "%s does not belong with %s: it was made with %s "
			    "(shard %llu/%llu of N=%llu, seed %llu vs shard %llu/%llu of N=%llu, "
			    "seed %llu)", paths[i], paths[0], what, (unsigned long long)h[i].i,
			    (unsigned long long)h[i].k, (unsigned long long)h[i].n,
			    (unsigned long long)h[i].seed, (unsigned long long)h[0].i,
			    (unsigned long long)h[0].k, (unsigned long long)h[0].n,
			    (unsigned long long)h[0].seed);
			goto out;
		}
	}
	sort_hdrs = h;
	qsort(ord, (size_t)npaths, sizeof *ord, by_shard);
	sort_hdrs = NULL;
	for (i = 1; i < npaths; i++)
		if (h[ord[i]].i == h[ord[i - 1]].i) {
			ev_err_set(err, "shard %llu/%llu given twice: %s and %s",
			    (unsigned long long)h[ord[i]].i, (unsigned long long)h[0].k,
			    paths[ord[i - 1]], paths[ord[i]]);
			goto out;
		}
	if ((uint64_t)npaths != h[0].k) {
		struct ev_strbuf b = { 0 };
		uint64_t want = 0, nmiss = h[0].k - (uint64_t)npaths, listed = 0;

		/* The gaps in the sorted indices, the first ten named. */
		for (i = 0; i <= npaths && listed < 10; i++) {
			uint64_t upto = i < npaths ? h[ord[i]].i : h[0].k;

			for (; want < upto && listed < 10; want++, listed++)
				sb_printf(&b, "%s%llu", listed ? ", " : "", (unsigned long long)want);
			want = upto + 1;
		}
		ev_err_set(err, "missing %llu of %llu shards: %s%s (expected one file for each "
		    "shard=I/%llu, I = 0..%llu)", (unsigned long long)nmiss,
		    (unsigned long long)h[0].k, b.s, nmiss > listed ? ", ..." : "",
		    (unsigned long long)h[0].k, (unsigned long long)h[0].k - 1);
		sb_free(&b);
		goto out;
	}
	/* Pass 2: the records in index order, into the same sums as one study. */
	acc = dte_acc_new(series_cap);
	for (i = 0; i < npaths; i++) {
		struct dte_rec r;

		if (shard_open(&s, paths[ord[i]], err) != 0) {
			shard_close(&s);
			goto out;
		}
		for (j = 0; j < s.count; j++) {
			if (shard_rec(&s, s.first + j, &r, err) != 0) {
				shard_close(&s);
				goto out;
			}
			dte_acc_add(acc, &r, run);
		}
		if (shard_finish(&s, err) != 0) {
			shard_close(&s);
			goto out;
		}
		shard_close(&s);
	}
	dte_acc_results(acc, run);
	*hdr = h[0];
	rc = 0;
out:
	dte_acc_free(acc);
	free(set0);
	free(h);
	free(ord);
	return rc;
}

/* ------------------------------------------------------------ model files */

static void
put_vec(struct ev_strbuf *b, const char *key, const double *v, int n)
{
	int i;

	sb_printf(b, "%s", key);
	for (i = 0; i < n; i++)
		sb_printf(b, " %.17g", v[i]);
	sb_printf(b, "\n");
}

/* The model file's text (also what dte_model_hash fingerprints). */
static void
model_text(const struct dte_model *m, struct ev_strbuf *b)
{
	const struct ols_fit *f = &m->fit;
	double r[OLS_MAXP * OLS_MAXP], sc[12];
	int i, j;

	sb_printf(b, "# evbench dte model 1: regression DTE (thesis eqs. 8.6, 8.16-8.18)\n"
	    "# key values...; numbers are exact (%%.17g); distances m, temperatures degC\n");
	sb_printf(b, "n %d\np %d\n", f->n, f->p);
	put_vec(b, "beta", f->beta, f->p);
	put_vec(b, "se", f->se, f->p);
	put_vec(b, "t", f->t, f->p);
	put_vec(b, "pval", f->pval, f->p);
	for (i = 0; i < f->p; i++)
		for (j = 0; j < f->p; j++)
			r[i * f->p + j] = f->r[i][j];
	put_vec(b, "r", r, f->p * f->p);
	sc[0] = f->sse; sc[1] = f->sst; sc[2] = f->rmse; sc[3] = f->r2;
	sc[4] = f->r2_adj; sc[5] = f->f_stat; sc[6] = f->f_p; sc[7] = f->cond;
	put_vec(b, "fit", sc, 8);
	sc[0] = m->window; sc[1] = m->t_ref; sc[2] = m->t80; sc[3] = m->t95;
	sc[4] = m->cook_mean; sc[5] = m->cook_outliers; sc[6] = m->n_discharges;
	sc[7] = m->train_lo; sc[8] = m->train_hi;
	put_vec(b, "model", sc, 9);
	sb_printf(b, "seed %llu\n", (unsigned long long)m->seed);
	put_vec(b, "s_bin", m->s_bin, DTE_NBINS);
	put_vec(b, "n_bin", m->n_bin, DTE_NBINS);
	sb_printf(b, "hist %d %.17g\n", m->hist.n, m->hist.dx);
	for (i = 0; i < m->hist.n; i++)
		sb_printf(b, "%.17g %.17g %.17g %.17g\n", m->hist.e[i], m->hist.t[i],
		    m->hist.idle[i], m->hist.tint[i]);
	sb_printf(b, "end\n");
}

int
dte_model_save(const struct dte_model *m, const char *path, struct ev_err *err)
{
	struct ev_strbuf b = { 0 };
	int rc;

	if (!m->trained)
		return ev_err_set(err, "no trained model to save (dte train)");
	model_text(m, &b);
	rc = ev_write_atomic(path, b.s, b.n, err);
	sb_free(&b);
	return rc;
}

uint64_t
dte_model_hash(uint64_t h, const struct dte_model *m)
{
	struct ev_strbuf b = { 0 };

	if (!m->trained)
		return h;
	/* The exact text a save writes: a loaded model hashes like the one trained. */
	model_text(m, &b);
	h = dte_hash(h, b.s, b.n);
	sb_free(&b);
	return h;
}

/* Reads n numbers after the key on one line. */
static int
get_vec(char **p, double *v, int n)
{
	int i;

	for (i = 0; i < n; i++) {
		char *end;

		errno = 0;
		v[i] = strtod(*p, &end);
		/* ERANGE on underflow is fine: %.17g of a subnormal reads back exactly. */
		if (end == *p || !isfinite(v[i]) || (errno == ERANGE && fabs(v[i]) >= 1))
			return -1;
		*p = end;
	}
	while (**p == ' ' || **p == '\t')
		(*p)++;
	return **p == '\0' ? 0 : -1;
}

int
dte_model_load(struct dte_model *m, const char *path, struct ev_err *err)
{
	struct dte_model nm;
	char *text, *line, *next, *p;
	size_t len;
	int lineno = 0, hrow = -1, seen = 0, i, j, rc = -1;
	double r[OLS_MAXP * OLS_MAXP], sc[12], np = 0, nn = 0;

	if ((text = ev_read_file(path, &len, 64u << 20, err)) == NULL)
		return -1;
	memset(&nm, 0, sizeof nm);
	for (line = text; line != NULL; line = next) {
		char key[16];
		int kl = 0, ok = 0;

		next = strchr(line, '\n');
		if (next)
			*next++ = '\0';
		lineno++;
		if (line[0] == '#' || line[0] == '\0')
			continue;
		if (hrow >= 0 && hrow < nm.hist.n) {
			double v[4];

			p = line;
			if (get_vec(&p, v, 4) != 0) {
				ev_err_set(err, "%s:%d: expected four numbers (history row)", path,
				    lineno);
				goto out;
			}
			nm.hist.e[hrow] = v[0];
			nm.hist.t[hrow] = v[1];
			nm.hist.idle[hrow] = v[2];
			nm.hist.tint[hrow] = v[3];
			hrow++;
			continue;
		}
		while (line[kl] && line[kl] != ' ' && kl < 15) {
			key[kl] = line[kl];
			kl++;
		}
		key[kl] = '\0';
		p = line + kl;
		if (strcmp(key, "n") == 0)
			ok = get_vec(&p, &nn, 1) == 0 && nn >= 1;
		else if (strcmp(key, "p") == 0)
			ok = get_vec(&p, &np, 1) == 0 && np == DTE_NX;
		else if (strcmp(key, "beta") == 0 && np)
			ok = get_vec(&p, nm.fit.beta, DTE_NX) == 0;
		else if (strcmp(key, "se") == 0 && np)
			ok = get_vec(&p, nm.fit.se, DTE_NX) == 0;
		else if (strcmp(key, "t") == 0 && np)
			ok = get_vec(&p, nm.fit.t, DTE_NX) == 0;
		else if (strcmp(key, "pval") == 0 && np)
			ok = get_vec(&p, nm.fit.pval, DTE_NX) == 0;
		else if (strcmp(key, "r") == 0 && np) {
			ok = get_vec(&p, r, DTE_NX * DTE_NX) == 0;
			for (i = 0; ok && i < DTE_NX; i++)
				for (j = 0; j < DTE_NX; j++)
					nm.fit.r[i][j] = r[i * DTE_NX + j];
			for (i = 0; ok && i < DTE_NX; i++)
				ok = nm.fit.r[i][i] != 0;
		} else if (strcmp(key, "fit") == 0) {
			ok = get_vec(&p, sc, 8) == 0;
			nm.fit.sse = sc[0]; nm.fit.sst = sc[1]; nm.fit.rmse = sc[2];
			nm.fit.r2 = sc[3]; nm.fit.r2_adj = sc[4]; nm.fit.f_stat = sc[5];
			nm.fit.f_p = sc[6]; nm.fit.cond = sc[7];
		} else if (strcmp(key, "model") == 0) {
			/* Counts must fit an int before the casts (found by fuzzing). */
			ok = get_vec(&p, sc, 9) == 0 && sc[0] > 0 && sc[5] >= 0 && sc[5] <= 1e9 &&
			    sc[6] >= 0 && sc[6] <= 1e9;
			nm.window = sc[0]; nm.t_ref = sc[1]; nm.t80 = sc[2]; nm.t95 = sc[3];
			nm.cook_mean = sc[4];
			nm.cook_outliers = ok ? (int)sc[5] : 0;
			nm.n_discharges = ok ? (int)sc[6] : 0;
			nm.train_lo = sc[7]; nm.train_hi = sc[8];
		} else if (strcmp(key, "seed") == 0) {
			char *end;

			errno = 0;
			nm.seed = strtoull(p, &end, 10);
			ok = end != p && *end == '\0' && errno == 0;
		} else if (strcmp(key, "s_bin") == 0)
			ok = get_vec(&p, nm.s_bin, DTE_NBINS) == 0;
		else if (strcmp(key, "n_bin") == 0)
			ok = get_vec(&p, nm.n_bin, DTE_NBINS) == 0;
		else if (strcmp(key, "hist") == 0 && hrow < 0) {
			double v[2];

			ok = get_vec(&p, v, 2) == 0 && v[0] >= 2 && v[0] <= 1e7 && v[1] > 0;
			if (ok) {
				hist_alloc(&nm.hist, (int)v[0], v[1]);
				hrow = 0;
			}
		} else if (strcmp(key, "end") == 0)
			ok = hrow == nm.hist.n && hrow > 0;
		if (!ok) {
			char shown[41];
			int k;

			/* Show the line, but never raw binary bytes. */
			for (k = 0; k < 40 && line[k] != '\0'; k++)
				shown[k] = line[k] >= 0x20 && line[k] < 0x7f ? line[k] : '?';
			shown[k] = '\0';
			ev_err_set(err, "%s:%d: malformed or unexpected line \"%s\" (expected "
			    "a dte model written by dte save)", path, lineno, shown);
			goto out;
		}
		seen |= strcmp(key, "end") == 0 ? 1 : strcmp(key, "model") == 0 ? 2 :
		    strcmp(key, "beta") == 0 ? 4 : strcmp(key, "fit") == 0 ? 8 : 0;
	}
	if (seen != 15) {
		ev_err_set(err, "%s: incomplete dte model (expected beta, fit, model, hist and "
		    "end lines)", path);
		goto out;
	}
	nm.fit.n = (int)nn;
	nm.fit.p = DTE_NX;
	nm.fit.df = nm.fit.n - nm.fit.p;
	nm.trained = 1;
	dte_model_free(m);
	*m = nm;
	memset(&nm, 0, sizeof nm);
	rc = 0;
out:
	dte_hist_free(&nm.hist);
	free(text);
	return rc;
}
