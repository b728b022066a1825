/*
 * Course geometry: the road's curvature along the lap, speed caps at known slow
 * corners, and sectors, attached to a struct course (course->geom; NULL = a road
 * without corners).
 *
 * Curvature is kept as a list of turns: turn dtheta (rad, left positive) spread
 * evenly over [a, b]. Curvature at s is then the sum of the turns' densities,
 * smoothed by a Gaussian of width sigma (course.curve_smooth) for measured tracks.
 * - From latitude/longitude vertices (CSV distance_m,lat_deg,lon_deg or GPX): the
 *   track is projected on the local tangent plane; each vertex's change of heading
 *   is spread over the half-chords either side of it (the arc tangent to both
 *   chords at their midpoints), then smoothed. The integral of the curvature over
 *   any corner equals the track's turn angle exactly, so no corner is erased; the
 *   radius of a corner is resolved only down to about max(chord, 2.5 sigma) / turn.
 *   Vertices turning more than GEOM_SHARP_DEG over chords longer than
 *   GEOM_SHARP_CHORD are "under-resolved": their radius is an upper bound, and
 *   they are listed (course show) so a speed cap can be given.
 * - From an OpenLAP-style segment table (type straight|left|right, length_m,
 *   radius_m): exact, piecewise constant, sigma is not applied.
 */
#ifndef EV_GEOM_H
#define EV_GEOM_H

#include <stddef.h>

#include "course.h"
#include "err.h"

#define GEOM_SHARP_DEG 25.0	/* a vertex turning more is a corner to resolve */
#define GEOM_SHARP_CHORD 30.0	/* m: longer half-chords cannot show its radius */

enum geom_source { GEOM_TRACK, GEOM_SEGMENTS };

struct geom_turn {
	double a, b;		/* m from the start, a < b */
	double x;		/* the vertex (track) or the middle (segment), m */
	double dtheta;		/* rad, left positive */
};

struct geom_cap {
	double x, v;		/* m, m/s */
};

struct geom_sector {
	double x;		/* start of the sector, m */
	char *name;
};

struct course_geom {
	enum geom_source source;
	struct geom_turn *turn;
	size_t nturn;
	size_t nvert;		/* track vertices (GEOM_TRACK) */
	double chord_median, chord_max;	/* m */
	double total_turn;	/* rad: -2 pi for a clockwise lap */
	struct geom_cap *cap;
	size_t ncap;
	struct geom_sector *sector;
	size_t nsector;
};

void geom_free(struct course_geom *g);

/*
 * Builds the geometry of track vertices lat[], lon[] (degrees) at distances s[]
 * (m, increasing, from the course's start). closed: the last vertex is the first.
 */
int geom_from_track(const double *s, const double *lat, const double *lon, size_t n,
    int closed, const char *name, struct course_geom **out, struct ev_err *err);

/*
 * Loads a course with its geometry when the file has one: a CSV with lat_deg,lon_deg
 * columns or a GPX track (elevation and curvature from the one file), or a segment
 * table (header type,length_m,radius_m: a level road). Otherwise as course_load.
 */
int geom_course_load(const char *path, struct course *c, struct ev_err *err);
/* Attaches the curvature of a track file (CSV with lat_deg,lon_deg, or GPX) to c. */
int geom_attach_track(const char *path, struct course *c, struct ev_err *err);
/* Speed caps distance_m,max_speed_kmh (or max_speed_mps) attached to c's geometry. */
int geom_load_caps(const char *path, struct course *c, struct ev_err *err);
/* Sectors: lines distance_m,name (a header first), attached to c's geometry. */
int geom_load_sectors(const char *path, struct course *c, struct ev_err *err);
/* Parses a segment table into a level course with exact curvature. */
int geom_parse_segments(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err);

/*
 * Curvature (1/m, left positive) at n grid points s = i * ds from the start, the
 * turns smoothed by sigma (m; 0 = none; never for segment tables). A closed
 * course wraps the smoothing round the lap. c->geom NULL: all zero.
 */
void geom_kappa_grid(const struct course *c, double sigma, size_t n, double ds, double *out);
/* Curvature at one distance (the same definition). */
double geom_kappa_at(const struct course *c, double sigma, double s);

/* An under-resolved corner: a vertex whose radius the track cannot show. */
struct geom_sharp {
	double x;		/* m */
	double turn_deg;	/* signed, left positive */
	double chord;		/* m: the shorter half-chord beside it */
};
/* Lists up to max under-resolved corners; returns how many there are in all. */
size_t geom_sharp_corners(const struct course *c, struct geom_sharp *out, size_t max);

#endif
