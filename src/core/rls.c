/* Recursive least squares with forgetting, in square-root information form. */
#include <math.h>
#include <string.h>

#include "rls.h"

static int
check(int p, double lambda, double tol, struct ev_err *err)
{
	if (p < 1 || p > RLS_MAXP)
		return ev_err_set(err, "rls: expected 1 to %d coefficients", RLS_MAXP);
	if (!(lambda > 0 && lambda <= 1))
		return ev_err_set(err, "rls: forgetting factor %g is not in (0, 1]", lambda);
	if (!(tol > 0))
		return ev_err_set(err, "rls: calibration tolerance must be > 0");
	return 0;
}

int
rls_init(struct rls *r, int p, double lambda, double tol, struct ev_err *err)
{
	memset(r, 0, sizeof *r);
	if (check(p, lambda, tol, err) != 0)
		return -1;
	r->p = p;
	r->lambda = lambda;
	r->tol = tol;
	return 0;
}

int
rls_init_fit(struct rls *r, const struct ols_fit *f, double lambda, double tol,
    double weight, struct ev_err *err)
{
	double a;
	int i, j;

	if (rls_init(r, f->p, lambda, tol, err) != 0)
		return -1;
	if (!(weight > f->p) || weight > f->n)
		return ev_err_set(err, "rls: prior weight %g is not in (%d, %d]", weight, f->p,
		    f->n);
	/* Data of weight w behave as the fit's n samples scaled by w / n. */
	a = weight / f->n;
	for (i = 0; i < f->p; i++) {
		double zi = 0;

		for (j = i; j < f->p; j++) {
			r->r[i][j] = f->r[i][j] * sqrt(a);
			zi += f->r[i][j] * f->beta[j];
		}
		r->z[i] = zi * sqrt(a);
	}
	r->sse = f->sse * a;
	r->w = weight;
	r->cal_w = weight;
	r->cal_hit = weight * erf(tol / (f->rmse * sqrt(2.0)));
	return 0;
}

void
rls_add(struct rls *r, const double *x, double y, double cal_weight)
{
	double row[RLS_MAXP], yy = y, sl = sqrt(r->lambda), pred = rls_predict(r, x);
	int i, j, p = r->p;

	/* The calibration sees the prediction made before this sample was known. */
	r->cal_hit *= r->lambda;
	r->cal_w *= r->lambda;
	if (isfinite(pred) && cal_weight > 0) {
		r->cal_w += cal_weight;
		if (fabs(pred - y) <= r->tol * fabs(y))
			r->cal_hit += cal_weight;
	}
	for (i = 0; i < p; i++) {
		row[i] = x[i];
		r->z[i] *= sl;
		for (j = i; j < p; j++)
			r->r[i][j] *= sl;
	}
	r->sse *= r->lambda;
	r->w = r->w * r->lambda + 1;
	r->n++;
	/* Givens rotations zero the new row against the diagonal of R. */
	for (i = 0; i < p; i++) {
		double a = r->r[i][i], b = row[i], h, c, s;

		if (b == 0)
			continue;
		h = hypot(a, b);
		c = a / h;
		s = b / h;
		r->r[i][i] = h;
		for (j = i + 1; j < p; j++) {
			double u = r->r[i][j], v = row[j];

			r->r[i][j] = c * u + s * v;
			row[j] = -s * u + c * v;
		}
		{
			double u = r->z[i];

			r->z[i] = c * u + s * yy;
			yy = -s * u + c * yy;
		}
	}
	r->sse += yy * yy;	/* what no coefficient can explain */
}

/* Rank check: a diagonal element negligible against the largest. */
static int
singular(const struct rls *r)
{
	double big = 0;
	int i;

	for (i = 0; i < r->p; i++)
		big = fmax(big, fabs(r->r[i][i]));
	for (i = 0; i < r->p; i++)
		if (!(fabs(r->r[i][i]) > 1e-12 * big))
			return 1;
	return big == 0;
}

int
rls_beta(const struct rls *r, double *beta)
{
	int i, j;

	if (singular(r))
		return -1;
	for (i = r->p - 1; i >= 0; i--) {
		double s = r->z[i];

		for (j = i + 1; j < r->p; j++)
			s -= r->r[i][j] * beta[j];
		beta[i] = s / r->r[i][i];
	}
	return 0;
}

double
rls_predict(const struct rls *r, const double *x)
{
	double beta[RLS_MAXP], y = 0;
	int j;

	if (rls_beta(r, beta) != 0)
		return NAN;
	for (j = 0; j < r->p; j++)
		y += beta[j] * x[j];
	return y;
}

double
rls_s2(const struct rls *r)
{
	return r->w > r->p ? r->sse / (r->w - r->p) : NAN;
}

/* Solves R' u = x (forward substitution): x'(R'R)^-1 x = u'u. */
static void
solve_rt(const struct rls *r, const double *x, double *u)
{
	int i, k;

	for (i = 0; i < r->p; i++) {
		double s = x[i];

		for (k = 0; k < i; k++)
			s -= r->r[k][i] * u[k];
		u[i] = s / r->r[i][i];
	}
}

double
rls_leverage(const struct rls *r, const double *x)
{
	return singular(r) ? NAN : rls_leverage_regular(r, x);
}

double
rls_leverage_regular(const struct rls *r, const double *x)
{
	double u[RLS_MAXP], h = 0;
	int i;

	if (r->p == 4) {
		/* The DTE regression's size, unrolled: the same operations in the same order. */
		const double (*q)[RLS_MAXP] = r->r;
		double u0, u1, u2, u3;

		u0 = x[0] / q[0][0];
		u1 = (x[1] - q[0][1] * u0) / q[1][1];
		u2 = (x[2] - q[0][2] * u0 - q[1][2] * u1) / q[2][2];
		u3 = (x[3] - q[0][3] * u0 - q[1][3] * u1 - q[2][3] * u2) / q[3][3];
		return 0 + u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3;
	}
	solve_rt(r, x, u);
	for (i = 0; i < r->p; i++)
		h += u[i] * u[i];
	return h;
}

int
rls_se(const struct rls *r, double *se)
{
	double s2 = rls_s2(r);
	int j;

	if (singular(r) || !isfinite(s2))
		return -1;
	for (j = 0; j < r->p; j++) {
		double e[RLS_MAXP] = { 0 };

		e[j] = 1;
		se[j] = sqrt(s2 * rls_leverage(r, e));
	}
	return 0;
}

double
rls_confidence(const struct rls *r)
{
	return r->cal_w > 0 ? r->cal_hit / r->cal_w : NAN;
}
