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
	int i, n = 0;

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
	return 0;
}
