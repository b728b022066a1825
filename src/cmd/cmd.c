/* Command lookup, arity checks and dispatch. */
#include <stdio.h>
#include <string.h>

#include "cmd.h"

void
cmd_usage(const struct cmd_entry *e, char *buf, size_t n)
{
	snprintf(buf, n, "usage: %s%s%s", e->name, e->usage[0] ? " " : "", e->usage);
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

int
cmd_exec(struct session *s, int argc, char **argv, const char *text)
{
	const struct cmd_entry *e;
	char msg[600], usage[300];
	int nargs = argc - 1, rc;

	(void)text;
	e = cmd_find(argv[0], s->interactive && s->depth == 0, msg, sizeof msg);
	if (e == NULL)
		return sess_error(s, "%s", msg);
	if (nargs < e->minargs || (e->maxargs >= 0 && nargs > e->maxargs)) {
		cmd_usage(e, usage, sizeof usage);
		return sess_error(s, "%s: %s arguments; %s", e->name,
		    nargs < e->minargs ? "too few" : "too many", usage);
	}
	s->errbuf[0] = '\0';
	rc = e->exec(s, argc, argv);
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
