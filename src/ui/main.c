/* evbench: the command-line front end (options, startup file, scripts, REPL). */
#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cancel.h"
#include "cmd.h"
#include "config.h"
#include "doc.h"
#include "repl.h"
#include "script.h"

static void
usage(FILE *f)
{
	fputs("usage: evbench [-iqn] [-e COMMANDS]... [FILE]...\n"
	    "  FILE...        run command scripts, then exit (with -i, stay interactive)\n"
	    "  -e COMMANDS    run commands (';' separated), then exit\n"
	    "  -i             stay interactive after -e and scripts\n"
	    "  -q             quiet: no banner or informational messages\n"
	    "  -n             do not run the startup file (~/.config/evbench/init.evb)\n"
	    "  --help, --version\n"
	    "  --list-commands, --list-params, --dump-man commands|params\n"
	    "Without FILE or -e: an interactive prompt on a terminal, else commands are\n"
	    "read from standard input. Type help at the prompt.\n", f);
}

static char *
startup_path(void)
{
	const char *x = getenv("XDG_CONFIG_HOME"), *home = getenv("HOME");

	if (x != NULL && *x != '\0')
		return xasprintf("%s/evbench/init.evb", x);
	if (home != NULL && *home != '\0')
		return xasprintf("%s/.config/evbench/init.evb", home);
	return NULL;
}

/* A pipe given as a script (evbench <(...)): read as a stream. */
static int
is_fifo(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && S_ISFIFO(st.st_mode);
}

/* Runs -e text: each -e is numbered on from the last ("-e:3" is its third line). */
static int
run_e(struct session *s, const char *text, int *lineno)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	int rc, lines = 1;
	const char *p;

	if (f == NULL)
		return -1;
	rc = script_run_stream(s, f, "-e", *lineno);
	fclose(f);
	for (p = text; *p; p++)
		if (*p == '\n')
			lines++;
	*lineno += lines;
	return rc;
}

int
main(int argc, char **argv)
{
	struct session s;
	/* -e texts and files run in command-line order; ecmds[i] NULL means files[i]. */
	const char *ecmds[argc + 1];
	int necmds = 0, interactive = 0, noinit = 0, quiet = 0, i, rc = 0, nfiles = 0, eline = 1;
	char *files[argc + 1];

	setlocale(LC_ALL, "");
	setlocale(LC_NUMERIC, "C");	/* every number we print and parse uses '.' */
	for (i = 1; i < argc; i++) {
		const char *a = argv[i];

		if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
			usage(stdout);
			return 0;
		} else if (strcmp(a, "--version") == 0) {
			printf("%s\n", PACKAGE_STRING);
			return 0;
		} else if (strcmp(a, "--list-commands") == 0) {
			doc_list_commands(stdout);
			return 0;
		} else if (strcmp(a, "--list-params") == 0) {
			doc_list_params(stdout);
			return 0;
		} else if (strcmp(a, "--complete") == 0 && i + 1 < argc) {
			/* What Tab would offer after this text (for tests and shell tools). */
			struct session cs;
			char **c;
			int usefiles, k;

			sess_init(&cs);
			c = repl_candidates(&cs, argv[i + 1], (int)strlen(argv[i + 1]), &usefiles);
			for (k = 0; c && c[k]; k++) {
				printf("%s\n", c[k]);
				free(c[k]);
			}
			free(c);
			if (usefiles)
				printf("(files)\n");
			sess_free(&cs);
			return 0;
		} else if (strcmp(a, "--dump-man") == 0 && i + 1 < argc) {
			if (strcmp(argv[i + 1], "commands") == 0)
				doc_man_commands(stdout);
			else if (strcmp(argv[i + 1], "params") == 0)
				doc_man_params(stdout);
			else {
				fprintf(stderr, "evbench: --dump-man takes commands or params\n");
				return 2;
			}
			return 0;
		} else if (strcmp(a, "-e") == 0) {
			if (i + 1 >= argc) {
				fprintf(stderr, "evbench: -e needs commands\n");
				return 2;
			}
			ecmds[nfiles] = argv[++i];
			files[nfiles++] = NULL;
			necmds++;
		} else if (a[0] == '-' && a[1] != '\0' && a[1] != '-') {
			const char *p;

			for (p = a + 1; *p; p++) {
				if (*p == 'i')
					interactive = 1;
				else if (*p == 'q')
					quiet = 1;
				else if (*p == 'n')
					noinit = 1;
				else {
					fprintf(stderr, "evbench: unknown option -%c\n", *p);
					usage(stderr);
					return 2;
				}
			}
		} else if (strcmp(a, "--") == 0) {
			for (i++; i < argc; i++)
				files[nfiles++] = argv[i];
		} else if (a[0] == '-' && a[1] == '-') {
			fprintf(stderr, "evbench: unknown option %s\n", a);
			usage(stderr);
			return 2;
		} else
			files[nfiles++] = argv[i];
	}
	sess_init(&s);
	s.quiet = quiet;
	repl_signals();
	s.interrupted = &repl_sigint;
	ev_cancel_watch(&repl_sigint);	/* long core loops stop on Ctrl-C too */

	if (!noinit) {
		char *init = startup_path();

		/*
		 * A bad line in the startup file is reported (FILE:LINE:) and the rest of
		 * the file skipped, but the workbench still starts: otherwise one typo
		 * makes evbench unusable until the user finds -n.
		 */
		if (init != NULL && access(init, F_OK) == 0 && script_run_file(&s, init) != 0) {
			script_report_error(&s);	/* unless the script already did */
			fprintf(stderr, "evbench: %s: the rest of the startup file was skipped "
			    "(evbench -n starts without it)\n", init);
			s.quit = 0;
		}
		script_reset_error();
		free(init);
	}
	for (i = 0; rc == 0 && i < nfiles && !s.quit && !sess_interrupted(&s); i++) {
		if (files[i] == NULL) {
			if (run_e(&s, ecmds[i], &eline) != 0)
				rc = 1;
		} else if (strcmp(files[i], "-") == 0)
			rc = script_run_stream(&s, stdin, "stdin", 1) != 0;
		else if (access(files[i], R_OK) != 0) {
			fprintf(stderr, "evbench: %s: %s\n", files[i], strerror(errno));
			rc = 1;
		} else if (is_fifo(files[i])) {
			FILE *f = fopen(files[i], "r");

			if (f == NULL || script_run_stream(&s, f, files[i], 1) != 0)
				rc = 1;
			if (f != NULL)
				fclose(f);
		} else if (script_reset_error(), script_run_file(&s, files[i]) != 0) {
			script_report_error(&s);	/* unless the script already did */
			rc = 1;
		}
	}
	if (rc == 0 && !s.quit && !repl_sigterm && (interactive || nfiles == 0)) {
		if (isatty(STDIN_FILENO)) {
			rc = repl_run(&s);
		} else {
			rc = script_run_stream(&s, stdin, "stdin", 1) != 0;
		}
	}
	/* Ctrl-C ends a script run with 130 (128 + SIGINT), whatever it stopped. */
	if (sess_interrupted(&s))
		rc = 130;
	if (repl_sigterm)
		rc = 128 + repl_sigterm;
	if (sess_stdout_check() != 0) {
		fprintf(stderr, "evbench: standard output: %s; results lost\n",
		    strerror(sess_stdout_check()));
		rc = 1;
	}
	if (rc == 0)
		rc = s.exit_code;
	sess_free(&s);
	fflush(stdout);
	return rc;
}
