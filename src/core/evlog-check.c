/*
 * What a log says (duration, distance, energy, SoC window, ambient, auxiliary load)
 * and what is wrong with it: frozen channels, values beyond physical limits, short
 * pulses, time gaps and empty cells, each reported with its lines so that the user
 * can look at the file. Integrals are trapezoids over the file's own timestamps.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "evlog-internal.h"

void
ev_log_cumtrapz(const double *t, const double *y, size_t n, double *out)
{
	size_t i;

	if (n == 0)
		return;
	out[0] = 0;
	for (i = 1; i < n; i++) {
		double d = 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);

		out[i] = out[i - 1] + (isfinite(d) ? d : 0);
	}
}

/* Trapezoid of y and the time it covers, over pairs where both ends are known. */
static double
trapz(const struct ev_log *log, const double *y, double *span)
{
	double sum = 0, dt = 0;
	size_t i;

	for (i = 1; i < log->n; i++)
		if (isfinite(y[i]) && isfinite(y[i - 1])) {
			double h = log->t_s[i] - log->t_s[i - 1];

			sum += 0.5 * (y[i] + y[i - 1]) * h;
			dt += h;
		}
	if (span)
		*span = dt;
	return sum;
}

static double
time_mean(const struct ev_log *log, int chan, const double *y)
{
	double span, s;

	if (!(log->has & LOG_HAS(chan)))
		return NAN;
	s = trapz(log, y, &span);
	return span > 0 ? s / span : NAN;
}

void
ev_log_summarise(const struct ev_log *log, struct ev_log_summary *s)
{
	size_t i;

	memset(s, 0, sizeof *s);
	s->duration_s = log->n ? log->t_s[log->n - 1] - log->t_s[0] : 0;
	s->distance_m = trapz(log, log->speed_mps, NULL);
	s->energy_J = log->has & LOG_HAS(LOG_POWER) ? trapz(log, log->batt_W, NULL) : NAN;
	s->wh_per_km = s->distance_m > 0 ? s->energy_J / 3.6 / s->distance_m : NAN;
	s->soc_start = s->soc_end = NAN;
	for (i = 0; i < log->n; i++) {
		if (isfinite(log->soc[i])) {
			if (!isfinite(s->soc_start))
				s->soc_start = log->soc[i];
			s->soc_end = log->soc[i];
		}
		if (log->speed_mps[i] > s->vmax_mps)
			s->vmax_mps = log->speed_mps[i];
	}
	s->ambient_mean_C = time_mean(log, LOG_AMBIENT, log->ambient_C);
	s->aux_mean_W = time_mean(log, LOG_AUX, log->aux_W);
}

static const double *
chan_data(const struct ev_log *log, int c)
{
	const double *arr[LOG__NCHAN] = { log->elev_m, log->batt_V, log->batt_A, log->batt_W,
	    log->soc, log->aux_W, log->ambient_C };

	return arr[c];
}

/* "lines 12-14, 20, 31-40 and 3 more" (or "line 7"): up to three runs of flags. */
static void
line_runs(const struct ev_log *log, const unsigned char *flag, struct ev_strbuf *out)
{
	size_t i = 0, runs = 0, more = 0, total = 0;

	for (i = 0; i < log->n; i++)
		total += flag[i] != 0;
	sb_printf(out, total == 1 ? "line " : "lines ");
	i = 0;
	while (i < log->n) {
		size_t j;

		if (!flag[i]) {
			i++;
			continue;
		}
		for (j = i; j + 1 < log->n && flag[j + 1]; j++)
			;
		if (runs < 3) {
			if (j > i)
				sb_printf(out, "%s%zu-%zu", runs ? ", " : "", log->lineno[i],
				    log->lineno[j]);
			else
				sb_printf(out, "%s%zu", runs ? ", " : "", log->lineno[i]);
		} else
			more++;
		runs++;
		i = j + 1;
	}
	if (more)
		sb_printf(out, " and %zu more", more);
}

static int
check_empty(const struct ev_log *log, int c, unsigned char *flag, struct ev_strbuf *out)
{
	const double *y = chan_data(log, c);
	size_t i, n = 0;

	if (!(log->has & LOG_HAS(c)) || (c == LOG_POWER && log->power_from_vi))
		return 0;
	for (i = 0; i < log->n; i++)
		n += flag[i] = !isfinite(y[i]);
	if (n == 0)
		return 0;
	sb_printf(out, "%s: %zu empty cell%s (", ev_log_chan_name(c), n, n == 1 ? "" : "s");
	line_runs(log, flag, out);
	sb_printf(out, "); left out of its sums\n");
	return 1;
}

/* Speed cells left empty and read as 0 (a format with speed.empty=zero). */
static int
check_speed_empty(const struct ev_log *log, struct ev_strbuf *out)
{
	size_t i, n = 0;

	if (log->speed_was_empty == NULL)
		return 0;
	for (i = 0; i < log->n; i++)
		n += log->speed_was_empty[i];
	if (n == 0)
		return 0;
	sb_printf(out, "speed: %zu empty cell%s read as 0 (", n, n == 1 ? "" : "s");
	line_runs(log, log->speed_was_empty, out);
	sb_printf(out, "; the format says speed.empty=zero: its logger leaves speed empty "
	    "while parked)\n");
	return 1;
}

/* How messages show a channel's values: in log show's units (SoC in %, powers in kW). */
static const double lim_show[LOG__NCHAN] = { 1, 1, 1, 1e-3, 100, 1e-3, 1 };
static const char *const lim_unit[LOG__NCHAN] = { "m", "V", "A", "kW", "%", "kW", "degC" };

/* Distance covered between samples a and b, m. */
static double
moved(const struct ev_log *log, size_t a, size_t b)
{
	double d = 0;
	size_t i;

	for (i = a + 1; i <= b; i++)
		d += 0.5 * (log->speed_mps[i] + log->speed_mps[i - 1]) * (log->t_s[i] - log->t_s[i - 1]);
	return d;
}

/*
 * A measured channel (voltage, current, power) holding one exact value for 30 s or
 * more is a stuck sensor or a logger repeating its last reading; elevation the
 * same over the whole of a trip of over a kilometre is not measured at all.
 */
static int
check_frozen(const struct ev_log *log, int c, double dist, struct ev_strbuf *out)
{
	const double *y = chan_data(log, c);
	size_t i, start = 0, bs = 0, be = 0;
	double best = 0;

	if (!(log->has & LOG_HAS(c)) || (c == LOG_POWER && log->power_from_vi))
		return 0;
	if (c == LOG_ELEV) {
		for (i = 1; i < log->n; i++)
			if (y[i] != y[0])
				return 0;
		if (dist < 1000)
			return 0;
		sb_printf(out, "elevation: frozen at %.6g m over the whole trip (lines %zu-%zu, "
		    "%.1f km); not used as a grade\n", y[0], log->lineno[0],
		    log->lineno[log->n - 1], dist / 1e3);
		return 1;
	}
	if (c != LOG_VOLT && c != LOG_CURR && c != LOG_POWER)
		return 0;
	for (i = 1; i <= log->n; i++)
		if (i == log->n || y[i] != y[start] || !isfinite(y[i])) {
			double d = log->t_s[i - 1] - log->t_s[start];

			/* A pack at rest holds its voltage: voltage counts only while moving. */
			if (d > best && i - start >= 5 && (c != LOG_VOLT ||
			    moved(log, start, i - 1) > 100)) {
				best = d;
				bs = start;
				be = i - 1;
			}
			start = i;
		}
	if (best < 30)
		return 0;
	sb_printf(out, "%s: frozen at %.6g %s for %.1f s (lines %zu-%zu)\n", ev_log_chan_name(c),
	    y[bs] * lim_show[c], lim_unit[c], best, log->lineno[bs], log->lineno[be]);
	return 1;
}

/* Physical limits of each channel, SI. */
static const double lim_lo[LOG__NCHAN] = { -450, 1, -2000, -600e3, 0, -500, -50 };
static const double lim_hi[LOG__NCHAN] = { 9000, 1500, 2000, 600e3, 1.02, 20e3, 60 };

static int
check_limits(const struct ev_log *log, int c, unsigned char *flag, struct ev_strbuf *out)
{
	const double *y = chan_data(log, c);
	size_t i, n = 0;
	double worst = 0;

	if (!(log->has & LOG_HAS(c)))
		return 0;
	for (i = 0; i < log->n; i++) {
		flag[i] = isfinite(y[i]) && (y[i] < lim_lo[c] || y[i] > lim_hi[c]);
		if (flag[i] && (n++ == 0 || fabs(y[i]) > fabs(worst)))
			worst = y[i];
	}
	if (n == 0)
		return 0;
	sb_printf(out, "%s: %zu value%s beyond %g to %g %s, up to %.6g %s (",
	    ev_log_chan_name(c), n, n == 1 ? "" : "s", lim_lo[c] * lim_show[c],
	    lim_hi[c] * lim_show[c], lim_unit[c], worst * lim_show[c], lim_unit[c]);
	line_runs(log, flag, out);
	sb_printf(out, ")\n");
	return 1;
}

/*
 * Short pulses of the auxiliary load: a rise of 2 kW or more that falls back
 * within 3 s (the TUM summer trips' heater channel reads 5.5 kW for 1-2 s every
 * minute or two while battery power does not move): an artefact, not a load.
 */
size_t
ev_log_aux_pulses(const struct ev_log *log, unsigned char *flag, double *clean)
{
	const double *y = log->aux_W;
	size_t i, j, n = 0;

	memset(flag, 0, log->n);
	if (clean != NULL)
		memcpy(clean, y, log->n * sizeof *clean);
	if (!(log->has & LOG_HAS(LOG_AUX)))
		return 0;
	for (i = 1; i < log->n; i++) {
		double base = y[i - 1];

		if (!(y[i] - base >= 2000))
			continue;
		for (j = i; j < log->n && log->t_s[j] - log->t_s[i] <= 3; j++)
			if (y[j] - base < 500)
				break;
		if (j < log->n && y[j] - base < 500) {
			size_t k;

			for (k = i; k < j; k++) {
				flag[k] = 1;
				if (clean != NULL)
					clean[k] = base;
			}
			n++;
			i = j;
		}
	}
	return n;
}

static int
check_pulses(const struct ev_log *log, unsigned char *flag, struct ev_strbuf *out)
{
	size_t i, n = ev_log_aux_pulses(log, flag, NULL);
	double peak = 0;

	if (n == 0)
		return 0;
	for (i = 0; i < log->n; i++)
		if (flag[i] && log->aux_W[i] > peak)
			peak = log->aux_W[i];
	sb_printf(out, "aux: %zu pulse%s up to %.3g kW lasting 3 s or less (", n,
	    n == 1 ? "" : "s", peak / 1e3);
	line_runs(log, flag, out);
	sb_printf(out, "); a sensor artefact unless battery power moved with them\n");
	return 1;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* Steps longer than ten times the usual one (and over a second). */
static int
check_gaps(const struct ev_log *log, unsigned char *flag, struct ev_strbuf *out)
{
	double *dt = xmalloc(log->n * sizeof *dt), med, worst = 0, dist = 0, en = 0;
	int power = (log->has & LOG_HAS(LOG_POWER)) != 0;
	size_t i, n = 0;

	for (i = 1; i < log->n; i++)
		dt[i - 1] = log->t_s[i] - log->t_s[i - 1];
	qsort(dt, log->n - 1, sizeof *dt, cmp_double);
	med = dt[(log->n - 1) / 2];
	free(dt);
	memset(flag, 0, log->n);
	for (i = 1; i < log->n; i++) {
		double d = log->t_s[i] - log->t_s[i - 1];

		if (d > 10 * med && d > 1) {
			flag[i] = 1;
			n++;
			if (d > worst)
				worst = d;
			/* What the totals take across it: the trapezoid of ev_log_summarise. */
			dist += 0.5 * (log->speed_mps[i] + log->speed_mps[i - 1]) * d;
			if (power && isfinite(log->batt_W[i]) && isfinite(log->batt_W[i - 1]))
				en += 0.5 * (log->batt_W[i] + log->batt_W[i - 1]) * d;
		}
	}
	if (n == 0)
		return 0;
	sb_printf(out, "time: %zu gap%s of more than %.3g s (the usual step is %.3g s), up to "
	    "%.1f s, before ", n, n == 1 ? "" : "s", fmax(10 * med, 1), med, worst);
	line_runs(log, flag, out);
	if (dist >= 50) {
		sb_printf(out, "; the distance across %s, %.3f km", n == 1 ? "it" : "them",
		    dist / 1e3);
		if (power)
			sb_printf(out, " (and %.3f kWh)", en / 3.6e6);
		sb_printf(out, ", is interpolated between %s ends", n == 1 ? "its" : "their");
	}
	sb_printf(out, "\n");
	return 1;
}

static int
check_speed_spikes(const struct ev_log *log, unsigned char *flag, struct ev_strbuf *out)
{
	size_t i, n = 0;
	double worst = 0;

	memset(flag, 0, log->n);
	for (i = 1; i < log->n; i++) {
		double a = (log->speed_mps[i] - log->speed_mps[i - 1]) /
		    (log->t_s[i] - log->t_s[i - 1]);

		if (fabs(a) > 12) {
			flag[i] = 1;
			n++;
			if (fabs(a) > fabs(worst))
				worst = a;
		}
	}
	if (n == 0)
		return 0;
	sb_printf(out, "speed: %zu step%s beyond 12 m/s^2, up to %.3g m/s^2 (", n,
	    n == 1 ? "" : "s", worst);
	line_runs(log, flag, out);
	sb_printf(out, ")\n");
	return 1;
}

int
ev_log_check(const struct ev_log *log, struct ev_strbuf *out)
{
	unsigned char *flag;
	struct ev_log_summary s;
	int c, n = 0;

	if (log->absent != NULL) {
		const char *p;

		sb_printf(out, "%s", log->absent);
		for (p = log->absent; *p; p++)
			n += *p == '\n';
	}
	if (log->n < 2)
		return n;
	ev_log_summarise(log, &s);
	flag = xcalloc(log->n, 1);
	n += check_gaps(log, flag, out);
	n += check_speed_spikes(log, flag, out);
	n += check_speed_empty(log, out);
	for (c = 0; c < LOG__NCHAN; c++) {
		n += check_empty(log, c, flag, out);
		n += check_frozen(log, c, s.distance_m, out);
		n += check_limits(log, c, flag, out);
	}
	n += check_pulses(log, flag, out);
	free(flag);
	return n;
}
