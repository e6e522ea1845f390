/* mem.c — arrays allocated or resized with checked sizes (mem.h). */
#include "core/mem.h"
#include "core/status.h"

#include <stdint.h>
#include <stdlib.h>

/* Contract in mem.h. */
bool hct_mem_mul(size_t a, size_t b, size_t *r)
{
	if (b && a > SIZE_MAX / b)
		return false;
	*r = a * b;
	return true;
}

/* Contract in mem.h. */
int hct_mem_alloc_array(void **p, size_t n, size_t size, const char *what)
{
	*p = NULL;
	return hct_mem_resize(p, n, size, what);
}

/* Contract in mem.h. */
int hct_mem_resize(void **p, size_t n, size_t size, const char *what)
{
	size_t bytes;
	void *q = hct_mem_mul(n ? n : 1, size, &bytes) ? realloc(*p, bytes) : NULL;
	if (!q)
		return hct_error(HCT_ENOMEM, "out of memory for %s (%zu elements)", what, n);
	*p = q;
	return HCT_OK;
}
