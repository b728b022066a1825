/* The results registry. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "results.h"
#include "xalloc.h"

struct ev_run *
run_new(const char *kind, const char *title)
{
	struct ev_run *r = xcalloc(1, sizeof *r);

	r->kind = xstrdup(kind);
	r->name = xstrdup(kind);
	r->title = xstrdup(title ? title : kind);
	return r;
}

void
run_free(struct ev_run *r)
{
	size_t i;

	if (r == NULL)
		return;
	for (i = 0; i < r->nsc; i++) {
		free(r->sc[i].name);
		free(r->sc[i].unit);
	}
	for (i = 0; i < r->nse; i++) {
		free(r->se[i].name);
		free(r->se[i].unit);
		free(r->se[i].v);
	}
	free(r->sc);
	free(r->se);
	free(r->name);
	free(r->kind);
	free(r->title);
	free(r->nonfinite_name);
	free(r->unlisted_name);
	free(r);
}

int
run_set(struct ev_run *r, const char *name, double v, const char *unit)
{
	size_t i;

	if (!isfinite(v)) {
		if (r->nonfinite++ == 0)
			r->nonfinite_name = xstrdup(name);
		return -1;
	}
	if (r->schema != NULL && !run_schema_declares(r->schema, name, unit) &&
	    r->unlisted++ == 0)
		r->unlisted_name = xasprintf("%s (%s)", name, unit && *unit ? unit : "no unit");
	for (i = 0; i < r->nsc; i++)
		if (strcmp(r->sc[i].name, name) == 0) {
			r->sc[i].v = v;
			free(r->sc[i].unit);
			r->sc[i].unit = xstrdup(unit ? unit : "");
			return 0;
		}
	r->sc = xgrow(r->sc, &r->capsc, r->nsc + 1, sizeof *r->sc);
	r->sc[r->nsc].name = xstrdup(name);
	r->sc[r->nsc].unit = xstrdup(unit ? unit : "");
	r->sc[r->nsc].v = v;
	r->nsc++;
	return 0;
}

void
run_use_schema(struct ev_run *r, const struct run_schema *s)
{
	r->schema = s;
}

/*
 * Whether name matches pattern, where '*' stands for any text (none included) and
 * PARAM for a parameter's name (its id in *param, else -1).
 */
static int
name_matches(const char *pat, const char *name, int *param)
{
	const char *star = strchr(pat, '*'), *ph = strstr(pat, RUN_SCHEMA_PARAM);
	const char *hole = star ? star : ph;
	size_t pre, post, n = strlen(name);
	char word[128];

	*param = -1;
	if (hole == NULL)
		return strcmp(pat, name) == 0;
	pre = (size_t)(hole - pat);
	post = strlen(hole + (star ? 1 : strlen(RUN_SCHEMA_PARAM)));
	if (n < pre + post || strncmp(pat, name, pre) != 0 ||
	    strcmp(name + n - post, pat + strlen(pat) - post) != 0)
		return 0;
	if (star)
		return 1;
	if (n - pre - post == 0 || n - pre - post >= sizeof word)
		return 0;
	memcpy(word, name + pre, n - pre - post);
	word[n - pre - post] = '\0';
	return (*param = param_find(word)) >= 0;
}

const struct run_schema_row *
run_schema_find(const struct run_schema *s, const char *name)
{
	const struct run_schema_row *row;
	int param;

	for (row = s->rows; row->name != NULL; row++)
		if (name_matches(row->name, name, &param))
			return row;
	return NULL;
}

int
run_schema_declares(const struct run_schema *s, const char *name, const char *unit)
{
	const struct run_schema_row *row;
	int param;

	for (row = s->rows; row->name != NULL; row++) {
		const char *want = row->unit;

		if (!name_matches(row->name, name, &param))
			continue;
		if (param >= 0 && strcmp(want, RUN_SCHEMA_PARAM_UNIT) == 0)
			want = param_table[param].unit;
		if (strcmp(want, unit ? unit : "") == 0)
			return 1;
	}
	return 0;
}

const struct ev_scalar *
run_get(const struct ev_run *r, const char *name)
{
	size_t i;

	for (i = 0; i < r->nsc; i++)
		if (strcmp(r->sc[i].name, name) == 0)
			return &r->sc[i];
	return NULL;
}

int
run_series_index(const struct ev_run *r, const char *name)
{
	size_t i;

	for (i = 0; i < r->nse; i++)
		if (strcmp(r->se[i].name, name) == 0)
			return (int)i;
	return -1;
}

struct ev_series *
run_series_find(const struct ev_run *r, const char *name)
{
	int i = run_series_index(r, name);

	return i < 0 ? NULL : &r->se[i];
}

struct ev_series *
run_series(struct ev_run *r, const char *name, const char *unit)
{
	struct ev_series *s = run_series_find(r, name);

	if (s != NULL)
		return s;
	r->se = xgrow(r->se, &r->capse, r->nse + 1, sizeof *r->se);
	s = &r->se[r->nse++];
	memset(s, 0, sizeof *s);
	s->name = xstrdup(name);
	s->unit = xstrdup(unit ? unit : "");
	return s;
}

void
series_reserve(struct ev_series *s, size_t n)
{
	s->v = xgrow(s->v, &s->cap, n, sizeof *s->v);
}

void
series_push(struct ev_series *s, double v)
{
	if (s->n == s->cap)
		s->v = xgrow(s->v, &s->cap, s->n + 1, sizeof *s->v);
	s->v[s->n++] = v;
}

size_t
run_series_nonfinite(const struct ev_run *r, const struct ev_series **series, size_t *index)
{
	size_t i, k, bad = 0;

	for (k = 0; k < r->nse; k++)
		for (i = 0; i < r->se[k].n; i++)
			/* NaN stands for "not produced" in a series that declares missing values. */
			if (!isfinite(r->se[k].v[i]) && !(r->se[k].missing > 0 && isnan(r->se[k].v[i])) &&
			    bad++ == 0) {
				if (series)
					*series = &r->se[k];
				if (index)
					*index = i;
			}
	return bad;
}

struct ev_run *
run_dup(const struct ev_run *r)
{
	struct ev_run *d = run_new(r->kind, r->title);
	size_t i;

	free(d->name);
	d->name = xstrdup(r->name);
	d->schema = r->schema;
	for (i = 0; i < r->nsc; i++)
		run_set(d, r->sc[i].name, r->sc[i].v, r->sc[i].unit);
	for (i = 0; i < r->nse; i++) {
		struct ev_series *s = run_series(d, r->se[i].name, r->se[i].unit);

		series_reserve(s, r->se[i].n);
		memcpy(s->v, r->se[i].v, r->se[i].n * sizeof *s->v);
		s->n = r->se[i].n;
		s->missing = r->se[i].missing;
	}
	return d;
}

void
runs_put(struct ev_runs *rs, struct ev_run *r)
{
	size_t i;

	for (i = 0; i < rs->n; i++)
		if (strcmp(rs->v[i]->name, r->name) == 0) {
			run_free(rs->v[i]);
			rs->v[i] = r;
			rs->last = r;
			return;
		}
	rs->v = xgrow(rs->v, &rs->cap, rs->n + 1, sizeof *rs->v);
	rs->v[rs->n++] = r;
	rs->last = r;
}

struct ev_run *
runs_find(const struct ev_runs *rs, const char *name)
{
	size_t i;

	for (i = 0; i < rs->n; i++)
		if (strcmp(rs->v[i]->name, name) == 0)
			return rs->v[i];
	return NULL;
}

void
runs_free(struct ev_runs *rs)
{
	size_t i;

	for (i = 0; i < rs->n; i++)
		run_free(rs->v[i]);
	free(rs->v);
	rs->v = NULL;
	rs->n = rs->cap = 0;
	rs->last = NULL;
}
