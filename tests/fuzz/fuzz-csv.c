/*
 * Fuzz target: the numeric CSV reader (traces, courses, cycles) in every dialect, and
 * the column vocabulary over what it reads. The size picks the reader's flags. The
 * input is also read from a file through a window of a few bytes (the size picks
 * it), which must give what the whole text gives: the same table bit for bit, or
 * the same refusal.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

/* Whether two tables read from the same text are the same, bit for bit. */
static int
same_table(const struct ev_csv *a, const struct ev_csv *b)
{
	size_t i;
	int col;

	if (a->nrows != b->nrows || a->ncols != b->ncols || a->delim != b->delim ||
	    a->title_lines != b->title_lines || a->header_line != b->header_line)
		return 0;
	for (col = 0; col < a->ncols; col++) {
		if (strcmp(a->header[col], b->header[col]) != 0 || a->nempty[col] != b->nempty[col] ||
		    a->stamp[col] != b->stamp[col])
			return 0;
		for (i = 0; i < a->nrows; i++) {
			double x = ev_csv_at(a, i, col), y = ev_csv_at(b, i, col);

			if (memcmp(&x, &y, sizeof x) != 0 || ev_csv_line(a, i) != ev_csv_line(b, i))
				return 0;
		}
	}
	return 1;
}

/* The text from a file, in a window of 2 to 31 bytes: as from memory. */
static void
check_window(const char *text, size_t size, int flags)
{
	char path[] = "/tmp/fuzz-csv-XXXXXX";
	int fd = mkstemp(path), ra, rb;
	struct ev_csv a, b;
	struct ev_err ea, eb;

	if (fd < 0)
		return;
	if (write(fd, text, size) != (ssize_t)size) {
		close(fd);
		unlink(path);
		return;
	}
	close(fd);
	ev_csv_test_window(1 + size % 31);
	ra = ev_csv_parse_opts(text, size, path, flags, &a, &ea);
	rb = ev_csv_load_opts(path, flags, &b, &eb);
	ev_csv_test_window(0);
	unlink(path);
	if (ra != rb || (ra != 0 && strcmp(ea.msg, eb.msg) != 0))
		abort();
	if (ra == 0) {
		if (!same_table(&a, &b))
			abort();
		ev_csv_free(&a);
		ev_csv_free(&b);
	}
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
	check_window((const char *)data, size, flags);
	return 0;
}
