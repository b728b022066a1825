/*
 * run log: the logged speed trace driven backward through the vehicle model of
 * thesis Chapter 2 (the same step as run cycle, ev_backward_interval), with the
 * grade from the logged elevation and the auxiliary load from the vehicle's model
 * at the logged ambient temperature (or the logged heater + A/C), compared with the
 * logged battery power sample by sample and in total.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cancel.h"
#include "evlog-internal.h"
#include "params.h"
#include "progress.h"
#include "results.h"
#include "vehicle.h"

#define KMH 3.6
#define GRADE_MAX 0.3	/* steeper than any road: a smoothing artefact at a jump */
#define PROGRESS_EVERY 4096	/* samples between counts of the progress line */

void
ev_log_run_opts_default(struct ev_log_run_opts *o)
{
	o->aux = LOG_AUX_MODEL;
	o->grade = 1;
	o->window_m = 100;
}

int
ev_log_grade(const struct ev_log *log, double window, double *grade, const char **why)
{
	double *x = xmalloc(log->n * sizeof *x);
	size_t i, lo = 0, hi = 0, same = 1;

	*why = NULL;
	if (!(log->has & LOG_HAS(LOG_ELEV)))
		*why = "the log has no elevation";
	for (i = 0; *why == NULL && i < log->n; i++) {
		if (!isfinite(log->elev_m[i]))
			*why = "the elevation has empty cells";
		same &= log->elev_m[i] == log->elev_m[0];
	}
	if (*why == NULL && same)
		*why = "the elevation is frozen (one value over the whole trip)";
	if (*why != NULL) {
		free(x);
		return -1;
	}
	x[0] = 0;
	for (i = 1; i < log->n; i++)
		x[i] = x[i - 1] + 0.5 * (log->speed_mps[i] + log->speed_mps[i - 1]) *
		    (log->t_s[i] - log->t_s[i - 1]);
	/* The slope of the elevation between the samples window/2 behind and ahead. */
	for (i = 0; i < log->n; i++) {
		double xm = i + 1 < log->n ? 0.5 * (x[i] + x[i + 1]) : x[i], dx, g = 0;

		while (x[lo] < xm - window / 2)
			lo++;
		if (hi < lo)
			hi = lo;
		while (hi + 1 < log->n && x[hi + 1] <= xm + window / 2)
			hi++;
		dx = x[hi] - x[lo];
		if (dx > window / 4)
			g = (log->elev_m[hi] - log->elev_m[lo]) / dx;
		grade[i] = fmax(-GRADE_MAX, fmin(GRADE_MAX, g));
	}
	free(x);
	return 0;
}

static double
aux_at(const struct ev_params *p, const struct ev_log *log, const struct ev_log_run_opts *o,
    const double *aux_log, size_t i)
{
	double base = par(p, P_AUX_POWER);

	if (o->aux == LOG_AUX_LOG) {
		double a = 0.5 * (aux_log[i] + aux_log[i + 1]);

		return base + (isfinite(a) ? a : 0);
	}
	if (o->aux == LOG_AUX_MODEL) {
		double t = 0.5 * (log->ambient_C[i] + log->ambient_C[i + 1]);
		struct ev_auxmodel am;

		if (!isfinite(t))
			return base;
		ev_auxmodel_init(&am, p);
		return ev_aux_power(&am, t);
	}
	return base;
}

/* The mean of channel ch over interval i, NaN when the log does not have it. */
static double
sample_mid(const struct ev_log *log, const double *y, int ch, size_t i)
{
	if (!(log->has & LOG_HAS(ch)))
		return NAN;
	return 0.5 * (y[i] + y[i + 1]);
}

struct log_series {
	struct ev_series *t, *x, *v, *pb, *pbl, *eb, *ebl, *paux, *soc, *socl;
};

static void
series_start(struct ev_run *r, struct log_series *s, size_t n)
{
	struct ev_series **all[] = { &s->t, &s->x, &s->v, &s->pb, &s->pbl, &s->eb, &s->ebl,
	    &s->paux, &s->soc, &s->socl };
	size_t k;

	/* run_series may move the array: room for all ten first, so the pointers hold. */
	r->se = xgrow(r->se, &r->capse, r->nse + 10, sizeof *r->se);
	s->t = run_series(r, "t", "s");
	s->x = run_series(r, "x", "km");
	s->v = run_series(r, "v", "km/h");
	s->pb = run_series(r, "p_b", "kW");
	s->pbl = run_series(r, "p_b_log", "kW");
	s->eb = run_series(r, "e_b", "kWh");
	s->ebl = run_series(r, "e_b_log", "kWh");
	s->paux = run_series(r, "p_aux", "kW");
	s->soc = run_series(r, "soc", "%");
	s->socl = run_series(r, "soc_log", "%");
	for (k = 0; k < sizeof all / sizeof all[0]; k++)
		series_reserve(*all[k], n);
}

/* Sample i's row: the model's power is that of the step ending there. */
static void
series_row(const struct log_series *s, const struct ev_log *log, size_t i, double x,
    double pb, double eb, double ebl, double paux, double soc)
{
	double pl = log->batt_W[i];

	series_push(s->t, log->t_s[i]);
	series_push(s->x, x / 1e3);
	series_push(s->v, log->speed_mps[i] * KMH);
	series_push(s->pb, pb / 1e3);
	/* An empty logged cell plots as the model's gap would: as 0, noted by log show. */
	series_push(s->pbl, isfinite(pl) ? pl / 1e3 : 0);
	series_push(s->eb, eb / 3.6e6);
	series_push(s->ebl, ebl / 3.6e6);
	series_push(s->paux, paux / 1e3);
	series_push(s->soc, soc * 100);
	series_push(s->socl, isfinite(log->soc[i]) ? log->soc[i] * 100 : 0);
}

static const struct run_schema_row log_rows[] = {
	{ "energy_kWh", "kWh", "modelled energy at the pack terminals over the log" },
	{ "cell_energy_kWh", "kWh", "modelled energy of the cells (with the battery loss)" },
	{ "distance_km", "km", "distance driven" },
	{ "time_s", "s", "time taken" },
	{ "wh_per_km", "Wh/km", "energy_kWh over the distance" },
	{ "e_aux_kWh", "kWh", "auxiliary loads" },
	{ "soc_end_pct", "%", "modelled state of charge at the end" },
	{ "infeasible_steps", "", "steps the motor or battery could not deliver" },
	{ "log_energy_kWh", "kWh", "the energy the log's power channel measured" },
	{ "log_wh_per_km", "Wh/km", "log_energy_kWh over the distance" },
	{ "energy_err_pct", "%", "model over logged energy, less 1, where power was logged" },
	{ "power_rms_err_kW", "kW", "RMS of model less logged battery power" },
	{ "beyond_full_throttle_steps", "", "of infeasible_steps, those beyond the motor's "
	    "full-throttle torque or top speed" },
	{ "pack_empty", "", "1 when the modelled SoC goes below 0 before the log ends" },
	{ "pack_empty_km", "km", "where the modelled pack is empty" },
	{ "vehicle_matches_log", "", "1 when the current vehicle is the one the log's "
	    "format names, 0 when not (absent when it names none)" },
	RUN_SCHEMA_END
};
const struct run_schema ev_log_schema = { "log", "the model driven along a log's "
	"speed and grade, against its power (run log)", log_rows };

static void
set_results(struct ev_run *r, const struct ev_log *log, const struct ev_energy *e,
    double e_term, double e_log, double e_model_known, double sq_err, double t_known)
{
	run_set(r, "energy_kWh", e_term / 3.6e6, "kWh");
	run_set(r, "cell_energy_kWh", e->e_bn / 3.6e6, "kWh");
	run_set(r, "distance_km", e->x / 1e3, "km");
	run_set(r, "time_s", e->t, "s");
	if (e->x > 0)
		run_set(r, "wh_per_km", e_term / 3.6 / e->x, "Wh/km");
	run_set(r, "e_aux_kWh", e->e_aux / 3.6e6, "kWh");
	run_set(r, "soc_end_pct", e->soc * 100, "%");
	run_set(r, "infeasible_steps", (double)e->infeasible, "");
	if (!(log->has & LOG_HAS(LOG_POWER)) || !(t_known > 0))
		return;
	run_set(r, "log_energy_kWh", e_log / 3.6e6, "kWh");
	if (e->x > 0)
		run_set(r, "log_wh_per_km", e_log / 3.6 / e->x, "Wh/km");
	if (e_log != 0)
		run_set(r, "energy_err_pct", (e_model_known - e_log) / fabs(e_log) * 100, "%");
	run_set(r, "power_rms_err_kW", sqrt(sq_err / t_known) / 1e3, "kW");
}

static void
note_choices(const struct ev_params *p, const struct ev_log *log,
    const struct ev_log_run_opts *o, const char *why, double soc0, struct ev_strbuf *notes)
{
	if (!o->grade)
		sb_printf(notes, "grade: the grade parameter (%.4g %%), not the elevation\n",
		    par(p, P_GRADE) * 100);
	else if (why != NULL)
		sb_printf(notes, "grade: the grade parameter (%.4g %%): %s\n", par(p, P_GRADE) * 100,
		    why);
	else
		sb_printf(notes, "grade: from the logged elevation, smoothed over %.0f m\n",
		    o->window_m);
	if (o->aux == LOG_AUX_MODEL && !(log->has & LOG_HAS(LOG_AMBIENT)))
		sb_printf(notes, "aux: the log has no ambient temperature: aux_power alone\n");
	if ((par(p, P_CRR_PER_DEGC) != 0 || (int)par(p, P_RHO_SOURCE) == PC_RHO_SOURCE_AMBIENT)
	    && !(log->has & LOG_HAS(LOG_AMBIENT)))
		sb_printf(notes, "road load: the log has no ambient temperature: crr and rho "
		    "as set\n");
	else if ((int)par(p, P_RHO_SOURCE) == PC_RHO_SOURCE_AMBIENT &&
	    !(log->has & LOG_HAS(LOG_ELEV)))
		sb_printf(notes, "rho: the log has no elevation: rho as set\n");
	sb_printf(notes, "start SoC %.4g %% (%s)\n", soc0 * 100, isfinite(log->soc[0]) ?
	    "the log's first" : "soc_init: the log has none on its first row");
	if (!(log->has & LOG_HAS(LOG_POWER)))
		sb_printf(notes, "the log has no battery power (nor voltage and current): nothing "
		    "to compare with\n");
}

int
ev_run_log(const struct ev_params *p, const struct ev_log *log,
    const struct ev_log_run_opts *o, const char *title, struct ev_run **out,
    struct ev_strbuf *notes, struct ev_err *err)
{
	struct ev_vehicle veh;
	struct ev_energy e;
	struct log_series ls;
	struct ev_run *r;
	double *grade, *aux_log, soc0, e_term = 0, e_log = 0, e_known = 0, sq = 0;
	double t_known = 0, empty_x = -1;
	long beyond = 0;
	const char *why = NULL;
	size_t i;
	char *t;

	*out = NULL;
	if (log->n < 2)
		return ev_err_set(err, "log %s: needs at least 2 samples", log->name);
	if (o->aux == LOG_AUX_LOG && !(log->has & LOG_HAS(LOG_AUX)))
		return ev_err_set(err, "%s has no aux channel (heater/A/C power); aux=model or "
		    "aux=const", log->name);
	grade = xcalloc(log->n, sizeof *grade);
	if (!o->grade || ev_log_grade(log, o->window_m, grade, &why) != 0)
		for (i = 0; i < log->n; i++)
			grade[i] = par(p, P_GRADE);
	if (ev_vehicle_init(&veh, p, err) != 0) {
		free(grade);
		return -1;
	}
	aux_log = xmalloc(log->n * sizeof *aux_log);
	{
		unsigned char *flag = xmalloc(log->n);
		size_t np = ev_log_aux_pulses(log, flag, aux_log);

		if (np > 0 && o->aux == LOG_AUX_LOG)
			sb_printf(notes, "aux: %zu short pulses of the logged aux power (a sensor "
			    "artefact, see log show) replaced by the level before each\n", np);
		free(flag);
	}
	soc0 = isfinite(log->soc[0]) ? fmin(1, fmax(0, log->soc[0])) : par(p, P_SOC_INIT);
	note_choices(p, log, o, why, soc0, notes);
	t = xasprintf("%s, log %s", title ? title : "evbench", log->name);
	r = run_new("log", t);
	run_use_schema(r, &ev_log_schema);
	free(t);
	series_start(r, &ls, log->n);
	ev_energy_start(&e, soc0);
	ev_progress_begin("samples", log->n - 1);
	for (i = 0; i + 1 < log->n && !ev_cancelled(); i++) {
		double dt = log->t_s[i + 1] - log->t_s[i], aux = aux_at(p, log, o, aux_log, i), pl, dx;
		struct ev_bstep st;
		struct ev_vehicle at;
		const struct ev_vehicle *vi = &veh;

		if (ev_vehicle_at_ambient(&veh, sample_mid(log, log->ambient_C, LOG_AMBIENT, i),
		    sample_mid(log, log->elev_m, LOG_ELEV, i), &at))
			vi = &at;
		dx = ev_backward_interval(vi, log->speed_mps[i], log->speed_mps[i + 1], dt,
		    grade[i], e.soc, aux, &st);
		beyond += ev_beyond_full_throttle(vi, &st, 0.5 * (log->speed_mps[i] +
		    log->speed_mps[i + 1]), e.soc);
		ev_energy_add(&e, vi, &st, dt, dx);
		if (empty_x < 0 && e.soc < 0)
			empty_x = e.x;
		if (i == 0) {
			series_row(&ls, log, 0, 0, st.p_batt, 0, 0, aux, soc0);
		}
		e_term += st.p_batt * dt;
		pl = 0.5 * (log->batt_W[i] + log->batt_W[i + 1]);
		if (isfinite(pl)) {
			e_log += pl * dt;
			e_known += st.p_batt * dt;
			sq += (st.p_batt - pl) * (st.p_batt - pl) * dt;
			t_known += dt;
		}
		series_row(&ls, log, i + 1, e.x, st.p_batt, e_term, e_log, aux, e.soc);
		if ((i + 1) % PROGRESS_EVERY == 0 || i + 2 == log->n)
			ev_progress_add((i + 1) % PROGRESS_EVERY == 0 ? PROGRESS_EVERY :
			    (i + 1) % PROGRESS_EVERY);
	}
	ev_progress_end();
	ev_vehicle_free(&veh);
	free(grade);
	free(aux_log);
	if (ev_cancelled()) {
		run_free(r);
		return ev_err_set(err, "interrupted");
	}
	e.infeasible += beyond;
	set_results(r, log, &e, e_term, e_log, e_known, sq, t_known);
	run_set(r, "beyond_full_throttle_steps", (double)beyond, "");
	run_set(r, "pack_empty", empty_x >= 0, "");
	if (empty_x >= 0)
		run_set(r, "pack_empty_km", empty_x / 1e3, "km");
	*out = r;
	return 0;
}
