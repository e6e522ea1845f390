/* vtk.c — legacy binary VTK snapshots of density and velocity (vtk.h).
 * The bytes are written big-endian explicitly, whatever the host order. */
#include "lbm/vtk.h"
#include "core/status.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct hct_lbm_vtk {
	long nx, ny;
	double *rho, *ux, *uy;
	unsigned char *bytes;   /* 3 * nx * 8 */
};

int hct_lbm_vtk_alloc(struct hct_lbm_vtk **out, const struct hct_lbm *lb)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	struct hct_lbm_vtk *v = calloc(1, sizeof *v);
	*out = NULL;
	if (!v)
		return hct_error(HCT_ENOMEM, "no memory for the VTK writer");
	v->nx = p->nx;
	v->ny = p->ny;
	v->rho = malloc((size_t)v->nx * sizeof(double));
	v->ux = malloc((size_t)v->nx * sizeof(double));
	v->uy = malloc((size_t)v->nx * sizeof(double));
	v->bytes = malloc((size_t)v->nx * 24);
	if (!v->rho || !v->ux || !v->uy || !v->bytes) {
		hct_lbm_vtk_free(v);
		return hct_error(HCT_ENOMEM, "no memory for the VTK writer");
	}
	*out = v;
	return HCT_OK;
}

void hct_lbm_vtk_free(struct hct_lbm_vtk *v)
{
	if (!v)
		return;
	free(v->rho);
	free(v->ux);
	free(v->uy);
	free(v->bytes);
	free(v);
}

static unsigned char *put_be(unsigned char *b, double x)
{
	uint64_t u;
	memcpy(&u, &x, sizeof u);
	for (int k = 7; k >= 0; k--)
		*b++ = (unsigned char)(u >> (8 * k));
	return b;
}

int hct_lbm_vtk_write(struct hct_lbm_vtk *v, const struct hct_lbm *lb, const char *path)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot create: %s", path, strerror(errno));
	fprintf(f, "# vtk DataFile Version 3.0\n"
		"hct-lbm density and velocity, step %ld, lattice units\n"
		"BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS %ld %ld 1\n"
		"ORIGIN 0.5 0.5 0\nSPACING 1 1 1\nPOINT_DATA %ld\n"
		"SCALARS density double 1\nLOOKUP_TABLE default\n",
		hct_lbm_time(lb), v->nx, v->ny, v->nx * v->ny);
	for (long j = 0; j < v->ny; j++) {
		unsigned char *b = v->bytes;
		hct_lbm_moments_row(lb, j, v->rho, NULL, NULL);
		for (long x = 0; x < v->nx; x++)
			b = put_be(b, v->rho[x]);
		fwrite(v->bytes, 8, (size_t)v->nx, f);
	}
	fprintf(f, "\nVECTORS velocity double\n");
	for (long j = 0; j < v->ny; j++) {
		unsigned char *b = v->bytes;
		hct_lbm_moments_row(lb, j, NULL, v->ux, v->uy);
		for (long x = 0; x < v->nx; x++) {
			b = put_be(b, v->ux[x]);
			b = put_be(b, v->uy[x]);
			b = put_be(b, 0.0);
		}
		fwrite(v->bytes, 24, (size_t)v->nx, f);
	}
	fputc('\n', f);
	int bad = ferror(f);
	if (fclose(f) != 0 || bad)
		return hct_error(HCT_EIO, "%s: write error", path);
	return HCT_OK;
}

int hct_lbm_vtk_write_cells(const char *path, long t, long n, long m, const double *x,
			    const double *y)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot create: %s", path, strerror(errno));
	fprintf(f, "# vtk DataFile Version 3.0\n"
		"hct-lbm membranes, step %ld, lattice units\n"
		"ASCII\nDATASET POLYDATA\nPOINTS %ld double\n", t, n * m);
	for (long i = 0; i < n * m; i++)
		fprintf(f, "%.10g %.10g 0\n", x[i], y[i]);
	fprintf(f, "LINES %ld %ld\n", n, n * (m + 2));
	for (long k = 0; k < n; k++) {
		fprintf(f, "%ld", m + 1);
		for (long i = 0; i <= m; i++)
			fprintf(f, " %ld", k * m + (i == m ? 0 : i));
		fputc('\n', f);
	}
	fprintf(f, "CELL_DATA %ld\nSCALARS cell int 1\nLOOKUP_TABLE default\n", n);
	for (long k = 0; k < n; k++)
		fprintf(f, "%ld\n", k);
	int bad = ferror(f);
	if (fclose(f) != 0 || bad)
		return hct_error(HCT_EIO, "%s: write error", path);
	return HCT_OK;
}
