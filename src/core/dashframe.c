/* The live dashboard's frame model. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dashframe.h"
#include "dte.h"

static const double scales[] = { 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000 };
#define NSCALES (sizeof scales / sizeof scales[0])

int
dash_model_init(struct dash_model *m, const struct ev_run *run, struct ev_err *err)
{
	size_t i;

	memset(m, 0, sizeof *m);
	m->run = run;
	m->x = run_series_find(run, "x");
	m->dte_true = run_series_find(run, "dte_true");
	m->v = run_series_find(run, "v");
	m->dte = m->dte_true != NULL;
	if (m->x == NULL || m->x->n < 2 || (m->dte_true == NULL && m->v == NULL))
		return ev_err_set(err, "run \"%s\" has no x with dte_true or v series to show",
		    run->name);
	m->x_scale = strcmp(m->x->unit, "m") == 0 ? 1e-3 : 1;
	m->n = m->x->n;
	m->i_m = run_series_find(run, "i_m");
	m->i_b = run_series_find(run, "i_b");
	m->v_b = run_series_find(run, "v_b");
	m->elev = run_series_find(run, "elev");
	m->run_mode = m->dte ? NULL : run_series_find(run, "mode");
	m->t = run_series_find(run, "t");
	m->p_b = run_series_find(run, "p_b");
	m->soc = run_series_find(run, "soc");
	m->e_b = run_series_find(run, "e_b");
	m->temp = run_series_find(run, "temp");
	m->p_aux = run_series_find(run, "p_aux");
	m->mode = run_series_find(run, "mode");
	m->segment = run_series_find(run, "segment");
	/* A series of another length than x would be read out of bounds: drop it. */
	{
		const struct ev_series **all[] = { &m->t, &m->v, &m->p_b, &m->soc, &m->e_b,
		    &m->temp, &m->p_aux, &m->mode, &m->segment, &m->dte_true, &m->i_m,
		    &m->i_b, &m->v_b, &m->elev, &m->run_mode };

		for (i = 0; i < sizeof all / sizeof all[0]; i++)
			if (*all[i] != NULL && (*all[i])->n != m->n)
				*all[i] = NULL;
	}
	if (m->dte ? m->dte_true == NULL : m->v == NULL)
		return ev_err_set(err, "run \"%s\": its series differ in length from x", run->name);
	if (!m->dte)
		m->mode = m->segment = NULL;	/* a Part I "mode" is the current limit */
	/* Every estimator of the table (dte-estimators.def) the run has a series of. */
	for (i = 0; i < DTE_NEST; i++) {
		char name[64];
		const struct ev_series *s;

		snprintf(name, sizeof name, "dte_%s", dte_estimators[i].name);
		s = run_series_find(run, name);
		if (s != NULL && s->n == m->n && m->nest < DASH_MAX_EST) {
			const struct ev_series *c = i == DTE_ADAPT ? run_series_find(run,
			    "adapt_conf") : NULL;

			m->est[m->nest].label = dte_estimators[i].label;
			m->est[m->nest].dte = s;
			m->est[m->nest].conf = c != NULL && c->n == m->n ? c : NULL;
			m->nest++;
		}
	}
	m->shown = (1u << m->nest) - 1;
	m->scale = 10;
	/* A dte run's e_b is the energy left; a Part I run's the energy used so far. */
	m->e_full_kwh = m->e_b && m->dte ? m->e_b->v[0] : 0;
	return 0;
}

/* Simulated seconds between rows near row r (1 s for 1 Hz runs). */
static double
row_dt(const struct dash_model *m, size_t r)
{
	if (m->t == NULL || m->n < 2)
		return 1;
	if (r + 1 >= m->n)
		r = m->n - 2;
	return fmax(1e-6, m->t->v[r + 1] - m->t->v[r]);
}

void
dash_model_advance(struct dash_model *m, double wall_dt)
{
	double sim = wall_dt * m->scale;

	if (m->paused || wall_dt <= 0)
		return;
	while (sim > 0 && m->pos < (double)(m->n - 1)) {
		size_t r = (size_t)m->pos;
		double dt = row_dt(m, r), frac = m->pos - (double)r;
		double left = (1 - frac) * dt;

		if (sim < left) {
			m->pos += sim / dt;
			break;
		}
		sim -= left;
		m->pos = (double)(r + 1);
	}
	if (m->pos > (double)(m->n - 1))
		m->pos = (double)(m->n - 1);
}

void
dash_model_step(struct dash_model *m)
{
	m->pos = floor(m->pos) + 1;
	if (m->pos > (double)(m->n - 1))
		m->pos = (double)(m->n - 1);
}

void
dash_model_step_km(struct dash_model *m, double dist_km)
{
	size_t r = (size_t)m->pos;
	double target = m->x->v[r] + dist_km / m->x_scale;

	while (r + 1 < m->n && m->x->v[r] < target)
		r++;
	m->pos = (double)r;
}

void
dash_model_rescale(struct dash_model *m, int dir)
{
	size_t i;

	for (i = 0; i < NSCALES && scales[i] < m->scale; i++)
		;
	if (i == NSCALES)
		i = NSCALES - 1;
	if (dir > 0 && i + 1 < NSCALES)
		i++;
	else if (dir < 0 && i > 0)
		i--;
	m->scale = scales[i];
}

void
dash_model_cycle_shown(struct dash_model *m)
{
	unsigned all = (1u << m->nest) - 1;

	/* Presets: all, each one alone, back to all. */
	m->shown_set = (m->shown_set + 1) % (m->nest + 1);
	m->shown = m->shown_set == 0 ? all : 1u << (m->shown_set - 1);
}

static double
at(const struct ev_series *s, size_t r, double dflt)
{
	return s ? s->v[r] : dflt;
}

/*
 * A run without an energy series (full throttle): the battery energy so far from
 * its power, trapezoids of p_b (kW) over t (s), in kWh; NaN without them.
 */
static double
used_from_power(const struct dash_model *m, size_t r)
{
	double e = 0;
	size_t i;

	if (m->p_b == NULL || m->t == NULL)
		return NAN;
	for (i = 1; i <= r; i++)
		e += 0.5 * (m->p_b->v[i] + m->p_b->v[i - 1]) * (m->t->v[i] - m->t->v[i - 1]);
	return e / 3600;
}

void
dash_frame_at(const struct dash_model *m, struct dash_frame *f)
{
	size_t r = (size_t)m->pos;
	int i;

	memset(f, 0, sizeof *f);
	if (r >= m->n)
		r = m->n - 1;
	f->row = r;
	f->t_s = at(m->t, r, (double)r);
	f->x_km = m->x->v[r] * m->x_scale;
	f->v_kmh = at(m->v, r, 0);
	f->p_b_kw = at(m->p_b, r, 0);
	f->soc_pct = at(m->soc, r, NAN);
	if (m->dte) {
		f->e_rem_kwh = at(m->e_b, r, 0);
		f->e_used_kwh = m->e_full_kwh - f->e_rem_kwh;
	} else {
		const struct ev_scalar *pack = run_get(m->run, "pack_energy_kWh");

		f->e_used_kwh = m->e_b ? m->e_b->v[r] : used_from_power(m, r);
		f->e_rem_kwh = pack != NULL && isfinite(pack->v) && isfinite(f->e_used_kwh) ?
		    pack->v - f->e_used_kwh : NAN;
	}
	f->i_m_a = at(m->i_m, r, NAN);
	f->i_b_a = at(m->i_b, r, NAN);
	f->v_b_v = at(m->v_b, r, NAN);
	f->elev_m = at(m->elev, r, NAN);
	f->limit = m->run_mode ? (int)m->run_mode->v[r] : 0;
	f->temp_c = at(m->temp, r, NAN);
	f->p_aux_kw = at(m->p_aux, r, NAN);
	f->mode = m->mode ? (int)m->mode->v[r] : -1;
	f->segment = m->segment ? (int)m->segment->v[r] : -1;
	f->dte_true_km = m->dte ? m->dte_true->v[r] : NAN;
	f->nest = m->nest;
	for (i = 0; i < m->nest; i++) {
		f->label[i] = m->est[i].label;
		f->dte_km[i] = m->est[i].dte->v[r];
		f->err_km[i] = f->dte_km[i] - f->dte_true_km;	/* eq. 7.9 */
		f->conf_pct[i] = m->est[i].conf ? m->est[i].conf->v[r] : NAN;
		f->shown[i] = (m->shown >> i) & 1;
	}
	f->scale = m->scale;
	f->paused = m->paused;
	f->done = r + 1 >= m->n;
}

void
dash_chart(const struct dash_model *m, int w, int h, char *cells, double *x_max_km,
    double *y_max_km)
{
	const struct ev_series *main_y = m->dte ? m->dte_true : m->v;
	double xmax = m->x->v[m->n - 1] * m->x_scale, ymax = 0;
	size_t r, last = (size_t)m->pos;
	int i;

	memset(cells, '.', (size_t)w * (size_t)h);
	for (r = 0; r < m->n; r++) {
		ymax = fmax(ymax, main_y->v[r]);
		for (i = 0; i < m->nest; i++)
			if (isfinite(m->est[i].dte->v[r]))
				ymax = fmax(ymax, m->est[i].dte->v[r]);
	}
	/*
	 * The short-window estimators swing wildly early on; let them leave the top
	 * rather than squash the curves that matter.
	 */
	if (m->dte && ymax > 1.3 * m->dte_true->v[0] && m->dte_true->v[0] > 0)
		ymax = 1.3 * m->dte_true->v[0];
	ymax = ymax > 0 ? ymax * 1.05 : 1;
	xmax = xmax > 0 ? xmax : 1;
	*x_max_km = xmax;
	*y_max_km = ymax;
	if (w < 1 || h < 1)
		return;
	for (r = 0; r <= last && r < m->n; r++) {
		int col = (int)floor(m->x->v[r] * m->x_scale / xmax * (w - 1) + 0.5);

		/* Estimators first, so the true DTE stays visible where they agree. */
		for (i = m->nest - 1; i >= -1; i--) {
			double y;
			int row;

			if (i >= 0 && !((m->shown >> i) & 1))
				continue;
			y = i < 0 ? main_y->v[r] : m->est[i].dte->v[r];
			if (!isfinite(y) || y < 0)
				continue;
			row = h - 1 - (int)floor(y / ymax * (h - 1) + 0.5);
			if (row < 0) {
				/* Off the top: a marker on the top row, not a rescaled chart. */
				if (i >= 0 && col >= 0 && col < w && cells[col] == '.')
					cells[col] = '^';
				continue;
			}
			if (col >= 0 && col < w)
				cells[row * w + col] = (char)(i < 0 ? '*' : '1' + i);
		}
	}
}

const char *
dash_mode_name(int mode)
{
	static const char *names[] = { "?", "decel 1", "decel 2", "decel 3", "decel 4 (hard)",
	    "cruise", "accel 6", "accel 7", "accel 8 (hard)", "accel 9", "idle" };

	return mode >= 1 && mode <= 10 ? names[mode] : "-";
}

const char *
dash_segment_name(int segment)
{
	static const char *names[] = { "city", "city, calm", "highway", "highway, calm" };

	return segment >= 0 && segment <= 3 ? names[segment] : "-";
}
