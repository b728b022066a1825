/* Unit tests of the gnuplot script writers, on runs built here (no gnuplot needed). */
#include <stdlib.h>
#include <string.h>

#include <stdio.h>
#include <unistd.h>

#include "fileio.h"
#include "plotscript.h"
#include "tap.h"

#define has(text, needle, ...) ok((text) != NULL && strstr((text), (needle)) != NULL, __VA_ARGS__)
#define hasnt(text, needle, ...) ok((text) == NULL || strstr((text), (needle)) == NULL, __VA_ARGS__)

/*
 * With EVBENCH_PLOTSCRIPT_DIR set, each recipe's script is also written there as
 * NAME.gp, so tests/e2e/plot.sh can check that real gnuplot accepts every one.
 */
static void
dump(const char *name, const struct ev_strbuf *b)
{
	const char *dir = getenv("EVBENCH_PLOTSCRIPT_DIR");
	char *path;
	FILE *f;

	if (dir == NULL || *dir == '\0' || b->s == NULL)
		return;
	path = xasprintf("%s/%s.gp", dir, name);
	if ((f = fopen(path, "w")) != NULL) {
		fputs(b->s, f);
		fclose(f);
	}
	free(path);
}

static void
add(struct ev_run *r, const char *name, const char *unit, const double *v, size_t n)
{
	struct ev_series *s = run_series(r, name, unit);
	size_t i;

	for (i = 0; i < n; i++)
		series_push(s, v[i]);
}

static void
test_basics(void)
{
	struct ev_strbuf b = { 0 };
	struct ev_run *r = run_new("import", NULL);
	const struct ev_series *c[2];
	double a[] = { 0.1, -0.0, 1e300 }, t[] = { 1.0 / 3, 2, NAN };
	char *l;

	ps_quote(&b, "a\"b\\c\nd");
	is_str(b.s, "'a\"b\\c d'", "quote: single-quoted, \" and \\ kept, newline a space");
	sb_free(&b);
	ps_quote(&b, "it's `touch X` system(\"id\"); @m\x1b[2J\a\r\n\x7f");
	is_str(b.s, "'it''s `touch X` system(\"id\"); @m [2J    '",
	    "quote: a quote doubled, backquotes inert, control bytes as spaces");
	ok(ps_has_ctrl("a\nb") && ps_has_ctrl("\x1b") && !ps_has_ctrl("a b\xc3\xa9"),
	    "control bytes detected, UTF-8 kept");
	sb_free(&b);
	add(r, "v", "km/h", a, 3);
	add(r, "x", "", t, 3);
	l = ps_label(&r->se[0]);
	is_str(l, "speed (km/h)", "label: the series in words, with the unit");
	free(l);
	l = ps_label(&r->se[1]);
	is_str(l, "distance", "label without a unit: the words alone");
	free(l);
	r->se[1].name[0] = 'q';
	l = ps_label(&r->se[1]);
	is_str(l, "q", "label of a series with no words: its name");
	free(l);
	c[0] = &r->se[0];
	c[1] = &r->se[1];
	ps_datablock(&b, "d", c, 2);
	is_str(b.s, "$d << EOD\n0.10000000000000001 0.33333333333333331\n0 2\n1.0000000000000001e+300 NaN\nEOD\n",
	    "datablock: 17-digit numbers, -0 as 0, NaN for non-finite");
	sb_free(&b);
	run_free(r);
}

static void
test_titles(void)
{
	struct ev_run *r = run_new("size", "ttzero2011, tt-mountain");
	char *t;

	t = ps_title(r, "Energy bounds", "other, course");
	is_str(t, "Energy bounds: ttzero2011, tt-mountain (run size)", "title prefers the run's own title");
	free(t);
	free(r->title);
	r->title = xstrdup("size");
	free(r->name);
	r->name = xstrdup("mine");
	t = ps_title(r, "Energy bounds", "sedan-ev, udds");
	is_str(t, "Energy bounds: sedan-ev, udds (run mine)", "title falls back to the session's vehicle and course");
	free(t);
	run_free(r);
}

static void
test_series_plot(void)
{
	struct ev_run *r = run_new("import", "log");
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	double t[] = { 0, 1, 2 }, v[] = { 0, 10, 20 }, p[] = { 1, 2, 3 }, e[] = { 0, 0.5, 1 };
	double sh[] = { 1, 2 };
	const char *ys2[] = { "v", "p" }, *ys3[] = { "v", "p", "e" }, *ysh[] = { "short" };
	const char *ysn[] = { "nosuch" }, *ysv[] = { "v" };

	add(r, "n", "", p, 3);
	add(r, "t", "s", t, 3);
	add(r, "v", "km/h", v, 3);
	add(r, "p", "kW", p, 3);
	add(r, "e", "kWh", e, 3);
	add(r, "short", "", sh, 2);
	ok(ps_series_plot(&b, r, ys2, 2, NULL, "ctx", &err) == 0, "plot v p: accepted");
	has(b.s, "$evb << EOD\n0 0 1\n1 10 2\n2 20 3\nEOD\n", "plot v p: datablock t v p (default X is t)");
	has(b.s, "set xlabel 'time (s)'", "plot v p: x label in words with unit");
	has(b.s, "set ylabel 'speed (km/h)'", "plot v p: y label in words with unit");
	has(b.s, "set y2label 'p (kW)'", "plot v p: second unit on the right axis");
	has(b.s, "using 1:3 with lines lw 2 axes x1y2 title 'p (kW)'", "plot v p: p drawn on y2");
	has(b.s, "set title 'v, p vs t: log (run import)'", "plot v p: title names run");
	has(b.s, "set label 901 'speed (km/h)'", "plot v p: labels placed for text terminals too");
	dump("series", &b);
	sb_free(&b);
	ok(ps_series_plot(&b, r, ys3, 3, NULL, "ctx", &err) == -1, "plot v p e: three units refused");
	is_str(err.msg, "at most two different units can share a plot (km/h, kW and kWh); plot them separately",
	    "plot v p e: message names the units");
	sb_free(&b);
	ok(ps_series_plot(&b, r, ysh, 1, NULL, "ctx", &err) == -1, "series of different lengths refused");
	is_str(err.msg, "series t (3 values) and short (2 values) of run \"import\" differ in length; "
	    "plot series of one table together", "length message names both series");
	sb_free(&b);
	ok(ps_series_plot(&b, r, ysn, 1, "p", "ctx", &err) == -1, "unknown series refused");
	is_str(err.msg, "run \"import\" has no series \"nosuch\"", "unknown series message");
	sb_free(&b);
	ok(ps_series_plot(&b, r, ysv, 1, "p", "ctx", &err) == 0, "plot v vs p");
	has(b.s, "$evb << EOD\n1 0\n2 10\n3 20\nEOD\n", "plot v vs p: X column first");
	hasnt(b.s, "y2label '", "one unit: no right-hand label");
	sb_free(&b);
	run_free(r);

	/* Without a series t, the first series is X. */
	r = run_new("import", NULL);
	add(r, "time_s", "s", t, 3);
	add(r, "speed", "m/s", v, 3);
	ok(ps_series_plot(&b, r, ysv + 0, 0, NULL, "", &err) == -1, "no Y series refused");
	{
		const char *y[] = { "speed" };

		ok(ps_series_plot(&b, r, y, 1, NULL, "", &err) == 0, "plot speed");
		has(b.s, "set xlabel 'time_s (s)'", "default X is the first series without t");
	}
	sb_free(&b);
	run_free(r);
}

static void
test_overlay(void)
{
	struct ev_run *a = run_new("constspeed", NULL), *c = run_new("constpower", NULL);
	const struct ev_run *runs[3];
	const char *ys[3] = { "e_b", "e_b", "v" };
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	double x3[] = { 0, 1, 2 }, e3[] = { 0, 0.5, 1 }, x2[] = { 0, 2 }, e2[] = { 0, 1.5 };

	add(a, "x", "km", x3, 3);
	add(a, "e_b", "kWh", e3, 3);
	add(c, "x", "km", x2, 2);
	add(c, "e_b", "kWh", e2, 2);
	add(c, "v", "km/h", x2, 2);
	runs[0] = a;
	runs[1] = c;
	runs[2] = c;
	ok(ps_overlay_plot(&b, runs, ys, 3, "x", "ttzero2011, tt-mountain", &err) == 0,
	    "overlay of two runs of different lengths");
	has(b.s, "$evb0 << EOD\n0 0\n1 0.5\n2 1\nEOD\n$evb1 << EOD\n0 0\n2 1.5\nEOD\n",
	    "overlay: one datablock per line, each with its run's x");
	has(b.s, "title 'constspeed: battery energy used'", "overlay: lines titled RUN: words");
	has(b.s, "$evb2 using 1:2 with lines lw 2 axes x1y2", "overlay: the second unit on y2");
	has(b.s, "set title 'battery energy used, speed vs distance: ttzero2011, tt-mountain (runs constspeed, constpower)'",
	    "overlay: title names the runs once each");
	dump("overlay", &b);
	sb_free(&b);
	ys[1] = "nosuch";
	ok(ps_overlay_plot(&b, runs, ys, 2, "x", "", &err) == -1, "overlay: unknown series refused");
	is_str(err.msg, "run \"constpower\" has no series \"nosuch\"", "overlay: names the run");
	sb_free(&b);
	run_free(a);
	run_free(c);
}

static void
test_recipes(void)
{
	struct ev_strbuf b = { 0 };
	struct ev_err err;
	struct ev_run *r;
	const struct ps_recipe *rc;
	double a3[] = { 10, 20, 30 }, b3[] = { 20, 19, 18 }, c3[] = { 0.5, 4, 13.5 };
	double t2[] = { 0, 1 }, v2[] = { 0, 5 };
	size_t i;

	{
		/* Every recipe the docs name; other branches add rows, so no exact count. */
		static const char *const names[] = { "fullthrottle", "energy", "sweep", "profile",
		    "tpm", "dte", "keyon", "errcurve", "vstar", "reach", "score", "adapt", "lap",
		    "course", "budget", "sprocket" };
		size_t k, found = 0;

		for (k = 0; k < sizeof names / sizeof names[0]; k++)
			found += ps_recipe_find(names[k]) != NULL;
		ok(found == sizeof names / sizeof names[0] && ps_nrecipes >= found,
		    "the documented recipes exist (%zu of %zu)", found, sizeof names / sizeof names[0]);
	}
	for (i = 0; i < ps_nrecipes; i++)
		ok(ps_recipe_find(ps_recipes[i].name) == &ps_recipes[i] && ps_recipes[i].kind &&
		    ps_recipes[i].hint && ps_recipes[i].help, "recipe %s: kind, hint, help", ps_recipes[i].name);
	ok(ps_recipe_find("nosuch") == NULL, "unknown recipe");

	rc = ps_recipe_find("fullthrottle");
	is_str(rc->kind, "fullthrottle", "fullthrottle needs a fullthrottle run");
	r = run_new("fullthrottle", "ttzero2011");
	add(r, "curve_v", "km/h", a3, 3);
	add(r, "curve_p_motor", "kW", b3, 3);
	ok(rc->write(&b, r, "", &err) == -1, "fullthrottle: missing series refused");
	is_str(err.msg, "run \"fullthrottle\" has no series \"curve_p_drag\"", "fullthrottle: names the missing series");
	sb_free(&b);
	add(r, "curve_p_drag", "kW", c3, 3);
	add(r, "t", "s", t2, 2);
	add(r, "v", "km/h", v2, 2);
	ok(rc->write(&b, r, "", &err) == 0, "fullthrottle: written");
	has(b.s, "$curve << EOD\n10 20 0.5\n20 19 4\n30 18 13.5\nEOD\n", "fullthrottle: curve table");
	has(b.s, "$run << EOD\n0 0\n1 5\nEOD\n", "fullthrottle: speed trace");
	has(b.s, "title 'available motor power'", "fullthrottle: motor power");
	has(b.s, "title 'drag power'", "fullthrottle: drag power");
	has(b.s, "set ylabel 'power (kW)'", "fullthrottle: power axis in kW");
	has(b.s, "set multiplot layout 1,2 title 'Full throttle: ttzero2011 (run fullthrottle)'",
	    "fullthrottle: two panels, titled");
	dump("fullthrottle", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("energy");
	r = run_new("size", NULL);
	add(r, "x", "km", a3, 3);
	add(r, "e_low", "kWh", b3, 3);
	add(r, "e_high", "kWh", c3, 3);
	add(r, "e_mean", "kWh", a3, 2);
	ok(rc->write(&b, r, "ttzero2011, tt-mountain", &err) == -1, "energy: unequal lengths refused");
	sb_free(&b);
	series_push(run_series_find(r, "e_mean"), 7);
	ok(rc->write(&b, r, "ttzero2011, tt-mountain", &err) == 0, "energy: written");
	has(b.s, "$energy << EOD\n10 20 0.5 10\n", "energy: x, low, high, mean");
	has(b.s, "using 1:2:3 with filledcurves", "energy: band between the bounds");
	has(b.s, "set ylabel 'battery energy used (kWh)'", "energy: axis in words, in kWh");
	hasnt(b.s, "pack capacity", "energy: no capacity line without the pack's energy");
	has(b.s, "set xlabel 'distance (km)'", "energy: distance axis");
	has(b.s, "set key below", "energy: the key below the axes, off the data");
	sb_free(&b);
	run_set(r, "pack_energy_kWh", 11.8044, "kWh");
	ok(rc->write(&b, r, "ttzero2011, tt-mountain", &err) == 0, "energy with the pack: written");
	has(b.s, " 11.804399999999999 with lines lw 2 dashtype 3 lc \"#c00000\" title 'pack capacity (11.8 kWh)'",
	    "energy: the pack's capacity drawn and named with its value");
	has(b.s, "Energy bounds: ttzero2011, tt-mountain (run size)", "energy: title from the session");
	dump("energy", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("sweep");
	r = run_new("sweep", NULL);
	add(r, "sprocket", "", a3, 3);
	add(r, "vmax_kmh", "km/h", b3, 3);
	add(r, "t_0_60mph_s", "s", c3, 3);
	add(r, "infeasible_steps", "", (double[]){ 0, 0, 0 }, 3);
	ok(rc->write(&b, r, "", &err) == 0, "sweep: written");
	has(b.s, "set multiplot layout 1,2 title 'Sweep of sprocket (run sweep)'", "sweep: one panel per varying result");
	hasnt(b.s, "infeasible_steps", "sweep: a constant column is left out");
	has(b.s, "plot $sweep using 1:2 with", "sweep: vmax vs sprocket");
	has(b.s, "plot $sweep using 1:3 with", "sweep: t_0_60 vs sprocket");
	has(b.s, "set title 't_0_60mph_s (s)'", "sweep: panel titled with the result and unit");
	dump("sweep", &b);
	sb_free(&b);
	for (i = 0; i < 6; i++) {
		char nm[16];

		snprintf(nm, sizeof nm, "extra%zu", i);
		add(r, nm, "", c3, 3);
	}
	ok(rc->write(&b, r, "", &err) == 0, "sweep of 8 results: written");
	has(b.s, "set multiplot layout 2,3 title 'Sweep of sprocket (6 of 8 varying results) (run sweep)'",
	    "sweep of 8 results: six panels, the title says so");
	hasnt(b.s, "extra4", "sweep of 8 results: the seventh is left out");
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("profile");
	r = run_new("profile", NULL);
	add(r, "t", "s", t2, 2);
	add(r, "v", "km/h", v2, 2);
	ok(rc->write(&b, r, "", &err) == 0 && strstr(b.s, "lc variable") == NULL,
	    "profile without segments: one colour");
	sb_free(&b);
	add(r, "segment", "", t2, 2);
	ok(rc->write(&b, r, "", &err) == 0, "profile: written");
	has(b.s, "$profile << EOD\n0 0 0\n1 5 1\nEOD\n", "profile: t, v, segment");
	has(b.s, "using 1:2:($3 + 1) with lines lw 1.5 lc variable", "profile: coloured by segment");
	has(b.s, ", NaN with lines lw 3 lt 1 title 'city', NaN with lines lw 3 lt 2 title 'city, less aggressive'\n",
	    "profile: the key maps each colour to the segment types present");
	hasnt(b.s, "title 'highway", "profile: absent segment types not in the key");
	has(b.s, "plot $profile using 1:($3 == 0 ? $2 : NaN) with lines title 'city', $profile using 1:($3 == 1 ? $2 : NaN) with lines title 'city, less aggressive'",
	    "profile on the text terminal: a line of its own per segment type");
	dump("profile", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("tpm");
	r = run_new("tpm", NULL);
	{
		double m[] = { 0, 0, 0, 1, 1 }, f[] = { 0, 0, 1, 5, 6 }, to[] = { 0, 1, 0, 6, 5 };
		double p[] = { 0.9, 0.1, 0.5, 1, 1 };

		add(r, "matrix", "", m, 5);
		add(r, "from", "", f, 5);
		add(r, "to", "", to, 5);
		add(r, "p", "", p, 5);
	}
	ok(rc->write(&b, r, "", &err) == 0, "tpm: written");
	has(b.s, "$tpm0 << EOD\n0 0 0.90000000000000002\n1 0 0.10000000000000001\n\n"
	    "0 1 0.5\n1 1 0\n\nEOD\n", "tpm: dense grid, to across, missing cells 0");
	has(b.s, "$tpm1 << EOD\n5 5 0\n6 5 1\n\n5 6 1\n6 6 0\n\nEOD\n", "tpm: second matrix on its own states");
	has(b.s, "set multiplot layout 1,2", "tpm: both matrices in a multiplot");
	has(b.s, "plot $tpm1 using 1:2:3 with image", "tpm: heat map");
	has(b.s, "set title 'matrix 1'", "tpm: two matrices: numbered");
	has(b.s, "print 'from\\to    0  1", "tpm on the text terminal: a character heat map");
	has(b.s, "print '      0 | @@ ..", "tpm text: 0.9 as @, 0.1 as .");
	dump("tpm", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("dte");
	r = run_new("dte", NULL);
	add(r, "x", "km", a3, 3);
	add(r, "dte_true", "km", b3, 3);
	add(r, "dte_regr", "km", c3, 3);
	add(r, "err_regr", "km", c3, 3);
	add(r, "dte_blend", "km", a3, 3);
	ok(rc->write(&b, r, "", &err) == 0, "dte without band: written");
	hasnt(b.s, "filledcurves", "dte without band: no band");
	has(b.s, "using 1:3 with lines lw 2 lt 1 title 'regression'", "dte: regression estimator, in words");
	has(b.s, "using 1:4 with lines lw 2 lt 2 title 'blended'", "dte: blended estimator, in words");
	hasnt(b.s, "err_regr", "dte: non-estimator series left out");
	sb_free(&b);
	add(r, "dte_regr_lo80", "km", b3, 3);
	add(r, "dte_regr_hi80", "km", c3, 3);
	add(r, "dte_regr_lo95", "km", a3, 3);
	add(r, "dte_regr_hi95", "km", a3, 3);
	ok(rc->write(&b, r, "", &err) == 0, "dte with band: written");
	has(b.s, "$dte using 1:5:6 with filledcurves", "dte: 80 %% band from lo80 and hi80");
	hasnt(b.s, "title 'regr_lo", "dte: band edges are not estimators");
	has(b.s, "$dte << EOD\n10 20 0.5 10 20 0.5\n", "dte: x, true, regr, blend, lo80, hi80");
	has(b.s, "set ylabel 'distance to empty (km)'", "dte: axis in km");
	has(b.s, "set yrange [0:30]", "dte: y axis to 1.5 times the largest true DTE (20 km)");
	dump("dte", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("keyon");
	is_str(rc->kind, "dtestudy", "keyon needs a dtestudy run");
	r = run_new("dtestudy", NULL);
	{
		double ea[] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 }, eb[] = { 9, 9, 9 };

		add(r, "keyon_err_blend", "km", ea, 10);
		add(r, "keyon_err_regr", "km", eb, 3);
	}
	ok(rc->write(&b, r, "", &err) == 0, "keyon: written");
	has(b.s, "$keyon << EOD\n0.90000000000000002 2 0\n", "keyon: first bin");
	has(b.s, "8.0999999999999996 2 3\nEOD\n", "keyon: last bin holds the largest values");
	has(b.s, "set xlabel 'key-on error (km)'", "keyon: axis with unit");
	dump("keyon", &b);
	sb_free(&b);
	run_free(r);

	rc = ps_recipe_find("errcurve");
	r = run_new("errcurve", NULL);
	add(r, "e_pf", "%", a3, 3);
	add(r, "e_dte", "%", b3, 3);
	ok(rc->write(&b, r, "", &err) == 0, "errcurve: written");
	has(b.s, "$errcurve << EOD\n10 20\n", "errcurve: e_pf, e_dte");
	has(b.s, "set xlabel 'error in future average power (%)'", "errcurve: x is the power error, in words");
	dump("errcurve", &b);
	sb_free(&b);
	run_free(r);
}

static void
test_histogram(void)
{
	struct ev_series a = { 0 }, b = { 0 };
	double ea[] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 }, *c, *ca, *cb;
	int n, i;

	a.v = ea;
	a.n = 10;
	b.v = (double[]){ 9, 9, 9, NAN };
	b.n = 4;
	n = ps_histogram(&a, &b, 0, &c, &ca, &cb);
	ok(n == 5, "histogram: ceil(sqrt(10)) = 4 bins raised to 5");
	near(c[0], 0.9, 1e-12, "histogram: first centre 0.9 (bin width 9/5)");
	near(c[4], 8.1, 1e-12, "histogram: last centre 8.1");
	for (i = 0; i < 5; i++)
		near(ca[i], 2, 0, "histogram: bin %d holds two of 0..9", i);
	near(cb[4], 3, 0, "histogram: NaN skipped, 9 in the last bin");
	near(cb[0] + cb[1] + cb[2] + cb[3], 0, 0, "histogram: other bins of b empty");
	free(c);
	free(ca);
	free(cb);
	n = ps_histogram(&b, &b, 3, &c, &ca, &cb);
	ok(n == 3, "histogram: requested bin count");
	near(c[0], 8.5 + 1.0 / 6, 1e-12, "histogram: one value gets a unit-wide range");
	free(c);
	free(ca);
	free(cb);
	a.n = 0;
	b.n = 0;
	ok(ps_histogram(&a, &b, 0, &c, &ca, &cb) == -1, "histogram: no values");
}

/* plot ... to FILE.gp: the datablocks beside the script, $NAME read by file name. */
static void
test_save(void)
{
	const char *body = "$evb << EOD\n0 1\n\n2 3\nEOD\nset title 'cost $evb'\n"
	    "set label \"say \\\" $evb\"\nplot $evb using 1:($2 + $1) title 'v', $evbx\n";
	const char *dir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
	char *gp = xasprintf("%s/t-plot-save-%d.gp", dir, (int)getpid());
	char *dat = xasprintf("%s/t-plot-save-%d-evb.dat", dir, (int)getpid());
	struct ev_strbuf w = { 0 };
	struct ev_err err;
	char *s;
	size_t n;

	ok(ps_save(body, gp, "a test figure", &w, &err) == 0, "save: written");
	s = ev_read_file(dat, &n, 1 << 20, &err);
	is_str(s ? s : "", "0 1\n\n2 3\n", "save: the datablock, blank lines kept, in FILE-NAME.dat");
	free(s);
	s = ev_read_file(gp, &n, 1 << 20, &err);
	has(s ? s : "", "plot 't-plot-save-", "save: the plot reads the data by its relative name");
	has(s ? s : "", "-evb.dat' using 1:($2 + $1) title 'v', $evbx\n",
	    "save: column references and other names untouched");
	has(s ? s : "", "set title 'cost $evb'\n", "save: nothing replaced inside single quotes");
	has(s ? s : "", "set label \"say \\\" $evb\"\n", "save: nor inside double quotes (escaped quote)");
	hasnt(s ? s : "", "EOD", "save: no datablock left in the script");
	has(s ? s : "", "# a test figure, written by evbench", "save: the header says what it is");
	free(s);
	has(w.s, ".gp (data: ", "save: says what it wrote");
	sb_free(&w);
	ok(ps_save(body, "a\nb.gp", "x", &w, &err) == -1, "save: a control byte in the name refused");
	remove(gp);
	remove(dat);
	free(gp);
	free(dat);
	sb_free(&w);
}

int
main(void)
{
	test_basics();
	test_save();
	test_titles();
	test_series_plot();
	test_overlay();
	test_recipes();
	test_histogram();
	return tap_done();
}
