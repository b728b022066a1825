/* Fuzz target: the GPX course loader (track and route points with <ele>). */
#include <stdlib.h>
#include <string.h>

#include "course.h"
#include "fuzz.h"
#include "fuzz-course.h"
#include "xalloc.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	/* The loader reads a NUL-terminated buffer, as ev_read_file returns. */
	char *s = xmalloc(size + 1);
	struct course c;
	struct ev_err err;

	memcpy(s, data, size);
	s[size] = '\0';
	if (fuzz_tell(course_parse_gpx(s, size, "fuzz.gpx", &c, &err), &err) == 0) {
		fuzz_check_course(&c);
		course_free(&c);
	}
	free(s);
	return 0;
}
