/* Piecewise-linear tables. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curve.h"
#include "units.h"

int
ev_curve_parse(const char *s, double xs, double ys, struct ev_curve *c,
    struct ev_err *err)
{
	const char *p = s;
	char tok[128];
	int n = 0;

	while (*p) {
		size_t len;
		char *colon;
		double x, y;

		while (*p == ' ' || *p == ',' || *p == '\t')
			p++;
		if (*p == '\0')
			break;
		len = strcspn(p, " ,\t");
		if (len >= sizeof tok)
			return ev_err_set(err, "table entry too long");
		memcpy(tok, p, len);
		tok[len] = '\0';
		p += len;
		colon = strchr(tok, ':');
		if (colon == NULL)
			return ev_err_set(err, "table entry \"%s\": expected x:y", tok);
		*colon = '\0';
		if (units_parse_number(tok, &x, NULL) != 0 ||
		    units_parse_number(colon + 1, &y, NULL) != 0)
			return ev_err_set(err, "table entry \"%s:%s\": expected two numbers x:y",
			    tok, colon + 1);
		if (n == CURVE_MAX)
			return ev_err_set(err, "table has more than %d entries", CURVE_MAX);
		c->x[n] = x * xs;
		c->y[n] = y * ys;
		if (n > 0 && !(c->x[n] > c->x[n - 1]))
			return ev_err_set(err, "table x values must increase (%g after %g)",
			    x, c->x[n - 1] / xs);
		n++;
	}
	if (n == 0)
		return ev_err_set(err, "empty table: expected pairs x:y");
	c->n = n;
	return 0;
}

double
ev_curve_eval(const struct ev_curve *c, double x)
{
	int lo = 0, hi = c->n - 1;

	if (c->n == 1 || x <= c->x[0])
		return c->y[0];
	if (x >= c->x[hi])
		return c->y[hi];
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;

		if (c->x[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	return c->y[lo] + (c->y[hi] - c->y[lo]) * (x - c->x[lo]) /
	    (c->x[hi] - c->x[lo]);
}

/* Integral of the curve from -inf-clamped start x0 = c->x[0] up to x. */
static double
integral_to(const struct ev_curve *c, double x)
{
	double s = 0;
	int i;

	if (x <= c->x[0])
		return c->y[0] * (x - c->x[0]);
	for (i = 0; i + 1 < c->n; i++) {
		double a = c->x[i], b = c->x[i + 1];

		if (x <= a)
			return s;	/* x is the knot a: not beyond the last one */
		if (x < b) {
			double yx = ev_curve_eval(c, x);

			s += 0.5 * (c->y[i] + yx) * (x - a);
			return s;
		}
		s += 0.5 * (c->y[i] + c->y[i + 1]) * (b - a);
	}
	return s + c->y[c->n - 1] * (x - c->x[c->n - 1]);
}

double
ev_curve_mean(const struct ev_curve *c, double a, double b)
{
	if (b == a)
		return ev_curve_eval(c, a);
	return (integral_to(c, b) - integral_to(c, a)) / (b - a);
}
