/* Reading `set`-only preset scripts into a parameter set (for core-only callers). */
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "lex.h"
#include "preset.h"

int
params_load_preset(struct ev_params *p, const char *path, struct ev_err *err)
{
	char *text = ev_read_file(path, NULL, 1 << 20, err), *line, *next;
	int lineno = 0, rc = 0;

	if (text == NULL)
		return -1;
	for (line = text; line != NULL && rc == 0; line = next) {
		struct lex_line l;
		int i, id;

		/* Line by line (not strtok: blank lines must still count). */
		next = strchr(line, '\n');
		if (next != NULL)
			*next++ = '\0';
		lineno++;
		if (lex_split(line, &l, err) != 0) {
			ev_err_prefix(err, "%s:%d", path, lineno);
			rc = -1;
			break;
		}
		for (i = 0; i < l.ncmds && rc == 0; i++) {
			struct lex_cmd *c = &l.cmds[i];

			if (strcmp(c->argv[0], "set") != 0 || c->argc < 3 || c->argc > 4)
				rc = ev_err_set(err, "%s:%d: expected set NAME VALUE [UNIT]", path,
				    lineno);
			else if ((id = param_find(c->argv[1])) < 0)
				rc = ev_err_set(err, "%s:%d: unknown parameter \"%s\"", path, lineno,
				    c->argv[1]);
			else if (params_set(p, id, c->argv[2], c->argc > 3 ? c->argv[3] : NULL,
			    err) != 0) {
				ev_err_prefix(err, "%s:%d", path, lineno);
				rc = -1;
			}
		}
		lex_free(&l);
	}
	free(text);
	return rc;
}
