/* discharge: one full-battery discharge of the current vehicle (thesis Sec. 6.4). */
#include <math.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte-session.h"
#include "result-schemas.h"

static const struct run_schema_row discharge_rows[] = {
	{ "seed", "", "the seed of the drive" },
	{ "temp_degC", "degC", "the outside temperature" },
	{ "distance_km", "km", "distance driven until the pack was empty (the true DTE)" },
	{ "duration_h", "h", "time taken" },
	{ "usable_energy_kWh", "kWh", "usable pack energy at the start" },
	{ "energy_kWh", "kWh", "battery energy used" },
	{ "energy_balance_kWh", "kWh", "sum of the energy terms less energy used (0 when balanced)" },
	{ "aux_energy_kWh", "kWh", "auxiliary energy" },
	{ "wh_per_km", "Wh/km", "energy_kWh over the distance" },
	{ "aux_kW", "kW", "auxiliary power at that temperature" },
	{ "v_mean_kmh", "km/h", "average speed" },
	{ "idle_pct", "%", "share of time idle" },
	{ "city_frac", "", "share of the drive in city cycles or segments" },
	{ "soc_end_pct", "%", "state of charge at the end" },
	{ "infeasible_steps", "", "steps the motor or battery could not deliver" },
	RUN_SCHEMA_END
};
const struct run_schema discharge_schema = { "discharge", "one sedan discharge to "
	"empty (dte discharge)", discharge_rows };

static int
cmd_discharge_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *topt = args_opt(a, "temp");
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct dte_trace tr;
	struct ev_run *run;
	struct ev_series *se[12];
	static const char *const names[12] = { "t", "x", "v", "e_b", "soc", "p_b", "p_aux",
	    "temp", "idle", "dte_true", "mode", "segment" };
	static const char *const units[12] = { "s", "km", "km/h", "kWh", "%", "kW", "kW",
	    "degC", "1", "km", "1", "1" };
	double temp = topt ? topt->v : 0, xf, e_kwh;
	int have_temp = topt != NULL, i;
	uint64_t seed;
	size_t k;

	dte_session_seed(s, args_opt(a, "seed"), &seed);
	if (dte_session_conf(s, &c, &o) != 0 || dte_open_source(s, &sk) != 0)
		return -1;
	memset(&tr, 0, sizeof tr);
	tr.record = 1;
	if (dte_actual(&c, &sk, NULL, &o, seed, 0, have_temp ? &temp : NULL, &tr, NULL, NULL,
	    &s->err) != 0) {
		dte_trace_free(&tr);
		return sess_fail(s);
	}
	run = run_new("discharge", sess_title(s));
	run_use_schema(run, &discharge_schema);
	for (i = 0; i < 12; i++)
		run_series(run, names[i], units[i]);
	for (i = 0; i < 12; i++) {	/* after creating: the array may have moved */
		se[i] = run_series_find(run, names[i]);
		series_reserve(se[i], tr.n);
	}
	xf = tr.x[tr.n - 1];
	for (k = 0; k < tr.n; k++) {
		series_push(se[0], tr.t[k]);
		series_push(se[1], tr.x[k] / 1e3);
		series_push(se[2], tr.v_s[k] * 3.6);
		series_push(se[3], tr.eb[k] / 3.6e6);
		series_push(se[4], 100 * tr.eb[k] / tr.e0);	/* eq. 7.24 */
		series_push(se[5], tr.pb_s[k] / 1e3);
		series_push(se[6], tr.paux_s[k] / 1e3);
		series_push(se[7], tr.temp);
		series_push(se[8], k > 0 && tr.idle[k] > tr.idle[k - 1]);
		series_push(se[9], (xf - tr.x[k]) / 1e3);	/* eq. 7.3 */
		series_push(se[10], tr.mode_s[k]);
		series_push(se[11], tr.seg_s[k]);
	}
	e_kwh = tr.en.e_bn / 3.6e6;
	run_set(run, "seed", (double)seed, "");
	run_set(run, "temp_degC", tr.temp, "degC");
	run_set(run, "distance_km", xf / 1e3, "km");
	run_set(run, "duration_h", tr.t[tr.n - 1] / 3600, "h");
	run_set(run, "usable_energy_kWh", tr.e0 / 3.6e6, "kWh");
	run_set(run, "energy_kWh", e_kwh, "kWh");
	run_set(run, "energy_balance_kWh", (ev_energy_sum(&tr.en) - tr.en.e_bn) / 3.6e6, "kWh");
	run_set(run, "aux_energy_kWh", tr.en.e_aux / 3.6e6, "kWh");
	run_set(run, "wh_per_km", e_kwh * 1e6 / xf, "Wh/km");
	run_set(run, "aux_kW", dte_aux_power(&c, tr.temp) / 1e3, "kW");
	run_set(run, "v_mean_kmh", xf / tr.t[tr.n - 1] * 3.6, "km/h");
	run_set(run, "idle_pct", 100 * tr.idle[tr.n - 1] / tr.t[tr.n - 1], "%");
	if (tr.city_frac >= 0)
		run_set(run, "city_frac", tr.city_frac, "");
	run_set(run, "soc_end_pct", 100 * tr.en.soc, "%");
	run_set(run, "infeasible_steps", (double)tr.infeasible, "");
	sess_out(s, "discharge at %.1f degC (seed %llu%s, %s): %.1f km in %.2f h, %.1f Wh/km, "
	    "aux %.2f kW, idle %.1f %%\n", tr.temp, (unsigned long long)seed,
	    dte_seed_origin(s, args_opt(a, "seed")), sk.name, xf / 1e3,
	    tr.t[tr.n - 1] / 3600, e_kwh * 1e6 / xf, dte_aux_power(&c, tr.temp) / 1e3,
	    100 * tr.idle[tr.n - 1] / tr.t[tr.n - 1]);
	if (tr.infeasible > 0)
		sess_info(s, "%ld infeasible steps (the vehicle could not follow the profile)\n",
		    tr.infeasible);
	dte_trace_free(&tr);
	return sess_put_run(s, run, a->as);
}

/* A command without sub-commands can use an options template too. */
static const struct cmd_opt discharge_opts[] = { DTE_OPT_TEMP, CMD_OPT_SEED, CMD_OPT_END };

const struct cmd_entry cmd_discharge_entry = {
	.name = "discharge",
	.summary = "simulate one full-battery discharge of the current vehicle",
	.help = "Drives the current vehicle (any preset; the DTE work uses vehicle use\n"
	    "sedan-ev) from 100 % to soc_min along a stochastic 1 Hz profile with a random\n"
	    "city/highway/aggressive mix per discharge (dte.source: the Markov generator,\n"
	    "or a random mix of standard cycles) at a constant ambient temperature\n"
	    "(default: random in dte.temp_lo..dte.temp_hi). The auxiliary load is aux_power\n"
	    "+ aux.per_degc |T - aux.t_comfort| (Fig. 6.13). E_b is the energy left in the\n"
	    "cells, SOC = 100 E_b/E_b(t0) (eq. 7.24), dte_true = x(t_f) - x(t) (eq. 7.3).\n"
	    "The same seed gives the discharge that dte run seed=N evaluates.\n"
	    "Series: t, x, v, e_b, soc, p_b, p_aux, temp, idle, dte_true, mode, segment.",
	.minargs = 0, .maxargs = 0,
	.opts = discharge_opts, .flags = CMD_AS,
	.run = cmd_discharge_run,
};
