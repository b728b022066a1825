/*
 * The vehicle, drivetrain, motor/controller and battery models of thesis Chapter 2
 * and Section 6.3, for backward-looking (speed in) evaluation. SI units throughout.
 * struct ev_vehicle is compiled once from the parameter registry so inner loops
 * never look anything up by name.
 */
#ifndef EV_VEHICLE_H
#define EV_VEHICLE_H

#include <math.h>

#include "curve.h"
#include "err.h"
#include "params.h"

/* The speed limiter's band: the last 2 % below the motor speed limit (vehicle.c). */
#define EV_SPEED_BAND 0.02

struct ev_motor_map;	/* motormap.c: efficiency over torque x speed */

struct ev_vehicle {
	/* vehicle and road (eq. 2.2) */
	double m, m_w, r_w, cda, crr, rho, wind, g;
	/* drivetrain (2.9-2.13), motor and controller (2.14, 2.22-2.35) */
	double z, eta_d, eta_m, eta_mc;
	double k_theta;		/* (rad/s)/V */
	double k_tau;		/* N m/A */
	double r_m, i_limit, p_motor_max;
	double omega_max;	/* motor speed limit, rad/s */
	int mc_drop;		/* 100% duty: 0 V_m = eta_mc V_b (2.30), 1 V_m = V_b - mc_vdrop */
	double mc_vdrop;	/* V */
	const struct ev_motor_map *map;	/* NULL: constant eta_m */
	/*
	 * motor_losses coefficients: the motor + inverter loss is
	 * kc T^2 + ki |w| + kw |w|^3 + c (W) at motor torque T and speed w, in place
	 * of eta_m and eta_mc, and regen_eff is the share of braking the motor takes.
	 */
	int loss_model;
	double loss_kc, loss_ki, loss_kw, loss_c;
	/* battery (2.16-2.21) */
	double k_series, l_parallel, r_cell;
	double r_b;		/* pack resistance k/l R_c, ohm */
	double q_pack;		/* pack charge, C */
	double soc_min;		/* fraction */
	struct ev_curve ocv;	/* cell OCV (V) over SOC fraction */
	double v_bn_min;	/* lowest pack OCV of the curve, V */
	double regen_eff;	/* wheel-to-battery fraction of braking power */
	double aux_w;		/* constant auxiliary load, W */
	/* road load at a logged ambient temperature (ev_vehicle_at_ambient) */
	double crr_per_degc;	/* fraction of crr per degC below crr_t_ref */
	double crr_t_ref;	/* degC */
	int rho_ambient;	/* rho.source ambient */
};

/*
 * veh at ambient temperature t (degC) and elevation h (m), into out: crr times
 * 1 + crr.per_degc (crr.t_ref - t) (not below 0), and with rho.source ambient the
 * density of dry air at t and the standard-atmosphere pressure at h. out is a
 * shallow copy sharing veh's curves (never freed). A non-finite t leaves crr and
 * rho as they are, a non-finite h leaves rho. Returns 1 when out differs from veh,
 * 0 (out untouched) when not: with crr.per_degc 0 and rho.source fixed nothing
 * changes, so every number stays bit-identical.
 */
int ev_vehicle_at_ambient(const struct ev_vehicle *veh, double t, double h,
    struct ev_vehicle *out);
/* Dry air at t (degC) and the ISA pressure at elevation h (m), kg/m^3. */
double ev_air_density(double t, double h);

/*
 * The auxiliary-load model (thesis Fig. 6.13; aux.shape in params-dte.def):
 * P_a(T) = base + heat (t_comfort - T) below t_comfort, base + cool (T - t_comfort)
 * above. With aux.shape v both slopes are aux.per_degc: the V of the thesis. Every
 * place that needs P_a(T) (discharges, reach, vstar, run log, fit, aux fit) goes
 * through ev_aux_climate.
 */
struct ev_auxmodel {
	double base;		/* W: aux_power */
	double heat, cool;	/* W/degC below / above t_comfort */
	double t_comfort;	/* degC */
};
void ev_auxmodel_init(struct ev_auxmodel *m, const struct ev_params *p);
/* The climate part alone: heat or cool times |temp - t_comfort|, W. */
double ev_aux_climate(double heat, double cool, double t_comfort, double temp);
/* base + the climate part at ambient temp (degC), W. */
double ev_aux_power(const struct ev_auxmodel *m, double temp);

/* Compiles the vehicle from parameters (loads the motor map if one is named). */
int ev_vehicle_init(struct ev_vehicle *v, const struct ev_params *p, struct ev_err *err);
void ev_vehicle_free(struct ev_vehicle *v);

/* Open-circuit pack voltage V_bn at state of charge soc (fraction). */
double ev_pack_ocv(const struct ev_vehicle *v, double soc);
/* Energy the pack holds between two states of charge, J (= q k integral of OCV). */
double ev_pack_energy(const struct ev_vehicle *v, double soc_lo, double soc_hi);

/* Road load at steady speed: aero (+wind) + rolling + grade, N (eq. 2.3 with a = 0). */
double ev_road_force(const struct ev_vehicle *v, double speed, double grade);

/*
 * Battery current for a power demand p (eq. 2.18-2.19, 6.7-6.8):
 * V_bn I - I^2 R_b = p. Returns 0, or -1 when the pack cannot deliver p
 * (p > V_bn^2 / 4 R_b); then *i_b is the current of maximum power, V_bn / 2 R_b.
 * Negative p (charging) gives a negative current.
 */
int ev_battery_current(double vbn, double rb, double p, double *i_b);

/* Motor efficiency at shaft torque tau (N m) and speed omega (rad/s). */
double ev_motor_efficiency(const struct ev_vehicle *v, double tau, double omega,
    int *outside_map);

/*
 * The motor + inverter loss of the loss model at motor torque tau (N m) and speed
 * omega (rad/s), W: kc tau^2 + ki |omega| + kw |omega|^3 + c.
 */
double ev_motor_loss(const struct ev_vehicle *v, double tau, double omega);

/* One backward-looking evaluation, with its power breakdown (all W). */
struct ev_bstep {
	double f_w;		/* wheel force, eq. 2.3 */
	double tau_m, omega_m;	/* motor torque and speed, eq. 2.12-2.13 */
	double p_wheel;		/* (m_w/2 a + F_w) v: power at the wheel */
	double p_aero, p_roll, p_grade, p_inertia;	/* sum to p_wheel */
	double loss_drive, loss_motor, loss_ctrl;	/* conversion losses (traction; with
					 * the loss model also braking: loss_motor is
					 * motor + inverter, loss_ctrl 0) */
	double p_brake;		/* braking power lost (friction), >= 0 */
	double p_regen;		/* braking power returned to the battery, >= 0 */
	double p_motor_out;	/* motor shaft power */
	double p_elec;		/* power into the controller, eq. 2.15 (< 0 regenerating) */
	double p_aux;
	double p_batt;		/* p_elec + p_aux: the battery's terminal power */
	double loss_batt;	/* I^2 R_b */
	double p_bn;		/* V_bn I_b: drawn from the cells incl. losses, eq. 2.20 */
	double i_b, v_bn, v_b;	/* pack current, open-circuit and terminal voltage */
	int infeasible;		/* EV_INFEASIBLE_* bits: motor or battery cannot deliver */
	int outside_map;	/* motor map was asked outside its table */
};

#define EV_INFEASIBLE_MOTOR 0x1	/* above p_motor_max */
#define EV_INFEASIBLE_BATTERY 0x2	/* above V_bn^2 / 4 R_b */

/*
 * Evaluates the models at speed v (m/s), acceleration a (m/s^2), road grade
 * (rise/run), battery state of charge soc (fraction) and auxiliary load aux_w.
 * Never produces NaN: an infeasible demand is flagged and clamped.
 */
void ev_backward_eval(const struct ev_vehicle *veh, double v, double a, double grade,
    double soc, double aux_w, struct ev_bstep *out);
/* The same with the road angle's sine and cosine given (prepared traces, fastloop.c). */
void ev_backward_eval_trig(const struct ev_vehicle *veh, double v, double a,
    double sin_b, double cos_b, double soc, double aux_w, struct ev_bstep *out);

/*
 * The step from speed v0 to v1 over dt seconds: evaluated at the mean speed with
 * a = (v1 - v0) / dt, so the inertia term sums exactly to the change in kinetic
 * energy. Returns the distance covered, (v0 + v1) / 2 dt.
 */
double ev_backward_interval(const struct ev_vehicle *veh, double v0, double v1,
    double dt, double grade, double soc, double aux_w, struct ev_bstep *out);

/* The forward-looking DC permanent-magnet motor drive at one instant (eqs. 2.27-2.35). */
struct ev_fstep {
	double i_m, v_m;	/* motor current and voltage */
	double i_b, v_b, v_bn;	/* pack current, terminal and open-circuit voltage */
	double emf;		/* back-EMF omega / K_theta, V (eq. 2.31) */
	double omega_m, tau_m;	/* eq. 2.13, 2.22 */
	double p_motor_out;	/* tau omega, W */
	double f_trac;		/* z eta_d K_tau I_m / r_w: the first term of eq. 2.23, N */
	int mode;		/* 1 current-limited (2.34), 2 voltage-limited (2.35),
				   3 power-limited (p_motor_max), 4 speed-limited */
	int infeasible;		/* the pack could not supply the current-limited power */
};

/*
 * Solves eqs. 2.30, 2.32, 2.33 with 2.34 and again with 2.35 at speed v (m/s),
 * throttle s in [0, 1] and state of charge soc; takes the smaller motor current
 * (eq. 2.29), and no more than the current of shaft power p_motor_max, nor than
 * the speed limiter's. The controller does not regenerate: I_m >= 0.
 */
void ev_forward_motor(const struct ev_vehicle *veh, double v, double s, double soc,
    struct ev_fstep *o);

/*
 * Whether the backward step st at speed v (m/s) and state of charge soc asks more
 * torque than the forward model's full throttle gives there (the current limit,
 * the p_motor_max limit, or the back-EMF reaching the pack voltage above the top
 * speed): the forward model of Sec. 2.2 could not follow the trace there, although
 * the backward step alone allows it. 0 for steps already infeasible, braking or at
 * rest, so the two counts add up to the run's infeasible steps.
 */
int ev_beyond_full_throttle(const struct ev_vehicle *veh, const struct ev_bstep *st,
    double v, double soc);
/*
 * For skipping that check cheaply: 0 when torque tau (N m) at speed v is within
 * full throttle at every state of charge (at the lowest pack OCV of the curve),
 * or is no drive torque; 1 when it may not be. And the motor torque tau_m of
 * ev_backward_eval_trig alone (N m).
 * Inline: run cycle asks it of every step, and as calls they cost it a quarter of
 * its time.
 */
static inline int
ev_may_pass_full_throttle(const struct ev_vehicle *veh, double v, double tau)
{
	double omega, emf, r;

	if (!(tau > 0) || !(v > 0))
		return 0;
	if (tau > veh->k_tau * veh->i_limit)
		return 1;
	omega = veh->z * v / veh->r_w;
	if (tau * omega > veh->p_motor_max || omega > (1 - EV_SPEED_BAND) * veh->omega_max)
		return 1;
	/* tau <= K_tau I_vl at the lowest OCV, multiplied out (allon_current). */
	emf = omega / veh->k_theta;
	if (veh->mc_drop) {
		r = veh->r_b + veh->r_m;
		return tau * r > veh->k_tau * (veh->v_bn_min - veh->mc_vdrop - emf);
	}
	r = veh->eta_mc * veh->r_b + veh->r_m;
	return tau * r > veh->k_tau * (veh->eta_mc * veh->v_bn_min - emf);
}

static inline double
ev_backward_torque(const struct ev_vehicle *veh, double v, double a, double sin_b,
    double cos_b)
{
	double va = v + veh->wind, f_aero, f_w;

	/* The operations of ev_backward_eval_trig, in its order (2.3, 2.12). */
	f_aero = 0.5 * veh->rho * veh->cda * va * fabs(va);
	f_w = veh->m * a + f_aero + veh->m * veh->g * veh->crr * cos_b + veh->m * veh->g * sin_b;
	return (veh->m_w / 2 * a + f_w) * veh->r_w / (veh->z * veh->eta_d);
}

/*
 * Refuses DC-motor constants that cannot describe a motor: K_tau K_theta above 1
 * (SI), a machine giving more shaft power than it takes in. For the runs whose
 * energy the forward model computes (run fullthrottle).
 */
int ev_forward_check(const struct ev_vehicle *veh, struct ev_err *err);

/*
 * Motor voltage with the controller "all on" (100 % duty) at battery terminal
 * voltage v_b: eta_mc v_b (eq. 2.30 with I_m = I_b), or v_b - mc_vdrop.
 */
double ev_allon_voltage(const struct ev_vehicle *veh, double v_b);

/* Acceleration of eq. 2.24 for the drive state f at speed v and road grade. */
double ev_forward_accel(const struct ev_vehicle *veh, const struct ev_fstep *f, double v,
    double grade);

/* Running sums of a run: energies (J) and the battery's state. */
struct ev_energy {
	double t, x;		/* s, m */
	double soc;		/* fraction, tracked by charge: dsoc = -I dt / q */
	double e_bn;		/* energy drawn from the cells, J (eq. 2.21) */
	double e_aero, e_roll, e_grade, e_inertia;
	double e_drive, e_motor, e_ctrl, e_brake, e_regen, e_batt, e_aux;
	double p_bn_peak, p_bn_min;
	long steps, infeasible, outside_map;
};

void ev_energy_start(struct ev_energy *e, double soc);
/* Adds a step of dt seconds covering dx metres. */
void ev_energy_add(struct ev_energy *e, const struct ev_vehicle *veh,
    const struct ev_bstep *s, double dt, double dx);
/* The breakdown terms added up: equals e_bn up to rounding (a test checks 1e-9). */
double ev_energy_sum(const struct ev_energy *e);

#endif
