/* The interactive front end: readline prompt, completion, history. */
#ifndef EV_REPL_H
#define EV_REPL_H

#include <signal.h>

#include "session.h"

/* SIGTERM or SIGHUP received (its number): leave after the running command. */
extern volatile sig_atomic_t repl_sigterm;

/* Runs the prompt until quit or end of input. Returns the exit status. */
int repl_run(struct session *s);
/* Installs SIGINT handling (ev_cancel: long commands stop, the prompt is cleared). */
void repl_signals(void);
/* Completion candidates for the text before the cursor (exported for tests). */
char **repl_candidates(struct session *s, const char *line, int point, int *use_files);

#endif
