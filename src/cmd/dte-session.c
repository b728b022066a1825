/* The dte feature's session state and its speed-source choice. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "dte-session.h"
#include "fileio.h"
#include "markov-session.h"
#include "markov.h"

/*
 * The Markov generator of Sec. 6.2 (src/core/markov.h) as a dte source. Each
 * discharge opens its own generator on the shared, read-only model with its own
 * rng stream, so results stay the same for any thread count.
 */

static int
markov_next(void *ctx, double *v, int *mode, int *segment, struct ev_err *err)
{
	return markov_gen_next(ctx, v, mode, segment, err);
}

static int
markov_fill(void *ctx, double *v, int *mode, int *segment, int n, struct ev_err *err)
{
	return markov_gen_fill(ctx, v, mode, segment, n, err);
}

static void
markov_close(void *ctx)
{
	markov_gen_free(ctx);
}

/* Opens a generator on the model with the session's markov.tol and markov.segment. */
static int
markov_start(const struct dte_markov_source *ms, double calm_frac, struct ev_rng *rng,
    struct dte_source *src, struct ev_err *err)
{
	struct markov_gen_opts o = ms->go;
	struct markov_gen *g;

	o.city_frac = -1;	/* a random city/highway mix per discharge */
	o.calm_frac = calm_frac;
	if ((g = markov_gen_new(ms->m, &o, rng)) == NULL)
		return ev_err_set(err, "the Markov generator could not start a profile");
	src->ctx = g;
	src->next = markov_next;
	src->fill = markov_fill;
	src->close = markov_close;
	src->city_frac = -1;
	return 0;
}

static int
markov_open(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err)
{
	/* A random calm/aggressive mix per discharge. */
	return markov_start(cfg, -1, rng, src, err);
}

/* The same with aggressive driving throughout (dte adapt aggressive; calm share 0). */
static int
markov_open_aggressive(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err)
{
	return markov_start(cfg, 0, rng, src, err);
}

int
dte_open_source_aggressive(struct session *s, struct dte_source_kind *sk)
{
	if (dte_open_source(s, sk) != 0)
		return -1;
	if (sk->open != markov_open)
		return sess_error(s, "aggressive driving needs the Markov source (set dte.source "
		    "markov)");
	sk->open = markov_open_aggressive;
	sk->name = "markov, aggressive";
	return 0;
}

struct dte_state *
dte_state_get(struct session *s)
{
	if (s->dte == NULL) {
		s->dte = xcalloc(1, sizeof *s->dte);
		sess_atfree(s, dte_state_free);
	}
	return s->dte;
}

void
dte_state_free(struct session *s)
{
	struct dte_state *st = s->dte;

	if (st == NULL)
		return;
	dte_model_free(&st->model);
	dte_cyclemix_free(&st->mix);
	free(st->mix_dir);
	free(st);
	s->dte = NULL;
}

/* The standard cycles of the cycle mix, by class (thesis Sec. 6.2: city, highway, aggressive). */
static const struct {
	const char *name;
	int cls;
} mix_cycles[] = {
	{ "udds", DTE_CITY }, { "la92", DTE_CITY }, { "nycc", DTE_CITY },
	{ "hwfet", DTE_HIGHWAY }, { "us06", DTE_AGGRESSIVE },
};

static int
load_mix(struct session *s, struct dte_state *st)
{
	const char *dir = s->par.s[P_DTE_CYCLE_DIR];
	char *d = dir && dir[0] ? xstrdup(dir) : sess_datapath("cycles");
	size_t i;

	if (st->mix_dir && strcmp(st->mix_dir, d) == 0 && st->mix.n > 0) {
		free(d);
		st->mix.aggr_max = par(&s->par, P_DTE_AGGR_MAX);
		return 0;
	}
	dte_cyclemix_free(&st->mix);
	free(st->mix_dir);
	st->mix_dir = NULL;
	for (i = 0; i < sizeof mix_cycles / sizeof mix_cycles[0]; i++) {
		char *path = xasprintf("%s/%s.csv", d, mix_cycles[i].name);

		if (access(path, R_OK) == 0 &&
		    dte_cyclemix_add(&st->mix, path, mix_cycles[i].name, mix_cycles[i].cls,
		    &s->err) != 0) {
			free(path);
			free(d);
			dte_cyclemix_free(&st->mix);
			return sess_fail(s);
		}
		free(path);
	}
	if (dte_cyclemix_check(&st->mix, &s->err) != 0) {
		ev_err_append(&s->err, " in %s (expected udds/la92/nycc.csv and hwfet.csv; "
		    "set dte.cycle_dir to another folder)", d);
		sess_fail(s);
		free(d);
		dte_cyclemix_free(&st->mix);
		return -1;
	}
	st->mix.aggr_max = par(&s->par, P_DTE_AGGR_MAX);
	st->mix_dir = d;
	return 0;
}

int
dte_open_source(struct session *s, struct dte_source_kind *sk)
{
	struct dte_state *st = dte_state_get(s);

	/* MARKOV: the generator has landed; dte.source picks it (default) or the cycle mix. */
	if (par(&s->par, P_DTE_SOURCE) == PC_DTE_SOURCE_MARKOV) {
		const struct markov_model *mm = markov_session_model(s, &s->err);

		if (mm == NULL)
			return sess_fail(s);
		st->markov.m = mm;
		markov_conf_init(NULL, &st->markov.go, &s->par);
		sk->open = markov_open;
		sk->cfg = &st->markov;
		sk->name = "markov";
		return 0;
	}
	if (load_mix(s, st) != 0)
		return -1;
	sk->open = dte_cyclemix_open;
	sk->cfg = &st->mix;
	sk->name = "cycle mix";
	return 0;
}

int
dte_session_conf(struct session *s, struct dte_conf *c, struct dte_opts *o)
{
	if (dte_conf_init(c, &s->par, &s->err) != 0)
		return sess_fail(s);
	dte_opts_init(o, &s->par);
	if (o->temp_lo > o->temp_hi)
		return sess_error(s, "dte.temp_lo (%g degC) is above dte.temp_hi (%g degC)",
		    o->temp_lo, o->temp_hi);
	return 0;
}

void
dte_session_seed(struct session *s, const struct cmd_optval *opt, uint64_t *seed)
{
	if (opt != NULL) {
		*seed = opt->u;
		return;
	}
	/* Below 2^31 so the seed prints and stores exactly as a result. */
	*seed = ev_rng_below(&s->rng, 1ULL << 31);
}

const char *
dte_seed_origin(struct session *s, const struct cmd_optval *opt)
{
	struct dte_state *st = dte_state_get(s);

	if (opt != NULL)
		return "";
	snprintf(st->seed_origin, sizeof st->seed_origin, " drawn from session seed %llu",
	    (unsigned long long)s->seed);
	return st->seed_origin;
}

int
dte_parse_temps(struct session *s, const char *text, double *lo, double *hi)
{
	const char *colon = text[0] ? strchr(text + 1, ':') : NULL;
	char *a;

	if (colon == NULL)
		return sess_error(s, "temps=%s: expected LO:HI in degC, e.g. temps=0:22", text);
	a = xasprintf("%.*s", (int)(colon - text), text);
	if (units_parse(a, NULL, Q_TEMP, "degC", lo, &s->err) != 0 ||
	    units_parse(colon + 1, NULL, Q_TEMP, "degC", hi, &s->err) != 0) {
		free(a);
		return sess_fail_prefix(s, "temps=%s", text);
	}
	free(a);
	if (*lo > *hi)
		return sess_error(s, "temps=%s: LO is above HI", text);
	if (*lo < -40 || *hi > 60)
		return sess_error(s, "temps=%s: expected temperatures in [-40, 60] degC", text);
	return 0;
}

/* Whether parameter id changes the numbers of a DTE discharge. */
static int
dte_relevant(const struct session *s, int id)
{
	static const char *const groups[] = { "vehicle", "road", "drivetrain", "motor",
		"controller", "battery", "aux", "braking", "dte", NULL };
	static const char *const not_numbers[] = { "dte.train_n", "dte.train_lo",
		"dte.train_hi", "dte.series_cap", "dte.temp_lo", "dte.temp_hi",
		"dte.cycle_dir", NULL };
	const struct param_def *d = &param_table[id];
	int k;

	/*
	 * The cooling slope changes nothing while aux.shape is v, the model of every
	 * record written before the two existed: only a two-slope vehicle lists them.
	 */
	if (id == P_AUX_SHAPE || id == P_AUX_PER_DEGC_COOL)
		return par(&s->par, P_AUX_SHAPE) == PC_AUX_SHAPE_TWO_SLOPE;
	if (strcmp(d->name, "dt") == 0 || strcmp(d->name, "integrator") == 0 ||
	    (d->flags & PF_VEHICLE))
		return 1;
	/* The generator's own settings (markov_conf_init), when it is the source. */
	if (id == P_MARKOV_TOL || id == P_MARKOV_SEGMENT)
		return par(&s->par, P_DTE_SOURCE) == PC_DTE_SOURCE_MARKOV;
	for (k = 0; not_numbers[k]; k++)
		if (strcmp(d->name, not_numbers[k]) == 0)
			return 0;
	for (k = 0; groups[k]; k++)
		if (strcmp(d->group, groups[k]) == 0)
			return 1;
	return 0;
}

char *
dte_session_settings(struct session *s)
{
	struct ev_strbuf b = { 0 };
	int id;

	for (id = 0; id < P__COUNT; id++) {
		char *v;

		if (!dte_relevant(s, id))
			continue;
		v = params_format_alloc(&s->par, id, 1);
		sb_printf(&b, "%s %s\n", param_table[id].name, v);
		free(v);
	}
	/* A file's contents, not only its name: the same name may hold another map. */
	if (s->par.s[P_MOTOR_MAP] != NULL && s->par.s[P_MOTOR_MAP][0] != '\0') {
		size_t len;
		char *text = ev_read_file(s->par.s[P_MOTOR_MAP], &len, 64u << 20, NULL);

		if (text != NULL)
			sb_printf(&b, "motor_map.contents %016llx\n",
			    (unsigned long long)ev_hash(EV_HASH_INIT, text, len));
		free(text);
	}
	return b.s ? b.s : xstrdup("");
}

/* Whether the trained-for settings (NULL: no record) are the current ones. */
static int
record_matches(struct session *s, const char *settings, char **why)
{
	struct ev_strbuf d = { 0 };
	char *now;
	int nd;

	*why = NULL;
	if (settings == NULL)
		return -1;
	now = dte_session_settings(s);
	nd = dte_settings_diff(settings, now, &d);
	free(now);
	if (nd == 0) {
		sb_free(&d);
		return 1;
	}
	*why = d.s;
	return 0;
}

int
dte_model_vehicle(struct session *s, char **why)
{
	return record_matches(s, dte_state_get(s)->model.settings, why);
}

int
dte_record_vehicle_note(struct session *s, const char *who, const char *unknown,
    const char *vehicle, const char *settings, struct ev_run *run)
{
	char *why;
	int match = record_matches(s, vehicle != NULL ? settings : NULL, &why);

	if (match < 0)
		sess_out(s, "warning: %s\n", unknown);
	else if (match == 0)
		sess_out(s, "warning: %s was trained for vehicle %s with other settings "
		    "(trained vs now): %s\n", who, vehicle, why);
	free(why);
	if (run != NULL)
		run_set(run, "model_vehicle_match", match, "");
	return match;
}

int
dte_model_vehicle_note(struct session *s, const char *file, struct ev_run *run)
{
	const struct dte_model *m = &dte_state_get(s)->model;
	char *unknown = xasprintf("%s%strained vehicle unknown (the model file has no "
	    "vehicle record)", file ? file : "", file ? ": " : "");
	int match = dte_record_vehicle_note(s, file ? file : "the DTE model", unknown,
	    m->vehicle, m->settings, run);

	free(unknown);
	return match;
}

uint64_t
dte_session_params_hash(struct session *s, const struct dte_opts *o)
{
	char *set = dte_session_settings(s);
	uint64_t h = ev_hash(EV_HASH_INIT, set, strlen(set));

	free(set);
	h = ev_hash_double(h, par(&s->par, P_DTE_SOURCE));
	return dte_opts_hash(h, o);
}

uint64_t
dte_source_hash(struct session *s, const struct dte_source_kind *sk)
{
	struct dte_state *st = dte_state_get(s);
	uint64_t h = EV_HASH_INIT;
	int i;

	h = ev_hash(h, sk->name, strlen(sk->name) + 1);
	if (sk->open == dte_cyclemix_open) {
		const struct dte_cyclemix *m = &st->mix;

		h = ev_hash_double(h, m->aggr_max);
		for (i = 0; i < m->n; i++) {
			h = ev_hash(h, &m->c[i].cls, sizeof m->c[i].cls);
			h = ev_hash(h, m->c[i].v, sizeof *m->c[i].v * m->c[i].n);
		}
	} else {
		size_t len;
		const struct dte_markov_source *ms = sk->cfg;
		char *text = markov_format(ms->m, &len);

		/* The model's exact (hex float) text: the same model, the same profiles. */
		h = ev_hash(h, text, len);
		free(text);
		h = ev_hash_double(h, ms->go.tol);
		h = ev_hash_double(h, ms->go.segment_s);
	}
	return h;
}

int
dte_opt_temps(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{
	(void)o;
	return dte_parse_temps(s, text, &v->v, &v->v2);
}

/* An ambient temperature: the range of the thesis' discharges (Fig. 6.13). */
int
dte_opt_temp(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{

	(void)o;
	if (units_parse(text, NULL, Q_TEMP, "degC", &v->v, &s->err) != 0)
		return sess_fail_prefix(s, "temp=%s", text);
	if (v->v < -40 || v->v > 60)
		return sess_error(s, "temp=%s: expected an ambient temperature in [-40, 60] degC",
		    text);
	return 0;
}

/* A result, or NaN (printed as "nan") when the guard refused a non-finite one. */
double
dte_result_or_nan(const struct ev_run *run, const char *name)
{
	const struct ev_scalar *x = run_get(run, name);

	return x != NULL ? x->v : NAN;
}

/* A p-value as every table prints it: 3 significant digits, below the double range a bound. */
const char *
dte_pval_str(char *buf, size_t n, double p)
{
	if (p < 1e-300)
		snprintf(buf, n, "<1e-300");
	else
		snprintf(buf, n, "%.3g", p);
	return buf;
}

/* A per-cent change of |error| said both ways: "-24.6 % (smaller)". */
const char *
dte_change_str(char *buf, size_t n, double pct)
{
	snprintf(buf, n, "%+.1f %% (%s)", pct, pct < 0 ? "smaller: better" :
	    pct > 0 ? "larger: worse" : "the same");
	return buf;
}
