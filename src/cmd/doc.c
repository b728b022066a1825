/* Documentation generated from the command and parameter registries. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "doc.h"

const char doc_syntax_text[] =
    "One command per line; ';' separates commands; '#' starts a comment;\n"
    "\"double quotes\" group words (\\\" and \\\\ inside); a trailing '\\' continues\n"
    "the line. Values carry optional units: set mass 311 kg, set speed 150 km/h,\n"
    "size 27:00 (mm:ss), set sprocket 53/16. Options are KEY=VALUE; 'as NAME' keeps\n"
    "a run under a name. In a script the first error stops it with FILE:LINE.\n";

/* Escapes text for mdoc: a leading '.' or ''' and backslashes. */
static void
man_text(FILE *f, const char *t)
{
	const char *p;

	for (p = t; *p; p++) {
		if (*p == '\\')
			fputs("\\e", f);
		else if (*p == '.' && p[1] == ' ' && p[2] >= 'A' && p[2] <= 'Z') {
			/* mdoc wants each sentence on its own line. */
			fputs(".\n", f);
			p++;
		}
		else if (*p == '\n') {
			fputc('\n', f);
			if (p[1] == '.' || p[1] == '\'')
				fputs("\\&", f);
		} else
			fputc(*p, f);
	}
}

/* Writes literal text for mdoc: only backslashes and leading dots need escaping. */
static void
man_literal(FILE *f, const char *t, size_t n)
{
	size_t i;

	if (n > 0 && (t[0] == '.' || t[0] == '\''))
		fputs("\\&", f);
	for (i = 0; i < n; i++) {
		if (t[i] == '\\')
			fputs("\\e", f);
		else
			fputc(t[i], f);
	}
	fputc('\n', f);
}

/*
 * A help text: its paragraphs flow (lines joined by spaces); a line indented by two
 * spaces or more is literal, kept as typed in a display block, so tables stay tables.
 */
static void
man_help(FILE *f, const char *help)
{
	const char *p = help;
	struct ev_strbuf para = { 0 };

	while (*p) {
		size_t n = strcspn(p, "\n");

		if (n >= 2 && p[0] == ' ' && p[1] == ' ') {
			if (para.n > 0) {
				man_text(f, para.s);
				fputs("\n", f);
				para.n = 0;
			}
			fputs(".Bd -literal -offset indent\n", f);
			while (n >= 2 && p[0] == ' ' && p[1] == ' ') {
				man_literal(f, p + 2, n - 2);
				p += n;
				if (*p == '\n')
					p++;
				n = strcspn(p, "\n");
			}
			fputs(".Ed\n", f);
			continue;
		}
		if (para.n > 0)
			sb_append(&para, " ", 1);
		sb_append(&para, p, n);
		p += n;
		if (*p == '\n')
			p++;
	}
	if (para.n > 0) {
		man_text(f, para.s);
		fputs("\n", f);
	}
	sb_free(&para);
}

static void
man_entry(FILE *f, const struct cmd_entry *parent, const struct cmd_entry *e)
{
	char args[512];

	cmd_args_synopsis(e, args, sizeof args);
	fprintf(f, ".It Ic %s%s%s", parent ? parent->name : "", parent ? " " : "", e->name);
	if (args[0]) {
		fputs(" Ar \"", f);
		man_text(f, args);
		fputs("\"", f);
	}
	fputs("\n", f);
	man_text(f, e->summary);
	fputs(".\n", f);
	if (e->help != NULL)
		man_help(f, e->help);
}

void
doc_man_commands(FILE *f)
{
	size_t i, k;

	fputs(".Bl -tag -width Ds\n", f);
	for (i = 0; i < cmd_table_len; i++) {
		const struct cmd_entry *e = cmd_table[i];

		man_entry(f, NULL, e);
		for (k = 0; e->sub != NULL && e->sub[k].name != NULL; k++)
			man_entry(f, e, &e->sub[k]);
	}
	fputs(".El\n", f);
}

void
doc_man_params(FILE *f)
{
	int i;

	fputs(".Bl -tag -width Ds\n", f);
	for (i = 0; i < P__COUNT; i++) {
		const struct param_def *d = &param_table[i];
		struct ev_params p;
		char def[1024], range[96];

		fprintf(f, ".It Cm %s", d->name);
		if (d->unit[0] && d->type != PT_CURVE)
			fprintf(f, " Pq %s", d->unit);
		fputs("\n", f);
		man_text(f, d->help);
		fprintf(f, " (group %s", d->group);
		memset(&p, 0, sizeof p);
		params_reset(&p, i);
		params_format(&p, i, def, sizeof def);
		free(p.s[i]);
		if (d->type == PT_REAL || d->type == PT_INT) {
			params_range(i, range, sizeof range);
			fprintf(f, "; range %s", range);
		} else if (d->type == PT_CHOICE)
			fprintf(f, "; one of %s", d->sdef);
		fputs("; default ", f);
		man_text(f, def);
		fputs(").\n", f);
	}
	fputs(".El\n", f);
}

void
doc_list_commands(FILE *f)
{
	size_t i, k;
	char args[512];

	for (i = 0; i < cmd_table_len; i++) {
		const struct cmd_entry *e = cmd_table[i];

		cmd_args_synopsis(e, args, sizeof args);
		fprintf(f, "%s\t%s\t%s\n", e->name, args, e->summary);
		for (k = 0; e->sub != NULL && e->sub[k].name != NULL; k++) {
			cmd_args_synopsis(&e->sub[k], args, sizeof args);
			fprintf(f, "%s %s\t%s\t%s\n", e->name, e->sub[k].name, args,
			    e->sub[k].summary);
		}
	}
}

void
doc_list_params(FILE *f)
{
	int i;

	for (i = 0; i < P__COUNT; i++)
		fprintf(f, "%s\t%s\t%s\t%s\n", param_table[i].name, param_table[i].group,
		    param_table[i].unit, param_table[i].help);
}
