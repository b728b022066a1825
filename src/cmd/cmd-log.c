/* log: load, summarise and list logged trips (formats in data/logformats). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "log-session.h"
#include "part1.h"

/* "elevation voltage current power soc aux ambient". */
static void
channel_list(const struct ev_log *log, char *buf, size_t n)
{
	size_t used = 0;
	int c;

	buf[0] = '\0';
	for (c = 0; c < LOG__NCHAN; c++)
		if (log->has & LOG_HAS(c)) {
			int w = snprintf(buf + used, n - used, "%s%s%s", used ? " " : "",
			    ev_log_chan_name(c), c == LOG_POWER && log->power_from_vi ? "(V*I)" :
			    "");

			if (w < 0 || (size_t)w >= n - used)
				break;
			used += (size_t)w;
		}
	if (used == 0)
		snprintf(buf, n, "time and speed only");
}

/* Artefact lines, each prefixed (warning: on load, artefact: in show). */
static int
print_checks(struct session *s, const struct ev_log *log, int info)
{
	struct ev_strbuf b = { 0 };
	const char *p;
	int n = ev_log_check(log, &b);

	for (p = b.s; p != NULL && *p;) {
		size_t l = strcspn(p, "\n");
		char *line = xasprintf("%.*s", (int)l, p), *e = ev_escape_ctrl(line, 0);

		if (info)
			sess_info(s, "warning: %s: %s\n", log->name, e);
		else
			sess_out(s, "artefact %s\n", e);
		free(line);
		free(e);
		p += l + (p[l] == '\n');
	}
	sb_free(&b);
	return n;
}

static void
out_value(struct session *s, const char *name, double v, const char *unit)
{
	if (isfinite(v))
		sess_out(s, "%-20s %.6g %s\n", name, v, unit);
	else
		sess_out(s, "%-20s -    (no such channel)\n", name);
}

static int
log_load_run(struct session *s, const struct args *a)
{
	const struct cmd_optval *f = args_opt(a, "format");
	const struct ev_log *log;
	struct ev_log_summary sm;
	char ch[160];

	if ((log = log_session_load(s, a->pos[0], f ? f->text : NULL, a->as, &s->err)) == NULL)
		return sess_fail(s);
	ev_log_summarise(log, &sm);
	channel_list(log, ch, sizeof ch);
	sess_info(s, "log %s: %zu samples, %.2f min, %.3f km, format %s; channels: %s\n",
	    log->name, log->n, sm.duration_s / 60, sm.distance_m / 1e3, log->format, ch);
	print_checks(s, log, 1);
	return 0;
}

static int
log_show_run(struct session *s, const struct args *a)
{
	const struct ev_log *log;
	struct ev_log_summary sm;
	char ch[160], *path;

	if ((log = log_session_get(s, a->npos ? a->pos[0] : NULL, &s->err)) == NULL)
		return sess_fail(s);
	ev_log_summarise(log, &sm);
	channel_list(log, ch, sizeof ch);
	path = ev_escape_ctrl(log->path, 0);
	sess_out(s, "log %s: %s, format %s, %zu samples\nchannels: %s\n", log->name, path,
	    log->format, log->n, ch);
	free(path);
	out_value(s, "duration_min", sm.duration_s / 60, "min");
	out_value(s, "distance_km", sm.distance_m / 1e3, "km");
	out_value(s, "energy_kWh", sm.energy_J / 3.6e6, "kWh");
	out_value(s, "wh_per_km", sm.wh_per_km, "Wh/km");
	out_value(s, "soc_start_pct", sm.soc_start * 100, "%");
	out_value(s, "soc_end_pct", sm.soc_end * 100, "%");
	out_value(s, "soc_used_pct", (sm.soc_start - sm.soc_end) * 100, "%");
	out_value(s, "ambient_mean_degC", sm.ambient_mean_C, "degC");
	out_value(s, "aux_mean_kW", sm.aux_mean_W / 1e3, "kW");
	out_value(s, "vmax_kmh", sm.vmax_mps * 3.6, "km/h");
	if (print_checks(s, log, 0) == 0)
		sess_out(s, "artefacts: none found (frozen channels, limits, pulses, gaps, empty "
		    "cells)\n");
	return 0;
}

static int
log_list_run(struct session *s, const struct args *a)
{
	const struct log_state *ls = s->logs;
	int i;

	(void)a;
	if (ls == NULL || ls->n == 0) {
		sess_out(s, "no logs loaded (log load FILE)\n");
		return 0;
	}
	for (i = 0; i < ls->n; i++) {
		const struct ev_log *log = ls->log[i];
		struct ev_log_summary sm;
		char *path = ev_escape_ctrl(log->path, 0);

		ev_log_summarise(log, &sm);
		sess_out(s, "%s%-16s %-10s %7zu samples %8.3f km  %s\n", i == ls->last ? "*" : " ",
		    log->name, log->format, log->n, sm.distance_m / 1e3, path);
		free(path);
	}
	return 0;
}

/* help logs: the formats found, with their files' descriptions. */
int
log_help_formats(struct session *s)
{
	const struct ev_logfmts *fs;
	char *shipped, *user;
	int i;

	if ((fs = log_session_formats(s, &s->err)) == NULL)
		return sess_fail(s);
	sess_out(s, "log formats (log load FILE [format=NAME]; detected from the header when "
	    "not given):\n");
	for (i = 0; i < fs->n; i++)
		sess_out(s, "  %-10s %s\n", ev_logfmt_name(fs, i), ev_logfmt_desc(fs, i));
	shipped = sess_datapath("logformats");
	user = sess_userdatadir();
	sess_out(s, "A format is a file NAME.evb in %s, or in %s/logformats\n"
	    "(the user's, which wins; $XDG_DATA_HOME/evbench, else ~/.local/share/evbench):\n"
	    "KEY=VALUE lines naming the header cells:\n", shipped,
	    user ? user : "$XDG_DATA_HOME/evbench");
	free(shipped);
	free(user);
	sess_out(s, "  description=TEXT (its line in this list)\n"
	    "  time=Time [s]   time.kind=seconds|unix|iso8601|us-datetime\n"
	    "  speed= elevation= voltage= current= power= soc= aux= ambient=\n"
	    "  CHANNEL.unit=km/h   CHANNEL.scale=0.0001   current.sign=discharge-negative\n"
	    "  speed.empty=zero (an empty speed cell is 0, listed by log show; default: refused)\n"
	    "  delimiter=;   encoding=latin1   detect=HEADER CELL (all must be present)\n"
	    "  vehicle=i3-tum (the preset of the logged car: run log, dte replay and fit\n"
	    "  warn when the current vehicle is another)\n"
	    "A column may be spelled \"A|B\" (either), and aux may be a sum \"A + B\"; a\n"
	    "named column the header lacks is warned of on load (a sum short of a term is\n"
	    "no channel at all, not the terms present).\n"
	    "Units not given are read from the header (\"Velocity [km/h]\").\n");
	return 0;
}

/* Prints a core function's note lines as note: lines. */
static void
print_notes(struct session *s, const char *text)
{
	const char *p = text;

	while (p != NULL && *p) {
		size_t l = strcspn(p, "\n");

		sess_info(s, "note: %.*s\n", (int)l, p);
		p += l + (p[l] == '\n');
	}
}

/* The steps this vehicle cannot drive, and a pack emptied before the trip's end. */
static void
warn_run_log(struct session *s, const struct ev_run *r)
{
	const struct ev_scalar *inf = run_get(r, "infeasible_steps");
	const struct ev_scalar *ft = run_get(r, "beyond_full_throttle_steps");
	const struct ev_scalar *ex = run_get(r, "pack_empty_km");
	const struct ev_scalar *d = run_get(r, "distance_km");

	if (inf != NULL && inf->v > 0)
		sess_info(s, "warning: %.0f steps asked more than the motor or pack can give "
		    "(infeasible_steps; %.0f of them beyond the motor's full-throttle torque or "
		    "top speed): this vehicle cannot drive the log as recorded\n", inf->v,
		    ft ? ft->v : 0);
	if (ex != NULL && d != NULL)
		sess_info(s, "warning: the pack is empty at km %.1f of %.1f (the modelled SoC "
		    "goes below 0; soc_end_pct is what the model asked of it, pack_empty_km)\n",
		    ex->v, d->v);
}

int
log_vehicle_check(struct session *s, const struct ev_log *const *logs, int n,
    struct ev_run *run)
{
	const char *cur = s->vehicle ? s->vehicle : "(unnamed)";
	int i, declared = 0, nbad = 0, first = -1;

	for (i = 0; i < n; i++) {
		if (logs[i]->vehicle[0] == '\0')
			continue;
		declared++;
		if (strcmp(cur, logs[i]->vehicle) != 0 && nbad++ == 0)
			first = i;
	}
	if (declared == 0)
		return -1;
	if (run != NULL)
		run_set(run, "vehicle_matches_log", nbad == 0, "");
	if (nbad == 0)
		return 1;
	if (nbad > 1)
		sess_out(s, "warning: log %s (format %s) and %d more come from vehicle %s, the "
		    "current vehicle is %s: these figures are for another car (vehicle use %s)\n",
		    logs[first]->name, logs[first]->format, nbad - 1, logs[first]->vehicle, cur,
		    logs[first]->vehicle);
	else
		sess_out(s, "warning: log %s (format %s) comes from vehicle %s, the current "
		    "vehicle is %s: these figures are for another car (vehicle use %s)\n",
		    logs[first]->name, logs[first]->format, logs[first]->vehicle, cur,
		    logs[first]->vehicle);
	return 0;
}

void
log_energy_warn(struct session *s, const struct ev_log *log, double err_pct)
{
	const char *cur = s->vehicle ? s->vehicle : "";

	if (!(fabs(err_pct) > LOG_ENERGY_WARN_PCT))
		return;
	sess_out(s, "warning: %s: modelled energy %+.0f %% off the logged one (more than "
	    "%.0f %%): ", log->name, err_pct, LOG_ENERGY_WARN_PCT);
	if (log->vehicle[0] == '\0')
		sess_out(s, "is %s the logged car? (vehicle use NAME; vehicle list)\n", cur);
	else if (strcmp(log->vehicle, cur) != 0)
		sess_out(s, "the log comes from %s (vehicle use %s)\n", log->vehicle,
		    log->vehicle);
	else
		sess_out(s, "check the vehicle's parameters (fit PARAM... to LOG)\n");
}

int
run_log_run(struct session *s, const struct args *a)
{
	static const char *const names[] = { "energy_kWh", "log_energy_kWh", "energy_err_pct",
	    "distance_km", "wh_per_km", "log_wh_per_km", "power_rms_err_kW", "e_aux_kWh",
	    "infeasible_steps", NULL };
	const struct cmd_optval *aux = args_opt(a, "aux"), *gr = args_opt(a, "grade");
	struct ev_log_run_opts o;
	const struct ev_log *log;
	struct ev_strbuf notes = { 0 };
	const struct ev_scalar *err_pct;
	struct ev_run *r;

	if ((log = log_session_get(s, a->npos ? a->pos[0] : NULL, &s->err)) == NULL)
		return sess_fail(s);
	ev_log_run_opts_default(&o);
	if (aux != NULL)
		o.aux = strcmp(aux->text, "log") == 0 ? LOG_AUX_LOG :
		    strcmp(aux->text, "const") == 0 ? LOG_AUX_CONST : LOG_AUX_MODEL;
	if (gr != NULL)
		o.grade = strcmp(gr->text, "param") != 0;
	if (ev_run_log(&s->par, log, &o, sess_title(s), &r, &notes, &s->err) != 0) {
		sb_free(&notes);
		return sess_fail(s);
	}
	print_notes(s, notes.s);
	sb_free(&notes);
	log_vehicle_check(s, &log, 1, r);
	if (sess_put_run(s, r, a->as) != 0)
		return -1;
	design_print_results(s, s->runs.last, names);
	if ((err_pct = run_get(s->runs.last, "energy_err_pct")) != NULL)
		log_energy_warn(s, log, err_pct->v);
	warn_run_log(s, s->runs.last);
	return 0;
}

static int
parse_choice(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v, const char *const *choices)
{
	int i;

	for (i = 0; choices[i] != NULL; i++)
		if (strcmp(text, choices[i]) == 0) {
			v->text = text;
			return 0;
		}
	return sess_error(s, "%s=%s: expected %s", o->key, text, o->complete);
}

static int
parse_aux(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{
	static const char *const c[] = { "model", "log", "const", NULL };

	return parse_choice(s, o, text, v, c);
}

static int
parse_grade(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{
	static const char *const c[] = { "elevation", "param", NULL };

	return parse_choice(s, o, text, v, c);
}

const struct cmd_opt run_log_opts[] = {
	{ .key = "aux", .meta = "SOURCE", .type = OPT_CUSTOM, .parse = parse_aux,
	  .what = "auxiliary load: model (aux_power + aux.per_degc at the logged ambient, the "
	  "default), log (aux_power + the logged heater/A/C, its short pulses removed) or "
	  "const (aux_power)",
	  .complete = "model|log|const" },
	{ .key = "grade", .meta = "SOURCE", .type = OPT_CUSTOM, .parse = parse_grade,
	  .what = "elevation (the logged elevation smoothed over 100 m, when valid; the "
	  "default) or param (the grade parameter)", .complete = "elevation|param" },
	CMD_OPT_END
};

static const struct cmd_opt load_opts[] = {
	{ .key = "format", .meta = "NAME", .type = OPT_WORD,
	  .what = "the log format (help logs); detected from the header when not given",
	  .complete = "leafspy|ovms|teslamate|tum-i3" },
	CMD_OPT_END
};

static const struct cmd_entry log_sub[] = {
	{ .name = "load", .usage = "FILE", .minargs = 1, .maxargs = 1, .opts = load_opts,
	  .flags = CMD_AS, .complete = { "@logfile" }, .run = log_load_run,
	  .summary = "read a logged trip (TUM, LeafSpy, TeslaMate, OVMS ...)",
	  .help = "Reads time, speed and whatever the file has of elevation, battery\n"
	    "voltage, current and power, SoC, auxiliary (heater + A/C) power and ambient\n"
	    "temperature, in SI, through a log format (help logs). The log is kept under\n"
	    "the file's stem, or NAME with as NAME; loading a name again replaces it.\n"
	    "Artefacts (frozen channels, values beyond physical limits, short pulses,\n"
	    "time gaps, empty cells) are reported as warnings with their lines. A file\n"
	    "without a time or speed column, or with a non-number in a column used, is\n"
	    "refused naming the line and column." },
	{ .name = "show", .usage = "[NAME]", .minargs = 0, .maxargs = 1,
	  .complete = { "@log @file" }, .run = log_show_run,
	  .summary = "summarise a loaded log and list its artefacts",
	  .help = "Duration, distance (trapezoid of speed), battery energy (trapezoid of the\n"
	    "power column or of V*I, standstill included), Wh/km, SoC at start and end\n"
	    "(first and last non-empty cells), time-weighted mean ambient temperature and\n"
	    "auxiliary power, top speed, then one line per artefact found. NAME is a\n"
	    "loaded log or a file (loaded on the way); without it, the last loaded." },
	{ .name = "list", .minargs = 0, .maxargs = 0, .run = log_list_run,
	  .summary = "list the loaded logs (* the last)" },
	CMD_SUB_END
};

const struct cmd_entry cmd_log_entry = {
	.name = "log",
	.summary = "logged trips: load, show, list (run log re-simulates one)",
	.help = "Measured drives as input: log load reads one through a log format kept as\n"
	    "data (help logs lists them); run log drives its speed trace with the current\n"
	    "vehicle and compares the energies. log alone is log show.",
	.sub = log_sub, .defsub = "show",
};
