/* course: the road the course runs drive (shipped profiles, CSV or GPX files, flat). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "geom.h"
#include "part1.h"

#define DEFAULT_COURSE "tt-mountain"

/* Replaces the session's course by c (taking it over). */
static void
set_course(struct session *s, struct course *c)
{
	if (s->course != NULL) {
		course_free(s->course);
		free(s->course);
	}
	s->course = c;
}

/* Loads a shipped course by name: data/courses/NAME.csv or NAME.gpx. */
static int
use_course(struct session *s, const char *name)
{
	static const char *const ext[] = { ".csv", ".gpx" };
	struct course *c;
	struct ev_err err;
	size_t i;

	if (strchr(name, '/') != NULL)
		return sess_error(s, "\"%s\": a course name, not a path (course load FILE "
		    "loads files)", name);
	for (i = 0; i < 2; i++) {
		char *path = xasprintf("%s/courses/%s%s", sess_datadir(), name, ext[i]);

		if (access(path, R_OK) != 0) {
			free(path);
			continue;
		}
		c = xcalloc(1, sizeof *c);
		if (course_load(path, c, &err) != 0) {
			free(path);
			free(c);
			return sess_error(s, "%s", err.msg);
		}
		free(path);
		free(c->name);
		c->name = xstrdup(name);
		if (course_geom_load_companions(s, c, name) != 0) {
			course_free(c);
			free(c);
			return -1;
		}
		set_course(s, c);
		return 0;
	}
	return sess_error(s, "no course \"%s\" in %s/courses (try tt-mountain)", name,
	    sess_datadir());
}

struct course *
design_course(struct session *s)
{
	if (s->course == NULL) {
		if (use_course(s, DEFAULT_COURSE) != 0)
			return NULL;
		sess_info(s, "course: %s (the default; course flat KM for a flat road)\n",
		    DEFAULT_COURSE);
	}
	return s->course;
}

void
design_print_results(struct session *s, const struct ev_run *r, const char *const *names)
{
	size_t i;

	for (i = 0; names[i] != NULL; i++) {
		const struct ev_scalar *sc = run_get(r, names[i]);

		if (sc != NULL)
			sess_print_scalar(s, sc, 1);
	}
}

/*
 * Says in words what the 0/1 checks of a run mean (scripts test the results:
 * cruise_ok, speed_ok, power_ok, pack_short_kWh). Like the other notes, -q
 * silences them.
 */
void
design_warn_cruise(struct session *s, const struct ev_run *r, const char *speed_name)
{
	const struct ev_scalar *ok = run_get(r, "cruise_ok"), *top = run_get(r, "top_speed_kmh");
	const struct ev_scalar *v = run_get(r, speed_name), *pack = run_get(r, "pack_energy_kWh");
	const struct ev_scalar *shrt = run_get(r, "pack_short_kWh");
	const struct ev_scalar *sok = run_get(r, "speed_ok"), *ft = run_get(r, "ft_vmax_kmh");
	const struct ev_scalar *vhi = run_get(r, "max_speed_high_kmh");
	const struct ev_scalar *pok = run_get(r, "power_ok"), *pm = run_get(r, "motor_power_kW");
	const struct ev_scalar *ftp = run_get(r, "ft_max_motor_power_kW");

	if (ok != NULL && ok->v == 0 && top != NULL && v != NULL)
		sess_info(s, "warning: needs %.1f km/h cruising (%s), above the full-throttle top "
		    "speed of %.1f km/h (top_speed_kmh): this vehicle cannot hold it (cruise_ok 0)\n",
		    v->v, speed_name, top->v);
	if (sok != NULL && sok->v == 0 && ft != NULL && vhi != NULL)
		sess_info(s, "warning: the constant-power bound reaches %.1f km/h "
		    "(max_speed_high_kmh), above the full-throttle top speed of %.1f km/h "
		    "(ft_vmax_kmh) (speed_ok 0)\n", vhi->v, ft->v);
	if (pok != NULL && pok->v == 0 && pm != NULL && ftp != NULL)
		sess_info(s, "warning: the sized motor power %.1f kW is above the %.1f kW the motor "
		    "gives at full throttle (ft_max_motor_power_kW) (power_ok 0)\n", pm->v, ftp->v);
	if (shrt != NULL && shrt->v > 0 && pack != NULL)
		sess_info(s, "warning: the pack (%.1f kWh) is short by %.2f kWh at this speed "
		    "(pack_short_kWh)\n", pack->v, shrt->v);
}

static int
show_course(struct session *s)
{
	struct course_stats st;
	struct course *c = design_course(s);

	if (c == NULL)
		return -1;
	course_prepare(c, par(&s->par, P_COURSE_SMOOTH), par(&s->par, P_COURSE_GRADE_MAX));
	course_stats(c, &st);
	sess_out(s, "course %s\n", c->name);
	sess_out(s, "  length      %.4f km\n", st.length / 1e3);
	sess_out(s, "  points      %zu\n", c->n);
	sess_out(s, "  closed_lap  %s\n", c->closed ? "yes" : "no");
	sess_out(s, "  climb       %.1f m\n", st.climb);
	sess_out(s, "  descent     %.1f m\n", st.descent);
	sess_out(s, "  elev_min    %.1f m\n", st.z_min);
	sess_out(s, "  elev_max    %.1f m\n", st.z_max);
	sess_out(s, "  grade_max   %.2f %%\n", 100 * st.grade_max);
	sess_out(s, "  grade_min   %.2f %%\n", 100 * st.grade_min);
	return course_geom_show(s, c);
}

static int
course_show_run(struct session *s, const struct args *a)
{
	(void)a;
	return show_course(s);
}

static int
course_use_run(struct session *s, const struct args *a)
{
	return use_course(s, a->pos[0]);
}

static int
course_load_run(struct session *s, const struct args *a)
{
	struct course *c = xcalloc(1, sizeof *c);
	struct ev_err err;

	if (geom_course_load(a->pos[0], c, &err) != 0) {
		free(c);
		return sess_error(s, "%s", err.msg);
	}
	/* What the column reader ignored or filled in (columns.h). */
	for (const char *p = c->notes; p != NULL && *p; ) {
		size_t n = strcspn(p, "\n");

		sess_info(s, "note: %.*s\n", (int)n, p);
		p += n + (p[n] == '\n');
	}
	set_course(s, c);
	return 0;
}

static int
course_caps_run(struct session *s, const struct args *a)
{
	struct ev_err err;
	struct course *c;

	if ((c = design_course(s)) == NULL)
		return -1;
	if (geom_load_caps(a->pos[0], c, &err) != 0)
		return sess_error(s, "%s", err.msg);
	return 0;
}

static int
course_flat_run(struct session *s, const struct args *a)
{
	struct ev_err err;
	struct course *c;
	double len;
	int i = 0;

	if (args_quantity(s, a, &i, Q_LENGTH, "km", "course length", &len) != 0)
		return -1;
	if (i != a->npos)
		return args_usage_error(s, a, "too many arguments");
	c = xcalloc(1, sizeof *c);
	if (course_flat(len, c, &err) != 0) {
		free(c);
		return sess_error(s, "%s", err.msg);
	}
	set_course(s, c);
	return 0;
}

/* The sub-commands of course; `course` alone is `course show`. */
static const struct cmd_entry course_sub[] = {
	{ .name = "use", .usage = "NAME", .minargs = 1, .maxargs = 1,
	  .complete = { "@course" }, .run = course_use_run,
	  .summary = "load a shipped course by name",
	  .help = "data/courses/NAME.csv or .gpx; tt-mountain is the Isle of Man TT\n"
	    "Mountain Course and the default. NAME.track.csv (curvature from lat/lon),\n"
	    "NAME.caps.csv and NAME.sectors.csv beside it are attached when present." },
	{ .name = "load", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = course_load_run,
	  .summary = "read a course from a CSV or GPX file",
	  .help = "A CSV with a distance and an elevation column (distance_m,elevation_m,\n"
	    "or any spelling of help files: x (km), Altitude [ft]) or a GPX track with\n"
	    "<ele> elevations (distances by haversine). With lat_deg,lon_deg columns (or\n"
	    "a GPX track) the road's curvature comes too: headings on the local tangent\n"
	    "plane, each vertex's turn spread over its half-chords, smoothed by a Gaussian\n"
	    "of course.curve_smooth; turn angles are kept exactly, radii below about 2.5\n"
	    "sigma or a vertex's chords do not show, and such vertices are listed by\n"
	    "course show. A CSV with columns type,length_m,radius_m (straight, left,\n"
	    "right) is an OpenLAP-style segment table: a level road, exact curvature." },
	{ .name = "caps", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = course_caps_run,
	  .summary = "per-distance speed caps of the current course (distance_m,max_speed_kmh)",
	  .help = "Known slow corners as a CSV of distance_m,max_speed_kmh (or\n"
	    "max_speed_mps; a bare max_speed is refused, it names no unit): the lap never\n"
	    "goes faster than the cap at that distance." },
	{ .name = "flat", .usage = "KM [UNIT]", .minargs = 1, .maxargs = 2,
	  .complete = { "", "@unit:length" }, .run = course_flat_run,
	  .summary = "a level road of that length (flat 10, flat 5 mi)" },
	{ .name = "show", .minargs = 0, .maxargs = 0, .run = course_show_run,
	  .summary = "length, points, climb, descent, elevations, grades and curvature",
	  .help = "With geometry also: how the curvature was made and its resolution, the\n"
	    "under-resolved corners, the corners and the tightest one with its corner\n"
	    "speed (lean_max_deg, mu_tyre, lat_accel_max), speed caps and sectors; keeps\n"
	    "the run course (x elev kappa radius v_corner) for plot course." },
	CMD_SUB_END
};

const struct cmd_entry cmd_course_entry = {
	.name = "course",
	.summary = "choose the course (road profile) of constspeed, constpower and size",
	.help = "Grades come from the elevation smoothed over course.smooth metres, clamped\n"
	    "to course.grade_max; a lap whose ends are at one elevation is smoothed as a\n"
	    "loop. course alone is course show.",
	.sub = course_sub, .defsub = "show",
};
