/*
 * Replays fuzz corpus files through a target: a TAP line per file. Without
 * arguments, replay-NAME replays $srcdir/tests/fuzz/corpus/NAME (as make check runs it).
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "fuzz.h"

int
main(int argc, char **argv)
{
	int i, n = 0;
	char *dflt[2] = { NULL, NULL };

	if (argc < 2) {
		const char *base = strrchr(argv[0], '/') ? strrchr(argv[0], '/') + 1 : argv[0];
		const char *top = getenv("srcdir") ? getenv("srcdir") : ".";

		/* libtool-free automake names the program replay-NAME (maybe .exe). */
		if (strncmp(base, "replay-", 7) == 0)
			base += 7;
		dflt[1] = malloc(strlen(top) + strlen(base) + 32);
		sprintf(dflt[1], "%s/tests/fuzz/corpus/%.*s", top, (int)strcspn(base, "."), base);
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
	/* An empty corpus replays nothing: that is a broken test, not a pass. */
	return n > 0 ? 0 : 1;
}
