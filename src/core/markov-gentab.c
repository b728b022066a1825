/*
 * The Markov generator's lookup tables: packed entry-sorted snippet lists, an
 * entry-speed bucket index, the follow bits of every snippet into every mode,
 * follow counts and v_first range tables, built once per model and tolerance.
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "markov-gentab.h"
#include "xalloc.h"

/*
 * First index in e[lo, hi) (sorted) with e[i] >= x, else hi. Without branches on
 * the comparisons (a processor cannot guess them): the answer stays in [lo, lo +
 * len], e[lo + half - 1] < x puts it past lo + half - 1. On a sorted list that is
 * the one index any bisection finds.
 */
static size_t
bisect(const double *e, size_t lo, size_t hi, double x)
{
	size_t len = hi - lo;

	if (len == 0)
		return lo;
	while (len > 1) {
		size_t half = len / 2;

		lo += (size_t)(e[lo + half - 1] < x) * half;
		len -= half;
	}
	return lo + (size_t)(e[lo] < x);
}

/*
 * The bucket of x > 0 among nb (the last one holds the rest): b = floor(x / W),
 * so b W <= x < (b + 1) W below the last bucket. W is a power of two, so x / W is
 * exact (x scaled) and so is its truncation: no rounding to correct. nb is at most
 * ENTRY_BUCKETS_MAX, so int conversions (cheaper than size_t's) are exact.
 */
static inline size_t
entry_bucket(double x, size_t nb)
{
	double q = x / ENTRY_BUCKET;

	return q < (double)(int)nb ? (size_t)(int)q : nb - 1;
}

/*
 * First index in mode's list (sorted by entry speed) with entry >= x: the same
 * index as a bisection of the whole list, found within x's bucket. Bucket b holds
 * the positions [first[b], first[b + 1]), those with b * W <= entry < (b + 1) * W.
 */
size_t
markov_lower_entry(const struct markov_gen_tables *t, int mode, double x)
{
	const double *e = t->entry[mode - 1];
	size_t n = t->m->nby[mode - 1], nb = t->nbucket[mode - 1], b;
	const size_t *f = t->first[mode - 1];

	if (n == 0 || !(x > e[0]))	/* also NaN, as the bisection: e[mid] < NaN fails */
		return 0;
	if (!(x > 0))	/* below the index (no speed is negative, but be exact) */
		return bisect(e, 0, n, x);
	b = entry_bucket(x, nb);
	return bisect(e, f[b], b + 1 < nb ? f[b + 1] : n, x);
}

/* Whether some snippet of mode can follow exit speed target, as is or scaled. */
int
markov_can_follow(const struct markov_gen_tables *t, int mode, double target)
{
	const struct markov_model *m = t->m;
	double tol = markov_join_tol(m, &t->o, target);
	size_t i = markov_lower_entry(t, mode, target - tol);

	if (i < m->nby[mode - 1] && t->entry[mode - 1][i] <= target + tol)
		return 1;
	return target >= m->o.idle_speed && t->min_ratio[mode - 1] * target <= t->step_cap;
}

/* The packed per-mode lists and their entry-speed index (one allocation each). */
static void
tables_index(struct markov_gen_tables *t)
{
	const struct markov_model *m = t->m;
	size_t tot = 0, i, n = 0, b;
	int k;

	for (k = 0; k < MARKOV_MODES; k++)
		tot += m->nby[k];
	t->ent[0] = xmalloc(sizeof *t->ent[0] * (tot ? tot : 1));
	t->entry[0] = xmalloc(sizeof *t->entry[0] * (tot ? tot : 1));
	t->scan[0] = xmalloc(sizeof *t->scan[0] * (tot ? tot : 1));
	for (k = 0; k < MARKOV_MODES; k++) {
		size_t nk = m->nby[k];

		t->ent[k] = t->ent[0] + n;
		t->entry[k] = t->entry[0] + n;
		t->scan[k] = t->scan[0] + n;
		for (i = 0; i < nk; i++) {
			const struct markov_snippet *s = &m->sn[m->by_mode[k][i]];
			struct gen_ent *e = &t->ent[k][i];

			e->v_entry = s->v_entry;
			e->v_first = m->v[s->off];
			e->v_exit = s->v_exit;
			e->max_step = s->max_step;
			e->k = m->by_mode[k][i];
			e->from_rest = s->from_rest;
			e->follow = 0;
			t->entry[k][i] = s->v_entry;
		}
		n += nk;
		/* Buckets up to the largest entry (capped: the last one then holds the rest). */
		t->nbucket[k] = 1;
		if (nk > 0 && t->entry[k][nk - 1] > 0)
			t->nbucket[k] = t->entry[k][nk - 1] / ENTRY_BUCKET + 2 < ENTRY_BUCKETS_MAX ?
			    (size_t)(t->entry[k][nk - 1] / ENTRY_BUCKET) + 2 : ENTRY_BUCKETS_MAX;
		t->first[k] = xmalloc(sizeof *t->first[k] * t->nbucket[k]);
		for (b = 0; b < t->nbucket[k]; b++)
			t->first[k][b] = bisect(t->entry[k], 0, nk, (double)b * ENTRY_BUCKET);
	}
}

/* The sum of row's weights (those allowed when allow is given), in column order. */
double
markov_row_sum(const double *row, const int *allow)
{
	double sum = 0;
	int j;

	for (j = 0; j < MARKOV_MODES; j++)
		if (allow == NULL || allow[j])
			sum += row[j];
	return sum;
}

/* The follow counts and the v_first range tables of every mode. */
static void
tables_counts(struct markov_gen_tables *t)
{
	int k, w, l;
	size_t i;

	for (k = 0; k < MARKOV_MODES; k++) {
		size_t n = t->m->nby[k];
		const struct gen_scan *e = t->scan[k];
		uint32_t *c;
		int levels = n > 0 ? markov_log2_floor(n) + 1 : 1;

		c = t->nfollow[k] = xmalloc(sizeof *c * MARKOV_MODES * (n + 1));
		for (w = 0; w < MARKOV_MODES; w++, c += n + 1) {
			c[0] = 0;
			for (i = 0; i < n; i++)
				c[i + 1] = c[i] + ((e[i].follow >> w) & 1);
		}
		t->fmin[k] = xmalloc(sizeof *t->fmin[k] * (n ? n : 1) * (size_t)levels);
		t->fmax[k] = xmalloc(sizeof *t->fmax[k] * (n ? n : 1) * (size_t)levels);
		for (i = 0; i < n; i++)
			t->fmin[k][i] = t->fmax[k][i] = e[i].v_first;
		for (l = 1; l < levels; l++) {
			size_t h = (size_t)1 << (l - 1);
			const double *pmn = t->fmin[k] + (size_t)(l - 1) * n;
			const double *pmx = t->fmax[k] + (size_t)(l - 1) * n;

			for (i = 0; i + 2 * h <= n; i++) {
				t->fmin[k][(size_t)l * n + i] = fmin(pmn[i], pmn[i + h]);
				t->fmax[k][(size_t)l * n + i] = fmax(pmx[i], pmx[i + h]);
			}
		}
	}
}

/* Builds the tables of m for the tolerance of o. */
static struct markov_gen_tables *
tables_new(const struct markov_model *m, const struct markov_gen_opts *o)
{
	struct markov_gen_tables *t = xcalloc(1, sizeof *t);
	size_t i;
	int k, j;

	t->m = m;
	t->o = *o;
	/* Scaling must not create accelerations the source traces never show. */
	t->step_cap = 0;
	for (i = 0; i < m->nsn; i++)
		if (m->sn[i].max_step > t->step_cap)
			t->step_cap = m->sn[i].max_step;
	if (t->step_cap > m->o.max_accel)
		t->step_cap = m->o.max_accel;
	for (k = 0; k < MARKOV_MODES; k++) {
		t->min_ratio[k] = INFINITY;
		for (i = 0; i < m->nby[k]; i++) {
			const struct markov_snippet *s = &m->sn[m->by_mode[k][i]];

			if (s->v_entry >= m->o.idle_speed && s->max_step / s->v_entry < t->min_ratio[k])
				t->min_ratio[k] = s->max_step / s->v_entry;
		}
	}
	tables_index(t);
	for (k = 0; k < MARKOV_SEGMENTS; k++)
		for (j = 0; j < MARKOV_MODES; j++)
			t->rowsum[k][j] = markov_row_sum(m->tpm[k][j], NULL);
	/* can_follow of every snippet's exit into every mode: the same function of the same
	   arguments as computed per candidate before, so the same answers. */
	for (k = 0; k < MARKOV_MODES; k++)
		for (i = 0; i < m->nby[k]; i++)
			for (j = 1; j <= MARKOV_MODES; j++)
				if (markov_can_follow(t, j, t->ent[k][i].v_exit))
					t->ent[k][i].follow |= 1u << (j - 1);
	for (k = 0; k < MARKOV_MODES; k++)
		for (i = 0; i < m->nby[k]; i++) {
			struct gen_scan *c = &t->scan[k][i];

			c->v_entry = t->ent[k][i].v_entry;
			c->v_first = t->ent[k][i].v_first;
			c->k = (uint32_t)t->ent[k][i].k;
			c->follow = t->ent[k][i].follow;
		}
	tables_counts(t);
	return t;
}

/* Builds and frees are rare (once per model and tolerance): one lock for all models. */
static pthread_mutex_t tables_mu = PTHREAD_MUTEX_INITIALIZER;

/* The tables of m for o's tolerance, built on first use. */
const struct markov_gen_tables *
markov_tables_get(const struct markov_model *m, const struct markov_gen_opts *o)
{
	/* The cache is not part of the model's value: filling it leaves m as it was. */
	struct markov_model *mm = (struct markov_model *)m;
	struct markov_gen_tables *t;

	pthread_mutex_lock(&tables_mu);
	for (t = mm->gen_tables; t != NULL; t = t->next)
		if (memcmp(&t->o.tol, &o->tol, sizeof o->tol) == 0)
			break;
	if (t == NULL) {
		t = tables_new(m, o);
		t->next = mm->gen_tables;
		mm->gen_tables = t;
	}
	pthread_mutex_unlock(&tables_mu);
	return t;
}

void
markov_gen_tables_free(struct markov_model *m)
{
	struct markov_gen_tables *t, *next;
	int k;

	pthread_mutex_lock(&tables_mu);
	for (t = m->gen_tables; t != NULL; t = next) {
		next = t->next;
		for (k = 0; k < MARKOV_MODES; k++) {
			free(t->first[k]);
			free(t->nfollow[k]);
			free(t->fmin[k]);
			free(t->fmax[k]);
		}
		free(t->ent[0]);
		free(t->entry[0]);
		free(t->scan[0]);
		free(t);
	}
	m->gen_tables = NULL;
	pthread_mutex_unlock(&tables_mu);
}

/* First index in mode's list with entry > x (x finite), through the bucket index. */
size_t
markov_upper_entry(const struct markov_gen_tables *t, int mode, double x)
{
	const double *e = t->entry[mode - 1];
	size_t n = t->m->nby[mode - 1], nb = t->nbucket[mode - 1], b, lo, hi, len;
	const size_t *f = t->first[mode - 1];

	if (n == 0 || x < e[0])
		return 0;
	if (x < 0) {
		lo = 0;
		hi = n;
	} else {
		/* b * W <= x < (b + 1) * W, so the answer lies in [first[b], first[b + 1]]. */
		b = entry_bucket(x, nb);
		lo = f[b];
		hi = b + 1 < nb ? f[b + 1] : n;
	}
	/* First e[i] > x, without branches as bisect. */
	if (lo == hi)
		return lo;
	len = hi - lo;
	while (len > 1) {
		size_t half = len / 2;

		lo += (size_t)(e[lo + half - 1] <= x) * half;
		len -= half;
	}
	return lo + (size_t)(e[lo] <= x);
}

