/* mem.c — arrays resized in place (mem.h). */
#include "core/mem.h"
#include "core/status.h"

#include <stdint.h>
#include <stdlib.h>

/* Contract in mem.h. */
int hct_mem_resize(void **p, size_t n, size_t size, const char *what)
{
	void *q = size && n > SIZE_MAX / size ? NULL : realloc(*p, (n ? n : 1) * size);
	if (!q)
		return hct_error(HCT_ENOMEM, "out of memory for %s (%zu elements)", what, n);
	*p = q;
	return HCT_OK;
}
