/*
 * Running command text: one line (with ';' separated commands), a script file, or a
 * stream. In a script the first error is printed as FILE:LINE: message and stops it;
 * at the interactive prompt the message is printed and the session goes on.
 */
#ifndef EV_SCRIPT_H
#define EV_SCRIPT_H

#include <stdio.h>

#include "session.h"

/* The longest line a script or -e text may have (bytes, without continuations). */
#define SCRIPT_MAX_LINE (1 << 20)

/* Runs the commands of one logical line (continuations already joined). */
int script_run_line(struct session *s, const char *line);
/* Runs a file of commands. name is used in messages. */
int script_run_file(struct session *s, const char *path);
/* Runs commands read from f (stdin when it is not a terminal, -e text). */
int script_run_stream(struct session *s, FILE *f, const char *name, int first_line);
/* Prints s->errbuf with the current location, once. */
void script_report_error(struct session *s);
/* Forgets that an error was printed (before the next file main runs). */
void script_reset_error(void);

#endif
