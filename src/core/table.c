/* table.c — comment lines, column names and finite-only rows (table.h). */
#include "core/table.h"
#include "core/status.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>

void hct_table_init(struct hct_table *t, FILE *out)
{
	t->out = out;
	t->ncol = 0;
	t->cols = NULL;
	t->status = HCT_OK;
	t->buf = NULL;
	t->len = 0;
}

int hct_table_buffered(struct hct_table *t)
{
	hct_table_init(t, NULL);
	if (!(t->out = open_memstream(&t->buf, &t->len)))
		return hct_error(HCT_ENOMEM, "no memory for the output table");
	return HCT_OK;
}

void hct_table_discard(struct hct_table *t)
{
	if (t->out)
		fclose(t->out);
	free(t->buf);
	t->out = NULL;
	t->buf = NULL;
}

int hct_table_commit(struct hct_table *t, FILE *dst)
{
	int st = hct_table_finish(t);
	fclose(t->out);
	t->out = NULL;
	if (!st && (fwrite(t->buf, 1, t->len, dst) != t->len || fflush(dst) != 0 || ferror(dst)))
		st = hct_error(HCT_EIO, "write error on the output");
	free(t->buf);
	t->buf = NULL;
	return st;
}

static int table_io(struct hct_table *t)
{
	if (t->status == HCT_OK && ferror(t->out))
		t->status = hct_error(HCT_EIO, "write error on the output table");
	return t->status;
}

int hct_table_comment(struct hct_table *t, const char *fmt, ...)
{
	va_list ap;
	fputs("# ", t->out);
	va_start(ap, fmt);
	vfprintf(t->out, fmt, ap);
	va_end(ap);
	fputc('\n', t->out);
	return table_io(t);
}

int hct_table_columns(struct hct_table *t, size_t ncol, const char *const *cols)
{
	t->ncol = ncol;
	t->cols = cols;
	fputc('#', t->out);
	for (size_t i = 0; i < ncol; i++)
		fprintf(t->out, " %s", cols[i]);
	fputc('\n', t->out);
	return table_io(t);
}

int hct_table_row(struct hct_table *t, const double *v)
{
	for (size_t i = 0; i < t->ncol; i++)
		if (!isfinite(v[i]))
			return hct_error(HCT_EDOMAIN, "column %s: the value is %s", t->cols[i],
					 hct_nonfinite_name(v[i]));
	for (size_t i = 0; i < t->ncol; i++)
		fprintf(t->out, i ? " %.10g" : "%.10g", v[i]);
	fputc('\n', t->out);
	return table_io(t);
}

int hct_table_finish(struct hct_table *t)
{
	if (fflush(t->out) != 0 && t->status == HCT_OK)
		t->status = hct_error(HCT_EIO, "write error on the output table");
	return table_io(t);
}
