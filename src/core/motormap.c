/* Motor efficiency maps: torque x speed tables with bilinear interpolation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "fileio.h"
#include "motormap.h"
#include "units.h"
#include "xalloc.h"

#define RPM (2 * M_PI / 60)

void
ev_motor_map_free(struct ev_motor_map *m)
{
	free(m->tau);
	free(m->omega);
	free(m->eta);
	memset(m, 0, sizeof *m);
}

int
ev_motor_map_parse(const char *text, size_t len, const char *name,
    struct ev_motor_map *m, struct ev_err *err)
{
	struct ev_csv c;
	size_t i, j;
	int rc = -1;

	memset(m, 0, sizeof *m);
	if (ev_csv_parse(text, len, name, &c, err) != 0)
		return -1;
	if (c.ncols < 3 || c.nrows < 2) {
		ev_err_set(err, "%s: a motor map needs at least 2 torque rows and 2 speed "
		    "columns (header torque_Nm,RPM1,RPM2,...)", name);
		goto out;
	}
	m->nt = c.nrows;
	m->nw = (size_t)c.ncols - 1;
	m->tau = xcalloc(m->nt, sizeof *m->tau);
	m->omega = xcalloc(m->nw, sizeof *m->omega);
	m->eta = xcalloc(m->nt * m->nw, sizeof *m->eta);
	for (j = 0; j < m->nw; j++) {
		double rpm;
		struct ev_err e2;

		if (units_parse_number(c.header[j + 1], &rpm, &e2) != 0 || rpm < 0) {
			ev_err_set(err, "%s: header column %zu: expected a speed in rpm >= 0, "
			    "got \"%s\"", name, j + 2, c.header[j + 1]);
			goto out;
		}
		m->omega[j] = rpm * RPM;
		if (j > 0 && !(m->omega[j] > m->omega[j - 1])) {
			ev_err_set(err, "%s: header column %zu: speeds must increase", name, j + 2);
			goto out;
		}
	}
	for (i = 0; i < m->nt; i++) {
		m->tau[i] = ev_csv_at(&c, i, 0);
		if (m->tau[i] < 0 || (i > 0 && !(m->tau[i] > m->tau[i - 1]))) {
			ev_err_set(err, "%s:%zu: column 1: torques must be >= 0 and increase",
			    name, ev_csv_line(&c, i));
			goto out;
		}
		for (j = 0; j < m->nw; j++) {
			double e = ev_csv_at(&c, i, (int)j + 1);

			if (!(e > 0 && e <= 1)) {
				ev_err_set(err, "%s:%zu: column %zu: efficiency %g is not in (0, 1]",
				    name, ev_csv_line(&c, i), j + 2, e);
				goto out;
			}
			m->eta[i * m->nw + j] = e;
		}
	}
	rc = 0;
out:
	ev_csv_free(&c);
	if (rc != 0)
		ev_motor_map_free(m);
	return rc;
}

int
ev_motor_map_load(const char *path, struct ev_motor_map *m, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, CSV_MAX_BYTES, err);
	int rc;

	if (text == NULL)
		return -1;
	rc = ev_motor_map_parse(text, len, path, m, err);
	free(text);
	return rc;
}

/* Index i with a[i] <= x <= a[i + 1] (x clamped into the table beforehand). */
static size_t
bracket(const double *a, size_t n, double x)
{
	size_t lo = 0, hi = n - 1;

	while (hi - lo > 1) {
		size_t mid = (lo + hi) / 2;

		if (a[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

int
ev_motor_map_eval(const struct ev_motor_map *m, double tau, double omega,
    double *eta, struct ev_err *err)
{
	double t = fabs(tau), w = fabs(omega), ft, fw;
	int outside = 0;
	size_t i, j;

	if (t < m->tau[0] || t > m->tau[m->nt - 1] || w < m->omega[0] ||
	    w > m->omega[m->nw - 1]) {
		outside = 1;
		if (err)
			ev_err_set(err, "motor map: %.4g N m at %.4g rpm is outside the table "
			    "(%.4g-%.4g N m, %.4g-%.4g rpm)", t, w / RPM, m->tau[0],
			    m->tau[m->nt - 1], m->omega[0] / RPM, m->omega[m->nw - 1] / RPM);
		t = fmin(fmax(t, m->tau[0]), m->tau[m->nt - 1]);
		w = fmin(fmax(w, m->omega[0]), m->omega[m->nw - 1]);
	}
	i = bracket(m->tau, m->nt, t);
	j = bracket(m->omega, m->nw, w);
	ft = (t - m->tau[i]) / (m->tau[i + 1] - m->tau[i]);
	fw = (w - m->omega[j]) / (m->omega[j + 1] - m->omega[j]);
	*eta = (1 - ft) * (1 - fw) * m->eta[i * m->nw + j] +
	    (1 - ft) * fw * m->eta[i * m->nw + j + 1] +
	    ft * (1 - fw) * m->eta[(i + 1) * m->nw + j] +
	    ft * fw * m->eta[(i + 1) * m->nw + j + 1];
	return outside ? -1 : 0;
}
