/* The plain scalar reference loop of the backward-looking energy model (bench only). */
#ifndef BENCH_REF_H
#define BENCH_REF_H

#include <stddef.h>

#include "vehicle.h"

struct ref_out {
	double e_bn, x, soc, p_peak;
	long infeasible;
};

/*
 * Steps [0, n) of the per-step arrays (mean speed, acceleration, sine and cosine of
 * the grade angle, step length) from state of charge soc, written plainly, one step
 * after another, with the pack OCV at each step's own state of charge.
 */
void ref_run(const struct ev_vehicle *veh, const double *v, const double *a,
    const double *sb, const double *cb, const double *dt, size_t n, double soc,
    double aux_w, struct ref_out *o);

#endif
