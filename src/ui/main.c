/* evbench: the command-line front end (options, startup file, scripts, REPL). */
#include <errno.h>
#include <getopt.h>
#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cancel.h"
#include "cmd.h"
#include "config.h"
#include "dash.h"
#include "doc.h"
#include "err.h"
#include "frontend.h"
#include "plot.h"
#include "repl.h"
#include "result-schemas.h"
#include "script.h"
#include "statusline.h"

/* What the command layer may ask of this front end: gnuplot plots and the ncurses view. */
static const struct ev_frontend terminal_frontend = {
	.plot = plot_render,
	.plot_text = plot_render_text,
	.live_ready = dash_check_terminal,
	.live = dash_run,
	.progress = statusline_progress,
};

/*
 * "evbench: MESSAGE" on stderr with control bytes escaped: file names and options
 * come from the command line or the environment and may hold ESC or BEL.
 */
static void __attribute__((format(printf, 1, 2)))
complain(const char *fmt, ...)
{
	va_list ap;
	char *p, *e;

	va_start(ap, fmt);
	if (vasprintf(&p, fmt, ap) < 0)
		p = NULL;
	va_end(ap);
	if (p == NULL)
		return;
	e = ev_escape_ctrl(p, 0);
	fprintf(stderr, "evbench: %s\n", e ? e : p);
	free(e);
	free(p);
}

/* What getopt_long would have said (opterr is off: it prints arguments raw). */
static void
option_error(int c, char **argv, const struct option *longopts)
{
	const char *arg = argv[optind - 1];
	int islong = strncmp(arg, "--", 2) == 0;
	int nl = (int)strcspn(arg, "="), k, nmatch = 0;

	for (k = 0; islong && longopts[k].name; k++)
		nmatch += strncmp(longopts[k].name, arg + 2, (size_t)nl - 2) == 0;

	if (c == ':' && !islong)
		complain("option requires an argument -- '%c'", optopt);
	else if (c == ':')
		complain("option '%s' requires an argument", arg);
	else if (islong && optopt == 0 && nmatch > 1)
		complain("option '%.*s' is ambiguous", nl, arg);
	else if (islong && optopt != 0)
		complain("option '%.*s' doesn't allow an argument", nl, arg);
	else if (islong)
		complain("unrecognized option '%s'", arg);
	else
		complain("invalid option -- '%c'", optopt);
}

static void
usage(FILE *f)
{
	fputs("usage: evbench [-inq] [-e COMMANDS]... [FILE]...\n"
	    "  FILE...                  run command scripts, then exit (- reads standard input)\n"
	    "  -e, --eval=COMMANDS      run commands (';' separated), then exit; repeatable,\n"
	    "                           run in order with the FILEs\n"
	    "  -i, --interactive        stay interactive after -e and FILEs\n"
	    "  -q, --quiet              no banner, notes, warnings or progress line, and\n"
	    "                           no echo of a run's results (results prints them);\n"
	    "                           tables still print\n"
	    "  -n, --no-init            do not run the startup file (~/.config/evbench/init.evb)\n"
	    "  -h, --help               this help;  --version  version and licence\n"
	    "  --list-commands, --list-params, --dump-man=commands|params|columns|results\n"
	    "  --complete=TEXT          what Tab offers after TEXT (used by bash completion)\n"
	    "Short options combine (-qe 'show mass'). Without FILE or -e: an interactive\n"
	    "prompt on a terminal, else commands are read from standard input.\n"
	    "Type help at the prompt.\n", f);
}

static void
version(void)
{
	printf("%s\n"
	    "Copyright (C) 2026 the evbench authors.\n"
	    "License GPL-3.0-or-later: GNU GPL version 3 or later <https://gnu.org/licenses/gpl.html>.\n"
	    "This is free software: you are free to change and redistribute it.\n"
	    "There is NO WARRANTY, to the extent permitted by law.\n", PACKAGE_STRING);
}

/* --complete TEXT: the candidates Tab would offer after TEXT, one a line. */
static int
print_completions(const char *text)
{
	struct session cs;
	char **c;
	int usefiles, k;

	sess_init(&cs);
	c = repl_candidates(&cs, text, (int)strlen(text), &usefiles);
	for (k = 0; c && c[k]; k++) {
		printf("%s\n", c[k]);
		free(c[k]);
	}
	free(c);
	if (usefiles)
		printf("(files)\n");
	sess_free(&cs);
	return 0;
}

static int
dump_man(const char *what)
{
	if (strcmp(what, "commands") == 0)
		doc_man_commands(stdout);
	else if (strcmp(what, "params") == 0)
		doc_man_params(stdout);
	else if (strcmp(what, "columns") == 0)
		doc_man_columns(stdout);
	else if (strcmp(what, "results") == 0)
		result_schema_man(stdout);
	else {
		complain("--dump-man takes commands, params, columns or results");
		return 2;
	}
	return 0;
}

/* What the command line asks for: -e texts and FILEs, in their order, and flags. */
struct options {
	const char **ecmds;	/* ecmds[i] is an -e text, or NULL when files[i] is a FILE */
	char **files;
	int n;
	int interactive, noinit, quiet;
};

enum { OPT_VERSION = 256, OPT_LIST_COMMANDS, OPT_LIST_PARAMS, OPT_DUMP_MAN, OPT_COMPLETE };

/*
 * Parses the command line with getopt_long. Options that only print (--help,
 * --version, --list-*, --dump-man, --complete) are done here: returns their exit
 * status, 2 for a bad option, or -1 to go on and run o.
 */
static int
parse_options(int argc, char **argv, struct options *o)
{
	static const struct option longopts[] = {
		{ "eval", required_argument, NULL, 'e' },
		{ "interactive", no_argument, NULL, 'i' },
		{ "quiet", no_argument, NULL, 'q' },
		{ "no-init", no_argument, NULL, 'n' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, OPT_VERSION },
		{ "list-commands", no_argument, NULL, OPT_LIST_COMMANDS },
		{ "list-params", no_argument, NULL, OPT_LIST_PARAMS },
		{ "dump-man", required_argument, NULL, OPT_DUMP_MAN },
		{ "complete", required_argument, NULL, OPT_COMPLETE },
		{ NULL, 0, NULL, 0 },
	};
	int c;

	opterr = 0;
	/*
	 * A leading '-': FILEs come back as option 1, in order with the -e texts; then
	 * ':', a missing argument is told apart from an unknown option.
	 */
	while ((c = getopt_long(argc, argv, "-:e:iqnh", longopts, NULL)) != -1) {
		switch (c) {
		case 1:
		case 'e':
			o->ecmds[o->n] = c == 'e' ? optarg : NULL;
			o->files[o->n++] = c == 'e' ? NULL : optarg;
			break;
		case 'i': o->interactive = 1; break;
		case 'q': o->quiet = 1; break;
		case 'n': o->noinit = 1; break;
		case 'h': usage(stdout); return 0;
		case OPT_VERSION: version(); return 0;
		case OPT_LIST_COMMANDS: doc_list_commands(stdout); return 0;
		case OPT_LIST_PARAMS: doc_list_params(stdout); return 0;
		case OPT_DUMP_MAN: return dump_man(optarg);
		case OPT_COMPLETE: return print_completions(optarg);
		default:
			option_error(c, argv, longopts);
			usage(stderr);
			return 2;
		}
	}
	while (optind < argc) {	/* after "--": FILEs only */
		o->ecmds[o->n] = NULL;
		o->files[o->n++] = argv[optind++];
	}
	return -1;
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
	const char *ecmds[argc + 1];
	char *files[argc + 1];
	struct options o = { ecmds, files, 0, 0, 0, 0 };
	int i, rc = 0, eline = 1;

	setlocale(LC_ALL, "");
	setlocale(LC_NUMERIC, "C");	/* every number we print and parse uses '.' */
	if ((rc = parse_options(argc, argv, &o)) >= 0)
		return rc;
	rc = 0;
	sess_init(&s);
	s.fe = &terminal_frontend;
	s.quiet = o.quiet;
	repl_signals();

	if (!o.noinit) {
		char *init = startup_path();

		/*
		 * A bad line in the startup file is reported (FILE:LINE:) and the rest of
		 * the file skipped, but the workbench still starts: otherwise one typo
		 * makes evbench unusable until the user finds -n.
		 */
		if (init != NULL && access(init, F_OK) == 0 && script_run_file(&s, init) != 0) {
			script_report_error(&s);	/* unless the script already did */
			complain("%s: the rest of the startup file was skipped (evbench -n starts "
			    "without it)", init);
			s.quit = 0;
		}
		script_reset_error();
		free(init);
	}
	for (i = 0; rc == 0 && i < o.n && !s.quit && !sess_interrupted(&s); i++) {
		if (files[i] == NULL) {
			if (run_e(&s, ecmds[i], &eline) != 0)
				rc = 1;
		} else if (strcmp(files[i], "-") == 0)
			rc = script_run_stream(&s, stdin, "stdin", 1) != 0;
		else if (access(files[i], R_OK) != 0) {
			complain("%s: %s", files[i], strerror(errno));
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
	if (rc == 0 && !s.quit && !repl_sigterm && (o.interactive || o.n == 0)) {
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
		complain("standard output: %s; results lost", strerror(sess_stdout_check()));
		rc = 1;
	}
	if (rc == 0)
		rc = s.exit_code;
	sess_free(&s);
	fflush(stdout);
	return rc;
}
