/* fuzz_common.h — what every libFuzzer harness in tests/fuzz shares.
 *
 * A harness feeds one input to one reader of libhct, then checks the
 * reader's contract: a failure returns a status of enum hct_status and
 * leaves a message that is non-empty, NUL-terminated within
 * HCT_ERRMSG_SIZE and free of "nan"; success or failure, nothing is
 * leaked (LeakSanitizer runs with AddressSanitizer).  A broken contract
 * aborts, which libFuzzer reports as a crash with the input.
 */
#ifndef HCT_FUZZ_COMMON_H
#define HCT_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/status.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

#define FUZZ_FAIL(...)                                                      \
	do {                                                                \
		fprintf(stderr, "fuzz: %s:%d: ", __FILE__, __LINE__);       \
		fprintf(stderr, __VA_ARGS__);                               \
		fputc('\n', stderr);                                        \
		abort();                                                    \
	} while (0)

/* Does the n bytes at p contain "nan", in any case? */
static inline int fuzz_has_nan(const void *p, size_t n)
{
	const unsigned char *s = p;
	for (size_t k = 0; k + 3 <= n; k++)
		if ((s[k] | 0x20) == 'n' && (s[k + 1] | 0x20) == 'a' && (s[k + 2] | 0x20) == 'n')
			return 1;
	return 0;
}

/* The contract after a call that returned st on input (data, size).  A
 * message may quote the input, so "nan" in it is only an error when the
 * input has none. */
static inline void fuzz_check_status(int st, const void *data, size_t size)
{
	if (st < 0 || st >= HCT_STATUS_COUNT)
		FUZZ_FAIL("status %d outside enum hct_status", st);
	if (st == HCT_OK)
		return;
	const char *msg = hct_errmsg();
	if (!msg)
		FUZZ_FAIL("status %d (%s) without a message", st, hct_status_name(st));
	size_t n = strnlen(msg, HCT_ERRMSG_SIZE);
	if (n == HCT_ERRMSG_SIZE)
		FUZZ_FAIL("message not NUL-terminated within %d bytes", HCT_ERRMSG_SIZE);
	if (n == 0)
		FUZZ_FAIL("status %d (%s) with an empty message", st, hct_status_name(st));
	if (fuzz_has_nan(msg, n) && !fuzz_has_nan(data, size))
		FUZZ_FAIL("message with a NaN: %s", msg);
}

/* A reader's failure names the file it read (the message starts with
 * name, or holds it when another layer prefixed it); out of memory is
 * exempt. */
static inline void fuzz_check_names(int st, const char *name)
{
	if (st == HCT_OK || st == HCT_ENOMEM)
		return;
	if (!strstr(hct_errmsg(), name))
		FUZZ_FAIL("message without the file name %s: %s", name, hct_errmsg());
}

/* The input as a NUL-terminated string (malloc'ed; the caller frees). */
static inline char *fuzz_strdup(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1);
	if (!s)
		FUZZ_FAIL("out of memory for %zu bytes", size);
	if (size)
		memcpy(s, data, size);
	s[size] = '\0';
	return s;
}

/* A per-process temporary file for readers that take a path, written
 * afresh for each input and removed at exit.  Its name is made of digits
 * (the process id), so that a message naming it holds no "nan" of its
 * own. */
static char fuzz_tmp_path[64];

static inline void fuzz_tmp_remove(void)
{
	if (fuzz_tmp_path[0])
		unlink(fuzz_tmp_path);
}

static inline const char *fuzz_tmp_write(const uint8_t *data, size_t size)
{
	if (!fuzz_tmp_path[0]) {
		snprintf(fuzz_tmp_path, sizeof fuzz_tmp_path, "/tmp/hct-fuzz-%ld.in",
			 (long)getpid());
		atexit(fuzz_tmp_remove);
	}
	FILE *f = fopen(fuzz_tmp_path, "wb");
	if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0)
		FUZZ_FAIL("cannot write %s", fuzz_tmp_path);
	return fuzz_tmp_path;
}

#endif
