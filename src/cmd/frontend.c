/* The command layer's calls to its front end, refused when there is none. */
#include "frontend.h"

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
	if (s->fe == NULL || s->fe->live == NULL)
		return sess_error(s, "the live view needs the terminal front end (this program "
		    "has none)");
	return s->fe->live(s, run, scale);
}
