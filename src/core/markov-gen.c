/* The Markov speed-profile generator of thesis Section 6.2.5. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "markov-internal.h"
#include "xalloc.h"

void
markov_gen_opts_default(struct markov_gen_opts *o)
{
	struct ev_params p;

	params_init(&p);
	markov_conf_init(NULL, o, &p);
	params_free(&p);
}

/* The largest allowed gap between an exit and the next entry speed, m/s. */
double
markov_join_tol(const struct markov_model *m, const struct markov_gen_opts *o, double v)
{
	/* The absolute floor lets speeds near rest join (a decel ending at 0.2 m/s, idle). */
	return o->tol * fabs(v) + m->o.idle_speed;
}

/*
 * ---- The generator (Sec. 6.2.5) ----
 *
 * Step 3 of the thesis draws the next mode from the current TPM row and a snippet of
 * that mode whose entry speed is within the tolerance of the previous snippet's exit
 * speed. A snippet's exit speed also limits which modes can follow it, so choosing
 * blindly would make the realised transition frequencies drift from the TPM (a
 * mode-1 snippet leaving at 40 km/h cannot be followed by idle). The generator
 * therefore draws one mode ahead: when it picks a snippet of mode j it has already
 * drawn the mode k that will follow, and prefers snippets of mode j from whose exit
 * some mode-k snippet can continue. The chain of drawn modes is exactly the Markov
 * chain of the TPM; the constraint only picks among snippets.
 */
/*
 * One snippet in its mode's list (sorted by entry speed as by_mode), packed so the
 * per-join scans read one contiguous array instead of chasing snippet indices.
 */
struct gen_ent {
	double v_entry, v_first, v_exit, max_step;
	size_t k;		/* index into markov_model.sn */
	int from_rest;
	unsigned follow;	/* bit mode-1: can_follow(mode, v_exit) */
};

/* Width of the entry-speed index's buckets, m/s. */
#define ENTRY_BUCKET 0.25
#define ENTRY_BUCKETS_MAX 4096

/*
 * What every generator on one model with one join tolerance looks up: built once
 * (the first markov_gen_new needing it) and then only read, by any thread. Before,
 * each generator (one per discharge) rebuilt the lists and memoised can_follow
 * afresh, which was most of its cost.
 */
struct markov_gen_tables {
	const struct markov_model *m;
	struct markov_gen_opts o;	/* only o.tol matters here */
	struct markov_gen_tables *next;	/* the model's tables for other tolerances */
	double min_ratio[MARKOV_MODES];	/* min max_step / v0 of moving snippets */
	double step_cap;	/* largest step a scaled snippet may take, m/s */
	struct gen_ent *ent[MARKOV_MODES];	/* per mode, entry-sorted (one block) */
	double *entry[MARKOV_MODES];		/* their entry speeds alone, for searching */
	/*
	 * The entry-speed index: first[mode-1][b] is the first position with entry >=
	 * b * ENTRY_BUCKET, so a lower bound is a bisection of one bucket, not the list.
	 */
	size_t *first[MARKOV_MODES];
	size_t nbucket[MARKOV_MODES];
};

struct markov_gen {
	const struct markov_model *m;
	const struct markov_gen_tables *t;
	struct markov_gen_opts o;
	struct ev_rng *rng;
	double city_frac, calm_frac;
	int seg;
	double seg_elapsed;
	int started;
	size_t cur;		/* current snippet */
	int pos;		/* next point of it */
	double scale;
	int next_mode;		/* the mode drawn to follow the current snippet */
	double last;		/* last emitted speed */
	int pending_join;
	double pending_expected, pending_entry;
	int pending_from;
	struct markov_gen_stats st;
	size_t *cand;
	size_t ncand, capcand;
};

static int
is_aggr(int mode)
{
	return mode == AGGR_DECEL || mode == AGGR_ACCEL;
}

static void
new_segment(struct markov_gen *g)
{
	int city = ev_rng_uniform(g->rng) < g->city_frac;
	int calm = ev_rng_uniform(g->rng) < g->calm_frac;

	g->seg = (city ? 0 : 2) + (calm ? 1 : 0);
	g->seg_elapsed = 0;
}

/* First index in e[lo, hi) (sorted) with e[i] >= x, else hi. */
static size_t
bisect(const double *e, size_t lo, size_t hi, double x)
{
	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (e[mid] < x)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

/*
 * First index in mode's list (sorted by entry speed) with entry >= x: the same
 * index as a bisection of the whole list, found within x's bucket. Bucket b holds
 * the positions [first[b], first[b + 1]), those with b * W <= entry < (b + 1) * W.
 */
static size_t
lower_entry(const struct markov_gen_tables *t, int mode, double x)
{
	const double *e = t->entry[mode - 1];
	size_t n = t->m->nby[mode - 1], nb = t->nbucket[mode - 1], b;
	const size_t *f = t->first[mode - 1];

	if (n == 0 || !(x > e[0]))	/* also NaN, as the bisection: e[mid] < NaN fails */
		return 0;
	if (!(x > 0))	/* below the index (no speed is negative, but be exact) */
		return bisect(e, 0, n, x);
	b = x / ENTRY_BUCKET < (double)nb ? (size_t)(x / ENTRY_BUCKET) : nb - 1;
	/* Rounding of the quotient: make b * W <= x <= (b + 1) * W exactly. */
	while (b > 0 && (double)b * ENTRY_BUCKET > x)
		b--;
	while (b + 1 < nb && (double)(b + 1) * ENTRY_BUCKET < x)
		b++;
	return bisect(e, f[b], b + 1 < nb ? f[b + 1] : n, x);
}

/* Whether some snippet of mode can follow exit speed target, as is or scaled. */
static int
can_follow(const struct markov_gen_tables *t, int mode, double target)
{
	const struct markov_model *m = t->m;
	double tol = markov_join_tol(m, &t->o, target);
	size_t i = lower_entry(t, mode, target - tol);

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
	for (k = 0; k < MARKOV_MODES; k++) {
		size_t nk = m->nby[k];

		t->ent[k] = t->ent[0] + n;
		t->entry[k] = t->entry[0] + n;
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
	/* can_follow of every snippet's exit into every mode: the same function of the same
	   arguments as computed per candidate before, so the same answers. */
	for (k = 0; k < MARKOV_MODES; k++)
		for (i = 0; i < m->nby[k]; i++)
			for (j = 1; j <= MARKOV_MODES; j++)
				if (can_follow(t, j, t->ent[k][i].v_exit))
					t->ent[k][i].follow |= 1u << (j - 1);
	return t;
}

/* Builds and frees are rare (once per model and tolerance): one lock for all models. */
static pthread_mutex_t tables_mu = PTHREAD_MUTEX_INITIALIZER;

/* The tables of m for o's tolerance, built on first use. */
static const struct markov_gen_tables *
tables_get(const struct markov_model *m, const struct markov_gen_opts *o)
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
		for (k = 0; k < MARKOV_MODES; k++)
			free(t->first[k]);
		free(t->ent[0]);
		free(t->entry[0]);
		free(t);
	}
	m->gen_tables = NULL;
	pthread_mutex_unlock(&tables_mu);
}

/* Starts a generator; shares not given are drawn from rng. */
struct markov_gen *
markov_gen_new(const struct markov_model *m, const struct markov_gen_opts *o,
    struct ev_rng *rng)
{
	struct markov_gen *g = xcalloc(1, sizeof *g);

	g->m = m;
	g->t = tables_get(m, o);
	g->o = *o;
	g->rng = rng;
	/* Shares not given are drawn (thesis: "set using a random number generator"). */
	g->city_frac = o->city_frac >= 0 ? o->city_frac : ev_rng_uniform(rng);
	g->calm_frac = o->calm_frac >= 0 ? o->calm_frac : ev_rng_uniform(rng);
	g->st.city_frac = g->city_frac;
	g->st.calm_frac = g->calm_frac;
	/* At most every snippet is a candidate: no growth while generating. */
	g->capcand = m->nsn ? m->nsn : 1;
	g->cand = xmalloc(sizeof *g->cand * g->capcand);
	new_segment(g);
	return g;
}

/* Frees a generator. */
void
markov_gen_free(struct markov_gen *g)
{
	if (g == NULL)
		return;
	free(g->cand);
	free(g);
}

/* Copies the join and fallback counts. */
void
markov_gen_get_stats(const struct markov_gen *g, struct markov_gen_stats *st)
{
	*st = g->st;
}

/*
 * Snippets of mode whose entry fits target within the tolerance and whose first step
 * stays within the bound; with want > 0, only those from which mode want can follow.
 */
static size_t
find_cands(struct markov_gen *g, int mode, double target, int want)
{
	const struct markov_model *m = g->m;
	const struct gen_ent *e = g->t->ent[mode - 1];
	double tol = markov_join_tol(m, &g->o, target), hi = target + tol;
	double last = g->last, amax = m->o.max_accel;
	unsigned bit = want > 0 ? 1u << (want - 1) : 0;
	size_t i, n = m->nby[mode - 1], nc = 0;

	for (i = lower_entry(g->t, mode, target - tol); i < n && !(e[i].v_entry > hi); i++) {
		if (fabs(e[i].v_first - last) > amax)
			continue;
		if (bit && !(e[i].follow & bit))
			continue;
		g->cand[nc++] = e[i].k;
	}
	g->ncand = nc;
	return nc;
}

/*
 * The moving snippet of mode nearest to target that, scaled (by a factor within
 * [SCALE_MIN, SCALE_MAX]) to enter exactly at target, takes no step larger than the
 * largest of the source traces (nor markov.max_accel) (and with want > 0, from whose scaled
 * exit mode want can follow); SIZE_MAX if none. Scaling all speeds
 * by one factor keeps every fractional change of eq. 6.1, so the snippet keeps its
 * Table 6.1 mode.
 */
/* Scale factors a fallback may apply (beyond them a snippet is no longer itself). */
#define SCALE_MIN 0.1
#define SCALE_MAX 10.0

/* Whether snippet e, scaled to enter at target, qualifies for find_scalable. */
static int
scalable(const struct markov_gen *g, const struct gen_ent *e, double target, int want,
    int anyk)
{
	const struct markov_model *m = g->m;
	double k;

	if (e->v_entry < m->o.idle_speed || e->from_rest)
		return 0;
	k = target / e->v_entry;
	if ((!anyk && (k < SCALE_MIN || k > SCALE_MAX)) || k * e->max_step > g->t->step_cap ||
	    fabs(e->v_first * k - g->last) > m->o.max_accel)
		return 0;
	return want <= 0 || can_follow(g->t, want, e->v_exit * k);
}

/*
 * The search walks outwards from target in the entry-sorted list, nearest first, so
 * it usually stops at the first snippet it tries. It returns what a scan of the whole
 * list keeping the first strict minimum of |v_entry - target| returns: distances are
 * visited in non-decreasing order (rounded subtraction is monotonic), and among equal
 * distances in list order (a run below target before those above it).
 */
static size_t
find_scalable(const struct markov_gen *g, int mode, double target, int want,
    int anyk, double *scale)
{
	const struct markov_model *m = g->m;
	const struct gen_ent *e = g->t->ent[mode - 1];
	size_t n = m->nby[mode - 1], hi, lo, j, i;	/* lo: one past the next below */

	if (target < m->o.idle_speed)
		return (size_t)-1;
	hi = lower_entry(g->t, mode, target);
	lo = hi;
	while (lo > 0 || hi < n) {
		double dl = lo > 0 ? fabs(e[lo - 1].v_entry - target) : INFINITY;
		double dh = hi < n ? fabs(e[hi].v_entry - target) : INFINITY;

		if (dl <= dh) {
			/* Below target: entries only fall, so no lower snippet qualifies either. */
			if (e[lo - 1].v_entry < m->o.idle_speed ||
			    (!anyk && target / e[lo - 1].v_entry > SCALE_MAX)) {
				lo = 0;
				continue;
			}
			for (j = lo - 1; j > 0 && fabs(e[j - 1].v_entry - target) == dl; j--)
				;
			for (i = j; i < lo; i++)
				if (scalable(g, &e[i], target, want, anyk)) {
					*scale = target / e[i].v_entry;
					return e[i].k;
				}
			lo = j;
		} else {
			/* Above target: the factor only falls. */
			if (!anyk && target / e[hi].v_entry < SCALE_MIN) {
				hi = n;
				continue;
			}
			if (scalable(g, &e[hi], target, want, anyk)) {
				*scale = target / e[hi].v_entry;
				return e[hi].k;
			}
			hi++;
		}
	}
	return (size_t)-1;
}

static int
draw_row(struct ev_rng *rng, const double *row, const int *allow)
{
	double sum = 0, u;
	int j, lastj = -1;

	for (j = 0; j < MARKOV_MODES; j++)
		if (allow == NULL || allow[j])
			sum += row[j];
	if (sum <= 0)
		return -1;
	u = ev_rng_uniform(rng) * sum;
	for (j = 0; j < MARKOV_MODES; j++) {
		if (!(allow == NULL || allow[j]) || row[j] <= 0)
			continue;
		lastj = j;
		u -= row[j];
		if (u < 0)
			return j + 1;
	}
	return lastj + 1;	/* rounding left u >= 0: the last allowed mode */
}

/*
 * Chooses the snippet after the current one, of the pre-drawn mode j, preferring (a)
 * a snippet entering within the tolerance from whose exit the mode k drawn to follow
 * it can continue, then (b) the nearest such snippet scaled to enter exactly at the
 * current speed. Fallbacks ("unplanned": mode k may then need a fallback itself):
 * (1) a fitting, else a scaled, mode-j snippet regardless of k; (2) a redraw from the same TPM row restricted to the modes that can continue by
 * a fitting or a scaled snippet; (3) last resort: an idle snippet near rest, else a
 * cruise snippet, fitting or scaled by any factor. Every join thus stays within the tolerance.
 */
static int
next_snippet(struct markov_gen *g, struct ev_err *err)
{
	const struct markov_model *m = g->m;
	const struct markov_snippet *prev = &m->sn[g->cur];
	double target = prev->v_exit * g->scale, scale = 1;
	int from = prev->mode, mode = g->next_mode, want, allow[MARKOV_MODES], j, any = 0;
	size_t pick = (size_t)-1;

	if (g->seg_elapsed >= g->o.segment_s) {
		/* A new segment: the next mode comes from its own matrix. */
		new_segment(g);
		mode = draw_row(g->rng, m->tpm[g->seg][from - 1], NULL);
	}
	want = mode > 0 ? draw_row(g->rng, m->tpm[g->seg][mode - 1], NULL) : -1;
	if (mode > 0 && find_cands(g, mode, target, want) > 0)
		pick = g->cand[ev_rng_below(g->rng, g->ncand)];
	else if (mode > 0 && (pick = find_scalable(g, mode, target, want, 0, &scale)) !=
	    (size_t)-1)
		g->st.scaled++;
	else if (mode > 0 && find_cands(g, mode, target, 0) > 0) {
		pick = g->cand[ev_rng_below(g->rng, g->ncand)];
		g->st.unplanned++;
	} else if (mode > 0 && (pick = find_scalable(g, mode, target, 0, 0, &scale)) !=
	    (size_t)-1) {
		g->st.scaled++;
		g->st.unplanned++;
	}
	else {
		const double *row = m->tpm[g->seg][from - 1];

		for (j = 0; j < MARKOV_MODES; j++) {
			double sc;

			allow[j] = row[j] > 0 && (find_cands(g, j + 1, target, 0) > 0 ||
			    find_scalable(g, j + 1, target, 0, 0, &sc) != (size_t)-1);
			any |= allow[j];
		}
		if (any) {
			mode = draw_row(g->rng, row, allow);
			g->st.redrawn++;
			if (find_cands(g, mode, target, 0) > 0)
				pick = g->cand[ev_rng_below(g->rng, g->ncand)];
			else {
				pick = find_scalable(g, mode, target, 0, 0, &scale);
				g->st.scaled++;
			}
		} else {
			g->st.last_resort++;
			if (find_cands(g, MARKOV_IDLE, target, 0) > 0)
				pick = g->cand[ev_rng_below(g->rng, g->ncand)];
			else if (find_cands(g, MARKOV_CRUISE, target, 0) > 0)
				pick = g->cand[ev_rng_below(g->rng, g->ncand)];
			else
				pick = find_scalable(g, MARKOV_CRUISE, target, 0, 1, &scale);
			if (pick == (size_t)-1)
				return ev_err_set(err, "no snippet can follow speed %.3g m/s (the model "
				    "has too few cruise and idle snippets)", target);
		}
		mode = m->sn[pick].mode;
		want = draw_row(g->rng, m->tpm[g->seg][mode - 1], NULL);
	}
	g->cur = pick;
	g->pos = 0;
	g->scale = scale;
	g->next_mode = want;
	g->pending_join = 1;
	g->pending_expected = target;
	g->pending_entry = m->sn[pick].v_entry * scale;
	g->pending_from = from;
	g->st.joins++;
	return 0;
}

static int
first_snippet(struct markov_gen *g, struct ev_err *err)
{
	const struct markov_model *m = g->m;
	int calm = g->seg & 1, j;
	size_t i, k;

	/* Step 2: an accelerating snippet (modes 6-9) from rest, chosen at random. */
	g->ncand = 0;
	for (j = 6; j <= 9; j++) {
		if (calm && is_aggr(j))
			continue;
		for (i = 0; i < m->nby[j - 1]; i++) {
			k = m->by_mode[j - 1][i];
			if (m->sn[k].from_rest && m->sn[k].mean_v > 0 &&
			    m->v[m->sn[k].off] <= m->o.max_accel) {
				g->cand = xgrow(g->cand, &g->capcand, g->ncand + 1, sizeof *g->cand);
				g->cand[g->ncand++] = k;
			}
		}
	}
	if (g->ncand == 0)
		return ev_err_set(err, "the model has no accelerating snippet that starts from rest");
	g->cur = g->cand[ev_rng_below(g->rng, g->ncand)];
	g->pos = 0;
	g->scale = 1;
	g->next_mode = draw_row(g->rng, m->tpm[g->seg][m->sn[g->cur].mode - 1], NULL);
	return 0;
}

/* Emits the next 1 Hz sample with its join bookkeeping. */
int
markov_gen_next_sample(struct markov_gen *g, struct markov_sample *smp, struct ev_err *err)
{
	const struct markov_snippet *s;

	memset(smp, 0, sizeof *smp);
	smp->scale = 1;
	if (!g->started) {
		/* The profile starts at rest: one idle sample, then a from-rest snippet. */
		if (first_snippet(g, err) != 0)
			return -1;
		g->started = 1;
		g->last = 0;
		g->seg_elapsed += 1;
		smp->v = 0;
		smp->mode = MARKOV_IDLE;
		smp->segment = g->seg;
		return 0;
	}
	if (g->pos >= g->m->sn[g->cur].len && next_snippet(g, err) != 0)
		return -1;
	s = &g->m->sn[g->cur];
	smp->v = g->m->v[s->off + (size_t)g->pos] * g->scale;
	smp->mode = s->mode;
	smp->segment = g->seg;
	smp->scale = g->scale;
	if (g->pending_join && g->pos == 0) {
		smp->join = 1;
		smp->v_expected = g->pending_expected;
		smp->v_entry = g->pending_entry;
		smp->from = g->pending_from;
		g->pending_join = 0;
	}
	g->pos++;
	g->last = smp->v;
	g->seg_elapsed += 1;
	return 0;
}

/* Emits the next 1 Hz sample (the fixed interface). */
int
markov_gen_next(struct markov_gen *g, double *v, int *mode, int *segment, struct ev_err *err)
{
	struct markov_sample smp;

	/* Inside a snippet: what markov_gen_next_sample does, without the bookkeeping. */
	if (g->started && g->pos > 0 && g->pos < g->m->sn[g->cur].len) {
		const struct markov_snippet *s = &g->m->sn[g->cur];

		*v = g->m->v[s->off + (size_t)g->pos] * g->scale;
		*mode = s->mode;
		*segment = g->seg;
		g->pos++;
		g->last = *v;
		g->seg_elapsed += 1;
		return 0;
	}

	if (markov_gen_next_sample(g, &smp, err) != 0)
		return -1;
	*v = smp.v;
	*mode = smp.mode;
	*segment = smp.segment;
	return 0;
}
