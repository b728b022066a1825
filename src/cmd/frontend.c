/* The command layer's calls to its front end, refused when there is none. */
#include <stdio.h>

#include "frontend.h"
#include "progress.h"

int
sess_plot(struct session *s, const char *script, const char *file, const char *name)
{
	if (s->fe == NULL || s->fe->plot == NULL)
		return sess_error(s, "plots need a front end that can run gnuplot (this "
		    "program has none)");
	return s->fe->plot(s, script, file, name);
}

int
sess_plot_text(struct session *s, const char *script, int cols, int rows,
    struct ev_strbuf *out)
{
	if (s->fe == NULL || s->fe->plot_text == NULL)
		return sess_error(s, "text plots need a front end that can run gnuplot (this "
		    "program has none)");
	return s->fe->plot_text(s, script, cols, rows, out);
}

int
sess_live_ready(struct session *s)
{
	if (s->fe == NULL || s->fe->live_ready == NULL || s->fe->live == NULL)
		return sess_error(s, "the live view needs the terminal front end (this program "
		    "has none)");
	return s->fe->live_ready(s);
}

int
sess_live(struct session *s, const struct ev_run *run, double scale)
{
	int rc;

	if (s->fe == NULL || s->fe->live == NULL)
		return sess_error(s, "the live view needs the terminal front end (this program "
		    "has none)");
	/* The view owns the screen: no progress line under or after it. */
	if (s->progress_on && s->fe->progress != NULL)
		s->fe->progress(s, s->progress_label, NULL, 0, 0);
	s->progress_hold++;
	rc = s->fe->live(s, run, scale);
	s->progress_hold--;
	return rc;
}

/* The core's progress sink: hands the counts to the front end. */
static void
progress_forward(void *arg, const char *unit, uint64_t done, uint64_t total)
{
	struct session *s = arg;

	if (s->progress_hold == 0)
		s->fe->progress(s, s->progress_label, unit, done, total);
}

int
sess_progress_start(struct session *s, const char *label)
{
	if (s->progress_on || s->quiet || s->fe == NULL || s->fe->progress == NULL)
		return 0;
	snprintf(s->progress_label, sizeof s->progress_label, "%s", label);
	s->progress_on = 1;
	ev_progress_sink(progress_forward, s);
	return 1;
}

void
sess_progress_stop(struct session *s)
{
	if (!s->progress_on)
		return;
	ev_progress_sink(NULL, NULL);
	s->fe->progress(s, s->progress_label, NULL, 0, 0);
	s->progress_on = 0;
}
