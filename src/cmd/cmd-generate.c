/* generate: a stochastic speed profile from the Markov model (thesis Sec. 6.2.5). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "markov-session.h"
#include "progress.h"
#include "result-schemas.h"

/* LENGTH: a distance ("50 km", "50km") or a duration ("30 min", "1:00:00"). */
static int
parse_length(struct session *s, const struct args *a, double *dist, double *dur)
{
	int i = 0;
	double x;

	*dist = *dur = 0;
	if (a->npos == 0)
		return sess_error(s, "expected a length: a distance (50 km) or a duration "
		    "(30 min, 1:00:00)");
	if (a->npos == 2 && units_find_for(a->pos[1], Q_TIME) != NULL) {
		if (args_quantity(s, a, &i, Q_TIME, "s", "duration", dur) != 0)
			return -1;
	} else if (strchr(a->pos[0], ':') != NULL) {
		if (args_quantity(s, a, &i, Q_TIME, "s", "duration", dur) != 0)
			return -1;
	} else if (a->npos == 2 || units_parse(a->pos[0], NULL, Q_LENGTH, NULL, &x, &s->err) == 0) {
		if (args_quantity(s, a, &i, Q_LENGTH, "km", "distance", dist) != 0)
			return -1;
	} else if (units_parse(a->pos[0], NULL, Q_TIME, NULL, &x, &s->err) == 0 &&
	    strspn(a->pos[0], "0123456789.eE+-") != strlen(a->pos[0])) {
		*dur = x;
		i = 1;
	} else
		return sess_error(s, "\"%s\": expected a distance with its unit (50 km) or a "
		    "duration (30 min, 1:00:00)", a->pos[0]);
	if (i != a->npos)
		return sess_error(s, "unexpected \"%s\" after the length", a->pos[i]);
	if (!(*dist > 0 || *dur >= 1) || *dist > 1e8 || *dur > 1e9)
		return sess_error(s, "the length must be positive: a distance up to 100000 km or "
		    "a duration of at least 1 s");
	return 0;
}

/* city= and aggressive=: a share in [0, 1], or a percentage. */
static int
opt_frac(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{
	if (units_parse(text, NULL, Q_NONE, "", &v->v, &s->err) != 0 || v->v < 0 || v->v > 1)
		return sess_error(s, "%s=%s: expected a fraction in [0, 1] (or a percentage "
		    "like 30%%)", o->key, text);
	return 0;
}

static const struct run_schema_row profile_rows[] = {
	{ "distance_km", "km", "distance of the generated profile" },
	{ "duration_s", "s", "its duration (one sample a second)" },
	{ "avg_speed_kmh", "km/h", "its average speed" },
	{ "idle_frac", "", "share of seconds below markov.idle_speed" },
	{ "city_frac", "", "share of seconds in city segments" },
	{ "aggressive_frac", "", "share of seconds on the normal, not less aggressive, "
	    "matrices (segments 0 city and 2 highway)" },
	{ "max_speed_kmh", "km/h", "highest speed" },
	{ "joins", "", "segment joins" },
	{ "scaled_joins", "", "joins whose next segment was scaled to meet" },
	{ "redrawn_joins", "", "joins whose next segment was drawn again" },
	RUN_SCHEMA_END
};
const struct run_schema profile_schema = { "profile", "a speed profile from the "
	"Markov generator (generate)", profile_rows };

static int
cmd_generate_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *cf = args_opt(a, "city"), *af = args_opt(a, "aggressive");
	const struct cmd_optval *so = args_opt(a, "seed");
	struct markov_state *ms;
	const struct markov_model *m;
	struct markov_gen_opts go;
	struct markov_gen *g;
	struct markov_sample smp;
	struct ev_rng own, *rng = &s->rng;
	struct ev_run *r;
	struct ev_series *st, *sv, *sa, *smo, *sse, *sx;
	double dist, dur, x = 0, vmax = 0, idle = 0, city = 0, normal = 0;
	uint64_t counted = 0, reached;
	size_t i;

	if (parse_length(s, a, &dist, &dur) != 0)
		return -1;
	markov_session_opts(s, NULL, &go);
	/* A share not given (-1) is drawn at random for every segment. */
	go.city_frac = cf ? cf->v : -1;
	/* aggressive= is the share of normal driving; the rest is less aggressive. */
	go.calm_frac = af ? 1 - af->v : -1;
	if (so != NULL) {
		ev_rng_seed(&own, so->u);
		rng = &own;
	}
	if ((m = markov_session_model(s, &s->err)) == NULL)
		return sess_fail(s);
	ms = markov_state_get(s);
	ms->n = 0;
	memset(ms->trans, 0, sizeof ms->trans);
	g = markov_gen_new(m, &go, rng);
	/* Progress in whole km of a distance, or in seconds of a duration. */
	ev_progress_begin(dist > 0 ? "km" : "s", (uint64_t)ceil(dist > 0 ? dist / 1000 : dur));
	for (;;) {
		if (sess_interrupted(s)) {
			ev_progress_end();
			markov_gen_free(g);
			return sess_error(s, "interrupted");
		}
		if (markov_gen_next_sample(g, &smp, &s->err) != 0) {
			ev_progress_end();
			markov_gen_free(g);
			return sess_fail(s);
		}
		if (ms->n + 1 > ms->cap) {
			size_t cap = ms->cap;

			ms->v = xgrow(ms->v, &cap, ms->n + 1, sizeof *ms->v);
			cap = ms->cap;
			ms->mode = xgrow(ms->mode, &cap, ms->n + 1, sizeof *ms->mode);
			cap = ms->cap;
			ms->seg = xgrow(ms->seg, &cap, ms->n + 1, sizeof *ms->seg);
			ms->cap = cap;
		}
		if (ms->n > 0)
			x += 0.5 * (smp.v + ms->v[ms->n - 1]);	/* trapezoid, 1 s steps */
		ms->v[ms->n] = smp.v;
		ms->mode[ms->n] = smp.mode;
		ms->seg[ms->n] = smp.segment;
		ms->n++;
		if (smp.join)
			ms->trans[smp.segment][smp.from - 1][smp.mode - 1]++;
		if (dist > 0 ? x >= dist : (double)ms->n > dur)
			break;
		reached = dist > 0 ? (uint64_t)(x / 1000) : ms->n & ~(uint64_t)1023;
		if (reached > counted) {
			ev_progress_add(reached - counted);
			counted = reached;
		}
	}
	ev_progress_end();
	markov_gen_get_stats(g, &ms->gst);
	markov_gen_free(g);
	r = run_new("profile", "generated speed profile");
	run_use_schema(r, &profile_schema);
	st = run_series(r, "t", "s");
	sv = run_series(r, "v", "km/h");
	sa = run_series(r, "a", "m/s^2");
	smo = run_series(r, "mode", "");
	sse = run_series(r, "segment", "");
	sx = run_series(r, "x", "km");
	series_reserve(st, ms->n);
	x = 0;
	for (i = 0; i < ms->n; i++) {
		/* Storing millions of samples takes seconds too: Ctrl-C stops it as well. */
		if ((i & 0xffff) == 0 && sess_interrupted(s)) {
			run_free(r);
			return sess_error(s, "interrupted");
		}
		if (i > 0)
			x += 0.5 * (ms->v[i] + ms->v[i - 1]);
		series_push(st, (double)i);
		series_push(sv, ms->v[i] * 3.6);
		/* Backward difference, the acceleration reaching sample i (0 at the start). */
		series_push(sa, i > 0 ? ms->v[i] - ms->v[i - 1] : 0);
		series_push(smo, ms->mode[i]);
		series_push(sse, ms->seg[i]);
		series_push(sx, x / 1000);
		if (ms->v[i] > vmax)
			vmax = ms->v[i];
		idle += ms->v[i] < m->o.idle_speed;	/* as markov compare counts it */
		city += ms->seg[i] <= 1;
		/* Segments 0 city, 1 city less aggressive, 2 highway, 3 highway less (markov.h). */
		normal += ms->seg[i] == 0 || ms->seg[i] == 2;
	}
	run_set(r, "distance_km", x / 1000, "km");
	run_set(r, "duration_s", (double)(ms->n - 1), "s");
	run_set(r, "avg_speed_kmh", ms->n > 1 ? x / (double)(ms->n - 1) * 3.6 : 0, "km/h");
	run_set(r, "idle_frac", idle / (double)ms->n, "");
	run_set(r, "city_frac", city / (double)ms->n, "");
	run_set(r, "aggressive_frac", normal / (double)ms->n, "");
	run_set(r, "max_speed_kmh", vmax * 3.6, "km/h");
	run_set(r, "joins", (double)ms->gst.joins, "");
	run_set(r, "scaled_joins", (double)ms->gst.scaled, "");
	run_set(r, "redrawn_joins", (double)(ms->gst.redrawn + ms->gst.last_resort), "");
	sess_info(s, "generated %.3f km in %zu s (city share %.2f, aggressive share %.2f)\n",
	    x / 1000, ms->n - 1, city / (double)ms->n, normal / (double)ms->n);
	return sess_put_run(s, r, a->as);
}

#define FRAC_OPT(k, w) { .key = k, .meta = "FRACTION", .type = OPT_CUSTOM, \
	.parse = opt_frac, .what = w }
static const struct cmd_opt generate_opts[] = {
	FRAC_OPT("city", "share of city segments, 0 to 1 or 0 to 100 % (default drawn)"),
	FRAC_OPT("aggressive", "share of normal (not less aggressive) segments (default drawn)"),
	{ .key = "seed", .meta = "N", .type = OPT_UINT,
	  .what = "a private generator seeded N (default: the session generator)" },
	CMD_OPT_END
};

const struct cmd_entry cmd_generate_entry = {
	.name = "generate",
	.usage = "LENGTH",
	.summary = "generate a stochastic speed profile from the Markov model (Sec. 6.2.5)",
	.help = "LENGTH is a distance (50 km) or a duration (30 min, 1:00:00). The profile\n"
	    "starts at rest with an accelerating snippet from rest; each next mode is drawn\n"
	    "from the current TPM row and a snippet of it entering within markov.tol of the\n"
	    "current speed is appended. When no snippet of that mode enters near the\n"
	    "speed, the nearest one is scaled to it; when none can be, the mode is drawn\n"
	    "again. Every markov.segment the matrix is drawn again: city with probability\n"
	    "city=, normal (not less aggressive) with probability\n"
	    "aggressive=; a share not given is itself drawn at random. seed=N uses a private\n"
	    "generator seeded N (the same N gives the same profile), otherwise the session\n"
	    "generator. Stores a run \"profile\" (series t, v, a, mode, segment, x) and\n"
	    "keeps it for markov compare and markov write FILE (a drive cycle for run\n"
	    "cycle). Uses the session's model, building the default one on first use.",
	.minargs = 1, .maxargs = -1,	/* parse_length names a leftover word */
	.opts = generate_opts, .flags = CMD_AS,
	.complete = { "", "@unit:length", "" },
	.run = cmd_generate_run,
};
