/* xoshiro256** 1.0 (Blackman and Vigna, public domain) with splitmix64 seeding. */
#include <math.h>

#include "rng.h"

static uint64_t
splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

static inline uint64_t
rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

void
ev_rng_seed(struct ev_rng *r, uint64_t seed)
{
	uint64_t x = seed;
	int i;

	for (i = 0; i < 4; i++)
		r->s[i] = splitmix64(&x);
}

void
ev_rng_stream(struct ev_rng *r, uint64_t seed, uint64_t index)
{
	uint64_t x = seed;
	uint64_t k = splitmix64(&x);

	/* Mix the index through splitmix as well so neighbouring indices diverge. */
	x = k ^ (index * 0xd1b54a32d192ed03ULL + 0x8bb84b93962eacc9ULL);
	ev_rng_seed(r, splitmix64(&x));
}

uint64_t
ev_rng_u64(struct ev_rng *r)
{
	uint64_t *s = r->s;
	uint64_t result = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;

	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return result;
}

double
ev_rng_uniform(struct ev_rng *r)
{
	return (double)(ev_rng_u64(r) >> 11) * 0x1.0p-53;
}

uint64_t
ev_rng_below(struct ev_rng *r, uint64_t n)
{
	uint64_t x, q;

	if (n <= 1)
		return 0;
	/*
	 * Draws are rejected from L = the largest multiple of n <= 2^64 - 1 on, so that
	 * every residue is equally likely. x >= L exactly when x's own multiple of n,
	 * q = x - x % n, is L, that is when q > 2^64 - 1 - n: one division per draw
	 * instead of two, the same draws and the same result.
	 */
	do {
		x = ev_rng_u64(r);
		q = x - x % n;
	} while (q > (uint64_t)-1 - n);
	return x % n;
}

double
ev_rng_normal(struct ev_rng *r)
{
	double u1, u2;

	do
		u1 = ev_rng_uniform(r);
	while (u1 <= 0.0);
	u2 = ev_rng_uniform(r);
	return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}
