/*
 * CSV cells as numbers: plain decimals converted exactly without strtod (the same
 * bits), other decimals through strtod, and ISO 8601 timestamps.
 */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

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
