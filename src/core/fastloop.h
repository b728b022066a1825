/*
 * The fast backward-looking energy evaluation: the models of vehicle.h over a whole
 * speed trace, without per-step series, for run cycle, constant-speed runs and every
 * discharge of a study. The trace is prepared once as a structure of arrays; the
 * kernel works on blocks of EV_FAST_BLOCK steps that the compiler vectorises.
 */
#ifndef EV_FASTLOOP_H
#define EV_FASTLOOP_H

#include <stddef.h>

#include "vehicle.h"

/* Steps per block: the state-of-charge feedback is resolved block by block. */
#define EV_FAST_BLOCK 64

/* A prepared trace: per step the inputs of ev_backward_eval, no vehicle data. */
struct ev_fast_trace {
	size_t n, cap;
	double *v;		/* (mean) speed over the step, m/s */
	double *a;		/* acceleration, m/s^2 */
	double *sin_b, *cos_b;	/* sine and cosine of the grade angle atan(grade) */
	double *dt;		/* step length, s (> 0) */
};

void ev_fast_trace_init(struct ev_fast_trace *tr);
void ev_fast_trace_free(struct ev_fast_trace *tr);
/* Makes room for n steps in all (so pushing them never reallocates). */
void ev_fast_trace_reserve(struct ev_fast_trace *tr, size_t n);
/* Appends a step at speed v (m/s), acceleration a, for dt seconds on grade (rise/run). */
void ev_fast_trace_push(struct ev_fast_trace *tr, double v, double a, double dt,
    double grade);
/* The same with the grade angle's sine and cosine given (sin(atan(grade)), ...). */
void ev_fast_trace_push_trig(struct ev_fast_trace *tr, double v, double a, double dt,
    double sin_b, double cos_b);
/*
 * Appends the step from speed v0 to v1 over dt seconds, as ev_backward_interval
 * evaluates it: mean speed (v0 + v1) / 2, acceleration (v1 - v0) / dt.
 */
void ev_fast_trace_push_interval(struct ev_fast_trace *tr, double v0, double v1,
    double dt, double grade);

/* Flags of ev_fast_run. */
#define EV_FAST_BREAKDOWN 1	/* also add the breakdown sums e_aero ... e_aux */
#define EV_FAST_EXACT 2		/* every step by the exact step-by-step path */

/* How a run was evaluated (counts add up over calls; zero it before the first). */
struct ev_fast_stats {
	long blocks;		/* blocks done by the vectorised kernel */
	long iterations;	/* state-of-charge corrections over those blocks */
	long exact_steps;	/* steps done one by one (see ev_fast_run) */
	long infeasible_motor;	/* traction beyond p_motor_max */
	long infeasible_batt;	/* demand beyond the pack's maximum power */
};

/*
 * Evaluates steps [from, to) of tr with auxiliary load aux_w (W), adding to the
 * running sums e (started with ev_energy_start, or left by an earlier call), and
 * gives what the loop of ev_backward_eval and ev_energy_add would give, to rounding:
 * e_bn within about 1e-12 relative (tests/unit/t-fastloop.c states the bounds).
 * With a limit e_limit (J; INFINITY for none) it stops before the first step that
 * would take e->e_bn to e_limit or beyond, and returns that step's index; otherwise
 * it returns to. Without EV_FAST_BREAKDOWN the sums e_aero ... e_aux are left as
 * they were. Steps are evaluated exactly, one by one, where the blocked kernel
 * does not apply: a block whose state of charge crosses an OCV table point or
 * reaches 1 (regeneration stops there), a block with a step near or beyond the
 * pack's maximum power, a vehicle with a motor map or the loss model
 * (motor_losses coefficients), and the block that reaches
 * e_limit. The result depends only on the inputs and the block boundaries (from
 * plus multiples of EV_FAST_BLOCK): bit-identical across runs, threads and CPUs
 * (with the same binary).
 */
size_t ev_fast_run(const struct ev_vehicle *veh, const struct ev_fast_trace *tr,
    size_t from, size_t to, double aux_w, double e_limit, int flags,
    struct ev_energy *e, struct ev_fast_stats *st);

/*
 * ev_fast_run, also giving each step's battery power P_bn (W) in p_bn[n] and the
 * state of charge at its end in soc[n] for the steps n in [from, returned index),
 * indexed like tr; either may be NULL. The sums are the same bits as ev_fast_run's.
 */
size_t ev_fast_run_steps(const struct ev_vehicle *veh, const struct ev_fast_trace *tr,
    size_t from, size_t to, double aux_w, double e_limit, int flags,
    struct ev_energy *e, struct ev_fast_stats *st, double *p_bn, double *soc);

/*
 * The block kernel is compiled for baseline x86-64 (SSE2), AVX2 and AVX-512 from the
 * same source, with the same operations in the same order and no FMA contraction, so
 * all give the same bits; the widest the CPU runs is used. ev_fast_kernel names the
 * kernel in use; ev_fast_select("default" | "avx2" | "avx512" | "auto") chooses one
 * (benchmarks and tests; call it before starting threads) and returns -1 if the CPU
 * cannot run it.
 */
const char *ev_fast_kernel(void);
int ev_fast_select(const char *name);

#endif
