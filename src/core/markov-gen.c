/* The Markov speed-profile generator of thesis Section 6.2.5. */
#include <math.h>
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
};

struct markov_gen {
	const struct markov_model *m;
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
	double min_ratio[MARKOV_MODES];	/* min max_step / v0 of moving snippets */
	double step_cap;	/* largest step a scaled snippet may take, m/s */
	size_t *cand;
	size_t ncand, capcand;
	struct gen_ent *ent[MARKOV_MODES];	/* per mode, entry-sorted (one block) */
	double *entry[MARKOV_MODES];		/* their entry speeds alone, for searching */
	/*
	 * can_follow(mode, exit speed of snippet k) memoised per snippet: bit mode-1
	 * known (bits 16-25) and its value (bits 0-9). Exact: the same function of the
	 * same arguments, computed once per generator instead of once per candidate.
	 */
	uint32_t *follow;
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

/* Builds the generator's packed per-mode snippet lists (one allocation each). */
static void
index_gen(struct markov_gen *g)
{
	const struct markov_model *m = g->m;
	size_t tot = 0, i, n = 0;
	int k;

	for (k = 0; k < MARKOV_MODES; k++)
		tot += m->nby[k];
	g->ent[0] = xmalloc(sizeof *g->ent[0] * (tot ? tot : 1));
	g->entry[0] = xmalloc(sizeof *g->entry[0] * (tot ? tot : 1));
	for (k = 0; k < MARKOV_MODES; k++) {
		g->ent[k] = g->ent[0] + n;
		g->entry[k] = g->entry[0] + n;
		for (i = 0; i < m->nby[k]; i++) {
			const struct markov_snippet *s = &m->sn[m->by_mode[k][i]];
			struct gen_ent *e = &g->ent[k][i];

			e->v_entry = s->v_entry;
			e->v_first = m->v[s->off];
			e->v_exit = s->v_exit;
			e->max_step = s->max_step;
			e->k = m->by_mode[k][i];
			e->from_rest = s->from_rest;
			g->entry[k][i] = s->v_entry;
		}
		n += m->nby[k];
	}
	g->follow = xcalloc(m->nsn ? m->nsn : 1, sizeof *g->follow);
	/* At most every snippet is a candidate: no growth while generating. */
	g->capcand = m->nsn ? m->nsn : 1;
	g->cand = xmalloc(sizeof *g->cand * g->capcand);
}

/* Starts a generator; shares not given are drawn from rng. */
struct markov_gen *
markov_gen_new(const struct markov_model *m, const struct markov_gen_opts *o,
    struct ev_rng *rng)
{
	struct markov_gen *g = xcalloc(1, sizeof *g);
	size_t i;
	int k;

	g->m = m;
	g->o = *o;
	g->rng = rng;
	/* Shares not given are drawn (thesis: "set using a random number generator"). */
	g->city_frac = o->city_frac >= 0 ? o->city_frac : ev_rng_uniform(rng);
	g->calm_frac = o->calm_frac >= 0 ? o->calm_frac : ev_rng_uniform(rng);
	g->st.city_frac = g->city_frac;
	g->st.calm_frac = g->calm_frac;
	/* Scaling must not create accelerations the source traces never show. */
	g->step_cap = 0;
	for (i = 0; i < m->nsn; i++)
		if (m->sn[i].max_step > g->step_cap)
			g->step_cap = m->sn[i].max_step;
	if (g->step_cap > m->o.max_accel)
		g->step_cap = m->o.max_accel;
	for (k = 0; k < MARKOV_MODES; k++) {
		g->min_ratio[k] = INFINITY;
		for (i = 0; i < m->nby[k]; i++) {
			const struct markov_snippet *s = &m->sn[m->by_mode[k][i]];

			if (s->v_entry >= m->o.idle_speed && s->max_step / s->v_entry < g->min_ratio[k])
				g->min_ratio[k] = s->max_step / s->v_entry;
		}
	}
	index_gen(g);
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
	free(g->ent[0]);
	free(g->entry[0]);
	free(g->follow);
	free(g);
}

/* Copies the join and fallback counts. */
void
markov_gen_get_stats(const struct markov_gen *g, struct markov_gen_stats *st)
{
	*st = g->st;
}

/* First index in mode's list (sorted by entry speed) with entry >= x. */
static size_t
lower_entry(const struct markov_gen *g, int mode, double x)
{
	const double *e = g->entry[mode - 1];
	size_t lo = 0, hi = g->m->nby[mode - 1];

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (e[mid] < x)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

/* Whether some snippet of mode can follow exit speed target, as is or scaled. */
static int
can_follow(const struct markov_gen *g, int mode, double target)
{
	const struct markov_model *m = g->m;
	double tol = markov_join_tol(m, &g->o, target);
	size_t i = lower_entry(g, mode, target - tol);

	if (i < m->nby[mode - 1] && g->entry[mode - 1][i] <= target + tol)
		return 1;
	return target >= m->o.idle_speed && g->min_ratio[mode - 1] * target <= g->step_cap;
}

/* can_follow(mode, the unscaled exit speed of e), memoised per snippet. */
static int
follows(struct markov_gen *g, const struct gen_ent *e, int mode)
{
	uint32_t bit = 1u << (mode - 1), *f = &g->follow[e->k];

	if (!(*f & bit << 16))
		*f |= bit << 16 | (can_follow(g, mode, e->v_exit) ? bit : 0);
	return (*f & bit) != 0;
}

/*
 * Snippets of mode whose entry fits target within the tolerance and whose first step
 * stays within the bound; with want > 0, only those from which mode want can follow.
 */
static size_t
find_cands(struct markov_gen *g, int mode, double target, int want)
{
	const struct markov_model *m = g->m;
	const struct gen_ent *e = g->ent[mode - 1];
	double tol = markov_join_tol(m, &g->o, target);
	size_t i, n = m->nby[mode - 1];

	g->ncand = 0;
	for (i = lower_entry(g, mode, target - tol); i < n; i++) {
		if (e[i].v_entry > target + tol)
			break;
		if (fabs(e[i].v_first - g->last) > m->o.max_accel)
			continue;
		if (want > 0 && !follows(g, &e[i], want))
			continue;
		g->cand[g->ncand++] = e[i].k;
	}
	return g->ncand;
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
	if ((!anyk && (k < SCALE_MIN || k > SCALE_MAX)) || k * e->max_step > g->step_cap ||
	    fabs(e->v_first * k - g->last) > m->o.max_accel)
		return 0;
	return want <= 0 || can_follow(g, want, e->v_exit * k);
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
	const struct gen_ent *e = g->ent[mode - 1];
	size_t n = m->nby[mode - 1], hi, lo, j, i;	/* lo: one past the next below */

	if (target < m->o.idle_speed)
		return (size_t)-1;
	hi = lower_entry(g, mode, target);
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
