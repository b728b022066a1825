/*
 * make bench, the run cycle table: helpers for bench/cycle.sh.
 *   evbench-cycle csv FILE       read FILE as run cycle does (columns_load of time and
 *                                speed), print "ns_per_row ROWS" (CPU time)
 *   evbench-cycle cpu CMD ARG..  run CMD (output to /dev/null), print its CPU time
 *                                (user + system, s) and peak resident set (kB)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include "columns.h"

static double
cpu_self(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int
csv(const char *path)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	struct col_data d;
	struct ev_err err;
	double t0 = cpu_self(), t1;

	if (columns_load(path, &rq, &d, &err) != 0) {
		fprintf(stderr, "evbench-cycle: %s\n", err.msg);
		return 1;
	}
	t1 = cpu_self();
	printf("%.2f %zu\n", (t1 - t0) * 1e9 / (double)d.n, d.n);
	col_data_free(&d);
	return 0;
}

static int
cpu(char **argv)
{
	struct rusage ru;
	int st;
	pid_t pid = fork();

	if (pid < 0)
		return 1;
	if (pid == 0) {
		int fd = open("/dev/null", O_WRONLY);

		dup2(fd, 1);
		execvp(argv[0], argv);
		_exit(127);
	}
	if (wait4(pid, &st, 0, &ru) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
		fprintf(stderr, "evbench-cycle: %s failed\n", argv[0]);
		return 1;
	}
	printf("%.6f %ld\n", ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 +
	    ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6, ru.ru_maxrss);
	return 0;
}

int
main(int argc, char **argv)
{
	if (argc >= 3 && strcmp(argv[1], "csv") == 0)
		return csv(argv[2]);
	if (argc >= 3 && strcmp(argv[1], "cpu") == 0)
		return cpu(argv + 2);
	fprintf(stderr, "usage: evbench-cycle csv FILE | cpu CMD [ARG...]\n");
	return 2;
}
