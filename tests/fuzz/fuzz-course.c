/* Fuzz target: the course CSV loader, then smoothing, grades and statistics. */
#include <math.h>
#include <stdlib.h>

#include "course.h"
#include "fuzz.h"
#include "fuzz-course.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct course c;
	struct ev_err err;

	if (fuzz_tell(course_parse_csv((const char *)data, size, "fuzz.csv", &c, &err),
	    &err) == 0) {
		fuzz_check_course(&c);
		course_free(&c);
	}
	return 0;
}
