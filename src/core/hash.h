/* FNV-1a fingerprints of bytes and doubles (shard, model and vehicle-record digests). */
#ifndef EV_HASH_H
#define EV_HASH_H

#include <stddef.h>
#include <stdint.h>

/* Start from EV_HASH_INIT; chain calls to fingerprint several pieces. */
#define EV_HASH_INIT 0xcbf29ce484222325ULL
uint64_t ev_hash(uint64_t h, const void *data, size_t n);
/* The double's bits (so -0 and 0 differ, as they may in the numbers). */
uint64_t ev_hash_double(uint64_t h, double x);

#endif
