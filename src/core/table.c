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
	t->body = NULL;
	t->bbuf = NULL;
	t->blen = 0;
	t->nrows = 0;
	t->new_block = false;
}

int hct_table_buffered(struct hct_table *t)
{
	hct_table_init(t, NULL);
	if (!(t->out = open_memstream(&t->buf, &t->len)))
		return hct_error(HCT_ENOMEM, "no memory for the output table");
	return HCT_OK;
}

int hct_table_buffered_notes_first(struct hct_table *t)
{
	int st = hct_table_buffered(t);
	if (st)
		return st;
	if (!(t->body = open_memstream(&t->bbuf, &t->blen))) {
		hct_table_discard(t);
		return hct_error(HCT_ENOMEM, "no memory for the output table");
	}
	return HCT_OK;
}

void hct_table_discard(struct hct_table *t)
{
	if (t->out)
		fclose(t->out);
	if (t->body)
		fclose(t->body);
	free(t->buf);
	free(t->bbuf);
	t->out = t->body = NULL;
	t->buf = t->bbuf = NULL;
}

static int put(FILE *dst, const char *buf, size_t len)
{
	return len == 0 || fwrite(buf, 1, len, dst) == len ? 0 : -1;
}

int hct_table_commit(struct hct_table *t, FILE *dst)
{
	int st = hct_table_finish(t);
	fclose(t->out);
	t->out = NULL;
	if (t->body)
		fclose(t->body);
	t->body = NULL;
	if (!st && (put(dst, t->buf, t->len) || put(dst, t->bbuf, t->blen) || fflush(dst) != 0 ||
		    ferror(dst)))
		st = hct_error(HCT_EIO, "write error on the output");
	free(t->buf);
	free(t->bbuf);
	t->buf = t->bbuf = NULL;
	return st;
}

static FILE *rows_stream(const struct hct_table *t)
{
	return t->body ? t->body : t->out;
}

static int table_io(struct hct_table *t)
{
	if (t->status == HCT_OK && (ferror(t->out) || (t->body && ferror(t->body))))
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
	FILE *f = rows_stream(t);
	t->ncol = ncol;
	t->cols = cols;
	fputc('#', f);
	for (size_t i = 0; i < ncol; i++)
		fprintf(f, " %s", cols[i]);
	fputc('\n', f);
	return table_io(t);
}

int hct_table_row(struct hct_table *t, const double *v)
{
	FILE *f = rows_stream(t);
	for (size_t i = 0; i < t->ncol; i++)
		if (!isfinite(v[i]))
			return hct_error(HCT_EDOMAIN, "column %s: the value is %s", t->cols[i],
					 hct_nonfinite_name(v[i]));
	if (t->new_block && t->nrows > 0)
		fputs("\n\n", f);
	t->new_block = false;
	for (size_t i = 0; i < t->ncol; i++)
		fprintf(f, i ? " %.10g" : "%.10g", v[i]);
	fputc('\n', f);
	t->nrows++;
	return table_io(t);
}

void hct_table_block(struct hct_table *t)
{
	t->new_block = true;
}

int hct_table_finish(struct hct_table *t)
{
	if (((t->body && fflush(t->body) != 0) || fflush(t->out) != 0) && t->status == HCT_OK)
		t->status = hct_error(HCT_EIO, "write error on the output table");
	return table_io(t);
}
