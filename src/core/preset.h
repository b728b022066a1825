/*
 * Vehicle presets read by the core: a preset is a command script of `set` lines
 * (data/vehicles/NAME.evb). The workbench runs presets through its full command
 * language; this reader serves tests and benchmarks, which link the core alone and
 * must use the very values the product ships rather than copies of them.
 */
#ifndef EV_PRESET_H
#define EV_PRESET_H

#include "err.h"
#include "params.h"

/* Applies every `set NAME VALUE [UNIT]` of the script at path; other commands fail. */
int params_load_preset(struct ev_params *p, const char *path, struct ev_err *err);

#endif
