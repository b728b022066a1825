/* run: the design runs of thesis Chapter 2 (full throttle, constant speed/power, cycles). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "columns.h"
#include "frontend.h"
#include "csv.h"
#include "design.h"
#include "log-session.h"
#include "part1.h"

static const char *const energy_names[] = {
	"energy_kWh", "wh_per_km", "distance_km", "time_s", "avg_speed_kmh",
	"avg_battery_power_kW", "peak_battery_power_kW", "infeasible_steps", NULL
};

/* Stores the run, reporting the numeric guard or the pack running empty. */
static int
finish(struct session *s, struct ev_run *r, const char *as, const char *const *extra)
{
	const struct ev_scalar *sc = run_get(r, "battery_empty_km");
	const struct ev_scalar *inf = run_get(r, "infeasible_steps");
	struct ev_run *kept;

	if (sess_put_run(s, r, as) != 0)
		return -1;
	kept = s->runs.last;
	if (extra)
		design_print_results(s, kept, extra);
	if (strcmp(kept->kind, "fullthrottle") != 0)
		design_print_results(s, kept, energy_names);
	else
		design_print_results(s, kept, energy_names + 7);
	if (sc != NULL)
		sess_info(s, "note: the pack reached soc_min at %.3f km\n", sc->v);
	if (inf != NULL && inf->v > 0)
		sess_info(s, "note: %.0f steps asked more than the motor or pack can give "
		    "(infeasible_steps)\n", inf->v);
	design_warn_cruise(s, kept, "speed_kmh");
	return 0;
}

/* The error for words left over after a run's arguments. */
static int
leftover(struct session *s, const struct args *a, int i, enum ev_quantity q)
{
	char list[256];

	if (units_find(a->pos[i]) != NULL) {
		units_list_for(q, list, sizeof list);
		return sess_error(s, "\"%s\" is not a unit of %s (expected %s)", a->pos[i],
		    units_quantity_name(q), list);
	}
	return args_usage_error(s, a, "too many arguments");
}

/* Prints a reader's notes ("NAME: not used here, ignored: ...") as note: lines. */
static void
print_notes(struct session *s, const struct col_data *d)
{
	const char *p = d->notes.s;

	while (p != NULL && *p) {
		size_t n = strcspn(p, "\n");

		sess_info(s, "note: %.*s\n", (int)n, p);
		p += n + (p[n] == '\n');
	}
}

/*
 * A cycle given as a path, or as the name of a shipped one (data/cycles/NAME.csv),
 * read through the column vocabulary (columns.h), with the units given as
 * time=, speed=, grade= options for columns whose headers name none.
 */
static int
load_cycle(struct session *s, const struct args *a, const char *word, struct col_data *c,
    char **name)
{
	static const char *const keys[] = { "time", "speed", "grade" };
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	const struct cmd_optval *o;
	char *path;
	size_t i;

	for (i = 0; i < sizeof keys / sizeof keys[0]; i++)
		if ((o = args_opt(a, keys[i])) != NULL &&
		    columns_unit_option(keys[i], o->text, &rq, &s->err) < 0)
			return sess_fail(s);
	if (strchr(word, '/') == NULL && access(word, R_OK) != 0) {
		char *file = xasprintf("%s%s", word, strstr(word, ".csv") ? "" : ".csv");

		path = sess_find_data("cycles", file);	/* the user's cycles/, then ours */
		free(file);
		if (path == NULL)
			return sess_error(s, "no file or shipped cycle \"%s\" (shipped: udds, "
			    "hwfet, us06, ... in %s/cycles)", word, sess_datadir());
	} else
		path = xstrdup(word);
	if (columns_load(path, &rq, c, &s->err) != 0) {
		free(path);
		return sess_fail(s);
	}
	print_notes(s, c);
	free(path);
	*name = xstrdup(word);
	return 0;
}

/* Stores r (kept as the last run), prints it, and with live replays it full screen. */
static int
finish_live(struct session *s, const struct args *a, struct ev_run *r,
    const char *const *extra, double scale)
{
	if (finish(s, r, a->as, extra) != 0)
		return -1;
	if (args_opt(a, "live") == NULL)
		return 0;
	return sess_live(s, s->runs.last, scale);
}

/* "run ... live" needs a terminal: refuse before computing the run, not after. */
static int
check_live(struct session *s, const struct args *a)
{
	return args_opt(a, "live") != NULL ? sess_live_ready(s) : 0;
}

static int
run_fullthrottle_run(struct session *s, const struct args *a)
{
	static const char *const ft_names[] = {
		"vmax_kmh", "t_0_60mph_s", "t_0_90mph_s", "t_0_100kmh_s",
		"peak_motor_power_kW", "energy_kWh", NULL
	};
	struct ev_run *r = NULL;
	double d = 0;
	int i = 0;

	if (check_live(s, a) != 0)
		return -1;
	if (i < a->npos && args_quantity(s, a, &i, Q_TIME, "s", "duration", &d) != 0)
		return -1;
	if (i != a->npos)
		return leftover(s, a, i, Q_TIME);
	if (a->npos > 0 && !(d > 0))
		return sess_error(s, "duration: expected a time > 0");
	if (ev_run_fullthrottle(&s->par, d, sess_title(s), &r, &s->err) != 0)
		return sess_fail(s);
	return finish_live(s, a, r, ft_names, 1);
}

/* run constspeed SPEED and run constpower POWER: over the current course. */
static int
run_course(struct session *s, const struct args *a, int speed)
{
	static const char *const cs_names[] = {
		"speed_kmh", "avg_speed_braking_kmh", "braking_ke_kWh", NULL
	};
	static const char *const cp_names[] = {
		"motor_power_kW", "max_speed_kmh", "avg_speed_braking_kmh", "braking_ke_kWh", NULL
	};
	struct ev_run *r = NULL;
	struct course *c;
	double v;
	int i = 0, rc;

	if (check_live(s, a) != 0)
		return -1;
	if (args_quantity(s, a, &i, speed ? Q_SPEED : Q_POWER, speed ? "km/h" : "kW",
	    speed ? "a speed (150 km/h)" : "a motor power (40 kW)", &v) != 0)
		return -1;
	if (i != a->npos)
		return leftover(s, a, i, speed ? Q_SPEED : Q_POWER);
	if ((c = design_course(s)) == NULL)
		return -1;
	if ((rc = speed ? ev_run_constspeed(&s->par, c, v, sess_title(s), &r, &s->err) :
	    ev_run_constpower(&s->par, c, v, sess_title(s), &r, &s->err)) != 0) {
		s->refused = rc == EV_RUN_INFEASIBLE;
		return sess_fail(s);
	}
	return finish_live(s, a, r, speed ? cs_names : cp_names, 10);
}

static int
run_constspeed_run(struct session *s, const struct args *a)
{
	return run_course(s, a, 1);
}

static int
run_constpower_run(struct session *s, const struct args *a)
{
	return run_course(s, a, 0);
}

static int
run_cycle_run(struct session *s, const struct args *a)
{
	struct ev_run *r = NULL;
	struct col_data cyc;
	char *name = NULL;
	int rc;

	if (check_live(s, a) != 0)
		return -1;
	if (load_cycle(s, a, a->pos[0], &cyc, &name) != 0)
		return -1;
	rc = ev_run_cycle(&s->par, &cyc, name, sess_title(s), &r, &s->err);
	col_data_free(&cyc);
	free(name);
	if (rc != 0)
		return sess_fail(s);
	return finish_live(s, a, r, NULL, 10);
}

static const struct cmd_opt run_opts[] = { CMD_OPT_LIVE, CMD_OPT_END };
/* The unit of a cycle column whose header names none: run cycle log.csv speed=km/h. */
static const struct cmd_opt cycle_opts[] = { CMD_OPT_LIVE,
	{ .key = "time", .meta = "UNIT", .type = OPT_WORD, .what = "unit of a time column "
	  "whose header names none", .complete = "s|min|h" },
	{ .key = "speed", .meta = "UNIT", .type = OPT_WORD, .what = "unit of a speed column "
	  "whose header names none", .complete = "m/s|km/h|mph" },
	{ .key = "grade", .meta = "UNIT", .type = OPT_WORD, .what = "unit of a grade column "
	  "whose header names none (default: a fraction)", .complete = "%|rad|deg" },
	CMD_OPT_END };

/* The kinds of run; each is a row, so `help run cycle` and `run cycle <Tab>` work. */
static const struct cmd_entry run_sub[] = {
	{ .name = "fullthrottle", .usage = "[DURATION [UNIT]]", .minargs = 0, .maxargs = 2,
	  .opts = run_opts, .flags = CMD_AS, .complete = { "", "@unit:time" },
	  .run = run_fullthrottle_run,
	  .summary = "full throttle from rest (forward-looking DC motor model)",
	  .help = "Steps the throttle (parameter throttle, default 1) from rest on a\n"
	    "straight road of the grade parameter with the forward-looking DC motor model\n"
	    "(eqs. 2.22-2.36), until the acceleration falls below fullthrottle.accel_min or\n"
	    "for DURATION. Results vmax_kmh, t_0_60mph_s, t_0_90mph_s, t_0_100kmh_s (only\n"
	    "when reached), peak powers and currents, energy; series t x v a i_m i_b v_b p_b\n"
	    "p_m p_drag mode and the curves curve_v curve_p_motor curve_p_wheel curve_p_drag." },
	/* minargs 0: a missing SPEED gets the handler's "expected a speed (150 km/h)". */
	{ .name = "constspeed", .usage = "SPEED [UNIT]", .minargs = 0, .maxargs = 2,
	  .opts = run_opts, .flags = CMD_AS, .complete = { "", "@unit:speed" },
	  .run = run_constspeed_run,
	  .summary = "hold SPEED over the current course (backward-looking, Sec. 2.3)",
	  .help = "Also gives the braking estimates of Sec. 2.5: avg_speed_braking_kmh\n"
	    "(psi_speed) and braking_ke_kWh (eq. 2.61, turns, turn_entry, turn_exit).\n"
	    "A run with a step beyond p_motor_max or the pack's power is refused (where,\n"
	    "and by how much): its energy would be that of a run held at those limits." },
	{ .name = "constpower", .usage = "POWER [UNIT]", .minargs = 0, .maxargs = 2,
	  .opts = run_opts, .flags = CMD_AS, .complete = { "", "@unit:power" },
	  .run = run_constpower_run,
	  .summary = "constant motor output power over the course (eqs. 2.53-2.55)",
	  .help = "From start_speed; below the speed where POWER needs more than the\n"
	    "controller's current limit the force is capped there. Also gives the braking\n"
	    "estimates of Sec. 2.5: avg_speed_braking_kmh (psi_power) and braking_ke_kWh.\n"
	    "POWER above p_motor_max, or a step beyond the pack's power, is refused." },
	{ .name = "cycle", .usage = "FILE|NAME", .minargs = 1, .maxargs = 1,
	  .opts = cycle_opts, .flags = CMD_AS, .complete = { "@cycle @file" },
	  .run = run_cycle_run,
	  .summary = "follow a speed trace: a CSV file or a shipped cycle",
	  .help = "Any speed trace: a time and a speed column, optionally a grade, named and\n"
	    "with units as help files describes (time_s,speed_mps; \"t (s)\",\"v (km/h)\";\n"
	    "Time [s];Velocity [km/h]; grade, grade_pct, grade_rad), or a shipped cycle by\n"
	    "name (udds, hwfet, us06, ...). speed=UNIT (time=, grade=) gives the unit of a\n"
	    "column whose header names none: run cycle log.csv speed=km/h.\n"
	    "The series keep every row of a trace up to 20000 rows; of a longer one every\n"
	    "k-th row and the last (series_row_stride is k); the results use every row." },
	{ .name = "log", .usage = "[NAME]", .minargs = 0, .maxargs = 1, .opts = run_log_opts,
	  .flags = CMD_AS, .complete = { "@log @file" }, .run = run_log_run,
	  .summary = "re-simulate a logged trip with the current vehicle and compare energies",
	  .help = "Drives the log's speed (log load; NAME a loaded log or a file, default the\n"
	    "last loaded) backward through the vehicle model, step by step on the log's own\n"
	    "timestamps, with the grade from its elevation (smoothed over 100 m; the grade\n"
	    "parameter when the elevation is absent or frozen) and the start SoC from its\n"
	    "first SoC. Results energy_kWh (modelled battery terminal energy, what V*I\n"
	    "measures), log_energy_kWh, energy_err_pct (model minus log, % of log),\n"
	    "wh_per_km, log_wh_per_km, power_rms_err_kW, cell_energy_kWh, soc_end_pct;\n"
	    "infeasible_steps counts steps beyond the motor's power, the pack's current or\n"
	    "the motor's full-throttle torque at that speed (its current limit and top\n"
	    "speed; beyond_full_throttle_steps), warned of; pack_empty 1 and pack_empty_km\n"
	    "when the modelled SoC goes below 0 before the end. aux=log needs a log with\n"
	    "heater/A/C power (refused otherwise). Series t x v\n"
	    "p_b p_b_log e_b e_b_log p_aux soc soc_log (plot logpower overlays them).\n"
	    "A log whose format names its vehicle (vehicle=i3-tum) is compared with the\n"
	    "current vehicle: a warning names both when they differ, and the result\n"
	    "vehicle_matches_log says 1 or 0; a modelled energy more than 30 % off the\n"
	    "logged one is warned too." },
	CMD_SUB_END
};

const struct cmd_entry cmd_run_entry = {
	.name = "run",
	.summary = "simulate: full throttle, constant speed or power over the course, a speed trace",
	.help = "Course and cycle runs report energy_kWh, wh_per_km, distance_km, time_s,\n"
	    "avg_speed_kmh, avg/peak battery power, infeasible_steps, soc_end_pct and the\n"
	    "breakdown e_aero_kWh e_roll_kWh e_grade_kWh e_inertia_kWh e_brake_kWh\n"
	    "e_drive_loss_kWh e_motor_loss_kWh e_ctrl_loss_kWh e_batt_loss_kWh e_aux_kWh,\n"
	    "which add up to energy_kWh (regen_kWh is what braking returned).\n"
	    "live: then replay the run full screen (speed, battery power, currents and the\n"
	    "current/voltage limit, energy, a speed chart; keys as in dte live).",
	.sub = run_sub,
};
