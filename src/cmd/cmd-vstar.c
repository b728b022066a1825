/* vstar: the range-optimal cruising speed against the auxiliary load (issue 20). */
#include <math.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "dte.h"
#include "vstar.h"

static const char *const shown[] = { "aux_W", "temp_degC", "v_star_kmh", "range_km",
    "wh_per_km", "infeasible_points" };

static int
cmd_vstar_exec(struct session *s, int argc, char **argv)
{
	double aux = par(&s->par, P_AUX_POWER), temp = 0, to, step;
	struct ev_run *r;
	struct ev_err err;
	struct args a;
	int have_aux, have_temp, have_to, have_step;
	size_t i;

	if (args_parse(s, argc, argv, "aux|temp|to|step", &a) != 0)
		return -1;
	if (a.npos != 0)
		return sess_error(s, "usage: vstar [aux=P | temp=T] [to=P] [step=P] [as NAME]");
	if ((have_aux = args_opt_quantity(s, &a, "aux", Q_POWER, "W", &aux)) < 0 ||
	    (have_temp = args_opt_quantity(s, &a, "temp", Q_TEMP, "degC", &temp)) < 0)
		return -1;
	if (have_aux && have_temp)
		return sess_error(s, "vstar: give aux=P or temp=T (the load at that ambient "
		    "temperature), not both");
	if (have_aux && !(aux >= 0 && aux <= 1e6))
		return sess_error(s, "aux: expected a power in [0, 1000] kW");
	if (have_temp) {
		struct dte_conf c;

		if (temp < -40 || temp > 60)
			return sess_error(s, "temp: expected an ambient temperature in [-40, 60] degC");
		if (dte_conf_init(&c, &s->par, &err) != 0)
			return sess_error(s, "%s", err.msg);
		aux = dte_aux_power(&c, temp);	/* the auxiliary model of Fig. 6.13 */
		ev_vehicle_free(&c.veh);
	}
	to = fmax(5000, 2 * aux);
	if ((have_to = args_opt_quantity(s, &a, "to", Q_POWER, "W", &to)) < 0)
		return -1;
	step = to / 50;
	if ((have_step = args_opt_quantity(s, &a, "step", Q_POWER, "W", &step)) < 0)
		return -1;
	if (!(to > 0 && to <= 1e6) || !(step > 0) || to / step > 10000)
		return sess_error(s, "vstar: expected 0 < to <= 1000 kW and 0 < step with at most "
		    "10000 loads");
	(void)have_to;
	(void)have_step;
	if (ev_vstar_run(&s->par, aux, to, step, sess_title(s), &r, &err) != 0)
		return sess_error(s, "%s", err.msg);
	if (have_temp)
		run_set(r, "temp_degC", temp, "degC");
	if (sess_put_run(s, r, a.as) != 0)
		return -1;
	r = s->runs.last;
	/* The Fig. 7.5 family's results (aux_0_W ...) stay in `results`. */
	for (i = 0; i < sizeof shown / sizeof shown[0]; i++)
		if (run_get(r, shown[i]) != NULL)
			sess_print_scalar(s, run_get(r, shown[i]), 0);
	return 0;
}

const struct cmd_entry cmd_vstar_entry = {
	.name = "vstar",
	.usage = "[aux=P | temp=T] [to=P] [step=P]",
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
	.minargs = 0, .maxargs = 6,
	.complete = { "aux=|temp=|to=|step=" },
	.exec = cmd_vstar_exec,
};
