/*
 * The command-language tokenizer: one line in, a list of commands out. Words are
 * separated by blanks; "double quotes" group words (with \" and \\ inside); '#'
 * outside quotes starts a comment; ';' outside quotes separates commands. Line
 * continuation (a trailing backslash) is the reader's job: see lex_continues().
 */
#ifndef EV_LEX_H
#define EV_LEX_H

#include "err.h"

#define LEX_MAX_WORDS 256

struct lex_cmd {
	int argc;
	char **argv;	/* argv[argc] == NULL */
	char *text;	/* the command re-quoted, for recording */
};

struct lex_line {
	int ncmds;
	struct lex_cmd *cmds;
};

/* Splits line into commands. Empty commands (";;", comments) are dropped. */
int lex_split(const char *line, struct lex_line *out, struct ev_err *err);
void lex_free(struct lex_line *l);
/* True when line ends with an unquoted backslash (the next line continues it). */
int lex_continues(const char *line);
/* Quotes a word if it needs it (for recording and saving). Returns static-free xstrdup. */
char *lex_quote(const char *word);

#endif
