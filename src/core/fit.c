/*
 * Bounded Levenberg-Marquardt (fit.h). The step solves
 * (J^T J + lambda diag(J^T J)) d = -J^T r (Marquardt's scaling, so parameters of
 * very different size, a drag area and a power in watts, move alike) and is
 * projected onto the box; lambda falls on success and rises on failure.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "xalloc.h"

#define SING_TOL 1e-10	/* pivot of the unit-diagonal J^T J: below, near-singular */

int
fit_invert_sym(const double *a, int n, double *inv, double tol)
{
	double m[FIT_MAXP][2 * FIT_MAXP], d[FIT_MAXP];
	int i, j, k;

	if (n < 1 || n > FIT_MAXP)
		return -1;
	for (i = 0; i < n; i++) {
		if (!(a[i * n + i] > 0))
			return -1;
		d[i] = 1 / sqrt(a[i * n + i]);
	}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			m[i][j] = a[i * n + j] * d[i] * d[j];
			m[i][n + j] = i == j;
		}
	for (k = 0; k < n; k++) {
		int p = k;

		for (i = k + 1; i < n; i++)
			if (fabs(m[i][k]) > fabs(m[p][k]))
				p = i;
		if (fabs(m[p][k]) < tol)
			return -1;
		if (p != k)
			for (j = 0; j < 2 * n; j++) {
				double t = m[k][j];

				m[k][j] = m[p][j];
				m[p][j] = t;
			}
		for (j = 2 * n - 1; j >= k; j--)
			m[k][j] /= m[k][k];
		for (i = 0; i < n; i++) {
			double f = m[i][k];

			if (i == k || f == 0)
				continue;
			for (j = k; j < 2 * n; j++)
				m[i][j] -= f * m[k][j];
		}
	}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			inv[i * n + j] = m[i][n + j] * d[i] * d[j];
	return 0;
}

static double
sumsq(const double *r, size_t n)
{
	double s = 0;
	size_t i;

	for (i = 0; i < n; i++)
		s += r[i] * r[i];
	return s;
}

static double
clampd(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/* Forward differences, stepping inwards at an upper bound. */
static int
jacobian(const struct fit_problem *pb, const double *x, const double *r, double *jac,
    double *rt, struct ev_err *err)
{
	double xt[FIT_MAXP];
	int j;
	size_t i;

	memcpy(xt, x, sizeof(double) * pb->np);
	for (j = 0; j < pb->np; j++) {
		const struct fit_param *p = &pb->par[j];
		double h = 1e-6 * fmax(fabs(x[j]), 1e-3 * (p->hi - p->lo));

		if (x[j] + h > p->hi)
			h = -h;
		xt[j] = x[j] + h;
		if (pb->fn(xt, rt, pb->ctx, err) != 0)
			return -1;
		for (i = 0; i < pb->nr; i++)
			jac[i * pb->np + j] = (rt[i] - r[i]) / h;
		xt[j] = x[j];
	}
	return 0;
}

static void
normal_eq(const double *jac, const double *r, size_t nr, int np, double *a, double *g)
{
	size_t i;
	int j, k;

	memset(a, 0, sizeof(double) * np * np);
	memset(g, 0, sizeof(double) * np);
	for (i = 0; i < nr; i++) {
		const double *row = jac + i * np;

		for (j = 0; j < np; j++) {
			g[j] += row[j] * r[i];
			for (k = j; k < np; k++)
				a[j * np + k] += row[j] * row[k];
		}
	}
	for (j = 0; j < np; j++)
		for (k = 0; k < j; k++)
			a[j * np + k] = a[k * np + j];
}

static int
check_problem(const struct fit_problem *pb, struct ev_err *err)
{
	int j;

	if (pb->np < 1 || pb->np > FIT_MAXP)
		return ev_err_set(err, "fit: %d parameters (1 to %d can be fitted at once)",
		    pb->np, FIT_MAXP);
	if (pb->nr <= (size_t)pb->np)
		return ev_err_set(err, "fit: %zu data points for %d parameters: need more "
		    "points than parameters", pb->nr, pb->np);
	for (j = 0; j < pb->np; j++) {
		const struct fit_param *p = &pb->par[j];

		if (!isfinite(p->lo) || !isfinite(p->hi) || !(p->lo < p->hi))
			return ev_err_set(err, "fit: %s has no finite bounds", p->name);
		if (!(p->x0 >= p->lo && p->x0 <= p->hi))
			return ev_err_set(err, "fit: start %g of %s is outside [%g, %g]",
			    p->x0, p->name, p->lo, p->hi);
	}
	return 0;
}

/*
 * The parameters free to move: all but those on a bound with the descent
 * direction -g pointing out of the box (an active set), so the others are
 * solved for with the pinned ones held, not dragged by a projected joint step.
 */
static int
free_set(const struct fit_problem *pb, const double *x, const double *g, int *fr)
{
	int j, nf = 0;

	for (j = 0; j < pb->np; j++) {
		const struct fit_param *p = &pb->par[j];

		if ((x[j] <= p->lo && g[j] > 0) || (x[j] >= p->hi && g[j] < 0))
			continue;
		fr[nf++] = j;
	}
	return nf;
}

/* Minimisation proper: leaves the estimate in x, its residuals in r. */
static int
lm_iterate(const struct fit_problem *pb, double *x, double *r, double *jac,
    double *rt, struct fit_result *res, struct ev_err *err)
{
	int np = pb->np, iter, maxit = pb->max_iter > 0 ? pb->max_iter : 100;
	double ssr = sumsq(r, pb->nr), lambda = 1e-3;

	for (iter = 0; iter < maxit; iter++) {
		double a[FIT_MAXP * FIT_MAXP], g[FIT_MAXP], m[FIT_MAXP * FIT_MAXP];
		double inv[FIT_MAXP * FIT_MAXP], xn[FIT_MAXP], ssrn = ssr, dmax = 0;
		int j, k, tries, accepted = 0, fr[FIT_MAXP], nf;

		if (jacobian(pb, x, r, jac, rt, err) != 0)
			return -1;
		normal_eq(jac, r, pb->nr, np, a, g);
		nf = free_set(pb, x, g, fr);
		if (nf == 0) {		/* every parameter pinned on a bound */
			res->iters = iter + 1;
			res->converged = 1;
			break;
		}
		for (tries = 0; tries < 30 && !accepted; tries++) {
			for (j = 0; j < nf; j++)
				for (k = 0; k < nf; k++)
					m[j * nf + k] = a[fr[j] * np + fr[k]];
			for (j = 0; j < nf; j++)
				m[j * nf + j] += lambda * fmax(m[j * nf + j], 1e-300) + 1e-300;
			if (fit_invert_sym(m, nf, inv, 1e-300) != 0) {
				lambda *= 10;
				continue;
			}
			dmax = 0;
			memcpy(xn, x, sizeof(double) * np);
			for (j = 0; j < nf; j++) {
				int jj = fr[j];
				double d = 0;

				for (k = 0; k < nf; k++)
					d -= inv[j * nf + k] * g[fr[k]];
				xn[jj] = clampd(x[jj] + d, pb->par[jj].lo, pb->par[jj].hi);
				dmax = fmax(dmax, fabs(xn[jj] - x[jj]) /
				    (pb->par[jj].hi - pb->par[jj].lo));
			}
			if (pb->fn(xn, rt, pb->ctx, err) != 0)
				return -1;
			ssrn = sumsq(rt, pb->nr);
			if (ssrn <= ssr) {
				accepted = 1;
				memcpy(x, xn, sizeof(double) * np);
				memcpy(r, rt, sizeof(double) * pb->nr);
				lambda = fmax(lambda / 10, 1e-12);
			} else {
				lambda *= 10;
			}
		}
		res->iters = iter + 1;
		if (!accepted) {	/* no downhill step left: at the minimum */
			res->converged = 1;
			break;
		}
		if (ssr - ssrn <= 1e-12 * ssr || dmax < 1e-12) {
			res->converged = 1;
			break;
		}
		ssr = ssrn;
	}
	return 0;
}

static void
warn_add(struct fit_result *res, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static void
warn_add(struct fit_result *res, const char *fmt, ...)
{
	size_t len = strlen(res->warning);
	va_list ap;

	if (len > 0 && len + 2 < sizeof res->warning) {
		strcpy(res->warning + len, "; ");
		len += 2;
	}
	va_start(ap, fmt);
	vsnprintf(res->warning + len, sizeof res->warning - len, fmt, ap);
	va_end(ap);
}

/* The pair of parameters whose Jacobian columns are most nearly parallel. */
static double
most_parallel(const double *a, int np, const int *use, int *pi, int *pj)
{
	double best = -1;
	int i, j;

	for (i = 0; i < np; i++)
		for (j = i + 1; j < np; j++) {
			double c;

			if (!use[i] || !use[j])
				continue;
			c = fabs(a[i * np + j]) / sqrt(a[i * np + i] * a[j * np + j]);
			if (c > best) {
				best = c;
				*pi = i;
				*pj = j;
			}
		}
	return best;
}

/*
 * A parameter held on its bound has no SE, but it may be there because the
 * data cannot tell it from another (city trips push crr to 0 and drag up):
 * the correlations as if every parameter were free name such pairs.
 */
static void
bound_pairs(const struct fit_problem *pb, const double *a, const int *effect,
    struct fit_result *res)
{
	int np = pb->np, idx[FIT_MAXP], n = 0, i, j;
	double sub[FIT_MAXP * FIT_MAXP], inv[FIT_MAXP * FIT_MAXP];
	const char *noun = pb->data_noun ? pb->data_noun : "these data";

	for (i = 0; i < np; i++)
		if (effect[i])
			idx[n++] = i;
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			sub[i * n + j] = a[idx[i] * np + idx[j]];
	if (n < 2 || fit_invert_sym(sub, n, inv, SING_TOL) != 0)
		return;
	for (i = 0; i < n; i++)
		for (j = i + 1; j < n; j++) {
			double c = inv[i * n + j] / sqrt(inv[i * n + i] * inv[j * n + j]);

			if ((res->at_bound[idx[i]] || res->at_bound[idx[j]]) &&
			    fabs(c) > FIT_CORR_MAX) {
				res->verdict |= FIT_CORRELATED;
				warn_add(res, "%s and %s cannot be told apart from %s "
				    "(correlation %.2f with both free)", pb->par[idx[i]].name,
				    pb->par[idx[j]].name, noun, c);
			}
		}
}

/* Standard errors, correlations and the verdict at the estimate. */
static void
uncertainty(const struct fit_problem *pb, const double *jac, const double *r,
    struct fit_result *res)
{
	int np = pb->np, idx[FIT_MAXP], use[FIT_MAXP], effect[FIT_MAXP], nu = 0, i, j;
	double a[FIT_MAXP * FIT_MAXP], g[FIT_MAXP], amax = 0;
	double sub[FIT_MAXP * FIT_MAXP], inv[FIT_MAXP * FIT_MAXP];
	const char *noun = pb->data_noun ? pb->data_noun : "these data";

	normal_eq(jac, r, pb->nr, np, a, g);
	for (i = 0; i < np * np; i++)
		res->corr[i] = NAN;
	for (i = 0; i < np; i++) {
		res->se[i] = NAN;
		amax = fmax(amax, a[i * np + i]);
	}
	for (i = 0; i < np; i++) {
		use[i] = effect[i] = a[i * np + i] > 1e-20 * amax && a[i * np + i] > 0;
		if (res->at_bound[i] && use[i]) {
			use[i] = 0;
		} else if (!use[i]) {
			res->verdict |= FIT_NOEFFECT;
			warn_add(res, "%s does not change the model on %s", pb->par[i].name, noun);
		} else {
			idx[nu++] = i;
		}
	}
	bound_pairs(pb, a, effect, res);
	for (i = 0; i < nu; i++)
		for (j = 0; j < nu; j++)
			sub[i * nu + j] = a[idx[i] * np + idx[j]];
	if (nu > 0 && fit_invert_sym(sub, nu, inv, SING_TOL) != 0) {
		int pi = 0, pj = 0;
		double c = most_parallel(a, np, use, &pi, &pj);

		res->verdict |= FIT_SINGULAR;
		if (c > 0)
			warn_add(res, "%s and %s cannot be told apart from %s (their effects "
			    "are proportional: |cos| %.4f)", pb->par[pi].name,
			    pb->par[pj].name, noun, c);
		else
			warn_add(res, "the parameters cannot be told apart from %s", noun);
		return;
	}
	for (i = 0; i < nu; i++)
		res->se[idx[i]] = sqrt(res->s2 * inv[i * nu + i]);
	for (i = 0; i < nu; i++)
		for (j = 0; j < nu; j++)
			res->corr[idx[i] * np + idx[j]] = inv[i * nu + j] /
			    sqrt(inv[i * nu + i] * inv[j * nu + j]);
	for (i = 0; i < np; i++)
		for (j = i + 1; j < np; j++) {
			double c = res->corr[i * np + j];

			if (isfinite(c) && fabs(c) > FIT_CORR_MAX) {
				res->verdict |= FIT_CORRELATED;
				warn_add(res, "%s and %s cannot be told apart from %s "
				    "(correlation %.2f)", pb->par[i].name, pb->par[j].name,
				    noun, c);
			}
		}
	for (i = 0; i < np; i++) {
		double rel = res->se[i] / fabs(res->x[i]);

		if (isfinite(res->se[i]) && !(rel <= FIT_RELSE_MAX)) {
			res->verdict |= FIT_LOOSE;
			warn_add(res, "%s is poorly determined by %s (SE %.0f %% of the "
			    "estimate)", pb->par[i].name, noun,
			    isfinite(rel) ? 100 * rel : INFINITY);
		}
	}
}

/* Estimates on a bound: held there, outside the covariance. */
static void
mark_bounds(const struct fit_problem *pb, struct fit_result *res)
{
	int j;

	for (j = 0; j < pb->np; j++) {
		const struct fit_param *p = &pb->par[j];
		double tol = 1e-9 * (p->hi - p->lo);

		if (res->x[j] <= p->lo + tol || res->x[j] >= p->hi - tol) {
			res->at_bound[j] = 1;
			res->verdict |= FIT_ATBOUND;
			warn_add(res, "%s stopped at its bound %g (the data want it beyond; "
			    "no SE)", p->name, res->x[j] <= p->lo + tol ? p->lo : p->hi);
		}
	}
}

static void
groups(const struct fit_problem *pb, const double *r, struct fit_result *res)
{
	int j, ng = pb->group ? pb->ngroups : 1;
	size_t i;

	res->ngroups = ng;
	res->groups = xcalloc(ng, sizeof *res->groups);
	for (i = 0; i < pb->nr; i++) {
		int gi = pb->group ? pb->group[i] : 0;

		if (gi < 0 || gi >= ng)
			continue;
		res->groups[gi].n++;
		res->groups[gi].mean += r[i];
		res->groups[gi].rms += r[i] * r[i];
	}
	for (j = 0; j < ng; j++) {
		struct fit_group *g = &res->groups[j];

		if (g->n == 0) {
			g->mean = g->rms = NAN;
			continue;
		}
		g->mean /= g->n;
		g->rms = sqrt(g->rms / g->n);
	}
}

int
fit_run(const struct fit_problem *pb, struct fit_result *res, struct ev_err *err)
{
	double *r, *rt, *jac;
	int j, rc = -1;
	size_t n = pb->nr;

	memset(res, 0, sizeof *res);
	if (check_problem(pb, err) != 0)
		return -1;
	res->np = pb->np;
	for (j = 0; j < pb->np; j++)
		res->x[j] = pb->par[j].x0;
	r = xmalloc(n * sizeof *r);
	rt = xmalloc(n * sizeof *rt);
	jac = xmalloc(n * pb->np * sizeof *jac);
	if (pb->fn(res->x, r, pb->ctx, err) != 0)
		goto out;
	if (lm_iterate(pb, res->x, r, jac, rt, res, err) != 0)
		goto out;
	res->n = n;
	res->dof = n - pb->np;
	res->ssr = sumsq(r, n);
	res->s2 = res->ssr / res->dof;
	{
		double k = pb->np, nn = (double)n, q = res->ssr / nn;

		res->aic = nn * log(q > 0 ? q : 1e-300) + 2 * k;
		if (nn - k - 1 > 0)
			res->aic += 2 * k * (k + 1) / (nn - k - 1);
	}
	if (jacobian(pb, res->x, r, jac, rt, err) != 0)
		goto out;
	mark_bounds(pb, res);
	uncertainty(pb, jac, r, res);
	groups(pb, r, res);
	rc = 0;
out:
	free(r);
	free(rt);
	free(jac);
	if (rc != 0)
		fit_result_free(res);
	return rc;
}

void
fit_result_free(struct fit_result *res)
{
	free(res->groups);
	res->groups = NULL;
	res->ngroups = 0;
}
