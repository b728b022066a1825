/* k-means (Lloyd's algorithm, k-means++ seeding) for the Markov builder. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kmeans.h"
#include "progress.h"
#include "xalloc.h"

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
void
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

			ev_progress_add(1);	/* the caller's phase counts restarts */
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

