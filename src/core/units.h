/*
 * Physical quantities and units. Everything inside evbench is SI (temperatures in
 * degrees Celsius, since every model in the thesis is written in them); units are
 * parsed and printed only at the edges, through this table.
 */
#ifndef EV_UNITS_H
#define EV_UNITS_H

#include <stddef.h>

#include "err.h"

enum ev_quantity {
	Q_NONE,		/* dimensionless: ratios, efficiencies, fractions */
	Q_COUNT,	/* whole numbers of things */
	Q_MASS,
	Q_LENGTH,
	Q_AREA,
	Q_TIME,
	Q_SPEED,
	Q_ACCEL,
	Q_POWER,
	Q_ENERGY,
	Q_CHARGE,
	Q_CURRENT,
	Q_VOLTAGE,
	Q_RESISTANCE,
	Q_FORCE,
	Q_TORQUE,
	Q_KTAU,		/* torque constant, N m / A */
	Q_KTHETA,	/* speed constant, (rad/s) / V */
	Q_TEMP,
	Q_DENSITY,
	Q_INERTIA,
	Q_ANGSPEED,
	Q_ENERGY_PER_DIST,
	Q_POWER_PER_TEMP,
	Q_ANGLE,	/* rad; the angle of a slope or a latitude */
	Q_LOSS_COPPER,	/* copper-loss coefficient, W / (N m)^2 */
	Q_LOSS_IRON,	/* iron-loss coefficient, W / (rad/s) */
	Q_LOSS_WINDAGE,	/* windage-loss coefficient, W / (rad/s)^3 */
	Q_TEMP_DIFF,	/* a temperature difference or spread, K: no offset (5 degF = 2.78 K) */
	Q_QUANTITY_COUNT
};

struct ev_unit {
	const char *name;
	enum ev_quantity q;
	double factor;	/* si = value * factor + offset */
	double offset;
	const char *desc;	/* "milliwatt": what the symbol means, for help units */
};

const struct ev_unit *units_find(const char *name);
/* The unit called name if it measures q, else NULL. */
const struct ev_unit *units_find_for(const char *name, enum ev_quantity q);
const char *units_quantity_name(enum ev_quantity q);
/* "kg, g, lb": the units accepted for q, for error messages. */
void units_list_for(enum ev_quantity q, char *buf, size_t n);
/* Iteration for completion: the i-th unit, or NULL past the end. */
const struct ev_unit *units_at(size_t i);

/* The first spelling of u in the table: kmh and kph are km/h, mps m/s. */
const struct ev_unit *units_canonical(const struct ev_unit *u);
double units_to_si(const struct ev_unit *u, double v);
double units_from_si(const struct ev_unit *u, double si);
/* Converts si to the unit named name (which must exist). */
double units_display(const char *name, double si);

/*
 * Parses a plain number: decimal or exponent form, a ratio "53/16", or a duration
 * "mm:ss" / "h:mm:ss" (seconds). Rejects trailing junk, NaN and infinities.
 */
int units_parse_number(const char *s, double *out, struct ev_err *err);

/*
 * Parses a value of quantity q into SI. The unit comes from unit (may be NULL), or
 * from a suffix stuck to the number ("311kg", "150km/h", "95%"), or else defunit
 * (the quantity's display unit). A unit that does not measure q is refused with the
 * list of accepted units.
 */
int units_parse(const char *value, const char *unit, enum ev_quantity q,
    const char *defunit, double *si, struct ev_err *err);

/* Formats a number compactly (%.10g, "-0" printed as "0"). */
void units_fmt(char *buf, size_t n, double v);

#endif
