/*
 * The gnuplot process behind plot.h (internal to src/ui): found, spawned, fed a
 * script, synchronised on a marker, its stderr captured and judged, and replaced
 * after it dies. Which terminal a plot uses is plot.c's business, not this file's.
 */
#ifndef EV_GNUPLOT_H
#define EV_GNUPLOT_H

#include "plot.h"

/* The session's plot state, created (no gnuplot yet) on first use. */
struct plot_state *gp_state(struct session *s);
/* Starts gnuplot and learns its version and terminals. Returns 0, or -1 (reported). */
int gp_spawn(struct session *s, struct plot_state *ps);
/*
 * Before a plot: if gnuplot died since the last one, says so; starts one if none
 * runs. Returns 0, or -1 (reported).
 */
int gp_ensure(struct session *s, struct plot_state *ps);
/* Whether the running gnuplot has terminal t ("pngcairo"). */
int gp_has_term(const struct plot_state *ps, const char *t);

/* What gp_run reports. */
enum gp_outcome {
	GP_FAILED = -1,	/* gnuplot died, timed out or was interrupted (reported; out empty) */
	GP_DONE = 0,	/* the script ran; out holds gnuplot's stdout */
	GP_ERROR = 1,	/* the script ran but gnuplot reported an error (reported) */
};

/*
 * Appends the sync marker to script, sends it, and waits (plot.timeout) for the
 * marker, collecting gnuplot's stdout before it in out. Start-up messages and
 * stderr go out as an error (gnuplot's "line N:" messages) or as information.
 */
enum gp_outcome gp_run(struct session *s, struct plot_state *ps, struct ev_strbuf *script,
    struct ev_strbuf *out);

#endif
