/*
 * The CSV reader's fast path: plain decimals are converted without strtod, and
 * must give strtod's bits exactly; rows read in place must give what the general
 * (quoted, copied) path gives; loading a trace needs at most 3x the file's size.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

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
test_paths(void)
{
	size_t cap = 1 << 20, n = 0, m = 0, i;
	char *plain = malloc(cap), *quoted = malloc(2 * cap), num[80];
	struct ev_csv a, b;
	struct ev_err e;
	int rows = 0, col, same = 1;

	n += (size_t)sprintf(plain, "time_s,speed_mps,grade\n");
	m += (size_t)sprintf(quoted, "time_s,speed_mps,grade\n");
	while (n + 200 < cap && rows < 5000) {
		if (rows % 97 == 5) {
			/* Comments and blank lines: row numbers stop being line - 2. */
			n += (size_t)sprintf(plain + n, "# note\n\n");
			m += (size_t)sprintf(quoted + m, "# note\n\n");
		}
		for (col = 0; col < 3; col++) {
			gen_number(num, '.');
			if (strchr(num, 'e') != NULL && rows % 2)
				strcpy(num, "1.5e-3");
			n += (size_t)sprintf(plain + n, "%s%s", num, col < 2 ? "," : "\n");
			m += (size_t)sprintf(quoted + m, "\"%s\"%s", num, col < 2 ? "," : "\r\n");
		}
		rows++;
	}
	ok(ev_csv_parse(plain, n, "p.csv", &a, &e) == 0, "plain table read");
	ok(ev_csv_parse(quoted, m, "q.csv", &b, &e) == 0, "quoted table read");
	ok(a.nrows == (size_t)rows && b.nrows == (size_t)rows, "%d rows each", rows);
	for (i = 0; i < a.nrows && i < b.nrows; i++) {
		for (col = 0; col < 3; col++)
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
	test_paths();
	test_memory();
	return tap_done();
}
