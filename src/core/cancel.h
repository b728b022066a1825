/*
 * Cancellation of long computations (Ctrl-C): one flag for the whole program. The
 * front end's SIGINT handler sets it (ev_cancel is async-signal-safe); long core
 * loops and the workers of the thread pool read it (ev_cancelled) and give up with
 * "interrupted", leaving the caller's state as it was; the front end clears it
 * before the next command (ev_cancel_reset).
 */
#ifndef EV_CANCEL_H
#define EV_CANCEL_H

/* Asks every long computation to stop (safe in a signal handler, on any thread). */
void ev_cancel(void);
/* Clears the request. */
void ev_cancel_reset(void);
/* Whether a stop was asked for. */
int ev_cancelled(void);

#endif
