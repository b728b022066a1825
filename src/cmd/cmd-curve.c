/* curve: consumption versus speed (Figs. 7.3a, 7.5) and terminal velocity (Fig. 2.10). */
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "design.h"
#include "part1.h"

#define AUX_MAX 32

/* Reads option key (a quantity, already parsed by the template), keeping *v when absent. */
static void
opt(const struct args *a, const char *key, double *v)
{
	const struct cmd_optval *o = args_opt(a, key);

	if (o != NULL)
		*v = o->v;
}

/* Prints every result of the curve just stored. */
static int
finish(struct session *s, struct ev_run *r, const char *as)
{
	size_t i;

	if (sess_put_run(s, r, as) != 0)
		return -1;
	r = s->runs.last;
	for (i = 0; i < r->nsc; i++)
		sess_print_scalar(s, &r->sc[i], 1);
	return 0;
}

/* aux=P1,P2,...: the auxiliary loads, in W without a unit. */
static int
parse_aux(struct session *s, const char *list, double *aux, int *naux)
{
	char *copy = xstrdup(list), *save = NULL, *tok;

	*naux = 0;
	for (tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (*naux == AUX_MAX) {
			free(copy);
			return sess_error(s, "aux: at most %d loads", AUX_MAX);
		}
		if (units_parse(tok, NULL, Q_POWER, "W", &aux[*naux], &s->err) != 0 ||
		    aux[*naux] < 0) {
			/* The message names tok: write it before tok's copy is freed. */
			sess_error(s, "aux: \"%s\": expected a power >= 0 (W)", tok);
			free(copy);
			return -1;
		}
		(*naux)++;
	}
	free(copy);
	if (*naux == 0)
		return sess_error(s, "aux: expected P1,P2,... (W)");
	return 0;
}

static int
curve_consumption_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *list = args_opt(a, "aux");
	double aux[AUX_MAX], from = 10 / 3.6, to = 200 / 3.6, step = 1 / 3.6;
	struct ev_run *r;
	int naux = 0;

	opt(a, "from", &from);
	opt(a, "to", &to);
	opt(a, "step", &step);
	if (list == NULL)
		aux[naux++] = par(&s->par, P_AUX_POWER);
	else if (parse_aux(s, list->text, aux, &naux) != 0)
		return -1;
	if (ev_curve_consumption(&s->par, aux, naux, from, to, step, sess_title(s), &r,
	    &s->err) != 0)
		return sess_fail(s);
	return finish(s, r, a->as);
}

static int
curve_terminal_run(struct session *s, const struct args *a)
{
	double from = 0, to = 20, step = 0.5;
	struct ev_run *r;

	opt(a, "from", &from);
	opt(a, "to", &to);
	opt(a, "step", &step);
	if (ev_curve_terminal(&s->par, from, to, step, sess_title(s), &r, &s->err) != 0)
		return sess_fail(s);
	return finish(s, r, a->as);
}

#define SPEED_OPT(k, w) { .key = k, .meta = "V", .type = OPT_QUANTITY, .q = Q_SPEED, \
	.unit = "km/h", .what = w }
#define GRADE_OPT(k, w) { .key = k, .meta = "DEG", .type = OPT_QUANTITY, .q = Q_NONE, \
	.unit = "", .what = w }

static const struct cmd_opt consumption_opts[] = {
	{ .key = "aux", .meta = "P1,P2,...", .type = OPT_WORD,
	  .what = "auxiliary loads, one curve each (W; default aux_power)" },
	SPEED_OPT("from", "lowest speed (10 km/h)"),
	SPEED_OPT("to", "highest speed (200 km/h)"),
	SPEED_OPT("step", "speed step (1 km/h)"),
	CMD_OPT_END
};
static const struct cmd_opt terminal_opts[] = {
	GRADE_OPT("from", "smallest downhill grade, degrees (0)"),
	GRADE_OPT("to", "steepest downhill grade, degrees (20)"),
	GRADE_OPT("step", "grade step, degrees (0.5)"),
	CMD_OPT_END
};

static const struct cmd_entry curve_sub[] = {
	{ .name = "consumption", .minargs = 0, .maxargs = 0, .opts = consumption_opts,
	  .flags = CMD_AS, .run = curve_consumption_run,
	  .summary = "battery energy per km versus constant speed (Figs. 7.3a, 7.5)",
	  .help = "On a level road (the grade parameter applies) from 10 to 200 km/h by\n"
	    "1 km/h, one curve per auxiliary load (aux=0,500,2000 in W; default the\n"
	    "aux_power parameter). Series v and wh_per_km_aux_<W>W; results\n"
	    "v_opt_kmh_aux_<W>W, the range-optimal speed, and wh_per_km_min_aux_<W>W." },
	{ .name = "terminal", .minargs = 0, .maxargs = 0, .opts = terminal_opts,
	  .flags = CMD_AS, .run = curve_terminal_run,
	  .summary = "coasting terminal velocity versus downhill grade (Fig. 2.10)",
	  .help = "The speed a coasting vehicle settles at on a downhill of 0-20 degrees by\n"
	    "0.5: series grade_deg, v_terminal." },
	CMD_SUB_END
};

const struct cmd_entry cmd_curve_entry = {
	.name = "curve",
	.summary = "energy per distance versus speed, or coasting terminal velocity versus grade",
	.sub = curve_sub,
};
