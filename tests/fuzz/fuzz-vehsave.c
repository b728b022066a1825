/*
 * Fuzz target: the vehicle save round trip for text values. Whatever text a string
 * parameter (motor_map) holds, the saved line "set motor_map VALUE" (VALUE from
 * params_format_alloc, as vehicle save writes it) is one command of three words
 * whose value is exactly the text: no quote, ';', '#' or backslash can cut it off
 * or smuggle in a second command. Texts a command line cannot hold (NUL, newline)
 * are skipped.
 */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "lex.h"
#include "params.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct ev_params p;
	static int ready;
	struct lex_line l;
	struct ev_err err;
	char *in, *v, *line;

	if (memchr(data, '\0', size) || memchr(data, '\n', size) || memchr(data, '\r', size))
		return fuzz_tell(0, NULL), 0;
	if (!ready) {
		params_init(&p);
		ready = 1;
	}
	in = malloc(size + 1);
	if (in == NULL)
		abort();
	memcpy(in, data, size);
	in[size] = '\0';
	if (params_set(&p, P_MOTOR_MAP, in, NULL, &err) != 0)
		abort();
	v = params_format_alloc(&p, P_MOTOR_MAP, 1);
	line = malloc(strlen(v) + 32);
	if (line == NULL)
		abort();
	strcpy(line, "set motor_map ");
	strcat(line, v);
	if (lex_split(line, &l, &err) != 0)
		abort();	/* what save writes always parses */
	if (l.ncmds != 1 || l.cmds[0].argc != 3 || strcmp(l.cmds[0].argv[2], in) != 0)
		abort();	/* one command, the value exactly */
	fuzz_tell(0, NULL);
	lex_free(&l);
	free(line);
	free(v);
	free(in);
	return 0;
}
