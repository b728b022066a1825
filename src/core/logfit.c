/* Vehicle parameters fitted to logged trips (logfit.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "logfit.h"
#include "xalloc.h"

static const int fittable_ids[] = {
	P_CDA, P_CRR, P_CRR_PER_DEGC, P_ETA_M, P_ETA_D, P_ETA_MC, P_REGEN_EFF, P_AUX_POWER,
	P_AUX_PER_DEGC, P_AUX_T_COMFORT, P_MASS, P_LOSS_KC, P_LOSS_KI, P_LOSS_KW, P_LOSS_C,
};
const char logfit_fittable[] =
    "cda crr crr.per_degc eta_m eta_d eta_mc regen_eff aux_power aux.per_degc aux.t_comfort mass "
    "loss_kc loss_ki loss_kw loss_c";

int
ev_logfit_is_fittable(int id)
{
	size_t i;

	for (i = 0; i < sizeof fittable_ids / sizeof fittable_ids[0]; i++)
		if (fittable_ids[i] == id)
			return 1;
	return 0;
}

struct logfit_ctx {
	struct ev_params work;
	const struct ev_logmodel *m;
	int nm, np;
	const int *ids;
	double *pm;		/* scratch: modelled window powers of the longest trip */
};

/* The vehicle of parameters x (SI) into c->work, compiled. */
static int
vehicle_at(struct logfit_ctx *c, const double *x, struct ev_vehicle *veh,
    struct ev_err *err)
{
	int j;

	for (j = 0; j < c->np; j++)
		if (params_set_si(&c->work, c->ids[j], x[j], err) != 0)
			return -1;
	return ev_vehicle_init(veh, &c->work, err);
}

static int
logfit_resid(const double *x, double *r, void *ctx, struct ev_err *err)
{
	struct logfit_ctx *c = ctx;
	struct ev_vehicle veh;
	size_t k = 0, w;
	int t;

	if (vehicle_at(c, x, &veh, err) != 0)
		return -1;
	for (t = 0; t < c->nm; t++) {
		const struct ev_logmodel *m = &c->m[t];

		ev_logmodel_eval(m, &veh, &c->work, c->pm);
		for (w = 0; w < m->nw; w++)
			r[k++] = c->pm[w] - m->w[w].p_log;
	}
	ev_vehicle_free(&veh);
	return 0;
}

int
ev_logfit_compare(const struct ev_logmodel *m, const struct ev_params *p,
    struct ev_logfit_trip *t, struct ev_err *err)
{
	struct ev_vehicle veh;
	double *pm;
	size_t w;

	memset(t, 0, sizeof *t);
	if (ev_vehicle_init(&veh, p, err) != 0)
		return -1;
	pm = xmalloc(m->nw * sizeof *pm);
	t->infeasible = ev_logmodel_eval(m, &veh, p, pm);
	ev_vehicle_free(&veh);
	t->nw = m->nw;
	for (w = 0; w < m->nw; w++) {
		double d = pm[w] - m->w[w].p_log;

		t->duration_s += m->w[w].dt;
		t->e_model_J += pm[w] * m->w[w].dt;
		t->e_log_J += m->w[w].p_log * m->w[w].dt;
		t->rms_W += d * d;
	}
	t->rms_W = sqrt(t->rms_W / m->nw);
	t->mean_W = (t->e_model_J - t->e_log_J) / t->duration_s;
	free(pm);
	return 0;
}

static int
check_ids(const struct ev_params *p, const int *ids, int np, struct ev_err *err)
{
	int j, k;

	for (j = 0; j < np; j++) {
		if (!ev_logfit_is_fittable(ids[j]))
			return ev_err_set(err, "%s cannot be fitted (fittable: %s)",
			    param_table[ids[j]].name, logfit_fittable);
		for (k = 0; k < j; k++)
			if (ids[k] == ids[j])
				return ev_err_set(err, "%s is named twice",
				    param_table[ids[j]].name);
		if (par(p, P_MOTOR_LOSSES) == PC_MOTOR_LOSSES_COEFFICIENTS &&
		    (ids[j] == P_ETA_M || ids[j] == P_ETA_MC))
			return ev_err_set(err, "%s is not used while motor_losses is "
			    "coefficients (loss_kc, loss_ki, loss_kw and loss_c give the "
			    "losses): fit those, or set motor_losses constant",
			    param_table[ids[j]].name);
		if (par(p, P_MOTOR_LOSSES) != PC_MOTOR_LOSSES_COEFFICIENTS &&
		    (ids[j] == P_LOSS_KC || ids[j] == P_LOSS_KI || ids[j] == P_LOSS_KW ||
		    ids[j] == P_LOSS_C))
			return ev_err_set(err, "%s is not used while motor_losses is constant: "
			    "set motor_losses coefficients to fit the loss model",
			    param_table[ids[j]].name);
		if (ids[j] == P_ETA_M && p->s[P_MOTOR_MAP] && p->s[P_MOTOR_MAP][0])
			return ev_err_set(err, "eta_m is not used while motor_map is set "
			    "(the map gives the efficiency): unset motor_map to fit eta_m");
	}
	return 0;
}

int
ev_logfit_run(const struct ev_params *p, const struct ev_logmodel *m, int nm,
    const int *ids, int np, struct fit_result *res, struct ev_logfit_trip *trips,
    struct ev_err *err)
{
	struct fit_param fp[FIT_MAXP];
	struct logfit_ctx c = { .m = m, .nm = nm, .np = np, .ids = ids };
	struct fit_problem pb = { .np = np, .par = fp, .fn = logfit_resid, .ctx = &c,
		.ngroups = nm, .data_noun = "these trips" };
	size_t nmax = 0, k = 0, w;
	int *group, j, t, rc = -1;

	if (nm < 1)
		return ev_err_set(err, "no logs to fit to");
	if (np < 1 || np > FIT_MAXP)
		return ev_err_set(err, "%d parameters: name 1 to %d", np, FIT_MAXP);
	if (check_ids(p, ids, np, err) != 0)
		return -1;
	for (j = 0; j < np; j++) {
		fp[j].name = param_table[ids[j]].name;
		fp[j].x0 = par(p, ids[j]);
		params_bounds_si(ids[j], &fp[j].lo, &fp[j].hi);
	}
	for (t = 0; t < nm; t++) {
		pb.nr += m[t].nw;
		if (m[t].nw > nmax)
			nmax = m[t].nw;
	}
	group = xmalloc(pb.nr * sizeof *group);
	for (t = 0; t < nm; t++)
		for (w = 0; w < m[t].nw; w++)
			group[k++] = t;
	pb.group = group;
	params_init(&c.work);
	params_copy(&c.work, p);
	c.pm = xmalloc(nmax * sizeof *c.pm);
	if (fit_run(&pb, res, err) != 0)
		goto out;
	for (j = 0; j < np; j++)
		if (params_set_si(&c.work, ids[j], res->x[j], err) != 0)
			goto fail;
	for (t = 0; t < nm; t++)
		if (ev_logfit_compare(&m[t], &c.work, &trips[t], err) != 0)
			goto fail;
	rc = 0;
	goto out;
fail:
	fit_result_free(res);
out:
	free(c.pm);
	free(group);
	params_free(&c.work);
	return rc;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* Median and mean of the finite aux and ambient samples in [i0, i1). */
static int
aux_window(const struct ev_log *log, size_t i0, size_t i1, double *tmp, double *p,
    double *t)
{
	size_t i, k = 0, nt = 0;
	double st = 0;

	for (i = i0; i < i1; i++) {
		if (isfinite(log->aux_W[i]))
			tmp[k++] = log->aux_W[i];
		if (isfinite(log->ambient_C[i])) {
			st += log->ambient_C[i];
			nt++;
		}
	}
	if (k == 0 || nt == 0)
		return -1;
	qsort(tmp, k, sizeof *tmp, cmp_double);
	*p = k % 2 ? tmp[k / 2] : 0.5 * (tmp[k / 2 - 1] + tmp[k / 2]);
	*t = st / nt;
	return 0;
}

int
ev_logaux_add(struct ev_logaux *a, const struct ev_log *log, int group, double window_s,
    struct ev_err *err)
{
	size_t i0 = 0, i, before = a->n;
	double *tmp;

	if (!(log->has & LOG_HAS(LOG_AUX)))
		return ev_err_set(err, "%s has no auxiliary (heater + A/C) power channel",
		    log->name);
	if (!(log->has & LOG_HAS(LOG_AMBIENT)))
		return ev_err_set(err, "%s has no ambient temperature channel", log->name);
	tmp = xmalloc(log->n * sizeof *tmp);
	for (i = 1; i <= log->n; i++) {
		double p, t;

		if (i < log->n && log->t_s[i] - log->t_s[i0] < window_s)
			continue;
		/* The last, partial window counts if it is half a window. */
		if (i - i0 >= 2 &&
		    (i < log->n || log->t_s[i - 1] - log->t_s[i0] >= 0.5 * window_s) &&
		    aux_window(log, i0, i, tmp, &p, &t) == 0) {
			if (a->n == a->cap) {
				a->cap = a->cap ? 2 * a->cap : 256;
				a->t = xrealloc(a->t, a->cap * sizeof *a->t);
				a->p = xrealloc(a->p, a->cap * sizeof *a->p);
				a->group = xrealloc(a->group, a->cap * sizeof *a->group);
			}
			a->t[a->n] = t;
			a->p[a->n] = p;
			a->group[a->n] = group;
			a->n++;
		}
		i0 = i;
	}
	free(tmp);
	if (a->n == before)
		return ev_err_set(err, "%s: no %.0f s window with aux power and ambient "
		    "temperature", log->name, window_s);
	return 0;
}

void
ev_logaux_free(struct ev_logaux *a)
{
	free(a->t);
	free(a->p);
	free(a->group);
	memset(a, 0, sizeof *a);
}
