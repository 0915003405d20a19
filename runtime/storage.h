/* storage.h — the runtime's one allocator, and the size arithmetic of its matrices (internal).
 *
 * Every allocation of libportnet goes through pni_storage_alloc and every release through
 * pni_storage_free (tests/golden/runtime_alloc.sh fails on any other malloc, calloc, realloc
 * or free in runtime/), so that the test variant of the library can fail each one in turn. */
#ifndef PORTNET_STORAGE_H
#define PORTNET_STORAGE_H

#include <stddef.h>

/* rows * cols as a size, for matrix storage and offsets. */
static inline size_t count(int rows, int cols) { return (size_t)rows * (size_t)cols; }

/* Zeroed storage for n elements of size bytes. An empty request (n = 0) gives NULL and is
 * not a failure; a failed one (n * size overflowing included) gives NULL and sets *failed,
 * so a run of requests is checked once. */
void *pni_storage_alloc(size_t n, size_t size, int *failed);
/* Releases what pni_storage_alloc gave; NULL is allowed. */
void pni_storage_free(void *p);

#ifdef PNI_FAULT_INJECTION
/* Only in the fault-injection variant ($(BUILD)/libportnet_fault.a, compiled with
 * -DPNI_FAULT_INJECTION for tests/unit/test_faults.c, which defines these): the non-empty
 * requests are numbered from 1 in pni_storage_requests; request pni_storage_fail_at fails
 * (none when 0), and every later one too when pni_storage_fail_after is set;
 * pni_storage_live counts the blocks given and not yet released. Plain counters: the test
 * calls the runtime from one thread. The normal library has no such state. */
extern long pni_storage_requests, pni_storage_fail_at, pni_storage_live;
extern int pni_storage_fail_after;
#endif

#endif
