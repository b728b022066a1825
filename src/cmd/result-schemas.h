/* The producers' result schemas (results.h), looked up by run kind. */
#ifndef EV_RESULT_SCHEMAS_H
#define EV_RESULT_SCHEMAS_H

#include <stdio.h>

#include "results.h"
#include "session.h"

/* Schemas of producers in the command layer (each beside its command). */
extern const struct run_schema reach_schema, profile_schema, discharge_schema;
extern const struct run_schema tpm_schema, compare_schema, import_schema;
extern const struct run_schema fit_schema, aux_fit_schema, strategy_schema;
extern const struct run_schema sprocket_schema, budget_schema, sweep_schema;
extern const struct run_schema course_schema;

/* The schema of runs of kind, or NULL when its producer declares none. */
const struct run_schema *result_schema_find(const char *kind);
/* "size, lap": the kinds with a schema. */
void result_schema_kinds(char *buf, size_t n);
/* `help results`: every kind with a schema and its summary. */
void result_schema_list(struct session *s);
/* `help results KIND`: the schema's rows, name, unit and help. */
int result_schema_help(struct session *s, const char *kind);
/* The man page's RESULTS list: every schema, its rows with unit and help. */
void result_schema_man(FILE *f);

#endif
