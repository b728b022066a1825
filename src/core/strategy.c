/* Race strategy: power caps that minimise lap time within an energy budget. */
#include <math.h>
#include <string.h>

#include "cancel.h"
#include "strategy.h"

#define P_LOWEST 100.0		/* W: the smallest cap tried */
#define P_SCAN 16		/* caps in the lowest-energy scan */
#define BISECT_ITER 60
#define E_TOL 1e-7		/* relative tolerance on the budget */
#define STEP0 0.10		/* first relative change of a sector's cap */
#define STEP_MIN 0.004

/* One lap at cap p for the whole lap (sector caps when sc is given). */
static int
lap_at(struct lap_ctx *x, double p, const double *sc, struct lap_sum *s, long *laps)
{
	struct lap_policy pol = { p, sc };

	(*laps)++;
	if (lap_run(x, &pol, s) != 0)
		return -1;
	return 0;
}

/* Energy of a completed lap, +inf for a stalled one (never the answer). */
static double
energy_of(const struct lap_sum *s)
{
	return s->ok ? s->energy : INFINITY;
}

/* The smallest cap, between lo (stalls) and hi (completes), that completes the lap. */
static int
lowest_cap(struct lap_ctx *x, double lo, double hi, long *laps, double *out)
{
	struct lap_sum s;
	int i;

	for (i = 0; i < 40 && hi - lo > 1e-4 * hi; i++) {
		double mid = sqrt(lo * hi);

		if (lap_at(x, mid, NULL, &s, laps) != 0)
			return -1;
		if (s.ok)
			hi = mid;
		else
			lo = mid;
	}
	*out = hi;
	return 0;
}

/* The cap in [lo, hi] whose lap energy meets budget (E(lo) <= budget < E(hi)). */
static int
bisect_cap(struct lap_ctx *x, double budget, double lo, double hi, long *laps,
    double *cap, struct lap_sum *best)
{
	struct lap_sum s;
	int i;

	if (lap_at(x, lo, NULL, best, laps) != 0)
		return -1;
	for (i = 0; i < BISECT_ITER && hi - lo > 1e-7 * hi; i++) {
		double mid = 0.5 * (lo + hi);

		if (lap_at(x, mid, NULL, &s, laps) != 0)
			return -1;
		if (energy_of(&s) <= budget) {
			lo = mid;
			*best = s;
			if (budget - s.energy < E_TOL * budget)
				break;
		} else
			hi = mid;
	}
	*cap = lo;
	return 0;
}

/* All sector caps scaled by one factor so the lap's energy meets budget. */
static int
fit_sectors(struct lap_ctx *x, double budget, const double *base, double *caps,
    struct lap_sum *out, long *laps)
{
	size_t k, n = lap_nsectors(x);
	double lo = 0.5, hi = 2, f;
	struct lap_sum s;
	int i, have = 0;

	for (i = 0; i < 40 && hi - lo > 1e-6; i++) {
		f = 0.5 * (lo + hi);
		for (k = 0; k < n; k++)
			caps[k] = base[k] * f;
		if (lap_at(x, INFINITY, caps, &s, laps) != 0)
			return -1;
		if (energy_of(&s) <= budget) {
			lo = f;
			*out = s;
			have = 1;
			if (budget - s.energy < E_TOL * budget)
				break;
		} else
			hi = f;
	}
	for (k = 0; k < n; k++)
		caps[k] = base[k] * lo;
	if (!have) {
		if (lap_at(x, INFINITY, caps, out, laps) != 0)
			return -1;
		if (energy_of(out) > budget)
			out->ok = 0;
	}
	return 0;
}

/* Equal marginal time per energy across sectors, from the single cap. */
static int
sector_caps(struct lap_ctx *x, struct strat_result *o, int max_iter)
{
	size_t n = lap_nsectors(x), k;
	double caps[LAP_MAX_SECTORS], trial[LAP_MAX_SECTORS], fitted[LAP_MAX_SECTORS];
	double step = STEP0;
	struct lap_sum cur = o->single, s, fit;
	int it;

	o->nsec = n;
	for (k = 0; k < n; k++)
		caps[k] = o->cap;
	for (it = 0; it < max_iter && step >= STEP_MIN; it++) {
		double gain = -1, cost = INFINITY;
		size_t up = n, down = n;

		if (ev_cancelled())
			return -1;
		for (k = 0; k < n; k++) {
			memcpy(trial, caps, n * sizeof *trial);
			trial[k] = caps[k] * (1 + step);
			if (lap_at(x, INFINITY, trial, &s, &o->laps) != 0)
				return -1;
			/* Seconds saved per joule spent by raising this sector's cap. */
			if (s.ok && s.energy > cur.energy * (1 + 1e-9) &&
			    (cur.time - s.time) / (s.energy - cur.energy) > gain) {
				gain = (cur.time - s.time) / (s.energy - cur.energy);
				up = k;
			}
			trial[k] = caps[k] * (1 - step);
			if (lap_at(x, INFINITY, trial, &s, &o->laps) != 0)
				return -1;
			/* Seconds lost per joule saved by lowering it. */
			if (s.ok && s.energy < cur.energy * (1 - 1e-9) &&
			    (s.time - cur.time) / (cur.energy - s.energy) < cost) {
				cost = (s.time - cur.time) / (cur.energy - s.energy);
				down = k;
			}
		}
		if (up == n || down == n || up == down || !(gain > cost)) {
			step /= 2;
			continue;
		}
		memcpy(trial, caps, n * sizeof *trial);
		trial[up] *= 1 + step;
		trial[down] *= 1 - step;
		if (fit_sectors(x, o->budget, trial, fitted, &fit, &o->laps) != 0)
			return -1;
		if (fit.ok && fit.time < cur.time - 1e-9) {
			memcpy(caps, fitted, n * sizeof *caps);
			cur = fit;
		} else
			step /= 2;
	}
	memcpy(o->sec_cap, caps, n * sizeof *caps);
	o->sectors = cur;
	return 0;
}

int
strat_solve(struct lap_ctx *x, double budget, int sectors, int max_iter,
    struct strat_result *o, struct ev_err *err)
{
	struct lap_sum full, s;
	double p_hi, p_lo, e_best = INFINITY, p_best = 0;
	size_t k;
	int i;

	memset(o, 0, sizeof *o);
	o->budget = budget;
	o->cap = INFINITY;
	if (lap_at(x, INFINITY, NULL, &full, &o->laps) != 0)
		return ev_err_set(err, "interrupted");
	if (!full.ok)
		return ev_err_set(err, "even at full power the vehicle stalls at %.3f km",
		    full.stall_x / 1e3);
	o->nsec = lap_nsectors(x);
	if (full.energy <= budget) {
		/* Nothing to save: full power fits. */
		o->feasible = o->uncapped = 1;
		o->single = o->sectors = full;
		o->e_min = full.energy;
		for (k = 0; k < o->nsec; k++)
			o->sec_cap[k] = INFINITY;
		return 0;
	}
	/* The power the uncapped lap never exceeds bounds every useful cap. */
	p_hi = 1e3;
	for (i = 0; i < 40; i++) {
		if (lap_at(x, p_hi, NULL, &s, &o->laps) != 0)
			return ev_err_set(err, "interrupted");
		if (s.ok && fabs(s.time - full.time) <= 1e-9 * full.time)
			break;
		p_hi *= 1.5;
	}
	if (lap_at(x, P_LOWEST, NULL, &s, &o->laps) != 0)
		return ev_err_set(err, "interrupted");
	p_lo = P_LOWEST;
	if (!s.ok && lowest_cap(x, P_LOWEST, p_hi, &o->laps, &p_lo) != 0)
		return ev_err_set(err, "interrupted");
	/* The lowest-energy cap: a geometric scan from the lowest completing cap. */
	for (i = 0; i <= P_SCAN; i++) {
		double p = p_lo * pow(p_hi / p_lo, (double)i / P_SCAN);

		if (lap_at(x, p, NULL, &s, &o->laps) != 0)
			return ev_err_set(err, "interrupted");
		if (energy_of(&s) < e_best) {
			e_best = s.energy;
			p_best = p;
		}
	}
	o->e_min = e_best;
	o->p_emin = p_best;
	if (e_best > budget) {
		o->missing = e_best - budget;
		return 0;
	}
	o->feasible = 1;
	if (bisect_cap(x, budget, p_best, p_hi, &o->laps, &o->cap, &o->single) != 0)
		return ev_err_set(err, "interrupted");
	o->sectors = o->single;
	for (k = 0; k < o->nsec; k++)
		o->sec_cap[k] = o->cap;
	if (sectors && o->nsec > 1 && sector_caps(x, o, max_iter) != 0)
		return ev_err_set(err, "interrupted");
	return 0;
}
