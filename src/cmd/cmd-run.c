/* run: the design runs of thesis Chapter 2 (full throttle, constant speed/power, cycles). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "dash.h"
#include "csv.h"
#include "design.h"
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
		p1_print(s, kept, extra);
	if (strcmp(kept->kind, "fullthrottle") != 0)
		p1_print(s, kept, energy_names);
	else
		p1_print(s, kept, energy_names + 7);
	if (sc != NULL)
		sess_info(s, "note: the pack reached soc_min at %.3f km\n", sc->v);
	if (inf != NULL && inf->v > 0)
		sess_info(s, "note: %.0f steps asked more than the motor or pack can give "
		    "(infeasible_steps)\n", inf->v);
	p1_warn(s, kept, "speed_kmh");
	return 0;
}

/* The error for words left over after a run's arguments. */
static int
leftover(struct session *s, const struct args *a, int i, enum ev_quantity q,
    const char *usage)
{
	char list[256];

	if (units_find(a->pos[i]) != NULL) {
		units_list_for(q, list, sizeof list);
		return sess_error(s, "\"%s\" is not a unit of %s (expected %s)", a->pos[i],
		    units_quantity_name(q), list);
	}
	return sess_error(s, "usage: %s", usage);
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
 * read through the column vocabulary; units=KEY=UNIT options (speed=km/h) of a.
 */
static int
load_cycle(struct session *s, const struct args *a, const char *word, struct col_data *c,
    char **name)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	struct ev_err err;
	char *path;
	int i;

	for (i = 0; i < a->nkv; i++)
		if (columns_unit_option(a->key[i], a->val[i], &rq, &err) < 0)
			return sess_error(s, "%s", err.msg);
	if (strchr(word, '/') == NULL && access(word, R_OK) != 0) {
		path = xasprintf("%s/cycles/%s%s", sess_datadir(), word,
		    strstr(word, ".csv") ? "" : ".csv");
		if (access(path, R_OK) != 0) {
			free(path);
			return sess_error(s, "no file or shipped cycle \"%s\" (shipped: udds, "
			    "hwfet, us06, ... in %s/cycles)", word, sess_datadir());
		}
	} else
		path = xstrdup(word);
	if (columns_load(path, &rq, c, &err) != 0) {
		free(path);
		return sess_error(s, "%s", err.msg);
	}
	print_notes(s, c);
	free(path);
	*name = xstrdup(word);
	return 0;
}

static int run_kind(struct session *s, const char *kind, int argc, char **argv);

static int
cmd_run_exec(struct session *s, int argc, char **argv)
{
	const char *kind = argv[1];
	int i, live = 0, rc;

	/* "run ... live": the run, then its replay in the full-screen view. */
	for (i = 2; i < argc; i++)
		if (strcmp(argv[i], "live") == 0 && strcmp(argv[i - 1], "as") != 0) {
			if (dash_check_terminal(s) != 0)
				return -1;
			memmove(argv + i, argv + i + 1, (size_t)(argc - i) * sizeof *argv);
			argc--;
			live = 1;
			break;
		}
	rc = run_kind(s, kind, argc, argv);
	if (rc != 0 || !live)
		return rc;
	return dash_run(s, s->runs.last, strcmp(kind, "fullthrottle") == 0 ? 1 : 10);
}

/* Parses and performs one run; the run is stored as the last one. */
static int
run_kind(struct session *s, const char *kind, int argc, char **argv)
{
	static const char *const ft_names[] = {
		"vmax_kmh", "t_0_60mph_s", "t_0_90mph_s", "t_0_100kmh_s",
		"peak_motor_power_kW", "energy_kWh", NULL
	};
	static const char *const cs_names[] = {
		"speed_kmh", "avg_speed_braking_kmh", "braking_ke_kWh", NULL
	};
	static const char *const cp_names[] = {
		"motor_power_kW", "max_speed_kmh", "avg_speed_braking_kmh", "braking_ke_kWh", NULL
	};
	struct ev_run *r = NULL;
	struct ev_err err;
	struct args a;
	int i;

	/* A cycle's columns may be given units: run cycle log.csv speed=km/h. */
	if (args_parse(s, argc, argv, strcmp(kind, "cycle") == 0 ? "time|speed|grade" : "",
	    &a) != 0)
		return -1;
	i = 1;
	if (strcmp(kind, "fullthrottle") == 0) {
		double d = 0;

		if (i < a.npos && args_quantity(s, &a, &i, Q_TIME, "s", "duration", &d) != 0)
			return -1;
		if (i != a.npos)
			return leftover(s, &a, i, Q_TIME, "run fullthrottle [DURATION] [as NAME]");
		if (a.npos > 1 && !(d > 0))
			return sess_error(s, "duration: expected a time > 0");
		if (ev_run_fullthrottle(&s->par, d, sess_title(s), &r, &err) != 0)
			return sess_error(s, "%s", err.msg);
		return finish(s, r, a.as, ft_names);
	}
	if (strcmp(kind, "constspeed") == 0 || strcmp(kind, "constpower") == 0) {
		int speed = kind[5] == 's';
		struct course *c;
		double v;

		if (args_quantity(s, &a, &i, speed ? Q_SPEED : Q_POWER, speed ? "km/h" : "kW",
		    speed ? "a speed (150 km/h)" : "a motor power (40 kW)", &v) != 0)
			return -1;
		if (i != a.npos)
			return leftover(s, &a, i, speed ? Q_SPEED : Q_POWER, speed ?
			    "run constspeed SPEED [as NAME]" : "run constpower POWER [as NAME]");
		if ((c = p1_course(s)) == NULL)
			return -1;
		if ((speed ? ev_run_constspeed(&s->par, c, v, sess_title(s), &r, &err) :
		    ev_run_constpower(&s->par, c, v, sess_title(s), &r, &err)) != 0)
			return sess_error(s, "%s", err.msg);
		return finish(s, r, a.as, speed ? cs_names : cp_names);
	}
	if (strcmp(kind, "cycle") == 0) {
		struct col_data cyc;
		char *name = NULL;
		int rc;

		if (a.npos != 2)
			return sess_error(s, "usage: run cycle FILE|NAME [speed=UNIT ...] [as NAME]");
		if (load_cycle(s, &a, a.pos[1], &cyc, &name) != 0)
			return -1;
		rc = ev_run_cycle(&s->par, &cyc, name, sess_title(s), &r, &err);
		col_data_free(&cyc);
		free(name);
		if (rc != 0)
			return sess_error(s, "%s", err.msg);
		return finish(s, r, a.as, NULL);
	}
	return sess_error(s, "unknown run \"%s\"; expected fullthrottle, constspeed, "
	    "constpower or cycle", kind);
}

const struct cmd_entry cmd_run_entry = {
	.name = "run",
	.usage = "fullthrottle [DURATION]|constspeed SPEED|constpower POWER|cycle FILE|NAME [speed=UNIT] [live] [as NAME]",
	.summary = "simulate: full throttle, constant speed or power over the course, a speed trace",
	.help = "fullthrottle: step the throttle (parameter throttle, default 1) from rest on a\n"
	    "straight road of the grade parameter with the forward-looking DC motor model\n"
	    "(eqs. 2.22-2.36), until the acceleration falls below fullthrottle.accel_min or\n"
	    "for DURATION. Results vmax_kmh, t_0_60mph_s, t_0_90mph_s, t_0_100kmh_s (only\n"
	    "when reached), peak powers and currents, energy; series t x v a i_m i_b v_b p_b\n"
	    "p_m p_drag mode and the curves curve_v curve_p_motor curve_p_wheel curve_p_drag.\n"
	    "constspeed SPEED: hold SPEED over the current course (backward-looking, Sec.\n"
	    "2.3). constpower POWER: constant motor output power over the course (eqs.\n"
	    "2.53-2.55), from start_speed; below the speed where POWER needs more than the\n"
	    "controller's current limit the force is capped there. cycle FILE|NAME: any\n"
	    "speed trace (a time and a speed column, optional grade: the names and units\n"
	    "of help files, e.g. time_s,speed_kmh or \"t (s)\",\"v (km/h)\"), or a shipped\n"
	    "cycle by name (udds, hwfet, us06, ...); speed=UNIT (time=, grade=) gives the\n"
	    "unit of a column whose header names none (run cycle log.csv speed=km/h). Course and cycle runs report energy_kWh,\n"
	    "wh_per_km, distance_km, time_s, avg_speed_kmh, avg/peak battery power,\n"
	    "infeasible_steps, soc_end_pct and the breakdown e_aero_kWh e_roll_kWh\n"
	    "e_grade_kWh e_inertia_kWh e_brake_kWh e_drive_loss_kWh e_motor_loss_kWh\n"
	    "e_ctrl_loss_kWh e_batt_loss_kWh e_aux_kWh, which add up to energy_kWh\n"
	    "(regen_kWh is what braking returned). Constant-speed and constant-power runs\n"
	    "also give the braking estimates of Sec. 2.5: avg_speed_braking_kmh (psi_speed\n"
	    "or psi_power) and braking_ke_kWh (eq. 2.61, turns, turn_entry, turn_exit).\n"
	    "live: then replay the run full screen (speed, battery power, currents and the\n"
	    "current/voltage limit, energy, a speed chart; keys as in dte live).",
	.minargs = 1, .maxargs = 8,
	.complete = { "fullthrottle|constspeed|constpower|cycle", "@cycle @file @unit", "@unit|live|as" },
	.exec = cmd_run_exec,
};
