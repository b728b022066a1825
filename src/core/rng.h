/*
 * The one seeded random generator (xoshiro256**, seeded through splitmix64).
 * Every random draw in evbench comes from a struct ev_rng: the same seed gives the
 * same numbers on any machine. Parallel work derives one stream per task index with
 * ev_rng_stream(), so results do not depend on the thread count.
 */
#ifndef EV_RNG_H
#define EV_RNG_H

#include <stdint.h>

struct ev_rng {
	uint64_t s[4];
};

void ev_rng_seed(struct ev_rng *r, uint64_t seed);
/* An independent stream for task number index under a master seed. */
void ev_rng_stream(struct ev_rng *r, uint64_t seed, uint64_t index);
uint64_t ev_rng_u64(struct ev_rng *r);
/* Uniform on [0, 1), 53 random bits. */
double ev_rng_uniform(struct ev_rng *r);
/* Uniform integer on [0, n), unbiased; n > 0. */
uint64_t ev_rng_below(struct ev_rng *r, uint64_t n);
/* Standard normal (Box-Muller, no cached second value: one call, two uniforms). */
double ev_rng_normal(struct ev_rng *r);

#endif
