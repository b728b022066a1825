/* markov: build, show, save, load the Markov speed-profile model; thesis TPM; compare. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "markov-session.h"
#include "result-schemas.h"
#include "trace.h"

static const char *const seg_name[MARKOV_SEGMENTS] = {
	"city", "city, less aggressive", "highway", "highway, less aggressive",
};

static const char *
mode_kind(int mode)
{
	return mode <= 4 ? "decel" : mode == 5 ? "cruise" : mode <= 9 ? "accel" : "idle";
}

static void
print_matrix(struct session *s, const double (*p)[MARKOV_MODES], const int *observed)
{
	int i, j;

	sess_out(s, "  from\\to");
	for (j = 0; j < MARKOV_MODES; j++)
		sess_out(s, " %6d", j + 1);
	sess_out(s, "\n");
	for (i = 0; i < MARKOV_MODES; i++) {
		sess_out(s, "  %7d", i + 1);
		for (j = 0; j < MARKOV_MODES; j++)
			sess_out(s, " %6.3f", p[i][j]);
		sess_out(s, "%s\n", observed && !observed[i] ? "  (no transitions observed: "
		    "the class's mode frequencies)" : "");
	}
}

static const struct run_schema_row tpm_rows[] = {
	{ "matrices", "", "how many transition matrices the run holds (series from, to, p)" },
	RUN_SCHEMA_END
};
const struct run_schema tpm_schema = { "tpm", "the Markov model's transition "
	"matrices (markov tpm)", tpm_rows };

static const struct run_schema_row compare_rows[] = {
	{ "idle_frac_*", "", "share of samples idle, in the source traces or generated" },
	{ "microtrip_km_*", "km", "mean micro-trip length, source or generated" },
	{ "microtrip_s_*", "s", "mean micro-trip duration, source or generated" },
	{ "tpm_rows_compared", "", "transition-matrix rows with transitions to compare" },
	{ "tpm_maxdiff", "", "largest |generated frequency - p| over those rows" },
	RUN_SCHEMA_END
};
const struct run_schema compare_schema = { "compare", "a generated profile against "
	"the model's source traces (markov compare)", compare_rows };

/* A run of kind "tpm": long format (from, to, p, matrix), 100 rows per matrix. */
static int
store_tpm(struct session *s, const double (*p)[MARKOV_MODES][MARKOV_MODES], int nmat,
    const char *title, const char *as)
{
	struct ev_run *r = run_new("tpm", title);
	struct ev_series *sf = run_series(r, "from", "mode"), *st = run_series(r, "to", "mode");
	struct ev_series *sp = run_series(r, "p", ""), *sm = run_series(r, "matrix", "");
	int k, i, j;

	run_use_schema(r, &tpm_schema);
	for (k = 0; k < nmat; k++)
		for (i = 0; i < MARKOV_MODES; i++)
			for (j = 0; j < MARKOV_MODES; j++) {
				series_push(sf, i + 1);
				series_push(st, j + 1);
				series_push(sp, p[k][i][j]);
				series_push(sm, k);
			}
	run_set(r, "matrices", nmat, "");
	return sess_put_run(s, r, as);
}

static int
show_model(struct session *s, const char *as)
{
	struct markov_state *ms = markov_state_get(s);
	const struct markov_model *m;
	double ntr[2] = { 0, 0 };
	int k, c, i, j;

	if ((m = markov_session_model(s, &s->err)) == NULL)
		return sess_fail(s);
	for (c = 0; c < 2; c++)
		for (i = 0; i < MARKOV_MODES; i++)
			for (j = 0; j < MARKOV_MODES; j++)
				ntr[c] += m->count[c][i][j];
	sess_out(s, "markov model from %s: %zu pieces, %.0f s; %zu snippets (%zu shorter than "
	    "%d points dropped); %.0f city and %.0f highway transitions\n",
	    ms->source ? ms->source : "?", m->ntraces, m->src.samples, m->nsn, m->dropped,
	    m->o.min_snippet, ntr[0], ntr[1]);
	sess_out(s, "  mode kind   snippets  mean_v_kmh  mean_a_mps2  mean_s  city hwy\n");
	for (k = 0; k < MARKOV_MODES; k++) {
		double dur = 0, cv = 0, ca = 0;
		size_t n = m->nby[k], city = 0, q;

		for (q = 0; q < n; q++) {
			const struct markov_snippet *sn = &m->sn[m->by_mode[k][q]];

			dur += sn->core;
			cv += sn->mean_v;
			ca += sn->mean_a;
			city += sn->cls == 0;
		}
		sess_out(s, "  %4d %-7s %8zu  %10.2f  %11.3f  %6.1f  %4zu %3zu\n", k + 1,
		    mode_kind(k + 1), n, n ? cv / (double)n * 3.6 : 0, n ? ca / (double)n : 0,
		    n ? dur / (double)n : 0, city, n - city);
	}
	for (k = 0; k < MARKOV_SEGMENTS; k++) {
		sess_out(s, "TPM %d (%s)\n", k, seg_name[k]);
		print_matrix(s, m->tpm[k], m->observed[k]);
	}
	return store_tpm(s, m->tpm, MARKOV_SEGMENTS, "markov TPMs", as);
}

static int
cmd_thesis(struct session *s, const char *as)
{
	double p[1][MARKOV_MODES][MARKOV_MODES];
	int i;

	memcpy(p[0], markov_thesis_tpm, sizeof p[0]);
	sess_out(s, "thesis Figure 6.7, an example TPM (rows as printed, rounded to 3 decimals)\n");
	print_matrix(s, markov_thesis_tpm, NULL);
	sess_out(s, "  row sums:");
	for (i = 0; i < MARKOV_MODES; i++) {
		double sum = 0;
		int j;

		for (j = 0; j < MARKOV_MODES; j++)
			sum += markov_thesis_tpm[i][j];
		sess_out(s, " %.3f", sum);
	}
	sess_out(s, "\n");
	return store_tpm(s, (const double (*)[MARKOV_MODES][MARKOV_MODES])p, 1,
	    "thesis Figure 6.7 TPM", as);
}

static double
mean_or_zero(double a, double b)
{
	return b > 0 ? a / b : 0;
}

static int
cmd_compare(struct session *s, const char *as)
{
	struct markov_state *ms = markov_state_get(s);
	const struct markov_model *m = ms->model;
	struct markov_stats g = { 0 };
	struct ev_run *r;
	struct ev_series *vb, *vs, *vg, *ab, *as_, *ag;
	double maxdiff = 0, rows = 0;
	int k, i, j;

	if (m == NULL || ms->n == 0)
		return sess_error(s, "no generated profile to compare (try generate 50 km)");
	markov_stats_add(&g, ms->v, ms->n, m->o.idle_speed);
	r = run_new("compare", "generated profile vs source traces");
	run_use_schema(r, &compare_schema);
	vb = run_series(r, "v_bin", "km/h");
	vs = run_series(r, "frac_source", "");
	vg = run_series(r, "frac_generated", "");
	ab = run_series(r, "a_bin", "m/s^2");
	as_ = run_series(r, "afrac_source", "");
	ag = run_series(r, "afrac_generated", "");
	sess_out(s, "speed distribution (share of samples)\n  %-10s %8s %9s\n", "km/h",
	    "source", "generated");
	for (k = 0; k < MARKOV_VBINS; k++) {
		double fs = mean_or_zero(m->src.vhist[k], m->src.samples);
		double fg = mean_or_zero(g.vhist[k], g.samples);

		series_push(vb, (k + 0.5) * MARKOV_VBIN_KMH);
		series_push(vs, fs);
		series_push(vg, fg);
		if (fs > 0 || fg > 0)
			sess_out(s, "  %3.0f-%-6.0f %8.4f %9.4f\n", k * MARKOV_VBIN_KMH,
			    (k + 1) * MARKOV_VBIN_KMH, fs, fg);
	}
	sess_out(s, "acceleration distribution (share of steps)\n  %-12s %8s %9s\n", "m/s^2",
	    "source", "generated");
	for (k = 0; k < MARKOV_ABINS; k++) {
		double fs = mean_or_zero(m->src.ahist[k], m->src.samples - (double)m->ntraces);
		double fg = mean_or_zero(g.ahist[k], g.samples - 1);

		series_push(ab, MARKOV_AMIN + (k + 0.5) * MARKOV_ABIN);
		series_push(as_, fs);
		series_push(ag, fg);
		if (fs >= 0.0005 || fg >= 0.0005)
			sess_out(s, "  %5.2f..%-5.2f %8.4f %9.4f\n", MARKOV_AMIN + k * MARKOV_ABIN,
			    MARKOV_AMIN + (k + 1) * MARKOV_ABIN, fs, fg);
	}
	sess_out(s, "%-28s %10s %10s\n", "", "source", "generated");
	sess_out(s, "%-28s %10.4f %10.4f\n", "idle share", m->src.idle / m->src.samples,
	    g.idle / g.samples);
	sess_out(s, "%-28s %10.3f %10.3f\n", "mean micro-trip length km",
	    mean_or_zero(m->src.microtrip_m, m->src.microtrips) / 1000,
	    mean_or_zero(g.microtrip_m, g.microtrips) / 1000);
	sess_out(s, "%-28s %10.1f %10.1f\n", "mean micro-trip duration s",
	    mean_or_zero(m->src.microtrip_s, m->src.microtrips),
	    mean_or_zero(g.microtrip_s, g.microtrips));
	sess_out(s, "%-28s %10.0f %10.0f\n", "complete micro-trips", m->src.microtrips,
	    g.microtrips);
	/* Empirical transition frequencies of the profile against the TPM in use. */
	sess_out(s, "transitions vs TPM (rows, by the mode they leave, with >= 100 "
	    "transitions)\n");
	for (k = 0; k < MARKOV_SEGMENTS; k++)
		for (i = 0; i < MARKOV_MODES; i++) {
			double n = 0, d = 0;

			for (j = 0; j < MARKOV_MODES; j++)
				n += ms->trans[k][i][j];
			if (n < 100)
				continue;
			for (j = 0; j < MARKOV_MODES; j++)
				if (fabs(ms->trans[k][i][j] / n - m->tpm[k][i][j]) > d)
					d = fabs(ms->trans[k][i][j] / n - m->tpm[k][i][j]);
			rows++;
			/* TPMs by segment from 0, rows by mode from 1: as markov show names them. */
			sess_out(s, "  TPM %d (%s), from mode %2d: %6.0f transitions, max |freq - p| "
			    "%.4f\n", k, seg_name[k], i + 1, n, d);
			if (d > maxdiff)
				maxdiff = d;
		}
	if (rows == 0)	/* not an empty section that reads as "nothing differs" */
		sess_out(s, "  none: no row has 100 transitions in this profile; compare a longer "
		    "one (generate 300 km)\n");
	run_set(r, "idle_frac_source", m->src.idle / m->src.samples, "");
	run_set(r, "idle_frac_generated", g.idle / g.samples, "");
	run_set(r, "microtrip_km_source", mean_or_zero(m->src.microtrip_m,
	    m->src.microtrips) / 1000, "km");
	run_set(r, "microtrip_km_generated", mean_or_zero(g.microtrip_m, g.microtrips) / 1000,
	    "km");
	run_set(r, "microtrip_s_source", mean_or_zero(m->src.microtrip_s, m->src.microtrips),
	    "s");
	run_set(r, "microtrip_s_generated", mean_or_zero(g.microtrip_s, g.microtrips), "s");
	run_set(r, "tpm_rows_compared", rows, "");
	run_set(r, "tpm_maxdiff", maxdiff, "");
	return sess_put_run(s, r, as);
}

static int
markov_build_run(struct session *s, const struct args *a)
{
	struct markov_state *ms = markov_state_get(s);

	if (markov_session_build(s, a->pos, a->npos, &s->err) != 0)
		return sess_fail(s);
	sess_info(s, "markov: built from %s: %zu snippets\n", ms->source, ms->model->nsn);
	return store_tpm(s, ms->model->tpm, MARKOV_SEGMENTS, "markov TPMs", a->as);
}

static int
markov_show_run(struct session *s, const struct args *a)
{
	return show_model(s, a->as);
}

static int
markov_thesis_run(struct session *s, const struct args *a)
{
	return cmd_thesis(s, a->as);
}

static int
markov_compare_run(struct session *s, const struct args *a)
{
	return cmd_compare(s, a->as);
}

static int
markov_save_run(struct session *s, const struct args *a)
{
	const struct markov_model *m = markov_session_model(s, &s->err);

	if (m == NULL || markov_save(m, a->pos[0], &s->err) != 0)
		return sess_fail(s);
	sess_info(s, "saved %s\n", a->pos[0]);
	return 0;
}

static int
markov_load_run(struct session *s, const struct args *a)
{
	struct markov_state *ms = markov_state_get(s);
	struct markov_model *m = markov_load(a->pos[0], &s->err);

	if (m == NULL)
		return sess_fail(s);
	markov_model_free(ms->model);
	ms->model = m;
	free(ms->source);
	ms->source = xstrdup(a->pos[0]);
	sess_info(s, "markov: loaded %s: %zu snippets\n", a->pos[0], m->nsn);
	return 0;
}

static int
markov_write_run(struct session *s, const struct args *a)
{
	struct markov_state *ms = markov_state_get(s);

	if (ms->n == 0)
		return sess_error(s, "no generated profile to write (try generate 50 km)");
	if (trace_write_csv(a->pos[0], ms->v, ms->n, &s->err) != 0)
		return sess_fail(s);
	sess_info(s, "wrote %s (%zu s)\n", a->pos[0], ms->n);
	return 0;
}

/* The sub-commands of markov; `markov` alone is `markov show`. */
static const struct cmd_entry markov_sub[] = {
	{ .name = "build", .usage = "[FILE ...]", .minargs = 0, .maxargs = -1,
	  .flags = CMD_AS, .complete = { "@file" }, .run = markov_build_run,
	  .summary = "build the model from speed traces (Sec. 6.2)",
	  .help = "Reads speed traces (CSV time_s,speed_mps; speed_kmh and speed_mph\n"
	    "headers, or markov.speed_unit, give other units; a FILE may also be a log\n"
	    "loaded by log load, or a logger's file a log format reads), validates them (increasing\n"
	    "time, no negative speed, steps within markov.max_accel; single-sample spikes\n"
	    "are repaired, gaps up to markov.max_gap interpolated, longer ones split, all\n"
	    "reported), resamples to 1 Hz, cuts snippets by the fractional speed change of\n"
	    "Table 6.1 (idle below markov.idle_speed), drops those under markov.min_snippet\n"
	    "points, clusters acceleration and deceleration snippets into 4 modes each\n"
	    "(k-means++ on standardised mean speed and acceleration, markov.restarts\n"
	    "restarts, seeded from the session seed) and counts the city and highway TPMs\n"
	    "(eqs. 6.2-6.3; micro-trips reaching markov.highway_speed are highway) and their\n"
	    "less-aggressive variants (columns 4 and 8 zeroed, rows renormalised). Without\n"
	    "files it uses every cycles/*.csv of the data folder. Modes: 1-4 deceleration\n"
	    "by growing mean deceleration, 5 cruise, 6 < 7 < 9 < 8 acceleration by mean\n"
	    "acceleration, 10 idle. Like show, stores a run \"tpm\" (series from, to, p,\n"
	    "matrix)." },
	{ .name = "show", .minargs = 0, .maxargs = 0, .flags = CMD_AS,
	  .run = markov_show_run,
	  .summary = "print the modes and the four TPMs",
	  .help = "The modes and the four TPMs (0 city, 1 city less aggressive, 2 highway,\n"
	    "3 highway less aggressive); stores a run \"tpm\" (series from, to, p,\n"
	    "matrix)." },
	{ .name = "save", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = markov_save_run,
	  .summary = "write the model as text with hexadecimal floats (exact round trip)" },
	{ .name = "load", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = markov_load_run,
	  .summary = "read a model written by markov save" },
	{ .name = "thesis", .minargs = 0, .maxargs = 0, .flags = CMD_AS,
	  .run = markov_thesis_run,
	  .summary = "print the example TPM of thesis Figure 6.7" },
	{ .name = "compare", .minargs = 0, .maxargs = 0, .flags = CMD_AS,
	  .run = markov_compare_run,
	  .summary = "the last generated profile against the source traces",
	  .help = "Speed and acceleration distributions, idle share, micro-trips and\n"
	    "transition frequencies against the TPM, each row named by its TPM (0-3, as\n"
	    "markov show) and the mode it leaves (from 1, as markov show)." },
	{ .name = "write", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = markov_write_run,
	  .summary = "save the last generated profile as a time_s,speed_mps drive cycle" },
	CMD_SUB_END
};

const struct cmd_entry cmd_markov_entry = {
	.name = "markov",
	.summary = "build, inspect, save or load the Markov speed-profile model (thesis Sec. 6.2)",
	.help = "The model generate draws speed profiles from. markov alone is markov show.",
	.sub = markov_sub, .defsub = "show",
};
