/* tabread.h — reading back the toolkit's tables.
 *
 * The format table.h writes: comment lines starting with '#', the last
 * comment line before the first row naming the columns ("# W L tau ..."),
 * then rows of whitespace-separated numbers; blank lines (gnuplot's block
 * separators) are skipped.  Several such tables concatenated (cat of
 * summary files) read as one when every column line is the same: a
 * comment line that comes right before a row after rows have been read
 * is taken as a column line again and must repeat the first one.  Every
 * field must be a finite decimal number (core/parse.h): a table never
 * holds a NaN.  Errors are HCT_ESYNTAX (HCT_EIO for an unreadable file)
 * with "FILE:LINE: what is wrong".
 */
#ifndef HCT_TABREAD_H
#define HCT_TABREAD_H

#include <stddef.h>
#include <stdio.h>

struct hct_tabread {
	size_t ncol, nrow;
	char **cols;     /* the column names */
	double *v;       /* nrow x ncol, row-major */
	long *line;      /* the line of each row in its file */
};

/* Read the table in path (or in f, named name in messages) into t, which
 * is empty on failure.  Release with hct_tabread_free(). */
int hct_tabread_file(const char *path, struct hct_tabread *t);
int hct_tabread_stream(FILE *f, const char *name, struct hct_tabread *t);
void hct_tabread_free(struct hct_tabread *t);

/* The index of the column called name, or -1 when there is none. */
long hct_tabread_col(const struct hct_tabread *t, const char *name);

/* The value of row i, column j. */
static inline double hct_tabread_at(const struct hct_tabread *t, size_t i, size_t j)
{
	return t->v[i * t->ncol + j];
}

#endif
