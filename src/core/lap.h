/*
 * The quasi-steady-state lap simulation. The course is cut into a grid of
 * lap.ds steps. Each grid point has a speed limit from the curvature (lean angle,
 * lateral grip, lateral acceleration) and the course's speed caps. A forward pass
 * accelerates as hard as the motor and controller (the forward-looking model of eqs.
 * 2.27-2.35: current and voltage limits at the point's SOC), an optional motor-power
 * cap, the traction grip of the driven wheels and the wheelie limit allow; a backward
 * pass brakes as hard as the tyres and the stoppie limit allow. Longitudinal grip is
 * shared with the lateral demand by a friction ellipse; every step has its grade.
 * The lap is the minimum of the two envelopes. Its energy is the backward-looking
 * breakdown of each step (ev_backward_interval), so friction braking is an outcome.
 *
 * Step: v^2 grows by 2 a ds with Heun's rule (a at both ends of the step).
 * Load transfer: N_rear = m g cos(beta) l_f/L + (h/L)(F_x - F_aero - F_roll), from the
 * moments about the contact patches (aerodynamic pitching moment neglected).
 */
#ifndef EV_LAP_H
#define EV_LAP_H

#include <stddef.h>

#include "course.h"
#include "err.h"
#include "params.h"
#include "results.h"

/* What limited each step: the index of the time-limited-by results. */
enum lap_limit {
	LIM_CORNER,		/* at the cornering speed (lean angle or lateral grip) */
	LIM_CAP,		/* at a speed cap of the course */
	LIM_BRAKE_GRIP,		/* braking on the tyres' grip */
	LIM_STOPPIE,		/* braking at the rear-wheel-lift limit */
	LIM_CURRENT,		/* motor at the controller's current limit (eq. 2.34) */
	LIM_VOLTAGE,		/* motor at the pack voltage (eq. 2.35) or motor_rpm_max */
	LIM_POWER,		/* at a motor-power cap: the strategy's or p_motor_max */
	LIM_GRIP,		/* traction on the driven wheels' grip */
	LIM_WHEELIE,		/* front-wheel-lift limit */
	LIM__COUNT
};

extern const char *const lap_limit_name[LIM__COUNT];
/* The results ev_run_lap sets (results.h): `help results lap`. */
extern const struct run_schema ev_lap_schema;

struct lap_ctx;

/* Compiles the vehicle and the course's grid once for many laps. NULL on error. */
struct lap_ctx *lap_ctx_new(const struct ev_params *p, const struct course *c,
    int corners, struct ev_err *err);
void lap_ctx_free(struct lap_ctx *x);
/* Sectors of the grid (the course's, or one for the whole lap). */
size_t lap_nsectors(const struct lap_ctx *x);
const char *lap_sector_name(const struct lap_ctx *x, size_t k);
/* Usable pack energy from soc_init down to soc_min, J (the default budget). */
double lap_pack_energy(const struct lap_ctx *x);

/* A power policy: motor output power caps, W (INFINITY: none). */
struct lap_policy {
	double cap;			/* the whole lap */
	const double *sector_cap;	/* per sector, or NULL */
};

#define LAP_MAX_SECTORS 64
/* The v_limit series holds this where nothing limits the speed (no NaN in a run). */
#define LAP_NO_LIMIT_KMH 400.0

/* The scalars of one lap (SI). */
struct lap_sum {
	int ok;			/* 0: the vehicle stalled */
	double stall_x;		/* where, m */
	double time, energy;	/* s, J drawn from the cells */
	double vmax, soc_end;
	double t_lim[LIM__COUNT];
	size_t nsec;
	double t_sec[LAP_MAX_SECTORS], e_sec[LAP_MAX_SECTORS];
};

/* One lap under policy (NULL: no cap): the scalars only (fast). */
int lap_run(struct lap_ctx *x, const struct lap_policy *pol, struct lap_sum *sum);

/* One lap with every result and series, as a run of kind "lap". */
int ev_run_lap(const struct ev_params *p, const struct course *c,
    const struct lap_policy *pol, const char *title, struct ev_run **out,
    struct ev_err *err);

#endif
