/*
 * The set-up the core unit tests share: a parameter set by id, and a vehicle built
 * from parameters, each bailing out of the whole test (TAP "Bail out!") when it
 * cannot be done, since no later check would mean anything.
 */
#ifndef EV_TPARAMS_H
#define EV_TPARAMS_H

#include <stdio.h>
#include <stdlib.h>

#include "params.h"
#include "vehicle.h"

static inline void
setp(struct ev_params *p, int id, const char *v)
{
	struct ev_err e;

	if (params_set(p, id, v, NULL, &e) != 0) {
		printf("Bail out! set %s %s: %s\n", param_table[id].name, v, e.msg);
		exit(1);
	}
}

static inline void
vehicle(struct ev_params *p, struct ev_vehicle *v)
{
	struct ev_err e;

	if (ev_vehicle_init(v, p, &e) != 0) {
		printf("Bail out! vehicle: %s\n", e.msg);
		exit(1);
	}
}

#endif
