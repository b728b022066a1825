/* Unit tests of the Markov speed-profile generator (thesis Sec. 6.2). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "markov.h"
#include "tap.h"
#include "trace.h"
#include "xalloc.h"

/* Table 6.1 on a hand-made trace, each point labelled by hand. */
static void
test_classify(void)
{
	/*
	 * idle idle accel cruise cruise decel decel decel decel(-1%) idle idle accel
	 * (+1%) cruise (2.02 -> 2.00 is -0.99%)
	 */
	static const double v[] = { 0, 0.2, 1, 2, 2.01, 2.01, 1.5, 1.0, 0.99, 0.1, 0, 2,
	    2.02, 2.0 };
	static const int want[] = { MARKOV_RAW_IDLE, MARKOV_RAW_IDLE, MARKOV_RAW_ACCEL,
	    MARKOV_RAW_CRUISE, MARKOV_RAW_CRUISE, MARKOV_RAW_DECEL, MARKOV_RAW_DECEL,
	    MARKOV_RAW_DECEL, MARKOV_RAW_DECEL, MARKOV_RAW_IDLE, MARKOV_RAW_IDLE,
	    MARKOV_RAW_ACCEL, MARKOV_RAW_CRUISE };
	int raw[13], i, bad = 0;

	markov_classify(v, 14, 1 / 3.6, raw);
	for (i = 0; i < 13; i++)
		if (raw[i] != want[i]) {
			printf("# point %d: got %d want %d\n", i, raw[i], want[i]);
			bad++;
		}
	ok(bad == 0, "Table 6.1 labels of a hand-made trace (2.00 -> 2.02 is +1%%: accel; "
	    "2.02 -> 2.00 is -0.99%%: cruise; 1.0 -> 0.99 is -1%%: decel; 0.2 m/s is idle)");
}

/*
 * A synthetic trace of city micro-trips: rest, accelerate at a_k to 15 m/s, cruise,
 * decelerate at d_k to rest. Returns the speeds (n points).
 */
static double *
synthetic(size_t *n)
{
	static const double acc[4] = { 0.5, 1.0, 1.5, 2.5 };
	double *v = NULL;
	size_t cap = 0, k = 0;
	int rep, r, j, t;

	for (rep = 0; rep < 3; rep++)
		for (r = 0; r < 4; r++) {
			double a = acc[r], d = acc[(r + 1) % 4];

			v = xgrow(v, &cap, k + 200, sizeof *v);
			for (j = 0; j < 5; j++)
				v[k++] = 0;
			for (t = 1; t <= (int)lround(15 / a); t++)
				v[k++] = a * t;
			for (j = 0; j < 6; j++)
				v[k++] = 15;
			for (t = 1; t <= (int)lround(15 / d); t++)
				v[k++] = 15 - d * t;
		}
	v = xgrow(v, &cap, k + 5, sizeof *v);
	for (j = 0; j < 5; j++)
		v[k++] = 0;
	*n = k;
	return v;
}

static void
test_synthetic_modes(void)
{
	struct markov_build_opts bo;
	struct markov_trace tr;
	struct markov_model *m;
	struct ev_rng rng;
	struct ev_err err;
	size_t n, i, bad = 0, cnt[MARKOV_MODES] = { 0 };
	double *v = synthetic(&n);

	markov_build_opts_default(&bo);
	tr.name = "synthetic";
	tr.v = v;
	tr.n = n;
	ev_rng_seed(&rng, 7);
	m = markov_build(&tr, 1, &bo, &rng, &err);
	ok(m != NULL, "build from a synthetic trace");
	if (m == NULL)
		return;
	/* Hand labels: accel 0.5, 1.0, 1.5, 2.5 m/s^2 -> modes 6, 7, 9, 8; decel -> 1..4. */
	for (i = 0; i < m->nsn; i++) {
		const struct markov_snippet *s = &m->sn[i];
		double a = fabs(s->mean_a);
		int want = s->mean_v < 1 ? MARKOV_IDLE : s->mean_a > 0.1 ? (a < 0.75 ? 6 : a < 1.25 ? 7 : a < 2 ? 9 : 8) :
		    s->mean_a < -0.1 ? (a < 0.75 ? 1 : a < 1.25 ? 2 : a < 2 ? 3 : 4) :
		    MARKOV_CRUISE;

		cnt[s->mode - 1]++;
		if (s->mode != want) {
			printf("# snippet %zu (mean a %.3f, mean v %.3f): mode %d, want %d\n", i,
			    s->mean_a, s->mean_v, s->mode, want);
			bad++;
		}
	}
	ok(bad == 0, "every snippet gets its hand-labelled mode (%zu snippets)", m->nsn);
	ok(cnt[0] == 3 && cnt[3] == 3 && cnt[5] == 3 && cnt[7] == 3 && cnt[4] == 12 &&
	    cnt[9] == 13, "3 snippets per accel/decel mode, 12 cruise, 13 idle");
	/* Each micro-trip is idle -> accel -> cruise -> decel -> idle: exact counts. */
	near(m->count[0][9][5] + m->count[0][9][6] + m->count[0][9][7] + m->count[0][9][8], 12,
	    0, "12 city transitions out of idle, all into acceleration modes");
	near(m->tpm[0][9][7], 0.25, 1e-15, "city TPM idle -> mode 8 = 3/12 (eq. 6.2)");
	near(m->tpm[0][4][0], 0.25, 1e-15, "city TPM cruise -> mode 1 = 3/12");
	near(m->tpm[1][9][7], 0, 0, "less-aggressive city TPM: idle -> mode 8 zeroed");
	near(m->tpm[1][9][5], 1.0 / 3, 1e-15, "less-aggressive idle -> mode 6 renormalised to 1/3");
	ok(m->observed[2][9] == 0 && m->observed[0][9] == 1,
	    "highway rows are marked unobserved (no micro-trip reaches 65 km/h)");
	markov_model_free(m);
	free(v);
}

static struct markov_model *
real_model(void)
{
	const char *srcdir = getenv("srcdir");
	static const char *const files[] = { "udds.csv", "hwfet.csv", "us06.csv", "la92.csv",
	    "nycc.csv" };
	struct trace_set ts = { 0 };
	struct trace_opts to;
	struct markov_build_opts bo;
	struct markov_trace tr[8];
	struct markov_model *m;
	struct ev_rng rng;
	struct ev_err err;
	size_t i;

	trace_opts_default(&to);
	for (i = 0; i < 5; i++) {
		struct trace_report rep = { 0 };
		char *p = xasprintf("%s/data/cycles/%s", srcdir ? srcdir : ".", files[i]);

		if (trace_load(p, &to, &ts, &rep, &err) != 0) {
			printf("# %s\n", err.msg);
			free(p);
			return NULL;
		}
		free(p);
	}
	for (i = 0; i < ts.n; i++) {
		tr[i].name = ts.p[i].name;
		tr[i].v = ts.p[i].v;
		tr[i].n = ts.p[i].n;
	}
	markov_build_opts_default(&bo);
	ev_rng_seed(&rng, 1);
	m = markov_build(tr, ts.n, &bo, &rng, &err);
	trace_set_free(&ts);
	return m;
}

static void
test_tpm_rows(const struct markov_model *m)
{
	double worst = 0;
	int k, i, j, zero = 1;

	for (k = 0; k < MARKOV_SEGMENTS; k++)
		for (i = 0; i < MARKOV_MODES; i++) {
			double sum = 0;

			for (j = 0; j < MARKOV_MODES; j++)
				sum += m->tpm[k][i][j];
			if (fabs(sum - 1) > worst)
				worst = fabs(sum - 1);
			if ((k & 1) && (m->tpm[k][i][3] != 0 || m->tpm[k][i][7] != 0))
				zero = 0;
		}
	near(worst, 0, 1e-12, "all 40 TPM rows sum to 1 within 1e-12 (eq. 6.3)");
	ok(zero, "less-aggressive TPMs have zero columns 4 and 8");
}

/* n samples of a profile into v, mode, seg; 0 or -1. */
static int
profile(const struct markov_model *m, const struct markov_gen_opts *o, uint64_t seed,
    size_t n, double *v, int *mode, int *seg)
{
	struct ev_rng rng;
	struct markov_gen *g;
	struct ev_err err;
	size_t i;

	ev_rng_seed(&rng, seed);
	g = markov_gen_new(m, o, &rng);
	for (i = 0; i < n; i++)
		if (markov_gen_next(g, &v[i], &mode[i], &seg[i], &err) != 0) {
			printf("# %s\n", err.msg);
			markov_gen_free(g);
			return -1;
		}
	markov_gen_free(g);
	return 0;
}

/*
 * markov_gen_fill against markov_gen_next: the same samples in chunks of awkward
 * sizes (1, 2, 7, 256, 1000: inside snippets and across joins), and a second model
 * tolerance on the same model (its own tables) agreeing with a fresh generator.
 */
static void
test_fill(const struct markov_model *m)
{
	enum { N = 20000 };
	static double v1[N], v2[N];
	static int m1[N], m2[N], s1[N], s2[N];
	static const int chunk[] = { 1, 2, 7, 256, 1000 };
	struct markov_gen_opts o;
	struct markov_gen *g;
	struct ev_rng rng;
	struct ev_err err;
	size_t i = 0;
	int c = 0, got = 1;

	markov_gen_opts_default(&o);
	ok(profile(m, &o, 7, N, v1, m1, s1) == 0, "a profile of 20000 s sample by sample");
	ev_rng_seed(&rng, 7);
	g = markov_gen_new(m, &o, &rng);
	while (i < N && got > 0) {
		int n = chunk[c++ % 5];

		if (n > (int)(N - i))
			n = (int)(N - i);
		got = markov_gen_fill(g, v2 + i, m2 + i, s2 + i, n, &err);
		i += (size_t)(got > 0 ? got : 0);
	}
	markov_gen_free(g);
	ok(i == N && memcmp(v1, v2, sizeof v1) == 0 && memcmp(m1, m2, sizeof m1) == 0 &&
	    memcmp(s1, s2, sizeof s1) == 0, "filled in chunks: byte-identical to sample by sample");
	/* Another tolerance: other tables; the first tolerance's are kept and still right. */
	o.tol *= 2;
	ok(profile(m, &o, 7, N, v2, m2, s2) == 0 && memcmp(v1, v2, sizeof v1) != 0,
	    "a wider join tolerance gives another profile");
	o.tol /= 2;
	ok(profile(m, &o, 7, N, v2, m2, s2) == 0 && memcmp(v1, v2, sizeof v1) == 0,
	    "back to the first tolerance: the same profile again");
}

static void
test_reproducible(const struct markov_model *m)
{
	enum { N = 20000 };
	static double v1[N], v2[N], v3[N];
	static int m1[N], m2[N], m3[N], s1[N], s2[N], s3[N];
	struct markov_gen_opts o;

	markov_gen_opts_default(&o);
	ok(profile(m, &o, 42, N, v1, m1, s1) == 0 && profile(m, &o, 42, N, v2, m2, s2) == 0 &&
	    profile(m, &o, 43, N, v3, m3, s3) == 0, "three profiles of 20000 s");
	ok(memcmp(v1, v2, sizeof v1) == 0 && memcmp(m1, m2, sizeof m1) == 0 &&
	    memcmp(s1, s2, sizeof s1) == 0, "same seed: byte-identical profile");
	ok(memcmp(v1, v3, sizeof v1) != 0, "different seed: a different profile");
	ok(v1[0] == 0 && m1[0] == MARKOV_IDLE && v1[1] > 0 && m1[1] >= 6 && m1[1] <= 9,
	    "a profile starts at rest, then accelerates (modes 6-9)");
}

static void
test_long_profile(const struct markov_model *m)
{
	enum { N = 400000 };
	struct markov_gen_opts o;
	struct markov_gen *g;
	struct markov_gen_stats st;
	struct markov_sample smp;
	struct ev_rng rng;
	struct ev_err err;
	static double cnt[MARKOV_SEGMENTS][MARKOV_MODES][MARKOV_MODES];
	double last = 0, maxstep = 0, worst_join = -1, maxdiff = 0;
	size_t i, rows = 0, calm_aggr = 0, njoin = 0;
	int pass, a, b, fail = 0;

	for (pass = 0; pass < 2; pass++) {
		/* Pass 0: city, normal only (one matrix); pass 1: a random mix. */
		markov_gen_opts_default(&o);
		if (pass == 0) {
			o.city_frac = 1;
			o.calm_frac = 0;
		} else
			o.segment_s = 300;
		ev_rng_seed(&rng, 1000 + pass);
		g = markov_gen_new(m, &o, &rng);
		memset(cnt, 0, sizeof cnt);
		last = 0;
		for (i = 0; i < N; i++) {
			if (markov_gen_next_sample(g, &smp, &err) != 0) {
				printf("# %s\n", err.msg);
				fail = 1;
				break;
			}
			if (i > 0 && fabs(smp.v - last) > maxstep)
				maxstep = fabs(smp.v - last);
			last = smp.v;
			if ((smp.segment & 1) && (smp.mode == 4 || smp.mode == 8))
				calm_aggr++;
			if (!smp.join)
				continue;
			njoin++;
			cnt[smp.segment][smp.from - 1][smp.mode - 1]++;
			/* How far the entry misses the exit, as a share of the tolerance. */
			if (fabs(smp.v_entry - smp.v_expected) / markov_join_tol(m, &o, smp.v_expected) >
			    worst_join)
				worst_join = fabs(smp.v_entry - smp.v_expected) /
				    markov_join_tol(m, &o, smp.v_expected);
		}
		markov_gen_get_stats(g, &st);
		markov_gen_free(g);
		if (pass == 0) {
			for (a = 0; a < MARKOV_MODES; a++) {
				double n = 0;

				for (b = 0; b < MARKOV_MODES; b++)
					n += cnt[0][a][b];
				if (n < 500)
					continue;
				rows++;
				for (b = 0; b < MARKOV_MODES; b++)
					if (fabs(cnt[0][a][b] / n - m->tpm[0][a][b]) > maxdiff)
						maxdiff = fabs(cnt[0][a][b] / n - m->tpm[0][a][b]);
			}
			printf("# pass 0: %zu joins, %zu scaled, %zu unplanned, %zu redrawn\n",
			    st.joins, st.scaled, st.unplanned, st.redrawn);
		}
	}
	ok(!fail, "two profiles of 400000 s");
	ok(rows >= 8, "at least 8 TPM rows with >= 500 transitions (%zu)", rows);
	near(maxdiff, 0, 0.02, "empirical transition frequencies match the city TPM "
	    "(max |diff| < 0.02 over rows with >= 500 transitions)");
	ok(njoin > 50000 && worst_join >= 0 && worst_join <= 1 + 1e-12,
	    "every join enters within the tolerance of the exit speed (worst %.3f of it)",
	    worst_join);
	ok(maxstep <= m->o.max_accel, "no step beyond the acceleration bound (largest %.3f "
	    "m/s^2, bound %g)", maxstep, m->o.max_accel);
	ok(calm_aggr == 0, "less-aggressive segments never use modes 4 or 8");
}

static void
test_save_load(const struct markov_model *m)
{
	struct markov_model *m2;
	struct ev_err err;
	size_t n1, n2;
	char *t1 = markov_format(m, &n1), *t2;
	enum { N = 5000 };
	static double v1[N], v2[N];
	static int a1[N], a2[N], b1[N], b2[N];
	struct markov_gen_opts o;

	m2 = markov_parse(t1, "model", &err);
	ok(m2 != NULL, "a saved model parses");
	if (m2 == NULL) {
		printf("# %s\n", err.msg);
		free(t1);
		return;
	}
	t2 = markov_format(m2, &n2);
	ok(n1 == n2 && memcmp(t1, t2, n1) == 0, "save, load, save: byte-identical (%zu bytes)", n1);
	markov_gen_opts_default(&o);
	profile(m, &o, 5, N, v1, a1, b1);
	profile(m2, &o, 5, N, v2, a2, b2);
	ok(memcmp(v1, v2, sizeof v1) == 0, "a loaded model generates the identical profile");
	t1[n1 / 2] = '\0';
	markov_model_free(m2);
	m2 = markov_parse(t1, "cut", &err);
	ok(m2 == NULL && strstr(err.msg, "cut:") != NULL, "a truncated model is refused: %s",
	    err.msg);
	markov_model_free(m2);
	free(t1);
	free(t2);
}

static void
test_traces(void)
{
	struct trace_opts o;
	struct trace_set ts = { 0 };
	struct trace_report rep = { 0 };
	struct ev_err err;
	double t[] = { 0, 1, 2, 3, 4, 5, 6, 7 }, v[] = { 0, 1, 2, 30, 4, 5, 6, 7 };
	double t2[] = { 0, 1, 3, 4, 20, 21, 22 }, v2[] = { 1, 2, 4, 4, 3, 3, 3 };
	double t3[] = { 0, 0.5, 1, 1.5, 2 }, v3[] = { 0, 1, 2, 3, 4 };
	double tb[] = { 0, 1, 1, 2 }, vb[] = { 0, 1, 1, 1 };
	double vn[] = { 0, 1, -2, 1 };
	size_t lines[] = { 2, 3, 5, 6 };

	trace_opts_default(&o);
	ok(trace_add_samples("spike", t, v, NULL, 8, &o, &ts, &rep, &err) == 0 &&
	    rep.spikes == 1 && ts.n == 1 && ts.p[0].v[3] == 3,
	    "a one-sample spike (2, 30, 4 m/s) is repaired to 3 m/s and reported");
	memset(&rep, 0, sizeof rep);
	ok(trace_add_samples("gaps", t2, v2, NULL, 7, &o, &ts, &rep, &err) == 0 &&
	    rep.gaps_filled == 1 && rep.gaps_split == 1 && ts.n == 3 && ts.p[1].n == 5 &&
	    ts.p[1].v[2] == 3, "a 2 s gap is interpolated (3 m/s), a 16 s gap splits the trace");
	memset(&rep, 0, sizeof rep);
	ok(trace_add_samples("half", t3, v3, NULL, 5, &o, &ts, &rep, &err) == 0 &&
	    rep.resampled && ts.n == 4 && ts.p[3].n == 3 && ts.p[3].v[1] == 2,
	    "2 Hz samples are resampled to 1 Hz");
	ok(trace_add_samples("bad", tb, vb, lines, 4, &o, &ts, &rep, &err) != 0 &&
	    strstr(err.msg, "bad:5:") != NULL && strstr(err.msg, "increasing time") != NULL,
	    "repeated time is refused naming line 5: %s", err.msg);
	ok(trace_add_samples("neg", t, vn, NULL, 4, &o, &ts, &rep, &err) != 0 &&
	    strstr(err.msg, "neg:4:") != NULL && strstr(err.msg, "negative speed") != NULL,
	    "a negative speed is refused naming its line: %s", err.msg);
	v[3] = 9;
	v[4] = 10;
	ok(trace_add_samples("jump", t, v, NULL, 8, &o, &ts, &rep, &err) != 0 &&
	    strstr(err.msg, "jump:5:") != NULL && strstr(err.msg, "markov.max_accel") != NULL,
	    "a lasting step of 7 m/s in 1 s is refused: %s", err.msg);
	trace_set_free(&ts);
}

int
main(void)
{
	struct markov_model *m;

	test_classify();
	test_synthetic_modes();
	test_traces();
	m = real_model();
	ok(m != NULL, "model from udds.csv and hwfet.csv");
	if (m != NULL) {
		test_tpm_rows(m);
		test_reproducible(m);
		test_fill(m);
		test_long_profile(m);
		test_save_load(m);
		markov_model_free(m);
	}
	return tap_done();
}
