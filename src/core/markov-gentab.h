/*
 * The Markov generator's lookup tables (internal to src/core): built once per model
 * and join tolerance by markov-gentab.c, then only read by the generators of
 * markov-gen.c, on any thread.
 */
#ifndef EV_MARKOV_GENTAB_H
#define EV_MARKOV_GENTAB_H

#include <stddef.h>
#include <stdint.h>

#include "markov-internal.h"

/*
 * One snippet in its mode's list (sorted by entry speed as by_mode), packed so the
 * per-join scans read one contiguous array instead of chasing snippet indices.
 */
struct gen_ent {
	double v_entry, v_first, v_exit, max_step;
	size_t k;		/* index into markov_model.sn */
	int from_rest;
	unsigned follow;	/* bit mode-1: can_follow(mode, v_exit) */
};

/* What find_cands reads of each snippet, 24 bytes, so its scans stream through memory. */
struct gen_scan {
	double v_entry, v_first;
	uint32_t k;		/* index into markov_model.sn */
	uint32_t follow;	/* as gen_ent.follow */
};

/* Width of the entry-speed index's buckets, m/s: a power of two (entry_bucket). */
#define ENTRY_BUCKET 0.25
#define ENTRY_BUCKETS_MAX 4096

/*
 * What every generator on one model with one join tolerance looks up: built once
 * (the first markov_gen_new needing it) and then only read, by any thread. Before,
 * each generator (one per discharge) rebuilt the lists and memoised can_follow
 * afresh, which was most of its cost.
 */
struct markov_gen_tables {
	const struct markov_model *m;
	struct markov_gen_opts o;	/* only o.tol matters here */
	struct markov_gen_tables *next;	/* the model's tables for other tolerances */
	double min_ratio[MARKOV_MODES];	/* min max_step / v0 of moving snippets */
	double step_cap;	/* largest step a scaled snippet may take, m/s */
	double rowsum[MARKOV_SEGMENTS][MARKOV_MODES];	/* sums of the TPM rows, in order */
	struct gen_ent *ent[MARKOV_MODES];	/* per mode, entry-sorted (one block) */
	double *entry[MARKOV_MODES];		/* their entry speeds alone, for searching */
	struct gen_scan *scan[MARKOV_MODES];	/* the same lists, for find_cands */
	/*
	 * For counting candidates without listing them: nfollow[mode-1][(w-1)*(n+1)+i],
	 * how many of the first i snippets mode w can follow; and range minima and
	 * maxima of v_first (a sparse table: level l at l*n holds windows of 2^l).
	 */
	uint32_t *nfollow[MARKOV_MODES];
	double *fmin[MARKOV_MODES], *fmax[MARKOV_MODES];
	/*
	 * The entry-speed index: first[mode-1][b] is the first position with entry >=
	 * b * ENTRY_BUCKET, so a lower bound is a bisection of one bucket, not the list.
	 */
	size_t *first[MARKOV_MODES];
	size_t nbucket[MARKOV_MODES];
};

/* The tables of m for o's tolerance, built on first use (thread-safe). */
const struct markov_gen_tables *markov_tables_get(const struct markov_model *m,
    const struct markov_gen_opts *o);
/* First index in mode's entry-sorted list with entry >= x (as a bisection would). */
size_t markov_lower_entry(const struct markov_gen_tables *t, int mode, double x);
/* First index in mode's list with entry > x (x finite). */
size_t markov_upper_entry(const struct markov_gen_tables *t, int mode, double x);
/* Whether some snippet of mode can follow exit speed target, as is or scaled. */
int markov_can_follow(const struct markov_gen_tables *t, int mode, double target);
/* The sum of row's weights (those allowed when allow is given), in column order. */
double markov_row_sum(const double *row, const int *allow);

static inline int
markov_log2_floor(size_t n)
{
	int l = 0;

	while (n >>= 1)
		l++;
	return l;
}

#endif
