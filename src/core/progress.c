/* Progress of long computations: counts to one sink, on the thread that opened the phase. */
#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>

#include "progress.h"

static ev_progress_fn sink;
static void *sink_arg;
static atomic_int depth;		/* open phases; only depth 1 is counted */
static atomic_uint_fast64_t done;
static uint64_t total;
static const char *unit;
static pthread_t owner;

void
ev_progress_sink(ev_progress_fn fn, void *arg)
{
	sink = fn;
	sink_arg = arg;
	atomic_store(&depth, 0);	/* installed between commands, when no phase is open */
}

void
ev_progress_begin(const char *what, uint64_t n)
{
	/* Depth is kept with or without a sink, so one installed later sees whole phases. */
	if (atomic_fetch_add(&depth, 1) != 0)
		return;
	atomic_store(&done, 0);
	total = n;
	unit = what;
	owner = pthread_self();
	if (sink != NULL)
		sink(sink_arg, unit, 0, total);
}

void
ev_progress_add(uint64_t n)
{
	uint64_t d;

	if (sink == NULL || atomic_load_explicit(&depth, memory_order_relaxed) != 1)
		return;
	d = atomic_fetch_add(&done, n) + n;
	if (pthread_equal(pthread_self(), owner))
		sink(sink_arg, unit, d, total);
}

void
ev_progress_end(void)
{
	if (atomic_load(&depth) == 0)
		return;
	if (atomic_fetch_sub(&depth, 1) == 1 && sink != NULL)
		sink(sink_arg, NULL, atomic_load(&done), total);
}
