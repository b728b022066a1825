/*
 * Replays fuzz corpus files through a target: a TAP line per file, that it ran
 * without a crash, and where the corpus folder DIR has a DIR.expect file, a second
 * line per file named there: that the loader accepted or refused it as expected.
 * DIR.expect lines: "FILE accepted", or "FILE refused [TEXT the message contains]".
 */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "fuzz.h"
#include "xalloc.h"

static int told;		/* the target told an outcome for this input */
static char *refusal;		/* its loader's message, NULL when accepted */
static int failures;

void
fuzz_outcome(const char *msg)
{
	told = 1;
	free(refusal);
	refusal = msg ? xstrdup(msg) : NULL;
}

/* The expectation for FILE in the .expect text, or NULL: "accepted" / "refused ...". */
static const char *
expectation(char *text, const char *file, char **line_end)
{
	size_t n = strlen(file);
	char *p;

	for (p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL) {
		if (strncmp(p, file, n) == 0 && p[n] == ' ') {
			*line_end = strchr(p, '\n');
			return p + n + 1;
		}
	}
	return NULL;
}

/* One TAP line: the outcome of FILE against its expectation WANT. */
static void
check_outcome(int n, const char *file, const char *want, size_t wlen)
{
	char w[512];
	int pass;

	snprintf(w, sizeof w, "%.*s", (int)wlen, want);
	if (strcmp(w, "accepted") == 0)
		pass = told && refusal == NULL;
	else if (strncmp(w, "refused", 7) == 0 && (w[7] == '\0' || w[7] == ' '))
		pass = told && refusal && strstr(refusal, w[7] ? w + 8 : "");
	else {
		printf("not ok %d - %s: bad expectation \"%s\"\n", n, file, w);
		failures++;
		return;
	}
	printf("%sok %d - %s: %s\n", pass ? "" : "not ", n, file, w);
	failures += !pass;
	if (!pass)
		printf("#   outcome: %s\n", !told ? "(the target told none)" :
		    refusal ? refusal : "accepted");
}

static int
replay_dir(const char *dir, int n)
{
	struct dirent **ents;
	struct ev_err err;
	char *epath = xasprintf("%s.expect", dir), *expect;
	size_t elen;
	int k, m = scandir(dir, &ents, NULL, alphasort);

	if (m < 0) {
		printf("not ok %d - cannot read %s\n", ++n, dir);
		failures++;
		free(epath);
		return n;
	}
	expect = ev_read_file(epath, &elen, 1 << 20, &err);
	for (k = 0; k < m; k++) {
		char *path, *data, *end = NULL;
		const char *want;
		size_t len;

		if (ents[k]->d_name[0] == '.') {
			free(ents[k]);
			continue;
		}
		path = xasprintf("%s/%s", dir, ents[k]->d_name);
		data = ev_read_file(path, &len, 1 << 24, &err);
		if (data == NULL) {
			printf("not ok %d - %s\n", ++n, err.msg);
			failures++;
		} else {
			told = 0;
			LLVMFuzzerTestOneInput((const uint8_t *)data, len);
			printf("ok %d - replayed %s\n", ++n, ents[k]->d_name);
			want = expect ? expectation(expect, ents[k]->d_name, &end) : NULL;
			if (want != NULL)
				check_outcome(++n, ents[k]->d_name, want,
				    end ? (size_t)(end - want) : strlen(want));
			else if (told)
				printf("#   %s: %s (not in %s)\n", ents[k]->d_name,
				    refusal ? refusal : "accepted", epath);
		}
		free(data);
		free(path);
		free(ents[k]);
	}
	free(ents);
	free(expect);
	free(epath);
	return n;
}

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
		dflt[1] = xasprintf("%s/tests/fuzz/corpus/%s", src ? src : ".", base + 7);
		argv = dflt;
		argc = 2;
	}
	for (i = 1; i < argc; i++)
		n = replay_dir(argv[i], n);
	printf("1..%d\n", n);
	free(dflt[1]);
	free(refusal);
	return n > 0 && failures == 0 ? 0 : 1;
}
