/* Whole-file reads and atomic writes. */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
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
	/* A regular file's buffer is sized once (growing by doubling would copy it). */
	cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 2 : 65536 + 1;
	buf = xmalloc_large(cap);
	for (;;) {
		size_t got;

		if (cap - n - 1 == 0)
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

/* ---- atomic writes ---- */

#define ATOMIC_SLOTS 64

/* Temporaries in progress, for a signal handler to remove (each entry tmp\0dir\0). */
static char *volatile slots[ATOMIC_SLOTS];
static volatile sig_atomic_t dying;
static pthread_mutex_t slot_lock = PTHREAD_MUTEX_INITIALIZER;

static int
slot_take(char *names)
{
	int i;

	pthread_mutex_lock(&slot_lock);
	for (i = 0; i < ATOMIC_SLOTS && slots[i] != NULL; i++)
		;
	if (i < ATOMIC_SLOTS)
		slots[i] = names;
	pthread_mutex_unlock(&slot_lock);
	return i < ATOMIC_SLOTS ? i : -1;
}

static void
slot_drop(int i)
{
	char *p;

	if (i < 0)
		return;
	pthread_mutex_lock(&slot_lock);
	p = slots[i];
	slots[i] = NULL;
	pthread_mutex_unlock(&slot_lock);
	free(p);
}

void
ev_atomic_cleanup(void)
{
	int i;

	dying = 1;
	for (i = 0; i < ATOMIC_SLOTS; i++) {
		const char *t = slots[i];

		if (t != NULL) {
			unlink(t);
			if (t[strlen(t) + 1] != '\0')
				rmdir(t + strlen(t) + 1);
		}
	}
}

static char forced_name[13];

void
ev_atomic_test_name(const char *name)
{
	snprintf(forced_name, sizeof forced_name, "%s", name);
}

void
ev_atomic_resume(void)
{
	dying = 0;
}

/* 12 letters nobody can guess: the kernel's random bytes. */
static void
random_name(char out[13])
{
	static const char al[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
	unsigned char r[12];
	static unsigned long ctr;
	int i;

	if (forced_name[0] != '\0') {
		memcpy(out, forced_name, 13);
		forced_name[0] = '\0';
		return;
	}
	if (getrandom(r, sizeof r, GRND_NONBLOCK) != (ssize_t)sizeof r) {
		struct timespec ts;
		unsigned long x;

		clock_gettime(CLOCK_REALTIME, &ts);
		x = (unsigned long)ts.tv_nsec ^ ((unsigned long)getpid() << 20) ^ ++ctr * 2654435761u;
		for (i = 0; i < 12; i++, x = x * 6364136223846793005u + 1442695040888963407u)
			r[i] = (unsigned char)(x >> 33);
	}
	for (i = 0; i < 12; i++)
		out[i] = al[r[i] % (sizeof al - 1)];
	out[12] = '\0';
}

/* The mode a rewritten file keeps: its own, else what a new file would get. */
static mode_t
target_mode(const char *path)
{
	struct stat st;
	mode_t um;

	if (stat(path, &st) == 0 && S_ISREG(st.st_mode))
		return st.st_mode & 07777;
	um = umask(022);
	umask(um);
	return 0666 & ~um;
}

int
ev_atomic_open(struct ev_atomic *a, const char *path, int dir, struct ev_err *err)
{
	int tries, e = EEXIST, made = 0;
	char *real = NULL;

	memset(a, 0, sizeof *a);
	a->fd = -1;
	a->slot = -1;
	if (dying)
		return ev_err_set(err, "%s: not written (terminating)", path);
	/*
	 * The file is written beside and renamed over PATH: over a device, a FIFO or
	 * a socket (/dev/null, /dev/stdout, a named pipe) that would replace it with
	 * a regular file, and as root in /dev break the system. Refuse instead.
	 */
	{
		struct stat st;

		if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
			return ev_err_set(err, "%s: is a directory, not a file", path);
		if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
			return ev_err_set(err, "%s: not written: it is %s, and a file is written by "
			    "replacing it (give the name of a file)", path, S_ISFIFO(st.st_mode) ?
			    "a FIFO" : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" :
			    S_ISSOCK(st.st_mode) ? "a socket" : "not a regular file");
		/*
		 * A symbolic link (a dotfile kept elsewhere): written through to the file
		 * it names, the temporary beside that file, so the link stays a link.
		 * Only a link of our own: one planted by another user (in /tmp, say) would
		 * choose the file we overwrite. A link to nothing is refused: where it
		 * points may not be meant to exist.
		 */
		if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode)) {
			if (st.st_uid != geteuid())
				return ev_err_set(err, "%s: not written: a symbolic link of another "
				    "user (uid %lu) could choose what is overwritten; give the name of "
				    "the file", path, (unsigned long)st.st_uid);
			if ((real = realpath(path, NULL)) == NULL)
				return ev_err_set(err, "%s: not written: a symbolic link to %s (%s)",
				    path, "a missing file or folder", strerror(errno));
			path = real;
		}
	}
	for (tries = 0; tries < 100 && !made && e == EEXIST; tries++) {
		char r[13];

		random_name(r);
		free(a->tmp);
		free(a->dir);
		a->dir = NULL;
		if (dir) {
			a->dir = xasprintf("%s.tmp.%s", path, r);
			a->tmp = xasprintf("%s/out", a->dir);
			made = mkdir(a->dir, 0700) == 0;
		} else {
			a->tmp = xasprintf("%s.tmp.%s", path, r);
			a->fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
			    0600);
			made = a->fd >= 0;
		}
		e = made ? 0 : errno;
	}
	if (!made) {
		free(a->tmp);
		free(a->dir);
		a->tmp = a->dir = NULL;
		ev_err_set(err, "%s: %s", path, strerror(e));
		free(real);
		return -1;
	}
	{
		size_t lt = strlen(a->tmp), ld = a->dir ? strlen(a->dir) : 0;
		char *names = xmalloc(lt + ld + 2);

		memcpy(names, a->tmp, lt + 1);
		memcpy(names + lt + 1, a->dir ? a->dir : "", ld + 1);
		a->slot = slot_take(names);
		if (a->slot < 0)
			free(names);
	}
	a->path = xstrdup(path);
	free(real);
	return 0;
}

int
ev_atomic_write(struct ev_atomic *a, const void *data, size_t len, struct ev_err *err)
{
	const char *p = data;

	while (len > 0) {
		ssize_t w = write(a->fd, p, len);

		if (w < 0) {
			if (errno == EINTR)
				continue;
			return ev_err_set(err, "%s: %s", a->path, strerror(errno));
		}
		p += w;
		len -= (size_t)w;
	}
	return 0;
}

FILE *
ev_atomic_fopen(struct ev_atomic *a, const char *path, struct ev_err *err)
{
	if (ev_atomic_open(a, path, 0, err) != 0)
		return NULL;
	if ((a->f = fdopen(a->fd, "w")) == NULL) {
		ev_err_set(err, "%s: %s", path, strerror(errno));
		ev_atomic_abort(a);
		return NULL;
	}
	return a->f;
}

void
ev_atomic_abort(struct ev_atomic *a)
{
	if (a->f != NULL)
		fclose(a->f);
	else if (a->fd >= 0)
		close(a->fd);
	a->f = NULL;
	a->fd = -1;
	if (a->tmp != NULL)
		unlink(a->tmp);
	if (a->dir != NULL)
		rmdir(a->dir);
	slot_drop(a->slot);
	a->slot = -1;
	free(a->tmp);
	free(a->dir);
	free(a->path);
	a->tmp = a->dir = a->path = NULL;
}

int
ev_atomic_commit(struct ev_atomic *a, struct ev_err *err)
{
	int fd = a->fd, e = 0;

	if (fd < 0)	/* written by name (gnuplot, readline): opened to sync it */
		fd = open(a->tmp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
	if (fd < 0)
		e = errno;
	else {
		if (a->f != NULL && (fflush(a->f) != 0 || ferror(a->f)))
			e = errno ? errno : EIO;
		if (fchmod(fd, target_mode(a->path)) != 0 && e == 0)
			e = errno;
		if (fsync(fd) != 0 && errno != EINVAL && e == 0)
			e = errno;
		if ((a->f != NULL ? fclose(a->f) : close(fd)) != 0 && e == 0)
			e = errno;
	}
	a->f = NULL;
	a->fd = -1;
	if (e == 0 && dying)
		e = EINTR;
	if (e == 0 && rename(a->tmp, a->path) != 0)
		e = errno;
	if (e != 0) {
		ev_err_set(err, "%s: %s", a->path, e == EINTR ? "not written (terminating)" :
		    strerror(e));
		ev_atomic_abort(a);
		return -1;
	}
	if (a->dir != NULL)
		rmdir(a->dir);
	slot_drop(a->slot);
	free(a->tmp);
	free(a->dir);
	free(a->path);
	memset(a, 0, sizeof *a);
	a->fd = -1;
	a->slot = -1;
	return 0;
}

int
ev_write_atomic(const char *path, const void *data, size_t len, struct ev_err *err)
{
	struct ev_atomic a;

	if (ev_atomic_open(&a, path, 0, err) != 0)
		return -1;
	if (ev_atomic_write(&a, data, len, err) != 0) {
		ev_atomic_abort(&a);
		return -1;
	}
	return ev_atomic_commit(&a, err);
}

int
ev_check_regular(const char *path, struct ev_err *err)
{
	struct stat st;

	if (stat(path, &st) != 0)
		return ev_err_set(err, "%s: %s", path, strerror(errno));
	if (S_ISDIR(st.st_mode))
		return ev_err_set(err, "%s: is a directory, not a file", path);
	if (!S_ISREG(st.st_mode))
		return ev_err_set(err, "%s: not a regular file (%s)", path,
		    S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) ||
		    S_ISBLK(st.st_mode) ? "a device" : S_ISSOCK(st.st_mode) ? "a socket" :
		    "special");
	return 0;
}
