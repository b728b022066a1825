/*
 * Fuzz targets: each file defines LLVMFuzzerTestOneInput. Built with clang's
 * -fsanitize=fuzzer for fuzzing (CI, bounded time), and linked with replay.c
 * (a plain main) so `make check` replays every corpus file on every run.
 */
#ifndef EV_FUZZ_H
#define EV_FUZZ_H

#include <stddef.h>
#include <stdint.h>

#include "err.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/*
 * A target tells its input's outcome: NULL when the loader accepted it, else the
 * loader's message. The replay (replay.c) checks it against the corpus's
 * expectations (corpus/NAME.expect); a libFuzzer build has no such function (weak).
 */
void fuzz_outcome(const char *refusal) __attribute__((weak));

/* Passes on a loader's return code (0 accepted), telling the replay the outcome. */
static inline int
fuzz_tell(int rc, const struct ev_err *err)
{
	if (fuzz_outcome)
		fuzz_outcome(rc == 0 ? NULL : err->msg);
	return rc;
}

#endif
