/*
 * Fuzz target: the Markov model loader. A model that loads must save back to the
 * same text and generate finite speeds >= 0 (or refuse with a message).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "markov.h"
#include "rng.h"
#include "xalloc.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s = xmalloc(size + 1), *t1, *t2;
	struct markov_model *m, *m2;
	struct ev_err err;
	size_t n1, n2;

	memcpy(s, data, size);
	s[size] = '\0';
	m = markov_parse(s, "fuzz.model", &err);
	fuzz_tell(m == NULL, &err);
	if (m != NULL) {
		struct markov_gen_opts o;
		struct markov_gen *g;
		struct ev_rng rng;
		int i;

		t1 = markov_format(m, &n1);
		m2 = markov_parse(t1, "saved", &err);
		if (m2 == NULL)
			abort();
		t2 = markov_format(m2, &n2);
		if (n1 != n2 || memcmp(t1, t2, n1) != 0)
			abort();
		free(t1);
		free(t2);
		markov_model_free(m2);
		markov_gen_opts_default(&o);
		ev_rng_seed(&rng, 1);
		g = markov_gen_new(m, &o, &rng);
		for (i = 0; i < 500; i++) {
			double v;
			int mode, seg;

			if (markov_gen_next(g, &v, &mode, &seg, &err) != 0)
				break;
			if (!isfinite(v) || v < 0 || mode < 1 || mode > MARKOV_MODES || seg < 0 ||
			    seg >= MARKOV_SEGMENTS)
				abort();
		}
		markov_gen_free(g);
		markov_model_free(m);
	}
	free(s);
	return 0;
}
