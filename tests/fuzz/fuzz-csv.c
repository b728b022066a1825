/*
 * Fuzz target: the numeric CSV reader (traces, courses, cycles) in every dialect, and
 * the column vocabulary over what it reads. The size picks the reader's flags.
 */
#include <math.h>
#include <stdlib.h>

#include "columns.h"
#include "csv.h"
#include "fuzz.h"

static void
check_columns(const char *text, size_t size)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME), .use = ~0u };
	struct col_data d;
	struct ev_err err;
	size_t i;
	int k;

	if (columns_read(text, size, "fuzz.csv", &rq, &d, &err) != 0)
		return;
	/* Every column handed out is in SI and finite (empty cells filled or refused). */
	for (k = 0; k < COL__COUNT; k++)
		for (i = 0; d.v[k] != NULL && i < d.n; i++)
			if (!isfinite(d.v[k][i]))
				abort();
	col_data_free(&d);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct ev_csv c;
	struct ev_err err;
	int flags = (int)(size % 4);	/* CSV_EMPTY_OK, CSV_STAMPS_OK */
	size_t i;

	if (fuzz_tell(ev_csv_parse_opts((const char *)data, size, "fuzz.csv", flags, &c, &err),
	    &err) == 0) {
		size_t empty = 0;

		for (i = 0; i < (size_t)c.ncols; i++)
			empty += c.nempty[i];
		for (i = 0; i < c.nrows * (size_t)c.ncols; i++) {
			double x = ev_csv_at(&c, i / (size_t)c.ncols, (int)(i % (size_t)c.ncols));

			if (!isfinite(x) && !(isnan(x) && empty-- > 0))
				abort();
		}
		ev_csv_free(&c);
	}
	check_columns((const char *)data, size);
	return 0;
}
