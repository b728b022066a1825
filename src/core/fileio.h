/* Files: whole-file reads with a size cap, and atomic writes (temporary + rename). */
#ifndef EV_FILEIO_H
#define EV_FILEIO_H

#include <stddef.h>
#include <stdio.h>

#include "err.h"

/* Reads path whole (NUL-terminated); refuses files over maxlen bytes. */
char *ev_read_file(const char *path, size_t *len, size_t maxlen, struct ev_err *err);
/*
 * Writes data to path atomically: a temporary file in the same folder, fsync, then
 * rename. An interrupted write never leaves a half file over an existing one.
 */
int ev_write_atomic(const char *path, const void *data, size_t len, struct ev_err *err);

/*
 * A file being written atomically, piece by piece. The temporary ("PATH.tmp." and
 * 12 random letters, beside PATH so that rename is atomic) is created exclusively
 * (O_EXCL|O_NOFOLLOW, mode 0600): a file or symlink planted at its name makes
 * creation fail instead of redirecting the write. On commit it gets PATH's
 * permission bits (or 0666 less the umask for a new file), is flushed to disk and
 * renamed over PATH. With dir set, the temporary is a private folder (0700) and
 * tmp a file inside it, for another program (gnuplot) to write by name.
 */
struct ev_atomic {
	int fd;		/* -1 with dir */
	char *path;	/* the target */
	char *tmp;	/* the temporary file */
	char *dir;	/* the private folder holding tmp, or NULL */
	int slot;	/* in the table ev_atomic_cleanup() empties */
	FILE *f;	/* from ev_atomic_fopen, closed by commit or abort */
};
int ev_atomic_open(struct ev_atomic *a, const char *path, int dir, struct ev_err *err);
/* ev_atomic_open for writing through stdio; NULL on failure. */
FILE *ev_atomic_fopen(struct ev_atomic *a, const char *path, struct ev_err *err);
int ev_atomic_write(struct ev_atomic *a, const void *data, size_t len, struct ev_err *err);
/* Renames the temporary over the target; on failure (or cleanup) nothing changes. */
int ev_atomic_commit(struct ev_atomic *a, struct ev_err *err);
void ev_atomic_abort(struct ev_atomic *a);
/*
 * For a fatal signal's handler (async-signal-safe): removes every temporary still
 * open and makes later commits fail, so the targets stay absent or complete.
 */
void ev_atomic_cleanup(void);
/* After the command a signal stopped has returned: new atomic writes (history) again. */
void ev_atomic_resume(void);
/* Tests only: the next temporary name is PATH.tmp.name (12 letters), once. */
void ev_atomic_test_name(const char *name);
/* Refuses a directory, FIFO or device where a file to read is expected. */
int ev_check_regular(const char *path, struct ev_err *err);

#endif
