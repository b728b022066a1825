/*
 * The command registry: one row per command gives its name, usage, help, arity,
 * completion and handler. Dispatch, `help`, tab completion and the man page all read
 * it. Each command lives in its own cmd-*.c file and is listed in a commands-*.def.
 */
#ifndef EV_CMD_H
#define EV_CMD_H

#include <stddef.h>

#include "session.h"

#define CMD_NORECORD 0x1	/* not written by `record` (record, quit, help ...) */

/*
 * Completion of the argument at each position: "a|b|c" literal choices, or one of
 * @param @group @file @preset @series @run @result @topic @unit @course @cycle,
 * several separated by spaces ("@param @group all"). The last entry repeats.
 */
#define CMD_MAX_COMPLETE 4

struct cmd_entry {
	const char *name;
	const char *usage;	/* arguments only: "NAME VALUE [UNIT]" */
	const char *summary;	/* one line */
	const char *help;	/* paragraphs; may be NULL */
	int minargs, maxargs;	/* arguments after the name; maxargs -1 = any */
	const char *complete[CMD_MAX_COMPLETE];
	int flags;
	int (*exec)(struct session *s, int argc, char **argv);
};

extern const struct cmd_entry *const cmd_table[];
extern const size_t cmd_table_len;

/* Exact name, else (interactive only) a unique prefix. NULL with a message. */
const struct cmd_entry *cmd_find(const char *name, int allow_prefix, char *msg, size_t n);
/* Checks arity and runs one command. Returns 0 or -1 (message in s->errbuf). */
int cmd_exec(struct session *s, int argc, char **argv, const char *text);
/* "usage: set NAME VALUE [UNIT]" */
void cmd_usage(const struct cmd_entry *e, char *buf, size_t n);

#endif
