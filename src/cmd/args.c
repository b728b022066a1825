/* Argument helpers shared by commands. */
#include <errno.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "args.h"

/*
 * Stores KEY=VALUE (argv[*i], split at eq) as the next option; "temp=5 degC" is
 * taken as "temp=5degC" (a unit word after a bare number joins it, *i moves on).
 */
static int
take_option(struct session *s, struct args *a, int argc, char **argv, int *i, char *eq)
{
	if (a->nkv == ARGS_MAX)
		return sess_error(s, "too many options");
	a->key[a->nkv] = argv[*i];
	a->val[a->nkv] = eq + 1;
	if (*i + 1 < argc && units_find(argv[*i + 1]) != NULL &&
	    units_parse_number(eq + 1, &(double){0}, NULL) == 0 &&
	    strlen(eq + 1) + strlen(argv[*i + 1]) < sizeof a->joined[0]) {
		size_t n1 = strlen(eq + 1);

		memcpy(a->joined[a->nkv], eq + 1, n1);
		strcpy(a->joined[a->nkv] + n1, argv[++*i]);
		a->val[a->nkv] = a->joined[a->nkv];
	}
	return 0;
}

int
args_quantity(struct session *s, const struct args *a, int *i, enum ev_quantity q,
    const char *defunit, const char *what, double *si)
{
	const char *unit = NULL;

	if (*i >= a->npos)
		return sess_error(s, "expected %s", what);
	if (*i + 1 < a->npos && units_find_for(a->pos[*i + 1], q) != NULL)
		unit = a->pos[*i + 1];
	if (units_parse(a->pos[*i], unit, q, defunit, si, &s->err) != 0)
		return sess_fail_prefix(s, "%s", what);
	*i += unit ? 2 : 1;
	return 0;
}

int
args_u64(struct session *s, const char *word, const char *what, unsigned long long *v)
{
	char *end;

	errno = 0;
	if (word == NULL || *word == '\0' || *word == '-')
		return sess_error(s, "%s: expected a whole number >= 0, got \"%s\"", what,
		    word ? word : "");
	*v = strtoull(word, &end, 10);
	if (*end != '\0' || errno == ERANGE)
		return sess_error(s, "%s: expected a whole number >= 0, got \"%s\"", what, word);
	return 0;
}

/* ---- the options template of a command row ---- */

static int
opt_index(const struct cmd_entry *e, const char *key)
{
	int k;

	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++)
		if (strcmp(e->opts[k].key, key) == 0)
			return k;
	return -1;
}

/* "temp=, seed=": the KEY=value keys of the template, for error messages. */
static void
opt_list(const struct cmd_entry *e, char *buf, size_t n)
{
	size_t used = 0;
	int k;

	buf[0] = '\0';
	for (k = 0; e->opts != NULL && e->opts[k].key != NULL && used < n; k++)
		if (e->opts[k].type != OPT_FLAG)
			used += snprintf(buf + used, n - used, "%s%s=", used ? ", " : "",
			    e->opts[k].key);
}

/*
 * KEY=value out of range or not a number: the range first, the row's description
 * after it in brackets, so the message stays short ("window=banana: expected a
 * number from 1 to 600 (seconds of each compared window)").
 */
static int
number_error(struct session *s, const struct cmd_opt *o, const char *text)
{
	if (o->what != NULL) {
		/* "seconds of each window (default 10)": the default is not the point here. */
		const char *d = strstr(o->what, " (default");
		int n = d != NULL ? (int)(d - o->what) : (int)strlen(o->what);

		return sess_error(s, "%s=%s: expected a number from %g to %g (%.*s)", o->key,
		    text, o->lo, o->hi, n, o->what);
	}
	return sess_error(s, "%s=%s: expected a number from %g to %g", o->key, text, o->lo,
	    o->hi);
}

/* Parses one KEY=value by its template row; errors say KEY=value: why. */
static int
opt_value(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v)
{
	struct ev_err err;

	memset(v, 0, sizeof *v);
	switch (o->type) {
	case OPT_WORD:
	case OPT_FLAG:
	case OPT_LOGS:
		break;
	case OPT_QUANTITY:
		if (units_parse(text, NULL, o->q, o->unit, &v->v, &s->err) != 0)
			return sess_fail_prefix(s, "%s=%s", o->key, text);
		break;
	case OPT_UINT:
		if (args_u64(s, text, o->key, &v->u) != 0)
			return -1;
		break;
	case OPT_NUMBER:
		if (units_parse_number(text, &v->v, &err) != 0 || !(v->v >= o->lo) ||
		    !(v->v <= o->hi))
			return number_error(s, o, text);
		break;
	case OPT_CUSTOM:
		if (o->parse(s, o, text, v) != 0)
			return -1;
		break;
	}
	v->text = text;
	return 0;
}

int
args_usage_error(struct session *s, const struct args *a, const char *why)
{
	char usage[512];

	cmd_usage(a->parent, a->cmd, usage, sizeof usage);
	if (a->parent != NULL)
		return sess_error(s, "%s: %s; %s", a->cmd->name, why, usage);
	return sess_error(s, "%s; %s", why, usage);
}

int
args_parse_row(struct session *s, const struct cmd_entry *parent,
    const struct cmd_entry *e, int argc, char **argv, struct args *a)
{
	char list[512];
	int i, k;

	memset(a, 0, sizeof *a);
	a->pos = xcalloc((size_t)argc + 1, sizeof *a->pos);
	a->parent = parent;
	a->cmd = e;
	for (i = 1; i < argc; i++) {
		char *eq = strchr(argv[i], '=');

		if ((e->flags & CMD_AS) && strcmp(argv[i], "as") == 0) {
			if (i + 1 >= argc || argv[i + 1][0] == '\0')
				return sess_error(s, "\"as\" needs a name: ... as NAME");
			a->as = argv[++i];
			continue;
		}
		if (eq == NULL && (k = opt_index(e, argv[i])) >= 0 &&
		    e->opts[k].type == OPT_FLAG) {
			a->opt[k].text = e->opts[k].key;
			continue;
		}
		if (eq != NULL && eq != argv[i]) {
			*eq = '\0';
			k = opt_index(e, argv[i]);
			if (k < 0 || e->opts[k].type == OPT_FLAG) {
				opt_list(e, list, sizeof list);
				if (list[0] == '\0')
					sess_error(s, "unknown option \"%s\" (%s%s%s takes no KEY=value "
					    "options)", argv[i], parent ? parent->name : "",
					    parent ? " " : "", e->name);
				else
					sess_error(s, "unknown option \"%s\"; expected one of: %s",
					    argv[i], list);
				*eq = '=';
				return -1;
			}
			if (take_option(s, a, argc, argv, &i, eq) != 0)
				return -1;
			/* Parsed in order, so the last of a repeated key wins. */
			if (opt_value(s, &e->opts[k], a->val[a->nkv], &a->opt[k]) != 0)
				return parent != NULL ? sess_fail_prefix(s, "%s %s", parent->name,
				    e->name) : -1;
			a->nkv++;
			continue;
		}
		a->pos[a->npos++] = argv[i];
	}
	if (a->npos < e->minargs)
		return args_usage_error(s, a, "too few arguments");
	if (e->maxargs >= 0 && a->npos > e->maxargs)
		return args_usage_error(s, a, "too many arguments");
	return 0;
}

void
args_free(struct args *a)
{
	free(a->pos);
	a->pos = NULL;
}

/* Whether row e completes some positional with file names. */
static int
takes_files(const struct cmd_entry *e)
{
	int k;

	for (k = 0; k < CMD_MAX_COMPLETE; k++)
		if (e->complete[k] != NULL && (strstr(e->complete[k], "@file") != NULL ||
		    strstr(e->complete[k], "@log") != NULL ||	/* a log name or file */
		    strcmp(e->complete[k], "@fit") == 0))	/* fit P... to LOG... */
			return 1;
	return 0;
}

/* * or ?, or a [set] closed by ']' (a lone '[' is an ordinary character). */
static int
is_pattern(const char *w)
{
	const char *b = strchr(w, '[');

	if (strchr(w, '=') != NULL)
		return 0;
	return strpbrk(w, "*?") != NULL || (b != NULL && strchr(b + 1, ']') != NULL);
}

/* The OPT_LOGS option of row e that word ("key=A,B") sets, or NULL. */
static const struct cmd_opt *
logs_opt(const struct cmd_entry *e, const char *word)
{
	const char *eq = strchr(word, '=');
	int k;

	for (k = 0; eq && e->opts != NULL && e->opts[k].key != NULL; k++)
		if (e->opts[k].type == OPT_LOGS && strlen(e->opts[k].key) == (size_t)(eq - word)
		    && strncmp(e->opts[k].key, word, (size_t)(eq - word)) == 0)
			return &e->opts[k];
	return NULL;
}

/*
 * "key=A,P*,B" with the patterns among its items replaced by the files they match
 * (name order), by the same rules as positional words; *out is NULL when no item
 * is a pattern. A match whose name holds a comma is refused (it would split).
 */
static int
expand_logs_opt(struct session *s, const char *word, char **out)
{
	const char *eq = strchr(word, '='), *p;
	struct ev_strbuf b = { 0 };
	int any = 0;

	*out = NULL;
	sb_printf(&b, "%.*s", (int)(eq + 1 - word), word);
	for (p = eq + 1; *p; p += strcspn(p, ",") + (p[strcspn(p, ",")] == ',')) {
		char *item = xasprintf("%.*s", (int)strcspn(p, ","), p);
		const char *sep = b.s[b.n - 1] == '=' ? "" : ",";
		glob_t g;
		size_t k;

		if (!is_pattern(item) || access(item, F_OK) == 0) {
			sb_printf(&b, "%s%s", sep, item);
			free(item);
			continue;
		}
		any = 1;
		if (glob(item, 0, NULL, &g) != 0 || g.gl_pathc == 0) {
			sess_error(s, "no file matches %s (in %.*s)", item, (int)(eq - word), word);
			free(item);
			sb_free(&b);
			return -1;
		}
		for (k = 0; k < g.gl_pathc; k++) {
			if (strchr(g.gl_pathv[k], ',') != NULL) {
				sess_error(s, "%s matches %s, whose name holds a comma (the list "
				    "separator of %.*s): load it with log load FILE as NAME", item,
				    g.gl_pathv[k], (int)(eq - word), word);
				globfree(&g);
				free(item);
				sb_free(&b);
				return -1;
			}
			sb_printf(&b, "%s%s", k ? "," : sep, g.gl_pathv[k]);
		}
		globfree(&g);
		free(item);
	}
	if (any)
		*out = b.s;
	else
		sb_free(&b);
	return 0;
}

int
args_expand_files(struct session *s, const struct cmd_entry *parent,
    const struct cmd_entry *e, int argc, char **argv, int *nargc, char ***nargv)
{
	char **out = NULL;
	size_t n = 0, cap = 0, k;
	int i, any = 0, files = takes_files(e);

	*nargc = argc;
	*nargv = argv;
	for (i = 1; i < argc; i++)
		any |= (files && is_pattern(argv[i])) || (logs_opt(e, argv[i]) != NULL &&
		    strpbrk(strchr(argv[i], '=') + 1, "*?[") != NULL);
	if (!any)
		return 0;
	for (i = 0; i < argc; i++) {
		glob_t g;

		if (i > 0 && logs_opt(e, argv[i]) != NULL) {
			char *x;

			if (expand_logs_opt(s, argv[i], &x) != 0)
				goto fail;
			out = xgrow(out, &cap, n + 2, sizeof *out);
			out[n++] = x ? x : xstrdup(argv[i]);
			continue;
		}
		/* A name that exists as written ("run[1].csv") is a file, not a pattern. */
		if (i == 0 || !files || !is_pattern(argv[i]) || access(argv[i], F_OK) == 0) {
			out = xgrow(out, &cap, n + 2, sizeof *out);
			out[n++] = xstrdup(argv[i]);
			continue;
		}
		if (glob(argv[i], 0, NULL, &g) != 0 || g.gl_pathc == 0) {
			/* A name with only [brackets] may be a file to write (plot to f[1].png). */
			if (strpbrk(argv[i], "*?") == NULL) {
				out = xgrow(out, &cap, n + 2, sizeof *out);
				out[n++] = xstrdup(argv[i]);
				continue;
			}
			sess_error(s, "no file matches %s", argv[i]);
			goto fail;
		}
		/* maxargs ARGS_MAX is "as many as given" (fit ... to LOG...). */
		if (e->maxargs >= 0 && e->maxargs < ARGS_MAX && g.gl_pathc > 1) {
			sess_error(s, "%s matches %zu files (%s%s%s takes %s)", argv[i],
			    (size_t)g.gl_pathc, parent ? parent->name : "", parent ? " " : "",
			    e->name, e->maxargs == 1 ? "one" : "a fixed number");
			globfree(&g);
			goto fail;
		}
		for (k = 0; k < g.gl_pathc; k++) {
			out = xgrow(out, &cap, n + 2, sizeof *out);
			out[n++] = xstrdup(g.gl_pathv[k]);
		}
		globfree(&g);
	}
	out[n] = NULL;
	*nargc = (int)n;
	*nargv = out;
	return 0;
fail:
	for (k = 0; k < n; k++)
		free(out[k]);
	free(out);
	return -1;
}

void
args_free_words(int argc, char **argv, char **orig)
{
	int i;

	if (argv == orig)
		return;
	for (i = 0; i < argc; i++)
		free(argv[i]);
	free(argv);
}

const struct cmd_optval *
args_opt(const struct args *a, const char *key)
{
	int k = opt_index(a->cmd, key);

	/* A key outside the row's template is a programming error: fail loudly. */
	if (k < 0) {
		fprintf(stderr, "evbench: bug: option \"%s\" is not in the template of %s\n",
		    key, a->cmd->name);
		abort();
	}
	return a->opt[k].text != NULL ? &a->opt[k] : NULL;
}
