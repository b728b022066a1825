/* Cancellation of long computations: one watched flag, set by the SIGINT handler. */
#include <stddef.h>

#include "cancel.h"

static volatile sig_atomic_t *watched;

void
ev_cancel_watch(volatile sig_atomic_t *flag)
{
	watched = flag;
}

int
ev_cancelled(void)
{
	return watched != NULL && *watched != 0;
}
