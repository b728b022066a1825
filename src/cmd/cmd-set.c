/* set, show, reset: the parameter registry at the command line. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"

/*
 * Parameters read only under a choice of another: set while the other says
 * otherwise, they change no number (a sweep of loss_c under constant losses
 * prints one value), so the note names the switch. Only for a command typed or
 * given with -e: a vehicle file or script may well set the switch a line later.
 */
static const struct {
	int id, when, choice;
} read_only_under[] = {
	{ P_LOSS_KC, P_MOTOR_LOSSES, PC_MOTOR_LOSSES_COEFFICIENTS },
	{ P_LOSS_KI, P_MOTOR_LOSSES, PC_MOTOR_LOSSES_COEFFICIENTS },
	{ P_LOSS_KW, P_MOTOR_LOSSES, PC_MOTOR_LOSSES_COEFFICIENTS },
	{ P_LOSS_C, P_MOTOR_LOSSES, PC_MOTOR_LOSSES_COEFFICIENTS },
	{ P_AUX_PER_DEGC_COOL, P_AUX_SHAPE, PC_AUX_SHAPE_TWO_SLOPE },
};

static void
note_unread(struct session *s, int id)
{
	size_t i;
	char now[64], need[64];

	if (s->depth > 0)
		return;
	for (i = 0; i < sizeof read_only_under / sizeof read_only_under[0]; i++)
		if (read_only_under[i].id == id &&
		    par(&s->par, read_only_under[i].when) != read_only_under[i].choice) {
			int w = read_only_under[i].when;

			params_choice(w, read_only_under[i].choice, need, sizeof need);
			params_choice(w, (int)par(&s->par, w), now, sizeof now);
			sess_info(s, "note: %s is read only with %s %s (now %s): set %s %s\n",
			    param_table[id].name, param_table[w].name, need, now,
			    param_table[w].name, need);
		}
}

static int
cmd_set_exec(struct session *s, int argc, char **argv)
{
	int id = param_find(argv[1]);

	if (id < 0)
		return sess_error(s, "unknown parameter \"%s\" (show all lists them)", argv[1]);
	if (params_set(&s->par, id, argv[2], argc > 3 ? argv[3] : NULL, &s->err) != 0)
		return sess_fail(s);
	/*
	 * A state of charge is in per cent, efficiencies (eta_d 0.95) are fractions: a
	 * bare 0.9 for soc_init is 0.9 %, almost empty. Taken as written, with a note.
	 */
	if (argc == 3 && strstr(param_table[id].name, "soc") != NULL &&
	    strcmp(param_table[id].unit, "%") == 0 &&
	    strspn(argv[2], "0123456789.eE+-") == strlen(argv[2]) &&
	    params_display(&s->par, id) > 0 && params_display(&s->par, id) <= 1)
		sess_info(s, "note: %s %s is read as %g %% (a bare number is in per cent "
		    "here); for %g %% write %g\n", param_table[id].name, argv[2],
		    params_display(&s->par, id), 100 * params_display(&s->par, id),
		    100 * params_display(&s->par, id));
	note_unread(s, id);
	return 0;
}

const struct cmd_entry cmd_set_entry = {
	.name = "set",
	.usage = "NAME VALUE [UNIT]",
	.summary = "set a parameter (refused with its valid range when out of bounds)",
	.help = "VALUE may carry its unit (311kg, 150 km/h, 27:00, 53/16, 95 %); without\n"
	    "one it is read in the parameter's display unit (see show). A unit of the\n"
	    "wrong quantity, a malformed number or a value outside the bounds is refused\n"
	    "and the parameter keeps its value. Tables are quoted: set ocv_curve \"0:3 100:3.4\".\n"
	    "A state of charge is in per cent (set soc_init 90), efficiencies are fractions\n"
	    "(set eta_d 0.95 or 95 %): a bare soc value of 1 or less gets a note. So does a\n"
	    "parameter typed or given with -e while another's choice leaves it unread\n"
	    "(loss_kc, loss_ki, loss_kw, loss_c need motor_losses coefficients;\n"
	    "aux.per_degc_cool needs aux.shape two-slope).",
	.minargs = 2, .maxargs = 3,
	.complete = { "@param", "", "@unit" },
	.exec = cmd_set_exec,
};

static void
show_one(struct session *s, int id)
{
	char *v = params_format_alloc(&s->par, id, 0);

	sess_out(s, "%s %s\n", param_table[id].name, v);
	free(v);
}

/* Runs fn on each parameter selected by word: a name, a group or "all". */
static int
select_params(struct session *s, const char *word,
    void (*fn)(struct session *, int))
{
	int i, id, any = 0;

	if (word == NULL || strcmp(word, "all") == 0) {
		for (i = 0; i < P__COUNT; i++)
			fn(s, i);
		return 0;
	}
	id = param_find(word);
	if (id >= 0) {
		fn(s, id);
		return 0;
	}
	for (i = 0; i < P__COUNT; i++)
		if (strcmp(param_table[i].group, word) == 0) {
			fn(s, i);
			any = 1;
		}
	if (!any)
		return sess_error(s, "\"%s\" is neither a parameter nor a group "
		    "(show all lists them)", word);
	return 0;
}

static int
cmd_show_exec(struct session *s, int argc, char **argv)
{
	return select_params(s, argc > 1 ? argv[1] : NULL, show_one);
}

const struct cmd_entry cmd_show_entry = {
	.name = "show",
	.usage = "[NAME|GROUP|all]",
	.summary = "print parameters as \"name value unit\"",
	.help = "Groups: vehicle, road, drivetrain, motor, controller, battery, aux, sim,\n"
	    "and those of the runs, the Markov model, DTE and plots. Without an argument,\n"
	    "every parameter.",
	.minargs = 0, .maxargs = 1,
	.complete = { "@param @group all" },
	.exec = cmd_show_exec,
};

static void
reset_one(struct session *s, int id)
{
	params_reset(&s->par, id);
}

static int
cmd_reset_exec(struct session *s, int argc, char **argv)
{
	return select_params(s, argc > 1 ? argv[1] : NULL, reset_one);
}

const struct cmd_entry cmd_reset_entry = {
	.name = "reset",
	.usage = "[NAME|GROUP|all]",
	.summary = "restore parameters to their built-in defaults",
	.minargs = 0, .maxargs = 1,
	.complete = { "@param @group all" },
	.exec = cmd_reset_exec,
};
