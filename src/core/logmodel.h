/*
 * A logged trip re-simulated with a vehicle: the logged speed (and the grade
 * from the logged elevation) driven through the backward model, compared with
 * the logged battery power window by window. The windows (about 10 s) average
 * out the logger's time skew between speed and current; the fit (logfit.c)
 * minimises their residuals and `run log` reports the same comparison.
 *
 * The auxiliary load of a window is aux_power plus the logged heater + A/C power
 * (its median over the window, so the 1-3 s pulses of a bad heater channel do not
 * count) when the log has that channel, else the vehicle's aux model at the
 * logged ambient temperature, else aux_power alone. The grade is run log's
 * (ev_log_grade: elevation over 100 m), 0 where the elevation is unusable. The
 * road load of a window is the vehicle's at the window's mean ambient temperature
 * and elevation (ev_vehicle_at_ambient: crr.per_degc, rho.source), as run log's
 * is at each sample's.
 */
#ifndef EV_LOGMODEL_H
#define EV_LOGMODEL_H

#include <stddef.h>

#include "err.h"
#include "evlog.h"
#include "params.h"
#include "vehicle.h"

struct ev_logwin {
	size_t i0, i1;		/* samples i0..i1 (intervals i0..i1-1) */
	double dt;		/* s */
	double p_log;		/* mean logged battery power, W */
	double hvac_w;		/* median logged heater + A/C, W (NaN: not logged) */
	double ambient_C;	/* mean ambient (NaN: not logged) */
	double elev_m;		/* mean elevation (NaN: not logged) */
};

struct ev_logmodel {
	const struct ev_log *log;
	double *grade;		/* per interval, rise/run */
	const char *grade_why;	/* why the elevation was not used, or NULL */
	size_t nw;
	struct ev_logwin *w;
	double duration_s;	/* of the windows kept */
	size_t dropped;		/* windows left out for an empty power or speed cell */
};

#define LOGMODEL_WINDOW_S 10.0

/*
 * Windows the log. Refuses a log without battery power (nothing to compare the
 * model with) or shorter than one window.
 */
int ev_logmodel_init(struct ev_logmodel *m, const struct ev_log *log, double window_s,
    struct ev_err *err);
void ev_logmodel_free(struct ev_logmodel *m);

/* The auxiliary load of window w with the vehicle's parameters p, W. */
double ev_logmodel_aux(const struct ev_logmodel *m, size_t w, const struct ev_params *p);

/*
 * Modelled mean battery power of every window (p_model[nw], W) with vehicle veh
 * (compiled from p). Returns the count of intervals the motor or battery could
 * not deliver (flagged by the backward model, clamped).
 */
long ev_logmodel_eval(const struct ev_logmodel *m, const struct ev_vehicle *veh,
    const struct ev_params *p, double *p_model);

#endif
