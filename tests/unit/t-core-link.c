/*
 * Links against the core library alone (with -lm): any curses, readline or
 * front-end symbol in the core would break this link. It also checks the core
 * registries are usable without a session.
 */
#include "params.h"
#include "tap.h"

int
main(void)
{
	struct ev_params p;

	params_init(&p);
	ok(param_find("mass") >= 0, "core registry works without the front end");
	params_free(&p);
	return tap_done();
}
