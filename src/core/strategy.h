/*
 * Race strategy: the motor-power policy that minimises lap time while the
 * lap's energy (drawn from the cells, energy_kWh) stays within a budget.
 * - Single cap: one motor output power cap for the whole lap, found by bisection on
 *   the lap energy, which grows with the cap. The lowest-energy cap is found first
 *   (a scan: below it the lap is longer and no cheaper); a budget under that energy
 *   is infeasible and the shortfall is reported.
 * - Per-sector caps: from the single cap, energy is moved from the sector where a
 *   watt-hour buys the fewest seconds to the one where it buys the most (finite
 *   differences of each sector's cap), the caps then rescaled together to the budget;
 *   a move is kept only if the lap is faster, so the result is never slower than the
 *   single cap. It stops when the marginal times per energy agree within the step.
 */
#ifndef EV_STRATEGY_H
#define EV_STRATEGY_H

#include "lap.h"

struct strat_result {
	double budget;		/* J */
	int feasible;		/* 0: even the lowest-energy cap needs more than budget */
	double missing;		/* J short of the lowest-energy lap when infeasible */
	int uncapped;		/* full power fits the budget: no cap needed */
	double e_min, p_emin;	/* lowest lap energy over single caps, J, at cap p_emin (W) */
	double cap;		/* the single cap, W (INFINITY when uncapped) */
	struct lap_sum single;
	size_t nsec;
	double sec_cap[LAP_MAX_SECTORS];	/* W */
	struct lap_sum sectors;
	long laps;		/* lap simulations used */
};

/*
 * Solves for budget (J). sectors: also the per-sector caps (iterations at most
 * max_iter). Returns -1 on interruption or when no cap completes the lap (err set).
 */
int strat_solve(struct lap_ctx *x, double budget, int sectors, int max_iter,
    struct strat_result *o, struct ev_err *err);

#endif
