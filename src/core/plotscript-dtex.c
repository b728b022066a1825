/*
 * Plot recipes of the DTE extensions: v* against the auxiliary load (with the consumption
 * curves of Fig. 7.5's form), the reachability ("range anxiety") curve, and the
 * DTE scoreboard. Rows in ps_recipes (plotscript.c) point here.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dte.h"
#include "plotscript.h"

/* The series name of run r, or an error naming what makes it. */
static const struct ev_series *
want(const struct ev_run *r, const char *name, struct ev_err *err)
{
	const struct ev_series *s = run_series_find(r, name);

	if (s == NULL || s->n == 0) {
		ev_err_set(err, "run \"%s\" has no values of series \"%s\"", r->name, name);
		return NULL;
	}
	return s;
}

static void
put_str(struct ev_strbuf *b, const char *cmd, const char *text)
{
	sb_printf(b, "%s ", cmd);
	ps_quote(b, text);
	sb_append(b, "\n", 1);
}

static void
start(struct ev_strbuf *b)
{
	sb_printf(b, "set grid\nset key below horizontal\nset autoscale fix\n"
	    "set offsets 0, 0, graph 0.05, graph 0.05\n");
}

static void
titled(struct ev_strbuf *b, const char *t)
{
	sb_append(b, " title ", 7);
	ps_quote(b, t);
}

int
ps_rec_vstar(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4], *f[5];
	int k;

	if (!(c[0] = want(r, "aux", err)) || !(c[1] = want(r, "v_star", err)) ||
	    !(c[2] = want(r, "range", err)) || !(c[3] = want(r, "wh_per_km", err)))
		return -1;
	if (!(f[0] = want(r, "v", err)))
		return -1;
	for (k = 0; k < 4; k++) {
		char name[32];

		snprintf(name, sizeof name, "wh_per_km_%d", k);
		if (!(f[k + 1] = want(r, name, err)))
			return -1;
	}
	ps_datablock(b, "vstar", c, 4);
	ps_datablock(b, "cons", f, 5);
	{
		char *t = ps_title(r, "Range-optimal speed", context);

		sb_printf(b, "set multiplot layout 1,2 title ");
		ps_quote(b, t);
		sb_printf(b, "\n");
		free(t);
	}
	/* (a) Fig. 7.5's form: Wh/km against speed, one curve per load, v* marked. */
	start(b);
	put_str(b, "set title", "energy per km vs speed (Fig. 7.5)");
	put_str(b, "set xlabel", "v (km/h)");
	put_str(b, "set ylabel", "battery energy (Wh/km)");
	sb_printf(b, "set yrange [0:*]\nplot");
	for (k = 0; k < 4; k++) {
		char name[48], t[64];
		const struct ev_scalar *a;

		snprintf(name, sizeof name, "aux_%d_W", k);
		a = run_get(r, name);
		snprintf(t, sizeof t, "aux %g kW", a ? a->v / 1e3 : NAN);
		sb_printf(b, "%s $cons using 1:%d with lines lw 2", k ? ", \\\n" : "", k + 2);
		titled(b, t);
	}
	sb_printf(b, ", \\\n $vstar using 2:4 with lines dt 2 lc \"black\"");
	titled(b, "v*");
	sb_printf(b, "\n");
	/* (b) v* and the range at it against the auxiliary load. */
	start(b);
	sb_printf(b, "set yrange [*:*]\nset y2tics\nset ytics nomirror\n");
	put_str(b, "set title", "v* and range vs auxiliary load");
	put_str(b, "set xlabel", "auxiliary load (kW)");
	put_str(b, "set ylabel", "v* (km/h)");
	put_str(b, "set y2label", "range at v* (km)");
	sb_printf(b, "plot $vstar using 1:2 with linespoints lw 2");
	titled(b, "v*");
	sb_printf(b, ", $vstar using 1:3 axes x1y2 with lines lw 2");
	titled(b, "range");
	sb_printf(b, "\nunset multiplot\n");
	return 0;
}

/* The "range anxiety curve": P(arrive) against distance with its 95 % band. */
int
ps_rec_reach(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	const struct ev_series *c[4];
	const struct ev_scalar *d = run_get(r, "dist_km"), *p = run_get(r, "reach_prob");
	const struct ev_scalar *x = run_get(r, "arrive_pct");
	char *t, what[96];

	if (!(c[0] = want(r, "d", err)) || !(c[1] = want(r, "prob", err)) ||
	    !(c[2] = want(r, "prob_lo", err)) || !(c[3] = want(r, "prob_hi", err)))
		return -1;
	ps_datablock(b, "reach", c, 4);
	start(b);
	snprintf(what, sizeof what, "Probability of arriving with >= %g %% left",
	    x ? x->v : 0);
	t = ps_title(r, what, context);
	put_str(b, "set title", t);
	free(t);
	put_str(b, "set xlabel", "distance (km)");
	put_str(b, "set ylabel", "probability");
	sb_printf(b, "set yrange [0:1.05]\n");
	if (d && p) {
		sb_printf(b, "set arrow 1 from %.17g, graph 0 to %.17g, graph 1 nohead dt 2\n", d->v,
		    d->v);
		snprintf(what, sizeof what, "%g km: %.3f", d->v, p->v);
		sb_printf(b, "set label 1 ");
		ps_quote(b, what);
		sb_printf(b, " at %.17g, %.17g offset character 1, character 1\n", d->v, p->v);
	}
	sb_printf(b, "plot $reach using 1:3:4 with filledcurves fillcolor \"#dde6f0\" "
	    "fillstyle solid 1.0 noborder");
	titled(b, "95 % interval");
	sb_printf(b, ", \\\n $reach using 1:2 with lines lw 3 lc \"black\"");
	titled(b, "P(arrive)");
	sb_printf(b, "\n");
	return 0;
}

/* The scoreboard: the MAE by third, |key-on| and worst end per estimator, as bars. */
int
ps_rec_score(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	static const char *const cols[] = { "estimator", "keyon_abs_mean", "mae_start",
	    "mae_middle", "mae_end", "worst_end_mean", "rank" };
	static const char *const title[] = { "", "|key-on|", "MAE start", "MAE middle",
	    "MAE end", "worst end", "" };
	const struct ev_series *c[7];
	char *t;
	size_t i, k;

	for (k = 0; k < 7; k++)
		if (!(c[k] = want(r, cols[k], err)))
			return -1;
	ps_datablock(b, "score", c, 7);
	start(b);
	t = ps_title(r, "DTE scoreboard", context);
	put_str(b, "set title", t);
	free(t);
	put_str(b, "set ylabel", "error (km)");
	sb_printf(b, "set style data histogram\nset style histogram clustered gap 1\n"
	    "set style fill solid 0.8 noborder\nset boxwidth 0.9\nset yrange [0:*]\n"
	    "set xtics (");
	/* The 1 km estimator's errors are huge: a log axis keeps the rest readable. */
	for (i = 0; i < c[0]->n; i++) {
		int e = (int)c[0]->v[i] - 1;
		char lab[64];

		snprintf(lab, sizeof lab, "%s", e >= 0 && e < DTE_NEST ? dte_est_name[e] : "?");
		sb_printf(b, "%s", i ? ", " : "");
		ps_quote(b, lab);
		sb_printf(b, " %zu", i);
	}
	sb_printf(b, ")\nset logscale y\nset yrange [0.1:*]\nplot");
	for (k = 1; k < 6; k++) {
		sb_printf(b, "%s $score using %zu", k > 1 ? "," : "", k + 1);
		titled(b, title[k]);
	}
	sb_printf(b, "\n");
	return 0;
}

/* Offline versus adaptive regression as discharges accumulate (dte adapt). */
int
ps_rec_adapt(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err)
{
	static const char *const cols[] = { "discharge", "keyon_abs_offline", "keyon_abs_adapt",
	    "mae_offline", "mae_adapt", "confidence" };
	const struct ev_series *c[6];
	char *t;
	size_t k;

	for (k = 0; k < 6; k++)
		if (!(c[k] = want(r, cols[k], err)))
			return -1;
	ps_datablock(b, "adapt", c, 6);
	start(b);
	t = ps_title(r, "Offline vs adaptive regression", context);
	put_str(b, "set title", t);
	free(t);
	put_str(b, "set xlabel", "discharges driven");
	put_str(b, "set ylabel", "error (km)");
	put_str(b, "set y2label", "confidence (%)");
	sb_printf(b, "set yrange [0:*]\nset y2range [0:100]\nset y2tics\nset ytics nomirror\n"
	    ""
	    "plot $adapt using 1:2 with linespoints lw 2");
	titled(b, "|key-on| offline");
	sb_printf(b, ", $adapt using 1:3 with linespoints lw 2");
	titled(b, "|key-on| adaptive");
	sb_printf(b, ", $adapt using 1:4 with lines dt 2 lw 2");
	titled(b, "MAE offline");
	sb_printf(b, ", $adapt using 1:5 with lines dt 2 lw 2");
	titled(b, "MAE adaptive");
	sb_printf(b, ", $adapt using 1:6 axes x1y2 with lines lc \"gray\"");
	titled(b, "confidence");
	sb_printf(b, "\n");
	return 0;
}
