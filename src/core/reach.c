/* Reachability from Monte Carlo futures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pool.h"
#include "reach.h"
#include "xalloc.h"

double
reach_charge_soc(const struct ev_vehicle *veh, double u)
{
	double want = u * ev_pack_energy(veh, veh->soc_min, 1), lo = veh->soc_min, hi = 1;
	int k;

	/* The pack energy rises with the charge state (OCV > 0): bisection. */
	for (k = 0; k < 200 && hi - lo > 1e-15; k++) {
		double mid = 0.5 * (lo + hi);

		if (ev_pack_energy(veh, veh->soc_min, mid) < want)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

struct reach_ctx {
	const struct dte_conf *c;
	const struct dte_source_kind *sk;
	const struct reach_opts *o;
	uint64_t seed;
	double *dist;
	long *infeasible;
};

/*
 * One future: drives from the start level until the energy reaches the arrival
 * level (the last second cut where it does) or max_dist is passed.
 */
static int
reach_task(void *ctx, int worker, size_t i, struct ev_err *err)
{
	struct reach_ctx *rc = ctx;
	const struct dte_conf *c = rc->c;
	const struct ev_vehicle *veh = &c->veh;
	const struct reach_opts *o = rc->o;
	struct dte_source src;
	struct ev_energy en;
	struct ev_rng rng;
	double e0 = ev_pack_energy(veh, veh->soc_min, 1), e, e_arr, temp, aux, v0, x = 0;
	double d = INFINITY;
	int mode, seg, rc2 = 0;

	(void)worker;
	/* Fixed draw order: the temperature's forecast error, then the profile. */
	dte_stream(&rng, rc->seed, DTE_TAG_REACH, i);
	temp = o->temp + o->noise_temp * ev_rng_normal(&rng);
	aux = dte_aux_power(c, temp);
	memset(&src, 0, sizeof src);
	if (rc->sk->open(rc->sk->cfg, &rng, &src, err) != 0)
		return -1;
	e = o->soc / 100 * e0;
	e_arr = o->arrive / 100 * e0;
	ev_energy_start(&en, reach_charge_soc(veh, o->soc / 100));
	if (src.next(src.ctx, &v0, &mode, &seg, err) != 0)
		rc2 = -1;
	while (rc2 == 0) {
		struct ev_bstep st;
		double v1, dx;

		if (src.next(src.ctx, &v1, &mode, &seg, err) != 0) {
			rc2 = -1;
			break;
		}
		dx = ev_backward_interval(veh, v0, v1, 1, 0, en.soc, aux, &st);
		if (st.p_bn > 0 && e - st.p_bn <= e_arr) {
			/* The energy reaches the level inside this second, at constant power. */
			d = x + dx * (e - e_arr) / st.p_bn;
			break;
		}
		ev_energy_add(&en, veh, &st, 1, dx);
		e -= st.p_bn;
		x += dx;
		v0 = v1;
		if (x > o->max_dist)
			break;
		if (en.t > c->max_time)
			rc2 = ev_err_set(err, "reach: a future was still driving after %.0f h (does "
			    "the vehicle use any energy?)", c->max_time / 3600);
	}
	if (src.close)
		src.close(src.ctx);
	rc->dist[i] = d;
	rc->infeasible[i] = en.infeasible;
	return rc2;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* The q-quantile of sorted values (linear between order statistics). */
static double
quantile(const double *s, size_t n, double q)
{
	double h = q * (double)(n - 1);
	size_t k = (size_t)h;

	if (k + 1 >= n)
		return s[n - 1];
	if (!isfinite(s[k + 1]))
		return s[k + 1];
	return s[k] + (h - (double)k) * (s[k + 1] - s[k]);
}

int
dte_reach(const struct dte_conf *c, const struct dte_source_kind *sk,
    const struct reach_opts *o, uint64_t seed, struct reach_sum *out, struct ev_err *err)
{
	struct reach_ctx rc;
	double *sorted, sum = 0;
	size_t i, nf = 0;
	int rc2;

	memset(out, 0, sizeof *out);
	if (o->n < 1)
		return ev_err_set(err, "reach: at least one future");
	if (!(o->soc > 0 && o->soc <= 100))
		return ev_err_set(err, "reach: soc=%g %%: expected 0 < soc <= 100 %%", o->soc);
	if (!(o->arrive >= 0 && o->arrive < o->soc))
		return ev_err_set(err, "reach: arrive=%g %%: expected 0 <= arrive < soc (%g %%)",
		    o->arrive, o->soc);
	memset(&rc, 0, sizeof rc);
	rc.c = c;
	rc.sk = sk;
	rc.o = o;
	rc.seed = seed;
	rc.dist = xcalloc(o->n, sizeof *rc.dist);
	rc.infeasible = xcalloc(o->n, sizeof *rc.infeasible);
	rc2 = parallel_for(o->n, dte_threads(o->threads), reach_task, &rc, err);
	if (rc2 != 0) {
		free(rc.dist);
		free(rc.infeasible);
		return -1;
	}
	out->n = o->n;
	out->dist = rc.dist;
	for (i = 0; i < o->n; i++) {
		out->infeasible += rc.infeasible[i];
		if (isfinite(rc.dist[i])) {
			sum += rc.dist[i];
			nf++;
		}
	}
	free(rc.infeasible);
	out->mean = nf ? sum / (double)nf : INFINITY;
	sorted = xmalloc(sizeof *sorted * o->n);
	memcpy(sorted, rc.dist, sizeof *sorted * o->n);
	qsort(sorted, o->n, sizeof *sorted, cmp_double);
	out->p10 = quantile(sorted, o->n, 0.1);
	out->p50 = quantile(sorted, o->n, 0.5);
	out->p90 = quantile(sorted, o->n, 0.9);
	free(sorted);
	return 0;
}

void
reach_sum_free(struct reach_sum *s)
{
	free(s->dist);
	memset(s, 0, sizeof *s);
}

double
reach_prob(const struct reach_sum *s, double d, double *lo, double *hi)
{
	const double z = 1.959963984540054;	/* 97.5 % normal quantile */
	double n = (double)s->n, k = 0, p, c, h;
	size_t i;

	for (i = 0; i < s->n; i++)
		k += s->dist[i] >= d;
	p = k / n;
	/* Wilson score interval: sensible at p = 0 and 1, unlike p +- z sqrt(p(1-p)/n). */
	c = (p + z * z / (2 * n)) / (1 + z * z / n);
	h = z / (1 + z * z / n) * sqrt(p * (1 - p) / n + z * z / (4 * n * n));
	if (lo)
		*lo = fmax(0, c - h);
	if (hi)
		*hi = fmin(1, c + h);
	return p;
}
