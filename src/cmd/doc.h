/* Documentation generated from the registries: man page sections, listings. */
#ifndef EV_DOC_H
#define EV_DOC_H

#include <stdio.h>

extern const char doc_syntax_text[];
/* help live: the live views and their keys. */
extern const char doc_live_text[];
/* help files: the column vocabulary and CSV dialects (the list follows it). */
extern const char doc_files_text[];

/* The COMMANDS and PARAMETERS sections of man/evbench.1, in mdoc. */
void doc_man_commands(FILE *f);
void doc_man_params(FILE *f);
/* The COLUMNS list (the column vocabulary of columns.h), in mdoc. */
void doc_man_columns(FILE *f);
/* One line per command / parameter, tab-separated, for tests and tools. */
void doc_list_commands(FILE *f);
void doc_list_params(FILE *f);

#endif
