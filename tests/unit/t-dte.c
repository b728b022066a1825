/* Unit tests of dte.c: eq. 7.15, exact estimators, the Fig. 7.3 blend, energy, threads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dte.h"
#include "fileio.h"
#include "preset.h"
#include "tap.h"
#include "xalloc.h"

/* Applies the "set NAME VALUE [UNIT]" lines of a vehicle preset. */
/* A trace of constant-power pieces every 100 m at 10 m/s (synthetic, for Fig. 7.3). */
static void
fig73_trace(struct dte_trace *tr, double e0, double p1, double p2, double xs)
{
	size_t k = 0, cap = 4096;
	double eb = e0;

	memset(tr, 0, sizeof *tr);
	tr->t = xmalloc(cap * sizeof(double));
	tr->x = xmalloc(cap * sizeof(double));
	tr->eb = xmalloc(cap * sizeof(double));
	tr->idle = xcalloc(cap, sizeof(double));
	tr->tint = xmalloc(cap * sizeof(double));
	tr->cap = cap;
	tr->e0 = e0;
	tr->temp = 20;
	for (;;) {
		double x = k * 100.0;

		tr->t[k] = x / 10;
		tr->x[k] = x;
		tr->eb[k] = eb;
		tr->tint[k] = 20 * tr->t[k];
		if (eb <= 0)
			break;
		{
			double p = x < xs ? p1 : p2, de = p * 100;	/* J per 100 m */

			if (de >= eb) {	/* last partial step */
				double f = eb / de;

				k++;
				tr->x[k] = x + 100 * f;
				tr->t[k] = tr->x[k] / 10;
				tr->eb[k] = 0;
				tr->tint[k] = 20 * tr->t[k];
				break;
			}
			eb -= de;
		}
		k++;
	}
	tr->n = k + 1;
}

static void
flat_hist(struct dte_hist *h, double len, double p)
{
	int i, n = (int)(len / 250) + 1;

	h->n = n;
	h->dx = 250;
	h->e = xmalloc(sizeof(double) * n);
	h->t = xmalloc(sizeof(double) * n);
	h->idle = xcalloc(n, sizeof(double));
	h->tint = xmalloc(sizeof(double) * n);
	for (i = 0; i < n; i++) {
		h->e[i] = p * 250 * i;
		h->t[i] = 25.0 * i;
		h->tint[i] = 20 * h->t[i];
	}
}

static void
unit_model(struct dte_model *m, double window)
{
	int i;

	memset(m, 0, sizeof *m);
	m->trained = 1;
	m->window = window;
	m->t_ref = 20;
	m->fit.p = 4;
	m->fit.n = 1000;
	m->fit.df = 996;
	m->fit.beta[0] = 1;
	for (i = 0; i < 4; i++)
		m->fit.r[i][i] = 1;
	m->fit.rmse = 0.01;
	m->t80 = 1.28;
	m->t95 = 1.96;
}

static int
same_runs(const struct ev_run *a, const struct ev_run *b)
{
	size_t i;

	if (a->nsc != b->nsc)
		return 0;
	for (i = 0; i < a->nsc; i++)
		if (strcmp(a->sc[i].name, b->sc[i].name) != 0 ||
		    memcmp(&a->sc[i].v, &b->sc[i].v, sizeof(double)) != 0)
			return 0;
	return 1;
}

/* A pulsing source: off s at rest, then 20 s of 1.5 m/s^2 and 20 s of -1.5 m/s^2. */
struct pulse {
	long k, off;
};

static int
pulse_next(void *ctx, double *v, int *mode, int *seg, struct ev_err *err)
{
	struct pulse *q = ctx;
	long u = q->k++ - q->off, ph = u % 40;

	(void)err;
	*v = u < 0 ? 0 : 1.5 * (double)(ph <= 20 ? ph : 40 - ph);
	*mode = 5;
	*seg = 0;
	return 0;
}

/*
 * The discharge loop as it was before the fast kernel: step by step, the last
 * partial second emptying the battery. Returns the points; *t, *x at the end.
 */
static size_t
exact_discharge(const struct dte_conf *c, long off, double temp, double *t, double *x)
{
	struct pulse q = { 0, off };
	struct ev_energy en;
	double v0, v1, eb = ev_pack_energy(&c->veh, c->veh.soc_min, 1), aux;
	int mode, seg;
	size_t k;

	aux = dte_aux_power(c, temp);
	ev_energy_start(&en, 1);
	*t = *x = 0;
	pulse_next(&q, &v0, &mode, &seg, NULL);
	for (k = 1;; k++) {
		struct ev_bstep st;
		double dx, de, f = 1;

		pulse_next(&q, &v1, &mode, &seg, NULL);
		dx = ev_backward_interval(&c->veh, v0, v1, 1, 0, en.soc, aux, &st);
		de = st.p_bn;
		if (de > 0 && de >= eb)
			f = eb / de;
		ev_energy_add(&en, &c->veh, &st, f, dx * f);
		*t += f;
		*x += dx * f;
		eb = f < 1 || de >= eb ? 0 : eb - de;
		v0 = v1;
		if (eb <= 0)
			return k + 1;
	}
}

/* The vehicle record: saved, loaded back, not in the hash; an edited one refused. */
static void
test_vehicle_record(struct dte_model *m, const char *path)
{
	struct dte_model m2;
	struct ev_err err;
	uint64_t h0 = dte_model_hash(EV_HASH_INIT, m);
	char *text;
	size_t len;
	FILE *f;

	dte_model_set_vehicle(m, "sedan\nx", "mass 1800 kg\ngravity 9.81 m/s^2\n");
	ok(dte_model_hash(EV_HASH_INIT, m) == h0, "the vehicle record is not in the model hash");
	ok(dte_model_save(m, path, &err) == 0, "save with a vehicle record");
	memset(&m2, 0, sizeof m2);
	ok(dte_model_load(&m2, path, &err) == 0, "load it: %s", err.msg);
	ok(m2.vehicle && strcmp(m2.vehicle, "sedan\\x0ax") == 0,
	    "the name comes back, its newline escaped (%s)", m2.vehicle ? m2.vehicle : "NULL");
	ok(m2.settings && strcmp(m2.settings, m->settings) == 0, "the settings come back exactly");
	ok(dte_model_hash(EV_HASH_INIT, &m2) == h0, "and the loaded model hashes the same");
	/* Edited by hand: 1800 -> 1900. Refused, and m2 keeps what it had. */
	text = ev_read_file(path, &len, 1u << 26, &err);
	ok(text && strstr(text, "param mass 1800 kg\n"), "the file has the param line");
	if (text && strstr(text, "param mass 1800 kg\n"))
		strstr(text, "param mass 1800 kg\n")[12] = '9';
	f = fopen(path, "w");
	fputs(text ? text : "", f);
	fclose(f);
	free(text);
	ok(dte_model_load(&m2, path, &err) != 0 && strstr(err.msg, "does not match its "
	    "vehicle_hash"), "an edited setting is refused: %s", err.msg);
	ok(m2.settings && strstr(m2.settings, "mass 1800 kg") && m2.trained,
	    "a refused load keeps the model that was there");
	dte_model_free(&m2);
	dte_model_set_vehicle(m, NULL, NULL);
}

/* Rewrites path without its lines starting with key (a file from before they existed). */
static void
drop_lines(const char *path, const char *key)
{
	struct ev_err err;
	size_t len, k = strlen(key);
	char *text = ev_read_file(path, &len, 1u << 26, &err), *p, *e;
	FILE *f = fopen(path, "w");

	for (p = text; p && *p; p = e) {
		e = p + strcspn(p, "\n");
		e += *e == '\n';
		if (strncmp(p, key, k) != 0)
			fwrite(p, 1, (size_t)(e - p), f);
	}
	fclose(f);
	free(text);
}

/* The training source: saved, loaded back, not in the hash; old files still load. */
static void
test_origin(struct dte_model *m, const char *path)
{
	struct dte_model m2;
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	uint64_t h0 = dte_model_hash(EV_HASH_INIT, m);
	char *text;
	size_t len;

	ok(m->origin == DTE_ORIGIN_SIMULATED, "dte_train marks its model simulated");
	memset(&m2, 0, sizeof m2);
	ok(dte_model_save(m, path, &err) == 0 && dte_model_load(&m2, path, &err) == 0 &&
	    m2.origin == DTE_ORIGIN_SIMULATED, "origin simulated round-trips");
	dte_model_set_logs(m, "TripA01,tum/Trip A04.csv,TripA17", "TripA32");
	ok(dte_model_hash(EV_HASH_INIT, m) == h0, "the source is not in the model hash");
	ok(dte_model_save(m, path, &err) == 0, "save a log-trained model");
	text = ev_read_file(path, &len, 1u << 26, &err);
	ok(text && strstr(text, "\norigin logs\ntrain_log TripA01\ntrain_log tum/Trip A04.csv\n"
	    "train_log TripA17\nhistory_log TripA32\n"), "the file names every trip, one a line");
	free(text);
	ok(dte_model_load(&m2, path, &err) == 0, "load it: %s", err.msg);
	ok(m2.origin == DTE_ORIGIN_LOGS && m2.train_logs && m2.history_logs &&
	    strcmp(m2.train_logs, "TripA01\ntum/Trip A04.csv\nTripA17\n") == 0 &&
	    strcmp(m2.history_logs, "TripA32\n") == 0, "the trips come back exactly");
	ok(dte_origin_count(m2.train_logs) == 3 && dte_origin_count(m2.history_logs) == 1,
	    "3 training trips, 1 of history");
	dte_origin_text(&m2, &b);
	is_str(b.s, "3 logged trips (TripA01, tum/Trip A04.csv, TripA17), history from 1 "
	    "(TripA32)", "the source in words");
	sb_free(&b);
	ok(dte_model_hash(EV_HASH_INIT, &m2) == h0, "the loaded model hashes the same");
	drop_lines(path, "history_log");
	ok(dte_model_load(&m2, path, &err) != 0 && strstr(err.msg, "\"origin logs\" without "
	    "its train_log and history_log lines"), "a cut list refused: %s", err.msg);
	drop_lines(path, "origin");
	drop_lines(path, "train_log");
	ok(dte_model_load(&m2, path, &err) == 0 && m2.origin == DTE_ORIGIN_UNKNOWN &&
	    m2.train_logs == NULL, "a file from before the record loads, source unknown");
	dte_origin_text(&m2, &b);
	is_str(b.s, "not recorded (a model file from before the record)", "and says so");
	sb_free(&b);
	dte_model_free(&m2);
}

int
main(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	struct ev_params p;
	struct ev_err err;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_model m, m2;
	struct dte_trace tr;
	struct dte_rec rec;
	struct dte_cyclemix mix;
	struct dte_source_kind sk, ck;
	struct ev_run *run, *r1, *r2;
	char *path;
	double e0, v20 = 20, xf, e50 = 0, emax = 0, xmax = 0, p_f;
	int j, ok_mono = 1;
	size_t k;

	/* Eq. 7.15 and the numbers of Sec. 7.1. */
	near(100 * dte_err_frac(-0.3), 42.857142857142857, 1e-9, "p_f 30 %% low: DTE +42.857 %%");
	near(100 * dte_err_frac(0.3), -23.076923076923077, 1e-9, "p_f 30 %% high: DTE -23.077 %%");
	near(dte_err_frac(0), 0, 0, "no p_f error, no DTE error");

	/* Constant consumption: constant speed, no pack resistance, same temperature. */
	params_init(&p);
	ok(params_set_si(&p, P_R_CELL, 0, &err) == 0, "r_cell 0");
	ok(params_set_si(&p, P_AUX_POWER, 300, &err) == 0, "aux 300 W");
	ok(dte_conf_init(&c, &p, &err) == 0, "conf of the default vehicle");
	dte_opts_init(&o, &p);
	o.threads = 1;
	ck.open = dte_const_open;
	ck.cfg = &v20;
	ck.name = "constant";
	unit_model(&m, o.window);
	ok(dte_make_history(&c, &ck, &o, 1, &m.hist, &err) == 0, "history at 72 km/h");
	memset(&tr, 0, sizeof tr);
	{
		double t20 = 20;

		ok(dte_actual(&c, &ck, &m, &o, 5, 0, &t20, &tr, &rec, NULL, &err) == 0,
		    "actual constant discharge");
	}
	for (j = 0; j < DTE_NEST; j++) {
		near(rec.keyon[j], 0, 1e-3, "constant consumption: %s key-on error 0",
		    dte_est_name[j]);
		ok(rec.n_over[j][0] + rec.n_over[j][1] + rec.n_over[j][2] == 0 ||
		    fabs(rec.over[j][0] + rec.over[j][1] + rec.over[j][2]) < 1e-3 *
		    (rec.n_over[j][0] + rec.n_over[j][1] + rec.n_over[j][2]),
		    "constant consumption: %s exact along the discharge", dte_est_name[j]);
	}
	ok(rec.in80 && rec.in95, "truth inside the intervals");
	dte_model_free(&m);

	dte_trace_free(&tr);
	/* Fig. 7.3: 210 Wh/km for the long and short past, +30 % from 50 km. */
	unit_model(&m, 300e3);
	flat_hist(&m.hist, 300e3, 210 * 3.6);
	o.short_window = 25e3;
	o.eval_dx = 100;
	e0 = 24e3 * 3600;
	fig73_trace(&tr, e0, 210 * 3.6, 1.3 * 210 * 3.6, 50e3);
	xf = tr.x[tr.n - 1];
	near(xf, 50e3 + (e0 - 50e3 * 210 * 3.6) / (1.3 * 210 * 3.6), 1e-6, "synthetic range");
	run = run_new("dte", "fig73");
	ok(dte_evaluate(&m, &o, &tr, NULL, &rec, run, &err) == 0, "evaluate Fig. 7.3");
	{
		struct ev_series *x = run_series_find(run, "x");
		struct ev_series *eb = run_series_find(run, "err_blend");
		struct ev_series *tru = run_series_find(run, "dte_true");
		double prev = INFINITY;

		for (k = 0; k < x->n; k++) {
			double fr = eb->v[k] / tru->v[k];

			if (fabs(x->v[k] - 50) < 1e-9)
				e50 = fr;
			if (fr > emax) {
				emax = fr;
				xmax = x->v[k];
			}
			if (x->v[k] > 50 && fr > prev + 1e-12)
				ok_mono = 0;
			if (x->v[k] > 50)
				prev = fr;
		}
		/* At 50 km p_blend = 210 and p_f = 273 Wh/km: eq. 7.15 gives 30 %. */
		near(100 * e50, 30, 1e-6, "blend error 30 %% of DTE at 50 km (eq. 7.15)");
		near(xmax, 50, 1e-9, "the blended error peaks where the load changes");
		ok(ok_mono, "after 50 km the blended error falls towards 0");
		near(100 * eb->v[x->n - 1] / tru->v[x->n - 1], 0, 2, "near empty the error is small");
		/* Key-on: p_blend = p_long = 210; p_f = E0 / x_f. */
		p_f = e0 / xf;
		near(rec.keyon[DTE_BLEND] / xf, dte_err_frac(210 * 3.6 / p_f - 1), 1e-9,
		    "key-on fraction by eq. 7.15 (%.1f %%)", 100 * rec.keyon[DTE_BLEND] / xf);
		ok(rec.keyon[DTE_BLEND] > 0 && rec.n_under[DTE_BLEND][0] == 0,
		    "the blend overestimates throughout the start");
	}
	run_free(run);
	dte_trace_free(&tr);
	dte_model_free(&m);
	params_free(&p);

	/* The sedan on the cycle mix: energy closes, training, threads, save/load. */
	params_init(&p);
	path = xasprintf("%s/data/vehicles/sedan-ev.evb", src);
	ok(params_load_preset(&p, path, &err) == 0, "sedan-ev preset loads");
	free(path);
	ok(dte_conf_init(&c, &p, &err) == 0, "sedan conf");
	near(dte_aux_power(&c, 0), 300 + 108 * 20, 1e-9, "aux at 0 degC = 2.46 kW");
	near(dte_aux_power(&c, 40), dte_aux_power(&c, 0), 1e-9, "heating = cooling per degree");
	{
		/* aux.shape two-slope: 108 W/degC below 20 degC, 60 above (hand-computed). */
		struct dte_conf c2;
		struct ev_params p2;
		double v0 = dte_aux_power(&c, 0), v35 = dte_aux_power(&c, 35);

		params_init(&p2);
		params_copy(&p2, &p);
		ok(params_set(&p2, P_AUX_PER_DEGC_COOL, "60", NULL, &err) == 0,
		    "cooling slope set");
		ok(dte_conf_init(&c2, &p2, &err) == 0, "conf, still v");
		ok(dte_aux_power(&c2, 35) == v35 && dte_aux_power(&c2, 0) == v0,
		    "aux.shape v does not read aux.per_degc_cool (bit-identical)");
		ev_vehicle_free(&c2.veh);
		ok(params_set(&p2, P_AUX_SHAPE, "two-slope", NULL, &err) == 0, "two-slope set");
		ok(dte_conf_init(&c2, &p2, &err) == 0, "two-slope conf");
		near(dte_aux_power(&c2, 0), 300 + 108 * 20, 1e-9,
		    "two-slope at 0 degC: heating 300 + 108 x 20 = 2460 W");
		near(dte_aux_power(&c2, -10), 300 + 108 * 30, 1e-9, "at -10 degC: 3540 W");
		near(dte_aux_power(&c2, 35), 300 + 60 * 15, 1e-9,
		    "at 35 degC: cooling 300 + 60 x 15 = 1200 W");
		near(dte_aux_power(&c2, 20), 300, 1e-12, "at t_comfort: the base alone");
		near(dte_aux_power(&c2, 20.5), 330, 1e-9, "just above: the cooling slope");
		near(dte_aux_power(&c2, 19.5), 354, 1e-9, "just below: the heating slope");
		near(ev_aux_climate(2, 3, -5, -7), 4, 0, "climate part below t_comfort: 2 x 2");
		near(ev_aux_climate(2, 3, -5, -1), 12, 0, "above: 3 x 4");
		ev_vehicle_free(&c2.veh);
		params_free(&p2);
	}
	dte_opts_init(&o, &p);
	memset(&mix, 0, sizeof mix);
	mix.aggr_max = 0.2;
	{
		static const char *const nm[3] = { "udds", "hwfet", "us06" };
		static const int cls[3] = { DTE_CITY, DTE_HIGHWAY, DTE_AGGRESSIVE };

		for (j = 0; j < 3; j++) {
			path = xasprintf("%s/data/cycles/%s.csv", src, nm[j]);
			ok(dte_cyclemix_add(&mix, path, nm[j], cls[j], &err) == 0, "load %s", nm[j]);
			free(path);
		}
	}
	sk.open = dte_cyclemix_open;
	sk.cfg = &mix;
	sk.name = "cycle mix";
	memset(&tr, 0, sizeof tr);
	ok(dte_actual(&c, &sk, NULL, &o, 11, 0, NULL, &tr, NULL, NULL, &err) == 0, "a discharge");
	near_rel(tr.en.e_bn, tr.e0, 1e-12, "integrated battery energy = usable energy %.3f kWh",
	    tr.e0 / 3.6e6);
	near_rel(tr.e0, ev_pack_energy(&c.veh, 0.05, 1), 1e-15, "usable = pack energy 5..100 %%");
	near(tr.en.soc, 0.05, 2e-4, "charge-counted SOC ends at soc_min (5 %%)");
	near_rel(ev_energy_sum(&tr.en), tr.en.e_bn, 1e-9, "energy breakdown closes");
	ok(tr.n > 0 && tr.x[tr.n - 1] > 100e3 && tr.x[tr.n - 1] < 250e3,
	    "sedan range %.1f km plausible", tr.n > 0 ? tr.x[tr.n - 1] / 1e3 : 0.0);

	/*
	 * The fast-kernel discharge ends where the step-by-step loop ends, whatever
	 * the phase of a strongly regenerating profile at the end (some phases empty
	 * the battery inside a block that regeneration later brings back under the
	 * limit: that chunk must be redone step by step).
	 */
	{
		long off, bad_n = 0;
		double worst_t = 0, worst_x = 0;

		for (off = 0; off < 64; off++) {
			struct pulse q = { 0, off };
			struct dte_source ps = { -1, pulse_next, NULL, &q, NULL };
			struct dte_trace pt;
			double t, x;
			size_t n = exact_discharge(&c, off, 20, &t, &x);

			memset(&pt, 0, sizeof pt);
			if (dte_discharge(&c, &ps, 20, &pt, &err) != 0 || pt.n != n) {
				bad_n++;
			} else {
				worst_t = fmax(worst_t, fabs(pt.t[n - 1] - t));
				worst_x = fmax(worst_x, fabs(pt.x[n - 1] - x) / x);
			}
			dte_trace_free(&pt);
		}
		ok(bad_n == 0, "pulsing profile, 64 phases: the same number of steps (%ld differ)",
		    bad_n);
		ok(worst_t < 1e-6, "pulsing profile: the same end time within %.1e s", worst_t);
		ok(worst_x < 1e-12, "pulsing profile: the same range within %.1e relative",
		    worst_x);
	}

	o.train_n = 12;
	o.threads = 1;
	ok(dte_train(&c, &sk, &o, 3, &m, NULL, &err) == 0, "train 12 discharges, 1 thread");
	ok(m.fit.beta[1] > 0 && m.fit.beta[2] > 0, "colder/hotter and more idle raise y");
	ok(m.fit.pval[1] < 1e-6, "temperature coefficient significant (p %.2g)", m.fit.pval[1]);
	o.threads = 2;
	memset(&m2, 0, sizeof m2);
	ok(dte_train(&c, &sk, &o, 3, &m2, NULL, &err) == 0, "train again, 2 threads");
	ok(memcmp(m.fit.beta, m2.fit.beta, sizeof m.fit.beta) == 0, "training: bit-identical betas");
	r1 = run_new("dtestudy", "t");
	r2 = run_new("dtestudy", "t");
	o.threads = 1;
	ok(dte_study(&c, &sk, &m, &o, 9, 24, r1, &err) == 0, "study, 1 thread");
	o.threads = 2;
	ok(dte_study(&c, &sk, &m, &o, 9, 24, r2, &err) == 0, "study, 2 threads");
	ok(r1->nsc > 30 && same_runs(r1, r2), "study: bit-identical results for 1 and 2 threads");
	ok(run_get(r1, "keyon_abs_err_regr_km")->v < run_get(r1, "keyon_abs_err_blend_km")->v,
	    "regression beats the blend at key-on (%.1f vs %.1f km)",
	    run_get(r1, "keyon_abs_err_regr_km")->v, run_get(r1, "keyon_abs_err_blend_km")->v);
	/* The evaluation's cursors skip ahead on a sorted x: the same record as scanning. */
	{
		struct dte_rec r_skip, r_scan;

		ok(tr.x_sorted == 1, "a discharge's distance never falls (x_sorted)");
		ok(dte_evaluate(&m, &o, &tr, NULL, &r_skip, NULL, &err) == 0,
		    "evaluate the discharge, cursors skipping");
		tr.x_sorted = 0;
		ok(dte_evaluate(&m, &o, &tr, NULL, &r_scan, NULL, &err) == 0,
		    "evaluate it again, cursors scanning one by one");
		tr.x_sorted = 1;
		ok(r_skip.n_third[0] + r_skip.n_third[1] + r_skip.n_third[2] > 1000 &&
		    memcmp(&r_skip, &r_scan, sizeof r_skip) == 0,
		    "skipping and scanning: the same record bit for bit (%d points)",
		    r_skip.n_third[0] + r_skip.n_third[1] + r_skip.n_third[2]);
	}
	path = xasprintf("%s/t-dte-model.%d", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
	    (int)getpid());
	ok(dte_model_save(&m, path, &err) == 0, "save model");
	dte_model_free(&m2);
	j = dte_model_load(&m2, path, &err);
	ok(j == 0, "load model");
	ok(memcmp(&m.fit, &m2.fit, sizeof m.fit) == 0, "fit round-trips exactly");
	ok(m.hist.n == m2.hist.n && memcmp(m.hist.e, m2.hist.e, sizeof(double) * m.hist.n) == 0,
	    "history round-trips exactly");
	run_free(r2);
	r2 = run_new("dtestudy", "t");
	ok(dte_study(&c, &sk, &m2, &o, 9, 24, r2, &err) == 0 && same_runs(r1, r2),
	    "a loaded model gives the identical study");
	ok(m2.vehicle == NULL && m2.settings == NULL, "a model saved without a vehicle "
	    "record loads with the vehicle unknown");
	test_vehicle_record(&m, path);
	test_origin(&m, path);
	remove(path);
	free(path);
	run_free(r1);
	run_free(r2);
	dte_model_free(&m);
	dte_model_free(&m2);
	dte_trace_free(&tr);
	dte_cyclemix_free(&mix);
	params_free(&p);
	return tap_done();
}
