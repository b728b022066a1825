/* Error message helpers. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "err.h"

int
ev_err_set(struct ev_err *e, const char *fmt, ...)
{
	va_list ap;

	if (e == NULL)
		return -1;
	va_start(ap, fmt);
	vsnprintf(e->msg, sizeof e->msg, fmt, ap);
	va_end(ap);
	return -1;
}

void
ev_err_prefix(struct ev_err *e, const char *fmt, ...)
{
	char pre[EV_ERR_MAX], old[EV_ERR_MAX];
	int n;
	va_list ap;

	if (e == NULL)
		return;
	va_start(ap, fmt);
	vsnprintf(pre, sizeof pre, fmt, ap);
	va_end(ap);
	memcpy(old, e->msg, sizeof old);
	n = snprintf(e->msg, sizeof e->msg, "%.200s: ", pre);
	if (n > 0 && (size_t)n < sizeof e->msg)
		snprintf(e->msg + n, sizeof e->msg - (size_t)n, "%s", old);
}
