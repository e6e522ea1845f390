/* status.h — status codes and the error message of the last failure.
 *
 * Every library function that can fail returns an int status from
 * enum hct_status.  On failure it also leaves a formatted message (what
 * failed, with the numbers) that the caller reads with hct_errmsg(); the
 * library itself never prints, exits or aborts.  The message buffer is
 * thread-local, so concurrent solves do not overwrite each other's.
 */
#ifndef HCT_STATUS_H
#define HCT_STATUS_H

#include <stdarg.h>
#include <stddef.h>

/* One list generates the enum and the messages of hct_strerror(). */
#define HCT_STATUS_LIST(X)                                                \
	X(HCT_OK, "success")                                              \
	X(HCT_EINVAL, "invalid argument")                                 \
	X(HCT_EDOMAIN, "outside the model's admissible region")           \
	X(HCT_ENOCONV, "iteration did not converge")                      \
	X(HCT_ENOMEM, "out of memory")                                    \
	X(HCT_EIO, "input/output error")                                  \
	X(HCT_ESYNTAX, "malformed input file")                            \
	X(HCT_EUNSTABLE, "numerical instability")                         \
	X(HCT_EINTR, "interrupted")

enum hct_status {
#define HCT_STATUS_ENUM(name, msg) name,
	HCT_STATUS_LIST(HCT_STATUS_ENUM)
#undef HCT_STATUS_ENUM
	HCT_STATUS_COUNT
};

const char *hct_strerror(int status);
const char *hct_status_name(int status);

/* Record a message for status and return status, so that failures read
 * `return hct_error(HCT_EDOMAIN, "H_t = %g >= H_m = %g", ht, hm);`. */
int hct_error(int status, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
int hct_verror(int status, const char *fmt, va_list ap);

/* Prefix the current message with more context ("D = 6: " ...). */
int hct_error_prefix(int status, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* How a message names a number that is not finite, so that no "nan" or
 * "inf" ever reaches a user: "not a number", "positive infinity",
 * "negative infinity" ("finite" for any other x). */
const char *hct_nonfinite_name(double x);

/* The message of the last failure in this thread ("" if none). */
const char *hct_errmsg(void);
void hct_error_clear(void);

/* Longest message kept, with its terminator. */
#define HCT_ERRMSG_SIZE 1024

/* The failure of a parallel loop that one thread, going through it in
 * order, would have met first: the one at the lowest index `at` noted.
 * Threads note theirs (safe to call concurrently; the message is the
 * noting thread's); after the loop, hct_first_failure_status() gives its
 * status and makes its message the caller's. */
struct hct_first_failure {
	size_t at;
	int status;
	char msg[HCT_ERRMSG_SIZE];
};
void hct_first_failure_init(struct hct_first_failure *f);
void hct_first_failure_note(struct hct_first_failure *f, size_t at, int status);
int hct_first_failure_status(const struct hct_first_failure *f);

#endif
