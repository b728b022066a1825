/* Unit tests of reachability from Monte Carlo futures (src/core/reach.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dte.h"
#include "params.h"
#include "preset.h"
#include "reach.h"
#include "tap.h"
#include "vstar.h"
#include "xalloc.h"

/*
 * A deterministic future: constant speed, no forecast noise, so every future is
 * the same and the probability is a step from 1 to 0 at the analytic range, the
 * integral of dx = v q dsoc / I(soc) between the charge states of S and X.
 */
static void
deterministic(void)
{
	struct ev_params p;
	struct ev_err err;
	struct dte_conf c;
	struct dte_source_kind ck;
	struct reach_opts o;
	struct reach_sum s;
	double v = 80 / 3.6, range, lo, hi, q_s, q_x;
	size_t i;
	int same = 1;

	params_init(&p);
	ok(params_set_si(&p, P_AUX_POWER, 1200, &err) == 0, "aux 1.2 kW");
	ok(dte_conf_init(&c, &p, &err) == 0, "conf of the default vehicle (pack resistance on)");
	ck.open = dte_const_open;
	ck.cfg = &v;
	ck.name = "constant";
	memset(&o, 0, sizeof o);
	o.temp = 20;
	o.noise_temp = 0;
	o.soc = 90;
	o.arrive = 15;
	o.max_dist = 1e7;
	o.n = 20;
	o.threads = 2;
	ok(dte_reach(&c, &ck, &o, 7, &s, &err) == 0, "20 constant-speed futures");
	q_s = reach_charge_soc(&c.veh, 0.90);
	q_x = reach_charge_soc(&c.veh, 0.15);
	near_rel(ev_pack_energy(&c.veh, c.veh.soc_min, q_s), 0.9 * ev_pack_energy(&c.veh,
	    c.veh.soc_min, 1), 1e-12, "charge state of 90 %% usable energy");
	range = ev_cruise_range(&c.veh, v, dte_aux_power(&c, 20), q_x, q_s);
	for (i = 1; i < s.n; i++)
		same &= s.dist[i] == s.dist[0];
	ok(same, "no noise: every future reaches the same distance");
	near_rel(s.dist[0], range, 2e-5, "reach %.3f km = analytic range %.3f km", s.dist[0] / 1e3,
	    range / 1e3);
	near(reach_prob(&s, 0.999 * range, &lo, &hi), 1, 0, "P = 1 just before the range");
	ok(hi == 1 && lo > 0.8 && lo < 0.9, "Wilson interval at 20 of 20: %.3f..1", lo);
	near(reach_prob(&s, 1.001 * range, &lo, &hi), 0, 0, "P = 0 just beyond it");
	ok(lo == 0 && hi > 0.1 && hi < 0.2, "Wilson interval at 0 of 20: 0..%.3f", hi);
	reach_sum_free(&s);
	/* The arrival level must be below the start. */
	o.arrive = 90;
	ok(dte_reach(&c, &ck, &o, 7, &s, &err) != 0, "arrive >= soc refused: %s", err.msg);
	ev_vehicle_free(&c.veh);
	params_free(&p);
}

/* Stochastic futures on the cycle mix: monotone, seeded, the same on 1 and 2 threads. */
static void
stochastic(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	static const char *const nm[3] = { "udds", "hwfet", "us06" };
	static const int cls[3] = { DTE_CITY, DTE_HIGHWAY, DTE_AGGRESSIVE };
	struct ev_params p;
	struct ev_err err;
	struct dte_conf c;
	struct dte_cyclemix mix;
	struct dte_source_kind sk;
	struct reach_opts o;
	struct reach_sum s1, s2;
	double prev = 1, d, p50;
	char *path;
	int j, mono = 1, same = 1, spread;
	size_t i;

	params_init(&p);
	path = xasprintf("%s/data/vehicles/sedan-ev.evb", src);
	ok(params_load_preset(&p, path, &err) == 0, "sedan-ev preset loads");
	free(path);
	ok(dte_conf_init(&c, &p, &err) == 0, "sedan conf");
	memset(&mix, 0, sizeof mix);
	mix.aggr_max = 0.2;
	for (j = 0; j < 3; j++) {
		path = xasprintf("%s/data/cycles/%s.csv", src, nm[j]);
		ok(dte_cyclemix_add(&mix, path, nm[j], cls[j], &err) == 0, "load %s", nm[j]);
		free(path);
	}
	sk.open = dte_cyclemix_open;
	sk.cfg = &mix;
	sk.name = "cycle mix";
	memset(&o, 0, sizeof o);
	o.temp = 0;
	o.noise_temp = 3;
	o.soc = 80;
	o.arrive = 10;
	o.max_dist = 1e7;
	o.n = 60;
	o.threads = 1;
	ok(dte_reach(&c, &sk, &o, 42, &s1, &err) == 0, "60 futures, 1 thread");
	o.threads = 2;
	ok(dte_reach(&c, &sk, &o, 42, &s2, &err) == 0, "the same on 2 threads");
	for (i = 0; i < s1.n; i++)
		same &= memcmp(&s1.dist[i], &s2.dist[i], sizeof(double)) == 0;
	ok(same, "identical reaches (bit for bit) on 1 and 2 threads");
	for (d = 0; d < 300e3; d += 500) {
		double pr = reach_prob(&s1, d, NULL, NULL);

		mono &= pr <= prev;
		prev = pr;
	}
	ok(mono, "the probability falls monotonically with distance");
	p50 = s1.p50;
	near(reach_prob(&s1, p50, NULL, NULL), 0.5, 1.0 / 60 + 1e-12,
	    "half the futures get past the median reach %.1f km", p50 / 1e3);
	spread = s1.p90 - s1.p10 > 1e3;
	ok(spread, "stochastic futures spread: p10 %.1f km, p90 %.1f km", s1.p10 / 1e3,
	    s1.p90 / 1e3);
	ok(s1.p50 > 60e3 && s1.p50 < 160e3, "sedan at 0 degC from 80 %% to 10 %%: median %.1f km",
	    s1.p50 / 1e3);
	reach_sum_free(&s1);
	reach_sum_free(&s2);
	/* A different seed gives different futures. */
	ok(dte_reach(&c, &sk, &o, 43, &s2, &err) == 0 && s2.p50 != p50,
	    "another seed, other futures");
	reach_sum_free(&s2);
	dte_cyclemix_free(&mix);
	ev_vehicle_free(&c.veh);
	params_free(&p);
}

int
main(void)
{
	deterministic();
	stochastic();
	return tap_done();
}
