/*
 * fit PARAM... to LOG...: vehicle parameters calibrated on logged trips;
 * aux fit LOG...: the auxiliary-load model from logged heater + A/C power.
 * The numbers come from src/core (logfit.c, auxfit.c); this file parses,
 * prints, keeps the results and, unless told not to, sets the vehicle.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"
#include "log-session.h"
#include "logfit.h"
#include "result-schemas.h"

#define AUX_WINDOW_S 60.0

/* SI to the parameter's display unit (the offset of degC cancels in an SE). */
static double
to_display(int id, double si)
{
	const struct param_def *d = &param_table[id];
	const struct ev_unit *u = d->type == PT_REAL ? units_find_for(d->unit, d->q) : NULL;

	return u ? units_from_si(u, si) : si;
}

static double
se_display(int id, double x, double se)
{
	return fabs(to_display(id, x + se) - to_display(id, x));
}

/* The logs named by words[0..n-1]: loaded names or files (loaded on the way). */
static int
get_logs(struct session *s, char *const *words, int n, const struct ev_log **logs)
{
	int i, j;

	for (i = 0; i < n; i++) {
		if ((logs[i] = log_session_get(s, words[i], &s->err)) == NULL)
			return sess_fail(s);
		for (j = 0; j < i; j++)
			if (logs[j] == logs[i])
				return sess_error(s, "%s and %s are the same log (%s): name each "
				    "trip once", words[j], words[i], logs[i]->name);
	}
	return 0;
}

static int
window_logs(struct session *s, const struct ev_log **logs, int n, double window_s,
    struct ev_logmodel *m)
{
	int i;

	for (i = 0; i < n; i++)
		if (ev_logmodel_init(&m[i], logs[i], window_s, &s->err) != 0) {
			while (i-- > 0)
				ev_logmodel_free(&m[i]);
			return sess_fail(s);
		}
	return 0;
}

/* "cda crr to A B": the parameter ids before "to", the logs after. */
static int
split_to(struct session *s, const struct args *a, int *ids, int *np, int *first_log)
{
	int i, to = -1;

	for (i = 0; i < a->npos; i++)
		if (strcmp(a->pos[i], "to") == 0) {
			to = i;
			break;
		}
	if (to < 0)
		return args_usage_error(s, a, "no \"to\" between the parameters and the logs");
	if (to == 0)
		return sess_error(s, "no parameter to fit (fittable: %s)", logfit_fittable);
	if (to == a->npos - 1)
		return sess_error(s, "no logs to fit to: name loaded logs or log files after "
		    "\"to\"");
	if (to > FIT_MAXP)
		return sess_error(s, "%d parameters: at most %d at once", to, FIT_MAXP);
	for (i = 0; i < to; i++) {
		int id = param_find(a->pos[i]);

		if (id < 0 || !ev_logfit_is_fittable(id)) {
			char *e = ev_escape_ctrl(a->pos[i], 0);
			int rc = sess_error(s, "%s %s: fittable parameters are %s", e,
			    id < 0 ? "is not a parameter" : "cannot be fitted", logfit_fittable);

			free(e);
			return rc;
		}
		ids[i] = id;
	}
	*np = to;
	*first_log = to + 1;
	return 0;
}

/*
 * key=WORD, one of words (NULL-ended): *v is vals[] of the word, dflt without the
 * option; any other word is refused with the list ("apply=x: expected yes or no").
 */
static int
word_opt(struct session *s, const struct args *a, const char *key,
    const char *const *words, const int *vals, int dflt, int *v)
{
	const struct cmd_optval *o = args_opt(a, key);
	char list[128];
	size_t n = 0;
	int i;

	*v = dflt;
	if (o == NULL)
		return 0;
	for (i = 0; words[i] != NULL; i++)
		if (strcmp(o->text, words[i]) == 0) {
			*v = vals[i];
			return 0;
		}
	list[0] = '\0';
	for (i = 0; words[i] != NULL && n < sizeof list; i++)
		n += (size_t)snprintf(list + n, sizeof list - n, "%s%s",
		    i == 0 ? "" : words[i + 1] != NULL ? ", " : " or ", words[i]);
	return sess_error(s, "%s=%s: expected %s", key, o->text, list);
}

/* apply=yes|no; without it (-1) the fit is applied only when well determined. */
static int
apply_wanted(struct session *s, const struct args *a, int *apply)
{
	static const char *const words[] = { "yes", "no", NULL };
	static const int vals[] = { 1, 0 };

	return word_opt(s, a, "apply", words, vals, -1, apply);
}

#define FIT_MIN_WINDOWS_PER_PARAM 5
#define FIT_MAX_REL_SE 0.5

/*
 * Why the fit must not be set on the vehicle unasked (buf empty when it may be):
 * an estimate not identifiable, at its bound or with an SE over half its value,
 * or fewer than 5 windows per parameter.  A confident wrong number is worse than
 * the vehicle's own.
 */
static void
undetermined_why(const int *ids, const struct fit_result *r, char *buf, size_t len)
{
	size_t n = 0;
	int j;

	buf[0] = '\0';
	if (r->n < (size_t)(FIT_MIN_WINDOWS_PER_PARAM * r->np))
		n += (size_t)snprintf(buf + n, len - n, "%s%zu windows for %d parameter%s "
		    "(fewer than %d per parameter)", n ? "; " : "", r->n, r->np,
		    r->np == 1 ? "" : "s", FIT_MIN_WINDOWS_PER_PARAM);
	for (j = 0; j < r->np && n < len; j++) {
		const char *name = param_table[ids[j]].name;

		if (r->at_bound[j])
			n += (size_t)snprintf(buf + n, len - n, "%s%s at its bound", n ? "; " : "",
			    name);
		else if (!isfinite(r->se[j]))
			n += (size_t)snprintf(buf + n, len - n, "%s%s not determined",
			    n ? "; " : "", name);
		else if (!(fabs(r->se[j]) <= FIT_MAX_REL_SE * fabs(r->x[j])))
			n += (size_t)snprintf(buf + n, len - n, "%s%s SE over %.0f %% of its "
			    "value", n ? "; " : "", name, 100 * FIT_MAX_REL_SE);
	}
	if (n == 0 && r->verdict != FIT_OK)
		snprintf(buf, len, "%s", r->warning);
}

static void
print_estimates(struct session *s, struct ev_run *run, const int *ids,
    const struct fit_result *r)
{
	int j, k;

	for (j = 0; j < r->np; j++) {
		const struct param_def *d = &param_table[ids[j]];
		double x = to_display(ids[j], r->x[j]);
		double se = isfinite(r->se[j]) ? se_display(ids[j], r->x[j], r->se[j]) : NAN;
		char name[96];

		if (isfinite(se))
			sess_out(s, "  %-14s %10.5g +- %-9.3g %s%s\n", d->name, x, se, d->unit,
			    r->at_bound[j] ? "  (at its bound)" : "");
		else
			sess_out(s, "  %-14s %10.5g +- ?         %s (%s)\n", d->name, x, d->unit,
			    r->at_bound[j] ? "at its bound" : "not determined");
		run_set(run, d->name, x, d->unit);
		snprintf(name, sizeof name, "%s_se", d->name);
		if (isfinite(se))
			run_set(run, name, se, d->unit);
	}
	for (j = 0, k = 0; j < r->np * r->np; j++)
		k += j / r->np < j % r->np && isfinite(r->corr[j]) &&
		    fabs(r->corr[j]) >= 0.5;
	if (k == 0)
		return;
	sess_out(s, "  correlations of 0.5 or more:");
	for (j = 0; j < r->np; j++)
		for (k = j + 1; k < r->np; k++) {
			double c = r->corr[j * r->np + k];

			if (isfinite(c) && fabs(c) >= 0.5)
				sess_out(s, " %s/%s %+.2f", param_table[ids[j]].name,
				    param_table[ids[k]].name, c);
		}
	sess_out(s, "\n");
}

static void
print_trips(struct session *s, struct ev_run *run, const struct ev_log **logs, int n,
    const struct ev_logfit_trip *t)
{
	int i;

	sess_out(s, "  %-16s %7s %9s %9s %8s %9s\n", "trip", "windows", "model_kWh",
	    "log_kWh", "err_%", "rms_kW");
	for (i = 0; i < n; i++) {
		double err = 100 * (t[i].e_model_J / t[i].e_log_J - 1);
		char name[LOG_NAME_MAX + 32];

		sess_out(s, "  %-16s %7zu %9.3f %9.3f %+8.2f %9.2f\n", logs[i]->name, t[i].nw,
		    t[i].e_model_J / 3.6e6, t[i].e_log_J / 3.6e6, err, t[i].rms_W / 1e3);
		snprintf(name, sizeof name, "%s.energy_err_pct", logs[i]->name);
		run_set(run, name, err, "%");
		snprintf(name, sizeof name, "%s.rms_kW", logs[i]->name);
		run_set(run, name, t[i].rms_W / 1e3, "kW");
	}
	for (i = 0; i < n; i++)
		log_energy_warn(s, logs[i], 100 * (t[i].e_model_J / t[i].e_log_J - 1));
	for (i = 0; i < n; i++)
		if (t[i].infeasible > 0)
			sess_out(s, "note: %s: %ld steps beyond the motor or pack at the fit "
			    "(clamped)\n", logs[i]->name, t[i].infeasible);
}

/*
 * The results of fit: one estimate and standard error per fitted parameter, named
 * and in the unit of the parameter table (PARAM), and per trip (* is a log's name).
 */
static const struct run_schema_row fit_rows[] = {
	{ RUN_SCHEMA_PARAM, RUN_SCHEMA_PARAM_UNIT, "the fitted value of parameter PARAM" },
	{ RUN_SCHEMA_PARAM "_se", RUN_SCHEMA_PARAM_UNIT, "its standard error (when determined)" },
	{ "*.energy_err_pct", "%", "per log: modelled minus logged energy at the fit" },
	{ "*.rms_kW", "kW", "per log: rms battery power residual" },
	{ "trips", "", "logs fitted" },
	{ "windows", "", "windows compared" },
	{ "rms_kW", "kW", "rms battery power residual, all windows" },
	{ "identifiable", "", "1 when every parameter is well determined" },
	{ "applied", "", "1 when the vehicle's parameters were set to the fit" },
	{ "vehicle_matches_log", "", "1 when the logs' vehicle is the current one" },
	RUN_SCHEMA_END
};
const struct run_schema fit_schema = { "fit", "vehicle parameters fitted to logged "
	"battery power (fit PARAM ... to LOG ...)", fit_rows };

/* The results of aux fit: the v model and the two-slope model (tags v., two.). */
static const struct run_schema_row aux_fit_rows[] = {
	{ "v.base_W", "W", "v model: the load at the comfort temperature" },
	{ "v.base_W_se", "W", "its standard error" },
	{ "v.per_degc", "W/degC", "v model: the load per degC away from it" },
	{ "v.per_degc_se", "W/degC", "its standard error" },
	{ "v.t_comfort_C", "degC", "v model: the comfort temperature" },
	{ "v.t_comfort_C_se", "degC", "its standard error" },
	{ "two.base_W", "W", "two-slope model: the load at the balance temperature" },
	{ "two.base_W_se", "W", "its standard error" },
	{ "two.heat_per_degc", "W/degC", "two-slope model: heating per degC below it" },
	{ "two.heat_per_degc_se", "W/degC", "its standard error" },
	{ "two.cool_per_degc", "W/degC", "two-slope model: cooling per degC above it" },
	{ "two.cool_per_degc_se", "W/degC", "its standard error" },
	{ "two.t_balance_C", "degC", "two-slope model: the balance temperature" },
	{ "two.t_balance_C_se", "degC", "its standard error" },
	{ "two.heat_minus_cool", "W/degC", "heating slope minus cooling slope (0 in the v model)" },
	{ "two.heat_minus_cool_se", "W/degC", "its standard error" },
	{ "best_two_slope", "", "1 when the two-slope model fits better (AICc)" },
	{ "daic", "", "AICc of the v model minus the two-slope one (above 0: two fit better)" },
	{ "windows", "", "windows of heater/A-C power" },
	{ "set_two_slope", "", "1 when the two-slope model was set on the vehicle, 0 the v" },
	RUN_SCHEMA_END
};
const struct run_schema aux_fit_schema = { "auxfit", "heater and A/C power against "
	"ambient temperature from logs (aux fit)", aux_fit_rows };

static int
fit_run_cmd(struct session *s, const struct args *a)
{
	const struct cmd_optval *wo = args_opt(a, "window");
	double window_s = wo ? wo->v : LOGMODEL_WINDOW_S;
	const struct ev_log *logs[ARGS_MAX];
	struct ev_logmodel m[ARGS_MAX];
	struct ev_logfit_trip trips[ARGS_MAX];
	struct fit_result r;
	struct ev_run *run;
	int ids[FIT_MAXP], np = 0, first = 0, nlog, apply, i, rc;
	char why[512];

	if (split_to(s, a, ids, &np, &first) != 0 || apply_wanted(s, a, &apply) != 0)
		return -1;
	if (!(window_s >= 1 && window_s <= 600))
		return sess_error(s, "window=%s: expected 1 s to 600 s (10 min)", wo->text);
	nlog = a->npos - first;
	if (get_logs(s, a->pos + first, nlog, logs) != 0 ||
	    window_logs(s, logs, nlog, window_s, m) != 0)
		return -1;
	rc = ev_logfit_run(&s->par, m, nlog, ids, np, &r, trips, &s->err);
	for (i = 0; i < nlog; i++)
		ev_logmodel_free(&m[i]);
	if (rc != 0)
		return sess_fail(s);
	run = run_new("fit", s->vehicle);
	run_use_schema(run, &fit_schema);
	sess_out(s, "fit to %d trip%s, %zu windows of %g s: battery power residual %.2f kW "
	    "rms\n", nlog, nlog == 1 ? "" : "s", r.n, window_s, sqrt(r.s2) / 1e3);
	log_vehicle_check(s, logs, nlog, run);
	print_estimates(s, run, ids, &r);
	print_trips(s, run, logs, nlog, trips);
	run_set(run, "trips", nlog, "");
	run_set(run, "windows", (double)r.n, "");
	run_set(run, "rms_kW", sqrt(r.s2) / 1e3, "kW");
	run_set(run, "identifiable", r.verdict == FIT_OK, "");
	if (r.verdict != FIT_OK)
		sess_out(s, "warning: %s\n", r.warning);
	if (r.verdict & FIT_NOEFFECT)
		for (i = 0; i < np; i++)
			if (ids[i] == P_AUX_PER_DEGC || ids[i] == P_AUX_T_COMFORT) {
				sess_out(s, "note: a log with heater/A-C power uses it instead of "
				    "the aux model; fit that model with aux fit\n");
				break;
			}
	sess_out(s, "  (standard errors assume independent windows; neighbouring windows are "
	    "correlated, so treat them as lower bounds)\n");
	undetermined_why(ids, &r, why, sizeof why);
	run_set(run, "applied", apply == 1 || (apply < 0 && why[0] == '\0'), "");
	if (apply == 1 || (apply < 0 && why[0] == '\0')) {
		for (i = 0; i < np; i++)
			if (params_set_si(&s->par, ids[i], r.x[i], &s->err) != 0) {
				fit_result_free(&r);
				run_free(run);
				return sess_fail(s);
			}
		if (why[0] != '\0')
			sess_out(s, "warning: apply=yes: set although not well determined (%s)\n",
			    why);
		sess_info(s, "the vehicle's parameters are now set to the fit (apply=no only "
		    "reports)\n");
	} else if (apply < 0) {
		sess_out(s, "warning: not applied: the fit is not well determined (%s); the "
		    "vehicle's parameters are unchanged (apply=yes forces it)\n", why);
	} else {
		sess_info(s, "apply=no: the vehicle's parameters are unchanged\n");
	}
	fit_result_free(&r);
	return sess_put_run(s, run, a->as);
}

static void
print_aux_model(struct session *s, struct ev_run *run, const char *tag,
    const struct fit_result *r, const char *const *names, const char *const *units)
{
	int j;

	sess_out(s, "  %s: residual %.0f W rms, AICc %.1f\n", tag, sqrt(r->s2), r->aic);
	for (j = 0; j < r->np; j++) {
		char name[64];

		if (isfinite(r->se[j]))
			sess_out(s, "    %-16s %8.4g +- %-8.3g %s\n", names[j], r->x[j], r->se[j],
			    units[j]);
		else
			sess_out(s, "    %-16s %8.4g +- ?        %s\n", names[j], r->x[j],
			    units[j]);
		snprintf(name, sizeof name, "%s.%s", tag, names[j]);
		run_set(run, name, r->x[j], units[j]);
		snprintf(name, sizeof name, "%s.%s_se", tag, names[j]);
		if (isfinite(r->se[j]))
			run_set(run, name, r->se[j], units[j]);
	}
	if (r->verdict != FIT_OK)
		sess_out(s, "    warning: %s\n", r->warning);
}

enum aux_set { AUX_SET_BEST, AUX_SET_V, AUX_SET_TWO };

/* model=best|v|two-slope: which fitted model apply sets on the vehicle (an aux_set). */
static int
aux_model_wanted(struct session *s, const struct args *a, int *m)
{
	static const char *const words[] = { "best", "v", "two-slope", NULL };
	static const int vals[] = { AUX_SET_BEST, AUX_SET_V, AUX_SET_TWO };

	return word_opt(s, a, "model", words, vals, AUX_SET_BEST, m);
}

/*
 * Sets the vehicle's aux model to the v fit (aux.shape v, aux.per_degc,
 * aux.t_comfort) or the two-slope fit (aux.shape two-slope, aux.per_degc the
 * heating slope, aux.per_degc_cool the cooling slope, aux.t_comfort the balance).
 * aux_power keeps the non-climate load (the fit's base is the climate's own).
 */
static int
aux_apply(struct session *s, const struct aux_fit *af, int two)
{
	const struct ev_unit *degc = units_find_for("degC", Q_TEMP);
	const double *x = two ? af->two.x : af->v.x;
	double tc = two ? x[3] : x[2];

	if (params_set(&s->par, P_AUX_SHAPE, two ? "two-slope" : "v", NULL, &s->err) != 0 ||
	    params_set_si(&s->par, P_AUX_PER_DEGC, x[1], &s->err) != 0 ||
	    (two && params_set_si(&s->par, P_AUX_PER_DEGC_COOL, x[2], &s->err) != 0) ||
	    params_set_si(&s->par, P_AUX_T_COMFORT, units_to_si(degc, tc), &s->err) != 0)
		return -1;
	if (two)
		sess_info(s, "set aux.shape two-slope, aux.per_degc %.4g (heating), "
		    "aux.per_degc_cool %.4g W/degC and aux.t_comfort %.3g degC from the "
		    "two-slope model (aux_power keeps the non-climate load; apply=no only "
		    "reports)\n", x[1], x[2], tc);
	else
		sess_info(s, "set aux.shape v, aux.per_degc %.4g W/degC and aux.t_comfort "
		    "%.3g degC from the v model (aux_power keeps the non-climate load; "
		    "apply=no only reports)\n", x[1], tc);
	return 0;
}

static int
aux_fit_cmd(struct session *s, const struct args *a)
{
	static const char *const vn[] = { "base_W", "per_degc", "t_comfort_C" };
	static const char *const vu[] = { "W", "W/degC", "degC" };
	static const char *const tn[] = { "base_W", "heat_per_degc", "cool_per_degc",
		"t_balance_C" };
	static const char *const tu[] = { "W", "W/degC", "W/degC", "degC" };
	const struct ev_log *logs[ARGS_MAX];
	struct ev_logaux pts = { 0 };
	struct aux_fit af;
	struct ev_run *run;
	int i, apply, model;

	if (apply_wanted(s, a, &apply) != 0 || aux_model_wanted(s, a, &model) != 0 ||
	    get_logs(s, a->pos, a->npos, logs) != 0)
		return -1;
	for (i = 0; i < a->npos; i++)
		if (ev_logaux_add(&pts, logs[i], i, AUX_WINDOW_S, &s->err) != 0) {
			ev_logaux_free(&pts);
			return sess_fail(s);
		}
	if (aux_fit_run(pts.t, pts.p, pts.group, a->npos, pts.n, &af, &s->err) != 0) {
		ev_logaux_free(&pts);
		return sess_fail(s);
	}
	ev_logaux_free(&pts);
	run = run_new("auxfit", s->vehicle);
	run_use_schema(run, &aux_fit_schema);
	sess_out(s, "aux fit: heater + A/C power of %d log%s, %zu windows of %.0f s "
	    "(medians), ambient %.1f to %.1f degC\n", a->npos, a->npos == 1 ? "" : "s", af.n,
	    AUX_WINDOW_S, af.t_min, af.t_max);
	print_aux_model(s, run, "v", &af.v, vn, vu);
	print_aux_model(s, run, "two", &af.two, tn, tu);
	if (isfinite(af.dslope_se)) {
		sess_out(s, "  heating - cooling slope: %.4g +- %.3g W/degC (%.1f SE from the v's "
		    "equal slopes)\n", af.dslope, af.dslope_se,
		    af.dslope_se > 0 ? fabs(af.dslope) / af.dslope_se : INFINITY);
		run_set(run, "two.heat_minus_cool", af.dslope, "W/degC");
		run_set(run, "two.heat_minus_cool_se", af.dslope_se, "W/degC");
	} else {
		sess_out(s, "  heating - cooling slope: %.4g W/degC, uncertainty undetermined\n",
		    af.dslope);
		run_set(run, "two.heat_minus_cool", af.dslope, "W/degC");
	}
	if (af.best == AUX_MODEL_TWO_SLOPE)
		sess_out(s, "  best: two slopes, heating below t_balance and cooling above "
		    "(AICc lower by %.1f)\n", af.daic);
	else
		sess_out(s, "  best: v, one slope aux.per_degc both sides of aux.t_comfort "
		    "(two slopes change AICc by %+.1f; they need -%.0f)\n", -af.daic, AUX_DAIC_MIN);
	run_set(run, "best_two_slope", af.best == AUX_MODEL_TWO_SLOPE, "");
	run_set(run, "daic", af.daic, "");
	run_set(run, "windows", (double)af.n, "");
	sess_out(s, "  (standard errors assume independent windows; neighbouring windows are "
	    "correlated, so treat them as lower bounds)\n");
	if (apply) {
		int two = model == AUX_SET_TWO || (model == AUX_SET_BEST &&
		    af.best == AUX_MODEL_TWO_SLOPE);

		run_set(run, "set_two_slope", two, "");
		if (aux_apply(s, &af, two) != 0) {
			aux_fit_free(&af);
			run_free(run);
			return sess_fail(s);
		}
		if (!two && af.best == AUX_MODEL_TWO_SLOPE)
			sess_info(s, "note: model=v: the two-slope model fits these logs better "
			    "(model=best sets it)\n");
		if (two && af.best != AUX_MODEL_TWO_SLOPE)
			sess_info(s, "note: model=two-slope: the data do not support a second "
			    "slope by AICc (model=best keeps the v)\n");
	}
	aux_fit_free(&af);
	return sess_put_run(s, run, a->as);
}

static const struct cmd_opt fit_opts[] = {
	{ .key = "apply", .meta = "yes|no", .type = OPT_WORD, .complete = "yes|no",
	  .what = "set the vehicle's parameters to the fit (default: only when well determined)" },
	{ .key = "window", .meta = "S", .type = OPT_QUANTITY, .q = Q_TIME, .unit = "s",
	  .what = "length of each compared window, 1 s to 10 min (default 10 s)" },
	CMD_OPT_END
};

static const struct cmd_opt aux_fit_opts[] = {
	{ .key = "apply", .meta = "yes|no", .type = OPT_WORD, .complete = "yes|no",
	  .what = "set the vehicle's aux model to the fit (default yes)" },
	{ .key = "model", .meta = "best|v|two-slope", .type = OPT_WORD,
	  .complete = "best|v|two-slope",
	  .what = "which fitted model apply sets (default best: the one AICc picks)" },
	CMD_OPT_END
};

const struct cmd_entry cmd_fit_entry = {
	.name = "fit", .usage = "PARAM... to LOG...", .minargs = 3, .maxargs = ARGS_MAX,
	.opts = fit_opts, .flags = CMD_AS, .complete = { "@fit" }, .run = fit_run_cmd,
	.summary = "fit vehicle parameters to logged trips (least squares, with SEs)",
	.help = "Moves the named vehicle parameters, within their bounds (show PARAM),\n"
	    "until the modelled battery power matches the logs: each trip's logged speed\n"
	    "and grade (from elevation over 100 m) drive the backward model, and the mean\n"
	    "battery power of every window (window=10 s) is compared with the log's (V*I).\n"
	    "The auxiliary load of a window is aux_power plus the logged heater + A/C power\n"
	    "(window median, so short pulses of a bad channel do not count), or the aux\n"
	    "model at the logged ambient when the log has no such channel. The road load\n"
	    "is the vehicle's at each window's logged ambient temperature: the air density\n"
	    "is rho (set it for the trips' altitude and season) or, with rho.source ambient,\n"
	    "dry air at the logged temperature and elevation; crr rises by crr.per_degc\n"
	    "per degC below crr.t_ref (0: crr at any temperature). Bounded\n"
	    "Levenberg-Marquardt (numeric Jacobian); prints each estimate\n"
	    "+- its standard error, the correlations, the energy error and rms residual\n"
	    "per trip, and a warning naming parameters the trips cannot separate\n"
	    "(|correlation| > 0.95, a near-singular problem, SE over 50 %, no effect, or an\n"
	    "estimate stopped on its bound). LOG is a loaded log or a file; a pattern\n"
	    "expands to every file it matches (fit cda crr to tum/Trip*.csv).\n"
	    "Fittable: cda crr crr.per_degc eta_m eta_d eta_mc regen_eff aux_power aux.per_degc\n"
	    "aux.t_comfort mass, and with motor_losses coefficients the loss model's\n"
	    "loss_kc loss_ki loss_kw loss_c in place of eta_m and eta_mc (each refused\n"
	    "under the other model). With one gear, loss_ki and crr both scale with\n"
	    "speed and loss_kw and cda with its cube, loss_c and aux_power are both\n"
	    "constant: only braking and standstill windows separate them, and the\n"
	    "warning says when the trips do not. The vehicle is set to the fit only when it is well\n"
	    "determined (every estimate identifiable, off its bounds, SE at most 50 %, and\n"
	    "5 windows or more per parameter); otherwise it says why and leaves the\n"
	    "vehicle alone. apply=yes sets it anyway; apply=no only reports.\n"
	    "Results: applied (1 or 0), each PARAM and PARAM_se (display units), TRIP.energy_err_pct,\n"
	    "TRIP.rms_kW, rms_kW, windows, trips, identifiable (1 or 0), and\n"
	    "vehicle_matches_log (0 with a warning when a log's format names another\n"
	    "vehicle; a trip whose energy stays 30 % off is warned). Check a trip not\n"
	    "used in the fit with run log TRIP aux=log (the same model and grade; without\n"
	    "aux=log, run log takes the aux model instead of the logged heater power).\n"
	    "  fit cda crr aux_power to TripA32 TripB37\n",
};

static const struct cmd_entry aux_sub[] = {
	{ .name = "fit", .usage = "LOG...", .minargs = 1, .maxargs = ARGS_MAX,
	  .opts = aux_fit_opts, .flags = CMD_AS, .complete = { "@log" }, .run = aux_fit_cmd,
	  .summary = "fit the auxiliary (heater + A/C) load against ambient temperature",
	  .help = "Fits the logged heater + A/C power (medians of 60 s windows) against\n"
	    "the logged ambient temperature with two shapes: v, the vehicle's model\n"
	    "base + per_degc |T - t_comfort| (heating and cooling alike), and two slopes,\n"
	    "base + heat (T_b - T)+ + cool (T - T_b)+; prints both with standard errors\n"
	    "and the heating minus cooling slope +- its SE (how far the data are from\n"
	    "equal slopes). Picks two slopes only when they lower AICc by more than 2.\n"
	    "Needs logs with aux and ambient channels covering at least 10 degC. Sets the\n"
	    "vehicle's aux model to the one picked unless apply=no; model=v or\n"
	    "model=two-slope sets that one instead: v sets aux.shape v, aux.per_degc and\n"
	    "aux.t_comfort; two-slope sets aux.shape two-slope, aux.per_degc (heating),\n"
	    "aux.per_degc_cool and aux.t_comfort (the balance). Results: v.*, two.*, with\n"
	    "_se, two.heat_minus_cool(_se), best_two_slope (1 or 0), daic (AICc of v minus\n"
	    "two), windows, set_two_slope (1 or 0, when applied).\n" },
	CMD_SUB_END
};

const struct cmd_entry cmd_aux_entry = {
	.name = "aux", .summary = "the auxiliary-load model: aux fit LOG...",
	.help = "The auxiliary (heater + A/C) load model of the vehicle (aux_power,\n"
	    "aux.per_degc, aux.t_comfort, and with aux.shape two-slope aux.per_degc_cool),\n"
	    "fitted from logged trips with aux fit.",
	.sub = aux_sub, .defsub = NULL,
};
