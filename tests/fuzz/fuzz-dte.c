/*
 * Fuzz target: the DTE model loader (dte load). dte_model_load reads a path, so the
 * input goes through a memory-backed file (memfd, no disk). A model that loads must
 * save and load again to the same betas, with finite numbers throughout.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "dte.h"
#include "fuzz.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[64], path2[64];
	struct dte_model m, m2;
	struct ev_err err;
	int fd, fd2, i;

	fd = memfd_create("fuzz-dte", 0);
	fd2 = memfd_create("fuzz-dte-2", 0);
	if (fd < 0 || fd2 < 0)
		abort();
	if (size > 0 && write(fd, data, size) != (ssize_t)size)
		abort();
	snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
	snprintf(path2, sizeof path2, "/proc/self/fd/%d", fd2);
	memset(&m, 0, sizeof m);
	if (fuzz_tell(dte_model_load(&m, path, &err), &err) == 0) {
		for (i = 0; i < DTE_NX; i++)
			if (!isfinite(m.fit.beta[i]))
				abort();
		if (!isfinite(m.window) || !(m.window > 0))
			abort();
		/* Round trip through the saver (atomic: it renames, so use a real file). */
		{
			char tmpl[] = "/tmp/fuzz-dte-XXXXXX";
			int tf = mkstemp(tmpl);

			if (tf >= 0) {
				close(tf);
				memset(&m2, 0, sizeof m2);
				if (dte_model_save(&m, tmpl, &err) != 0 ||
				    dte_model_load(&m2, tmpl, &err) != 0 ||
				    memcmp(m.fit.beta, m2.fit.beta, sizeof m.fit.beta) != 0)
					abort();
				dte_model_free(&m2);
				unlink(tmpl);
			}
		}
	}
	dte_model_free(&m);
	close(fd);
	close(fd2);
	return 0;
}
