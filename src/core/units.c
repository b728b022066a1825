/* The units table and value parsing. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"

#define RPM (2.0 * M_PI / 60.0)

static const struct ev_unit unit_table[] = {
	{ "", Q_NONE, 1, 0 },
	{ "%", Q_NONE, 0.01, 0 },
	{ "", Q_COUNT, 1, 0 },
	{ "kg", Q_MASS, 1, 0 },
	{ "g", Q_MASS, 1e-3, 0 },
	{ "t", Q_MASS, 1e3, 0 },
	{ "lb", Q_MASS, 0.45359237, 0 },
	{ "m", Q_LENGTH, 1, 0 },
	{ "km", Q_LENGTH, 1e3, 0 },
	{ "mm", Q_LENGTH, 1e-3, 0 },
	{ "cm", Q_LENGTH, 1e-2, 0 },
	{ "mi", Q_LENGTH, 1609.344, 0 },
	{ "ft", Q_LENGTH, 0.3048, 0 },
	{ "in", Q_LENGTH, 0.0254, 0 },
	{ "m^2", Q_AREA, 1, 0 },
	{ "m2", Q_AREA, 1, 0 },
	{ "s", Q_TIME, 1, 0 },
	{ "ms", Q_TIME, 1e-3, 0 },
	{ "min", Q_TIME, 60, 0 },
	{ "h", Q_TIME, 3600, 0 },
	{ "m/s", Q_SPEED, 1, 0 },
	{ "km/h", Q_SPEED, 1 / 3.6, 0 },
	{ "kph", Q_SPEED, 1 / 3.6, 0 },
	{ "mph", Q_SPEED, 0.44704, 0 },
	{ "m/s^2", Q_ACCEL, 1, 0 },
	{ "m/s2", Q_ACCEL, 1, 0 },
	{ "g0", Q_ACCEL, 9.80665, 0 },
	{ "W", Q_POWER, 1, 0 },
	{ "kW", Q_POWER, 1e3, 0 },
	{ "MW", Q_POWER, 1e6, 0 },
	{ "hp", Q_POWER, 745.69987158227022, 0 },
	{ "J", Q_ENERGY, 1, 0 },
	{ "kJ", Q_ENERGY, 1e3, 0 },
	{ "MJ", Q_ENERGY, 1e6, 0 },
	{ "Wh", Q_ENERGY, 3600, 0 },
	{ "kWh", Q_ENERGY, 3.6e6, 0 },
	{ "C", Q_CHARGE, 1, 0 },
	{ "Ah", Q_CHARGE, 3600, 0 },
	{ "mAh", Q_CHARGE, 3.6, 0 },
	{ "A", Q_CURRENT, 1, 0 },
	{ "mA", Q_CURRENT, 1e-3, 0 },
	{ "kA", Q_CURRENT, 1e3, 0 },
	{ "V", Q_VOLTAGE, 1, 0 },
	{ "mV", Q_VOLTAGE, 1e-3, 0 },
	{ "kV", Q_VOLTAGE, 1e3, 0 },
	{ "ohm", Q_RESISTANCE, 1, 0 },
	{ "mohm", Q_RESISTANCE, 1e-3, 0 },
	{ "N", Q_FORCE, 1, 0 },
	{ "kN", Q_FORCE, 1e3, 0 },
	{ "Nm", Q_TORQUE, 1, 0 },
	{ "N*m", Q_TORQUE, 1, 0 },
	{ "Nm/A", Q_KTAU, 1, 0 },
	{ "rpm/V", Q_KTHETA, RPM, 0 },
	{ "rad/s/V", Q_KTHETA, 1, 0 },
	{ "degC", Q_TEMP, 1, 0 },
	{ "C", Q_TEMP, 1, 0 },
	{ "K", Q_TEMP, 1, -273.15 },
	{ "degF", Q_TEMP, 5.0 / 9.0, -32.0 * 5.0 / 9.0 },
	{ "kg/m^3", Q_DENSITY, 1, 0 },
	{ "kg/m3", Q_DENSITY, 1, 0 },
	{ "kg*m^2", Q_INERTIA, 1, 0 },
	{ "kgm2", Q_INERTIA, 1, 0 },
	{ "rad/s", Q_ANGSPEED, 1, 0 },
	{ "rpm", Q_ANGSPEED, RPM, 0 },
	{ "J/m", Q_ENERGY_PER_DIST, 1, 0 },
	{ "Wh/km", Q_ENERGY_PER_DIST, 3.6, 0 },
	{ "kWh/100km", Q_ENERGY_PER_DIST, 36, 0 },
	{ "Wh/mi", Q_ENERGY_PER_DIST, 3600 / 1609.344, 0 },
	{ "W/degC", Q_POWER_PER_TEMP, 1, 0 },
	{ "kW/degC", Q_POWER_PER_TEMP, 1e3, 0 },
	{ "W/K", Q_POWER_PER_TEMP, 1, 0 },
};
#define NUNITS (sizeof unit_table / sizeof unit_table[0])

static const char *quantity_names[Q_QUANTITY_COUNT] = {
	"dimensionless", "count", "mass", "length", "area", "time", "speed",
	"acceleration", "power", "energy", "charge", "current", "voltage",
	"resistance", "force", "torque", "torque constant", "speed constant",
	"temperature", "density", "moment of inertia", "angular speed",
	"energy per distance", "power per degree",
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

const struct ev_unit *
units_find_for(const char *name, enum ev_quantity q)
{
	size_t i;

	if (name == NULL)
		name = "";
	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && strcmp(unit_table[i].name, name) == 0)
			return &unit_table[i];
	/* Case-insensitive second chance for the obvious slips (KW, kwh, Km/H). */
	for (i = 0; i < NUNITS; i++)
		if (unit_table[i].q == q && name[0] != '\0' &&
		    strcasecmp(unit_table[i].name, name) == 0)
			return &unit_table[i];
	return NULL;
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
	return ev_err_set(err, "\"%s\" is not a number", s);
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
	char num[128], list[256];
	const char *suffix = NULL;
	double v;
	struct ev_err tmp;

	if (value == NULL || *value == '\0')
		return ev_err_set(err, "expected a value");
	if (units_parse_number(value, &v, &tmp) != 0) {
		if (split_suffix(value, num, sizeof num, &suffix) != 0 ||
		    units_parse_number(num, &v, NULL) != 0) {
			memcpy(err ? err->msg : tmp.msg, tmp.msg, sizeof tmp.msg);
			return -1;
		}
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
