/*
 * Courses: an elevation profile over distance along the road (CSV distance_m,
 * elevation_m; GPX tracks with <ele>, distances by haversine; or a flat road).
 * Grades come from a moving average of the elevation (thesis Sec. 2.3 "road angle
 * from the GPS data"); a lap that ends where it starts is smoothed periodically.
 */
#ifndef EV_COURSE_H
#define EV_COURSE_H

#include <stddef.h>

#include "err.h"

struct course_geom;

struct course {
	char *name;		/* "tt-mountain", "flat 10 km", file name */
	size_t n;		/* points, >= 2 */
	double *x;		/* distance along the road from the start, m, increasing */
	double *z;		/* elevation, m */
	int closed;		/* first and last elevations agree (a lap) */
	/* Derived by course_prepare(): */
	double *zs;		/* smoothed elevation at each point, m */
	double *sinb;		/* sin(beta) of each of the n - 1 segments */
	double smooth, grade_max;
	char *notes;		/* what loading ignored or filled in, "NAME: ..." lines, or NULL */
	struct course_geom *geom;	/* curvature, caps, sectors (geom.h); NULL: none */
};

/*
 * Loads a CSV (a distance and an elevation column, named as columns.h reads them:
 * distance_m,elevation_m) or, by its content, a GPX track.
 */
int course_load(const char *path, struct course *c, struct ev_err *err);
int course_parse_csv(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err);
int course_parse_gpx(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err);
/* A flat road of length metres. */
int course_flat(double length, struct course *c, struct ev_err *err);
void course_free(struct course *c);

/*
 * Smooths the elevation with a centred moving average of length smooth (m; 0 = none)
 * and derives each segment's sin(beta) = dz/ds, |grade| clamped to grade_max
 * (rise/run; 0 = no clamp).
 */
void course_prepare(struct course *c, double smooth, double grade_max);

/* Great-circle distance between two latitude/longitude points (degrees), m. */
double course_haversine(double lat1, double lon1, double lat2, double lon2);

static inline double
course_length(const struct course *c)
{
	return c->x[c->n - 1] - c->x[0];
}

/* Segment holding distance d (from the start), 0 .. n-2. */
size_t course_segment(const struct course *c, double d);
/* Smoothed elevation at distance d (linear between points). */
double course_elev(const struct course *c, double d);
/* Road grade (rise/run, tan beta) of a segment after smoothing and clamping. */
double course_seg_grade(const struct course *c, size_t k);

struct course_stats {
	double length, climb, descent, z_min, z_max, grade_max, grade_min;
};
/* Statistics of the prepared (smoothed) profile. */
void course_stats(const struct course *c, struct course_stats *st);

#endif
