/* ini.h — the INI reader behind scene and parameter files.
 *
 * Format: "[section]" headers, "key = value" lines, '#' or ';' starting a
 * comment (at the start of a line or after blanks), blank lines ignored.
 * Keys outside a section, duplicate sections, duplicate keys and lines
 * that are neither are errors naming file and line.  A section that is
 * present but empty still counts as present: that is how a scene enables
 * a stage.  Readers mark the keys they take; hct_ini_check_unused()
 * then reports the first key nobody asked for (a typo, usually).
 * Every message reads "FILE:LINE: [section] key: what is wrong".
 */
#ifndef HCT_INI_H
#define HCT_INI_H

#include <stdbool.h>
#include <stddef.h>

#include "core/parse.h"

struct hct_ini;

int hct_ini_alloc(struct hct_ini **ini);
void hct_ini_free(struct hct_ini *ini);

int hct_ini_read_file(struct hct_ini *ini, const char *path);
int hct_ini_read_string(struct hct_ini *ini, const char *text, const char *name);

/* Apply "section.key=value" (a command-line -s): replaces the value if the
 * key exists, else adds it, creating the section if need be. */
int hct_ini_override(struct hct_ini *ini, const char *assignment);

bool hct_ini_has_section(const struct hct_ini *ini, const char *section);

/* Getters.  With found == NULL the key is required and its absence is an
 * error; otherwise *found says whether it was there and *out is left
 * untouched when it was not.  b (may be NULL) bounds the value. */
int hct_ini_get_double(struct hct_ini *ini, const char *section, const char *key,
		       const struct hct_bounds *b, double *out, bool *found);
int hct_ini_get_long(struct hct_ini *ini, const char *section, const char *key,
		     long lo, long hi, long *out, bool *found);
int hct_ini_get_string(struct hct_ini *ini, const char *section, const char *key,
		       const char **out, bool *found);
/* A value from a fixed set of words; *out is its index in choices
 * (a NULL-terminated list). */
int hct_ini_get_choice(struct hct_ini *ini, const char *section, const char *key,
		       const char *const *choices, int *out, bool *found);
int hct_ini_get_bool(struct hct_ini *ini, const char *section, const char *key,
		     bool *out, bool *found);

/* Errors about keys the getters accepted but whose values do not go
 * together (or with others): the message gets the getters' prefix,
 * "FILE:LINE: [section] key: " ("-s section.key: " for a command-line
 * value); with key == NULL it names the section's header line.  A key or
 * section that is absent is named with the first file and no line.
 * Returns st. */
int hct_ini_error(const struct hct_ini *ini, const char *section, const char *key, int st,
		  const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;
/* Where a key was given, for naming a second key in such a message:
 * "FILE:LINE", "-s" for a command-line value, "" when absent.  Returns
 * buf. */
const char *hct_ini_where(const struct hct_ini *ini, const char *section, const char *key,
			  char *buf, size_t size);

/* Every section must be one of known (NULL-terminated). */
int hct_ini_check_sections(const struct hct_ini *ini, const char *const *known);
/* Every key must have been read by a getter. */
int hct_ini_check_unused(const struct hct_ini *ini);

#endif
