/*
 * Command lookup, arity checks and dispatch; sub-command rows and their templated
 * arguments (args_parse_row) go through the same path, so every command and
 * sub-command is checked, refused and described the same way.
 */
#include <stdio.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "frontend.h"

void
cmd_sub_list(const struct cmd_entry *e, char *buf, size_t n)
{
	size_t used = 0, k, count = 0;

	buf[0] = '\0';
	while (e->sub[count].name != NULL)
		count++;
	for (k = 0; k < count && used < n; k++)
		used += snprintf(buf + used, n - used, "%s%s", k == 0 ? "" :
		    k == count - 1 ? " or " : ", ", e->sub[k].name);
}

void
cmd_args_synopsis(const struct cmd_entry *e, char *buf, size_t n)
{
	size_t used = 0;
	int k;

	buf[0] = '\0';
	if (e->sub != NULL) {
		/* A parent that also runs by itself: its own words first. */
		if (e->run != NULL) {
			struct cmd_entry own = *e;

			own.sub = NULL;
			cmd_args_synopsis(&own, buf, n);
			used = strlen(buf);
			if (used < n)
				used += snprintf(buf + used, n - used, "%s", used ? " | " : "");
		}
		for (k = 0; e->sub[k].name != NULL && used < n; k++)
			used += snprintf(buf + used, n - used, "%s%s", k ? "|" : "",
			    e->sub[k].name);
		if (used < n)
			snprintf(buf + used, n - used, " ...");
		return;
	}
	used = snprintf(buf, n, "%s", e->usage ? e->usage : "");
	for (k = 0; e->opts != NULL && e->opts[k].key != NULL && used < n; k++) {
		const struct cmd_opt *o = &e->opts[k];

		if (o->type == OPT_FLAG)
			used += snprintf(buf + used, n - used, "%s[%s]", used ? " " : "", o->key);
		else
			used += snprintf(buf + used, n - used, "%s[%s=%s]", used ? " " : "",
			    o->key, o->meta ? o->meta : "VALUE");
	}
	if ((e->flags & CMD_AS) && used < n)
		snprintf(buf + used, n - used, "%s[as NAME]", used ? " " : "");
}

void
cmd_synopsis(const struct cmd_entry *parent, const struct cmd_entry *e, char *buf,
    size_t n)
{
	char args[400];

	cmd_args_synopsis(e, args, sizeof args);
	snprintf(buf, n, "%s%s%s%s%s", parent ? parent->name : "", parent ? " " : "",
	    e->name, args[0] ? " " : "", args);
}

void
cmd_usage(const struct cmd_entry *parent, const struct cmd_entry *e, char *buf, size_t n)
{
	char syn[450];

	cmd_synopsis(parent, e, syn, sizeof syn);
	snprintf(buf, n, "usage: %s", syn);
}

const struct cmd_entry *
cmd_find(const char *name, int allow_prefix, char *msg, size_t n)
{
	const struct cmd_entry *found = NULL;
	char list[512] = "";
	size_t i, len = strlen(name), used = 0;
	int count = 0;

	for (i = 0; i < cmd_table_len; i++)
		if (strcmp(cmd_table[i]->name, name) == 0)
			return cmd_table[i];
	if (allow_prefix && len > 0) {
		for (i = 0; i < cmd_table_len; i++)
			if (strncmp(cmd_table[i]->name, name, len) == 0) {
				found = cmd_table[i];
				count++;
				if (used < sizeof list)
					used += snprintf(list + used, sizeof list - used, "%s%s",
					    count > 1 ? ", " : "", cmd_table[i]->name);
			}
		if (count == 1)
			return found;
		if (count > 1) {
			snprintf(msg, n, "ambiguous command: %s, could be: %s", name, list);
			return NULL;
		}
	}
	snprintf(msg, n, "unknown command \"%s\" (type help for the list)", name);
	return NULL;
}

const struct cmd_entry *
cmd_find_sub(const struct cmd_entry *e, const char *name)
{
	size_t k;

	for (k = 0; e->sub != NULL && e->sub[k].name != NULL; k++)
		if (strcmp(e->sub[k].name, name) == 0)
			return &e->sub[k];
	return NULL;
}

/* Runs row e (of parent, or a command when parent is NULL) on argv[0..argc). */
static int
run_row(struct session *s, const struct cmd_entry *parent, const struct cmd_entry *e,
    int argc, char **argv)
{
	struct args a;
	char usage[512];
	int nargs = argc - 1;

	if (e->run != NULL) {
		if (args_parse_row(s, parent, e, argc, argv, &a) != 0)
			return -1;
		return e->run(s, &a);
	}
	if (nargs < e->minargs || (e->maxargs >= 0 && nargs > e->maxargs)) {
		cmd_usage(parent, e, usage, sizeof usage);
		return sess_error(s, "%s%s%s arguments; %s", parent ? e->name : "",
		    parent ? ": " : "", nargs < e->minargs ? "too few" : "too many", usage);
	}
	return e->exec(s, argc, argv);
}

/* Whether word is an option, a flag or "as" of row e rather than a sub-command. */
static int
is_own_word(const struct cmd_entry *e, const char *word)
{
	int k;

	if (strchr(word, '=') != NULL || ((e->flags & CMD_AS) && strcmp(word, "as") == 0))
		return 1;
	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++)
		if (e->opts[k].type == OPT_FLAG && strcmp(e->opts[k].key, word) == 0)
			return 1;
	return 0;
}

/*
 * Picks the sub-command row named by argv[1] (or e->defsub) and runs it. A parent
 * with its own .run (strategy [energy=E]) runs itself when no sub-command is named.
 */
static int
run_sub(struct session *s, const struct cmd_entry *e, int argc, char **argv)
{
	const struct cmd_entry *sub;
	char list[512];
	char *def[2];

	cmd_sub_list(e, list, sizeof list);
	if (e->run != NULL && (argc < 2 || is_own_word(e, argv[1]))) {
		struct cmd_entry own = *e;

		own.sub = NULL;		/* so its usage is its own words */
		return run_row(s, NULL, &own, argc, argv);
	}
	if (argc < 2) {
		if (e->defsub == NULL)
			return sess_error(s, "expected a sub-command: %s (help %s)", list, e->name);
		def[0] = (char *)e->defsub;
		def[1] = NULL;
		return run_row(s, e, cmd_find_sub(e, e->defsub), 1, def);
	}
	if ((sub = cmd_find_sub(e, argv[1])) == NULL)
		return sess_error(s, "unknown sub-command \"%s\"; expected %s (help %s)", argv[1],
		    list, e->name);
	return run_row(s, e, sub, argc - 1, argv + 1);
}

int
cmd_exec(struct session *s, int argc, char **argv, const char *text)
{
	const struct cmd_entry *e;
	const char *sub;
	char msg[600], label[48];
	int rc, progress;

	(void)text;
	e = cmd_find(argv[0], s->interactive && s->depth == 0, msg, sizeof msg);
	if (e == NULL)
		return sess_error(s, "%s", msg);
	s->errbuf[0] = '\0';
	sub = e->sub != NULL && argc > 1 && cmd_find_sub(e, argv[1]) ? argv[1] : NULL;
	snprintf(label, sizeof label, "%s%s%s", e->name, sub ? " " : "", sub ? sub : "");
	progress = sess_progress_start(s, label);	/* 0 inside a script's command */
	rc = e->sub != NULL ? run_sub(s, e, argc, argv) : run_row(s, NULL, e, argc, argv);
	if (progress)
		sess_progress_stop(s);
	if (rc != 0) {
		char tmp[sizeof s->errbuf];

		if (s->errbuf[0] == '\0')
			snprintf(s->errbuf, sizeof s->errbuf, "failed");
		/* Prefix the command name unless the message already starts with it. */
		if (strncmp(s->errbuf, e->name, strlen(e->name)) != 0 ||
		    s->errbuf[strlen(e->name)] != ':') {
			size_t k = strlen(e->name) + 2;

			memcpy(tmp, s->errbuf, sizeof tmp);
			snprintf(s->errbuf, sizeof s->errbuf, "%s: ", e->name);
			snprintf(s->errbuf + k, sizeof s->errbuf - k, "%s", tmp);
		}
		return -1;
	}
	return 0;
}
