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

#endif
