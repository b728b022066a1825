/* The script runner: line splitting, continuation, error locations, recording. */
#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"
#include "lex.h"
#include "script.h"

static int error_reported;

void
script_reset_error(void)
{
	error_reported = 0;
}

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

/*
 * Reads one line of at most SCRIPT_MAX_LINE bytes into *buf (like getline). Returns
 * its length, -1 at end of input, -2 for a line too long (the rest of it is not
 * read: /dev/zero has no end), -3 when memory runs out or reading fails.
 */
static ssize_t
read_script_line(FILE *f, char **buf, size_t *cap)
{
	size_t n = 0;
	int c;

	errno = 0;
	while ((c = getc_unlocked(f)) != EOF) {
		if (n + 2 > *cap) {
			size_t nc = *cap < 256 ? 256 : *cap * 2;
			char *nb = realloc(*buf, nc);

			if (nb == NULL)
				return -3;
			*buf = nb;
			*cap = nc;
		}
		(*buf)[n++] = (char)c;
		if (c == '\n')
			break;
		if (n > SCRIPT_MAX_LINE)
			return -2;
	}
	if (c == EOF && ferror(f))
		return -3;
	if (n == 0)
		return -1;
	(*buf)[n] = '\0';
	return (ssize_t)n;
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
	while (!s->quit && (n = read_script_line(f, &buf, &cap)) != -1) {
		lineno++;
		if (n < 0) {
			if (logical.n == 0)
				s->line = lineno;
			if (n == -2)
				sess_error(s, "line longer than %d bytes (the limit for a command "
				    "line); is this a command script?", SCRIPT_MAX_LINE);
			else
				sess_error(s, "cannot read the script: %s",
				    strerror(errno ? errno : ENOMEM));
			script_report_error(s);
			rc = -1;
			break;
		}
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
	/*
	 * A directory or a device is never a script (source DIR used to succeed
	 * silently, /dev/zero to read forever), nor a FIFO, which would block
	 * (main reads a FIFO given on its command line, evbench <(...), as a stream).
	 */
	{
		struct stat st;

		if (stat(path, &st) == 0 && (S_ISDIR(st.st_mode) || S_ISCHR(st.st_mode) ||
		    S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode) || S_ISFIFO(st.st_mode))) {
			struct ev_err err;

			ev_check_regular(path, &err);
			return sess_error(s, "%s", err.msg);
		}
	}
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
