/*
 * The progress line of long commands: "dte study: 1200/4000 discharges (30 %),
 * about 4 s left" on standard error, rewritten in place ("\r", erase to end of
 * line), and erased when the work is over. Only when standard error is a terminal
 * (not in scripts without one, not in pipes), first after DELAY_S, so short commands
 * show nothing, then at most every PERIOD_S. The front end has one standard error,
 * so the line's state is this module's.
 */
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "statusline.h"
#include "clock.h"

#define DELAY_S 0.5	/* no line for work shorter than this */
#define PERIOD_S 0.25	/* at most four redraws a second */

static struct {
	int tty;		/* standard error is a terminal (checked per phase) */
	int shown;		/* a line is on the screen */
	int cols;
	double t0, last;	/* phase start, last redraw (monotonic seconds) */
} sl;

/* "about 4 s left", "about 2 min 05 s left", "about 1 h 20 min left". */
static void
format_left(char *buf, size_t n, double s)
{
	long t = (long)(s + 0.5);

	if (t < 1)
		snprintf(buf, n, "under 1 s left");
	else if (t < 60)
		snprintf(buf, n, "about %ld s left", t);
	else if (t < 3600)
		snprintf(buf, n, "about %ld min %02ld s left", t / 60, t % 60);
	else
		snprintf(buf, n, "about %ld h %02ld min left", t / 3600, t / 60 % 60);
}

static void
erase(void)
{
	if (sl.shown) {
		fputs("\r\033[K", stderr);
		fflush(stderr);
		sl.shown = 0;
	}
}

static void
phase_start(void)
{
	struct winsize ws;

	erase();
	sl.tty = isatty(STDERR_FILENO);
	sl.cols = sl.tty && ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ?
	    ws.ws_col : 80;
	sl.t0 = ev_clock_s();
	sl.last = 0;
}

void
statusline_progress(struct session *s, const char *label, const char *unit,
    uint64_t done, uint64_t total)
{
	char line[256], left[48];
	double t, el;
	int n;

	(void)s;
	if (unit == NULL) {
		erase();
		return;
	}
	if (done == 0) {
		phase_start();
		return;
	}
	if (!sl.tty || (t = ev_clock_s()) - sl.t0 < DELAY_S || t - sl.last < PERIOD_S)
		return;
	sl.last = t;
	el = t - sl.t0;
	if (total > 0 && done <= total) {
		format_left(left, sizeof left, el * (double)(total - done) / (double)done);
		n = snprintf(line, sizeof line, "%s: %llu/%llu %s (%d %%), %s", label,
		    (unsigned long long)done, (unsigned long long)total, unit,
		    (int)(100.0 * (double)done / (double)total), left);
	} else
		n = snprintf(line, sizeof line, "%s: %llu %s", label, (unsigned long long)done,
		    unit);
	/* One line: never let it wrap, or "\r" would no longer reach its start. */
	if (n >= sl.cols)
		line[sl.cols > 1 ? sl.cols - 1 : 0] = '\0';
	fprintf(stderr, "\r%s\033[K", line);
	fflush(stderr);
	sl.shown = 1;
}
