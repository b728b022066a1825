/* vstar: the range-optimal cruising speed against the auxiliary load. */
#include <math.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte-session.h"
#include "vstar.h"

static const char *const shown[] = { "aux_W", "temp_degC", "v_star_kmh", "range_km",
    "wh_per_km", "infeasible_points" };

static int
cmd_vstar_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *va = args_opt(a, "aux"), *vt = args_opt(a, "temp"), *v;
	double aux = va ? va->v : par(&s->par, P_AUX_POWER), temp = vt ? vt->v : 0, to, step;
	struct ev_run *r;
	size_t i;

	if (va && vt)
		return sess_error(s, "vstar: give aux=P or temp=T (the load at that ambient "
		    "temperature), not both");
	if (va && !(aux >= 0 && aux <= 1e6))
		return sess_error(s, "aux: expected a power in [0, 1000] kW");
	if (vt) {
		struct dte_conf c;

		if (dte_conf_init(&c, &s->par, &s->err) != 0)
			return sess_fail(s);
		aux = dte_aux_power(&c, temp);	/* the auxiliary model of Fig. 6.13 */
		ev_vehicle_free(&c.veh);
	}
	/* The default series reaches twice the load, within the 1000 kW that to= takes. */
	to = (v = args_opt(a, "to")) ? v->v : fmin(fmax(5000, 2 * aux), 1e6);
	step = (v = args_opt(a, "step")) ? v->v : to / 50;
	if (!(to > 0 && to <= 1e6) || !(step > 0) || to / step > 10000)
		return sess_error(s, "vstar: expected 0 < to <= 1000 kW and 0 < step with at most "
		    "10000 loads");
	if (ev_vstar_run(&s->par, aux, to, step, sess_title(s), &r, &s->err) != 0)
		return sess_fail(s);
	if (vt)
		run_set(r, "temp_degC", temp, "degC");
	if (sess_put_run(s, r, a->as) != 0)
		return -1;
	r = s->runs.last;
	/* An echo of kept results, as every run prints it (-q hides it); the Fig. 7.5
	 * family (aux_0_W ...) stays in `results`. */
	for (i = 0; i < sizeof shown / sizeof shown[0]; i++)
		if (run_get(r, shown[i]) != NULL)
			sess_print_scalar(s, run_get(r, shown[i]), 1);
	return 0;
}

static const struct cmd_opt vstar_opts[] = {
	{ .key = "aux", .meta = "P", .type = OPT_QUANTITY, .q = Q_POWER, .unit = "W",
	  .what = "auxiliary load (default aux_power)" },
	{ .key = "temp", .meta = "T", .type = OPT_CUSTOM, .parse = dte_opt_temp,
	  .what = "ambient temperature: the load of the aux model there, -40 to 60 degC" },
	{ .key = "to", .meta = "P", .type = OPT_QUANTITY, .q = Q_POWER, .unit = "W",
	  .what = "largest load of the series (default max(5 kW, 2 aux))" },
	{ .key = "step", .meta = "P", .type = OPT_QUANTITY, .q = Q_POWER, .unit = "W",
	  .what = "load step of the series (default to/50)" },
	CMD_OPT_END
};

const struct cmd_entry cmd_vstar_entry = {
	.name = "vstar",
	.summary = "the range-optimal cruising speed v* and the range at it, against auxiliary load",
	.help = "v* = argmin (P_drive(v) + P_aux) / v: the constant speed on a level road that\n"
	    "uses the least battery energy per km (backward model, battery losses included)\n"
	    "at the auxiliary load aux=P (default aux_power) or at the load of the auxiliary\n"
	    "model at ambient temp=T (aux_power + aux.per_degc |T - aux.t_comfort|), at\n"
	    "soc_init. Results aux_W, v_star_kmh, range_km (at v* from soc_init down to\n"
	    "soc_min) and wh_per_km. Series aux (0 to to=P, default max(5 kW, 2 aux), by\n"
	    "step=P, default to/50), v_star, range and wh_per_km; and v with wh_per_km_0..3\n"
	    "at the loads 0, to/4, to/2 and to (thesis Fig. 7.5's form; results aux_K_W,\n"
	    "v_star_kmh_K). The higher the load, the faster the optimum: with drag and\n"
	    "rolling only and a constant efficiency eta, v* = (eta P_aux / (rho CdA))^(1/3).\n"
	    "A load with no optimum inside 1..300 km/h (no load: crawling is best) is\n"
	    "refused. plot vstar draws both panels.",
	.minargs = 0, .maxargs = 0,
	.opts = vstar_opts, .flags = CMD_AS, .run = cmd_vstar_run,
};
