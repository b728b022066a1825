/* vehicle: presets (command scripts in data/vehicles/), load, save, show. */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"
#include "cmd.h"
#include "curve.h"
#include "fileio.h"
#include "lex.h"
#include "script.h"

/* Says which vehicle is now in use, with the figures that tell vehicles apart. */
static void
confirm_vehicle(struct session *s, const char *path)
{
	const struct ev_params *p = &s->par;
	struct ev_curve c;
	struct ev_err err;
	double k = par(p, P_CELLS_SERIES), q = par(p, P_CELL_CAPACITY) * par(p, P_CELLS_PARALLEL);

	if (ev_curve_parse(p->s[P_OCV_CURVE], 0.01, 1, &c, &err) != 0)
		return;	/* vehicle show reports the broken curve */
	sess_info(s, "vehicle %s (%s): mass %.4g kg, pack %.3g kWh, sprocket %.4g\n", s->vehicle,
	    path, par(p, P_MASS), q * k * ev_curve_mean(&c, 0, 1) / 3.6e6, par(p, P_SPROCKET));
}

/* Resets every vehicle parameter, then runs the preset or file. */
static int
load_vehicle(struct session *s, const char *path, const char *name)
{
	struct ev_params saved;
	int i;

	memset(&saved, 0, sizeof saved);
	params_copy(&saved, &s->par);
	for (i = 0; i < P__COUNT; i++)
		if (param_table[i].flags & PF_VEHICLE)
			params_reset(&s->par, i);
	if (script_run_file(s, path) != 0) {
		/* A broken preset leaves the previous vehicle intact. */
		params_copy(&s->par, &saved);
		params_free(&saved);
		if (s->errbuf[0] == '\0')
			sess_error(s, "%s: failed", path);
		return -1;
	}
	params_free(&saved);
	free(s->vehicle);
	s->vehicle = xstrdup(name);
	if (s->vehicle_par == NULL)
		s->vehicle_par = xcalloc(1, sizeof *s->vehicle_par);
	else
		params_free(s->vehicle_par);
	params_copy(s->vehicle_par, &s->par);
	confirm_vehicle(s, path);
	return 0;
}

/*
 * The vehicle parameters set since the vehicle was loaded (or, before any, that
 * differ from the defaults), as "mass (was 311 kg), sprocket (was 3.312)" in b;
 * returns how many. Compared as vehicle save writes them, to the last digit.
 */
static int
vehicle_changes(struct session *s, struct ev_strbuf *b)
{
	struct ev_params def, *ref = s->vehicle_par;
	int i, n = 0;

	if (ref == NULL) {
		params_init(&def);
		ref = &def;
	}
	for (i = 0; i < P__COUNT; i++) {
		char *now, *was;

		if (!(param_table[i].flags & PF_VEHICLE))
			continue;
		now = params_format_alloc(&s->par, i, 1);
		was = params_format_alloc(ref, i, 1);
		if (strcmp(now, was) != 0) {
			char *shown = params_format_alloc(ref, i, 0);

			/* A long value (a curve, a path) is named, not shown. */
			if (strlen(shown) <= 40)
				sb_printf(b, "%s%s (was %s)", n++ ? ", " : "", param_table[i].name,
				    shown);
			else
				sb_printf(b, "%s%s", n++ ? ", " : "", param_table[i].name);
			free(shown);
		}
		free(now);
		free(was);
	}
	if (ref == &def)
		params_free(&def);
	return n;
}

/* Lists the presets of the user's folder, then the shipped ones, with the folder of
 * each; a user preset hides a shipped one of its name (vehicle use takes it). */
static int
list_presets(struct session *s)
{
	char *dirs[2];
	int nd = sess_data_dirs("vehicles", dirs), d, shown = 0;

	for (d = 0; d < nd; d++) {
		struct dirent **ents;
		int n = scandir(dirs[d], &ents, NULL, alphasort), i;

		if (n < 0 && d == nd - 1 && shown == 0)
			sess_error(s, "cannot read %s", dirs[d]);
		for (i = 0; i < n; i++) {
			const char *f = ents[i]->d_name;
			size_t len = strlen(f);
			char *hidden = NULL;

			if (d > 0) {	/* shadowed by the user's preset of that name? */
				char *p = xasprintf("%s/%s", dirs[0], f);

				hidden = access(p, R_OK) == 0 ? p : (free(p), (char *)NULL);
			}
			if (len > 4 && strcmp(f + len - 4, ".evb") == 0) {
				int inuse = strncmp(f, s->vehicle, len - 4) == 0 &&
				    s->vehicle[len - 4] == '\0' && hidden == NULL;

				sess_out(s, "%-20.*s %s%s%s\n", (int)(len - 4), f, dirs[d],
				    hidden ? " (hidden by the user's)" : "", inuse ? " (in use)" : "");
				shown++;
			}
			free(hidden);
			free(ents[i]);
		}
		free(n >= 0 ? ents : NULL);
	}
	for (d = 0; d < nd; d++)
		free(dirs[d]);
	return shown > 0 || nd == 0 ? 0 : -1;
}

/* s with control bytes as '?' (for a comment line). Caller frees. */
static char *
plain_text(const char *s)
{
	char *c = xstrdup(s), *p;

	for (p = c; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = '?';
	return c;
}

static int
save_vehicle(struct session *s, const char *path)
{
	struct ev_strbuf b = { 0 }, ch = { 0 };
	char *name = plain_text(s->vehicle), *file = plain_text(path), *q = lex_quote(file);
	int i, rc;

	/* A name cannot end the comment line and smuggle a command into the script. */
	if (vehicle_changes(s, &ch) > 0) {
		char *what = plain_text(ch.s);

		sb_printf(&b, "# evbench vehicle \"%s\", modified: %s; written by vehicle "
		    "save.\n", name, what);
		free(what);
	} else
		sb_printf(&b, "# evbench vehicle \"%s\", written by vehicle save.\n", name);
	sb_printf(&b, "# Load with: vehicle load %s\n", q);
	sb_free(&ch);
	free(name);
	free(file);
	free(q);
	for (i = 0; i < P__COUNT; i++) {
		char *v;

		if (!(param_table[i].flags & PF_VEHICLE))
			continue;
		v = params_format_alloc(&s->par, i, 1);
		sb_printf(&b, "set %s %s\n", param_table[i].name, v);
		free(v);
	}
	rc = ev_write_atomic(path, b.s, b.n, &s->err);
	sb_free(&b);
	if (rc != 0)
		return sess_fail(s);
	sess_info(s, "saved %s\n", path);
	return 0;
}

/* Derived pack figures, so a user sees what the cell counts imply. */
static int
show_vehicle(struct session *s)
{
	const struct ev_params *p = &s->par;
	struct ev_curve c;
	double k = par(p, P_CELLS_SERIES), l = par(p, P_CELLS_PARALLEL);
	double q = par(p, P_CELL_CAPACITY) * l, vmean, rpack, iw;
	struct ev_strbuf ch = { 0 };
	int i;

	/* Not the preset's name alone once its parameters were set: which differ. */
	if (vehicle_changes(s, &ch) > 0)
		sess_out(s, "vehicle %s, modified: %s\n", s->vehicle, ch.s);
	else
		sess_out(s, "vehicle %s\n", s->vehicle);
	sb_free(&ch);
	for (i = 0; i < P__COUNT; i++)
		if (param_table[i].flags & PF_VEHICLE) {
			char buf[1024];

			params_format(p, i, buf, sizeof buf);
			sess_out(s, "  %-16s %s\n", param_table[i].name, buf);
		}
	if (ev_curve_parse(p->s[P_OCV_CURVE], 0.01, 1, &c, &s->err) != 0)
		return sess_fail_prefix(s, "ocv_curve");
	vmean = ev_curve_mean(&c, 0, 1);
	rpack = k / l * par(p, P_R_CELL);
	iw = par(p, P_WHEEL_MASS) * par(p, P_WHEEL_RADIUS) * par(p, P_WHEEL_RADIUS) / 2;
	sess_out(s, "derived\n");
	sess_out(s, "  pack_ocv_full    %.4g V\n", k * ev_curve_eval(&c, 1));
	sess_out(s, "  pack_ocv_50      %.4g V\n", k * ev_curve_eval(&c, 0.5));
	sess_out(s, "  pack_resistance  %.4g mohm\n", rpack * 1e3);
	sess_out(s, "  pack_capacity    %.4g Ah\n", q / 3600);
	sess_out(s, "  pack_energy      %.4g kWh\n", q * k * vmean / 3.6e6);
	sess_out(s, "  wheel_inertia    %.4g kg*m^2\n", iw);
	return 0;
}

static int
vehicle_list_run(struct session *s, const struct args *a)
{
	(void)a;
	return list_presets(s);
}

static int
vehicle_show_run(struct session *s, const struct args *a)
{
	(void)a;
	return show_vehicle(s);
}

static int
vehicle_use_run(struct session *s, const struct args *a)
{
	const char *name = a->pos[0];
	char *path, *file;
	int rc;

	if (strchr(name, '/') != NULL)
		return sess_error(s, "\"%s\": a preset name, not a path (vehicle load FILE loads files)",
		    name);
	file = xasprintf("%s.evb", name);
	path = sess_find_data("vehicles", file);
	free(file);
	if (path == NULL)
		return sess_error(s, "no preset \"%s\" (vehicle list shows them)", name);
	rc = load_vehicle(s, path, name);
	free(path);
	return rc;
}

static int
vehicle_load_run(struct session *s, const struct args *a)
{
	const char *slash = strrchr(a->pos[0], '/');
	char *name = xstrdup(slash ? slash + 1 : a->pos[0]), *dot;
	int rc;

	if ((dot = strrchr(name, '.')) != NULL)
		*dot = '\0';
	rc = load_vehicle(s, a->pos[0], name);
	free(name);
	return rc;
}

static int
vehicle_save_run(struct session *s, const struct args *a)
{
	return save_vehicle(s, a->pos[0]);
}

/* The sub-commands of vehicle; `vehicle` alone is `vehicle show`. */
static const struct cmd_entry vehicle_sub[] = {
	{ .name = "list", .minargs = 0, .maxargs = 0, .run = vehicle_list_run,
	  .summary = "list the presets (the one in use is marked)" },
	{ .name = "use", .usage = "NAME", .minargs = 1, .maxargs = 1,
	  .complete = { "@preset" }, .run = vehicle_use_run,
	  .summary = "load a preset by name" },
	{ .name = "load", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = vehicle_load_run,
	  .summary = "load a vehicle script (a preset or a file of vehicle save)" },
	{ .name = "save", .usage = "FILE", .minargs = 1, .maxargs = 1,
	  .complete = { "@file" }, .run = vehicle_save_run,
	  .summary = "write a script that restores every vehicle parameter exactly" },
	{ .name = "show", .minargs = 0, .maxargs = 0, .run = vehicle_show_run,
	  .summary = "print the vehicle parameters and the derived pack figures" },
	CMD_SUB_END
};

const struct cmd_entry cmd_vehicle_entry = {
	.name = "vehicle",
	.summary = "choose, load, save or show the vehicle",
	.help = "Presets are command scripts in the data folder's vehicles/ (ttzero2011, the\n"
	    "default, and sedan-ev). use and load first reset every vehicle parameter to\n"
	    "its default, so a preset is complete by itself; a preset with an error leaves\n"
	    "the previous vehicle intact. save writes a script that restores every vehicle\n"
	    "parameter exactly. After set changes a vehicle parameter, show and save say\n"
	    "the vehicle was modified and which parameters differ from what use or load\n"
	    "gave (with the loaded value). vehicle alone is vehicle show.",
	.sub = vehicle_sub, .defsub = "show",
};
