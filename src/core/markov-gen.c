/* The Markov speed-profile generator of thesis Section 6.2.5. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fminmax.h"
#include "markov-gentab.h"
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
	/* Candidates counted, not listed (find_cands' long windows): pick_cand finds one. */
	int lazy, lazy_mode, lazy_want;
	size_t lazy_lo, lazy_end;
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

/* Starts a generator; shares not given are drawn from rng. */
struct markov_gen *
markov_gen_new(const struct markov_model *m, const struct markov_gen_opts *o,
    struct ev_rng *rng)
{
	struct markov_gen *g = xcalloc(1, sizeof *g);

	g->m = m;
	g->t = markov_tables_get(m, o);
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
 * Windows at least this long are counted from the tables instead of listed (the
 * same count and draws either way; 8 took the fewest instructions of 4 ... 24).
 */
#define CAND_COUNT_MIN 8

/*
 * Snippets of mode whose entry fits target within the tolerance and whose first step
 * stays within the bound; with want > 0, only those from which mode want can follow.
 * Returns how many; pick_cand then draws one. A long window whose first steps all
 * stay within the bound (checked from its v_first range: |v - last| is largest at
 * the smallest or the largest v) is counted from the follow counts, not listed; the
 * count and the candidate each draw names are those of the listing.
 */
static size_t
find_cands(struct markov_gen *g, int mode, double target, int want)
{
	const struct markov_model *m = g->m;
	const struct markov_gen_tables *t = g->t;
	const struct gen_scan *e = t->scan[mode - 1];
	double tol = markov_join_tol(m, &g->o, target), hi = target + tol;
	double last = g->last, amax = m->o.max_accel;
	uint32_t need = want > 0 ? 1u << (want - 1) : 0;
	size_t i, n = m->nby[mode - 1], nc = 0, *cand = g->cand, lo, end;

	g->lazy = 0;
	lo = markov_lower_entry(t, mode, target - tol);
	if (isfinite(hi) && (end = markov_upper_entry(t, mode, hi)) >= lo + CAND_COUNT_MIN) {
		size_t len = end - lo, h;
		int l = markov_log2_floor(len);
		const double *mn = t->fmin[mode - 1] + (size_t)l * n;
		const double *mx = t->fmax[mode - 1] + (size_t)l * n;

		h = (size_t)1 << l;
		if (!(fabs(ev_fmin(mn[lo], mn[end - h]) - last) > amax) &&
		    !(fabs(ev_fmax(mx[lo], mx[end - h]) - last) > amax)) {
			g->lazy = 1;
			g->lazy_mode = mode;
			g->lazy_want = want;
			g->lazy_lo = lo;
			g->lazy_end = end;
			g->ncand = len;
			if (want > 0) {
				const uint32_t *c = t->nfollow[mode - 1] + (size_t)(want - 1) * (n + 1);

				g->ncand = c[end] - c[lo];
			}
			return g->ncand;
		}
	}
	/* Branch-free: every snippet is written, the count moves only for a candidate. */
	for (i = lo; i < n && !(e[i].v_entry > hi); i++) {
		cand[nc] = e[i].k;
		nc += !(fabs(e[i].v_first - last) > amax) & ((e[i].follow & need) == need);
	}
	g->ncand = nc;
	return nc;
}

/* Draws one of the candidates find_cands found (it found some). */
static size_t
pick_cand(struct markov_gen *g)
{
	size_t r = ev_rng_below(g->rng, g->ncand), lo, len, n;
	const struct markov_gen_tables *t = g->t;
	const uint32_t *c;
	uint32_t c0;

	if (!g->lazy)
		return g->cand[r];
	if (g->lazy_want <= 0)
		return t->scan[g->lazy_mode - 1][g->lazy_lo + r].k;
	/*
	 * The (r + 1)-th snippet from lazy_lo on that want can follow: the first j with
	 * c[j + 1] - c[lo] > r, which lies before lazy_end (r < the window's count). A
	 * bisection without branches (the comparisons are unpredictable): the answer
	 * stays in [lo, lo + len], and a false test at lo + half - 1 puts it past it.
	 */
	n = t->m->nby[g->lazy_mode - 1];
	c = t->nfollow[g->lazy_mode - 1] + (size_t)(g->lazy_want - 1) * (n + 1);
	lo = g->lazy_lo;
	len = g->lazy_end - lo;
	c0 = c[lo];
	while (len > 1) {
		size_t half = len / 2;

		lo += (size_t)(c[lo + half] - c0 <= r) * half;
		len -= half;
	}
	lo += (size_t)(c[lo + 1] - c0 <= r);
	return t->scan[g->lazy_mode - 1][lo].k;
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
	return want <= 0 || markov_can_follow(g->t, want, e->v_exit * k);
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
	hi = markov_lower_entry(g->t, mode, target);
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

/* Mode drawn from row (restricted to allow[] when given) whose weights sum to sum. */
static int
draw_row_sum(struct ev_rng *rng, const double *row, const int *allow, double sum)
{
	double u;
	int j, lastj = -1;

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

static int
draw_row(struct ev_rng *rng, const double *row, const int *allow)
{
	return draw_row_sum(rng, row, allow, markov_row_sum(row, allow));
}

/* The next mode after from in segment seg's TPM (its row sums are in the tables). */
static int
draw_tpm(const struct markov_gen *g, int from)
{
	return draw_row_sum(g->rng, g->m->tpm[g->seg][from - 1], NULL,
	    g->t->rowsum[g->seg][from - 1]);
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
		mode = draw_tpm(g, from);
	}
	want = mode > 0 ? draw_tpm(g, mode) : -1;
	if (mode > 0 && find_cands(g, mode, target, want) > 0)
		pick = pick_cand(g);
	else if (mode > 0 && (pick = find_scalable(g, mode, target, want, 0, &scale)) !=
	    (size_t)-1)
		g->st.scaled++;
	else if (mode > 0 && find_cands(g, mode, target, 0) > 0) {
		pick = pick_cand(g);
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
				pick = pick_cand(g);
			else {
				pick = find_scalable(g, mode, target, 0, 0, &scale);
				g->st.scaled++;
			}
		} else {
			g->st.last_resort++;
			if (find_cands(g, MARKOV_IDLE, target, 0) > 0)
				pick = pick_cand(g);
			else if (find_cands(g, MARKOV_CRUISE, target, 0) > 0)
				pick = pick_cand(g);
			else
				pick = find_scalable(g, MARKOV_CRUISE, target, 0, 1, &scale);
			if (pick == (size_t)-1)
				return ev_err_set(err, "no snippet can follow speed %.3g m/s (the model "
				    "has too few cruise and idle snippets)", target);
		}
		mode = m->sn[pick].mode;
		want = draw_tpm(g, mode);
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
	g->next_mode = draw_tpm(g, m->sn[g->cur].mode);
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

/*
 * n samples at a time: what n calls of markov_gen_next return, with the snippet
 * changes done here. The joins' bookkeeping of markov_gen_next_sample (struct
 * markov_sample) is not wanted here, only its pending_join flag cleared. Within a
 * run of one snippet, seg_elapsed grows by the run's length at once: it counts
 * whole seconds from 0, so that is the same sum as adding 1 per sample. mode and
 * segment may be NULL (a caller that does not record them).
 */
int
markov_gen_fill(struct markov_gen *g, double *v, int *mode, int *segment, int n,
    struct ev_err *err)
{
	const struct markov_model *m = g->m;
	int i = 0;

	if (!g->started && n > 0) {
		int md, sg;

		if (markov_gen_next(g, &v[0], &md, &sg, err) != 0)
			return 0;
		if (mode)
			mode[0] = md;
		if (segment)
			segment[0] = sg;
		i = 1;
	}
	while (i < n) {
		const struct markov_snippet *s = &m->sn[g->cur];
		const double *sv;
		double sc;
		int md, sg, end, j;

		if (g->pos >= s->len) {
			if (next_snippet(g, err) != 0)
				return i;
			s = &m->sn[g->cur];
			g->pending_join = 0;	/* markov_gen_next_sample reports it at pos 0 */
			/* Its first sample even if the snippet were empty, as next_sample does. */
			v[i] = m->v[s->off] * g->scale;
			if (mode)
				mode[i] = s->mode;
			if (segment)
				segment[i] = g->seg;
			g->pos = 1;
			g->last = v[i];
			g->seg_elapsed += 1;
			i++;
			continue;
		}
		/* The rest of the current snippet, or what fits. */
		sv = m->v + s->off + g->pos;
		sc = g->scale;
		md = s->mode;
		sg = g->seg;
		end = n - i < s->len - g->pos ? n - i : s->len - g->pos;
		for (j = 0; j < end; j++)
			v[i + j] = sv[j] * sc;
		if (mode)
			for (j = 0; j < end; j++)
				mode[i + j] = md;
		if (segment)
			for (j = 0; j < end; j++)
				segment[i + j] = sg;
		g->pos += end;
		g->seg_elapsed += end;
		i += end;
		g->last = v[i - 1];
	}
	return n;
}
