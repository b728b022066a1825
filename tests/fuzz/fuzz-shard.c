/*
 * Fuzz target: the dte shard reader (dte merge of one file). The input goes through
 * a memory-backed file; whatever it holds, dte_merge accepts it (only with a
 * matching digest and records in range) or refuses it with a message, never
 * crashes, and an accepted merge has finite results only.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "dte.h"
#include "fuzz.h"
#include "results.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[64];
	struct dte_shard_hdr h;
	struct ev_run *run = run_new("dtestudy", NULL);
	struct ev_err err;
	char *paths[1] = { path };
	size_t i;
	int fd, rc;

	fd = memfd_create("fuzz-shard", 0);
	if (fd < 0)
		abort();
	if (size > 0 && write(fd, data, size) != (ssize_t)size)
		abort();
	snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
	rc = fuzz_tell(dte_merge(paths, 1, 16, &h, run, &err), &err);
	if (rc == 0)
		for (i = 0; i < run->nsc; i++)
			if (!isfinite(run->sc[i].v))
				abort();
	run_free(run);
	close(fd);
	return 0;
}
