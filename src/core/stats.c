/* OLS by Householder QR, t and F tails, t-tests, streaming moments and slopes. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stats.h"
#include "xalloc.h"

int
ols_fit(const double *x, const double *y, int n, int p, struct ols_fit *f,
    double *resid, double *lev, struct ev_err *err)
{
	double *a, *qty, rinv[OLS_MAXP][OLS_MAXP], ymean = 0, rn1 = 0, rin1 = 0;
	int i, j, k;

	memset(f, 0, sizeof *f);
	if (p < 1 || p > OLS_MAXP)
		return ev_err_set(err, "regression: %d coefficients (1 to %d supported)", p,
		    OLS_MAXP);
	if (n <= p)
		return ev_err_set(err, "regression: %d observations for %d coefficients "
		    "(need more observations than coefficients)", n, p);
	f->n = n;
	f->p = p;
	f->df = n - p;
	/* Column-major copy: Householder reflections work down columns. */
	a = xmalloc(sizeof *a * (size_t)n * (size_t)p);
	qty = xmalloc(sizeof *qty * (size_t)n);
	for (i = 0; i < n; i++) {
		for (j = 0; j < p; j++)
			a[(size_t)j * n + i] = x[(size_t)i * p + j];
		qty[i] = y[i];
	}
	for (k = 0; k < p; k++) {
		double *c = a + (size_t)k * n, norm = 0, alpha, vtv, scale = 0;

		for (i = k; i < n; i++)
			scale = fmax(scale, fabs(c[i]));
		if (scale == 0) {
			free(a);
			free(qty);
			return ev_err_set(err, "regression: explanatory column %d is all zero "
			    "(collinear variables)", k);
		}
		for (i = k; i < n; i++)
			norm += (c[i] / scale) * (c[i] / scale);
		norm = scale * sqrt(norm);
		alpha = c[k] > 0 ? -norm : norm;
		/* v = c - alpha e_k, stored in place of c[k..]; R_kk = alpha. */
		c[k] -= alpha;
		vtv = 0;
		for (i = k; i < n; i++)
			vtv += c[i] * c[i];
		for (j = k + 1; j <= p; j++) {
			double *d = j < p ? a + (size_t)j * n : qty, s = 0;

			for (i = k; i < n; i++)
				s += c[i] * d[i];
			s = 2 * s / vtv;
			for (i = k; i < n; i++)
				d[i] -= s * c[i];
		}
		f->r[k][k] = alpha;
		for (j = k + 1; j < p; j++)
			f->r[k][j] = a[(size_t)j * n + k];
	}
	/* Condition number of R in the 1-norm, from R and its triangular inverse. */
	memset(rinv, 0, sizeof rinv);
	for (k = 0; k < p; k++) {
		/* Solve R z = e_k. */
		for (i = p - 1; i >= 0; i--) {
			double s = i == k ? 1 : 0;

			for (j = i + 1; j < p; j++)
				s -= f->r[i][j] * rinv[j][k];
			rinv[i][k] = s / f->r[i][i];
		}
	}
	for (j = 0; j < p; j++) {
		double s1 = 0, s2 = 0;

		for (i = 0; i < p; i++) {
			s1 += fabs(f->r[i][j]);
			s2 += fabs(rinv[i][j]);
		}
		rn1 = fmax(rn1, s1);
		rin1 = fmax(rin1, s2);
	}
	f->cond = rn1 * rin1;
	if (!(f->cond < 1e12)) {
		free(a);
		free(qty);
		return ev_err_set(err, "regression: the explanatory variables are collinear "
		    "(condition number %.3g > 1e12)", f->cond);
	}
	for (i = p - 1; i >= 0; i--) {
		double s = qty[i];

		for (j = i + 1; j < p; j++)
			s -= f->r[i][j] * f->beta[j];
		f->beta[i] = s / f->r[i][i];
	}
	/* Residuals from the data (not from Q'y), and the sums of squares. */
	for (i = 0; i < n; i++)
		ymean += y[i];
	ymean /= n;
	for (i = 0; i < n; i++) {
		double yh = 0, e;

		for (j = 0; j < p; j++)
			yh += x[(size_t)i * p + j] * f->beta[j];
		e = y[i] - yh;
		if (resid)
			resid[i] = e;
		f->sse += e * e;
		f->sst += (y[i] - ymean) * (y[i] - ymean);
		if (lev)
			lev[i] = ols_leverage(f, x + (size_t)i * p);
	}
	f->rmse = sqrt(f->sse / f->df);
	f->r2 = f->sst > 0 ? 1 - f->sse / f->sst : 1;
	f->r2_adj = f->sst > 0 ? 1 - (f->sse / f->df) / (f->sst / (n - 1)) : 1;
	for (j = 0; j < p; j++) {
		double v = 0;

		/* diag (X'X)^-1 = diag R^-1 R^-T: the squared row norms of R^-1. */
		for (k = 0; k < p; k++)
			v += rinv[j][k] * rinv[j][k];
		f->se[j] = f->rmse * sqrt(v);
		f->t[j] = f->se[j] > 0 ? f->beta[j] / f->se[j] : INFINITY;
		f->pval[j] = f->se[j] > 0 ? st_t_p2(f->t[j], f->df) : 0;
	}
	if (p > 1 && f->sse > 0) {
		f->f_stat = ((f->sst - f->sse) / (p - 1)) / (f->sse / f->df);
		f->f_p = st_f_p(f->f_stat, p - 1, f->df);
	}
	free(a);
	free(qty);
	return 0;
}

double
ols_leverage(const struct ols_fit *f, const double *x0)
{
	double z[OLS_MAXP], h = 0;
	int i, j;

	if (f->p == 4) {
		/* The DTE regression's size, unrolled: the same operations in the same order. */
		const double (*r)[OLS_MAXP] = f->r;
		double z0, z1, z2, z3;

		z0 = x0[0] / r[0][0];
		z1 = (x0[1] - r[0][1] * z0) / r[1][1];
		z2 = (x0[2] - r[0][2] * z0 - r[1][2] * z1) / r[2][2];
		z3 = (x0[3] - r[0][3] * z0 - r[1][3] * z1 - r[2][3] * z2) / r[3][3];
		return 0 + z0 * z0 + z1 * z1 + z2 * z2 + z3 * z3;
	}
	/* Solve R' z = x0 (forward substitution); h = z'z. */
	for (i = 0; i < f->p; i++) {
		double s = x0[i];

		for (j = 0; j < i; j++)
			s -= f->r[j][i] * z[j];
		z[i] = s / f->r[i][i];
		h += z[i] * z[i];
	}
	return h;
}

double
ols_cook(const struct ols_fit *f, const double *resid, const double *lev, double *cook)
{
	double s2 = f->sse / f->df, sum = 0;
	int i;

	for (i = 0; i < f->n; i++) {
		double h = lev[i], om = 1 - h;

		cook[i] = om > 0 && s2 > 0 ?
		    resid[i] * resid[i] / (f->p * s2) * h / (om * om) : 0;
		sum += cook[i];
	}
	return sum / f->n;
}

double
st_lgamma(double x)
{
	/* Lanczos, g = 7, n = 9 (relative error about 1e-15). */
	static const double c[9] = {
		0.99999999999980993, 676.5203681218851, -1259.1392167224028,
		771.32342877765313, -176.61502916214059, 12.507343278686905,
		-0.13857109526572012, 9.9843695780195716e-6, 1.5056327351493116e-7
	};
	double s, t;
	int i;

	if (x < 0.5)	/* reflection */
		return log(M_PI / fabs(sin(M_PI * x))) - st_lgamma(1 - x);
	x -= 1;
	s = c[0];
	for (i = 1; i < 9; i++)
		s += c[i] / (x + i);
	t = x + 7.5;
	return 0.5 * log(2 * M_PI) + (x + 0.5) * log(t) - t + log(s);
}

/* Continued fraction of I_x(a, b) by the modified Lentz method. */
static double
betacf(double x, double a, double b)
{
	const double tiny = 1e-300;
	double qab = a + b, qap = a + 1, qam = a - 1, c = 1, d, h;
	int m;

	d = 1 - qab * x / qap;
	if (fabs(d) < tiny)
		d = tiny;
	d = 1 / d;
	h = d;
	for (m = 1; m <= 10000; m++) {
		double m2 = 2.0 * m, aa, del;

		aa = m * (b - m) * x / ((qam + m2) * (a + m2));
		d = 1 + aa * d;
		if (fabs(d) < tiny)
			d = tiny;
		c = 1 + aa / c;
		if (fabs(c) < tiny)
			c = tiny;
		d = 1 / d;
		h *= d * c;
		aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
		d = 1 + aa * d;
		if (fabs(d) < tiny)
			d = tiny;
		c = 1 + aa / c;
		if (fabs(c) < tiny)
			c = tiny;
		d = 1 / d;
		del = d * c;
		h *= del;
		if (fabs(del - 1) < 1e-16)
			break;
	}
	return h;
}

double
st_betainc(double x, double a, double b)
{
	double lbt;

	if (x <= 0)
		return 0;
	if (x >= 1)
		return 1;
	lbt = st_lgamma(a + b) - st_lgamma(a) - st_lgamma(b) + a * log(x) +
	    b * log1p(-x);
	/* The fraction converges fast for x < (a + 1) / (a + b + 2); else use symmetry. */
	if (x < (a + 1) / (a + b + 2))
		return exp(lbt) * betacf(x, a, b) / a;
	return 1 - exp(lbt) * betacf(1 - x, b, a) / b;
}

double
st_t_p2(double t, double df)
{
	if (!isfinite(t))
		return 0;
	/* P(|T| >= t) = I_{df/(df+t^2)}(df/2, 1/2). */
	return st_betainc(df / (df + t * t), df / 2, 0.5);
}

double
st_f_p(double f, double d1, double d2)
{
	if (f <= 0)
		return 1;
	if (!isfinite(f))
		return 0;
	return st_betainc(d2 / (d2 + d1 * f), d2 / 2, d1 / 2);
}

double
st_t_quantile(double q, double df)
{
	double lo = 0, hi = 1, want;
	int i;

	if (q == 0.5)
		return 0;
	if (q < 0.5)
		return -st_t_quantile(1 - q, df);
	want = 2 * (1 - q);	/* two-sided tail at the quantile */
	while (st_t_p2(hi, df) > want && hi < 1e12)
		hi *= 2;
	for (i = 0; i < 200 && hi - lo > 1e-14 * hi; i++) {
		double mid = 0.5 * (lo + hi);

		if (st_t_p2(mid, df) > want)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

void
st_push(struct st_moments *m, double x)
{
	double d;

	m->n += 1;
	d = x - m->mean;
	m->mean += d / m->n;
	m->m2 += d * (x - m->mean);
}

double
st_var(const struct st_moments *m)
{
	return m->n > 1 ? m->m2 / (m->n - 1) : 0;
}

double
st_sd(const struct st_moments *m)
{
	return sqrt(st_var(m));
}

void
st_slope_push(struct st_slope *s, double x, double y)
{
	double dx, dy;

	s->n += 1;
	dx = x - s->mx;
	dy = y - s->my;
	s->mx += dx / s->n;
	s->my += dy / s->n;
	s->sxx += dx * (x - s->mx);
	s->syy += dy * (y - s->my);
	s->sxy += dx * (y - s->my);
}

int
st_slope_get(const struct st_slope *s, double *b, double *se)
{
	double sse;

	if (s->n < 3 || s->sxx <= 0)
		return -1;
	*b = s->sxy / s->sxx;
	sse = s->syy - *b * s->sxy;
	if (sse < 0)
		sse = 0;
	*se = sqrt(sse / (s->n - 2) / s->sxx);
	return 0;
}

double
st_slopes_differ_p(const struct st_slope *a, const struct st_slope *b)
{
	double ba, sa, bb, sb, t;

	if (st_slope_get(a, &ba, &sa) != 0 || st_slope_get(b, &bb, &sb) != 0)
		return 1;
	if (sa * sa + sb * sb <= 0)
		return ba == bb ? 1 : 0;
	t = (ba - bb) / sqrt(sa * sa + sb * sb);
	return st_t_p2(t, a->n + b->n - 4);
}

double
st_paired_t(const struct st_moments *diff, double *t)
{
	double se;

	*t = 0;
	if (diff->n < 2)
		return 1;
	se = st_sd(diff) / sqrt(diff->n);
	if (se <= 0)
		return diff->mean == 0 ? 1 : 0;
	*t = diff->mean / se;
	return st_t_p2(*t, diff->n - 1);
}

double
st_welch_t(const struct st_moments *a, const struct st_moments *b, double *t,
    double *df)
{
	double va = st_var(a) / a->n, vb = st_var(b) / b->n;

	*t = 0;
	*df = 0;
	if (a->n < 2 || b->n < 2 || va + vb <= 0)
		return 1;
	*t = (a->mean - b->mean) / sqrt(va + vb);
	*df = (va + vb) * (va + vb) /
	    (va * va / (a->n - 1) + vb * vb / (b->n - 1));
	return st_t_p2(*t, *df);
}
