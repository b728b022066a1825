/* Course profiles: loading (CSV, GPX, flat), smoothing and grades. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "course.h"
#include "csv.h"
#include "fileio.h"
#include "geom.h"
#include "xalloc.h"

#define EARTH_RADIUS 6371000.0	/* mean radius, m */
#define MAX_SIN_BETA 0.99	/* a wall, not a road: keeps tan(beta) finite */
#define MAX_LENGTH 1e8		/* longest course, m (as course_flat) */
#define MAX_ELEVATION 1e5	/* largest |elevation|, m */

void
course_free(struct course *c)
{
	free(c->name);
	free(c->x);
	free(c->z);
	free(c->zs);
	free(c->sinb);
	free(c->notes);
	geom_free(c->geom);
	memset(c, 0, sizeof *c);
}

/* Takes ownership of x and z (n points), shifts x to start at 0, checks them. */
static int
course_set(struct course *c, const char *name, double *x, double *z, size_t n,
    struct ev_err *err)
{
	size_t i;

	memset(c, 0, sizeof *c);
	if (n < 2) {
		free(x);
		free(z);
		return ev_err_set(err, "%s: a course needs at least 2 points", name);
	}
	for (i = n; i-- > 0;)
		x[i] -= x[0];
	if (!(x[n - 1] > 0)) {
		free(x);
		free(z);
		return ev_err_set(err, "%s: the course has zero length", name);
	}
	/*
	 * Beyond these a profile is not a road, and smoothing loses every digit of the
	 * distances (a window of 100 m around 1e30 m has zero width: NaN elevations).
	 */
	if (!(x[n - 1] <= MAX_LENGTH)) {
		double len = x[n - 1];

		free(x);
		free(z);
		return ev_err_set(err, "%s: the course is %g km long; expected at most %g km",
		    name, len / 1e3, MAX_LENGTH / 1e3);
	}
	for (i = 1; i < n; i++)
		if (!(x[i] > x[i - 1])) {
			/* Distinct distances can round together once shifted to start at 0. */
			free(x);
			free(z);
			return ev_err_set(err, "%s: points %zu and %zu are at one distance from the "
			    "start; expected increasing distances", name, i, i + 1);
		}
	for (i = 0; i < n; i++)
		if (!(fabs(z[i]) <= MAX_ELEVATION)) {
			double zi = z[i];

			free(x);
			free(z);
			return ev_err_set(err, "%s: point %zu: elevation %g m is out of range "
			    "[-%g, %g] m", name, i + 1, zi, MAX_ELEVATION, MAX_ELEVATION);
		}
	c->name = xstrdup(name);
	c->x = x;
	c->z = z;
	c->n = n;
	c->closed = fabs(z[n - 1] - z[0]) <= 0.05;
	course_prepare(c, 0, 0);
	return 0;
}

int
course_parse_csv(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err)
{
	/* lat/lon are read here for their units; geom.c attaches the track. */
	static const struct col_request rq = {
		.need = COL_BIT(COL_DISTANCE) | COL_BIT(COL_ELEVATION),
		.use = COL_BIT(COL_LAT) | COL_BIT(COL_LON)
	};
	struct col_data d;
	double *x, *z;
	size_t i, n;
	char *notes;

	memset(c, 0, sizeof *c);
	if (columns_read(text, len, name, &rq, &d, err) != 0)
		return -1;
	x = d.v[COL_DISTANCE];
	z = d.v[COL_ELEVATION];
	for (i = 1; i < d.n; i++)
		if (!(x[i] > x[i - 1])) {
			ev_err_set(err, "%s:%zu: distance %g m does not increase (previous %g m)",
			    name, col_data_line(&d, i), x[i], x[i - 1]);
			col_data_free(&d);
			return -1;
		}
	/* course_set takes the arrays. */
	d.v[COL_DISTANCE] = d.v[COL_ELEVATION] = NULL;
	n = d.n;
	notes = d.notes.n ? xstrdup(d.notes.s) : NULL;
	col_data_free(&d);
	if (course_set(c, name, x, z, n, err) != 0) {
		free(notes);
		return -1;
	}
	c->notes = notes;
	return 0;
}

double
course_haversine(double lat1, double lon1, double lat2, double lon2)
{
	double r = M_PI / 180, p1 = lat1 * r, p2 = lat2 * r;
	double dp = (lat2 - lat1) * r, dl = (lon2 - lon1) * r;
	double h = sin(dp / 2) * sin(dp / 2) + cos(p1) * cos(p2) * sin(dl / 2) * sin(dl / 2);

	return 2 * EARTH_RADIUS * asin(fmin(1, sqrt(h)));
}

/* The number in attribute attr="..." of the tag starting at tag (up to end). */
static int
gpx_attr(const char *tag, const char *end, const char *attr, double *v)
{
	size_t n = strlen(attr);
	const char *p;

	for (p = tag; p + n + 2 < end; p++)
		if (strncmp(p, attr, n) == 0 && (p[-1] == ' ' || p[-1] == '\t' ||
		    p[-1] == '\n' || p[-1] == '\r') && p[n] == '=' &&
		    (p[n + 1] == '"' || p[n + 1] == '\'')) {
			char *e;

			*v = strtod(p + n + 2, &e);
			return e != p + n + 2 && isfinite(*v) ? 0 : -1;
		}
	return -1;
}

int
course_parse_gpx(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err)
{
	const char *p = text, *lim = text + len;
	double *x = NULL, *z = NULL, plat = 0, plon = 0, d = 0;
	size_t n = 0, cap = 0, cap2 = 0, k = 0;

	for (;;) {
		const char *tp = strstr(p, "<trkpt"), *rp = strstr(p, "<rtept"), *gt, *close, *ele;
		double lat, lon, e;
		char *endp;

		if (tp == NULL || (rp != NULL && rp < tp))
			tp = rp;
		if (tp == NULL || tp >= lim)
			break;
		k++;
		gt = strchr(tp, '>');
		close = strstr(tp, tp[1] == 't' ? "</trkpt>" : "</rtept>");
		if (gt == NULL || close == NULL) {
			free(x);
			free(z);
			return ev_err_set(err, "%s: GPX point %zu is not closed", name, k);
		}
		if (gpx_attr(tp, gt, "lat", &lat) != 0 || gpx_attr(tp, gt, "lon", &lon) != 0 ||
		    fabs(lat) > 90 || fabs(lon) > 180) {
			free(x);
			free(z);
			return ev_err_set(err, "%s: GPX point %zu: expected lat=\"DEG\" lon=\"DEG\"",
			    name, k);
		}
		ele = strstr(gt, "<ele>");
		if (ele == NULL || ele > close) {
			free(x);
			free(z);
			return ev_err_set(err, "%s: GPX point %zu has no <ele> (a course needs "
			    "elevations)", name, k);
		}
		e = strtod(ele + 5, &endp);
		if (endp == ele + 5 || !isfinite(e)) {
			free(x);
			free(z);
			return ev_err_set(err, "%s: GPX point %zu: <ele> is not a number", name, k);
		}
		if (n > 0)
			d += course_haversine(plat, plon, lat, lon);
		/* Repeated fixes at one place add nothing but a zero-length segment. */
		if (n == 0 || d > x[n - 1] + 1e-6) {
			x = xgrow(x, &cap, n + 1, sizeof *x);
			z = xgrow(z, &cap2, n + 1, sizeof *z);
			x[n] = d;
			z[n] = e;
			n++;
		}
		plat = lat;
		plon = lon;
		p = close + 8;
	}
	if (k == 0)
		return ev_err_set(err, "%s: no <trkpt> or <rtept> points in the GPX file", name);
	return course_set(c, name, x, z, n, err);
}

int
course_load(const char *path, struct course *c, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, 256u << 20, err);
	const char *name, *p;
	int rc;

	if (text == NULL)
		return -1;
	name = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
	for (p = text; *p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' ||
	    (unsigned char)*p == 0xef || (unsigned char)*p == 0xbb || (unsigned char)*p == 0xbf; p++)
		;
	if (*p == '<')
		rc = course_parse_gpx(text, len, name, c, err);
	else
		rc = course_parse_csv(text, len, name, c, err);
	free(text);
	return rc;
}

int
course_flat(double length, struct course *c, struct ev_err *err)
{
	double *x, *z;
	char name[64];

	if (!(length > 0) || !isfinite(length) || length > 1e8)
		return ev_err_set(err, "flat course: expected a length > 0 and <= 100000 km");
	x = xcalloc(2, sizeof *x);
	z = xcalloc(2, sizeof *z);
	x[1] = length;
	snprintf(name, sizeof name, "flat %g km", length / 1e3);
	return course_set(c, name, x, z, 2, err);
}

/* Integral of the piecewise-linear profile from 0 to d, d within [0, length]. */
static double
prof_integral(const struct course *c, const double *cum, double d)
{
	size_t k;
	double f, zd;

	if (d <= 0)
		return 0;
	if (d >= c->x[c->n - 1])
		return cum[c->n - 1];
	k = course_segment(c, d);
	f = (d - c->x[k]) / (c->x[k + 1] - c->x[k]);
	zd = c->z[k] + f * (c->z[k + 1] - c->z[k]);
	return cum[k] + 0.5 * (c->z[k] + zd) * (d - c->x[k]);
}

/* The same, continued periodically beyond the ends (closed laps). */
static double
prof_integral_periodic(const struct course *c, const double *cum, double d)
{
	double len = c->x[c->n - 1], k = floor(d / len);

	return k * cum[c->n - 1] + prof_integral(c, cum, d - k * len);
}

void
course_prepare(struct course *c, double smooth, double grade_max)
{
	double *cum = xcalloc(c->n, sizeof *cum), len = c->x[c->n - 1], smax;
	size_t i;

	free(c->zs);
	free(c->sinb);
	c->zs = xcalloc(c->n, sizeof *c->zs);
	c->sinb = xcalloc(c->n, sizeof *c->sinb);
	c->smooth = smooth;
	c->grade_max = grade_max;
	for (i = 1; i < c->n; i++)
		cum[i] = cum[i - 1] + 0.5 * (c->z[i] + c->z[i - 1]) * (c->x[i] - c->x[i - 1]);
	for (i = 0; i < c->n; i++) {
		double a = c->x[i] - smooth / 2, b = c->x[i] + smooth / 2;

		if (smooth <= 0)
			c->zs[i] = c->z[i];
		else if (c->closed && smooth < len)
			c->zs[i] = (prof_integral_periodic(c, cum, b) -
			    prof_integral_periodic(c, cum, a)) / smooth;
		else {
			a = fmax(a, 0);
			b = fmin(b, len);
			/* A window narrower than the spacing of doubles at x: no average. */
			c->zs[i] = b > a ? (prof_integral(c, cum, b) - prof_integral(c, cum, a)) /
			    (b - a) : c->z[i];
		}
	}
	/* A periodic average makes both ends of a lap one point: keep them equal. */
	if (c->closed && smooth > 0 && smooth < len)
		c->zs[c->n - 1] = c->zs[0];
	free(cum);
	smax = grade_max > 0 ? sin(atan(grade_max)) : MAX_SIN_BETA;
	smax = fmin(smax, MAX_SIN_BETA);
	for (i = 0; i + 1 < c->n; i++) {
		double sb = (c->zs[i + 1] - c->zs[i]) / (c->x[i + 1] - c->x[i]);

		c->sinb[i] = fmin(fmax(sb, -smax), smax);
	}
}

size_t
course_segment(const struct course *c, double d)
{
	size_t lo = 0, hi = c->n - 1;

	if (d <= c->x[0])
		return 0;
	if (d >= c->x[c->n - 1])
		return c->n - 2;
	while (hi - lo > 1) {
		size_t mid = (lo + hi) / 2;

		if (c->x[mid] <= d)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

double
course_elev(const struct course *c, double d)
{
	size_t k = course_segment(c, d);
	double f = (d - c->x[k]) / (c->x[k + 1] - c->x[k]);

	f = fmin(fmax(f, 0), 1);
	return c->zs[k] + f * (c->zs[k + 1] - c->zs[k]);
}

double
course_seg_grade(const struct course *c, size_t k)
{
	double s = c->sinb[k];

	return s / sqrt(1 - s * s);
}

void
course_stats(const struct course *c, struct course_stats *st)
{
	size_t i;

	memset(st, 0, sizeof *st);
	st->length = course_length(c);
	st->z_min = st->z_max = c->zs[0];
	st->grade_max = -INFINITY;
	st->grade_min = INFINITY;
	for (i = 0; i + 1 < c->n; i++) {
		double dz = c->zs[i + 1] - c->zs[i], g = course_seg_grade(c, i);

		if (dz > 0)
			st->climb += dz;
		else
			st->descent -= dz;
		st->z_min = fmin(st->z_min, c->zs[i + 1]);
		st->z_max = fmax(st->z_max, c->zs[i + 1]);
		st->grade_max = fmax(st->grade_max, g);
		st->grade_min = fmin(st->grade_min, g);
	}
}
