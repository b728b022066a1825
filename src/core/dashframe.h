/*
 * The frame model of the live DTE dashboard: what is shown, computed from a finished
 * discharge run replayed in scaled time. UI-free (no curses) so tests check frames
 * without a terminal; src/ui/dash.c only draws these frames.
 */
#ifndef EV_DASHFRAME_H
#define EV_DASHFRAME_H

#include <stddef.h>

#include "err.h"
#include "results.h"

#define DASH_MAX_EST 8

/* One estimator column of the run: "dte_blend" -> label "blend". */
struct dash_est {
	const char *label;
	const struct ev_series *dte;	/* km */
	const struct ev_series *conf;	/* the estimator's own confidence, %, or NULL */
};

struct dash_model {
	const struct ev_run *run;
	int dte;			/* 1: a DTE run; 0: a Part I run (no estimators) */
	double x_scale;			/* series x to km (1, or 1e-3 when x is in m) */
	size_t n;			/* rows */
	const struct ev_series *t, *x, *v, *p_b, *soc, *e_b, *temp, *p_aux, *mode,
	    *segment, *dte_true, *i_m, *i_b, *v_b, *elev, *run_mode;
	struct dash_est est[DASH_MAX_EST];
	int nest;
	unsigned shown;			/* bit i: estimator i shown */
	int shown_set;			/* which preset of the `a` key */
	double pos;			/* fractional row being shown */
	double scale;			/* simulated seconds per wall second */
	int paused;
	int help;			/* key help overlay on */
	double e_full_kwh;		/* energy at the start */
};

struct dash_frame {
	size_t row;
	double t_s, x_km, v_kmh, p_b_kw, soc_pct, e_used_kwh, e_rem_kwh;
	double temp_c, p_aux_kw, dte_true_km;
	double i_m_a, i_b_a, v_b_v, elev_m;	/* NaN when the run has none */
	int limit;			/* fullthrottle: 1 current-, 2 voltage-limited, else 0 */
	int mode, segment;		/* -1 when the run has none */
	int nest;
	const char *label[DASH_MAX_EST];
	double dte_km[DASH_MAX_EST], err_km[DASH_MAX_EST];
	double conf_pct[DASH_MAX_EST];	/* NaN: the estimator reports none */
	int shown[DASH_MAX_EST];
	double scale;
	int paused, done;
};

/*
 * Binds the model to a run: a "dte" run (x, dte_true, dte_* and the discharge
 * series) or any Part I run with t, x and v (fullthrottle, constspeed, constpower,
 * cycle), whose chart is then speed versus distance.
 */
int dash_model_init(struct dash_model *m, const struct ev_run *run, struct ev_err *err);
/* Advances by wall_dt seconds of real time at the model's scale (no-op when paused). */
void dash_model_advance(struct dash_model *m, double wall_dt);
/* Steps one row, or as many rows as cover dist_km of driving. */
void dash_model_step(struct dash_model *m);
void dash_model_step_km(struct dash_model *m, double dist_km);
/* Time scale up (+1) or down (-1) through 1, 2, 5, 10 ... 1000. */
void dash_model_rescale(struct dash_model *m, int dir);
/* Cycles the shown estimators: all, then each alone, then the conventional ones. */
void dash_model_cycle_shown(struct dash_model *m);
void dash_frame_at(const struct dash_model *m, struct dash_frame *f);

/*
 * The strip chart of DTE versus distance, true and shown estimators, up to the
 * current row, into a w x h grid of characters ('.' background, '*' true DTE,
 * '1'.. for the estimators, '^' on the top row where an estimator is above the
 * scale) with the axis ranges returned. Cells row 0 is the top.
 */
void dash_chart(const struct dash_model *m, int w, int h, char *cells,
    double *x_max_km, double *y_max_km);

/* Names of the driving modes (1..10) and segment types (0..3). */
const char *dash_mode_name(int mode);
const char *dash_segment_name(int segment);

#endif
