/*
 * The CSV reader's fast path: plain decimals are converted without strtod, and
 * must give strtod's bits exactly; rows read in place must give what the general
 * (quoted, copied) path gives; a file read in a small window, records cut across
 * it, gives what the whole text gives; loading a trace needs at most 3x the file's
 * size.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "columns.h"
#include "csv.h"
#include "tap.h"

static uint64_t rs = 0x9e3779b97f4a7c15ull;

/* splitmix64: a fixed sequence, so a failure is reproducible. */
static uint64_t
next(void)
{
	uint64_t z = (rs += 0x9e3779b97f4a7c15ull);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	return z ^ (z >> 31);
}

/* A random decimal: sign, 0-20 integer digits, maybe a mark and 0-24 decimals. */
static size_t
gen_number(char *b, char mark)
{
	size_t n = 0;
	int ni = (int)(next() % 21), nf = (int)(next() % 25), i;
	uint64_t r = next();

	if (r % 5 == 0)
		b[n++] = '-';
	else if (r % 17 == 0)
		b[n++] = '+';
	if (ni == 0 && nf == 0)
		ni = 1;
	for (i = 0; i < ni; i++)
		b[n++] = (char)('0' + (i == 0 && r % 3 == 0 ? 0 : next() % 10));
	if (nf > 0 || r % 7 == 0) {
		b[n++] = mark;
		for (i = 0; i < nf; i++)
			b[n++] = (char)('0' + next() % 10);
	}
	if (r % 11 == 0)
		n += (size_t)sprintf(b + n, "e%d", (int)(next() % 40) - 20);
	b[n] = '\0';
	return n;
}

static int
same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

static void
test_bits(void)
{
	char b[80], d[80];
	long i, bad = 0, fast = 0, tried = 0;
	const char *edge[] = { "0", "-0", "+0", "0.", ".5", "-.5", "9007199254740992",
	    "9007199254740993", "0.1", "0.3", "123.456", "1199999", "4.35", "1e23",
	    "0.000000000000000000001", "1234567890123456789", "12345678901234567890",
	    "0.1234567890123456789", "99999999999999999999", "2.2250738585072014e-308",
	    "1.7976931348623157e308", NULL };

	for (i = 0; edge[i]; i++) {
		double x = -1, want = strtod(edge[i], NULL);

		ok(ev_csv_number(edge[i], strlen(edge[i]), 0, &x) == 0 && same_bits(x, want),
		    "\"%s\" reads as strtod's %.17g", edge[i], want);
	}
	for (i = 0; i < 400000; i++) {
		size_t n = gen_number(b, i % 4 == 0 ? ',' : '.');
		double x, want;
		char *end;
		int rc;

		memcpy(d, b, n + 1);
		if (i % 4 == 0) {
			/* Decimal-comma files: "12,5" is strtod's "12.5". */
			char *c = strchr(d, ',');

			if (c != NULL)
				*c = '.';
			rc = ev_csv_number(b, n, 1, &x);
		} else
			rc = ev_csv_number(b, n, 0, &x);
		want = strtod(d, &end);
		if (*end != '\0' || !isfinite(want))
			continue;	/* not a cell strtod reads whole (e.g. "1.e5x") */
		tried++;
		fast += strchr(b, 'e') == NULL && n < 21;
		if (rc != 0 || !same_bits(x, want)) {
			if (bad++ < 5)
				printf("# \"%s\": got %.17g, strtod %.17g\n", b, x, want);
		}
	}
	ok(bad == 0 && tried > 300000, "%ld generated decimals (%ld short, no exponent) have strtod's bits",
	    tried, fast);
	ok(ev_csv_number("1.2.3", 5, 0, &(double){0}) != 0 &&
	    ev_csv_number("1,5", 3, 0, &(double){0}) != 0 &&
	    ev_csv_number("1,5.0", 5, 1, &(double){0}) != 0 &&
	    ev_csv_number(".", 1, 0, &(double){0}) != 0 &&
	    ev_csv_number("-", 1, 0, &(double){0}) != 0 &&
	    ev_csv_number("1e999", 5, 0, &(double){0}) != 0,
	    "not numbers stay refused (two marks, a comma in a comma file, overflow)");
}

/*
 * The same table written plainly (the fast path) and with every cell quoted (the
 * general path, which copies fields): the same values and lines.
 */
static void
test_paths(int nc)
{
	static const char *const heads[] = { "", "", "time_s,speed_mps\n",
	    "time_s,speed_mps,grade\n", "time_s,speed_mps,grade,soc\n" };
	size_t cap = 1 << 20, n = 0, m = 0, i;
	char *plain = malloc(cap), *quoted = malloc(2 * cap), num[80];
	struct ev_csv a, b;
	struct ev_err e;
	int rows = 0, col, same = 1;

	n += (size_t)sprintf(plain, "%s", heads[nc]);
	m += (size_t)sprintf(quoted, "%s", heads[nc]);
	while (n + 200 < cap && rows < 5000) {
		if (rows % 97 == 5) {
			/* Comments and blank lines: row numbers stop being line - 2. */
			n += (size_t)sprintf(plain + n, "# note\n\n");
			m += (size_t)sprintf(quoted + m, "# note\n\n");
		}
		for (col = 0; col < nc; col++) {
			gen_number(num, '.');
			if (strchr(num, 'e') != NULL && rows % 2)
				strcpy(num, "1.5e-3");
			n += (size_t)sprintf(plain + n, "%s%s", num, col < nc - 1 ? "," : "\n");
			m += (size_t)sprintf(quoted + m, "\"%s\"%s", num, col < nc - 1 ? "," :
			    "\r\n");
		}
		rows++;
	}
	ok(ev_csv_parse(plain, n, "p.csv", &a, &e) == 0, "plain table of %d columns read", nc);
	ok(ev_csv_parse(quoted, m, "q.csv", &b, &e) == 0, "quoted table read");
	ok(a.nrows == (size_t)rows && b.nrows == (size_t)rows, "%d rows each", rows);
	for (i = 0; i < a.nrows && i < b.nrows; i++) {
		for (col = 0; col < nc; col++)
			same &= same_bits(ev_csv_at(&a, i, col), ev_csv_at(&b, i, col));
		same &= ev_csv_line(&a, i) == ev_csv_line(&b, i);
	}
	ok(same, "in place and copied reads agree bit for bit, and on every row's line");
	ok(ev_csv_line(&a, 0) == 2 && ev_csv_line(&a, 5) == 9 && ev_csv_line(&a, 6) == 10,
	    "lines after a comment and a blank line are counted (%zu %zu)", ev_csv_line(&a, 5),
	    ev_csv_line(&a, 6));
	ev_csv_free(&a);
	ev_csv_free(&b);
	free(plain);
	free(quoted);
}

/* Writes n bytes of text to a new temporary file; its name in path. */
static int
write_temp(char *path, const char *text, size_t n)
{
	int fd = mkstemp(path);

	if (fd < 0)
		return -1;
	if (write(fd, text, n) != (ssize_t)n) {
		close(fd);
		return -1;
	}
	return close(fd);
}

/* Whether a (from a file) and b (from the text) are the same table, bit for bit. */
static int
same_table(const struct ev_csv *a, const struct ev_csv *b)
{
	size_t i;
	int col, same = a->nrows == b->nrows && a->ncols == b->ncols &&
	    a->title_lines == b->title_lines && a->delim == b->delim;

	for (col = 0; same && col < a->ncols; col++) {
		same &= strcmp(a->header[col], b->header[col]) == 0 &&
		    a->nempty[col] == b->nempty[col] && a->stamp[col] == b->stamp[col];
		for (i = 0; same && i < a->nrows; i++)
			same &= same_bits(ev_csv_at(a, i, col), ev_csv_at(b, i, col)) &&
			    ev_csv_line(a, i) == ev_csv_line(b, i);
	}
	return same;
}

/*
 * A file read in a window of a few bytes (records cut at every place: a quoted
 * field over two lines, CRLF, comments, blanks, empty cells, a header longer than
 * the window) gives what its whole text gives, and is refused alike.
 */
static void
test_window(void)
{
	static const size_t windows[] = { 1, 64, 97, 1000, 4096, 0 };
	size_t cap = 1 << 20, n = 0, w, rows = 0;
	char *t = malloc(cap), num[80], path[] = "/tmp/t-csvfast-XXXXXX";
	struct ev_csv a, b;
	struct ev_err e, e2;
	int col, same = 1, flags = CSV_EMPTY_OK | CSV_STAMPS_OK;

	rs = 12345;	/* the same table whatever ran before */
	n += (size_t)sprintf(t, "time_s %0200d,speed_mps,\"grade\n(rise/run)\"\r\n", 7);
	while (n + 300 < cap && rows < 6000) {
		if (rows % 89 == 3)
			n += (size_t)sprintf(t + n, "# note, with, commas\n\n  \r\n");
		for (col = 0; col < 3; col++) {
			gen_number(num, '.');
			if (strchr(num, 'e') != NULL && rows % 2)
				strcpy(num, "1.5e-3");
			if (rows % 53 == 7 && col == 2)
				num[0] = '\0';
			n += (size_t)sprintf(t + n, rows % 7 == 1 ? "\"%s\"%s" : "%s%s", num,
			    col < 2 ? (col == 1 && rows % 11 == 0 ? " \t," : ",") : rows % 3 ?
			    "\n" : "\r\n");
		}
		rows++;
	}
	same = ev_csv_parse_opts(t, n, "w.csv", flags, &b, &e) == 0;
	ok(same && b.nrows == rows && b.ncols == 3 && strlen(b.header[0]) == 207 &&
	    ev_csv_line(&b, rows - 1) == 6206, "the text: %zu rows", rows);
	ok(write_temp(path, t, n) == 0, "written to %s", path);
	for (w = 0; w < sizeof windows / sizeof windows[0]; w++) {
		ev_csv_test_window(windows[w]);
		same = ev_csv_load_opts(path, flags, &a, &e) == 0;
		same = same && same_table(&a, &b);
		ok(same, "read in a window of %zu bytes: the same rows, values and lines",
		    windows[w]);
		if (!same)
			printf("# %s\n", e.msg);
		ev_csv_free(&a);
	}
	unlink(path);
	ev_csv_free(&b);
	/* A bad row far into the file, at the start of a line: the same message. */
	for (w = n - 40; t[w - 1] != '\n'; w--)
		;
	memcpy(t + w, "1,x2,3\n", 7);
	ok(write_temp(strcpy(path, "/tmp/t-csvfast-XXXXXX"), t, n) == 0, "a bad row written");
	ev_csv_test_window(64);
	ok(ev_csv_parse_opts(t, n, path, flags, &b, &e2) != 0 &&
	    ev_csv_load_opts(path, flags, &a, &e) != 0 && strcmp(e.msg, e2.msg) == 0 &&
	    strstr(e.msg, "not a number") != NULL, "refused alike: %s", e.msg);
	unlink(path);
	/* A NUL byte after it: refused as binary, as the whole text is. */
	t[n - 2] = '\0';
	ok(write_temp(strcpy(path, "/tmp/t-csvfast-XXXXXX"), t, n) == 0, "a NUL written");
	ok(ev_csv_parse_opts(t, n, path, flags, &b, &e2) != 0 &&
	    ev_csv_load_opts(path, flags, &a, &e) != 0 && strcmp(e.msg, e2.msg) == 0 &&
	    strstr(e.msg, "binary data") != NULL, "after a bad row: %s", e.msg);
	unlink(path);
	ev_csv_test_window(0);
	free(t);
}

static long
peak_kb(void)
{
	struct rusage ru;

	getrusage(RUSAGE_SELF, &ru);
	return ru.ru_maxrss;
}

/*
 * Peak memory of reading a 1.2 M-row trace through the column vocabulary (what run
 * cycle does): text plus the two kept columns, at most 3x the text.
 */
/*
 * The same trace from a file (columns_load, as run cycle reads it): read in a
 * window, so the peak is the two kept columns and little more -- not the text too.
 * Measured in a child process, whose peak starts at what it inherits.
 */
static void
test_memory_file(void)
{
	size_t rows = 1200000, i;
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED) };
	char path[] = "/tmp/t-csvfast-XXXXXX";
	int fd = mkstemp(path), p[2], st = 0;
	FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
	long got[2] = { -1, 0 };
	double n;
	pid_t pid;

	if (f == NULL || pipe(p) != 0) {
		ok(0, "a temporary file and a pipe");
		return;
	}
	fprintf(f, "time_s,speed_mps,unused_column\n");
	for (i = 0; i < rows; i++)
		fprintf(f, "%zu,%.2f,1\n", i, (double)(i % 3000) / 100);
	n = (double)ftell(f);
	fclose(f);
	fflush(stdout);
	if ((pid = fork()) == 0) {
		long base = peak_kb(), out[2];
		struct col_data d;
		struct ev_err e;

		out[1] = columns_load(path, &rq, &d, &e) == 0 && d.n == rows &&
		    d.v[COL_SPEED][1234] == 12.34 && d.v[COL_TIME][rows - 1] == (double)(rows - 1) &&
		    col_data_line(&d, rows - 1) == rows + 1;
		out[0] = peak_kb() - base;
		if (write(p[1], out, sizeof out) != (ssize_t)sizeof out)
			_exit(1);
		_exit(0);
	}
	close(p[1]);
	if (pid < 0 || read(p[0], got, sizeof got) != (ssize_t)sizeof got)
		got[0] = -1;
	close(p[0]);
	waitpid(pid, &st, 0);
	unlink(path);
	ok(got[1] == 1, "a %.1f MB trace loaded from its file: values and lines are right",
	    n / 1e6);
	ok(got[0] >= 0 && (double)got[0] * 1024 <= 1.5 * n,
	    "peak memory %.1f MB for a %.1f MB file: %.2fx (columns alone 1.08x; bound 1.5x)",
	    got[0] / 1024.0, n / 1e6, (double)got[0] * 1024 / n);
}

static void
test_memory(void)
{
	size_t rows = 1200000, cap = rows * 16 + 64, n = 0, i;
	long base = peak_kb(), peak;
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED) };
	struct col_data d;
	struct ev_err e;
	char *t = malloc(cap);

	n += (size_t)sprintf(t, "time_s,speed_mps,unused_column\n");
	for (i = 0; i < rows; i++)
		n += (size_t)sprintf(t + n, "%zu,%.2f,1\n", i, (double)(i % 3000) / 100);
	ok(columns_read(t, n, "big.csv", &rq, &d, &e) == 0 && d.n == rows,
	    "a %.1f MB trace read", n / 1e6);
	peak = peak_kb();
	ok((double)(peak - base) * 1024 <= 3.0 * (double)n,
	    "peak memory %.1f MB for %.1f MB of text: %.2fx (bound 3x)", (peak - base) / 1024.0,
	    n / 1e6, (double)(peak - base) * 1024 / (double)n);
	ok(d.v[COL_SPEED][1234] == 12.34 && col_data_line(&d, rows - 1) == rows + 1,
	    "values and lines are right");
	col_data_free(&d);
	free(t);
}

int
main(void)
{
	test_bits();
	test_paths(2);
	test_paths(3);
	test_paths(4);
	test_window();
	test_memory();
	test_memory_file();
	return tap_done();
}
