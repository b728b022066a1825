/*
 * The design runs of thesis Chapter 2: full throttle (Sec. 2.2), constant speed
 * (2.3) and constant power (2.4) over a course, any speed trace, the braking
 * estimates (2.5), the motor-power and battery sizing of Sec. 2.6, and the
 * consumption and terminal-velocity curves. Each fills a struct ev_run (results in
 * display units, see results.h) from the parameters; none prints anything.
 */
#ifndef EV_DESIGN_H
#define EV_DESIGN_H

#include "columns.h"
#include "course.h"
#include "csv.h"
#include "err.h"
#include "params.h"
#include "results.h"

/*
 * Full throttle from rest on a straight road of the `grade` parameter (forward
 * model, eqs. 2.22-2.36). duration > 0 runs that long; 0 runs until the
 * acceleration falls below fullthrottle.accel_min (or fullthrottle.max_time).
 */
int ev_run_fullthrottle(const struct ev_params *p, double duration, const char *title,
    struct ev_run **out, struct ev_err *err);

/*
 * What ev_run_constspeed and ev_run_constpower return for a run the vehicle cannot
 * give (a step beyond p_motor_max or the pack's power): refused, with err saying
 * where and by how much; a sweep keeps such a point as a gap.
 */
#define EV_RUN_INFEASIBLE (-2)

/* Constant speed (m/s) over the course (backward-looking, Sec. 2.3). */
int ev_run_constspeed(const struct ev_params *p, const struct course *c, double speed,
    const char *title, struct ev_run **out, struct ev_err *err);

/* Constant motor output power (W) over the course (eqs. 2.53-2.55). */
int ev_run_constpower(const struct ev_params *p, const struct course *c, double power,
    const char *title, struct ev_run **out, struct ev_err *err);

/*
 * A speed trace read through the column vocabulary (columns.h): time and speed, and
 * optionally grade; without one the `grade` parameter applies. name is used in
 * messages.
 */
int ev_run_cycle(const struct ev_params *p, const struct col_data *cyc, const char *name,
    const char *title, struct ev_run **out, struct ev_err *err);

/*
 * Section 2.6: for a race average speed avg_b (m/s, braking included) the
 * constant-speed lower bound at avg_b / psi_speed, the constant-power upper bound
 * with P_m solved so the average is avg_b / psi_power, their mean, and the
 * full-throttle check.
 */
int ev_run_size(const struct ev_params *p, const struct course *c, double avg_b,
    const char *title, struct ev_run **out, struct ev_err *err);
/* The results ev_run_size sets (results.h): `help results size`. */
extern const struct run_schema ev_size_schema;
extern const struct run_schema ev_constspeed_schema, ev_constpower_schema;
extern const struct run_schema ev_fullthrottle_schema, ev_cycle_schema;
extern const struct run_schema ev_consumption_schema, ev_terminal_schema;

/*
 * Battery energy per distance at constant speed on a flat road (the `grade`
 * parameter applies) for each auxiliary load aux[i] (W), speeds from v_from to
 * v_to by v_step (m/s); reports the range-optimal speed of each load.
 */
int ev_curve_consumption(const struct ev_params *p, const double *aux, int naux,
    double v_from, double v_to, double v_step, const char *title, struct ev_run **out,
    struct ev_err *err);

/* Coasting terminal velocity versus downhill grade (degrees), thesis Fig. 2.10. */
int ev_curve_terminal(const struct ev_params *p, double deg_from, double deg_to,
    double deg_step, const char *title, struct ev_run **out, struct ev_err *err);

/* Kinetic energy lost braking in n turns from v1 to v2 (eq. 2.61), J. */
double ev_braking_ke(double m, double n, double v1, double v2);

/*
 * The energy results of a run (energy_kWh, wh_per_km, time_s, the breakdown ...)
 * from its running sums: the names every course run reports.
 */
struct ev_energy;
void ev_set_energy_results(struct ev_run *r, const struct ev_energy *e);

/* Coasting terminal velocity on a downhill of angle beta (rad), m/s; 0 if none. */
double ev_terminal_speed(const struct ev_params *p, double beta);

#endif
