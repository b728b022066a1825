/* The dashboard's frame model, checked without a terminal. */
#include <stdlib.h>

#include "dashframe.h"
#include "tap.h"

/* A 101-row run: 1 km per row, true DTE 100 - x, blended 10 % high. */
static struct ev_run *
make_run(void)
{
	struct ev_run *r = run_new("dte", "test");
	struct ev_series *t = run_series(r, "t", "s"), *x = run_series(r, "x", "km");
	struct ev_series *d = run_series(r, "dte_true", "km");
	struct ev_series *b = run_series(r, "dte_blend", "km");
	struct ev_series *g = run_series(r, "dte_regr", "km");
	struct ev_series *e = run_series(r, "e_b", "kWh");
	struct ev_series *m = run_series(r, "mode", "");
	int i;

	for (i = 0; i <= 100; i++) {
		series_push(t, 60.0 * i);
		series_push(x, i);
		series_push(d, 100 - i);
		series_push(b, 1.1 * (100 - i));
		series_push(g, 100 - i);
		series_push(e, 20.0 * (100 - i) / 100);
		series_push(m, 1 + i % 10);
	}
	return r;
}

int
main(void)
{
	struct ev_run *r = make_run();
	struct dash_model m;
	struct dash_frame f;
	struct ev_err err;
	char cells[20 * 10];
	double xm, ym;
	int i, stars = 0, ones = 0;

	ok(dash_model_init(&m, r, &err) == 0, "model binds to a dte run");
	ok(m.nest == 2 && m.shown == 3, "two estimators found, both shown");
	dash_frame_at(&m, &f);
	near(f.dte_true_km, 100, 0, "first frame: true DTE 100 km");
	near(f.err_km[0], 10, 1e-12, "blended error +10 km at key-on (eq. 7.9)");
	is_str(f.label[0], "blended", "estimator label");
	m.scale = 10;
	dash_model_advance(&m, 30);	/* 300 simulated s = 5 rows of 60 s */
	dash_frame_at(&m, &f);
	ok(f.row == 5, "30 s of wall time at 10x covers 5 rows of 60 s (row %zu)", f.row);
	near(f.e_used_kwh, 1.0, 1e-12, "energy used after 5 km: 1 kWh");
	m.paused = 1;
	dash_model_advance(&m, 100);
	dash_frame_at(&m, &f);
	ok(f.row == 5 && f.paused, "paused: no advance");
	dash_model_step(&m);
	dash_frame_at(&m, &f);
	ok(f.row == 6, "n steps one row");
	dash_model_step_km(&m, 1);
	dash_frame_at(&m, &f);
	ok(f.row == 7 && f.x_km == 7, "N steps one kilometre");
	for (i = 0; i < 20; i++)
		dash_model_rescale(&m, 1);
	ok(m.scale == 1000, "+ tops out at 1000x");
	for (i = 0; i < 20; i++)
		dash_model_rescale(&m, -1);
	ok(m.scale == 1, "- bottoms out at 1x");
	dash_model_cycle_shown(&m);
	ok(m.shown == 1, "a: first estimator alone");
	dash_model_cycle_shown(&m);
	ok(m.shown == 2, "a: second estimator alone");
	dash_model_cycle_shown(&m);
	ok(m.shown == 3, "a: back to all");
	m.paused = 0;
	m.scale = 1000;
	dash_model_advance(&m, 1e6);
	dash_frame_at(&m, &f);
	ok(f.done && f.row == 100, "advance stops at the end of the discharge");
	dash_chart(&m, 20, 10, cells, &xm, &ym);
	near(xm, 100, 0, "chart x axis to 100 km");
	near(ym, 115.5, 1e-9, "chart y axis 5 %% above the highest estimate (110 km)");
	for (i = 0; i < 200; i++) {
		stars += cells[i] == '*';
		ones += cells[i] == '1';
	}
	ok(stars >= 15 && ones >= 15, "chart draws true DTE and blended (%d, %d cells)", stars, ones);
	ok(cells[9 * 20 + 19] == '*', "true DTE reaches 0 at the right edge");
	{
		unsigned char dots[20 * 10];
		int lit = 0;

		dash_chart_dots(&m, 20, 10, xm, ym, dots);
		/*
		 * Dot row 39 - round(DTE / 115.5 * 39), dot column round(x / 100 * 39):
		 * x 0 DTE 100 -> (0, 5): cell (1, 0) bit 0x02; x 1 DTE 99 -> (0, 6): 0x04;
		 * x 2 DTE 98 -> (1, 6): 0x20. Together 0x26.
		 */
		ok(dots[1 * 20 + 0] == 0x26, "braille: the start at cell (1, 0), dots 0x26 (%#x)",
		    dots[1 * 20 + 0]);
		ok(dots[9 * 20 + 19] & 0x80, "braille: DTE 0 at 100 km in the bottom-right dot");
		for (i = 0; i < 200; i++)
			lit += dots[i] != 0;
		ok(lit >= 20 && lit <= 40, "braille: one line across the 20 columns (%d cells)", lit);
	}
	is_str(dash_mode_name(10), "idle", "mode 10 is idle");
	run_free(r);
	r = run_new("dte", NULL);
	ok(dash_model_init(&m, r, &err) == -1, "a run without DTE or speed series is refused");
	run_free(r);

	/* A Part I run: x in metres, speed, currents, the current/voltage limit. */
	r = run_new("fullthrottle", "t");
	{
		struct ev_series *t = run_series(r, "t", "s"), *x = run_series(r, "x", "m");
		struct ev_series *v = run_series(r, "v", "km/h"), *im = run_series(r, "i_m", "A");
		struct ev_series *md = run_series(r, "mode", "");

		for (i = 0; i <= 10; i++) {
			series_push(t, i);
			series_push(x, 100.0 * i);
			series_push(v, 10.0 * i);
			series_push(im, i < 5 ? 540 : 400);
			series_push(md, i < 5 ? 1 : 2);
		}
	}
	ok(dash_model_init(&m, r, &err) == 0 && !m.dte, "a Part I run binds in run mode");
	m.pos = 7;
	dash_frame_at(&m, &f);
	near(f.x_km, 0.7, 1e-12, "x in metres shown in km");
	ok(f.limit == 2 && f.i_m_a == 400 && f.mode == -1, "voltage-limited at row 7, no Markov mode");
	ok(isnan(f.dte_true_km) && isnan(f.e_rem_kwh), "no DTE, no energy left in run mode");
	dash_model_step_km(&m, 0.2);
	dash_frame_at(&m, &f);
	ok(f.row == 9, "N in run mode: 0.2 km = two 100 m rows");
	dash_chart(&m, 20, 10, cells, &xm, &ym);
	near(xm, 1.0, 1e-12, "run chart x axis in km");
	near(ym, 105, 1e-9, "run chart y axis: speed, 5 %% headroom");
	run_free(r);
	return tap_done();
}
