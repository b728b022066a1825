/*
 * Numeric CSV reader. A short look at the first lines finds the header and its
 * delimiter; one pass counts the lines (so the column arrays are sized once); then
 * one pass over the text reads every record. A record of plain decimals is read in
 * place and converted exactly without strtod (fast_row); any other record (quotes,
 * blanks, comments, timestamps, empty cells, anything wrong) goes through a reused
 * field buffer and the general checks (general_row), which word every refusal.
 */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "csv.h"
#include "fileio.h"
#include "xalloc.h"

/* One record's fields: NUL-terminated strings in buf at off[0..n-1]. */
struct rec {
	char *buf;
	size_t len, cap;
	size_t *off;
	size_t ocap;
	int n;
	int quoted_any;
};

static void
rec_put(struct rec *r, char ch)
{
	r->buf = xgrow(r->buf, &r->cap, r->len + 1, 1);
	r->buf[r->len++] = ch;
}

static void
rec_field(struct rec *r)
{
	r->off = xgrow(r->off, &r->ocap, (size_t)r->n + 1, sizeof *r->off);
	r->off[r->n++] = r->len;
}

/* Drops trailing blanks of the field that starts at start (not those inside quotes). */
static void
rec_trim(struct rec *r, size_t start, size_t keep)
{
	while (r->len > start + keep && (r->buf[r->len - 1] == ' ' ||
	    r->buf[r->len - 1] == '\t' || r->buf[r->len - 1] == '\r'))
		r->len--;
}

/*
 * Reads the record at *pos (up to an unquoted newline) into r. Counts the newlines
 * consumed in *lines. Returns 0, or -1 for a quote left open at the end of the text.
 */
static int
read_record(const char *t, size_t len, size_t *pos, char delim, struct rec *r,
    size_t *lines)
{
	size_t p = *pos;

	r->len = 0;
	r->n = 0;
	r->quoted_any = 0;
	for (;;) {
		size_t start = r->len, keep = 0;

		rec_field(r);
		while (p < len && (t[p] == ' ' || (t[p] == '\t' && delim != '\t')))
			p++;
		if (p < len && t[p] == '"') {
			r->quoted_any = 1;
			for (p++;; p++) {
				if (p >= len) {
					*pos = p;
					return -1;
				}
				if (t[p] == '"') {
					if (p + 1 < len && t[p + 1] == '"') {
						rec_put(r, '"');
						p++;
						continue;
					}
					p++;
					break;
				}
				if (t[p] == '\n')
					(*lines)++;
				rec_put(r, t[p]);
			}
			keep = r->len - start;
		}
		while (p < len && t[p] != delim && t[p] != '\n')
			rec_put(r, t[p++]);
		rec_trim(r, start, keep);
		rec_put(r, '\0');
		if (p < len && t[p] == delim) {
			p++;
			continue;
		}
		if (p < len)
			p++;	/* the newline */
		(*lines)++;
		break;
	}
	*pos = p;
	return 0;
}

static const char *
field(const struct rec *r, int i)
{
	return r->buf + r->off[i];
}

const char *
ev_csv_delim_name(char delim)
{
	return delim == ';' ? "semicolon" : delim == '\t' ? "tab" : "comma";
}

/* Days from 1970-01-01 to y-m-d (proleptic Gregorian; H. Hinnant's algorithm). */
static long
days_from_civil(long y, long m, long d)
{
	long era, yoe, doy, doe;

	y -= m <= 2;
	era = (y >= 0 ? y : y - 399) / 400;
	yoe = y - era * 400;
	doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
	doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
	return era * 146097 + doe - 719468;
}

/* n digits at s as a number, or -1. */
static long
digits(const char *s, int n)
{
	long v = 0;
	int i;

	for (i = 0; i < n; i++) {
		if (!isdigit((unsigned char)s[i]))
			return -1;
		v = v * 10 + (s[i] - '0');
	}
	return v;
}

int
ev_csv_timestamp(const char *s, double *t)
{
	long y, mo, d, h, mi, sec = 0, zh = 0, zm = 0;
	double frac = 0;
	const char *p;

	if ((y = digits(s, 4)) < 0 || s[4] != '-' || (mo = digits(s + 5, 2)) < 1 || mo > 12 ||
	    s[7] != '-' || (d = digits(s + 8, 2)) < 1 || d > 31 ||
	    (s[10] != 'T' && s[10] != ' ') || (h = digits(s + 11, 2)) < 0 || h > 23 ||
	    s[13] != ':' || (mi = digits(s + 14, 2)) < 0 || mi > 59)
		return -1;
	p = s + 16;
	if (*p == ':') {
		if ((sec = digits(p + 1, 2)) < 0 || sec > 60)
			return -1;
		p += 3;
		if (*p == '.' || *p == ',') {
			double scale = 0.1;

			if (!isdigit((unsigned char)p[1]))
				return -1;
			for (p++; isdigit((unsigned char)*p); p++, scale /= 10)
				frac += (*p - '0') * scale;
		}
	}
	if (*p == 'Z')
		p++;
	else if (*p == '+' || *p == '-') {
		int sign = *p == '-' ? -1 : 1;

		if ((zh = digits(p + 1, 2)) < 0 || zh > 14)
			return -1;
		p += 3;
		if (*p == ':')
			p++;
		if (isdigit((unsigned char)*p)) {
			if ((zm = digits(p, 2)) < 0 || zm > 59)
				return -1;
			p += 2;
		}
		zh *= sign;
		zm *= sign;
	}
	if (*p != '\0')
		return -1;
	*t = (double)days_from_civil(y, mo, d) * 86400.0 + (double)(h * 3600 + mi * 60 + sec) +
	    frac - (double)(zh * 3600 + zm * 60);
	return 0;
}

/* Exact powers of ten: every one up to 1e22 is a double. */
static const double pow10_exact[23] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14,
	1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/*
 * A plain decimal at s (before end): [+-]digits[.digits], mark2 also a decimal mark
 * (',' in decimal-comma files). Returns 1 with the value in *out and the first byte
 * after it in *stop when it is exact here: at most 19 digits in all, an integer
 * mantissa w <= 2^53 and at most 22 decimals, so w and 10^f are doubles and the one
 * IEEE division w / 10^f is correctly rounded -- the bits strtod gives. Returns 0
 * (nothing set) for anything else: the caller takes the general path.
 */
static inline int
plain_decimal(const char *s, const char *end, char mark2, const char **stop, double *out)
{
	const char *p = s;
	unsigned long long w = 0;
	int neg = 0, nd = 0, nf = 0;
	double v;

	if (p < end && (*p == '-' || *p == '+')) {
		neg = *p == '-';
		p++;
	}
	for (; p < end && (unsigned)(*p - '0') < 10 && nd < 20; p++, nd++)
		w = w * 10 + (unsigned)(*p - '0');
	if (p < end && (*p == '.' || *p == mark2))
		for (p++; p < end && (unsigned)(*p - '0') < 10 && nd + nf < 20; p++, nf++)
			w = w * 10 + (unsigned)(*p - '0');
	if (nd + nf == 0 || nd + nf > 19 || nf > 22 || w > (1ull << 53))
		return 0;
	v = (double)w;
	if (nf > 0)
		v /= pow10_exact[nf];
	*out = neg ? -v : v;
	*stop = p;
	return 1;
}

/*
 * A decimal number over the whole of s (n bytes): no hex, NaN or infinities. With
 * decimal_comma "0,5" is 0.5 (but "1,234.5" is refused: which mark is the decimal one?).
 */
int
ev_csv_number(const char *s, size_t n, int decimal_comma, double *out)
{
	char buf[64], *end;
	const char *stop;
	size_t i;

	if (n == 0 || n >= sizeof buf)
		return -1;
	if (plain_decimal(s, s + n, decimal_comma ? ',' : '.', &stop, out) && stop == s + n)
		return 0;
	for (i = 0; i < n; i++)
		if (!isdigit((unsigned char)s[i]) && s[i] != '.' && s[i] != '-' && s[i] != '+' &&
		    s[i] != 'e' && s[i] != 'E' && !(decimal_comma && s[i] == ','))
			return -1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	if (decimal_comma) {
		char *comma = strchr(buf, ',');

		if (comma != NULL) {
			if (strchr(buf, '.') != NULL || strchr(comma + 1, ',') != NULL)
				return -1;
			*comma = '.';
		}
	}
	*out = strtod(buf, &end);
	return end != buf && *end == '\0' && isfinite(*out) ? 0 : -1;
}

static int
cell_number(const char *s, int decimal_comma, double *out)
{
	return ev_csv_number(s, strlen(s), decimal_comma, out);
}

void
ev_csv_free(struct ev_csv *c)
{
	int i;

	for (i = 0; c->header != NULL && i < c->ncols; i++)
		free(c->header[i]);
	free(c->header);
	for (i = 0; c->col != NULL && i < c->ncols; i++)
		free(c->col[i]);
	free(c->col);
	free(c->lines.line);
	free(c->nempty);
	free(c->stamp);
	memset(c, 0, sizeof *c);
}

/* A line of the first look: where it starts, its number, what it looks like. */
struct peek {
	size_t start, lineno;
	int count[3];		/* unquoted ',' ';' tab */
	int numeric;		/* its first field is a number or a timestamp */
};

static const char delims[3] = { ',', ';', '\t' };

static void
peek_line(const char *t, size_t a, size_t b, struct peek *pk)
{
	char first[64];
	size_t i, k = 0;
	int inq = 0, j, infirst = 1;
	double v;

	memset(pk->count, 0, sizeof pk->count);
	for (i = a; i < b; i++) {
		if (t[i] == '"')
			inq = !inq;
		for (j = 0; j < 3 && !inq; j++)
			if (t[i] == delims[j]) {
				pk->count[j]++;
				infirst = 0;
			}
		if (infirst && t[i] != '"' && t[i] != ' ' && t[i] != '\r' && k + 1 < sizeof first)
			first[k++] = t[i];
	}
	first[k] = '\0';
	pk->numeric = cell_number(first, 0, &v) == 0 || ev_csv_timestamp(first, &v) == 0;
}

/* The delimiter of a header line: the most frequent of ',' ';' tab (',' on ties). */
static char
best_delim(const struct peek *pk)
{
	int j, best = 0;

	for (j = 1; j < 3; j++)
		if (pk->count[j] > pk->count[best])
			best = j;
	return delims[best];
}

static int
delim_count(const struct peek *pk, char d)
{
	return pk->count[d == ',' ? 0 : d == ';' ? 1 : 2];
}

/*
 * Finds the header among the first lines: the first line, unless lines with fewer
 * fields than the line just before the first row of numbers come first: those are a
 * title ("EPA Urban Dynamometer Driving Schedule"). Returns the header's index.
 */
static int
find_header(const char *t, size_t len, size_t pos, size_t line0, struct peek *pk, int *npk)
{
	size_t lineno = line0;
	int n = 0, r, k, i;

	while (pos < len && n < CSV_MAX_TITLE_LINES + 2) {
		size_t e = pos, s = pos;

		while (e < len && t[e] != '\n')
			e++;
		lineno++;
		while (s < e && (t[s] == ' ' || t[s] == '\t' || t[s] == '\r'))
			s++;
		if (s < e && t[s] != '#') {
			pk[n].start = pos;
			pk[n].lineno = lineno;
			peek_line(t, pos, e, &pk[n]);
			n++;
		}
		pos = e + 1;
	}
	*npk = n;
	for (r = 0; r < n && !pk[r].numeric; r++)
		;
	if (r <= 1 || r == n)
		return 0;
	k = r - 1;
	for (i = 0; i < k; i++)
		if (delim_count(&pk[i], best_delim(&pk[k])) >= delim_count(&pk[k],
		    best_delim(&pk[k])))
			return 0;
	return k;
}

static int
fail(struct ev_csv *c, struct rec *r, struct ev_err *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int
fail(struct ev_csv *c, struct rec *r, struct ev_err *err, const char *fmt, ...)
{
	va_list ap;
	char msg[sizeof err->msg];

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	free(r->buf);
	free(r->off);
	ev_csv_free(c);
	return ev_err_set(err, "%s", msg);
}

/* Reads the header record into c; 0 or -1 (message in err, c freed). */
static int
read_header(struct ev_csv *c, struct rec *r, const char *name, size_t lineno,
    struct ev_err *err)
{
	int i;
	double v;

	if (r->n > CSV_MAX_COLS)
		return fail(c, r, err, "%s:%zu: more than %d columns", name, lineno,
		    CSV_MAX_COLS);
	c->ncols = r->n;
	c->header = xcalloc((size_t)r->n, sizeof *c->header);
	c->nempty = xcalloc((size_t)r->n, sizeof *c->nempty);
	c->stamp = xcalloc((size_t)r->n, sizeof *c->stamp);
	for (i = 0; i < r->n; i++) {
		c->header[i] = xstrdup(field(r, i));
		if (c->header[i][0] == '\0')
			return fail(c, r, err, "%s:%zu: column %d has an empty name", name,
			    lineno, i + 1);
	}
	/* A header of numbers means the file has no header. */
	if (cell_number(c->header[0], 0, &v) == 0)
		return fail(c, r, err, "%s:%zu: expected a header row of column names "
		    "(e.g. time_s,speed_mps)", name, lineno);
	return 0;
}

/* Converts one data cell; 0 or -1 with err set (the caller frees). */
static int
read_cell(struct ev_csv *c, const char *cell, int col, int flags, unsigned char *seen_num,
    const char *name, size_t lineno, double *out, struct ev_err *err)
{
	char shown[40];
	int stamp;

	if (*cell == '\0') {
		if (flags & CSV_EMPTY_OK) {
			c->nempty[col]++;
			*out = NAN;
			return 0;
		}
		return ev_err_set(err, "%s:%zu: column %d (%s): empty field \"\"", name, lineno,
		    col + 1, c->header[col]);
	}
	if (cell_number(cell, c->decimal_comma, out) == 0) {
		stamp = 0;
	} else if ((flags & CSV_STAMPS_OK) && ev_csv_timestamp(cell, out) == 0) {
		stamp = 1;
	} else {
		int isnan_text = strstr(cell, "nan") || strstr(cell, "NaN") ||
		    strstr(cell, "inf") || strstr(cell, "Inf");

		snprintf(shown, sizeof shown, "%.32s", cell);
		if (strchr(cell, c->delim == ',' ? ';' : ',') != NULL && !c->decimal_comma)
			return ev_err_set(err, "%s:%zu: column %d (%s): not a number \"%s\" (the "
			    "header says the delimiter is %s)", name, lineno, col + 1,
			    c->header[col], shown, ev_csv_delim_name(c->delim));
		if ((flags & CSV_STAMPS_OK) && strchr(cell, ':') != NULL)
			return ev_err_set(err, "%s:%zu: column %d (%s): not a number or an ISO 8601 "
			    "time \"%s\" (expected e.g. 2024-03-01T08:00:00Z)", name, lineno,
			    col + 1, c->header[col], shown);
		return ev_err_set(err, "%s:%zu: column %d (%s): %s \"%s\"", name, lineno, col + 1,
		    c->header[col], isnan_text ? "not a finite number" : "not a number", shown);
	}
	if ((stamp && seen_num[col]) || (!stamp && c->stamp[col]))
		return ev_err_set(err, "%s:%zu: column %d (%s): mixes timestamps and numbers",
		    name, lineno, col + 1, c->header[col]);
	if (stamp)
		c->stamp[col] = 1;
	else
		seen_num[col] = 1;
	return 0;
}

/*
 * The text's newlines (an upper bound on its rows, so arrays are sized once) and
 * whether it holds a NUL byte, eight bytes at a time.
 */
static size_t
scan_text(const char *t, size_t len, int *nul)
{
	const uint64_t ones = 0x0101010101010101ull, high = 0x8080808080808080ull;
	const uint64_t low7 = 0x7f7f7f7f7f7f7f7full, nl = 0x0a * ones;
	uint64_t anyzero = 0;
	size_t i = 0, n = 0;

	while (i + 8 <= len) {
		uint64_t acc = 0;
		size_t stop = i + 8 * 255 <= len ? i + 8 * 255 : len - (len - i) % 8;

		/* Byte counters of at most 255 words, then folded into n. */
		for (; i < stop; i += 8) {
			uint64_t x, y;

			memcpy(&x, t + i, 8);
			anyzero |= (x - ones) & ~x & high;
			y = x ^ nl;
			acc += (~(((y & low7) + low7) | y) & high) >> 7;
		}
		acc = (acc & 0x00ff00ff00ff00ffull) + ((acc >> 8) & 0x00ff00ff00ff00ffull);
		n += (size_t)((acc * 0x0001000100010001ull) >> 48);
	}
	for (; i < len; i++) {
		n += t[i] == '\n';
		anyzero |= t[i] == '\0';
	}
	*nul = anyzero != 0;
	return n;
}

/* The parse in progress: where rows go. */
struct rows {
	double **col;		/* c->col: kept columns' arrays, NULL for the others */
	size_t cap;		/* rows each array holds */
	unsigned char *seen_num;	/* per column: a number was read (vs timestamps) */
};

/*
 * Reads the record at *pos if it is the common case, every field a plain decimal
 * (plain_decimal) with the right number of fields, storing row row. Returns 1, or 0
 * with nothing consumed: the general path (read_record) reads it and explains.
 * Reads the text in place: no copy of the line.
 */
static int
fast_row(const char *t, size_t len, size_t *pos, const struct ev_csv *c, struct rows *rs,
    size_t row)
{
	const char *s = t + *pos, *end = t + len, *q;
	char d = c->delim, mark2 = c->decimal_comma ? ',' : '.';
	int tab_blank = d != '\t', k;
	double v;

	for (k = 0; k < c->ncols; k++) {
		while (s < end && (*s == ' ' || (*s == '\t' && tab_blank)))
			s++;
		if (!plain_decimal(s, end, mark2, &q, &v) || c->stamp[k])
			return 0;
		s = q;
		while (s < end && (*s == ' ' || *s == '\r' || (*s == '\t' && tab_blank)))
			s++;
		if (k + 1 < c->ncols) {
			if (s >= end || *s != d)
				return 0;
			s++;
		} else if (s < end) {
			if (*s != '\n')
				return 0;
			s++;
		}
		if (rs->col[k] != NULL)
			rs->col[k][row] = v;
		rs->seen_num[k] = 1;
	}
	*pos = (size_t)(s - t);
	return 1;
}

/*
 * Reads the record at *pos through the record buffer (quotes, blanks, comments,
 * timestamps, empty cells, every refusal). Returns 1 for a row stored as row, 0 for
 * a blank or comment line, -1 with err set (the caller frees).
 */
static int
general_row(const char *t, size_t len, size_t *pos, size_t *lineno, const char *name,
    int flags, struct ev_csv *c, struct rec *r, struct rows *rs, size_t row,
    struct ev_err *err)
{
	size_t line = *lineno + 1;
	const char *f0;
	double v;
	int col;

	if (read_record(t, len, pos, c->delim, r, lineno) != 0)
		return ev_err_set(err, "%s:%zu: a quoted field is not closed", name, line);
	f0 = field(r, 0);
	if (r->n == 1 && !r->quoted_any && (f0[0] == '\0' || f0[0] == '#'))
		return 0;	/* blank or comment line */
	if (f0[0] == '#' && !r->quoted_any)
		return 0;
	if (r->n > c->ncols)
		return ev_err_set(err, "%s:%zu: too many fields (header has %d columns)", name,
		    line, c->ncols);
	if (r->n != c->ncols)
		return ev_err_set(err, "%s:%zu: expected %d fields, found %d", name, line,
		    c->ncols, r->n);
	for (col = 0; col < c->ncols; col++) {
		if (read_cell(c, field(r, col), col, flags, rs->seen_num, name, line, &v,
		    err) != 0)
			return -1;
		if (rs->col[col] != NULL)
			rs->col[col][row] = v;
	}
	return 1;
}

/* Notes that row row is on line line (first + row unless rows were skipped). */
static void
set_line(struct ev_rowlines *l, size_t row, size_t line, size_t cap)
{
	size_t i;

	if (row == 0)
		l->first = line;
	if (l->line == NULL && line != l->first + row) {
		l->line = xmalloc(cap * sizeof *l->line);
		for (i = 0; i < row; i++)
			l->line[i] = l->first + i;
	}
	if (l->line != NULL)
		l->line[row] = line;
}

/* Reads the data rows after the header; 0, or -1 with err set (the caller frees). */
static int
read_rows(const char *text, size_t len, size_t pos, size_t lineno, const char *name,
    int flags, struct ev_csv *c, struct rec *r, struct rows *rs, struct ev_err *err)
{
	size_t row = 0;
	int rc;

	while (pos < len) {
		size_t line = lineno + 1;

		if (fast_row(text, len, &pos, c, rs, row)) {
			lineno++;
			rc = 1;
		} else if ((rc = general_row(text, len, &pos, &lineno, name, flags, c, r, rs,
		    row, err)) < 0)
			return -1;
		if (rc == 1) {
			set_line(&c->lines, row, line, rs->cap);
			row++;
		}
	}
	c->nrows = row;
	return 0;
}

/* Gives back the unused tail of arrays sized for the worst case. */
static void
trim_arrays(struct ev_csv *c, size_t cap)
{
	int i;

	if (c->nrows + 1 >= cap / 2 + 1)
		return;
	for (i = 0; i < c->ncols; i++)
		if (c->col[i] != NULL)
			c->col[i] = xrealloc(c->col[i], (c->nrows + 1) * sizeof **c->col);
	if (c->lines.line != NULL)
		c->lines.line = xrealloc(c->lines.line, (c->nrows + 1) * sizeof *c->lines.line);
}

int
ev_csv_parse_cols(const char *text, size_t len, const char *name, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err)
{
	struct peek pk[CSV_MAX_TITLE_LINES + 2];
	struct rec r = { 0 };
	struct rows rs = { 0 };
	size_t pos = 0, lineno, nl;
	unsigned char *mask;
	int h, npk, col, nul, rc;

	memset(c, 0, sizeof *c);
	nl = scan_text(text, len, &nul);
	if (nul)
		return ev_err_set(err, "%s: binary data (NUL byte), not a CSV file", name);
	if (len >= 3 && memcmp(text, "\xef\xbb\xbf", 3) == 0)
		pos = 3;	/* UTF-8 byte-order mark */
	h = find_header(text, len, pos, 0, pk, &npk);
	if (npk == 0)
		return ev_err_set(err, "%s: empty file (expected a header row and data)", name);
	c->delim = best_delim(&pk[h]);
	c->decimal_comma = c->delim != ',';
	c->header_line = pk[h].lineno;
	c->title_lines = (size_t)h;
	pos = pk[h].start;
	lineno = pk[h].lineno - 1;
	if (read_record(text, len, &pos, c->delim, &r, &lineno) != 0)
		return fail(c, &r, err, "%s:%zu: a quoted field is not closed", name,
		    pk[h].lineno);
	if (read_header(c, &r, name, pk[h].lineno, err) != 0)
		return -1;
	c->col = xcalloc((size_t)c->ncols, sizeof *c->col);
	if (flags & CSV_HEADER_ONLY) {
		free(r.buf);
		free(r.off);
		return 0;
	}
	mask = xmalloc((size_t)c->ncols);
	memset(mask, 1, (size_t)c->ncols);
	if (keep != NULL)
		keep(ctx, c, mask);
	/* Every row ends at a newline but perhaps the last: nl + 1 rows at most. */
	rs.cap = nl + 2;
	rs.col = c->col;
	for (col = 0; col < c->ncols; col++)
		if (mask[col])
			c->col[col] = xmalloc_large(rs.cap * sizeof **c->col);
	free(mask);
	rs.seen_num = xcalloc((size_t)c->ncols, 1);
	rc = read_rows(text, len, pos, lineno, name, flags, c, &r, &rs, err);
	free(rs.seen_num);
	free(r.buf);
	free(r.off);
	if (rc != 0) {
		ev_csv_free(c);
		return -1;
	}
	if (c->nrows == 0) {
		ev_csv_free(c);
		return ev_err_set(err, "%s: no data rows after the header", name);
	}
	trim_arrays(c, rs.cap);
	return 0;
}

int
ev_csv_parse_opts(const char *text, size_t len, const char *name, int flags,
    struct ev_csv *c, struct ev_err *err)
{
	return ev_csv_parse_cols(text, len, name, flags, NULL, NULL, c, err);
}

int
ev_csv_parse(const char *text, size_t len, const char *name, struct ev_csv *c,
    struct ev_err *err)
{
	return ev_csv_parse_opts(text, len, name, 0, c, err);
}

int
ev_csv_load_opts(const char *path, int flags, struct ev_csv *c, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, CSV_MAX_BYTES, err);
	int rc;

	memset(c, 0, sizeof *c);
	if (text == NULL)
		return -1;
	rc = ev_csv_parse_opts(text, len, path, flags, c, err);
	free(text);
	return rc;
}

int
ev_csv_load(const char *path, struct ev_csv *c, struct ev_err *err)
{
	return ev_csv_load_opts(path, 0, c, err);
}

int
ev_csv_col(const struct ev_csv *c, const char *const *names)
{
	int i, k;

	for (k = 0; names[k]; k++)
		for (i = 0; i < c->ncols; i++)
			if (strcasecmp(c->header[i], names[k]) == 0)
				return i;
	return -1;
}
