/* A small thread pool: runs a task for every index, reports the lowest failing one. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cancel.h"
#include "dte.h"
#include "pool.h"
#include "progress.h"
#include "xalloc.h"

/* ------------------------------------------------------------ thread pool */

int
dte_threads(int threads)
{
	long n;

	if (threads > 0)
		return threads;
	n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

struct pool {
	size_t n;
	atomic_size_t next;
	pool_task_fn fn;
	void *ctx;
	pthread_mutex_t mu;
	int failed;
	size_t err_index;
	struct ev_err err;
};

struct worker {
	struct pool *p;
	int id;
};

static void *
pool_run(void *arg)
{
	struct worker *w = arg;
	struct pool *p = w->p;
	size_t i;

	while ((i = atomic_fetch_add(&p->next, 1)) < p->n) {
		struct ev_err e;

		if (ev_cancelled())
			break;
		if (p->fn(p->ctx, w->id, i, &e) == 0) {
			ev_progress_add(1);	/* the caller's phase, if it opened one */
		} else {
			pthread_mutex_lock(&p->mu);
			/* Report the lowest failing index: the same error for any thread count. */
			if (!p->failed || i < p->err_index) {
				p->failed = 1;
				p->err_index = i;
				p->err = e;
			}
			pthread_mutex_unlock(&p->mu);
		}
	}
	return NULL;
}

/* Runs fn for every index in [0, n) on nthreads workers; results go by index. */
int
pool_for(size_t n, int nthreads, pool_task_fn fn, void *ctx, struct ev_err *err)
{
	struct pool p;
	struct worker *w;
	pthread_t *th;
	int i, started = 0;

	memset(&p, 0, sizeof p);
	p.n = n;
	atomic_init(&p.next, 0);
	p.fn = fn;
	p.ctx = ctx;
	pthread_mutex_init(&p.mu, NULL);
	w = xcalloc((size_t)nthreads, sizeof *w);
	th = xcalloc((size_t)nthreads, sizeof *th);
	for (i = 0; i < nthreads; i++) {
		w[i].p = &p;
		w[i].id = i;
	}
	for (i = 1; i < nthreads; i++)
		if (pthread_create(&th[i], NULL, pool_run, &w[i]) == 0)
			started = i;
		else
			break;
	pool_run(&w[0]);
	for (i = 1; i <= started; i++)
		pthread_join(th[i], NULL);
	pthread_mutex_destroy(&p.mu);
	free(w);
	free(th);
	if (p.failed) {
		*err = p.err;
		return -1;
	}
	if (ev_cancelled())
		return ev_err_set(err, "interrupted");
	return 0;
}
