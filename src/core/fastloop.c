/* Fast blocked, vectorised backward-looking energy evaluation (thesis eqs. 2.3-2.21). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fastloop.h"
#include "xalloc.h"

#define B EV_FAST_BLOCK
#define LANES 8			/* accumulators per sum, combined in a fixed order */
#define QUARTER (B / 4)		/* the prefix sum runs as 4 independent chains */
#define MAXIT 8			/* state-of-charge corrections before giving up */
#define ITER_TOL 1e-12		/* relative current change that ends the corrections */
#define SOC_FULL_MARGIN 1e-9	/* keep clear of soc = 1, where regeneration stops */

void
ev_fast_trace_init(struct ev_fast_trace *tr)
{
	memset(tr, 0, sizeof *tr);
}

void
ev_fast_trace_free(struct ev_fast_trace *tr)
{
	free(tr->v);
	free(tr->a);
	free(tr->sin_b);
	free(tr->cos_b);
	free(tr->dt);
	memset(tr, 0, sizeof *tr);
}

void
ev_fast_trace_reserve(struct ev_fast_trace *tr, size_t n)
{
	size_t c;

	if (n <= tr->cap)
		return;
	c = tr->cap;
	tr->v = xgrow(tr->v, &c, n, sizeof(double));
	c = tr->cap;
	tr->a = xgrow(tr->a, &c, n, sizeof(double));
	c = tr->cap;
	tr->sin_b = xgrow(tr->sin_b, &c, n, sizeof(double));
	c = tr->cap;
	tr->cos_b = xgrow(tr->cos_b, &c, n, sizeof(double));
	c = tr->cap;
	tr->dt = xgrow(tr->dt, &c, n, sizeof(double));
	tr->cap = c;
}

void
ev_fast_trace_push(struct ev_fast_trace *tr, double v, double a, double dt, double grade)
{
	double beta = atan(grade);

	if (tr->n == tr->cap)
		ev_fast_trace_reserve(tr, tr->n < 256 ? 512 : 2 * tr->n);
	tr->v[tr->n] = v;
	tr->a[tr->n] = a;
	/* The same libm calls as ev_backward_eval, so the exact path matches it bit for bit. */
	tr->sin_b[tr->n] = sin(beta);
	tr->cos_b[tr->n] = cos(beta);
	tr->dt[tr->n] = dt;
	tr->n++;
}

void
ev_fast_trace_push_trig(struct ev_fast_trace *tr, double v, double a, double dt,
    double sin_b, double cos_b)
{
	if (tr->n == tr->cap)
		ev_fast_trace_reserve(tr, tr->n < 256 ? 512 : 2 * tr->n);
	tr->v[tr->n] = v;
	tr->a[tr->n] = a;
	tr->sin_b[tr->n] = sin_b;
	tr->cos_b[tr->n] = cos_b;
	tr->dt[tr->n] = dt;
	tr->n++;
}

void
ev_fast_trace_push_interval(struct ev_fast_trace *tr, double v0, double v1, double dt,
    double grade)
{
	ev_fast_trace_push(tr, 0.5 * (v0 + v1), (v1 - v0) / dt, dt, grade);
}

/* Vehicle constants of a run, grouped as the equations of ev_backward_eval use them. */
struct fk {
	double c_aero, wind, mgcrr, mg, m_eff;	/* 0.5 rho CdA, w, m g Crr, m g, m + m_w/2 */
	double r_eta_d, r_eta_m, r_eta_mmc, p_max, regen, aux;	/* 1 / eta */
	double r_b, four_r, iq;			/* R_b, 4 R_b, 1 / q_pack */
};

/* OCV of the block: two adjacent table segments meeting at xb (pack volts). */
struct fseg {
	double lo, hi;		/* the soc range the two lines cover */
	double xb, vb;		/* joint and pack OCV there */
	double b_lo, b_hi;	/* slopes below and above xb, V per unit soc */
};

/* Sums of one block, committed to struct ev_energy only if the block succeeds. */
struct fsum {
	double t, x, e_bn, dsoc, p_peak, p_min, inf_motor;
	double aero, roll, grade, inertia, drive, motor, ctrl, brake, regen, batt, aux;
	int iters;
};

/* Adds LANES partial sums in a fixed order. */
static inline double
lane_sum(const double *l)
{
	return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
}

/*
 * S[n] = sum of du[k] for k < n, n = 0 .. B, as four chains of QUARTER terms joined
 * at the end: the chains are independent, so the adds overlap. Returns S[B].
 */
static inline double
prefix_sum(const double *restrict du, double *restrict s)
{
	double c0 = 0, c1 = 0, c2 = 0, c3 = 0, o1, o2, o3;
	int k;

	for (k = 0; k < QUARTER; k++) {
		s[k] = c0;
		s[QUARTER + k] = c1;
		s[2 * QUARTER + k] = c2;
		s[3 * QUARTER + k] = c3;
		c0 += du[k];
		c1 += du[QUARTER + k];
		c2 += du[2 * QUARTER + k];
		c3 += du[3 * QUARTER + k];
	}
	o1 = c0;
	o2 = o1 + c1;
	o3 = o2 + c2;
	for (k = 0; k < QUARTER; k++) {
		s[QUARTER + k] += o1;
		s[2 * QUARTER + k] += o2;
		s[3 * QUARTER + k] += o3;
	}
	s[B] = o3 + c3;
	return s[B];
}

/*
 * One block of B steps from state of charge s0. Pass 1 (no soc dependence but the
 * pack voltage vb0 at s0): wheel power (eq. 2.3 times v), traction or regeneration,
 * conversion losses (2.15), terminal power, and the battery current (2.19) at vb0
 * with dI/dV and 1/sqrt(V^2 - 4RP) for the corrections. Then the soc feedback:
 * soc_n = s0 - prefix sum of I dt / q, the pack voltage at each soc_n, the currents
 * there (linear step from I0 plus a chord step on V I - R I^2 = P), again, until
 * the currents settle. Everything is select-based so the compiler vectorises it; the
 * sums use LANES accumulators. Returns 0, or -1 if the block must go step by step.
 */
static inline __attribute__((always_inline)) int
block_impl(const struct fk *k, const struct fseg *g, const double *restrict v,
    const double *restrict a, const double *restrict sb, const double *restrict cb,
    const double *restrict dt, double s0, int bd, struct fsum *o, double *restrict ob)
{
	double pp[B], i0[B], gd[B], id[B], du[B], cur[B], vv[B], sa[B + 1], sc[B + 1];
	double lt[LANES] = {0}, lx[LANES] = {0}, lm[LANES] = {0}, ln[LANES] = {0};
	double la[LANES] = {0}, lr[LANES] = {0}, lg[LANES] = {0}, li[LANES] = {0};
	double ld[LANES] = {0}, lmo[LANES] = {0}, lc[LANES] = {0}, lb[LANES] = {0};
	double lrg[LANES] = {0}, le[LANES] = {0}, lbt[LANES] = {0}, lbn[LANES] = {0};
	double lpk[LANES], lmn[LANES], smin[LANES], smax[LANES];
	double vb0, near0, tot, tot1, *s = sa, *s1 = sc, bmax;
	int i, j, it;

	vb0 = g->vb + (s0 >= g->xb ? g->b_hi : g->b_lo) * (s0 - g->xb);
	near0 = 0.25 * vb0 * vb0;
	for (i = 0; i < B; i += LANES) {
		for (j = 0; j < LANES; j++) {
			int n = i + j;
			double vn = v[n], va = vn + k->wind, pa, pr, pg, pi, pw, pmo, pt;
			double preg, pe, p, disc, d, w, trac;

			/* The operations of ev_backward_eval, in its order. */
			pa = k->c_aero * va * fabs(va) * vn;
			pr = k->mgcrr * cb[n] * vn;
			pg = k->mg * sb[n] * vn;
			pi = k->m_eff * a[n] * vn;
			pw = pa + pr + pg + pi;
			pmo = pw * k->r_eta_d;
			pt = pmo * k->r_eta_mmc;
			preg = -pw * k->regen;
			trac = pw >= 0 ? 1 : 0;
			pe = pw >= 0 ? pt : -preg;
			p = pe + k->aux;
			lm[j] += pmo > k->p_max ? trac : 0;
			disc = vb0 * vb0 - k->four_r * p;
			/* Within 3/4 of the pack's maximum power: the block goes step by step. */
			ln[j] += disc < near0 ? 1 : 0;
			d = sqrt(disc > near0 ? disc : near0);
			/* One division: w = 1 / (d (V + d)) gives I = 2P / (V + d) and 1 / d. */
			w = 1 / (d * (vb0 + d));
			pp[n] = p;
			i0[n] = 2 * p * d * w;
			id[n] = (vb0 + d) * w;
			gd[n] = -i0[n] * id[n];		/* dI/dV = -I / sqrt(V^2 - 4RP) */
			du[n] = i0[n] * dt[n] * k->iq;
			lt[j] += dt[n];
			lx[j] += vn * dt[n];
			if (bd) {
				double pme = pmo * k->r_eta_m;

				la[j] += pa * dt[n];
				lr[j] += pr * dt[n];
				lg[j] += pg * dt[n];
				li[j] += pi * dt[n];
				ld[j] += trac * (pmo - pw) * dt[n];
				lmo[j] += trac * (pme - pmo) * dt[n];
				lc[j] += trac * (pt - pme) * dt[n];
				lb[j] += (1 - trac) * (-pw - preg) * dt[n];
				lrg[j] += (1 - trac) * preg * dt[n];
				le[j] += k->aux * dt[n];
			}
		}
	}
	if (lane_sum(ln) > 0)
		return -1;
	tot = prefix_sum(du, s);
	bmax = fmax(fabs(g->b_lo), fabs(g->b_hi));
	o->iters = 0;
	if (bmax == 0) {
		/* Constant OCV: the currents at vb0 are the answer. */
		for (i = 0; i < B; i++) {
			cur[i] = i0[i];
			vv[i] = vb0;
		}
		s1 = s;
	} else {
		for (i = 0; i < B; i++) {
			cur[i] = i0[i];
			vv[i] = vb0;
		}
		for (it = 0;; it++) {
			double *t;

			/*
			 * From the last pass's current, a linear step to the new voltage
			 * and a chord step, so the currents and the socs converge together.
			 */
			for (i = 0; i < B; i++) {
				double sn = s0 - s[i], vn, c, r;

				vn = g->vb + (sn >= g->xb ? g->b_hi : g->b_lo) * (sn - g->xb);
				c = cur[i] + gd[i] * (vn - vv[i]);
				r = c * (vn - k->r_b * c) - pp[i];
				c -= r * id[i];
				cur[i] = c;
				vv[i] = vn;
				du[i] = c * dt[i] * k->iq;
			}
			tot1 = prefix_sum(du, s1);
			o->iters = it + 1;
			if (fabs(tot1 - tot) * bmax <= ITER_TOL * fabs(vb0))
				break;
			if (it + 1 == MAXIT)
				return -1;
			tot = tot1;
			t = s;
			s = s1;
			s1 = t;
		}
	}
	for (j = 0; j < LANES; j++) {
		lpk[j] = -INFINITY;
		lmn[j] = INFINITY;
		smin[j] = 0;
		smax[j] = 0;
	}
	for (i = 0; i < B; i += LANES) {
		for (j = 0; j < LANES; j++) {
			int n = i + j;
			double pbn = vv[n] * cur[n], sn = s1[n + 1], hi, lo;

			lbn[j] += pbn * dt[n];
			lbt[j] += cur[n] * cur[n] * k->r_b * dt[n];
			/* Padding steps (dt = 0) of a short last block do not count. */
			hi = dt[n] > 0 ? pbn : -INFINITY;
			lo = dt[n] > 0 ? pbn : INFINITY;
			lpk[j] = hi > lpk[j] ? hi : lpk[j];
			lmn[j] = lo < lmn[j] ? lo : lmn[j];
			smin[j] = sn < smin[j] ? sn : smin[j];
			smax[j] = sn > smax[j] ? sn : smax[j];
		}
	}
	/* soc_n = s0 - S_n must stay on the two lines and below full charge. */
	{
		double smn = smin[0], smx = smax[0], lo, hi;

		for (j = 1; j < LANES; j++) {
			smn = fmin(smn, smin[j]);
			smx = fmax(smx, smax[j]);
		}
		hi = s0 - smn;
		lo = s0 - smx;
		if (!(lo >= g->lo && hi < g->hi && hi < 1 - SOC_FULL_MARGIN))
			return -1;
	}
	if (ob != NULL) {
		/* Per-step P_bn (the product the sums used) and soc after the step. */
		for (i = 0; i < B; i++) {
			ob[i] = vv[i] * cur[i];
			ob[B + i] = s0 - s1[i + 1];
		}
	}
	o->e_bn = lane_sum(lbn);
	o->t = lane_sum(lt);
	o->x = lane_sum(lx);
	o->dsoc = s1[B];
	o->inf_motor = lane_sum(lm);
	o->p_peak = lpk[0];
	o->p_min = lmn[0];
	for (j = 1; j < LANES; j++) {
		o->p_peak = fmax(o->p_peak, lpk[j]);
		o->p_min = fmin(o->p_min, lmn[j]);
	}
	if (bd) {
		o->aero = lane_sum(la);
		o->roll = lane_sum(lr);
		o->grade = lane_sum(lg);
		o->inertia = lane_sum(li);
		o->drive = lane_sum(ld);
		o->motor = lane_sum(lmo);
		o->ctrl = lane_sum(lc);
		o->brake = lane_sum(lb);
		o->regen = lane_sum(lrg);
		o->batt = lane_sum(lbt);
		o->aux = lane_sum(le);
	}
	return 0;
}

#define BLOCK_ARGS const struct fk *k, const struct fseg *g, const double *restrict v, \
	const double *restrict a, const double *restrict sb, const double *restrict cb, \
	const double *restrict dt, double s0, struct fsum *o, double *restrict ob
#define BLOCK_PASS k, g, v, a, sb, cb, dt, s0

typedef int (*block_fn)(BLOCK_ARGS);

/*
 * The four variants of one kernel: without and with the breakdown sums, each
 * without and with the per-step outputs (the no-output ones pass a constant NULL,
 * so their loops carry nothing for it).
 */
#define BLOCK_VARIANTS(name, attr) \
	static attr int name##_0(BLOCK_ARGS) \
	{ (void)ob; return block_impl(BLOCK_PASS, 0, o, NULL); } \
	static attr int name##_1(BLOCK_ARGS) \
	{ (void)ob; return block_impl(BLOCK_PASS, 1, o, NULL); } \
	static attr int name##_0o(BLOCK_ARGS) \
	{ return block_impl(BLOCK_PASS, 0, o, ob); } \
	static attr int name##_1o(BLOCK_ARGS) \
	{ return block_impl(BLOCK_PASS, 1, o, ob); }
#define BLOCK_TABLE(name) { name##_0, name##_1, name##_0o, name##_1o }

BLOCK_VARIANTS(block_base, )

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define HAVE_AVX2_KERNEL 1
/* The same source for AVX2 (no FMA: contraction would change the bits). */
BLOCK_VARIANTS(block_avx2, __attribute__((target("avx2"))))
/* AVX-512 implies FMA; fastloop.c is built with -ffp-contract=off, so no fusing. */
BLOCK_VARIANTS(block_avx512, __attribute__((target("avx512f"))))
#endif

static const struct {
	const char *name;
	block_fn fn[4];		/* breakdown sums (1) + per-step outputs (2) */
} kernels[] = {
	{ "default", BLOCK_TABLE(block_base) },
#ifdef HAVE_AVX2_KERNEL
	{ "avx2", BLOCK_TABLE(block_avx2) },
	{ "avx512", BLOCK_TABLE(block_avx512) },
#endif
};

static int kernel_sel = -1;	/* index into kernels; -1: not chosen yet */

static int
cpu_has(const char *name)
{
	if (strcmp(name, "default") == 0)
		return 1;
#ifdef HAVE_AVX2_KERNEL
	__builtin_cpu_init();
	if (strcmp(name, "avx2") == 0)
		return __builtin_cpu_supports("avx2");
	if (strcmp(name, "avx512") == 0)
		return __builtin_cpu_supports("avx512f");
#endif
	return 0;
}

static int
kernel_index(void)
{
	int s = __atomic_load_n(&kernel_sel, __ATOMIC_RELAXED);

	if (s < 0) {
		ev_fast_select("auto");
		s = __atomic_load_n(&kernel_sel, __ATOMIC_RELAXED);
	}
	return s;
}

int
ev_fast_select(const char *name)
{
	int i, n = (int)(sizeof kernels / sizeof kernels[0]), pick = -1;

	if (strcmp(name, "auto") == 0) {
		/* The table is in order of preference: the last one the CPU runs. */
		for (i = 0; i < n; i++)
			if (cpu_has(kernels[i].name))
				pick = i;
	} else {
		for (i = 0; i < n; i++)
			if (strcmp(name, kernels[i].name) == 0)
				pick = i;
		if (pick < 0 || !cpu_has(name))
			return -1;
	}
	__atomic_store_n(&kernel_sel, pick, __ATOMIC_RELAXED);
	return 0;
}

const char *
ev_fast_kernel(void)
{
	return kernels[kernel_index()].name;
}

/* The two OCV table segments around state of charge s, as pack voltage lines. */
static void
find_seg(const struct ev_vehicle *veh, double s, struct fseg *g)
{
	const struct ev_curve *c = &veh->ocv;
	double ks = veh->k_series;
	int n = c->n, j, lo, hi;

	if (n == 1 || s < c->x[0]) {
		g->lo = -INFINITY;
		g->hi = n == 1 ? INFINITY : c->x[0];
		g->xb = c->x[0];
		g->vb = ks * c->y[0];
		g->b_lo = g->b_hi = 0;
		return;
	}
	if (s >= c->x[n - 1]) {
		j = n - 1;
	} else {
		lo = 0;
		hi = n - 1;
		while (hi - lo > 1) {
			int mid = (lo + hi) / 2;

			if (c->x[mid] <= s)
				lo = mid;
			else
				hi = mid;
		}
		j = lo;
	}
	/* Discharging moves down: the joint is the table point at or below s. */
	g->xb = c->x[j];
	g->vb = ks * c->y[j];
	g->hi = j + 1 < n ? c->x[j + 1] : INFINITY;
	g->b_hi = j + 1 < n ? ks * (c->y[j + 1] - c->y[j]) / (c->x[j + 1] - c->x[j]) : 0;
	g->lo = j >= 1 ? c->x[j - 1] : -INFINITY;
	g->b_lo = j >= 1 ? ks * (c->y[j] - c->y[j - 1]) / (c->x[j] - c->x[j - 1]) : 0;
}

/* Copies the breakdown sums (which exact steps add) from one record to another. */
static void
copy_breakdown(struct ev_energy *to, const struct ev_energy *from)
{
	to->e_aero = from->e_aero;
	to->e_roll = from->e_roll;
	to->e_grade = from->e_grade;
	to->e_inertia = from->e_inertia;
	to->e_drive = from->e_drive;
	to->e_motor = from->e_motor;
	to->e_ctrl = from->e_ctrl;
	to->e_brake = from->e_brake;
	to->e_regen = from->e_regen;
	to->e_batt = from->e_batt;
	to->e_aux = from->e_aux;
}

static void
commit(struct ev_energy *e, const struct fsum *o, size_t m, int bd)
{
	e->t += o->t;
	e->x += o->x;
	e->e_bn += o->e_bn;
	e->soc -= o->dsoc;
	if (o->p_peak > e->p_bn_peak)
		e->p_bn_peak = o->p_peak;
	if (o->p_min < e->p_bn_min)
		e->p_bn_min = o->p_min;
	e->steps += (long)m;
	e->infeasible += (long)o->inf_motor;
	if (bd) {
		e->e_aero += o->aero;
		e->e_roll += o->roll;
		e->e_grade += o->grade;
		e->e_inertia += o->inertia;
		e->e_drive += o->drive;
		e->e_motor += o->motor;
		e->e_ctrl += o->ctrl;
		e->e_brake += o->brake;
		e->e_regen += o->regen;
		e->e_batt += o->batt;
		e->e_aux += o->aux;
	}
}

size_t
ev_fast_run(const struct ev_vehicle *veh, const struct ev_fast_trace *tr, size_t from,
    size_t to, double aux_w, double e_limit, int flags, struct ev_energy *e,
    struct ev_fast_stats *st)
{
	return ev_fast_run_steps(veh, tr, from, to, aux_w, e_limit, flags, e, st, NULL,
	    NULL);
}

size_t
ev_fast_run_steps(const struct ev_vehicle *veh, const struct ev_fast_trace *tr,
    size_t from, size_t to, double aux_w, double e_limit, int flags,
    struct ev_energy *e, struct ev_fast_stats *st, double *p_bn, double *soc)
{
	double obuf[2 * B];
	double *ob = p_bn != NULL || soc != NULL ? obuf : NULL;
	block_fn fn;
	struct ev_fast_stats dummy;
	struct fk k;
	int bd = (flags & EV_FAST_BREAKDOWN) != 0;
	int exact = (flags & EV_FAST_EXACT) || veh->map != NULL || veh->loss_model ||
	    !(veh->r_b >= 0) || !(veh->q_pack > 0);
	size_t i = from;

	fn = kernels[kernel_index()].fn[bd + (ob != NULL ? 2 : 0)];
	if (st == NULL) {
		memset(&dummy, 0, sizeof dummy);
		st = &dummy;
	}
	if (to > tr->n)
		to = tr->n;
	k.c_aero = 0.5 * veh->rho * veh->cda;
	k.wind = veh->wind;
	k.mgcrr = veh->m * veh->g * veh->crr;
	k.mg = veh->m * veh->g;
	k.m_eff = veh->m + veh->m_w / 2;
	/* Reciprocals: the blocks multiply (within an ulp of ev_backward_eval's divisions). */
	k.r_eta_d = 1 / veh->eta_d;
	k.r_eta_m = 1 / veh->eta_m;
	k.r_eta_mmc = 1 / (veh->eta_m * veh->eta_mc);
	k.p_max = veh->p_motor_max;
	k.regen = veh->regen_eff;
	k.aux = aux_w;
	k.r_b = veh->r_b;
	k.four_r = 4 * veh->r_b;
	k.iq = 1 / veh->q_pack;
	while (i < to) {
		size_t m = to - i < B ? to - i : B, j;
		struct ev_energy keep;

		if (!exact) {
			double pad[5][B];
			const double *pv, *pa, *psb, *pcb, *pdt;
			struct fseg g;
			struct fsum o;

			if (m == B) {
				pv = tr->v + i;
				pa = tr->a + i;
				psb = tr->sin_b + i;
				pcb = tr->cos_b + i;
				pdt = tr->dt + i;
			} else {
				/* A short last block: zero-length padding steps add nothing. */
				for (j = 0; j < B; j++) {
					pad[0][j] = j < m ? tr->v[i + j] : 0;
					pad[1][j] = j < m ? tr->a[i + j] : 0;
					pad[2][j] = j < m ? tr->sin_b[i + j] : 0;
					pad[3][j] = j < m ? tr->cos_b[i + j] : 1;
					pad[4][j] = j < m ? tr->dt[i + j] : 0;
				}
				pv = pad[0];
				pa = pad[1];
				psb = pad[2];
				pcb = pad[3];
				pdt = pad[4];
			}
			find_seg(veh, e->soc, &g);
			if (e->soc < 1 - SOC_FULL_MARGIN &&
			    fn(&k, &g, pv, pa, psb, pcb, pdt, e->soc, &o, ob) == 0 &&
			    !(o.e_bn > 0 && e->e_bn + o.e_bn >= e_limit - 1e-9 * fabs(e_limit))) {
				commit(e, &o, m, bd);
				if (p_bn != NULL)
					memcpy(p_bn + i, obuf, m * sizeof *p_bn);
				if (soc != NULL)
					memcpy(soc + i, obuf + B, m * sizeof *soc);
				st->blocks++;
				st->iterations += o.iters;
				st->infeasible_motor += (long)o.inf_motor;
				i += m;
				continue;
			}
		}
		/* Step by step, exactly as the library's loop. */
		keep = *e;
		for (j = 0; j < m; j++) {
			size_t n = i + j;
			struct ev_bstep s;
			int why;

			ev_backward_eval_trig(veh, tr->v[n], tr->a[n], tr->sin_b[n], tr->cos_b[n],
			    e->soc, aux_w, &s);
			why = s.infeasible;
			if (s.p_bn > 0 && e->e_bn + s.p_bn * tr->dt[n] >= e_limit) {
				if (!bd)
					copy_breakdown(e, &keep);
				return n;
			}
			ev_energy_add(e, veh, &s, tr->dt[n], tr->v[n] * tr->dt[n]);
			if (p_bn != NULL)
				p_bn[n] = s.p_bn;
			if (soc != NULL)
				soc[n] = e->soc;
			st->exact_steps++;
			st->infeasible_motor += (why & 1) != 0;
			st->infeasible_batt += (why & 2) != 0;
		}
		if (!bd)
			copy_breakdown(e, &keep);
		i += m;
	}
	return to;
}
