/*
 * The range-optimal cruising speed: v* = argmin (P_drive(v) + P_aux) / v
 * on a level road with the backward-looking model of Chapter 2 / Sec. 6.3, and the
 * range at it. With drag and rolling only and a constant drivetrain efficiency eta,
 * v* = (eta P_aux / (rho CdA))^(1/3), independent of rolling resistance: a larger
 * auxiliary (heater) load makes the optimum faster, because the time spent per km
 * costs more. No terminal I/O.
 */
#ifndef EV_VSTAR_H
#define EV_VSTAR_H

#include "err.h"
#include "params.h"
#include "results.h"
#include "vehicle.h"

/* Speeds searched for the optimum, m/s (1 to 300 km/h). */
#define VSTAR_V_LO (1 / 3.6)
#define VSTAR_V_HI (300 / 3.6)

struct ev_vstar {
	double v;		/* v*, m/s */
	double e_per_m;		/* battery energy per distance at v* (P_bn / v), J/m */
	double range;		/* m, from soc down to soc_min at constant v* */
	int infeasible;		/* the motor or pack cannot hold v* (EV_INFEASIBLE_*) */
};

/* Battery energy drawn from the cells per metre at constant speed v (J/m), flat road. */
double ev_cruise_energy(const struct ev_vehicle *veh, double v, double soc, double aux,
    int *infeasible);

/*
 * Distance (m) at constant speed v and auxiliary load aux from charge state
 * soc_hi down to soc_lo (fractions), integrating dx = v q dsoc / I(soc) with the
 * pack current of the OCV at each state (Simpson, 400 panels).
 */
double ev_cruise_range(const struct ev_vehicle *veh, double v, double aux, double soc_lo,
    double soc_hi);

/*
 * v* at auxiliary load aux (W) and state of charge soc (fraction): a 1 km/h scan
 * of VSTAR_V_LO..VSTAR_V_HI, then golden-section refinement to 1e-9 relative.
 * Refuses an optimum at either end of the range (the vehicle uses no energy per
 * time, or the speed is beyond any road).
 */
int ev_vstar(const struct ev_vehicle *veh, double aux, double soc, struct ev_vstar *out,
    struct ev_err *err);

/*
 * The run of the `vstar` command from the session parameters: results at load aux
 * (W), series aux / v_star / range / wh_per_km over loads 0..aux_to by aux_step,
 * and the Fig. 7.5 family (series v and wh_per_km_<k> at four loads, with the
 * optimum of each as results v_star_kmh_<k>).
 */
int ev_vstar_run(const struct ev_params *p, double aux, double aux_to, double aux_step,
    const char *title, struct ev_run **out, struct ev_err *err);

/* The results of a vstar run (`help results vstar`). */
extern const struct run_schema ev_vstar_schema;

#endif
