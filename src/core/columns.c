/* The column vocabulary: header cells to quantities and units, tables to SI arrays. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "fileio.h"

static const struct col_vocab vocab[COL__COUNT] = {
	[COL_TIME] = { "time", Q_TIME, { "time", "t", "elapsed_time", "test_time",
	    "timestamp", "datetime", "date_time", "epoch_time", "unix_time", "seconds" },
	    NULL,
	    "time_s, t (s), Time [s], timestamp (ISO 8601 or Unix seconds)" },
	[COL_SPEED] = { "speed", Q_SPEED, { "speed", "v", "velocity", "vehicle_speed",
	    "veh_speed", "spd", "gps_speed", NULL }, NULL,
	    "speed_mps, speed_kmh, speed_mph, v (km/h), Velocity [km/h]" },
	[COL_GRADE] = { "grade", Q_NONE, { "grade", "slope", "gradient", "road_grade",
	    "incline", NULL }, "",
	    "grade (rise/run), grade_pct, grade_rad, grade_deg" },
	[COL_ELEVATION] = { "elevation", Q_LENGTH, { "elevation", "elev", "ele", "elv",
	    "altitude", "alt", "height", "z", NULL }, NULL,
	    "elevation_m, elev (m), Altitude [ft]" },
	[COL_DISTANCE] = { "distance", Q_LENGTH, { "distance", "dist", "x", "odometer",
	    "odo", "position", NULL }, NULL, "distance_m, x (km), Odometer [mi]" },
	[COL_SOC] = { "soc", Q_NONE, { "soc", "state_of_charge", NULL }, NULL,
	    "soc_pct, soc (%), SoC [%]" },
	[COL_POWER] = { "power", Q_POWER, { "power", "p", "p_b", "battery_power",
	    "pack_power", NULL }, NULL, "power_w, p_b (kW), Power [kW]" },
	[COL_VOLTAGE] = { "voltage", Q_VOLTAGE, { "voltage", "v_b", "u", "battery_voltage",
	    "pack_voltage", "pack_volts", NULL }, NULL,
	    "voltage_v, v_b (V), Battery Voltage [V]" },
	[COL_CURRENT] = { "current", Q_CURRENT, { "current", "i", "i_b", "battery_current",
	    "pack_current", "pack_amps", NULL }, NULL,
	    "current_a, i_b (A), Battery Current [A]" },
	[COL_TEMP] = { "temp", Q_TEMP, { "temp", "temperature", "ambient_temperature",
	    "ambient_temp", "t_amb", "air_temperature", NULL }, NULL,
	    "temp_degc, temperature (degC), Ambient Temperature [degF]" },
	[COL_ACCEL] = { "accel", Q_ACCEL, { "accel", "a", "acceleration", NULL }, NULL,
	    "accel_mps2, a (m/s^2)" },
	[COL_ENERGY] = { "energy", Q_ENERGY, { "energy", "e_b", "battery_energy", NULL },
	    NULL, "energy_kwh, e_b (kWh)" },
	[COL_LAT] = { "lat", Q_ANGLE, { "lat", "latitude", NULL }, "deg",
	    "lat_deg, latitude (deg)" },
	[COL_LON] = { "lon", Q_ANGLE, { "lon", "lng", "long", "longitude", NULL }, "deg",
	    "lon_deg, longitude (deg)" },
};

/* Names that say their unit: a Unix time is in seconds. */
static const struct { const char *name; const char *unit; } implied[] = {
	{ "epoch_time", "s" }, { "unix_time", "s" }, { "timestamp", "s" }, { "seconds", "s" },
};

static int no_unit(const char *name, int col, const char *header, int k,
    const struct col_header *h, const char *hint, struct ev_err *err);

const struct col_vocab *
columns_vocab(int kind)
{
	return kind >= 0 && kind < COL__COUNT ? &vocab[kind] : NULL;
}

/* "Battery Voltage" -> "battery_voltage": lower case, runs of other characters '_'. */
static void
normalise(const char *s, size_t n, char *out, size_t cap)
{
	size_t i, k = 0;
	int gap = 0;

	for (i = 0; i < n && k + 2 < cap; i++) {
		unsigned char ch = (unsigned char)s[i];

		if (isalnum(ch)) {
			if (gap && k > 0)
				out[k++] = '_';
			out[k++] = (char)tolower(ch);
			gap = 0;
		} else
			gap = 1;
	}
	out[k] = '\0';
}

static int
kind_of(const char *norm)
{
	int k, i;

	for (k = 0; k < COL__COUNT; k++)
		for (i = 0; vocab[k].names[i] != NULL; i++)
			if (strcmp(vocab[k].names[i], norm) == 0)
				return k;
	return -1;
}

/* The unit called name for column kind k (a grade may be an angle), or NULL. */
static const struct ev_unit *
unit_for(int k, const char *name)
{
	const struct ev_unit *u = units_find_for(name, vocab[k].q);

	if (u == NULL && k == COL_GRADE && name[0] != '\0')
		u = units_find_for(name, Q_ANGLE);
	return u;
}

static void
set_unit(struct col_header *h, const char *s, size_t n)
{
	while (n > 0 && isspace((unsigned char)*s)) {
		s++;
		n--;
	}
	while (n > 0 && isspace((unsigned char)s[n - 1]))
		n--;
	/* A degree sign, in UTF-8 or (Windows loggers) Latin-1: "[\xb0C]" is degC. */
	if (n >= 2 && (unsigned char)s[0] == 0xb0 && (s[1] == 'C' || s[1] == 'F')) {
		snprintf(h->unit, sizeof h->unit, "deg%.*s", (int)(n - 1), s + 1);
		return;
	}
	if (n >= sizeof h->unit)
		n = sizeof h->unit - 1;
	memcpy(h->unit, s, n);
	h->unit[n] = '\0';
}

void
columns_classify(const char *header, struct col_header *h)
{
	char norm[96];
	const char *open, *sep;
	size_t n = strlen(header), i;
	char close = n > 0 ? header[n - 1] : '\0';

	h->kind = -1;
	h->unit[0] = '\0';
	h->u = NULL;
	/* "v (km/h)", "Velocity [km/h]", "Odo(km)" */
	if ((close == ')' || close == ']') &&
	    (open = strrchr(header, close == ')' ? '(' : '[')) != NULL) {
		normalise(header, (size_t)(open - header), norm, sizeof norm);
		set_unit(h, open + 1, (size_t)(header + n - 1 - (open + 1)));
		h->kind = kind_of(norm);
	} else {
		/* The whole name first ("v_b", "state_of_charge"), then NAME_UNIT. */
		normalise(header, n, norm, sizeof norm);
		h->kind = kind_of(norm);
		if (h->kind < 0) {
			for (sep = header + n; sep > header && sep[-1] != '_' && sep[-1] != ' ';
			    sep--)
				;
			if (sep > header + 1) {
				normalise(header, (size_t)(sep - 1 - header), norm, sizeof norm);
				if ((h->kind = kind_of(norm)) >= 0)
					set_unit(h, sep, (size_t)(header + n - sep));
			}
		} else
			for (i = 0; i < sizeof implied / sizeof implied[0]; i++)
				if (strcmp(norm, implied[i].name) == 0)
					set_unit(h, implied[i].unit, strlen(implied[i].unit));
	}
	if (h->kind >= 0 && h->unit[0] != '\0')
		h->u = unit_for(h->kind, h->unit);
}

int
columns_unit_option(const char *key, const char *unit, struct col_request *rq,
    struct ev_err *err)
{
	char list[256];
	int k;

	for (k = 0; k < COL__COUNT; k++)
		if (strcmp(vocab[k].key, key) == 0)
			break;
	if (k == COL__COUNT)
		return 0;
	if (unit_for(k, unit) == NULL) {
		units_list_for(vocab[k].q, list, sizeof list);
		return ev_err_set(err, "%s=%s: not a unit of %s; expected one of: %s%s", key, unit,
		    units_quantity_name(vocab[k].q), list, k == COL_GRADE ? ", rad, deg" : "");
	}
	rq->unit[k] = unit;
	return 1;
}

void
col_data_free(struct col_data *d)
{
	int k;

	for (k = 0; k < COL__COUNT; k++) {
		free(d->v[k]);
		free(d->header[k]);
	}
	free(d->lines.line);
	sb_free(&d->notes);
	memset(d, 0, sizeof *d);
}

int
columns_unit_error(const char *name, int col, const char *header,
    const struct col_header *h, struct ev_err *err)
{
	return no_unit(name, col, header, h->kind, h, NULL, err);
}

void
columns_keys(char *buf, size_t n)
{
	size_t used = 0;
	int k;

	buf[0] = '\0';
	for (k = 0; k < COL__COUNT && used < n; k++)
		used += (size_t)snprintf(buf + used, n - used, "%s%s", k ? "|" : "",
		    vocab[k].key);
}

int
columns_unit_of(const struct col_header *h, const struct col_request *rq,
    const struct ev_unit **u)
{
	int k = h->kind;

	*u = NULL;
	if (k < 0)
		return 0;
	if (h->unit[0] != '\0')
		*u = h->u;
	else if (rq != NULL && rq->unit[k] != NULL)
		*u = unit_for(k, rq->unit[k]);
	else if (vocab[k].defunit != NULL)
		*u = unit_for(k, vocab[k].defunit);
	return *u != NULL ? 0 : -1;
}

/* The refusal of column col (0-based) of kind k whose unit cannot be read. */
static int
no_unit(const char *name, int col, const char *header, int k, const struct col_header *h,
    const char *hint, struct ev_err *err)
{
	char list[256];

	units_list_for(vocab[k].q, list, sizeof list);
	if (h->unit[0] != '\0')
		return ev_err_set(err, "%s: column %d (%s): \"%s\" is not a unit of %s; "
		    "expected one of: %s%s (e.g. %s)", name, col + 1, header, h->unit,
		    units_quantity_name(vocab[k].q), list, k == COL_GRADE ? ", rad, deg" : "",
		    vocab[k].example);
	if (hint != NULL)
		return ev_err_set(err, "%s: column %d (%s) names no unit; write it as %s%s%s",
		    name, col + 1, header, vocab[k].example, hint[0] ? ", or " : "", hint);
	return ev_err_set(err, "%s: column %d (%s) names no unit; write it as %s, or give "
	    "the unit: %s=UNIT (one of: %s)", name, col + 1, header, vocab[k].example,
	    vocab[k].key, list);
}

/*
 * How the user gives the unit of kind k: NULL for KEY=UNIT; a reader without such
 * options has a hint for the kinds a setting fills in ("set markov.speed_unit"),
 * nothing ("") for the others.
 */
static const char *
hint_for(const struct col_request *rq, int k)
{
	if (rq->hint == NULL)
		return NULL;
	return (rq->defaults_only & COL_BIT(k)) ? rq->hint : "";
}

/* The unit of column col of kind k: from its header, the command, or the default. */
static int
pick_unit(const char *name, const struct ev_csv *c, int col, int k,
    const struct col_header *h, const struct col_request *rq, const struct ev_unit **u,
    struct ev_err *err)
{
	const char *given = rq->unit[k];

	*u = NULL;
	if (h->unit[0] != '\0') {
		if (h->u == NULL)
			return no_unit(name, col, c->header[col], k, h, hint_for(rq, k), err);
		if (given != NULL && !(rq->defaults_only & COL_BIT(k)) &&
		    unit_for(k, given) != h->u &&
		    (unit_for(k, given) == NULL || unit_for(k, given)->factor != h->u->factor))
			return ev_err_set(err, "%s: column %d (%s) is in %s, but %s=%s was given",
			    name, col + 1, c->header[col], h->unit, vocab[k].key, given);
		*u = h->u;
		return 0;
	}
	if (given != NULL)
		*u = unit_for(k, given);
	else if (k == COL_TIME && c->stamp[col])
		*u = units_find_for("s", Q_TIME);
	else if (vocab[k].defunit != NULL)
		*u = unit_for(k, vocab[k].defunit);
	if (*u == NULL)
		return no_unit(name, col, c->header[col], k, h, hint_for(rq, k), err);
	return 0;
}

/* Fills NaN cells of v (an optional column) from their neighbours; returns how many. */
static size_t
fill_gaps(double *v, const double *t, size_t n)
{
	size_t i, a, b, filled = 0;

	for (i = 0; i < n; i++) {
		if (!isnan(v[i]))
			continue;
		for (b = i; b < n && isnan(v[b]); b++)
			;
		a = i;	/* first empty; a - 1 is the last known, if any */
		for (; i < b; i++) {
			if (a == 0 && b == n)
				return 0;
			else if (a == 0)
				v[i] = v[b];
			else if (b == n)
				v[i] = v[a - 1];
			else {
				double x0 = t ? t[a - 1] : (double)(a - 1), x1 = t ? t[b] : (double)b;
				double x = t ? t[i] : (double)i;
				double f = x1 > x0 ? (x - x0) / (x1 - x0) : 0.5;

				v[i] = v[a - 1] + f * (v[b] - v[a - 1]);
			}
			filled++;
		}
		i = b - 1;
	}
	return filled;
}

/*
 * Converts column col of kind k to SI, in place, and hands its array to d->v[k];
 * refuses empty required cells.
 */
static int
take_column(const char *name, struct ev_csv *c, int col, int k, const struct ev_unit *u,
    int required, struct col_data *d, struct ev_err *err)
{
	size_t r;
	double *v = c->col[col], f = u->factor, o = u->offset;

	if (c->stamp[col] && k != COL_TIME)
		return ev_err_set(err, "%s: column %d (%s) holds timestamps; expected a %s", name,
		    col + 1, c->header[col], units_quantity_name(vocab[k].q));
	/* No empty cell, no angle: the conversion and its check, and nothing else. */
	if (c->nempty[col] == 0 && !(k == COL_GRADE && u->q == Q_ANGLE)) {
		if (f == 1 && o == 0) {
			/* Already SI: x * 1 + 0 is x + 0 (-0 becomes +0), finite as x is. */
			for (r = 0; r < c->nrows; r++)
				v[r] += 0.0;
			goto taken;
		}
		for (r = 0; r < c->nrows; r++) {
			double x = v[r], y = x * f + o;

			if (!(y - y == 0))	/* not finite */
				return ev_err_set(err, "%s:%zu: column %d (%s): %g is out of range",
				    name, ev_csv_line(c, r), col + 1, c->header[col], x);
			v[r] = y;
		}
		goto taken;
	}
	for (r = 0; r < c->nrows; r++) {
		double x = v[r];

		if (isnan(x)) {
			if (required)
				return ev_err_set(err, "%s:%zu: column %d (%s): empty field; the %s "
				    "is needed in every row", name, ev_csv_line(c, r), col + 1,
				    c->header[col], vocab[k].key);
			continue;
		}
		v[r] = x * f + o;	/* units_to_si, inline */
		if (k == COL_GRADE && u->q == Q_ANGLE) {
			if (!(fabs(v[r]) < M_PI / 2))
				return ev_err_set(err, "%s:%zu: column %d (%s): %g is not a road's "
				    "angle", name, ev_csv_line(c, r), col + 1, c->header[col], x);
			v[r] = tan(v[r]);
		}
		if (!isfinite(v[r]))
			return ev_err_set(err, "%s:%zu: column %d (%s): %g is out of range", name,
			    ev_csv_line(c, r), col + 1, c->header[col], x);
	}
taken:
	d->v[k] = v;
	c->col[col] = NULL;	/* d owns it now */
	d->col[k] = col;
	d->header[k] = xstrdup(c->header[col]);
	return 0;
}

/* Time from the first row: timestamps and Unix seconds become seconds from the start. */
static void
time_from_start(const char *name, const struct ev_csv *c, struct col_data *d)
{
	double *t = d->v[COL_TIME], t0 = t[0];
	size_t r;

	if (!c->stamp[d->col[COL_TIME]] && !(t0 >= 1e8))
		return;
	for (r = 0; r < d->n; r++)
		t[r] -= t0;
	sb_printf(&d->notes, "%s: column %s: %s read as seconds from the first row\n", name,
	    d->header[COL_TIME], c->stamp[d->col[COL_TIME]] ? "ISO 8601 timestamps" :
	    "Unix seconds");
}

/* Notes of the columns the reader does not use. */
static void
note_unused(const char *name, const struct ev_csv *c, const struct col_header *hs,
    const struct col_data *d, struct col_data *out)
{
	struct ev_strbuf ign = { 0 }, unk = { 0 };
	int i;

	for (i = 0; i < c->ncols; i++) {
		if (hs[i].kind < 0)
			sb_printf(&unk, "%s%s", unk.n ? ", " : "", c->header[i]);
		else if (d->col[hs[i].kind] != i)
			sb_printf(&ign, "%s%s (%s)", ign.n ? ", " : "", c->header[i],
			    vocab[hs[i].kind].key);
	}
	if (ign.n)
		sb_printf(&out->notes, "%s: not used here, ignored: %s\n", name, ign.s);
	if (unk.n)
		sb_printf(&out->notes, "%s: not recognised, ignored: %s (help files lists the "
		    "column names)\n", name, unk.s);
	sb_free(&ign);
	sb_free(&unk);
}

static int
read_table(struct ev_csv *c, const char *name, const struct col_request *rq,
    struct col_data *d, struct ev_err *err)
{
	struct col_header *hs = xcalloc((size_t)c->ncols, sizeof *hs);
	const struct ev_unit *u;
	int i, k;

	for (i = 0; i < c->ncols; i++)
		columns_classify(c->header[i], &hs[i]);
	d->n = c->nrows;
	d->lines = c->lines;	/* d owns the line numbers now */
	c->lines.line = NULL;
	for (i = 0; i < c->ncols; i++) {
		k = hs[i].kind;
		if (k < 0 || d->col[k] >= 0 || !((rq->need | rq->use) & COL_BIT(k)))
			continue;
		if (pick_unit(name, c, i, k, &hs[i], rq, &u, err) != 0 ||
		    take_column(name, c, i, k, u, (rq->need & COL_BIT(k)) != 0, d, err) != 0) {
			free(hs);
			return -1;
		}
	}
	for (k = 0; k < COL__COUNT; k++)
		if ((rq->need & COL_BIT(k)) && d->col[k] < 0) {
			free(hs);
			return ev_err_set(err, "%s: no %s column; expected one named like %s", name,
			    vocab[k].key, vocab[k].example);
		}
	if (d->col[COL_TIME] >= 0)
		time_from_start(name, c, d);
	for (k = 0; k < COL__COUNT; k++) {
		size_t nf;

		if (d->v[k] == NULL || c->nempty[d->col[k]] == 0)
			continue;
		nf = fill_gaps(d->v[k], k == COL_TIME ? NULL : d->v[COL_TIME], d->n);
		if (nf == 0) {
			sb_printf(&d->notes, "%s: column %s is empty: not used\n", name, d->header[k]);
			free(d->v[k]);
			free(d->header[k]);
			d->v[k] = NULL;
			d->header[k] = NULL;
			d->col[k] = -1;
		} else
			sb_printf(&d->notes, "%s: column %s: %zu empty cell%s interpolated\n", name,
			    d->header[k], nf, nf == 1 ? "" : "s");
	}
	note_unused(name, c, hs, d, d);
	free(hs);
	return 0;
}

/*
 * Which columns read_table takes: the first of each kind rq asks for. The others
 * are checked by the reader but not stored.
 */
static void
keep_columns(void *ctx, const struct ev_csv *c, unsigned char *mask)
{
	const struct col_request *rq = ctx;
	unsigned taken = 0;
	struct col_header h;
	int i;

	for (i = 0; i < c->ncols; i++) {
		columns_classify(c->header[i], &h);
		mask[i] = h.kind >= 0 && !(taken & COL_BIT(h.kind)) &&
		    ((rq->need | rq->use) & COL_BIT(h.kind));
		if (h.kind >= 0)
			taken |= COL_BIT(h.kind);
	}
}

/* The table c (read for rq) as d's columns; c is freed. */
static int
columns_take(struct ev_csv *c, const char *name, const struct col_request *rq,
    struct col_data *d, struct ev_err *err)
{
	int rc = read_table(c, name, rq, d, err);

	if (rc == 0 && c->title_lines > 0)
		sb_printf(&d->notes, "%s: %zu title line%s before the header skipped\n", name,
		    c->title_lines, c->title_lines == 1 ? "" : "s");
	ev_csv_free(c);
	if (rc != 0)
		col_data_free(d);
	return rc;
}

static void
data_init(struct col_data *d)
{
	int k;

	memset(d, 0, sizeof *d);
	for (k = 0; k < COL__COUNT; k++)
		d->col[k] = -1;
}

int
columns_read(const char *text, size_t len, const char *name, const struct col_request *rq,
    struct col_data *d, struct ev_err *err)
{
	struct ev_csv c;

	data_init(d);
	if (ev_csv_parse_cols(text, len, name, CSV_EMPTY_OK | CSV_STAMPS_OK, keep_columns,
	    (void *)rq, &c, err) != 0)
		return -1;
	return columns_take(&c, name, rq, d, err);
}

int
columns_load(const char *path, const struct col_request *rq, struct col_data *d,
    struct ev_err *err)
{
	struct ev_csv c;

	data_init(d);
	if (ev_csv_load_cols(path, CSV_EMPTY_OK | CSV_STAMPS_OK, keep_columns, (void *)rq,
	    &c, err) != 0)
		return -1;
	return columns_take(&c, path, rq, d, err);
}

void
columns_describe(struct ev_strbuf *b, int man)
{
	const char *ind = man ? "" : "            ";
	int k, i;

	if (man)
		sb_printf(b, ".Bl -tag -width Ds\n");
	for (k = 0; k < COL__COUNT; k++) {
		const char *def = vocab[k].defunit;
		char list[256];

		units_list_for(vocab[k].q, list, sizeof list);
		if (man)
			sb_printf(b, ".It Cm %s\n%s; names:", vocab[k].key,
			    units_quantity_name(vocab[k].q));
		else
			sb_printf(b, "  %-9s %s; names:", vocab[k].key,
			    units_quantity_name(vocab[k].q));
		for (i = 0; vocab[k].names[i] != NULL; i++)
			sb_printf(b, " %s", vocab[k].names[i]);
		sb_printf(b, "\n%sunits: %s%s; %s%s\n%se.g. %s\n", ind, list,
		    k == COL_GRADE ? ", rad, deg (the angle)" : "",
		    def ? "when none is written: " : "a unit is required",
		    def ? (def[0] ? def : "a fraction") : "", ind, vocab[k].example);
	}
	if (man)
		sb_printf(b, ".El\n");
}
