/*
 * Progress of long computations. A long core loop opens a phase (what it counts and
 * how many there will be), counts what it has done, from any thread, and closes it;
 * the one sink of the program (the command layer installs it, the front end draws it)
 * hears of it. Nothing here touches a terminal. Like cancel.h, one hook for the whole
 * program: the loops that count (pool workers) sit far below any context argument.
 *
 * Phases nest: only the outermost is reported (a sweep's runs, not each run's steps).
 * The sink is called only on the thread that opened the phase, so it needs no lock,
 * as often as that thread counts: it must be cheap and limit its own drawing.
 */
#ifndef EV_PROGRESS_H
#define EV_PROGRESS_H

#include <stdint.h>

/*
 * unit names what is counted ("discharges"); done of total (total 0: not known).
 * Called with done 0 when a phase opens and with unit NULL when it closes.
 */
typedef void (*ev_progress_fn)(void *arg, const char *unit, uint64_t done, uint64_t total);

/*
 * Installs the sink (NULL: none; then every call below costs next to nothing), between
 * computations: it forgets any phase left open.
 */
void ev_progress_sink(ev_progress_fn fn, void *arg);
/* Opens a phase of total units (on the thread that will close it). */
void ev_progress_begin(const char *unit, uint64_t total);
/* Counts n more units done; any thread. */
void ev_progress_add(uint64_t n);
/* Closes the phase opened by the matching ev_progress_begin. */
void ev_progress_end(void);

#endif
