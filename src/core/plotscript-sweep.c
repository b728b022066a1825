/* The recipe of a parameter sweep: every varying result vs the swept parameter. */
#include <stdlib.h>

#include "plotscript.h"
#include "plotscript-internal.h"

#define SWEEP_MAX_PANELS 6

/*
 * The result columns of a sweep against the swept parameter (Fig. 2.9b-c): those
 * that vary, at most six panels so each stays readable; the title says how many
 * more there are (plot NAME vs PARAM from the run shows any of them).
 */
int
ps_rec_sweep(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series **c;
	const struct ev_scalar *sc;
	size_t i, rows, cols, np = 0, nvary = 0;
	char *title, *what;

	if (r->nse < 2)
		return ev_err_set(err, "sweep run \"%s\" has no result columns", r->name);
	if ((sc = run_get(r, "swept_params")) != NULL && sc->v == 2)
		return ev_err_set(err, "run \"%s\" is a grid over %s and %s; plot RESULT vs "
		    "%s from %s draws one result (export writes it for a surface plot)", r->name,
		    r->se[0].name, r->se[1].name, r->se[0].name, r->name);
	c = xcalloc(r->nse, sizeof *c);
	c[0] = &r->se[0];
	for (i = 1; i < r->nse; i++) {
		if (ps_same_length(r, c[0], &r->se[i], err)) {
			free(c);
			return -1;
		}
		if (!ps_varies(&r->se[i]))
			continue;
		nvary++;
		if (np < SWEEP_MAX_PANELS)
			c[++np] = &r->se[i];
	}
	if (np == 0) {
		/* Nothing varies: show the first result rather than nothing. */
		c[++np] = &r->se[1];
		nvary = 1;
	}
	ps_datablock(b, "sweep", c, np + 1);
	ps_layout(np, &rows, &cols);
	what = nvary > np ? xasprintf("Sweep of %s (%zu of %zu varying results)", c[0]->name,
	    np, nvary) : xasprintf("Sweep of %s", c[0]->name);
	title = ps_title(r, what, context);
	sb_printf(b, "set multiplot layout %zu,%zu title ", rows, cols);
	ps_quote(b, title);
	free(title);
	free(what);
	sb_printf(b, "\n");
	ps_preamble(b);
	sb_printf(b, "unset key\nunset ylabel\n");
	ps_set_label(b, "x", c[0]);
	for (i = 1; i <= np; i++) {
		char *l = ps_label(c[i]);

		/* The panel title names the result and its unit; no room for a y label. */
		ps_cmd_str(b, "set title", l);
		sb_printf(b, "plot $sweep using 1:%zu with linespoints lw 2 pt 7\n", i + 1);
		free(l);
	}
	sb_printf(b, "unset multiplot\n");
	free(c);
	return 0;
}
