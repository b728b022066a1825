/* curve: consumption versus speed (Figs. 7.3a, 7.5) and terminal velocity (Fig. 2.10). */
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "design.h"
#include "part1.h"

#define AUX_MAX 32

/* Reads option key as a quantity, keeping *v when absent. */
static int
opt(struct session *s, const struct args *a, const char *key, enum ev_quantity q,
    const char *unit, double *v)
{
	return args_opt_quantity(s, a, key, q, unit, v) < 0 ? -1 : 0;
}

static int
cmd_curve_exec(struct session *s, int argc, char **argv)
{
	struct ev_run *r;
	struct ev_err err;
	struct args a;
	size_t i;

	if (strcmp(argv[1], "consumption") == 0) {
		double aux[AUX_MAX], from = 10 / 3.6, to = 200 / 3.6, step = 1 / 3.6;
		const char *list;
		int naux = 0;

		if (args_parse(s, argc - 1, argv + 1, "aux|from|to|step", &a) != 0)
			return -1;
		if (a.npos != 0)
			return sess_error(s, "usage: curve consumption [aux=P1,P2,...] [from=V] [to=V] [step=V]");
		if (opt(s, &a, "from", Q_SPEED, "km/h", &from) || opt(s, &a, "to", Q_SPEED,
		    "km/h", &to) || opt(s, &a, "step", Q_SPEED, "km/h", &step))
			return -1;
		list = args_get(&a, "aux");
		if (list == NULL)
			aux[naux++] = par(&s->par, P_AUX_POWER);
		else {
			char *copy = xstrdup(list), *save = NULL, *tok;

			for (tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
				if (naux == AUX_MAX) {
					free(copy);
					return sess_error(s, "aux: at most %d loads", AUX_MAX);
				}
				if (units_parse(tok, NULL, Q_POWER, "W", &aux[naux], &err) != 0 ||
				    aux[naux] < 0) {
					free(copy);
					return sess_error(s, "aux: \"%s\": expected a power >= 0 (W)", tok);
				}
				naux++;
			}
			free(copy);
			if (naux == 0)
				return sess_error(s, "aux: expected P1,P2,... (W)");
		}
		if (ev_curve_consumption(&s->par, aux, naux, from, to, step, sess_title(s), &r,
		    &err) != 0)
			return sess_error(s, "%s", err.msg);
	} else if (strcmp(argv[1], "terminal") == 0) {
		double from = 0, to = 20, step = 0.5;

		if (args_parse(s, argc - 1, argv + 1, "from|to|step", &a) != 0)
			return -1;
		if (a.npos != 0)
			return sess_error(s, "usage: curve terminal [from=DEG] [to=DEG] [step=DEG]");
		if (opt(s, &a, "from", Q_NONE, "", &from) || opt(s, &a, "to", Q_NONE, "", &to) ||
		    opt(s, &a, "step", Q_NONE, "", &step))
			return -1;
		if (ev_curve_terminal(&s->par, from, to, step, sess_title(s), &r, &err) != 0)
			return sess_error(s, "%s", err.msg);
	} else
		return sess_error(s, "unknown curve \"%s\"; expected consumption or terminal",
		    argv[1]);
	if (sess_put_run(s, r, a.as) != 0)
		return -1;
	r = s->runs.last;
	for (i = 0; i < r->nsc; i++)
		sess_print_scalar(s, &r->sc[i], 1);
	return 0;
}

const struct cmd_entry cmd_curve_entry = {
	.name = "curve",
	.usage = "consumption [aux=P1,P2,...] [from=V] [to=V] [step=V]|terminal [from=DEG] [to=DEG] [step=DEG]",
	.summary = "energy per distance versus speed, or coasting terminal velocity versus grade",
	.help = "consumption: battery energy per km at constant speed on a level road (the\n"
	    "grade parameter applies) from 10 to 200 km/h by 1 km/h, one curve per auxiliary\n"
	    "load (aux=0,500,2000 in W; default the aux_power parameter). Series v and\n"
	    "wh_per_km_aux_<W>W; results v_opt_kmh_aux_<W>W, the range-optimal speed, and\n"
	    "wh_per_km_min_aux_<W>W. terminal: the speed a coasting vehicle settles at on a\n"
	    "downhill of 0-20 degrees by 0.5 (Fig. 2.10): series grade_deg, v_terminal.",
	.minargs = 1, .maxargs = 6,
	.complete = { "consumption|terminal", "aux=|from=|to=|step=" },
	.exec = cmd_curve_exec,
};
