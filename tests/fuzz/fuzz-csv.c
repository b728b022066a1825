/* Fuzz target: the numeric CSV reader (traces, courses, cycles). */
#include <math.h>
#include <stdlib.h>

#include "csv.h"
#include "fuzz.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct ev_csv c;
	struct ev_err err;
	size_t i;

	if (fuzz_tell(ev_csv_parse((const char *)data, size, "fuzz.csv", &c, &err), &err) == 0) {
		for (i = 0; i < c.nrows * (size_t)c.ncols; i++)
			if (!isfinite(c.data[i]))
				abort();
		ev_csv_free(&c);
	}
	return 0;
}
