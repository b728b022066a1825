/*
 * Numeric CSV tables with a header row ("time_s,speed_mps"). The dialect is read
 * from the header: ',' ';' or tab delimiters (decimal commas with ';' and tab),
 * RFC 4180 quotes, a UTF-8 byte-order mark, CRLF, title lines before the header
 * (EPA schedule files), '#' comment lines. Malformed input is refused with the file,
 * row (line number) and column named.
 */
#ifndef EV_CSV_H
#define EV_CSV_H

#include <stddef.h>

#include "err.h"

/*
 * The source line of each data row: first + row while rows are consecutive lines
 * (no memory), line[row] once a blank, comment or multi-line row broke the run.
 */
struct ev_rowlines {
	size_t first;
	size_t *line;		/* NULL while every row is on the line after the last */
};

static inline size_t
ev_rowline(const struct ev_rowlines *l, size_t row)
{
	return l->line != NULL ? l->line[row] : l->first + row;
}

#define CSV_MAX_COLS 1024
#define CSV_MAX_BYTES (256u << 20)
#define CSV_MAX_TITLE_LINES 16	/* title lines looked through for the header */

/* Flags of ev_csv_parse_opts. */
#define CSV_EMPTY_OK	1	/* empty cells are NaN (counted in nempty), not refused */
#define CSV_STAMPS_OK	2	/* ISO 8601 timestamps read as seconds since 1970 UTC */
#define CSV_HEADER_ONLY	4	/* stop after the header (nrows 0) */

struct ev_csv {
	int ncols;
	char **header;		/* ncols names, unquoted and trimmed */
	size_t nrows;
	double **col;		/* per column its nrows values; NULL: not kept (parse_cols) */
	struct ev_rowlines lines;	/* source line of each row, for later messages */
	size_t *nempty;		/* per column: empty cells (NaN in data) */
	unsigned char *stamp;	/* per column: 1 if its cells were ISO 8601 timestamps */
	char delim;		/* ',', ';' or '\t' */
	int decimal_comma;	/* numbers may use ',' as the decimal mark */
	size_t header_line;	/* line of the header */
	size_t title_lines;	/* title lines skipped before the header */
};

/*
 * Parses text (len bytes); name is used in messages. Blank and '#' lines are skipped.
 * Empty cells and timestamps are refused (see ev_csv_parse_opts).
 */
int ev_csv_parse(const char *text, size_t len, const char *name, struct ev_csv *c,
    struct ev_err *err);
/* The same with CSV_* flags. */
int ev_csv_parse_opts(const char *text, size_t len, const char *name, int flags,
    struct ev_csv *c, struct ev_err *err);
/*
 * The same, keeping only the columns that keep(ctx, c, mask) leaves marked in mask
 * (all marked on entry; called once the header is read). Cells of the other columns
 * are checked all the same, so a file is refused for the same reasons, but not
 * stored: memory is the text plus 8 bytes per kept cell.
 */
int ev_csv_parse_cols(const char *text, size_t len, const char *name, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err);
/*
 * A cell as a number: the whole of s[0..n) a decimal (no hex, NaN, infinities;
 * with decimal_comma "0,5" is 0.5). Plain decimals of up to 19 digits take an exact
 * fast path (the same bits as strtod); others go through strtod. 0 or -1.
 */
int ev_csv_number(const char *s, size_t n, int decimal_comma, double *out);
/*
 * ev_csv_parse_cols of the file path, read in a bounded window: memory is the
 * window plus the kept cells. Refused as ev_read_file refuses (too large, a
 * directory) and as a text with a NUL byte is, whatever line is wrong first.
 */
int ev_csv_load_cols(const char *path, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err);
int ev_csv_load(const char *path, struct ev_csv *c, struct ev_err *err);
int ev_csv_load_opts(const char *path, int flags, struct ev_csv *c, struct ev_err *err);
void ev_csv_free(struct ev_csv *c);
/* Tests only: the window of a file read (0: the default), to cut records across it. */
void ev_csv_test_window(size_t bytes);
/* Index of the first column whose name equals one of the NULL-terminated names. */
int ev_csv_col(const struct ev_csv *c, const char *const *names);
/* Parses an ISO 8601 date and time ("2024-05-01T12:30:05.5Z") as seconds since 1970. */
int ev_csv_timestamp(const char *s, double *t);
/* "comma", "semicolon" or "tab". */
const char *ev_csv_delim_name(char delim);
static inline double
ev_csv_at(const struct ev_csv *c, size_t row, int col)
{
	return c->col[col][row];
}
/* The source line of data row row. */
static inline size_t
ev_csv_line(const struct ev_csv *c, size_t row)
{
	return ev_rowline(&c->lines, row);
}

#endif
