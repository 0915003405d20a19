/* storage.h — the allocation helpers the runtime's workspaces share (internal). */
#ifndef PORTNET_STORAGE_H
#define PORTNET_STORAGE_H

#include <stdlib.h>

/* rows * cols as a size, for matrix storage and offsets. */
static inline size_t count(int rows, int cols) { return (size_t)rows * (size_t)cols; }

/* Zeroed storage that does not count an empty request (NULL) as a failure; a failed one
 * sets *failed, so a run of requests is checked once. */
static inline void *take(size_t n, size_t size, int *failed)
{
	if (n == 0)
		return NULL;
	void *p = calloc(n, size);
	*failed |= p == NULL;
	return p;
}

#endif
