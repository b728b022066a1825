/* Cancellation of long computations: one atomic flag, set by the SIGINT handler. */
#include <stdatomic.h>

#include "cancel.h"

/* Lock-free, so a signal handler may store to it (C11 7.14.1.1). */
_Static_assert(ATOMIC_INT_LOCK_FREE == 2, "the cancel flag must be lock-free");

static atomic_int cancel_flag;

void
ev_cancel(void)
{
	atomic_store(&cancel_flag, 1);
}

void
ev_cancel_reset(void)
{
	atomic_store(&cancel_flag, 0);
}

int
ev_cancelled(void)
{
	return atomic_load_explicit(&cancel_flag, memory_order_relaxed) != 0;
}
