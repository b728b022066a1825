/*
 * The scalar results of one or more runs as text (one run: "name value unit"
 * lines; several: side by side, one row a result, one column a run), as CSV or as
 * JSON. `results`, `results A B format=json` and `export results FILE` share it.
 */
#ifndef EV_RESULTS_FMT_H
#define EV_RESULTS_FMT_H

#include <stddef.h>

#include "results.h"
#include "xalloc.h"

enum rfmt { RFMT_TEXT, RFMT_CSV, RFMT_JSON };

/* The marker printed where a run lacks a result (tables of results and sweeps). */
#define RFMT_MISSING "-"

/* "text", "csv", "json" -> *f; -1 for anything else. */
int rfmt_parse(const char *word, enum rfmt *f);
/* The format a file name asks for: .json is JSON, anything else CSV. */
enum rfmt rfmt_for_file(const char *path);
/* Appends the results of runs[0..n) to b in format f. */
void rfmt_runs(struct ev_strbuf *b, struct ev_run *const *runs, size_t n, enum rfmt f);
/* A number with 17 significant digits (reads back exactly); "-0" as "0". */
void rfmt_exact_num(struct ev_strbuf *b, double v);
/* A CSV column header "NAME (UNIT)", or "NAME" without a unit: the form import reads. */
void rfmt_csv_head(struct ev_strbuf *b, const char *name, const char *unit);
/*
 * v in exactly width characters for a table column: "%+*.{prec}f" (sign when
 * plus) when it fits, else as many significant digits in e-notation as fit
 * (an exploding estimate, +1.23e+05), so the columns stay aligned. buf holds at
 * least width + 1 bytes (width below 32).
 */
void rfmt_fit(char *buf, int width, int prec, int plus, double v);
/* A JSON string literal (quotes, backslashes and control characters escaped). */
void rfmt_json_str(struct ev_strbuf *b, const char *s);

#endif
