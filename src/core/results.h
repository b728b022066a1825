/*
 * The results registry. Every run produces a struct ev_run: named scalar results with
 * units and named series (columns with units). Runs are kept in a struct ev_runs: the
 * last run, plus earlier ones kept under a name ("run ... as NAME").
 */
#ifndef EV_RESULTS_H
#define EV_RESULTS_H

#include <stddef.h>

#include "err.h"

struct ev_scalar {
	char *name;
	char *unit;
	double v;
};

struct ev_series {
	char *name;
	char *unit;
	double *v;
	size_t n, cap;
	/* Values that are NaN because that point did not produce the value (a sweep
	 * result some points lack): export writes them as empty cells, plots skip them. */
	size_t missing;
};

/*
 * A producer's result schema, declared beside its code: one row per scalar result
 * it may set, with its unit and one line of help. A '*' in a row's name stands for
 * any text (results named per sector or estimator: "sector*_s"). PARAM in a row's
 * name stands for the name of a parameter of the parameter table (fit: "PARAM",
 * "PARAM_se"), and the unit RUN_SCHEMA_PARAM_UNIT ("of PARAM") for that parameter's
 * display unit, so a row covers results named after whatever parameters a command
 * was given and still checks each one's unit. `help results KIND` prints it. A run
 * given a schema counts every run_set outside it (a name not listed, or another
 * unit) in unlisted; with EVBENCH_CHECK_RESULTS set (the test suite sets it)
 * sess_put_run refuses such a run, and a run with no schema at all, so a test fails
 * as soon as a producer sets a result its schema does not declare or has none.
 */
struct run_schema_row {
	const char *name, *unit, *help;
};
struct run_schema {
	const char *kind;	/* run_new's kind */
	const char *summary;
	const struct run_schema_row *rows;	/* ends with RUN_SCHEMA_END */
};
#define RUN_SCHEMA_END { NULL, NULL, NULL }
#define RUN_SCHEMA_PARAM "PARAM"
#define RUN_SCHEMA_PARAM_UNIT "of PARAM"

struct ev_run {
	char *name;	/* how it is referred to ("fullthrottle", or the `as` name) */
	char *kind;	/* which command made it */
	char *title;	/* vehicle, course, run: for plot titles */
	struct ev_scalar *sc;
	size_t nsc, capsc;
	struct ev_series *se;
	size_t nse, capse;
	int nonfinite;	/* count of refused non-finite scalars (numeric guard) */
	char *nonfinite_name;
	const struct run_schema *schema;	/* NULL: none declared */
	int unlisted;	/* run_set calls outside the schema; the first named below */
	char *unlisted_name;
};

struct ev_run *run_new(const char *kind, const char *title);
void run_free(struct ev_run *r);
/*
 * Sets (or replaces) scalar name. A non-finite value is refused (-1) and counted in
 * r->nonfinite so the command can report why: no NaN ever reaches the registry.
 */
int run_set(struct ev_run *r, const char *name, double v, const char *unit);
const struct ev_scalar *run_get(const struct ev_run *r, const char *name);
/* Declares r's schema (before its first run_set). */
void run_use_schema(struct ev_run *r, const struct run_schema *s);
/*
 * The row of s that declares name (its '*' matching any text, its PARAM a parameter's
 * name), or NULL.
 */
const struct run_schema_row *run_schema_find(const struct run_schema *s, const char *name);
/* Whether s declares name with unit (NULL: none); a PARAM row wants its parameter's. */
int run_schema_declares(const struct run_schema *s, const char *name, const char *unit);
/* Creates the series name (or returns the existing one). */
struct ev_series *run_series(struct ev_run *r, const char *name, const char *unit);
struct ev_series *run_series_find(const struct ev_run *r, const char *name);
void series_push(struct ev_series *s, double v);
/*
 * Counts the non-finite values in r's series (the numeric guard for series: a stored
 * run holds none); the first one found is named by *series and *index when given.
 */
size_t run_series_nonfinite(const struct ev_run *r, const struct ev_series **series,
    size_t *index);
void series_reserve(struct ev_series *s, size_t n);
/* Index of a series (for iteration), or -1. */
int run_series_index(const struct ev_run *r, const char *name);
/* Deep copy. */
struct ev_run *run_dup(const struct ev_run *r);

struct ev_runs {
	struct ev_run **v;
	size_t n, cap;
	struct ev_run *last;
};

/* Takes ownership; replaces a run of the same name; the run becomes the last. */
void runs_put(struct ev_runs *rs, struct ev_run *r);
struct ev_run *runs_find(const struct ev_runs *rs, const char *name);
void runs_free(struct ev_runs *rs);

#endif
