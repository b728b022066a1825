/* Documentation generated from the command and parameter registries. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "columns.h"
#include "doc.h"

const char doc_syntax_text[] =
    "One command per line; ';' separates commands; '#' starts a comment;\n"
    "\"double quotes\" group words (\\\" and \\\\ inside); a trailing '\\' continues\n"
    "the line. Values carry optional units (help units lists them); every line\n"
    "below runs as it stands:\n"
    "  set mass 311 kg\n"
    "  run constspeed 150 km/h\n"
    "  size 27:00\n"
    "  set sprocket 53/16\n"
    "  dte run temp=5degC seed=7 as cold\n"
    "  results cold\n"
    "Options are KEY=VALUE (a unit may follow as its own word: temp=5 degC); 'as\n"
    "NAME' keeps a run under a name (results A B compares kept runs). A file\n"
    "argument may be a pattern (markov build logs/*.csv): it expands to the files\n"
    "it matches, in name order, and one that matches nothing is an error. In a\n"
    "script the first error stops it with FILE:LINE.\n";

const char doc_live_text[] =
    "Live views replay a run full screen in the terminal (they need one: not in a\n"
    "script or a pipe). dte live [temp=T] [seed=N] [speed=X] replays a discharge:\n"
    "the true DTE and the estimators as a strip chart, speed, SOC and the\n"
    "regression's interval. run fullthrottle live, run constspeed V live and the\n"
    "other design runs with the live flag replay a Part I run (speed, power, energy).\n"
    "Keys:\n"
    "  space   pause / resume\n"
    "  n  ->   one step\n"
    "  N       one kilometre\n"
    "  + -     time scale (1x ... 1000x)\n"
    "  a       cycle the estimators shown (dte live)\n"
    "  p       plot the run the view shows\n"
    "  ? h     the key help\n"
    "  q       back to the prompt (the run is kept)\n"
    "The run stays the last run afterwards: plot, export and results work on it.\n";

const char doc_files_text[] =
    "Tables (run cycle, course load, markov build, import) are CSV files with a\n"
    "header row. Each header names a column and its unit, read by one rule: NAME_UNIT\n"
    "(speed_kmh, time_s), NAME (UNIT) or NAME [UNIT] (v (km/h), Velocity [km/h]);\n"
    "names ignore case and blanks, units are the symbols of help units (case-\n"
    "sensitive: m is milli, M mega). A physical column whose unit cannot be read\n"
    "is refused, naming the column and the spellings accepted, unless the command\n"
    "gives it: run cycle log.csv speed=km/h. Columns a command does not use, and\n"
    "names it does not know, are listed in a note. Dialects: ',' ';' or tab\n"
    "(detected from the header; decimal commas with ';' and tab), \"quoted\"\n"
    "fields (RFC 4180), a UTF-8 byte-order mark, CRLF, title lines before the\n"
    "header, '#' comment lines; time as seconds, ISO 8601 timestamps\n"
    "(2024-03-01T08:00:00Z) or Unix seconds, both read as seconds from the first\n"
    "row. An empty cell is refused (row and column named) in a column the command\n"
    "needs, and interpolated (stated in a note) in an optional one. Columns:\n";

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

/* The options template of a row, as a compact list: temp=T  what it is. */
static void
man_options(FILE *f, const struct cmd_entry *e)
{
	int k;

	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++) {
		const struct cmd_opt *o = &e->opts[k];

		if (k == 0)
			fputs(".Bl -tag -width Ds -compact\n", f);
		if (o->type == OPT_FLAG)
			fprintf(f, ".It Cm %s\n", o->key);
		else
			fprintf(f, ".It Cm %s Ns = Ns Ar %s\n", o->key, o->meta ? o->meta : "VALUE");
		if (o->type == OPT_NUMBER)
			fprintf(f, "%s from %g to %g\n", o->what ? o->what : "a number", o->lo, o->hi);
		else if (o->what != NULL) {
			man_text(f, o->what);
			fputs("\n", f);
		}
	}
	if (k > 0)
		fputs(".El\n", f);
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
	man_options(f, e);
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
doc_man_columns(FILE *f)
{
	struct ev_strbuf b = { 0 };

	columns_describe(&b, 1);
	fputs(b.s, f);
	sb_free(&b);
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
