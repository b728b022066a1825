/*
 * The adaptation study of issue 20: a "driver" unlike the training data (another
 * season's temperatures, a heavier vehicle, more aggressive driving: whatever the
 * conf and source given here differ in) drives n discharges in a row; before each,
 * the offline regression and the adaptive one (rls.h, learning from each finished
 * discharge's 100 samples) are scored on it. reps independent replications
 * (stream seed, DTE_TAG_ADAPT, rep n + j) run on the pool: identical for any
 * thread count. The long-term average p_long stays the model's history, so the
 * study isolates what the coefficients learn.
 */
#ifndef EV_DTE_ADAPT_H
#define EV_DTE_ADAPT_H

#include "dte.h"

#define DTE_TAG_ADAPT 5

struct dte_adapt_opts {
	int n, reps;		/* discharges per replication, replications */
	double lambda, tol;	/* the adaptive regression's forgetting factor, tolerance */
	int from_fit;		/* start from the offline model (else from nothing) */
	double temp_lo, temp_hi;	/* degC, uniform per discharge */
};

/* One discharge of one replication. */
struct dte_adapt_rec {
	double keyon_off, keyon_ad;	/* key-on errors, m */
	double mae_off, mae_ad;		/* mean |e_DTE| along the discharge, m */
	double conf;			/* the adaptive estimator's confidence at key-on */
};

/*
 * Fills out[rep * n + j]. final (may be NULL) receives replication 0's regression
 * after its last discharge.
 */
int dte_adapt_study(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, const struct dte_adapt_opts *ao,
    uint64_t seed, struct dte_adapt_rec *out, struct rls *final,
    struct ev_err *err);

#endif
