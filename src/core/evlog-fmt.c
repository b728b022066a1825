/*
 * Log formats as data: one KEY=VALUE file per format (data/logformats/NAME.evb),
 * so that a user adds a logger without touching C. Keys:
 *
 *   description=TU Munich BMW i3 ...        delimiter=; (or , or tab)
 *   encoding=latin1 (or utf-8)              detect=HEADER CELL (repeatable)
 *   time=HEADER  time.kind=seconds|unix|iso8601|us-datetime  time.unit=s
 *   speed= elevation= voltage= current= power= soc= aux= ambient=
 *   CHANNEL.unit=km/h  CHANNEL.scale=0.0001  current.sign=discharge-negative
 *   speed.empty=zero (an empty speed cell is 0, listed by log show; default refuse)
 *   vehicle=i3-tum (the preset of the car the logs come from: run log, fit and
 *   dte replay warn when the current vehicle is another)
 *
 * A column is "A|B" (any one of the spellings) and aux may be a sum "A + B".
 */
#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "evlog-internal.h"
#include "fileio.h"
#include "xalloc.h"

static const char *const slot_keys[LF_NSLOT] = {
	"time", "speed", "elevation", "voltage", "current", "power", "soc", "aux", "ambient"
};
static const enum ev_quantity slot_q[LF_NSLOT] = {
	Q_TIME, Q_SPEED, Q_LENGTH, Q_VOLTAGE, Q_CURRENT, Q_POWER, Q_NONE, Q_POWER, Q_TEMP
};

const char *
lf_slot_key(int slot)
{
	return slot >= 0 && slot < LF_NSLOT ? slot_keys[slot] : "?";
}

enum ev_quantity
lf_slot_quantity(int slot)
{
	return slot_q[slot];
}

const char *
ev_log_chan_name(int c)
{
	return lf_slot_key(LF_CHAN(c));
}

char *
lf_trim(char *s)
{
	char *e;

	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = '\0';
	return s;
}

static void
fmt_free(struct ev_logfmt *f)
{
	int i, j, k;

	if (f == NULL)
		return;
	for (i = 0; i < LF_NSLOT; i++)
		for (j = 0; j < f->slot[i].nterms; j++)
			for (k = 0; k < f->slot[i].nalt[j]; k++)
				free(f->slot[i].alt[j][k]);
	for (i = 0; i < f->ndetect; i++)
		free(f->detect[i]);
	free(f->name);
	free(f->desc);
	free(f->vehicle);
	free(f->file);
	free(f);
}

/* "A|B + C": the terms of a channel and the spellings of each. */
static int
parse_columns(struct lf_slot *sl, char *val, int sum_ok, const char *where,
    struct ev_err *err)
{
	char *term, *save = NULL;

	for (term = strtok_r(val, "+", &save); term != NULL; term = strtok_r(NULL, "+", &save)) {
		char *alt, *save2 = NULL;
		int t = sl->nterms;

		if (t == LF_MAXTERMS || (t == 1 && !sum_ok))
			return ev_err_set(err, "%s: only aux may be a sum of columns (at most %d)",
			    where, LF_MAXTERMS);
		sl->nterms++;
		for (alt = strtok_r(term, "|", &save2); alt != NULL;
		    alt = strtok_r(NULL, "|", &save2)) {
			alt = lf_trim(alt);
			if (*alt == '\0')
				continue;
			if (sl->nalt[t] == LF_MAXALT)
				return ev_err_set(err, "%s: at most %d spellings of a column", where,
				    LF_MAXALT);
			sl->alt[t][sl->nalt[t]++] = xstrdup(alt);
		}
		if (sl->nalt[t] == 0)
			return ev_err_set(err, "%s: an empty column name", where);
	}
	if (sl->nterms == 0)
		return ev_err_set(err, "%s: an empty column name", where);
	return 0;
}

static int
parse_timekind(struct ev_logfmt *f, const char *v, const char *where, struct ev_err *err)
{
	static const char *const kinds[] = { "seconds", "unix", "iso8601", "us-datetime" };
	int i;

	for (i = 0; i < 4; i++)
		if (strcmp(v, kinds[i]) == 0) {
			f->timekind = (enum lf_timekind)i;
			return 0;
		}
	return ev_err_set(err, "%s: time.kind \"%s\": expected seconds, unix, iso8601 or "
	    "us-datetime", where, v);
}

/* CHANNEL.unit / .scale / .sign. */
static int
parse_attr(struct ev_logfmt *f, int slot, const char *attr, const char *v,
    const char *where, struct ev_err *err)
{
	struct lf_slot *sl = &f->slot[slot];
	struct ev_err e2;
	char list[256];

	if (strcmp(attr, "unit") == 0) {
		if ((sl->u = units_find_for(v, slot_q[slot])) == NULL) {
			units_list_for(slot_q[slot], list, sizeof list);
			return ev_err_set(err, "%s: %s.unit \"%s\" is not a unit of %s (expected %s)",
			    where, slot_keys[slot], v, units_quantity_name(slot_q[slot]), list);
		}
		return 0;
	}
	if (strcmp(attr, "scale") == 0) {
		if (units_parse_number(v, &sl->scale, &e2) != 0 || !(sl->scale != 0))
			return ev_err_set(err, "%s: %s.scale \"%s\": expected a non-zero number",
			    where, slot_keys[slot], v);
		return 0;
	}
	if (strcmp(attr, "sign") == 0 && (slot == LF_CHAN(LOG_CURR) ||
	    slot == LF_CHAN(LOG_POWER))) {
		if (strcmp(v, "discharge-positive") == 0)
			sl->sign = 1;
		else if (strcmp(v, "discharge-negative") == 0)
			sl->sign = -1;
		else
			return ev_err_set(err, "%s: %s.sign \"%s\": expected discharge-positive or "
			    "discharge-negative", where, slot_keys[slot], v);
		return 0;
	}
	if (strcmp(attr, "kind") == 0 && slot == LF_TIME)
		return parse_timekind(f, v, where, err);
	/* A logger that leaves speed empty while parked (TeslaMate's NULL in P). */
	if (strcmp(attr, "empty") == 0 && slot == LF_SPEED) {
		if (strcmp(v, "zero") != 0 && strcmp(v, "refuse") != 0)
			return ev_err_set(err, "%s: speed.empty \"%s\": expected zero or refuse",
			    where, v);
		sl->empty_zero = strcmp(v, "zero") == 0;
		return 0;
	}
	return ev_err_set(err, "%s: unknown key \"%s.%s\" (expected %s.unit, %s.scale%s)", where,
	    slot_keys[slot], attr, slot_keys[slot], slot_keys[slot],
	    slot == LF_TIME ? ", time.kind" : slot == LF_SPEED ? ", speed.empty" :
	    slot == LF_CHAN(LOG_CURR) ||
	    slot == LF_CHAN(LOG_POWER) ? ", .sign" : "");
}

static int
parse_line(struct ev_logfmt *f, char *key, char *v, const char *where, struct ev_err *err)
{
	char *dot = strchr(key, '.');
	int i;

	if (dot != NULL)
		*dot = '\0';
	for (i = 0; i < LF_NSLOT; i++)
		if (strcmp(key, slot_keys[i]) == 0) {
			if (dot != NULL)
				return parse_attr(f, i, dot + 1, v, where, err);
			if (f->slot[i].nterms > 0)
				return ev_err_set(err, "%s: %s given twice", where, key);
			return parse_columns(&f->slot[i], v, i == LF_CHAN(LOG_AUX), where, err);
		}
	if (dot != NULL)
		*dot = '.';
	if (strcmp(key, "description") == 0) {
		free(f->desc);
		f->desc = xstrdup(v);
	} else if (strcmp(key, "vehicle") == 0) {
		if (v[0] == '\0' || strlen(v) >= LOG_NAME_MAX || strpbrk(v, " \t/") != NULL)
			return ev_err_set(err, "%s: vehicle \"%s\": expected a preset name (no "
			    "spaces or slashes, under %d characters)", where, v, LOG_NAME_MAX);
		free(f->vehicle);
		f->vehicle = xstrdup(v);
	} else if (strcmp(key, "delimiter") == 0) {
		if (strcmp(v, "tab") == 0)
			f->delim = '\t';
		else if (strlen(v) == 1 && strchr(",;|", v[0]))
			f->delim = v[0];
		else
			return ev_err_set(err, "%s: delimiter \"%s\": expected , ; | or tab", where, v);
	} else if (strcmp(key, "encoding") == 0) {
		if (strcasecmp(v, "latin1") == 0 || strcasecmp(v, "iso-8859-1") == 0)
			f->latin1 = 1;
		else if (strcasecmp(v, "utf-8") == 0 || strcasecmp(v, "utf8") == 0)
			f->latin1 = 0;
		else
			return ev_err_set(err, "%s: encoding \"%s\": expected utf-8 or latin1", where, v);
	} else if (strcmp(key, "detect") == 0) {
		if (f->ndetect == LF_MAXDETECT)
			return ev_err_set(err, "%s: at most %d detect lines", where, LF_MAXDETECT);
		f->detect[f->ndetect++] = xstrdup(v);
	} else
		return ev_err_set(err, "%s: unknown key \"%s\" (expected description, vehicle, "
		    "delimiter, encoding, detect, time, time.kind, speed, elevation, voltage, "
		    "current, power, soc, aux, ambient, and CHANNEL.unit, .scale, .sign)", where, key);
	return 0;
}

static int
fmt_parse(struct ev_logfmt *f, const char *text, size_t len, struct ev_err *err)
{
	char *buf = xmalloc(len + 1), *line, *next;
	size_t lineno = 0;
	int rc = 0;

	memcpy(buf, text, len);
	buf[len] = '\0';
	for (line = buf; line != NULL && rc == 0; line = next) {
		char *eq, *key, *where;

		next = strchr(line, '\n');
		if (next != NULL)
			*next++ = '\0';
		lineno++;
		line = lf_trim(line);
		if (*line == '\0' || *line == '#')
			continue;
		where = xasprintf("%s:%zu", f->file, lineno);
		if ((eq = strchr(line, '=')) == NULL)
			rc = ev_err_set(err, "%s: expected KEY=VALUE", where);
		else {
			*eq = '\0';
			key = lf_trim(line);
			rc = parse_line(f, key, lf_trim(eq + 1), where, err);
		}
		free(where);
	}
	free(buf);
	if (rc == 0 && (f->slot[LF_TIME].nterms == 0 || f->slot[LF_SPEED].nterms == 0))
		rc = ev_err_set(err, "%s: a log format needs time= and speed= columns", f->file);
	return rc;
}

int
ev_logfmts_add_text(struct ev_logfmts *fs, const char *name, const char *text, size_t len,
    struct ev_err *err)
{
	struct ev_logfmt *f = xcalloc(1, sizeof *f);
	int i;

	for (i = 0; i < fs->n; i++)
		if (strcmp(fs->f[i]->name, name) == 0)
			return 0;	/* the first folder's format of a name wins */
	f->name = xstrdup(name);
	f->file = xasprintf("%s.evb", name);
	f->delim = ',';
	for (i = 0; i < LF_NSLOT; i++) {
		f->slot[i].scale = 1;
		f->slot[i].sign = 1;
	}
	if (fmt_parse(f, text, len, err) != 0) {
		fmt_free(f);
		return -1;
	}
	fs->f = xrealloc(fs->f, (size_t)(fs->n + 1) * sizeof *fs->f);
	fs->f[fs->n++] = f;
	return 0;
}

static int
cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The NAME.evb files of dir, sorted, so detection tries formats in a fixed order. */
static int
load_dir(struct ev_logfmts *fs, const char *dir, struct ev_err *err)
{
	DIR *d = opendir(dir);
	struct dirent *de;
	char **names = NULL;
	size_t n = 0, cap = 0, i;
	int rc = 0;

	if (d == NULL)
		return 0;	/* an absent folder (the user's) has no formats */
	while ((de = readdir(d)) != NULL) {
		size_t l = strlen(de->d_name);

		if (l > 4 && strcmp(de->d_name + l - 4, ".evb") == 0 && de->d_name[0] != '.') {
			names = xgrow(names, &cap, n + 1, sizeof *names);
			names[n++] = xstrdup(de->d_name);
		}
	}
	closedir(d);
	qsort(names, n, sizeof *names, cmp_str);
	for (i = 0; i < n; i++) {
		char *path = xasprintf("%s/%s", dir, names[i]), *text;
		size_t len;

		names[i][strlen(names[i]) - 4] = '\0';
		if (rc == 0 && (text = ev_read_file(path, &len, 1u << 20, err)) != NULL) {
			rc = ev_logfmts_add_text(fs, names[i], text, len, err);
			if (rc != 0)
				ev_err_prefix(err, "%s", dir);
			free(text);
		} else if (rc == 0)
			rc = -1;
		free(path);
		free(names[i]);
	}
	free(names);
	return rc;
}

int
ev_logfmts_load_dirs(struct ev_logfmts *fs, char *const *dirs, int ndirs,
    struct ev_err *err)
{
	int i;

	for (i = 0; i < ndirs; i++)
		if (load_dir(fs, dirs[i], err) != 0)
			return -1;
	if (fs->n == 0)
		return ev_err_set(err, "no log formats found (looked in %s%s%s)", ndirs ? dirs[0] : "",
		    ndirs > 1 ? " and " : "", ndirs > 1 ? dirs[1] : "");
	return 0;
}

void
ev_logfmts_free(struct ev_logfmts *fs)
{
	int i;

	for (i = 0; i < fs->n; i++)
		fmt_free(fs->f[i]);
	free(fs->f);
	fs->f = NULL;
	fs->n = 0;
}

const char *
ev_logfmt_name(const struct ev_logfmts *fs, int i)
{
	return fs->f[i]->name;
}

const char *
ev_logfmt_vehicle(const struct ev_logfmts *fs, int i)
{
	return fs->f[i]->vehicle ? fs->f[i]->vehicle : "";
}

const char *
ev_logfmt_desc(const struct ev_logfmts *fs, int i)
{
	return fs->f[i]->desc ? fs->f[i]->desc : "";
}

void
ev_logfmts_list(const struct ev_logfmts *fs, char *buf, size_t n)
{
	size_t used = 0;
	int i;

	if (n == 0)
		return;
	buf[0] = '\0';
	for (i = 0; i < fs->n && used + 1 < n; i++) {
		int w = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", fs->f[i]->name);

		if (w < 0)
			break;
		used += (size_t)w;
	}
}
