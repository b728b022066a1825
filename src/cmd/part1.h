/* Helpers shared by the design commands (run, course, size, sweep, curve, lap). */
#ifndef EV_PART1_H
#define EV_PART1_H

#include "course.h"
#include "session.h"

/*
 * The current course. Without one, the shipped tt-mountain profile is loaded (and
 * said so): the workbench's design runs are about that course. NULL on error.
 */
struct course *design_course(struct session *s);
/* Shows the results named in names (NULL-terminated) that the run has (not with -q). */
void design_print_results(struct session *s, const struct ev_run *r, const char *const *names);

/*
 * Says so when the run's cruise (result speed_name) is above the full-throttle top
 * speed (cruise_ok 0) or the pack is too small for it (pack_short_kWh > 0).
 */
void design_warn_cruise(struct session *s, const struct ev_run *r, const char *speed_name);
/* The lap simulation: the course's companion files data/courses/NAME.track.csv,
 * NAME.caps.csv, NAME.sectors.csv; course show's geometry (and the run "course" that
 * plot course draws); the lap's limits and sector table. */
int course_geom_load_companions(struct session *s, struct course *c, const char *name);
int course_geom_show(struct session *s, struct course *c);
struct ev_run;
void lap_print_details(struct session *s, const struct ev_run *r, const struct course *c);

#endif
