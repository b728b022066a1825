/* Speed traces: CSV loading, validation with row-level messages, repairs, 1 Hz resampling. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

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
line_of(const size_t *lineno, size_t i)
{
	/* Data rows start on line 2 when the caller has no line numbers. */
	return lineno ? lineno[i] : i + 2;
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
int
trace_add_samples(const char *name, const double *t, const double *vin,
    const size_t *lineno, size_t n, const struct trace_opts *o, struct trace_set *ts,
    struct trace_report *rep, struct ev_err *err)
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

/* m/s per unit for a speed column name, 0 when the name carries no unit. */
static double
speed_unit_of(const char *h)
{
	static const struct { const char *suffix; double f; } u[] = {
		{ "mps", 1 }, { "m/s", 1 }, { "ms", 1 },
		{ "kmh", 1 / 3.6 }, { "kph", 1 / 3.6 }, { "km/h", 1 / 3.6 },
		{ "mph", 0.44704 },
	};
	size_t i, n = strlen(h);

	for (i = 0; i < sizeof u / sizeof u[0]; i++) {
		size_t k = strlen(u[i].suffix);

		if (n >= k && strcasecmp(h + n - k, u[i].suffix) == 0)
			return u[i].f;
	}
	return 0;
}

static int
is_time_col(const char *h)
{
	return strcasecmp(h, "time_s") == 0 || strcasecmp(h, "time") == 0 ||
	    strcasecmp(h, "t") == 0 || strcasecmp(h, "t_s") == 0 || strcasecmp(h, "seconds") == 0;
}

static int
is_speed_col(const char *h)
{
	return strncasecmp(h, "speed", 5) == 0 || strcasecmp(h, "v") == 0 ||
	    strncasecmp(h, "v_", 2) == 0;
}

/* Checks the first non-comment line for time and speed columns. */
int
trace_has_trace_header(const char *path)
{
	char line[1024], *tok, *save;
	int t = 0, v = 0;
	FILE *f = fopen(path, "r");

	if (f == NULL)
		return 1;	/* let the loader report why it cannot be read */
	while (fgets(line, sizeof line, f) != NULL)
		if (line[0] != '#' && strspn(line, " \t\r\n") != strlen(line))
			break;
	fclose(f);
	for (tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save)) {
		tok += strspn(tok, " \t");
		t |= is_time_col(tok);
		v |= is_speed_col(tok);
	}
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

/* Parses a CSV trace held in memory (len bytes; name is used in messages). */
int
trace_parse(const char *text, size_t len, const char *path, const struct trace_opts *o,
    struct trace_set *ts, struct trace_report *rep, struct ev_err *err)
{
	static const char *const tnames[] = { "time_s", "time", "t", "t_s", "seconds", NULL };
	struct ev_csv c;
	double *t, *v, f;
	int ct, cv = -1, i, rc;
	size_t r;

	if (ev_csv_parse(text, len, path, &c, err) != 0)
		return -1;
	ct = ev_csv_col(&c, tnames);
	for (i = 0; i < c.ncols; i++)
		if (is_speed_col(c.header[i])) {
			cv = i;
			break;
		}
	if (ct < 0 || cv < 0) {
		ev_csv_free(&c);
		return ev_err_set(err, "%s: expected a header with a time column (time_s) and a "
		    "speed column (speed_mps, speed_kmh or speed_mph)", path);
	}
	f = speed_unit_of(c.header[cv]);
	if (f == 0)
		f = o->speed_factor;
	if (f == 0) {
		rc = ev_err_set(err, "%s: the speed column \"%s\" names no unit; call it speed_mps, "
		    "speed_kmh or speed_mph, or set markov.speed_unit", path, c.header[cv]);
		ev_csv_free(&c);
		return rc;
	}
	t = xmalloc(c.nrows * sizeof *t + 1);
	v = xmalloc(c.nrows * sizeof *v + 1);
	for (r = 0; r < c.nrows; r++) {
		t[r] = ev_csv_at(&c, r, ct);
		v[r] = ev_csv_at(&c, r, cv) * f;
	}
	rc = trace_add_samples(path, t, v, c.lineno, c.nrows, o, ts, rep, err);
	free(t);
	free(v);
	ev_csv_free(&c);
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
