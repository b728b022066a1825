/*
 * The log reader: finds the format (given, or detected from the header), maps its
 * columns, and reads every row into SI arrays. Only the columns the format names
 * are parsed, so a logger's other columns ("none", dates, text) cost nothing.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "columns.h"
#include "csv.h"
#include "evlog-internal.h"
#include "fileio.h"
#include "xalloc.h"

#define LOG_MAX_BYTES (256u << 20)

/* The columns of one format in one header: col[slot][term], -1 if absent. */
struct lf_map {
	int col[LF_NSLOT][LF_MAXTERMS];
	int nfound[LF_NSLOT];		/* terms found */
	const struct ev_unit *u[LF_NSLOT];
	int maxcol;
};

/* A line: its text (NUL-terminated in the copy) and number. */
struct lf_lines {
	char *buf;
	char **line;
	size_t *lineno;
	size_t n;
};

static void
split_lines(const char *text, size_t len, struct lf_lines *L)
{
	size_t cap = 0, no = 0;
	char *p, *end;

	L->buf = xmalloc(len + 1);
	memcpy(L->buf, text, len);
	L->buf[len] = '\0';
	L->line = NULL;
	L->lineno = NULL;
	L->n = 0;
	p = L->buf;
	if (len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0)
		p += 3;
	end = L->buf + len;
	while (p < end) {
		char *nl = memchr(p, '\n', (size_t)(end - p)), *e;

		if (nl == NULL)
			nl = end;
		*nl = '\0';
		e = nl;
		if (e > p && e[-1] == '\r')
			*--e = '\0';
		no++;
		if (*p != '\0' && *p != '#') {
			size_t c2 = cap;

			L->line = xgrow(L->line, &cap, L->n + 1, sizeof *L->line);
			L->lineno = xgrow(L->lineno, &c2, L->n + 1, sizeof *L->lineno);
			L->line[L->n] = p;
			L->lineno[L->n++] = no;
		}
		p = nl + 1;
	}
}

/*
 * Splits line in place at delim (RFC 4180 quotes: "a;b" and "" inside quotes);
 * returns the number of fields, at most max (the rest are not split).
 */
static int
split_fields(char *line, char delim, char **f, int max)
{
	int n = 0;
	char *p = line;

	while (n < max) {
		char *w = p, *start = p;

		while (*p == ' ')
			p++;
		if (*p == '"') {
			w = start = p;
			for (p++;; p++) {
				if (*p == '"' && p[1] == '"')
					*w++ = *p++;
				else if (*p == '"' || *p == '\0') {
					if (*p == '"')
						p++;
					break;
				} else
					*w++ = *p;
			}
			while (*p != delim && *p != '\0')
				p++;
		} else {
			p = start;
			while (*p != delim && *p != '\0')
				p++;
			w = p;
		}
		f[n++] = start;
		if (*p == '\0') {
			*w = '\0';
			break;
		}
		*w = '\0';
		p++;
	}
	return n;
}

/* ISO-8859-1 bytes as UTF-8 (the TUM headers' degree sign is byte 0xB0). */
static char *
latin1_to_utf8(const char *s)
{
	char *out = xmalloc(2 * strlen(s) + 1), *w = out;

	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c < 0x80)
			*w++ = (char)c;
		else {
			*w++ = (char)(0xc0 | (c >> 6));
			*w++ = (char)(0x80 | (c & 0x3f));
		}
	}
	*w = '\0';
	return out;
}

/* The header of line split for format f: ncols cells, UTF-8, trimmed. */
static char **
header_cells(const struct ev_logfmt *f, const char *line, int *ncols)
{
	char *copy = xstrdup(line), **raw = xmalloc(CSV_MAX_COLS * sizeof *raw), **cells;
	int i, n = split_fields(copy, f->delim, raw, CSV_MAX_COLS);

	cells = xmalloc((size_t)n * sizeof *cells);
	for (i = 0; i < n; i++)
		cells[i] = f->latin1 ? latin1_to_utf8(lf_trim(raw[i])) : xstrdup(lf_trim(raw[i]));
	free(copy);
	free(raw);
	*ncols = n;
	return cells;
}

static void
cells_free(char **cells, int n)
{
	int i;

	for (i = 0; i < n; i++)
		free(cells[i]);
	free(cells);
}

/* The column named by one of "A|B" (alternatives), or -1. */
static int
find_alt(char **cells, int n, char *const *alt, int nalt)
{
	int i, k;

	for (k = 0; k < nalt; k++)
		for (i = 0; i < n; i++)
			if (strcasecmp(cells[i], alt[k]) == 0)
				return i;
	return -1;
}

static int
find_spec(char **cells, int n, const char *spec)
{
	char *copy = xstrdup(spec), *alt[LF_MAXALT], *tok, *save = NULL;
	int na = 0, c;

	for (tok = strtok_r(copy, "|", &save); tok != NULL && na < LF_MAXALT;
	    tok = strtok_r(NULL, "|", &save))
		alt[na++] = lf_trim(tok);
	c = find_alt(cells, n, alt, na);
	free(copy);
	return c;
}

/* How well format f fits the header: -1 no, else the number of channels found. */
static int
fmt_score(const struct ev_logfmt *f, const char *header)
{
	int n, i, j, score = 0;
	char **cells = header_cells(f, header, &n);

	for (i = 0; i < f->ndetect; i++)
		if (find_spec(cells, n, f->detect[i]) < 0) {
			cells_free(cells, n);
			return -1;
		}
	for (i = 0; i < LF_NSLOT; i++)
		for (j = 0; j < f->slot[i].nterms; j++)
			if (find_alt(cells, n, f->slot[i].alt[j], f->slot[i].nalt[j]) >= 0) {
				score++;
				break;
			}
	cells_free(cells, n);
	if (f->slot[LF_TIME].nterms > 0 && score < 2)
		return -1;
	return score;
}

static int
pick_format(const struct ev_logfmts *fs, const char *fmt, const char *header,
    const char *name, const struct ev_logfmt **out, struct ev_err *err)
{
	char list[512];
	int i, best = -1, bestscore = -1;

	ev_logfmts_list(fs, list, sizeof list);
	if (fmt != NULL) {
		for (i = 0; i < fs->n; i++)
			if (strcmp(fs->f[i]->name, fmt) == 0) {
				*out = fs->f[i];
				return 0;
			}
		return ev_err_set(err, "format=%s: no such log format (formats: %s)", fmt, list);
	}
	for (i = 0; i < fs->n; i++) {
		int sc = fmt_score(fs->f[i], header);

		if (sc > bestscore) {
			best = i;
			bestscore = sc;
		}
	}
	if (best < 0 || bestscore < 0)
		return ev_err_set(err, "%s: the header matches no log format (formats: %s; give "
		    "format=NAME, or add a format file, see help logs)", name, list);
	*out = fs->f[best];
	return 0;
}

/*
 * The unit in a header's trailing brackets, "Heating Power CAN [kW]", for columns
 * outside the vocabulary (whose names the format gives, so only the unit is read).
 */
static const struct ev_unit *
bracket_unit(const char *cell, enum ev_quantity q)
{
	size_t l = strlen(cell);
	const char *open;
	char unit[32];

	if (l < 3 || (cell[l - 1] != ']' && cell[l - 1] != ')'))
		return NULL;
	open = strrchr(cell, cell[l - 1] == ']' ? '[' : '(');
	if (open == NULL || (size_t)(cell + l - 1 - open - 1) >= sizeof unit)
		return NULL;
	memcpy(unit, open + 1, (size_t)(cell + l - 1 - open - 1));
	unit[cell + l - 1 - open - 1] = '\0';
	return units_find_for(unit, q);
}

/* The unit of a slot: the format's, else the header's (columns.h), else refuse. */
static int
slot_unit(const struct ev_logfmt *f, int slot, const char *cell, const struct ev_unit **u,
    struct ev_err *err)
{
	struct col_header h;

	if ((*u = f->slot[slot].u) != NULL)
		return 0;
	if (slot == LF_TIME && f->timekind != LT_SECONDS)
		return 0;
	columns_classify(cell, &h);
	if (h.u != NULL && h.u->q == lf_slot_quantity(slot)) {
		*u = h.u;
		return 0;
	}
	if ((*u = bracket_unit(cell, lf_slot_quantity(slot))) != NULL)
		return 0;
	if (slot == LF_TIME) {
		*u = units_find_for("s", Q_TIME);
		return 0;
	}
	return ev_err_set(err, "format %s: column \"%s\" (%s) names no unit of %s; add %s.unit= "
	    "to %s", f->name, cell, lf_slot_key(slot), units_quantity_name(lf_slot_quantity(slot)),
	    lf_slot_key(slot), f->file);
}

/*
 * A channel the format names whose column (or, for a sum, one of whose columns) the
 * header lacks: said in *absent; a sum missing a term is left out rather than read
 * as the part present (aux = heater alone when the A/C column is missing).
 */
static void
note_absent(const struct lf_slot *sl, const struct lf_map *m, int i, const char *fmt,
    struct ev_strbuf *absent)
{
	int j;

	if (m->nfound[i] == 0) {
		char *e = ev_escape_ctrl(sl->alt[0][0], 0);

		sb_printf(absent, "%s: format %s names column \"%s\", not in the header: no %s "
		    "channel\n", lf_slot_key(i), fmt, e, lf_slot_key(i));
		free(e);
		return;
	}
	for (j = 0; j < sl->nterms; j++)
		if (m->col[i][j] < 0) {
			char *e = ev_escape_ctrl(sl->alt[j][0], 0);

			sb_printf(absent, "%s: the header has no \"%s\" of format %s's sum of %d "
			    "columns: no %s channel (the rest of the sum alone would understate it)\n",
			    lf_slot_key(i), e, fmt, sl->nterms, lf_slot_key(i));
			free(e);
			return;
		}
}

static int
map_columns(const struct ev_logfmt *f, const char *header, const char *name,
    struct lf_map *m, struct ev_strbuf *absent, struct ev_err *err)
{
	int n, i, j, rc = 0;
	char **cells = header_cells(f, header, &n);

	memset(m, 0, sizeof *m);
	for (i = 0; i < LF_NSLOT && rc == 0; i++) {
		const struct lf_slot *sl = &f->slot[i];
		int first = -1;

		for (j = 0; j < LF_MAXTERMS; j++)
			m->col[i][j] = -1;
		for (j = 0; j < sl->nterms; j++) {
			int c = find_alt(cells, n, sl->alt[j], sl->nalt[j]);

			m->col[i][j] = c;
			if (c >= 0) {
				m->nfound[i]++;
				if (first < 0)
					first = c;
				if (c > m->maxcol)
					m->maxcol = c;
			}
		}
		if (i != LF_TIME && i != LF_SPEED && sl->nterms > 0 && m->nfound[i] < sl->nterms) {
			note_absent(sl, m, i, f->name, absent);
			m->nfound[i] = 0;
			first = -1;
		}
		if (first < 0 && (i == LF_TIME || i == LF_SPEED)) {
			char *e = ev_escape_ctrl(sl->nterms ? sl->alt[0][0] : "?", 0);

			rc = ev_err_set(err, "%s: no %s column (format %s expects \"%s\")", name,
			    lf_slot_key(i), f->name, e);
			free(e);
		} else if (first >= 0)
			rc = slot_unit(f, i, cells[first], &m->u[i], err);
	}
	cells_free(cells, n);
	return rc;
}

/* "06/29/2025 21:09:36" (LeafSpy): seconds since 1970, through the ISO reader. */
static int
us_datetime(const char *s, double *t)
{
	unsigned mo, d, y;
	int off = 0;
	char iso[64];

	if (sscanf(s, "%2u/%2u/%4u %n", &mo, &d, &y, &off) != 3 || off == 0)
		return -1;
	if (snprintf(iso, sizeof iso, "%04u-%02u-%02u %s", y, mo, d, s + off) >= (int)sizeof iso)
		return -1;
	return ev_csv_timestamp(iso, t);
}

/* A cell: 0 with *v, 1 if empty (*v NaN), -1 if not a number (or a time). */
static int
cell_value(const char *cell, int slot, enum lf_timekind kind, double *v)
{
	char *end;

	while (isspace((unsigned char)*cell))
		cell++;
	if (*cell == '\0') {
		*v = NAN;
		return 1;
	}
	if (slot == LF_TIME && kind == LT_ISO8601)
		return ev_csv_timestamp(cell, v) == 0 ? 0 : -1;
	if (slot == LF_TIME && kind == LT_USDATE)
		return us_datetime(cell, v) == 0 ? 0 : -1;
	*v = strtod(cell, &end);
	while (isspace((unsigned char)*end))
		end++;
	/* strtod reads hexadecimal too: 0x10 is not a logger's 16, nor its 0. */
	return *end == '\0' && end != cell && isfinite(*v) && strpbrk(cell, "xX") == NULL ?
	    0 : -1;
}

static void
log_alloc(struct ev_log *log, size_t n)
{
	double **arr[] = { &log->t_s, &log->speed_mps, &log->elev_m, &log->batt_V,
	    &log->batt_A, &log->batt_W, &log->soc, &log->aux_W, &log->ambient_C };
	size_t i, k;

	for (k = 0; k < sizeof arr / sizeof arr[0]; k++) {
		*arr[k] = xmalloc((n ? n : 1) * sizeof(double));
		for (i = 0; i < n; i++)
			(*arr[k])[i] = NAN;
	}
	log->lineno = xcalloc(n ? n : 1, sizeof *log->lineno);
	log->nempty = xcalloc(LOG__NCHAN, sizeof *log->nempty);
}

static double *
slot_array(struct ev_log *log, int slot)
{
	double *arr[LF_NSLOT] = { log->t_s, log->speed_mps, log->elev_m, log->batt_V,
	    log->batt_A, log->batt_W, log->soc, log->aux_W, log->ambient_C };

	return arr[slot];
}

static int
bad_cell(const char *name, size_t lineno, int col, const char *header, const char *cell,
    const char *why, struct ev_err *err)
{
	char *h = ev_escape_ctrl(header, 0), *c = ev_escape_ctrl(cell, 0);

	ev_err_set(err, "%s:%zu: column %d (\"%s\"): \"%s\" %s", name, lineno, col + 1, h, c, why);
	free(h);
	free(c);
	return -1;
}

/* One data row into sample i. */
static int
read_row(const struct ev_logfmt *f, const struct lf_map *m, char *line, size_t lineno,
    char **hdr, int nh, char **fields, const char *name, struct ev_log *log, size_t i,
    struct ev_err *err)
{
	int nf = split_fields(line, f->delim, fields, CSV_MAX_COLS), s, j;

	/*
	 * More cells than the header (but empty ones a logger leaves at the end): a
	 * cell holding the delimiter, "1,5" in a comma file, has shifted every column
	 * after it, so the row's values would land in the wrong channels.
	 */
	for (j = nh; j < nf; j++)
		if (fields[j][strspn(fields[j], " \t")] != '\0') {
			char dl[8] = "tab";

			if (f->delim != '\t')
				snprintf(dl, sizeof dl, "'%c'", f->delim);
			return ev_err_set(err, "%s:%zu: %d fields, but the header has %d: a cell "
			    "holding the delimiter %s (a decimal comma?) shifts the columns after "
			    "it", name, lineno, nf, nh, dl);
		}
	if (nf <= m->maxcol)
		return ev_err_set(err, "%s:%zu: %d fields, but column %d (\"%s\") is needed", name,
		    lineno, nf, m->maxcol + 1, hdr[m->maxcol]);
	for (s = 0; s < LF_NSLOT; s++) {
		const struct lf_slot *sl = &f->slot[s];
		double sum = 0;
		int empty = 0;

		if (m->nfound[s] == 0)
			continue;
		for (j = 0; j < sl->nterms; j++) {
			int c = m->col[s][j], rc;
			double v;

			if (c < 0)
				continue;
			rc = cell_value(fields[c], s, f->timekind, &v);
			if (rc < 0)
				return bad_cell(name, lineno, c, hdr[c], fields[c], s == LF_TIME &&
				    f->timekind == LT_USDATE ? "is not a date MM/DD/YYYY HH:MM:SS" :
				    s == LF_TIME && f->timekind == LT_ISO8601 ?
				    "is not an ISO 8601 time" : "is not a number", err);
			if (rc == 1 && s == LF_SPEED && sl->empty_zero) {
				if (log->speed_was_empty == NULL)
					log->speed_was_empty = xcalloc(log->n ? log->n : 1, 1);
				log->speed_was_empty[i] = 1;
				rc = 0;
				v = 0;
			}
			if (rc == 1 && s <= LF_SPEED)
				return bad_cell(name, lineno, c, hdr[c], "", "is empty (time and speed "
				    "are needed on every row)", err);
			empty |= rc == 1;
			sum += v;
		}
		if (empty) {
			log->nempty[s - 2]++;	/* time and speed are never empty */
			continue;
		}
		if (m->u[s] != NULL)
			sum = units_to_si(m->u[s], sum * sl->scale);
		else
			sum *= sl->scale;
		slot_array(log, s)[i] = sum * sl->sign;
	}
	log->lineno[i] = lineno;
	return 0;
}

static int
check_time_speed(const char *name, struct ev_log *log, struct ev_err *err)
{
	size_t i;

	if (log->n < 2)
		return ev_err_set(err, "%s: a log needs at least 2 data rows", name);
	for (i = 0; i < log->n; i++) {
		if (i > 0 && !(log->t_s[i] > log->t_s[i - 1]))
			return ev_err_set(err, "%s:%zu: time %.10g s does not increase (previous row "
			    "%.10g s)", name, log->lineno[i], log->t_s[i] - log->t_s[0],
			    log->t_s[i - 1] - log->t_s[0]);
		if (log->speed_mps[i] < 0 || log->speed_mps[i] > 150)
			return ev_err_set(err, "%s:%zu: speed %.4g km/h is outside 0 to 540 km/h",
			    name, log->lineno[i], log->speed_mps[i] * 3.6);
	}
	for (i = log->n; i-- > 0;)
		log->t_s[i] -= log->t_s[0];
	return 0;
}

/* The stem of a path: "dir/TripB13.csv" -> "TripB13". */
static void
stem(const char *path, char *out, size_t n)
{
	const char *b = strrchr(path, '/'), *dot;
	size_t l;

	b = b ? b + 1 : path;
	dot = strrchr(b, '.');
	l = dot && dot > b ? (size_t)(dot - b) : strlen(b);
	if (l >= n)
		l = n - 1;
	memcpy(out, b, l);
	out[l] = '\0';
	/* A name is shown on terminals: no control bytes in it. */
	for (; *out; out++)
		if ((unsigned char)*out < 0x20 || *out == 0x7f)
			*out = '_';
}

static void
derive_power(struct ev_log *log, const struct lf_map *m)
{
	size_t i;
	int c;

	for (c = 0; c < LOG__NCHAN; c++)
		if (m->nfound[LF_CHAN(c)] > 0)
			log->has |= LOG_HAS(c);
	if (!(log->has & LOG_HAS(LOG_POWER)) && (log->has & LOG_HAS(LOG_VOLT)) &&
	    (log->has & LOG_HAS(LOG_CURR))) {
		for (i = 0; i < log->n; i++)
			log->batt_W[i] = log->batt_V[i] * log->batt_A[i];
		log->has |= LOG_HAS(LOG_POWER);
		log->power_from_vi = 1;
	}
}

int
ev_log_read(const char *text, size_t len, const char *name, const struct ev_logfmts *fs,
    const char *fmt, struct ev_log *log, struct ev_err *err)
{
	const struct ev_logfmt *f = NULL;
	struct lf_lines L;
	struct lf_map m;
	struct ev_strbuf absent = { 0 };
	char **hdr = NULL, **fields = NULL;
	int nh = 0, rc = 0;
	size_t i;

	memset(log, 0, sizeof *log);
	if (memchr(text, '\0', len) != NULL)
		return ev_err_set(err, "%s: binary data (NUL byte), not a CSV file", name);
	split_lines(text, len, &L);
	if (L.n == 0)
		rc = ev_err_set(err, "%s: empty file (expected a header and data rows)", name);
	if (rc == 0)
		rc = pick_format(fs, fmt, L.line[0], name, &f, err);
	if (rc == 0)
		rc = map_columns(f, L.line[0], name, &m, &absent, err);
	if (rc == 0) {
		hdr = header_cells(f, L.line[0], &nh);
		fields = xmalloc(CSV_MAX_COLS * sizeof *fields);
		log->n = L.n - 1;
		log_alloc(log, log->n);
		for (i = 1; i < L.n && rc == 0; i++)
			rc = read_row(f, &m, L.line[i], L.lineno[i], hdr, nh, fields, name, log, i - 1,
			    err);
	}
	if (rc == 0)
		rc = check_time_speed(name, log, err);
	if (rc == 0) {
		derive_power(log, &m);
		snprintf(log->format, sizeof log->format, "%s", f->name);
		snprintf(log->vehicle, sizeof log->vehicle, "%s", f->vehicle ? f->vehicle : "");
		stem(name, log->name, sizeof log->name);
		log->path = xstrdup(name);
		log->absent = absent.s;
		absent.s = NULL;
	}
	sb_free(&absent);
	if (hdr)
		cells_free(hdr, nh);
	free(fields);
	free(L.buf);
	free(L.line);
	free(L.lineno);
	if (rc != 0)
		ev_log_free(log);
	return rc;
}

const char *
ev_log_detect(const struct ev_logfmts *fs, const char *text, size_t len)
{
	const struct ev_logfmt *f = NULL;
	struct lf_lines L;
	struct ev_err err;
	const char *name = NULL;

	split_lines(text, len, &L);
	if (L.n > 0 && pick_format(fs, NULL, L.line[0], "", &f, &err) == 0)
		name = f->name;
	free(L.buf);
	free(L.line);
	free(L.lineno);
	return name;
}

int
ev_log_load(const char *path, const struct ev_logfmts *fs, const char *fmt,
    struct ev_log *log, struct ev_err *err)
{
	size_t len;
	char *text;
	int rc;

	memset(log, 0, sizeof *log);
	if (ev_check_regular(path, err) != 0)
		return -1;
	if ((text = ev_read_file(path, &len, LOG_MAX_BYTES, err)) == NULL)
		return -1;
	rc = ev_log_read(text, len, path, fs, fmt, log, err);
	free(text);
	return rc;
}

void
ev_log_free(struct ev_log *log)
{
	free(log->t_s);
	free(log->speed_mps);
	free(log->elev_m);
	free(log->batt_V);
	free(log->batt_A);
	free(log->batt_W);
	free(log->soc);
	free(log->aux_W);
	free(log->ambient_C);
	free(log->lineno);
	free(log->nempty);
	free(log->speed_was_empty);
	free(log->path);
	free(log->absent);
	memset(log, 0, sizeof *log);
}
