/* The units table and value parsing. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "units.h"

#define RPM (2.0 * M_PI / 60.0)

/*
 * Symbols are case-sensitive as SI writes them: m is milli and M mega (mW, MW,
 * mohm, Mohm), k kilo, K kelvin; C is the coulomb, the degree Celsius is degC.
 * A symbol may appear once per quantity.
 */
static const struct ev_unit unit_table[] = {
	{ "", Q_NONE, 1, 0, "fraction" },
	{ "%", Q_NONE, 0.01, 0, "percent" },
	{ "pct", Q_NONE, 0.01, 0, "percent" },
	{ "", Q_COUNT, 1, 0, "count" },
	{ "kg", Q_MASS, 1, 0, "kilogram" },
	{ "g", Q_MASS, 1e-3, 0, "gram" },
	{ "t", Q_MASS, 1e3, 0, "tonne" },
	{ "lb", Q_MASS, 0.45359237, 0, "pound" },
	{ "m", Q_LENGTH, 1, 0, "metre" },
	{ "km", Q_LENGTH, 1e3, 0, "kilometre" },
	{ "mm", Q_LENGTH, 1e-3, 0, "millimetre" },
	{ "cm", Q_LENGTH, 1e-2, 0, "centimetre" },
	{ "mi", Q_LENGTH, 1609.344, 0, "mile" },
	{ "ft", Q_LENGTH, 0.3048, 0, "foot" },
	{ "in", Q_LENGTH, 0.0254, 0, "inch" },
	{ "m^2", Q_AREA, 1, 0, "square metre" },
	{ "m2", Q_AREA, 1, 0, "square metre" },
	{ "s", Q_TIME, 1, 0, "second" },
	{ "ms", Q_TIME, 1e-3, 0, "millisecond" },
	{ "min", Q_TIME, 60, 0, "minute" },
	{ "h", Q_TIME, 3600, 0, "hour" },
	{ "m/s", Q_SPEED, 1, 0, "metre per second" },
	{ "mps", Q_SPEED, 1, 0, "metre per second" },
	{ "km/h", Q_SPEED, 1 / 3.6, 0, "kilometre per hour" },
	{ "kmh", Q_SPEED, 1 / 3.6, 0, "kilometre per hour" },
	{ "kph", Q_SPEED, 1 / 3.6, 0, "kilometre per hour" },
	{ "mph", Q_SPEED, 0.44704, 0, "mile per hour" },
	{ "m/s^2", Q_ACCEL, 1, 0, "metre per second squared" },
	{ "m/s2", Q_ACCEL, 1, 0, "metre per second squared" },
	{ "g0", Q_ACCEL, 9.80665, 0, "standard gravity" },
	{ "W", Q_POWER, 1, 0, "watt" },
	{ "mW", Q_POWER, 1e-3, 0, "milliwatt" },
	{ "kW", Q_POWER, 1e3, 0, "kilowatt" },
	{ "MW", Q_POWER, 1e6, 0, "megawatt" },
	{ "hp", Q_POWER, 745.69987158227022, 0, "mechanical horsepower" },
	{ "J", Q_ENERGY, 1, 0, "joule" },
	{ "kJ", Q_ENERGY, 1e3, 0, "kilojoule" },
	{ "MJ", Q_ENERGY, 1e6, 0, "megajoule" },
	{ "Wh", Q_ENERGY, 3600, 0, "watt hour" },
	{ "kWh", Q_ENERGY, 3.6e6, 0, "kilowatt hour" },
	{ "MWh", Q_ENERGY, 3.6e9, 0, "megawatt hour" },
	{ "C", Q_CHARGE, 1, 0, "coulomb" },
	{ "Ah", Q_CHARGE, 3600, 0, "ampere hour" },
	{ "mAh", Q_CHARGE, 3.6, 0, "milliampere hour" },
	{ "A", Q_CURRENT, 1, 0, "ampere" },
	{ "mA", Q_CURRENT, 1e-3, 0, "milliampere" },
	{ "kA", Q_CURRENT, 1e3, 0, "kiloampere" },
	{ "V", Q_VOLTAGE, 1, 0, "volt" },
	{ "mV", Q_VOLTAGE, 1e-3, 0, "millivolt" },
	{ "kV", Q_VOLTAGE, 1e3, 0, "kilovolt" },
	{ "ohm", Q_RESISTANCE, 1, 0, "ohm" },
	{ "mohm", Q_RESISTANCE, 1e-3, 0, "milliohm" },
	{ "kohm", Q_RESISTANCE, 1e3, 0, "kiloohm" },
	{ "Mohm", Q_RESISTANCE, 1e6, 0, "megaohm" },
	{ "N", Q_FORCE, 1, 0, "newton" },
	{ "kN", Q_FORCE, 1e3, 0, "kilonewton" },
	{ "Nm", Q_TORQUE, 1, 0, "newton metre" },
	{ "N*m", Q_TORQUE, 1, 0, "newton metre" },
	{ "Nm/A", Q_KTAU, 1, 0, "newton metre per ampere" },
	{ "rpm/V", Q_KTHETA, RPM, 0, "revolution per minute per volt" },
	{ "rad/s/V", Q_KTHETA, 1, 0, "radian per second per volt" },
	{ "degC", Q_TEMP, 1, 0, "degree Celsius" },
	{ "\xc2\xb0" "C", Q_TEMP, 1, 0, "degree Celsius" },
	{ "K", Q_TEMP, 1, -273.15, "kelvin" },
	{ "degF", Q_TEMP, 5.0 / 9.0, -32.0 * 5.0 / 9.0, "degree Fahrenheit" },
	{ "\xc2\xb0" "F", Q_TEMP, 5.0 / 9.0, -32.0 * 5.0 / 9.0, "degree Fahrenheit" },
	{ "kg/m^3", Q_DENSITY, 1, 0, "kilogram per cubic metre" },
	{ "kg/m3", Q_DENSITY, 1, 0, "kilogram per cubic metre" },
	{ "kg*m^2", Q_INERTIA, 1, 0, "kilogram square metre" },
	{ "kgm2", Q_INERTIA, 1, 0, "kilogram square metre" },
	{ "rad/s", Q_ANGSPEED, 1, 0, "radian per second" },
	{ "rpm", Q_ANGSPEED, RPM, 0, "revolution per minute" },
	{ "J/m", Q_ENERGY_PER_DIST, 1, 0, "joule per metre" },
	{ "Wh/km", Q_ENERGY_PER_DIST, 3.6, 0, "watt hour per kilometre" },
	{ "kWh/100km", Q_ENERGY_PER_DIST, 36, 0, "kilowatt hour per 100 km" },
	{ "Wh/mi", Q_ENERGY_PER_DIST, 3600 / 1609.344, 0, "watt hour per mile" },
	{ "W/degC", Q_POWER_PER_TEMP, 1, 0, "watt per degree Celsius" },
	{ "kW/degC", Q_POWER_PER_TEMP, 1e3, 0, "kilowatt per degree Celsius" },
	{ "W/K", Q_POWER_PER_TEMP, 1, 0, "watt per kelvin" },
	{ "W/degF", Q_POWER_PER_TEMP, 9.0 / 5.0, 0, "watt per degree Fahrenheit" },
	{ "rad", Q_ANGLE, 1, 0, "radian" },
	{ "deg", Q_ANGLE, M_PI / 180, 0, "degree" },
	{ "W/Nm^2", Q_LOSS_COPPER, 1, 0, "watt per newton metre squared" },
	{ "Ws/rad", Q_LOSS_IRON, 1, 0, "watt per radian per second" },
	{ "Ws^3/rad^3", Q_LOSS_WINDAGE, 1, 0, "watt per (radian per second) cubed" },
	{ "degC", Q_TEMP_DIFF, 1, 0, "degree Celsius (a difference)" },
	{ "\xc2\xb0" "C", Q_TEMP_DIFF, 1, 0, "degree Celsius (a difference)" },
	{ "K", Q_TEMP_DIFF, 1, 0, "kelvin (a difference)" },
	{ "degF", Q_TEMP_DIFF, 5.0 / 9.0, 0, "degree Fahrenheit (a difference: 9 degF = 5 K)" },
	{ "\xc2\xb0" "F", Q_TEMP_DIFF, 5.0 / 9.0, 0, "degree Fahrenheit (a difference: 9 degF = 5 K)" },
};
#define NUNITS (sizeof unit_table / sizeof unit_table[0])

static const char *quantity_names[Q_QUANTITY_COUNT] = {
	"dimensionless", "count", "mass", "length", "area", "time", "speed",
	"acceleration", "power", "energy", "charge", "current", "voltage",
	"resistance", "force", "torque", "torque constant", "speed constant",
	"temperature", "density", "moment of inertia", "angular speed",
	"energy per distance", "power per degree", "angle",
	"copper-loss coefficient", "iron-loss coefficient", "windage-loss coefficient",
	"temperature difference",
};

const struct ev_unit *
units_at(size_t i)
{
	return i < NUNITS ? &unit_table[i] : NULL;
}

const struct ev_unit *
units_find(const char *name)
{
	size_t i;

	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].name[0] != '\0' &&
		    strcmp(unit_table[i].name, name) == 0)
			return &unit_table[i];
	return NULL;
}

/* Whether s names a unit of q, ignoring case. */
static int
is_unit_ci(const char *s, enum ev_quantity q)
{
	size_t i;

	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && unit_table[i].name[0] != '\0' &&
		    strcasecmp(unit_table[i].name, s) == 0)
			return 1;
	return 0;
}

/*
 * Whether a (typed) and b (a symbol of q) are equal but for case: "KW" is kW, "MPH"
 * mph, "KM/H" km/h. Not where the case of m or M is a prefix, the difference
 * between milli and mega: "MM" is not mm, nor "MA" mA, since a unit follows.
 */
static int
same_but_case(const char *a, const char *b, enum ev_quantity q)
{
	for (; *a && *b; a++, b++) {
		if (*a == *b)
			continue;
		if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
			return 0;
		if ((*a == 'm' || *a == 'M') && is_unit_ci(a + 1, q))
			return 0;
	}
	return *a == *b;
}

const struct ev_unit *
units_find_for(const char *name, enum ev_quantity q)
{
	const struct ev_unit *found = NULL;
	size_t i;

	if (name == NULL)
		name = "";
	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && strcmp(unit_table[i].name, name) == 0)
			return &unit_table[i];
	if (name[0] == '\0')
		return NULL;
	/* A second chance for the obvious slips (KW, kwh, Km/h), when only one fits. */
	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && same_but_case(name, unit_table[i].name, q))
			found = &unit_table[i];
	/* Not when another unit differs only in case too ("mw": mW or MW?). */
	for (i = 0; found != NULL && i < NUNITS; i++)
		if (unit_table[i].q == q && strcasecmp(unit_table[i].name, name) == 0 &&
		    unit_table[i].factor != found->factor)
			return NULL;
	return found;
}

/*
 * Why name is not a unit of q, when it is a wrong-case spelling of one or more: "mw"
 * could be mW or MW. Returns 0 (and leaves msg alone) when case is not the trouble.
 */
static int
case_trouble(const char *name, enum ev_quantity q, char *msg, size_t n)
{
	size_t i, used = 0;
	int k = 0;

	for (i = 0; i < NUNITS; i++) {
		const struct ev_unit *u = &unit_table[i];

		if (u->q != q || u->name[0] == '\0' || strcasecmp(u->name, name) != 0)
			continue;
		if (used < n)
			used += (size_t)snprintf(msg + used, n - used, "%s%s (%s)",
			    k ? " or " : "", u->name, u->desc);
		k++;
	}
	return k;
}

const char *
units_quantity_name(enum ev_quantity q)
{
	return q < Q_QUANTITY_COUNT ? quantity_names[q] : "?";
}

void
units_list_for(enum ev_quantity q, char *buf, size_t n)
{
	size_t i, used = 0;
	int first = 1;

	buf[0] = '\0';
	for (i = 0; i < NUNITS; i++) {
		const char *name;

		if (unit_table[i].q != q)
			continue;
		name = unit_table[i].name[0] ? unit_table[i].name : "(none)";
		if (used < n)
			used += snprintf(buf + used, n - used, "%s%s",
			    first ? "" : ", ", name);
		first = 0;
	}
}

const struct ev_unit *
units_canonical(const struct ev_unit *u)
{
	size_t i;

	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == u->q && unit_table[i].factor == u->factor &&
		    unit_table[i].offset == u->offset)
			return &unit_table[i];
	return u;
}

double
units_to_si(const struct ev_unit *u, double v)
{
	return v * u->factor + u->offset;
}

double
units_from_si(const struct ev_unit *u, double si)
{
	return (si - u->offset) / u->factor;
}

double
units_display(const char *name, double si)
{
	const struct ev_unit *u = units_find(name);

	return u ? units_from_si(u, si) : si;
}

/* strtod over the whole of s, finite. */
static int
parse_plain(const char *s, double *out)
{
	char *end;
	double v;

	if (*s == '\0' || isspace((unsigned char)*s))
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (end == s || *end != '\0' || !isfinite(v))
		return -1;
	/* strtod accepts "nan", "inf", hex floats: only decimal forms here. */
	for (const char *p = s; *p; p++)
		if (isalpha((unsigned char)*p) && *p != 'e' && *p != 'E')
			return -1;
	*out = v;
	return 0;
}

/* A decimal number (1e400) whose value is beyond a double: too large, not malformed. */
static int
decimal_overflows(const char *s)
{
	char *end;
	double v;

	for (const char *p = s; *p; p++)
		if (isalpha((unsigned char)*p) && *p != 'e' && *p != 'E')
			return 0;
	v = strtod(s, &end);
	return end != s && *end == '\0' && isinf(v);
}

int
units_parse_number(const char *s, double *out, struct ev_err *err)
{
	char buf[128];
	const char *colon, *slash;
	double a, b, c;

	if (s == NULL || *s == '\0')
		return ev_err_set(err, "expected a number, got nothing");
	if (strlen(s) >= sizeof buf)
		return ev_err_set(err, "number too long");
	if (parse_plain(s, out) == 0)
		return 0;
	strcpy(buf, s);
	colon = strchr(buf, ':');
	slash = strchr(buf, '/');
	if (colon != NULL) {
		/* mm:ss or h:mm:ss */
		char *p1 = strchr(buf, ':'), *p2;

		*p1++ = '\0';
		p2 = strchr(p1, ':');
		if (p2 != NULL)
			*p2++ = '\0';
		if (parse_plain(buf, &a) || parse_plain(p1, &b) ||
		    (p2 && parse_plain(p2, &c)) || a < 0 || b < 0 || b >= 60 ||
		    (p2 && (c < 0 || c >= 60)) || (p2 && strchr(p2, ':')))
			return ev_err_set(err, "\"%s\" is not a duration: expected mm:ss or h:mm:ss", s);
		*out = p2 ? a * 3600 + b * 60 + c : a * 60 + b;
		if (!isfinite(*out))
			return ev_err_set(err, "\"%s\" is too large", s);
		return 0;
	}
	if (slash != NULL && slash != buf) {
		char *p = strchr(buf, '/');

		*p++ = '\0';
		if (parse_plain(buf, &a) == 0 && parse_plain(p, &b) == 0) {
			if (b == 0)
				return ev_err_set(err, "\"%s\": division by zero", s);
			*out = a / b;
			if (!isfinite(*out))
				return ev_err_set(err, "\"%s\" is too large", s);
			return 0;
		}
	}
	if (strstr(s, "nan") || strstr(s, "NaN") || strstr(s, "inf") || strstr(s, "Inf"))
		return ev_err_set(err, "\"%s\" is not a finite number", s);
	if (decimal_overflows(s))
		return ev_err_set(err, "\"%s\" is beyond the range of numbers (magnitude up "
		    "to %.2g)", s, DBL_MAX);
	return ev_err_set(err, "\"%s\" is not a number", s);
}

/* A ratio written A:B (a gear ratio 53:16), as A/B. */
static int
parse_ratio(const char *s, double *out, struct ev_err *err)
{
	char buf[128], *colon;
	double a, b;

	if (strlen(s) >= sizeof buf)
		return ev_err_set(err, "number too long");
	strcpy(buf, s);
	colon = strchr(buf, ':');
	*colon++ = '\0';
	if (parse_plain(buf, &a) != 0 || parse_plain(colon, &b) != 0)
		return ev_err_set(err, "\"%s\" is not a ratio: expected A:B or A/B (53:16)", s);
	if (b == 0)
		return ev_err_set(err, "\"%s\": division by zero", s);
	*out = a / b;
	if (!isfinite(*out))
		return ev_err_set(err, "\"%s\" is too large", s);
	return 0;
}

/* Splits "150km/h" into number "150" and unit "km/h". Returns 0 if a split exists. */
static int
split_suffix(const char *s, char *num, size_t nnum, const char **unit)
{
	size_t i, len = strlen(s);

	for (i = len; i > 0; i--) {
		char c = s[i - 1];

		if (isdigit((unsigned char)c) || c == '.')
			break;
	}
	if (i == 0 || i == len || i >= nnum)
		return -1;
	/* An exponent like "1e" is not a unit boundary; "3e5kW" splits after 5. */
	memcpy(num, s, i);
	num[i] = '\0';
	*unit = s + i;
	return 0;
}

int
units_parse(const char *value, const char *unit, enum ev_quantity q,
    const char *defunit, double *si, struct ev_err *err)
{
	const struct ev_unit *u;
	char num[128], list[256], cases[160];
	const char *suffix = NULL;
	double v;

	if (value == NULL || *value == '\0')
		return ev_err_set(err, "expected a value");
	if (strchr(value, ':') != NULL && q != Q_TIME && q != Q_NONE)
		return ev_err_set(err, "\"%s\": A:B is a duration (mm:ss) or a ratio; "
		    "expected a %s", value, units_quantity_name(q));
	if (strchr(value, ':') != NULL && q == Q_NONE)
		return parse_ratio(value, si, err);
	/* A failure's message stays in err; a number with a unit suffix goes on. */
	if (units_parse_number(value, &v, err) != 0) {
		if (split_suffix(value, num, sizeof num, &suffix) != 0 ||
		    units_parse_number(num, &v, NULL) != 0)
			return -1;
		if (unit != NULL)
			return ev_err_set(err, "\"%s\" already has a unit; \"%s\" is extra",
			    value, unit);
		unit = suffix;
	}
	if (q == Q_TIME && strchr(value, ':') != NULL) {
		if (unit != NULL && strcmp(unit, "s") != 0)
			return ev_err_set(err, "a duration mm:ss takes no unit");
		*si = v;
		return 0;
	}
	if (unit == NULL)
		unit = defunit ? defunit : "";
	u = units_find_for(unit, q);
	if (u == NULL) {
		units_list_for(q, list, sizeof list);
		if (case_trouble(unit, q, cases, sizeof cases) > 0)
			return ev_err_set(err, "unit \"%s\": symbols are case-sensitive (m is milli, "
			    "M mega); did you mean %s?", unit, cases);
		if (units_find(unit) != NULL)
			return ev_err_set(err, "unit \"%s\" is not a unit of %s; expected one of: %s",
			    unit, units_quantity_name(q), list);
		return ev_err_set(err, "unknown unit \"%s\"; expected a unit of %s: %s",
		    unit, units_quantity_name(q), list);
	}
	*si = units_to_si(u, v);
	if (!isfinite(*si))
		return ev_err_set(err, "\"%s\" is too large", value);
	return 0;
}

void
units_fmt(char *buf, size_t n, double v)
{
	if (v == 0)
		v = 0;	/* no "-0" */
	snprintf(buf, n, "%.10g", v);
}
