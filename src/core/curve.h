/* Piecewise-linear tables y(x) (OCV versus SOC, auxiliary power versus temperature). */
#ifndef EV_CURVE_H
#define EV_CURVE_H

#include <stddef.h>

#include "err.h"

#define CURVE_MAX 128

struct ev_curve {
	int n;
	double x[CURVE_MAX], y[CURVE_MAX];
};

/*
 * Parses "x:y x:y ..." (blanks or commas between pairs), scaling x by xs and y by ys.
 * x must increase strictly; one pair is a constant curve.
 */
int ev_curve_parse(const char *s, double xs, double ys, struct ev_curve *c,
    struct ev_err *err);
/* Linear interpolation, held constant beyond the ends. */
double ev_curve_eval(const struct ev_curve *c, double x);
/* Mean of y over [a, b] (exact for the piecewise-linear curve). */
double ev_curve_mean(const struct ev_curve *c, double a, double b);

#endif
