/*
 * The column vocabulary: one rule, shared by every reader of tabular data (run
 * cycle, course load, markov build, import, log readers), for recognising a column
 * and its unit from its header. A header is a NAME and a UNIT: "speed_kmh",
 * "v (km/h)", "Velocity [km/h]", "time_s"; the unit is looked up in the units table
 * (units.h). A physical column whose unit cannot be read is refused, naming the
 * column and the spellings accepted, unless the command gives the unit
 * (run cycle log.csv speed=km/h). Values come out in SI.
 */
#ifndef EV_COLUMNS_H
#define EV_COLUMNS_H

#include <stddef.h>

#include "csv.h"
#include "err.h"
#include "units.h"
#include "xalloc.h"

enum col_kind {
	COL_TIME,
	COL_SPEED,
	COL_GRADE,	/* rise over run; from a fraction, %, or an angle (rad, deg) */
	COL_ELEVATION,
	COL_DISTANCE,
	COL_SOC,	/* fraction */
	COL_POWER,
	COL_VOLTAGE,
	COL_CURRENT,
	COL_TEMP,
	COL_ACCEL,
	COL_ENERGY,
	COL_LAT,	/* rad */
	COL_LON,	/* rad */
	COL__COUNT
};

#define COL_BIT(k) (1u << (k))

/* One row of the vocabulary. */
struct col_vocab {
	const char *key;	/* "speed": also the KEY of KEY=UNIT options */
	enum ev_quantity q;
	const char *names[11];	/* recognised names, lower case, '_' for blanks */
	const char *defunit;	/* unit when none is written; NULL: one must be */
	const char *example;	/* "speed_kmh, v (km/h), Velocity [km/h]" */
};

const struct col_vocab *columns_vocab(int kind);

/* What one header cell says. */
struct col_header {
	int kind;			/* enum col_kind, or -1: not in the vocabulary */
	char unit[32];			/* the unit as written ("" for none) */
	const struct ev_unit *u;	/* that unit, or NULL when absent or unreadable */
};

/* Classifies a header cell ("Velocity [km/h]" is speed in km/h). */
void columns_classify(const char *header, struct col_header *h);

/* What a reader wants. */
struct col_request {
	unsigned need;			/* COL_BITs of required columns */
	unsigned use;			/* COL_BITs of optional columns it uses */
	const char *unit[COL__COUNT];	/* units given on the command line, or NULL */
	unsigned defaults_only;		/* COL_BITs whose given unit only fills in a
					   missing one (a setting), never contradicts */
	const char *hint;		/* how the user gives a unit ("set
					   markov.speed_unit"); NULL: KEY=UNIT */
};

/* What it gets: n rows of SI values of every column it asked for and found. */
struct col_data {
	size_t n;
	double *v[COL__COUNT];		/* NULL for an absent optional column */
	int col[COL__COUNT];		/* its column (0-based), or -1 */
	struct ev_rowlines lines;	/* line of each row: col_data_line */
	char *header[COL__COUNT];	/* the header cell as written */
	struct ev_strbuf notes;		/* "NAME: column ... ignored" lines, one per note */
};

/*
 * Reads a table (text of len bytes, name for messages) for rq: finds the columns,
 * converts them to SI, refuses a required column that is missing, has no readable
 * unit or an empty cell (row and column named); an empty cell of an optional column
 * is interpolated between its neighbours (stated in a note). Time becomes seconds
 * from the first row (ISO 8601 timestamps and Unix seconds alike).
 */
int columns_read(const char *text, size_t len, const char *name,
    const struct col_request *rq, struct col_data *d, struct ev_err *err);
int columns_load(const char *path, const struct col_request *rq, struct col_data *d,
    struct ev_err *err);
void col_data_free(struct col_data *d);
/* The source line of row i. */
static inline size_t
col_data_line(const struct col_data *d, size_t i)
{
	return ev_rowline(&d->lines, i);
}

/*
 * A KEY=UNIT option ("speed=km/h"): sets rq->unit for the column key. Returns 1 if
 * key names a column, 0 if not (not an option of the vocabulary), -1 for a unit that
 * does not fit (err set). The string must outlive rq.
 */
int columns_unit_option(const char *key, const char *unit, struct col_request *rq,
    struct ev_err *err);

/*
 * The unit of a classified column: its header's, else rq's (may be NULL), else the
 * vocabulary's default. -1 when there is none (or it cannot be read).
 */
int columns_unit_of(const struct col_header *h, const struct col_request *rq,
    const struct ev_unit **u);
/* The refusal of column col (0-based) of file name whose unit cannot be read. */
int columns_unit_error(const char *name, int col, const char *header,
    const struct col_header *h, struct ev_err *err);
/* "time|speed|grade|...": the keys of KEY=UNIT options. */
void columns_keys(char *buf, size_t n);

/*
 * The vocabulary as text for help files ("  speed      speed_kmh, v (km/h) ...") or
 * as man page lines (man != 0).
 */
void columns_describe(struct ev_strbuf *b, int man);

#endif
