/* Fuzz target: the command tokenizer, line continuation and re-quoting. */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "lex.h"
#include "xalloc.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s = xmalloc(size + 1);
	struct lex_line l;
	struct ev_err err;
	int i, j;

	memcpy(s, data, size);
	s[size] = '\0';
	(void)lex_continues(s);
	if (fuzz_tell(lex_split(s, &l, &err), &err) == 0) {
		/* Re-quoted text must tokenize back to the same words. */
		for (i = 0; i < l.ncmds; i++) {
			struct lex_line back;

			if (lex_split(l.cmds[i].text, &back, &err) != 0 || back.ncmds != 1 ||
			    back.cmds[0].argc != l.cmds[i].argc)
				abort();
			for (j = 0; j < back.cmds[0].argc; j++)
				if (strcmp(back.cmds[0].argv[j], l.cmds[i].argv[j]) != 0)
					abort();
			lex_free(&back);
		}
		lex_free(&l);
	}
	free(s);
	return 0;
}
