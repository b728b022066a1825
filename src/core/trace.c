/* Speed traces: CSV loading, validation with row-level messages, repairs, 1 Hz resampling. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "columns.h"
#include "csv.h"
#include "fileio.h"
#include "trace.h"
#include "xalloc.h"

/* m/s per unit of a trace's speed column for markov.speed_unit; 0: from its header. */
static double
speed_unit_factor(int unit)
{
	switch (unit) {
	case PC_MARKOV_SPEED_UNIT_MPS:
		return 1;
	case PC_MARKOV_SPEED_UNIT_KMH:
		return 1 / 3.6;
	case PC_MARKOV_SPEED_UNIT_MPH:
		return 0.44704;
	default:
		return 0;
	}
}

void
trace_conf_init(struct trace_opts *o, const struct ev_params *p)
{
	o->speed_factor = speed_unit_factor((int)par(p, P_MARKOV_SPEED_UNIT));
	o->max_gap = par(p, P_MARKOV_MAX_GAP);
	o->max_accel = par(p, P_MARKOV_MAX_ACCEL);
}

void
trace_opts_default(struct trace_opts *o)
{
	struct ev_params p;

	params_init(&p);
	trace_conf_init(o, &p);
	params_free(&p);
}

/* Frees every piece. */
void
trace_set_free(struct trace_set *ts)
{
	size_t i;

	for (i = 0; i < ts->n; i++) {
		free(ts->p[i].name);
		free(ts->p[i].v);
	}
	free(ts->p);
	memset(ts, 0, sizeof *ts);
}

static size_t
line_of(const struct ev_rowlines *lines, size_t i)
{
	return ev_rowline(lines, i);
}

/* Resamples samples a..b (inclusive) onto whole seconds and appends a piece. */
static void
add_piece(const char *name, const double *t, const double *v, size_t a, size_t b,
    struct trace_set *ts, struct trace_report *rep)
{
	double t0 = ceil(t[a]), t1 = floor(t[b]), tt;
	struct trace_piece *p;
	size_t n, k, j = a;

	if (t1 - t0 < 1)
		return;		/* fewer than two whole-second samples */
	n = (size_t)(t1 - t0) + 1;
	ts->p = xgrow(ts->p, &ts->cap, ts->n + 1, sizeof *ts->p);
	p = &ts->p[ts->n++];
	p->name = xstrdup(name);
	p->v = xmalloc(n * sizeof *p->v);
	p->n = n;
	for (k = 0; k < n; k++) {
		tt = t0 + (double)k;
		while (j < b && t[j + 1] <= tt)
			j++;
		if (j == b || t[j] == tt)
			p->v[k] = v[j];
		else {
			double f = (tt - t[j]) / (t[j + 1] - t[j]);

			p->v[k] = v[j] + f * (v[j + 1] - v[j]);
		}
	}
	for (k = a; k < b; k++) {
		if (t[k + 1] - t[k] > 1 + 1e-9)
			rep->gaps_filled++;
		if (t[k] != floor(t[k]) || (t[k + 1] - t[k] < 1 - 1e-9))
			rep->resampled = 1;
	}
}

/* Validates, repairs, splits and resamples samples to 1 Hz pieces. */
static int
add_samples(const char *name, const double *t, const double *vin,
    const struct ev_rowlines *lineno, size_t n, const struct trace_opts *o,
    struct trace_set *ts, struct trace_report *rep, struct ev_err *err)
{
	double *v;
	size_t i, start;

	rep->rows += n;
	if (n < 2)
		return ev_err_set(err, "%s: %zu data row%s; a trace needs at least two", name, n,
		    n == 1 ? "" : "s");
	for (i = 0; i < n; i++) {
		if (!isfinite(t[i]) || !isfinite(vin[i]))
			return ev_err_set(err, "%s:%zu: time and speed must be finite numbers", name,
			    line_of(lineno, i));
		if (vin[i] < 0)
			return ev_err_set(err, "%s:%zu: negative speed %g m/s; expected a speed >= 0",
			    name, line_of(lineno, i), vin[i]);
		if (i > 0 && t[i] <= t[i - 1])
			return ev_err_set(err, "%s:%zu: time %g s is not after the previous row's %g s; "
			    "expected increasing time", name, line_of(lineno, i), t[i], t[i - 1]);
	}
	v = xmalloc(n * sizeof *v);
	memcpy(v, vin, n * sizeof *v);
	/*
	 * A single sample that jumps beyond the acceleration bound and straight back is a
	 * logging glitch (a lost GPS fix): replace it by its neighbours' interpolation.
	 */
	for (i = 1; i + 1 < n; i++) {
		double a1 = (v[i] - v[i - 1]) / (t[i] - t[i - 1]);
		double a2 = (v[i + 1] - v[i]) / (t[i + 1] - t[i]);

		if (t[i] - t[i - 1] > o->max_gap || t[i + 1] - t[i] > o->max_gap)
			continue;
		if (fabs(a1) > o->max_accel && fabs(a2) > o->max_accel && a1 * a2 < 0) {
			double f = (t[i] - t[i - 1]) / (t[i + 1] - t[i - 1]);

			v[i] = v[i - 1] + f * (v[i + 1] - v[i - 1]);
			rep->spikes++;
		}
	}
	start = 0;
	for (i = 1; i < n; i++) {
		double dt = t[i] - t[i - 1];

		if (dt > o->max_gap) {
			/* A long gap (logger off, tunnel): the pieces are used separately. */
			add_piece(name, t, v, start, i - 1, ts, rep);
			rep->gaps_split++;
			start = i;
			continue;
		}
		if (fabs(v[i] - v[i - 1]) / dt > o->max_accel) {
			double a = (v[i] - v[i - 1]) / dt;

			free(v);
			return ev_err_set(err, "%s:%zu: acceleration %.3g m/s^2 from the previous row "
			    "is beyond the bound %g m/s^2 (markov.max_accel)", name,
			    line_of(lineno, i), a, o->max_accel);
		}
	}
	add_piece(name, t, v, start, n - 1, ts, rep);
	free(v);
	return 0;
}

int
trace_add_samples(const char *name, const double *t, const double *v,
    const size_t *lineno, size_t n, const struct trace_opts *o, struct trace_set *ts,
    struct trace_report *rep, struct ev_err *err)
{
	/* Data rows start on line 2 when the caller has no line numbers. */
	struct ev_rowlines lines = { .first = 2, .line = (size_t *)lineno };

	return add_samples(name, t, v, &lines, n, o, ts, rep, err);
}

/* Whether the file's header names a time and a speed column (1), or not (0). */
int
trace_has_trace_header(const char *path)
{
	struct ev_csv c;
	struct col_header h;
	int i, t = 0, v = 0;

	if (ev_csv_load_opts(path, CSV_HEADER_ONLY, &c, NULL) != 0)
		return 1;	/* let the loader report why it cannot be read */
	for (i = 0; i < c.ncols; i++) {
		columns_classify(c.header[i], &h);
		t |= h.kind == COL_TIME;
		v |= h.kind == COL_SPEED;
	}
	ev_csv_free(&c);
	return t && v;
}

/* Loads a CSV trace, converting the speed column to m/s. */
int
trace_load(const char *path, const struct trace_opts *o, struct trace_set *ts,
    struct trace_report *rep, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, CSV_MAX_BYTES, err);
	int rc;

	if (text == NULL)
		return -1;
	rc = trace_parse(text, len, path, o, ts, rep, err);
	free(text);
	return rc;
}

/* The symbol of the speed unit of factor f (m/s per unit), or NULL. */
static const char *
speed_unit_name(double f)
{
	const struct ev_unit *u;
	size_t i;

	for (i = 0; (u = units_at(i)) != NULL; i++)
		if (u->q == Q_SPEED && fabs(u->factor - f) <= 1e-12 * f)
			return u->name;
	return NULL;
}

/* Parses a CSV trace held in memory (len bytes; name is used in messages). */
int
trace_parse(const char *text, size_t len, const char *path, const struct trace_opts *o,
    struct trace_set *ts, struct trace_report *rep, struct ev_err *err)
{
	struct col_request rq = { .need = COL_BIT(COL_TIME) | COL_BIT(COL_SPEED),
	    .hint = "set markov.speed_unit" };
	struct col_data d;
	int rc;

	/* markov.speed_unit: the unit of a speed column whose header names none. */
	rq.defaults_only = COL_BIT(COL_SPEED);
	if (o->speed_factor > 0)
		rq.unit[COL_SPEED] = speed_unit_name(o->speed_factor);
	if (columns_read(text, len, path, &rq, &d, err) != 0)
		return -1;
	if (d.notes.n > 0)
		snprintf(rep->notes, sizeof rep->notes, "%s", d.notes.s);
	rc = add_samples(path, d.v[COL_TIME], d.v[COL_SPEED], &d.lines, d.n, o, ts, rep, err);
	col_data_free(&d);
	return rc;
}

/* Writes speeds as a time_s,speed_mps drive cycle, atomically. */
int
trace_write_csv(const char *path, const double *v, size_t n, struct ev_err *err)
{
	struct ev_strbuf b = { 0 };
	size_t i;
	int rc;

	sb_printf(&b, "time_s,speed_mps\n");
	for (i = 0; i < n; i++)
		sb_printf(&b, "%zu,%.17g\n", i, v[i]);
	rc = ev_write_atomic(path, b.s, b.n, err);
	sb_free(&b);
	return rc;
}
