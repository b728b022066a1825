/* The adaptation study: offline versus adaptive regression as discharges accumulate. */
#include <math.h>
#include <string.h>

#include "cancel.h"
#include "dte-adapt.h"
#include "dte-internal.h"
#include "pool.h"

struct adapt_ctx {
	const struct dte_conf *c;
	const struct dte_source_kind *sk;
	const struct dte_model *m;
	const struct dte_opts *o;
	const struct dte_adapt_opts *ao;
	uint64_t seed;
	struct dte_adapt_rec *out;
	struct rls *final;
};

static double
mae(const struct dte_rec *r, int j)
{
	int n = r->n_third[0] + r->n_third[1] + r->n_third[2];

	return n ? (r->abs_err[j][0] + r->abs_err[j][1] + r->abs_err[j][2]) / n : 0;
}

/* One replication: n discharges in a row, the regression learning after each. */
static int
adapt_task(void *ctx, int worker, size_t rep, struct ev_err *err)
{
	struct adapt_ctx *ac = ctx;
	const struct dte_adapt_opts *ao = ac->ao;
	struct dte_model mm = *ac->m;	/* shares the history (read only) */
	struct dte_trace tr;
	double x[DTE_SAMPLES * DTE_NX], y[DTE_SAMPLES], soc[DTE_SAMPLES];
	int j, i, rc = 0;

	(void)worker;
	if (dte_adapt_reset(&mm, ao->lambda, ao->tol, ao->from_fit, err) != 0)
		return -1;
	memset(&tr, 0, sizeof tr);
	for (j = 0; j < ao->n && rc == 0; j++) {
		struct dte_adapt_rec *out = &ac->out[rep * (size_t)ao->n + (size_t)j];
		struct dte_rec rec;
		struct ev_rng rng;
		double t, noise[3];

		if (ev_cancelled())
			return ev_err_set(err, "interrupted");
		/* The draw order of dte_actual: temperature, forecast errors, profile. */
		dte_stream(&rng, ac->seed, DTE_TAG_ADAPT, rep * (uint64_t)ao->n + (uint64_t)j);
		t = ao->temp_lo + (ao->temp_hi - ao->temp_lo) * ev_rng_uniform(&rng);
		noise[0] = ac->o->noise_temp * ev_rng_normal(&rng);
		noise[1] = ac->o->noise_idle * ev_rng_normal(&rng);
		noise[2] = ac->o->noise_speed * ev_rng_normal(&rng);
		if ((rc = dte_dataset_discharge(ac->c, ac->sk, &rng, t, &tr, err)) != 0)
			break;
		if ((rc = dte_evaluate(&mm, ac->o, &tr, noise, &rec, NULL, err)) != 0)
			break;
		out->keyon_off = rec.keyon[DTE_REGR];
		out->keyon_ad = rec.keyon[DTE_ADAPT];
		out->mae_off = mae(&rec, DTE_REGR);
		out->mae_ad = mae(&rec, DTE_ADAPT);
		out->conf = rec.conf0;
		/* The discharge is over: its true future consumption is known, so it teaches. */
		dte_samples(&mm.hist, ac->o, mm.window, mm.t_ref, &tr, x, y, soc);
		for (i = 0; i < DTE_SAMPLES; i++)
			rls_add(&mm.adapt, x + i * DTE_NX, y[i], soc[i] / 100);
	}
	dte_trace_free(&tr);
	if (rc == 0 && rep == 0 && ac->final)
		*ac->final = mm.adapt;
	return rc;
}

int
dte_adapt_study(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct dte_model *m, const struct dte_opts *o, const struct dte_adapt_opts *ao,
    uint64_t seed, struct dte_adapt_rec *out, struct rls *final, struct ev_err *err)
{
	struct adapt_ctx ac;

	if (!m->trained)
		return ev_err_set(err, "no trained model (dte train)");
	if (ao->n < 1 || ao->reps < 1)
		return ev_err_set(err, "adapt: at least one discharge and one replication");
	memset(&ac, 0, sizeof ac);
	ac.c = c;
	ac.sk = sk;
	ac.m = m;
	ac.o = o;
	ac.ao = ao;
	ac.seed = seed;
	ac.out = out;
	ac.final = final;
	return parallel_for((size_t)ao->reps, dte_threads(o->threads), adapt_task, &ac, err);
}
