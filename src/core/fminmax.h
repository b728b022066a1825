/*
 * fmin and fmax with glibc's semantics, inline: the DTE evaluation and the Markov
 * generator call them per sample, where the libm call cost more than the arithmetic
 * around it. Same results as fmin/fmax, NaNs included (a NaN loses to a number).
 */
#ifndef EV_FMINMAX_H
#define EV_FMINMAX_H

#include <math.h>

/* fmax as glibc's x86-64 fmax computes it (maxsd: a > b ? a : b; a NaN gives the other). */
static inline double
ev_fmax(double a, double b)
{
	if (a > b)
		return a;
	if (b >= a || !isnan(b))
		return b;
	return a;
}

/* fmin likewise (minsd: the second when equal; a NaN loses). */
static inline double
ev_fmin(double a, double b)
{
	if (a < b)
		return a;
	if (b <= a || !isnan(b))
		return b;
	return a;
}

#endif
