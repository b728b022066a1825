/* Command-language tokenizer. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "lex.h"
#include "xalloc.h"

char *
lex_quote(const char *w)
{
	struct ev_strbuf b = { 0 };
	const char *p;
	int plain = *w != '\0';

	for (p = w; *p; p++)
		if (isspace((unsigned char)*p) || strchr("\"#;\\", *p))
			plain = 0;
	if (plain)
		return xstrdup(w);
	sb_append(&b, "\"", 1);
	for (p = w; *p; p++) {
		if (*p == '"' || *p == '\\')
			sb_append(&b, "\\", 1);
		sb_append(&b, p, 1);
	}
	sb_append(&b, "\"", 1);
	return b.s;
}

static void
finish_cmd(struct lex_line *out, char **words, int n, size_t *cap)
{
	struct lex_cmd *c;
	struct ev_strbuf t = { 0 };
	int i;

	if (n == 0)
		return;
	out->cmds = xgrow(out->cmds, cap, (size_t)out->ncmds + 1, sizeof *out->cmds);
	c = &out->cmds[out->ncmds++];
	c->argc = n;
	c->argv = xcalloc((size_t)n + 1, sizeof *c->argv);
	for (i = 0; i < n; i++) {
		char *q = lex_quote(words[i]);

		c->argv[i] = words[i];
		if (i)
			sb_append(&t, " ", 1);
		sb_append(&t, q, strlen(q));
		free(q);
	}
	c->text = t.s;
}

int
lex_split(const char *line, struct lex_line *out, struct ev_err *err)
{
	char *words[LEX_MAX_WORDS];
	struct ev_strbuf w = { 0 };
	size_t cap = 0;
	int n = 0, inword = 0, i;
	const char *p = line;

	out->ncmds = 0;
	out->cmds = NULL;
	for (;;) {
		char c = *p;

		/* An escaped line end is a blank: continuations were joined already. */
		if (c == '\\' && (p[1] == '\n' || p[1] == '\r')) {
			c = ' ';
			p++;
		}
		if (c == '\0' || c == '\n' || c == '#' || c == ';' ||
		    isspace((unsigned char)c)) {
			if (inword) {
				if (n == LEX_MAX_WORDS) {
					free(w.s);
					goto toomany;
				}
				words[n++] = w.s ? w.s : xstrdup("");
				w.s = NULL;
				w.n = w.cap = 0;
				inword = 0;
			}
			if (c == ';') {
				finish_cmd(out, words, n, &cap);
				n = 0;
			} else if (c == '\0' || c == '\n' || c == '#') {
				finish_cmd(out, words, n, &cap);
				return 0;
			}
			p++;
			continue;
		}
		if (c == '"') {
			inword = 1;
			if (w.s == NULL)
				sb_append(&w, "", 0);
			for (p++; *p != '"'; p++) {
				if (*p == '\0' || *p == '\n') {
					sb_free(&w);
					for (i = 0; i < n; i++)
						free(words[i]);
					lex_free(out);
					return ev_err_set(err, "unterminated quoted string");
				}
				if (*p == '\\' && (p[1] == '"' || p[1] == '\\'))
					p++;
				sb_append(&w, p, 1);
			}
			p++;
			continue;
		}
		if (c == '\\' && p[1] != '\0') {
			/* An escaped character stands for itself. */
			inword = 1;
			sb_append(&w, p + 1, 1);
			p += 2;
			continue;
		}
		inword = 1;
		sb_append(&w, p, 1);
		p++;
	}
toomany:
	for (i = 0; i < n; i++)
		free(words[i]);
	lex_free(out);
	return ev_err_set(err, "too many words on one line (limit %d)", LEX_MAX_WORDS);
}

void
lex_free(struct lex_line *l)
{
	int i, j;

	for (i = 0; i < l->ncmds; i++) {
		for (j = 0; j < l->cmds[i].argc; j++)
			free(l->cmds[i].argv[j]);
		free(l->cmds[i].argv);
		free(l->cmds[i].text);
	}
	free(l->cmds);
	l->cmds = NULL;
	l->ncmds = 0;
}

int
lex_continues(const char *line)
{
	size_t n = strlen(line);
	int inq = 0;
	size_t i;

	while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
		n--;
	if (n == 0 || line[n - 1] != '\\')
		return 0;
	/* The backslash must be outside quotes and comments, and not escaped. */
	for (i = 0; i + 1 < n; i++) {
		if (!inq && line[i] == '#')
			return 0;
		if (line[i] == '\\') {
			i++;
			if (i == n - 1)
				return 0;	/* "\\" at the end: escaped backslash */
			continue;
		}
		if (line[i] == '"')
			inq = !inq;
	}
	return !inq;
}
