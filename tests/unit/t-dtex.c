/*
 * Unit tests of issue 20's DTE parts: the estimator table, the adaptive estimator,
 * the scoreboard's per-discharge metrics and the adaptation study.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dashframe.h"
#include "dte-adapt.h"
#include "dte.h"
#include "params.h"
#include "preset.h"
#include "tap.h"
#include "xalloc.h"

/* A model with y = 1 exactly (beta = 1, 0, 0, 0), as t-dte's. */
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
	m->fit.sse = 0.01 * 0.01 * 996;	/* consistent with the RMSE: the RLS prior reads it */
	m->t80 = 1.28;
	m->t95 = 1.96;
}

static void
table(void)
{
	int j, k, uniq = 1, full = 1;

	ok(DTE_NEST == 6 && DTE_ADAPT == 5, "six estimators, adapt last");
	for (j = 0; j < DTE_NEST; j++) {
		full &= dte_estimators[j].name && dte_estimators[j].label &&
		    dte_estimators[j].summary && dte_estimators[j].p_future &&
		    strcmp(dte_est_name[j], dte_estimators[j].name) == 0;
		for (k = 0; k < j; k++)
			uniq &= strcmp(dte_est_name[j], dte_est_name[k]) != 0;
	}
	ok(full, "every row has a name, label, summary and function");
	ok(uniq, "names are unique");
}

/* Constant consumption: no error, no jitter, full coverage; adapt = regr = truth. */
static void
constant(void)
{
	struct ev_params p;
	struct ev_err err;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_model m;
	struct dte_trace tr;
	struct dte_rec rec;
	struct dte_source_kind ck;
	double v = 20, t20 = 20;
	int j, zero = 1;

	params_init(&p);
	params_set_si(&p, P_R_CELL, 0, &err);
	params_set_si(&p, P_AUX_POWER, 300, &err);
	ok(dte_conf_init(&c, &p, &err) == 0, "conf");
	dte_opts_init(&o, &p);
	o.threads = 1;
	ck.open = dte_const_open;
	ck.cfg = &v;
	ck.name = "constant";
	unit_model(&m, o.window);
	ok(dte_make_history(&c, &ck, &o, 1, &m.hist, &err) == 0, "history at 72 km/h");
	ok(dte_adapt_reset(&m, 0.99, 0.1, 1, &err) == 0, "adaptive regression from the fit");
	memset(&tr, 0, sizeof tr);
	ok(dte_actual(&c, &ck, &m, &o, 5, 0, &t20, &tr, &rec, NULL, &err) == 0, "discharge");
	for (j = 0; j < DTE_NEST; j++) {
		zero &= fabs(rec.keyon[j]) < 1e-3 && rec.jitter[j] < 1e-3 * rec.jitter_dx / 1e3 &&
		    rec.abs_err[j][0] + rec.abs_err[j][1] + rec.abs_err[j][2] <
		    1e-3 * (rec.n_third[0] + rec.n_third[1] + rec.n_third[2]);
		zero &= rec.worst_end[j] < 1e-3;
	}
	ok(zero, "every estimator: no key-on error, no MAE, no jitter, no overestimate near empty");
	near(rec.jitter_dx, floor(tr.x[tr.n - 1] / 1000) * 1000, 100,
	    "the jitter covers the discharge km by km (%.0f m)", rec.jitter_dx);
	ok(rec.cov80[DTE_REGR] == 1 && rec.cov80[DTE_ADAPT] == 1 && rec.cov80[DTE_BLEND] == -1,
	    "coverage: regr and adapt have intervals that hold the truth; blend has none");
	ok(rec.n_third[0] > 0 && rec.n_third[1] > 0 && rec.n_third[2] > 0, "points in every third");
	dte_trace_free(&tr);
	dte_model_free(&m);
	ev_vehicle_free(&c.veh);
	params_free(&p);
}

/* The sedan: adapt from the fit = regr; a heavier vehicle, and adaptation pays. */
static void
sedan(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	static const char *const nm[3] = { "udds", "hwfet", "us06" };
	static const int cls[3] = { DTE_CITY, DTE_HIGHWAY, DTE_AGGRESSIVE };
	struct ev_params p;
	struct ev_err err;
	struct dte_conf c;
	struct dte_opts o;
	struct dte_model m;
	struct dte_cyclemix mix;
	struct dte_source_kind sk;
	struct dte_trace tr;
	struct dte_rec rec;
	struct dte_adapt_opts ao;
	struct dte_adapt_rec *out1, *out2;
	struct rls fin;
	double x[DTE_SAMPLES * DTE_NX], y[DTE_SAMPLES], soc[DTE_SAMPLES], off = 0, ad = 0;
	char *path;
	int j, r, same = 1;

	params_init(&p);
	path = xasprintf("%s/data/vehicles/sedan-ev.evb", src);
	ok(params_load_preset(&p, path, &err) == 0, "sedan-ev preset loads");
	free(path);
	ok(dte_conf_init(&c, &p, &err) == 0, "sedan conf");
	dte_opts_init(&o, &p);
	o.train_n = 20;
	o.threads = 2;
	memset(&mix, 0, sizeof mix);
	mix.aggr_max = 0.2;
	for (j = 0; j < 3; j++) {
		path = xasprintf("%s/data/cycles/%s.csv", src, nm[j]);
		r = dte_cyclemix_add(&mix, path, nm[j], cls[j], &err);
		ok(r == 0, "load %s", nm[j]);
		free(path);
		if (r != 0)
			return;	/* nothing below can run without the cycles: a failure, not a crash */
	}
	sk.open = dte_cyclemix_open;
	sk.cfg = &mix;
	sk.name = "cycle mix";
	memset(&m, 0, sizeof m);
	ok(dte_train(&c, &sk, &o, 3, &m, NULL, &err) == 0, "train on 20 discharges");
	ok(dte_adapt_reset(&m, 0.998, 0.1, 1, &err) == 0, "adaptive from the offline fit");
	memset(&tr, 0, sizeof tr);
	ok(dte_actual(&c, &sk, &m, &o, 9, 0, NULL, &tr, &rec, NULL, &err) == 0, "a discharge");
	near(rec.keyon[DTE_ADAPT], rec.keyon[DTE_REGR], 1e-6,
	    "before it learns, the adaptive estimator is the offline one (key-on %.2f km)",
	    rec.keyon[DTE_REGR] / 1e3);
	ok(isfinite(rec.conf0) && rec.conf0 > 0 && rec.conf0 < 1, "its confidence %.3f",
	    rec.conf0);
	/* The samples it learns from are the training rows: y = p_f / p_long (eq. 8.19). */
	ok(dte_samples(&m.hist, &o, m.window, m.t_ref, &tr, x, y, soc) == DTE_SAMPLES,
	    "100 samples of a finished discharge");
	near(soc[0], 100, 1e-9, "the first at 100 %% SOC");
	ok(isfinite(y[0]) && y[0] > 0.5 && y[0] < 2, "y at key-on %.3f", y[0]);
	near(x[0], 1, 0, "intercept column");
	dte_trace_free(&tr);
	{
		/* The live view takes its estimators from the table, adapt with its confidence. */
		struct ev_run *run = run_new("dte", "t");
		struct dash_model dm;
		struct dash_frame f;
		int found = -1;

		memset(&tr, 0, sizeof tr);
		tr.record = 1;
		ok(dte_actual(&c, &sk, &m, &o, 9, 0, NULL, &tr, &rec, run, &err) == 0,
		    "a recorded discharge");
		ok(dash_model_init(&dm, run, &err) == 0, "dashboard model");
		dash_frame_at(&dm, &f);
		for (j = 0; j < f.nest; j++)
			if (strcmp(f.label[j], "adaptive") == 0)
				found = j;
		ok(f.nest == DTE_NEST && found == DTE_ADAPT, "the live view lists all %d "
		    "estimators, the adaptive one included", DTE_NEST);
		ok(found >= 0 && fabs(f.conf_pct[found] - 100 * rec.conf0) < 1e-9 &&
		    isnan(f.conf_pct[DTE_REGR]), "with its confidence %.1f %% (none for the others)",
		    found >= 0 ? f.conf_pct[found] : NAN);
		run_free(run);
		dte_trace_free(&tr);
	}
	/* A vehicle 500 kg heavier than the one trained drives 12 discharges in a row. */
	c.veh.m += 500;
	memset(&ao, 0, sizeof ao);
	ao.n = 12;
	ao.reps = 4;
	ao.lambda = 0.995;
	ao.tol = 0.1;
	ao.from_fit = 1;
	ao.temp_lo = 0;
	ao.temp_hi = 22;
	out1 = xcalloc(48, sizeof *out1);
	out2 = xcalloc(48, sizeof *out2);
	ok(dte_adapt_study(&c, &sk, &m, &o, &ao, 11, out1, &fin, &err) == 0,
	    "adaptation study, 2 threads");
	o.threads = 1;
	ok(dte_adapt_study(&c, &sk, &m, &o, &ao, 11, out2, NULL, &err) == 0, "1 thread");
	same = memcmp(out1, out2, 48 * sizeof *out1) == 0;
	ok(same, "identical records for 1 and 2 threads");
	near(out1[0].keyon_ad, out1[0].keyon_off, 1e-6, "discharge 1: adaptive = offline");
	for (r = 0; r < 4; r++)
		for (j = 8; j < 12; j++) {
			off += fabs(out1[r * 12 + j].keyon_off) / 16;
			ad += fabs(out1[r * 12 + j].keyon_ad) / 16;
		}
	ok(off > 5e3 && ad < 0.6 * off, "heavier vehicle, discharges 9-12: |key-on| offline "
	    "%.1f km, adaptive %.1f km", off / 1e3, ad / 1e3);
	ok(fin.n == 12 * DTE_SAMPLES, "replication 1's regression learnt %ld samples", fin.n);
	free(out1);
	free(out2);
	dte_model_free(&m);
	dte_cyclemix_free(&mix);
	ev_vehicle_free(&c.veh);
	params_free(&p);
}

int
main(void)
{
	table();
	constant();
	sedan();
	return tap_done();
}
