/* sweep: runs a command for each value of a parameter and tabulates its results. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "progress.h"

#define SWEEP_MAX 10000

static void
discard_out(struct session *s, const char *text)
{
	(void)s;
	(void)text;
}

/* Runs argv (copied: argument parsing writes into the words) quietly. */
static int
run_quiet(struct session *s, int argc, char **argv)
{
	void (*out)(struct session *, const char *) = s->out;
	char **copy = xcalloc((size_t)argc + 1, sizeof *copy);
	int i, rc, quiet = s->quiet;

	for (i = 0; i < argc; i++)
		copy[i] = xstrdup(argv[i]);
	s->out = discard_out;
	s->quiet = 1;
	s->depth++;
	rc = cmd_exec(s, argc, copy, NULL);
	s->depth--;
	s->quiet = quiet;
	s->out = out;
	for (i = 0; i < argc; i++)
		free(copy[i]);
	free(copy);
	return rc;
}

static int
cmd_sweep_exec(struct session *s, int argc, char **argv)
{
	const struct param_def *d;
	struct ev_run *r, *res, *prev;
	struct ev_series *sp;
	struct ev_err err;
	double from, to, step, saved;
	char **names = NULL, **units = NULL;
	double *table = NULL;
	int *have = NULL;
	long n, i;
	size_t nn = 0, k, col;
	int id = param_find(argv[1]), rc = -1;

	if (id < 0)
		return sess_error(s, "unknown parameter \"%s\" (show all lists them)", argv[1]);
	d = &param_table[id];
	if (d->type != PT_REAL && d->type != PT_INT)
		return sess_error(s, "%s is not a number; sweep needs a numeric parameter", d->name);
	if (units_parse(argv[2], NULL, d->q, d->unit, &from, &err) != 0 ||
	    units_parse(argv[3], NULL, d->q, d->unit, &to, &err) != 0 ||
	    units_parse(argv[4], NULL, d->q, d->unit, &step, &err) != 0)
		return sess_error(s, "FROM TO STEP: %s", err.msg);
	if (step == 0 || (to - from) * step < 0)
		return sess_error(s, "STEP must be non-zero and lead from FROM to TO");
	n = (long)floor((to - from) / step + 1e-9) + 1;
	if (n > SWEEP_MAX)
		return sess_error(s, "%ld values; a sweep takes at most %d", n, SWEEP_MAX);
	if (strcmp(argv[5], "sweep") == 0)
		return sess_error(s, "a sweep cannot run another sweep");
	saved = s->par.v[id];
	prev = s->runs.last;
	ev_progress_begin("values", (uint64_t)n);	/* the runs inside are not counted */
	for (i = 0; i < n; i++) {
		double v = from + step * (double)i;

		if (params_set_si(&s->par, id, v, &err) != 0) {
			sess_error(s, "%s", err.msg);
			goto out;
		}
		s->runs.last = NULL;
		if (run_quiet(s, argc - 5, argv + 5) != 0) {
			char msg[sizeof s->errbuf];

			snprintf(msg, sizeof msg, "%s", s->errbuf);
			sess_error(s, "at %s = %g %s: %s", d->name, params_display(&s->par, id),
			    d->unit, msg);
			goto out;
		}
		if ((res = s->runs.last) == NULL) {
			sess_error(s, "\"%s\" stored no run to tabulate", argv[5]);
			goto out;
		}
		prev = res;
		if (i == 0) {
			nn = res->nsc;
			names = xcalloc(nn + 1, sizeof *names);
			units = xcalloc(nn + 1, sizeof *units);
			have = xcalloc(nn + 1, sizeof *have);
			table = xcalloc(nn * (size_t)n + 1, sizeof *table);
			for (k = 0; k < nn; k++) {
				names[k] = xstrdup(res->sc[k].name);
				units[k] = xstrdup(res->sc[k].unit);
				have[k] = 1;
			}
		}
		for (k = 0; k < nn; k++) {
			const struct ev_scalar *sc = run_get(res, names[k]);

			/* A result some values do not produce (t_0_90mph_s) is left out. */
			if (sc == NULL)
				have[k] = 0;
			else
				table[k * (size_t)n + (size_t)i] = sc->v;
		}
		if (sess_interrupted(s)) {
			sess_error(s, "interrupted");
			goto out;
		}
		ev_progress_add(1);
	}
	ev_progress_end();	/* before the table is printed */
	r = run_new("sweep", sess_title(s));
	/* Room for every column first: run_series grows one array, moving the series. */
	r->se = xgrow(r->se, &r->capse, nn + 1, sizeof *r->se);
	sp = run_series(r, d->name, d->unit);
	for (i = 0; i < n; i++)
		series_push(sp, units_display(d->unit[0] ? d->unit : "", from + step * (double)i));
	sess_out(s, "%s", d->name);
	for (k = 0; k < nn; k++) {
		struct ev_series *se;

		if (!have[k])
			continue;
		se = run_series(r, names[k], units[k]);
		for (i = 0; i < n; i++)
			series_push(se, table[k * (size_t)n + (size_t)i]);
		sess_out(s, "\t%s", names[k]);
	}
	sess_out(s, "\n");
	for (i = 0; i < n; i++) {
		char num[48];

		units_fmt(num, sizeof num, sp->v[i]);
		sess_out(s, "%s", num);
		for (col = 0; col < nn; col++) {
			if (!have[col])
				continue;
			units_fmt(num, sizeof num, table[col * (size_t)n + (size_t)i]);
			sess_out(s, "\t%s", num);
		}
		sess_out(s, "\n");
	}
	run_set(r, "rows", (double)n, "");
	for (k = 0; k < nn; k++)
		if (!have[k])
			sess_info(s, "note: %s left out: not produced at every value\n", names[k]);
	s->par.v[id] = saved;
	rc = sess_put_run(s, r, NULL);
	goto done;
out:
	ev_progress_end();	/* only the loop jumps here, inside the phase */
	s->par.v[id] = saved;
	if (s->runs.last == NULL)
		s->runs.last = prev;
done:
	for (k = 0; k < nn; k++) {
		free(names[k]);
		free(units[k]);
	}
	free(names);
	free(units);
	free(have);
	free(table);
	return rc;
}

const struct cmd_entry cmd_sweep_entry = {
	.name = "sweep",
	.usage = "NAME FROM TO STEP COMMAND...",
	.summary = "run COMMAND for each value of parameter NAME and tabulate its results",
	.help = "FROM, TO and STEP are in NAME's display unit unless they carry one\n"
	    "(sweep sprocket 3 6 0.25 run fullthrottle; sweep mass 250kg 350kg 25kg size\n"
	    "137 km/h). Each value runs COMMAND quietly; every scalar result it produced\n"
	    "for all values becomes a column. The table is printed and kept as the run\n"
	    "\"sweep\" (kind sweep): one series named after the parameter and one per\n"
	    "result, a row per value. The parameter gets its old value back afterwards.",
	.minargs = 5, .maxargs = -1,
	.complete = { "@param", "", "", "" },
	.exec = cmd_sweep_exec,
};
