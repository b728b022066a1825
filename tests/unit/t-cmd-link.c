/*
 * The command layer without the UI: linked with src/cmd/libevcmd.a and the core
 * library only (no readline, curses or src/ui object), so any call from the
 * command layer up into a front end breaks this link. A fake front end records
 * what the commands ask of it; the commands run as they do under the REPL.
 */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "columns.h"
#include "frontend.h"
#include "progress.h"
#include "results-fmt.h"
#include "script.h"
#include "tap.h"

static int nplot, nlive, live_ok;
static char last_script[64], last_file[256];
static int script_has_axes;
static double last_scale;
static size_t last_npoints;

static int
fake_plot(struct session *s, const char *script, const char *file, const char *name)
{
	(void)s;
	nplot++;
	snprintf(last_script, sizeof last_script, "%s", script);
	script_has_axes = strstr(script, "\nplot ") != NULL && strstr(script, "km/h") != NULL;
	snprintf(last_file, sizeof last_file, "%s", file ? file : name);
	return 0;
}

static int
fake_plot_text(struct session *s, const char *script, int cols, int rows,
    struct ev_strbuf *out)
{
	(void)s;
	(void)script;
	sb_printf(out, "%dx%d", cols, rows);
	return 0;
}

static int
fake_live_ready(struct session *s)
{
	return live_ok ? 0 : sess_error(s, "fake front end: no terminal");
}

static int
fake_live(struct session *s, const struct ev_run *run, double scale)
{
	(void)s;
	nlive++;
	last_scale = scale;
	last_npoints = run->nse > 0 ? run->se[0].n : 0;
	return 0;
}

/* What the progress hook was told: calls, the last label and unit, counts, closes. */
static int nprog, nprog_end;
static char prog_label[48], prog_unit[48];
static uint64_t prog_done, prog_total;

static void
fake_progress(struct session *s, const char *label, const char *unit, uint64_t done,
    uint64_t total)
{
	(void)s;
	nprog++;
	if (unit == NULL) {
		nprog_end++;
		return;
	}
	snprintf(prog_label, sizeof prog_label, "%s", label);
	snprintf(prog_unit, sizeof prog_unit, "%s", unit);
	prog_done = done;
	prog_total = total;
}

static const struct ev_frontend fake = {
	.plot = fake_plot, .plot_text = fake_plot_text,
	.live_ready = fake_live_ready, .live = fake_live,
	.progress = fake_progress,
};

/*
 * The progress hook: a sweep's values reach the front end with the command's name,
 * the phase closes; nothing once the command is over, and nothing with -q.
 */
static void
test_progress(struct session *s)
{
	s->quiet = 0;
	ok(script_run_line(s, "course flat 1; sweep mass 300 400 50 run constspeed 50 km/h") == 0,
	    "a sweep of 3 values runs");
	ok(strcmp(prog_label, "sweep") == 0 && strcmp(prog_unit, "points") == 0 &&
	    prog_done == 3 && prog_total == 3, "progress: %s: %llu/%llu %s", prog_label,
	    (unsigned long long)prog_done, (unsigned long long)prog_total, prog_unit);
	ok(nprog >= 5 && nprog_end >= 1, "progress: opened, counted 3 times, closed (%d calls, "
	    "%d closes)", nprog, nprog_end);
	nprog = 0;
	ev_progress_begin("things", 2);
	ev_progress_add(1);
	ev_progress_end();
	ok(nprog == 0, "progress: after the command the core's counts go nowhere");
	s->quiet = 1;
	ok(script_run_line(s, "sweep mass 300 400 50 run constspeed 50 km/h") == 0 && nprog == 0,
	    "progress: nothing with -q (%d calls)", nprog);
}

static double
result(struct session *s, const char *name)
{
	const struct ev_scalar *sc = s->runs.last ? run_get(s->runs.last, name) : NULL;

	return sc ? sc->v : NAN;
}

/* import's KEY=UNIT rows are the column vocabulary's keys, in order. */
static void
test_import_keys(void)
{
	extern const struct cmd_opt import_opts[];
	char keys[256], rows[256];
	size_t used = 0;
	int k;

	columns_keys(keys, sizeof keys);
	rows[0] = '\0';
	for (k = 0; import_opts[k].key != NULL; k++)
		used += (size_t)snprintf(rows + used, sizeof rows - used, "%s%s", k ? "|" : "",
		    import_opts[k].key);
	ok(strcmp(keys, rows) == 0, "import's options are the column keys (%s vs %s)", rows,
	    keys);
}

/* Every options template fits struct args (CMD_MAX_OPTS), commands and sub-commands. */
static int
opts_count(const struct cmd_entry *e)
{
	int k = 0;

	while (e->opts != NULL && e->opts[k].key != NULL)
		k++;
	return k;
}

static void
test_opts_fit(void)
{
	int worst = 0, n;
	size_t i, j;

	for (i = 0; i < cmd_table_len; i++) {
		if ((n = opts_count(cmd_table[i])) > worst)
			worst = n;
		for (j = 0; cmd_table[i]->sub != NULL && cmd_table[i]->sub[j].name != NULL; j++)
			if ((n = opts_count(&cmd_table[i]->sub[j])) > worst)
				worst = n;
	}
	ok(worst >= 14 && worst <= CMD_MAX_OPTS, "the largest options template (%d) fits "
	    "CMD_MAX_OPTS %d", worst, CMD_MAX_OPTS);
}

/* Under EVBENCH_CHECK_RESULTS a run with a result outside its schema is not stored. */
static void
test_schema_refusal(void)
{
	extern const struct run_schema ev_size_schema;
	struct session s;
	struct ev_run *r;

	sess_init(&s);
	setenv("EVBENCH_CHECK_RESULTS", "1", 1);
	r = run_new("size", "t");
	run_use_schema(r, &ev_size_schema);
	run_set(r, "motor_power_kW", 30, "kW");
	ok(sess_put_run(&s, r, NULL) == 0, "a size run within its schema is stored");
	r = run_new("size", "t");
	run_use_schema(r, &ev_size_schema);
	run_set(r, "motor_power_kW", 30, "kW");
	run_set(r, "bogus_kW", 1, "kW");
	ok(sess_put_run(&s, r, NULL) != 0 && strstr(s.errbuf, "internal: result bogus_kW (kW) "
	    "is not in the result schema of size runs") != NULL,
	    "one with an undeclared result is refused: %s", s.errbuf);
	r = run_new("nosuch", "t");
	run_set(r, "x", 1, "");
	ok(sess_put_run(&s, r, NULL) != 0 && strstr(s.errbuf, "internal: nosuch runs have no "
	    "result schema") != NULL, "a run with no schema is refused: %s", s.errbuf);
	r = run_new("lap", "t");
	run_use_schema(r, &ev_size_schema);
	ok(sess_put_run(&s, r, NULL) != 0 && strstr(s.errbuf, "internal: lap runs have a "
	    "result schema that result-schemas.c does not list") != NULL,
	    "one whose schema is not its kind's listed one is refused: %s", s.errbuf);
	unsetenv("EVBENCH_CHECK_RESULTS");
	r = run_new("nosuch", "t");
	ok(sess_put_run(&s, r, NULL) == 0, "without the check a run with no schema is stored");
	setenv("EVBENCH_CHECK_RESULTS", "1", 1);
	sess_free(&s);
}

int
main(void)
{
	struct session s;
	struct ev_strbuf text = { 0 };

	if (getenv("EVBENCH_DATADIR") == NULL)
		setenv("EVBENCH_DATADIR", SRCDIR "/data", 1);
	sess_init(&s);
	s.quiet = 1;

	/* Table cells keep their width: an exploding estimate in e-notation, not wider. */
	{
		char b[32];

		rfmt_fit(b, 7, 2, 1, 31.468);
		ok(strcmp(b, " +31.47") == 0, "rfmt_fit: a number that fits: %%+7.2f (\"%s\")", b);
		rfmt_fit(b, 7, 2, 1, 123456.789);
		ok(strlen(b) == 7, "rfmt_fit: 123456.789 in 7 characters (\"%s\")", b);
		ok(strcmp(b, " +1e+05") == 0, "rfmt_fit: as many digits as fit (\"%s\")", b);
		rfmt_fit(b, 9, 2, 0, -9.87654e12);
		ok(strcmp(b, "-9.88e+12") == 0, "rfmt_fit: -9.87654e12 in 9 (\"%s\")", b);
		rfmt_fit(b, 9, 2, 0, 1234567.5);
		ok(strcmp(b, "1234567.50") != 0 && strcmp(b, "1.235e+06") == 0,
		    "rfmt_fit: 1234567.5 in 9, not 10 (\"%s\")", b);
	}

	/* Without a front end, plots and live views are refused, not crashed. */
	ok(script_run_line(&s, "run fullthrottle") == 0, "run fullthrottle without a front end");
	near(result(&s, "vmax_kmh"), 139.8347898, 5e-8, "vmax_kmh 139.8347898 (the REPL's figure)");
	ok(script_run_line(&s, "plot v vs t") != 0 && strstr(s.errbuf, "front end") != NULL,
	    "plot without a front end is refused: %s", s.errbuf);
	ok(script_run_line(&s, "run fullthrottle live") != 0 &&
	    strstr(s.errbuf, "front end") != NULL, "live without a front end is refused");

	s.fe = &fake;
	ok(script_run_line(&s, "plot v vs t") == 0 && nplot == 1, "plot goes to the front end");
	ok(strncmp(last_script, "$evb << EOD\n", 12) == 0 && script_has_axes,
	    "the front end gets the whole gnuplot script (data, plot, units)");
	is_str(last_file, "v-vs-t", "named after the plot when no file is given");
	ok(script_run_line(&s, "plot fullthrottle to ft.png") == 0 && nplot == 2,
	    "a recipe goes to the front end");
	is_str(last_file, "ft.png", "to FILE is passed on");
	ok(sess_plot_text(&s, "plot x", 40, 10, &text) == 0 && strcmp(text.s, "40x10") == 0,
	    "text plots go to the front end");

	live_ok = 0;
	ok(script_run_line(&s, "run fullthrottle live") != 0 &&
	    strstr(s.errbuf, "fake front end: no terminal") != NULL && nlive == 0,
	    "live refused by the front end before the run");
	live_ok = 1;
	ok(script_run_line(&s, "run fullthrottle live") == 0 && nlive == 1,
	    "run fullthrottle live replays through the front end");
	near(last_scale, 1, 0, "full throttle replays in real time");
	ok(last_npoints > 10, "the replayed run has its series (%zu points)", last_npoints);
	ok(script_run_line(&s, "course flat 10; run constspeed 100 km/h live") == 0 &&
	    nlive == 2, "run constspeed live");
	near(last_scale, 10, 0, "course runs replay 10 times faster");
	near(result(&s, "distance_km"), 10, 1e-9, "over the flat 10 km course");

	/* Sub-command rows and their options work the same without the REPL. */
	ok(script_run_line(&s, "dte errcurve as ec") == 0 && s.runs.last != NULL &&
	    strcmp(s.runs.last->name, "ec") == 0, "dte errcurve as NAME");
	ok(script_run_line(&s, "dte run bogus=1") != 0 &&
	    strstr(s.errbuf, "expected one of: temp=, seed=") != NULL,
	    "unknown option refused: %s", s.errbuf);
	test_progress(&s);
	sb_free(&text);
	sess_free(&s);
	test_import_keys();
	test_opts_fit();
	test_schema_refusal();
	return tap_done();
}
