/*
 * Plots of a session: which terminal (plot.terminal, the file's extension, a window
 * when there is a display), the terminal set-up around a plotscript.h body, and what
 * becomes of gnuplot's answer (text on screen, a file renamed into place). The
 * gnuplot process itself is gnuplot.c's.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fileio.h"
#include "gnuplot.h"
#include "plotscript.h"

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
		if (gp_has_term(ps, order[i]))
			return order[i];
	return NULL;
}

/* Runs one plot: terminal set-up, body, sync. text != NULL collects dumb output. */
static int
render(struct session *s, const char *body, enum plot_dest dest, const char *file,
    int cols, int rows, struct ev_strbuf *text)
{
	struct plot_state *ps = gp_state(s);
	struct ev_strbuf b = { 0 }, out = { 0 };
	const char *const *ft = NULL;
	struct ev_atomic tmp = { .fd = -1, .slot = -1 };
	enum gp_outcome outcome;
	int w = 0, h = 0, rc;

	if (dest == PLOT_FILE) {
		if ((ft = file_term(file)) == NULL)
			return sess_error(s, "\"%s\": unknown file type; expected a name ending in "
			    ".png, .svg or .pdf (a figure) or .gp (its gnuplot script and data)", file);
		/* gnuplot strings cannot hold them: the file written would be another. */
		if (ps_has_ctrl(file))
			return sess_error(s, "the file name holds control characters; refused");
		if (plot_size(s, &w, &h) != 0)
			return -1;
	} else if (dest == PLOT_WINDOW && plot_size(s, &w, &h) != 0)
		return -1;
	if (gp_ensure(s, ps) != 0)
		return -1;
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
		const char *t = gp_has_term(ps, ft[1]) ? ft[1] : ft[2];

		if (!gp_has_term(ps, t)) {
			sb_free(&b);
			return sess_error(s, "this gnuplot cannot write %s files (no %s terminal)",
			    ft[0], ft[1]);
		}
		/*
		 * gnuplot writes by name into a private folder (0700, made here, so an
		 * unwritable folder is reported as plainly as export does); the file is
		 * renamed into place once checked complete.
		 */
		if (ev_atomic_open(&tmp, file, 1, &s->err) != 0) {
			sb_free(&b);
			return sess_fail(s);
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
		ps_quote(&b, tmp.tmp);
		sb_printf(&b, "\n");
		break;
	}
	}
	sb_printf(&b, "%s", body);
	/* A window keeps its data: zooming in it replots from the datablocks. */
	sb_printf(&b, "\nunset multiplot\nunset output\n%s",
	    dest == PLOT_WINDOW ? "" : "undefine $*\n");
	outcome = gp_run(s, ps, &b, &out);
	sb_free(&b);
	if (outcome == GP_FAILED) {
		ev_atomic_abort(&tmp);
		return -1;
	}
	rc = outcome == GP_ERROR ? -1 : 0;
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
			s->out(s, out.s);	/* gnuplot's ansi colours, raw */
	}
	if (tmp.tmp != NULL) {
		/* A full disk or a killed gnuplot leaves a short file: never announced. */
		if (rc == 0 && ps_file_complete(tmp.tmp, ft[0], &s->err) != 0)
			rc = sess_fail_prefix(s, "%s", file);
		if (rc == 0 && ev_atomic_commit(&tmp, &s->err) != 0)
			rc = sess_fail(s);
		if (rc != 0)
			ev_atomic_abort(&tmp);
		else
			sess_info(s, "wrote %s\n", file);
	}
	sb_free(&out);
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
	int term = (int)par(&s->par, P_PLOT_TERMINAL), cols, rows, rc;

	if (file != NULL)
		return render(s, body, PLOT_FILE, file, 0, 0, NULL);
	if (term == PC_PLOT_TERMINAL_PNG || term == PC_PLOT_TERMINAL_SVG ||
	    term == PC_PLOT_TERMINAL_PDF) {
		const char *dir = s->par.s[P_PLOT_DIR];
		char ext[16], *path;

		if (dir == NULL || *dir == '\0')
			dir = ".";
		if (make_dirs(dir) != 0)
			return sess_error(s, "plot.dir %s: %s", dir, strerror(errno));
		/* These choices are named after their file extensions. */
		params_choice(P_PLOT_TERMINAL, term, ext, sizeof ext);
		path = xasprintf("%s/%s.%s", dir, name, ext);
		rc = render(s, body, PLOT_FILE, path, 0, 0, NULL);
		free(path);
		return rc;
	}
	if (term == PC_PLOT_TERMINAL_WINDOW && !has_display())
		return sess_error(s, "plot.terminal is window, but there is no display (DISPLAY "
		    "is not set); set plot.terminal dumb, or plot to a file");
	if (term == PC_PLOT_TERMINAL_WINDOW ||
	    (term == PC_PLOT_TERMINAL_AUTO && has_display())) {
		struct plot_state *ps = gp_state(s);

		if (ps->pid == 0 && gp_spawn(s, ps) != 0)
			return -1;
		if (window_term(ps) != NULL || term == PC_PLOT_TERMINAL_WINDOW)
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
 * The figure of the run a live view shows: its kind's recipe (dte, fullthrottle),
 * else speed and the battery energy used against distance.
 */
static int
dash_body(struct session *s, const struct ev_run *run, struct ev_strbuf *b,
    struct ev_err *err)
{
	const char *ys[2] = { "v", "e_b" };
	size_t i;

	for (i = 0; i < ps_nrecipes; i++)
		if (strcmp(ps_recipes[i].kind, run->kind) == 0)
			return ps_recipes[i].write(b, run, sess_title(s), err);
	if (run_series_find(run, "v") == NULL || run_series_find(run, "x") == NULL)
		return ev_err_set(err, "run \"%s\" has no speed and distance to plot", run->name);
	return ps_series_plot(b, run, ys, run_series_find(run, "e_b") ? 2 : 1, "x",
	    sess_title(s), err);
}

/*
 * The live view's `p` key: the figure of the run on display through plot.terminal,
 * plot.dir and plot.size as plot would, but nothing may reach the screen while
 * curses owns it: a text plot comes back in text (for the view to show), a file's
 * name and a window in where.
 */
int
plot_dash(struct session *s, const struct ev_run *run, int cols, int rows,
    struct ev_strbuf *text, char *where, size_t wn)
{
	struct ev_strbuf b = { 0 };
	struct plot_state *ps = gp_state(s);
	int ret, quiet = s->quiet, term = (int)par(&s->par, P_PLOT_TERMINAL);

	where[0] = '\0';
	if (dash_body(s, run, &b, &s->err) != 0) {
		sb_free(&b);
		return sess_fail(s);
	}
	s->quiet = 1;
	if (term == PC_PLOT_TERMINAL_PNG || term == PC_PLOT_TERMINAL_SVG ||
	    term == PC_PLOT_TERMINAL_PDF) {
		const char *dir = s->par.s[P_PLOT_DIR];
		char ext[16], *path;

		params_choice(P_PLOT_TERMINAL, term, ext, sizeof ext);
		if (dir == NULL || *dir == '\0')
			dir = ".";
		path = xasprintf("%s/dash-%s.%s", dir, run->name, ext);
		ret = make_dirs(dir) != 0 ? sess_error(s, "plot.dir %s: %s", dir,
		    strerror(errno)) : render(s, b.s, PLOT_FILE, path, 0, 0, NULL);
		if (ret == 0)
			snprintf(where, wn, "wrote %s", path);
		free(path);
	} else if (term == PC_PLOT_TERMINAL_WINDOW && !has_display())
		ret = sess_error(s, "plot.terminal is window, but there is no display; set "
		    "plot.terminal dumb or png");
	else if ((term == PC_PLOT_TERMINAL_WINDOW || (term == PC_PLOT_TERMINAL_AUTO &&
	    has_display())) && (ps->pid != 0 || gp_spawn(s, ps) == 0) &&
	    window_term(ps) != NULL) {
		ret = render(s, b.s, PLOT_WINDOW, NULL, 0, 0, NULL);
		if (ret == 0)
			snprintf(where, wn, "opened a gnuplot %s window", window_term(ps));
	} else {
		ret = render(s, b.s, PLOT_DUMB, NULL, cols < 40 ? 40 : cols, rows < 12 ? 12 : rows,
		    text);
		if (ret == 0)
			snprintf(where, wn, "text (plot.terminal %s); any key closes it",
			    term == PC_PLOT_TERMINAL_AUTO ? "auto, no display" : "dumb");
	}
	s->quiet = quiet;
	sb_free(&b);
	return ret;
}
