/* Plot recipes of the lap simulation (registered in plotscript.c's recipe table). */
#ifndef EV_PLOTSCRIPT_LAP_H
#define EV_PLOTSCRIPT_LAP_H

#include "plotscript.h"

int ps_rec_lap(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_course(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);
int ps_rec_budget(struct ev_strbuf *b, const struct ev_run *r, const char *context,
    struct ev_err *err);

#endif
