/* Files: whole-file reads with a size cap, and atomic writes (temporary + rename). */
#ifndef EV_FILEIO_H
#define EV_FILEIO_H

#include <stddef.h>

#include "err.h"

/* Reads path whole (NUL-terminated); refuses files over maxlen bytes. */
char *ev_read_file(const char *path, size_t *len, size_t maxlen, struct ev_err *err);
/*
 * Writes data to path atomically: a temporary file in the same folder, fsync, then
 * rename. An interrupted write never leaves a half file over an existing one.
 */
int ev_write_atomic(const char *path, const void *data, size_t len, struct ev_err *err);

#endif
