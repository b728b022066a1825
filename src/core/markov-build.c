/* Building the Markov model of thesis Section 6.2 from 1 Hz driving traces. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kmeans.h"
#include "markov-internal.h"
#include "xalloc.h"

/* Thesis Figure 6.7, rows 1..10 as printed (rounded to 3 decimals). */
const double markov_thesis_tpm[MARKOV_MODES][MARKOV_MODES] = {
	{ 0.092, 0.000, 0.007, 0.000, 0.015, 0.332, 0.006, 0.176, 0.114, 0.257 },
	{ 0.010, 0.074, 0.073, 0.049, 0.254, 0.004, 0.479, 0.002, 0.057, 0.000 },
	{ 0.027, 0.000, 0.026, 0.000, 0.002, 0.137, 0.006, 0.220, 0.303, 0.278 },
	{ 0.020, 0.000, 0.002, 0.024, 0.000, 0.053, 0.005, 0.342, 0.325, 0.229 },
	{ 0.020, 0.265, 0.182, 0.210, 0.092, 0.002, 0.229, 0.000, 0.001, 0.000 },
	{ 0.616, 0.007, 0.135, 0.006, 0.020, 0.129, 0.040, 0.012, 0.035, 0.000 },
	{ 0.008, 0.220, 0.175, 0.131, 0.359, 0.000, 0.108, 0.000, 0.001, 0.000 },
	{ 0.088, 0.111, 0.323, 0.161, 0.137, 0.034, 0.111, 0.025, 0.010, 0.000 },
	{ 0.016, 0.120, 0.245, 0.167, 0.252, 0.001, 0.172, 0.000, 0.027, 0.000 },
	{ 0.000, 0.000, 0.000, 0.000, 0.000, 0.148, 0.000, 0.330, 0.191, 0.330 },
};


void
markov_conf_init(struct markov_build_opts *bo, struct markov_gen_opts *go,
    const struct ev_params *p)
{
	if (bo != NULL) {
		bo->idle_speed = par(p, P_MARKOV_IDLE_SPEED);
		bo->highway_speed = par(p, P_MARKOV_HIGHWAY_SPEED);
		bo->max_accel = par(p, P_MARKOV_MAX_ACCEL);
		bo->min_snippet = (int)par(p, P_MARKOV_MIN_SNIPPET);
		bo->restarts = (int)par(p, P_MARKOV_RESTARTS);
	}
	if (go != NULL) {
		go->city_frac = -1;
		go->calm_frac = -1;
		go->tol = par(p, P_MARKOV_TOL);
		go->segment_s = par(p, P_MARKOV_SEGMENT);
	}
}

void
markov_build_opts_default(struct markov_build_opts *o)
{
	struct ev_params p;

	params_init(&p);
	markov_conf_init(o, NULL, &p);
	params_free(&p);
}

/* Labels each step by its fractional speed change (eq. 6.1, Table 6.1). */
void
markov_classify(const double *v, size_t n, double idle_speed, int *raw)
{
	size_t i;

	for (i = 0; i + 1 < n; i++) {
		double d;

		if (v[i] < idle_speed) {
			raw[i] = MARKOV_RAW_IDLE;
			continue;
		}
		d = (v[i + 1] - v[i]) / v[i];	/* eq. 6.1 */
		if (d <= -0.01)
			raw[i] = MARKOV_RAW_DECEL;
		else if (d >= 0.01)
			raw[i] = MARKOV_RAW_ACCEL;
		else
			raw[i] = MARKOV_RAW_CRUISE;
	}
}

/* Accumulates speed and acceleration histograms, idle time and micro-trips. */
void
markov_stats_add(struct markov_stats *st, const double *v, size_t n, double idle_speed)
{
	size_t i, start = 0;
	int moving = 0, seen_rest = 0;

	for (i = 0; i < n; i++) {
		int b = (int)floor(v[i] * 3.6 / MARKOV_VBIN_KMH);

		st->samples++;
		st->vhist[b < 0 ? 0 : b >= MARKOV_VBINS ? MARKOV_VBINS - 1 : b]++;
		if (i + 1 < n) {
			int k = (int)floor((v[i + 1] - v[i] - MARKOV_AMIN) / MARKOV_ABIN);

			st->ahist[k < 0 ? 0 : k >= MARKOV_ABINS ? MARKOV_ABINS - 1 : k]++;
		}
		if (v[i] < idle_speed) {
			st->idle++;
			if (moving && seen_rest) {
				/* A complete micro-trip: from rest to rest. */
				size_t k;

				st->microtrips++;
				st->microtrip_s += (double)(i - start);
				for (k = start; k < i; k++)
					st->microtrip_m += v[k];
			}
			moving = 0;
			seen_rest = 1;
		} else if (!moving) {
			moving = 1;
			start = i;
		}
	}
}

/* Frees a model (NULL is fine). */
void
markov_model_free(struct markov_model *m)
{
	int i;

	if (m == NULL)
		return;
	markov_gen_tables_free(m);
	free(m->v);
	free(m->sn);
	for (i = 0; i < MARKOV_MODES; i++)
		free(m->by_mode[i]);
	free(m);
}

/* ---- building ---- */

/* A snippet's index with its sort key, so the comparison needs no outside state. */
struct entry_key {
	double v_entry;
	size_t k;
};

static int
by_entry(const void *a, const void *b)
{
	const struct entry_key *x = a, *y = b;

	if (x->v_entry != y->v_entry)
		return x->v_entry < y->v_entry ? -1 : 1;
	return x->k < y->k ? -1 : x->k > y->k;
}

/* Sorts the n snippet indices in list by entry speed, ties by index. */
static void
sort_by_entry(const struct markov_model *m, size_t *list, size_t n)
{
	struct entry_key *key = xmalloc(n * sizeof *key);
	size_t i;

	for (i = 0; i < n; i++) {
		key[i].v_entry = m->sn[list[i]].v_entry;
		key[i].k = list[i];
	}
	qsort(key, n, sizeof *key, by_entry);
	for (i = 0; i < n; i++)
		list[i] = key[i].k;
	free(key);
}

/* Snippet lists per mode, sorted by entry speed (ties by index: deterministic). */
void
markov_index_modes(struct markov_model *m)
{
	size_t i, cap[MARKOV_MODES] = { 0 };
	int k;

	markov_gen_tables_free(m);
	for (k = 0; k < MARKOV_MODES; k++) {
		free(m->by_mode[k]);
		m->by_mode[k] = NULL;
		m->nby[k] = 0;
	}
	for (i = 0; i < m->nsn; i++) {
		k = m->sn[i].mode - 1;
		m->by_mode[k] = xgrow(m->by_mode[k], &cap[k], m->nby[k] + 1, sizeof(size_t));
		m->by_mode[k][m->nby[k]++] = i;
	}
	for (k = 0; k < MARKOV_MODES; k++)
		if (m->nby[k] > 1)
			sort_by_entry(m, m->by_mode[k], m->nby[k]);
}

/* Row normalisation of eq. 6.2; rows without observations get the class marginal. */
static void
make_tpms(struct markov_model *m)
{
	int cls, calm, i, j;

	for (cls = 0; cls < 2; cls++)
		for (calm = 0; calm < 2; calm++) {
			int seg = cls * 2 + calm;
			double marg[MARKOV_MODES] = { 0 }, msum = 0;

			for (i = 0; i < MARKOV_MODES; i++)
				for (j = 0; j < MARKOV_MODES; j++) {
					double c = m->count[cls][i][j];

					if (calm && (j == AGGR_DECEL - 1 || j == AGGR_ACCEL - 1))
						c = 0;
					marg[j] += c;
				}
			for (j = 0; j < MARKOV_MODES; j++)
				msum += marg[j];
			if (msum == 0) {
				/* No transitions in this class at all: modes with snippets, evenly. */
				for (j = 0; j < MARKOV_MODES; j++) {
					marg[j] = m->nby[j] > 0 && !(calm && (j == AGGR_DECEL - 1 ||
					    j == AGGR_ACCEL - 1)) ? 1 : 0;
					msum += marg[j];
				}
			}
			for (i = 0; i < MARKOV_MODES; i++) {
				double row[MARKOV_MODES], sum = 0;

				for (j = 0; j < MARKOV_MODES; j++) {
					row[j] = m->count[cls][i][j];
					if (calm && (j == AGGR_DECEL - 1 || j == AGGR_ACCEL - 1))
						row[j] = 0;
					sum += row[j];
				}
				m->observed[seg][i] = sum > 0;
				if (sum == 0) {
					memcpy(row, marg, sizeof row);
					sum = msum;
				}
				for (j = 0; j < MARKOV_MODES; j++)
					m->tpm[seg][i][j] = sum > 0 ? row[j] / sum : 0;
			}
		}
}

struct raw_snip {
	size_t off;	/* into the piece */
	int len, raw, cls, from_rest;
	size_t piece;
};

/* Builds snippets, modes and the four TPMs from 1 Hz trace pieces. */
struct markov_model *
markov_build(const struct markov_trace *tr, size_t ntr, const struct markov_build_opts *o,
    struct ev_rng *rng, struct ev_err *err)
{
	struct markov_model *m;
	struct raw_snip *rs = NULL;
	size_t nrs = 0, caprs = 0, p, i, k, total = 0, nfeat[2] = { 0, 0 };
	double *feat[2];
	int *lab[2], *raw, g;

	if (ntr == 0)
		return ev_err_set(err, "no speed traces to build from"), NULL;
	m = xcalloc(1, sizeof *m);
	m->o = *o;
	for (p = 0; p < ntr; p++)
		total += tr[p].n;
	raw = xmalloc((total + 1) * sizeof *raw);
	for (p = 0; p < ntr; p++) {
		const double *v = tr[p].v;
		size_t n = tr[p].n, a, b, first_rs = nrs;
		int cls;

		markov_stats_add(&m->src, v, n, o->idle_speed);
		if (n < 2)
			continue;
		m->ntraces++;
		markov_classify(v, n, o->idle_speed, raw);
		/* Snippets: runs of one label over points 0..n-2. */
		for (a = 0; a + 1 < n; a = b) {
			for (b = a + 1; b + 1 < n && raw[b] == raw[a]; b++)
				;
			rs = xgrow(rs, &caprs, nrs + 1, sizeof *rs);
			rs[nrs].off = a;
			rs[nrs].len = (int)(b - a);
			rs[nrs].raw = raw[a];
			rs[nrs].piece = p;
			rs[nrs].cls = -1;
			rs[nrs].from_rest = a > 0 && raw[a - 1] == MARKOV_RAW_IDLE;
			nrs++;
		}
		/* Micro-trips: runs of moving snippets; highway if the maximum speed is reached. */
		for (a = first_rs; a < nrs; a = b) {
			double vmax = 0;

			if (rs[a].raw == MARKOV_RAW_IDLE) {
				b = a + 1;
				continue;
			}
			for (b = a; b < nrs && rs[b].raw != MARKOV_RAW_IDLE; b++)
				for (k = rs[b].off; k <= rs[b].off + (size_t)rs[b].len; k++)
					if (v[k] > vmax)
						vmax = v[k];
			cls = vmax >= o->highway_speed;
			for (k = a; k < b; k++)
				rs[k].cls = cls;
		}
		/* Idle snippets belong to the micro-trip they lead into (else the one before). */
		for (a = nrs; a-- > first_rs;)
			if (rs[a].cls < 0 && a + 1 < nrs && rs[a + 1].cls >= 0)
				rs[a].cls = rs[a + 1].cls;
		for (a = first_rs; a < nrs; a++)
			if (rs[a].cls < 0)
				rs[a].cls = a > first_rs ? rs[a - 1].cls : 0;
		for (a = first_rs; a < nrs; a++)
			if (rs[a].cls < 0)
				rs[a].cls = 0;
	}
	free(raw);
	/*
	 * Keep snippets of at least min_snippet points. The points of dropped snippets
	 * stay attached to the kept snippet before them as its tail: they are never a mode
	 * of their own (not clustered, not counted, never chosen alone), but the speed
	 * trace stays continuous, so a snippet's exit speed is exactly the start of the
	 * snippet that followed it and every observed transition can be reproduced.
	 */
	for (i = 0; i < nrs; i++) {
		const double *v = tr[rs[i].piece].v;
		struct markov_snippet *s;
		double sum = 0, mx = 0;
		size_t t;
		int j, len;

		if (rs[i].len < o->min_snippet) {
			m->dropped++;
			continue;
		}
		len = rs[i].len;
		for (t = i + 1; t < nrs && rs[t].piece == rs[i].piece &&
		    rs[t].len < o->min_snippet; t++)
			len += rs[t].len;
		m->sn = xgrow(m->sn, &m->capsn, m->nsn + 1, sizeof *m->sn);
		s = &m->sn[m->nsn++];
		m->v = xgrow(m->v, &m->capv, m->nv + (size_t)len, sizeof *m->v);
		s->off = m->nv;
		s->len = len;
		s->core = rs[i].len;
		s->cls = rs[i].cls;
		s->from_rest = rs[i].from_rest;
		for (j = 0; j < len; j++) {
			double x = v[rs[i].off + (size_t)j], nx = v[rs[i].off + (size_t)j + 1];

			m->v[m->nv++] = x;
			if (j < s->core)
				sum += x;
			if (fabs(nx - x) > mx)
				mx = fabs(nx - x);
		}
		s->v_exit = v[rs[i].off + (size_t)len];
		s->v_entry = v[rs[i].off];
		/* Rest to rest: a from-rest snippet may follow any snippet ending at rest. */
		if (v[rs[i].off + (size_t)len - 1] < o->idle_speed)
			s->v_exit = v[rs[i].off + (size_t)len - 1];
		if (s->from_rest)
			s->v_entry = v[rs[i].off - 1];
		/* Mean speed and acceleration of the Table 6.1 run itself (Fig. 6.3b). */
		s->mean_v = sum / s->core;
		s->mean_a = (v[rs[i].off + (size_t)s->core] - v[rs[i].off]) / s->core;
		s->max_step = mx;
		s->mode = rs[i].raw;	/* the Table 6.1 label until clustered */
		/* Compacting in place: index m->nsn - 1 <= i, already read. */
		rs[m->nsn - 1].piece = rs[i].piece;
	}
	if (m->nsn == 0) {
		free(rs);
		markov_model_free(m);
		return ev_err_set(err, "the traces hold no snippet of %d or more points",
		    o->min_snippet), NULL;
	}
	/* k-means within the deceleration (g 0) and acceleration (g 1) groups. */
	for (g = 0; g < 2; g++) {
		feat[g] = xmalloc(2 * m->nsn * sizeof(double));
		lab[g] = xmalloc(m->nsn * sizeof(int));
	}
	for (i = 0; i < m->nsn; i++) {
		int gg = m->sn[i].mode == MARKOV_RAW_DECEL ? 0 :
		    m->sn[i].mode == MARKOV_RAW_ACCEL ? 1 : -1;

		if (gg < 0)
			continue;
		feat[gg][2 * nfeat[gg]] = m->sn[i].mean_v;
		feat[gg][2 * nfeat[gg] + 1] = m->sn[i].mean_a;
		nfeat[gg]++;
	}
	for (g = 0; g < 2; g++)
		kmeans_rank(feat[g], nfeat[g], o->restarts, rng, lab[g]);
	nfeat[0] = nfeat[1] = 0;
	for (i = 0; i < m->nsn; i++) {
		static const int accel_mode[KM_K] = { 6, 7, 9, 8 };	/* by rank */
		struct markov_snippet *s = &m->sn[i];

		if (s->mode == MARKOV_RAW_DECEL)
			s->mode = 1 + lab[0][nfeat[0]++];
		else if (s->mode == MARKOV_RAW_ACCEL)
			s->mode = accel_mode[lab[1][nfeat[1]++]];
		else if (s->mode == MARKOV_RAW_CRUISE)
			s->mode = MARKOV_CRUISE;
		else
			s->mode = MARKOV_IDLE;
	}
	for (g = 0; g < 2; g++) {
		free(feat[g]);
		free(lab[g]);
	}
	markov_index_modes(m);
	for (k = 0; k < MARKOV_MODES; k++) {
		double cv = 0, ca = 0;

		for (i = 0; i < m->nby[k]; i++) {
			cv += m->sn[m->by_mode[k][i]].mean_v;
			ca += m->sn[m->by_mode[k][i]].mean_a;
		}
		m->centre[k][0] = m->nby[k] ? cv / (double)m->nby[k] : 0;
		m->centre[k][1] = m->nby[k] ? ca / (double)m->nby[k] : 0;
	}
	/*
	 * Transitions between consecutive kept snippets of one piece (eq. 6.2), counted
	 * in the class of the snippet they leave (kept snippets are in source order and
	 * rs[i].piece is now the piece of kept snippet i).
	 */
	for (i = 1; i < m->nsn; i++)
		if (rs[i].piece == rs[i - 1].piece)
			m->count[m->sn[i - 1].cls][m->sn[i - 1].mode - 1][m->sn[i].mode - 1]++;
	free(rs);
	make_tpms(m);
	return m;
}
