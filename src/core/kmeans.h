/*
 * k-means clustering of 2-D points (Lloyd's algorithm, k-means++ seeding), as the
 * Markov builder uses it to split deceleration and acceleration snippets into the
 * modes of thesis Table 6.1.
 */
#ifndef EV_KMEANS_H
#define EV_KMEANS_H

#include <stddef.h>

#include "rng.h"

/* The number of clusters. */
#define KM_K 4

/*
 * Clusters n snippets' (mean v, mean a) into 4 groups, returns ranks 0..3 in lab
 * ordered by the magnitude of the cluster's mean acceleration (0 the gentlest).
 */
void kmeans_rank(const double *feat, size_t n, int restarts, struct ev_rng *rng, int *lab);

#endif
