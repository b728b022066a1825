/* Whole-file reads and atomic writes. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fileio.h"
#include "xalloc.h"

char *
ev_read_file(const char *path, size_t *len, size_t maxlen, struct ev_err *err)
{
	struct stat st;
	char *buf;
	size_t n = 0, cap = 0;
	FILE *f;

	f = fopen(path, "rb");
	if (f == NULL)
		return ev_err_set(err, "%s: %s", path, strerror(errno)), NULL;
	if (fstat(fileno(f), &st) != 0)
		st.st_mode = 0;
	if (S_ISDIR(st.st_mode)) {
		fclose(f);
		return ev_err_set(err, "%s: is a directory", path), NULL;
	}
	/* A regular file over the cap is refused before reading a byte of it. */
	if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > maxlen) {
		fclose(f);
		return ev_err_set(err, "%s: file too large (over %zu bytes)", path, maxlen), NULL;
	}
	buf = NULL;
	for (;;) {
		size_t got;

		buf = xgrow(buf, &cap, n + 65536 + 1, 1);
		got = fread(buf + n, 1, cap - n - 1, f);
		n += got;
		if (n > maxlen) {
			free(buf);
			fclose(f);
			return ev_err_set(err, "%s: file too large (over %zu bytes)", path,
			    maxlen), NULL;
		}
		if (got == 0)
			break;
	}
	if (ferror(f)) {
		free(buf);
		fclose(f);
		return ev_err_set(err, "%s: read error", path), NULL;
	}
	fclose(f);
	buf[n] = '\0';
	if (len)
		*len = n;
	return buf;
}

int
ev_write_atomic(const char *path, const void *data, size_t len, struct ev_err *err)
{
	char *tmp = xasprintf("%s.tmp.%ld", path, (long)getpid());
	const char *p = data;
	int fd, saved;

	fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
	if (fd < 0) {
		ev_err_set(err, "%s: %s", path, strerror(errno));
		free(tmp);
		return -1;
	}
	while (len > 0) {
		ssize_t w = write(fd, p, len);

		if (w < 0) {
			if (errno == EINTR)
				continue;
			goto fail;
		}
		p += w;
		len -= (size_t)w;
	}
	if (fsync(fd) != 0 && errno != EINVAL)
		goto fail;
	if (close(fd) != 0) {
		fd = -1;
		goto fail;
	}
	fd = -1;
	if (rename(tmp, path) != 0)
		goto fail;
	free(tmp);
	return 0;
fail:
	saved = errno;
	if (fd >= 0)
		close(fd);
	unlink(tmp);
	free(tmp);
	return ev_err_set(err, "%s: %s", path, strerror(saved));
}
