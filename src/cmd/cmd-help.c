/* help: the command and parameter registries, explained. */
#include <string.h>

#include "cmd.h"
#include "columns.h"
#include "doc.h"
#include "log-session.h"
#include "result-schemas.h"

static void
help_param(struct session *s, int id)
{
	const struct param_def *d = &param_table[id];
	char buf[1024], range[96];

	params_format(&s->par, id, buf, sizeof buf);
	sess_out(s, "%s (%s): %s\n", d->name, d->group, d->help);
	if (d->type == PT_REAL || d->type == PT_INT) {
		params_range(id, range, sizeof range);
		sess_out(s, "  range %s, now %s\n", range, buf);
		if (d->q != Q_NONE && d->q != Q_COUNT) {
			char units[256];

			units_list_for(d->q, units, sizeof units);
			sess_out(s, "  units (%s): %s\n", units_quantity_name(d->q), units);
		}
	} else if (d->type == PT_CHOICE)
		sess_out(s, "  one of %s, now %s\n", d->sdef, buf);
	else
		sess_out(s, "  now %s\n", buf);
}

static void
help_text(struct session *s, const char *p)
{
	while (p != NULL && *p) {
		size_t n = strcspn(p, "\n");

		sess_out(s, "  %.*s\n", (int)n, p);
		p += n;
		if (*p == '\n')
			p++;
	}
}

/* One line per option of a templated row: its kind and, for quantities, its unit. */
/* "key=META" (or the flag's key alone) as help lists an option. */
static void
opt_word(const struct cmd_opt *o, char *kv, size_t n)
{
	if (o->type == OPT_FLAG)
		snprintf(kv, n, "%s", o->key);
	else
		snprintf(kv, n, "%s=%s", o->key, o->meta ? o->meta : "VALUE");
}

/*
 * "    KEY=V          text" with the text wrapped at word breaks to 79 columns,
 * continuation lines under its start (a long description is never cut off).
 */
static void
print_wrapped(struct session *s, int w, const char *kv, const char *text)
{
	int indent = 4 + w + 1, room = 79 - indent;
	const char *p = text;

	if (room < 20)
		room = 20;
	sess_out(s, "    %-*s ", w, kv);
	while (*p != '\0') {
		int n = (int)strlen(p), cut = n;

		if (n > room) {
			for (cut = room; cut > 0 && p[cut] != ' '; cut--)
				;
			if (cut == 0)
				cut = room;
		}
		sess_out(s, "%.*s\n", cut, p);
		p += cut;
		while (*p == ' ')
			p++;
		if (*p != '\0')
			sess_out(s, "%*s", indent, "");
	}
	if (text[0] == '\0')
		sess_out(s, "\n");
}

static void
help_options(struct session *s, const struct cmd_entry *e)
{
	int k, w = 14;
	char kv[64];

	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++) {
		opt_word(&e->opts[k], kv, sizeof kv);
		if ((int)strlen(kv) > w)
			w = (int)strlen(kv);
	}

	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++) {
		const struct cmd_opt *o = &e->opts[k];
		char kind[512];

		switch (o->type) {
		case OPT_QUANTITY:
			if (o->q == Q_NONE)
				snprintf(kind, sizeof kind, "%s", o->what ? o->what : "a number");
			else
				snprintf(kind, sizeof kind, "%s%s(a number alone is in %s)",
				    o->what ? o->what : units_quantity_name(o->q), " ", o->unit);
			break;
		case OPT_UINT:
			snprintf(kind, sizeof kind, "%s%sa whole number >= 0", o->what ? o->what : "",
			    o->what ? ", " : "");
			break;
		case OPT_NUMBER:
			snprintf(kind, sizeof kind, "%s from %g to %g", o->what ? o->what :
			    "a number", o->lo, o->hi);
			break;
		default:
			snprintf(kind, sizeof kind, "%s", o->what ? o->what : "");
			break;
		}
		if (k == 0)
			sess_out(s, "  options:\n");
		opt_word(o, kv, sizeof kv);
		print_wrapped(s, w, kv, kind);
	}
}

static void
help_command(struct session *s, const struct cmd_entry *parent, const struct cmd_entry *e)
{
	char usage[512];
	size_t k;

	cmd_usage(parent, e, usage, sizeof usage);
	sess_out(s, "%s\n  %s\n", usage, e->summary);
	help_text(s, e->help);
	help_options(s, e);
	if (e->sub != NULL) {
		sess_out(s, "  sub-commands (help %s NAME for details):\n", e->name);
		for (k = 0; e->sub[k].name != NULL; k++) {
			char syn[512];

			cmd_synopsis(NULL, &e->sub[k], syn, sizeof syn);
			sess_out(s, "    %s\n      %s\n", syn, e->sub[k].summary);
		}
	}
}

static int
cmd_help_exec(struct session *s, int argc, char **argv)
{
	const struct cmd_entry *e;
	char msg[256];
	size_t i;
	int id, any = 0;

	if (argc == 1) {
		sess_out(s, "commands (help NAME for details; help syntax, help units, help files, help logs, help live, help params):\n");
		for (i = 0; i < cmd_table_len; i++)
			sess_out(s, "  %-10s %s\n", cmd_table[i]->name, cmd_table[i]->summary);
		return 0;
	}
	if (strcmp(argv[1], "syntax") == 0) {
		sess_out(s, "%s", doc_syntax_text);
		return 0;
	}
	if (strcmp(argv[1], "live") == 0) {
		sess_out(s, "%s", doc_live_text);
		return 0;
	}
	if (strcmp(argv[1], "files") == 0) {
		struct ev_strbuf b = { 0 };

		columns_describe(&b, 0);
		sess_out(s, "%s%s", doc_files_text, b.s);
		sb_free(&b);
		return 0;
	}
	if (strcmp(argv[1], "units") == 0) {
		const struct ev_unit *u;

		sess_out(s, "unit symbols are case-sensitive (m milli, M mega, K kelvin, C coulomb;\n"
		    "degC the degree Celsius); a number and its unit may be written apart or\n"
		    "together: 5 degC, 5degC, temp=5degC, temp=5 degC:\n");
		for (i = 0; (u = units_at(i)) != NULL; i++)
			if (u->name[0] != '\0')
				sess_out(s, "  %-10s %-22s %s\n", u->name,
				    units_quantity_name(u->q), u->desc);
		return 0;
	}
	if (strcmp(argv[1], "logs") == 0)
		return log_help_formats(s);
	if (strcmp(argv[1], "params") == 0) {
		int wn = 0, wg = 0;

		/* Columns as wide as their longest entry, so no name runs into the next. */
		for (id = 0; id < P__COUNT; id++) {
			if ((int)strlen(param_table[id].name) > wn)
				wn = (int)strlen(param_table[id].name);
			if ((int)strlen(param_table[id].group) > wg)
				wg = (int)strlen(param_table[id].group);
		}
		for (id = 0; id < P__COUNT; id++)
			sess_out(s, "  %-*s %-*s %s\n", wn, param_table[id].name, wg,
			    param_table[id].group, param_table[id].help);
		return 0;
	}
	e = cmd_find(argv[1], 0, msg, sizeof msg);
	if (argc == 3 && strcmp(argv[1], "results") == 0)
		return result_schema_help(s, argv[2]);
	if (argc == 3) {
		char list[512];
		const struct cmd_entry *sub;

		if (e == NULL || e->sub == NULL)
			return sess_error(s, "\"%s\" has no sub-commands (help %s)", argv[1],
			    argv[1]);
		if ((sub = cmd_find_sub(e, argv[2])) == NULL) {
			cmd_sub_list(e, list, sizeof list);
			return sess_error(s, "%s has no sub-command \"%s\"; expected %s", e->name,
			    argv[2], list);
		}
		help_command(s, e, sub);
		return 0;
	}
	if (e != NULL) {
		help_command(s, NULL, e);
		/* help results: the command, then every kind of run with its schema. */
		if (strcmp(e->name, "results") == 0)
			result_schema_list(s);
		return 0;
	}
	id = param_find(argv[1]);
	if (id >= 0) {
		help_param(s, id);
		return 0;
	}
	if (param_group_exists(argv[1])) {
		sess_out(s, "parameters of group %s:\n", argv[1]);
		for (id = 0; id < P__COUNT; id++)
			if (strcmp(param_table[id].group, argv[1]) == 0)
				sess_out(s, "  %-18s %s\n", param_table[id].name,
				    param_table[id].help);
		return 0;
	}
	/* Fall back to a search of the summaries (SQLite's .help does this). */
	for (i = 0; i < cmd_table_len; i++) {
		const struct cmd_entry *c = cmd_table[i];
		size_t k;

		if (strstr(c->summary, argv[1]) != NULL) {
			if (!any)
				sess_out(s, "commands about \"%s\":\n", argv[1]);
			sess_out(s, "  %-10s %s\n", c->name, c->summary);
			any = 1;
		}
		for (k = 0; c->sub != NULL && c->sub[k].name != NULL; k++)
			if (strstr(c->sub[k].summary, argv[1]) != NULL) {
				char name[64];

				if (!any)
					sess_out(s, "commands about \"%s\":\n", argv[1]);
				snprintf(name, sizeof name, "%s %s", c->name, c->sub[k].name);
				sess_out(s, "  %-14s %s\n", name, c->sub[k].summary);
				any = 1;
			}
	}
	for (id = 0; id < P__COUNT; id++)
		if (strstr(param_table[id].help, argv[1]) != NULL) {
			if (!any)
				sess_out(s, "parameters about \"%s\":\n", argv[1]);
			sess_out(s, "  %-18s %s\n", param_table[id].name, param_table[id].help);
			any = 1;
		}
	if (!any)
		return sess_error(s, "no command, parameter or group \"%s\", and no help mentions it",
		    argv[1]);
	return 0;
}

const struct cmd_entry cmd_help_entry = {
	.name = "help",
	.usage = "[COMMAND [SUB-COMMAND]|PARAMETER|GROUP|syntax|units|files|live|params|WORD]",
	.summary = "list commands, or explain one command, parameter or group",
	.help = "help results KIND lists the results a KIND run sets, with units, from the\n"
	    "schema its producer declares (the man page's RESULTS section lists them all);\n"
	    "help results lists every kind of run after the results command's help.\n",
	.minargs = 0, .maxargs = 2,
	.complete = { "@topic", "@sub" },
	.flags = CMD_NORECORD,
	.exec = cmd_help_exec,
};
