/*
 * The command registry: one row per command gives its name, usage, help, arity,
 * completion and handler. Dispatch, `help`, tab completion and the man page all read
 * it. Each command lives in its own cmd-*.c file and is listed in a commands-*.def.
 *
 * A command with sub-commands (dte, markov, vehicle, course, run, curve) points to a
 * table of rows of the same struct: `dte train` is the row "train" of dte's .sub. A
 * row with an options template (.opts) and a .run handler gets its words already
 * split and checked by cmd_exec: KEY=value options looked up in the template and
 * parsed by type (a quantity in SI, a whole number, a number in range, a word, or a
 * custom parser), `as NAME`, bare flag words (live), and the positional arguments
 * counted against minargs/maxargs. Unknown options and sub-commands are refused with
 * the list of valid ones, and usage lines are generated from the row, so help,
 * completion, errors and the man page cannot disagree. Adding a sub-command, e.g.
 * `dte score`, is one row in dte's table plus one handler:
 *
 *	static const struct cmd_opt score_opts[] = { CMD_OPT_SEED, CMD_OPT_END };
 *	static int dte_score_run(struct session *s, const struct args *a);
 *	...
 *	{ .name = "score", .usage = "FILE", .summary = "score the estimators on FILE",
 *	  .help = "...", .minargs = 1, .maxargs = 1, .opts = score_opts,
 *	  .flags = CMD_AS, .complete = { "@file" }, .run = dte_score_run },
 *
 * A new command with sub-commands (`log load`, `aux fit`) is a parent row with
 * .sub = its table, and one CMD(name) line in a commands-*.def (plus its file in
 * an mk/ fragment). See HACKING.md, "Adding a sub-command".
 */
#ifndef EV_CMD_H
#define EV_CMD_H

#include <stddef.h>

#include "session.h"
#include "units.h"

#define CMD_NORECORD 0x1	/* not written by `record` (record, quit, help ...) */
#define CMD_AS 0x2		/* templated rows: accepts "as NAME" (keeps a run) */

/*
 * Completion of the argument at each position: "a|b|c" literal choices, or one of
 * @param @group @file @preset @series @run @result @topic @unit (@unit:speed: of one
 * quantity, by its units.h name) @course @cycle @sub,
 * several separated by spaces ("@param @group all"). The last entry repeats.
 * Templated rows also complete their option keys ("temp=") and flag words.
 */
#define CMD_MAX_COMPLETE 4
#define CMD_MAX_OPTS 16	/* tests/unit/t-cmd-link checks every row fits */

/* How the central parser reads a KEY=value option. */
enum cmd_opt_type {
	OPT_WORD,		/* any text, kept as typed */
	OPT_QUANTITY,		/* a value with an optional unit, stored in SI (q, unit) */
	OPT_UINT,		/* a whole number >= 0 */
	OPT_NUMBER,		/* a plain number in [lo, hi] ("what" names it in errors) */
	OPT_CUSTOM,		/* read by .parse (temps=LO:HI) */
	OPT_FLAG,		/* a bare word, no value: run ... live */
	OPT_LOGS,		/* a comma list of logs or files, patterns expanded: logs=A,B */
};

/* A parsed option: text is NULL when the option was not given. */
struct cmd_optval {
	const char *text;	/* the value as typed (the key for a flag) */
	double v, v2;		/* quantity (SI) or number; custom parsers may use both */
	unsigned long long u;	/* OPT_UINT */
};

struct session;
struct cmd_opt {
	const char *key;	/* "temp" */
	const char *meta;	/* "T": the usage shows [temp=T] */
	enum cmd_opt_type type;
	enum ev_quantity q;	/* OPT_QUANTITY */
	const char *unit;	/* OPT_QUANTITY: the unit of a bare number */
	double lo, hi;		/* OPT_NUMBER */
	const char *what;	/* for help, and OPT_NUMBER's errors: "a time scale" */
	int (*parse)(struct session *s, const struct cmd_opt *o, const char *text,
	    struct cmd_optval *v);
	const char *complete;	/* values offered after "key=", "a|b"; may be NULL */
};

/* The ends of an options template and of a sub-command table. */
#define CMD_OPT_END { .key = NULL }
#define CMD_SUB_END { .name = NULL }

/* Options shared by many rows. */
#define CMD_OPT_SEED { .key = "seed", .meta = "N", .type = OPT_UINT, \
	.what = "seed of the random draws (default: from the session)" }
#define CMD_OPT_LIVE { .key = "live", .type = OPT_FLAG, \
	.what = "then replay the run full screen (needs a terminal)" }

struct args;
struct cmd_entry {
	const char *name;
	const char *usage;	/* positional arguments only: "NAME VALUE [UNIT]" */
	const char *summary;	/* one line */
	const char *help;	/* paragraphs; lines indented by 2 are literal; may be NULL */
	int minargs, maxargs;	/* arguments after the name; maxargs -1 = any */
	const char *complete[CMD_MAX_COMPLETE];
	int flags;
	/* Raw handler: the words as typed (argv[0] is the name). */
	int (*exec)(struct session *s, int argc, char **argv);
	/* Templated handler: words split and checked against .opts (may be NULL). */
	const struct cmd_opt *opts;	/* ends with CMD_OPT_END */
	int (*run)(struct session *s, const struct args *a);
	/* Sub-commands: a table ending with CMD_SUB_END; .defsub runs without one. */
	const struct cmd_entry *sub;
	const char *defsub;
};

extern const struct cmd_entry *const cmd_table[];
extern const size_t cmd_table_len;

/* Exact name, else (interactive only) a unique prefix. NULL with a message. */
const struct cmd_entry *cmd_find(const char *name, int allow_prefix, char *msg, size_t n);
/* The sub-command row called name of e, or NULL. */
const struct cmd_entry *cmd_find_sub(const struct cmd_entry *e, const char *name);
/* "train, run, live or show": the names of e's sub-commands. */
void cmd_sub_list(const struct cmd_entry *e, char *buf, size_t n);
/* Checks arity and runs one command. Returns 0 or -1 (message in s->errbuf). */
int cmd_exec(struct session *s, int argc, char **argv, const char *text);
/*
 * "usage: set NAME VALUE [UNIT]". For a sub-command row give its parent:
 * "usage: dte run [temp=T] [seed=N] [as NAME]"; options and "as" come from the row.
 */
void cmd_usage(const struct cmd_entry *parent, const struct cmd_entry *e, char *buf,
    size_t n);
/* The same without "usage: ": "dte run [temp=T] ..." (parent may be NULL). */
void cmd_synopsis(const struct cmd_entry *parent, const struct cmd_entry *e, char *buf,
    size_t n);
/* Just the arguments: "[temp=T] [seed=N] [as NAME]" or "train|run|show ...". */
void cmd_args_synopsis(const struct cmd_entry *e, char *buf, size_t n);

#endif
