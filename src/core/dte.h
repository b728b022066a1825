/*
 * Full-battery discharges and the Distance-to-Empty algorithms of thesis Sec. 6.4
 * and Chapters 7-9: a discharge driven by any 1 Hz speed source, the conventional
 * estimators (eqs. 7.19-7.24), the regression estimator (eqs. 8.1-8.22), its
 * training, and the Monte Carlo comparison of Sec. 9.2 run on a thread pool with
 * results that do not depend on the thread count.
 */
#ifndef EV_DTE_H
#define EV_DTE_H

#include <stddef.h>
#include <stdint.h>

#include "err.h"
#include "hash.h"
#include "params.h"
#include "results.h"
#include "rng.h"
#include "rls.h"
#include "stats.h"
#include "vehicle.h"

/* A 1 Hz speed source: the Markov generator, a cycle mix, a test trace. */
struct dte_source {
	double city_frac;	/* share of city driving when the source knows it, else -1 */
	int (*next)(void *ctx, double *v_mps, int *mode, int *segment,
	    struct ev_err *err);
	void (*close)(void *ctx);
	void *ctx;
	/*
	 * Optional: n samples at once as n calls of next; returns how many (< n: err).
	 * mode and segment are NULL when the discharge does not record them.
	 */
	int (*fill)(void *ctx, double *v_mps, int *mode, int *segment, int n,
	    struct ev_err *err);
};

/*
 * How to open one source per discharge from shared read-only data (cycles, a
 * Markov model). open() may keep the rng pointer; it outlives the source.
 */
struct dte_source_kind {
	int (*open)(const void *cfg, struct ev_rng *rng, struct dte_source *src,
	    struct ev_err *err);
	const void *cfg;
	const char *name;	/* "cycle mix", "markov" */
};

/* The cycle-mix source: standard cycles concatenated at random. */
enum { DTE_CITY, DTE_HIGHWAY, DTE_AGGRESSIVE, DTE_NCLASS };
struct dte_cycle {
	char *name;
	double *v;		/* m/s at 1 Hz */
	size_t n;
	int cls;
};
struct dte_cyclemix {
	struct dte_cycle *c;
	int n;
	size_t cap;
	double aggr_max;	/* largest share of aggressive cycles, fraction */
};
/* Loads a time_s,speed_mps CSV (1 Hz) as a cycle of class cls. */
int dte_cyclemix_add(struct dte_cyclemix *m, const char *path, const char *name,
    int cls, struct ev_err *err);
/* Checks that there is at least one city and one highway cycle. */
int dte_cyclemix_check(const struct dte_cyclemix *m, struct ev_err *err);
void dte_cyclemix_free(struct dte_cyclemix *m);
/* A dte_source_kind.open for a struct dte_cyclemix. */
int dte_cyclemix_open(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err);

/* A constant-speed source (tests: constant consumption). cfg is a double, m/s. */
int dte_const_open(const void *cfg, struct ev_rng *rng, struct dte_source *src,
    struct ev_err *err);

/* What a discharge needs besides its source and temperature. */
struct dte_conf {
	struct ev_vehicle veh;
	struct ev_auxmodel aux;	/* aux_power and the climate load (Fig. 6.13, aux.shape) */
	double idle_v;		/* m/s: below this a sample counts as idle */
	double max_time;	/* s: a discharge longer than this is refused */
};

/* Compiles the vehicle and the auxiliary model from the session parameters. */
int dte_conf_init(struct dte_conf *c, const struct ev_params *p, struct ev_err *err);
/* Auxiliary power at ambient temperature temp (degC), W. */
double dte_aux_power(const struct dte_conf *c, double temp);

/*
 * One discharge, 1 Hz, from full until the usable energy is gone. Cumulative
 * arrays hold the state at the end of each step; index 0 is the start.
 * The arrays are a workspace: reused and grown, so memory follows the longest
 * discharge. The *_s arrays are filled only when recording.
 */
struct dte_trace {
	size_t n, cap;		/* points (steps + 1) */
	double *t, *x;		/* s, m */
	double *eb;		/* remaining energy E_b(t), J (eq. 7.24 basis) */
	double *idle;		/* cumulative idle time, s */
	double *tint;		/* cumulative integral of temperature, degC s */
	double *v_s, *pb_s, *paux_s, *socq_s;	/* speed, P_bn, P_aux, charge SOC */
	double *mode_s, *seg_s;	/* the source's driving mode (1-10) and segment (0-3) */
	int record;
	/*
	 * Set by callers that read only e_bn, soc and the arrays (study, training): the
	 * fast chunks then skip the breakdown sums e_aero ... e_aux of en, which are
	 * left incomplete. e_bn, soc and every array are the same bits either way.
	 */
	int no_breakdown;
	/*
	 * Set by dte_discharge when x never falls (every step's distance >= 0, no NaN),
	 * so a search along x may skip ahead (the evaluation's cursors); 0 otherwise.
	 */
	int x_sorted;
	double e0;		/* usable energy at the start, J */
	double temp;		/* ambient, degC */
	double city_frac;	/* of the source, when it says (else -1) */
	struct ev_energy en;	/* the vehicle model's accumulators */
	long infeasible;
};
void dte_trace_free(struct dte_trace *tr);
int dte_discharge(const struct dte_conf *c, struct dte_source *src, double temp,
    struct dte_trace *tr, struct ev_err *err);

/* Past driving before the discharges: cumulative sums every dx metres. */
struct dte_hist {
	double dx;		/* m */
	int n;			/* rows; row n-1 is "now" */
	double *e, *t, *idle, *tint;	/* J, s, s, degC s from row 0 */
};
void dte_hist_free(struct dte_hist *h);
/* Builds a history of length len (m) from the ends of the traces, in order. */
int dte_hist_build(struct dte_hist *h, const struct dte_trace *const *tr, int ntr,
    double len, double dx, struct ev_err *err);

/* Estimators, in the order of every per-estimator array (rows of dte-estimators.def). */
#define DTE_EST(id, name, label, summary, fn) DTE_##id,
enum {
#include "dte-estimators.def"
	DTE_NEST
};
#undef DTE_EST
extern const char *const dte_est_name[DTE_NEST];	/* "1km", ... "adapt" */

#define DTE_NBINS 10	/* SOC bins (of 10 %) for the residual spread */
#define DTE_NX 4	/* 1, dT, didle, dv */

/* The trained regression model, with the history it was trained against. */
struct dte_model {
	int trained;
	struct ols_fit fit;
	/* With train_soc_min > 0: the fit on every sample, for comparison (not saved). */
	struct ols_fit fit_all;
	int has_fit_all;
	double train_soc_min;	/* %, as trained (not saved) */
	double window;		/* long-term window, m */
	double t_ref;		/* reference temperature of eq. 8.16, degC */
	double s_bin[DTE_NBINS];	/* RMS residual of y per SOC bin */
	double n_bin[DTE_NBINS];
	double t80, t95;	/* t quantiles (df = n - p) of the intervals */
	double cook_mean;
	int cook_outliers;	/* > 3 x mean (Sec. 8.5) */
	int n_discharges;
	double train_lo, train_hi;	/* degC */
	uint64_t seed;
	struct dte_hist hist;
	int hist_logs;		/* logged trips the history came from; 0: simulated (not saved) */
	/*
	 * The adaptive estimator's recursive regression (rls.h): set from the fit when
	 * trained or loaded (counted as one memory, 1/(1 - lambda) samples) or empty,
	 * then updated by dte adapt as discharges are driven. Not in the model file.
	 */
	struct rls adapt;
	/*
	 * The vehicle it was trained for: its name and every setting that changes a
	 * discharge's numbers ("NAME VALUE" lines, as in shards). Both NULL when not
	 * known (a model file written before the record existed). Saved, but not part
	 * of dte_model_hash (the numbers are).
	 */
	char *vehicle;
	char *settings;
	/*
	 * What it was trained on: simulated discharges (dte train) or logged trips
	 * (dte train logs=), with the trips as named, one per line ("A\nB\n"); both
	 * lists NULL unless from logs. DTE_ORIGIN_UNKNOWN: a model file written before
	 * the record existed. Saved, but not part of dte_model_hash.
	 */
	enum dte_origin { DTE_ORIGIN_UNKNOWN, DTE_ORIGIN_SIMULATED, DTE_ORIGIN_LOGS } origin;
	char *train_logs, *history_logs;
};
void dte_model_free(struct dte_model *m);
struct ev_strbuf;
/* Records that m was trained on the logged trips of two comma lists, as named. */
void dte_model_set_logs(struct dte_model *m, const char *train, const char *history);
/* How many names a list of dte_model's (one per line) holds. */
int dte_origin_count(const char *list);
/*
 * Appends the training source in words: "simulated discharges", "3 logged trips
 * (A, B, C), history from 2 (D, E)", or that the file does not record it.
 */
void dte_origin_text(const struct dte_model *m, struct ev_strbuf *b);
struct ev_strbuf;
/* Records the vehicle the model was trained for (copies both strings). */
void dte_model_set_vehicle(struct dte_model *m, const char *name, const char *settings);
/*
 * Appends to b the settings that differ between a and b0 ("NAME VALUE" lines), as
 * "NAME (A vs B0)", the first 8 and "and N more"; returns how many differ.
 */
int dte_settings_diff(const char *a, const char *b0, struct ev_strbuf *b);
/*
 * (Re)starts the adaptive regression: from the offline fit (from_fit) or from
 * nothing, forgetting factor lambda, calibration tolerance tol (relative).
 */
int dte_adapt_reset(struct dte_model *m, double lambda, double tol, int from_fit,
    struct ev_err *err);
/* Writes the model as text (exact: %.17g); atomic. */
int dte_model_save(const struct dte_model *m, const char *path, struct ev_err *err);
int dte_model_load(struct dte_model *m, const char *path, struct ev_err *err);

/* Settings of the estimators and evaluation (from parameters). */
struct dte_opts {
	double window;		/* long-term window, m */
	double short_window;	/* of the blend, m */
	double t_ref;		/* degC */
	double eval_dx;		/* evaluation spacing, m */
	double noise_temp, noise_idle, noise_speed;	/* sd: degC, % points, m/s */
	double strand;		/* overestimate that strands a driver, m */
	double temp_lo, temp_hi;	/* actual discharges, degC */
	double hist_temp;	/* degC */
	double train_lo, train_hi;
	int train_n;
	double train_soc_min;	/* %: samples at SOC <= this are left out of the fit */
	int threads;		/* 0: one per core */
	size_t series_cap;
};
void dte_opts_init(struct dte_opts *o, const struct ev_params *p);

/* Stream tags: every discharge draws from its own stream (seed, tag, index). */
enum { DTE_TAG_HIST = 1, DTE_TAG_TRAIN = 2, DTE_TAG_ACTUAL = 3 };
void dte_stream(struct ev_rng *r, uint64_t seed, int tag, uint64_t index);

/* Explanatory variables of eqs. 8.16-8.18 (degC, % points, km/h). */
struct dte_xvars {
	double dT, didle, dv;
};

/* What an estimator sees at one evaluation point (SI: J, m, J/m). */
struct dte_view {
	double e, e0, x, soc;	/* remaining and usable energy, distance driven, SOC % */
	double p1, plong, pshort;	/* past 1 km, long-term and short-term averages */
	struct dte_xvars xv;	/* the forecast explanatory variables (eqs. 8.16-8.18) */
	const struct dte_model *m;
	/*
	 * Computed once by the caller, not per estimator: the OLS leverage of the
	 * point's x (ols_leverage of {1, dT, didle, dv}), the offline regression's
	 * factor y (eq. 8.6, kept above DTE_YHAT_MIN), sqrt(1 + h_ols), and what the
	 * adaptive regression gives at every point of an evaluation (dte_fixed_init).
	 */
	double h_ols, y_ols, sq_ols;
	const struct dte_fixed *fx;
};

/* What the estimators read of a model that stays the same over an evaluation. */
struct dte_fixed {
	int adapt_ok;		/* the adaptive fit has DTE_NX terms and is not singular */
	double adapt_conf;	/* rls_confidence, NAN without DTE_NX terms */
	double adapt_beta[DTE_NX];
	double adapt_s2;	/* rls_s2 */
};
void dte_fixed_init(struct dte_fixed *fx, const struct dte_model *m);

/*
 * An estimator: p_future returns its estimate of the future consumption p_f (J/m,
 * eq. 7.19 then gives DTE = E_b / p_f). lo80/hi80 receive an 80 % band of p_f, or
 * NAN when the estimator has none; *conf (0..1, or NAN) its own confidence.
 */
struct dte_estimator {
	const char *name, *label, *summary;
	double (*p_future)(const struct dte_view *v, double *lo80, double *hi80, double *conf);
};
extern const struct dte_estimator dte_estimators[DTE_NEST];
/*
 * Every estimator of the table at one point, as p[j] = dte_estimators[j].p_future(
 * v, &lo80[j], &hi80[j], &conf[j]) for j in order, with the functions called directly
 * (so inlined): the evaluation's per-point loop.
 */
void dte_estimate_all(const struct dte_view *v, double *p, double *lo80, double *hi80,
    double *conf);

/* The last stretch where an overestimate strands a driver (dte score), m. */
#define DTE_END_WINDOW 20e3

/* Per-discharge result of the evaluation (streamed into the study's sums). */
struct dte_rec {
	double temp, x_f;	/* degC, m */
	struct dte_xvars xv;	/* at key-on, true future */
	double keyon[DTE_NEST];	/* e_DTE(t0), m (eq. 7.9) */
	double strand_dist[DTE_NEST];	/* m driven while overestimating by > strand */
	int strand[DTE_NEST];	/* ever overestimated by > strand */
	int in80, in95;		/* true DTE inside the interval at key-on */
	double in80_dist, in95_dist;	/* m driven with the truth inside */
	double yhat0;		/* regression factor at key-on */
	long infeasible;
	/* Eqs. 9.1-9.2 per third (start, middle, end): sums and counts. */
	double over[DTE_NEST][3], under[DTE_NEST][3];
	int n_over[DTE_NEST][3], n_under[DTE_NEST][3];
	/* The scoreboard's (dte score; not in shard files): */
	double abs_err[DTE_NEST][3];	/* sum of |e_DTE| per third, m */
	int n_third[3];			/* evaluation points per third */
	double worst_end[DTE_NEST];	/* largest e_DTE with true DTE <= DTE_END_WINDOW, m */
	double jitter[DTE_NEST];	/* sum of |change of estimate + distance driven|, m */
	double jitter_dx;		/* the distance those changes cover, m */
	int cov80[DTE_NEST];		/* key-on truth inside the 80 % band; -1: no band */
	double cov80_dist[DTE_NEST];	/* m driven with the truth inside it */
	double conf0;			/* the adaptive estimator's confidence at key-on */
	/* Points where an estimator's p_f was DTE_P_MIN or less (a km that gave back
	 * energy): its DTE there is e / DTE_P_MIN, a bound of no meaning. */
	int n_floor[DTE_NEST];
};

/*
 * Evaluates every estimator along a finished discharge at every eval_dx metres.
 * noise (3, may be NULL) is the forecast error of the future temperature, idle
 * share and mean speed. run (may be NULL) receives the dte series, and, when the
 * trace was recorded, t, v, soc, e_b, p_b, p_aux, temp, mode, segment at the same
 * points (for the dashboard).
 */
int dte_evaluate(const struct dte_model *m, const struct dte_opts *o,
    const struct dte_trace *tr, const double *noise, struct dte_rec *rec,
    struct ev_run *run, struct ev_err *err);

/* The history (Sec. 8.4): discharges at hist_temp until the window is covered. */
int dte_make_history(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, struct dte_hist *h, struct ev_err *err);

/*
 * Trains: history, then o->train_n discharges at temperatures uniform in
 * [train_lo, train_hi], samples at every 1 % SOC (eq. 8.22), OLS. run (may be
 * NULL) receives the residual histogram and Cook's distances.
 */
int dte_train(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_opts *o, uint64_t seed, struct dte_model *m, struct ev_run *run,
    struct ev_err *err);

/* The regression fit of n training samples (DTE_SAMPLES per discharge of ndis). */
int dte_fit_samples(struct dte_model *m, const struct dte_opts *o, double *x, double *y,
    double *soc, size_t n, int ndis, struct ev_run *run, struct ev_err *err);
/*
 * Trains m on logged trips (Sec. 8.4 with real drives): the history from hist (nh
 * traces, dte_trace_from_log, in order; they must cover the long-term window), the
 * samples of every training trace at its own mean ambient. Refuses fewer than
 * DTE_LOG_MIN_TRIPS training trips.
 */
#define DTE_LOG_MIN_TRIPS 3
int dte_train_traces(const struct dte_trace *const *hist, int nh,
    const struct dte_trace *const *train, int nt, const struct dte_opts *o,
    struct dte_model *m, struct ev_run *run, struct ev_err *err);
/*
 * The regression's samples of one finished discharge, one per 1 % SOC from 100 %
 * (eq. 8.22): rows of x (DTE_SAMPLES x DTE_NX: 1, dT, didle, dv), y = p_f / p_long
 * (eq. 8.19) and the SOC (%) of each, against history h with the long-term window
 * (m) and reference temperature of the model. What training fits, and what the
 * adaptive regression learns from once a discharge has ended (only then is p_f known).
 */
#define DTE_SAMPLES 100
int dte_samples(const struct dte_hist *h, const struct dte_opts *o, double window,
    double t_ref, const struct dte_trace *tr, double *x, double *y, double *soc);

/* One actual discharge (stream seed/ACTUAL/index) with its evaluation. */
int dte_actual(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed,
    uint64_t index, const double *temp, struct dte_trace *tr, struct dte_rec *rec,
    struct ev_run *run, struct ev_err *err);

/* The results of a study (dte study, dte merge): `help results dtestudy`. */
extern const struct run_schema dte_study_schema;

/*
 * Monte Carlo study of n actual discharges (Sec. 9.2); results into run. Before
 * every discharge it checks ev_cancelled() (cancel.h): once set, the study ends
 * with the error "interrupted" and nothing is stored. Training likewise.
 */
int dte_study(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed, size_t n,
    struct ev_run *run, struct ev_err *err);

/*
 * The study's sums. Fed records in index order they give exactly the results of
 * dte_study (which is built on them), however the records were computed.
 */
struct dte_acc;
struct dte_acc *dte_acc_new(size_t series_cap);
/* Adds one record; the first series_cap also go into run's per-discharge series. */
void dte_acc_add(struct dte_acc *a, const struct dte_rec *r, struct ev_run *run);
/* The study's results (at least two records). */
void dte_acc_results(const struct dte_acc *a, struct ev_run *run);
void dte_acc_free(struct dte_acc *a);

/* Receives one record per discharge, in index order; non-zero stops the study. */
typedef int (*dte_rec_fn)(void *arg, uint64_t index, const struct dte_rec *rec,
    struct ev_err *err);
/* Runs actual discharges first .. first + count - 1 on the pool, handing each to fn. */
int dte_study_range(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, uint64_t seed, uint64_t first,
    uint64_t count, dte_rec_fn fn, void *arg, struct ev_err *err);

/*
 * Shards: a study of n discharges split into k contiguous blocks; shard i (0-based)
 * runs indices [floor(i n / k), floor((i + 1) n / k)) and writes their records
 * (format in dte-shard.c: a header with n, seed, i/k, range, temps and fingerprints, then
 * one line of C99 hex floats per discharge, then "end COUNT"). dte_merge reads all k
 * files and gives exactly the results of dte_study(n).
 */
struct dte_shard_hdr {
	uint64_t n, seed, k, i;
	double temp_lo, temp_hi;	/* degC */
	uint64_t h_params;	/* vehicle and evaluation settings */
	uint64_t h_model;	/* the trained model (dte_model_hash) */
	uint64_t h_source;	/* the speed source's data */
	/*
	 * Every setting that changes a discharge's numbers, one "NAME VALUE" per line
	 * (dte_session_settings), so dte merge can name what differs. Written by
	 * dte_shard_run; dte_merge's *hdr gets none (NULL).
	 */
	const char *settings;
	/*
	 * The vehicle record of the model the shard ran with (struct dte_model's vehicle
	 * and settings; NULL for a model without one), written as model_vehicle and
	 * model_param lines so that dte merge can say whether the merged study's model
	 * was trained for the current vehicle. dte_merge's *hdr gets the shards' common
	 * record, allocated (dte_shard_hdr_free), and model_record 1; model_record 0 and
	 * NULLs when the shards carry none (a model without a record, or files of an
	 * older evbench), -1 when their records differ.
	 */
	char *model_vehicle, *model_settings;
	int model_record;
};
/* Frees what dte_merge allocated in h (the model's vehicle record). */
void dte_shard_hdr_free(struct dte_shard_hdr *h);
void dte_shard_range(uint64_t n, uint64_t k, uint64_t i, uint64_t *first,
    uint64_t *count);
/*
 * Runs shard h->i of h->k and writes it to path atomically (a temporary, then a
 * rename: an interrupted shard leaves no file). run (may be NULL) receives the
 * shard's own study results when it has two or more discharges.
 */
int dte_shard_run(const char *path, const struct dte_shard_hdr *h,
    const struct dte_conf *c, const struct dte_source_kind *sk, const struct dte_model *m,
    const struct dte_opts *o, struct ev_run *run, struct ev_err *err);
/*
 * Merges shard files (any order) into run; refuses missing, duplicate and mismatched
 * shards naming the files. *hdr receives the common header.
 */
int dte_merge(char *const *paths, int npaths, size_t series_cap, struct dte_shard_hdr *hdr,
    struct ev_run *run, struct ev_err *err);

/* The settings of dte_opts that the evaluation of actual discharges reads. */
uint64_t dte_opts_hash(uint64_t h, const struct dte_opts *o);
/* The model as dte save writes it (so a loaded model hashes as the trained one). */
uint64_t dte_model_hash(uint64_t h, const struct dte_model *m);

/* Eq. 7.15: fractional DTE error from the fractional error in p_f. */
double dte_err_frac(double e_pf);

/* Resolves threads = 0 to the number of online cores. */
int dte_threads(int threads);

#endif
