/* results, result, runs: the results registry at the command line. */
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "results-fmt.h"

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

/*
 * results [RUN...] [from RUN] [format=text|csv|json]: one run as "name value unit"
 * lines, several side by side (results-fmt.c).
 */
static int
cmd_results_run(struct session *s, const struct args *a)
{
	struct ev_run *runs[ARGS_MAX];
	struct ev_strbuf b = { 0 };
	const struct cmd_optval *fo = args_opt(a, "format");
	enum rfmt f = RFMT_TEXT;
	size_t n = 0;
	int i;

	if (fo != NULL && rfmt_parse(fo->text, &f) != 0)
		return sess_error(s, "format=%s: expected text, csv or json", fo->text);
	for (i = 0; i < a->npos; i++) {
		if (strcmp(a->pos[i], "from") == 0)
			continue;
		if ((runs[n] = pick_run(s, a->pos[i])) == NULL)
			return -1;
		n++;
	}
	if (n == 0 && (runs[n++] = pick_run(s, NULL)) == NULL)
		return -1;
	rfmt_runs(&b, runs, n, f);
	if (b.n > 0)
		sess_out(s, "%s", b.s);
	sb_free(&b);
	return 0;
}

static const struct cmd_opt results_opts[] = {
	{ .key = "format", .meta = "text|csv|json", .type = OPT_WORD,
	    .what = "how the results are printed", .complete = "text|csv|json" },
	CMD_OPT_END
};

const struct cmd_entry cmd_results_entry = {
	.name = "results",
	.usage = "[RUN...]",
	.summary = "print the scalar results of the last run, or of runs side by side",
	.help = "Without RUN, the results of the last run, one \"name value unit\" a line\n"
	    "(`results from RUN` and `results RUN` name another). With two or more runs they\n"
	    "are compared side by side: one row a result, one column a run, \"-\" where a run\n"
	    "lacks that result; with exactly two, the last columns give the difference\n"
	    "(second minus first) and that difference in per cent of the first, where the\n"
	    "two differ. Keep runs under names with `as NAME` to compare them:\n"
	    "  run fullthrottle as base\n"
	    "  set sprocket 4\n"
	    "  run fullthrottle as s4\n"
	    "  results base s4\n"
	    "format=csv prints name,value,unit lines (several runs: name,unit,RUN...);\n"
	    "format=json one object {\"run\", \"kind\", \"results\": {NAME: {\"value\", \"unit\"}}}\n"
	    "per run (an array for several). Numbers in CSV and JSON have 17 significant\n"
	    "digits, so they read back exactly; export results FILE.json writes the same.",
	.minargs = 0, .maxargs = ARGS_MAX - 1, .opts = results_opts,
	.complete = { "@run", "@run", "@run", "@run" },
	.run = cmd_results_run,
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
