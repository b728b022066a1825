/*
 * Fuzz target: the gnuplot string writer (ps_quote). For any text the output is one
 * single-quoted gnuplot string: it starts and ends with a quote, every quote inside
 * is doubled, it holds no control byte (so no line break can start a new gnuplot
 * command), and reading it back gives the text with control bytes as spaces.
 * Inside single quotes gnuplot substitutes nothing (no `command`, no @macro).
 */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "plotscript.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *in = malloc(size + 1);
	struct ev_strbuf b = { 0 };
	size_t i, j;

	if (in == NULL)
		abort();
	memcpy(in, data, size);
	in[size] = '\0';	/* the text up to its first NUL, as C strings are */
	ps_quote(&b, in);
	if (b.n < 2 || b.s[0] != '\'' || b.s[b.n - 1] != '\'')
		abort();
	for (i = 1, j = 0; i + 1 < b.n; i++, j++) {
		unsigned char c = (unsigned char)b.s[i];

		if (c < 0x20 || c == 0x7f)
			abort();
		if (c == '\'') {
			if (b.s[i + 1] != '\'' || i + 2 >= b.n + 1)
				abort();	/* a lone quote would end the string */
			i++;
		}
		/* Read back: the same byte, or a space for a control byte. */
		{
			unsigned char o = (unsigned char)in[j];

			if (o < 0x20 || o == 0x7f ? c != ' ' : c != o)
				abort();
		}
	}
	if (in[j] != '\0')
		abort();
	fuzz_tell(0, NULL);
	sb_free(&b);
	free(in);
	return 0;
}
