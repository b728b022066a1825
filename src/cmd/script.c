/* The script runner: line splitting, continuation, error locations, recording. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>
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
	if (s->file != NULL && !(s->interactive && s->depth == 0)) {
		/* The script's name is a file name: its control bytes escaped (errbuf's are). */
		char *file = ev_escape_ctrl(s->file, 0);

		fprintf(stderr, "%s:%d: %s\n", file ? file : s->file, s->line, s->errbuf);
		free(file);
	} else
		fprintf(stderr, "error: %s\n", s->errbuf);
}

/* ---- recording ---- */

/* The record file, open for appending: each command costs one write(). */
static int record_fd = -1;
/* The script depth of the record command: deeper commands are noted, not replayed. */
static int record_depth;

/* The scripts being run, innermost last (to refuse recording into one of them). */
#define SCRIPT_STACK 64
static struct { dev_t dev; ino_t ino; } running[SCRIPT_STACK];
static int nrunning;

static int
is_running(const struct stat *st)
{
	int i;

	for (i = 0; i < nrunning && i < SCRIPT_STACK; i++)
		if (running[i].dev == st->st_dev && running[i].ino == st->st_ino)
			return 1;
	return 0;
}

int
script_record_start(struct session *s, const char *path)
{
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	struct stat st;
	int fd;

	if (stat(path, &st) == 0 && is_running(&st))
		return sess_error(s, "%s is a script being run; recording into it would "
		    "rewrite it under its reader", path);
	sb_printf(&b, "# evbench session recorded by `record`; replay with: evbench %s\n",
	    path);
	/* Created atomically with its first line, then appended to (never followed). */
	if (ev_write_atomic(path, b.s, b.n, &err) != 0) {
		sb_free(&b);
		return sess_error(s, "%s", err.msg);
	}
	sb_free(&b);
	fd = open(path, O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
	if (fd < 0)
		return sess_error(s, "%s: %s", path, strerror(errno));
	script_record_stop(s);
	record_fd = fd;
	record_depth = s->depth;
	s->record_path = xstrdup(path);
	return 0;
}

void
script_record_stop(struct session *s)
{
	if (record_fd >= 0)
		close(record_fd);
	record_fd = -1;
	free(s->record_path);
	s->record_path = NULL;
	sb_free(&s->record);
}

static void
record_append(struct session *s, const char *text, size_t n)
{
	while (n > 0) {
		ssize_t w = write(record_fd, text, n);

		if (w < 0 && errno == EINTR)
			continue;
		if (w < 0) {
			int e = errno;
			char *path = ev_escape_ctrl(s->record_path, 0);

			fprintf(stderr, "record: %s: %s; recording stopped\n", path ? path :
			    s->record_path, strerror(e));
			free(path);
			script_record_stop(s);
			return;
		}
		text += w;
		n -= (size_t)w;
	}
}

/*
 * Appends a successful command to the record file: a top-level one to be replayed,
 * one run by a sourced script as a comment naming FILE:LINE (replaying the source
 * line runs it again).
 */
static void
record_command(struct session *s, const struct lex_cmd *c)
{
	const struct cmd_entry *e;
	struct ev_strbuf b = { 0 };
	char msg[256];

	if (s->record_path == NULL || record_fd < 0)
		return;
	e = cmd_find(c->argv[0], 1, msg, sizeof msg);
	if (e == NULL || (e->flags & CMD_NORECORD))
		return;
	/* Record the full command name, so a prefix typed at the prompt replays. */
	if (s->depth < record_depth)
		record_depth = s->depth;	/* the script that started it has ended */
	if (s->depth > record_depth)
		sb_printf(&b, "#   %s:%d: ", s->file ? s->file : "?", s->line);
	sb_printf(&b, "%s%s\n", e->name, c->text + strlen(c->argv[0]));
	record_append(s, b.s, b.n);
	sb_free(&b);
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
	struct stat sst;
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
	{
		struct stat st;

		if (record_fd >= 0 && fstat(record_fd, &st) == 0 && fstat(fileno(f), &sst) == 0 &&
		    st.st_dev == sst.st_dev && st.st_ino == sst.st_ino) {
			fclose(f);
			return sess_error(s, "%s is being recorded into (record stop first)", path);
		}
	}
	if (fstat(fileno(f), &sst) == 0 && nrunning < SCRIPT_STACK) {
		running[nrunning].dev = sst.st_dev;
		running[nrunning].ino = sst.st_ino;
	}
	nrunning++;
	s->depth++;
	s->interactive = 0;
	rc = script_run_stream(s, f, path, 1);
	nrunning--;
	s->interactive = was_interactive;
	s->depth--;
	fclose(f);
	return rc;
}
