/*
 * Unit symbols: case-sensitive as SI writes them, never confused; a ratio
 * A:B is not a duration outside time; values that could only fail later are refused
 * when set. Each silent misread of the issue is a test here.
 */
#include <string.h>

#include "params.h"
#include "tap.h"
#include "units.h"

static double
si_of(const char *value, const char *unit, enum ev_quantity q, const char *def)
{
	struct ev_err e;
	double v = -12345;

	if (units_parse(value, unit, q, def, &v, &e) != 0)
		return -12345;
	return v;
}

static int
refused(const char *value, const char *unit, enum ev_quantity q, const char *want)
{
	struct ev_err e;
	double v;

	if (units_parse(value, unit, q, "", &v, &e) == 0)
		return 0;
	if (want != NULL && strstr(e.msg, want) == NULL) {
		printf("#   message \"%s\" lacks \"%s\"\n", e.msg, want);
		return 0;
	}
	return 1;
}

static void
test_prefix_case(void)
{
	/* The issue: "set aux_power 0.5 mW" stored 500 kW. */
	near(si_of("0.5", "mW", Q_POWER, "kW"), 5e-4, 1e-18, "0.5 mW is 0.0005 W");
	near(si_of("0.5", "MW", Q_POWER, "kW"), 5e5, 1e-9, "0.5 MW is 500 kW");
	near(si_of("0.5mW", NULL, Q_POWER, "kW"), 5e-4, 1e-18, "0.5mW (no blank) is 0.0005 W");
	ok(refused("0.5", "mw", Q_POWER, "mW (milliwatt) or MW (megawatt)"),
	    "mw is refused: milliwatt or megawatt?");
	/* "3 Mohm" became 3 milliohm. */
	near(si_of("3", "Mohm", Q_RESISTANCE, "ohm"), 3e6, 1e-6, "3 Mohm is 3e6 ohm");
	near(si_of("3", "mohm", Q_RESISTANCE, "ohm"), 3e-3, 1e-18, "3 mohm is 3e-3 ohm");
	ok(refused("3", "MOHM", Q_RESISTANCE, "mohm (milliohm) or Mohm (megaohm)"),
	    "MOHM is refused as ambiguous");
	ok(refused("3", "MM", Q_LENGTH, "case-sensitive"), "MM is not read as mm");
	ok(refused("3", "MA", Q_CURRENT, "mA"), "MA is not read as mA");
	near(si_of("3", "KW", Q_POWER, "kW"), 3e3, 0, "KW: the only power unit it can be");
	near(si_of("60", "MPH", Q_SPEED, "km/h"), 60 * 0.44704, 1e-12,
	    "MPH: M is no prefix there, so mph");
	near(si_of("10", "KWH", Q_ENERGY, "kWh"), 3.6e7, 0, "KWH is kWh");
}

static void
test_symbols(void)
{
	const struct ev_unit *u;
	size_t i, j;
	int dup = 0;

	/* C is the coulomb; Celsius is degC. */
	ok(refused("20", "C", Q_TEMP, "not a unit of temperature"), "C is not a temperature");
	near(si_of("20", "C", Q_CHARGE, "Ah"), 20, 0, "C is the coulomb");
	near(si_of("20", "degC", Q_TEMP, "degC"), 20, 0, "20 degC");
	near(si_of("5degC", NULL, Q_TEMP, "degC"), 5, 0, "5degC, no blank");
	near(si_of("5\xc2\xb0" "C", NULL, Q_TEMP, "degC"), 5, 0, "5 degree-sign C");
	near(si_of("68degF", NULL, Q_TEMP, "degC"), 20, 1e-12, "68 degF is 20 degC");
	/* Each symbol is in the table once per quantity, so lookups are unambiguous. */
	for (i = 0; (u = units_at(i)) != NULL; i++) {
		for (j = i + 1; units_at(j) != NULL; j++)
			if (units_at(j)->q == u->q && strcmp(units_at(j)->name, u->name) == 0)
				dup++;
		if (u->desc == NULL || u->desc[0] == '\0')
			dup++;
	}
	ok(dup == 0, "every symbol once per quantity, each with a description");
}

static void
test_forms(void)
{
	/* A gear ratio 53:16 read as mm:ss gave 3196 (53 min 16 s). */
	near(si_of("53:16", NULL, Q_NONE, ""), 53.0 / 16, 1e-15, "53:16 is the ratio 3.3125");
	near(si_of("53/16", NULL, Q_NONE, ""), 53.0 / 16, 1e-15, "53/16 is the ratio 3.3125");
	near(si_of("27:00", NULL, Q_TIME, "s"), 1620, 0, "27:00 is still 27 minutes");
	ok(refused("1:30", NULL, Q_SPEED, "duration"), "1:30 is no speed");
	ok(refused("1:30", "km/h", Q_SPEED, NULL), "1:30 km/h is no speed");
	ok(refused("53:0", NULL, Q_NONE, "division by zero"), "53:0 refused");
	near(si_of("150", "km/h", Q_SPEED, "m/s"), 150 / 3.6, 1e-12, "150 km/h (two words)");
	near(si_of("150km/h", NULL, Q_SPEED, "m/s"), 150 / 3.6, 1e-12, "150km/h (one word)");
	near(si_of("150", "kmh", Q_SPEED, "m/s"), 150 / 3.6, 1e-12, "150 kmh");
	near(si_of("95%", NULL, Q_NONE, ""), 0.95, 1e-15, "95%%");
	near(si_of("95", "pct", Q_NONE, ""), 0.95, 1e-15, "95 pct");
	near(si_of("2", "deg", Q_ANGLE, "rad"), 2 * M_PI / 180, 1e-15, "2 deg in rad");
}

static void
test_set_refuses_late_failures(void)
{
	struct ev_params p;
	struct ev_err e;
	int id = param_find("plot.size");

	params_init(&p);
	ok(params_set(&p, id, "99999x5", NULL, &e) != 0, "set plot.size 99999x5 refused at set");
	ok(strstr(e.msg, "100 to 10000") != NULL, "with the valid range: %s", e.msg);
	ok(params_set(&p, id, "1200x800", NULL, &e) == 0, "set plot.size 1200x800 accepted");
	ok(params_set(&p, id, "x600", NULL, &e) != 0, "x600 refused");
	ok(params_set(&p, id, "900x600junk", NULL, &e) != 0, "900x600junk refused");
	params_free(&p);
}

int
main(void)
{
	test_prefix_case();
	test_symbols();
	test_forms();
	test_set_refuses_late_failures();
	return tap_done();
}
