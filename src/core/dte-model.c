/* DTE regression model files: saved with exact reals, loaded with every value checked. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dte-internal.h"
#include "fileio.h"
#include "xalloc.h"

/* ------------------------------------------------------------ model files */

static void
put_vec(struct ev_strbuf *b, const char *key, const double *v, int n)
{
	int i;

	sb_printf(b, "%s", key);
	for (i = 0; i < n; i++)
		sb_printf(b, " %.17g", v[i]);
	sb_printf(b, "\n");
}

/* The fingerprint of a vehicle record: its name (as written) and settings. */
static uint64_t
vehicle_hash(const char *name, const char *settings, size_t n)
{
	return ev_hash(ev_hash(EV_HASH_INIT, name, strlen(name) + 1), settings, n);
}

/*
 * The vehicle record: "vehicle NAME", one "param NAME VALUE" per setting and
 * "vehicle_hash HEX", the FNV-1a of the name and the settings, so an edited record is
 * refused rather than believed. A model without a record writes none.
 */
static void
vehicle_text(const struct dte_model *m, struct ev_strbuf *b)
{
	const char *p, *e;
	char *name;

	if (m->vehicle == NULL || m->settings == NULL)
		return;
	name = ev_escape_ctrl(m->vehicle, 0);

	/* A name from a file name may hold a newline: escaped, it stays one line. */
	sb_printf(b, "vehicle %s\n", name ? name : m->vehicle);
	for (p = m->settings; *p; p = *e ? e + 1 : e) {
		e = p + strcspn(p, "\n");
		sb_printf(b, "param %.*s\n", (int)(e - p), p);
	}
	sb_printf(b, "vehicle_hash %016llx\n", (unsigned long long)vehicle_hash(name ?
	    name : m->vehicle, m->settings, strlen(m->settings)));
	free(name);
}

/*
 * The training source: "origin simulated", or "origin logs" and one
 * "train_log NAME" / "history_log NAME" per trip (a name escaped to one line).
 * Files written before it have no origin line and load with the source unknown.
 */
static void
name_lines_out(struct ev_strbuf *b, const char *key, const char *list)
{
	const char *p;

	for (p = list; p && *p; p += strcspn(p, "\n") + 1) {
		char *one = xasprintf("%.*s", (int)strcspn(p, "\n"), p);
		char *e = ev_escape_ctrl(one, 0);

		sb_printf(b, "%s %s\n", key, e ? e : one);
		free(e);
		free(one);
	}
}

static void
origin_text(const struct dte_model *m, struct ev_strbuf *b)
{
	if (m->origin == DTE_ORIGIN_SIMULATED)
		sb_printf(b, "origin simulated\n");
	if (m->origin != DTE_ORIGIN_LOGS)
		return;
	sb_printf(b, "origin logs\n");
	name_lines_out(b, "train_log", m->train_logs);
	name_lines_out(b, "history_log", m->history_logs);
}

/*
 * The model file's text; without the vehicle record it is what dte_model_hash
 * fingerprints (the numbers, not the name they were trained for).
 */
static void
model_text(const struct dte_model *m, struct ev_strbuf *b, int with_vehicle)
{
	const struct ols_fit *f = &m->fit;
	double r[OLS_MAXP * OLS_MAXP], sc[12];
	int i, j;

	sb_printf(b, "# evbench dte model 1: regression DTE (thesis eqs. 8.6, 8.16-8.18)\n"
	    "# key values...; numbers are exact (%%.17g); distances m, temperatures degC\n");
	sb_printf(b, "n %d\np %d\n", f->n, f->p);
	put_vec(b, "beta", f->beta, f->p);
	put_vec(b, "se", f->se, f->p);
	put_vec(b, "t", f->t, f->p);
	put_vec(b, "pval", f->pval, f->p);
	for (i = 0; i < f->p; i++)
		for (j = 0; j < f->p; j++)
			r[i * f->p + j] = f->r[i][j];
	put_vec(b, "r", r, f->p * f->p);
	sc[0] = f->sse; sc[1] = f->sst; sc[2] = f->rmse; sc[3] = f->r2;
	sc[4] = f->r2_adj; sc[5] = f->f_stat; sc[6] = f->f_p; sc[7] = f->cond;
	put_vec(b, "fit", sc, 8);
	sc[0] = m->window; sc[1] = m->t_ref; sc[2] = m->t80; sc[3] = m->t95;
	sc[4] = m->cook_mean; sc[5] = m->cook_outliers; sc[6] = m->n_discharges;
	sc[7] = m->train_lo; sc[8] = m->train_hi;
	put_vec(b, "model", sc, 9);
	sb_printf(b, "seed %llu\n", (unsigned long long)m->seed);
	put_vec(b, "s_bin", m->s_bin, DTE_NBINS);
	put_vec(b, "n_bin", m->n_bin, DTE_NBINS);
	sb_printf(b, "hist %d %.17g\n", m->hist.n, m->hist.dx);
	for (i = 0; i < m->hist.n; i++)
		sb_printf(b, "%.17g %.17g %.17g %.17g\n", m->hist.e[i], m->hist.t[i],
		    m->hist.idle[i], m->hist.tint[i]);
	if (with_vehicle) {
		origin_text(m, b);
		vehicle_text(m, b);
	}
	sb_printf(b, "end\n");
}

int
dte_model_save(const struct dte_model *m, const char *path, struct ev_err *err)
{
	struct ev_strbuf b = { 0 };
	int rc;

	if (!m->trained)
		return ev_err_set(err, "no trained model to save (dte train)");
	model_text(m, &b, 1);
	rc = ev_write_atomic(path, b.s, b.n, err);
	sb_free(&b);
	return rc;
}

uint64_t
dte_model_hash(uint64_t h, const struct dte_model *m)
{
	struct ev_strbuf b = { 0 };

	if (!m->trained)
		return h;
	/* The exact text a save writes: a loaded model hashes like the one trained. */
	model_text(m, &b, 0);
	h = ev_hash(h, b.s, b.n);
	sb_free(&b);
	/* The adaptive regression as it stands (dte adapt changes it, not the file). */
	if (m->adapt.p > 0) {
		h = ev_hash(h, m->adapt.r, sizeof m->adapt.r);
		h = ev_hash(h, m->adapt.z, sizeof m->adapt.z);
		h = ev_hash_double(h, m->adapt.lambda);
	}
	return h;
}

/* Reads n numbers after the key on one line. */
int
dte_get_vec(char **p, double *v, int n)
{
	int i;

	for (i = 0; i < n; i++) {
		char *end;

		errno = 0;
		v[i] = strtod(*p, &end);
		/* ERANGE on underflow is fine: %.17g of a subnormal reads back exactly. */
		if (end == *p || !isfinite(v[i]) || (errno == ERANGE && fabs(v[i]) >= 1))
			return -1;
		*p = end;
	}
	while (**p == ' ' || **p == '\t')
		(*p)++;
	return **p == '\0' ? 0 : -1;
}

int
dte_model_load(struct dte_model *m, const char *path, struct ev_err *err)
{
	struct dte_model nm;
	struct ev_strbuf set = { 0 }, tlogs = { 0 }, hlogs = { 0 };
	char *text, *line, *next, *p;
	size_t len;
	int lineno = 0, hrow = -1, seen = 0, i, j, rc = -1, have_vhash = 0;
	unsigned long long vhash = 0;
	double r[OLS_MAXP * OLS_MAXP], sc[12], np = 0, nn = 0;

	if ((text = ev_read_file(path, &len, 64u << 20, err)) == NULL)
		return -1;
	memset(&nm, 0, sizeof nm);
	for (line = text; line != NULL; line = next) {
		char key[16];
		int kl = 0, ok = 0;

		next = strchr(line, '\n');
		if (next)
			*next++ = '\0';
		lineno++;
		if (line[0] == '#' || line[0] == '\0')
			continue;
		if (hrow >= 0 && hrow < nm.hist.n) {
			double v[4];

			p = line;
			if (dte_get_vec(&p, v, 4) != 0) {
				ev_err_set(err, "%s:%d: expected four numbers (history row)", path,
				    lineno);
				goto out;
			}
			nm.hist.e[hrow] = v[0];
			nm.hist.t[hrow] = v[1];
			nm.hist.idle[hrow] = v[2];
			nm.hist.tint[hrow] = v[3];
			hrow++;
			continue;
		}
		while (line[kl] && line[kl] != ' ' && kl < 15) {
			key[kl] = line[kl];
			kl++;
		}
		key[kl] = '\0';
		p = line + kl;
		if (strcmp(key, "n") == 0)
			ok = dte_get_vec(&p, &nn, 1) == 0 && nn >= 1;
		else if (strcmp(key, "p") == 0)
			ok = dte_get_vec(&p, &np, 1) == 0 && np == DTE_NX;
		else if (strcmp(key, "beta") == 0 && np)
			ok = dte_get_vec(&p, nm.fit.beta, DTE_NX) == 0;
		else if (strcmp(key, "se") == 0 && np)
			ok = dte_get_vec(&p, nm.fit.se, DTE_NX) == 0;
		else if (strcmp(key, "t") == 0 && np)
			ok = dte_get_vec(&p, nm.fit.t, DTE_NX) == 0;
		else if (strcmp(key, "pval") == 0 && np)
			ok = dte_get_vec(&p, nm.fit.pval, DTE_NX) == 0;
		else if (strcmp(key, "r") == 0 && np) {
			ok = dte_get_vec(&p, r, DTE_NX * DTE_NX) == 0;
			for (i = 0; ok && i < DTE_NX; i++)
				for (j = 0; j < DTE_NX; j++)
					nm.fit.r[i][j] = r[i * DTE_NX + j];
			for (i = 0; ok && i < DTE_NX; i++)
				ok = nm.fit.r[i][i] != 0;
		} else if (strcmp(key, "fit") == 0) {
			ok = dte_get_vec(&p, sc, 8) == 0;
			nm.fit.sse = sc[0]; nm.fit.sst = sc[1]; nm.fit.rmse = sc[2];
			nm.fit.r2 = sc[3]; nm.fit.r2_adj = sc[4]; nm.fit.f_stat = sc[5];
			nm.fit.f_p = sc[6]; nm.fit.cond = sc[7];
		} else if (strcmp(key, "model") == 0) {
			/* Counts must fit an int before the casts (found by fuzzing). */
			ok = dte_get_vec(&p, sc, 9) == 0 && sc[0] > 0 && sc[5] >= 0 && sc[5] <= 1e9 &&
			    sc[6] >= 0 && sc[6] <= 1e9;
			nm.window = sc[0]; nm.t_ref = sc[1]; nm.t80 = sc[2]; nm.t95 = sc[3];
			nm.cook_mean = sc[4];
			nm.cook_outliers = ok ? (int)sc[5] : 0;
			nm.n_discharges = ok ? (int)sc[6] : 0;
			nm.train_lo = sc[7]; nm.train_hi = sc[8];
		} else if (strcmp(key, "seed") == 0) {
			char *end;

			errno = 0;
			nm.seed = strtoull(p, &end, 10);
			ok = end != p && *end == '\0' && errno == 0;
		} else if (strcmp(key, "s_bin") == 0)
			ok = dte_get_vec(&p, nm.s_bin, DTE_NBINS) == 0;
		else if (strcmp(key, "n_bin") == 0)
			ok = dte_get_vec(&p, nm.n_bin, DTE_NBINS) == 0;
		else if (strcmp(key, "hist") == 0 && hrow < 0) {
			double v[2];

			ok = dte_get_vec(&p, v, 2) == 0 && v[0] >= 2 && v[0] <= 1e7 && v[1] > 0;
			if (ok) {
				dte_hist_alloc(&nm.hist, (int)v[0], v[1]);
				hrow = 0;
			}
		} else if (strcmp(key, "end") == 0)
			ok = hrow == nm.hist.n && hrow > 0;
		else if (strcmp(key, "vehicle") == 0 && nm.vehicle == NULL) {
			ok = p[0] == ' ' && p[1] != '\0';
			if (ok)
				nm.vehicle = xstrdup(p + 1);
		} else if (strcmp(key, "param") == 0) {
			/* "param NAME VALUE": a name, one space, the value (may be empty). */
			ok = p[0] == ' ' && p[1] != ' ' && strchr(p + 1, ' ') != NULL;
			if (ok)
				sb_printf(&set, "%s\n", p + 1);
		} else if (strcmp(key, "origin") == 0 && nm.origin == DTE_ORIGIN_UNKNOWN) {
			ok = 1;
			if (strcmp(p, " simulated") == 0)
				nm.origin = DTE_ORIGIN_SIMULATED;
			else if (strcmp(p, " logs") == 0)
				nm.origin = DTE_ORIGIN_LOGS;
			else
				ok = 0;
		} else if ((strcmp(key, "train_log") == 0 || strcmp(key, "history_log") == 0) &&
		    nm.origin == DTE_ORIGIN_LOGS) {
			ok = p[0] == ' ' && p[1] != '\0';
			if (ok)
				sb_printf(key[0] == 't' ? &tlogs : &hlogs, "%s\n", p + 1);
		} else if (strcmp(key, "vehicle_hash") == 0 && !have_vhash) {
			char *end;

			errno = 0;
			vhash = strtoull(p, &end, 16);
			ok = have_vhash = end != p && *end == '\0' && errno == 0;
		}
		if (!ok) {
			char shown[41];
			int k;

			/* Show the line, but never raw binary bytes. */
			for (k = 0; k < 40 && line[k] != '\0'; k++)
				shown[k] = line[k] >= 0x20 && line[k] < 0x7f ? line[k] : '?';
			shown[k] = '\0';
			ev_err_set(err, "%s:%d: malformed or unexpected line \"%s\" (expected "
			    "a dte model written by dte save)", path, lineno, shown);
			goto out;
		}
		seen |= strcmp(key, "end") == 0 ? 1 : strcmp(key, "model") == 0 ? 2 :
		    strcmp(key, "beta") == 0 ? 4 : strcmp(key, "fit") == 0 ? 8 : 0;
	}
	if (seen != 15) {
		ev_err_set(err, "%s: incomplete dte model (expected beta, fit, model, hist and "
		    "end lines)", path);
		goto out;
	}
	if ((nm.vehicle || set.s || have_vhash) && !(nm.vehicle && set.s && have_vhash)) {
		ev_err_set(err, "%s: incomplete vehicle record (expected vehicle, param and "
		    "vehicle_hash lines, or none of them)", path);
		goto out;
	}
	if (nm.origin == DTE_ORIGIN_LOGS && (tlogs.s == NULL || hlogs.s == NULL)) {
		ev_err_set(err, "%s: \"origin logs\" without its train_log and history_log "
		    "lines", path);
		goto out;
	}
	if (have_vhash && vehicle_hash(nm.vehicle, set.s, set.n) != vhash) {
		ev_err_set(err, "%s: the vehicle record does not match its vehicle_hash (edited "
		    "by hand?); delete the vehicle, param and vehicle_hash lines to load the "
		    "model with its vehicle unknown", path);
		goto out;
	}
	nm.settings = set.s;
	set.s = NULL;
	nm.train_logs = tlogs.s;
	nm.history_logs = hlogs.s;
	tlogs.s = hlogs.s = NULL;
	nm.fit.n = (int)nn;
	nm.fit.p = DTE_NX;
	nm.fit.df = nm.fit.n - nm.fit.p;
	nm.trained = 1;
	dte_model_free(m);
	*m = nm;
	memset(&nm, 0, sizeof nm);
	rc = 0;
out:
	dte_hist_free(&nm.hist);
	free(nm.vehicle);
	free(nm.settings);
	sb_free(&set);
	sb_free(&tlogs);
	sb_free(&hlogs);
	free(text);
	return rc;
}
