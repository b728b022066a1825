/*
 * sweep: runs a command for each value of one parameter, or each point of a grid of
 * two, and tabulates its results (a compact table that fits 80 columns; a tidy CSV
 * with `to FILE.csv`; the run "sweep").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"
#include "progress.h"
#include "result-schemas.h"
#include "results-fmt.h"

#define SWEEP_MAX 10000
#define SWEEP_WIDTH 80

/* One swept parameter: NAME FROM TO STEP. */
struct sweep_dim {
	int id;
	const struct param_def *d;
	double from, step;
	long n;
};

/* What the words of a sweep say. */
struct sweep_spec {
	struct sweep_dim dim[2];
	int ndim;
	int cmd, ncmd;		/* the command: argv[cmd .. cmd + ncmd) */
	char **show;		/* show COL...: the table's columns, or NULL */
	int nshow;
	const char *to;		/* to FILE.csv, or NULL */
};

/* The results of every point: a lightweight run per point (scalars only). */
struct sweep_data {
	struct ev_run **pt;
	long npt;
	const struct ev_scalar **col;	/* every result name met, in order of appearance */
	size_t ncol, capcol;
};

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

/* Parses NAME FROM TO STEP; messages about the second of two name it. */
static int
parse_dim(struct session *s, char **w, struct sweep_dim *dm, int second)
{
	double to;

	if ((dm->id = param_find(w[0])) < 0)
		return sess_error(s, "unknown parameter \"%s\" (show all lists them)", w[0]);
	dm->d = &param_table[dm->id];
	if (dm->d->type != PT_REAL && dm->d->type != PT_INT)
		return sess_error(s, "%s is not a number; sweep needs a numeric parameter",
		    dm->d->name);
	if (units_parse(w[1], NULL, dm->d->q, dm->d->unit, &dm->from, &s->err) != 0 ||
	    units_parse(w[2], NULL, dm->d->q, dm->d->unit, &to, &s->err) != 0 ||
	    /* A temperature's STEP is a difference: 10K or 18degF, not -263 degC. */
	    units_parse(w[3], NULL, dm->d->q == Q_TEMP ? Q_TEMP_DIFF : dm->d->q, dm->d->unit,
	    &dm->step, &s->err) != 0)
		return sess_fail_prefix(s, "%s%sFROM TO STEP", second ? dm->d->name : "",
		    second ? " " : "");
	if (dm->step == 0 || (to - dm->from) * dm->step < 0)
		return sess_error(s, "%s%sSTEP must be non-zero and lead from FROM to TO",
		    second ? dm->d->name : "", second ? ": " : "");
	dm->n = (long)floor((to - dm->from) / dm->step + 1e-9) + 1;
	if (dm->n > SWEEP_MAX)
		return sess_error(s, "%ld values; a sweep takes at most %d", dm->n, SWEEP_MAX);
	return 0;
}

/*
 * sweep P FROM TO STEP [P2 FROM2 TO2 STEP2] COMMAND... [show COL...] [to FILE.csv].
 * A second parameter is told from the command by its name: a word that names a
 * command is the command.
 */
static int
parse_spec(struct session *s, int argc, char **argv, struct sweep_spec *sp)
{
	char msg[256];
	int end = argc, i;

	memset(sp, 0, sizeof *sp);
	if (parse_dim(s, argv + 1, &sp->dim[0], 0) != 0)
		return -1;
	sp->ndim = 1;
	sp->cmd = 5;
	if (argc > 9 && cmd_find(argv[5], 0, msg, sizeof msg) == NULL &&
	    param_find(argv[5]) >= 0) {
		if (parse_dim(s, argv + 5, &sp->dim[1], 1) != 0)
			return -1;
		if (sp->dim[1].id == sp->dim[0].id)
			return sess_error(s, "%s swept twice", sp->dim[0].d->name);
		if (sp->dim[0].n * sp->dim[1].n > SWEEP_MAX)
			return sess_error(s, "%ld points; a sweep takes at most %d",
			    sp->dim[0].n * sp->dim[1].n, SWEEP_MAX);
		sp->ndim = 2;
		sp->cmd = 9;
	}
	if (end - 2 > sp->cmd && strcmp(argv[end - 2], "to") == 0) {
		sp->to = argv[end - 1];
		end -= 2;
	}
	for (i = end - 2; i > sp->cmd; i--)
		if (strcmp(argv[i], "show") == 0) {
			sp->show = argv + i + 1;
			sp->nshow = end - i - 1;
			end = i;
			break;
		}
	sp->ncmd = end - sp->cmd;
	if (sp->ncmd < 1)
		return sess_error(s, "no command to sweep; usage: sweep NAME FROM TO STEP "
		    "[NAME2 FROM2 TO2 STEP2] COMMAND... [show RESULT...] [to FILE.csv]");
	/* sweep mass 250 350 50 kg size ...: the unit stood apart, where the command goes. */
	if (cmd_find(argv[sp->cmd], 0, msg, sizeof msg) == NULL && units_find(argv[sp->cmd]) != NULL)
		return sess_error(s, "\"%s\" after STEP is a unit, not a command: write it with "
		    "each number (sweep %s %s%s %s%s %s%s COMMAND...)", argv[sp->cmd],
		    argv[sp->cmd - 4], argv[sp->cmd - 3], argv[sp->cmd], argv[sp->cmd - 2],
		    argv[sp->cmd], argv[sp->cmd - 1], argv[sp->cmd]);
	if (strcmp(argv[sp->cmd], "sweep") == 0)
		return sess_error(s, "a sweep cannot run another sweep (sweep two parameters "
		    "at once: sweep P1 FROM TO STEP P2 FROM TO STEP COMMAND...)");
	return 0;
}

/* The SI value of dimension k at point p (the first parameter varies slowest). */
static double
dim_value(const struct sweep_spec *sp, int k, long p)
{
	long idx = sp->ndim == 1 || k == 1 ? p % sp->dim[k].n : p / sp->dim[1].n;

	return sp->dim[k].from + sp->dim[k].step * (double)idx;
}

static double
dim_display(const struct sweep_spec *sp, int k, long p)
{
	const struct param_def *d = sp->dim[k].d;

	return units_display(d->unit[0] ? d->unit : "", dim_value(sp, k, p));
}

/* Keeps the scalars of run r as point p and adds the names not met before. */
static void
keep_point(struct sweep_data *sd, long p, const struct ev_run *r)
{
	struct ev_run *k = run_new(r->kind, "");
	size_t i, j;

	for (i = 0; i < r->nsc; i++)
		run_set(k, r->sc[i].name, r->sc[i].v, r->sc[i].unit);
	sd->pt[p] = k;
	for (i = 0; i < k->nsc; i++) {
		for (j = 0; j < sd->ncol; j++)
			if (strcmp(sd->col[j]->name, k->sc[i].name) == 0)
				break;
		if (j < sd->ncol)
			continue;
		sd->col = xgrow(sd->col, &sd->capcol, sd->ncol + 1, sizeof *sd->col);
		sd->col[sd->ncol++] = &k->sc[i];
	}
}

/* How many points hold result c. */
static long
points_with(const struct sweep_data *sd, const char *name)
{
	long p, n = 0;

	for (p = 0; p < sd->npt; p++)
		n += run_get(sd->pt[p], name) != NULL;
	return n;
}

/*
 * Whether result name changes over the sweep by more than numerical noise (one part
 * in 10^6 of its size): constants and round-off do not earn a column or a panel.
 */
static int
varies(const struct sweep_data *sd, const char *name)
{
	double lo = HUGE_VAL, hi = -HUGE_VAL;
	long p, have = 0;

	for (p = 0; p < sd->npt; p++) {
		const struct ev_scalar *sc = run_get(sd->pt[p], name);

		if (sc == NULL)
			continue;
		have++;
		lo = fmin(lo, sc->v);
		hi = fmax(hi, sc->v);
	}
	if (have < sd->npt && have > 0)
		return 1;	/* present at some points only: that is a change too */
	return have > 0 && hi - lo > 1e-6 * fmax(fabs(hi), fabs(lo));
}

static int
imax(int a, int b)
{
	return a > b ? a : b;
}

static int
col_width(const char *name)
{
	int w = (int)strlen(name);

	return w < 9 ? 9 : w;
}

/*
 * The table's columns: those named by show (each must exist at some point), else
 * the results that vary, as many as fit in 80 columns; a note says what was left.
 */
static int
pick_columns(struct session *s, const struct sweep_spec *sp, const struct sweep_data *sd,
    const struct ev_scalar **pick, size_t *npick)
{
	size_t k, n = 0, nconst = 0, nwide = 0;
	int used = 0, i;

	for (i = 0; i < sp->ndim; i++)
		used += col_width(sp->dim[i].d->name) + (i ? 1 : 0);
	if (sp->show != NULL) {
		for (i = 0; i < sp->nshow; i++) {
			for (k = 0; k < sd->ncol && strcmp(sd->col[k]->name, sp->show[i]); k++)
				;
			if (k == sd->ncol)
				return sess_error(s, "show %s: no point of the sweep produced it "
				    "(results from sweep lists what the command gives)", sp->show[i]);
			pick[n++] = sd->col[k];
		}
		*npick = n;
		return 0;
	}
	for (k = 0; k < sd->ncol; k++) {
		if (!varies(sd, sd->col[k]->name)) {
			nconst++;
			continue;
		}
		if (used + 1 + col_width(sd->col[k]->name) > SWEEP_WIDTH) {
			nwide++;
			continue;
		}
		used += 1 + col_width(sd->col[k]->name);
		pick[n++] = sd->col[k];
	}
	if (nconst > 0 || nwide > 0)
		sess_info(s, "note: the table shows %zu of %zu results (%zu constant over the "
		    "sweep%s%zu more than fit in %d columns); show RESULT... chooses them, and "
		    "the run \"sweep\" keeps them all\n", n, sd->ncol, nconst, ", ", nwide,
		    SWEEP_WIDTH);
	*npick = n;
	return 0;
}

/*
 * One result over a grid, as a matrix: a row per value of the first parameter, a
 * column per value of the second. Returns 0 when it does not fit in 80 columns
 * (the long table is printed instead).
 */
static int
print_matrix(struct session *s, const struct sweep_spec *sp, const struct sweep_data *sd,
    const struct ev_scalar *c)
{
	struct ev_strbuf b = { 0 };
	const struct param_def *d1 = sp->dim[0].d, *d2 = sp->dim[1].d;
	long i, j, n2 = sp->dim[1].n;
	char corner[64], num[48];
	int w = 1;

	/* Cells as wide as the widest value or column heading. */
	for (j = 0; j < n2; j++)
		w = imax(w, snprintf(num, sizeof num, "%.6g", dim_display(sp, 1, j)));
	for (i = 0; i < sd->npt; i++) {
		const struct ev_scalar *v = run_get(sd->pt[i], c->name);

		w = imax(w, v ? snprintf(num, sizeof num, "%.5g", v->v == 0 ? 0.0 : v->v) : 1);
	}
	snprintf(corner, sizeof corner, "%s\\%s", d1->name, d2->name);
	if ((long)strlen(corner) + n2 * (w + 1) > SWEEP_WIDTH)
		return 0;
	sb_printf(&b, "%s%s%s by %s%s%s (rows) and %s%s%s (columns)\n", c->name,
	    c->unit[0] ? " in " : "", c->unit, d1->name, d1->unit[0] ? " in " : "", d1->unit,
	    d2->name, d2->unit[0] ? " in " : "", d2->unit);
	sb_printf(&b, "%s", corner);
	for (j = 0; j < n2; j++)
		sb_printf(&b, " %*.6g", w, dim_display(sp, 1, j));
	sb_printf(&b, "\n");
	for (i = 0; i < sp->dim[0].n; i++) {
		sb_printf(&b, "%*.6g", (int)strlen(corner), dim_display(sp, 0, i * n2));
		for (j = 0; j < n2; j++) {
			const struct ev_scalar *v = run_get(sd->pt[i * n2 + j], c->name);

			if (v == NULL)
				snprintf(num, sizeof num, "%s", RFMT_MISSING);
			else
				snprintf(num, sizeof num, "%.5g", v->v == 0 ? 0.0 : v->v);
			sb_printf(&b, " %*s", w, num);
		}
		sb_printf(&b, "\n");
	}
	sess_out(s, "%s", b.s);
	sb_free(&b);
	return 1;
}

static void
print_table(struct session *s, const struct sweep_spec *sp, const struct sweep_data *sd,
    const struct ev_scalar *const *pick, size_t npick)
{
	struct ev_strbuf b = { 0 };
	size_t k;
	long p;
	int i;

	if (sp->ndim == 2 && npick == 1 && print_matrix(s, sp, sd, pick[0]))
		return;
	for (i = 0; i < sp->ndim; i++)
		sb_printf(&b, "%s%*s", i ? " " : "", col_width(sp->dim[i].d->name),
		    sp->dim[i].d->name);
	for (k = 0; k < npick; k++)
		sb_printf(&b, " %*s", col_width(pick[k]->name), pick[k]->name);
	sb_printf(&b, "\n");
	for (p = 0; p < sd->npt; p++) {
		for (i = 0; i < sp->ndim; i++)
			sb_printf(&b, "%s%*.6g", i ? " " : "", col_width(sp->dim[i].d->name),
			    dim_display(sp, i, p));
		for (k = 0; k < npick; k++) {
			const struct ev_scalar *sc = run_get(sd->pt[p], pick[k]->name);
			char num[48];

			if (sc == NULL)
				snprintf(num, sizeof num, "%s", RFMT_MISSING);
			else
				snprintf(num, sizeof num, "%.5g", sc->v == 0 ? 0.0 : sc->v);
			sb_printf(&b, " %*s", col_width(pick[k]->name), num);
		}
		sb_printf(&b, "\n");
	}
	sess_out(s, "%s", b.s);
	sb_free(&b);
}

/* The tidy CSV: a row per point, a column per parameter and per result, empty where missing. */
static int
write_csv(struct session *s, const struct sweep_spec *sp, const struct sweep_data *sd)
{
	struct ev_strbuf b = { 0 };
	size_t k;
	long p;
	int i, rc;

	for (i = 0; i < sp->ndim; i++) {
		sb_printf(&b, "%s", i ? "," : "");
		rfmt_csv_head(&b, sp->dim[i].d->name, sp->dim[i].d->unit);
	}
	for (k = 0; k < sd->ncol; k++) {
		sb_printf(&b, ",");
		rfmt_csv_head(&b, sd->col[k]->name, sd->col[k]->unit);
	}
	sb_printf(&b, "\n");
	for (p = 0; p < sd->npt; p++) {
		for (i = 0; i < sp->ndim; i++) {
			sb_printf(&b, "%s", i ? "," : "");
			rfmt_exact_num(&b, dim_display(sp, i, p));
		}
		for (k = 0; k < sd->ncol; k++) {
			const struct ev_scalar *sc = run_get(sd->pt[p], sd->col[k]->name);

			sb_printf(&b, ",");
			if (sc != NULL)
				rfmt_exact_num(&b, sc->v);
		}
		sb_printf(&b, "\n");
	}
	rc = ev_write_atomic(sp->to, b.s, b.n, &s->err);
	sb_free(&b);
	if (rc != 0)
		return sess_fail(s);
	sess_info(s, "wrote %s (%ld rows, empty cells where a point lacks a result)\n", sp->to,
	    sd->npt);
	return 0;
}

/* Adds result c as a series of run r, NaN at the points that lack it (listed in part). */
static void
add_column(struct ev_run *r, const struct sweep_data *sd, const struct ev_scalar *c,
    struct ev_strbuf *part)
{
	struct ev_series *se = run_series(r, c->name, c->unit);
	long p, have = points_with(sd, c->name);

	for (p = 0; p < sd->npt; p++) {
		const struct ev_scalar *v = run_get(sd->pt[p], c->name);

		series_push(se, v != NULL ? v->v : NAN);
	}
	se->missing = (size_t)(sd->npt - have);
	if (have < sd->npt)
		sb_printf(part, "%s%s (%ld of %ld)", part->n ? ", " : "", c->name, have, sd->npt);
}

/*
 * The results of sweep. Its series are what a schema of scalars cannot list: one per
 * swept parameter (named and in the unit of the parameter table) and one per result
 * of the swept command (named and in the unit its own schema gives).
 */
static const struct run_schema_row sweep_rows[] = {
	{ "rows", "", "points swept (every combination of the swept values)" },
	{ "swept_params", "", "parameters swept: 1, or 2 for a grid" },
	RUN_SCHEMA_END
};
const struct run_schema sweep_schema = { "sweep", "a command's results over one or two "
	"parameters (sweep; a series per parameter and result)", sweep_rows };

/*
 * The run "sweep": a series per parameter and per result. A result some points
 * lack is a series too, NaN where missing and counted in its missing field, so
 * that plots skip those points and export writes empty cells; a note names them.
 */
static struct ev_run *
make_run(struct session *s, const struct sweep_spec *sp, const struct sweep_data *sd,
    const struct ev_scalar *const *pick, size_t npick)
{
	struct ev_run *r = run_new("sweep", sess_title(s));
	struct ev_strbuf part = { 0 };
	size_t k;
	long p;
	int i;

	run_use_schema(r, &sweep_schema);
	/* Room for every column first: run_series grows one array, moving the series. */
	r->se = xgrow(r->se, &r->capse, sd->ncol + 2, sizeof *r->se);
	for (i = 0; i < sp->ndim; i++) {
		struct ev_series *se = run_series(r, sp->dim[i].d->name, sp->dim[i].d->unit);

		for (p = 0; p < sd->npt; p++)
			series_push(se, dim_display(sp, i, p));
	}
	/* The columns chosen with show come first: plot sweep draws the first ones. */
	for (k = 0; k < npick; k++)
		add_column(r, sd, pick[k], &part);
	for (k = 0; k < sd->ncol; k++)
		if (run_series_find(r, sd->col[k]->name) == NULL)
			add_column(r, sd, sd->col[k], &part);
	run_set(r, "rows", (double)sd->npt, "");
	run_set(r, "swept_params", sp->ndim, "");
	if (part.n > 0)
		sess_info(s, "note: produced at some points only, marked %s in the table, "
		    "skipped by plots and kept as empty cells by export and to FILE.csv: %s\n",
		    RFMT_MISSING, part.s);
	sb_free(&part);
	return r;
}

static void
free_data(struct sweep_data *sd)
{
	long p;

	for (p = 0; p < sd->npt; p++)
		run_free(sd->pt[p]);
	free(sd->pt);
	free(sd->col);
}

/* Runs the command at every point; on failure says at which values. */
static int
run_each_point(struct session *s, char **argv, const struct sweep_spec *sp,
    struct sweep_data *sd)
{
	long p;
	int k;

	for (p = 0; p < sd->npt; p++) {
		struct ev_run *res;

		for (k = 0; k < sp->ndim; k++)
			if (params_set_si(&s->par, sp->dim[k].id, dim_value(sp, k, p), &s->err) != 0)
				return sess_fail(s);
		s->runs.last = NULL;
		s->refused = 0;
		if (run_quiet(s, sp->ncmd, argv + sp->cmd) != 0) {
			char at[128];
			struct ev_run *gap;

			snprintf(at, sizeof at, "%s = %g %s", sp->dim[0].d->name,
			    params_display(&s->par, sp->dim[0].id), sp->dim[0].d->unit);
			if (sp->ndim == 2)
				snprintf(at + strlen(at), sizeof at - strlen(at), ", %s = %g %s",
				    sp->dim[1].d->name, params_display(&s->par, sp->dim[1].id),
				    sp->dim[1].d->unit);
			if (!s->refused)
				return sess_fail_prefix(s, "at %s", at);
			/* A run the vehicle cannot give: a gap, said why. */
			sess_info(s, "note: at %s: a gap: %s\n", at, s->err.msg);
			gap = run_new(argv[sp->cmd + 1], "");
			keep_point(sd, p, gap);
			run_free(gap);
			s->refused = 0;
			continue;
		}
		if ((res = s->runs.last) == NULL)
			return sess_error(s, "\"%s\" stored no run to tabulate", argv[sp->cmd]);
		keep_point(sd, p, res);
		if (sess_interrupted(s))
			return sess_error(s, "interrupted");
		ev_progress_add(1);
	}
	return 0;
}

/*
 * The same, counted for the progress line (the runs inside are not: one phase), on
 * a scratch copy of the stored runs: each point stores its run under the command's
 * name (size, fullthrottle), which would replace the user's own run of that name
 * with the last point's, a run whose numbers belong to parameter values no longer
 * set. The points still see every stored run; afterwards the store is as it was.
 */
static int
run_points(struct session *s, char **argv, const struct sweep_spec *sp,
    struct sweep_data *sd)
{
	struct ev_runs user = s->runs;
	size_t i;
	int rc;

	memset(&s->runs, 0, sizeof s->runs);
	for (i = 0; i < user.n; i++)	/* (each point starts with no last run) */
		runs_put(&s->runs, run_dup(user.v[i]));
	ev_progress_begin("points", (uint64_t)sd->npt);
	rc = run_each_point(s, argv, sp, sd);
	ev_progress_end();
	runs_free(&s->runs);
	s->runs = user;
	return rc;
}

static int
cmd_sweep_exec(struct session *s, int argc, char **argv)
{
	const struct ev_scalar **pick = NULL;
	struct sweep_spec sp;
	struct sweep_data sd = { 0 };
	struct ev_run *prev = s->runs.last;
	double saved[2];
	size_t npick = 0;
	int k, rc = -1;

	if (parse_spec(s, argc, argv, &sp) != 0)
		return -1;
	sd.npt = sp.dim[0].n * (sp.ndim == 2 ? sp.dim[1].n : 1);
	sd.pt = xcalloc((size_t)sd.npt, sizeof *sd.pt);
	for (k = 0; k < sp.ndim; k++)
		saved[k] = s->par.v[sp.dim[k].id];
	if (run_points(s, argv, &sp, &sd) != 0) {
		sd.npt = 0;
		while (sd.npt < sp.dim[0].n * (sp.ndim == 2 ? sp.dim[1].n : 1) &&
		    sd.pt[sd.npt] != NULL)
			sd.npt++;
		goto out;
	}
	pick = xcalloc(sd.ncol + (size_t)sp.nshow + 1, sizeof *pick);
	if (pick_columns(s, &sp, &sd, pick, &npick) != 0)
		goto out;
	if (sp.to != NULL && write_csv(s, &sp, &sd) != 0)
		goto out;
	for (k = 0; k < sp.ndim; k++)
		s->par.v[sp.dim[k].id] = saved[k];
	print_table(s, &sp, &sd, pick, npick);
	rc = sess_put_run(s, make_run(s, &sp, &sd, pick, sp.show ? npick : 0), NULL);
	free(pick);
	free_data(&sd);
	return rc;
out:
	for (k = 0; k < sp.ndim; k++)
		s->par.v[sp.dim[k].id] = saved[k];
	if (s->runs.last == NULL)
		s->runs.last = prev;
	free(pick);
	free_data(&sd);
	return rc;
}

const struct cmd_entry cmd_sweep_entry = {
	.name = "sweep",
	.usage = "NAME FROM TO STEP [NAME2 FROM2 TO2 STEP2] COMMAND... [show RESULT...] "
	    "[to FILE.csv]",
	.summary = "run COMMAND for each value of a parameter (or a grid of two) and "
	    "tabulate its results",
	.help = "FROM, TO and STEP are in NAME's display unit unless they carry one\n"
	    "(sweep sprocket 3 6 0.25 run fullthrottle; sweep mass 250kg 350kg 25kg size\n"
	    "137 km/h). A second NAME FROM TO STEP before the command sweeps a grid: every\n"
	    "value of the second parameter at every value of the first (at most 10000\n"
	    "points). Each point runs COMMAND quietly. The table, a row per point, shows\n"
	    "the results named after show, or else the results that vary over the sweep\n"
	    "(constants and round-off left out), as many as fit in 80 columns; a result\n"
	    "some points lack (t_0_60mph_s where 60 mph is not reached) keeps its column,\n"
	    "marked - there; a point whose run the vehicle cannot give (run constspeed or\n"
	    "constpower beyond p_motor_max or the pack's power) is such a gap, with a\n"
	    "note saying why; any other error stops the sweep:\n"
	    "  sweep sprocket 3 5 0.25 run fullthrottle show vmax_kmh t_0_100kmh_s\n"
	    "  sweep sprocket 3 5 0.5 mass 250 350 50 run fullthrottle show vmax_kmh\n"
	    "One result shown over a grid prints as a matrix (a row per value of the first\n"
	    "parameter, a column per value of the second) when it fits in 80 columns.\n"
	    "to FILE.csv writes every result in tidy form: a row per point, a column per\n"
	    "parameter and per result (with its unit), empty cells where a point lacks\n"
	    "a result. The run \"sweep\" (kind sweep) keeps a series per parameter and per\n"
	    "result (NaN where a point lacks it: plots skip those points and say how\n"
	    "many, export writes empty cells), and the results rows and swept_params;\n"
	    "the parameters get their old values back afterwards, and the stored runs\n"
	    "are as they were (the points' own runs are not kept, and a run of the\n"
	    "command's name, e.g. size, is not replaced). plot sweep draws it; over a\n"
	    "grid, plot RESULT vs P1 from sweep draws a line per value of P2.",
	.minargs = 5, .maxargs = -1,
	.complete = { "@param", "", "", "" },
	.exec = cmd_sweep_exec,
};
