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
		if (p1_course_companions(s, c, name) != 0) {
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
p1_course(struct session *s)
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
p1_print(struct session *s, const struct ev_run *r, const char *const *names)
{
	size_t i;

	for (i = 0; names[i] != NULL; i++) {
		const struct ev_scalar *sc = run_get(r, names[i]);

		if (sc != NULL)
			sess_print_scalar(s, sc, 1);
	}
}

void
p1_warn(struct session *s, const struct ev_run *r, const char *speed_name)
{
	const struct ev_scalar *ok = run_get(r, "cruise_ok"), *top = run_get(r, "top_speed_kmh");
	const struct ev_scalar *v = run_get(r, speed_name), *pack = run_get(r, "pack_energy_kWh");
	const struct ev_scalar *shrt = run_get(r, "pack_short_kWh");

	/* Said like the other notes (-q silences them); scripts test the results. */
	if (ok != NULL && ok->v == 0 && top != NULL && v != NULL)
		sess_info(s, "warning: the cruise speed %.4g km/h is above the full-throttle top "
		    "speed %.4g km/h: this vehicle cannot hold it (cruise_ok 0)\n", v->v, top->v);
	if (shrt != NULL && shrt->v > 0 && pack != NULL)
		sess_info(s, "note: the pack (%.3g kWh) is short by %.3g kWh at this speed "
		    "(pack_short_kWh)\n", pack->v, shrt->v);
}

static int
show_course(struct session *s)
{
	struct course_stats st;
	struct course *c = p1_course(s);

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
	return p1_course_show_geom(s, c);
}

static int
cmd_course_exec(struct session *s, int argc, char **argv)
{
	const char *sub = argc > 1 ? argv[1] : "show";
	struct ev_err err;
	struct course *c;

	if (strcmp(sub, "show") == 0)
		return show_course(s);
	if (argc < 3)
		return sess_error(s, "usage: course %s %s", sub,
		    strcmp(sub, "use") == 0 ? "NAME" : strcmp(sub, "flat") == 0 ? "KM" : "FILE");
	if (strcmp(sub, "use") == 0)
		return use_course(s, argv[2]);
	if (strcmp(sub, "load") == 0) {
		c = xcalloc(1, sizeof *c);
		if (geom_course_load(argv[2], c, &err) != 0) {
			free(c);
			return sess_error(s, "%s", err.msg);
		}
		for (const char *p = c->notes; p != NULL && *p; ) {
			size_t n = strcspn(p, "\n");

			sess_info(s, "note: %.*s\n", (int)n, p);
			p += n + (p[n] == '\n');
		}
		set_course(s, c);
		return 0;
	}
	if (strcmp(sub, "caps") == 0) {
		if ((c = p1_course(s)) == NULL)
			return -1;
		if (geom_load_caps(argv[2], c, &err) != 0)
			return sess_error(s, "%s", err.msg);
		return 0;
	}
	if (strcmp(sub, "flat") == 0) {
		struct args a;
		double len;
		int i = 0;

		if (args_parse(s, argc - 1, argv + 1, "", &a) != 0)
			return -1;
		if (args_quantity(s, &a, &i, Q_LENGTH, "km", "course length", &len) != 0)
			return -1;
		if (i != a.npos)
			return sess_error(s, "usage: course flat KM");
		c = xcalloc(1, sizeof *c);
		if (course_flat(len, c, &err) != 0) {
			free(c);
			return sess_error(s, "%s", err.msg);
		}
		set_course(s, c);
		return 0;
	}
	return sess_error(s, "unknown sub-command \"%s\"; expected use, load, caps, flat or show",
	    sub);
}

const struct cmd_entry cmd_course_entry = {
	.name = "course",
	.usage = "use NAME|load FILE|flat KM|show",
	.summary = "choose the course (road profile) of constspeed, constpower and size",
	.help = "use NAME loads a shipped course (data/courses/NAME.csv or .gpx; tt-mountain\n"
	    "is the Isle of Man TT Mountain Course and the default). load FILE reads a CSV\n"
	    "with a distance and an elevation column (distance_m,elevation_m, or any\n"
	    "spelling of help files: x (km), Altitude [ft]) or a GPX track with <ele> elevations\n"
	    "(distances by haversine). flat KM is a level road of that length (\"flat 10\",\n"
	    "\"flat 5 mi\"). show prints length, points, total climb and descent, lowest and\n"
	    "highest elevation and the steepest grades. Grades come from the elevation\n"
	    "smoothed over course.smooth metres, clamped to course.grade_max; a lap whose\n"
	    "ends are at one elevation is smoothed as a loop.",
	.minargs = 0, .maxargs = 3,
	.complete = { "use|load|flat|show", "@course @file" },
	.exec = cmd_course_exec,
};
