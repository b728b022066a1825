/*
 * The stochastic speed-profile generator of thesis Section 6.2: a Markov chain over
 * ten driving modes built from speed traces. (Interface fixed here so the DTE and
 * dashboard code can be written against it; markov.c implements it.)
 *
 * Modes: 1-4 deceleration (4 the most aggressive), 5 cruise, 6-9 acceleration
 * (8 the most aggressive, as the thesis zeroes columns 4 and 8), 10 idle.
 * Segments: 0 city, 1 city less aggressive, 2 highway, 3 highway less aggressive.
 */
#ifndef EV_MARKOV_H
#define EV_MARKOV_H

#include <stddef.h>

#include "err.h"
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

/* Default options (from the markov.* parameters when the session has them). */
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

#endif
