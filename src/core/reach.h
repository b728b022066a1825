/*
 * "Will I make it?": the probability of arriving DIST away with at least
 * X % of the usable energy left, from Monte Carlo futures. Each future draws from
 * its own random stream (seed, DTE_TAG_REACH, index): a forecast error of the
 * ambient temperature (normal, sd noise_temp), the auxiliary load of Fig. 6.13 at
 * that temperature, and a speed profile from the source (the Markov generator of
 * Sec. 6.2 in the workbench). It is driven at 1 Hz from soc until the energy falls
 * to the arrival level; the distance where that happens is the future's reach. The
 * probability at any distance D is the share of futures whose reach is >= D, so the
 * whole "range anxiety" curve comes from one set of futures and falls monotonically.
 * SOC here is the DTE chapters' (eq. 7.24): the share of the usable energy above
 * soc_min, E_b / E_b(full). Results do not depend on the thread count.
 */
#ifndef EV_REACH_H
#define EV_REACH_H

#include <stddef.h>
#include <stdint.h>

#include "dte.h"

#define DTE_TAG_REACH 4		/* beside DTE_TAG_HIST/TRAIN/ACTUAL */

struct reach_opts {
	double temp;		/* forecast mean ambient, degC */
	double noise_temp;	/* sd of its error, degC (0: known exactly) */
	double soc, arrive;	/* start and arrival level, % of usable energy */
	double max_dist;	/* m: a future still above the level here stops (reach = inf) */
	size_t n;		/* futures */
	int threads;		/* 0: one per core */
};

struct reach_sum {
	size_t n;
	double *dist;		/* n reaches, m (INFINITY beyond max_dist), index order */
	double p10, p50, p90;	/* quantiles of the reach, m */
	double mean;		/* of the finite reaches, m */
	long infeasible;	/* steps the vehicle could not deliver, all futures */
};

/*
 * Runs the futures; ev_cancelled() (cancel.h) is checked between futures
 * ("interrupted"). Refuses arrive >= soc, a start above 100 %, and n < 1.
 */
int dte_reach(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct reach_opts *o, uint64_t seed, struct reach_sum *out, struct ev_err *err);
void reach_sum_free(struct reach_sum *s);

/* P(reach >= d) and its 95 % Wilson score interval. */
double reach_prob(const struct reach_sum *s, double d, double *lo, double *hi);

/* The charge state (fraction) holding usable energy share u (0..1) above soc_min. */
double reach_charge_soc(const struct ev_vehicle *veh, double u);

#endif
