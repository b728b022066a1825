/* The dte feature's session state: the trained model and the speed source. */
#ifndef EV_DTE_SESSION_H
#define EV_DTE_SESSION_H

#include "cmd.h"
#include "dte.h"
#include "markov.h"
#include "session.h"

/* The Markov source's configuration: the session's model and generator options. */
struct dte_markov_source {
	const struct markov_model *m;
	struct markov_gen_opts go;	/* markov.tol, markov.segment (markov_conf_init) */
};

struct dte_state {
	struct dte_model model;
	struct dte_markov_source markov;	/* dte_open_source's cfg for dte.source markov */
	struct dte_cyclemix mix;
	char *mix_dir;		/* folder the cycle mix was loaded from */
	char seed_origin[64];	/* the text of dte_seed_origin, kept for the caller */
};

/* The state, created on first use. */
struct dte_state *dte_state_get(struct session *s);
/* Frees the session's state (registered with sess_atfree on creation). */
void dte_state_free(struct session *s);
/* The speed source of every discharge command (one place to switch it). */
int dte_open_source(struct session *s, struct dte_source_kind *sk);
/* Vehicle/aux configuration and estimator options from the session's parameters. */
int dte_session_conf(struct session *s, struct dte_conf *c, struct dte_opts *o);
/* A parsed seed= option, or (opt NULL) a fresh seed drawn from the session generator. */
void dte_session_seed(struct session *s, const struct cmd_optval *opt, uint64_t *seed);
/*
 * How a header says where its seed came from: "" when seed=N was given, else
 * " drawn from session seed 5" (the `seed` command seeds that generator; the
 * seed printed is the command's own, and seed=N repeats the draw).
 */
const char *dte_seed_origin(struct session *s, const struct cmd_optval *opt);
/*
 * Fingerprints for shard files: the vehicle parameters, the source choice and the
 * evaluation settings (threads and the series cap excluded: they change no record);
 * and the speed source's data (the Markov model's text, or the cycle mix).
 */
uint64_t dte_session_params_hash(struct session *s, const struct dte_opts *o);
/*
 * Every setting that changes a discharge's numbers, "NAME VALUE" lines (vehicle,
 * road incl. gravity, battery, aux, braking, dte evaluation, dt, integrator, and
 * the motor map's contents), for shards and models. Caller frees.
 */
char *dte_session_settings(struct session *s);
/*
 * The model's vehicle record against the session: 1 trained for these settings,
 * 0 for other ones (*why: "NAME (TRAINED vs NOW), ...", caller frees), -1 unknown
 * (a model file without the record).
 */
int dte_model_vehicle(struct session *s, char **why);
/*
 * Says in the output when the model was trained for another vehicle or an unknown
 * one (file: the model file, or NULL after a command's own output) and sets the
 * result model_vehicle_match (1, 0 or -1 as above) in run (may be NULL), for
 * scripts to test. Every command that uses the model calls it last.
 */
int dte_model_vehicle_note(struct session *s, const char *file, struct ev_run *run);
/*
 * The same for any vehicle record (vehicle and settings, NULL: none): a merged
 * study's model (dte merge). who names the model in the warning; unknown is the
 * warning when there is no record.
 */
int dte_record_vehicle_note(struct session *s, const char *who, const char *unknown,
    const char *vehicle, const char *settings, struct ev_run *run);
uint64_t dte_source_hash(struct session *s, const struct dte_source_kind *sk);
/*
 * Issue 20 (cmd-dte-score.c): restarts the model's adaptive regression from the
 * dte.rls_* parameters (after dte train and dte load); the sub-commands dte adapt
 * and dte score.
 */
int dte_session_adapt_reset(struct session *s);
/* dte run, study, score and adapt train with the defaults first when there is no model. */
int dte_ensure_model(struct session *s);
/* The Markov source with aggressive driving throughout (refused for the cycle mix). */
int dte_open_source_aggressive(struct session *s, struct dte_source_kind *sk);
int dte_adapt_run(struct session *s, const struct args *a);
int dte_score_run(struct session *s, const struct args *a);
extern const struct cmd_opt dte_adapt_opts[], dte_score_opts[];
/* The results of dte run and replay, train, shard, errcurve, score and adapt (results.h). */
extern const struct run_schema dte_run_schema, dte_train_schema, dte_shard_schema;
extern const struct run_schema errcurve_schema, dte_score_schema, dte_adapt_schema;

/* dte study and dte merge (cmd-dte-study.c), rows of dte's sub-command table. */
int dte_study_run(struct session *s, const struct args *a);
int dte_merge_run(struct session *s, const struct args *a);
/* The tables' helpers: a result or NaN, a p-value, a change of |error| in words. */
double dte_result_or_nan(const struct ev_run *run, const char *name);
const char *dte_pval_str(char *buf, size_t n, double p);
const char *dte_change_str(char *buf, size_t n, double pct);

/* Parses "LO:HI" temperatures (degC, or with units on each). */
int dte_parse_temps(struct session *s, const char *text, double *lo, double *hi);
/* Custom parsers of the options templates: temps=LO:HI (v, v2) and temp=T (v). */
int dte_opt_temps(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v);
int dte_opt_temp(struct session *s, const struct cmd_opt *o, const char *text,
    struct cmd_optval *v);
/* The options every discharge command shares. */
#define DTE_OPT_TEMP { .key = "temp", .meta = "T", .type = OPT_CUSTOM, \
	.parse = dte_opt_temp, \
	.what = "ambient temperature, -40 to 60 degC (default: random in the range)" }
#define DTE_OPT_TEMPS { .key = "temps", .meta = "LO:HI", .type = OPT_CUSTOM, \
	.parse = dte_opt_temps, .what = "range of the random temperatures, degC (0:22)" }

#endif
