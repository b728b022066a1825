/*
 * The column vocabulary and CSV dialects (issue 14), table-driven: every reader
 * (run cycle, markov traces, courses) over a matrix of header spellings, units and
 * dialects must give the same numbers: UDDS in m/s, km/h, mph, kph, with commas,
 * semicolons and decimal commas, tabs, a BOM and CRLF, quotes, title lines,
 * ISO 8601 and Unix timestamps: 11.99 km and one energy to 1e-9.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "course.h"
#include "csv.h"
#include "design.h"
#include "params.h"
#include "tap.h"
#include "trace.h"
#include "xalloc.h"

#define UDDS_KM 11.99023866	/* the shipped udds.csv, trapezoidal distance */

static double *udds_t, *udds_v;
static size_t udds_n;

static int
load_udds(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	char *path = xasprintf("%s/data/cycles/udds.csv", src);
	struct ev_csv c;
	struct ev_err e;
	size_t i;

	if (ev_csv_load(path, &c, &e) != 0) {
		printf("# %s\n", e.msg);
		free(path);
		return -1;
	}
	free(path);
	udds_n = c.nrows;
	udds_t = xmalloc(udds_n * sizeof *udds_t);
	udds_v = xmalloc(udds_n * sizeof *udds_v);
	for (i = 0; i < udds_n; i++) {
		udds_t[i] = ev_csv_at(&c, i, 0);
		udds_v[i] = ev_csv_at(&c, i, 1);
	}
	ev_csv_free(&c);
	return 0;
}

/* One dialect of the matrix: how the file is written. */
struct dialect {
	const char *what;
	const char *title;	/* lines before the header, or "" */
	const char *header;	/* with %c for the delimiter */
	char delim;
	double speed_div;	/* the file holds v / speed_div */
	int time_form;		/* 0 seconds, 1 ISO 8601, 2 Unix seconds */
	int grade_form;		/* -1 none, 0 fraction, 1 %, 2 rad, 3 deg, 4 zeros */
	int bom, crlf, quote, decimal_comma;
};

static const struct dialect matrix[] = {
	{ "time_s,speed_mps", "", "time_s%cspeed_mps", ',', 1, 0, -1, 0, 0, 0, 0 },
	{ "time_s,speed_kmh", "", "time_s%cspeed_kmh", ',', 1 / 3.6, 0, -1, 0, 0, 0, 0 },
	{ "time_s,speed_mph", "", "time_s%cspeed_mph", ',', 0.44704, 0, -1, 0, 0, 0, 0 },
	{ "time_s,speed_kph", "", "time_s%cspeed_kph", ',', 1 / 3.6, 0, -1, 0, 0, 0, 0 },
	{ "export form t (s),v (km/h)", "", "t (s)%cv (km/h)", ',', 1 / 3.6, 0, -1, 0, 0, 0, 0 },
	{ "Time [s];Velocity [km/h], decimal commas", "", "Time [s]%cVelocity [km/h]", ';',
	    1 / 3.6, 0, -1, 0, 0, 0, 1 },
	{ "semicolons in mph", "", "time_s%cspeed_mph", ';', 0.44704, 0, -1, 0, 0, 0, 0 },
	{ "tabs, m/s", "", "Time [s]%cSpeed [m/s]", '\t', 1, 0, -1, 0, 0, 0, 0 },
	{ "BOM and CRLF", "", "time_s%cspeed_kmh", ',', 1 / 3.6, 0, -1, 1, 1, 0, 0 },
	{ "quoted fields", "", "\"t (s)\"%c\"v (km/h)\"", ',', 1 / 3.6, 0, -1, 0, 0, 1, 0 },
	{ "EPA title lines", "EPA Urban Dynamometer Driving Schedule\n# 1369 s, 7.45 mi\n",
	    "Test Time (s)%cSpeed (mph)", ',', 0.44704, 0, -1, 0, 0, 0, 0 },
	{ "ISO 8601 timestamps", "", "timestamp%cspeed_kmh", ',', 1 / 3.6, 1, -1, 0, 0, 0, 0 },
	{ "Unix seconds", "", "unix_time%cspeed_mps", ';', 1, 2, -1, 0, 1, 0, 1 },
	{ "a grade column of zeros", "", "time_s%cspeed_mps%cgrade", ',', 1, 0, 4, 0, 0, 0, 0 },
};

static const struct dialect graded[] = {
	{ "grade (fraction)", "", "time_s%cspeed_kmh%cgrade", ',', 1 / 3.6, 0, 0, 0, 0, 0, 0 },
	{ "grade_pct", "", "time_s%cspeed_kmh%cgrade_pct", ';', 1 / 3.6, 0, 1, 0, 0, 0, 1 },
	{ "grade_rad", "", "time_s%cspeed_kmh%cgrade_rad", ',', 1 / 3.6, 0, 2, 0, 0, 0, 0 },
	{ "Grade [deg]", "", "t (s)%cv (km/h)%cGrade [deg]", '\t', 1 / 3.6, 0, 3, 0, 0, 0, 0 },
};

/* A hilly road: the grade over time, rise/run. */
static double
grade_at(size_t i)
{
	return 0.03 * sin((double)i / 60.0);
}

static void
put_num(struct ev_strbuf *b, double v, const struct dialect *d)
{
	char num[40], *p;

	snprintf(num, sizeof num, "%.17g", v == 0 ? 0.0 : v);
	if (d->decimal_comma)
		for (p = num; *p; p++)
			if (*p == '.')
				*p = ',';
	sb_printf(b, d->quote ? "\"%s\"" : "%s", num);
}

static void
put_time(struct ev_strbuf *b, double t, const struct dialect *d)
{
	if (d->time_form == 1) {
		/* 2024-03-01T08:00:00Z + t (t < 86400, whole seconds) */
		long s = (long)t;

		sb_printf(b, "2024-03-01T%02ld:%02ld:%02ldZ", 8 + s / 3600, s / 60 % 60, s % 60);
	} else
		put_num(b, d->time_form == 2 ? 1709280000.0 + t : t, d);
}

/* The UDDS as a file in dialect d. */
static char *
make_file(const struct dialect *d, size_t *len)
{
	struct ev_strbuf b = { 0 };
	const char *eol = d->crlf ? "\r\n" : "\n", *h;
	size_t i;

	if (d->bom)
		sb_printf(&b, "\xef\xbb\xbf");
	sb_printf(&b, "%s", d->title);
	for (h = d->header; *h; h++)
		if (h[0] == '%' && h[1] == 'c') {
			sb_printf(&b, "%c", d->delim);
			h++;
		} else
			sb_printf(&b, "%c", *h);
	sb_printf(&b, "%s", eol);
	for (i = 0; i < udds_n; i++) {
		double g = grade_at(i);

		put_time(&b, udds_t[i], d);
		sb_printf(&b, "%c", d->delim);
		put_num(&b, udds_v[i] / d->speed_div, d);
		if (d->grade_form >= 0) {
			sb_printf(&b, "%c", d->delim);
			put_num(&b, d->grade_form == 0 ? g : d->grade_form == 1 ? 100 * g :
			    d->grade_form == 2 ? atan(g) : d->grade_form == 3 ?
			    atan(g) * 180 / M_PI : 0, d);
		}
		sb_printf(&b, "%s", eol);
	}
	*len = b.n;
	return b.s;
}

/* run cycle over dialect d: distance (km) and energy (kWh). */
static int
run_cycle(const struct dialect *d, double *km, double *kwh, struct ev_err *e)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	struct ev_params p;
	struct col_data cd;
	struct ev_run *r;
	size_t len;
	char *text = make_file(d, &len);
	int rc;

	rc = columns_read(text, len, d->what, &rq, &cd, e);
	free(text);
	if (rc != 0)
		return -1;
	params_init(&p);
	rc = ev_run_cycle(&p, &cd, d->what, NULL, &r, e);
	col_data_free(&cd);
	params_free(&p);
	if (rc != 0)
		return -1;
	*km = run_get(r, "distance_km")->v;
	*kwh = run_get(r, "energy_kWh")->v;
	run_free(r);
	return 0;
}

static void
test_cycle_matrix(void)
{
	double km0 = 0, kwh0 = 0, km, kwh;
	struct ev_err e;
	size_t i;

	for (i = 0; i < sizeof matrix / sizeof matrix[0]; i++) {
		if (run_cycle(&matrix[i], &km, &kwh, &e) != 0) {
			ok(0, "run cycle, %s: %s", matrix[i].what, e.msg);
			continue;
		}
		if (i == 0) {
			km0 = km;
			kwh0 = kwh;
		}
		near(km, UDDS_KM, 1e-8, "run cycle, %s: 11.99 km", matrix[i].what);
		near_rel(kwh, kwh0, 1e-9, "run cycle, %s: the same energy", matrix[i].what);
	}
	ok(kwh0 > 0.3 && kwh0 < 3 && km0 > 0, "the UDDS energy is plausible (%g kWh)", kwh0);
}

static void
test_grade_forms(void)
{
	double km, kwh, kwh0 = 0, flat;
	struct ev_err e;
	size_t i;

	ok(run_cycle(&matrix[0], &km, &flat, &e) == 0, "flat UDDS");
	for (i = 0; i < sizeof graded / sizeof graded[0]; i++) {
		if (run_cycle(&graded[i], &km, &kwh, &e) != 0) {
			ok(0, "grade form %s: %s", graded[i].what, e.msg);
			continue;
		}
		if (i == 0)
			kwh0 = kwh;
		near_rel(kwh, kwh0, 1e-9, "run cycle, %s: the energy of the hilly road",
		    graded[i].what);
		/* The issue: a grade_rad column was silently ignored (the flat result). */
		ok(fabs(kwh - flat) > 1e-3, "%s is used: %.6f kWh, flat %.6f kWh", graded[i].what,
		    kwh, flat);
	}
}

/* markov build's reader over the same dialects: the same 1 Hz speeds. */
static void
test_trace_matrix(void)
{
	struct trace_opts o;
	struct ev_err e;
	size_t i, k;

	trace_opts_default(&o);
	o.max_accel = 10;
	for (i = 0; i < sizeof matrix / sizeof matrix[0]; i++) {
		struct trace_set ts = { 0 };
		struct trace_report rep = { 0 };
		size_t len;
		char *text = make_file(&matrix[i], &len);
		double worst = 0;

		if (trace_parse(text, len, matrix[i].what, &o, &ts, &rep, &e) != 0) {
			ok(0, "markov trace, %s: %s", matrix[i].what, e.msg);
			free(text);
			continue;
		}
		free(text);
		ok(ts.n == 1 && ts.p[0].n == udds_n, "markov trace, %s: one piece of %zu s",
		    matrix[i].what, udds_n);
		for (k = 0; ts.n == 1 && k < ts.p[0].n && k < udds_n; k++)
			worst = fmax(worst, fabs(ts.p[0].v[k] - udds_v[k]));
		ok(worst < 1e-12, "markov trace, %s: speeds in m/s (worst %g)", matrix[i].what,
		    worst);
		trace_set_free(&ts);
	}
}

/* course load over spellings of distance and elevation. */
static void
test_course_matrix(void)
{
	static const struct { const char *what, *text; double len_m, z1; } cases[] = {
		{ "distance_m,elevation_m", "distance_m,elevation_m\n0,10\n500,20\n1000,15\n",
		    1000, 20 },
		{ "x (km),Altitude [ft]", "x (km),Altitude [ft]\n0,10\n0.5,20\n1,15\n", 1000,
		    20 * 0.3048 },
		{ "semicolons, decimal commas, lat/lon, speed ignored",
		    "lat_deg;lon_deg;distance_km;elevation_m;speed_kmh\n54,1;-4,5;0;10;1\n"
		    "54,2;-4,5;0,5;20;1\n54,3;-4,5;1;15;1\n", 1000, 20 },
		{ "Odometer [mi], elev (m), CRLF, BOM",
		    "\xef\xbb\xbfOdometer [mi],elev (m)\r\n0,10\r\n0.5,20\r\n1,15\r\n", 1609.344, 20 },
	};
	struct ev_err e;
	struct course c;
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		if (course_parse_csv(cases[i].text, strlen(cases[i].text), cases[i].what, &c,
		    &e) != 0) {
			ok(0, "course, %s: %s", cases[i].what, e.msg);
			continue;
		}
		near(c.x[c.n - 1], cases[i].len_m, 1e-9, "course, %s: length", cases[i].what);
		near(c.z[1], cases[i].z1, 1e-12, "course, %s: elevation in m", cases[i].what);
		if (strstr(cases[i].what, "lat/lon") != NULL)
			ok(c.notes != NULL && strstr(c.notes, "ignored: speed_kmh (speed)\n") != NULL &&
			    strstr(c.notes, "lat_deg") == NULL,
			    "course: lat/lon read (for the track), speed reported as ignored: %s",
			    c.notes ? c.notes : "(none)");
		course_free(&c);
	}
}

static int
read_refused(const char *text, const struct col_request *rq, const char *want)
{
	struct col_data d;
	struct ev_err e;

	if (columns_read(text, strlen(text), "f.csv", rq, &d, &e) == 0) {
		col_data_free(&d);
		printf("#   accepted\n");
		return 0;
	}
	if (strstr(e.msg, want) == NULL) {
		printf("#   message \"%s\" lacks \"%s\"\n", e.msg, want);
		return 0;
	}
	return 1;
}

static void
test_refusals_and_notes(void)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .use = COL_BIT(COL_GRADE) };
	struct col_data d;
	struct ev_err e;
	const char *t;

	/* The issue: a plain speed column was read as m/s (43 km instead of 12 km). */
	ok(read_refused("time_s,speed\n0,0\n1,36\n", &rq,
	    "f.csv: column 2 (speed) names no unit; write it as speed_mps, speed_kmh"),
	    "a plain speed column is refused, with the spellings accepted");
	rq.unit[COL_SPEED] = "km/h";
	t = "time_s,speed\n0,0\n1,36\n";
	ok(columns_read(t, strlen(t), "f.csv", &rq, &d, &e) == 0 && d.v[COL_SPEED][1] == 10,
	    "speed=km/h on the command line reads it: 36 km/h = 10 m/s");
	col_data_free(&d);
	ok(read_refused("time_s,speed_mph\n0,0\n1,36\n", &rq, "is in mph, but speed=km/h"),
	    "a command-line unit that contradicts the header is refused");
	rq.unit[COL_SPEED] = NULL;
	ok(read_refused("time_s,speed_ms\n0,0\n1,1\n", &rq, "\"ms\" is not a unit of speed"),
	    "speed_ms (milliseconds?) is refused, not read as m/s");
	ok(read_refused("time_s;speed_mps\n0;0\n1;\n", &rq,
	    "f.csv:3: column 2 (speed_mps): empty field"),
	    "an empty required cell is refused with row and column");
	ok(read_refused("time_s,grade\n0,0\n1,0\n", &rq, "no speed column"),
	    "a missing speed column is refused");
	ok(read_refused("time_s,speed_mps\n2024-01-01T00:00:00Z,1\n1,1\n", &rq,
	    "mixes timestamps and numbers"), "a column of timestamps and numbers is refused");
	ok(read_refused("time_s,speed_mps\n0,2024-01-01T00:00:00Z\n1,2024-01-01T00:00:01Z\n", &rq,
	    "column 2 (speed_mps) holds timestamps"), "timestamps in a speed column refused");
	t = "time_s,speed_kmh,grade_pct,soc_pct,Heater [kW],odd\n0,0,1,90,0,7\n1,36,,89,0,7\n"
	    "2,36,3,88,0,7\n";
	ok(columns_read(t, strlen(t), "f.csv", &rq, &d, &e) == 0, "optional empty cell allowed");
	near(d.v[COL_GRADE][1], 0.02, 1e-15, "the empty grade is interpolated (1 %% .. 3 %%)");
	ok(d.notes.s && strstr(d.notes.s, "grade_pct: 1 empty cell interpolated"),
	    "and the note says so");
	ok(d.notes.s && strstr(d.notes.s, "not used here, ignored: soc_pct (soc)"),
	    "a recognised column not used is noted as ignored");
	ok(d.notes.s && strstr(d.notes.s, "not recognised, ignored: Heater [kW], odd"),
	    "unrecognised columns are listed in a note");
	col_data_free(&d);
}

static void
test_csv_dialects(void)
{
	struct ev_csv c;
	struct ev_err e;
	struct ev_strbuf b = { 0 };
	const char *t;
	int i;

	t = "\"say \"\"hi\"\", ok\",\"v\nkm/h\"\r\n\"1\",2\r\n";
	ok(ev_csv_parse(t, strlen(t), "q.csv", &c, &e) == 0 && c.ncols == 2,
	    "RFC 4180: commas, quotes and a newline inside quotes");
	if (c.ncols == 2) {
		is_str(c.header[0], "say \"hi\", ok", "doubled quotes are one quote");
		is_str(c.header[1], "v\nkm/h", "a quoted newline is kept");
		ok(ev_csv_line(&c, 0) == 3 && ev_csv_at(&c, 0, 0) == 1, "and the row is line 3");
	}
	ev_csv_free(&c);
	/* The issue: a semicolon file read as commas said "column 1 (time_s;speed_mps)". */
	t = "time_s;speed_mps\n0;1,5\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) == 0 && c.delim == ';' &&
	    ev_csv_at(&c, 0, 1) == 1.5, "';' detected from the header, decimal comma 1,5");
	ev_csv_free(&c);
	t = "time_s,speed_mps\n0,1;5\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) != 0 &&
	    strstr(e.msg, "the header says the delimiter is comma") != NULL,
	    "a ';' in a comma file is explained: %s", e.msg);
	t = "a,b\n1,1.234,5\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) != 0 &&
	    strstr(e.msg, "too many fields") != NULL, "too many fields named");
	t = "a;b\n1;1.234,5\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) != 0 &&
	    strstr(e.msg, "column 2 (b): not a number \"1.234,5\"") != NULL,
	    "1.234,5 (which mark is decimal?) refused: %s", e.msg);
	t = "a,b\n\"1,5\",2\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) != 0, "a quoted 1,5 in a comma file refused");
	t = "a,b\n\"1,5\n";
	ok(ev_csv_parse(t, strlen(t), "s.csv", &c, &e) != 0 &&
	    strstr(e.msg, "s.csv:2: a quoted field is not closed") != NULL, "an open quote: %s",
	    e.msg);
	/* More than 64 columns. */
	for (i = 0; i < 100; i++)
		sb_printf(&b, "%sc%d", i ? "," : "", i);
	sb_printf(&b, "\n");
	for (i = 0; i < 100; i++)
		sb_printf(&b, "%s%d", i ? "," : "", i);
	sb_printf(&b, "\n");
	ok(ev_csv_parse(b.s, b.n, "w.csv", &c, &e) == 0 && c.ncols == 100 &&
	    ev_csv_at(&c, 0, 99) == 99, "100 columns");
	ev_csv_free(&c);
	sb_free(&b);
	/* Timestamps. */
	{
		double s1, s2;

		ok(ev_csv_timestamp("1970-01-02T00:00:01Z", &s1) == 0 && s1 == 86401,
		    "1970-01-02T00:00:01Z is 86401 s");
		ok(ev_csv_timestamp("2024-02-29 12:00:00.25+02:00", &s1) == 0 &&
		    ev_csv_timestamp("2024-02-29T10:00:00Z", &s2) == 0 && s1 - s2 == 0.25,
		    "a zone offset and fractions of a second");
		ok(ev_csv_timestamp("2024-13-01T00:00:00", &s1) != 0, "month 13 refused");
		ok(ev_csv_timestamp("2024-01-01", &s1) != 0, "a date alone is no time");
	}
}

static void
test_classify(void)
{
	static const struct { const char *h; int kind; const char *unit; } cases[] = {
		{ "time_s", COL_TIME, "s" }, { "speed_mps", COL_SPEED, "m/s" },
		{ "speed_kmh", COL_SPEED, "km/h" }, { "speed_mph", COL_SPEED, "mph" },
		{ "v (km/h)", COL_SPEED, "km/h" }, { "Velocity [km/h]", COL_SPEED, "km/h" },
		{ "grade", COL_GRADE, "" }, { "grade_pct", COL_GRADE, "%" },
		{ "grade_rad", COL_GRADE, "rad" }, { "elevation_m", COL_ELEVATION, "m" },
		{ "distance_m", COL_DISTANCE, "m" }, { "soc_pct", COL_SOC, "%" },
		{ "power_w", COL_POWER, "W" }, { "voltage_v", COL_VOLTAGE, "V" },
		{ "current_a", COL_CURRENT, "A" }, { "temp_degc", COL_TEMP, "degC" },
		{ "lat_deg", COL_LAT, "deg" }, { "lon_deg", COL_LON, "deg" },
		{ "Battery Voltage [V]", COL_VOLTAGE, "V" }, { "v_b (V)", COL_VOLTAGE, "V" },
		{ "x (km)", COL_DISTANCE, "km" }, { "Odo(km)", COL_DISTANCE, "km" },
		{ "displayed SoC [%]", -1, NULL }, { "power_mw", COL_POWER, NULL },
	};
	struct col_header h;
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		columns_classify(cases[i].h, &h);
		if (cases[i].unit == NULL)
			ok(h.kind == cases[i].kind && h.u == NULL, "\"%s\": kind %d, no unit read",
			    cases[i].h, h.kind);
		else
			ok(h.kind == cases[i].kind && (cases[i].unit[0] == '\0' ? h.unit[0] == '\0' :
			    h.u != NULL && strcmp(units_canonical(h.u)->name, cases[i].unit) == 0),
			    "\"%s\" is %s in %s", cases[i].h,
			    columns_vocab(cases[i].kind) ? columns_vocab(cases[i].kind)->key : "-",
			    cases[i].unit[0] ? cases[i].unit : "(none)");
	}
}

/*
 * Converting to SI: a column already in SI and one in km/h turn "-0" into +0 (as
 * x * factor + offset does), a value that overflows in SI is refused on its line.
 */
static void
test_conversion(void)
{
	static const char si[] = "time_s,speed_mps\n0,-0\n1,-0.00\n2,1.5\n";
	static const char kmh[] = "time_s,speed_kmh\n0,-0\n1,36\n";
	static const char big[] = "time_s,distance_km\n0,1\n1,1e306\n";
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED) };
	struct col_request rqd = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_DISTANCE) };
	struct col_data d;
	struct ev_err e;

	ok(columns_read(si, strlen(si), "si.csv", &rq, &d, &e) == 0 && d.n == 3 &&
	    !signbit(d.v[COL_SPEED][0]) && !signbit(d.v[COL_SPEED][1]) &&
	    d.v[COL_SPEED][2] == 1.5 && d.v[COL_TIME][2] == 2, "SI column: -0 reads as +0");
	col_data_free(&d);
	ok(columns_read(kmh, strlen(kmh), "kmh.csv", &rq, &d, &e) == 0 &&
	    !signbit(d.v[COL_SPEED][0]) && d.v[COL_SPEED][1] == 36 / 3.6,
	    "km/h column: -0 reads as +0, 36 km/h as 10 m/s");
	col_data_free(&d);
	ok(columns_read(big, strlen(big), "big.csv", &rqd, &d, &e) != 0 &&
	    strstr(e.msg, "big.csv:3: column 2 (distance_km): 1e+306 is out of range") != NULL,
	    "overflow in SI refused on its line: %s", e.msg);
}

int
main(void)
{
	if (load_udds() != 0) {
		printf("1..0 # skip: no data/cycles/udds.csv\n");
		return 77;
	}
	test_classify();
	test_cycle_matrix();
	test_grade_forms();
	test_trace_matrix();
	test_course_matrix();
	test_refusals_and_notes();
	test_csv_dialects();
	test_conversion();
	free(udds_t);
	free(udds_v);
	return tap_done();
}
