/* What the Markov builder, model file and generator share (internal to src/core). */
#ifndef EV_MARKOV_INTERNAL_H
#define EV_MARKOV_INTERNAL_H

#include "markov.h"

/* The most aggressive deceleration and acceleration modes (columns zeroed, Sec. 6.2.4). */
#define AGGR_DECEL 4
#define AGGR_ACCEL 8

/* Snippet lists per mode, sorted by entry speed (ties by index: deterministic). */
void markov_index_modes(struct markov_model *m);
/* Frees the generator's tables of m (they follow by_mode: rebuilt on next use). */
void markov_gen_tables_free(struct markov_model *m);

#endif
