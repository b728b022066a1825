/* reach: the probability of arriving DIST away with X % left (issue 20). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte-session.h"
#include "reach.h"

#define CURVE_POINTS 201

/* A percentage option (soc=80, soc=80%): returns 1 present, 0 absent, -1 error. */
static int
pct_opt(struct session *s, const struct args *a, const char *key, double *v)
{
	double f;
	int rc = args_opt_quantity(s, a, key, Q_NONE, "%", &f);

	if (rc == 1)
		*v = 100 * f;
	return rc;
}

/* The curve P(reach >= d) from 0 to beyond the longest finite reach. */
static void
put_curve(struct ev_run *r, const struct reach_sum *sum, double dist)
{
	struct ev_series *sd, *sp, *sl, *sh;
	double top = dist, lo, hi;
	size_t i;

	for (i = 0; i < sum->n; i++)
		if (isfinite(sum->dist[i]))
			top = fmax(top, sum->dist[i]);
	top *= 1.05;
	run_series(r, "d", "km");
	run_series(r, "prob", "");
	run_series(r, "prob_lo", "");
	run_series(r, "prob_hi", "");
	sd = run_series_find(r, "d");
	sp = run_series_find(r, "prob");
	sl = run_series_find(r, "prob_lo");
	sh = run_series_find(r, "prob_hi");
	for (i = 0; i < CURVE_POINTS; i++) {
		double d = top * (double)i / (CURVE_POINTS - 1);

		series_push(sd, d / 1e3);
		series_push(sp, reach_prob(sum, d, &lo, &hi));
		series_push(sl, lo);
		series_push(sh, hi);
	}
}

static int
cmd_reach_exec(struct session *s, int argc, char **argv)
{
	struct reach_opts o;
	struct reach_sum sum;
	struct dte_conf c;
	struct dte_opts dopt;
	struct dte_source_kind sk;
	struct ev_run *r;
	struct ev_err err;
	struct args a;
	unsigned long long n;
	double dist, p, lo, hi;
	uint64_t seed;
	int i = 0, rc;

	if (args_parse(s, argc, argv, "temp|soc|arrive|n|noise|seed", &a) != 0)
		return -1;
	if (a.npos < 1 || args_quantity(s, &a, &i, Q_LENGTH, "km", "DIST", &dist) != 0)
		return a.npos < 1 ? sess_error(s, "usage: reach DIST [temp=T] [soc=S] [arrive=X%%] "
		    "[n=N] [noise=T] [seed=S] [as NAME]") : -1;
	if (i != a.npos)
		return sess_error(s, "reach: unexpected \"%s\" after the distance", a.pos[i]);
	if (!(dist > 0 && dist <= 1e7))
		return sess_error(s, "DIST: expected a distance in (0, 10000] km");
	memset(&o, 0, sizeof o);
	o.temp = par(&s->par, P_DTE_HIST_TEMP);
	o.noise_temp = par(&s->par, P_REACH_NOISE_TEMP);
	o.soc = 100;
	o.arrive = 0;
	o.n = (size_t)par(&s->par, P_REACH_FUTURES);
	o.max_dist = 1e7;	/* every future to its arrival level: the whole curve */
	o.threads = (int)par(&s->par, P_THREADS);
	if (args_opt_quantity(s, &a, "temp", Q_TEMP, "degC", &o.temp) < 0 ||
	    args_opt_quantity(s, &a, "noise", Q_TEMP, "degC", &o.noise_temp) < 0 ||
	    pct_opt(s, &a, "soc", &o.soc) < 0 || pct_opt(s, &a, "arrive", &o.arrive) < 0)
		return -1;
	if (o.temp < -40 || o.temp > 60)
		return sess_error(s, "temp: expected an ambient temperature in [-40, 60] degC");
	if (o.noise_temp < 0 || o.noise_temp > 50)
		return sess_error(s, "noise: expected a standard deviation in [0, 50] degC");
	if ((rc = args_opt_u64(s, &a, "n", &n)) < 0)
		return -1;
	if (rc == 1 && (n < 10 || n > 1000000))
		return sess_error(s, "n: expected 10 to 1000000 futures, got %llu", n);
	if (rc == 1)
		o.n = (size_t)n;
	if (dte_session_seed(s, args_get(&a, "seed"), &seed) != 0 ||
	    dte_session_conf(s, &c, &dopt) != 0 || dte_open_source(s, &sk) != 0)
		return -1;
	rc = dte_reach(&c, &sk, &o, seed, &sum, (volatile int *)s->interrupted, &err);
	ev_vehicle_free(&c.veh);
	if (rc != 0)
		return sess_error(s, "%s", err.msg);
	p = reach_prob(&sum, dist, &lo, &hi);
	r = run_new("reach", sess_title(s));
	run_set(r, "reach_prob", p, "");
	run_set(r, "reach_prob_lo", lo, "");
	run_set(r, "reach_prob_hi", hi, "");
	run_set(r, "dist_km", dist / 1e3, "km");
	run_set(r, "temp_degC", o.temp, "degC");
	run_set(r, "soc_pct", o.soc, "%");
	run_set(r, "arrive_pct", o.arrive, "%");
	run_set(r, "futures", (double)o.n, "");
	run_set(r, "seed", (double)seed, "");
	run_set(r, "reach_p10_km", sum.p10 / 1e3, "km");
	run_set(r, "reach_p50_km", sum.p50 / 1e3, "km");
	run_set(r, "reach_p90_km", sum.p90 / 1e3, "km");
	run_set(r, "infeasible_steps", (double)sum.infeasible, "");
	put_curve(r, &sum, dist);
	sess_out(s, "reach %g km at %g degC (forecast sd %g degC) from %g %%: P(arrive with >= "
	    "%g %%) = %.3f, 95 %% interval %.3f..%.3f (%zu futures, seed %llu)\n", dist / 1e3,
	    o.temp, o.noise_temp, o.soc, o.arrive, p, lo, hi, o.n, (unsigned long long)seed);
	sess_out(s, "distance to %g %%: 10 %% of futures below %.1f km, median %.1f km, 90 %% "
	    "below %.1f km\n", o.arrive, sum.p10 / 1e3, sum.p50 / 1e3, sum.p90 / 1e3);
	reach_sum_free(&sum);
	return sess_put_run(s, r, a.as);
}

const struct cmd_entry cmd_reach_entry = {
	.name = "reach",
	.usage = "DIST [temp=T] [soc=S] [arrive=X%] [n=N] [noise=T] [seed=S]",
	.summary = "the probability of arriving DIST away with at least X % left (Monte Carlo)",
	.help = "Will I make it? n=N futures (default reach.futures, 1000), each with its own\n"
	    "random stream from seed=S: the ambient temperature temp=T (default dte.hist_temp)\n"
	    "plus a forecast error of sd noise=T (default reach.noise_temp, 2 degC), the\n"
	    "auxiliary load of the aux model at that temperature, and a speed profile from\n"
	    "the DTE source (dte.source: the Markov generator or the cycle mix). Each future\n"
	    "starts at soc=S (default 100 %) of the usable energy above soc_min and is driven\n"
	    "until the energy falls to arrive=X % (default 0 %). Result reach_prob is the\n"
	    "share of futures that get DIST km before that, with its 95 % Wilson interval\n"
	    "(reach_prob_lo, reach_prob_hi); reach_p10_km, reach_p50_km, reach_p90_km are\n"
	    "quantiles of how far the futures get. Series d, prob, prob_lo, prob_hi: the\n"
	    "probability against distance, falling monotonically (plot reach). Runs on\n"
	    "`threads` threads with results identical for any thread count; Ctrl-C stops it.",
	.minargs = 1, .maxargs = 9,
	.complete = { "temp=|soc=|arrive=|n=|noise=|seed=" },
	.exec = cmd_reach_exec,
};
