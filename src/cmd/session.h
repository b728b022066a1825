/*
 * A workbench session: parameters, the seeded generator, results, and the state of
 * each feature area. Commands receive it and write only through sess_out/sess_info/
 * sess_error, so the REPL, scripts and the dashboard can each route output.
 */
#ifndef EV_SESSION_H
#define EV_SESSION_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "params.h"
#include "results.h"
#include "rng.h"
#include "xalloc.h"

/* Feature state, owned by the feature's own files. */
struct course;
struct markov_state;
struct dte_state;
struct log_state;
struct ev_frontend;

#define SESS_MAX_DEPTH 25
#define SESS_MAX_ATFREE 16

struct session {
	struct ev_params par;
	struct ev_rng rng;
	uint64_t seed;
	struct ev_runs runs;
	char *vehicle;		/* name of the preset or file last loaded */
	struct ev_params *vehicle_par;	/* the parameters as it loaded them (NULL: defaults) */

	/* Recording: every successful command, rewritten atomically after each. */
	char *record_path;
	struct ev_strbuf record;

	/* Where the command being run came from: "script.evb", line 3. */
	const char *file;
	int line;
	int depth;

	int interactive;	/* reading a terminal: errors do not stop */
	int quiet;		/* -q: no informational messages */
	int refused;		/* the last run was one the vehicle cannot give (a sweep's gap) */
	int quit;		/* `quit` was run */
	int exit_code;

	/*
	 * The message of the last failed command: one buffer, two names. Core functions
	 * write it directly (pass &s->err, then return sess_fail(s)); sess_error formats
	 * into it; readers take s->errbuf.
	 */
	union {
		struct ev_err err;
		char errbuf[EV_ERR_MAX];
	};

	/* Output sinks; default stdout/stderr. */
	void (*out)(struct session *, const char *);
	void *out_arg;

	/* Feature clean-ups run by sess_free (registered with sess_atfree). */
	void (*atfree[SESS_MAX_ATFREE])(struct session *);
	int natfree;

	struct course *course;
	struct markov_state *markov;
	struct dte_state *dte;
	struct log_state *logs;

	/*
	 * The front end running the session (plots, live views: frontend.h), set by
	 * main.c or a test; NULL refuses them. fe_state is the front end's own (the
	 * gnuplot process): the command layer never reads it.
	 */
	const struct ev_frontend *fe;
	void *fe_state;

	/* The progress line of the command being run (frontend.c). */
	char progress_label[48];	/* "dte study" */
	int progress_on;		/* the core's progress sink is this session's */
	int progress_hold;		/* a full-screen view runs: show nothing */
};

void sess_init(struct session *s);
void sess_free(struct session *s);
/* Registers fn (once) to free a feature's state when the session is freed. */
void sess_atfree(struct session *s, void (*fn)(struct session *));
/* Command output (results, tables). */
void sess_out(struct session *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Informational chatter, silenced by -q. */
void sess_info(struct session *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Records the error message; returns -1 for "return sess_error(...)". */
int sess_error(struct session *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/*
 * Takes the message a core function wrote into s->err as the command's error (its
 * control bytes escaped, as sess_error does); returns -1. sess_fail_prefix first
 * puts "CONTEXT: " before it.
 */
int sess_fail(struct session *s);
int sess_fail_prefix(struct session *s, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* True once Ctrl-C was pressed during a long command. */
int sess_interrupted(const struct session *s);
/* Flushes stdout; the errno of the first failed write of results, else 0. */
int sess_stdout_check(void);
/* Prints one result as "name value unit": command output, or chatter when info. */
void sess_print_scalar(struct session *s, const struct ev_scalar *sc, int info);
/* Stores a finished run (numeric guard: refuses one with non-finite results). */
int sess_put_run(struct session *s, struct ev_run *r, const char *as_name);
/*
 * The shipped data folder: $EVBENCH_DATADIR, else the source tree's data/ when
 * this program is the one built there (src/evbench-datadir beside it), else the
 * installed $(pkgdatadir).
 */
const char *sess_datadir(void);
/* sess_datadir()/rel. Caller frees. */
char *sess_datapath(const char *rel);
/* The user's data folder, $XDG_DATA_HOME/evbench or ~/.local/share/evbench (NULL
 * without HOME). Caller frees. */
char *sess_userdatadir(void);
/* The folders a preset or cycle is looked up in, user's first: SUB under the user's
 * data folder and under the shipped one. Returns how many (1 or 2); caller frees. */
int sess_data_dirs(const char *sub, char *dirs[2]);
/* The first readable SUB/FILE of sess_data_dirs, or NULL. Caller frees. */
char *sess_find_data(const char *sub, const char *file);

/* The title plots carry: "ttzero2011, tt-mountain". */
const char *sess_title(struct session *s);

#endif
