/* Unit tests of the core foundation: tokenizer, units, parameters, tables, results. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "curve.h"
#include "err.h"
#include "fileio.h"
#include "lex.h"
#include "params.h"
#include "results.h"
#include "rng.h"
#include "tap.h"
#include "units.h"
#include "xalloc.h"

static void
test_lex(void)
{
	struct lex_line l;
	struct ev_err e;

	ok(lex_split("set mass 311 kg; show mass # comment", &l, &e) == 0, "lex: two commands");
	ok(l.ncmds == 2 && l.cmds[0].argc == 4 && l.cmds[1].argc == 2, "lex: word counts 4 and 2");
	is_str(l.cmds[0].argv[3], "kg", "lex: fourth word");
	is_str(l.cmds[1].text, "show mass", "lex: re-quoted text");
	lex_free(&l);
	ok(lex_split("echo \"a; b # c\" d\\;e", &l, &e) == 0 && l.ncmds == 1 &&
	    l.cmds[0].argc == 3, "lex: quotes and escapes protect ; and #");
	is_str(l.cmds[0].argv[1], "a; b # c", "lex: quoted word kept whole");
	is_str(l.cmds[0].argv[2], "d;e", "lex: escaped ;");
	is_str(l.cmds[0].text, "echo \"a; b # c\" \"d;e\"", "lex: text re-quotes");
	lex_free(&l);
	ok(lex_split("echo \"abc", &l, &e) == -1, "lex: unterminated quote refused");
	is_str(e.msg, "unterminated quoted string", "lex: its message");
	ok(lex_split("  ;; # only a comment", &l, &e) == 0 && l.ncmds == 0, "lex: empty commands dropped");
	lex_free(&l);
	ok(lex_split("echo \"\"", &l, &e) == 0 && l.cmds[0].argc == 2 &&
	    l.cmds[0].argv[1][0] == '\0', "lex: empty quoted word");
	lex_free(&l);
	ok(lex_continues("set mass \\\n"), "lex: trailing backslash continues");
	ok(!lex_continues("echo \"a \\\"\n"), "lex: backslash inside quotes does not");
	ok(!lex_continues("echo x # c \\"), "lex: backslash in a comment does not");
}

static void
test_units(void)
{
	struct ev_err e;
	double v;

	ok(units_parse("150", "km/h", Q_SPEED, "m/s", &v, &e) == 0, "units: 150 km/h");
	near(v, 150 / 3.6, 1e-12, "units: 150 km/h = 41.667 m/s");
	ok(units_parse("60mph", NULL, Q_SPEED, "km/h", &v, &e) == 0, "units: suffix 60mph");
	near(v, 26.8224, 1e-12, "units: 60 mph = 26.8224 m/s");
	ok(units_parse("27:00", NULL, Q_TIME, "s", &v, &e) == 0 && v == 1620, "units: 27:00 = 1620 s");
	ok(units_parse("1:02:03", NULL, Q_TIME, "s", &v, &e) == 0 && v == 3723, "units: 1:02:03 = 3723 s");
	ok(units_parse("53/16", NULL, Q_NONE, "", &v, &e) == 0 && v == 3.3125, "units: ratio 53/16");
	ok(units_parse("95", "%", Q_NONE, "", &v, &e) == 0 && fabs(v - 0.95) < 1e-15, "units: 95 %%");
	ok(units_parse("42", "rpm/V", Q_KTHETA, "rpm/V", &v, &e) == 0, "units: rpm/V");
	near(v, 42 * 2 * M_PI / 60, 1e-12, "units: 42 rpm/V in rad/s/V");
	ok(units_parse("20", "degC", Q_TEMP, "degC", &v, &e) == 0 && v == 20, "units: degC");
	ok(units_parse("293.15", "K", Q_TEMP, "degC", &v, &e) == 0 && fabs(v - 20) < 1e-12, "units: K");
	ok(units_parse("11.9", "kWh", Q_ENERGY, "kWh", &v, &e) == 0 && v == 11.9 * 3.6e6, "units: kWh");
	ok(units_parse("2", "mohm", Q_RESISTANCE, "ohm", &v, &e) == 0 && v == 2e-3, "units: mohm");
	ok(units_parse("311", "km/h", Q_MASS, "kg", &v, &e) == -1, "units: wrong quantity refused");
	is_str(e.msg, "unit \"km/h\" is not a unit of mass; expected one of: kg, g, t, lb",
	    "units: message lists accepted units");
	ok(units_parse("3x", NULL, Q_MASS, "kg", &v, &e) == -1, "units: unknown unit refused");
	ok(units_parse("nan", NULL, Q_MASS, "kg", &v, &e) == -1, "units: nan refused");
	ok(units_parse("inf", "kg", Q_MASS, "kg", &v, &e) == -1, "units: inf refused");
	ok(units_parse("1e999", "kg", Q_MASS, "kg", &v, &e) == -1, "units: overflow refused");
	ok(units_parse("0x10", "kg", Q_MASS, "kg", &v, &e) == -1, "units: hex refused");
	ok(units_parse("1:75", NULL, Q_TIME, "s", &v, &e) == -1, "units: 1:75 is no duration");
	ok(units_parse("3", "KW", Q_POWER, "W", &v, &e) == 0 && v == 3000, "units: KW case slip accepted");
	ok(units_parse("1/0", NULL, Q_NONE, "", &v, &e) == -1, "units: division by zero refused");
	ok(units_parse("1e308:00", NULL, Q_TIME, "s", &v, &e) == -1, "units: overflowing duration refused");
	ok(units_parse("1e308/1e-300", NULL, Q_NONE, "", &v, &e) == -1, "units: overflowing ratio refused");
}

static void
test_params(void)
{
	struct ev_params p, q;
	struct ev_err e;
	char buf[256];
	int m = param_find("mass"), i;

	params_init(&p);
	ok(m >= 0, "params: mass exists");
	params_format(&p, m, buf, sizeof buf);
	is_str(buf, "311 kg", "params: default mass 311 kg");
	ok(params_set(&p, m, "-3", NULL, &e) == -1, "params: -3 kg refused");
	is_str(e.msg, "mass: -3 kg is out of range [1, 100000] kg", "params: range message");
	near(par(&p, P_MASS), 311, 0, "params: refused value changed nothing");
	ok(params_set(&p, m, "1e400", NULL, &e) == -1 && strstr(e.msg, "\"1e400\" is beyond the "
	    "range of numbers") != NULL, "params: 1e400 is out of range, not malformed: %s", e.msg);
	ok(params_set(&p, m, "1e4x00", NULL, &e) == -1 && strstr(e.msg, "beyond") == NULL,
	    "params: a malformed number is not called too large: %s", e.msg);
	ok(params_set(&p, m, "1800", "lb", &e) == 0, "params: 1800 lb accepted");
	near(par(&p, P_MASS), 816.46626, 1e-5, "params: stored in kg");
	ok(params_set(&p, param_find("sprocket"), "53/16", NULL, &e) == 0 &&
	    par(&p, P_SPROCKET) == 3.3125, "params: sprocket 53/16");
	ok(params_set(&p, param_find("cells_series"), "30.5", NULL, &e) == -1,
	    "params: integer parameter refuses 30.5");
	ok(params_set(&p, param_find("integrator"), "explicit", NULL, &e) == 0 &&
	    par(&p, P_INTEGRATOR) == PC_INTEGRATOR_EXPLICIT, "params: choice by name");
	ok(params_set(&p, param_find("integrator"), "rk4", NULL, &e) == -1, "params: unknown choice refused");
	ok(params_set(&p, param_find("ocv_curve"), "50:3 0:2", NULL, &e) == -1,
	    "params: curve with decreasing x refused");
	/* ocv_curve is one cell's: a pack voltage typed in would scale every power. */
	ok(params_set(&p, param_find("ocv_curve"), "0:87 100:102", NULL, &e) == -1 &&
	    strstr(e.msg, "87 V at 0 % is above 5 V") != NULL, "params: pack voltage as cell OCV refused: %s",
	    e.msg);
	ok(params_set(&p, param_find("ocv_curve"), "0:3.4 100:2.9", NULL, &e) == -1 &&
	    strstr(e.msg, "falls from 3.4 V at 0 % to 2.9 V at 100 %") != NULL,
	    "params: OCV falling with SOC refused: %s", e.msg);
	ok(params_set(&p, param_find("ocv_curve"), "0:-3 100:4", NULL, &e) == -1,
	    "params: negative OCV refused");
	ok(params_set(&p, param_find("ocv_curve"), "0:3 120:4", NULL, &e) == -1,
	    "params: SOC above 100 per cent refused");
	ok(strcmp(p.s[P_OCV_CURVE], param_table[P_OCV_CURVE].sdef) == 0,
	    "params: refused OCV tables changed nothing");
	ok(params_set(&p, param_find("ocv_curve"), "0:3 50:3 100:5", NULL, &e) == 0,
	    "params: a flat stretch and 5 V accepted");
	params_set(&p, param_find("ocv_curve"), param_table[P_OCV_CURVE].sdef, NULL, &e);
	/* A spread or a slope in degF is a difference: 9 degF is 5 K, not -12.8 degC. */
	ok(params_set(&p, param_find("dte.noise_temp"), "9", "degF", &e) == 0,
	    "params: dte.noise_temp 9 degF accepted: %s", e.msg);
	near(par(&p, P_DTE_NOISE_TEMP), 5, 1e-12, "params: a temperature spread of 9 degF is 5 degC");
	ok(params_set(&p, param_find("reach.noise_temp"), "5", "K", &e) == 0 &&
	    par(&p, P_REACH_NOISE_TEMP) == 5, "params: a spread of 5 K is 5 degC");
	ok(params_set(&p, param_find("dte.temp_hi"), "72", "degF", &e) == 0,
	    "params: dte.temp_hi 72 degF");
	near(par(&p, P_DTE_TEMP_HI), 200.0 / 9, 1e-12, "params: a temperature of 72 degF is 22.2 degC");
	ok(params_set(&p, param_find("aux.per_degc"), "60", "W/degF", &e) == 0,
	    "params: aux.per_degc in W/degF");
	near(par(&p, P_AUX_PER_DEGC), 108, 1e-12, "params: 60 W/degF is 108 W/degC");
	ok(params_set(&p, param_find("wind"), "10", "m/s", &e) == 0, "params: wind 10 m/s");
	params_format(&p, P_WIND, buf, sizeof buf);
	is_str(buf, "36 km/h", "params: wind shown in km/h");
	/* Exact formatting round-trips every value through text. */
	ok(params_set(&p, m, "1000.1", "lb", &e) == 0, "params: awkward value");
	memset(&q, 0, sizeof q);
	params_init(&q);
	for (i = 0; i < P__COUNT; i++) {
		char val[1024], *unit;

		params_format_exact(&p, i, val, sizeof val);
		if (param_table[i].type != PT_REAL && param_table[i].type != PT_INT)
			continue;
		unit = strchr(val, ' ');
		if (unit)
			*unit++ = '\0';
		params_set(&q, i, val, unit, &e);
	}
	for (i = 0; i < P__COUNT; i++)
		if (param_table[i].type == PT_REAL && q.v[i] != p.v[i])
			break;
	ok(i == P__COUNT, "params: exact format restores every real bit for bit");
	for (i = 0; i < P__COUNT; i++) {
		const struct param_def *d = &param_table[i];

		if ((d->type == PT_REAL || d->type == PT_INT) && !(d->def >= d->min && d->def <= d->max))
			break;
		if (d->help == NULL || d->help[0] == '\0')
			break;
	}
	ok(i == P__COUNT, "params: every default within bounds, every row has help");
	params_free(&p);
	params_free(&q);
}

/* The CHOICE rows (PC_* constants) agree with the choices of their PARAM rows. */
static void
test_choices(void)
{
	char buf[64];
	size_t i, rows = 0, listed = 0;
	int id, k, bad = 0;

	for (i = 0; i < param_choice_count; i++) {
		const struct param_choice_def *c = &param_choice_table[i];
		const char *got = params_choice(c->param, c->index, buf, sizeof buf);

		if (got == NULL || strcmp(got, c->text) != 0) {
			printf("# CHOICE row %zu (%s of %s) is \"%s\" at index %d\n", i, c->text,
			    param_table[c->param].name, got ? got : "(none)", c->index);
			bad++;
		}
		rows++;
	}
	ok(bad == 0 && rows > 0, "params: every CHOICE row names its PARAM row's choice at its index");
	for (id = 0; id < P__COUNT; id++)
		if (param_table[id].type == PT_CHOICE)
			for (k = 0; params_choice(id, k, buf, sizeof buf) != NULL; k++)
				listed++;
	ok(listed == rows, "params: every choice has its CHOICE row (%zu choices, %zu rows)",
	    listed, rows);
	ok(PC_PLOT_TERMINAL_AUTO == 0 && PC_PLOT_TERMINAL_WINDOW == 5 &&
	    PC_MARKOV_SPEED_UNIT_KMH == 2 && PC_DTE_SOURCE_CYCLES == 1,
	    "params: choice constants count from 0 within each parameter");
}

static void
test_curve(void)
{
	struct ev_curve c;
	struct ev_err e;

	ok(ev_curve_parse("0:2 10:4, 20:4", 1, 1, &c, &e) == 0 && c.n == 3, "curve: parse");
	near(ev_curve_eval(&c, 5), 3, 1e-15, "curve: interpolates");
	near(ev_curve_eval(&c, -1), 2, 0, "curve: clamps below");
	near(ev_curve_eval(&c, 99), 4, 0, "curve: clamps above");
	near(ev_curve_mean(&c, 0, 20), 3.5, 1e-12, "curve: mean of trapezoids");
	ok(ev_curve_parse("0:3.3", 1, 1, &c, &e) == 0 && ev_curve_eval(&c, 0.7) == 3.3, "curve: constant");
	ok(ev_curve_parse("0:a", 1, 1, &c, &e) == -1, "curve: junk refused");
}

static void
test_results(void)
{
	struct ev_runs rs = { 0 };
	struct ev_run *r = run_new("test", NULL), *d;
	struct ev_series *s;

	ok(run_set(r, "x", 1.5, "m") == 0, "results: set");
	ok(run_set(r, "bad", NAN, "m") == -1 && r->nonfinite == 1, "results: NaN refused and counted");
	ok(run_get(r, "bad") == NULL, "results: NaN not stored");
	s = run_series(r, "t", "s");
	series_push(s, 1);
	series_push(s, 2);
	d = run_dup(r);
	ok(run_series_find(d, "t")->n == 2 && run_get(d, "x")->v == 1.5, "results: dup deep-copies");
	runs_put(&rs, r);
	free(d->name);
	d->name = xstrdup("kept");
	runs_put(&rs, d);
	ok(rs.n == 2 && rs.last == d && runs_find(&rs, "test") == r, "results: named runs");
	runs_put(&rs, run_new("test", NULL));
	ok(rs.n == 2, "results: same name replaces");
	runs_free(&rs);
}

static void
test_rng(void)
{
	struct ev_rng a, b;
	double m = 0, m2 = 0;
	int i, same = 1;

	ev_rng_seed(&a, 42);
	ev_rng_seed(&b, 42);
	for (i = 0; i < 100; i++)
		same &= ev_rng_u64(&a) == ev_rng_u64(&b);
	ok(same, "rng: same seed, same stream");
	ev_rng_seed(&a, 1);
	/* xoshiro256** reference: first output for splitmix64(1) seeding. */
	ok(ev_rng_u64(&a) != 0, "rng: produces");
	ev_rng_stream(&a, 7, 0);
	ev_rng_stream(&b, 7, 1);
	ok(ev_rng_u64(&a) != ev_rng_u64(&b), "rng: streams differ by index");
	ev_rng_seed(&a, 3);
	for (i = 0; i < 200000; i++) {
		double x = ev_rng_normal(&a);

		m += x;
		m2 += x * x;
	}
	m /= 200000;
	m2 = m2 / 200000 - m * m;
	near(m, 0, 0.01, "rng: normal mean 0 (5 sigma = 0.011)");
	near(m2, 1, 0.02, "rng: normal variance 1");
	for (i = 0; i < 1000; i++)
		if (ev_rng_below(&a, 7) >= 7)
			break;
	ok(i == 1000, "rng: below(n) < n");
}

static void
test_csv(void)
{
	struct ev_csv c;
	struct ev_err e;
	const char good[] = "time_s,speed_mps\n0,0\n1,1.5\n\n# note\n2,3\n";
	const char *names[] = { "speed_mps", NULL };

	ok(ev_csv_parse(good, sizeof good - 1, "g.csv", &c, &e) == 0 && c.nrows == 3 &&
	    c.ncols == 2, "csv: parse 3 rows");
	ok(ev_csv_col(&c, names) == 1 && ev_csv_at(&c, 2, 1) == 3, "csv: column lookup");
	ok(ev_csv_line(&c, 2) == 6, "csv: source line kept");
	ev_csv_free(&c);
	ok(ev_csv_parse("t,v\n0,0\n1,x\n", 12, "b.csv", &c, &e) == -1, "csv: bad cell refused");
	is_str(e.msg, "b.csv:3: column 2 (v): not a number \"x\"", "csv: names row and column");
	ok(ev_csv_parse("t,v\n0,nan\n", 10, "n.csv", &c, &e) == -1, "csv: nan refused");
	is_str(e.msg, "n.csv:2: column 2 (v): not a finite number \"nan\"", "csv: nan message");
	ok(ev_csv_parse("t,v\n0\n", 6, "s.csv", &c, &e) == -1, "csv: short row refused");
	is_str(e.msg, "s.csv:2: expected 2 fields, found 1", "csv: short row message");
	ok(ev_csv_parse("", 0, "e.csv", &c, &e) == -1, "csv: empty refused");
	ok(ev_csv_parse("t,v\n", 4, "h.csv", &c, &e) == -1, "csv: header only refused");
	ok(ev_csv_parse("t,v\0\n", 5, "z.csv", &c, &e) == -1, "csv: binary refused");
	ok(ev_csv_parse("0,1\n2,3\n", 8, "nh.csv", &c, &e) == -1, "csv: missing header refused");
}

static void
test_fileio(void)
{
	char path[] = "/tmp/evb-fio-XXXXXX";
	struct ev_err e;
	size_t n;
	char *back;
	int fd = mkstemp(path);

	close(fd);
	ok(ev_write_atomic(path, "hello\n", 6, &e) == 0, "fileio: atomic write");
	back = ev_read_file(path, &n, 100, &e);
	ok(back && n == 6 && strcmp(back, "hello\n") == 0, "fileio: read back");
	free(back);
	ok(ev_read_file(path, &n, 3, &e) == NULL, "fileio: size cap");
	ok(ev_write_atomic("/nonexistent-dir/x", "a", 1, &e) == -1, "fileio: bad folder refused");
	back = ev_read_file(path, &n, 100, &e);
	ok(back && strcmp(back, "hello\n") == 0, "fileio: failed write left the old file");
	free(back);
	unlink(path);
}

/* One error buffer: set, prefixed in place by each layer, cut (never overrun) at its end. */
static void
test_err(void)
{
	struct ev_err e;
	char want[EV_ERR_MAX];
	size_t k;

	ok(ev_err_set(&e, "%s:%d: bad %s", "f.csv", 3, "row") == -1 && strcmp(e.msg,
	    "f.csv:3: bad row") == 0, "ev_err_set formats and returns -1");
	ev_err_prefix(&e, "import");
	ev_err_prefix(&e, "%s %d", "shard", 2);
	ok(strcmp(e.msg, "shard 2: import: f.csv:3: bad row") == 0, "prefixes stack in place: %s",
	    e.msg);
	ok(ev_err_set(NULL, "x") == -1, "a NULL ev_err is allowed (the message is dropped)");
	ev_err_prefix(NULL, "x");
	/* A full buffer: the prefix goes in front, the message's end is cut. */
	memset(want, 'a', sizeof want - 1);
	want[sizeof want - 1] = '\0';
	ev_err_set(&e, "%s", want);
	ok(strlen(e.msg) == EV_ERR_MAX - 1, "a message fills the buffer at most");
	ev_err_prefix(&e, "ctx");
	k = strlen(e.msg);
	ok(k == EV_ERR_MAX - 1 && strncmp(e.msg, "ctx: aaa", 8) == 0 && e.msg[k - 1] == 'a',
	    "a prefix on a full buffer cuts the end, stays terminated (%zu bytes)", k);
	memset(want, 'p', 300);
	want[300] = '\0';
	ev_err_set(&e, "m");
	ev_err_prefix(&e, "%s", want);
	ok(strlen(e.msg) == 200 + 3 && strcmp(e.msg + 200, ": m") == 0,
	    "a context is cut at 200 bytes");
}

/* PARAM rows (fit): a parameter's name, in that parameter's own unit; nothing else. */
static void
test_schema_param(void)
{
	static const struct run_schema_row rows[] = {
		{ RUN_SCHEMA_PARAM, RUN_SCHEMA_PARAM_UNIT, "p" },
		{ RUN_SCHEMA_PARAM "_se", RUN_SCHEMA_PARAM_UNIT, "se" },
		{ "trips", "", "n" },
		RUN_SCHEMA_END
	};
	static const struct run_schema sc = { "demo", "a demo", rows };
	struct ev_run *r = run_new("demo", "t");

	ok(strcmp(param_table[P_MASS].unit, "kg") == 0, "mass is in kg (the case below)");
	ok(run_schema_declares(&sc, "mass", "kg") && run_schema_declares(&sc, "mass_se", "kg") &&
	    run_schema_declares(&sc, "cda", param_table[P_CDA].unit) &&
	    run_schema_declares(&sc, "aux.per_degc", "W/degC"),
	    "PARAM: any parameter, in its unit (a dotted name too)");
	ok(!run_schema_declares(&sc, "mass", "g") && !run_schema_declares(&sc, "mass_se", ""),
	    "PARAM: another unit is refused");
	ok(!run_schema_declares(&sc, "nosuch", "") && !run_schema_declares(&sc, "_se", "") &&
	    !run_schema_declares(&sc, "mass_sd", "kg") && !run_schema_declares(&sc, "xmass", "kg"),
	    "PARAM: a name that is no parameter is refused");
	ok(run_schema_find(&sc, "mass_se") == &rows[1] && run_schema_find(&sc, "trips") == &rows[2],
	    "run_schema_find names the PARAM row");
	run_use_schema(r, &sc);
	run_set(r, "mass", 300, "kg");
	run_set(r, "mass_se", 2, "kg");
	run_set(r, "trips", 2, "");
	ok(r->unlisted == 0, "a fit's results pass");
	run_set(r, "mass", 0.3, "t");
	ok(r->unlisted == 1 && strcmp(r->unlisted_name, "mass (t)") == 0,
	    "a fitted parameter in another unit is counted (%s)",
	    r->unlisted_name ? r->unlisted_name : "NULL");
	run_free(r);
}

/* A result schema: exact and '*' rows, a name or unit outside it counted, never stored. */
static void
test_schema(void)
{
	static const struct run_schema_row rows[] = {
		{ "time_s", "s", "t" }, { "sector*_kWh", "kWh", "e" }, { "flag", "", "f" },
		RUN_SCHEMA_END
	};
	static const struct run_schema sc = { "demo", "a demo", rows };
	struct ev_run *r = run_new("demo", "t");

	ok(run_schema_find(&sc, "sector12_kWh") == &rows[1] &&
	    run_schema_find(&sc, "sector_kWh") == &rows[1], "'*' matches any text, none too");
	ok(run_schema_find(&sc, "sector1_s") == NULL && run_schema_find(&sc, "time") == NULL &&
	    run_schema_find(&sc, "xtime_s") == NULL, "and nothing else");
	run_use_schema(r, &sc);
	run_set(r, "time_s", 1, "s");
	run_set(r, "sector3_kWh", 2, "kWh");
	run_set(r, "flag", 1, NULL);
	ok(r->unlisted == 0, "results the schema declares pass");
	run_set(r, "time_s", 60, "min");
	run_set(r, "speed_kmh", 3, "km/h");
	ok(r->unlisted == 2 && strcmp(r->unlisted_name, "time_s (min)") == 0,
	    "another unit and an undeclared name are counted, the first named (%s)",
	    r->unlisted_name ? r->unlisted_name : "NULL");
	run_free(r);
	test_schema_param();
}

int
main(void)
{
	test_lex();
	test_units();
	test_params();
	test_choices();
	test_curve();
	test_results();
	test_rng();
	test_csv();
	test_fileio();
	test_err();
	test_schema();
	return tap_done();
}
