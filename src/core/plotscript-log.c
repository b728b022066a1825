/* The recipe of run log: logged and modelled battery power, and their energies. */
#include "plotscript.h"

int
ps_rec_logpower(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	/* kW on the left axis, kWh on the right: ps_series_plot puts a second unit there. */
	static const char *const ys[] = { "p_b_log", "p_b", "e_b_log", "e_b" };

	return ps_series_plot(b, r, ys, 4, "t", context, err);
}
