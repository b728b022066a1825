/*
 * gnuplot scripts from runs, without gnuplot: the data as inline datablocks
 * ($name << EOD ... EOD, numbers with %.17g), axis labels with units, titles naming
 * vehicle, course and run, and the named recipes for the thesis figures. The text
 * written here carries no terminal or output settings (src/ui/plot.c adds those), so
 * it can be unit-tested and reused by the dashboard.
 */
#ifndef EV_PLOTSCRIPT_H
#define EV_PLOTSCRIPT_H

#include <stddef.h>

#include "err.h"
#include "results.h"
#include "xalloc.h"

/*
 * Appends s as a gnuplot single-quoted string ('...', a quote doubled, control bytes
 * as spaces): gnuplot runs no command and substitutes nothing from it. Every string
 * that reaches gnuplot (labels, titles, fonts, paths) goes through here.
 */
void ps_quote(struct ev_strbuf *b, const char *s);
/* Nonzero if s holds a control byte (which ps_quote would alter: refuse paths). */
int ps_has_ctrl(const char *s);
/*
 * Whether the plot file at path is complete for its type (ext ".png": ends with the
 * IEND chunk; ".svg": ends with </svg>; ".pdf": %%EOF in its last 1 KiB). Sets err
 * to what is wrong ("empty", "truncated (no IEND chunk): disk full?").
 */
int ps_file_complete(const char *path, const char *ext, struct ev_err *err);
/* A series name in words ("speed" for v, "regression" for dte_regr), or NULL. */
const char *ps_words(const char *name);
/*
 * "speed (km/h)": the series in words (its name when it has none) and its unit, or
 * just the words when it has no unit. Caller frees.
 */
char *ps_label(const struct ev_series *s);
/*
 * Appends a datablock $name of ncols columns, one row per sample; the series must
 * have equal lengths. Non-finite values are written as NaN (gnuplot skips them).
 */
void ps_datablock(struct ev_strbuf *b, const char *name,
    const struct ev_series *const *cols, size_t ncols);
/*
 * The title of a plot: "what: context (run NAME)", context being the session's
 * "vehicle, course" or the run's own title when it has one. Caller frees.
 */
char *ps_title(const struct ev_run *r, const char *what, const char *context);

/*
 * Plots series ys[0..ny-1] of run r against series x (NULL: "t" if present, else
 * the first series). Refuses unknown series, series of different lengths and more
 * than two different units (the second unit goes on the right-hand axis).
 */
int ps_series_plot(struct ev_strbuf *b, const struct ev_run *r, const char *const *ys,
    int ny, const char *x, const char *context, struct ev_err *err);

/*
 * Overlays series of several runs: ys[i] of runs[i], each against that run's
 * series x (NULL: "t" if the first run has it, else its first series), so runs of
 * different lengths can share a plot (constant speed vs constant power vs mean).
 * Lines are titled RUN:SERIES; units as in ps_series_plot.
 */
int ps_overlay_plot(struct ev_strbuf *b, const struct ev_run *const *runs,
    const char *const *ys, int ny, const char *x, const char *context,
    struct ev_err *err);

/* A recipe: one thesis figure from one kind of run. */
struct ps_recipe {
	const char *name;	/* "energy" */
	const char *help;	/* what it shows */
	const char *kind;	/* the run kind it needs ("size") */
	const char *hint;	/* a command that makes one */
	int (*write)(struct ev_strbuf *b, const struct ev_run *r, const char *context,
	    struct ev_err *err);
};

/* Recipes of the DTE extensions (plotscript-dtex.c): vstar, reach, score. */
int ps_rec_vstar(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_reach(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_score(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_adapt(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);

/* Logged vs modelled battery power and energy of run log (plotscript-log.c). */
int ps_rec_logpower(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);

extern const struct ps_recipe ps_recipes[];
extern const size_t ps_nrecipes;

/* The recipe called name, or NULL. */
const struct ps_recipe *ps_recipe_find(const char *name);

/*
 * Histogram of the finite values of series a and b on common bins: nbins equal bins
 * (0 picks ceil(sqrt(n)) clamped to [5, 50], n the larger count) from the smallest
 * to the largest value of either. Allocates *centre, *ca, *cb (counts per bin; the
 * caller frees them) and returns the number of bins, or -1 when there are no values.
 */
int ps_histogram(const struct ev_series *a, const struct ev_series *b, int nbins,
    double **centre, double **ca, double **cb);

/*
 * Saves the figure script body as the gnuplot script path (FILE.gp) with each
 * datablock in a file beside it (FILE-NAME.dat), read by its relative name; a
 * header comment says what it is (what) and how to run it. Files are written
 * atomically. Appends to wrote what was written ("fig.gp (data: fig-energy.dat)").
 */
int ps_save(const char *body, const char *path, const char *what, struct ev_strbuf *wrote,
    struct ev_err *err);

#endif
