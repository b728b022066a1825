/*
 * The stochastic speed-profile generator of thesis Section 6.2: a Markov chain over
 * ten driving modes built from speed traces. (Interface fixed here so the DTE and
 * dashboard code can be written against it; markov-build.c, markov-file.c and
 * markov-gen.c implement it.)
 *
 * Modes: 1-4 deceleration (4 the most aggressive), 5 cruise, 6-9 acceleration
 * (8 the most aggressive, as the thesis zeroes columns 4 and 8), 10 idle.
 * Segments: 0 city, 1 city less aggressive, 2 highway, 3 highway less aggressive.
 */
#ifndef EV_MARKOV_H
#define EV_MARKOV_H

#include <stddef.h>

#include "err.h"
#include "params.h"
#include "rng.h"

#define MARKOV_MODES 10
#define MARKOV_SEGMENTS 4

struct markov_model;	/* snippets, clusters and the four TPMs */

struct markov_gen_opts {
	double city_frac;	/* share of city driving in [0, 1]; < 0: random */
	double calm_frac;	/* share of less-aggressive driving; < 0: random */
	double tol;		/* snippet start-speed tolerance, fraction of speed */
	double segment_s;	/* length of a city/highway, calm/normal segment, s */
};

struct markov_gen;	/* a running generator: one profile, sample by sample */

/* Generator options from the markov.* parameters' defaults (markov_conf_init). */
void markov_gen_opts_default(struct markov_gen_opts *o);
struct markov_gen *markov_gen_new(const struct markov_model *m,
    const struct markov_gen_opts *o, struct ev_rng *rng);
/*
 * The next 1 Hz sample: speed (m/s), mode (1..10), segment (0..3). Profiles start
 * from rest and go on for as long as they are asked. Returns 0, or -1 with err.
 */
int markov_gen_next(struct markov_gen *g, double *v, int *mode, int *segment,
    struct ev_err *err);
void markov_gen_free(struct markov_gen *g);

void markov_model_free(struct markov_model *m);

/*
 * ---- Additions: model building, inspection, save/load (everything below is new;
 * the declarations above are the fixed interface). ----
 *
 * Ordering rule within clusters (k-means on standardised (mean speed, mean
 * acceleration) of the snippets, 4 clusters per group): the deceleration clusters are
 * ordered by the magnitude of their centroid's mean deceleration, mode 1 the gentlest
 * and mode 4 the largest; the acceleration clusters by their centroid's mean
 * acceleration with 8 the largest, 9 the second largest, 7 the third and 6 the
 * smallest (6 < 7 < 9 < 8). Why: the thesis builds its less-aggressive matrices by
 * zeroing columns 4 and 8, "the largest deceleration and acceleration modes", so those
 * two must be the most aggressive; the rest are kept in ascending order.
 */
#define MARKOV_IDLE 10
#define MARKOV_CRUISE 5

/* Table 6.1 labels of one point (the step from it to the next point). */
enum markov_raw {
	MARKOV_RAW_DECEL = 1,
	MARKOV_RAW_CRUISE = 2,
	MARKOV_RAW_ACCEL = 3,
	MARKOV_RAW_IDLE = 4,
};

/* Histogram bins kept for `markov compare`. */
#define MARKOV_VBINS 40		/* 5 km/h wide from 0 */
#define MARKOV_VBIN_KMH 5.0
#define MARKOV_ABINS 40		/* 0.25 m/s^2 wide from -5 m/s^2 */
#define MARKOV_ABIN 0.25
#define MARKOV_AMIN (-5.0)

struct markov_build_opts {
	double idle_speed;	/* below it a point is idle, m/s (also the join floor) */
	double highway_speed;	/* micro-trips reaching it are highway, m/s (65 km/h) */
	double max_accel;	/* physical bound |dv/dt|, m/s^2 */
	int min_snippet;	/* snippets with fewer points are dropped (3) */
	int restarts;		/* k-means++ restarts, best inertia kept */
};

/* One snippet: consecutive points of one Table 6.1 mode (plus a tail: markov-build.c). */
struct markov_snippet {
	size_t off;		/* first speed in markov_model.v */
	int len;		/* points emitted (= seconds at 1 Hz), tail included */
	int core;		/* points of its Table 6.1 run (the rest: dropped ones) */
	int mode;		/* 1..10 */
	int cls;		/* 0 city, 1 highway (its micro-trip's maximum speed) */
	int from_rest;		/* the point before it was idle */
	double v_entry;		/* speed it comes from: its first point, or for a snippet
				   that starts from rest the idle point before it, m/s */
	double v_exit;		/* speed it leads to: the point after it, or its last
				   point when it ends at rest (an idle snippet), m/s */
	double mean_v;		/* m/s */
	double mean_a;		/* (v_exit - v[0]) / len, m/s^2 */
	double max_step;	/* largest |dv| over its steps incl. the exit step, m/s */
};

/* Speed-profile statistics, for the source traces and generated profiles alike. */
struct markov_stats {
	double samples;
	double vhist[MARKOV_VBINS];	/* counts of samples */
	double ahist[MARKOV_ABINS];	/* counts of steps */
	double idle;			/* idle samples */
	double microtrips;		/* complete micro-trips (rest to rest) */
	double microtrip_m;		/* their total distance, m */
	double microtrip_s;		/* their total duration, s */
};

/* The model; callers read it, only markov-build.c and markov-file.c write it. */
struct markov_model {
	struct markov_build_opts o;
	double *v;			/* speeds of all snippets, m/s */
	size_t nv, capv;
	struct markov_snippet *sn;
	size_t nsn, capsn;
	size_t *by_mode[MARKOV_MODES];	/* snippet indices per mode (index mode-1) */
	size_t nby[MARKOV_MODES];
	double count[2][MARKOV_MODES][MARKOV_MODES];	/* [city/highway][from][to] */
	double tpm[MARKOV_SEGMENTS][MARKOV_MODES][MARKOV_MODES];
	int observed[MARKOV_SEGMENTS][MARKOV_MODES];	/* 0: row had no transitions */
	double centre[MARKOV_MODES][2];	/* cluster centroid (mean v m/s, mean a m/s^2) */
	struct markov_stats src;	/* of the source traces */
	size_t ntraces;			/* continuous pieces used */
	size_t dropped;			/* snippets shorter than min_snippet */
	/*
	 * The generator's read-only lookup tables, one per join tolerance, built by the
	 * first markov_gen_new that needs them and shared by every later generator on
	 * this model (markov-gen.c; freed with the model).
	 */
	struct markov_gen_tables *gen_tables;
};

/* One input trace piece: continuous 1 Hz speeds, m/s. */
struct markov_trace {
	const char *name;
	const double *v;
	size_t n;
};

/*
 * Build and generator options from the markov.* parameters of p (either may be
 * NULL); the generator's city and calm shares are left random (-1).
 */
void markov_conf_init(struct markov_build_opts *bo, struct markov_gen_opts *go,
    const struct ev_params *p);
/* Build options from the markov.* parameters' defaults (markov_conf_init). */
void markov_build_opts_default(struct markov_build_opts *o);
/* Table 6.1 / eq. 6.1 label of points 0..n-2 of v (n-1 labels into raw). */
void markov_classify(const double *v, size_t n, double idle_speed, int *raw);
/*
 * Builds the model from trace pieces: snippets, k-means (draws from rng), the city and
 * highway TPMs by counting (eqs. 6.2-6.3) and their less-aggressive variants.
 */
struct markov_model *markov_build(const struct markov_trace *tr, size_t ntr,
    const struct markov_build_opts *o, struct ev_rng *rng, struct ev_err *err);
/* Text format (documented in markov-file.c); floats as C99 hex, so loading is exact. */
int markov_save(const struct markov_model *m, const char *path, struct ev_err *err);
char *markov_format(const struct markov_model *m, size_t *len);
struct markov_model *markov_load(const char *path, struct ev_err *err);
struct markov_model *markov_parse(const char *text, const char *name, struct ev_err *err);
/* The example TPM of the thesis' Figure 6.7 (rows as printed, not renormalised). */
extern const double markov_thesis_tpm[MARKOV_MODES][MARKOV_MODES];
/* Adds speeds v (1 Hz, m/s) to st. */
void markov_stats_add(struct markov_stats *st, const double *v, size_t n,
    double idle_speed);

/* A generated sample with the bookkeeping the tests and `markov compare` need. */
struct markov_sample {
	double v;		/* m/s */
	int mode, segment;
	int join;		/* first point of a snippet drawn from a TPM row */
	double v_expected;	/* at a join: the previous snippet's exit speed, m/s */
	double v_entry;		/* at a join: this snippet's entry speed (scaled), m/s */
	int from;		/* at a join: the previous mode */
	double scale;		/* speed scale of the snippet (1 unless a fallback) */
};

struct markov_gen_stats {
	size_t joins;		/* snippets chained by a TPM draw */
	size_t unplanned;	/* no snippet could continue into the pre-drawn mode */
	size_t scaled, redrawn, last_resort;	/* fallbacks, see markov-gen.c */
	double city_frac, calm_frac;	/* the shares in use (drawn when random) */
};

int markov_gen_next_sample(struct markov_gen *g, struct markov_sample *smp,
    struct ev_err *err);
/*
 * The next n samples at once, exactly as n calls of markov_gen_next (snippets are
 * copied a run at a time). Returns how many were written: n, or fewer with err set.
 * mode and segment may be NULL when not wanted.
 */
int markov_gen_fill(struct markov_gen *g, double *v, int *mode, int *segment, int n,
    struct ev_err *err);
void markov_gen_get_stats(const struct markov_gen *g, struct markov_gen_stats *st);
/* Join tolerance at exit speed v: tol * v + idle_speed (m/s). */
double markov_join_tol(const struct markov_model *m, const struct markov_gen_opts *o,
    double v);

#endif
