/* The Markov speed-profile generator of thesis Section 6.2: build, save/load, generate. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "markov.h"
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

/* The most aggressive deceleration and acceleration modes (columns zeroed, Sec. 6.2.4). */
#define AGGR_DECEL 4
#define AGGR_ACCEL 8

/* Fills o with the defaults of the markov.* parameters. */
void
markov_gen_opts_default(struct markov_gen_opts *o)
{
	/* The defaults of the markov.* parameters (params-markov.def). */
	o->city_frac = -1;
	o->calm_frac = -1;
	o->tol = 0.10;
	o->segment_s = 600;
}

/* Fills o with the build defaults (Sec. 6.2.2 and 6.2.4 values). */
void
markov_build_opts_default(struct markov_build_opts *o)
{
	o->idle_speed = 1 / 3.6;
	o->highway_speed = 65 / 3.6;
	o->max_accel = 5;
	o->min_snippet = 3;
	o->restarts = 10;
}

/* The largest allowed gap between an exit and the next entry speed, m/s. */
double
markov_join_tol(const struct markov_model *m, const struct markov_gen_opts *o, double v)
{
	/* The absolute floor lets speeds near rest join (a decel ending at 0.2 m/s, idle). */
	return o->tol * fabs(v) + m->o.idle_speed;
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
	free(m->v);
	free(m->sn);
	for (i = 0; i < MARKOV_MODES; i++)
		free(m->by_mode[i]);
	free(m);
}

/* ---- k-means (Lloyd's algorithm, k-means++ seeding) ---- */

#define KM_K 4

static double
d2(const double *a, const double *b)
{
	return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
}

/* One k-means++ start; returns the inertia, fills lab and c. */
static double
kmeans_once(const double *x, size_t n, struct ev_rng *rng, int *lab, double c[KM_K][2])
{
	double *dist = xmalloc(n * sizeof *dist), sum, u, inertia = 0;
	size_t i, pick, cnt[KM_K];
	int k, it, changed;

	pick = (size_t)ev_rng_below(rng, n);
	c[0][0] = x[2 * pick];
	c[0][1] = x[2 * pick + 1];
	for (k = 1; k < KM_K; k++) {
		sum = 0;
		for (i = 0; i < n; i++) {
			double best = INFINITY;
			int j;

			for (j = 0; j < k; j++)
				if (d2(x + 2 * i, c[j]) < best)
					best = d2(x + 2 * i, c[j]);
			dist[i] = best;
			sum += best;
		}
		/* D^2 weighting; all points on centres (duplicates): take a uniform one. */
		pick = n - 1;
		if (sum > 0) {
			u = ev_rng_uniform(rng) * sum;
			for (i = 0; i < n; i++) {
				u -= dist[i];
				if (u < 0) {
					pick = i;
					break;
				}
			}
		} else
			pick = (size_t)ev_rng_below(rng, n);
		c[k][0] = x[2 * pick];
		c[k][1] = x[2 * pick + 1];
	}
	for (i = 0; i < n; i++)
		lab[i] = -1;
	for (it = 0; it < 300; it++) {
		double acc[KM_K][2] = { { 0 } };

		changed = 0;
		for (i = 0; i < n; i++) {
			int best = 0;

			for (k = 1; k < KM_K; k++)
				if (d2(x + 2 * i, c[k]) < d2(x + 2 * i, c[best]))
					best = k;
			if (lab[i] != best)
				changed = 1;
			lab[i] = best;
		}
		if (!changed)
			break;
		memset(cnt, 0, sizeof cnt);
		for (i = 0; i < n; i++) {
			acc[lab[i]][0] += x[2 * i];
			acc[lab[i]][1] += x[2 * i + 1];
			cnt[lab[i]]++;
		}
		for (k = 0; k < KM_K; k++)
			if (cnt[k] > 0) {
				c[k][0] = acc[k][0] / (double)cnt[k];
				c[k][1] = acc[k][1] / (double)cnt[k];
			}
	}
	for (i = 0; i < n; i++)
		inertia += d2(x + 2 * i, c[lab[i]]);
	free(dist);
	return inertia;
}

/*
 * Clusters n snippets' (mean v, mean a) into 4 groups, returns ranks 0..3 in lab
 * ordered by the magnitude of the cluster's mean acceleration (0 the gentlest).
 */
static void
kmeans_rank(const double *feat, size_t n, int restarts, struct ev_rng *rng, int *lab)
{
	double *x, mean[2] = { 0, 0 }, sd[2] = { 0, 0 }, best = INFINITY;
	double c[KM_K][2], key[KM_K];
	int *tmp, rank[KM_K], order[KM_K], r, k, j;
	size_t i, cnt[KM_K];

	if (n == 0)
		return;
	if (n < KM_K) {
		/* Too few to cluster: each snippet its own cluster (ranked below). */
		for (i = 0; i < n; i++)
			lab[i] = (int)i;
	} else {
		x = xmalloc(2 * n * sizeof *x);
		tmp = xmalloc(n * sizeof *tmp);
		for (i = 0; i < n; i++) {
			mean[0] += feat[2 * i];
			mean[1] += feat[2 * i + 1];
		}
		mean[0] /= (double)n;
		mean[1] /= (double)n;
		for (i = 0; i < n; i++) {
			sd[0] += (feat[2 * i] - mean[0]) * (feat[2 * i] - mean[0]);
			sd[1] += (feat[2 * i + 1] - mean[1]) * (feat[2 * i + 1] - mean[1]);
		}
		for (k = 0; k < 2; k++) {
			sd[k] = sqrt(sd[k] / (double)n);
			if (sd[k] <= 0)
				sd[k] = 1;
		}
		/* Standardised so speed (m/s) does not outweigh acceleration (m/s^2). */
		for (i = 0; i < n; i++) {
			x[2 * i] = (feat[2 * i] - mean[0]) / sd[0];
			x[2 * i + 1] = (feat[2 * i + 1] - mean[1]) / sd[1];
		}
		for (r = 0; r < (restarts > 0 ? restarts : 1); r++) {
			double in = kmeans_once(x, n, rng, tmp, c);

			if (in < best) {
				best = in;
				memcpy(lab, tmp, n * sizeof *lab);
			}
		}
		free(x);
		free(tmp);
	}
	/* Rank clusters by |mean acceleration| in physical units; empty ones rank last. */
	memset(cnt, 0, sizeof cnt);
	for (k = 0; k < KM_K; k++)
		key[k] = 0;
	for (i = 0; i < n; i++) {
		key[lab[i]] += fabs(feat[2 * i + 1]);
		cnt[lab[i]]++;
	}
	for (k = 0; k < KM_K; k++) {
		key[k] = cnt[k] ? key[k] / (double)cnt[k] : INFINITY;
		order[k] = k;
	}
	for (k = 1; k < KM_K; k++)
		for (j = k; j > 0 && key[order[j]] < key[order[j - 1]]; j--) {
			int t = order[j];

			order[j] = order[j - 1];
			order[j - 1] = t;
		}
	for (k = 0; k < KM_K; k++)
		rank[order[k]] = k;
	for (i = 0; i < n; i++)
		lab[i] = rank[lab[i]];
}

/* ---- building ---- */

static const struct markov_model *sort_model;

static int
by_entry(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;
	double x = sort_model->sn[i].v_entry, y = sort_model->sn[j].v_entry;

	if (x != y)
		return x < y ? -1 : 1;
	return i < j ? -1 : i > j;
}

/* Snippet lists per mode, sorted by entry speed (ties by index: deterministic). */
static void
index_modes(struct markov_model *m)
{
	size_t i, cap[MARKOV_MODES] = { 0 };
	int k;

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
	sort_model = m;
	for (k = 0; k < MARKOV_MODES; k++)
		if (m->nby[k] > 1)
			qsort(m->by_mode[k], m->nby[k], sizeof(size_t), by_entry);
	sort_model = NULL;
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
	index_modes(m);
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

/*
 * ---- The model file ----
 *
 * A text file of whitespace-separated tokens; '#' starts a comment line. Every real
 * number is a C99 hexadecimal float (%a), so loading gives back the exact doubles and
 * saving a loaded model reproduces the file byte for byte. In order:
 *   evbench-markov 1
 *   opts IDLE_SPEED HIGHWAY_SPEED MAX_ACCEL MIN_SNIPPET RESTARTS   (m/s, m/s, m/s^2)
 *   traces NPIECES DROPPED
 *   centre MODE MEAN_V MEAN_A                     (10 lines)
 *   stats SAMPLES IDLE MICROTRIPS MICROTRIP_M MICROTRIP_S
 *   vhist 40 counts (5 km/h bins)     ahist 40 counts (0.25 m/s^2 bins from -5)
 *   count CLASS FROM C1 .. C10                    (20 lines: city, highway)
 *   tpm SEGMENT FROM OBSERVED P1 .. P10           (40 lines: segments 0..3)
 *   snippets N
 *   snippet MODE CLASS FROM_REST LEN CORE V_ENTRY V_EXIT MEAN_V MEAN_A MAX_STEP V0 .. V(LEN-1)
 *   end
 */
static void
hx(struct ev_strbuf *b, double x)
{
	sb_printf(b, " %a", x);
}

/* Formats the model in the text format described above. */
char *
markov_format(const struct markov_model *m, size_t *len)
{
	struct ev_strbuf b = { 0 };
	size_t i;
	int c, j, k;

	sb_printf(&b, "evbench-markov 1\n"
	    "# evbench Markov speed-profile model (thesis Sec. 6.2); load with: markov load FILE\n"
	    "# Reals are C99 hex floats; the format is described in src/core/markov.c.\n");
	sb_printf(&b, "opts");
	hx(&b, m->o.idle_speed);
	hx(&b, m->o.highway_speed);
	hx(&b, m->o.max_accel);
	sb_printf(&b, " %d %d\n", m->o.min_snippet, m->o.restarts);
	sb_printf(&b, "traces %zu %zu\n", m->ntraces, m->dropped);
	for (k = 0; k < MARKOV_MODES; k++) {
		sb_printf(&b, "centre %d", k + 1);
		hx(&b, m->centre[k][0]);
		hx(&b, m->centre[k][1]);
		sb_printf(&b, "\n");
	}
	sb_printf(&b, "stats");
	hx(&b, m->src.samples);
	hx(&b, m->src.idle);
	hx(&b, m->src.microtrips);
	hx(&b, m->src.microtrip_m);
	hx(&b, m->src.microtrip_s);
	sb_printf(&b, "\nvhist");
	for (k = 0; k < MARKOV_VBINS; k++)
		hx(&b, m->src.vhist[k]);
	sb_printf(&b, "\nahist");
	for (k = 0; k < MARKOV_ABINS; k++)
		hx(&b, m->src.ahist[k]);
	sb_printf(&b, "\n");
	for (c = 0; c < 2; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			sb_printf(&b, "count %d %d", c, j + 1);
			for (k = 0; k < MARKOV_MODES; k++)
				hx(&b, m->count[c][j][k]);
			sb_printf(&b, "\n");
		}
	for (c = 0; c < MARKOV_SEGMENTS; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			sb_printf(&b, "tpm %d %d %d", c, j + 1, m->observed[c][j]);
			for (k = 0; k < MARKOV_MODES; k++)
				hx(&b, m->tpm[c][j][k]);
			sb_printf(&b, "\n");
		}
	sb_printf(&b, "snippets %zu\n", m->nsn);
	for (i = 0; i < m->nsn; i++) {
		const struct markov_snippet *s = &m->sn[i];

		sb_printf(&b, "snippet %d %d %d %d %d", s->mode, s->cls, s->from_rest, s->len,
		    s->core);
		hx(&b, s->v_entry);
		hx(&b, s->v_exit);
		hx(&b, s->mean_v);
		hx(&b, s->mean_a);
		hx(&b, s->max_step);
		for (k = 0; k < s->len; k++)
			hx(&b, m->v[s->off + (size_t)k]);
		sb_printf(&b, "\n");
	}
	sb_printf(&b, "end\n");
	*len = b.n;
	return b.s;
}

/* Writes the model atomically. */
int
markov_save(const struct markov_model *m, const char *path, struct ev_err *err)
{
	size_t len;
	char *text = markov_format(m, &len);
	int rc = ev_write_atomic(path, text, len, err);

	free(text);
	return rc;
}

struct rd {
	const char *p, *name;
	int line;
	struct ev_err *err;
	int failed;
};

/* The next token (NUL-terminated copy in buf), skipping blanks and comment lines. */
static int
rd_tok(struct rd *r, char *buf, size_t n)
{
	size_t k = 0;

	for (;;) {
		while (*r->p == ' ' || *r->p == '\t' || *r->p == '\r' || *r->p == '\n') {
			if (*r->p == '\n')
				r->line++;
			r->p++;
		}
		if (*r->p != '#')
			break;
		while (*r->p && *r->p != '\n')
			r->p++;
	}
	if (*r->p == '\0')
		return -1;
	while (*r->p && *r->p != ' ' && *r->p != '\t' && *r->p != '\r' && *r->p != '\n') {
		if (k + 1 < n)
			buf[k++] = *r->p;
		r->p++;
	}
	buf[k] = '\0';
	return 0;
}

static void
rd_fail(struct rd *r, const char *what, const char *got)
{
	if (!r->failed)
		ev_err_set(r->err, "%s:%d: expected %s, got \"%s\"", r->name, r->line, what, got);
	r->failed = 1;
}

static void
rd_word(struct rd *r, const char *word)
{
	char buf[64];

	if (r->failed)
		return;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	if (strcmp(buf, word) != 0) {
		char what[80];

		snprintf(what, sizeof what, "\"%s\"", word);
		rd_fail(r, what, buf);
	}
}

static double
rd_real(struct rd *r, const char *what)
{
	char buf[64], *end;
	double x;

	if (r->failed)
		return 0;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	x = strtod(buf, &end);
	if (end == buf || *end != '\0' || !isfinite(x)) {
		rd_fail(r, what, buf);
		return 0;
	}
	return x;
}

/* A real that must lie in [lo, hi] (a model's options: a hand-edited file can lie). */
static double
rd_real_in(struct rd *r, const char *what, double lo, double hi)
{
	char desc[128];
	double x;
	int was_failed = r->failed;

	x = rd_real(r, what);
	if (!was_failed && !r->failed && !(x >= lo && x <= hi)) {
		char got[64];

		snprintf(desc, sizeof desc, "%s in [%g, %g]", what, lo, hi);
		snprintf(got, sizeof got, "%g", x);
		rd_fail(r, desc, got);
	}
	return x;
}

static long
rd_int(struct rd *r, const char *what, long lo, long hi)
{
	char buf[64], *end;
	long x;

	if (r->failed)
		return lo;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	x = strtol(buf, &end, 10);
	if (end == buf || *end != '\0' || x < lo || x > hi) {
		char w[128];

		snprintf(w, sizeof w, "%s (a whole number in [%ld, %ld])", what, lo, hi);
		rd_fail(r, w, buf);
		return lo;
	}
	return x;
}

/* Parses the text format; every number is checked, errors name the line. */
struct markov_model *
markov_parse(const char *text, const char *name, struct ev_err *err)
{
	struct rd r = { text, name, 1, err, 0 };
	struct markov_model *m = xcalloc(1, sizeof *m);
	size_t i, n;
	int c, j, k;

	rd_word(&r, "evbench-markov");
	rd_int(&r, "format version 1", 1, 1);
	rd_word(&r, "opts");
	m->o.idle_speed = rd_real_in(&r, "idle speed (m/s)", 0, 10);
	m->o.highway_speed = rd_real_in(&r, "highway speed (m/s)", 0.1, 100);
	m->o.max_accel = rd_real_in(&r, "acceleration bound (m/s^2)", 0.01, 100);
	m->o.min_snippet = (int)rd_int(&r, "minimum snippet length", 1, 1000000);
	m->o.restarts = (int)rd_int(&r, "restarts", 0, 1000000);
	rd_word(&r, "traces");
	m->ntraces = (size_t)rd_int(&r, "piece count", 0, 1L << 40);
	m->dropped = (size_t)rd_int(&r, "dropped count", 0, 1L << 40);
	for (k = 0; k < MARKOV_MODES; k++) {
		rd_word(&r, "centre");
		rd_int(&r, "mode", k + 1, k + 1);
		m->centre[k][0] = rd_real(&r, "mean speed");
		m->centre[k][1] = rd_real(&r, "mean acceleration");
	}
	rd_word(&r, "stats");
	m->src.samples = rd_real(&r, "sample count");
	m->src.idle = rd_real(&r, "idle count");
	m->src.microtrips = rd_real(&r, "micro-trip count");
	m->src.microtrip_m = rd_real(&r, "micro-trip distance");
	m->src.microtrip_s = rd_real(&r, "micro-trip duration");
	rd_word(&r, "vhist");
	for (k = 0; k < MARKOV_VBINS; k++)
		m->src.vhist[k] = rd_real(&r, "a histogram count");
	rd_word(&r, "ahist");
	for (k = 0; k < MARKOV_ABINS; k++)
		m->src.ahist[k] = rd_real(&r, "a histogram count");
	for (c = 0; c < 2; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			rd_word(&r, "count");
			rd_int(&r, "class", c, c);
			rd_int(&r, "mode", j + 1, j + 1);
			for (k = 0; k < MARKOV_MODES; k++)
				m->count[c][j][k] = rd_real(&r, "a transition count");
		}
	for (c = 0; c < MARKOV_SEGMENTS; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			double sum = 0;

			rd_word(&r, "tpm");
			rd_int(&r, "segment", c, c);
			rd_int(&r, "mode", j + 1, j + 1);
			m->observed[c][j] = (int)rd_int(&r, "observed flag", 0, 1);
			for (k = 0; k < MARKOV_MODES; k++) {
				double p = rd_real(&r, "a probability");

				if (!r.failed && (p < 0 || p > 1))
					rd_fail(&r, "a probability in [0, 1]", "out of range");
				m->tpm[c][j][k] = p;
				sum += p;
			}
			if (!r.failed && sum != 0 && fabs(sum - 1) > 1e-9)
				rd_fail(&r, "a TPM row summing to 1 (eq. 6.3)", "another sum");
		}
	rd_word(&r, "snippets");
	n = (size_t)rd_int(&r, "snippet count", 0, 1L << 32);
	for (i = 0; i < n && !r.failed; i++) {
		struct markov_snippet *s;

		rd_word(&r, "snippet");
		m->sn = xgrow(m->sn, &m->capsn, m->nsn + 1, sizeof *m->sn);
		s = &m->sn[m->nsn++];
		s->mode = (int)rd_int(&r, "mode", 1, MARKOV_MODES);
		s->cls = (int)rd_int(&r, "class", 0, 1);
		s->from_rest = (int)rd_int(&r, "from-rest flag", 0, 1);
		s->len = (int)rd_int(&r, "snippet length", 1, 100000000);
		s->core = (int)rd_int(&r, "snippet core length", 1, s->len);
		s->v_entry = rd_real(&r, "entry speed");
		s->v_exit = rd_real(&r, "exit speed");
		s->mean_v = rd_real(&r, "mean speed");
		s->mean_a = rd_real(&r, "mean acceleration");
		s->max_step = rd_real(&r, "largest step");
		m->v = xgrow(m->v, &m->capv, m->nv + (size_t)s->len, sizeof *m->v);
		s->off = m->nv;
		for (k = 0; k < s->len && !r.failed; k++) {
			double v = rd_real(&r, "a speed");

			if (!r.failed && v < 0)
				rd_fail(&r, "a speed >= 0", "a negative one");
			m->v[m->nv++] = v;
		}
	}
	rd_word(&r, "end");
	if (r.failed) {
		markov_model_free(m);
		return NULL;
	}
	index_modes(m);
	return m;
}

/* Reads and parses a model file. */
struct markov_model *
markov_load(const char *path, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, 1u << 30, err);
	struct markov_model *m;

	if (text == NULL)
		return NULL;
	m = markov_parse(text, path, err);
	free(text);
	return m;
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
