/* The session's gnuplot: spawn, feed, sync, error capture, terminals. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dash.h"
#include "plot.h"
#include "plotscript.h"

#define NOT_FOUND_HELP "install the Debian package gnuplot-nox, or set EVBENCH_GNUPLOT"

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The first executable name in PATH, or NULL. Caller frees. */
static char *
search_path(const char *name)
{
	const char *path = getenv("PATH"), *p;

	if (strchr(name, '/') != NULL)
		return access(name, X_OK) == 0 ? xstrdup(name) : NULL;
	if (path == NULL || *path == '\0')
		path = "/usr/bin:/bin";
	for (p = path;;) {
		size_t n = strcspn(p, ":");
		char *cand = xasprintf("%.*s%s%s", (int)n, n ? p : ".", "/", name);
		struct stat st;

		if (stat(cand, &st) == 0 && S_ISREG(st.st_mode) && access(cand, X_OK) == 0)
			return cand;
		free(cand);
		if (p[n] == '\0')
			return NULL;
		p += n + 1;
	}
}

/* Kills (if asked) and reaps gnuplot, closing our pipe ends. Sets *status. */
static void
reap(struct plot_state *ps, int kill_it, int *status)
{
	double until;
	int st = 0, got = 0;

	if (ps->in_fd >= 0)
		close(ps->in_fd);
	ps->in_fd = -1;
	if (ps->pid > 0) {
		if (kill_it)
			kill(ps->pid, SIGTERM);
		/* Closing its input ends gnuplot; give it two seconds before forcing it. */
		for (until = now_s() + 2; !got && now_s() < until;) {
			pid_t r = waitpid(ps->pid, &st, WNOHANG);

			if (r == ps->pid || (r < 0 && errno == ECHILD))
				got = 1;
			else
				usleep(10000);
		}
		if (!got) {
			kill(ps->pid, SIGKILL);
			waitpid(ps->pid, &st, 0);
		}
	}
	if (ps->out_fd >= 0)
		close(ps->out_fd);
	if (ps->err_fd >= 0)
		close(ps->err_fd);
	ps->out_fd = ps->err_fd = -1;
	ps->pid = 0;
	free(ps->terminals);
	free(ps->version);
	ps->terminals = ps->version = NULL;
	if (status)
		*status = st;
}

void
plot_close(struct session *s)
{
	if (s->plot != NULL && s->plot->pid > 0)
		reap(s->plot, 0, NULL);
}

/* Ends gnuplot and frees the plot state with the session (sess_atfree). */
static void
plot_free(struct session *s)
{
	if (s->plot == NULL)
		return;
	if (s->plot->pid > 0)
		reap(s->plot, 0, NULL);
	sb_free(&s->plot->early);
	free(s->plot);
	s->plot = NULL;
}

static struct plot_state *
state(struct session *s)
{
	if (s->plot == NULL) {
		s->plot = xcalloc(1, sizeof *s->plot);
		s->plot->in_fd = s->plot->out_fd = s->plot->err_fd = -1;
		sess_atfree(s, plot_free);
	}
	return s->plot;
}

/* "gnuplot exited (status 1)", "gnuplot was killed by signal 9". */
static void
describe_exit(int st, char *buf, size_t n)
{
	if (WIFEXITED(st))
		snprintf(buf, n, "gnuplot exited (status %d)", WEXITSTATUS(st));
	else if (WIFSIGNALED(st))
		snprintf(buf, n, "gnuplot was killed by signal %d", WTERMSIG(st));
	else
		snprintf(buf, n, "gnuplot stopped");
}

/* Drops trailing blanks and turns gnuplot's caret lines into one readable message. */
static char *
tidy_stderr(const char *text)
{
	struct ev_strbuf b = { 0 };
	const char *p = text;

	while (*p) {
		size_t n = strcspn(p, "\n");
		const char *q = p, *e = p + n;

		while (q < e && (*q == ' ' || *q == '\t'))
			q++;
		while (e > q && (e[-1] == ' ' || e[-1] == '\r'))
			e--;
		/* Keep the message lines; the echoed command and the caret say little. */
		if (e > q && strspn(q, "^ ") != (size_t)(e - q))
			sb_printf(&b, "%s%.*s", b.n ? "; " : "", (int)(e - q), q);
		p += n;
		if (*p == '\n')
			p++;
	}
	if (b.s == NULL)
		return xstrdup("");
	return b.s;
}

/* True when gnuplot's stderr holds an error (not only warnings). */
static int
is_error(const char *text)
{
	const char *p = text;

	while (*p) {
		size_t n = strcspn(p, "\n");
		char *line = xasprintf("%.*s", (int)n, p);
		int err = strstr(line, "line ") != NULL && strstr(line, "arning") == NULL &&
		    strstr(line, ":") != NULL && strspn(line, " ^") != strlen(line);

		/* Messages are "line N: text"; the echoed command line precedes them. */
		if (err && strstr(line, "line ") != NULL) {
			const char *l = strstr(line, "line ");

			err = l[5] >= '0' && l[5] <= '9';
		}
		free(line);
		if (err)
			return 1;
		p += n;
		if (*p == '\n')
			p++;
	}
	return 0;
}

enum { X_OK_ = 0, X_DEAD = -1, X_TIMEOUT = -2, X_INTR = -3 };

/*
 * Writes data to gnuplot and reads its stdout until the line marker, collecting
 * stdout before the marker in out and stderr in errs. Reading while writing keeps
 * a chatty gnuplot from filling its pipes and deadlocking us.
 */
static int
exchange(struct session *s, struct plot_state *ps, const char *data, size_t len,
    const char *marker, double timeout, struct ev_strbuf *out, struct ev_strbuf *errs)
{
	double deadline = now_s() + timeout;
	size_t done = 0, mlen = strlen(marker), scan = 0;
	char buf[8192];

	for (;;) {
		struct pollfd fds[3];
		int nf = 0, r, i_in = -1, i_out = -1, i_err = -1, st;

		if (out->s != NULL && out->n >= mlen) {
			/* memmem: a misdirected binary plot on stdout may hold NUL bytes. */
			char *m = memmem(out->s + scan, out->n - scan, marker, mlen);

			if (m != NULL && done == len) {
				out->n = (size_t)(m - out->s);
				out->s[out->n] = '\0';
				break;
			}
			scan = out->n - mlen + 1;
		}
		if (sess_interrupted(s))
			return X_INTR;
		if (now_s() > deadline)
			return X_TIMEOUT;
		if (done < len) {
			fds[nf].fd = ps->in_fd;
			fds[nf].events = POLLOUT;
			i_in = nf++;
		}
		fds[nf].fd = ps->out_fd;
		fds[nf].events = POLLIN;
		i_out = nf++;
		if (ps->err_fd >= 0) {
			fds[nf].fd = ps->err_fd;
			fds[nf].events = POLLIN;
			i_err = nf++;
		}
		r = poll(fds, (nfds_t)nf, 100);
		if (r < 0 && errno != EINTR)
			return X_DEAD;
		if (r <= 0) {
			/* A child of gnuplot (a window) may hold the pipes open: ask directly. */
			if (waitpid(ps->pid, &st, WNOHANG) == ps->pid) {
				ps->pid = -ps->pid;	/* reaped; remember the status below */
				ps->seq = (unsigned)st;
				return X_DEAD;
			}
			continue;
		}
		if (i_err >= 0 && (fds[i_err].revents & (POLLIN | POLLHUP))) {
			ssize_t n = read(ps->err_fd, buf, sizeof buf);

			if (n > 0)
				sb_append(errs, buf, (size_t)n);
			else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
				close(ps->err_fd);
				ps->err_fd = -1;
			}
		}
		if (fds[i_out].revents & (POLLIN | POLLHUP | POLLERR)) {
			ssize_t n = read(ps->out_fd, buf, sizeof buf);

			if (n > 0)
				sb_append(out, buf, (size_t)n);
			else if (n == 0 || (errno != EAGAIN && errno != EINTR))
				return X_DEAD;
		}
		if (i_in >= 0 && (fds[i_in].revents & (POLLOUT | POLLERR | POLLHUP))) {
			ssize_t n = write(ps->in_fd, data + done, len - done);

			if (n > 0)
				done += (size_t)n;
			else if (n < 0 && errno != EAGAIN && errno != EINTR)
				return X_DEAD;	/* EPIPE: SIGPIPE is ignored, so we see it here */
		}
	}
	return X_OK_;
}

/* Reads what is left on a dead gnuplot's stderr (it is closed, so this ends). */
static void
drain_stderr(struct plot_state *ps, struct ev_strbuf *errs)
{
	char buf[4096];
	double until = now_s() + 0.5;

	while (ps->err_fd >= 0 && now_s() < until) {
		struct pollfd p = { .fd = ps->err_fd, .events = POLLIN };
		ssize_t n;

		if (poll(&p, 1, 50) <= 0)
			continue;
		n = read(ps->err_fd, buf, sizeof buf);
		if (n > 0)
			sb_append(errs, buf, (size_t)n);
		else if (n == 0 || errno != EAGAIN)
			break;
	}
}

/* After a failed exchange: reap gnuplot and say why, with its last words. */
static int
fail(struct session *s, struct plot_state *ps, int why, struct ev_strbuf *errs)
{
	char what[128];
	char *t;
	int st = 0;

	if (why == X_DEAD)
		drain_stderr(ps, errs);
	if (ps->pid < 0) {
		/* Already reaped in exchange(); its status was parked in seq. */
		st = (int)ps->seq;
		ps->pid = 0;
		reap(ps, 0, NULL);
	} else
		reap(ps, why != X_DEAD, &st);
	ps->seq = 0;
	t = tidy_stderr(errs->s ? errs->s : "");
	if (why == X_TIMEOUT)
		snprintf(what, sizeof what, "gnuplot did not answer in time (plot.timeout %g s); "
		    "stopped it", par(&s->par, P_PLOT_TIMEOUT));
	else if (why == X_INTR)
		snprintf(what, sizeof what, "interrupted; stopped gnuplot");
	else
		describe_exit(st, what, sizeof what);
	sess_error(s, "%s%s%s; the next plot starts a new one", what, t[0] ? ": " : "", t);
	free(t);
	sb_free(errs);
	return -1;
}

/* Asks a new gnuplot its version and terminals; print goes to stdout from now on. */
static const char hello_script[] =
    "set print \"-\"\nset encoding utf8\n"
    "print \"EVBENCH_HELLO \", GPVAL_VERSION, \" \", GPVAL_TERMINALS, \" \"\n"
    "print \"EVBENCH_SYNC 1\"\n";

/* Starts gnuplot and learns its version and terminals. */
static int
spawn(struct session *s, struct plot_state *ps)
{
	const char *env = getenv("EVBENCH_GNUPLOT");
	int in[2], out[2], err[2], ex[2], saved, e = 0;
	struct ev_strbuf o = { 0 }, es = { 0 };
	char *path, *hello, *p;
	pid_t pid;
	ssize_t n;
	int rc;

	if (env != NULL && *env != '\0') {
		path = search_path(env);
		if (path == NULL)
			return sess_error(s, "gnuplot not found (EVBENCH_GNUPLOT=%s is not an "
			    "executable; " NOT_FOUND_HELP ")", env);
	} else if ((path = search_path("gnuplot")) == NULL)
		return sess_error(s, "gnuplot not found (" NOT_FOUND_HELP ")");
	if (pipe2(in, O_CLOEXEC) != 0)
		goto perr0;
	if (pipe2(out, O_CLOEXEC) != 0)
		goto perr1;
	if (pipe2(err, O_CLOEXEC) != 0)
		goto perr2;
	if (pipe2(ex, O_CLOEXEC) != 0)
		goto perr3;
	pid = fork();
	if (pid < 0)
		goto perr4;
	if (pid == 0) {
		char *argv[] = { (char *)"gnuplot", NULL };

		/* Its own process group: Ctrl-C at our prompt must not kill it. */
		setpgid(0, 0);
		signal(SIGPIPE, SIG_DFL);
		signal(SIGINT, SIG_DFL);
		dup2(in[0], 0);
		dup2(out[1], 1);
		dup2(err[1], 2);
		execv(path, argv);
		e = errno;
		if (write(ex[1], &e, sizeof e) < 0)
			_exit(126);
		_exit(127);
	}
	close(in[0]);
	close(out[1]);
	close(err[1]);
	close(ex[1]);
	/* The exec pipe closes on a successful exec, or carries its errno. */
	while ((n = read(ex[0], &e, sizeof e)) < 0 && errno == EINTR)
		;
	close(ex[0]);
	ps->pid = pid;
	ps->in_fd = in[1];
	ps->out_fd = out[0];
	ps->err_fd = err[0];
	fcntl(ps->in_fd, F_SETFL, O_NONBLOCK);
	fcntl(ps->out_fd, F_SETFL, O_NONBLOCK);
	fcntl(ps->err_fd, F_SETFL, O_NONBLOCK);
	if (n == (ssize_t)sizeof e) {
		reap(ps, 0, NULL);
		sess_error(s, "gnuplot not found (%s: %s; " NOT_FOUND_HELP ")", path, strerror(e));
		free(path);
		return -1;
	}
	free(path);
	ps->seq = 1;
	/* A real gnuplot answers this at once; something else may never answer. */
	rc = exchange(s, ps, hello_script, strlen(hello_script), "EVBENCH_SYNC 1\n",
	    fmin(10, par(&s->par, P_PLOT_TIMEOUT)), &o, &es);
	if (rc != X_OK_) {
		sb_free(&o);
		return fail(s, ps, rc, &es);
	}
	hello = o.s ? strstr(o.s, "EVBENCH_HELLO ") : NULL;
	if (hello == NULL) {
		sb_free(&o);
		rc = sess_error(s, "the program started as gnuplot did not answer like gnuplot");
		reap(ps, 1, NULL);
		sb_free(&es);
		return rc;
	}
	hello += strlen("EVBENCH_HELLO ");
	hello += strspn(hello, " ");	/* print separates its items with blanks */
	if ((p = strchr(hello, '\n')) != NULL)
		*p = '\0';
	ps->version = xasprintf("%.*s", (int)strcspn(hello, " "), hello);
	ps->terminals = xasprintf(" %s ", hello + strcspn(hello, " "));
	sb_free(&o);
	/* Start-up messages (a broken ~/.gnuplot, say) go out with the first plot. */
	sb_free(&ps->early);
	ps->early = es;
	if (atof(ps->version) < 5.0) {
		rc = sess_error(s, "gnuplot %s is too old (inline data needs 5.0 or later)",
		    ps->version);
		reap(ps, 0, NULL);
		return rc;
	}
	return 0;
perr4:
	close(ex[0]);
	close(ex[1]);
perr3:
	close(err[0]);
	close(err[1]);
perr2:
	close(out[0]);
	close(out[1]);
perr1:
	close(in[0]);
	close(in[1]);
perr0:
	saved = errno;
	free(path);
	return sess_error(s, "cannot start gnuplot: %s", strerror(saved));
}

static int
has_term(const struct plot_state *ps, const char *t)
{
	char *w = xasprintf(" %s ", t);
	int r = ps->terminals != NULL && strstr(ps->terminals, w) != NULL;

	free(w);
	return r;
}

/* plot.size "900x600": width and height in pixels. */
static int
plot_size(struct session *s, int *w, int *h)
{
	const char *v = s->par.s[P_PLOT_SIZE];
	char *end;
	long a, b;

	a = strtol(v, &end, 10);
	if (end != v && (*end == 'x' || *end == 'X')) {
		const char *q = end + 1;

		b = strtol(q, &end, 10);
		if (end != q && *end == '\0' && a >= 100 && a <= 10000 && b >= 100 && b <= 10000) {
			*w = (int)a;
			*h = (int)b;
			return 0;
		}
	}
	return sess_error(s, "plot.size: expected WIDTHxHEIGHT in pixels, each 100 to 10000 "
	    "(e.g. 900x600), got \"%s\"", v);
}

static void
font_opt(struct session *s, struct ev_strbuf *b)
{
	const char *f = s->par.s[P_PLOT_FONT];

	if (f != NULL && *f != '\0') {
		sb_printf(b, " font ");
		ps_quote(b, f);
	}
}

static const char *const ext_term[][3] = {
	/* extension, terminal, fallback */
	{ ".png", "pngcairo", "png" },
	{ ".svg", "svg", "svg" },
	{ ".pdf", "pdfcairo", "pdfcairo" },
};

/* The terminal for a file name by its extension, or NULL. */
static const char *const *
file_term(const char *file)
{
	size_t i, n = strlen(file);

	for (i = 0; i < sizeof ext_term / sizeof ext_term[0]; i++) {
		size_t k = strlen(ext_term[i][0]);

		if (n > k && strcasecmp(file + n - k, ext_term[i][0]) == 0)
			return ext_term[i];
	}
	return NULL;
}

/* Creates folder d and its parents (mkdir -p). */
static int
make_dirs(const char *d)
{
	char *p = xstrdup(d), *q;
	int rc = 0;

	for (q = p + 1; *q; q++)
		if (*q == '/') {
			*q = '\0';
			mkdir(p, 0777);
			*q = '/';
		}
	if (mkdir(p, 0777) != 0 && errno != EEXIST)
		rc = -1;
	free(p);
	return rc;
}

static int
has_display(void)
{
	const char *d = getenv("DISPLAY"), *w = getenv("WAYLAND_DISPLAY");

	return (d != NULL && *d != '\0') || (w != NULL && *w != '\0');
}

static const char *
window_term(const struct plot_state *ps)
{
	static const char *const order[] = { "qt", "wxt", "x11" };
	size_t i;

	for (i = 0; i < 3; i++)
		if (has_term(ps, order[i]))
			return order[i];
	return NULL;
}

/* Runs one plot: terminal set-up, body, sync. text != NULL collects dumb output. */
static int
render(struct session *s, const char *body, enum plot_dest dest, const char *file,
    int cols, int rows, struct ev_strbuf *text)
{
	struct plot_state *ps = state(s);
	struct ev_strbuf b = { 0 }, out = { 0 }, errs = { 0 };
	const char *const *ft = NULL;
	char *tmp = NULL, marker[64];
	int w = 0, h = 0, rc;

	if (dest == PLOT_FILE) {
		if ((ft = file_term(file)) == NULL)
			return sess_error(s, "\"%s\": unknown file type; expected a name ending in "
			    ".png, .svg or .pdf", file);
		if (plot_size(s, &w, &h) != 0)
			return -1;
	} else if (dest == PLOT_WINDOW && plot_size(s, &w, &h) != 0)
		return -1;
	if (ps->pid > 0) {
		int st;

		/* Killed or crashed since the last plot: say so, and start afresh. */
		if (waitpid(ps->pid, &st, WNOHANG) == ps->pid) {
			char what[128];

			ps->pid = 0;
			reap(ps, 0, NULL);
			describe_exit(st, what, sizeof what);
			sess_info(s, "plot: %s since the last plot; starting a new one\n", what);
		}
	}
	if (ps->pid == 0 && spawn(s, ps) != 0)
		return -1;
	ps->seq++;
	snprintf(marker, sizeof marker, "EVBENCH_SYNC %u\n", ps->seq);
	sb_printf(&b, "unset multiplot\nreset\nset print \"-\"\n");
	switch (dest) {
	case PLOT_DUMB:
		sb_printf(&b, "set terminal dumb size %d,%d nofeed noenhanced %s\nunset output\n",
		    cols, rows, text == NULL && isatty(STDOUT_FILENO) &&
		    getenv("TERM") != NULL && strcmp(getenv("TERM"), "dumb") != 0 ?
		    "ansi" : "mono");
		break;
	case PLOT_WINDOW: {
		const char *t = window_term(ps);

		if (t == NULL) {
			sb_free(&b);
			return sess_error(s, "this gnuplot has no window terminal (qt, wxt or "
			    "x11); set plot.terminal dumb or plot to a file");
		}
		sb_printf(&b, "set terminal %s %d size %d,%d noenhanced persist title \"evbench\"",
		    t, ps->windows++, w, h);
		font_opt(s, &b);
		sb_printf(&b, "\n");
		break;
	}
	case PLOT_FILE: {
		const char *t = has_term(ps, ft[1]) ? ft[1] : ft[2];

		if (!has_term(ps, t)) {
			sb_free(&b);
			return sess_error(s, "this gnuplot cannot write %s files (no %s terminal)",
			    ft[0], ft[1]);
		}
		/*
		 * Written under a temporary name and renamed once complete. Creating it
		 * here first reports an unwritable folder as plainly as export does.
		 */
		tmp = xasprintf("%s.tmp.%ld", file, (long)getpid());
		{
			int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);

			if (fd < 0) {
				int e = errno;

				free(tmp);
				sb_free(&b);
				return sess_error(s, "%s: %s", file, strerror(e));
			}
			close(fd);
		}
		if (strcmp(t, "pdfcairo") == 0)
			sb_printf(&b, "set terminal pdfcairo size %.6gin,%.6gin noenhanced",
			    w / 96.0, h / 96.0);
		else
			sb_printf(&b, "set terminal %s size %d,%d noenhanced%s", t, w, h,
			    strcmp(t, "svg") == 0 ? " dynamic background \"white\"" :
			    strcmp(t, "pngcairo") == 0 ? " background \"white\"" : "");
		font_opt(s, &b);
		sb_printf(&b, "\nset output ");
		ps_quote(&b, tmp);
		sb_printf(&b, "\n");
		break;
	}
	}
	sb_printf(&b, "%s", body);
	/* A window keeps its data: zooming in it replots from the datablocks. */
	sb_printf(&b, "\nunset multiplot\nunset output\n%sprint \"%.*s\"\n",
	    dest == PLOT_WINDOW ? "" : "undefine $*\n", (int)strlen(marker) - 1, marker);
	errs = ps->early;
	memset(&ps->early, 0, sizeof ps->early);
	rc = exchange(s, ps, b.s, b.n, marker, par(&s->par, P_PLOT_TIMEOUT), &out, &errs);
	sb_free(&b);
	if (rc != X_OK_) {
		sb_free(&out);
		if (tmp != NULL) {
			unlink(tmp);
			free(tmp);
		}
		return fail(s, ps, rc, &errs);
	}
	/* Whatever reached stderr before the marker belongs to this plot. */
	{
		char buf[4096];
		ssize_t n;

		while (ps->err_fd >= 0 && (n = read(ps->err_fd, buf, sizeof buf)) > 0)
			sb_append(&errs, buf, (size_t)n);
	}
	rc = 0;
	if (errs.s != NULL && errs.n > 0) {
		char *t = tidy_stderr(errs.s);

		if (is_error(errs.s))
			rc = sess_error(s, "gnuplot: %s", t);
		else if (t[0])
			sess_info(s, "gnuplot: %s\n", t);
		free(t);
	}
	if (dest == PLOT_DUMB && out.s != NULL) {
		char *rp, *wp;

		/* The dumb terminal starts each page with a form feed; a screen wants none. */
		for (rp = wp = out.s; *rp; rp++)
			if (*rp != '\f')
				*wp++ = *rp;
		*wp = '\0';
		out.n = (size_t)(wp - out.s);
		if (out.n > 0 && out.s[out.n - 1] != '\n')
			sb_append(&out, "\n", 1);
		if (text != NULL)
			sb_append(text, out.s, out.n);
		else
			sess_out(s, "%s", out.s);
	}
	if (tmp != NULL) {
		struct stat st;

		if (rc == 0 && (stat(tmp, &st) != 0 || st.st_size == 0))
			rc = sess_error(s, "gnuplot wrote nothing to %s", file);
		if (rc == 0 && rename(tmp, file) != 0)
			rc = sess_error(s, "%s: %s", file, strerror(errno));
		if (rc != 0)
			unlink(tmp);
		else
			sess_info(s, "wrote %s\n", file);
		free(tmp);
	}
	sb_free(&out);
	sb_free(&errs);
	return rc;
}

/* The dumb terminal size: the terminal's, else 80x25. */
static void
dumb_size(int *cols, int *rows)
{
	struct winsize ws;

	*cols = 80;
	*rows = 25;
	if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 &&
	    ws.ws_col >= 40 && ws.ws_row >= 12) {
		*cols = ws.ws_col;
		*rows = ws.ws_row - 1;	/* room for the prompt */
	}
}

int
plot_render(struct session *s, const char *body, const char *file, const char *name)
{
	static const char *const terms[] = { "auto", "dumb", "png", "svg", "pdf", "window" };
	const char *term = terms[(int)par(&s->par, P_PLOT_TERMINAL)];
	int cols, rows, rc;

	if (file != NULL)
		return render(s, body, PLOT_FILE, file, 0, 0, NULL);
	if (strcmp(term, "png") == 0 || strcmp(term, "svg") == 0 || strcmp(term, "pdf") == 0) {
		const char *dir = s->par.s[P_PLOT_DIR];
		char *path;

		if (dir == NULL || *dir == '\0')
			dir = ".";
		if (make_dirs(dir) != 0)
			return sess_error(s, "plot.dir %s: %s", dir, strerror(errno));
		path = xasprintf("%s/%s.%s", dir, name, term);
		rc = render(s, body, PLOT_FILE, path, 0, 0, NULL);
		free(path);
		return rc;
	}
	if (strcmp(term, "window") == 0 && !has_display())
		return sess_error(s, "plot.terminal is window, but there is no display (DISPLAY "
		    "is not set); set plot.terminal dumb, or plot to a file");
	if (strcmp(term, "window") == 0 ||
	    (strcmp(term, "auto") == 0 && has_display())) {
		struct plot_state *ps = state(s);

		if (ps->pid == 0 && spawn(s, ps) != 0)
			return -1;
		if (window_term(ps) != NULL || strcmp(term, "window") == 0)
			return render(s, body, PLOT_WINDOW, NULL, 0, 0, NULL);
	}
	dumb_size(&cols, &rows);
	return render(s, body, PLOT_DUMB, NULL, cols, rows, NULL);
}

int
plot_render_text(struct session *s, const char *body, int cols, int rows,
    struct ev_strbuf *out)
{
	return render(s, body, PLOT_DUMB, NULL, cols < 20 ? 20 : cols, rows < 8 ? 8 : rows,
	    out);
}

/*
 * The dashboard's `p` key: the dte figure of the run on display, in a window when
 * there is one, else written to plot.dir/dash-RUN.png (or .svg/.pdf following
 * plot.terminal). Nothing may reach the screen while curses owns it, so the
 * "wrote" message is held back.
 */
static int
dash_plot(struct session *s, const struct ev_run *run)
{
	const struct ps_recipe *rc = ps_recipe_find("dte");
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	struct plot_state *ps = state(s);
	int ret, quiet = s->quiet, term = (int)par(&s->par, P_PLOT_TERMINAL);

	if (rc->write(&b, run, sess_title(s), &err) != 0)
		return sess_error(s, "%s", err.msg);
	s->quiet = 1;
	if (ps->pid == 0 && spawn(s, ps) != 0)
		ret = -1;
	else if (has_display() && window_term(ps) != NULL && (term == 0 || term == 5))
		ret = render(s, b.s, PLOT_WINDOW, NULL, 0, 0, NULL);
	else {
		const char *dir = s->par.s[P_PLOT_DIR];
		const char *ext = term == 3 ? "svg" : term == 4 ? "pdf" : "png";
		char *path = xasprintf("%s/dash-%s.%s", dir && *dir ? dir : ".", run->name, ext);

		ret = make_dirs(dir && *dir ? dir : ".") != 0 ?
		    sess_error(s, "plot.dir %s: %s", dir, strerror(errno)) :
		    render(s, b.s, PLOT_FILE, path, 0, 0, NULL);
		free(path);
	}
	s->quiet = quiet;
	sb_free(&b);
	return ret;
}

/* The dashboard is built into the same program; hand it the plot function. */
__attribute__((constructor)) static void
plot_hook_init(void)
{
	dash_plot_hook = dash_plot;
}
