/*
 * The live DTE dashboard: ncurses drawing of the frames of src/core/dashframe.c.
 * It owns the terminal only between newterm() and endwin(), restores it on q, on
 * errors and on SIGINT/SIGTERM (handlers only set a flag), and never writes to
 * stdout or stderr while curses is active.
 */
#include <curses.h>
#include <langinfo.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cancel.h"
#include "dash.h"
#include "dashframe.h"
#include "err.h"
#include "plot.h"
#include "clock.h"

#define MIN_W 80
#define MIN_H 24


/* Ctrl-C or SIGTERM closes the dashboard (and stops a plot it is making). */
static void
on_stop(int sig)
{
	(void)sig;
	ev_cancel();
}

enum { C_TITLE = 1, C_TRUE, C_EST, C_GOOD, C_BAD, C_REGEN, C_DIM };

static int colour;
static int utf8;	/* the locale's characters are UTF-8: braille cells for the chart */

static void
style_on(int pair, int fallback)
{
	if (colour)
		attron(COLOR_PAIR(pair));
	else if (fallback)
		attron(fallback);
}

static void
style_off(int pair, int fallback)
{
	if (colour)
		attroff(COLOR_PAIR(pair));
	else if (fallback)
		attroff(fallback);
}

/* A horizontal bar of width w for value in [lo, hi]; negative part shown with '<'. */
static void
bar(int y, int x, int w, double value, double lo, double hi)
{
	int i, zero = (int)lround(-lo / (hi - lo) * w), pos;

	if (!isfinite(value))
		value = 0;
	pos = (int)lround((value - lo) / (hi - lo) * w);
	if (pos < 0)
		pos = 0;
	if (pos > w)
		pos = w;
	mvaddch(y, x, '[');
	for (i = 0; i < w; i++) {
		int fill = (i >= zero && i < pos) || (i < zero && i >= pos);

		if (fill && i < zero)
			style_on(C_REGEN, A_BOLD);
		addch(fill ? (i < zero ? '<' : '#') : ' ');
		if (fill && i < zero)
			style_off(C_REGEN, A_BOLD);
	}
	addch(']');
}

static void
draw_gauges(const struct dash_frame *f, int y, int w)
{
	int bw = w - 27 > 10 ? w - 27 : 10;	/* bars fill what the labels leave */

	mvprintw(y, 1, "speed      %7.1f km/h ", f->v_kmh);
	bar(y, 25, bw, f->v_kmh, 0, 160);
	mvprintw(y + 1, 1, "battery    %7.1f kW   ", f->p_b_kw);
	bar(y + 1, 25, bw, f->p_b_kw, -40, 100);
	if (isfinite(f->soc_pct)) {
		mvprintw(y + 2, 1, "SOC        %7.1f %%    ", f->soc_pct);
		bar(y + 2, 25, bw, f->soc_pct, 0, 100);
	}
	if (isfinite(f->e_rem_kwh))
		mvprintw(y + 3, 1, "energy     %7.2f kWh used, %.2f kWh left", f->e_used_kwh,
		    f->e_rem_kwh);
	else if (isfinite(f->e_used_kwh))
		mvprintw(y + 3, 1, "energy     %7.3f kWh used", f->e_used_kwh);
	mvprintw(y + 4, 1, "distance   %7.2f km   time %02d:%02d:%02d", f->x_km,
	    (int)(f->t_s / 3600), (int)fmod(f->t_s / 60, 60), (int)fmod(f->t_s, 60));
	if (isfinite(f->temp_c))
		mvprintw(y + 5, 1, "ambient    %7.1f degC aux %5.2f kW", f->temp_c,
		    isfinite(f->p_aux_kw) ? f->p_aux_kw : 0);
	if (f->mode >= 0)
		mvprintw(y + 6, 1, "mode  %-14s  %s", dash_mode_name(f->mode),
		    dash_segment_name(f->segment));
}

/* A number, or "-" when the run has no such series. */
static void
num_or_dash(int y, int x, const char *label, double v, const char *unit)
{
	if (isfinite(v))
		mvprintw(y, x, "%-14s %9.1f %s", label, v, unit);
	else
		mvprintw(y, x, "%-14s %9s", label, "-");
}

/* The right-hand panel for a Part I run: the electrical operating point. */
static void
draw_operating_point(const struct dash_frame *f, int y, int x)
{
	num_or_dash(y, x, "motor current", f->i_m_a, "A");
	num_or_dash(y + 1, x, "batt. current", f->i_b_a, "A");
	num_or_dash(y + 2, x, "batt. voltage", f->v_b_v, "V");
	num_or_dash(y + 3, x, "elevation", f->elev_m, "m");
	if (f->limit >= 1 && f->limit <= 4) {
		style_on(f->limit == 2 ? C_BAD : C_GOOD, A_BOLD);
		mvprintw(y + 5, x, "%s", f->limit == 1 ? "current-limited (2.34)" :
		    f->limit == 3 ? "power-limited (p_motor_max)" : f->limit == 4 ?
		    "speed-limited (motor_rpm_max)" : "voltage-limited (2.35)");
		style_off(f->limit == 2 ? C_BAD : C_GOOD, A_BOLD);
	}
}

static void
draw_estimators(const struct dash_frame *f, int y, int x)
{
	int i;

	style_on(C_TRUE, A_BOLD);
	mvprintw(y, x, "* %-10s %6.1f km", "true DTE", f->dte_true_km);
	style_off(C_TRUE, A_BOLD);
	/*
	 * The units in the header, not in every row, so that a row with the adaptive
	 * regression's confidence (32 columns) fits beside the gauges at 80 columns.
	 */
	mvprintw(y + 1, x, "  %-10s %6s %7s", "estimator", "DTE km", "err km");
	for (i = 0; i < f->nest; i++)
		if (isfinite(f->conf_pct[i])) {
			printw(" conf");
			break;
		}
	for (i = 0; i < f->nest; i++) {
		int bad = fabs(f->err_km[i]) > 10;

		if (!f->shown[i])
			style_on(C_DIM, A_DIM);
		mvprintw(y + 2 + i, x, "%c %-10s %6.1f ", '1' + i, f->label[i], f->dte_km[i]);
		if (f->shown[i])
			style_on(bad ? C_BAD : C_GOOD, bad ? A_STANDOUT : 0);
		printw("%+7.1f", f->err_km[i]);
		if (f->shown[i])
			style_off(bad ? C_BAD : C_GOOD, bad ? A_STANDOUT : 0);
		if (isfinite(f->conf_pct[i]))
			printw(" %3.0f%%", f->conf_pct[i]);
		if (!f->shown[i])
			style_off(C_DIM, A_DIM);
	}
}

static void
draw_chart(const struct dash_model *m, int y, int h, int w)
{
	char *cells;
	unsigned char *dots = NULL;
	double xmax, ymax;
	int r, c, cw = w - 8;

	if (h < 3 || cw < 10)
		return;
	cells = malloc((size_t)cw * (size_t)h);
	if (cells == NULL)
		return;
	dash_chart(m, cw, h, cells, &xmax, &ymax);
	if (utf8 && (dots = malloc((size_t)cw * (size_t)h)) != NULL)
		dash_chart_dots(m, cw, h, xmax, ymax, dots);
	for (r = 0; r < h; r++) {
		if (r == 0)
			mvprintw(y + r, 0, "%5.0f |", ymax);
		else if (r == h - 1)
			mvprintw(y + r, 0, "%5.0f |", 0.0);
		else
			mvprintw(y + r, 0, "      |");
		for (c = 0; c < cw; c++) {
			char ch = cells[r * cw + c];

			if (dots != NULL && dots[r * cw + c] && (ch == '*' || ch == '.')) {
				/* The true curve at 2 x 4 dots a cell: U+2800 + pattern in UTF-8. */
				char u[4] = { (char)0xe2, (char)(0xa0 | (dots[r * cw + c] >> 6)),
				    (char)(0x80 | (dots[r * cw + c] & 0x3f)), 0 };

				style_on(C_TRUE, A_BOLD);
				addstr(u);
				style_off(C_TRUE, A_BOLD);
			} else if (ch == '*') {
				style_on(C_TRUE, A_BOLD);
				addch('*');
				style_off(C_TRUE, A_BOLD);
			} else if (ch == '^') {
				style_on(C_BAD, A_BOLD);
				addch('^');
				style_off(C_BAD, A_BOLD);
			} else if (ch != '.') {
				style_on(C_EST, 0);
				addch((chtype)ch);
				style_off(C_EST, 0);
			} else
				addch(' ');
		}
	}
	{
		/* The x axis: 0, the distance's name and unit centred, the end right-aligned. */
		char end[32];
		int n = snprintf(end, sizeof end, "%.3g km", xmax);

		free(dots);
	free(cells);
	mvprintw(y + h, 0, "%-*s", w - 1, "      0");
		mvprintw(y + h, 6 + (cw - 13) / 2, "distance (km)");
		mvprintw(y + h, w - 1 - n > 8 ? w - 1 - n : 8, "%s", end);
	}
	/* Cut to the width: a wrapped line would overwrite the chart's first row. */
	if (m->dte) {
		char head[128];

		snprintf(head, sizeof head, "DTE (km) versus distance: %s true DTE, 1-%d "
		    "estimators, ^ above the scale", utf8 ? "\xe2\xa0\xb6" : "*", m->nest);
		/* %.*s counts bytes: the braille sign is 3 bytes, 1 column. */
		mvprintw(y - 1, 0, "%.*s", w - 1 > 0 ? w - 1 + (utf8 ? 2 : 0) : 0, head);
	} else
		mvprintw(y - 1, 0, "%.*s", w - 1 > 0 ? w - 1 + (utf8 ? 2 : 0) : 0, utf8 ?
		    "speed (km/h) versus distance (\xe2\xa0\xb6)" : "speed (km/h) versus distance (*)");
}

/*
 * Asks the terminal its size every frame: KEY_RESIZE depends on who owns SIGWINCH,
 * and one ioctl per frame costs nothing.
 */
static void
follow_resize(void)
{
	struct winsize ws;

	if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0 &&
	    (ws.ws_row != LINES || ws.ws_col != COLS)) {
		resize_term(ws.ws_row, ws.ws_col);
		/*
		 * The terminal has reflowed (or cut) what was on it, so curses' idea of
		 * the screen is wrong: repaint every cell rather than the differences.
		 */
		clearok(curscr, TRUE);
	}
}

/* What the a key now shows: "showing all 6 estimators", "showing 5 regression only". */
static void
shown_message(const struct dash_model *m, char *msg, size_t n)
{
	int i;

	if (m->shown_set == 0) {
		snprintf(msg, n, "showing all %d estimators (a: next)", m->nest);
		return;
	}
	for (i = 0; i < m->nest && !((m->shown >> i) & 1); i++)
		;
	snprintf(msg, n, "showing estimator %d, %s, only (a: next)", i + 1,
	    i < m->nest ? m->est[i].label : "?");
}

/* The keys; those marked 1 only in a DTE view (a run view has no estimators). */
static const struct {
	const char *line;
	int dte_only;
} help_lines[] = {
	{ "space   pause / resume", 0 },
	{ "n  ->   one step", 0 },
	{ "N       one kilometre", 0 },
	{ "+ -     time scale (1x ... 1000x)", 0 },
	{ "a       cycle the estimators shown", 1 },
	{ "p       plot the run (plot.terminal, plot.dir)", 0 },
	{ "?       this help", 0 },
	{ "q       back to the prompt (the run is kept)", 0 },
};

static void
draw_help(int dte)
{
	int i, k, n = 0, nl = (int)(sizeof help_lines / sizeof help_lines[0]);
	int y, x = (COLS - 50) / 2;

	for (i = 0; i < nl; i++)
		n += dte || !help_lines[i].dte_only;
	y = (LINES - n - 4) / 2;
	for (i = -1; i <= n + 1; i++)
		mvprintw(y + 1 + i, x, "%-50s", "");
	style_on(C_TITLE, A_REVERSE);
	mvprintw(y, x, "%-50s", " keys");
	style_off(C_TITLE, A_REVERSE);
	for (i = k = 0; i < nl; i++)
		if (dte || !help_lines[i].dte_only)
			mvprintw(y + 2 + k++, x + 2, "%s", help_lines[i].line);
}

/* A text plot over the view (the p key on the dumb terminal) until a key. */
static void
draw_text_plot(const char *text)
{
	int y = 1;
	const char *p = text, *eol;

	while (*p && y < LINES - 1) {
		eol = strchr(p, '\n');
		if (eol == NULL)
			eol = p + strlen(p);
		mvprintw(y++, 0, "%-*.*s", COLS, (int)(eol - p < COLS ? eol - p : COLS), p);
		p = *eol ? eol + 1 : eol;
	}
	while (y < LINES - 1)
		mvprintw(y++, 0, "%-*s", COLS, "");
}

static void
draw(struct session *s, const struct dash_model *m, const char *msg,
    const char *plot_text)
{
	struct dash_frame f;
	int chart_y = 11, left;
	char *title, *name;

	erase();
	if (COLS < MIN_W || LINES < MIN_H) {
		/* Short lines: the terminal may be narrower than the sentence. */
		mvprintw(0, 0, "terminal too small: %dx%d", COLS, LINES);
		mvprintw(1, 0, "the dashboard needs %dx%d:", MIN_W, MIN_H);
		mvprintw(2, 0, "enlarge it, or press q");
		refresh();
		return;
	}
	dash_frame_at(m, &f);
	style_on(C_TITLE, A_REVERSE);
	mvprintw(0, 0, "%-*s", COLS, "");
	/* The title and run name may come from file names: never raw ESC or BEL. */
	title = ev_escape_ctrl(sess_title(s), 0);
	name = ev_escape_ctrl(m->run->name, 0);
	mvprintw(0, 1, "evbench live %s  %s  run %s   x%g%s%s", m->dte ? "DTE" : "run",
	    title, name, f.scale, f.paused ? "  [paused]" : "",
	    f.done ? (m->dte ? "  [end of discharge]" : "  [end of run]") : "");
	free(title);
	free(name);
	style_off(C_TITLE, A_REVERSE);
	/* Gauges on the left 58 %, estimators beside them: 46 + 34 columns at 80. */
	left = COLS * 58 / 100;
	draw_gauges(&f, 2, left);
	if (m->dte)
		draw_estimators(&f, 2, left + 1);
	else
		draw_operating_point(&f, 2, left + 1);
	draw_chart(m, chart_y, LINES - chart_y - 2, COLS);
	if (plot_text != NULL)
		draw_text_plot(plot_text);
	if (msg && *msg && (int)strlen(msg) > COLS - 1) {
		/* A long message (a plot error) takes the chart's axis line too. */
		int cut = COLS - 1;

		while (cut > COLS / 2 && msg[cut] != ' ')
			cut--;
		if (msg[cut] != ' ')
			cut = COLS - 1;
		mvprintw(LINES - 2, 0, "%-*.*s", COLS - 1, cut, msg);
		msg += cut + (msg[cut] == ' ');
	}
	mvprintw(LINES - 1, 0, "%-*.*s", COLS - 1, COLS - 1, msg && *msg ? msg : m->dte ?
	    "space pause  n step  N +1 km  +/- speed  a estimators  p plot  ? help  q quit" :
	    "space pause  n step  N +1 km  +/- speed  p plot  ? help  q quit");
	if (m->help)
		draw_help(m->dte);
	refresh();
}

int
dash_check_terminal(struct session *s)
{
	const char *term = getenv("TERM");

	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))
		return sess_error(s, "the live view needs a terminal (standard input and output); "
		    "use dte run for a non-interactive discharge");
	if (term == NULL || *term == '\0' || strcmp(term, "dumb") == 0)
		return sess_error(s, "the live view needs a capable terminal (TERM is %s); "
		    "use dte run instead", term && *term ? term : "unset");
	return 0;
}

int
dash_run(struct session *s, const struct ev_run *run, double scale)
{
	struct sigaction sa, old_int, old_term, old_winch;
	struct dash_model m;
	SCREEN *scr;
	const char *term = getenv("TERM");
	char msg[200] = "";
	struct ev_strbuf plot_text = { 0 };
	double last;

	if (dash_check_terminal(s) != 0)
		return -1;
	if (dash_model_init(&m, run, &s->err) != 0)
		return sess_fail(s);
	if (scale > 0)
		m.scale = scale;
	fflush(stdout);
	/*
	 * ncurses installs its own SIGWINCH handler (and so reports KEY_RESIZE) only
	 * over the default disposition: lift the REPL's handler while the view runs.
	 */
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = SIG_DFL;
	sigaction(SIGWINCH, &sa, &old_winch);
	scr = newterm(NULL, stdout, stdin);
	if (scr == NULL) {
		sigaction(SIGWINCH, &old_winch, NULL);
		return sess_error(s, "cannot start the terminal (TERM=%s)", term);
	}
	set_term(scr);
	cbreak();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	intrflush(stdscr, FALSE);
	curs_set(0);
	timeout(33);
	colour = has_colors() && getenv("NO_COLOR") == NULL;
	utf8 = strcmp(nl_langinfo(CODESET), "UTF-8") == 0;
	if (colour) {
		start_color();
		use_default_colors();
		init_pair(C_TITLE, COLOR_BLACK, COLOR_CYAN);
		init_pair(C_TRUE, COLOR_YELLOW, -1);
		init_pair(C_EST, COLOR_CYAN, -1);
		init_pair(C_GOOD, COLOR_GREEN, -1);
		init_pair(C_BAD, COLOR_RED, -1);
		init_pair(C_REGEN, COLOR_GREEN, -1);
		init_pair(C_DIM, COLOR_BLUE, -1);
	}
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_stop;
	ev_cancel_reset();
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);
	last = ev_clock_s();
	for (;;) {
		double t;
		int ch;

		follow_resize();
		draw(s, &m, msg, plot_text.n ? plot_text.s : NULL);
		ch = getch();
		t = ev_clock_s();
		dash_model_advance(&m, t - last);
		last = t;
		if (ev_cancelled())
			break;
		if (ch == KEY_RESIZE)
			clearok(curscr, TRUE);
		if (ch == ERR || ch == KEY_RESIZE)
			continue;
		msg[0] = '\0';
		if (plot_text.n) {
			/* Any key closes the text plot; q still leaves. */
			plot_text.n = 0;
			if (ch != 'q' && ch != 'Q')
				continue;
		}
		if (ch == 'q' || ch == 'Q')
			break;
		switch (ch) {
		case ' ':
			m.paused = !m.paused;
			break;
		case 'n':
		case KEY_RIGHT:
			dash_model_step(&m);
			break;
		case 'N':
			dash_model_step_km(&m, 1);
			break;
		case '+':
		case '=':
			dash_model_rescale(&m, 1);
			break;
		case '-':
			dash_model_rescale(&m, -1);
			break;
		case 'a':
			if (!m.dte) {
				snprintf(msg, sizeof msg, "a run view has no estimators (a is for "
				    "dte live)");
				break;
			}
			dash_model_cycle_shown(&m);
			shown_message(&m, msg, sizeof msg);
			break;
		case '?':
		case 'h':
			m.help = !m.help;
			break;
		case 'p': {
			char where[140];

			plot_text.n = 0;
			if (plot_dash(s, run, COLS, LINES - 2, &plot_text, where, sizeof where) != 0)
				snprintf(msg, sizeof msg, "plot: %.150s", s->errbuf);
			else
				snprintf(msg, sizeof msg, "plot %.40s: %s", run->name, where);
			break;
		}
		default:
			snprintf(msg, sizeof msg, "unknown key (press ? for help)");
		}
	}
	endwin();
	delscreen(scr);
	sb_free(&plot_text);
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
	sigaction(SIGWINCH, &old_winch, NULL);
	ev_cancel_reset();	/* the stop closed the dashboard; the session goes on */
	return 0;
}
