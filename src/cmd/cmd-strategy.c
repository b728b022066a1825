/* strategy: the power policy that finishes the lap on the energy budget in least time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "geom.h"
#include "part1.h"
#include "result-schemas.h"
#include "strategy.h"

#define SECTOR_ITER 40		/* per-sector iterations of one strategy */
#define CURVE_ITER 12		/* ... of each budget of a curve */
#define MAX_POINTS 200

static struct course *
prepared_course(struct session *s)
{
	struct course *c = design_course(s);

	if (c != NULL && (c->zs == NULL || c->smooth != par(&s->par, P_COURSE_SMOOTH) ||
	    c->grade_max != par(&s->par, P_COURSE_GRADE_MAX)))
		course_prepare(c, par(&s->par, P_COURSE_SMOOTH), par(&s->par, P_COURSE_GRADE_MAX));
	return c;
}

/* The budget: energy=E, else the pack from soc_init to soc_min. */
static int
budget_of(struct session *s, const struct args *a, struct lap_ctx *x, double *e)
{
	const struct cmd_optval *o = args_opt(a, "energy");

	*e = o != NULL ? o->v : lap_pack_energy(x);
	if ((!(*e > 0) || !isfinite(*e)) && o != NULL)
		return sess_error(s, "energy=%s: expected an energy budget > 0 (e.g. "
		    "energy=9.8kWh)", o->text);
	if (!(*e > 0) || !isfinite(*e))
		return sess_error(s, "the pack holds no energy between soc_init and soc_min; "
		    "give the budget: energy=E (e.g. energy=9.8kWh)");
	return 0;
}

static void
print_result(struct session *s, const struct strat_result *o, struct lap_ctx *x)
{
	size_t k;

	if (!o->feasible) {
		sess_out(s, "infeasible: the budget is %.3f kWh but the lowest-energy lap (cap "
		    "%.2f kW) needs %.3f kWh: %.3f kWh missing\n", o->budget / 3.6e6,
		    o->p_emin / 1e3, o->e_min / 3.6e6, o->missing / 3.6e6);
		return;
	}
	if (o->uncapped) {
		sess_out(s, "full power fits: the lap needs %.3f kWh of the %.3f kWh budget, "
		    "lap time %.1f s (no cap)\n", o->single.energy / 3.6e6, o->budget / 3.6e6,
		    o->single.time);
		return;
	}
	sess_out(s, "single cap   %8.2f kW  lap %8.1f s  energy %.3f kWh of %.3f kWh\n",
	    o->cap / 1e3, o->single.time, o->single.energy / 3.6e6, o->budget / 3.6e6);
	sess_out(s, "sector caps            lap %8.1f s  energy %.3f kWh (%.1f s faster)\n",
	    o->sectors.time, o->sectors.energy / 3.6e6, o->single.time - o->sectors.time);
	for (k = 0; k < o->nsec && o->nsec > 1; k++)
		sess_out(s, "  %-36.36s cap %8.2f kW  %7.1f s  %.3f kWh\n", lap_sector_name(x, k),
		    o->sec_cap[k] / 1e3, o->sectors.t_sec[k], o->sectors.e_sec[k] / 3.6e6);
}

/* The results of strategy (set_results). */
static const struct run_schema_row strategy_rows[] = {
	{ "budget_kWh", "kWh", "the energy budget" },
	{ "feasible", "", "1 when some lap fits the budget" },
	{ "missing_kWh", "kWh", "infeasible: the energy the lowest-energy lap lacks" },
	{ "energy_min_kWh", "kWh", "the lowest-energy lap's energy" },
	{ "cap_kW", "kW", "the single motor-power cap that meets the budget (0: no cap)" },
	{ "time_single_s", "s", "lap time under the single cap" },
	{ "energy_single_kWh", "kWh", "lap energy under the single cap" },
	{ "lap_time_s", "s", "lap time under the per-sector caps" },
	{ "energy_kWh", "kWh", "lap energy under the per-sector caps" },
	{ "sector*_cap_kW", "kW", "the cap of sector *" },
	{ "laps_simulated", "", "laps simulated in the search" },
	RUN_SCHEMA_END
};
const struct run_schema strategy_schema = { "strategy", "the fastest lap on an energy "
	"budget: single and per-sector motor-power caps (strategy)", strategy_rows };

/* The results of strategy sprocket (its series: sprocket, lap_time_s, cap_kW, energy_kWh). */
static const struct run_schema_row sprocket_rows[] = {
	{ "best_sprocket", "", "the ratio with the fastest single-cap lap on the budget" },
	{ "best_lap_time_s", "s", "that lap's time" },
	RUN_SCHEMA_END
};
const struct run_schema sprocket_schema = { "sprocket", "the single-cap strategy of each "
	"sprocket ratio (strategy sprocket; plot sprocket)", sprocket_rows };

/* The results of strategy curve (its series: budget, time_single, time_sectors, cap). */
static const struct run_schema_row budget_rows[] = {
	{ "s_per_kWh", "s/kWh", "seconds one more kWh buys over the range (per-sector caps)" },
	RUN_SCHEMA_END
};
const struct run_schema budget_schema = { "budget", "lap time against the energy "
	"budget (strategy curve; plot budget)", budget_rows };

static void
set_results(struct ev_run *r, const struct strat_result *o)
{
	size_t k;

	run_set(r, "budget_kWh", o->budget / 3.6e6, "kWh");
	run_set(r, "feasible", o->feasible, "");
	run_set(r, "missing_kWh", o->missing / 3.6e6, "kWh");
	run_set(r, "energy_min_kWh", o->e_min / 3.6e6, "kWh");
	if (!o->feasible)
		return;
	run_set(r, "cap_kW", o->uncapped ? 0 : o->cap / 1e3, "kW");
	run_set(r, "time_single_s", o->single.time, "s");
	run_set(r, "energy_single_kWh", o->single.energy / 3.6e6, "kWh");
	run_set(r, "lap_time_s", o->sectors.time, "s");
	run_set(r, "energy_kWh", o->sectors.energy / 3.6e6, "kWh");
	for (k = 0; k < o->nsec && !o->uncapped; k++) {
		char nm[48];

		snprintf(nm, sizeof nm, "sector%zu_cap_kW", k + 1);
		run_set(r, nm, o->sec_cap[k] / 1e3, "kW");
	}
	run_set(r, "laps_simulated", (double)o->laps, "");
}

/* strategy [energy=E]: the answer, and the lap it drives kept as run strategy-lap. */
static int
solve(struct session *s, const struct args *a)
{
	struct strat_result o;
	struct lap_ctx *x;
	struct ev_run *r, *lr;
	struct course *c;
	double budget;

	if ((c = prepared_course(s)) == NULL)
		return -1;
	if ((x = lap_ctx_new(&s->par, c, 1, &s->err)) == NULL)
		return sess_fail(s);
	if (budget_of(s, a, x, &budget) != 0 ||
	    (strat_solve(x, budget, 1, SECTOR_ITER, &o, &s->err) != 0 &&
	    sess_fail(s))) {
		lap_ctx_free(x);
		return -1;
	}
	print_result(s, &o, x);
	lap_ctx_free(x);
	if (o.feasible) {
		struct lap_policy pol = { INFINITY, o.uncapped ? NULL : o.sec_cap };

		if (ev_run_lap(&s->par, c, &pol, sess_title(s), &lr, &s->err) != 0)
			return sess_fail(s);
		if (sess_put_run(s, lr, "strategy-lap") != 0)
			return -1;
	}
	r = run_new("strategy", sess_title(s));
	run_use_schema(r, &strategy_schema);
	set_results(r, &o);
	return sess_put_run(s, r, a->as);
}

/* Reads FROM TO STEP (numbers in unit defunit of quantity q) from positional *i. */
static int
range3(struct session *s, const struct args *a, int *i, enum ev_quantity q,
    const char *unit, double v[3])
{
	int j;

	for (j = 0; j < 3; j++)
		if (args_quantity(s, a, i, q, unit, j == 0 ? "FROM" : j == 1 ? "TO" : "STEP",
		    &v[j]) != 0)
			return -1;
	if (*i != a->npos)
		return args_usage_error(s, a, "too many arguments");
	if (!(v[2] > 0) || !(v[1] >= v[0]) || (v[1] - v[0]) / v[2] > MAX_POINTS)
		return sess_error(s, "expected FROM <= TO and 0 < STEP, at most %d points",
		    MAX_POINTS);
	return 0;
}

/* strategy sprocket FROM TO STEP: the best single-cap lap of each ratio. */
static int
sprockets(struct session *s, const struct args *a)
{
	double v[3], z, best_t = INFINITY, best_z = 0, keep = par(&s->par, P_SPROCKET);
	struct ev_series *sz, *st, *sc, *se;
	struct course *c;
	struct ev_run *r;
	int i = 0, rc = 0;
	long n;

	if (range3(s, a, &i, Q_NONE, "", v) != 0)
		return -1;
	if ((c = prepared_course(s)) == NULL)
		return -1;
	r = run_new("sprocket", sess_title(s));
	run_use_schema(r, &sprocket_schema);
	r->se = xgrow(r->se, &r->capse, 4, sizeof *r->se);
	sz = run_series(r, "sprocket", "");
	st = run_series(r, "lap_time_s", "s");
	sc = run_series(r, "cap_kW", "kW");
	se = run_series(r, "energy_kWh", "kWh");
	sess_out(s, "sprocket\tlap_time_s\tcap_kW\tenergy_kWh\n");
	for (n = 0; (z = v[0] + (double)n * v[2]) <= v[1] * (1 + 1e-12); n++) {
		struct strat_result o;
		struct lap_ctx *x;
		double budget;

		if (params_set_si(&s->par, P_SPROCKET, z, &s->err) != 0 ||
		    (x = lap_ctx_new(&s->par, c, 1, &s->err)) == NULL) {
			rc = sess_fail(s);
			break;
		}
		if (budget_of(s, a, x, &budget) != 0 ||
		    strat_solve(x, budget, 0, 0, &o, &s->err) != 0) {
			lap_ctx_free(x);
			rc = sess_interrupted(s) ? sess_error(s, "interrupted") : -1;
			break;
		}
		lap_ctx_free(x);
		series_push(sz, z);
		series_push(st, o.feasible ? o.single.time : 0);
		series_push(sc, o.feasible && !o.uncapped ? o.cap / 1e3 : 0);
		series_push(se, o.feasible ? o.single.energy / 3.6e6 : 0);
		if (o.feasible && o.uncapped)	/* the series keeps 0, the table says it */
			sess_out(s, "%g\t%.1f\tnone\t%.3f\n", z, o.single.time,
			    o.single.energy / 3.6e6);
		else if (o.feasible)
			sess_out(s, "%g\t%.1f\t%.2f\t%.3f\n", z, o.single.time, o.cap / 1e3,
			    o.single.energy / 3.6e6);
		else
			sess_out(s, "%g\tinfeasible (%.3f kWh missing)\n", z, o.missing / 3.6e6);
		if (o.feasible && o.single.time < best_t) {
			best_t = o.single.time;
			best_z = z;
		}
	}
	params_set_si(&s->par, P_SPROCKET, keep, &s->err);
	if (rc != 0) {
		run_free(r);
		return rc;
	}
	if (best_z > 0) {
		sess_out(s, "best sprocket %g: lap %.1f s\n", best_z, best_t);
		run_set(r, "best_sprocket", best_z, "");
		run_set(r, "best_lap_time_s", best_t, "s");
	}
	return sess_put_run(s, r, a->as);
}

/* strategy curve FROM TO STEP: lap time against the energy budget. */
static int
curve(struct session *s, const struct args *a)
{
	struct ev_series *sb, *s1, *s2, *sc;
	struct lap_ctx *x;
	struct course *c;
	struct ev_run *r;
	double v[3], e;
	int i = 0;
	long n;

	if (range3(s, a, &i, Q_ENERGY, "kWh", v) != 0)
		return -1;
	if ((c = prepared_course(s)) == NULL)
		return -1;
	if ((x = lap_ctx_new(&s->par, c, 1, &s->err)) == NULL)
		return sess_fail(s);
	r = run_new("budget", sess_title(s));
	run_use_schema(r, &budget_schema);
	r->se = xgrow(r->se, &r->capse, 4, sizeof *r->se);
	sb = run_series(r, "budget", "kWh");
	s1 = run_series(r, "time_single", "s");
	s2 = run_series(r, "time_sectors", "s");
	sc = run_series(r, "cap", "kW");
	sess_out(s, "budget_kWh\ttime_single_s\ttime_sectors_s\tcap_kW\n");
	for (n = 0; (e = v[0] + (double)n * v[2]) <= v[1] * (1 + 1e-12); n++) {
		struct strat_result o;

		if (strat_solve(x, e, 1, CURVE_ITER, &o, &s->err) != 0) {
			lap_ctx_free(x);
			run_free(r);
			return sess_fail(s);
		}
		if (!o.feasible) {
			sess_out(s, "%g\tinfeasible (%.3f kWh missing)\n", e / 3.6e6,
			    o.missing / 3.6e6);
			continue;
		}
		series_push(sb, e / 3.6e6);
		series_push(s1, o.single.time);
		series_push(s2, o.sectors.time);
		series_push(sc, o.uncapped ? 0 : o.cap / 1e3);
		if (o.uncapped)
			sess_out(s, "%g\t%.1f\t%.1f\tnone\n", e / 3.6e6, o.single.time,
			    o.sectors.time);
		else
			sess_out(s, "%g\t%.1f\t%.1f\t%.2f\n", e / 3.6e6, o.single.time,
			    o.sectors.time, o.cap / 1e3);
	}
	lap_ctx_free(x);
	if (sb->n >= 2)
		run_set(r, "s_per_kWh", -(s2->v[sb->n - 1] - s2->v[0]) /
		    (sb->v[sb->n - 1] - sb->v[0]), "s/kWh");
	return sess_put_run(s, r, a->as);
}

static const struct cmd_opt energy_opts[] = {
	{ .key = "energy", .meta = "E", .type = OPT_QUANTITY, .q = Q_ENERGY, .unit = "kWh",
	  .what = "the energy budget (default the pack from soc_init to soc_min)" },
	CMD_OPT_END
};

/* strategy alone solves for the budget; sprocket and curve are sub-command rows. */
static const struct cmd_entry strategy_sub[] = {
	/* minargs 0: a missing bound gets range3's "expected STEP". */
	{ .name = "sprocket", .usage = "FROM TO STEP", .minargs = 0, .maxargs = 3,
	  .opts = energy_opts, .flags = CMD_AS, .run = sprockets,
	  .summary = "the single-cap strategy of each sprocket ratio, and the best one",
	  .help = "Sprocket ratios FROM to TO by STEP (plot sprocket). A ratio whose\n"
	    "full-power lap fits the budget needs no cap: its cap_kW is none (0 in the\n"
	    "series)." },
	{ .name = "curve", .usage = "FROM TO STEP", .minargs = 0, .maxargs = 6,
	  .flags = CMD_AS, .complete = { "", "@unit:energy" }, .run = curve,
	  .summary = "lap time against the energy budget, single and per-sector caps",
	  .help = "Budgets FROM to TO by STEP in kWh (or with units: 5 kWh 10 kWh 1 kWh);\n"
	    "results include s_per_kWh, the seconds one more kWh buys over the range\n"
	    "(plot budget). A budget the full-power lap fits needs no cap: cap_kW none\n"
	    "(0 in the series)." },
	CMD_SUB_END
};

const struct cmd_entry cmd_strategy_entry = {
	.name = "strategy",
	.summary = "fastest lap on an energy budget: motor power caps, best sprocket, time vs budget",
	.help = "The budget is energy=E, or the pack's usable energy from soc_init down to\n"
	    "soc_min; the lap's energy is energy_kWh of lap (drawn from the cells). With no\n"
	    "words: the single motor-power cap whose lap just meets the budget (bisection;\n"
	    "the lap energy grows with the cap), then per-sector caps over the course's\n"
	    "sectors: energy moves from the sector where a kWh buys the fewest seconds to\n"
	    "the one where it buys the most, until the marginal times per energy agree; a\n"
	    "move is kept only when the lap gets faster, so the result is never slower than\n"
	    "the single cap. A budget below the lowest-energy lap is reported as infeasible\n"
	    "with the energy missing. Results budget_kWh feasible missing_kWh energy_min_kWh\n"
	    "cap_kW time_single_s energy_single_kWh lap_time_s energy_kWh sectorN_cap_kW;\n"
	    "the lap under the per-sector caps is kept as run strategy-lap (plot lap from\n"
	    "strategy-lap).",
	.minargs = 0, .maxargs = 0,
	.opts = energy_opts, .flags = CMD_AS, .run = solve,
	.sub = strategy_sub,
};
