/* expect: self-checking scripts (tests and reproducible studies). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"

static int
cmd_expect_exec(struct session *s, int argc, char **argv)
{
	const struct ev_scalar *sc;
	double want, tol = 0, got;
	int rel = 0, id;
	char g[48], w[48];

	if (units_parse_number(argv[2], &want, &s->err) != 0)
		return sess_fail(s);
	if (argc > 3) {
		char buf[64];
		size_t n;

		snprintf(buf, sizeof buf, "%s", argv[3]);
		n = strlen(buf);
		if (n > 0 && buf[n - 1] == '%') {
			buf[n - 1] = '\0';
			rel = 1;
		}
		if (units_parse_number(buf, &tol, &s->err) != 0 || tol < 0)
			return sess_error(s, "tolerance: expected a number >= 0 (or N%%)");
		if (rel)
			tol = fabs(want) * tol / 100;
	} else
		tol = 1e-9 * fmax(1.0, fabs(want));
	id = param_find(argv[1]);
	if (strncmp(argv[1], "param:", 6) == 0 && (id = param_find(argv[1] + 6)) >= 0)
		got = params_display(&s->par, id);
	else {
		if (s->runs.last == NULL)
			return sess_error(s, "no run yet to check %s against", argv[1]);
		sc = run_get(s->runs.last, argv[1]);
		if (sc == NULL)
			return sess_error(s, "run \"%s\" has no result \"%s\"", s->runs.last->name,
			    argv[1]);
		got = sc->v;
	}
	if (!(fabs(got - want) <= tol)) {
		units_fmt(g, sizeof g, got);
		units_fmt(w, sizeof w, want);
		return sess_error(s, "%s = %s, expected %s within %g", argv[1], g, w, tol);
	}
	return 0;
}

const struct cmd_entry cmd_expect_entry = {
	.name = "expect",
	.usage = "NAME VALUE [TOL|TOL%]",
	.summary = "fail unless result NAME (or param:NAME) equals VALUE within TOL",
	.help = "Without TOL the check is to 1e-9 relative. Used by self-checking scripts;\n"
	    "a failed expect stops the script with FILE:LINE and a non-zero exit status.",
	.minargs = 2, .maxargs = 3,
	.complete = { "@result" },
	.exec = cmd_expect_exec,
};
