/* The scalar results of runs as text, CSV or JSON (results, export results). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "results-fmt.h"
#include "units.h"

int
rfmt_parse(const char *word, enum rfmt *f)
{
	if (strcmp(word, "text") == 0)
		*f = RFMT_TEXT;
	else if (strcmp(word, "csv") == 0)
		*f = RFMT_CSV;
	else if (strcmp(word, "json") == 0)
		*f = RFMT_JSON;
	else
		return -1;
	return 0;
}

enum rfmt
rfmt_for_file(const char *path)
{
	size_t n = strlen(path);

	return n >= 5 && strcmp(path + n - 5, ".json") == 0 ? RFMT_JSON : RFMT_CSV;
}

void
rfmt_json_str(struct ev_strbuf *b, const char *s)
{
	sb_append(b, "\"", 1);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '"' || c == '\\')
			sb_printf(b, "\\%c", c);
		else if (c < 0x20)
			sb_printf(b, "\\u%04x", c);
		else
			sb_append(b, s, 1);
	}
	sb_append(b, "\"", 1);
}

void
rfmt_exact_num(struct ev_strbuf *b, double v)
{
	sb_printf(b, "%.17g", v == 0 ? 0.0 : v);
}

void
rfmt_csv_head(struct ev_strbuf *b, const char *name, const char *unit)
{
	if (unit != NULL && unit[0])
		sb_printf(b, "%s (%s)", name, unit);
	else
		sb_printf(b, "%s", name);
}

/*
 * The result names of all runs, in order of first appearance (the first run's
 * order, then what later runs add). Caller frees the array, not the names.
 */
static const struct ev_scalar **
union_names(struct ev_run *const *runs, size_t n, size_t *count)
{
	const struct ev_scalar **u = NULL;
	size_t i, j, k, nu = 0, cap = 0;

	for (i = 0; i < n; i++)
		for (j = 0; j < runs[i]->nsc; j++) {
			for (k = 0; k < nu; k++)
				if (strcmp(u[k]->name, runs[i]->sc[j].name) == 0)
					break;
			if (k < nu)
				continue;
			u = xgrow(u, &cap, nu + 1, sizeof *u);
			u[nu++] = &runs[i]->sc[j];
		}
	*count = nu;
	return u;
}

static void
json_run(struct ev_strbuf *b, const struct ev_run *r, const char *indent)
{
	size_t i;

	sb_printf(b, "%s{\"run\": ", indent);
	rfmt_json_str(b, r->name);
	sb_printf(b, ", \"kind\": ");
	rfmt_json_str(b, r->kind);
	sb_printf(b, ", \"results\": {");
	for (i = 0; i < r->nsc; i++) {
		sb_printf(b, "%s\n%s  ", i ? "," : "", indent);
		rfmt_json_str(b, r->sc[i].name);
		sb_printf(b, ": {\"value\": ");
		rfmt_exact_num(b, r->sc[i].v);
		sb_printf(b, ", \"unit\": ");
		rfmt_json_str(b, r->sc[i].unit);
		sb_printf(b, "}");
	}
	sb_printf(b, "%s}}", r->nsc ? "\n" : "");
	sb_printf(b, "%s", indent[0] ? "" : "\n");
}

static void
json_runs(struct ev_strbuf *b, struct ev_run *const *runs, size_t n)
{
	size_t i;

	if (n == 1) {
		json_run(b, runs[0], "");
		return;
	}
	sb_printf(b, "[\n");
	for (i = 0; i < n; i++) {
		json_run(b, runs[i], "  ");
		sb_printf(b, "%s\n", i + 1 < n ? "," : "");
	}
	sb_printf(b, "]\n");
}

/* One run: name,value,unit. Several: name,unit,RUN1,RUN2... with empty cells for missing. */
static void
csv_runs(struct ev_strbuf *b, struct ev_run *const *runs, size_t n)
{
	const struct ev_scalar **u;
	size_t i, k, nu;

	if (n == 1) {
		sb_printf(b, "name,value,unit\n");
		for (i = 0; i < runs[0]->nsc; i++) {
			sb_printf(b, "%s,", runs[0]->sc[i].name);
			rfmt_exact_num(b, runs[0]->sc[i].v);
			sb_printf(b, ",%s\n", runs[0]->sc[i].unit);
		}
		return;
	}
	u = union_names(runs, n, &nu);
	sb_printf(b, "name,unit");
	for (i = 0; i < n; i++)
		sb_printf(b, ",%s", runs[i]->name);
	sb_printf(b, "\n");
	for (k = 0; k < nu; k++) {
		sb_printf(b, "%s,%s", u[k]->name, u[k]->unit);
		for (i = 0; i < n; i++) {
			const struct ev_scalar *sc = run_get(runs[i], u[k]->name);

			sb_append(b, ",", 1);
			if (sc != NULL)
				rfmt_exact_num(b, sc->v);
		}
		sb_printf(b, "\n");
	}
	free(u);
}

static size_t
max_len(size_t a, size_t b)
{
	return a > b ? a : b;
}

/*
 * Several runs side by side: a row per result, a column per run; with two runs a
 * difference column (second minus first, and in per cent of the first) where
 * both have the result and it differs. RFMT_MISSING marks a result a run lacks.
 */
static void
text_side_by_side(struct ev_strbuf *b, struct ev_run *const *runs, size_t n)
{
	const struct ev_scalar **u;
	size_t i, k, nu, wn = strlen("result"), wu = strlen("unit"), wv = 12;
	char head[64];

	u = union_names(runs, n, &nu);
	for (k = 0; k < nu; k++) {
		wn = max_len(wn, strlen(u[k]->name));
		wu = max_len(wu, strlen(u[k]->unit));
	}
	for (i = 0; i < n; i++)
		wv = max_len(wv, strlen(runs[i]->name));
	sb_printf(b, "%-*s %-*s", (int)wn, "result", (int)wu, "unit");
	for (i = 0; i < n; i++)
		sb_printf(b, " %*s", (int)wv, runs[i]->name);
	if (n == 2) {
		snprintf(head, sizeof head, "%s-%s", runs[1]->name, runs[0]->name);
		if (strlen(head) > 12)
			snprintf(head, sizeof head, "difference");
		sb_printf(b, " %12s %8s", head, "%");
	}
	sb_printf(b, "\n");
	for (k = 0; k < nu; k++) {
		const struct ev_scalar *a = NULL, *c = NULL;

		sb_printf(b, "%-*s %-*s", (int)wn, u[k]->name, (int)wu, u[k]->unit);
		for (i = 0; i < n; i++) {
			const struct ev_scalar *sc = run_get(runs[i], u[k]->name);
			char num[48];

			if (i == 0)
				a = sc;
			else if (i == 1)
				c = sc;
			if (sc == NULL)
				snprintf(num, sizeof num, "%s", RFMT_MISSING);
			else
				snprintf(num, sizeof num, "%.6g", sc->v == 0 ? 0.0 : sc->v);
			sb_printf(b, " %*s", (int)wv, num);
		}
		if (n == 2 && a != NULL && c != NULL && c->v != a->v) {
			sb_printf(b, " %+12.5g", c->v - a->v);
			if (a->v != 0)
				sb_printf(b, " %+7.1f%%", 100 * (c->v - a->v) / fabs(a->v));
		}
		/* No trailing blanks: a line ends at its last number. */
		while (b->n > 0 && b->s[b->n - 1] == ' ')
			b->s[--b->n] = '\0';
		sb_printf(b, "\n");
	}
	free(u);
}

void
rfmt_runs(struct ev_strbuf *b, struct ev_run *const *runs, size_t n, enum rfmt f)
{
	size_t i;
	char num[48];

	if (n == 0)
		return;
	if (f == RFMT_JSON) {
		json_runs(b, runs, n);
	} else if (f == RFMT_CSV) {
		csv_runs(b, runs, n);
	} else if (n == 1) {
		for (i = 0; i < runs[0]->nsc; i++) {
			const struct ev_scalar *sc = &runs[0]->sc[i];

			units_fmt(num, sizeof num, sc->v);
			sb_printf(b, "%s %s%s%s\n", sc->name, num, sc->unit[0] ? " " : "", sc->unit);
		}
	} else {
		text_side_by_side(b, runs, n);
	}
}

void
rfmt_fit(char *buf, int width, int prec, int plus, double v)
{
	char t[64];
	int d;

	snprintf(t, sizeof t, plus ? "%+*.*f" : "%*.*f", width, prec, v);
	if ((int)strlen(t) <= width) {
		memcpy(buf, t, strlen(t) + 1);
		return;
	}
	for (d = width; d >= 0; d--) {
		snprintf(t, sizeof t, plus ? "%+*.*e" : "%*.*e", width, d, v);
		if ((int)strlen(t) <= width) {
			memcpy(buf, t, strlen(t) + 1);
			return;
		}
	}
	memset(buf, '#', (size_t)width);	/* no form fits: marked, never cut */
	buf[width] = '\0';
}
