/*
 * A small thread pool for the core's parallel loops (internal to src/core): every
 * index in [0, n) runs once, on any worker; results go by index, so they are the
 * same for any thread count, and so is the error (the lowest failing index's).
 * Each task done counts one unit of the caller's progress phase (progress.h).
 */
#ifndef EV_POOL_H
#define EV_POOL_H

#include <stddef.h>

#include "err.h"

typedef int (*pool_task_fn)(void *ctx, int worker, size_t index, struct ev_err *err);

/*
 * Runs fn for every index in [0, n) on nthreads workers; stops early (returning
 * "interrupted") once ev_cancelled(). Returns 0, or -1 with err set.
 */
int pool_for(size_t n, int nthreads, pool_task_fn fn, void *ctx, struct ev_err *err);

#endif
