/* table.h — the toolkit's table output.
 *
 * A table is comment lines starting with '#' (tool, version, every
 * parameter in force, notes about rows), a last comment line naming the
 * columns, then one row per evaluation with whitespace-separated "%.10g"
 * numbers in the C locale.  A table that loops over an outer value (a
 * diameter, a law) separates its blocks by two blank lines, gnuplot's
 * separator of data sets: `with lines` draws one curve per block and
 * `index N` selects one; awk, sort -g and numpy.loadtxt skip blank lines.
 * A row holding a NaN or an infinity is refused (HCT_EDOMAIN): no
 * non-finite number ever reaches a table.
 */
#ifndef HCT_TABLE_H
#define HCT_TABLE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

struct hct_table {
	FILE *out;
	size_t ncol;
	const char *const *cols;
	int status;         /* first write failure, sticky */
	char *buf;          /* the memory behind a buffered table */
	size_t len;
	FILE *body;         /* notes-first: the column line and the rows */
	char *bbuf;
	size_t blen;
	size_t nrows;       /* rows written */
	bool new_block;     /* the next row starts a block */
};

void hct_table_init(struct hct_table *t, FILE *out);

/* A table held in memory until hct_table_commit() copies it to dst and
 * checks that write: a tool that fails half-way leaves dst untouched, so
 * a pipeline never sees half a table.  hct_table_discard() drops it. */
int hct_table_buffered(struct hct_table *t);
/* A buffered table whose comments all go before the column line, even
 * those written after it: notes about rows found while computing them
 * (a row left out, an extrapolation) land above the column line, so the
 * last comment line before the rows always names the columns. */
int hct_table_buffered_notes_first(struct hct_table *t);
int hct_table_commit(struct hct_table *t, FILE *dst);
void hct_table_discard(struct hct_table *t);
int hct_table_comment(struct hct_table *t, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
/* The column line: "# D Ht ...". */
int hct_table_columns(struct hct_table *t, size_t ncol, const char *const *cols);
int hct_table_row(struct hct_table *t, const double *v);
/* The rows from here on are a new block (a new outer value).  The
 * separator is written before the block's first row, and only when rows
 * came before it: a table of one block has none, an empty block adds
 * none. */
void hct_table_block(struct hct_table *t);
/* Flush and check the stream (a full disk is HCT_EIO). */
int hct_table_finish(struct hct_table *t);

#endif
