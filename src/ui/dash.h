/* The live dashboard-style DTE view (ncurses). */
#ifndef EV_DASH_H
#define EV_DASH_H

#include "results.h"
#include "session.h"

/*
 * Replays run (a "dte" run: x, dte_true, dte_* and the discharge series) full
 * screen until q. Refuses, with a message naming `dte run`, when standard input or
 * output is not a terminal. The run stays the caller's.
 */
int dash_run(struct session *s, const struct ev_run *run, double scale);
/* 0 when the live view can start here, else -1 with the reason in the session. */
int dash_check_terminal(struct session *s);

#endif
