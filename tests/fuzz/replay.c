/* Replays fuzz corpus files through a target: a TAP line per file. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "fuzz.h"

int
main(int argc, char **argv)
{
	char *dflt[2] = { NULL, NULL };
	int i, n = 0;

	/*
	 * Without arguments (as make check runs it), replay-NAME replays
	 * $srcdir/tests/fuzz/corpus/NAME.
	 */
	if (argc == 1) {
		const char *base = strrchr(argv[0], '/'), *src = getenv("srcdir");

		base = base ? base + 1 : argv[0];
		if (strncmp(base, "replay-", 7) != 0) {
			printf("not ok 1 - cannot tell the corpus from the name %s\n1..1\n", base);
			return 1;
		}
		dflt[1] = malloc(strlen(src ? src : ".") + strlen(base) + 32);
		sprintf(dflt[1], "%s/tests/fuzz/corpus/%s", src ? src : ".", base + 7);
		argv = dflt;
		argc = 2;
	}
	for (i = 1; i < argc; i++) {
		struct dirent **ents;
		int k, m = scandir(argv[i], &ents, NULL, alphasort);

		if (m < 0) {
			printf("not ok %d - cannot read %s\n", ++n, argv[i]);
			continue;
		}
		for (k = 0; k < m; k++) {
			char *path;
			struct ev_err err;
			size_t len;
			char *data;

			if (ents[k]->d_name[0] == '.') {
				free(ents[k]);
				continue;
			}
			path = malloc(strlen(argv[i]) + strlen(ents[k]->d_name) + 2);
			sprintf(path, "%s/%s", argv[i], ents[k]->d_name);
			data = ev_read_file(path, &len, 1 << 24, &err);
			if (data == NULL)
				printf("not ok %d - %s\n", ++n, err.msg);
			else {
				LLVMFuzzerTestOneInput((const uint8_t *)data, len);
				printf("ok %d - replayed %s\n", ++n, ents[k]->d_name);
			}
			free(data);
			free(path);
			free(ents[k]);
		}
		free(ents);
	}
	printf("1..%d\n", n);
	free(dflt[1]);
	return n > 0 ? 0 : 1;
}
