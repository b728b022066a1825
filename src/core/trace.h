/*
 * Speed traces for the Markov model: CSV loading (time_s plus speed in m/s, km/h or
 * mph), validation with row-level errors, reported repairs, and resampling to 1 Hz.
 */
#ifndef EV_TRACE_H
#define EV_TRACE_H

#include <stddef.h>

#include "err.h"
#include "params.h"

struct trace_opts {
	double speed_factor;	/* m/s per unit of the speed column; 0: from the header */
	double max_gap;		/* gaps up to this are interpolated, longer ones split, s */
	double max_accel;	/* steps beyond this are spikes or errors, m/s^2 */
};

/* What loading found and repaired. */
struct trace_report {
	size_t rows;		/* data rows read */
	size_t gaps_filled;	/* gaps longer than 1 s (and <= max_gap) interpolated */
	size_t gaps_split;	/* gaps longer than max_gap: the trace was split there */
	size_t spikes;		/* single-sample acceleration spikes replaced */
	size_t resampled;	/* 1 if the time base was not whole seconds */
	char notes[512];	/* the column reader's notes (columns.h), lines, may be cut */
};

/* A continuous piece at 1 Hz. */
struct trace_piece {
	char *name;
	double *v;		/* m/s */
	size_t n;
};

struct trace_set {
	struct trace_piece *p;
	size_t n, cap;
};

/* Validation options from the markov.* parameters of p (speed unit, gap, accel). */
void trace_conf_init(struct trace_opts *o, const struct ev_params *p);
/* Options from those parameters' defaults (trace_conf_init). */
void trace_opts_default(struct trace_opts *o);
/* Loads a CSV trace and appends its pieces to ts. */
int trace_load(const char *path, const struct trace_opts *o, struct trace_set *ts,
    struct trace_report *rep, struct ev_err *err);
/* The same for a CSV text of len bytes held in memory; name is used in messages. */
int trace_parse(const char *text, size_t len, const char *name, const struct trace_opts *o,
    struct trace_set *ts, struct trace_report *rep, struct ev_err *err);
/*
 * Validates and resamples samples (t s, v m/s; line numbers for messages, or NULL) and
 * appends the pieces to ts.
 */
int trace_add_samples(const char *name, const double *t, const double *v,
    const size_t *lineno, size_t n, const struct trace_opts *o, struct trace_set *ts,
    struct trace_report *rep, struct ev_err *err);
void trace_set_free(struct trace_set *ts);
/* Whether the file's header names a time and a speed column (1), or not (0). */
int trace_has_trace_header(const char *path);
/*
 * Writes a 1 Hz profile (m/s) as CSV "time_s,speed_mps" atomically: the drive-cycle
 * format `run cycle` and `markov build` read.
 */
int trace_write_csv(const char *path, const double *v, size_t n, struct ev_err *err);

#endif
