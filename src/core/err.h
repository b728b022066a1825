/* Error reports of the core library: a message buffer the caller owns. */
#ifndef EV_ERR_H
#define EV_ERR_H

#include <stddef.h>

#define EV_ERR_MAX 512

struct ev_err {
	char msg[EV_ERR_MAX];
};

/* Sets the message and returns -1, so "return ev_err_set(e, ...)" reads well. */
int ev_err_set(struct ev_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Prepends "context: " to an existing message. */
void ev_err_prefix(struct ev_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/*
 * s with the bytes a terminal would obey escaped: C0 controls and DEL as \xHH
 * (tab and, with keep_newlines, newline kept), a raw C1 byte 0x80-0x9f that is not
 * part of a UTF-8 character, and the UTF-8 C1 controls U+0080-U+009F, as \xHH
 * too. Text from files (names, headers) passes here before it is shown. Caller frees.
 */
char *ev_escape_ctrl(const char *s, int keep_newlines);

#endif
