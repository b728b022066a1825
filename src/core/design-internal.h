/* What the design runs share (internal to src/core; the API is design.h). */
#ifndef EV_DESIGN_INTERNAL_H
#define EV_DESIGN_INTERNAL_H

#include "design.h"
#include "vehicle.h"

#define KMH 3.6
#define MPH 0.44704
#define SERIES_ROWS 4000	/* course runs keep about this many rows */
#define MAX_STEPS 20000000L	/* no run ever takes this many steps */

/*
 * Top speed at throttle s where the traction force meets the road load on grade,
 * by bisection below the no-load speed v_noload (m/s).
 */
double ev_top_speed(const struct ev_vehicle *veh, double v_noload, double s, double soc,
    double grade);
/* Speed with no load at all on the motor: the all-on voltage times K_theta, m/s. */
double ev_noload_speed(const struct ev_vehicle *veh, double soc);
/*
 * Makes room for n more series, so pointers to series taken now stay valid while
 * the next n are created (run_series grows one array).
 */
void ev_reserve_series(struct ev_run *r, size_t n);

#endif
