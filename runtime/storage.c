/* storage.c — the runtime's one allocator (storage.h): zeroed blocks through calloc, and in
 * the test variant (-DPNI_FAULT_INJECTION) the hook that fails a chosen request. */
#include "storage.h"

#include <stdlib.h>

#ifdef PNI_FAULT_INJECTION
/* Whether this request is the one to fail (or after it, in the persistent mode). */
static int injected_failure(void)
{
	pni_storage_requests++;
	return pni_storage_fail_at > 0
	       && (pni_storage_requests == pni_storage_fail_at
	           || (pni_storage_fail_after && pni_storage_requests > pni_storage_fail_at));
}
#endif

void *pni_storage_alloc(size_t n, size_t size, int *failed)
{
	if (n == 0)
		return NULL;
#ifdef PNI_FAULT_INJECTION
	if (injected_failure()) {
		*failed = 1;
		return NULL;
	}
#endif
	void *p = calloc(n, size);
	*failed |= p == NULL;
#ifdef PNI_FAULT_INJECTION
	pni_storage_live += p != NULL;
#endif
	return p;
}

void pni_storage_free(void *p)
{
#ifdef PNI_FAULT_INJECTION
	pni_storage_live -= p != NULL;
#endif
	free(p);
}
