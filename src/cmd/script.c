/* The script runner: line splitting, continuation, error locations, recording. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"
#include "lex.h"
#include "script.h"

static int error_reported;

void
script_report_error(struct session *s)
{
	if (error_reported)
		return;
	error_reported = 1;
	fflush(stdout);
	if (s->file != NULL && !(s->interactive && s->depth == 0))
		fprintf(stderr, "%s:%d: %s\n", s->file, s->line, s->errbuf);
	else
		fprintf(stderr, "error: %s\n", s->errbuf);
}

/* Appends a successful top-level command to the record file (rewritten atomically). */
static void
record_command(struct session *s, const struct lex_cmd *c)
{
	const struct cmd_entry *e;
	struct ev_err err;
	char msg[256];

	if (s->record_path == NULL || s->depth > 0)
		return;
	e = cmd_find(c->argv[0], 1, msg, sizeof msg);
	if (e == NULL || (e->flags & CMD_NORECORD))
		return;
	/* Record the full command name, so a prefix typed at the prompt replays. */
	sb_printf(&s->record, "%s", e->name);
	{
		const char *rest = c->text + strlen(c->argv[0]);

		sb_printf(&s->record, "%s\n", rest);
	}
	if (ev_write_atomic(s->record_path, s->record.s, s->record.n, &err) != 0)
		fprintf(stderr, "record: %s\n", err.msg);
}

int
script_run_line(struct session *s, const char *line)
{
	struct lex_line l;
	struct ev_err err;
	int i, rc = 0;

	if (s->depth == 0)
		error_reported = 0;
	if (lex_split(line, &l, &err) != 0) {
		snprintf(s->errbuf, sizeof s->errbuf, "%s", err.msg);
		script_report_error(s);
		return -1;
	}
	for (i = 0; i < l.ncmds && !s->quit; i++) {
		if (cmd_exec(s, l.cmds[i].argc, l.cmds[i].argv, l.cmds[i].text) != 0 ||
		    sess_stdout_check() != 0) {
			rc = -1;
			if (sess_stdout_check() != 0)
				break;	/* main reports it: no use going on */
			script_report_error(s);
			rc = -1;
			break;
		}
		record_command(s, &l.cmds[i]);
	}
	lex_free(&l);
	return rc;
}

int
script_run_stream(struct session *s, FILE *f, const char *name, int first_line)
{
	const char *ofile = s->file;
	int oline = s->line, lineno = first_line - 1, rc = 0;
	struct ev_strbuf logical = { 0 };
	char *buf = NULL;
	size_t cap = 0;
	ssize_t n;

	s->file = name;
	while (!s->quit && (n = getline(&buf, &cap, f)) >= 0) {
		lineno++;
		if (logical.n == 0)
			s->line = lineno;
		if (memchr(buf, '\0', (size_t)n) != NULL) {
			sess_error(s, "binary data (NUL byte) in a command script");
			script_report_error(s);
			rc = -1;
			break;
		}
		if (lex_continues(buf)) {
			char *bs = strrchr(buf, '\\');

			*bs = ' ';
			bs[1] = '\0';
			sb_append(&logical, buf, strlen(buf));
			continue;
		}
		sb_append(&logical, buf, strlen(buf));
		rc = script_run_line(s, logical.s);
		logical.n = 0;
		if (rc != 0 && !(s->interactive && s->depth == 0))
			break;
		rc = 0;
		if (sess_interrupted(s))
			break;
	}
	if (rc == 0 && logical.n > 0 && !s->quit)
		rc = script_run_line(s, logical.s);
	free(buf);
	sb_free(&logical);
	s->file = ofile;
	s->line = oline;
	return rc;
}

int
script_run_file(struct session *s, const char *path)
{
	FILE *f;
	int rc, was_interactive = s->interactive;

	if (s->depth >= SESS_MAX_DEPTH)
		return sess_error(s, "%s: scripts nested more than %d deep", path,
		    SESS_MAX_DEPTH);
	f = fopen(path, "r");
	if (f == NULL)
		return sess_error(s, "%s: %s", path, strerror(errno));
	s->depth++;
	s->interactive = 0;
	rc = script_run_stream(s, f, path, 1);
	s->interactive = was_interactive;
	s->depth--;
	fclose(f);
	return rc;
}
