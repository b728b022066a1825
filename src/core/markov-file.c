/* The Markov model file: its text format, saving (atomic) and loading (checked). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "markov-internal.h"
#include "xalloc.h"

/*
 * ---- The model file ----
 *
 * A text file of whitespace-separated tokens; '#' starts a comment line. Every real
 * number is a C99 hexadecimal float (%a), so loading gives back the exact doubles and
 * saving a loaded model reproduces the file byte for byte. In order:
 *   evbench-markov 1
 *   opts IDLE_SPEED HIGHWAY_SPEED MAX_ACCEL MIN_SNIPPET RESTARTS   (m/s, m/s, m/s^2)
 *   traces NPIECES DROPPED
 *   centre MODE MEAN_V MEAN_A                     (10 lines)
 *   stats SAMPLES IDLE MICROTRIPS MICROTRIP_M MICROTRIP_S
 *   vhist 40 counts (5 km/h bins)     ahist 40 counts (0.25 m/s^2 bins from -5)
 *   count CLASS FROM C1 .. C10                    (20 lines: city, highway)
 *   tpm SEGMENT FROM OBSERVED P1 .. P10           (40 lines: segments 0..3)
 *   snippets N
 *   snippet MODE CLASS FROM_REST LEN CORE V_ENTRY V_EXIT MEAN_V MEAN_A MAX_STEP V0 .. V(LEN-1)
 *   end
 */
static void
hx(struct ev_strbuf *b, double x)
{
	sb_printf(b, " %a", x);
}

/* Formats the model in the text format described above. */
char *
markov_format(const struct markov_model *m, size_t *len)
{
	struct ev_strbuf b = { 0 };
	size_t i;
	int c, j, k;

	sb_printf(&b, "evbench-markov 1\n"
	    "# evbench Markov speed-profile model (thesis Sec. 6.2); load with: markov load FILE\n"
	    "# Reals are C99 hex floats; the format is described in src/core/markov-file.c.\n");
	sb_printf(&b, "opts");
	hx(&b, m->o.idle_speed);
	hx(&b, m->o.highway_speed);
	hx(&b, m->o.max_accel);
	sb_printf(&b, " %d %d\n", m->o.min_snippet, m->o.restarts);
	sb_printf(&b, "traces %zu %zu\n", m->ntraces, m->dropped);
	for (k = 0; k < MARKOV_MODES; k++) {
		sb_printf(&b, "centre %d", k + 1);
		hx(&b, m->centre[k][0]);
		hx(&b, m->centre[k][1]);
		sb_printf(&b, "\n");
	}
	sb_printf(&b, "stats");
	hx(&b, m->src.samples);
	hx(&b, m->src.idle);
	hx(&b, m->src.microtrips);
	hx(&b, m->src.microtrip_m);
	hx(&b, m->src.microtrip_s);
	sb_printf(&b, "\nvhist");
	for (k = 0; k < MARKOV_VBINS; k++)
		hx(&b, m->src.vhist[k]);
	sb_printf(&b, "\nahist");
	for (k = 0; k < MARKOV_ABINS; k++)
		hx(&b, m->src.ahist[k]);
	sb_printf(&b, "\n");
	for (c = 0; c < 2; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			sb_printf(&b, "count %d %d", c, j + 1);
			for (k = 0; k < MARKOV_MODES; k++)
				hx(&b, m->count[c][j][k]);
			sb_printf(&b, "\n");
		}
	for (c = 0; c < MARKOV_SEGMENTS; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			sb_printf(&b, "tpm %d %d %d", c, j + 1, m->observed[c][j]);
			for (k = 0; k < MARKOV_MODES; k++)
				hx(&b, m->tpm[c][j][k]);
			sb_printf(&b, "\n");
		}
	sb_printf(&b, "snippets %zu\n", m->nsn);
	for (i = 0; i < m->nsn; i++) {
		const struct markov_snippet *s = &m->sn[i];

		sb_printf(&b, "snippet %d %d %d %d %d", s->mode, s->cls, s->from_rest, s->len,
		    s->core);
		hx(&b, s->v_entry);
		hx(&b, s->v_exit);
		hx(&b, s->mean_v);
		hx(&b, s->mean_a);
		hx(&b, s->max_step);
		for (k = 0; k < s->len; k++)
			hx(&b, m->v[s->off + (size_t)k]);
		sb_printf(&b, "\n");
	}
	sb_printf(&b, "end\n");
	*len = b.n;
	return b.s;
}

/* Writes the model atomically. */
int
markov_save(const struct markov_model *m, const char *path, struct ev_err *err)
{
	size_t len;
	char *text = markov_format(m, &len);
	int rc = ev_write_atomic(path, text, len, err);

	free(text);
	return rc;
}

struct rd {
	const char *p, *name;
	int line;
	struct ev_err *err;
	int failed;
};

/* The next token (NUL-terminated copy in buf), skipping blanks and comment lines. */
static int
rd_tok(struct rd *r, char *buf, size_t n)
{
	size_t k = 0;

	for (;;) {
		while (*r->p == ' ' || *r->p == '\t' || *r->p == '\r' || *r->p == '\n') {
			if (*r->p == '\n')
				r->line++;
			r->p++;
		}
		if (*r->p != '#')
			break;
		while (*r->p && *r->p != '\n')
			r->p++;
	}
	if (*r->p == '\0')
		return -1;
	while (*r->p && *r->p != ' ' && *r->p != '\t' && *r->p != '\r' && *r->p != '\n') {
		if (k + 1 < n)
			buf[k++] = *r->p;
		r->p++;
	}
	buf[k] = '\0';
	return 0;
}

static void
rd_fail(struct rd *r, const char *what, const char *got)
{
	if (!r->failed)
		ev_err_set(r->err, "%s:%d: expected %s, got \"%s\"", r->name, r->line, what, got);
	r->failed = 1;
}

static void
rd_word(struct rd *r, const char *word)
{
	char buf[64];

	if (r->failed)
		return;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	if (strcmp(buf, word) != 0) {
		char what[80];

		snprintf(what, sizeof what, "\"%s\"", word);
		rd_fail(r, what, buf);
	}
}

static double
rd_real(struct rd *r, const char *what)
{
	char buf[64], *end;
	double x;

	if (r->failed)
		return 0;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	x = strtod(buf, &end);
	if (end == buf || *end != '\0' || !isfinite(x)) {
		rd_fail(r, what, buf);
		return 0;
	}
	return x;
}

/* A real that must lie in [lo, hi] (a model's options: a hand-edited file can lie). */
static double
rd_real_in(struct rd *r, const char *what, double lo, double hi)
{
	char desc[128];
	double x;
	int was_failed = r->failed;

	x = rd_real(r, what);
	if (!was_failed && !r->failed && !(x >= lo && x <= hi)) {
		char got[64];

		snprintf(desc, sizeof desc, "%s in [%g, %g]", what, lo, hi);
		snprintf(got, sizeof got, "%g", x);
		rd_fail(r, desc, got);
	}
	return x;
}

static long
rd_int(struct rd *r, const char *what, long lo, long hi)
{
	char buf[64], *end;
	long x;

	if (r->failed)
		return lo;
	if (rd_tok(r, buf, sizeof buf) != 0)
		strcpy(buf, "end of file");
	x = strtol(buf, &end, 10);
	if (end == buf || *end != '\0' || x < lo || x > hi) {
		char w[128];

		snprintf(w, sizeof w, "%s (a whole number in [%ld, %ld])", what, lo, hi);
		rd_fail(r, w, buf);
		return lo;
	}
	return x;
}

/* Parses the text format; every number is checked, errors name the line. */
struct markov_model *
markov_parse(const char *text, const char *name, struct ev_err *err)
{
	struct rd r = { text, name, 1, err, 0 };
	struct markov_model *m = xcalloc(1, sizeof *m);
	size_t i, n;
	int c, j, k;

	rd_word(&r, "evbench-markov");
	rd_int(&r, "format version 1", 1, 1);
	rd_word(&r, "opts");
	m->o.idle_speed = rd_real_in(&r, "idle speed (m/s)", 0, 10);
	m->o.highway_speed = rd_real_in(&r, "highway speed (m/s)", 0.1, 100);
	m->o.max_accel = rd_real_in(&r, "acceleration bound (m/s^2)", 0.01, 100);
	m->o.min_snippet = (int)rd_int(&r, "minimum snippet length", 1, 1000000);
	m->o.restarts = (int)rd_int(&r, "restarts", 0, 1000000);
	rd_word(&r, "traces");
	m->ntraces = (size_t)rd_int(&r, "piece count", 0, 1L << 40);
	m->dropped = (size_t)rd_int(&r, "dropped count", 0, 1L << 40);
	for (k = 0; k < MARKOV_MODES; k++) {
		rd_word(&r, "centre");
		rd_int(&r, "mode", k + 1, k + 1);
		m->centre[k][0] = rd_real(&r, "mean speed");
		m->centre[k][1] = rd_real(&r, "mean acceleration");
	}
	rd_word(&r, "stats");
	m->src.samples = rd_real(&r, "sample count");
	m->src.idle = rd_real(&r, "idle count");
	m->src.microtrips = rd_real(&r, "micro-trip count");
	m->src.microtrip_m = rd_real(&r, "micro-trip distance");
	m->src.microtrip_s = rd_real(&r, "micro-trip duration");
	rd_word(&r, "vhist");
	for (k = 0; k < MARKOV_VBINS; k++)
		m->src.vhist[k] = rd_real(&r, "a histogram count");
	rd_word(&r, "ahist");
	for (k = 0; k < MARKOV_ABINS; k++)
		m->src.ahist[k] = rd_real(&r, "a histogram count");
	for (c = 0; c < 2; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			rd_word(&r, "count");
			rd_int(&r, "class", c, c);
			rd_int(&r, "mode", j + 1, j + 1);
			for (k = 0; k < MARKOV_MODES; k++)
				m->count[c][j][k] = rd_real(&r, "a transition count");
		}
	for (c = 0; c < MARKOV_SEGMENTS; c++)
		for (j = 0; j < MARKOV_MODES; j++) {
			double sum = 0;

			rd_word(&r, "tpm");
			rd_int(&r, "segment", c, c);
			rd_int(&r, "mode", j + 1, j + 1);
			m->observed[c][j] = (int)rd_int(&r, "observed flag", 0, 1);
			for (k = 0; k < MARKOV_MODES; k++) {
				double p = rd_real(&r, "a probability");

				if (!r.failed && (p < 0 || p > 1))
					rd_fail(&r, "a probability in [0, 1]", "out of range");
				m->tpm[c][j][k] = p;
				sum += p;
			}
			if (!r.failed && sum != 0 && fabs(sum - 1) > 1e-9)
				rd_fail(&r, "a TPM row summing to 1 (eq. 6.3)", "another sum");
		}
	rd_word(&r, "snippets");
	n = (size_t)rd_int(&r, "snippet count", 0, 1L << 32);
	for (i = 0; i < n && !r.failed; i++) {
		struct markov_snippet *s;

		rd_word(&r, "snippet");
		m->sn = xgrow(m->sn, &m->capsn, m->nsn + 1, sizeof *m->sn);
		s = &m->sn[m->nsn++];
		s->mode = (int)rd_int(&r, "mode", 1, MARKOV_MODES);
		s->cls = (int)rd_int(&r, "class", 0, 1);
		s->from_rest = (int)rd_int(&r, "from-rest flag", 0, 1);
		s->len = (int)rd_int(&r, "snippet length", 1, 100000000);
		s->core = (int)rd_int(&r, "snippet core length", 1, s->len);
		s->v_entry = rd_real(&r, "entry speed");
		s->v_exit = rd_real(&r, "exit speed");
		s->mean_v = rd_real(&r, "mean speed");
		s->mean_a = rd_real(&r, "mean acceleration");
		s->max_step = rd_real(&r, "largest step");
		m->v = xgrow(m->v, &m->capv, m->nv + (size_t)s->len, sizeof *m->v);
		s->off = m->nv;
		for (k = 0; k < s->len && !r.failed; k++) {
			double v = rd_real(&r, "a speed");

			if (!r.failed && v < 0)
				rd_fail(&r, "a speed >= 0", "a negative one");
			m->v[m->nv++] = v;
		}
	}
	rd_word(&r, "end");
	if (r.failed) {
		markov_model_free(m);
		return NULL;
	}
	markov_index_modes(m);
	return m;
}

/* Reads and parses a model file. */
struct markov_model *
markov_load(const char *path, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, 1u << 30, err);
	struct markov_model *m;

	if (text == NULL)
		return NULL;
	m = markov_parse(text, path, err);
	free(text);
	return m;
}
