/* Fuzz target: the motor efficiency map loader and its bilinear evaluation. */
#include <math.h>
#include <stdlib.h>

#include "fuzz.h"
#include "motormap.h"

static void
check_eta(const struct ev_motor_map *m, double tau, double omega)
{
	double eta;

	(void)ev_motor_map_eval(m, tau, omega, &eta, NULL);
	if (!isfinite(eta) || eta <= 0 || eta > 1 + 1e-12)
		abort();
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct ev_motor_map m;
	struct ev_err err;
	size_t i, j;

	if (fuzz_tell(ev_motor_map_parse((const char *)data, size, "fuzz.csv", &m, &err),
	    &err) == 0) {
		if (m.nt < 2 || m.nw < 2)
			abort();
		/* Grid points, cell midpoints and points outside the table. */
		for (i = 0; i < m.nt; i++)
			for (j = 0; j < m.nw; j++) {
				check_eta(&m, m.tau[i], m.omega[j]);
				if (i + 1 < m.nt && j + 1 < m.nw)
					check_eta(&m, m.tau[i] / 2 + m.tau[i + 1] / 2,
					    m.omega[j] / 2 + m.omega[j + 1] / 2);
			}
		check_eta(&m, -1, 1e9);
		check_eta(&m, 1e300, 0);
		ev_motor_map_free(&m);
	}
	return 0;
}
