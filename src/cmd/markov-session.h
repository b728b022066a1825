/* Session state of the Markov generator: the model and the last generated profile. */
#ifndef EV_MARKOV_SESSION_H
#define EV_MARKOV_SESSION_H

#include "markov.h"
#include "session.h"

struct markov_state {
	struct markov_model *model;
	char *source;		/* "shipped cycles", "2 files", or the model file */
	/* The last generated profile (1 Hz). */
	double *v;		/* m/s */
	int *mode, *seg;
	size_t n, cap;
	double trans[MARKOV_SEGMENTS][MARKOV_MODES][MARKOV_MODES];	/* realised joins */
	struct markov_gen_stats gst;
};

/* The state, created on first use. */
struct markov_state *markov_state_get(struct session *s);
/*
 * Frees the session's state (for sess_free to call). Until it does, states still
 * alive at exit are freed by an atexit handler, so nothing is lost.
 */
void markov_state_free(struct session *s);
/*
 * The session's model; on first use builds the default one from the shipped cycles
 * (the .csv files in the data folder's cycles/), k-means seeded from the session seed. NULL with err.
 */
const struct markov_model *markov_session_model(struct session *s, struct ev_err *err);
/*
 * Builds a model from trace files (all .csv files in the data folder's cycles/ when nfiles
 * is 0) with the markov.* parameters, and makes it the session's model. Messages
 * about repairs go to sess_info.
 */
int markov_session_build(struct session *s, char *const *files, int nfiles,
    struct ev_err *err);
/* Build options from the markov.* parameters. */
void markov_session_opts(struct session *s, struct markov_build_opts *bo,
    struct markov_gen_opts *go);

#endif
