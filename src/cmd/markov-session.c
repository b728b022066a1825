/* The Markov generator's session state: building the model from trace files. */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "log-session.h"
#include "markov-session.h"
#include "trace.h"

/* Stream index of the k-means draws under the session seed ("mark"). */
#define MARKOV_BUILD_STREAM 0x6d61726bULL

static void
state_release(struct markov_state *ms)
{
	markov_model_free(ms->model);
	free(ms->source);
	free(ms->v);
	free(ms->mode);
	free(ms->seg);
	free(ms);
}

/* The session's Markov state, created on first use. */
struct markov_state *
markov_state_get(struct session *s)
{
	if (s->markov == NULL) {
		s->markov = xcalloc(1, sizeof *s->markov);
		sess_atfree(s, markov_state_free);
	}
	return s->markov;
}

/* Frees the session's Markov state. */
void
markov_state_free(struct session *s)
{
	if (s->markov == NULL)
		return;
	state_release(s->markov);
	s->markov = NULL;
}

/* Build and generator options from the markov.* parameters. */
void
markov_session_opts(struct session *s, struct markov_build_opts *bo,
    struct markov_gen_opts *go)
{
	markov_conf_init(bo, go, &s->par);
}

static int
is_csv(const struct dirent *d)
{
	size_t n = strlen(d->d_name);

	return n > 4 && strcmp(d->d_name + n - 4, ".csv") == 0;
}

/* Builds the session's model from files or the shipped cycles. */
int
markov_session_build(struct session *s, char *const *files, int nfiles, struct ev_err *err)
{
	struct markov_state *ms = markov_state_get(s);
	struct trace_set ts = { 0 };
	struct trace_opts to;
	struct markov_build_opts bo;
	struct markov_trace *tr;
	struct markov_model *m;
	struct ev_rng rng;
	struct dirent **ents = NULL;
	char *dir = NULL, **paths;
	int npaths, i, used = 0, rc = -1;
	size_t k;

	trace_conf_init(&to, &s->par);
	markov_session_opts(s, &bo, NULL);
	if (nfiles > 0) {
		npaths = nfiles;
		paths = xmalloc((size_t)nfiles * sizeof *paths);
		for (i = 0; i < nfiles; i++)
			paths[i] = xstrdup(files[i]);
	} else {
		dir = sess_datapath("cycles");
		npaths = scandir(dir, &ents, is_csv, alphasort);
		if (npaths <= 0) {
			ev_err_set(err, "no driving cycles in %s (expected cycles/*.csv in the data "
			    "folder); give trace files: markov build FILE ...", dir);
			free(dir);
			free(ents);
			return -1;
		}
		paths = xmalloc((size_t)npaths * sizeof *paths);
		for (i = 0; i < npaths; i++) {
			paths[i] = xasprintf("%s/%s", dir, ents[i]->d_name);
			free(ents[i]);
		}
		free(ents);
	}
	for (i = 0; i < npaths; i++) {
		struct trace_report rep = { 0 };
		const struct ev_log *lg = NULL;
		size_t before = ts.n;
		int lr;

		/* In the data folder, tables that are not traces (summary.csv) are skipped. */
		if (nfiles == 0 && !trace_has_trace_header(paths[i]))
			continue;
		if (sess_interrupted(s)) {
			ev_err_set(err, "interrupted");
			goto out;
		}
		/* A logged trip (log load, or a file a log format reads) gives its speed. */
		lr = nfiles > 0 ? log_session_trace(s, paths[i], &lg, err) : 0;
		if (lr < 0)
			goto out;
		if (lr == 1 ? trace_add_samples(lg->name, lg->t_s, lg->speed_mps, lg->lineno,
		    lg->n, &to, &ts, &rep, err) != 0 : trace_load(paths[i], &to, &ts, &rep,
		    err) != 0)
			goto out;
		if (lr == 1)
			sess_info(s, "markov: %s: the speed of log %s (format %s)\n", paths[i],
			    lg->name, lg->format);
		used++;
		for (const char *p = rep.notes; *p; ) {
			size_t n = strcspn(p, "\n");

			sess_info(s, "note: %.*s\n", (int)n, p);
			p += n + (p[n] == '\n');
		}
		if (rep.gaps_filled || rep.gaps_split || rep.spikes || rep.resampled)
			sess_info(s, "markov: %s: %zu gap%s interpolated, %zu long gap%s split, "
			    "%zu spike%s repaired%s\n", paths[i], rep.gaps_filled,
			    rep.gaps_filled == 1 ? "" : "s", rep.gaps_split,
			    rep.gaps_split == 1 ? "" : "s", rep.spikes, rep.spikes == 1 ? "" : "s",
			    rep.resampled ? ", resampled to 1 Hz" : "");
		if (ts.n == before)
			sess_info(s, "markov: %s: too short to use\n", paths[i]);
	}
	if (ts.n == 0) {
		ev_err_set(err, "no usable speed trace among %d file%s", npaths,
		    npaths == 1 ? "" : "s");
		goto out;
	}
	tr = xmalloc(ts.n * sizeof *tr);
	for (k = 0; k < ts.n; k++) {
		tr[k].name = ts.p[k].name;
		tr[k].v = ts.p[k].v;
		tr[k].n = ts.p[k].n;
	}
	/* A stream of its own: the model depends on the seed, not on earlier draws. */
	ev_rng_stream(&rng, s->seed, MARKOV_BUILD_STREAM);
	m = markov_build(tr, ts.n, &bo, &rng, err);
	free(tr);
	if (m == NULL)
		goto out;
	markov_model_free(ms->model);
	ms->model = m;
	free(ms->source);
	ms->source = nfiles > 0 ? xasprintf("%d file%s", used, used == 1 ? "" : "s") :
	    xasprintf("%d shipped cycles", used);
	rc = 0;
out:
	for (i = 0; i < npaths; i++)
		free(paths[i]);
	free(paths);
	free(dir);
	trace_set_free(&ts);
	return rc;
}

/* The session's model, building the default one on first use. */
const struct markov_model *
markov_session_model(struct session *s, struct ev_err *err)
{
	struct markov_state *ms = markov_state_get(s);

	if (ms->model == NULL && markov_session_build(s, NULL, 0, err) != 0)
		return NULL;
	return ms->model;
}
