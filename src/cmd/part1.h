/* Helpers shared by the part1 commands (run, course, size, sweep, curve). */
#ifndef EV_PART1_H
#define EV_PART1_H

#include "course.h"
#include "session.h"

/*
 * The current course. Without one, the shipped tt-mountain profile is loaded (and
 * said so): the workbench's design runs are about that course. NULL on error.
 */
struct course *p1_course(struct session *s);
/* Shows the results named in names (NULL-terminated) that the run has (not with -q). */
void p1_print(struct session *s, const struct ev_run *r, const char *const *names);

/*
 * Says so when the run's cruise (result speed_name) is above the full-throttle top
 * speed (cruise_ok 0) or the pack is too small for it (pack_short_kWh > 0).
 */
void p1_warn(struct session *s, const struct ev_run *r, const char *speed_name);

#endif
