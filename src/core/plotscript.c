/*
 * gnuplot script writing: quoting, datablocks, labels, the helpers the figure
 * scripts share, and the recipe table (the recipes are in plotscript-*.c).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plotscript.h"
#include "plotscript-internal.h"
#include "plotscript-lap.h"


/*
 * The one place a string becomes gnuplot text. gnuplot substitutes `command`
 * inside double-quoted strings (and runs it); inside single quotes nothing is
 * substituted and the only escape is '' for a quote, so every string is written
 * single-quoted. A line break would end the command, so control bytes (C0 and DEL)
 * become spaces: a label is still readable and no text can reach the next line.
 */
void
ps_quote(struct ev_strbuf *b, const char *s)
{
	sb_append(b, "'", 1);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '\'')
			sb_append(b, "''", 2);
		else if (c < 0x20 || c == 0x7f)
			sb_append(b, " ", 1);
		else
			sb_append(b, s, 1);
	}
	sb_append(b, "'", 1);
}

int
ps_has_ctrl(const char *s)
{
	for (; *s; s++)
		if ((unsigned char)*s < 0x20 || (unsigned char)*s == 0x7f)
			return 1;
	return 0;
}

int
ps_file_complete(const char *path, const char *ext, struct ev_err *err)
{
	static const unsigned char iend[12] = { 0, 0, 0, 0, 'I', 'E', 'N', 'D',
		0xae, 0x42, 0x60, 0x82 };
	unsigned char tail[1025];
	size_t n;
	long size;
	FILE *f = fopen(path, "rb");
	int ok;

	if (f == NULL)
		return ev_err_set(err, "gnuplot wrote nothing (%s)", strerror(errno));
	if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0) {
		fclose(f);
		return ev_err_set(err, "cannot read back the plot");
	}
	if (size == 0) {
		fclose(f);
		return ev_err_set(err, "gnuplot wrote nothing");
	}
	n = size > 1024 ? 1024 : (size_t)size;
	fseek(f, size - (long)n, SEEK_SET);
	n = fread(tail, 1, n, f);
	fclose(f);
	tail[n] = '\0';
	if (strcmp(ext, ".png") == 0)
		ok = n >= 12 && memcmp(tail + n - 12, iend, 12) == 0;
	else if (strcmp(ext, ".svg") == 0) {
		while (n > 0 && (tail[n - 1] == '\n' || tail[n - 1] == '\r' ||
		    tail[n - 1] == ' '))
			tail[--n] = '\0';
		ok = n >= 6 && memcmp(tail + n - 6, "</svg>", 6) == 0;
	} else if (strcmp(ext, ".pdf") == 0) {
		size_t i;

		for (ok = 0, i = 0; i + 5 <= n && !ok; i++)
			ok = memcmp(tail + i, "%%EOF", 5) == 0;
	} else
		ok = 1;
	return ok ? 0 : ev_err_set(err, "the %s file gnuplot wrote is truncated (no %s); "
	    "disk full or file size limit?", ext + 1, strcmp(ext, ".png") == 0 ? "IEND chunk" :
	    strcmp(ext, ".svg") == 0 ? "</svg>" : "%%EOF");
}

/* What the series of the runs are, in words, for axis labels and legends. */
static const struct {
	const char *name, *words;
} series_words[] = {
	{ "t", "time" }, { "v", "speed" }, { "x", "distance" }, { "d", "distance" },
	{ "a", "acceleration" }, { "elev", "elevation" }, { "soc", "state of charge" },
	{ "e_b", "battery energy used" }, { "p_b", "battery power" },
	{ "p_m", "motor power" }, { "p_wheel", "power at the wheel" },
	{ "p_drag", "drag power" }, { "i_b", "battery current" },
	{ "v_b", "battery voltage" }, { "i_m", "motor current" },
	{ "f_w", "force at the wheel" }, { "grade_deg", "grade" },
	{ "curve_v", "speed" }, { "curve_p_motor", "available motor power" },
	{ "curve_p_drag", "drag power" }, { "curve_p_wheel", "power at the wheel" },
	{ "e_low", "lower bound (constant speed)" },
	{ "e_high", "upper bound (constant power)" }, { "e_mean", "mean" },
	{ "v_limit", "corner limit" }, { "v_corner", "corner speed limit" },
	{ "dte_true", "true DTE" }, { "dte_1km", "1 km average" },
	{ "dte_running", "running average" }, { "dte_long", "long-term average" },
	{ "dte_blend", "blended" }, { "dte_regr", "regression" },
	{ "dte_adapt", "adaptive regression" },
	{ "e_pf", "error in future average power" }, { "e_dte", "DTE error" },
	{ "keyon_err_blend", "key-on error, blended" },
	{ "keyon_err_regr", "key-on error, regression" },
	{ "sprocket", "sprocket ratio" }, { "range", "range" }, { "v_star", "v*" },
	{ "wh_per_km", "energy per distance" }, { "aux", "auxiliary load" },
	{ "p_b_log", "logged battery power" },
	{ "e_b_log", "logged battery energy used" },
};

const char *
ps_words(const char *name)
{
	size_t i;

	for (i = 0; i < sizeof series_words / sizeof series_words[0]; i++)
		if (strcmp(series_words[i].name, name) == 0)
			return series_words[i].words;
	return NULL;
}

char *
ps_label(const struct ev_series *s)
{
	const char *w = ps_words(s->name);

	if (w == NULL)
		w = s->name;
	if (s->unit == NULL || s->unit[0] == '\0')
		return xstrdup(w);
	return xasprintf("%s (%s)", w, s->unit);
}

void
ps_put_num(struct ev_strbuf *b, double v)
{
	if (isfinite(v))
		sb_printf(b, "%.17g", v == 0 ? 0.0 : v);
	else
		sb_append(b, "NaN", 3);
}

void
ps_datablock(struct ev_strbuf *b, const char *name,
    const struct ev_series *const *cols, size_t ncols)
{
	size_t i, j, n = ncols > 0 ? cols[0]->n : 0;

	sb_printf(b, "$%s << EOD\n", name);
	for (i = 0; i < n; i++) {
		for (j = 0; j < ncols; j++) {
			if (j > 0)
				sb_append(b, " ", 1);
			ps_put_num(b, i < cols[j]->n ? cols[j]->v[i] : NAN);
		}
		sb_append(b, "\n", 1);
	}
	sb_append(b, "EOD\n", 4);
}

char *
ps_title(const struct ev_run *r, const char *what, const char *context)
{
	/* A run made by a command carries "vehicle, course" as its title. */
	const char *ctx = r->title != NULL && r->title[0] != '\0' &&
	    strcmp(r->title, r->kind) != 0 ? r->title : context;

	if (ctx == NULL || ctx[0] == '\0')
		return xasprintf("%s (run %s)", what, r->name);
	return xasprintf("%s: %s (run %s)", what, ctx, r->name);
}

/* ---- helpers for the plot scripts ---- */

void
ps_cmd_str(struct ev_strbuf *b, const char *cmd, const char *text)
{
	sb_printf(b, "%s ", cmd);
	ps_quote(b, text);
	sb_append(b, "\n", 1);
}

/*
 * The y labels (y2 may be NULL). Text terminals cannot rotate text, so on dumb the
 * labels go above the ends of the axes instead, where they stay readable.
 */
void
ps_ylabels(struct ev_strbuf *b, const char *y1, const char *y2)
{
	ps_cmd_str(b, "set ylabel", y1);
	if (y2 != NULL)
		ps_cmd_str(b, "set y2label", y2);
	else
		sb_printf(b, "unset y2label\n");
	sb_printf(b, "if (GPVAL_TERM eq \"dumb\") {\n  unset ylabel; unset y2label; "
	    "set title offset 0,1\n  set label 901 ");
	ps_quote(b, y1);
	sb_printf(b, " at graph 0, graph 1 offset character -3, character 1 left\n");
	if (y2 != NULL) {
		sb_printf(b, "  set label 902 ");
		ps_quote(b, y2);
		sb_printf(b, " at graph 1, graph 1 offset character 3, character 1 right\n");
	} else
		sb_printf(b, "  unset label 902\n");
	sb_printf(b, "}\n");
}

void
ps_set_label(struct ev_strbuf *b, const char *axis, const struct ev_series *s)
{
	char *l = ps_label(s);
	char *cmd = xasprintf("set %slabel", axis);

	if (strcmp(axis, "y") == 0)
		ps_ylabels(b, l, NULL);
	else
		ps_cmd_str(b, cmd, l);
	free(cmd);
	free(l);
}

/* "set ylabel "power (kW)"": a label of what is shown, with the unit. */
void
ps_label_unit(struct ev_strbuf *b, const char *axis, const char *what, const char *unit)
{
	char *l = unit != NULL && unit[0] ? xasprintf("%s (%s)", what, unit) : xstrdup(what);

	if (strcmp(axis, "y") == 0)
		ps_ylabels(b, l, NULL);
	else {
		sb_printf(b, "set %slabel ", axis);
		ps_quote(b, l);
		sb_append(b, "\n", 1);
	}
	free(l);
}

void
ps_set_title(struct ev_strbuf *b, const struct ev_run *r, const char *what,
    const char *context)
{
	char *t = ps_title(r, what, context);

	ps_cmd_str(b, "set title", t);
	free(t);
}

/* "lines title "v (km/h)"" as one plot element's title. */
void
ps_elem_title(struct ev_strbuf *b, const char *t)
{
	sb_append(b, " title ", 7);
	ps_quote(b, t);
}

const struct ev_series *
ps_need(const struct ev_run *r, const char *name, struct ev_err *err)
{
	const struct ev_series *s = run_series_find(r, name);

	if (s == NULL)
		ev_err_set(err, "run \"%s\" has no series \"%s\"", r->name, name);
	else if (s->n == 0) {
		ev_err_set(err, "series \"%s\" of run \"%s\" is empty", name, r->name);
		s = NULL;
	}
	return s;
}

int
ps_same_length(const struct ev_run *r, const struct ev_series *a, const struct ev_series *b,
    struct ev_err *err)
{
	if (a->n == b->n)
		return 0;
	return ev_err_set(err, "series %s (%zu values) and %s (%zu values) of run \"%s\" "
	    "differ in length; plot series of one table together", a->name, a->n,
	    b->name, b->n, r->name);
}

int
ps_unit_eq(const char *a, const char *b)
{
	return strcmp(a ? a : "", b ? b : "") == 0;
}

void
ps_preamble(struct ev_strbuf *b)
{
	sb_printf(b, "set grid\nset key below horizontal\nset autoscale fix\nset offsets 0, 0, graph 0.05, graph 0.05\n");
}

/* A multiplot grid big enough for n panels: rows and columns. */
void
ps_layout(size_t n, size_t *rows, size_t *cols)
{
	*cols = n <= 1 ? 1 : n <= 4 ? 2 : 3;
	*rows = (n + *cols - 1) / *cols;
}

int
ps_varies(const struct ev_series *s)
{
	double lo = s->n ? s->v[0] : 0, hi = lo;
	size_t i;

	for (i = 1; i < s->n; i++) {
		lo = fmin(lo, s->v[i]);
		hi = fmax(hi, s->v[i]);
	}
	return hi - lo > 1e-6 * fmax(fabs(lo), fabs(hi));
}

const struct ps_recipe ps_recipes[] = {
	{ "fullthrottle", "available motor power and drag power vs speed; speed vs time",
	    "fullthrottle", "run fullthrottle", ps_rec_fullthrottle },
	{ "energy", "cumulative energy bounds (constant speed, constant power) and mean vs distance",
	    "size", "course use tt-mountain; size 137 km/h", ps_rec_energy },
	{ "sweep", "every result column vs the swept parameter",
	    "sweep", "sweep sprocket 3 6 0.25 run fullthrottle", ps_rec_sweep },
	{ "profile", "generated speed profile, coloured by segment",
	    "profile", "markov build; generate 50 km", ps_rec_profile },
	{ "tpm", "transition probability matrices as heat maps",
	    "tpm", "markov build", ps_rec_tpm },
	{ "dte", "true DTE and every estimator vs distance",
	    "dte", "dte run", ps_rec_dte },
	{ "keyon", "histograms of the key-on errors, blended and regression",
	    "dtestudy", "dte study 200", ps_rec_keyon },
	{ "errcurve", "DTE error vs error in the future average power (eq. 7.15)",
	    "errcurve", "dte errcurve", ps_rec_errcurve },
	/* DTE extensions (plotscript-dtex.c) */
	{ "vstar", "energy per km vs speed at four loads (Fig. 7.5); v* and range vs auxiliary load",
	    "vstar", "vstar", ps_rec_vstar },
	{ "reach", "probability of arriving against distance, with its 95 % interval",
	    "reach", "reach 100 km", ps_rec_reach },
	{ "score", "the DTE scoreboard: |key-on|, MAE by third and worst end per estimator",
	    "dtescore", "dte score 200", ps_rec_score },
	{ "adapt", "offline vs adaptive regression error against discharges driven",
	    "dteadapt", "dte adapt 20 mass=2000kg", ps_rec_adapt },
	/* logged trips (plotscript-log.c) */
	{ "logpower", "logged and modelled battery power and cumulative energy vs time",
	    "log", "log load FILE; run log", ps_rec_logpower },
	/* lap simulation (plotscript-lap.c) */
	{ "lap", "lap speed and corner limit vs distance, with the elevation (Fig. 4.2)",
	    "lap", "lap", ps_rec_lap },
	{ "course", "course elevation and corner speed limit vs distance",
	    "course", "course show", ps_rec_course },
	{ "budget", "lap time vs energy budget, single and per-sector power caps",
	    "budget", "strategy curve 6 12 1", ps_rec_budget },
	/* strategy sprocket's run has the form of a sweep's: the ratio first, then results */
	{ "sprocket", "lap time, power cap and energy vs the sprocket ratio on the budget",
	    "sprocket", "strategy sprocket 3 4.5 0.25", ps_rec_sweep },
};
const size_t ps_nrecipes = sizeof ps_recipes / sizeof ps_recipes[0];

const struct ps_recipe *
ps_recipe_find(const char *name)
{
	size_t i;

	for (i = 0; i < ps_nrecipes; i++)
		if (strcmp(ps_recipes[i].name, name) == 0)
			return &ps_recipes[i];
	return NULL;
}
/* More than round-off: a spread above one part in 10^6 of the values' size. */
