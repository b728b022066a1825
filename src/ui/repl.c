/*
 * The interactive prompt: GNU readline through its callback interface (so Ctrl-C
 * clears the line instead of killing the workbench), completion from the command
 * and parameter registries, and persistent history written atomically.
 */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "config.h"
#include "cancel.h"
#include "cmd.h"
#include "fileio.h"
#include "lex.h"
#include "log-session.h"
#include "logfit.h"
#include "repl.h"
#include "script.h"

volatile sig_atomic_t repl_sigterm;
static volatile sig_atomic_t got_winch;

/*
 * SIGTERM (a batch system's time limit) or SIGHUP (the terminal closed): remove
 * every temporary file now, so whatever happens next no half file is left; stop
 * the running command as Ctrl-C would, then leave (saving history) with 128+sig.
 */
static void
on_term(int sig)
{
	ev_atomic_cleanup();
	repl_sigterm = sig;
	ev_cancel();
}

static void
on_sigint(int sig)
{
	(void)sig;
	ev_cancel();
}

static void
on_winch(int sig)
{
	(void)sig;
	got_winch = 1;
}

void
repl_signals(void)
{
	struct sigaction sa;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_sigint;	/* no SA_RESTART: select() returns EINTR */
	sigaction(SIGINT, &sa, NULL);
	sa.sa_handler = on_winch;
	sigaction(SIGWINCH, &sa, NULL);
	sa.sa_handler = on_term;
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	/* A dead gnuplot must show up as EPIPE, never kill us. */
	signal(SIGPIPE, SIG_IGN);
	/* Over the file size limit a write fails (EFBIG, reported), not the process. */
	signal(SIGXFSZ, SIG_IGN);
}

/* ---- completion ---- */

static struct session *cur;

struct cands {
	char **v;
	size_t n, cap;
};

static void
add(struct cands *c, const char *word, const char *prefix)
{
	size_t i;

	if (strncmp(word, prefix, strlen(prefix)) != 0)
		return;
	for (i = 0; i < c->n; i++)
		if (strcmp(c->v[i], word) == 0)
			return;
	c->v = xgrow(c->v, &c->cap, c->n + 2, sizeof *c->v);
	c->v[c->n++] = xstrdup(word);
	c->v[c->n] = NULL;
}

/* Adds the basenames (without ext) of the files in DIR ending in ext. */
static void
add_dir(struct cands *c, const char *dir, const char *ext, const char *prefix)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	size_t el = strlen(ext);

	if (d == NULL)
		return;
	while ((e = readdir(d)) != NULL) {
		size_t n = strlen(e->d_name);

		/* NAME.track.csv and the like are companions of NAME, not courses. */
		if (n > el && strcmp(e->d_name + n - el, ext) == 0 &&
		    memchr(e->d_name, '.', n - el) == NULL) {
			char *w = xasprintf("%.*s", (int)(n - el), e->d_name);

			add(c, w, prefix);
			free(w);
		}
	}
	closedir(d);
}

/* The same for SUB of the shipped data folder, and first of the user's one too when
 * USER (presets and cycles are looked up there; courses are not). */
static void
add_data(struct cands *c, const char *sub, const char *ext, const char *prefix, int user)
{
	char *dirs[2];
	int i, n = user ? sess_data_dirs(sub, dirs) : 1;

	if (!user)
		dirs[0] = sess_datapath(sub);
	for (i = 0; i < n; i++) {
		add_dir(c, dirs[i], ext, prefix);
		free(dirs[i]);
	}
}

static void
add_kind(struct cands *c, const char *kind, const char *prefix, const char *prev,
    int *use_files)
{
	size_t i;
	int k;

	if (strcmp(kind, "@file") == 0)
		*use_files = 1;
	else if (strcmp(kind, "@param") == 0 || strcmp(kind, "@topic") == 0) {
		for (k = 0; k < P__COUNT; k++)
			add(c, param_table[k].name, prefix);
		if (strcmp(kind, "@topic") == 0) {
			for (i = 0; i < cmd_table_len; i++)
				add(c, cmd_table[i]->name, prefix);
			add(c, "syntax", prefix);
			add(c, "units", prefix);
			add(c, "files", prefix);
			add(c, "params", prefix);
			add_kind(c, "@group", prefix, prev, use_files);
		}
	} else if (strcmp(kind, "@group") == 0) {
		for (k = 0; k < P__COUNT; k++)
			add(c, param_table[k].group, prefix);
	} else if (strcmp(kind, "@value") == 0) {
		int id = prev ? param_find(prev) : -1;
		char buf[64];

		if (id >= 0 && param_table[id].type == PT_CHOICE)
			for (k = 0; params_choice(id, k, buf, sizeof buf); k++)
				add(c, buf, prefix);
		else if (id >= 0 && param_table[id].type == PT_BOOL) {
			add(c, "on", prefix);
			add(c, "off", prefix);
		}
	} else if (strncmp(kind, "@unit", 5) == 0) {
		/* "@unit:speed" offers the units of one quantity; "@unit" those of the
		 * parameter before it (set mass 400 <Tab>), else all. */
		const struct ev_unit *u;
		int id = prev ? param_find(prev) : -1, q = -1;

		if (kind[5] == ':')
			for (k = 0; k < Q_QUANTITY_COUNT; k++)
				if (strcmp(units_quantity_name((enum ev_quantity)k), kind + 6) == 0)
					q = k;
		if (q < 0 && id >= 0)
			q = (int)param_table[id].q;
		for (i = 0; (u = units_at(i)) != NULL; i++)
			if (u->name[0] && (q < 0 || (int)u->q == q))
				add(c, u->name, prefix);
	} else if (strcmp(kind, "@preset") == 0)
		add_data(c, "vehicles", ".evb", prefix, 1);
	else if (strcmp(kind, "@course") == 0) {
		add_data(c, "courses", ".csv", prefix, 0);
		add_data(c, "courses", ".gpx", prefix, 0);
	} else if (strcmp(kind, "@cycle") == 0)
		add_data(c, "cycles", ".csv", prefix, 1);
	else if (strcmp(kind, "@fitparam") == 0) {
		char buf[256], *save = NULL, *tok;

		snprintf(buf, sizeof buf, "%s", logfit_fittable);
		for (tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save))
			add(c, tok, prefix);
		add(c, "to", prefix);
	} else if (strcmp(kind, "@log") == 0) {
		const char *name;

		for (k = 0; (name = log_session_name(cur, k)) != NULL; k++)
			add(c, name, prefix);
	} else if (strcmp(kind, "@run") == 0) {
		for (i = 0; i < cur->runs.n; i++)
			add(c, cur->runs.v[i]->name, prefix);
	} else if (strcmp(kind, "@series") == 0) {
		if (cur->runs.last)
			for (i = 0; i < cur->runs.last->nse; i++)
				add(c, cur->runs.last->se[i].name, prefix);
	} else if (strcmp(kind, "@sub") == 0) {
		char msg[256];
		const struct cmd_entry *e = prev ? cmd_find(prev, 1, msg, sizeof msg) : NULL;

		for (i = 0; e != NULL && e->sub != NULL && e->sub[i].name != NULL; i++)
			add(c, e->sub[i].name, prefix);
	} else if (strcmp(kind, "@result") == 0) {
		if (cur->runs.last)
			for (i = 0; i < cur->runs.last->nsc; i++)
				add(c, cur->runs.last->sc[i].name, prefix);
	}
}

/* Adds the candidates of one completion spec: "a|b|c" or "@kind @kind literal". */
static void
add_spec(struct cands *c, const char *spec, const char *prefix, const char *prev,
    int *use_files)
{
	char buf[256], *save = NULL, *tok;

	snprintf(buf, sizeof buf, "%s", spec);
	for (tok = strtok_r(buf, " |", &save); tok; tok = strtok_r(NULL, " |", &save)) {
		if (tok[0] == '@')
			add_kind(c, tok, prefix, prev, use_files);
		else
			add(c, tok, prefix);
	}
}

/*
 * A templated row (options template): the positional's completion, the option keys
 * not yet given ("temp="), flag words and "as"; after "key=" the key's values.
 * words[0..n-1] are the words after the row's name, the last being completed.
 */
static void
add_row(struct cands *c, const struct cmd_entry *e, char **words, int n, int *use_files)
{
	const char *cur_word = words[n - 1], *eq = strchr(cur_word, '=');
	int i, k, pos = 0, last = 0;

	if (n >= 2 && (e->flags & CMD_AS) && strcmp(words[n - 2], "as") == 0)
		return;		/* a new name: nothing to offer */
	if (eq != NULL) {
		for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++) {
			const struct cmd_opt *o = &e->opts[k];
			char buf[256], *save = NULL, *tok;

			if (o->complete == NULL || strlen(o->key) != (size_t)(eq - cur_word) ||
			    strncmp(o->key, cur_word, (size_t)(eq - cur_word)) != 0)
				continue;
			snprintf(buf, sizeof buf, "%s", o->complete);
			for (tok = strtok_r(buf, "|", &save); tok; tok = strtok_r(NULL, "|", &save)) {
				char *w = xasprintf("%s=%s", o->key, tok);

				add(c, w, cur_word);
				free(w);
			}
		}
		return;
	}
	/* Count the positionals before this word: options, flags and "as X" do not count. */
	for (i = 0; i < n - 1; i++) {
		if ((e->flags & CMD_AS) && strcmp(words[i], "as") == 0) {
			i++;
			continue;
		}
		if (strchr(words[i], '=') == NULL) {
			for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++)
				if (e->opts[k].type == OPT_FLAG && strcmp(e->opts[k].key, words[i]) == 0)
					break;
			if (e->opts == NULL || e->opts[k].key == NULL)
				pos++;
		}
	}
	while (last + 1 < CMD_MAX_COMPLETE && e->complete[last + 1] != NULL)
		last++;
	if (e->complete[0] != NULL && (e->maxargs < 0 || pos < e->maxargs)) {
		const char *spec = e->complete[pos > last ? last : pos];

		/* fit PARAM... to LOG...: after the word "to", logs. */
		for (i = 0; strcmp(spec, "@fitparam") == 0 && i < n - 1; i++)
			if (strcmp(words[i], "to") == 0)
				spec = "@log @file";
		add_spec(c, spec, cur_word, n >= 2 ? words[n - 2] : NULL, use_files);
	}
	for (k = 0; e->opts != NULL && e->opts[k].key != NULL; k++) {
		char *w = xasprintf("%s%s", e->opts[k].key, e->opts[k].type == OPT_FLAG ? "" : "=");

		for (i = 0; i < n - 1; i++)
			if (strncmp(words[i], w, strlen(w)) == 0 && (e->opts[k].type != OPT_FLAG ||
			    words[i][strlen(w)] == '\0'))
				break;
		if (i == n - 1)
			add(c, w, cur_word);
		free(w);
	}
	if (e->flags & CMD_AS)
		add(c, "as", cur_word);
}

char **
repl_candidates(struct session *s, const char *line, int point, int *use_files)
{
	struct cands c = { 0 };
	char *text = xasprintf("%.*s", point, line), *start = text, *p;
	char *words[64];
	int nw = 0, inq = 0, first = 1;
	const struct cmd_entry *e;
	char msg[256];

	cur = s;
	*use_files = 0;
	/* Only the command after the last unquoted ';' matters. */
	for (p = text; *p; p++) {
		if (*p == '"')
			inq = !inq;
		else if (*p == ';' && !inq)
			start = p + 1;
	}
	for (p = strtok(start, " \t"); p && nw < 63; p = strtok(NULL, " \t"))
		words[nw++] = p;
	/* The word being completed is empty when the line ends in a blank. */
	if (point == 0 || line[point - 1] == ' ' || line[point - 1] == '\t' ||
	    line[point - 1] == ';' || nw == 0)
		words[nw++] = (char *)"";
	if (nw == 1) {
		size_t i;

		for (i = 0; i < cmd_table_len; i++)
			add(&c, cmd_table[i]->name, words[0]);
	} else if ((e = cmd_find(words[0], 1, msg, sizeof msg)) != NULL) {
		/* A command with sub-commands: first their names, then the row's own. */
		if (e->sub != NULL && nw == 2) {
			size_t i;

			for (i = 0; e->sub[i].name != NULL; i++)
				add(&c, e->sub[i].name, words[1]);
			if (e->run == NULL)	/* else also the parent's own options */
				e = NULL;
		} else if (e->sub != NULL) {
			const struct cmd_entry *sub = cmd_find_sub(e, words[1]);

			if (sub != NULL) {
				e = sub;
				first = 2;
			} else if (e->run == NULL)
				e = NULL;
			/* else the parent's own words: strategy energy=5 <Tab> */
		}
		if (e != NULL && e->run != NULL)
			add_row(&c, e, words + first, nw - first, use_files);
		else if (e != NULL && e->complete[0] != NULL) {
			int pos = nw - 1 - first, last = 0;
			const char *spec;

			while (last + 1 < CMD_MAX_COMPLETE && e->complete[last + 1] != NULL)
				last++;
			spec = e->complete[pos > last ? last : pos];
			if (strcmp(e->name, "set") == 0 && pos == 1)
				spec = "@value";
			/* For set, the value and unit completions depend on the parameter. */
			const char *prev = strcmp(e->name, "set") == 0 ? words[1] :
			    nw >= 3 ? words[nw - 2] : NULL;

			add_spec(&c, spec, words[nw - 1], prev, use_files);
		}
	}
	free(text);
	return c.v;
}

static char **cands;
static size_t cand_i;

static char *
generator(const char *text, int state)
{
	(void)text;
	if (state == 0)
		cand_i = 0;
	if (cands == NULL || cands[cand_i] == NULL)
		return NULL;
	return xstrdup(cands[cand_i++]);
}

/*
 * A FILE position offers the file names beside the words (run cycle <Tab>: the
 * shipped cycles and the CSV files here), readline marking folders with a slash.
 */
static void
add_file_names(const char *text)
{
	size_t n = 0, k;
	char *f;
	int state;

	while (cands != NULL && cands[n] != NULL)
		n++;
	for (state = 0; (f = rl_filename_completion_function(text, state)) != NULL; state++) {
		for (k = 0; k < n && strcmp(cands[k], f) != 0; k++)
			;
		if (k < n) {
			free(f);
			continue;
		}
		cands = xrealloc(cands, (n + 2) * sizeof *cands);
		cands[n++] = f;
		cands[n] = NULL;
	}
	rl_filename_completion_desired = 1;
}

static char **
attempt(const char *text, int start, int end)
{
	char **m;
	int use_files;
	size_t i;

	(void)start;
	if (cands) {
		for (i = 0; cands[i]; i++)
			free(cands[i]);
		free(cands);
	}
	cands = repl_candidates(cur, rl_line_buffer, end, &use_files);
	if (use_files)
		add_file_names(text);
	m = rl_completion_matches(text, generator);
	/* "temp=" waits for its value: no space after it. */
	if (m != NULL && m[1] == NULL && m[0][0] && m[0][strlen(m[0]) - 1] == '=')
		rl_completion_suppress_append = 1;
	if (m == NULL && use_files) {
		rl_attempted_completion_over = 0;	/* readline's file names */
		return NULL;
	}
	rl_attempted_completion_over = 1;
	return m;
}

/* ---- history ---- */

static char *
history_path(void)
{
	const char *env = getenv("EVBENCH_HISTFILE"), *x = getenv("XDG_STATE_HOME");
	const char *home = getenv("HOME");
	char *dir, *p;

	if (env != NULL)
		return *env ? xstrdup(env) : NULL;
	if (x != NULL && *x != '\0')
		dir = xasprintf("%s/evbench", x);
	else if (home != NULL && *home != '\0')
		dir = xasprintf("%s/.local/state/evbench", home);
	else
		return NULL;
	/* mkdir -p */
	for (p = dir + 1; *p; p++)
		if (*p == '/') {
			*p = '\0';
			mkdir(dir, 0700);
			*p = '/';
		}
	mkdir(dir, 0700);
	p = xasprintf("%s/history", dir);
	free(dir);
	return p;
}

/* How many history entries were read at start: the later ones are this session's. */
static int hist_base;

/*
 * Saves this session's new lines on top of what other sessions saved meanwhile:
 * under a lock (PATH.lock), read the file again, append ours, keep the last 2000,
 * write a temporary (created exclusively) and rename it over the file. Two
 * sessions open at once thus both keep their history.
 */
static void
save_history(const char *path)
{
	struct ev_atomic a;
	struct ev_err err;
	char **mine, *lock;
	int nmine = 0, i, lfd;

	if (path == NULL || strcmp(path, "/dev/null") == 0)
		return;
	mine = xcalloc((size_t)(history_length > hist_base ? history_length - hist_base : 0) + 1,
	    sizeof *mine);
	for (i = hist_base; i < history_length; i++) {
		HIST_ENTRY *h = history_get(history_base + i);

		if (h != NULL && h->line != NULL)
			mine[nmine++] = xstrdup(h->line);
	}
	lock = xasprintf("%s.lock", path);
	lfd = open(lock, O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0600);
	if (lfd >= 0)
		flock(lfd, LOCK_EX);
	clear_history();
	read_history(path);
	for (i = 0; i < nmine; i++) {
		add_history(mine[i]);
		free(mine[i]);
	}
	free(mine);
	stifle_history(2000);
	if (ev_atomic_open(&a, path, 0, &err) == 0) {
		close(a.fd);
		a.fd = -1;
		if (write_history(a.tmp) == 0)
			ev_atomic_commit(&a, &err);
		else
			ev_atomic_abort(&a);
	}
	hist_base = history_length;
	if (lfd >= 0)
		close(lfd);	/* releases the lock */
	free(lock);
}

/* ---- the loop ---- */

static char *line_read;
static int line_eof;

static void
on_line(char *line)
{
	if (line == NULL)
		line_eof = 1;
	else
		line_read = line;
	rl_callback_handler_remove();
}

/* Reads one line; NULL at end of input. Ctrl-C abandons the line being typed. */
static char *
read_line(const char *prompt)
{
	line_read = NULL;
	line_eof = 0;
	rl_callback_handler_install(prompt, on_line);
	while (line_read == NULL && !line_eof) {
		fd_set fds;
		int r;

		FD_ZERO(&fds);
		FD_SET(fileno(rl_instream ? rl_instream : stdin), &fds);
		r = select(fileno(rl_instream ? rl_instream : stdin) + 1, &fds, NULL, NULL, NULL);
		if (r < 0 && errno == EINTR) {
			if (repl_sigterm) {
				rl_callback_handler_remove();
				return NULL;
			}
			if (got_winch) {
				got_winch = 0;
				rl_resize_terminal();
			}
			if (ev_cancelled()) {
				ev_cancel_reset();
				rl_free_line_state();
				rl_callback_sigcleanup();
				rl_crlf();
				rl_on_new_line();
				rl_replace_line("", 0);
				rl_redisplay();
			}
			continue;
		}
		if (r > 0)
			rl_callback_read_char();
	}
	return line_read;
}

int
repl_run(struct session *s)
{
	char *hist = history_path(), *line;
	struct ev_strbuf logical = { 0 };

	cur = s;
	s->interactive = 1;
	rl_readline_name = "evbench";
	rl_attempted_completion_function = attempt;
	rl_catch_signals = 0;
	rl_catch_sigwinch = 0;
	rl_basic_word_break_characters = " \t;\"";
	rl_completer_quote_characters = "\"";
	using_history();
	if (hist)
		read_history(hist);
	hist_base = history_length;
	if (!s->quiet)
		printf("evbench %s — EV design and distance-to-empty workbench. "
		    "Type help, or quit.\nvehicle %s (vehicle list shows the presets)\n",
		    PACKAGE_VERSION, s->vehicle);
	while (!s->quit && !repl_sigterm) {
		line = read_line(logical.n ? "...> " : "evbench> ");
		if (line == NULL && repl_sigterm)
			break;
		if (line == NULL) {
			if (logical.n == 0) {
				putchar('\n');
				break;
			}
			line = xstrdup("");
		}
		if (lex_continues(line)) {
			char *bs = strrchr(line, '\\');

			*bs = ' ';
			sb_append(&logical, line, strlen(line));
			free(line);
			continue;
		}
		sb_append(&logical, line, strlen(line));
		free(line);
		if (logical.s[strspn(logical.s, " \t")] != '\0') {
			add_history(logical.s);
			ev_cancel_reset();
			s->line++;
			script_run_line(s, logical.s);
			ev_cancel_reset();
			fflush(stdout);
		}
		logical.n = 0;
		logical.s[0] = '\0';
	}
	if (repl_sigterm)
		ev_atomic_resume();	/* the stopped command is over: history may be saved */
	save_history(hist);
	free(hist);
	sb_free(&logical);
	return s->exit_code;
}
