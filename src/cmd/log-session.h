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
/* The name of loaded log i (for completion), NULL past the last. */
const char *log_session_name(struct session *s, int i);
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
/*
 * A comparison of the wrong car is a confident wrong number: when the log's format
 * declares its vehicle (vehicle=i3-tum) and the current vehicle is another, a warning
 * naming both (once for n logs). Sets vehicle_matches_log (1 or 0: every declared one
 * matches; absent when none declares) in run (may be NULL). Returns 1 match, 0
 * mismatch, -1 undeclared.
 */
int log_vehicle_check(struct session *s, const struct ev_log *const *logs, int n,
    struct ev_run *run);
/* Modelled energy more than this far off the logged one is flagged. */
#define LOG_ENERGY_WARN_PCT 30.0
/* The warning for a trip whose modelled energy is err_pct off (nothing when close). */
void log_energy_warn(struct session *s, const struct ev_log *log, double err_pct);
/* run log [NAME]: the row's handler and options (the row is in cmd-run.c). */
struct args;
int run_log_run(struct session *s, const struct args *a);
extern const struct cmd_opt run_log_opts[];
/* dte replay [LOG], and dte live log=FILE (cmd-dte-replay.c). */
int dte_replay_run(struct session *s, const struct args *a);
int dte_live_log(struct session *s, const char *file, const char *as, double speed);
/*
 * The logs of a comma-separated list (loaded names or files) as DTE traces
 * (dte_trace_from_log); an error is reported and nothing kept.
 */
struct dte_trace;
int dte_log_traces(struct session *s, const char *list, double idle_v, double temp,
    struct dte_trace **out, int *nout);
void dte_log_traces_free(struct dte_trace *tr, int n);
/* help logs: the formats and how to write one. */
int log_help_formats(struct session *s);

#endif
