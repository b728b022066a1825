/* Logged trips held by the session, and the log formats they are read with. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fileio.h"
#include "log-session.h"

static struct log_state *
state_get(struct session *s)
{
	if (s->logs == NULL) {
		s->logs = xcalloc(1, sizeof *s->logs);
		s->logs->last = -1;
		sess_atfree(s, log_state_free);
	}
	return s->logs;
}

void
log_state_free(struct session *s)
{
	struct log_state *ls = s->logs;
	int i;

	if (ls == NULL)
		return;
	for (i = 0; i < ls->n; i++) {
		ev_log_free(ls->log[i]);
		free(ls->log[i]);
	}
	for (i = 0; i < ls->nretired; i++) {
		ev_log_free(ls->retired[i]);
		free(ls->retired[i]);
	}
	free(ls->log);
	free(ls->retired);
	ev_logfmts_free(&ls->fmts);
	free(ls);
	s->logs = NULL;
}

const struct ev_logfmts *
log_session_formats(struct session *s, struct ev_err *err)
{
	struct log_state *ls = state_get(s);
	char *dirs[2];
	int n, i, rc;

	if (ls->fmts_loaded)
		return &ls->fmts;
	n = sess_data_dirs("logformats", dirs);
	rc = ev_logfmts_load_dirs(&ls->fmts, dirs, n, err);
	for (i = 0; i < n; i++)
		free(dirs[i]);
	if (rc != 0) {
		ev_logfmts_free(&ls->fmts);
		return NULL;
	}
	ls->fmts_loaded = 1;
	return &ls->fmts;
}

static int
find(const struct log_state *ls, const char *name)
{
	int i;

	for (i = 0; i < ls->n; i++)
		if (strcmp(ls->log[i]->name, name) == 0)
			return i;
	return -1;
}

const struct ev_log *
log_session_load(struct session *s, const char *path, const char *format, const char *name,
    struct ev_err *err)
{
	const struct ev_logfmts *fs = log_session_formats(s, err);
	struct log_state *ls = s->logs;
	struct ev_log *log;
	int i;

	if (fs == NULL)
		return NULL;
	if (name != NULL && name[strcspn(name, "\001\002\003\004\005\006\007\010\011\012"
	    "\013\014\015\016\017\020\021\022\023\024\025\026\027\030\031\032\033\034\035"
	    "\036\037\177")] != '\0') {
		ev_err_set(err, "as: a log name has no control characters");
		return NULL;
	}
	if (name != NULL && strlen(name) >= LOG_NAME_MAX) {
		ev_err_set(err, "as %s: a log name has at most %d characters", name,
		    LOG_NAME_MAX - 1);
		return NULL;
	}
	log = xcalloc(1, sizeof *log);
	/* A relative name not found here may be shipped data ("logs/trip.csv"). */
	if (access(path, F_OK) != 0 && path[0] != '/') {
		char *d = sess_datapath(path);
		int rc = access(d, F_OK) == 0 ? ev_log_load(d, fs, format, log, err) :
		    ev_log_load(path, fs, format, log, err);

		free(d);
		if (rc != 0) {
			free(log);
			return NULL;
		}
	} else if (ev_log_load(path, fs, format, log, err) != 0) {
		free(log);
		return NULL;
	}
	if (name != NULL)
		snprintf(log->name, sizeof log->name, "%s", name);
	if ((i = find(ls, log->name)) >= 0) {	/* a reload replaces the log of that name */
		if (ls->log[i]->path != NULL && log->path != NULL &&
		    strcmp(ls->log[i]->path, log->path) != 0)
			sess_info(s, "note: log %s now holds %s (was %s)\n", log->name, log->path,
			    ls->log[i]->path);
		ls->retired = xrealloc(ls->retired, (size_t)(ls->nretired + 1) *
		    sizeof *ls->retired);
		ls->retired[ls->nretired++] = ls->log[i];
	} else {
		ls->log = xrealloc(ls->log, (size_t)(ls->n + 1) * sizeof *ls->log);
		i = ls->n++;
	}
	ls->log[i] = log;
	ls->last = i;
	return log;
}

/*
 * The loaded log read from the file WORD names (same real path), or -1. A command
 * that names one trip twice (fit ... to A.csv A.csv) must get the same log, not a
 * reload that frees the one it already holds.
 */
static int
find_file(const struct log_state *ls, const char *word)
{
	char want[PATH_MAX], have[PATH_MAX];
	int i;

	if (realpath(word, want) == NULL) {
		char *d = sess_datapath(word);
		int ok = realpath(d, want) != NULL;

		free(d);
		if (!ok)
			return -1;
	}
	for (i = 0; i < ls->n; i++)
		if (ls->log[i]->path != NULL && realpath(ls->log[i]->path, have) != NULL &&
		    strcmp(want, have) == 0)
			return i;
	return -1;
}

/* A relative name that is shipped data ("logs/trip.csv"). */
static int
shipped(const char *word)
{
	char *d;
	int ok;

	if (word[0] == '/')
		return 0;
	d = sess_datapath(word);
	ok = access(d, F_OK) == 0;
	free(d);
	return ok;
}

const char *
log_session_name(struct session *s, int i)
{
	struct log_state *ls = s->logs;

	return ls != NULL && i >= 0 && i < ls->n ? ls->log[i]->name : NULL;
}

const struct ev_log *
log_session_get(struct session *s, const char *word, struct ev_err *err)
{
	struct log_state *ls = state_get(s);
	int i;

	if (word == NULL) {
		if (ls->last < 0)
			ev_err_set(err, "no log loaded (log load FILE)");
		return ls->last < 0 ? NULL : ls->log[ls->last];
	}
	if ((i = find(ls, word)) >= 0)
		return ls->log[i];
	if (access(word, F_OK) == 0 || shipped(word)) {
		if ((i = find_file(ls, word)) >= 0)
			return ls->log[i];
		return log_session_load(s, word, NULL, NULL, err);
	}
	if (ls->n == 0)
		ev_err_set(err, "no log or file \"%s\" (log load FILE first)", word);
	else {
		struct ev_strbuf b = { 0 };

		for (i = 0; i < ls->n; i++)
			sb_printf(&b, "%s%s", i ? ", " : "", ls->log[i]->name);
		ev_err_set(err, "no log or file \"%s\" (loaded: %s)", word, b.s);
		sb_free(&b);
	}
	return NULL;
}

int
log_session_trace(struct session *s, const char *word, const struct ev_log **log,
    struct ev_err *err)
{
	struct log_state *ls = state_get(s);
	const struct ev_logfmts *fs;
	struct ev_err ignore;
	const char *fmt;
	size_t len;
	char *text;
	FILE *f;
	int i;

	if ((i = find(ls, word)) >= 0 && access(word, F_OK) != 0) {
		*log = ls->log[i];
		return 1;
	}
	if ((fs = log_session_formats(s, &ignore)) == NULL)
		return 0;
	if (ev_check_regular(word, &ignore) != 0 || (f = fopen(word, "rb")) == NULL)
		return 0;
	/* The header is all detection needs: the first 64 KiB hold it. */
	text = xmalloc(65536);
	len = fread(text, 1, 65536, f);
	fclose(f);
	fmt = ev_log_detect(fs, text, len);
	free(text);
	if (fmt == NULL)
		return 0;
	*log = log_session_load(s, word, fmt, NULL, err);
	return *log != NULL ? 1 : -1;
}
