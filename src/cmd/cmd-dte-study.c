/* dte study (whole, or one shard to a file) and dte merge of the shards (thesis Sec. 9.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "clock.h"
#include "cmd.h"
#include "dte-session.h"

/* The results of dte study shard=I/K out=FILE: which discharges the shard file holds. */
static const struct run_schema_row dte_shard_rows[] = {
	{ "discharges", "", "discharges in this shard" },
	{ "first", "", "the index of its first discharge in the study" },
	{ "shard", "", "I, this shard's index" },
	{ "shards", "", "K, the study's shards" },
	{ "seed", "", "the study's seed" },
	{ "model_vehicle_match", "", "1 model trained for these settings, 0 other, -1 unknown" },
	RUN_SCHEMA_END
};
const struct run_schema dte_shard_schema = { "dteshard", "one shard of a DTE study "
	"written to a file for dte merge (dte study shard=I/K out=FILE)", dte_shard_rows };

/* The table of a study's results (dte study and dte merge). */
static void
print_study(struct session *s, struct ev_run *run)
{
	static const char *const var[3] = { "temp", "idle", "speed" };
	static const char *const lab[3] = { "dT [km/degC]", "didle [km/%]",
	    "dv [km/(km/h)]" };
	int j, v;

	sess_out(s, "key-on error = estimate minus true range, km (positive: an overestimate)\n");
	sess_out(s, "%-9s %12s %12s %12s %12s %12s\n", "estimator", "key-on mean", "sd",
	    "|key-on|", "sd", "strand_share");
	for (j = 0; j < DTE_NEST; j++) {
		char n1[64], n2[64], n3[64], n4[64], n5[64];

		snprintf(n1, sizeof n1, "keyon_err_%s_km", dte_est_name[j]);
		snprintf(n2, sizeof n2, "keyon_err_sd_%s_km", dte_est_name[j]);
		snprintf(n3, sizeof n3, "keyon_abs_err_%s_km", dte_est_name[j]);
		snprintf(n4, sizeof n4, "keyon_abs_err_sd_%s_km", dte_est_name[j]);
		snprintf(n5, sizeof n5, "strand_share_%s", dte_est_name[j]);
		/* The share as the result strand_share_EST holds it (a fraction). */
		sess_out(s, "%-9s %12.2f %12.2f %12.2f %12.2f %12.3f\n", dte_est_name[j],
		    dte_result_or_nan(run, n1), dte_result_or_nan(run, n2), dte_result_or_nan(run, n3),
		    dte_result_or_nan(run, n4), dte_result_or_nan(run, n5));
	}
	{
		char pv[32], c1[64], c2[64], c3[64];

		sess_out(s, "regression better in %.1f %% of discharges; paired t-test on |key-on "
		    "error| p = %s\n", 100 * dte_result_or_nan(run, "regr_better_frac"),
		    dte_pval_str(pv, sizeof pv, dte_result_or_nan(run, "paired_t_p")));
		sess_out(s, "|key-on error| of the regression vs the blend: mean change %s\n",
		    dte_change_str(c1, sizeof c1, dte_result_or_nan(run, "reduction_mean_pct")));
		if (run_get(run, "reduction_median_pct"))
			sess_out(s, "  median change %s; change of the mean %s\n",
			    dte_change_str(c2, sizeof c2, dte_result_or_nan(run, "reduction_median_pct")),
			    dte_change_str(c3, sizeof c3, dte_result_or_nan(run, "reduction_of_means_pct")));
	}
	sess_out(s, "slope of key-on error   %10s %10s %12s\n", "blend", "regr", "p(differ)");
	for (v = 0; v < 3; v++) {
		char nb[64], nr[64], np[64];
		const struct ev_scalar *b, *r, *pp;

		snprintf(nb, sizeof nb, "slope_%s_blend", var[v]);
		snprintf(nr, sizeof nr, "slope_%s_regr", var[v]);
		snprintf(np, sizeof np, "slope_diff_p_%s", var[v]);
		b = run_get(run, nb);
		r = run_get(run, nr);
		pp = run_get(run, np);
		if (b && r && pp) {
			char pv[32];

			sess_out(s, "  %-21s %10.4g %10.4g %12s\n", lab[v], b->v, r->v,
			    dte_pval_str(pv, sizeof pv, pp->v));
		}
	}
	sess_out(s, "key-on coverage of the regression's 80 %% / 95 %% intervals: %.1f %% / %.1f %%\n",
	    100 * dte_result_or_nan(run, "coverage80"), 100 * dte_result_or_nan(run, "coverage95"));
}

/* Parses shard=I/K: 0 <= I < K <= n. */
static int
parse_shard(struct session *s, const char *text, unsigned long long n, uint64_t *i,
    uint64_t *k)
{
	const char *slash = strchr(text, '/');
	unsigned long long a, b;
	char *end;

	if (slash == NULL || slash == text || !(text[0] >= '0' && text[0] <= '9') ||
	    !(slash[1] >= '0' && slash[1] <= '9'))
		return sess_error(s, "shard=%s: expected I/K, e.g. shard=0/8 (I from 0 to K-1)",
		    text);
	a = strtoull(text, &end, 10);
	if (end != slash)
		return sess_error(s, "shard=%s: expected I/K, e.g. shard=0/8", text);
	b = strtoull(slash + 1, &end, 10);
	if (*end != '\0' || b < 1 || a >= b)
		return sess_error(s, "shard=%s: expected I/K with 0 <= I < K", text);
	if (b > n)
		return sess_error(s, "shard=%s: more shards (%llu) than discharges (%llu)", text,
		    b, n);
	*i = a;
	*k = b;
	return 0;
}

int
dte_study_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *t = args_opt(a, "temps"), *so = args_opt(a, "shard");
	const struct cmd_optval *oo = args_opt(a, "out");
	struct dte_state *st;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_source_kind sk;
	struct ev_run *run;
	unsigned long long n;
	const char *shard = so ? so->text : NULL, *out = oo ? oo->text : NULL;
	uint64_t seed, si = 0, sk_n = 0;
	double t0;

	if (args_u64(s, a->pos[0], "N (discharges)", &n) != 0)
		return -1;
	if (n < 2 || n > 100000000ULL)
		return sess_error(s, "N: expected 2 to 100000000 discharges, got %llu", n);
	if ((shard != NULL) != (out != NULL))
		return sess_error(s, "dte study: shard=I/K and out=FILE go together (the shard's "
		    "records are written to FILE for dte merge)");
	if (shard && (parse_shard(s, shard, n, &si, &sk_n) != 0 || out[0] == '\0'))
		return out[0] ? -1 : sess_error(s, "out=: expected a file name");
	dte_session_seed(s, args_opt(a, "seed"), &seed);
	t0 = ev_clock_s();
	if (dte_ensure_model(s) != 0 || dte_session_conf(s, &c, &o) != 0 ||
	    dte_open_source(s, &sk) != 0)
		return -1;
	if (t != NULL) {
		o.temp_lo = t->v;
		o.temp_hi = t->v2;
	}
	st = dte_state_get(s);
	if (shard) {
		struct dte_shard_hdr h;
		uint64_t first, count;
		char *settings;
		int rc;

		memset(&h, 0, sizeof h);
		h.n = n;
		h.seed = seed;
		h.k = sk_n;
		h.i = si;
		h.temp_lo = o.temp_lo;
		h.temp_hi = o.temp_hi;
		h.h_params = dte_session_params_hash(s, &o);
		h.h_model = dte_model_hash(EV_HASH_INIT, &st->model);
		h.h_source = dte_source_hash(s, &sk);
		h.settings = settings = dte_session_settings(s);
		h.model_vehicle = st->model.vehicle;
		h.model_settings = st->model.settings;
		dte_shard_range(n, sk_n, si, &first, &count);
		rc = dte_shard_run(out, &h, &c, &sk, &st->model, &o, NULL, &s->err);
		free(settings);
		if (rc != 0)
			return sess_fail_prefix(s, "dte study shard %llu/%llu",
			    (unsigned long long)si, (unsigned long long)sk_n);
		run = run_new("dteshard", sess_title(s));
		run_use_schema(run, &dte_shard_schema);
		run_set(run, "discharges", (double)count, "");
		run_set(run, "first", (double)first, "");
		run_set(run, "shard", (double)si, "");
		run_set(run, "shards", (double)sk_n, "");
		run_set(run, "seed", (double)seed, "");
		sess_out(s, "dte study shard %llu/%llu: discharges %llu..%llu (%llu of %llu, "
		    "seed %llu, %s source) written to %s\n", (unsigned long long)si,
		    (unsigned long long)sk_n, (unsigned long long)first,
		    (unsigned long long)(first + count - 1), (unsigned long long)count, n,
		    (unsigned long long)seed, sk.name, out);
		sess_info(s, "%.2f s on %d threads\n", ev_clock_s() - t0, dte_threads(o.threads));
		dte_model_vehicle_note(s, NULL, run);
		return sess_put_run(s, run, a->as);
	}
	run = run_new("dtestudy", sess_title(s));
	run_use_schema(run, &dte_study_schema);
	if (dte_study(&c, &sk, &st->model, &o, seed, (size_t)n, run, &s->err) != 0) {
		run_free(run);
		return sess_fail_prefix(s, "dte study");
	}
	run_set(run, "seed", (double)seed, "");
	run_set(run, "temp_lo_degC", o.temp_lo, "degC");
	run_set(run, "temp_hi_degC", o.temp_hi, "degC");
	sess_out(s, "dte study: %llu discharges at %g..%g degC (seed %llu, %s source)\n", n,
	    o.temp_lo, o.temp_hi, (unsigned long long)seed, sk.name);
	print_study(s, run);
	if (n > o.series_cap)
		sess_info(s, "per-discharge series kept for the first %zu discharges "
		    "(dte.series_cap)\n", o.series_cap);
	sess_info(s, "%.2f s on %d threads\n", ev_clock_s() - t0, dte_threads(o.threads));
	dte_model_vehicle_note(s, NULL, run);
	return sess_put_run(s, run, a->as);
}

/* dte merge FILE ... [as NAME]: shard files (patterns expanded by args) into one study. */
int
dte_merge_run(struct session *s, const struct args *a)
{
	struct dte_shard_hdr h;
	struct ev_run *run;
	const char *as = a->as;
	char **files = NULL;
	size_t nf = 0, cap = 0, cap_series = (size_t)par(&s->par, P_DTE_SERIES_CAP);
	int i, rc = -1;

	/* Patterns were expanded by the argument layer (args_expand_files). */
	for (i = 0; i < a->npos; i++) {
		files = xgrow(files, &cap, nf + 1, sizeof *files);
		files[nf++] = xstrdup(a->pos[i]);
	}
	if (nf > 1000000) {
		sess_error(s, "dte merge: too many files (%zu)", nf);
		goto out;
	}
	run = run_new("dtestudy", sess_title(s));
	run_use_schema(run, &dte_study_schema);
	if (dte_merge(files, (int)nf, cap_series, &h, run, &s->err) != 0) {
		run_free(run);
		sess_fail_prefix(s, "dte merge");
		goto out;
	}
	run_set(run, "seed", (double)h.seed, "");
	run_set(run, "temp_lo_degC", h.temp_lo, "degC");
	run_set(run, "temp_hi_degC", h.temp_hi, "degC");
	sess_out(s, "dte merge: %llu discharges at %g..%g degC (seed %llu) from %llu shards\n",
	    (unsigned long long)h.n, h.temp_lo, h.temp_hi, (unsigned long long)h.seed,
	    (unsigned long long)h.k);
	print_study(s, run);
	if (h.n > cap_series)
		sess_info(s, "per-discharge series kept for the first %zu discharges "
		    "(dte.series_cap)\n", cap_series);
	dte_record_vehicle_note(s, "the shards' DTE model", h.model_record == 0 ?
	    "the shards' DTE model: trained vehicle unknown (the shard files carry no "
	    "vehicle record of their model: a model without one, or files of an older "
	    "evbench)" : "the shards' DTE model: trained vehicle unknown (the shard files "
	    "carry different vehicle records of their model)", h.model_vehicle,
	    h.model_settings, run);
	dte_shard_hdr_free(&h);
	rc = sess_put_run(s, run, as);
out:
	while (nf > 0)
		free(files[--nf]);
	free(files);
	return rc;
}

