/* Course geometry: curvature from tracks or segment tables, speed caps, sectors. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "fileio.h"
#include "geom.h"
#include "xalloc.h"

#define EARTH_RADIUS 6371000.0	/* as course.c */
#define GAUSS_REACH 6.0		/* sigmas beyond which a turn adds nothing */
#define MIN_RADIUS 1.0		/* m: tighter is not a road */
#define MAX_TEXT CSV_MAX_BYTES

void
geom_free(struct course_geom *g)
{
	size_t i;

	if (g == NULL)
		return;
	for (i = 0; i < g->nsector; i++)
		free(g->sector[i].name);
	free(g->sector);
	free(g->turn);
	free(g->cap);
	free(g);
}

static double
wrap_pi(double a)
{
	while (a > M_PI)
		a -= 2 * M_PI;
	while (a < -M_PI)
		a += 2 * M_PI;
	return a;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

/* The chords of the track: headings on the tangent plane and lengths. */
struct chords {
	double *h, *len, *s0;	/* heading (rad), length (m), start distance */
	size_t n;
};

static void
make_chords(const double *s, const double *lat, const double *lon, size_t n,
    struct chords *ch)
{
	double lat0 = 0, k = M_PI / 180;
	size_t i;

	for (i = 0; i < n; i++)
		lat0 += lat[i] / (double)n;
	ch->h = xcalloc(n, sizeof *ch->h);
	ch->len = xcalloc(n, sizeof *ch->len);
	ch->s0 = xcalloc(n, sizeof *ch->s0);
	ch->n = 0;
	for (i = 0; i + 1 < n; i++) {
		/* Local tangent plane: metres east and north (equirectangular at lat0). */
		double e = EARTH_RADIUS * cos(lat0 * k) * (lon[i + 1] - lon[i]) * k;
		double no = EARTH_RADIUS * (lat[i + 1] - lat[i]) * k;

		if (hypot(e, no) < 1e-3)
			continue;	/* a repeated fix has no heading */
		ch->h[ch->n] = atan2(no, e);
		ch->len[ch->n] = s[i + 1] - s[i];
		ch->s0[ch->n] = s[i];
		ch->n++;
	}
}

static void
free_chords(struct chords *ch)
{
	free(ch->h);
	free(ch->len);
	free(ch->s0);
}

int
geom_from_track(const double *s, const double *lat, const double *lon, size_t n,
    int closed, const char *name, struct course_geom **out, struct ev_err *err)
{
	struct course_geom *g;
	struct chords ch;
	double *tmp;
	size_t i, nt;

	*out = NULL;
	for (i = 0; i < n; i++)
		if (!(fabs(lat[i]) <= 90) || !(fabs(lon[i]) <= 180))
			return ev_err_set(err, "%s: point %zu: latitude/longitude %g, %g out of "
			    "range", name, i + 1, lat[i], lon[i]);
	make_chords(s, lat, lon, n, &ch);
	if (ch.n < 2) {
		free_chords(&ch);
		return ev_err_set(err, "%s: a track needs at least 3 distinct points for "
		    "curvature", name);
	}
	g = xcalloc(1, sizeof *g);
	g->source = GEOM_TRACK;
	g->nvert = n;
	g->turn = xcalloc(ch.n + 1, sizeof *g->turn);
	nt = 0;
	/* A closed lap: the last vertex is the first, its turn joins the last chord to the first. */
	for (i = closed ? 0 : 1; i < ch.n; i++) {
		size_t prev = i > 0 ? i - 1 : ch.n - 1;
		struct geom_turn *t = &g->turn[nt++];

		t->x = ch.s0[i];
		t->dtheta = wrap_pi(ch.h[i] - ch.h[prev]);
		t->a = t->x - ch.len[prev] / 2;
		t->b = t->x + ch.len[i] / 2;
		g->total_turn += t->dtheta;
	}
	g->nturn = nt;
	tmp = xcalloc(ch.n, sizeof *tmp);
	memcpy(tmp, ch.len, ch.n * sizeof *tmp);
	qsort(tmp, ch.n, sizeof *tmp, cmp_double);
	g->chord_median = tmp[ch.n / 2];
	g->chord_max = tmp[ch.n - 1];
	free(tmp);
	free_chords(&ch);
	*out = g;
	return 0;
}

/* Standard normal distribution function. */
static double
phi(double z)
{
	return 0.5 * erfc(-z / M_SQRT2);
}

/* Density of turn t at s (no wrap): dtheta/(b-a) over [a, b), smoothed by sigma. */
static double
turn_density(const struct geom_turn *t, double sigma, double s)
{
	double w = t->b - t->a;

	if (sigma <= 0)
		return s >= t->a && s < t->b ? t->dtheta / w : 0;
	return t->dtheta / w * (phi((s - t->a) / sigma) - phi((s - t->b) / sigma));
}

void
geom_kappa_grid(const struct course *c, double sigma, size_t n, double ds, double *out)
{
	const struct course_geom *g = c->geom;
	double len = course_length(c);
	size_t i;

	memset(out, 0, n * sizeof *out);
	if (g == NULL || n == 0)
		return;
	if (g->source == GEOM_SEGMENTS)
		sigma = 0;
	for (i = 0; i < g->nturn; i++) {
		const struct geom_turn *t = &g->turn[i];
		double reach = GAUSS_REACH * sigma;
		int shift;

		/* A closed lap: the turns near either end reach round onto the other. */
		for (shift = -1; shift <= 1; shift++) {
			struct geom_turn u = *t;
			double lo, hi;
			long j, j0, j1;

			if (shift != 0 && !c->closed)
				continue;
			u.a += shift * len;
			u.b += shift * len;
			lo = u.a - reach;
			hi = u.b + reach;
			j0 = (long)ceil(lo / ds);
			j1 = (long)floor(hi / ds);
			if (j0 < 0)
				j0 = 0;
			if (j1 > (long)n - 1)
				j1 = (long)n - 1;
			for (j = j0; j <= j1; j++)
				out[j] += turn_density(&u, sigma, (double)j * ds);
		}
	}
}

double
geom_kappa_at(const struct course *c, double sigma, double s)
{
	const struct course_geom *g = c->geom;
	double len = course_length(c), k = 0;
	size_t i;
	int shift;

	if (g == NULL)
		return 0;
	if (g->source == GEOM_SEGMENTS)
		sigma = 0;
	for (i = 0; i < g->nturn; i++)
		for (shift = -1; shift <= 1; shift++) {
			struct geom_turn u = g->turn[i];

			if (shift != 0 && !c->closed)
				continue;
			u.a += shift * len;
			u.b += shift * len;
			if (s < u.a - GAUSS_REACH * sigma || s > u.b + GAUSS_REACH * sigma)
				continue;
			k += turn_density(&u, sigma, s);
		}
	return k;
}

size_t
geom_sharp_corners(const struct course *c, struct geom_sharp *out, size_t max)
{
	const struct course_geom *g = c->geom;
	size_t i, n = 0;

	if (g == NULL || g->source != GEOM_TRACK)
		return 0;
	for (i = 0; i < g->nturn; i++) {
		const struct geom_turn *t = &g->turn[i];
		double half = fmin(t->x - t->a, t->b - t->x);

		if (fabs(t->dtheta) * 180 / M_PI < GEOM_SHARP_DEG || half <= GEOM_SHARP_CHORD)
			continue;
		if (n < max) {
			out[n].x = t->x;
			out[n].turn_deg = t->dtheta * 180 / M_PI;
			out[n].chord = half;
		}
		n++;
	}
	return n;
}

/* ---- files ---- */

static struct course_geom *
ensure_geom(struct course *c)
{
	if (c->geom == NULL) {
		c->geom = xcalloc(1, sizeof *c->geom);
		c->geom->source = GEOM_SEGMENTS;	/* no turns: a straight road */
	}
	return c->geom;
}

/* The CSV columns of a track, or -1. */
static int
track_columns(const struct ev_csv *t, int *cs, int *clat, int *clon)
{
	static const char *const sn[] = { "distance_m", "distance", NULL };
	static const char *const latn[] = { "lat_deg", "lat", "latitude", NULL };
	static const char *const lonn[] = { "lon_deg", "lon", "longitude", NULL };

	*cs = ev_csv_col(t, sn);
	*clat = ev_csv_col(t, latn);
	*clon = ev_csv_col(t, lonn);
	return *clat >= 0 && *clon >= 0 ? 0 : -1;
}

/* The vertices of a GPX track: cumulative haversine distances as course.c takes them. */
static int
gpx_track(const char *text, double **s, double **lat, double **lon, size_t *n)
{
	const char *p = text;
	size_t cap1 = 0, cap2 = 0, cap3 = 0;
	double d = 0;

	*n = 0;
	*s = *lat = *lon = NULL;
	while ((p = strstr(p, "<trkpt")) != NULL) {
		const char *gt = strchr(p, '>'), *la = strstr(p, "lat="), *lo = strstr(p, "lon=");
		double a, b;

		if (gt == NULL || la == NULL || lo == NULL || la > gt || lo > gt)
			return -1;
		a = strtod(la + 5, NULL);
		b = strtod(lo + 5, NULL);
		if (*n > 0)
			d += course_haversine((*lat)[*n - 1], (*lon)[*n - 1], a, b);
		if (*n == 0 || d > (*s)[*n - 1] + 1e-6) {
			*s = xgrow(*s, &cap1, *n + 1, sizeof **s);
			*lat = xgrow(*lat, &cap2, *n + 1, sizeof **lat);
			*lon = xgrow(*lon, &cap3, *n + 1, sizeof **lon);
			(*s)[*n] = d;
			(*lat)[*n] = a;
			(*lon)[*n] = b;
			(*n)++;
		}
		p = gt;
	}
	return 0;
}

/* Scales track distances to the course length (a GPX's haversine sum is the course's). */
static int
attach(struct course *c, double *s, double *lat, double *lon, size_t n, const char *name,
    struct ev_err *err)
{
	struct course_geom *g;
	double len = course_length(c), scale;
	int rc, closed;
	size_t i;

	if (n < 3 || !(s[n - 1] > s[0])) {
		/* Two points make a straight road: no curvature to attach. */
		free(s);
		free(lat);
		free(lon);
		return 0;
	}
	for (i = n; i-- > 0;)
		s[i] -= s[0];
	/* A track file with its own distances may be a little longer or shorter. */
	scale = len / s[n - 1];
	if (fabs(scale - 1) > 0.02) {
		double tl = s[n - 1];

		free(s);
		free(lat);
		free(lon);
		return ev_err_set(err, "%s: the track is %.4g km long but the course %.4g km; "
		    "expected the same road", name, tl / 1e3, len / 1e3);
	}
	for (i = 0; i < n; i++)
		s[i] *= scale;
	closed = c->closed && course_haversine(lat[0], lon[0], lat[n - 1], lon[n - 1]) < 50;
	rc = geom_from_track(s, lat, lon, n, closed, name, &g, err);
	free(s);
	free(lat);
	free(lon);
	if (rc != 0)
		return -1;
	if (c->geom != NULL) {
		/* Keep caps and sectors given before. */
		g->cap = c->geom->cap;
		g->ncap = c->geom->ncap;
		g->sector = c->geom->sector;
		g->nsector = c->geom->nsector;
		c->geom->cap = NULL;
		c->geom->ncap = 0;
		c->geom->sector = NULL;
		c->geom->nsector = 0;
		geom_free(c->geom);
	}
	c->geom = g;
	return 0;
}

static const char *
base_name(const char *path)
{
	return strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
}

static int
is_gpx(const char *text)
{
	while (isspace((unsigned char)*text) || (unsigned char)*text >= 0xbb)
		text++;
	return *text == '<';
}

int
geom_attach_track(const char *path, struct course *c, struct ev_err *err)
{
	const char *name = base_name(path);
	double *s = NULL, *lat = NULL, *lon = NULL;
	size_t len, n = 0, i;
	char *text = ev_read_file(path, &len, MAX_TEXT, err);
	struct ev_csv t;
	int cs, clat, clon;

	if (text == NULL)
		return -1;
	if (is_gpx(text)) {
		int rc = gpx_track(text, &s, &lat, &lon, &n);

		free(text);
		if (rc != 0) {
			free(s);
			free(lat);
			free(lon);
			return ev_err_set(err, "%s: malformed GPX <trkpt>", name);
		}
		return attach(c, s, lat, lon, n, name, err);
	}
	if (ev_csv_parse(text, len, name, &t, err) != 0) {
		free(text);
		return -1;
	}
	free(text);
	if (track_columns(&t, &cs, &clat, &clon) != 0 || cs < 0) {
		ev_csv_free(&t);
		return ev_err_set(err, "%s: expected columns distance_m,lat_deg,lon_deg for a "
		    "track", name);
	}
	n = t.nrows;
	s = xcalloc(n + 1, sizeof *s);
	lat = xcalloc(n + 1, sizeof *lat);
	lon = xcalloc(n + 1, sizeof *lon);
	for (i = 0; i < n; i++) {
		s[i] = ev_csv_at(&t, i, cs);
		lat[i] = ev_csv_at(&t, i, clat);
		lon[i] = ev_csv_at(&t, i, clon);
		if (i > 0 && !(s[i] > s[i - 1])) {
			ev_err_set(err, "%s:%zu: distance_m %g does not increase", name, ev_csv_line(&t, i),
			    s[i]);
			ev_csv_free(&t);
			free(s);
			free(lat);
			free(lon);
			return -1;
		}
	}
	ev_csv_free(&t);
	return attach(c, s, lat, lon, n, name, err);
}

/* True when the first line of text names a column "type" (a segment table). */
static int
is_segment_table(const char *text)
{
	const char *nl = strchr(text, '\n'), *p = text;
	size_t n = nl ? (size_t)(nl - text) : strlen(text);

	while ((size_t)(p - text) + 4 <= n) {
		if (strncmp(p, "type", 4) == 0 && (p == text || p[-1] == ',') &&
		    (p[4] == ',' || p[4] == '\r' || p[4] == '\n' || p[4] == '\0'))
			return 1;
		p++;
	}
	return 0;
}

int
geom_course_load(const char *path, struct course *c, struct ev_err *err)
{
	size_t len;
	char *text = ev_read_file(path, &len, MAX_TEXT, err);
	int gpx, seg, has_track = 0;

	if (text == NULL)
		return -1;
	gpx = is_gpx(text);
	seg = !gpx && is_segment_table(text);
	if (seg) {
		int rc = geom_parse_segments(text, len, base_name(path), c, err);

		free(text);
		return rc;
	}
	if (gpx)
		has_track = 1;
	else {
		const char *nl = strchr(text, '\n');
		size_t n = nl ? (size_t)(nl - text) : len;
		char *hdr = xasprintf("%.*s", (int)n, text);

		has_track = strstr(hdr, "lat") != NULL && strstr(hdr, "lon") != NULL;
		free(hdr);
	}
	free(text);
	if (course_load(path, c, err) != 0)
		return -1;
	if (has_track && geom_attach_track(path, c, err) != 0) {
		course_free(c);
		return -1;
	}
	return 0;
}

/* ---- segment tables ---- */

/* The next comma-separated field of line [p, end): trimmed, into buf. */
static const char *
field(const char *p, const char *end, char *buf, size_t n)
{
	const char *q = p;
	size_t k;

	while (q < end && *q != ',')
		q++;
	while (p < q && isspace((unsigned char)*p))
		p++;
	k = (size_t)(q - p);
	while (k > 0 && isspace((unsigned char)p[k - 1]))
		k--;
	if (k >= n)
		k = n - 1;
	memcpy(buf, p, k);
	buf[k] = '\0';
	return q < end ? q + 1 : end;
}

static int
parse_num(const char *w, double *v)
{
	char *e;

	if (*w == '\0')
		return -1;
	*v = strtod(w, &e);
	return *e == '\0' && isfinite(*v) ? 0 : -1;
}

int
geom_parse_segments(const char *text, size_t len, const char *name, struct course *c,
    struct ev_err *err)
{
	const char *p = text, *end = text + len;
	struct geom_turn *turn = NULL;
	size_t cap = 0, nt = 0, line = 0;
	int ct = -1, cl = -1, cr = -1, ncol = 0, header = 1;
	double x = 0;

	while (p < end) {
		const char *nl = memchr(p, '\n', (size_t)(end - p)), *le = nl ? nl : end, *q = p;
		char f[8][64];
		int i, nf = 0;

		line++;
		while (q < le && isspace((unsigned char)*q))
			q++;
		if (q == le || *q == '#') {
			p = le + 1;
			continue;
		}
		for (q = p; q < le && nf < 8; nf++)
			q = field(q, le, f[nf], sizeof f[nf]);
		/* "left,10," ends with an empty field. */
		q = le;
		while (q > p && (q[-1] == '\r' || q[-1] == ' ' || q[-1] == '\t'))
			q--;
		if (q > p && q[-1] == ',' && nf < 8)
			f[nf++][0] = '\0';
		if (header) {
			for (i = 0; i < nf; i++) {
				if (strcmp(f[i], "type") == 0)
					ct = i;
				else if (strcmp(f[i], "length_m") == 0)
					cl = i;
				else if (strcmp(f[i], "radius_m") == 0)
					cr = i;
			}
			ncol = nf;
			if (ct < 0 || cl < 0 || cr < 0) {
				free(turn);
				return ev_err_set(err, "%s:%zu: a segment table needs the columns "
				    "type,length_m,radius_m", name, line);
			}
			header = 0;
		} else {
			double l, r;
			int left = strcmp(f[ct], "left") == 0, right = strcmp(f[ct], "right") == 0;

			if (nf < ncol) {
				free(turn);
				return ev_err_set(err, "%s:%zu: %d fields; expected %d", name, line, nf,
				    ncol);
			}
			if (!left && !right && strcmp(f[ct], "straight") != 0) {
				free(turn);
				return ev_err_set(err, "%s:%zu: column type: \"%s\"; expected straight, "
				    "left or right", name, line, f[ct]);
			}
			if (parse_num(f[cl], &l) != 0 || !(l > 0) || l > 1e7) {
				free(turn);
				return ev_err_set(err, "%s:%zu: column length_m: \"%s\"; expected a "
				    "length in (0, 1e7] m", name, line, f[cl]);
			}
			if ((left || right) && (parse_num(f[cr], &r) != 0 || !(r >= MIN_RADIUS) ||
			    r > 1e7)) {
				free(turn);
				return ev_err_set(err, "%s:%zu: column radius_m: \"%s\"; a corner needs a "
				    "radius in [%g, 1e7] m", name, line, f[cr], MIN_RADIUS);
			}
			if (left || right) {
				turn = xgrow(turn, &cap, nt + 1, sizeof *turn);
				turn[nt].a = x;
				turn[nt].b = x + l;
				turn[nt].x = x + l / 2;
				turn[nt].dtheta = (left ? 1 : -1) * l / r;
				nt++;
			}
			x += l;
		}
		p = le + 1;
	}
	if (header || !(x > 0)) {
		free(turn);
		return ev_err_set(err, "%s: no segments", name);
	}
	if (course_flat(x, c, err) != 0) {
		free(turn);
		return -1;
	}
	free(c->name);
	c->name = xstrdup(name);
	ensure_geom(c);
	c->geom->source = GEOM_SEGMENTS;
	c->geom->turn = turn;
	c->geom->nturn = nt;
	for (cap = 0; cap < nt; cap++)
		c->geom->total_turn += turn[cap].dtheta;
	return 0;
}

/* ---- speed caps and sectors ---- */

int
geom_load_caps(const char *path, struct course *c, struct ev_err *err)
{
	static const char *const xn[] = { "distance_m", NULL };
	static const char *const kn[] = { "max_speed_kmh", NULL };
	static const char *const mn[] = { "max_speed_mps", NULL };
	static const char *const bare[] = { "max_speed", NULL };
	const char *name = base_name(path);
	struct course_geom *g;
	struct ev_csv t;
	double scale = 1 / 3.6;
	int cx, cv;
	size_t i;

	if (ev_csv_load(path, &t, err) != 0)
		return -1;
	cx = ev_csv_col(&t, xn);
	if ((cv = ev_csv_col(&t, kn)) < 0 && (cv = ev_csv_col(&t, mn)) >= 0)
		scale = 1;
	if (cx < 0 || cv < 0) {
		int b = ev_csv_col(&t, bare) >= 0;

		ev_csv_free(&t);
		return ev_err_set(err, "%s: expected columns distance_m,max_speed_kmh (or "
		    "max_speed_mps)%s", name, b ? "; max_speed alone does not say its unit" : "");
	}
	for (i = 0; i < t.nrows; i++) {
		double x = ev_csv_at(&t, i, cx), v = ev_csv_at(&t, i, cv) * scale;

		if (!(x >= 0) || !(x <= course_length(c))) {
			ev_err_set(err, "%s:%zu: distance_m %g is not on the course [0, %g] m", name,
			    ev_csv_line(&t, i), x, course_length(c));
			ev_csv_free(&t);
			return -1;
		}
		if (!(v >= 0.5) || !(v <= 300)) {
			ev_err_set(err, "%s:%zu: max speed %g m/s is not in [0.5, 300] m/s", name,
			    ev_csv_line(&t, i), v);
			ev_csv_free(&t);
			return -1;
		}
	}
	g = ensure_geom(c);
	free(g->cap);
	g->cap = xcalloc(t.nrows + 1, sizeof *g->cap);
	g->ncap = t.nrows;
	for (i = 0; i < t.nrows; i++) {
		g->cap[i].x = ev_csv_at(&t, i, cx);
		g->cap[i].v = ev_csv_at(&t, i, cv) * scale;
	}
	ev_csv_free(&t);
	return 0;
}

int
geom_load_sectors(const char *path, struct course *c, struct ev_err *err)
{
	const char *name = base_name(path);
	size_t len, line = 0, n = 0, cap = 0;
	char *text = ev_read_file(path, &len, 1u << 20, err);
	const char *p, *end;
	struct geom_sector *sec = NULL;
	struct course_geom *g;

	if (text == NULL)
		return -1;
	for (p = text, end = text + len; p < end;) {
		const char *nl = memchr(p, '\n', (size_t)(end - p)), *le = nl ? nl : end, *q;
		char fx[64], fn[128];
		double x;

		line++;
		q = field(p, le, fx, sizeof fx);
		field(q, le, fn, sizeof fn);
		p = le + 1;
		if (fx[0] == '\0' || fx[0] == '#' || line == 1)
			continue;
		if (parse_num(fx, &x) != 0 || !(x >= 0) || x >= course_length(c) ||
		    (n > 0 && !(x > sec[n - 1].x))) {
			size_t i;

			for (i = 0; i < n; i++)
				free(sec[i].name);
			free(sec);
			free(text);
			return ev_err_set(err, "%s:%zu: distance_m \"%s\": expected increasing "
			    "distances on the course", name, line, fx);
		}
		sec = xgrow(sec, &cap, n + 1, sizeof *sec);
		sec[n].x = x;
		sec[n].name = xstrdup(fn[0] == '"' ? fn + 1 : fn);
		if (fn[0] == '"' && strlen(sec[n].name) > 0)
			sec[n].name[strlen(sec[n].name) - 1] = '\0';
		n++;
	}
	free(text);
	g = ensure_geom(c);
	{
		size_t i;

		for (i = 0; i < g->nsector; i++)
			free(g->sector[i].name);
		free(g->sector);
	}
	g->sector = sec;
	g->nsector = n;
	return 0;
}
