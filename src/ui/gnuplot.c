/*
 * The session's gnuplot process: found on PATH (or $EVBENCH_GNUPLOT), spawned without
 * a shell, fed through a non-blocking pipe, synchronised on a printed marker, its
 * stderr captured and judged, and replaced by a fresh one after it dies.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gnuplot.h"
#include "clock.h"

#define NOT_FOUND_HELP "install the Debian package gnuplot-nox, or set EVBENCH_GNUPLOT"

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
gp_reap(struct plot_state *ps, int kill_it, int *status)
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
		for (until = ev_clock_s() + 2; !got && ev_clock_s() < until;) {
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

/*
 * The plot state lives in the session's front-end slot (s->fe_state), which the
 * command layer never looks into: the gnuplot process is the front end's business.
 */
void
plot_close(struct session *s)
{
	struct plot_state *ps = s->fe_state;

	if (ps != NULL && ps->pid > 0)
		gp_reap(ps, 0, NULL);
}

/* Ends gnuplot and frees the plot state with the session (sess_atfree). */
static void
plot_free(struct session *s)
{
	struct plot_state *ps = s->fe_state;

	if (ps == NULL)
		return;
	if (ps->pid > 0)
		gp_reap(ps, 0, NULL);
	sb_free(&ps->early);
	free(ps);
	s->fe_state = NULL;
}

struct plot_state *
gp_state(struct session *s)
{
	struct plot_state *ps = s->fe_state;

	if (ps == NULL) {
		ps = s->fe_state = xcalloc(1, sizeof *ps);
		ps->in_fd = ps->out_fd = ps->err_fd = -1;
		sess_atfree(s, plot_free);
	}
	return ps;
}

/* "gnuplot exited (status 1)", "gnuplot was killed by signal 9". */
static void
gp_describe_exit(int st, char *buf, size_t n)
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
	double deadline = ev_clock_s() + timeout;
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
		if (ev_clock_s() > deadline)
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
	double until = ev_clock_s() + 0.5;

	while (ps->err_fd >= 0 && ev_clock_s() < until) {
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
		gp_reap(ps, 0, NULL);
	} else
		gp_reap(ps, why != X_DEAD, &st);
	ps->seq = 0;
	t = tidy_stderr(errs->s ? errs->s : "");
	if (why == X_TIMEOUT)
		snprintf(what, sizeof what, "gnuplot did not answer in time (plot.timeout %g s); "
		    "stopped it", par(&s->par, P_PLOT_TIMEOUT));
	else if (why == X_INTR)
		snprintf(what, sizeof what, "interrupted; stopped gnuplot");
	else
		gp_describe_exit(st, what, sizeof what);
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
int
gp_spawn(struct session *s, struct plot_state *ps)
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
		gp_reap(ps, 0, NULL);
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
		gp_reap(ps, 1, NULL);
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
		gp_reap(ps, 0, NULL);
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

int
gp_has_term(const struct plot_state *ps, const char *t)
{
	char *w = xasprintf(" %s ", t);
	int r = ps->terminals != NULL && strstr(ps->terminals, w) != NULL;

	free(w);
	return r;
}

int
gp_ensure(struct session *s, struct plot_state *ps)
{
	if (ps->pid > 0) {
		int st;

		/* Killed or crashed since the last plot: say so, and start afresh. */
		if (waitpid(ps->pid, &st, WNOHANG) == ps->pid) {
			char what[128];

			ps->pid = 0;
			gp_reap(ps, 0, NULL);
			gp_describe_exit(st, what, sizeof what);
			sess_info(s, "plot: %s since the last plot; starting a new one\n", what);
		}
	}
	if (ps->pid == 0 && gp_spawn(s, ps) != 0)
		return -1;
	return 0;
}

enum gp_outcome
gp_run(struct session *s, struct plot_state *ps, struct ev_strbuf *script,
    struct ev_strbuf *out)
{
	struct ev_strbuf errs;
	char marker[64];
	int rc;

	ps->seq++;
	snprintf(marker, sizeof marker, "EVBENCH_SYNC %u\n", ps->seq);
	sb_printf(script, "print \"%.*s\"\n", (int)strlen(marker) - 1, marker);
	errs = ps->early;
	memset(&ps->early, 0, sizeof ps->early);
	rc = exchange(s, ps, script->s, script->n, marker, par(&s->par, P_PLOT_TIMEOUT), out,
	    &errs);
	if (rc != X_OK_) {
		sb_free(out);
		fail(s, ps, rc, &errs);
		return GP_FAILED;
	}
	/* Whatever reached stderr before the marker belongs to this plot. */
	{
		char buf[4096];
		ssize_t n;

		while (ps->err_fd >= 0 && (n = read(ps->err_fd, buf, sizeof buf)) > 0)
			sb_append(&errs, buf, (size_t)n);
	}
	rc = GP_DONE;
	if (errs.s != NULL && errs.n > 0) {
		char *t = tidy_stderr(errs.s);

		if (is_error(errs.s)) {
			sess_error(s, "gnuplot: %s", t);
			rc = GP_ERROR;
		} else if (t[0])
			sess_info(s, "gnuplot: %s\n", t);
		free(t);
	}
	sb_free(&errs);
	return rc;
}
