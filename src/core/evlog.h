/*
 * Logged trips: a measured drive (TUM BMW i3 data, LeafSpy, TeslaMate, OVMS ...)
 * read into SI arrays on one time base. Which column of which file means what is
 * not written in C: a log format is a small KEY=VALUE text file
 * (data/logformats/NAME.evb) naming the header cells, their units, the sign of the
 * current and scale factors; the reader detects the format from the header when
 * none is given. Channels a file lacks are NaN and their LOG_HAS_* bit is clear.
 */
#ifndef EV_EVLOG_H
#define EV_EVLOG_H

#include <stddef.h>

#include "err.h"
#include "xalloc.h"

/* Channels beyond time and speed (which every log has). */
enum log_chan {
	LOG_ELEV,	/* elevation, m */
	LOG_VOLT,	/* battery voltage, V */
	LOG_CURR,	/* battery current, A, discharge positive */
	LOG_POWER,	/* battery power, W, discharge positive */
	LOG_SOC,	/* state of charge, 0..1 */
	LOG_AUX,	/* auxiliary (heater + A/C) power, W */
	LOG_AMBIENT,	/* ambient temperature, degC */
	LOG__NCHAN
};

#define LOG_HAS(c) (1u << (c))

#define LOG_NAME_MAX 64

struct ev_log {
	char name[LOG_NAME_MAX];	/* "TripB13": file stem, or the `as` name */
	char format[LOG_NAME_MAX];	/* the format it was read with: "tum-i3" */
	char vehicle[LOG_NAME_MAX];	/* the preset the format declares it comes from
					 * ("i3-tum"), "" when the format names none */
	char *path;			/* the file read */
	size_t n;			/* samples */
	double *t_s;			/* from the first sample, increasing */
	double *speed_mps;
	double *elev_m;
	double *batt_V;
	double *batt_A;			/* discharge positive */
	double *batt_W;			/* discharge positive; V*I when no power column */
	double *soc;			/* 0..1 */
	double *aux_W;			/* heater + A/C */
	double *ambient_C;
	unsigned has;			/* LOG_HAS(c) for each channel the file has */
	unsigned power_from_vi;		/* 1: batt_W was computed as V*I */
	size_t *lineno;			/* source line of each sample */
	size_t *nempty;			/* per channel: empty cells (NaN left in) */
	/*
	 * With speed.empty=zero: 1 for each sample whose speed cell was empty and
	 * read as 0 (log show lists their lines); NULL otherwise.
	 */
	unsigned char *speed_was_empty;
	/*
	 * Lines naming each channel the format gives that the header lacks (or lacks
	 * a term of, for a sum: the channel is then left out), for ev_log_check;
	 * NULL when none.
	 */
	char *absent;
};

/* A log format, as read from its .evb file. */
struct ev_logfmt;

/* The registry of formats: every NAME.evb of the given folders (first wins). */
struct ev_logfmts {
	int n;
	struct ev_logfmt **f;
};

int ev_logfmts_load_dirs(struct ev_logfmts *fs, char *const *dirs, int ndirs,
    struct ev_err *err);
/* Parses one format (text of len bytes; name is the format's name). */
int ev_logfmts_add_text(struct ev_logfmts *fs, const char *name, const char *text,
    size_t len, struct ev_err *err);
void ev_logfmts_free(struct ev_logfmts *fs);
const char *ev_logfmt_name(const struct ev_logfmts *fs, int i);
const char *ev_logfmt_desc(const struct ev_logfmts *fs, int i);
/* The vehicle preset the format's logs come from ("i3-tum"), "" if none declared. */
const char *ev_logfmt_vehicle(const struct ev_logfmts *fs, int i);
/* "leafspy, ovms, teslamate, tum-i3": for refusals and `help logs`. */
void ev_logfmts_list(const struct ev_logfmts *fs, char *buf, size_t n);

/*
 * Reads a log file (or text) with format fmt (NULL: detected from the header; a
 * header no format matches is refused with the list of formats). A file without
 * its time or speed column is refused naming the missing column; a non-number
 * names its row and column.
 */
int ev_log_read(const char *text, size_t len, const char *name,
    const struct ev_logfmts *fs, const char *fmt, struct ev_log *log,
    struct ev_err *err);
int ev_log_load(const char *path, const struct ev_logfmts *fs, const char *fmt,
    struct ev_log *log, struct ev_err *err);
void ev_log_free(struct ev_log *log);
/* The format whose header the text's first line matches, or NULL (no refusal). */
const char *ev_log_detect(const struct ev_logfmts *fs, const char *text, size_t len);
const char *ev_log_chan_name(int c);	/* "elevation", "voltage", ... */

/* What `log show` reports. */
struct ev_log_summary {
	double duration_s;
	double distance_m;	/* trapezoid of speed over time */
	double energy_J;	/* trapezoid of battery power (NaN without power) */
	double wh_per_km;
	double soc_start, soc_end;	/* first and last non-empty (NaN if none) */
	double ambient_mean_C;		/* time-weighted (NaN if none) */
	double aux_mean_W;
	double vmax_mps;
};

void ev_log_summarise(const struct ev_log *log, struct ev_log_summary *s);

/*
 * Artefact checks: frozen channels, values beyond physical limits, time gaps and
 * empty cells, each one line naming the channel and rows ("elevation: frozen at
 * 582 m over the whole trip (rows 2-4125)"), appended to out. Returns the count.
 */
int ev_log_check(const struct ev_log *log, struct ev_strbuf *out);

/*
 * The auxiliary channel's short pulses (a rise of 2 kW or more back within 3 s:
 * the TUM summer heater artefact): flag[i] = 1 on pulse samples (n bytes), and
 * clean (n values, may be NULL) the channel with each pulse replaced by the level
 * before it. Returns the number of pulses.
 */
size_t ev_log_aux_pulses(const struct ev_log *log, unsigned char *flag, double *clean);

/*
 * Cumulative trapezoid of y over t into out (n values, out[0] = 0); pairs with a
 * NaN contribute nothing.
 */
void ev_log_cumtrapz(const double *t, const double *y, size_t n, double *out);

/* run log: the logged speed (and grade from elevation) driven by the vehicle. */
enum ev_log_aux {
	LOG_AUX_MODEL,	/* aux_power + aux.per_degc |T - aux.t_comfort|, T the logged ambient */
	LOG_AUX_LOG,	/* aux_power + the logged heater + A/C power */
	LOG_AUX_CONST,	/* aux_power alone */
};

struct ev_log_run_opts {
	enum ev_log_aux aux;
	int grade;		/* 1: from elevation when valid, 0: the grade parameter */
	double window_m;	/* elevation smoothed over this distance for grades */
};

void ev_log_run_opts_default(struct ev_log_run_opts *o);

/*
 * Grades along the log (n values, rise over run, interval i from sample i to i+1)
 * from the elevation smoothed over window metres. Returns 0, or -1 with *why
 * ("no elevation channel", "elevation frozen ...") when it cannot be used.
 */
int ev_log_grade(const struct ev_log *log, double window, double *grade, const char **why);

struct ev_params;
struct ev_run;
/*
 * Re-simulates the log with the vehicle of p: results energy_kWh (modelled battery
 * terminal energy, as V*I measures), log_energy_kWh, energy_err_pct and the series
 * t, x, v, p_b, p_b_log, e_b, e_b_log, p_aux, soc, soc_log along the trip. notes
 * gets one line per assumption made (grade source, aux source, start SoC).
 */
int ev_run_log(const struct ev_params *p, const struct ev_log *log,
    const struct ev_log_run_opts *o, const char *title, struct ev_run **out,
    struct ev_strbuf *notes, struct ev_err *err);

/*
 * dte replay: the log as a DTE discharge (dte.h) whose pack holds exactly the
 * trip's logged energy, so that an estimator's DTE error at a point is its error in
 * the rest of the trip's energy per km, in km. idle below idle_v (m/s); ambient
 * temp_default (degC) where the log has none. Needs a battery power channel.
 */
struct dte_trace;
int dte_trace_from_log(const struct ev_log *log, double idle_v, double temp_default,
    struct dte_trace *tr, struct ev_err *err);

/* The results of a log run (`help results log`). */
extern const struct run_schema ev_log_schema;

#endif
