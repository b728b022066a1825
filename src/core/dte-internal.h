/* What the DTE source files share (internal to src/core; the API is dte.h). */
#ifndef EV_DTE_INTERNAL_H
#define EV_DTE_INTERNAL_H

#include <math.h>

#include "dte.h"
#include "fminmax.h"

/* ---- the estimators' view of a discharge (dte-estimate.c; training reads it too) */

struct dte_cum {
	double e, t, idle, tint;
};

/* A window over the past that only moves forward (a cursor into the trace). */
struct dte_window {
	double len;
	size_t cur;
};

struct dte_evalctx {
	const struct dte_hist *h;
	const struct dte_trace *tr;
	double hlen;		/* history length, m */
	struct dte_cum htot;	/* sums over the whole history */
	struct dte_window w1, wl, ws;
};

/* The state of the past and the future at trace point k. */
struct dte_point {
	double plong, p1, pshort;	/* J/m */
	double tp, idlep, vp;		/* past window: degC, %, m/s */
	double tf, idlef, vf;		/* future: degC, %, m/s */
};

/* The sums of the history, and windows of the given lengths (m), over trace tr. */
void dte_evalctx_init(struct dte_evalctx *ec, const struct dte_hist *h, const struct dte_trace *tr,
    double wlong, double wshort);
/* The state of the past and the future at trace point k. */
void dte_eval_point(struct dte_evalctx *ec, size_t k, struct dte_point *pt);
/* Eqs. 8.16-8.18 from the past and the (estimated) future; noise may be NULL. */
void dte_xvars_of(const struct dte_point *pt, double t_ref, const double *noise,
    struct dte_xvars *xv);
#define DTE_YHAT_MIN 0.05	/* the adjustment factor is kept above this (eq. 8.5) */
#define DTE_P_MIN 1e-3		/* J/m: a consumption estimate is kept above this */

/* The 10 % SOC bin of the regression's error statistics (0: 100-90 %). */
static inline int
dte_soc_bin(double soc)
{
	int b = (int)((100 - soc) / 10);

	return b < 0 ? 0 : b >= DTE_NBINS ? DTE_NBINS - 1 : b;
}

/* Allocates a zeroed history of n points dx apart. */
void dte_hist_alloc(struct dte_hist *h, int n, double dx);

/* ---- datasets (dte-train.c; the study draws its discharges the same way) */

/*
 * One worker's trace with a gap after it: its energy accumulators are written every
 * step, and sharing a cache line with the next worker's trace (read every step)
 * made two threads slower than one.
 */
struct worker_trace {
	struct dte_trace tr;
	char gap[128];
};

/* One discharge of a dataset at temperature temp from stream rng. */
int dte_dataset_discharge(const struct dte_conf *c, const struct dte_source_kind *sk,
    struct ev_rng *rng, double temp, struct dte_trace *tr, struct ev_err *err);

/* ---- file formats (dte-model.c; shard files use it too) */

/* Reads n numbers after the key on one line. Returns 0, or -1. */
int dte_get_vec(char **p, double *v, int n);

#endif
