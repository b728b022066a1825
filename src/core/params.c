/* The parameter registry: table, validation, formatting. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "curve.h"
#include "lex.h"
#include "params.h"
#include "xalloc.h"

const struct param_def param_table[P__COUNT] = {
#define PARAM(id, name, group, type, q, unit, min, max, def, sdef, flags, help) \
	{ name, group, type, q, unit, min, max, def, sdef, flags, help },
#define CHOICE(id, name, text)
#include "params-all.def"
#undef CHOICE
#undef PARAM
};

const struct param_choice_def param_choice_table[] = {
#define PARAM(id, ...)
#define CHOICE(id, name, text) { P_##id, PC_##id##_##name, text },
#include "params-all.def"
#undef CHOICE
#undef PARAM
};
const size_t param_choice_count = sizeof param_choice_table / sizeof param_choice_table[0];

static const struct ev_unit *
display_unit(const struct param_def *d)
{
	const struct ev_unit *u = units_find_for(d->unit, d->q);

	return u;
}

static double
to_si(const struct param_def *d, double v)
{
	const struct ev_unit *u = display_unit(d);

	return u ? units_to_si(u, v) : v;
}

static double
from_si(const struct param_def *d, double v)
{
	const struct ev_unit *u = display_unit(d);

	return u ? units_from_si(u, v) : v;
}

void
params_bounds_si(int id, double *lo, double *hi)
{
	const struct param_def *d = &param_table[id];

	*lo = d->type == PT_REAL ? to_si(d, d->min) : d->min;
	*hi = d->type == PT_REAL ? to_si(d, d->max) : d->max;
}

const char *
params_choice(int id, int i, char *buf, size_t n)
{
	const char *p = param_table[id].sdef;
	int k;

	if (param_table[id].type != PT_CHOICE || p == NULL)
		return NULL;
	for (k = 0; k < i; k++) {
		p = strchr(p, '|');
		if (p == NULL)
			return NULL;
		p++;
	}
	snprintf(buf, n, "%.*s", (int)strcspn(p, "|"), p);
	return buf;
}

void
params_reset(struct ev_params *p, int id)
{
	const struct param_def *d = &param_table[id];

	free(p->s[id]);
	p->s[id] = NULL;
	switch (d->type) {
	case PT_STRING:
	case PT_CURVE:
		p->s[id] = xstrdup(d->sdef ? d->sdef : "");
		p->v[id] = 0;
		break;
	case PT_CHOICE:
	case PT_BOOL:
	case PT_INT:
		p->v[id] = d->def;
		break;
	case PT_REAL:
		p->v[id] = to_si(d, d->def);
		break;
	}
}

void
params_init(struct ev_params *p)
{
	int i;

	memset(p, 0, sizeof *p);
	for (i = 0; i < P__COUNT; i++)
		params_reset(p, i);
}

void
params_copy(struct ev_params *dst, const struct ev_params *src)
{
	int i;

	if (dst == src)
		return;
	for (i = 0; i < P__COUNT; i++) {
		free(dst->s[i]);
		dst->v[i] = src->v[i];
		dst->s[i] = src->s[i] ? xstrdup(src->s[i]) : NULL;
	}
}

void
params_free(struct ev_params *p)
{
	int i;

	for (i = 0; i < P__COUNT; i++) {
		free(p->s[i]);
		p->s[i] = NULL;
	}
}

int
param_find(const char *name)
{
	int i;

	for (i = 0; i < P__COUNT; i++)
		if (strcmp(param_table[i].name, name) == 0)
			return i;
	return -1;
}

int
param_group_exists(const char *group)
{
	int i;

	for (i = 0; i < P__COUNT; i++)
		if (strcmp(param_table[i].group, group) == 0)
			return 1;
	return 0;
}

void
params_range(int id, char *buf, size_t n)
{
	const struct param_def *d = &param_table[id];
	char lo[32], hi[32];

	units_fmt(lo, sizeof lo, d->min);
	units_fmt(hi, sizeof hi, d->max);
	snprintf(buf, n, "[%s, %s]%s%s", lo, hi, d->unit[0] ? " " : "", d->unit);
}

static int
check_bounds(int id, double display, struct ev_err *err)
{
	const struct param_def *d = &param_table[id];
	char range[96], val[32];
	/* Allow for rounding in unit conversions at the bounds. */
	double tol = 1e-12 * fmax(1.0, fmax(fabs(d->min), fabs(d->max)));

	if (display < d->min - tol || display > d->max + tol) {
		params_range(id, range, sizeof range);
		units_fmt(val, sizeof val, display);
		return ev_err_set(err, "%s: %s%s%s is out of range %s", d->name, val,
		    d->unit[0] ? " " : "", d->unit, range);
	}
	return 0;
}

int
params_set_si(struct ev_params *p, int id, double si, struct ev_err *err)
{
	const struct param_def *d = &param_table[id];
	double disp;

	if (!isfinite(si))
		return ev_err_set(err, "%s: value is not finite", d->name);
	if (d->type == PT_STRING || d->type == PT_CURVE)
		return ev_err_set(err, "%s takes text, not a number", d->name);
	disp = d->type == PT_REAL ? from_si(d, si) : si;
	if (check_bounds(id, disp, err) != 0)
		return -1;
	if (d->type == PT_INT && disp != floor(disp))
		return ev_err_set(err, "%s: expected a whole number", d->name);
	p->v[id] = si;
	return 0;
}

int
params_plot_size(const char *v, int *w, int *h, struct ev_err *err)
{
	char *end;
	long a, b;

	a = strtol(v, &end, 10);
	if (end != v && isdigit((unsigned char)*v) && (*end == 'x' || *end == 'X')) {
		const char *q = end + 1;

		b = strtol(q, &end, 10);
		if (end != q && isdigit((unsigned char)*q) && *end == '\0' && a >= 100 &&
		    a <= 10000 && b >= 100 && b <= 10000) {
			if (w != NULL)
				*w = (int)a;
			if (h != NULL)
				*h = (int)b;
			return 0;
		}
	}
	return ev_err_set(err, "plot.size: expected WIDTHxHEIGHT in pixels, each 100 to 10000 "
	    "(e.g. 900x600), got \"%s\"", v);
}

/*
 * ocv_curve is one cell's open-circuit voltage: above 0 V, not above 5 V (no cell
 * chemistry reaches it, but a pack's voltage typed in by mistake does, and would
 * multiply every voltage and power by cells_series), at SOCs in 0..100 %, and not
 * falling as the SOC rises.
 */
static int
ocv_check(const struct ev_curve *c, struct ev_err *err)
{
	int i;

	for (i = 0; i < c->n; i++) {
		if (c->x[i] < 0 || c->x[i] > 100)
			return ev_err_set(err, "ocv_curve: SOC %g %% is outside 0..100 %%", c->x[i]);
		if (!(c->y[i] > 0))
			return ev_err_set(err, "ocv_curve: %g V at %g %%: a cell's open-circuit "
			    "voltage is above 0 V", c->y[i], c->x[i]);
		if (c->y[i] > 5)
			return ev_err_set(err, "ocv_curve: %g V at %g %% is above 5 V: the table is "
			    "one cell's open-circuit voltage (the pack's is cells_series times it)",
			    c->y[i], c->x[i]);
		if (i > 0 && c->y[i] < c->y[i - 1])
			return ev_err_set(err, "ocv_curve: the voltage falls from %g V at %g %% to "
			    "%g V at %g %%; a cell's open-circuit voltage rises with its state of "
			    "charge", c->y[i - 1], c->x[i - 1], c->y[i], c->x[i]);
	}
	return 0;
}

int
params_set(struct ev_params *p, int id, const char *value, const char *unit,
    struct ev_err *err)
{
	const struct param_def *d = &param_table[id];
	struct ev_curve c;
	char buf[64];
	double si;
	int i;

	switch (d->type) {
	case PT_STRING:
		if (unit != NULL)
			return ev_err_set(err, "%s: expected one word (quote text with spaces)", d->name);
		if (id == P_PLOT_SIZE && params_plot_size(value, NULL, NULL, err) != 0)
			return -1;
		free(p->s[id]);
		p->s[id] = xstrdup(value);
		return 0;
	case PT_CURVE:
		if (unit != NULL)
			return ev_err_set(err, "%s: expected one quoted table \"x:y x:y ...\"", d->name);
		if (ev_curve_parse(value, 1, 1, &c, err) != 0) {
			ev_err_prefix(err, "%s", d->name);
			return -1;
		}
		if (id == P_OCV_CURVE && ocv_check(&c, err) != 0)
			return -1;
		free(p->s[id]);
		p->s[id] = xstrdup(value);
		return 0;
	case PT_CHOICE:
		for (i = 0; params_choice(id, i, buf, sizeof buf) != NULL; i++)
			if (strcmp(buf, value) == 0) {
				p->v[id] = i;
				return 0;
			}
		return ev_err_set(err, "%s: unknown value \"%s\"; expected one of: %s",
		    d->name, value, d->sdef);
	case PT_BOOL:
		if (!strcmp(value, "on") || !strcmp(value, "yes") || !strcmp(value, "true") ||
		    !strcmp(value, "1"))
			p->v[id] = 1;
		else if (!strcmp(value, "off") || !strcmp(value, "no") ||
		    !strcmp(value, "false") || !strcmp(value, "0"))
			p->v[id] = 0;
		else
			return ev_err_set(err, "%s: expected on or off, got \"%s\"", d->name, value);
		return 0;
	case PT_INT:
	case PT_REAL:
		if (units_parse(value, unit, d->q, d->unit, &si, err) != 0) {
			ev_err_prefix(err, "%s", d->name);
			return -1;
		}
		return params_set_si(p, id, si, err);
	}
	return ev_err_set(err, "%s: bad parameter type", d->name);
}

double
params_display(const struct ev_params *p, int id)
{
	const struct param_def *d = &param_table[id];

	return d->type == PT_REAL ? from_si(d, p->v[id]) : p->v[id];
}

void
params_format(const struct ev_params *p, int id, char *buf, size_t n)
{
	const struct param_def *d = &param_table[id];
	char num[48];

	switch (d->type) {
	case PT_STRING:
	case PT_CURVE:
		{
			char *q = params_format_alloc(p, id, 0);

			snprintf(buf, n, "%s", q);
			free(q);
		}
		return;
	case PT_CHOICE:
		if (params_choice(id, (int)p->v[id], num, sizeof num) == NULL)
			snprintf(num, sizeof num, "?");
		snprintf(buf, n, "%s", num);
		return;
	case PT_BOOL:
		snprintf(buf, n, "%s", p->v[id] != 0 ? "on" : "off");
		return;
	case PT_INT:
	case PT_REAL:
		units_fmt(num, sizeof num, params_display(p, id));
		snprintf(buf, n, "%s%s%s", num, d->unit[0] ? " " : "", d->unit);
		return;
	}
}

char *
params_format_alloc(const struct ev_params *p, int id, int exact)
{
	char buf[128];

	if (param_table[id].type == PT_STRING || param_table[id].type == PT_CURVE) {
		if (p->s[id] == NULL || p->s[id][0] == '\0')
			return xstrdup("\"\"");
		return lex_quote(p->s[id]);
	}
	if (exact)
		params_format_exact(p, id, buf, sizeof buf);
	else
		params_format(p, id, buf, sizeof buf);
	return xstrdup(buf);
}

/* The SI unit (factor 1, offset 0) of quantity q. */
static const char *
si_unit(enum ev_quantity q)
{
	const struct ev_unit *u;
	size_t i;

	for (i = 0; (u = units_at(i)) != NULL; i++)
		if (u->q == q && u->factor == 1 && u->offset == 0)
			return u->name;
	return "";
}

void
params_format_exact(const struct ev_params *p, int id, char *buf, size_t n)
{
	const struct param_def *d = &param_table[id];
	const int digits[] = { 10, 17 };
	double disp, back;
	size_t i;

	if (d->type != PT_REAL) {
		params_format(p, id, buf, n);
		return;
	}
	disp = params_display(p, id);
	for (i = 0; i < 2; i++) {
		char num[48];

		snprintf(num, sizeof num, "%.*g", digits[i], disp == 0 ? 0.0 : disp);
		back = to_si(d, strtod(num, NULL));
		if (back == p->v[id]) {
			snprintf(buf, n, "%s%s%s", num, d->unit[0] ? " " : "", d->unit);
			return;
		}
	}
	snprintf(buf, n, "%.17g %s", p->v[id], si_unit(d->q));
}
