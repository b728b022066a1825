/*
 * Fuzz targets: each file defines LLVMFuzzerTestOneInput. Built with clang's
 * -fsanitize=fuzzer for fuzzing (CI, bounded time), and linked with replay.c
 * (a plain main) so `make check` replays every corpus file on every run.
 */
#ifndef EV_FUZZ_H
#define EV_FUZZ_H

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif
