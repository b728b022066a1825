/*
 * Numeric CSV reader. A short look at the first lines finds the header and its
 * delimiter; then one pass over the text reads every record into arrays sized from
 * the first MiB's rows (grown if the rest is denser). A file is read in a bounded
 * window (CSV_WINDOW, more only while one record is longer), so its text is never
 * in memory whole. A record of plain decimals is read in place and converted
 * exactly without strtod (fast_row); any other record (quotes, blanks, comments,
 * timestamps, empty cells, anything wrong) goes through a reused field buffer and
 * the general checks (general_row), which word every refusal.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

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
 * title ("EPA Urban Dynamometer Driving Schedule"). Returns the header's index;
 * *stop is where the look ended (past len: the last line looked at has no end in t).
 */
static int
find_header(const char *t, size_t len, size_t pos, size_t line0, struct peek *pk, int *npk,
    size_t *stop)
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
	*stop = pos;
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

/* ---- The text: the caller's, whole, or a file read through a bounded window ---- */

/* Bytes of a file held at once (more while a single record is longer). */
#define CSV_WINDOW (256u << 10)
static size_t window_bytes = CSV_WINDOW;

void
ev_csv_test_window(size_t bytes)
{
	window_bytes = bytes > 0 ? bytes : CSV_WINDOW;
}

struct src {
	char *t;		/* the text in hand, t[0..len) */
	size_t len, cap;
	size_t nl_end;		/* just past the last newline of t[0..len); 0: none */
	int fd;			/* -1: t is the caller's whole text */
	int eof;		/* t runs to the end of the text */
	int nul;		/* a NUL byte was read */
	size_t total;		/* bytes read from the file so far */
	size_t size;		/* a regular file's size, else 0 */
	size_t maxlen;
	const char *path;
};

static void
src_mark(struct src *s)
{
	size_t i = s->len;

	while (i > 0 && s->t[i - 1] != '\n')
		i--;
	s->nl_end = i;
}

/*
 * Drops t[0..from) and reads on, to the window's size (twice the size when what
 * is kept fills half of it: a long record). The positions of the caller's text
 * move down by from. 0, or -1 with err set (read error, too large, a NUL byte).
 */
static int
src_more(struct src *s, size_t from, struct ev_err *err)
{
	size_t keep = s->len - from;

	if (s->fd < 0 || s->eof)
		return 0;
	memmove(s->t, s->t + from, keep);
	s->len = keep;
	if (keep >= s->cap / 2) {
		s->cap *= 2;
		s->t = xrealloc(s->t, s->cap + 1);
	}
	while (s->len < s->cap) {
		ssize_t got = read(s->fd, s->t + s->len, s->cap - s->len);

		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0)
			return ev_err_set(err, "%s: read error", s->path);
		if (got == 0) {
			s->eof = 1;
			break;
		}
		if (memchr(s->t + s->len, '\0', (size_t)got) != NULL)
			s->nul = 1;
		s->len += (size_t)got;
		s->total += (size_t)got;
		if (s->total > s->maxlen)
			return ev_err_set(err, "%s: file too large (over %zu bytes)", s->path,
			    s->maxlen);
		if (s->nul)
			return ev_err_set(err, "%s: binary data (NUL byte), not a CSV file",
			    s->path);
	}
	s->t[s->len] = '\0';
	src_mark(s);
	return 0;
}

/* Opens path for reading in a window, refusing what ev_read_file refuses. */
static int
src_open(struct src *s, const char *path, size_t maxlen, struct ev_err *err)
{
	struct stat st;

	memset(s, 0, sizeof *s);
	s->path = path;
	s->maxlen = maxlen;
	if ((s->fd = open(path, O_RDONLY | O_CLOEXEC)) < 0)
		return ev_err_set(err, "%s: %s", path, strerror(errno));
	if (fstat(s->fd, &st) != 0)
		st.st_mode = 0;
	if (S_ISDIR(st.st_mode) ||
	    (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > maxlen)) {
		close(s->fd);
		s->fd = -1;
		/* A regular file over the cap is refused before reading a byte of it. */
		return S_ISDIR(st.st_mode) ? ev_err_set(err, "%s: is a directory", path) :
		    ev_err_set(err, "%s: file too large (over %zu bytes)", path, maxlen);
	}
	s->size = S_ISREG(st.st_mode) ? (size_t)st.st_size : 0;
	s->cap = S_ISREG(st.st_mode) && s->size < window_bytes ? s->size + 1 : window_bytes;
	if (s->cap < 2)
		s->cap = 2;
	s->t = xmalloc(s->cap + 1);
	return src_more(s, 0, err);
}

/*
 * After a refusal: the rest of the file is read, so that a file too large or
 * holding a NUL byte is refused as such, whatever line came first (as when the
 * whole file was read before it was parsed).
 */
static void
src_refuse(struct src *s, struct ev_err *err)
{
	while (s->fd >= 0 && !s->eof && s->total <= s->maxlen && !s->nul)
		if (src_more(s, s->len, err) != 0)
			return;
}

static void
src_close(struct src *s)
{
	if (s->fd >= 0) {
		close(s->fd);
		free(s->t);
	}
	s->fd = -1;
	s->t = NULL;
}

/* Whether the record read from start to p is whole (not cut by the window's end). */
static int
src_whole(const struct src *s, size_t start, size_t p, int rc)
{
	return s->eof || (rc == 0 && p > start && s->t[p - 1] == '\n');
}

/* The parse in progress: where rows go. */
struct rows {
	double **col;		/* c->col: kept columns' arrays, NULL for the others */
	size_t cap;		/* rows each array holds */
	unsigned char *seen_num;	/* per column: a number was read (vs timestamps) */
	int stamps;		/* some column holds timestamps: no fast rows */
};

/*
 * Rows to size the arrays for: the newlines after pos when the whole text is in
 * hand and short (an upper bound), else those of its first MiB scaled to the whole
 * text, a little over. read_rows grows the arrays if the rest has shorter rows.
 */
static size_t
rows_estimate(const struct src *s, size_t pos)
{
	size_t n = s->len - pos, look = n < (1u << 20) ? n : (1u << 20), nl = 0, i, rest;

	for (i = 0; i < look; i++)
		nl += s->t[pos + i] == '\n';
	if (s->eof && look == n)
		return nl + 2;
	if (look == 0)
		return 1024;
	if (s->fd < 0)
		rest = n;
	else if (s->size > s->total - s->len + pos)
		rest = s->size - (s->total - s->len + pos);
	else
		rest = 2 * n;	/* a pipe: as much again, then grown */
	return (size_t)((double)rest / (double)look * (double)nl * 1.0625) + 1024;
}

static void
grow_rows(struct ev_csv *c, struct rows *rs)
{
	size_t cap = rs->cap + rs->cap / 2 + 1024;
	int i;

	for (i = 0; i < c->ncols; i++)
		if (c->col[i] != NULL)
			c->col[i] = xrealloc(c->col[i], cap * sizeof **c->col);
	if (c->lines.line != NULL)
		c->lines.line = xrealloc(c->lines.line, cap * sizeof *c->lines.line);
	rs->cap = cap;
}

/*
 * Reads the field at *sp if it is a plain decimal followed by term (no blanks but
 * spaces, tabs and '\r' around it): 1 with its value in *out, else 0. In place and
 * exact: at most 19 digits in all, an integer mantissa w <= 2^53, so w and 10^f are
 * doubles and the one IEEE division w / 10^f is correctly rounded -- the bits
 * strtod gives.
 */
static inline __attribute__((always_inline)) int
fast_field(const char **sp, char term, char mark2, int tab_blank, double *out)
{
	static const double p10[20] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
	    1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19 };
	const char *s = *sp, *p;
	unsigned long long w;
	size_t nd, nf = 0;
	unsigned dig;
	int neg = 0;
	double v;

	if ((dig = (unsigned char)*s - 48u) >= 10) {	/* not a digit first: blanks, sign */
		while (*s == ' ' || (*s == '\t' && tab_blank))
			s++;
		neg = *s == '-';
		s += *s == '-' || *s == '+';
		dig = (unsigned char)*s - 48u;
	}
	for (p = s, w = 0; dig < 10; dig = (unsigned char)*++s - 48u)
		w = w * 10 + dig;
	nd = (size_t)(s - p);
	if (*s == '.' || *s == mark2) {
		for (p = ++s; (dig = (unsigned char)*s - 48u) < 10; s++)
			w = w * 10 + dig;
		nf = (size_t)(s - p);
	}
	/* Up to 15 digits w < 10^15 < 2^53; up to 19 it has to be looked at. */
	if (nd + nf - 1 > 14 && (nd + nf - 1 > 18 || w > (1ull << 53)))
		return 0;	/* no digits, or too many to be exact here */
	v = (double)w;
	if (nf > 0)
		v /= p10[nf];
	if (*s != term) {
		while (*s == ' ' || *s == '\r' || (*s == '\t' && tab_blank))
			s++;
		if (*s != term)
			return 0;
	}
	*sp = s + 1;
	*out = neg ? -v : v;
	return 1;
}

/*
 * Reads the record at *sp if it is a row of plain decimals (fast_field) ending
 * with a newline, storing it as row r; 1, or 0 with nothing consumed.
 */
static inline __attribute__((always_inline)) int
fast_row(const char **sp, char d, char mark2, int nc, double *const *col, size_t r)
{
	const char *s = *sp;
	const int tab_blank = d != '\t';
	int k;
	double v;

	for (k = 0; k < nc; k++) {
		if (!fast_field(&s, k + 1 < nc ? d : '\n', mark2, tab_blank, &v))
			return 0;
		if (col[k] != NULL)
			col[k][r] = v;
	}
	*sp = s;
	return 1;
}

/*
 * Reads rows from t[*pos..limit), where every record ends with a newline, while
 * they are rows of plain decimals (fast_row) and the arrays have room; stores
 * them from row on. Returns the rows read.
 */
static __attribute__((noinline)) size_t
fast_rows(const char *t, size_t *pos, size_t limit, const struct ev_csv *c, struct rows *rs,
    size_t row)
{
	const char *s = t + *pos, *end = t + limit;
	const char d = c->delim, mark2 = c->decimal_comma ? ',' : '.';
	size_t r = row, max = rs->cap - 1;

	/* Two and three columns (time, speed, grade) with the count known to the loop. */
	if (c->ncols == 2) {
		double *c0 = rs->col[0], *c1 = rs->col[1], v0, v1;
		const char *q;
		int tb = d != '\t';

		while (s < end && r < max && (q = s, fast_field(&q, d, mark2, tb, &v0)) &&
		    fast_field(&q, '\n', mark2, tb, &v1)) {
			if (c0 != NULL)
				c0[r] = v0;
			if (c1 != NULL)
				c1[r] = v1;
			s = q;
			r++;
		}
	}
	else if (c->ncols == 3)
		while (s < end && r < max && fast_row(&s, d, mark2, 3, rs->col, r))
			r++;
	else
		while (s < end && r < max && fast_row(&s, d, mark2, c->ncols, rs->col, r))
			r++;
	*pos = (size_t)(s - t);
	return r - row;
}

/*
 * The record r read (through the record buffer: quotes, blanks, comments,
 * timestamps, empty cells, every refusal) from line line. Returns 1 for a row
 * stored as row, 0 for a blank or comment line, -1 with err set (the caller frees).
 */
static int
general_row(const struct rec *r, size_t line, const char *name, int flags, struct ev_csv *c,
    struct rows *rs, size_t row, struct ev_err *err)
{
	const char *f0 = field(r, 0);
	double v;
	int col;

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
		rs->stamps |= c->stamp[col];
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

/*
 * Reads the data rows after the header, from pos of the text in hand on, taking
 * more of a file as they are read; 0, or -1 with err set (the caller frees).
 */
static int
read_rows(struct src *s, size_t pos, size_t lineno, const char *name, int flags,
    struct ev_csv *c, struct rec *r, struct rows *rs, struct ev_err *err)
{
	size_t row = 0, i;
	int rc;

	for (;;) {
		size_t limit = s->nl_end > pos ? s->nl_end : pos, p = pos, ln = lineno, m;

		if (row + 1 >= rs->cap)
			grow_rows(c, rs);
		if (pos < limit && !rs->stamps &&
		    (m = fast_rows(s->t, &pos, limit, c, rs, row)) > 0) {
			/* Consecutive lines: the first decides whether lines are kept. */
			set_line(&c->lines, row, lineno + 1, rs->cap);
			for (i = 1; c->lines.line != NULL && i < m; i++)
				c->lines.line[row + i] = lineno + 1 + i;
			for (i = 0; i < (size_t)c->ncols; i++)
				rs->seen_num[i] = 1;
			row += m;
			lineno += m;
			continue;
		}
		if (pos >= s->len && s->eof)
			break;
		rc = pos < s->len ? read_record(s->t, s->len, &p, c->delim, r, &ln) : -1;
		if (!src_whole(s, pos, p, rc)) {
			if (src_more(s, pos, err) != 0)
				return -1;
			pos = 0;
			continue;
		}
		if (rc != 0)
			return ev_err_set(err, "%s:%zu: a quoted field is not closed", name,
			    lineno + 1);
		if ((rc = general_row(r, lineno + 1, name, flags, c, rs, row, err)) < 0)
			return -1;
		if (rc == 1) {
			set_line(&c->lines, row, lineno + 1, rs->cap);
			row++;
		}
		pos = p;
		lineno = ln;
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

/* Reads the table in s: the header from its first lines, then every row. */
static int
parse(struct src *s, const char *name, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err)
{
	struct peek pk[CSV_MAX_TITLE_LINES + 2];
	struct rec r = { 0 };
	struct rows rs = { 0 };
	size_t pos = 0, lineno, stop, p, ln;
	unsigned char *mask;
	int h, npk, col, rc;

	memset(c, 0, sizeof *c);
	if (s->nul)
		return ev_err_set(err, "%s: binary data (NUL byte), not a CSV file", name);
	while (s->len < 3 && !s->eof)	/* a window of a byte or two (tests) */
		if (src_more(s, 0, err) != 0)
			return -1;
	if (s->len >= 3 && memcmp(s->t, "\xef\xbb\xbf", 3) == 0)
		pos = 3;	/* UTF-8 byte-order mark */
	/* The first lines, whole: a file is read on until they are in hand. */
	for (;;) {
		h = find_header(s->t, s->len, pos, 0, pk, &npk, &stop);
		if (s->eof || (npk == CSV_MAX_TITLE_LINES + 2 && stop <= s->len))
			break;
		if (src_more(s, 0, err) != 0)
			return -1;
	}
	if (npk == 0)
		return ev_err_set(err, "%s: empty file (expected a header row and data)", name);
	c->delim = best_delim(&pk[h]);
	c->decimal_comma = c->delim != ',';
	c->header_line = pk[h].lineno;
	c->title_lines = (size_t)h;
	pos = pk[h].start;
	lineno = pk[h].lineno - 1;
	for (;;) {
		p = pos;
		ln = lineno;
		rc = read_record(s->t, s->len, &p, c->delim, &r, &ln);
		if (src_whole(s, pos, p, rc))
			break;
		if (src_more(s, 0, err) != 0) {
			free(r.buf);
			free(r.off);
			return -1;
		}
	}
	if (rc != 0)
		return fail(c, &r, err, "%s:%zu: a quoted field is not closed", name,
		    pk[h].lineno);
	pos = p;
	lineno = ln;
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
	rs.cap = rows_estimate(s, pos);
	rs.col = c->col;
	for (col = 0; col < c->ncols; col++)
		if (mask[col])
			c->col[col] = xmalloc_large(rs.cap * sizeof **c->col);
	free(mask);
	rs.seen_num = xcalloc((size_t)c->ncols, 1);
	rc = read_rows(s, pos, lineno, name, flags, c, &r, &rs, err);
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
ev_csv_parse_cols(const char *text, size_t len, const char *name, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err)
{
	struct src s = { 0 };

	s.t = (char *)text;	/* only read: src_more leaves the caller's text alone */
	s.len = s.cap = len;
	s.fd = -1;
	s.eof = 1;
	s.nul = memchr(text, '\0', len) != NULL;
	src_mark(&s);
	return parse(&s, name, flags, keep, ctx, c, err);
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
ev_csv_load_cols(const char *path, int flags,
    void (*keep)(void *ctx, const struct ev_csv *c, unsigned char *mask), void *ctx,
    struct ev_csv *c, struct ev_err *err)
{
	struct src s;
	int rc;

	memset(c, 0, sizeof *c);
	if (src_open(&s, path, CSV_MAX_BYTES, err) != 0) {
		src_refuse(&s, err);
		src_close(&s);
		return -1;
	}
	if ((rc = parse(&s, path, flags, keep, ctx, c, err)) != 0)
		src_refuse(&s, err);
	src_close(&s);
	return rc;
}

int
ev_csv_load_opts(const char *path, int flags, struct ev_csv *c, struct ev_err *err)
{
	return ev_csv_load_cols(path, flags, NULL, NULL, c, err);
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
