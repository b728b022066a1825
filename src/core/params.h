/*
 * The parameter registry: one table, built from the params-*.def files, of every
 * parameter's name, group, type, quantity, display unit, bounds, default and help.
 * Values are held in SI (struct ev_params) and converted only for display.
 */
#ifndef EV_PARAMS_H
#define EV_PARAMS_H

#include <stddef.h>

#include "err.h"
#include "units.h"

enum param_type {
	PT_REAL,
	PT_INT,
	PT_BOOL,
	PT_CHOICE,	/* one of "a|b|c"; stored as the index */
	PT_STRING,
	PT_CURVE,	/* a table "x:y x:y ..." in display units */
};

#define PF_VEHICLE 0x1	/* part of a vehicle: written by `vehicle save` */

struct param_def {
	const char *name;
	const char *group;
	enum param_type type;
	enum ev_quantity q;
	const char *unit;
	double min, max, def;	/* display units */
	const char *sdef;	/* string default, or choices for PT_CHOICE */
	int flags;
	const char *help;
};

enum param_id {
#define PARAM(id, ...) P_##id,
#define CHOICE(id, name, text)
#include "params-all.def"
#undef CHOICE
#undef PARAM
	P__COUNT
};

/* The position of every PARAM and CHOICE row (only to number the choices below). */
enum param_row {
#define PARAM(id, ...) PR_##id,
#define CHOICE(id, name, text) PR_##id##_##name,
#include "params-all.def"
#undef CHOICE
#undef PARAM
	PR__COUNT
};

/*
 * The choices of PT_CHOICE parameters by name: the index a value is stored as, e.g.
 * PC_PLOT_TERMINAL_DUMB == 1 for "auto|dumb|...". (A choice's CHOICE row follows its
 * PARAM row, so its index is its distance from that row.)
 */
enum param_choice {
#define PARAM(id, ...)
#define CHOICE(id, name, text) PC_##id##_##name = PR_##id##_##name - PR_##id - 1,
#include "params-all.def"
#undef CHOICE
#undef PARAM
};

/* The CHOICE rows, for the test that checks them against their PARAM rows. */
struct param_choice_def {
	int param;		/* P_* */
	int index;		/* PC_* */
	const char *text;	/* the choice as typed */
};
extern const struct param_choice_def param_choice_table[];
extern const size_t param_choice_count;

extern const struct param_def param_table[P__COUNT];

struct ev_params {
	double v[P__COUNT];	/* SI value; choice index; bool 0/1 */
	char *s[P__COUNT];	/* PT_STRING and PT_CURVE text */
};

void params_init(struct ev_params *p);
void params_reset(struct ev_params *p, int id);
void params_copy(struct ev_params *dst, const struct ev_params *src);
void params_free(struct ev_params *p);

/* Index of the parameter called name, or -1. */
int param_find(const char *name);
/* True when some parameter is in group. */
int param_group_exists(const char *group);

/*
 * Sets parameter id from text (and an optional separate unit word). A value outside
 * the bounds, of the wrong quantity or malformed is refused and nothing changes.
 */
/* plot.size "900x600": width and height in pixels (each 100 to 10000); w, h may be NULL. */
int params_plot_size(const char *v, int *w, int *h, struct ev_err *err);
int params_set(struct ev_params *p, int id, const char *value, const char *unit,
    struct ev_err *err);
/* The bounds of parameter id in SI (what params_set_si accepts). */
void params_bounds_si(int id, double *lo, double *hi);
/* Sets from an SI number, with the same bounds check. */
int params_set_si(struct ev_params *p, int id, double si, struct ev_err *err);
/* "311 kg", "0.025", "semi-implicit", "\"0:3 100:4\"". */
void params_format(const struct ev_params *p, int id, char *buf, size_t n);
/*
 * Like params_format, but the text converts back to exactly the stored value
 * (falls back to 17 digits, then to the SI unit): `vehicle save` uses it.
 */
/*
 * The value as params_format_exact writes it, never cut off (a long ocv_curve),
 * with text quoted for the command language (lex_quote: \" and \\ escaped), so
 * "set NAME VALUE" restores it exactly. Caller frees.
 */
char *params_format_alloc(const struct ev_params *p, int id, int exact);
void params_format_exact(const struct ev_params *p, int id, char *buf, size_t n);
/* The value in display units as a bare number (reals and ints). */
double params_display(const struct ev_params *p, int id);
/* "[1, 100000] kg" */
void params_range(int id, char *buf, size_t n);
/* The i-th choice of a PT_CHOICE parameter (NULL past the end). */
const char *params_choice(int id, int i, char *buf, size_t n);

/* Shorthand for the SI value of a real or integer parameter. */
static inline double
par(const struct ev_params *p, int id)
{
	return p->v[id];
}

#endif
