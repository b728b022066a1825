/*
 * Error reports: one message buffer, owned by whoever asks. A core function takes a
 * struct ev_err * and writes its message there with ev_err_set; a caller adds its
 * context with ev_err_prefix; the command layer hands core its session's own
 * (&s->err), so a message reaches the user without being copied from buffer to
 * buffer (sess_fail in session.h).
 */
#ifndef EV_ERR_H
#define EV_ERR_H

#include <stddef.h>

#define EV_ERR_MAX 1024

struct ev_err {
	char msg[EV_ERR_MAX];
};

/* Sets the message and returns -1, so "return ev_err_set(e, ...)" reads well. */
int ev_err_set(struct ev_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Prepends "context: " (at most 200 bytes of it) to the message, in place. */
void ev_err_prefix(struct ev_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Appends to the message (its end cut to fit), for context that follows it. */
void ev_err_append(struct ev_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/*
 * s with the bytes a terminal would obey escaped: C0 controls and DEL as \xHH
 * (tab and, with keep_newlines, newline kept), a raw C1 byte 0x80-0x9f that is not
 * part of a UTF-8 character, and the UTF-8 C1 controls U+0080-U+009F, as \xHH
 * too. Text from files (names, headers) passes here before it is shown. Caller frees.
 */
char *ev_escape_ctrl(const char *s, int keep_newlines);

#endif
