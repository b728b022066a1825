/* The course's geometry in the course command: companion files, show, the plot run. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "geom.h"
#include "lap.h"
#include "part1.h"
#include "result-schemas.h"

#define SHOW_SHARP 8	/* under-resolved corners listed by course show */

int
course_geom_load_companions(struct session *s, struct course *c, const char *name)
{
	static const char *const ext[] = { ".track.csv", ".caps.csv", ".sectors.csv" };
	size_t i;

	for (i = 0; i < 3; i++) {
		char *path = xasprintf("%s/courses/%s%s", sess_datadir(), name, ext[i]);
		int rc = 0;

		if (access(path, R_OK) == 0)
			rc = i == 0 ? geom_attach_track(path, c, &s->err) : i == 1 ?
			    geom_load_caps(path, c, &s->err) : geom_load_sectors(path, c, &s->err);
		free(path);
		if (rc != 0)
			return sess_fail(s);
	}
	return 0;
}

/* The corner speed limit at curvature k (1/m) for the session's vehicle, m/s. */
static double
corner_speed(const struct ev_params *p, double k)
{
	double ay = par(p, P_MU_TYRE) * par(p, P_GRAVITY);

	if (par(p, P_LAT_ACCEL_MAX) > 0)
		ay = fmin(ay, par(p, P_LAT_ACCEL_MAX));
	if (par(p, P_LEAN_MAX) > 0)
		ay = fmin(ay, par(p, P_GRAVITY) * tan(par(p, P_LEAN_MAX) * M_PI / 180));
	return fabs(k) > 0 ? sqrt(ay / fabs(k)) : INFINITY;
}

/* course show's geometry lines, and the run "course" for plot course. */
/* course show's run holds series only: x, elev, kappa, radius, v_corner (plot course). */
static const struct run_schema_row course_rows[] = {
	RUN_SCHEMA_END
};
const struct run_schema course_schema = { "course", "elevation, curvature and corner "
	"speed limit against distance (course show; series only)", course_rows };

int
course_geom_show(struct session *s, struct course *c)
{
	const struct course_geom *g = c->geom;
	double sigma = par(&s->par, P_CURVE_SMOOTH), ds = 5, kmax = 0, xk = 0;
	size_t n = (size_t)(course_length(c) / ds) + 1, i, ncorner = 0;
	struct geom_sharp sh[SHOW_SHARP];
	struct ev_series *sx, *se, *sk, *sr, *sv;
	double *k = xcalloc(n, sizeof *k);
	struct ev_run *r;
	char *t;

	if (g == NULL) {
		free(k);
		sess_out(s, "  curvature   none (a road without corners)\n");
		return 0;
	}
	geom_kappa_grid(c, sigma, n, ds, k);
	for (i = 0; i < n; i++) {
		if (fabs(k[i]) > kmax) {
			kmax = fabs(k[i]);
			xk = (double)i * ds;
		}
		/* A corner: a local peak of |curvature| tighter than 200 m. */
		if (i > 0 && i + 1 < n && fabs(k[i]) > 1 / 200.0 && fabs(k[i]) > fabs(k[i - 1]) &&
		    fabs(k[i]) >= fabs(k[i + 1]))
			ncorner++;
	}
	if (g->source == GEOM_TRACK) {
		size_t ns = geom_sharp_corners(c, sh, SHOW_SHARP);

		sess_out(s, "  curvature   from %zu track vertices (chords median %.0f m, max %.0f m),"
		    " turns spread over the half-chords, Gaussian sigma %g m (course.curve_smooth)\n",
		    g->nvert, g->chord_median, g->chord_max, sigma);
		sess_out(s, "  resolution  radii below about %.0f m do not show; a corner between "
		    "chords of length l shows at most its turn over l\n", 2.5 * sigma);
		sess_out(s, "  turning     %.1f deg over the lap\n", g->total_turn * 180 / M_PI);
		sess_out(s, "  unresolved  %zu vertices turn more than %g deg between half-chords "
		    "over %g m: their radius is an upper bound%s\n", ns, GEOM_SHARP_DEG,
		    GEOM_SHARP_CHORD, ns ? " (give speed caps: course caps FILE)" : "");
		for (i = 0; i < ns && i < SHOW_SHARP; i++)
			sess_out(s, "              at %.3f km: %+.0f deg, half-chord %.0f m\n",
			    sh[i].x / 1e3, sh[i].turn_deg, sh[i].chord);
	} else
		sess_out(s, "  curvature   from a segment table (%zu corners, exact)\n", g->nturn);
	sess_out(s, "  corners     %zu tighter than 200 m radius\n", ncorner);
	if (kmax > 0)
		sess_out(s, "  tightest    radius %.1f m at %.3f km: corner speed %.1f km/h\n",
		    1 / kmax, xk / 1e3, corner_speed(&s->par, kmax) * 3.6);
	sess_out(s, "  speed_caps  %zu\n", g->ncap);
	for (i = 0; i < g->nsector; i++)
		sess_out(s, "  sector %zu    %.3f km %s\n", i + 1, g->sector[i].x / 1e3,
		    g->sector[i].name);
	t = xasprintf("%s, %s", sess_title(s), c->name);
	r = run_new("course", t);
	run_use_schema(r, &course_schema);
	free(t);
	r->se = xgrow(r->se, &r->capse, 5, sizeof *r->se);
	sx = run_series(r, "x", "km");
	se = run_series(r, "elev", "m");
	sk = run_series(r, "kappa", "1/km");
	sr = run_series(r, "radius", "m");
	sv = run_series(r, "v_corner", "km/h");
	for (i = 0; i < n; i++) {
		double v = corner_speed(&s->par, k[i]), x = fmin((double)i * ds, course_length(c));
		size_t j;

		for (j = 0; j < g->ncap; j++)
			if (fabs(g->cap[j].x - x) < ds / 2)
				v = fmin(v, g->cap[j].v);
		series_push(sx, x / 1e3);
		series_push(se, course_elev(c, x));
		series_push(sk, k[i] * 1e3);
		series_push(sr, k[i] != 0 ? fmin(1 / fabs(k[i]), 1e4) : 1e4);
		series_push(sv, fmin(v * 3.6, LAP_NO_LIMIT_KMH));
	}
	free(k);
	return sess_put_run(s, r, "course");
}
