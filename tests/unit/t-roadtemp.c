/*
 * Unit tests of the road load at a logged ambient temperature
 * (ev_vehicle_at_ambient: crr.per_degc, crr.t_ref, rho.source), checked on
 * hand-computed values: the standard atmosphere, the linear tyre correction,
 * a backward step with both, and the defaults leaving the vehicle untouched.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "tap.h"
#include "tparams.h"
#include "vehicle.h"

static void
test_air_density(void)
{
	/* ISA sea level, 15 degC: 101325 / (287.05 * 288.15) = 1.22501 kg/m^3. */
	near(ev_air_density(15, 0), 1.225012, 1e-6, "ISA sea level at 15 degC");
	/*
	 * 520 m (Munich): p = 101325 (1 - 2.25577e-5 * 520)^5.25588 = 95232.1 Pa;
	 * at -3 degC 95232.1 / (287.05 * 270.15) = 1.22806, at 31 degC / 304.15: 1.09078.
	 */
	near(ev_air_density(-3, 520), 1.228064, 1e-6, "520 m, -3 degC");
	near(ev_air_density(31, 520), 1.090782, 1e-6, "520 m, 31 degC");
	ok(ev_air_density(-3, 520) > ev_air_density(31, 520), "cold air is denser");
}

static void
test_defaults_untouched(void)
{
	struct ev_params p;
	struct ev_vehicle v, at;

	params_init(&p);
	vehicle(&p, &v);
	memset(&at, 0x5a, sizeof at);
	ok(ev_vehicle_at_ambient(&v, -20, 500, &at) == 0,
	    "defaults (crr.per_degc 0, rho.source fixed): no change");
	ok(((unsigned char *)&at)[0] == 0x5a, "out left untouched");
	ok(v.crr_per_degc == 0 && v.crr_t_ref == 25 && !v.rho_ambient,
	    "defaults: 0 per degC, 25 degC, fixed");
	ev_vehicle_free(&v);
	params_free(&p);
}

static void
test_crr(void)
{
	struct ev_params p;
	struct ev_vehicle v, at;

	params_init(&p);
	setp(&p, P_CRR, "0.008");
	setp(&p, P_CRR_PER_DEGC, "0.8");	/* % per degC */
	vehicle(&p, &v);
	near(v.crr_per_degc, 0.008, 1e-15, "crr.per_degc 0.8 %% is 0.008 per degC");
	/* -3 degC: 0.008 (1 + 0.008 * 28) = 0.009792 */
	ok(ev_vehicle_at_ambient(&v, -3, 520, &at) == 1, "crr.per_degc set: changes");
	near(at.crr, 0.009792, 1e-12, "crr at -3 degC");
	ok(at.rho == v.rho, "rho.source fixed: rho kept");
	/* 35 degC: 0.008 (1 - 0.008 * 10) = 0.00736 */
	ev_vehicle_at_ambient(&v, 35, 520, &at);
	near(at.crr, 0.00736, 1e-12, "crr at 35 degC (above crr.t_ref: lower)");
	ev_vehicle_at_ambient(&v, 25, 520, &at);
	ok(at.crr == 0.008, "crr at crr.t_ref exactly");
	ok(ev_vehicle_at_ambient(&v, NAN, 520, &at) == 0, "no ambient: no change");
	ev_vehicle_free(&v);
	/* 2 % per degC 100 degC above the reference would go negative: held at 0. */
	setp(&p, P_CRR_PER_DEGC, "2");
	setp(&p, P_CRR_T_REF, "-40");
	vehicle(&p, &v);
	ev_vehicle_at_ambient(&v, 60, 0, &at);
	ok(at.crr == 0, "crr not below 0");
	ev_vehicle_free(&v);
	params_free(&p);
}

static void
test_step(void)
{
	struct ev_params p;
	struct ev_vehicle v, at;
	struct ev_bstep s;
	double m = 1320, g = 9.81, crr, rho;

	params_init(&p);
	setp(&p, P_MASS, "1320");
	setp(&p, P_CDA, "0.69");
	setp(&p, P_CRR, "0.008");
	setp(&p, P_CRR_PER_DEGC, "0.8");
	setp(&p, P_RHO_SOURCE, "ambient");
	setp(&p, P_GRAVITY, "9.81");
	vehicle(&p, &v);
	ok(ev_vehicle_at_ambient(&v, -3, 520, &at) == 1, "both set: changes");
	crr = 0.008 * 1.224;
	rho = 1.228064;
	near(at.rho, rho, 1e-6, "rho.source ambient: 520 m, -3 degC");
	/* 20 m/s on the flat: P_roll = m g crr v, P_aero = 1/2 rho CdA v^3 */
	ev_backward_interval(&at, 20, 20, 1, 0, 0.5, 0, &s);
	near(s.p_roll, m * g * crr * 20, 1e-6, "rolling power at -3 degC: %.1f W",
	    m * g * crr * 20);
	near(s.p_aero, 0.5 * rho * 0.69 * 8000, 0.01, "aero power at -3 degC: %.1f W",
	    0.5 * rho * 0.69 * 8000);
	ok(ev_vehicle_at_ambient(&v, -3, NAN, &at) == 1 && at.rho == v.rho,
	    "no elevation: rho kept, crr still corrected");
	ev_vehicle_free(&v);
	params_free(&p);
}

int
main(void)
{
	test_air_density();
	test_defaults_untouched();
	test_crr();
	test_step();
	return tap_done();
}
