/* The monotonic clock in seconds: for rates, timeouts and time-left estimates only. */
#ifndef EV_CLOCK_H
#define EV_CLOCK_H

/* Seconds since an arbitrary start; never jumps with the wall clock. */
double ev_clock_s(void);

#endif
