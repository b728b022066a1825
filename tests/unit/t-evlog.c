/*
 * The log reader over the shipped formats (data/logformats): a few hand-made rows
 * in each logger's layout with hand-computed SI values, distances and energies;
 * detection from the header; and the refusals (no format matches, a missing time
 * or speed column, a non-number naming its line and column, bad format files).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "evlog.h"
#include "fileio.h"
#include "tap.h"
#include "xalloc.h"

static struct ev_logfmts fs;

static int
read_log(const char *text, const char *fmt, struct ev_log *log, struct ev_err *e)
{
	return ev_log_read(text, strlen(text), "t.csv", &fs, fmt, log, e);
}

/*
 * The checks every read opens with: it succeeded (the reason printed when not; on
 * success the error is unset) and found format, the check named detected.
 */
static void
read_as(int rc, const struct ev_log *log, const struct ev_err *e, const char *what,
    const char *format, const char *detected)
{
	if (rc == 0)
		ok(1, "%s read", what);
	else
		ok(0, "%s read (%s)", what, e->msg);
	is_str(rc == 0 ? log->format : NULL, format, "%s", detected);
}

/* The log's distance and energy (trapezoids) against hand-computed values; into s. */
static void
summary_is(const struct ev_log *log, struct ev_log_summary *s, double dist, double dist_tol,
    const char *dist_what, double energy, double energy_tol, const char *energy_what)
{
	ev_log_summarise(log, s);
	near(s->distance_m, dist, dist_tol, "%s", dist_what);
	near(s->energy_J, energy, energy_tol, "%s", energy_what);
}

/* 10 Hz TUM rows: ';', a latin1 degree sign, CRLF, current negative on discharge. */
static void
test_tum(void)
{
	const char *text =
	    "Time [s];Velocity [km/h];Elevation [m];Battery Voltage [V];Battery Current [A];"
	    "Battery Temperature [\xb0" "C];SoC [%];displayed SoC [%];Heating Power CAN [kW];"
	    "AirCon Power [kW];Ambient Temperature [\xb0" "C]\r\n"
	    "0;36;500;360;-100;20;57;62;1.5;0.5;6\r\n"
	    "0.1;36;500;360;-100;20;57;62;1.5;0.5;6\r\n"
	    "0.2;72;501;350;-200;20;;;1.5;0.5;5\r\n";
	struct ev_log log;
	struct ev_log_summary s;
	struct ev_err e;

	read_as(read_log(text, NULL, &log, &e), &log, &e, "TUM rows", "tum-i3",
	    "TUM format detected from the header");
	is_str(log.vehicle, "i3-tum", "the TUM format declares its vehicle, the i3-tum preset");
	ok(log.n == 3, "3 samples");
	near(log.speed_mps[2], 20, 1e-12, "72 km/h is 20 m/s");
	near(log.batt_A[0], 100, 1e-12, "discharge current positive inside");
	near(log.batt_W[2], 70e3, 1e-9, "battery power V*I = 350 V * 200 A");
	near(log.aux_W[0], 2000, 1e-9, "aux = heater + A/C, kW to W");
	near(log.soc[0], 0.57, 1e-12, "SoC %% to a fraction");
	ok(isnan(log.soc[2]) && log.nempty[LOG_SOC] == 1, "empty SoC cell is NaN and counted");
	near(log.ambient_C[2], 5, 1e-12, "ambient in degC");
	ok(log.lineno[2] == 4, "line numbers kept");
	summary_is(&log, &s, 0.1 * 10 + 0.1 * 15, 1e-9, "distance is the trapezoid of speed",
	    0.1 * 36e3 + 0.1 * 0.5 * (36e3 + 70e3), 1e-6, "energy trapezoid of V*I");
	near(s.soc_start - s.soc_end, 0, 1e-12, "SoC window from non-empty cells");
	ev_log_free(&log);
}

/* LeafSpy: US dates, mph, ft, degF, SOC x 10000, climate power in 250 W counts. */
static void
test_leafspy(void)
{
	const char *text =
	    "Date/Time,Elv,Speed,Gids,SOC,AHr,Pack Volts,Pack Amps,Ambient,A/C Pwr(250w)\n"
	    "06/29/2025 23:59:58,1000,60,412,869720,1,380,50,77,2\n"
	    "06/30/2025 00:00:03,1010,60,412,869700,1,380,-10,77,2\n";
	struct ev_log log;
	struct ev_err e;

	read_as(read_log(text, NULL, &log, &e), &log, &e, "LeafSpy rows", "leafspy",
	    "LeafSpy detected");
	near(log.t_s[1], 5, 1e-9, "dates across midnight: 5 s apart");
	near(log.speed_mps[0], 60 * 0.44704, 1e-12, "mph to m/s");
	near(log.elev_m[1], 1010 * 0.3048, 1e-9, "ft to m");
	near(log.soc[0], 0.869720, 1e-12, "SOC x 10000 to a fraction");
	near(log.ambient_C[0], 25, 1e-9, "77 degF is 25 degC");
	near(log.aux_W[0], 500, 1e-12, "2 counts of 250 W");
	near(log.batt_W[1], -3800, 1e-9, "regeneration negative (current discharge-positive)");
	ev_log_free(&log);
}

static void
test_teslamate_ovms(void)
{
	const char *tm = "id,date,latitude,longitude,speed,power,odometer,battery_level,"
	    "usable_battery_level,outside_temp,elevation\n"
	    "1,2024-03-01 10:00:00.000,0,0,50,12,1000.0,80,79,-2.5,520\n"
	    "2,2024-03-01 10:00:15.500,0,0,54,-3,1000.2,80,79,-2.5,521\n";
	const char *ov = "timestamp,v.p.speed,v.b.voltage,v.b.current,v.b.soc,v.e.temp\n"
	    "1700000000,0,400,2.5,90,10\n"
	    "1700000010,36,398,60,89.9,10\n";
	struct ev_log log;
	struct ev_err e;

	read_as(read_log(tm, NULL, &log, &e), &log, &e, "TeslaMate rows", "teslamate",
	    "TeslaMate detected");
	near(log.t_s[1], 15.5, 1e-9, "ISO 8601 dates with fractions");
	near(log.batt_W[0], 12e3, 1e-9, "power kW, discharge positive");
	ok(!log.power_from_vi && !(log.has & LOG_HAS(LOG_VOLT)), "no voltage column: power given");
	near(log.soc[0], 0.79, 1e-12, "usable_battery_level preferred");
	ev_log_free(&log);
	read_as(read_log(ov, NULL, &log, &e), &log, &e, "OVMS rows", "ovms", "OVMS detected");
	near(log.batt_W[1], 398 * 60, 1e-9, "V*I when no power column");
	ok(log.power_from_vi == 1, "power marked as derived");
	ev_log_free(&log);
}

/* A sample file of tests/data/logs, read by the format detected from its header. */
static int
read_sample(const char *src, const char *file, struct ev_log *log, struct ev_err *e)
{
	char *path = xasprintf("%s/tests/data/logs/%s", src, file), *text;
	size_t len;
	int rc = -1;

	if ((text = ev_read_file(path, &len, 1u << 20, e)) != NULL)
		rc = ev_log_read(text, len, path, &fs, NULL, log, e);
	free(text);
	free(path);
	return rc;
}

/*
 * The hand-made samples in the layouts of TeslaMate's positions export and OVMS's
 * standard metrics (the sources are in each file's comment and format file), with
 * every converted value, distance and energy computed by hand.
 */
static void
test_samples(const char *src)
{
	struct ev_log log;
	struct ev_log_summary s;
	struct ev_strbuf b = { 0 };
	struct ev_err e;

	read_as(read_sample(src, "teslamate-drive.csv", &log, &e), &log, &e, "TeslaMate sample",
	    "teslamate", "TeslaMate detected from the export's header");
	ok(log.n == 9, "9 positions");
	near(log.t_s[1], 5.5, 1e-9, "date 10:00:05.5 is 5.5 s after 10:00:00");
	near(log.t_s[8], 40.25, 1e-9, "and 10:00:40.25 is 40.25 s");
	near(log.speed_mps[2], 10, 1e-12, "speed 36 km/h is 10 m/s");
	ok(log.speed_mps[0] == 0 && log.speed_mps[8] == 0 && log.speed_was_empty &&
	    log.speed_was_empty[0] && log.speed_was_empty[8] && !log.speed_was_empty[1],
	    "the parked rows' empty speed is read as 0 and marked");
	near(log.batt_W[2], 40e3, 1e-9, "power 40 kW");
	near(log.batt_W[5], -15e3, 1e-9, "power -15 kW: regenerating, negative as in TeslaMate");
	near(log.elev_m[3], 525, 1e-12, "elevation m");
	near(log.soc[0], 0.79, 1e-12, "usable_battery_level 79 %% preferred to battery_level");
	near(log.ambient_C[0], -2.5, 1e-12, "outside_temp degC");
	summary_is(&log, &s, 297.5, 1e-9, "distance 297.5 m (trapezoid; the odometer column says "
	    "0.2975 km too)", 415125, 1e-6, "energy 415.125 kJ from power, regeneration subtracted");
	ev_log_check(&log, &b);
	ok(b.s && strstr(b.s, "speed: 2 empty cells read as 0") && strstr(b.s, "(lines 8, 16; the format says speed.empty=zero"),
	    "log check lists the speeds read as 0 with their lines (%s)", b.s ? b.s : "");
	sb_free(&b);
	ev_log_free(&log);

	read_as(read_sample(src, "ovms-metrics.csv", &log, &e), &log, &e, "OVMS sample", "ovms",
	    "OVMS detected from the metric names");
	ok(log.n == 6, "6 samples");
	near(log.t_s[5], 50, 1e-9, "m.time.utc: Unix seconds, 50 s");
	near(log.speed_mps[2], 20, 1e-12, "v.p.speed 72 km/h is 20 m/s");
	near(log.elev_m[2], 103, 1e-12, "v.p.altitude m");
	near(log.batt_V[2], 395, 1e-12, "v.b.voltage V");
	near(log.batt_A[4], -30, 1e-12, "v.b.current -30 A: output positive, so charging");
	near(log.batt_W[2], 47.4e3, 1e-9, "v.b.power 47.4 kW (the power column, not V*I)");
	ok(log.power_from_vi == 0, "power taken from v.b.power");
	near(log.batt_W[4], -12.06e3, 1e-9, "v.b.power -12.06 kW while regenerating");
	near(log.soc[1], 0.899, 1e-12, "v.b.soc 89.9 %%");
	near(log.ambient_C[2], 10.6, 1e-12, "v.e.temp is the ambient (not v.e.cabintemp)");
	summary_is(&log, &s, 600, 1e-9, "distance 600 m", 800200, 1e-6, "energy 800.2 kJ");
	ok(log.speed_was_empty == NULL, "no speed read as 0");
	ev_log_free(&log);
}

static void
test_refusals(void)
{
	struct ev_log log;
	struct ev_err e;

	ok(read_log("a,b\n1,2\n", NULL, &log, &e) != 0 && strstr(e.msg, "matches no log format")
	    && strstr(e.msg, "leafspy, ovms, teslamate, tum-i3"),
	    "unknown header refused with the formats (%s)", e.msg);
	ok(read_log("Time [s];Battery Current [A];Velocity\r\n0;1;2\r\n", "tum-i3", &log,
	    &e) != 0 && strstr(e.msg, "no speed column") && strstr(e.msg, "Velocity [km/h]"),
	    "missing speed column named (%s)", e.msg);
	ok(read_log("timestamp,v.p.speed,v.b.soc\n0,1,2\n10,x1,3\n", NULL, &log, &e) != 0 &&
	    strstr(e.msg, "t.csv:3: column 2 (\"v.p.speed\"): \"x1\" is not a number"),
	    "non-number names line and column (%s)", e.msg);
	ok(read_log("timestamp,v.p.speed,v.b.soc\n0,1,2\n10,,3\n", NULL, &log, &e) != 0 &&
	    strstr(e.msg, "t.csv:3:") && strstr(e.msg, "empty"), "empty speed refused (%s)", e.msg);
	ok(read_log("timestamp,v.p.speed,v.b.soc\n5,1,2\n5,1,3\n", NULL, &log, &e) != 0 &&
	    strstr(e.msg, "t.csv:3: time"), "time must increase (%s)", e.msg);
	ok(read_log("timestamp,v.p.speed,v.b.soc\n5,1,2\n6\n", NULL, &log, &e) != 0 &&
	    strstr(e.msg, "t.csv:3: 1 fields"), "short row refused (%s)", e.msg);
	ok(read_log("x\n", "nosuch", &log, &e) != 0 && strstr(e.msg, "format=nosuch"),
	    "unknown format= refused (%s)", e.msg);
	ok(read_log("Date/Time,Speed,Pack Volts,Pack Amps,Gids\n13/45/2025 10:00:00,1,2,3,4\n"
	    "06/29/2025 10:00:05,1,2,3,4\n", NULL, &log, &e) != 0 &&
	    strstr(e.msg, "t.csv:2: column 1") && strstr(e.msg, "not a date"),
	    "bad date refused (%s)", e.msg);
}

static void
test_format_files(void)
{
	struct ev_logfmts f2 = { 0 };
	struct ev_err e;
	const char *bad[][2] = {
		{ "speed=v\n", "needs time= and speed=" },
		{ "time=t\nspeed=v\ncolour=red\n", "f.evb:3: unknown key \"colour\"" },
		{ "time=t\nspeed=v\nspeed.unit=kg\n", "not a unit of speed" },
		{ "time=t\nspeed=v\ncurrent=i\ncurrent.sign=up\n", "discharge-negative" },
		{ "time=t\nspeed=v\nspeed.empty=yes\n", "speed.empty \"yes\": expected zero or refuse" },
		{ "time=t\nspeed=v\nsoc=s\nsoc.empty=zero\n", "unknown key \"soc.empty\"" },
		{ "time=t\nspeed=a + b\n", "only aux may be a sum" },
		{ "time=t\nspeed\n", "f.evb:2: expected KEY=VALUE" },
		{ "time=t\nspeed=v\nvehicle=my car\n", "f.evb:3: vehicle \"my car\": expected a preset" },
		{ "time=t\nspeed=v\nvehicle=../x\n", "expected a preset name" },
	};
	size_t i;

	for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
		ok(ev_logfmts_add_text(&f2, "f", bad[i][0], strlen(bad[i][0]), &e) != 0 &&
		    strstr(e.msg, bad[i][1]), "bad format file %zu refused (%s)", i, e.msg);
	ok(ev_logfmts_add_text(&f2, "mine", "time=t\nspeed=v\nspeed.unit=mph\n", 30, &e) == 0,
	    "a user format without C (%s)", e.msg);
	ok(ev_logfmts_add_text(&f2, "car", "time=t\nspeed=v\nvehicle=sedan-ev\n", 31, &e) == 0,
	    "a format declaring its vehicle (%s)", e.msg);
	for (i = 0; i < (size_t)f2.n; i++)
		is_str(ev_logfmt_vehicle(&f2, (int)i), strcmp(ev_logfmt_name(&f2, (int)i), "car") ?
		    "" : "sedan-ev", "vehicle= read, \"\" without");
	ev_logfmts_free(&f2);
}

/* A heater pulse: 5.5 kW for 2 s over a 1 kW load, and a real 3 kW step that stays. */
static void
test_pulses(void)
{
	const char *text = "timestamp,v.p.speed,v.b.soc,v.b.power\n"
	    "0,10,80,5\n1,10,80,5\n2,10,80,5\n3,10,80,5\n4,10,80,5\n5,10,80,5\n"
	    "6,10,80,5\n7,10,80,5\n";
	double aux[8] = { 1000, 1000, 6500, 6500, 1000, 1000, 4000, 4000 }, clean[8];
	unsigned char flag[8];
	struct ev_log log;
	struct ev_strbuf b = { 0 };
	struct ev_err e;
	int i;

	ok(read_log(text, "ovms", &log, &e) == 0, "OVMS rows (%s)", e.msg);
	for (i = 0; i < 8; i++)
		log.aux_W[i] = aux[i];
	log.has |= LOG_HAS(LOG_AUX);
	ok(ev_log_aux_pulses(&log, flag, clean) == 1, "one pulse (the lasting step is a load)");
	ok(flag[2] && flag[3] && !flag[1] && !flag[4] && !flag[6], "the pulse's samples flagged");
	near(clean[2] + clean[3], 2000, 1e-12, "pulse replaced by the level before it");
	near(clean[7], 4000, 1e-12, "a lasting step kept");
	ev_log_check(&log, &b);
	ok(b.s && strstr(b.s, "aux: 1 pulse up to 6.5 kW lasting 3 s or less (lines 4-5)"),
	    "log check names the pulse's lines (%s)", b.s ? b.s : "");
	sb_free(&b);
	ev_log_free(&log);
}

int
main(void)
{
	const char *src = getenv("srcdir") ? getenv("srcdir") : ".";
	char *dir = xasprintf("%s/data/logformats", src);
	struct ev_err e;

	if (ev_logfmts_load_dirs(&fs, &dir, 1, &e) != 0) {
		printf("not ok 1 - formats: %s\n1..1\n", e.msg);
		return 1;
	}
	free(dir);
	ok(fs.n == 4, "four shipped formats");
	test_tum();
	test_leafspy();
	test_teslamate_ovms();
	test_samples(src);
	test_refusals();
	test_format_files();
	test_pulses();
	ev_logfmts_free(&fs);
	return tap_done();
}
