/*
 * Argument helpers shared by commands: positional words, KEY=VALUE options, and
 * "as NAME"; values with units ("100 km", "27:00", "temp=10degC").
 */
#ifndef EV_ARGS_H
#define EV_ARGS_H

#include "cmd.h"
#include "session.h"
#include "units.h"

#define ARGS_MAX 32

struct args {
	int npos;
	char **pos;		/* room for every word of the command (args_free frees it) */
	int nkv;
	char *key[ARGS_MAX];
	char *val[ARGS_MAX];
	const char *as;		/* "as NAME", or NULL */
	const struct cmd_entry *parent, *cmd;	/* "dte" (NULL for a command), "run" */
	struct cmd_optval opt[CMD_MAX_OPTS];	/* by index in cmd->opts */
	char joined[ARGS_MAX][64];	/* "temp=5 degC" joined as "5degC" */
};

/*
 * The central parser of templated rows (cmd_exec calls it): argv[0] is the row's
 * name; the rest is split into positionals, "as NAME" (only with CMD_AS), flag
 * words and KEY=value options of e->opts, each parsed by its type; the positional
 * count is checked against minargs/maxargs. Errors name the valid options and give
 * the generated usage. Modifies argv's strings (splits at '=').
 */
int args_parse_row(struct session *s, const struct cmd_entry *parent,
    const struct cmd_entry *e, int argc, char **argv, struct args *a);
/* Frees what args_parse_row allocated (run_row calls it after the handler). */
void args_free(struct args *a);
/*
 * File patterns: when row e takes files (a "@file" completion), each word with
 * * ? or [ and no '=' is replaced by the files it matches, in name order; one
 * that matches nothing is an error, and so is one matching several where the
 * row takes a bounded number of words. *nargv is a new word list (args_free_words
 * frees it), or argv itself when nothing was expanded. Every file argument of
 * every command goes through this (markov build logs/ *.csv, dte merge ...), and
 * so does each item of an OPT_LOGS option's comma list (dte train logs=A*.csv,B:
 * the matches joined by commas; no match is an error naming the pattern).
 */
int args_expand_files(struct session *s, const struct cmd_entry *parent,
    const struct cmd_entry *e, int argc, char **argv, int *nargc, char ***nargv);
void args_free_words(int argc, char **argv, char **orig);

/* The parsed option key of a templated row, or NULL when it was not given. */
const struct cmd_optval *args_opt(const struct args *a, const char *key);
/* "usage: dte run [temp=T] [seed=N] [as NAME]" of the row being run. */
int args_usage_error(struct session *s, const struct args *a, const char *why);

/*
 * Reads a quantity starting at positional *i: "100 km" (two words) or "100km" or
 * "27:00"; advances *i past what it used.
 */
int args_quantity(struct session *s, const struct args *a, int *i, enum ev_quantity q,
    const char *defunit, const char *what, double *si);
/* Parses an unsigned integer word. */
int args_u64(struct session *s, const char *word, const char *what, unsigned long long *v);

#endif
