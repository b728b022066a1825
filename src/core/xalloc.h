/* Allocation wrappers that abort on out-of-memory (as tmux and htop do). */
#ifndef EV_XALLOC_H
#define EV_XALLOC_H

#include <stddef.h>

void *xmalloc(size_t n);
/*
 * xmalloc for a large array about to be filled: asks the kernel for transparent
 * huge pages (one page fault per 2 MiB instead of per 4 kiB; on the build machine
 * faulting fresh memory in costs more than parsing a CSV). Freed with free().
 */
void *xmalloc_large(size_t n);
void *xcalloc(size_t n, size_t size);
void *xrealloc(void *p, size_t n);
/* Grows an array of *cap elements of size sz so that it holds at least need. */
void *xgrow(void *p, size_t *cap, size_t need, size_t sz);
char *xstrdup(const char *s);
char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* A growing string buffer (for building file contents and messages). */
struct ev_strbuf {
	char *s;
	size_t n, cap;
};
void sb_printf(struct ev_strbuf *b, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void sb_append(struct ev_strbuf *b, const char *s, size_t n);
void sb_free(struct ev_strbuf *b);

#endif
