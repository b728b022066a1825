/* Recipes of the Part I runs: full throttle (Fig. 2.8), energy bounds (Fig. 2.12). */
#include <math.h>
#include <stdlib.h>

#include "plotscript.h"
#include "plotscript-internal.h"

/* Power available from the motor and drag power vs speed; speed vs time (Fig. 2.8). */
int
ps_rec_fullthrottle(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *cv, *pm, *pd, *t, *v;
	const struct ev_series *c1[3], *c2[2];

	if (!(cv = ps_need(r, "curve_v", err)) || !(pm = ps_need(r, "curve_p_motor", err)) ||
	    !(pd = ps_need(r, "curve_p_drag", err)) || !(t = ps_need(r, "t", err)) ||
	    !(v = ps_need(r, "v", err)))
		return -1;
	if (ps_same_length(r, cv, pm, err) || ps_same_length(r, cv, pd, err) ||
	    ps_same_length(r, t, v, err))
		return -1;
	c1[0] = cv, c1[1] = pm, c1[2] = pd;
	c2[0] = t, c2[1] = v;
	ps_datablock(b, "curve", c1, 3);
	ps_datablock(b, "run", c2, 2);
	{
		char *title = ps_title(r, "Full throttle", context);

		sb_printf(b, "set multiplot layout 1,2 title ");
		ps_quote(b, title);
		sb_printf(b, "\n");
		free(title);
	}
	ps_preamble(b);
	ps_cmd_str(b, "set title", "Power vs speed");
	ps_set_label(b, "x", cv);
	ps_label_unit(b, "y", "power", pm->unit);
	sb_printf(b, "plot $curve using 1:2 with lines lw 2");
	ps_elem_title(b, "available motor power");
	sb_printf(b, ", $curve using 1:3 with lines lw 2");
	ps_elem_title(b, "drag power");
	sb_printf(b, "\n");
	ps_cmd_str(b, "set title", "Speed vs time");
	ps_set_label(b, "x", t);
	ps_set_label(b, "y", v);
	sb_printf(b, "plot $run using 1:2 with lines lw 2");
	ps_elem_title(b, "speed");
	sb_printf(b, "\nunset multiplot\n");
	return 0;
}

/* Cumulative energy: constant-speed lower and constant-power upper bound (Fig. 2.12). */
int
ps_rec_energy(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4];
	const char *names[] = { "x", "e_low", "e_high", "e_mean" };
	const struct ev_scalar *pack = run_get(r, "pack_energy_kWh");
	int i;

	for (i = 0; i < 4; i++) {
		if (!(c[i] = ps_need(r, names[i], err)))
			return -1;
		if (i > 0 && ps_same_length(r, c[0], c[i], err))
			return -1;
	}
	ps_datablock(b, "energy", c, 4);
	ps_preamble(b);
	ps_set_title(b, r, "Energy bounds", context);
	ps_set_label(b, "x", c[0]);
	ps_label_unit(b, "y", "battery energy used", c[1]->unit);
	sb_printf(b, "plot $energy using 1:2:3 with filledcurves fillcolor \"#d0d8e8\" fillstyle solid 1.0 noborder");
	ps_elem_title(b, "bounds");
	sb_printf(b, ", \\\n $energy using 1:2 with lines lw 2");
	ps_elem_title(b, "lower bound (constant speed)");
	sb_printf(b, ", \\\n $energy using 1:3 with lines lw 2");
	ps_elem_title(b, "upper bound (constant power)");
	sb_printf(b, ", \\\n $energy using 1:4 with lines lw 2 dashtype 2");
	ps_elem_title(b, "mean");
	if (pack != NULL && isfinite(pack->v) && pack->v > 0 && ps_unit_eq(pack->unit, c[1]->unit)) {
		/* Where the bounds cross the pack's capacity the battery is empty. */
		char *t = xasprintf("pack capacity (%.3g %s)", pack->v, pack->unit);

		sb_printf(b, ", \\\n %.17g with lines lw 2 dashtype 3 lc \"#c00000\"", pack->v);
		ps_elem_title(b, t);
		free(t);
	}
	sb_printf(b, "\n");
	return 0;
}
