/*
 * Cancellation of long computations (Ctrl-C): the front end points the core at its
 * SIGINT flag; long loops in the core poll ev_cancelled() and give up with
 * "interrupted", leaving the caller's state as it was.
 */
#ifndef EV_CANCEL_H
#define EV_CANCEL_H

#include <signal.h>

/* Watches flag (NULL: nothing cancels); set by a signal handler. */
void ev_cancel_watch(volatile sig_atomic_t *flag);
/* Whether the watched flag is set. */
int ev_cancelled(void);

#endif
