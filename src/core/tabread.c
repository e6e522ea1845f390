/* tabread.c — the toolkit's tables read back (tabread.h). */
#include "core/tabread.h"
#include "core/mem.h"
#include "core/parse.h"
#include "core/status.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

static const char *const BLANKS = " \t\r\n\v\f";

void hct_tabread_free(struct hct_tabread *t)
{
	for (size_t j = 0; t->cols && j < t->ncol; j++)
		free(t->cols[j]);
	free(t->cols);
	free(t->v);
	free(t->line);
	*t = (struct hct_tabread){0};
}

long hct_tabread_col(const struct hct_tabread *t, const char *name)
{
	for (size_t j = 0; j < t->ncol; j++)
		if (strcmp(t->cols[j], name) == 0)
			return (long)j;
	return -1;
}

/* The names of a column line "# a b c" into t->cols. */
static int set_columns(struct hct_tabread *t, char *hdr, const char *name, long line)
{
	size_t n = 0, cap = 0;
	for (char *tok = strtok(hdr + 1, BLANKS); tok; tok = strtok(NULL, BLANKS)) {
		int st;
		for (size_t j = 0; j < n; j++)
			if (strcmp(t->cols[j], tok) == 0)
				return hct_error(HCT_ESYNTAX, "%s:%ld: column '%s' named twice in the "
						 "column line", name, line, tok);
		if (n == cap) {
			cap = cap ? 2 * cap : 16;
			if ((st = hct_mem_resize((void **)&t->cols, cap, sizeof *t->cols,
						 "the column names")))
				return st;
		}
		if (!(t->cols[n] = strdup(tok)))
			return hct_error(HCT_ENOMEM, "no memory for the column names");
		t->ncol = ++n;
	}
	if (n == 0)
		return hct_error(HCT_ESYNTAX, "%s:%ld: the comment line before the first row names "
				 "no columns", name, line);
	return HCT_OK;
}

/* Is the column line hdr (a later table's, when tables are concatenated)
 * the same as the first one? */
static int same_columns(const struct hct_tabread *t, char *hdr)
{
	size_t j = 0;
	for (char *tok = strtok(hdr + 1, BLANKS); tok; tok = strtok(NULL, BLANKS), j++)
		if (j >= t->ncol || strcmp(tok, t->cols[j]) != 0)
			return 0;
	return j == t->ncol;
}

static int add_row(struct hct_tabread *t, char *s, const char *name, long line, size_t *cap)
{
	size_t j = 0;
	int st;
	if (t->nrow == *cap) {
		size_t c = *cap ? 2 * *cap : 64, nv;
		if (!hct_mem_mul(c, t->ncol, &nv))
			return hct_error(HCT_ENOMEM, "%s: too many rows", name);
		if ((st = hct_mem_resize((void **)&t->v, nv, sizeof *t->v, "the table's rows")) ||
		    (st = hct_mem_resize((void **)&t->line, c, sizeof *t->line, "the table's rows")))
			return st;
		*cap = c;
	}
	double *row = t->v + t->nrow * t->ncol;
	for (char *tok = strtok(s, BLANKS); tok; tok = strtok(NULL, BLANKS), j++) {
		if (j >= t->ncol)
			return hct_error(HCT_ESYNTAX, "%s:%ld: more than the %zu fields the column "
					 "line names", name, line, t->ncol);
		if (hct_parse_double(tok, &row[j]))
			return hct_error_prefix(HCT_ESYNTAX, "%s:%ld: column %s: ", name, line,
						t->cols[j]);
	}
	if (j < t->ncol)
		return hct_error(HCT_ESYNTAX, "%s:%ld: %zu fields, but the column line names %zu",
				 name, line, j, t->ncol);
	t->line[t->nrow++] = line;
	return HCT_OK;
}

int hct_tabread_stream(FILE *f, const char *name, struct hct_tabread *t)
{
	char *buf = NULL, *hdr = NULL;
	size_t size = 0, cap = 0;
	long line = 0, hdr_line = 0, first_hdr = 0;
	ssize_t len;
	int st = HCT_OK;

	*t = (struct hct_tabread){0};
	while ((len = getline(&buf, &size, f)) >= 0) {
		line++;
		if ((size_t)len != strlen(buf)) {
			st = hct_error(HCT_ESYNTAX, "%s:%ld: a NUL byte in the line", name, line);
			break;
		}
		char *s = buf + strspn(buf, BLANKS);
		if (*s == '\0')
			continue;
		if (*s == '#') {
			/* the latest comment: the column line if a row follows */
			free(hdr);
			if (!(hdr = strdup(s))) {
				st = hct_error(HCT_ENOMEM, "no memory for a line of %s", name);
				break;
			}
			hdr_line = line;
			continue;
		}
		if (hdr && t->ncol == 0) {
			if ((st = set_columns(t, hdr, name, hdr_line)))
				break;
			first_hdr = hdr_line;
		} else if (hdr && !same_columns(t, hdr)) {
			st = hct_error(HCT_ESYNTAX, "%s:%ld: the column line differs from the first "
				       "one (line %ld)", name, hdr_line, first_hdr);
			break;
		} else if (!hdr && t->ncol == 0) {
			st = hct_error(HCT_ESYNTAX, "%s:%ld: a row before any column line (a comment "
				       "line '# NAME ...' naming the columns)", name, line);
			break;
		}
		free(hdr);
		hdr = NULL;
		if ((st = add_row(t, s, name, line, &cap)))
			break;
	}
	if (!st && ferror(f))
		st = hct_error(HCT_EIO, "%s: read error: %s", name, strerror(errno));
	if (!st && t->nrow == 0)
		st = hct_error(HCT_ESYNTAX, "%s: no rows", name);
	free(buf);
	free(hdr);
	if (st)
		hct_tabread_free(t);
	return st;
}

int hct_tabread_file(const char *path, struct hct_tabread *t)
{
	FILE *f = fopen(path, "r");
	int st;
	*t = (struct hct_tabread){0};
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	st = hct_tabread_stream(f, path, t);
	fclose(f);
	return st;
}
