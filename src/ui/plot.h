/*
 * The gnuplot process of a session: found via $EVBENCH_GNUPLOT or PATH, spawned
 * without a shell, fed through a pipe, its stdout (dumb plots and sync markers) and
 * stderr (error messages) read back through two more pipes. A dead gnuplot is
 * noticed, reported, and replaced by a fresh one on the next plot.
 */
#ifndef EV_PLOT_H
#define EV_PLOT_H

#include <sys/types.h>

#include "session.h"
#include "xalloc.h"

struct plot_state {
	pid_t pid;		/* 0: no gnuplot running */
	int in_fd;		/* its stdin (ours to write, non-blocking) */
	int out_fd;		/* its stdout */
	int err_fd;		/* its stderr; -1 once closed */
	unsigned seq;		/* sync marker number */
	char *terminals;	/* GPVAL_TERMINALS: " dumb png pngcairo ..." */
	char *version;		/* GPVAL_VERSION: "5.4" */
	int windows;		/* window plots opened (each gets its own number) */
	struct ev_strbuf early;	/* stderr from start-up, reported with the first plot */
};

/* Where a plot goes. */
enum plot_dest {
	PLOT_DUMB,	/* text, into the session output (or a buffer) */
	PLOT_FILE,	/* .png, .svg, .pdf by extension */
	PLOT_WINDOW,	/* qt, wxt or x11 */
};

/*
 * Renders body (a script from plotscript.h) following plot.terminal, or into file
 * when given (terminal by extension). name names the file a file terminal writes
 * when no file is given: plot.dir/NAME.EXT. Says "wrote FILE" only once gnuplot has
 * closed it. Returns 0, or -1 with the message in s->errbuf.
 */
int plot_render(struct session *s, const char *body, const char *file, const char *name);
/*
 * Renders body on the dumb terminal at cols x rows and appends the text to out
 * instead of printing it (for the dashboard, which owns the screen).
 */
int plot_render_text(struct session *s, const char *body, int cols, int rows,
    struct ev_strbuf *out);
/*
 * The live view's `p` key: the figure of run (its recipe, else speed and energy vs
 * distance) following plot.terminal, plot.dir and plot.size. Prints nothing (curses
 * owns the screen): a text plot (cols x rows) is appended to text, and where says
 * where the figure went ("wrote plots/dash-dte.png").
 */
int plot_dash(struct session *s, const struct ev_run *run, int cols, int rows,
    struct ev_strbuf *text, char *where, size_t wn);
/* Ends the session's gnuplot (closes its input and reaps it). */
void plot_close(struct session *s);

#endif
