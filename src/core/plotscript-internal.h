/*
 * What the plotscript*.c files share: the small writers every figure script uses
 * (quoted commands, labels that stay readable on the dumb terminal, series lookups
 * that explain what is missing) and the recipes registered in plotscript.c's table.
 */
#ifndef EV_PLOTSCRIPT_INTERNAL_H
#define EV_PLOTSCRIPT_INTERNAL_H

#include "plotscript.h"

/* A number as gnuplot reads it back exactly (%.17g), NaN when not finite. */
void ps_put_num(struct ev_strbuf *b, double v);
/* "CMD 'TEXT'\n", TEXT quoted. */
void ps_cmd_str(struct ev_strbuf *b, const char *cmd, const char *text);
/* The y (and y2, may be NULL) labels; above the axes on the dumb terminal. */
void ps_ylabels(struct ev_strbuf *b, const char *y1, const char *y2);
/* An axis label from a series: "v (km/h)". */
void ps_set_label(struct ev_strbuf *b, const char *axis, const struct ev_series *s);
/* An axis label of what is shown, with the unit: "power (kW)". */
void ps_label_unit(struct ev_strbuf *b, const char *axis, const char *what,
    const char *unit);
void ps_set_title(struct ev_strbuf *b, const struct ev_run *r, const char *what,
    const char *context);
/* " title 'T'" after one plot element. */
void ps_elem_title(struct ev_strbuf *b, const char *t);
/* Series name of run r, or NULL with err naming what is missing or empty. */
const struct ev_series *ps_need(const struct ev_run *r, const char *name,
    struct ev_err *err);
/* 0 if a and b have equal lengths, else -1 with err saying so. */
int ps_same_length(const struct ev_run *r, const struct ev_series *a,
    const struct ev_series *b, struct ev_err *err);
/* Units equal, NULL being "". */
int ps_unit_eq(const char *a, const char *b);
/* Grid, key, autoscale: what every figure starts with. */
void ps_preamble(struct ev_strbuf *b);
/* A multiplot grid big enough for n panels: rows and columns. */
void ps_layout(size_t n, size_t *rows, size_t *cols);
/* Whether a series holds more than one value. */
int ps_varies(const struct ev_series *s);

/* The recipes (plotscript-part1.c, -sweep.c, -markov.c, -dte.c). */
int ps_rec_fullthrottle(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_energy(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
/* A 2-D sweep (swept_params 2): its first two series are the parameters. */
int ps_is_grid(const struct ev_run *r);
int ps_grid_plot(struct ev_strbuf *b, const struct ev_run *r, const char *y, const char *x,
    const char *context, struct ev_err *err);
int ps_rec_sweep(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_profile(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_tpm(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_dte(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_keyon(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_errcurve(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);

#endif
