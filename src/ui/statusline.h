/* The progress line of long commands on standard error (the terminal front end). */
#ifndef EV_STATUSLINE_H
#define EV_STATUSLINE_H

#include <stdint.h>

#include "session.h"

/* struct ev_frontend's progress: one line, redrawn in place, only on a terminal. */
void statusline_progress(struct session *s, const char *label, const char *unit,
    uint64_t done, uint64_t total);

#endif
