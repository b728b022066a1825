/* Checks shared by the course fuzz targets: a loaded course gives finite grades. */
#ifndef EV_FUZZ_COURSE_H
#define EV_FUZZ_COURSE_H

#include <math.h>
#include <stdlib.h>

#include "course.h"

static void
fuzz_check_prepared(const struct course *c)
{
	struct course_stats st;
	size_t i;

	for (i = 0; i < c->n; i++)
		if (!isfinite(c->zs[i]))
			abort();
	for (i = 0; i + 1 < c->n; i++)
		if (!isfinite(c->sinb[i]) || !isfinite(course_seg_grade(c, i)))
			abort();
	course_stats(c, &st);
	if (!isfinite(st.length) || !(st.length > 0) || !isfinite(st.climb) ||
	    !isfinite(st.descent) || !isfinite(st.grade_max) || !isfinite(st.grade_min))
		abort();
	if (!isfinite(course_elev(c, st.length / 3)))
		abort();
}

/* A course as the loader leaves it, and smoothed as `course smooth=` does. */
static void
fuzz_check_course(struct course *c)
{
	size_t i;

	if (c->n < 2 || c->x[0] != 0)
		abort();
	for (i = 1; i < c->n; i++)
		if (!(c->x[i] > c->x[i - 1]) || !isfinite(c->x[i]) || !isfinite(c->z[i]))
			abort();
	fuzz_check_prepared(c);
	course_prepare(c, 200, 0);
	fuzz_check_prepared(c);
	course_prepare(c, 1e9, 0.1);
	fuzz_check_prepared(c);
}

#endif
