/* size: the motor-power and battery-energy estimate of thesis Section 2.6. */
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "design.h"
#include "part1.h"

static int
cmd_size_run(struct session *s, const struct args *a)
{
	static const char *const names[] = {
		"avg_speed_kmh", "time_s", "speed_low_kmh", "energy_low_kWh", "energy_high_kWh",
		"energy_mean_kWh", "motor_power_kW", "max_speed_high_kmh", "ft_vmax_kmh",
		"ft_max_motor_power_kW", "speed_ok", "power_ok", "cruise_ok", "pack_short_kWh", "braking_ke_kWh", "pack_energy_kWh", "infeasible_steps",
		NULL
	};
	const struct ev_unit *u = NULL;
	struct ev_run *r;
	struct course *c;
	struct ev_err err;
	double target, avg;
	int i = 0, is_time;

	/* A finishing time is mm:ss / h:mm:ss or carries a time unit; else a speed. */
	if (a->npos > 1)
		u = units_find_for(a->pos[1], Q_TIME);
	is_time = strchr(a->pos[0], ':') != NULL || u != NULL ||
	    (units_parse(a->pos[0], NULL, Q_TIME, NULL, &target, &err) == 0 &&
	    units_parse(a->pos[0], NULL, Q_SPEED, "km/h", &target, &err) != 0);
	if (args_quantity(s, a, &i, is_time ? Q_TIME : Q_SPEED, is_time ? "min" : "km/h",
	    is_time ? "a finishing time (27:00)" : "an average race speed (137 km/h)",
	    &target) != 0)
		return -1;
	if (i != a->npos)
		return sess_error(s, "usage: size SPEED|TIME [as NAME]");
	if ((c = design_course(s)) == NULL)
		return -1;
	if (!(target > 0))
		return sess_error(s, "target: expected a value > 0");
	avg = is_time ? course_length(c) / target : target;
	if (ev_run_size(&s->par, c, avg, sess_title(s), &r, &err) != 0)
		return sess_error(s, "%s", err.msg);
	if (sess_put_run(s, r, a->as) != 0)
		return -1;
	design_print_results(s, s->runs.last, names);
	design_warn_cruise(s, s->runs.last, "speed_low_kmh");
	return 0;
}

const struct cmd_entry cmd_size_entry = {
	.name = "size",
	.usage = "SPEED|TIME",
	.summary = "estimate motor power and battery energy for a race average speed or time",
	.help = "The procedure of thesis Sec. 2.6 over the current course. TARGET is the race\n"
	    "average speed with braking (size 137 km/h) or the finishing time (size 27:00,\n"
	    "mm:ss or h:mm:ss). The constant-speed run at TARGET / psi_speed (eq. 2.60)\n"
	    "gives the lower bound energy_low_kWh; the constant motor power whose average\n"
	    "speed is TARGET / psi_power, found by root finding, gives motor_power_kW and the\n"
	    "upper bound energy_high_kWh; energy_mean_kWh is their mean. The full-throttle\n"
	    "check reports ft_vmax_kmh and ft_max_motor_power_kW with speed_ok and power_ok.\n"
	    "Series x, e_low, e_high, e_mean: cumulative energy over distance (Fig. 2.12).",
	.minargs = 1, .maxargs = 2, .flags = CMD_AS,
	.complete = { "", "@unit" },
	.run = cmd_size_run,
};
