/*
 * Numeric CSV tables with a header row ("time_s,speed_mps"). Malformed input is
 * refused with the file, row (line number) and column named.
 */
#ifndef EV_CSV_H
#define EV_CSV_H

#include <stddef.h>

#include "err.h"

#define CSV_MAX_COLS 64
#define CSV_MAX_BYTES (256u << 20)

struct ev_csv {
	int ncols;
	char *header[CSV_MAX_COLS];
	size_t nrows;
	double *data;		/* row-major: data[row * ncols + col] */
	size_t *lineno;		/* source line of each row, for later error messages */
};

/* Parses text (len bytes); name is used in messages. Blank and '#' lines are skipped. */
int ev_csv_parse(const char *text, size_t len, const char *name, struct ev_csv *c,
    struct ev_err *err);
int ev_csv_load(const char *path, struct ev_csv *c, struct ev_err *err);
void ev_csv_free(struct ev_csv *c);
/* Index of the first column whose name equals one of the NULL-terminated names. */
int ev_csv_col(const struct ev_csv *c, const char *const *names);
static inline double
ev_csv_at(const struct ev_csv *c, size_t row, int col)
{
	return c->data[row * (size_t)c->ncols + (size_t)col];
}

#endif
