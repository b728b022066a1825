/*
 * A figure saved as a gnuplot script with its data beside it (plot ... to FILE.gp),
 * so it can be restyled and re-rendered without evbench: each inline datablock
 * ($name << EOD ... EOD) becomes a file STEM-name.dat in the script's folder, and
 * the script reads it by that relative name.
 */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "plotscript.h"

struct block {
	char *name;
	struct ev_strbuf data;
};

/* "dir/fig.gp" -> "fig" (the stem data files are named after). */
static char *
stem_of(const char *path)
{
	const char *base = strrchr(path, '/');
	size_t n;

	base = base != NULL ? base + 1 : path;
	n = strlen(base);
	if (n > 3 && strcmp(base + n - 3, ".gp") == 0)
		n -= 3;
	return xasprintf("%.*s", (int)n, base);
}

/* The folder part of path with its slash ("dir/"), or "". */
static char *
dir_of(const char *path)
{
	const char *slash = strrchr(path, '/');

	return slash != NULL ? xasprintf("%.*s", (int)(slash - path + 1), path) : xstrdup("");
}

static int
find_block(const struct block *bl, size_t nb, const char *name, size_t len)
{
	size_t i;

	for (i = 0; i < nb; i++)
		if (strlen(bl[i].name) == len && strncmp(bl[i].name, name, len) == 0)
			return (int)i;
	return -1;
}

/*
 * Copies a script line, each $name of a known block (outside quoted strings)
 * replaced by the quoted name of its data file.
 */
static void
copy_line(struct ev_strbuf *out, const char *line, size_t len, const struct block *bl,
    size_t nb, const char *stem)
{
	char quote = 0;
	size_t i = 0;

	while (i < len) {
		char c = line[i];

		if (quote == '"' && c == '\\' && i + 1 < len) {
			sb_append(out, line + i, 2);	/* an escape: the next byte is text */
			i += 2;
			continue;
		}
		if (quote) {
			if (c == quote)
				quote = 0;
		} else if (c == '\'' || c == '"')
			quote = c;
		else if (c == '$' && i + 1 < len &&
		    (isalpha((unsigned char)line[i + 1]) || line[i + 1] == '_')) {
			size_t k = i + 1;
			int bi;

			while (k < len && (isalnum((unsigned char)line[k]) || line[k] == '_'))
				k++;
			if ((bi = find_block(bl, nb, line + i + 1, k - i - 1)) >= 0) {
				char *f = xasprintf("%s-%s.dat", stem, bl[bi].name);

				ps_quote(out, f);
				free(f);
				i = k;
				continue;
			}
		}
		sb_append(out, line + i, 1);
		i++;
	}
}

/* The end of the line at p: its newline, or the end of the text. */
static const char *
line_end(const char *p)
{
	const char *eol = strchr(p, '\n');

	return eol != NULL ? eol : p + strlen(p);
}

int
ps_save(const char *body, const char *path, const char *what, struct ev_strbuf *wrote,
    struct ev_err *err)
{
	struct block *bl = NULL;
	size_t nb = 0, i;
	struct ev_strbuf script = { 0 };
	const char *p, *eol;
	char *stem = stem_of(path), *dir = dir_of(path);
	int rc = 0;

	if (ps_has_ctrl(path)) {
		free(stem);
		free(dir);
		return ev_err_set(err, "the file name holds control characters; refused");
	}
	/* First pass: the datablocks. */
	for (p = body; *p; p = *eol ? eol + 1 : eol) {
		size_t len;

		eol = line_end(p);
		len = (size_t)(eol - p);
		if (len > 8 && p[0] == '$' && strncmp(eol - 7, " << EOD", 7) == 0) {
			bl = xrealloc(bl, (nb + 1) * sizeof *bl);
			bl[nb].name = xasprintf("%.*s", (int)(len - 8), p + 1);
			memset(&bl[nb].data, 0, sizeof bl[nb].data);
			sb_append(&bl[nb].data, "", 0);
			for (p = *eol ? eol + 1 : eol; *p; p = *eol ? eol + 1 : eol) {
				eol = line_end(p);
				if (eol - p == 3 && strncmp(p, "EOD", 3) == 0)
					break;
				sb_append(&bl[nb].data, p, (size_t)(eol - p));
				sb_append(&bl[nb].data, "\n", 1);
			}
			nb++;
			if (*eol == '\0')
				break;
		}
	}
	sb_printf(&script, "# %s, written by evbench with its data beside it:\n", what);
	for (i = 0; i < nb; i++)
		sb_printf(&script, "#   %s-%s.dat\n", stem, bl[i].name);
	sb_printf(&script, "# Run it from this folder, in a window:  gnuplot -persist %s.gp\n"
	    "# or into a file:  gnuplot -e \"set terminal pngcairo size 900,600 noenhanced; "
	    "set output '%s.png'\" %s.gp\n", stem, stem, stem);
	/* Second pass: the script without the blocks, reading the files instead. */
	for (p = body; *p; p = *eol ? eol + 1 : eol) {
		size_t len;

		eol = line_end(p);
		len = (size_t)(eol - p);
		if (len > 8 && p[0] == '$' && strncmp(eol - 7, " << EOD", 7) == 0) {
			while (*eol && !(eol - p == 3 && strncmp(p, "EOD", 3) == 0)) {
				p = eol + 1;
				eol = line_end(p);
			}
			continue;
		}
		copy_line(&script, p, len, bl, nb, stem);
		sb_append(&script, "\n", 1);
	}
	for (i = 0; i < nb && rc == 0; i++) {
		char *f = xasprintf("%s%s-%s.dat", dir, stem, bl[i].name);

		rc = ev_write_atomic(f, bl[i].data.s, bl[i].data.n, err);
		if (rc == 0)
			sb_printf(wrote, "%s%s", wrote->n ? ", " : "", f);
		free(f);
	}
	if (rc == 0 && (rc = ev_write_atomic(path, script.s, script.n, err)) == 0) {
		char *was = wrote->n ? xasprintf(" (data: %s)", wrote->s) : xstrdup("");

		wrote->n = 0;
		sb_printf(wrote, "%s%s", path, was);
		free(was);
	}
	for (i = 0; i < nb; i++) {
		free(bl[i].name);
		sb_free(&bl[i].data);
	}
	free(bl);
	sb_free(&script);
	free(stem);
	free(dir);
	return rc;
}
