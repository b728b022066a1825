/* Fuzz target: the Markov trace CSV loader (validation, repairs, 1 Hz resampling). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "trace.h"
#include "xalloc.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct trace_opts o;
	struct trace_set ts = { 0 };
	struct trace_report rep = { 0 };
	struct ev_err err;
	size_t i, k;

	trace_opts_default(&o);
	/* Traces with a unit-less speed column use the markov.speed_unit factor. */
	o.speed_factor = size > 0 && (data[0] & 1) ? 1 / 3.6 : 0;
	if (fuzz_tell(trace_parse((const char *)data, size, "fuzz.csv", &o, &ts, &rep, &err),
	    &err) == 0) {
		/* Every piece is at least two samples of finite speeds >= 0. */
		for (i = 0; i < ts.n; i++) {
			if (ts.p[i].n < 2)
				abort();
			for (k = 0; k < ts.p[i].n; k++)
				if (!isfinite(ts.p[i].v[k]) || ts.p[i].v[k] < 0)
					abort();
		}
	}
	trace_set_free(&ts);
	return 0;
}
