/* mem.h — arrays allocated or resized with a library error on failure,
 * and the overflow-checked size of an array. */
#ifndef HCT_MEM_H
#define HCT_MEM_H

#include <stdbool.h>
#include <stddef.h>

/* *r = a * b; false (and *r untouched) when the product does not fit a
 * size_t. */
bool hct_mem_mul(size_t a, size_t b, size_t *r);

/* *p = malloc(n * size) (one element when n is 0); *p is NULL and
 * HCT_ENOMEM returned (naming what) when that fails or n * size
 * overflows. */
int hct_mem_alloc_array(void **p, size_t n, size_t size, const char *what);

/* *p = realloc(*p, n * size); *p is left as it was and HCT_ENOMEM
 * returned (naming what) when that fails or n * size overflows. */
int hct_mem_resize(void **p, size_t n, size_t size, const char *what);

#endif
