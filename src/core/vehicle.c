/* Backward-looking vehicle, drivetrain, motor and battery models (thesis Ch. 2, 6.3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "motormap.h"
#include "vehicle.h"
#include "xalloc.h"

int
ev_vehicle_init(struct ev_vehicle *v, const struct ev_params *p, struct ev_err *err)
{
	int i;

	memset(v, 0, sizeof *v);
	v->m = par(p, P_MASS);
	v->m_w = par(p, P_WHEEL_MASS);
	v->r_w = par(p, P_WHEEL_RADIUS);
	v->cda = par(p, P_CDA);
	v->crr = par(p, P_CRR);
	v->rho = par(p, P_RHO);
	v->wind = par(p, P_WIND);
	v->g = par(p, P_GRAVITY);
	v->z = par(p, P_SPROCKET);
	v->eta_d = par(p, P_ETA_D);
	v->eta_m = par(p, P_ETA_M);
	v->eta_mc = par(p, P_ETA_MC);
	v->k_theta = par(p, P_K_THETA);
	v->k_tau = par(p, P_K_TAU);
	v->r_m = par(p, P_R_M);
	v->i_limit = par(p, P_I_LIMIT);
	v->p_motor_max = par(p, P_P_MOTOR_MAX);
	v->omega_max = par(p, P_MOTOR_RPM_MAX);
	v->mc_drop = (int)par(p, P_MC_ALLON) == PC_MC_ALLON_DROP;
	v->mc_vdrop = par(p, P_MC_VDROP);
	v->k_series = par(p, P_CELLS_SERIES);
	v->l_parallel = par(p, P_CELLS_PARALLEL);
	v->r_cell = par(p, P_R_CELL);
	v->r_b = v->k_series / v->l_parallel * v->r_cell;	/* eq. 2.17 */
	v->q_pack = par(p, P_CELL_CAPACITY) * v->l_parallel;
	v->soc_min = par(p, P_SOC_MIN);
	if (par(p, P_SOC_INIT) < v->soc_min)	/* the pack's usable energy would be negative */
		return ev_err_set(err, "soc_init %g %% is below soc_min %g %%: a run cannot start "
		    "below the lowest usable charge (set soc_init at or above soc_min)",
		    par(p, P_SOC_INIT) * 100, v->soc_min * 100);
	v->regen_eff = par(p, P_REGEN_EFF);
	v->aux_w = par(p, P_AUX_POWER);
	v->crr_per_degc = par(p, P_CRR_PER_DEGC);
	v->crr_t_ref = par(p, P_CRR_T_REF);
	v->rho_ambient = (int)par(p, P_RHO_SOURCE) == PC_RHO_SOURCE_AMBIENT;
	if (ev_curve_parse(p->s[P_OCV_CURVE], 0.01, 1, &v->ocv, err) != 0) {
		ev_err_prefix(err, "ocv_curve");
		return -1;
	}
	v->loss_model = (int)par(p, P_MOTOR_LOSSES) == PC_MOTOR_LOSSES_COEFFICIENTS;
	v->loss_kc = par(p, P_LOSS_KC);
	v->loss_ki = par(p, P_LOSS_KI);
	v->loss_kw = par(p, P_LOSS_KW);
	v->loss_c = par(p, P_LOSS_C);
	if (v->loss_model && p->s[P_MOTOR_MAP] != NULL && p->s[P_MOTOR_MAP][0] != '\0') {
		return ev_err_set(err, "motor_losses coefficients and motor_map %s are two "
		    "models of the same losses: unset motor_map or set motor_losses constant",
		    p->s[P_MOTOR_MAP]);
	}
	/* The curve is clamped at its ends, so its lowest point bounds every soc. */
	v->v_bn_min = INFINITY;
	for (i = 0; i < v->ocv.n; i++)
		v->v_bn_min = fmin(v->v_bn_min, v->k_series * v->ocv.y[i]);
	if (p->s[P_MOTOR_MAP] != NULL && p->s[P_MOTOR_MAP][0] != '\0') {
		struct ev_motor_map *m = xcalloc(1, sizeof *m);

		if (ev_motor_map_load(p->s[P_MOTOR_MAP], m, err) != 0) {
			free(m);
			ev_err_prefix(err, "motor_map");
			return -1;
		}
		v->map = m;
	}
	return 0;
}

void
ev_vehicle_free(struct ev_vehicle *v)
{
	if (v->map != NULL) {
		ev_motor_map_free((struct ev_motor_map *)v->map);
		free((struct ev_motor_map *)v->map);
		v->map = NULL;
	}
}

double
ev_pack_ocv(const struct ev_vehicle *v, double soc)
{
	return v->k_series * ev_curve_eval(&v->ocv, soc);
}

double
ev_pack_energy(const struct ev_vehicle *v, double soc_lo, double soc_hi)
{
	return v->q_pack * v->k_series * ev_curve_mean(&v->ocv, soc_lo, soc_hi) *
	    (soc_hi - soc_lo);
}

double
ev_road_force(const struct ev_vehicle *v, double speed, double grade)
{
	double beta = atan(grade), va = speed + v->wind;

	/* 1/2 rho CdA (v + w)^2 keeps its sign with a tail wind faster than v. */
	return 0.5 * v->rho * v->cda * va * fabs(va) +
	    v->m * v->g * v->crr * cos(beta) + v->m * v->g * sin(beta);
}

int
ev_battery_current(double vbn, double rb, double p, double *i_b)
{
	double disc;

	if (rb <= 0) {
		*i_b = p / vbn;
		return 0;
	}
	disc = vbn * vbn - 4 * rb * p;
	if (disc < 0) {
		*i_b = vbn / (2 * rb);
		return -1;
	}
	/*
	 * Eq. 2.19, I = (V - sqrt(V^2 - 4 R P)) / 2R, loses digits when 4RP << V^2;
	 * the algebraically equal 2P / (V + sqrt(...)) does not.
	 */
	*i_b = 2 * p / (vbn + sqrt(disc));
	return 0;
}

double
ev_motor_efficiency(const struct ev_vehicle *v, double tau, double omega,
    int *outside_map)
{
	double eta;
	int rc;

	if (outside_map)
		*outside_map = 0;
	if (v->map == NULL)
		return v->eta_m;
	/* Outside the table the edge value is used and the step is counted. */
	rc = ev_motor_map_eval(v->map, tau, omega, &eta, NULL);
	if (rc != 0 && outside_map)
		*outside_map = 1;
	return eta;
}

void
ev_backward_eval(const struct ev_vehicle *veh, double v, double a, double grade,
    double soc, double aux_w, struct ev_bstep *o)
{
	double beta;

	/* On the flat (every discharge) skip the trigonometry: atan(+-0) = +-0 exactly. */
	if (grade == 0) {
		ev_backward_eval_trig(veh, v, a, grade, 1, soc, aux_w, o);
		return;
	}
	beta = atan(grade);
	ev_backward_eval_trig(veh, v, a, sin(beta), cos(beta), soc, aux_w, o);
}

double
ev_motor_loss(const struct ev_vehicle *v, double tau, double omega)
{
	double w = fabs(omega);

	return v->loss_kc * tau * tau + v->loss_ki * w + v->loss_kw * w * w * w + v->loss_c;
}

/*
 * The drive with the loss model, from the wheel power on: the gear (eta_d) both
 * ways, the motor + inverter loss at the torque the motor gives or takes, and in
 * braking the share regen_eff taken by the motor, the rest by the friction brakes.
 * The loss is drawn whatever the sign of the shaft power, so a gentle braking at
 * speed can draw from the battery, and standstill draws c. At standstill the car
 * is held by its brakes: no torque.
 */
static void
drive_losses(const struct ev_vehicle *veh, double soc, struct ev_bstep *o)
{
	double tau;

	if (o->p_wheel >= 0) {
		o->p_motor_out = o->p_wheel / veh->eta_d;
		if (o->p_motor_out > veh->p_motor_max)
			o->infeasible |= EV_INFEASIBLE_MOTOR;
	} else {
		double r = soc < 1 ? veh->regen_eff : 0;

		o->p_motor_out = r * o->p_wheel * veh->eta_d;
		o->p_brake = -(1 - r) * o->p_wheel;
	}
	/* 2.12-2.13: the torque of the shaft power at the motor's speed. */
	tau = o->omega_m != 0 ? o->p_motor_out / o->omega_m : 0;
	o->tau_m = tau;
	o->loss_drive = o->p_wheel >= 0 ? o->p_motor_out - o->p_wheel :
	    o->p_motor_out - (o->p_wheel + o->p_brake);
	o->loss_motor = ev_motor_loss(veh, tau, o->omega_m);
	o->loss_ctrl = 0;
	o->p_elec = o->p_motor_out + o->loss_motor;
	o->p_regen = o->p_elec < 0 ? -o->p_elec : 0;
}

void
ev_backward_eval_trig(const struct ev_vehicle *veh, double v, double a, double sin_b,
    double cos_b, double soc, double aux_w, struct ev_bstep *o)
{
	double va = v + veh->wind, eta_m, f_aero;

	memset(o, 0, sizeof *o);
	f_aero = 0.5 * veh->rho * veh->cda * va * fabs(va);
	o->p_aero = f_aero * v;
	o->p_roll = veh->m * veh->g * veh->crr * cos_b * v;
	o->p_grade = veh->m * veh->g * sin_b * v;
	o->p_inertia = (veh->m + veh->m_w / 2) * a * v;
	o->f_w = veh->m * a + f_aero + veh->m * veh->g * veh->crr * cos_b + veh->m * veh->g * sin_b;
	o->omega_m = veh->z * v / veh->r_w;					/* 2.13 */
	o->tau_m = (veh->m_w / 2 * a + o->f_w) * veh->r_w / (veh->z * veh->eta_d);	/* 2.12 */
	o->p_wheel = o->p_aero + o->p_roll + o->p_grade + o->p_inertia;
	if (veh->loss_model) {
		drive_losses(veh, soc, o);
	} else if (o->p_wheel >= 0) {
		o->p_motor_out = o->p_wheel / veh->eta_d;
		eta_m = ev_motor_efficiency(veh, o->tau_m, o->omega_m, &o->outside_map);
		o->p_elec = o->p_motor_out / (eta_m * veh->eta_mc);		/* 2.15 */
		o->loss_drive = o->p_motor_out - o->p_wheel;
		o->loss_motor = o->p_motor_out / eta_m - o->p_motor_out;
		o->loss_ctrl = o->p_elec - o->p_motor_out / eta_m;
		if (o->p_motor_out > veh->p_motor_max)
			o->infeasible |= EV_INFEASIBLE_MOTOR;
	} else {
		/* Braking: regen_eff of it reaches the battery, the rest is lost. */
		double r = soc < 1 ? veh->regen_eff : 0;

		o->p_motor_out = o->p_wheel * veh->eta_d;
		o->p_regen = -o->p_wheel * r;
		o->p_brake = -o->p_wheel - o->p_regen;
		o->p_elec = -o->p_regen;
	}
	o->p_aux = aux_w;
	o->p_batt = o->p_elec + aux_w;
	o->v_bn = ev_pack_ocv(veh, soc);
	if (ev_battery_current(o->v_bn, veh->r_b, o->p_batt, &o->i_b) != 0)
		o->infeasible |= EV_INFEASIBLE_BATTERY;
	o->loss_batt = o->i_b * o->i_b * veh->r_b;
	o->p_bn = o->v_bn * o->i_b;						/* 2.20 */
	o->v_b = o->v_bn - o->i_b * veh->r_b;					/* 2.33 */
}

/*
 * Voltage-limited (2.35, I_m = I_b): 2.30 gives V_m = eta_mc V_b, so with 2.32
 * and 2.33, I = (eta_mc V_bn - E) / (eta_mc R_b + R_m). With the transistors'
 * drop instead (footnote 1 of Sec. 2.1.2), V_m = V_b - V_d:
 * I = (V_bn - V_d - E) / (R_b + R_m).
 */
static double
allon_current(const struct ev_vehicle *veh, double v_bn, double emf)
{
	double i_vl;

	if (veh->mc_drop)
		i_vl = (v_bn - veh->mc_vdrop - emf) / (veh->r_b + veh->r_m);
	else
		i_vl = (veh->eta_mc * v_bn - emf) / (veh->eta_mc * veh->r_b + veh->r_m);
	return i_vl < 0 ? 0 : i_vl;
}

/* The controller's power limit as a current at motor speed omega (see below). */
static double
power_current(const struct ev_vehicle *veh, double omega)
{
	return veh->k_tau * omega > 0 ? veh->p_motor_max / (veh->k_tau * omega) : INFINITY;
}

/*
 * The speed limiter: the current command falls linearly from I_limit to 0 over the
 * last 2 % below the motor's speed limit, so a run at full throttle settles just
 * under it (a hard cut would make the speed chatter about the limit).
 */

static double
speed_current(const struct ev_vehicle *veh, double omega)
{
	double f = (veh->omega_max - omega) / (EV_SPEED_BAND * veh->omega_max);

	return f >= 1 ? INFINITY : f > 0 ? f * veh->i_limit : 0;
}

void
ev_forward_motor(const struct ev_vehicle *veh, double v, double s, double soc,
    struct ev_fstep *o)
{
	double i_cl, i_vl, i_pl, i_sl, p_in;

	memset(o, 0, sizeof *o);
	o->v_bn = ev_pack_ocv(veh, soc);
	o->omega_m = veh->z * v / veh->r_w;				/* 2.13 */
	o->emf = o->omega_m / veh->k_theta;				/* 2.31 */
	i_vl = allon_current(veh, o->v_bn, o->emf);
	i_cl = fmin(fmax(s, 0), 1) * veh->i_limit;			/* 2.34 */
	/*
	 * The controller also holds the motor's shaft power to p_motor_max, the same
	 * quantity the backward model flags (p_motor_out): it lowers its current
	 * command to I = P_max / (K_tau omega) once K_tau I omega would pass P_max,
	 * a third bound in the minimum of eq. 2.29 (the constant-power region of a
	 * traction drive; the thesis' race bike never reaches it, its cap is 1000 kW).
	 * Not scaled by the throttle: a limit of the drive, not of the driver's command.
	 */
	i_pl = power_current(veh, o->omega_m);
	i_sl = speed_current(veh, o->omega_m);
	if (i_sl < i_cl && i_sl <= i_pl && i_sl < i_vl) {
		o->mode = 4;
		i_cl = i_sl;
	} else if (i_pl < i_cl && i_pl < i_vl) {
		o->mode = 3;
		i_cl = i_pl;
	} else if (i_cl < i_vl) {
		o->mode = 1;
	}
	if (o->mode != 0) {
		o->i_m = i_cl;
		o->v_m = o->emf + i_cl * veh->r_m;			/* 2.32 */
		p_in = o->v_m * o->i_m / veh->eta_mc;			/* 2.30 */
		if (ev_battery_current(o->v_bn, veh->r_b, p_in, &o->i_b) != 0) {
			/* Cannot happen below i_vl; guarded so no NaN can escape. */
			o->infeasible = 1;
			o->mode = 2;
		}
	}
	if (o->mode != 1 && o->mode != 3 && o->mode != 4) {
		o->mode = 2;
		o->i_m = i_vl;
		o->i_b = i_vl;
		o->v_m = o->emf + i_vl * veh->r_m;
	}
	o->v_b = o->v_bn - o->i_b * veh->r_b;				/* 2.33 */
	o->tau_m = veh->k_tau * o->i_m;					/* 2.22 */
	o->p_motor_out = o->tau_m * o->omega_m;
	o->f_trac = veh->z * veh->eta_d * o->tau_m / veh->r_w;
}

int
ev_beyond_full_throttle(const struct ev_vehicle *veh, const struct ev_bstep *st, double v,
    double soc)
{
	struct ev_fstep f;

	if (st->infeasible || !(st->p_wheel > 0) || !(v > 0))
		return 0;
	ev_forward_motor(veh, v, 1, soc, &f);
	return st->tau_m > f.tau_m * (1 + 1e-9) + 1e-9;
}

int
ev_forward_check(const struct ev_vehicle *veh, struct ev_err *err)
{
	double k = veh->k_tau * veh->k_theta, rpm_v = veh->k_theta * 60 / (2 * M_PI);

	/*
	 * The DC machine of Sec. 2.1.2 turns the power E I its back-EMF takes in
	 * (E = omega / K_theta, 2.31) into shaft power K_tau I omega (2.22); in SI
	 * units their ratio is K_tau K_theta, 1 for an ideal machine. Above 1 it would
	 * make energy: negative motor losses, less battery than shaft power.
	 */
	if (k > 1 + 1e-9)
		return ev_err_set(err, "k_tau %.4g Nm/A with k_theta %.4g rpm/V make a DC motor "
		    "more than 100 %% efficient (K_tau K_theta = %.4g in SI units, at most 1): "
		    "set k_tau to at most 1/k_theta = %.4g Nm/A (and i_limit for the torque), or "
		    "k_theta to at most %.4g rpm/V", veh->k_tau, rpm_v, k, 1 / veh->k_theta,
		    rpm_v / k);
	return 0;
}

double
ev_allon_voltage(const struct ev_vehicle *veh, double v_b)
{
	return veh->mc_drop ? fmax(v_b - veh->mc_vdrop, 0) : veh->eta_mc * v_b;
}

double
ev_forward_accel(const struct ev_vehicle *veh, const struct ev_fstep *f, double v,
    double grade)
{
	/* 2.24: the wheels' inertia (m_w / 2) adds to the mass being accelerated. */
	return (f->f_trac - ev_road_force(veh, v, grade)) / (veh->m + veh->m_w / 2);
}

double
ev_backward_interval(const struct ev_vehicle *veh, double v0, double v1, double dt,
    double grade, double soc, double aux_w, struct ev_bstep *out)
{
	double vm = 0.5 * (v0 + v1);

	ev_backward_eval(veh, vm, (v1 - v0) / dt, grade, soc, aux_w, out);
	return vm * dt;
}

void
ev_energy_start(struct ev_energy *e, double soc)
{
	memset(e, 0, sizeof *e);
	e->soc = soc;
	e->p_bn_peak = -INFINITY;
	e->p_bn_min = INFINITY;
}

void
ev_energy_add(struct ev_energy *e, const struct ev_vehicle *veh,
    const struct ev_bstep *s, double dt, double dx)
{
	e->t += dt;
	e->x += dx;
	e->e_bn += s->p_bn * dt;
	e->e_aero += s->p_aero * dt;
	e->e_roll += s->p_roll * dt;
	e->e_grade += s->p_grade * dt;
	e->e_inertia += s->p_inertia * dt;
	e->e_drive += s->loss_drive * dt;
	e->e_motor += s->loss_motor * dt;
	e->e_ctrl += s->loss_ctrl * dt;
	e->e_brake += s->p_brake * dt;
	e->e_regen += s->p_regen * dt;
	e->e_batt += s->loss_batt * dt;
	e->e_aux += s->p_aux * dt;
	e->soc -= s->i_b * dt / veh->q_pack;
	if (s->p_bn > e->p_bn_peak)
		e->p_bn_peak = s->p_bn;
	if (s->p_bn < e->p_bn_min)
		e->p_bn_min = s->p_bn;
	e->steps++;
	e->infeasible += s->infeasible != 0;
	e->outside_map += s->outside_map;
}

double
ev_energy_sum(const struct ev_energy *e)
{
	/*
	 * Wheel energy (aero + roll + grade + inertia, braking steps included) plus the
	 * traction conversion losses, the friction-brake loss, the battery's internal
	 * loss and the auxiliary load: what the cells delivered.
	 */
	return e->e_aero + e->e_roll + e->e_grade + e->e_inertia + e->e_drive +
	    e->e_motor + e->e_ctrl + e->e_brake + e->e_batt + e->e_aux;
}

void
ev_auxmodel_init(struct ev_auxmodel *m, const struct ev_params *p)
{
	m->base = par(p, P_AUX_POWER);
	m->heat = par(p, P_AUX_PER_DEGC);
	/* v: the cooling slope is the heating slope (aux.per_degc_cool is not read). */
	m->cool = par(p, P_AUX_SHAPE) == PC_AUX_SHAPE_TWO_SLOPE ? par(p, P_AUX_PER_DEGC_COOL) :
	    m->heat;
	m->t_comfort = par(p, P_AUX_T_COMFORT);
}

double
ev_aux_climate(double heat, double cool, double t_comfort, double temp)
{
	/*
	 * One product either side: with heat == cool this is exactly the V's
	 * k |T - t_c| (the negation inside fabs is exact), so a v vehicle's numbers
	 * do not depend on this function having two slopes.
	 */
	return (temp < t_comfort ? heat : cool) * fabs(temp - t_comfort);
}

double
ev_aux_power(const struct ev_auxmodel *m, double temp)
{
	return m->base + ev_aux_climate(m->heat, m->cool, m->t_comfort, temp);
}

double
ev_air_density(double t, double h)
{
	/* ISA troposphere: p0 101325 Pa, lapse 6.5 K/km from 288.15 K; R 287.05 J/(kg K). */
	double p = 101325 * pow(1 - 2.25577e-5 * h, 5.25588);

	return p / (287.05 * (t + 273.15));
}

int
ev_vehicle_at_ambient(const struct ev_vehicle *veh, double t, double h,
    struct ev_vehicle *out)
{
	int crr = veh->crr_per_degc != 0, rho = veh->rho_ambient && isfinite(h);

	if (!isfinite(t) || (!crr && !rho))
		return 0;
	*out = *veh;
	if (crr)
		out->crr = veh->crr * fmax(0, 1 + veh->crr_per_degc * (veh->crr_t_ref - t));
	if (rho)
		out->rho = ev_air_density(t, h);
	return 1;
}
