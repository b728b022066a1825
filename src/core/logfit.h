/*
 * Vehicle parameters fitted to logged trips: the named parameters are moved
 * (within their bounds from the parameter table) until the modelled battery power
 * of every ~10 s window of every trip matches the log in the least-squares sense
 * (logmodel.h says how a trip is modelled; fit.h how the fit is made).
 */
#ifndef EV_LOGFIT_H
#define EV_LOGFIT_H

#include "fit.h"
#include "logmodel.h"

/* The parameters `fit` accepts, as "cda crr ...". */
extern const char logfit_fittable[];
/* 1 when parameter id may be fitted. */
int ev_logfit_is_fittable(int id);

/* How one trip compares with the model. */
struct ev_logfit_trip {
	size_t nw;		/* windows compared */
	double duration_s;
	double e_model_J, e_log_J;	/* battery energy over those windows */
	double rms_W, mean_W;	/* window residuals (model - log) */
	long infeasible;	/* intervals the vehicle could not drive */
};

/* Compares trip m with the vehicle of parameters p. */
int ev_logfit_compare(const struct ev_logmodel *m, const struct ev_params *p,
    struct ev_logfit_trip *t, struct ev_err *err);

/*
 * Fits parameters ids[0..np-1] of p (starting from their values in p) to the
 * trips m[0..nm-1]. On success res holds the estimates (SI), standard errors,
 * the verdict and one group per trip; trips[] the comparison at the estimate.
 * p is not changed.
 */
int ev_logfit_run(const struct ev_params *p, const struct ev_logmodel *m, int nm,
    const int *ids, int np, struct fit_result *res, struct ev_logfit_trip *trips,
    struct ev_err *err);

/* Points of logged heater + A/C power against ambient temperature. */
struct ev_logaux {
	double *t, *p;		/* degC, W */
	int *group;
	size_t n, cap;
};

/*
 * Adds log's windows of window_s seconds as points of group: the median of the
 * aux channel (so pulses of 1-3 s do not count) at the mean ambient. Refuses a
 * log without aux or ambient channel.
 */
int ev_logaux_add(struct ev_logaux *a, const struct ev_log *log, int group,
    double window_s, struct ev_err *err);
void ev_logaux_free(struct ev_logaux *a);

#endif
