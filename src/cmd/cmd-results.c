/* results, result, runs: the results registry at the command line. */
#include <string.h>

#include "cmd.h"

/* The run named by "from RUN" (argv[i] == "from"), or the last run. */
static struct ev_run *
pick_run(struct session *s, const char *name)
{
	struct ev_run *r;

	if (name == NULL) {
		if (s->runs.last == NULL)
			sess_error(s, "no run yet (try run fullthrottle)");
		return s->runs.last;
	}
	r = runs_find(&s->runs, name);
	if (r == NULL)
		sess_error(s, "no run called \"%s\" (runs lists them)", name);
	return r;
}

static int
cmd_results_exec(struct session *s, int argc, char **argv)
{
	struct ev_run *r = pick_run(s, argc > 1 ? argv[argc - 1] : NULL);
	size_t i;

	if (argc == 3 && strcmp(argv[1], "from") != 0)
		return sess_error(s, "usage: results [[from] RUN]");
	if (r == NULL)
		return -1;
	for (i = 0; i < r->nsc; i++)
		sess_print_scalar(s, &r->sc[i], 0);
	return 0;
}

const struct cmd_entry cmd_results_entry = {
	.name = "results",
	.usage = "[[from] RUN]",
	.summary = "print the scalar results of the last (or a named) run",
	.minargs = 0, .maxargs = 2,
	.complete = { "from @run", "@run" },
	.exec = cmd_results_exec,
};

static int
cmd_result_exec(struct session *s, int argc, char **argv)
{
	const struct ev_scalar *sc;
	struct ev_run *r;
	char num[48];

	if (argc == 3 || (argc == 4 && strcmp(argv[2], "from") != 0))
		return sess_error(s, "usage: result NAME [from RUN]");
	r = pick_run(s, argc == 4 ? argv[3] : NULL);
	if (r == NULL)
		return -1;
	sc = run_get(r, argv[1]);
	if (sc == NULL)
		return sess_error(s, "run \"%s\" has no result \"%s\" (results lists them)",
		    r->name, argv[1]);
	units_fmt(num, sizeof num, sc->v);
	sess_out(s, "%s\n", num);
	return 0;
}

const struct cmd_entry cmd_result_entry = {
	.name = "result",
	.usage = "NAME [from RUN]",
	.summary = "print one result as a bare number (for scripts and tests)",
	.minargs = 1, .maxargs = 3,
	.complete = { "@result", "from", "@run" },
	.exec = cmd_result_exec,
};

static int
cmd_runs_exec(struct session *s, int argc, char **argv)
{
	size_t i, j;

	(void)argc;
	(void)argv;
	if (s->runs.n == 0)
		sess_info(s, "no runs yet\n");
	for (i = 0; i < s->runs.n; i++) {
		struct ev_run *r = s->runs.v[i];

		sess_out(s, "%s%s (%s): %zu results, series:", r->name,
		    r == s->runs.last ? " [last]" : "", r->kind, r->nsc);
		for (j = 0; j < r->nse; j++)
			sess_out(s, " %s[%zu]", r->se[j].name, r->se[j].n);
		sess_out(s, "\n");
	}
	return 0;
}

const struct cmd_entry cmd_runs_entry = {
	.name = "runs",
	.usage = "",
	.summary = "list the stored runs with their series",
	.minargs = 0, .maxargs = 0,
	.flags = CMD_NORECORD,
	.exec = cmd_runs_exec,
};
