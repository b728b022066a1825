/* Numeric CSV reader. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "fileio.h"
#include "units.h"
#include "xalloc.h"

static char *
trim(char *s)
{
	char *e;

	while (*s == ' ' || *s == '\t' || *s == '"')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '"'))
		*--e = '\0';
	return s;
}

void
ev_csv_free(struct ev_csv *c)
{
	int i;

	for (i = 0; i < c->ncols; i++)
		free(c->header[i]);
	free(c->data);
	free(c->lineno);
	memset(c, 0, sizeof *c);
}

int
ev_csv_parse(const char *text, size_t len, const char *name, struct ev_csv *c,
    struct ev_err *err)
{
	size_t pos = 0, lineno = 0, cap = 0, lcap = 0;
	char *line = NULL;
	int have_header = 0;

	memset(c, 0, sizeof *c);
	if (memchr(text, '\0', len) != NULL)
		return ev_err_set(err, "%s: binary data (NUL byte), not a CSV file", name);
	while (pos < len) {
		size_t e = pos, n;
		char *p, *s;
		int col = 0;

		while (e < len && text[e] != '\n')
			e++;
		n = e - pos;
		lineno++;
		line = xrealloc(line, n + 1);
		memcpy(line, text + pos, n);
		line[n] = '\0';
		pos = e + 1;
		s = trim(line);
		if (*s == '\0' || *s == '#')
			continue;
		if (!have_header) {
			for (p = s;; col++) {
				char *comma = strchr(p, ',');

				if (comma)
					*comma = '\0';
				if (col == CSV_MAX_COLS) {
					c->ncols = col;
					free(line);
					ev_csv_free(c);
					return ev_err_set(err, "%s:%zu: more than %d columns", name,
					    lineno, CSV_MAX_COLS);
				}
				c->header[col] = xstrdup(trim(p));
				if (c->header[col][0] == '\0') {
					free(line);
					c->ncols = col + 1;
					ev_csv_free(c);
					return ev_err_set(err, "%s:%zu: column %d has an empty name",
					    name, lineno, col + 1);
				}
				if (!comma)
					break;
				p = comma + 1;
			}
			c->ncols = col + 1;
			have_header = 1;
			/* A header of numbers means the file has no header. */
			if (units_parse_number(c->header[0], &(double){0}, NULL) == 0) {
				free(line);
				ev_csv_free(c);
				return ev_err_set(err, "%s:%zu: expected a header row of column names (e.g. time_s,speed_mps)",
				    name, lineno);
			}
			continue;
		}
		c->data = xgrow(c->data, &cap, (c->nrows + 1) * (size_t)c->ncols,
		    sizeof *c->data);
		c->lineno = xgrow(c->lineno, &lcap, c->nrows + 1, sizeof *c->lineno);
		for (p = s, col = 0;; col++) {
			char *comma = strchr(p, ',');
			char *cell;
			double v;

			if (comma)
				*comma = '\0';
			cell = trim(p);
			if (col >= c->ncols) {
				free(line);
				ev_csv_free(c);
				return ev_err_set(err, "%s:%zu: too many fields (header has %d columns)",
				    name, lineno, col);
			}
			if (strpbrk(cell, ":/") != NULL ||
			    units_parse_number(cell, &v, NULL) != 0) {
				int isnan_text = strstr(cell, "nan") || strstr(cell, "NaN") ||
				    strstr(cell, "inf") || strstr(cell, "Inf");
				char shown[40];

				snprintf(shown, sizeof shown, "%.32s", cell);
				ev_err_set(err, "%s:%zu: column %d (%s): %s \"%s\"", name, lineno,
				    col + 1, c->header[col],
				    *cell == '\0' ? "empty field" :
				    isnan_text ? "not a finite number" : "not a number", shown);
				free(line);
				ev_csv_free(c);
				return -1;
			}
			c->data[c->nrows * (size_t)c->ncols + (size_t)col] = v;
			if (!comma)
				break;
			p = comma + 1;
		}
		if (col + 1 != c->ncols) {
			ev_err_set(err, "%s:%zu: expected %d fields, found %d", name, lineno,
			    c->ncols, col + 1);
			free(line);
			ev_csv_free(c);
			return -1;
		}
		c->lineno[c->nrows] = lineno;
		c->nrows++;
	}
	free(line);
	if (!have_header)
		return ev_err_set(err, "%s: empty file (expected a header row and data)", name);
	if (c->nrows == 0) {
		ev_csv_free(c);
		return ev_err_set(err, "%s: no data rows after the header", name);
	}
	return 0;
}

int
ev_csv_load(const char *path, struct ev_csv *c, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, CSV_MAX_BYTES, err);
	int rc;

	if (text == NULL)
		return -1;
	rc = ev_csv_parse(text, len, path, c, err);
	free(text);
	return rc;
}

int
ev_csv_col(const struct ev_csv *c, const char *const *names)
{
	int i, k;

	for (k = 0; names[k]; k++)
		for (i = 0; i < c->ncols; i++)
			if (strcasecmp(c->header[i], names[k]) == 0)
				return i;
	return -1;
}
