/* Error message helpers. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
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
	char pre[204];
	size_t n, len;
	int k;
	va_list ap;

	if (e == NULL)
		return;
	va_start(ap, fmt);
	k = vsnprintf(pre, 201, fmt, ap);	/* at most 200 bytes of context */
	va_end(ap);
	if (k < 0)
		return;
	n = strlen(pre);
	memcpy(pre + n, ": ", 3);
	n += 2;
	if (n >= sizeof e->msg)
		return;
	/* In place: the message moves right (its end cut if it no longer fits). */
	len = strnlen(e->msg, sizeof e->msg - 1);
	if (len > sizeof e->msg - 1 - n)
		len = sizeof e->msg - 1 - n;
	memmove(e->msg + n, e->msg, len);
	memcpy(e->msg, pre, n);
	e->msg[n + len] = '\0';
}

void
ev_err_append(struct ev_err *e, const char *fmt, ...)
{
	size_t len;
	va_list ap;

	if (e == NULL)
		return;
	len = strnlen(e->msg, sizeof e->msg - 1);
	va_start(ap, fmt);
	vsnprintf(e->msg + len, sizeof e->msg - len, fmt, ap);
	va_end(ap);
}

char *
ev_escape_ctrl(const char *s, int keep_newlines)
{
	size_t n = strlen(s), i, o = 0;
	char *out = malloc(4 * n + 1);
	const unsigned char *u = (const unsigned char *)s;

	if (out == NULL)
		return NULL;
	for (i = 0; i < n; i++) {
		unsigned c = u[i];
		int esc = (c < 0x20 && c != '\t' && !(keep_newlines && c == '\n')) || c == 0x7f;

		/* U+0080..U+009F is C2 80..C2 9F in UTF-8: both bytes escaped. */
		if (c == 0xc2 && i + 1 < n && u[i + 1] >= 0x80 && u[i + 1] <= 0x9f) {
			o += (size_t)sprintf(out + o, "\\x%02x\\x%02x", c, u[i + 1]);
			i++;
			continue;
		}
		/* A continuation byte without a lead byte before it is a raw C1 control. */
		if (c >= 0x80 && c <= 0x9f && (i == 0 || u[i - 1] < 0x80))
			esc = 1;
		if (esc)
			o += (size_t)sprintf(out + o, "\\x%02x", c);
		else
			out[o++] = (char)c;
	}
	out[o] = '\0';
	return out;
}
