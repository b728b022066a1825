/* The reference: eqs. 2.3, 2.15, 2.19-2.21 per step, scalar C as a user would write it. */
#include <math.h>

#include "ref.h"

/* Pack OCV: the cell table interpolated linearly (held at the ends), times k. */
static double
ocv(const struct ev_vehicle *veh, double soc)
{
	const struct ev_curve *c = &veh->ocv;
	int lo = 0, hi = c->n - 1;

	if (c->n == 1 || soc <= c->x[0])
		return veh->k_series * c->y[0];
	if (soc >= c->x[hi])
		return veh->k_series * c->y[hi];
	while (hi - lo > 1) {
		int mid = (lo + hi) / 2;

		if (c->x[mid] <= soc)
			lo = mid;
		else
			hi = mid;
	}
	return veh->k_series * (c->y[lo] + (c->y[hi] - c->y[lo]) * (soc - c->x[lo]) /
	    (c->x[hi] - c->x[lo]));
}

void
ref_run(const struct ev_vehicle *veh, const double *v, const double *a,
    const double *sb, const double *cb, const double *dt, size_t n, double soc,
    double aux_w, struct ref_out *o)
{
	double e_bn = 0, x = 0, peak = -INFINITY;
	long inf = 0;
	size_t i;

	for (i = 0; i < n; i++) {
		double va = v[i] + veh->wind, p_wheel, p_elec, p, vbn, disc, cur;

		p_wheel = 0.5 * veh->rho * veh->cda * va * fabs(va) * v[i] +
		    veh->m * veh->g * veh->crr * cb[i] * v[i] +
		    veh->m * veh->g * sb[i] * v[i] +
		    (veh->m + veh->m_w / 2) * a[i] * v[i];
		if (p_wheel >= 0) {
			p_elec = p_wheel / veh->eta_d / (veh->eta_m * veh->eta_mc);
			if (p_wheel / veh->eta_d > veh->p_motor_max)
				inf++;
		} else {
			p_elec = soc < 1 ? p_wheel * veh->regen_eff : 0;
		}
		p = p_elec + aux_w;
		vbn = ocv(veh, soc);
		disc = vbn * vbn - 4 * veh->r_b * p;
		if (disc < 0) {
			cur = vbn / (2 * veh->r_b);
			inf++;
		} else {
			cur = 2 * p / (vbn + sqrt(disc));
		}
		e_bn += vbn * cur * dt[i];
		if (vbn * cur > peak)
			peak = vbn * cur;
		x += v[i] * dt[i];
		soc -= cur * dt[i] / veh->q_pack;
	}
	o->e_bn = e_bn;
	o->x = x;
	o->soc = soc;
	o->p_peak = peak;
	o->infeasible = inf;
}
