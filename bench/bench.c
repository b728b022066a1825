/*
 * make bench: throughput of the backward-looking energy evaluation and start-up time.
 * Prints aligned "name value unit" lines and a summary. Usage:
 *   evbench-bench [-n STEPS] [-c CYCLE.csv] [-p path/to/evbench] [-r RUNS]
 *       [-o ref|lib|default|avx2]   (-o: run that loop once, nothing printed)
 */
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "csv.h"
#include "curve.h"
#include "fastloop.h"
#include "preset.h"
#include "ref.h"
#include "vehicle.h"

extern char **environ;

#define REPEATS 18	/* cycle repeats per discharge: UDDS x 18 takes the sedan to ~5 % */

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
line(const char *name, double value, const char *unit)
{
	printf("%-42s %14.6g %s\n", name, value, unit);
}

/* The shipped sedan-ev preset (data/vehicles/sedan-ev.evb), read by the core. */
static int
sedan(struct ev_vehicle *v)
{
	struct ev_params p;
	struct ev_err err;
	int rc;

	params_init(&p);
	rc = params_load_preset(&p, EVBENCH_SRCDATADIR "/vehicles/sedan-ev.evb", &err);
	if (rc == 0)
		rc = ev_vehicle_init(v, &p, &err);
	if (rc != 0)
		fprintf(stderr, "bench: %s\n", err.msg);
	params_free(&p);
	return rc;
}

struct work {
	struct ev_vehicle veh;
	struct ev_fast_trace tr;	/* the cycle REPEATS times */
	const double *t, *sp;		/* the cycle's samples */
	size_t npts;
	long discharges;
};

static double
run_ref(const struct work *w, struct ref_out *sum)
{
	double t0 = now();
	long d;

	memset(sum, 0, sizeof *sum);
	for (d = 0; d < w->discharges; d++) {
		struct ref_out o;

		ref_run(&w->veh, w->tr.v, w->tr.a, w->tr.sin_b, w->tr.cos_b, w->tr.dt, w->tr.n,
		    1.0, w->veh.aux_w, &o);
		sum->e_bn = o.e_bn;	/* every discharge is the same: keep one */
		sum->soc = o.soc;
	}
	return now() - t0;
}

static double
run_lib(const struct work *w, double *e_bn, double *soc)
{
	double t0 = now();
	long d;
	int r;
	size_t i;

	*e_bn = 0;
	for (d = 0; d < w->discharges; d++) {
		struct ev_energy e;

		ev_energy_start(&e, 1.0);
		for (r = 0; r < REPEATS; r++)
			for (i = 0; i + 1 < w->npts; i++) {
				struct ev_bstep st;
				double dt = w->t[i + 1] - w->t[i], dx;

				dx = ev_backward_interval(&w->veh, w->sp[i], w->sp[i + 1], dt, 0,
				    e.soc, w->veh.aux_w, &st);
				ev_energy_add(&e, &w->veh, &st, dt, dx);
			}
		*e_bn = e.e_bn;
		*soc = e.soc;
	}
	return now() - t0;
}

static double
run_fast(const struct work *w, int flags, double *e_bn, double *soc,
    struct ev_fast_stats *st)
{
	double t0 = now();
	long d;

	*e_bn = 0;
	memset(st, 0, sizeof *st);
	for (d = 0; d < w->discharges; d++) {
		struct ev_energy e;

		ev_energy_start(&e, 1.0);
		ev_fast_run(&w->veh, &w->tr, 0, w->tr.n, w->veh.aux_w, INFINITY, flags, &e, st);
		*e_bn = e.e_bn;
		*soc = e.soc;
	}
	return now() - t0;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* Median wall time of runs of "evbench -e quit", ms; -1 if it cannot be run. */
static double
startup_ms(const char *prog, int runs)
{
	double *t = calloc((size_t)runs, sizeof *t), med;
	char *argv[] = { (char *)prog, (char *)"-e", (char *)"quit", NULL };
	posix_spawn_file_actions_t fa;
	int i;

	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", 0, 0);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", 1, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", 1, 0);
	for (i = 0; i < runs; i++) {
		double t0 = now();
		pid_t pid;
		int status;

		if (posix_spawn(&pid, prog, &fa, NULL, argv, environ) != 0 ||
		    waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
		    WEXITSTATUS(status) != 0) {
			free(t);
			posix_spawn_file_actions_destroy(&fa);
			return -1;
		}
		t[i] = (now() - t0) * 1e3;
	}
	posix_spawn_file_actions_destroy(&fa);
	qsort(t, (size_t)runs, sizeof *t, cmp_double);
	med = runs % 2 ? t[runs / 2] : 0.5 * (t[runs / 2 - 1] + t[runs / 2]);
	free(t);
	return med;
}

static double
best(double a, double b)
{
	return a < b ? a : b;
}

int
main(int argc, char **argv)
{
	const char *cycle = NULL, *prog = NULL, *only = NULL;
	double nsteps = 1e7, t_ref = INFINITY, t_lib = INFINITY, t_fd = INFINITY;
	double t_fa = INFINITY, t_fb = INFINITY, t_f5 = INFINITY, e_f5 = 0, e_ref = 0, e_lib = 0, e_fd = 0, e_fa = 0;
	double e_fb = 0, soc_fast = 0, soc_lib = 0, steps, su = -1;
	struct ev_csv csv;
	struct ev_err err;
	struct ev_fast_stats st;
	struct ref_out ro;
	struct work w;
	int c, r, runs = 3, tc, vc, have_avx2, have_avx512;
	size_t i;

	while ((c = getopt(argc, argv, "n:c:p:r:o:")) != -1) {
		switch (c) {
		case 'o': only = optarg; break;
		case 'n': nsteps = atof(optarg); break;
		case 'c': cycle = optarg; break;
		case 'p': prog = optarg; break;
		case 'r': runs = atoi(optarg); break;
		default:
			fprintf(stderr, "usage: %s [-n STEPS] [-c CYCLE.csv] [-p EVBENCH] "
			    "[-r RUNS] [-o ref|lib|default|avx2]\n", argv[0]);
			return 2;
		}
	}
	if (cycle == NULL)
		cycle = EVBENCH_SRCDATADIR "/cycles/udds.csv";
	if (ev_csv_load(cycle, &csv, &err) != 0) {
		fprintf(stderr, "bench: %s\n", err.msg);
		return 1;
	}
	tc = ev_csv_col(&csv, (const char *const[]){ "time_s", NULL });
	vc = ev_csv_col(&csv, (const char *const[]){ "speed_mps", NULL });
	if (tc < 0 || vc < 0 || csv.nrows < 2 || sedan(&w.veh) != 0) {
		fprintf(stderr, "bench: %s: expected columns time_s,speed_mps\n", cycle);
		return 1;
	}
	w.npts = csv.nrows;
	w.t = malloc(w.npts * sizeof(double));
	w.sp = malloc(w.npts * sizeof(double));
	for (i = 0; i < w.npts; i++) {
		((double *)w.t)[i] = ev_csv_at(&csv, i, tc);
		((double *)w.sp)[i] = ev_csv_at(&csv, i, vc);
	}
	ev_fast_trace_init(&w.tr);
	for (r = 0; r < REPEATS; r++)
		for (i = 0; i + 1 < w.npts; i++)
			ev_fast_trace_push_interval(&w.tr, w.sp[i], w.sp[i + 1],
			    w.t[i + 1] - w.t[i], 0);
	w.discharges = (long)ceil(nsteps / (double)w.tr.n);
	steps = (double)w.discharges * (double)w.tr.n;

	printf("# backward-looking energy loop: %s x %d per discharge (sedan-ev, from "
	    "soc 1), %ld discharges, %.4g steps; best of %d\n", cycle, REPEATS,
	    w.discharges, steps, runs);
	have_avx2 = ev_fast_select("avx2") == 0;
	have_avx512 = ev_fast_select("avx512") == 0;
	if (only != NULL) {
		/* One variant once (for valgrind --tool=callgrind instruction counts). */
		if (strcmp(only, "ref") == 0)
			run_ref(&w, &ro);
		else if (strcmp(only, "lib") == 0)
			run_lib(&w, &e_lib, &soc_lib);
		else if (ev_fast_select(only) == 0)
			run_fast(&w, 0, &e_fd, &soc_fast, &st);
		else
			return 2;
		return 0;
	}
	for (r = 0; r < runs; r++) {
		t_ref = best(t_ref, run_ref(&w, &ro));
		e_ref = ro.e_bn;
		t_lib = best(t_lib, run_lib(&w, &e_lib, &soc_lib));
		ev_fast_select("default");
		t_fd = best(t_fd, run_fast(&w, 0, &e_fd, &soc_fast, &st));
		if (have_avx2) {
			ev_fast_select("avx2");
			t_fa = best(t_fa, run_fast(&w, 0, &e_fa, &soc_fast, &st));
		}
		if (have_avx512) {
			ev_fast_select("avx512");
			t_f5 = best(t_f5, run_fast(&w, 0, &e_f5, &soc_fast, &st));
		}
		ev_fast_select("auto");
		t_fb = best(t_fb, run_fast(&w, EV_FAST_BREAKDOWN, &e_fb, &soc_fast, &st));
	}
	line("ref_scalar_O2", steps / t_ref, "steps/s");
	line("ref_scalar_O2_per_step", t_ref / steps * 1e9, "ns");
	line("library_step_path", steps / t_lib, "steps/s");
	line("library_step_path_per_step", t_lib / steps * 1e9, "ns");
	line("fast_default", steps / t_fd, "steps/s");
	line("fast_default_per_step", t_fd / steps * 1e9, "ns");
	if (have_avx2) {
		line("fast_avx2", steps / t_fa, "steps/s");
		line("fast_avx2_per_step", t_fa / steps * 1e9, "ns");
	}
	if (have_avx512) {
		line("fast_avx512", steps / t_f5, "steps/s");
		line("fast_avx512_per_step", t_f5 / steps * 1e9, "ns");
	}
	line("fast_auto_breakdown", steps / t_fb, "steps/s");
	line("fast_auto_breakdown_per_step", t_fb / steps * 1e9, "ns");
	line("ratio_fast_default/ref", t_ref / t_fd, "x");
	if (have_avx2)
		line("ratio_fast_avx2/ref", t_ref / t_fa, "x");
	if (have_avx512)
		line("ratio_fast_avx512/ref", t_ref / t_f5, "x");
	line("ratio_fast_auto_breakdown/ref", t_ref / t_fb, "x");
	line("ratio_library/ref", t_ref / t_lib, "x");
	line("reldiff_discharge_e_bn_lib_vs_ref", fabs(e_lib - e_ref) / fabs(e_ref), "");
	line("reldiff_discharge_e_bn_fast_vs_ref", fabs(e_fd - e_ref) / fabs(e_ref), "");
	line("reldiff_discharge_e_bn_fast_vs_lib", fabs(e_fd - e_lib) / fabs(e_lib), "");
	if (have_avx2)
		line("bitdiff_discharge_e_bn_avx2_vs_default", e_fa != e_fd, "(0 = identical)");
	if (have_avx512)
		line("bitdiff_discharge_e_bn_avx512_vs_default", e_f5 != e_fd, "(0 = identical)");
	line("discharge_e_bn", e_ref / 3.6e6, "kWh");
	line("final_soc_lib", soc_lib, "");
	line("final_soc_fast", soc_fast, "");
	line("fast_blocks_per_discharge", (double)st.blocks / w.discharges, "");
	line("fast_iterations_per_block", (double)st.iterations / (double)st.blocks, "");
	line("fast_exact_steps_per_discharge", (double)st.exact_steps / w.discharges, "");

	/* (b) forward full throttle, (c) Markov km/s, (d) dte study: see bench/README.md. */
	if (prog != NULL) {
		su = startup_ms(prog, 50);
		line("startup_evbench_e_quit_median", su, "ms");
	}
	{
		struct rusage ru;

		getrusage(RUSAGE_SELF, &ru);
		line("bench_peak_rss", ru.ru_maxrss / 1024.0, "MB");
	}
	{
		double t_auto = have_avx512 ? t_f5 : have_avx2 ? t_fa : t_fd;

		printf("# summary: fast kernel (%s) %.3g ns/step = %.2fx the scalar -O2 "
		    "reference (%.3g ns/step; target >= 3x; baseline SSE2 kernel %.2fx), "
		    "energies agree to %.1e; library step path %.3g ns/step", ev_fast_kernel(),
		    t_auto / steps * 1e9, t_ref / t_auto, t_ref / steps * 1e9, t_ref / t_fd,
		    fabs(e_fd - e_ref) / fabs(e_ref), t_lib / steps * 1e9);
	}
	if (su >= 0)
		printf("; start-up %.2f ms (target < 20 ms)", su);
	printf("\n");
	ev_fast_trace_free(&w.tr);
	ev_csv_free(&csv);
	return 0;
}
