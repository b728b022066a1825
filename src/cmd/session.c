/* Session state and output routing. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cancel.h"
#include "course.h"
#include "result-schemas.h"
#include "session.h"

static int stdout_errno;

/*
 * Results that cannot be written (> /dev/full, a closed pipe) stop the work: the
 * first failed write interrupts the session as Ctrl-C would, and main reports it.
 */
static void
default_out(struct session *s, const char *text)
{
	if (stdout_errno != 0)
		return;
	if (fputs(text, stdout) == EOF || ferror(stdout)) {
		stdout_errno = errno ? errno : EIO;
		ev_cancel();
	}
}

int
sess_stdout_check(void)
{
	if (stdout_errno == 0 && (fflush(stdout) != 0 || ferror(stdout)))
		stdout_errno = errno ? errno : EIO;
	return stdout_errno;
}

void
sess_init(struct session *s)
{
	memset(s, 0, sizeof *s);
	params_init(&s->par);
	s->seed = 1;
	ev_rng_seed(&s->rng, s->seed);
	s->vehicle = xstrdup("ttzero2011");
	s->out = default_out;
}

void
sess_atfree(struct session *s, void (*fn)(struct session *))
{
	int i;

	for (i = 0; i < s->natfree; i++)
		if (s->atfree[i] == fn)
			return;
	if (s->natfree < SESS_MAX_ATFREE)
		s->atfree[s->natfree++] = fn;
}

void
sess_free(struct session *s)
{
	int i;

	for (i = s->natfree - 1; i >= 0; i--)
		s->atfree[i](s);
	s->natfree = 0;
	params_free(&s->par);
	runs_free(&s->runs);
	free(s->vehicle);
	if (s->vehicle_par != NULL) {
		params_free(s->vehicle_par);
		free(s->vehicle_par);
	}
	free(s->record_path);
	sb_free(&s->record);
	if (s->course != NULL) {
		course_free(s->course);
		free(s->course);
		s->course = NULL;
	}
}

static void __attribute__((format(printf, 2, 0)))
vout(struct session *s, const char *fmt, va_list ap)
{
	char *p;

	char *e;

	if (vasprintf(&p, fmt, ap) < 0)
		return;
	/* Names and headers from files may hold ESC or BEL: never sent raw. */
	e = ev_escape_ctrl(p, 1);
	s->out(s, e ? e : p);
	free(e);
	free(p);
}

void
sess_out(struct session *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vout(s, fmt, ap);
	va_end(ap);
}

void
sess_info(struct session *s, const char *fmt, ...)
{
	va_list ap;

	if (s->quiet)
		return;
	va_start(ap, fmt);
	vout(s, fmt, ap);
	va_end(ap);
}

int
sess_error(struct session *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(s->errbuf, sizeof s->errbuf, fmt, ap);
	va_end(ap);
	return sess_fail(s);
}

int
sess_fail(struct session *s)
{
	char *e;

	/* Names and headers from files may hold ESC or BEL: never shown raw. */
	e = ev_escape_ctrl(s->errbuf, 0);
	if (e != NULL)
		snprintf(s->errbuf, sizeof s->errbuf, "%s", e);
	free(e);
	return -1;
}

int
sess_fail_prefix(struct session *s, const char *fmt, ...)
{
	char pre[204];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(pre, 201, fmt, ap);
	va_end(ap);
	ev_err_prefix(&s->err, "%s", pre);
	return sess_fail(s);
}

int
sess_interrupted(const struct session *s)
{
	(void)s;
	return ev_cancelled();
}

void
sess_print_scalar(struct session *s, const struct ev_scalar *sc, int info)
{
	char num[48];

	if (info && s->quiet)
		return;
	units_fmt(num, sizeof num, sc->v);
	sess_out(s, "%s %s%s%s\n", sc->name, num, sc->unit[0] ? " " : "", sc->unit);
}

int
sess_put_run(struct session *s, struct ev_run *r, const char *as_name)
{
	const struct ev_series *se = NULL;
	size_t bad, at = 0;

	if (r->nonfinite > 0) {
		sess_error(s, "result %s is not a finite number (%d non-finite result%s); "
		    "the run was not stored", r->nonfinite_name, r->nonfinite,
		    r->nonfinite == 1 ? "" : "s");
		run_free(r);
		return -1;
	}
	/*
	 * Where results are checked (the test suite): a run without a schema, or with one
	 * missing from the list help and the man page show, or a result its schema does
	 * not declare, is refused, so no producer can skip declaring its results.
	 */
	if (getenv("EVBENCH_CHECK_RESULTS") != NULL) {
		if (r->schema == NULL || result_schema_find(r->kind) != r->schema) {
			sess_error(s, "internal: %s runs have %s; declare it beside the producer "
			    "(run_use_schema) and list it in result-schemas.c", r->kind,
			    r->schema == NULL ? "no result schema" :
			    "a result schema that result-schemas.c does not list");
			run_free(r);
			return -1;
		}
		if (r->unlisted > 0) {
			sess_error(s, "internal: result %s is not in the result schema of %s runs "
			    "(%d such); declare it beside the producer", r->unlisted_name, r->kind,
			    r->unlisted);
			run_free(r);
			return -1;
		}
	}
	/* Series too: plots and exports must never meet a NaN (numeric guard). */
	if ((bad = run_series_nonfinite(r, &se, &at)) > 0) {
		sess_error(s, "series %s, value %zu, is not a finite number (%zu non-finite "
		    "value%s); the run was not stored", se->name, at + 1, bad, bad == 1 ? "" : "s");
		run_free(r);
		return -1;
	}
	if (as_name != NULL) {
		free(r->name);
		r->name = xstrdup(as_name);
	}
	runs_put(&s->runs, r);
	return 0;
}

static int
is_dir(const char *p)
{
	struct stat st;

	return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/*
 * The build tree's data folder, when this is the evbench built there and not an
 * installed copy: make writes src/evbench-datadir beside the program (never
 * installed) naming the source tree's data/. Found from /proc/self/exe, so no build
 * path is compiled into the program.
 */
static char *
build_tree_datadir(void)
{
	char exe[4096], line[4096], *slash, *marker;
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	FILE *f;

	if (n <= 0)
		return NULL;
	exe[n] = '\0';
	if ((slash = strrchr(exe, '/')) == NULL)
		return NULL;
	*slash = '\0';
	marker = xasprintf("%s/evbench-datadir", exe);
	f = fopen(marker, "r");
	free(marker);
	if (f == NULL)
		return NULL;
	if (fgets(line, sizeof line, f) == NULL)
		line[0] = '\0';
	fclose(f);
	line[strcspn(line, "\n")] = '\0';
	return line[0] == '/' && is_dir(line) ? xstrdup(line) : NULL;
}

const char *
sess_datadir(void)
{
	static const char *dir;
	const char *env;
	char *build;

	if (dir != NULL)
		return dir;
	env = getenv("EVBENCH_DATADIR");
	if (env != NULL && *env != '\0')
		dir = env;
	else if ((build = build_tree_datadir()) != NULL)
		dir = build;
	else
		dir = EVBENCH_PKGDATADIR;
	return dir;
}

char *
sess_datapath(const char *rel)
{
	return xasprintf("%s/%s", sess_datadir(), rel);
}

char *
sess_userdatadir(void)
{
	const char *x = getenv("XDG_DATA_HOME"), *home = getenv("HOME");

	if (x != NULL && x[0] == '/')
		return xasprintf("%s/evbench", x);
	if (home != NULL && *home != '\0')
		return xasprintf("%s/.local/share/evbench", home);
	return NULL;
}

int
sess_data_dirs(const char *sub, char *dirs[2])
{
	char *user = sess_userdatadir();
	int n = 0;

	if (user != NULL) {
		dirs[n++] = xasprintf("%s/%s", user, sub);
		free(user);
	}
	dirs[n++] = sess_datapath(sub);
	return n;
}

char *
sess_find_data(const char *sub, const char *file)
{
	char *dirs[2], *found = NULL;
	int i, n = sess_data_dirs(sub, dirs);

	for (i = 0; i < n; i++) {
		char *p = xasprintf("%s/%s", dirs[i], file);

		if (found == NULL && access(p, R_OK) == 0)
			found = p;
		else
			free(p);
		free(dirs[i]);
	}
	return found;
}

const char *
sess_title(struct session *s)
{
	return s->vehicle ? s->vehicle : "evbench";
}
