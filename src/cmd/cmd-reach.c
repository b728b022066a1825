/* reach: the probability of arriving DIST away with X % left. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte-session.h"
#include "reach.h"
#include "result-schemas.h"

#define CURVE_POINTS 201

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

static const struct run_schema_row reach_rows[] = {
	{ "reach_prob", "", "the share of futures that reach the distance" },
	{ "reach_prob_lo", "", "its 95 % interval, lower end" },
	{ "reach_prob_hi", "", "its 95 % interval, upper end" },
	{ "dist_km", "km", "the distance asked about" },
	{ "temp_degC", "degC", "the outside temperature of the futures" },
	{ "soc_pct", "%", "the state of charge at the start" },
	{ "arrive_pct", "%", "the state of charge to arrive with" },
	{ "futures", "", "how many futures were drawn" },
	{ "seed", "", "the seed of the draws" },
	{ "reach_p*_km", "km", "10th, 50th and 90th percentile of the distance reached" },
	{ "infeasible_steps", "", "steps the motor or battery could not deliver" },
	RUN_SCHEMA_END
};
const struct run_schema reach_schema = { "reach", "the chance of reaching a "
	"distance over drawn futures (reach)", reach_rows };

static int
cmd_reach_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *v;
	struct reach_opts o;
	struct reach_sum sum;
	struct dte_conf c;
	struct dte_opts dopt;
	struct dte_source_kind sk;
	struct ev_run *r;
	double dist, p, lo, hi;
	uint64_t seed;
	int i = 0, rc;

	if (args_quantity(s, a, &i, Q_LENGTH, "km", "DIST", &dist) != 0)
		return -1;
	if (i != a->npos)
		return sess_error(s, "reach: unexpected \"%s\" after the distance", a->pos[i]);
	if (!(dist > 0 && dist <= 1e7))
		return sess_error(s, "DIST: expected a distance in (0, 10000] km");
	memset(&o, 0, sizeof o);
	o.temp = (v = args_opt(a, "temp")) ? v->v : par(&s->par, P_DTE_HIST_TEMP);
	o.noise_temp = (v = args_opt(a, "noise")) ? v->v : par(&s->par, P_REACH_NOISE_TEMP);
	o.soc = (v = args_opt(a, "soc")) ? 100 * v->v : 100;
	o.arrive = (v = args_opt(a, "arrive")) ? 100 * v->v : 0;
	o.n = (v = args_opt(a, "n")) ? (size_t)v->u : (size_t)par(&s->par, P_REACH_FUTURES);
	o.max_dist = 1e7;	/* every future to its arrival level: the whole curve */
	o.threads = (int)par(&s->par, P_THREADS);
	if (!(o.noise_temp >= 0 && o.noise_temp <= 50))
		return sess_error(s, "noise=%g degC: expected a temperature forecast error sd from "
		    "0 to 50 degC", o.noise_temp);
	if (o.n < 10 || o.n > 1000000)
		return sess_error(s, "n: expected 10 to 1000000 futures, got %zu", o.n);
	dte_session_seed(s, args_opt(a, "seed"), &seed);
	if (dte_session_conf(s, &c, &dopt) != 0 || dte_open_source(s, &sk) != 0)
		return -1;
	rc = dte_reach(&c, &sk, &o, seed, &sum, &s->err);
	ev_vehicle_free(&c.veh);
	if (rc != 0)
		return sess_fail(s);
	p = reach_prob(&sum, dist, &lo, &hi);
	r = run_new("reach", sess_title(s));
	run_use_schema(r, &reach_schema);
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
	return sess_put_run(s, r, a->as);
}

static const struct cmd_opt reach_opts[] = {
	{ .key = "temp", .meta = "T", .type = OPT_CUSTOM, .parse = dte_opt_temp,
	  .what = "forecast mean ambient temperature, -40 to 60 degC (default dte.hist_temp)" },
	{ .key = "soc", .meta = "S", .type = OPT_QUANTITY, .q = Q_NONE, .unit = "%",
	  .what = "start, % of the usable energy (default 100 %)" },
	{ .key = "arrive", .meta = "X%", .type = OPT_QUANTITY, .q = Q_NONE, .unit = "%",
	  .what = "arrival level, % of the usable energy (default 0 %)" },
	{ .key = "n", .meta = "N", .type = OPT_UINT,
	  .what = "futures, 10 to 1000000 (default reach.futures)" },
	{ .key = "noise", .meta = "T", .type = OPT_QUANTITY, .q = Q_TEMP_DIFF, .unit = "degC",
	  .what = "temperature forecast error sd, 0 to 50 degC (default reach.noise_temp)" },
	CMD_OPT_SEED,
	CMD_OPT_END
};

const struct cmd_entry cmd_reach_entry = {
	.name = "reach",
	.usage = "DIST",
	.summary = "the probability of arriving DIST away with at least X % left (Monte Carlo)",
	.help = "Will I make it? n=N futures (default reach.futures, 1000), each with its own\n"
	    "random stream from seed=N: the ambient temperature temp=T (default dte.hist_temp)\n"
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
	.minargs = 1, .maxargs = 2,	/* "120 km" is two words */
	.opts = reach_opts, .flags = CMD_AS, .run = cmd_reach_run,
};
