/*
 * One full-battery discharge of the sedan EV (thesis Sec. 6.3-6.4), step by step or
 * in fast chunks, and the auxiliary load it draws.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dte-internal.h"
#include "fastloop.h"
#include "xalloc.h"

/* -------------------------------------------------------------- discharge */

int
dte_conf_init(struct dte_conf *c, const struct ev_params *p, struct ev_err *err)
{
	memset(c, 0, sizeof *c);
	if (ev_vehicle_init(&c->veh, p, err) != 0)
		return -1;
	ev_auxmodel_init(&c->aux, p);
	c->idle_v = 0.05;
	c->max_time = 7 * 86400.0;
	if (ev_pack_energy(&c->veh, c->veh.soc_min, 1) <= 0)
		return ev_err_set(err, "the battery holds no usable energy above soc_min");
	return 0;
}

double
dte_aux_power(const struct dte_conf *c, double temp)
{
	/* Fig. 6.13: minimum at the comfort temperature (aux.shape: one slope or two). */
	return ev_aux_power(&c->aux, temp);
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
	if (!(dx * f >= 0))
		tr->x_sorted = 0;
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
/* The flat road at 1 Hz of every chunk (the kernel only reads them): sin 0, cos 1, dt 1 s. */
static double flat_zero[DTE_CHUNK];
static double flat_one[DTE_CHUNK] = { [0 ... DTE_CHUNK - 1] = 1 };

/*
 * As ev_backward_interval on the flat: mean speed, dv / 1 s, sin 0, cos 1. Returns
 * whether some mean speed has its sign bit set (x may fall there: the trace is then
 * not x_sorted; -0 counts too, which only costs the skipping). A NaN speed need not
 * be caught: x, a running sum, stays NaN from there on, and no search passes a NaN.
 */
static inline int
chunk_va(const double *restrict w, double *restrict v, double *restrict a, int m)
{
	uint64_t sign = 0;
	int j;

	for (j = 0; j < m; j++) {
		uint64_t u;

		v[j] = 0.5 * (w[j] + w[j + 1]);
		a[j] = (w[j + 1] - w[j]) / 1;
		memcpy(&u, &v[j], sizeof u);
		sign |= u;
	}
	return (int)(sign >> 63);
}

static int
dte_chunk_fast(const struct dte_conf *c, struct dte_trace *tr, size_t k,
    const struct dte_chunk *ch, double aux, double *eb)
{
	double v[DTE_CHUNK], a[DTE_CHUNK];
	double pbn[DTE_CHUNK], soc[DTE_CHUNK], e = *eb, temp = tr->temp;
	struct ev_fast_trace ft;
	struct ev_energy keep = tr->en;
	int j, n, falls;

	/* A whole chunk with its constant count, which the compiler vectorises. */
	if (ch->m == DTE_CHUNK)
		falls = chunk_va(ch->w, v, a, DTE_CHUNK);
	else
		falls = chunk_va(ch->w, v, a, ch->m);
	ft.n = ft.cap = (size_t)ch->m;
	ft.v = v;
	ft.a = a;
	ft.sin_b = flat_zero;
	ft.cos_b = flat_one;
	ft.dt = flat_one;
	n = (int)ev_fast_run_steps(&c->veh, &ft, 0, ft.n, aux, tr->en.e_bn + e,
	    tr->no_breakdown ? 0 : EV_FAST_BREAKDOWN, &tr->en, NULL, pbn,
	    tr->record ? soc : NULL);
	{
		/*
		 * The running sums carried in registers: the same additions as row q - 1 +
		 * step. Written before knowing whether a step empties the battery: if one
		 * does, nothing past row k is kept (the caller redoes the chunk exactly from
		 * row k, which is untouched) and the energy sums are restored.
		 */
		double *restrict pt = tr->t + k + 1, *restrict px = tr->x + k + 1;
		double *restrict pe = tr->eb + k + 1, *restrict pi = tr->idle + k + 1;
		double *restrict pti = tr->tint + k + 1, idle_v = c->idle_v;
		double st = tr->t[k], sx = tr->x[k], si = tr->idle[k], sti = tr->tint[k];
		int empty = 0;

		for (j = 0; j < n; j++) {
			double de = pbn[j];

			empty |= de > 0 && de >= e;
			e -= de;
			st = st + 1;
			sx = sx + v[j];
			si = si + (v[j] < idle_v ? 1 : 0);
			sti = sti + temp;
			pt[j] = st;
			px[j] = sx;
			pe[j] = e;
			pi[j] = si;
			pti[j] = sti;
		}
		if (empty) {
			tr->en = keep;
			return 0;
		}
		if (falls)
			tr->x_sorted = 0;
	}
	if (tr->record)
		for (j = 0; j < n; j++) {
			size_t q = k + 1 + (size_t)j;

			tr->v_s[q] = ch->w[j + 1];
			tr->pb_s[q] = pbn[j];
			tr->paux_s[q] = aux;
			tr->socq_s[q] = soc[j];
			tr->mode_s[q] = ch->mode[j + 1];
			tr->seg_s[q] = ch->seg[j + 1];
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
	tr->x_sorted = 1;
	ev_energy_start(&tr->en, 1);
	tr->t[0] = tr->x[0] = tr->idle[0] = tr->tint[0] = 0;
	tr->eb[0] = eb;
	/* Modes and segments are only recorded: a fill need not write them otherwise. */
	memset(ch.mode, 0, sizeof ch.mode);
	memset(ch.seg, 0, sizeof ch.seg);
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
		if (src->fill != NULL) {
			ch.m = src->fill(src->ctx, &ch.w[1], tr->record ? &ch.mode[1] : NULL,
			    tr->record ? &ch.seg[1] : NULL, DTE_CHUNK, err);
			ch.failed = ch.m < DTE_CHUNK;
		} else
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
