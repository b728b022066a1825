/* Session state and output routing. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "course.h"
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
		if (s->interrupted != NULL)
			*s->interrupted = 1;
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
	free(s->record_path);
	sb_free(&s->record);
	if (s->course != NULL) {
		course_free(s->course);
		free(s->course);
		s->course = NULL;
	}
}

static void
vout(struct session *s, const char *fmt, va_list ap)
{
	char *p;

	if (vasprintf(&p, fmt, ap) < 0)
		return;
	s->out(s, p);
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
	return -1;
}

int
sess_interrupted(const struct session *s)
{
	return s->interrupted != NULL && *s->interrupted;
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

const char *
sess_datadir(void)
{
	static const char *dir;
	const char *env;

	if (dir != NULL)
		return dir;
	env = getenv("EVBENCH_DATADIR");
	if (env != NULL && *env != '\0')
		dir = env;
	else if (is_dir(EVBENCH_SRCDATADIR "/vehicles"))
		dir = EVBENCH_SRCDATADIR;
	else
		dir = EVBENCH_PKGDATADIR;
	return dir;
}

char *
sess_datapath(const char *rel)
{
	return xasprintf("%s/%s", sess_datadir(), rel);
}

const char *
sess_title(struct session *s)
{
	return s->vehicle ? s->vehicle : "evbench";
}
