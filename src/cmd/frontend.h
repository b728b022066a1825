/*
 * What the command layer asks of the front end that runs it. The command layer
 * never includes a UI header: main.c (the terminal front end) fills one of these
 * with its gnuplot and ncurses functions and sets it on the session; a test can
 * set a fake one; a session without one refuses plots and live views with a clear
 * message. Commands call the sess_* wrappers below, never the functions directly.
 */
#ifndef EV_FRONTEND_H
#define EV_FRONTEND_H

#include <stdint.h>

#include "results.h"
#include "session.h"
#include "xalloc.h"

struct ev_frontend {
	/*
	 * Renders a gnuplot script (plotscript.h) following plot.terminal, or into file
	 * when given; name names the file when plot.terminal is a file type. 0 or -1
	 * with the message in the session.
	 */
	int (*plot)(struct session *s, const char *script, const char *file,
	    const char *name);
	/* Renders a script as text (cols x rows) appended to out, printing nothing. */
	int (*plot_text)(struct session *s, const char *script, int cols, int rows,
	    struct ev_strbuf *out);
	/* 0 when the live view can start here, else -1 with the reason. */
	int (*live_ready)(struct session *s);
	/* Replays run full screen at scale times real time until the user quits. */
	int (*live)(struct session *s, const struct ev_run *run, double scale);
	/*
	 * How far a long command is: label names the command ("dte study"), unit what is
	 * counted ("discharges"), done of total (total 0: not known); unit NULL: the work
	 * is over, take away what was shown. Called often, from the command's thread: the
	 * front end decides whether and how often to draw (not at all when quiet).
	 */
	void (*progress)(struct session *s, const char *label, const char *unit,
	    uint64_t done, uint64_t total);
};

/* The wrappers commands use; without the function they refuse with a message. */
int sess_plot(struct session *s, const char *script, const char *file, const char *name);
int sess_plot_text(struct session *s, const char *script, int cols, int rows,
    struct ev_strbuf *out);
int sess_live_ready(struct session *s);
int sess_live(struct session *s, const struct ev_run *run, double scale);
/*
 * Around the outermost command (cmd_exec): connects the core's progress phases
 * (progress.h) to the front end's progress, unless quiet or there is none; the
 * stop takes the line away. Inside a started one (a script's commands) start does
 * nothing and returns 0: only a start that returned 1 is stopped.
 */
int sess_progress_start(struct session *s, const char *label);	/* 1: started */
void sess_progress_stop(struct session *s);

#endif
