/*
 * Guards against bad input and runaway work: the numeric guard for series, the in-memory trace parser,
 * course sanity limits found by fuzzing, the size cap of file reads, cancellation.
 */
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cancel.h"
#include "course.h"
#include "fileio.h"
#include "pool.h"
#include "results.h"
#include "tap.h"
#include "trace.h"

static void
test_series_guard(void)
{
	struct ev_run *r = run_new("t", "title");
	struct ev_series *a = run_series(r, "v", "km/h"), *b;
	const struct ev_series *se = NULL;
	size_t at = 99;

	series_push(a, 1);
	series_push(a, 2);
	ok(run_series_nonfinite(r, &se, &at) == 0, "finite series: nothing refused");
	ok(se == NULL && at == 99, "finite series: nothing named");
	b = run_series(r, "p", "kW");
	series_push(b, 3);
	series_push(b, NAN);
	series_push(b, INFINITY);
	a = run_series_find(r, "v");
	series_push(a, -INFINITY);
	ok(run_series_nonfinite(r, &se, &at) == 3, "NaN, +Inf and -Inf are all counted (3)");
	ok(se != NULL && strcmp(se->name, "v") == 0 && at == 2,
	    "the first is named: series v, index 2");
	run_free(r);
}

static void
test_trace_parse(void)
{
	static const char text[] = "time_s,speed_kmh\n0,0\n1,3.6\n2,7.2\n3,7.2\n";
	char path[] = "/tmp/t-guards-XXXXXX";
	struct trace_opts o;
	struct trace_set a = { 0 }, b = { 0 };
	struct trace_report ra = { 0 }, rb = { 0 };
	struct ev_err err;
	int fd = mkstemp(path);
	size_t i;

	trace_opts_default(&o);
	ok(fd >= 0 && write(fd, text, sizeof text - 1) == (ssize_t)(sizeof text - 1),
	    "temporary trace written");
	close(fd);
	ok(trace_parse(text, sizeof text - 1, "mem.csv", &o, &a, &ra, &err) == 0,
	    "trace_parse reads a trace from memory");
	ok(trace_load(path, &o, &b, &rb, &err) == 0, "trace_load reads the same from a file");
	ok(a.n == 1 && b.n == 1 && a.p[0].n == 4 && b.p[0].n == 4, "one piece of 4 samples each");
	for (i = 0; i < 4 && a.n == 1 && b.n == 1; i++)
		ok(a.p[0].v[i] == b.p[0].v[i], "sample %zu equal (%g m/s)", i, a.p[0].v[i]);
	near(a.p[0].v[2], 2.0, 1e-12, "7.2 km/h is 2 m/s");
	ok(trace_parse("time_s,speed_mps\n0,0\n1,-1\n", 25, "neg.csv", &o, &a, &ra, &err) != 0 &&
	    strstr(err.msg, "neg.csv:3: negative speed") != NULL, "errors name the row: %s", err.msg);
	trace_set_free(&a);
	trace_set_free(&b);
	unlink(path);
}

static void
test_course_limits(void)
{
	static const char huge[] = "distance_m,elevation_m\n0,15\n1e30,5\n";
	static const char high[] = "distance_m,elevation_m\n0,0\n100,1e6\n";
	static const char collapse[] = "distance_m,elevation_m\n-1e8,0\n1e-300,5\n2e-300,7\n";
	static const char fine[] = "distance_m,elevation_m\n0,0\n50000,100\n100000000,1\n";
	struct course c;
	struct ev_err err;

	ok(course_parse_csv(huge, sizeof huge - 1, "huge", &c, &err) != 0 &&
	    strstr(err.msg, "expected at most 100000 km") != NULL,
	    "a 1e27 km course is refused (it smoothed to NaN): %s", err.msg);
	ok(course_parse_csv(high, sizeof high - 1, "high", &c, &err) != 0 &&
	    strstr(err.msg, "elevation 1e+06 m is out of range") != NULL, "elevation 1000 km refused");
	ok(course_parse_csv(collapse, sizeof collapse - 1, "col", &c, &err) != 0 &&
	    strstr(err.msg, "points 2 and 3 are at one distance") != NULL,
	    "distances that round together from the start are refused");
	ok(course_parse_csv(fine, sizeof fine - 1, "fine", &c, &err) == 0, "100000 km is accepted");
	if (c.n == 3) {
		/* course.smooth of 1e-9 m around 1e8 m is narrower than a double's step there. */
		course_prepare(&c, 1e-9, 0);
		ok(c.zs[2] == 1, "a window below the spacing of doubles keeps the elevation "
		    "(%g m, not NaN)", c.zs[2]);
		/* Unsmoothed, 100 m over 50 km: sin(beta) = 100 / 50000 on the first segment. */
		course_prepare(&c, 0, 0);
		near(c.sinb[0], 100 / 50000.0, 1e-12, "grade of the first segment 0.2 %%");
		course_free(&c);
	}
}

static void
test_read_cap(void)
{
	char path[] = "/tmp/t-guards-XXXXXX";
	struct ev_err err;
	int fd = mkstemp(path);
	char *t;

	/* A sparse 2 MB file against a 1 MB cap: refused by its size. */
	ok(fd >= 0 && ftruncate(fd, 2 << 20) == 0, "sparse file made");
	close(fd);
	t = ev_read_file(path, NULL, 1 << 20, &err);
	ok(t == NULL && strstr(err.msg, "file too large (over 1048576 bytes)") != NULL,
	    "over the cap: %s", t ? "read" : err.msg);
	free(t);
	t = ev_read_file(path, NULL, 4 << 20, &err);
	ok(t != NULL, "under the cap: read");
	free(t);
	unlink(path);
}

/* Counts the tasks run, and asks for cancellation at index 3. */
static int
count_task(void *ctx, int worker, size_t index, struct ev_err *err)
{
	atomic_int *ran = ctx;

	(void)worker;
	(void)err;
	atomic_fetch_add(ran, 1);
	if (index == 3)
		ev_cancel();
	return 0;
}

static void
test_cancel(void)
{
	struct ev_err err;
	atomic_int ran;

	ok(!ev_cancelled(), "cancel: not cancelled at the start");
	ev_cancel();
	ok(ev_cancelled(), "cancel: cancelled once asked");
	ev_cancel_reset();
	ok(!ev_cancelled(), "cancel: clear again after the reset");
	atomic_init(&ran, 0);
	ok(parallel_for(1000, 1, count_task, &ran, &err) == -1 &&
	    strcmp(err.msg, "interrupted") == 0, "cancel: the pool stops with \"interrupted\"");
	ok(atomic_load(&ran) == 4, "cancel: one worker runs no task after the request (%d ran)",
	    atomic_load(&ran));
	ev_cancel_reset();
	atomic_init(&ran, 0);
	ok(parallel_for(1000, 2, count_task, &ran, &err) == -1 && atomic_load(&ran) < 1000,
	    "cancel: two workers stop early too (%d of 1000 ran)", atomic_load(&ran));
	ev_cancel_reset();
	atomic_init(&ran, 0);
	ok(parallel_for(3, 2, count_task, &ran, &err) == 0 && atomic_load(&ran) == 3,
	    "cancel: an uncancelled loop runs every task");
}

int
main(void)
{
	test_series_guard();
	test_trace_parse();
	test_course_limits();
	test_read_cap();
	test_cancel();
	return tap_done();
}
