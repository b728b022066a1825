/*
 * Shard files of a DTE study: one block of discharges each, merged back into the
 * sums of one study.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dte-internal.h"
#include "fileio.h"
#include "xalloc.h"

/* ----------------------------------------------------------------- shards */

void
dte_shard_range(uint64_t n, uint64_t k, uint64_t i, uint64_t *first, uint64_t *count)
{
	/* Contiguous blocks: shard i has indices [floor(i n / k), floor((i + 1) n / k)). */
	uint64_t a = i * n / k, b = (i + 1) * n / k;

	*first = a;
	*count = b - a;
}

/*
 * Shard file, text, one item per line ('#' lines are comments):
 *   # evbench dte shard 3 ...      first line, the format and its version
 *   n N                            discharges of the whole study
 *   seed S                         the study's seed (streams seed/ACTUAL/index)
 *   shard I/K                      this file is block I (0-based) of K
 *   range FIRST COUNT              its indices, FIRST = floor(I N/K)
 *   temps LO HI                    degC, C99 hex floats
 *   hash_params|hash_model|hash_source HEX   FNV-1a fingerprints (see dte.h)
 *   param NAME VALUE               each setting that changes the numbers
 *   model_vehicle NAME             the vehicle the model was trained for (escaped),
 *   model_param NAME VALUE         and each of its settings then; none when the
 *                                  model has no vehicle record (format 3; format 2
 *                                  files, without them, are read as such)
 *   r INDEX f1 .. fN               one per discharge, in index order (rec_line)
 *   end COUNT                      a file without it is truncated
 *   digest HEX                     FNV-1a of every line above but comments: an
 *                                  edited record or header is refused
 * Reals are C99 hex floats (%a), so every record reads back to the same bits and
 * the merged sums are those of one study.
 */
#define SHARD_MAGIC "# evbench dte shard 3"
/* The format before the model's vehicle record: read, the record unknown. */
#define SHARD_MAGIC_2 "# evbench dte shard 2"
/* Numbers of a record after its index: 5, then keyon, strand_dist, strand per estimator, then 6. */
#define T (5 + 3 * DTE_NEST)
#define SHARD_NUMS (T + 6)

/* One record line: exact numbers as C99 hex floats. */
static void
rec_line(struct ev_strbuf *b, uint64_t index, const struct dte_rec *r)
{
	int j;

	b->n = 0;
	sb_printf(b, "r %llu %a %a %a %a %a", (unsigned long long)index, r->temp, r->x_f,
	    r->xv.dT, r->xv.didle, r->xv.dv);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %a", r->keyon[j]);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %a", r->strand_dist[j]);
	for (j = 0; j < DTE_NEST; j++)
		sb_printf(b, " %d", r->strand[j]);
	sb_printf(b, " %d %d %a %a %a %ld\n", r->in80, r->in95, r->in80_dist, r->in95_dist,
	    r->yhat0, r->infeasible);
}

/* Writes a line of the shard and adds it to the digest. */
static void
shard_put(FILE *f, uint64_t *digest, const char *line, size_t n)
{
	fwrite(line, 1, n, f);
	*digest = ev_hash(*digest, line, n);
}

struct shard_out {
	FILE *f;
	uint64_t digest;
	struct ev_strbuf line;
	uint64_t next, written;
	struct dte_acc *acc;
	struct ev_run *run;
};

static int
shard_fn(void *arg, uint64_t index, const struct dte_rec *rec, struct ev_err *err)
{
	struct shard_out *so = arg;

	if (index != so->next)
		return ev_err_set(err, "internal: record %llu out of order",
		    (unsigned long long)index);
	rec_line(&so->line, index, rec);
	shard_put(so->f, &so->digest, so->line.s, so->line.n);
	if (so->acc)
		dte_acc_add(so->acc, rec, so->run);
	so->next++;
	so->written++;
	return ferror(so->f) ? ev_err_set(err, "write error: %s", strerror(errno ? errno : EIO)) : 0;
}

int
dte_shard_run(const char *path, const struct dte_shard_hdr *h, const struct dte_conf *c,
    const struct dte_source_kind *sk, const struct dte_model *m, const struct dte_opts *o,
    struct ev_run *run, struct ev_err *err)
{
	struct shard_out so;
	struct ev_atomic tmp;
	uint64_t first, count;
	int rc, j;

	if (h->n < 2 || h->k < 1 || h->i >= h->k || h->k > h->n)
		return ev_err_set(err, "shard %llu/%llu of %llu discharges: expected 0 <= I < K <= N",
		    (unsigned long long)h->i, (unsigned long long)h->k,
		    (unsigned long long)h->n);
	dte_shard_range(h->n, h->k, h->i, &first, &count);
	/* Streamed to a temporary beside the target, then renamed: never a half file. */
	memset(&so, 0, sizeof so);
	if ((so.f = ev_atomic_fopen(&tmp, path, err)) == NULL)
		return -1;
	fprintf(so.f, SHARD_MAGIC ": per-discharge records of dte study (exact: C99 hex "
	    "floats)\n# shard I/K holds discharges [floor(I N/K), floor((I+1) N/K)); "
	    "dte merge FILE ... combines all K\n"
	    "# r index temp_degC x_f_m dT_degC didle_pct dv_kmh keyon_m[");
	for (j = 0; j < DTE_NEST; j++)
		fprintf(so.f, "%s%s", j ? " " : "", dte_est_name[j]);
	fprintf(so.f, "] strand_dist_m[%d] strand[%d] in80 in95 in80_dist_m in95_dist_m "
	    "yhat0 infeasible\n", DTE_NEST, DTE_NEST);
	so.digest = EV_HASH_INIT;
	sb_printf(&so.line, "n %llu\nseed %llu\nshard %llu/%llu\nrange %llu %llu\ntemps %a %a\n"
	    "hash_params %016llx\nhash_model %016llx\nhash_source %016llx\n",
	    (unsigned long long)h->n, (unsigned long long)h->seed, (unsigned long long)h->i,
	    (unsigned long long)h->k, (unsigned long long)first, (unsigned long long)count,
	    h->temp_lo, h->temp_hi, (unsigned long long)h->h_params,
	    (unsigned long long)h->h_model, (unsigned long long)h->h_source);
	if (h->settings != NULL) {
		const char *p, *e;

		for (p = h->settings; *p; p = *e ? e + 1 : e) {
			e = p + strcspn(p, "\n");
			sb_printf(&so.line, "param %.*s\n", (int)(e - p), p);
		}
	}
	if (h->model_vehicle != NULL && h->model_settings != NULL) {
		char *name = ev_escape_ctrl(h->model_vehicle, 0);
		const char *p, *e;

		/* A name from a file name may hold a newline: escaped, it stays one line. */
		sb_printf(&so.line, "model_vehicle %s\n", name ? name : h->model_vehicle);
		free(name);
		for (p = h->model_settings; *p; p = *e ? e + 1 : e) {
			e = p + strcspn(p, "\n");
			sb_printf(&so.line, "model_param %.*s\n", (int)(e - p), p);
		}
	}
	shard_put(so.f, &so.digest, so.line.s, so.line.n);
	so.next = first;
	if (run && count >= 2)
		so.acc = dte_acc_new(o->series_cap);
	so.run = run;
	rc = dte_study_range(c, sk, m, o, h->seed, first, count, shard_fn, &so, err);
	if (rc == 0) {
		so.line.n = 0;
		sb_printf(&so.line, "end %llu\n", (unsigned long long)so.written);
		shard_put(so.f, &so.digest, so.line.s, so.line.n);
		fprintf(so.f, "digest %016llx\n", (unsigned long long)so.digest);
		rc = ev_atomic_commit(&tmp, err);
	} else
		ev_atomic_abort(&tmp);
	if (rc == 0 && so.acc)
		dte_acc_results(so.acc, run);
	dte_acc_free(so.acc);
	sb_free(&so.line);
	return rc;
}

/* A shard file being read: its header, then records one line at a time. */
struct shard_in {
	const char *path;
	FILE *f;
	char *line;
	size_t cap;
	long lineno;
	struct dte_shard_hdr h;
	uint64_t first, count;
	uint64_t digest, prev_digest;	/* of the lines read so far (and before the last) */
	struct ev_strbuf settings;	/* the param lines, "NAME VALUE\n" each */
	char *mvehicle;			/* model_vehicle, or NULL */
	struct ev_strbuf msettings;	/* the model_param lines, as settings */
};

static int
shard_getline(struct shard_in *s)
{
	ssize_t n = getline(&s->line, &s->cap, s->f);

	if (n < 0)
		return -1;
	s->lineno++;
	s->prev_digest = s->digest;
	if (s->line[0] != '#' && strncmp(s->line, "digest ", 7) != 0)
		s->digest = ev_hash(s->digest, s->line, (size_t)n);
	if (n > 0 && s->line[n - 1] == '\n')
		s->line[n - 1] = '\0';
	return 0;
}

static int
shard_fail(struct shard_in *s, struct ev_err *err, const char *what)
{
	return ev_err_set(err, "%s:%ld: %s", s->path, s->lineno, what);
}

/* Parses an unsigned decimal; *p moves past it. */
static int
get_u64(char **p, uint64_t *v)
{
	char *end;

	while (**p == ' ')
		(*p)++;
	if (!(**p >= '0' && **p <= '9'))
		return -1;
	errno = 0;
	*v = strtoull(*p, &end, 10);
	if (errno != 0)
		return -1;
	*p = end;
	return 0;
}

static int
get_hex64(char **p, uint64_t *v)
{
	char *end;

	while (**p == ' ')
		(*p)++;
	errno = 0;
	*v = strtoull(*p, &end, 16);
	if (end == *p || errno != 0)
		return -1;
	*p = end;
	return 0;
}

static int
at_end(const char *p)
{
	while (*p == ' ' || *p == '\t' || *p == '\r')
		p++;
	return *p == '\0';
}

/* Opens path and reads its header, up to (not including) the first record. */
static int
shard_open(struct shard_in *s, const char *path, struct ev_err *err)
{
	int seen = 0;

	memset(s, 0, sizeof *s);
	s->path = path;
	if (ev_check_regular(path, err) != 0)
		return -1;
	if ((s->f = fopen(path, "r")) == NULL)
		return ev_err_set(err, "%s: %s", path, strerror(errno));
	if (shard_getline(s) != 0 || (strncmp(s->line, SHARD_MAGIC, strlen(SHARD_MAGIC)) != 0 &&
	    strncmp(s->line, SHARD_MAGIC_2, strlen(SHARD_MAGIC_2)) != 0))
		return ev_err_set(err, "%s: not a dte shard file (expected a first line "
		    "\"%s\", written by dte study N shard=I/K out=FILE%s)", path, SHARD_MAGIC,
		    strncmp(s->line ? s->line : "", "# evbench dte shard 1", 21) == 0 ?
		    "; this one is from an older evbench, without a digest of its records: "
		    "run its shard again" : "");
	s->digest = EV_HASH_INIT;
	for (;;) {
		long pos = ftell(s->f);
		char *p;
		int ok = 0;

		if (shard_getline(s) != 0)
			return shard_fail(s, err, "the file ends inside its header");
		p = s->line;
		if (p[0] == '#' || p[0] == '\0')
			continue;
		if (strncmp(p, "r ", 2) == 0 || strncmp(p, "end", 3) == 0) {
			fseek(s->f, pos, SEEK_SET);	/* the records start here */
			s->lineno--;
			s->digest = s->prev_digest;
			break;
		}
		if (strncmp(p, "param ", 6) == 0 && strchr(p + 6, ' ') != NULL) {
			sb_printf(&s->settings, "%s\n", p + 6);
			continue;
		}
		if (strncmp(p, "model_vehicle ", 14) == 0 && p[14] != '\0' && s->mvehicle == NULL) {
			s->mvehicle = xstrdup(p + 14);
			continue;
		}
		if (strncmp(p, "model_param ", 12) == 0 && p[12] != ' ' &&
		    strchr(p + 12, ' ') != NULL) {
			sb_printf(&s->msettings, "%s\n", p + 12);
			continue;
		}
		if (strncmp(p, "n ", 2) == 0) {
			p += 2;
			ok = get_u64(&p, &s->h.n) == 0 && at_end(p);
			seen |= 1;
		} else if (strncmp(p, "seed ", 5) == 0) {
			p += 5;
			ok = get_u64(&p, &s->h.seed) == 0 && at_end(p);
			seen |= 2;
		} else if (strncmp(p, "shard ", 6) == 0) {
			p += 6;
			ok = get_u64(&p, &s->h.i) == 0 && *p++ == '/' && get_u64(&p, &s->h.k) == 0 &&
			    at_end(p);
			seen |= 4;
		} else if (strncmp(p, "range ", 6) == 0) {
			p += 6;
			ok = get_u64(&p, &s->first) == 0 && get_u64(&p, &s->count) == 0 && at_end(p);
			seen |= 8;
		} else if (strncmp(p, "temps ", 6) == 0) {
			double v[2];

			p += 6;
			ok = dte_get_vec(&p, v, 2) == 0;
			s->h.temp_lo = v[0];
			s->h.temp_hi = v[1];
			seen |= 16;
		} else if (strncmp(p, "hash_params ", 12) == 0) {
			p += 12;
			ok = get_hex64(&p, &s->h.h_params) == 0 && at_end(p);
			seen |= 32;
		} else if (strncmp(p, "hash_model ", 11) == 0) {
			p += 11;
			ok = get_hex64(&p, &s->h.h_model) == 0 && at_end(p);
			seen |= 64;
		} else if (strncmp(p, "hash_source ", 12) == 0) {
			p += 12;
			ok = get_hex64(&p, &s->h.h_source) == 0 && at_end(p);
			seen |= 128;
		}
		if (!ok)
			return shard_fail(s, err, "malformed or unexpected header line (expected n, "
			    "seed, shard I/K, range, temps and hash_* lines)");
	}
	if (seen != 255)
		return shard_fail(s, err, "incomplete header (expected n, seed, shard I/K, "
		    "range, temps, hash_params, hash_model and hash_source)");
	if ((s->mvehicle != NULL) != (s->msettings.n > 0))
		return shard_fail(s, err, "incomplete model vehicle record (expected "
		    "model_vehicle and model_param lines, or neither)");
	if (s->h.k < 1 || s->h.i >= s->h.k || s->h.k > s->h.n || s->h.n < 2) {
		return ev_err_set(err, "%s: shard %llu/%llu of %llu discharges is impossible",
		    path, (unsigned long long)s->h.i, (unsigned long long)s->h.k,
		    (unsigned long long)s->h.n);
	}
	{
		uint64_t a, c;

		dte_shard_range(s->h.n, s->h.k, s->h.i, &a, &c);
		if (a != s->first || c != s->count)
			return ev_err_set(err, "%s: range %llu+%llu is not that of shard %llu/%llu "
			    "of %llu", path, (unsigned long long)s->first,
			    (unsigned long long)s->count, (unsigned long long)s->h.i,
			    (unsigned long long)s->h.k, (unsigned long long)s->h.n);
	}
	return 0;
}

static void
shard_close(struct shard_in *s)
{
	if (s->f)
		fclose(s->f);
	sb_free(&s->settings);
	sb_free(&s->msettings);
	free(s->mvehicle);
	s->mvehicle = NULL;
	free(s->line);
	s->f = NULL;
	s->line = NULL;
}

/* Reads the next record, which must have index want. */
static int
shard_rec(struct shard_in *s, uint64_t want, struct dte_rec *r, struct ev_err *err)
{
	uint64_t index;
	double v[SHARD_NUMS];
	char *p;
	int j;

	if (shard_getline(s) != 0)
		return shard_fail(s, err, "the file ends before its last record (truncated?)");
	p = s->line;
	if (strncmp(p, "r ", 2) != 0) {
		char what[96];

		snprintf(what, sizeof what, "expected the record of discharge %llu",
		    (unsigned long long)want);
		return shard_fail(s, err, what);
	}
	p += 2;
	if (get_u64(&p, &index) != 0 || index != want) {
		char what[96];

		snprintf(what, sizeof what, "expected the record of discharge %llu",
		    (unsigned long long)want);
		return shard_fail(s, err, what);
	}
	if (dte_get_vec(&p, v, SHARD_NUMS) != 0) {
		char what[96];

		snprintf(what, sizeof what, "expected %d numbers after the index (truncated or "
		    "edited?)", SHARD_NUMS);
		return shard_fail(s, err, what);
	}
	/* Flags are 0 or 1 and the count a whole number: edited files must not reach a cast. */
	for (j = 0; j < DTE_NEST; j++)
		if (v[5 + 2 * DTE_NEST + j] != 0 && v[5 + 2 * DTE_NEST + j] != 1)
			return shard_fail(s, err, "expected a 0/1 stranding flag");
	if ((v[T + 0] != 0 && v[T + 0] != 1) || (v[T + 1] != 0 && v[T + 1] != 1) ||
	    !(v[T + 5] >= 0) || v[T + 5] > 1e15 || v[T + 5] != floor(v[T + 5]))
		return shard_fail(s, err, "expected 0/1 interval flags and an infeasible-step count");
	/* Reals in physical range: no edited value may overflow the sums of the study. */
	if (!(v[0] >= s->h.temp_lo - 1e-9 && v[0] <= s->h.temp_hi + 1e-9))
		return shard_fail(s, err, "the ambient temperature is outside the shard's temps");
	if (!(v[1] > 0 && v[1] <= 1e7))
		return shard_fail(s, err, "the discharge distance is outside (0, 10000] km");
	for (j = 2; j < T + 5; j++)
		if (!(fabs(v[j]) <= 1e7) && !(j >= 5 + 2 * DTE_NEST && j <= T + 1))
			return shard_fail(s, err, "a value is not finite or outside +-1e7 "
			    "(edited?)");
	memset(r, 0, sizeof *r);
	r->temp = v[0];
	r->x_f = v[1];
	r->xv.dT = v[2];
	r->xv.didle = v[3];
	r->xv.dv = v[4];
	for (j = 0; j < DTE_NEST; j++) {
		r->keyon[j] = v[5 + j];
		r->strand_dist[j] = v[5 + DTE_NEST + j];
		r->strand[j] = (int)v[5 + 2 * DTE_NEST + j];
	}
	r->in80 = (int)v[T + 0];
	r->in95 = (int)v[T + 1];
	r->in80_dist = v[T + 2];
	r->in95_dist = v[T + 3];
	r->yhat0 = v[T + 4];
	r->infeasible = (long)v[T + 5];
	return 0;
}

static int
shard_finish(struct shard_in *s, struct ev_err *err)
{
	uint64_t n;
	char *p;

	if (shard_getline(s) != 0)
		return shard_fail(s, err, "the file ends without its \"end\" line (truncated?)");
	p = s->line;
	if (strncmp(p, "end", 3) != 0)
		return shard_fail(s, err, "expected \"end COUNT\" after the last record");
	p += 3;
	if (get_u64(&p, &n) != 0 || !at_end(p) || n != s->count)
		return shard_fail(s, err, "the record count of the end line does not match");
	{
		uint64_t want = s->digest, got;

		if (shard_getline(s) != 0 || strncmp(s->line, "digest ", 7) != 0)
			return shard_fail(s, err, "expected \"digest HEX\" after the end line");
		p = s->line + 7;
		if (get_hex64(&p, &got) != 0 || !at_end(p))
			return shard_fail(s, err, "malformed digest line");
		if (got != want)
			return shard_fail(s, err, "the digest does not match the records and "
			    "header: the file was edited or damaged; refused");
	}
	return 0;
}

/* A file's position among the paths with its shard index (the sort key). */
struct shard_key {
	uint64_t i;
	int at;
};

/* By shard index; files of the same shard keep their order (the message names both). */
static int
by_shard(const void *a, const void *b)
{
	const struct shard_key *x = a, *y = b;

	if (x->i != y->i)
		return x->i < y->i ? -1 : 1;
	return x->at < y->at ? -1 : x->at > y->at;
}

/* ord[0..n) = 0..n-1 ordered by the shard index of h[ord[.]]. */
static void
sort_by_shard(const struct dte_shard_hdr *h, int *ord, int n)
{
	struct shard_key *key = xmalloc((size_t)n * sizeof *key);
	int i;

	for (i = 0; i < n; i++) {
		key[i].i = h[i].i;
		key[i].at = i;
	}
	qsort(key, (size_t)n, sizeof *key, by_shard);
	for (i = 0; i < n; i++)
		ord[i] = key[i].at;
	free(key);
}

/* What differs between two shard headers (NULL: they belong together). */
static const char *
hdr_mismatch(const struct dte_shard_hdr *a, const struct dte_shard_hdr *b)
{
	if (a->n != b->n)
		return "a different number of discharges N";
	if (a->k != b->k)
		return "a different shard count K";
	if (a->seed != b->seed)
		return "a different seed";
	if (memcmp(&a->temp_lo, &b->temp_lo, sizeof a->temp_lo) != 0 ||
	    memcmp(&a->temp_hi, &b->temp_hi, sizeof a->temp_hi) != 0)
		return "different temps=LO:HI";
	if (a->h_model != b->h_model)
		return "a different trained model (dte train / dte load)";
	if (a->h_source != b->h_source)
		return "a different speed source (Markov model or cycle mix)";
	if (a->h_params != b->h_params)
		return "different vehicle or dte parameters";
	return NULL;
}

/* The value of setting name in "NAME VALUE\n" lines (length in *n), or NULL. */
static const char *
setting_find(const char *set, const char *name, size_t nl, size_t *n)
{
	const char *p;

	for (p = set; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n");

		if (k == nl && strncmp(p, name, nl) == 0 && p[k] == ' ') {
			*n = strcspn(p + k + 1, "\n");
			return p + k + 1;
		}
	}
	return NULL;
}

/* Appends "NAME (A vs B)" to b (the first 8); counts it in *nd. */
static void
diff_one(struct ev_strbuf *b, int *nd, const char *name, size_t nl, const char *va,
    size_t na, const char *vb, size_t nb)
{
	if (*nd < 8)
		sb_printf(b, "%s%.*s (%.*s vs %.*s)", *nd ? ", " : "", (int)nl, name,
		    va ? (int)na : 6, va ? va : "absent", vb ? (int)nb : 6, vb ? vb : "absent");
	(*nd)++;
}

int
dte_settings_diff(const char *a, const char *b0, struct ev_strbuf *b)
{
	const char *p;
	int nd = 0;

	for (p = a; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n"), nv = strcspn(p + k + 1, "\n"), no = 0;
		const char *o = setting_find(b0, p, k, &no);

		if (o == NULL || no != nv || strncmp(o, p + k + 1, nv) != 0)
			diff_one(b, &nd, p, k, p + k + 1, nv, o, no);
	}
	for (p = b0; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
		size_t k = strcspn(p, " \n"), nv = strcspn(p + k + 1, "\n"), no;

		if (setting_find(a, p, k, &no) == NULL)
			diff_one(b, &nd, p, k, NULL, 0, p + k + 1, nv);
	}
	if (nd > 8)
		sb_printf(b, " and %d more", nd - 8);
	return nd;
}

void
dte_shard_hdr_free(struct dte_shard_hdr *h)
{
	free(h->model_vehicle);
	free(h->model_settings);
	h->model_vehicle = h->model_settings = NULL;
}

int
dte_merge(char *const *paths, int npaths, size_t series_cap, struct dte_shard_hdr *hdr,
    struct ev_run *run, struct ev_err *err)
{
	struct shard_in s;
	struct dte_shard_hdr *h;
	struct dte_acc *acc = NULL;
	int *ord, i, rc = -1;
	uint64_t j;

	char *set0 = NULL, *mveh = NULL, *mset = NULL;
	int mrec = 0;

	if (npaths < 1)
		return ev_err_set(err, "expected shard files");
	h = xcalloc((size_t)npaths, sizeof *h);
	ord = xcalloc((size_t)npaths, sizeof *ord);
	/* Pass 1: every header, checked against the first; then by shard index. */
	for (i = 0; i < npaths; i++) {
		const char *what;
		struct ev_strbuf d = { 0 };

		rc = shard_open(&s, paths[i], err);
		if (rc == 0 && i == 0) {
			set0 = xstrdup(s.settings.s ? s.settings.s : "");
			if (s.mvehicle != NULL) {
				mveh = xstrdup(s.mvehicle);
				mset = xstrdup(s.msettings.s);
				mrec = 1;
			}
		}
		/* The model's vehicle record: said only when every shard carries the same. */
		if (rc == 0 && i > 0 && mrec != -1 && (mrec == 1) != (s.mvehicle != NULL))
			mrec = -1;
		else if (rc == 0 && i > 0 && mrec == 1 && (strcmp(mveh, s.mvehicle) != 0 ||
		    strcmp(mset, s.msettings.s) != 0))
			mrec = -1;
		if (rc == 0 && i > 0 &&
		    dte_settings_diff(s.settings.s ? s.settings.s : "", set0, &d) > 0) {
			ev_err_set(err, "%s does not belong with %s: it was made with different "
			    "settings: %s", paths[i], paths[0], d.s);
			rc = -1;
		}
		sb_free(&d);
		shard_close(&s);
		if (rc != 0)
			goto out;
		rc = -1;
		h[i] = s.h;
		h[i].settings = NULL;
		ord[i] = i;
		if (i > 0 && (what = hdr_mismatch(&h[i], &h[0])) != NULL) {
			ev_err_set(err, "%s does not belong with %s: it was made with %s "
			    "(shard %llu/%llu of N=%llu, seed %llu vs shard %llu/%llu of N=%llu, "
			    "seed %llu)", paths[i], paths[0], what, (unsigned long long)h[i].i,
			    (unsigned long long)h[i].k, (unsigned long long)h[i].n,
			    (unsigned long long)h[i].seed, (unsigned long long)h[0].i,
			    (unsigned long long)h[0].k, (unsigned long long)h[0].n,
			    (unsigned long long)h[0].seed);
			goto out;
		}
	}
	sort_by_shard(h, ord, npaths);
	for (i = 1; i < npaths; i++)
		if (h[ord[i]].i == h[ord[i - 1]].i) {
			ev_err_set(err, "shard %llu/%llu given twice: %s and %s",
			    (unsigned long long)h[ord[i]].i, (unsigned long long)h[0].k,
			    paths[ord[i - 1]], paths[ord[i]]);
			goto out;
		}
	if ((uint64_t)npaths != h[0].k) {
		struct ev_strbuf b = { 0 };
		uint64_t want = 0, nmiss = h[0].k - (uint64_t)npaths, listed = 0;

		/* The gaps in the sorted indices, the first ten named. */
		for (i = 0; i <= npaths && listed < 10; i++) {
			uint64_t upto = i < npaths ? h[ord[i]].i : h[0].k;

			for (; want < upto && listed < 10; want++, listed++)
				sb_printf(&b, "%s%llu", listed ? ", " : "", (unsigned long long)want);
			want = upto + 1;
		}
		ev_err_set(err, "missing %llu of %llu shards: %s%s (expected one file for each "
		    "shard=I/%llu, I = 0..%llu)", (unsigned long long)nmiss,
		    (unsigned long long)h[0].k, b.s, nmiss > listed ? ", ..." : "",
		    (unsigned long long)h[0].k, (unsigned long long)h[0].k - 1);
		sb_free(&b);
		goto out;
	}
	/* Pass 2: the records in index order, into the same sums as one study. */
	acc = dte_acc_new(series_cap);
	for (i = 0; i < npaths; i++) {
		struct dte_rec r;

		if (shard_open(&s, paths[ord[i]], err) != 0) {
			shard_close(&s);
			goto out;
		}
		for (j = 0; j < s.count; j++) {
			if (shard_rec(&s, s.first + j, &r, err) != 0) {
				shard_close(&s);
				goto out;
			}
			dte_acc_add(acc, &r, run);
		}
		if (shard_finish(&s, err) != 0) {
			shard_close(&s);
			goto out;
		}
		shard_close(&s);
	}
	dte_acc_results(acc, run);
	*hdr = h[0];
	hdr->model_record = mrec;
	if (mrec == 1) {
		/* The name as written (escaped), as dte load keeps a model file's. */
		hdr->model_vehicle = mveh;
		hdr->model_settings = mset;
		mveh = mset = NULL;
	}
	rc = 0;
out:
	dte_acc_free(acc);
	free(mveh);
	free(mset);
	free(set0);
	free(h);
	free(ord);
	return rc;
}
