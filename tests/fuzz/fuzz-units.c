/* Fuzz target: value and unit parsing, and parameter setting with bounds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "params.h"
#include "units.h"
#include "xalloc.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct ev_params p;
	static int init;
	char *s = xmalloc(size + 1), *unit;
	struct ev_err err;
	double v;
	int q, id;

	if (!init) {
		params_init(&p);
		init = 1;
	}
	memcpy(s, data, size);
	s[size] = '\0';
	unit = strchr(s, ' ');
	if (unit)
		*unit++ = '\0';
	for (q = 0; q < Q_QUANTITY_COUNT; q++)
		if (units_parse(s, unit, (enum ev_quantity)q, NULL, &v, &err) == 0 && !isfinite(v))
			abort();
	id = size ? data[0] % P__COUNT : 0;
	if (fuzz_tell(params_set(&p, id, s, unit, &err), &err) == 0 &&
	    (param_table[id].type == PT_REAL || param_table[id].type == PT_INT) &&
	    !isfinite(p.v[id]))
		abort();
	free(s);
	return 0;
}
