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

/*
 * The rows ev_set_energy_results, set_braking_results, set_empty_results
 * and set_cruise_results (design.c) write, shared by the schemas of the runs that call them.
 */
#define ENERGY_ROWS \
	{ "energy_kWh", "kWh", "battery energy used (E_b, the sum of the e_* rows)" }, \
	{ "wh_per_km", "Wh/km", "energy_kWh over the distance driven" }, \
	{ "distance_km", "km", "distance driven" }, \
	{ "time_s", "s", "time taken" }, \
	{ "avg_speed_kmh", "km/h", "average speed" }, \
	{ "avg_battery_power_kW", "kW", "average battery power (energy over time)" }, \
	{ "peak_battery_power_kW", "kW", "highest battery power of any step" }, \
	{ "infeasible_steps", "", "steps the motor or battery could not deliver" }, \
	{ "outside_map_steps", "", "steps outside the motor efficiency map" }, \
	{ "soc_end_pct", "%", "battery state of charge at the end" }, \
	{ "e_aero_kWh", "kWh", "energy into aerodynamic drag" }, \
	{ "e_roll_kWh", "kWh", "energy into rolling resistance" }, \
	{ "e_grade_kWh", "kWh", "net energy into climbing" }, \
	{ "e_inertia_kWh", "kWh", "net kinetic energy gained" }, \
	{ "e_brake_kWh", "kWh", "energy lost in the brakes" }, \
	{ "e_drive_loss_kWh", "kWh", "drivetrain (gear, chain) loss" }, \
	{ "e_motor_loss_kWh", "kWh", "motor loss" }, \
	{ "e_ctrl_loss_kWh", "kWh", "motor controller loss" }, \
	{ "e_batt_loss_kWh", "kWh", "battery internal (I^2 R) loss" }, \
	{ "e_aux_kWh", "kWh", "auxiliary loads" }, \
	{ "regen_kWh", "kWh", "braking energy returned to the pack (not a summand)" }
#define BRAKING_ROWS \
	{ "psi", "", "average over cruise speed from braking (psi, Sec. 2.5)" }, \
	{ "avg_speed_braking_kmh", "km/h", "average speed with braking (eq. 2.57)" }, \
	{ "time_braking_s", "s", "race time with braking (eq. 2.58)" }, \
	{ "braking_ke_kWh", "kWh", "kinetic energy braked away in the turns (eq. 2.61)" }
#define EMPTY_ROWS \
	{ "battery_empty", "", "1 if the pack reached its minimum charge" }, \
	{ "battery_empty_km", "km", "where it did" }

#endif
