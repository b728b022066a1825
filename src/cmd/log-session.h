/* Session state of logged trips: the loaded logs and the log formats. */
#ifndef EV_LOG_SESSION_H
#define EV_LOG_SESSION_H

#include "evlog.h"
#include "cmd.h"
#include "session.h"

struct log_state {
	struct ev_logfmts fmts;		/* loaded on first use */
	int fmts_loaded;
	struct ev_log **log;
	int n;
	int last;			/* index of the last loaded, -1: none */
	/* Logs a reload replaced: kept until the session ends, since a command may
	 * still hold them (fit ... to dir1/A.csv dir2/A.csv loads two "A"). */
	struct ev_log **retired;
	int nretired;
};

/* The formats: the user's data folder's logformats/ first, then the shipped ones. */
const struct ev_logfmts *log_session_formats(struct session *s, struct ev_err *err);
/*
 * A log by the name it was loaded as, else a file read with its detected format
 * (and kept under its stem, so `run log FILE` then `log show` work); NULL for the
 * last loaded. NULL with err set (the names loaded, or the file's error).
 */
const struct ev_log *log_session_get(struct session *s, const char *word,
    struct ev_err *err);
/* Loads path (format NULL: detected) as name (NULL: the file's stem). */
const struct ev_log *log_session_load(struct session *s, const char *path,
    const char *format, const char *name, struct ev_err *err);
void log_state_free(struct session *s);
/*
 * For readers of speed traces (markov build): 1 and *log when word names a loaded
 * log or a file whose header a log format matches (loaded then), 0 when it is
 * neither (read it as a plain trace), -1 with err on a log that cannot be read.
 */
int log_session_trace(struct session *s, const char *word, const struct ev_log **log,
    struct ev_err *err);
/* run log [NAME]: the row's handler and options (the row is in cmd-run.c). */
struct args;
int run_log_run(struct session *s, const struct args *a);
extern const struct cmd_opt run_log_opts[];
/* dte replay [LOG], and dte live log=FILE (cmd-dte-replay.c). */
int dte_replay_run(struct session *s, const struct args *a);
int dte_live_log(struct session *s, const char *file, const char *as, double speed);
/* help logs: the formats and how to write one. */
int log_help_formats(struct session *s);

#endif
