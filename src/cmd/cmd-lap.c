/* lap: the quasi-steady-state lap simulation of the current vehicle over the course. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "geom.h"
#include "lap.h"
#include "part1.h"

static const char *const lap_names[] = {
	"lap_time_s", "avg_speed_kmh", "vmax_kmh", "energy_kWh", "wh_per_km",
	"avg_battery_power_kW", "peak_battery_power_kW", "avg_battery_current_A",
	"peak_battery_current_A", "soc_end_pct", "e_brake_kWh", "braking_ke_lap_kWh",
	"braking_ke_kWh", "psi_lap", NULL
};

/* The time-limited-by results and the sector table of a lap run. */
void
lap_print_details(struct session *s, const struct ev_run *r, const struct course *c)
{
	const struct ev_scalar *n = run_get(r, "sectors");
	size_t k, i;

	sess_info(s, "time limited by:");
	for (i = 0; i < LIM__COUNT; i++) {
		char nm[64];
		const struct ev_scalar *sc;

		snprintf(nm, sizeof nm, "t_%s_s", lap_limit_name[i]);
		if ((sc = run_get(r, nm)) != NULL && sc->v > 0)
			sess_info(s, " %s %.1f s", lap_limit_name[i], sc->v);
	}
	sess_info(s, "\n");
	if (n == NULL || n->v < 2 || c->geom == NULL || c->geom->nsector != (size_t)n->v)
		return;
	sess_info(s, "sector                                 time_s  energy_kWh\n");
	for (k = 0; k < (size_t)n->v; k++) {
		char a[32], b[32];
		const struct ev_scalar *t, *e;

		snprintf(a, sizeof a, "sector%zu_s", k + 1);
		snprintf(b, sizeof b, "sector%zu_kWh", k + 1);
		t = run_get(r, a);
		e = run_get(r, b);
		if (t && e)
			sess_info(s, "%-36.36s %8.1f  %10.3f\n", c->geom->sector[k].name, t->v, e->v);
	}
}

static int
cmd_lap_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *power = args_opt(a, "power");
	struct lap_policy pol = { INFINITY, NULL };
	struct ev_run *r = NULL;
	struct ev_err err;
	struct course *c;

	if (power != NULL) {
		if (!(power->v > 0) || !isfinite(power->v))
			return sess_error(s, "power=: expected a motor power > 0 (e.g. 30 kW)");
		pol.cap = power->v;
	}
	if ((c = design_course(s)) == NULL)
		return -1;
	if (c->zs == NULL || c->smooth != par(&s->par, P_COURSE_SMOOTH) ||
	    c->grade_max != par(&s->par, P_COURSE_GRADE_MAX))
		course_prepare(c, par(&s->par, P_COURSE_SMOOTH), par(&s->par, P_COURSE_GRADE_MAX));
	if (ev_run_lap(&s->par, c, &pol, sess_title(s), &r, &err) != 0)
		return sess_error(s, "%s", err.msg);
	if (sess_put_run(s, r, a->as) != 0)
		return -1;
	design_print_results(s, s->runs.last, lap_names);
	lap_print_details(s, s->runs.last, c);
	if (c->geom == NULL)
		sess_info(s, "note: course %s has no curvature: a road without corners\n", c->name);
	return 0;
}

static const struct cmd_opt lap_opts[] = {
	{ .key = "power", .meta = "P", .type = OPT_QUANTITY, .q = Q_POWER, .unit = "kW",
	  .what = "a motor output power cap (as run constpower)", .complete = "20|30|50" },
	CMD_OPT_END
};

const struct cmd_entry cmd_lap_entry = {
	.name = "lap",
	.usage = "",
	.summary = "quasi-steady-state lap: corners, braking, traction limits over the course",
	.help = "Simulates the current vehicle over the current course on a grid of lap.ds\n"
	    "steps. Corner speed from the lean angle (sqrt(g R tan lean_max_deg)), the tyre\n"
	    "grip mu_tyre and lat_accel_max; the course's speed caps (course caps FILE).\n"
	    "Forward pass: acceleration limited by the forward-looking motor model (the\n"
	    "controller's current limit i_limit and the pack voltage, eqs. 2.27-2.35, at the\n"
	    "point's SOC), by power=P (a motor output power cap, as run constpower), by the\n"
	    "driven wheels' grip (lap.driven) and the wheelie limit (cog_height, wheelbase,\n"
	    "weight_front); backward pass: braking on the tyres' grip and the stoppie limit.\n"
	    "Longitudinal grip is shared with cornering by a friction ellipse; the grade\n"
	    "applies on every step. The lap is the lower envelope of the two passes, started\n"
	    "at start_speed. Results: lap_time_s, avg_speed_kmh, vmax_kmh, energy_kWh,\n"
	    "wh_per_km and the energy breakdown of run (e_brake_kWh is the friction braking\n"
	    "the lap needed), avg/peak battery power and current, soc_end_pct, the time\n"
	    "limited by each constraint t_corner_s t_speed_cap_s t_brake_grip_s t_stoppie_s\n"
	    "t_motor_current_s t_motor_voltage_s t_power_cap_s t_traction_grip_s\n"
	    "t_wheelie_s, sector times and energies sectorN_s sectorN_kWh (the course's\n"
	    "sectors), psi_lap (eq. 2.56: average speed with corners over that of the same\n"
	    "lap without them; the thesis assumed 0.80-0.85), braking_ke_lap_kWh (eq. 2.61\n"
	    "over the lap's braking_events from brake_entry_kmh to brake_exit_kmh) beside\n"
	    "braking_ke_kWh (eq. 2.61 with turns, turn_entry, turn_exit). Series t x v\n"
	    "v_limit elev kappa p_b i_b e_b soc limit; plot lap draws speed and the corner\n"
	    "limit against distance with the elevation (thesis Fig. 4.2).",
	.minargs = 0, .maxargs = 0, .opts = lap_opts, .flags = CMD_AS,
	.run = cmd_lap_run,
};
