/* Plot recipes of the lap simulation: plot lap, plot course, plot budget. */
#include <stdlib.h>
#include <string.h>

#include "lap.h"
#include "plotscript-lap.h"

static const struct ev_series *
series(const struct ev_run *r, const char *name, size_t n, struct ev_err *err)
{
	const struct ev_series *s = run_series_find(r, name);

	if (s == NULL || s->n == 0) {
		ev_err_set(err, "run \"%s\" has no series \"%s\"", r->name, name);
		return NULL;
	}
	if (n > 0 && s->n != n) {
		ev_err_set(err, "series %s of run \"%s\" has %zu values; expected %zu", name,
		    r->name, s->n, n);
		return NULL;
	}
	return s;
}

static void
str_cmd(struct ev_strbuf *b, const char *cmd, const char *text)
{
	sb_printf(b, "%s ", cmd);
	ps_quote(b, text);
	sb_append(b, "\n", 1);
}

static void
title_cmd(struct ev_strbuf *b, const struct ev_run *r, const char *what, const char *ctx,
    const char *cmd)
{
	char *t = ps_title(r, what, ctx);

	str_cmd(b, cmd, t);
	free(t);
}

/* Speed and corner limit against distance, the elevation beneath (thesis Fig. 4.2). */
int
ps_rec_lap(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4];
	double vtop = 0;
	size_t i;

	if (!(c[0] = series(r, "x", 0, err)) || !(c[1] = series(r, "v", c[0]->n, err)) ||
	    !(c[2] = series(r, "v_limit", c[0]->n, err)) ||
	    !(c[3] = series(r, "elev", c[0]->n, err)))
		return -1;
	for (i = 0; i < c[1]->n; i++)
		vtop = c[1]->v[i] > vtop ? c[1]->v[i] : vtop;
	ps_datablock(b, "lap", c, 4);
	sb_printf(b, "set grid\nset key below horizontal\nset autoscale fix\n"
	    "set offsets 0, 0, graph 0.05, graph 0.05\n");
	title_cmd(b, r, "Lap speed and elevation", context, "set title");
	str_cmd(b, "set xlabel", "distance (km)");
	str_cmd(b, "set ylabel", "speed (km/h)");
	str_cmd(b, "set y2label", "elevation (m)");
	/* Corner limits far above the top speed would only flatten the speed trace. */
	sb_printf(b, "set ytics nomirror\nset y2tics\nset yrange [0:%g]\n", 1.4 * vtop + 1);
	sb_printf(b, "plot $lap using 1:2 with lines lw 2 title \"speed\", \\\n"
	    " $lap using 1:($3 < %g ? $3 : 1/0) with lines dashtype 3 title "
	    "\"corner limit\", \\\n $lap using 1:4 axes x1y2 with lines lw 1 title "
	    "\"elevation\"\n", 1.4 * vtop + 1);
	return 0;
}

/* The course: elevation above, curvature's corner speed limit below. */
int
ps_rec_course(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4];

	if (!(c[0] = series(r, "x", 0, err)) || !(c[1] = series(r, "elev", c[0]->n, err)) ||
	    !(c[2] = series(r, "v_corner", c[0]->n, err)) ||
	    !(c[3] = series(r, "kappa", c[0]->n, err)))
		return -1;
	ps_datablock(b, "course", c, 4);
	title_cmd(b, r, "Course", context, "set multiplot layout 2,1 title");
	sb_printf(b, "set grid\nset key below horizontal\nset autoscale fix\n"
	    "set offsets 0, 0, graph 0.05, graph 0.05\n");
	str_cmd(b, "set title", "elevation");
	str_cmd(b, "set ylabel", "elevation (m)");
	sb_printf(b, "plot $course using 1:2 with lines lw 2 title \"elevation\"\n");
	str_cmd(b, "set title", "corner speed limit (lean angle, grip, speed caps)");
	str_cmd(b, "set xlabel", "distance (km)");
	str_cmd(b, "set ylabel", "speed (km/h)");
	sb_printf(b, "set yrange [0:*]\n");
	sb_printf(b, "plot $course using 1:($3 < %g ? $3 : 1/0) with lines lw 1 title "
	    "\"corner speed limit\"\nunset multiplot\n", LAP_NO_LIMIT_KMH - 1);
	return 0;
}

/* Lap time against the energy budget: single cap and per-sector caps. */
int
ps_rec_budget(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[3];

	if (!(c[0] = series(r, "budget", 0, err)) ||
	    !(c[1] = series(r, "time_single", c[0]->n, err)) ||
	    !(c[2] = series(r, "time_sectors", c[0]->n, err)))
		return -1;
	ps_datablock(b, "budget", c, 3);
	sb_printf(b, "set grid\nset key below horizontal\nset autoscale fix\n"
	    "set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n");
	title_cmd(b, r, "Lap time vs energy budget", context, "set title");
	str_cmd(b, "set xlabel", "energy budget (kWh)");
	str_cmd(b, "set ylabel", "lap time (s)");
	sb_printf(b, "plot $budget using 1:2 with linespoints lw 2 title \"single power cap\", "
	    "\\\n $budget using 1:3 with linespoints lw 2 title \"per-sector caps\"\n");
	return 0;
}
