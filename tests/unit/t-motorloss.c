/*
 * Unit tests of the motor + inverter loss model (motor_losses coefficients):
 * P_loss = k_c T^2 + k_i w + k_w w^3 + C at motor torque T and speed w, checked on
 * hand-computed steps (traction, regeneration, standstill), its limits, its
 * refusals, and the fast kernel's fall-back to the step path.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fastloop.h"
#include "params.h"
#include "tap.h"
#include "tparams.h"
#include "vehicle.h"

/*
 * The default (ttzero2011) vehicle with a flat OCV and the loss model
 * k_c 0.02 W/Nm^2, k_i 0.5 Ws/rad, k_w 1e-6 Ws^3/rad^3, C 150 W, regen_eff 0.7.
 */
static void
loss_params(struct ev_params *p)
{
	params_init(p);
	setp(p, P_OCV_CURVE, "0:3.3");
	setp(p, P_MOTOR_LOSSES, "coefficients");
	setp(p, P_LOSS_KC, "0.02");
	setp(p, P_LOSS_KI, "0.5");
	setp(p, P_LOSS_KW, "1e-6");
	setp(p, P_LOSS_C, "150");
	setp(p, P_REGEN_EFF, "0.7");
}

static double
bsum(const struct ev_bstep *s)
{
	return s->p_aero + s->p_roll + s->p_grade + s->p_inertia + s->loss_drive +
	    s->loss_motor + s->loss_ctrl + s->p_brake;
}

static void
test_steps(void)
{
	struct ev_params p;
	struct ev_vehicle v;
	struct ev_bstep s;
	struct ev_err e;
	double m = 311, mw = 20, rw = 0.315, z = 3.3125, g = 9.81, om, fw, pw, pmo, tau;

	loss_params(&p);
	ok(ev_vehicle_init(&v, &p, &e) == 0, "vehicle with the loss model");

	/* Traction, 20 m/s, +0.5 m/s^2, flat. */
	ev_backward_eval(&v, 20, 0.5, 0, 0.9, 0, &s);
	fw = m * 0.5 + 0.5 * 1.225 * 0.41 * 400 + m * g * 0.025;	/* 332.22275 N */
	pw = (mw / 2 * 0.5 + fw) * 20;					/* 6744.455 W */
	pmo = pw / 0.95;
	om = z * 20 / rw;						/* 210.317 rad/s */
	tau = pmo / om;							/* 33.756 N m */
	near_rel(s.p_wheel, 6744.455, 1e-12, "traction: wheel power 6744.455 W");
	near_rel(s.omega_m, om, 1e-12, "traction: motor speed z v / r_w = 210.317 rad/s");
	near_rel(s.tau_m, tau, 1e-12, "traction: motor torque 33.756 N m (= eq. 2.12)");
	near_rel(s.tau_m, (mw / 2 * 0.5 + fw) * rw / (z * 0.95), 1e-12,
	    "traction: the torque is eq. 2.12's");
	near_rel(s.loss_motor, 0.02 * tau * tau + 0.5 * om + 1e-6 * om * om * om + 150, 1e-12,
	    "traction: loss k_c T^2 + k_i w + k_w w^3 + C");
	near(s.loss_motor, 287.2508242, 1e-6, "traction: loss 287.2508 W (22.79 + 105.16 + 9.30 + 150)");
	near(s.p_elec, 7386.6771400, 1e-6, "traction: electrical power 7386.677 W");
	near(s.loss_ctrl, 0, 0, "traction: no separate controller loss (the coefficients include it)");
	near_rel(bsum(&s), s.p_elec, 1e-12, "traction: the breakdown adds up to P_elec");

	/* Regeneration, 20 m/s, -2 m/s^2: the motor takes 0.7 of it through the gear. */
	ev_backward_eval(&v, 20, -2, 0, 0.9, 0, &s);
	fw = m * -2 + 0.5 * 1.225 * 0.41 * 400 + m * g * 0.025;
	pw = (mw / 2 * -2 + fw) * 20;					/* -9305.545 W */
	pmo = 0.7 * pw * 0.95;						/* -6188.187 W */
	tau = pmo / om;
	near_rel(s.p_wheel, -9305.545, 1e-12, "regen: wheel power -9305.545 W");
	near_rel(s.p_motor_out, pmo, 1e-12, "regen: shaft power 0.7 x 0.95 x wheel = -6188.19 W");
	near_rel(s.tau_m, -29.42307983, 1e-9, "regen: motor torque -29.423 N m");
	near_rel(s.loss_motor, 0.02 * tau * tau + 0.5 * om + 1e-6 * om * om * om + 150, 1e-12,
	    "regen: the same loss formula at the braking torque");
	near(s.p_elec, -5906.4112788, 1e-6, "regen: losses subtract: -6188.19 + 281.78 = -5906.41 W");
	near(s.p_regen, 5906.4112788, 1e-6, "regen: 5906.41 W returned to the battery");
	near(s.p_brake, 0.3 * 9305.545, 1e-9, "regen: friction brakes take 0.3 = 2791.66 W");
	near_rel(s.loss_drive, 0.7 * 9305.545 * 0.05, 1e-12, "regen: gear loss 0.7 x 5 %%");
	near_rel(bsum(&s), s.p_elec, 1e-12, "regen: the breakdown adds up to P_elec");
	ok(s.i_b < 0, "regen: the pack is charged");

	/* A full pack takes no regeneration: friction brakes only, losses still drawn. */
	ev_backward_eval(&v, 20, -2, 0, 1, 0, &s);
	near(s.p_elec, 0.5 * om + 1e-6 * om * om * om + 150, 1e-9,
	    "full pack: no torque, the speed losses and C are drawn");
	near(s.p_regen, 0, 0, "full pack: nothing returned");

	/* Standstill on a 5 % grade (held by the brakes): C only. */
	ev_backward_eval(&v, 0, 0, 0.05, 0.9, 0, &s);
	near(s.p_elec, 150, 0, "standstill: P_elec = C = 150 W exactly");
	near(s.tau_m, 0, 0, "standstill: no motor torque");

	/* Gentle braking at speed: the losses exceed what is recovered. */
	ev_backward_eval(&v, 20, -0.6, 0, 0.9, 0, &s);
	ok(s.p_wheel < 0 && s.p_elec > 0 && s.p_regen == 0,
	    "gentle braking: wheel %.0f W, drive draws %.1f W, nothing returned", s.p_wheel,
	    s.p_elec);
	ev_vehicle_free(&v);

	/* All coefficients zero and a lossless gear: P_elec = P_wheel both ways. */
	setp(&p, P_LOSS_KC, "0");
	setp(&p, P_LOSS_KI, "0");
	setp(&p, P_LOSS_KW, "0");
	setp(&p, P_LOSS_C, "0");
	setp(&p, P_ETA_D, "1");
	setp(&p, P_REGEN_EFF, "1");
	vehicle(&p, &v);
	ev_backward_eval(&v, 15, 1, 0.02, 0.5, 0, &s);
	near_rel(s.p_elec, s.p_wheel, 1e-15, "lossless limit, traction: P_elec = P_wheel");
	ev_backward_eval(&v, 15, -1.5, 0, 0.5, 0, &s);
	near_rel(s.p_elec, s.p_wheel, 1e-15, "lossless limit, braking: P_elec = P_wheel");
	ev_vehicle_free(&v);
	params_free(&p);
}

/* With motor_losses constant (the default) the coefficients change nothing. */
static void
test_constant_default(void)
{
	struct ev_params p, q;
	struct ev_vehicle v, w;
	struct ev_bstep s, t;
	struct ev_err e;

	params_init(&p);
	setp(&p, P_OCV_CURVE, "0:3.3");
	setp(&p, P_REGEN_EFF, "0.7");
	ok(par(&p, P_MOTOR_LOSSES) == PC_MOTOR_LOSSES_CONSTANT, "motor_losses defaults to constant");
	params_init(&q);
	params_copy(&q, &p);
	setp(&q, P_LOSS_KC, "0.02");
	setp(&q, P_LOSS_C, "150");
	vehicle(&p, &v);
	vehicle(&q, &w);
	ev_backward_eval(&v, 20, 0.5, 0.05, 0.9, 100, &s);
	ev_backward_eval(&w, 20, 0.5, 0.05, 0.9, 100, &t);
	ok(memcmp(&s, &t, sizeof s) == 0, "constant: coefficients ignored, traction step identical");
	near_rel(s.p_elec, s.p_wheel / (0.95 * 0.90 * 0.95), 1e-12,
	    "constant: P_elec = P_wheel / (eta_d eta_m eta_mc)");
	ev_backward_eval(&w, 20, -2, 0, 0.9, 0, &t);
	near_rel(t.p_elec, 0.7 * t.p_wheel, 1e-12, "constant: regen_eff of the braking power");
	ev_vehicle_free(&v);
	ev_vehicle_free(&w);

	/* Two models of one loss are refused. */
	setp(&q, P_MOTOR_LOSSES, "coefficients");
	setp(&q, P_MOTOR_MAP, "some-map.csv");
	ok(ev_vehicle_init(&w, &q, &e) == -1 && strstr(e.msg, "motor_map") != NULL,
	    "loss model with a motor map refused: %s", e.msg);
	params_free(&q);
	params_free(&p);
}

/* The fast kernel evaluates a loss-model vehicle step by step, to the same bits. */
static void
test_fastloop_fallback(void)
{
	struct ev_params p;
	struct ev_vehicle v;
	struct ev_fast_trace tr;
	struct ev_fast_stats st;
	struct ev_energy fast, slow;
	struct ev_bstep s;
	size_t i, n = 600;

	loss_params(&p);
	vehicle(&p, &v);
	ev_fast_trace_init(&tr);
	for (i = 0; i < n; i++) {
		double v0 = 10 + 8 * sin(0.05 * i), v1 = 10 + 8 * sin(0.05 * (i + 1));

		ev_fast_trace_push_interval(&tr, v0, v1, 1, 0.01 * cos(0.02 * i));
	}
	memset(&st, 0, sizeof st);
	ev_energy_start(&fast, 0.9);
	ev_fast_run(&v, &tr, 0, n, 200, INFINITY, EV_FAST_BREAKDOWN, &fast, &st);
	ev_energy_start(&slow, 0.9);
	for (i = 0; i < n; i++) {
		double v0 = 10 + 8 * sin(0.05 * i), v1 = 10 + 8 * sin(0.05 * (i + 1));
		double dx = ev_backward_interval(&v, v0, v1, 1, 0.01 * cos(0.02 * i), slow.soc,
		    200, &s);

		ev_energy_add(&slow, &v, &s, 1, dx);
	}
	ok(st.blocks == 0 && st.exact_steps == (long)n,
	    "fast kernel: all %ld steps done by the step path (blocks %ld)", st.exact_steps,
	    st.blocks);
	near_rel(fast.e_bn, slow.e_bn, 1e-12, "fast kernel: the step path's energy, %.6g J",
	    slow.e_bn);
	near_rel(fast.e_motor, slow.e_motor, 1e-12, "fast kernel: the same motor losses");
	near_rel(ev_energy_sum(&slow), slow.e_bn, 1e-9, "loss model: the breakdown sums to e_bn");
	ok(slow.e_motor > 150.0 * n, "loss model: motor losses above C x time (%.0f J)",
	    slow.e_motor);
	ev_fast_trace_free(&tr);
	ev_vehicle_free(&v);
	params_free(&p);
}

int
main(void)
{
	test_steps();
	test_constant_default();
	test_fastloop_fallback();
	return tap_done();
}
