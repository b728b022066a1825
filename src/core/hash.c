/* FNV-1a fingerprints of bytes and doubles (shard and model digests). */
#include <string.h>

#include "hash.h"

uint64_t
ev_hash(uint64_t h, const void *data, size_t n)
{
	const unsigned char *p = data;
	size_t i;

	/* FNV-1a, 64 bit: a fingerprint to refuse mismatched shards, not a checksum. */
	for (i = 0; i < n; i++) {
		h ^= p[i];
		h *= 0x100000001b3ULL;
	}
	return h;
}

uint64_t
ev_hash_double(uint64_t h, double x)
{
	uint64_t u;

	memcpy(&u, &x, sizeof u);
	return ev_hash(h, &u, sizeof u);
}
