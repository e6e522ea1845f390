/* mem.h — arrays resized in place with a library error on failure. */
#ifndef HCT_MEM_H
#define HCT_MEM_H

#include <stddef.h>

/* *p = realloc(*p, n * size); *p is left as it was and HCT_ENOMEM
 * returned (naming what) when that fails or n * size overflows. */
int hct_mem_resize(void **p, size_t n, size_t size, const char *what);

#endif
