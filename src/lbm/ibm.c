/* ibm.c — discrete delta kernels, node weights, interpolation and
 * spreading of the immersed boundary (see ibm.h for the formulas, the
 * wall treatment and the references).
 *
 * The weights of a node are stored as its first column and row and the
 * n x-weights and n y-weights of its tensor-product stencil (n the kernel
 * width); the columns are wrapped once, here, so that the loops of
 * interpolation and spreading have no branch.  Rows behind a wall get a
 * zero weight and a valid row index (that of the nearest row inside), so
 * they contribute exactly nothing.  The velocity field is read as (u_x,
 * u_y) pairs: the two components of a stencil point share a cache line.
 */
#include "lbm/ibm.h"
#include "core/status.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define KMAX 4

struct hct_ibm {
	long nx, ny;
	int n;                    /* kernel width */
	enum hct_ibm_kernel k;
	size_t cap, nodes;
	long *col;                /* nodes * KMAX wrapped columns */
	long *row;                /* nodes * KMAX rows (clamped) */
	double *wx, *wy;          /* nodes * KMAX weights */
	unsigned char *touched;   /* ny flags: a stencil reaches the row */
	double *rowbuf;           /* 2 nx: one row's velocity */
};

double hct_ibm_phi(enum hct_ibm_kernel k, double r)
{
	const double a = fabs(r);
	switch (k) {
	case HCT_IBM_K2:
		return a < 1.0 ? 1.0 - a : 0.0;
	case HCT_IBM_K3:
		if (a <= 0.5)
			return (1.0 + sqrt(1.0 - 3.0 * a * a)) / 3.0;
		if (a < 1.5)
			return (5.0 - 3.0 * a - sqrt(fmax(0.0, 1.0 - 3.0 * (1.0 - a) * (1.0 - a)))) / 6.0;
		return 0.0;
	case HCT_IBM_K4:
		if (a <= 1.0)
			return (3.0 - 2.0 * a + sqrt(1.0 + 4.0 * a - 4.0 * a * a)) / 8.0;
		if (a < 2.0)
			return (5.0 - 2.0 * a - sqrt(fmax(0.0, -7.0 + 12.0 * a - 4.0 * a * a))) / 8.0;
		return 0.0;
	}
	return 0.0;
}

int hct_ibm_kernel_check(int k)
{
	if (k != 2 && k != 3 && k != 4)
		return hct_error(HCT_EINVAL, "kernel %d: the delta kernels have 2, 3 or 4 points", k);
	return HCT_OK;
}

/* Contract: nx, ny >= 1, kernel 2, 3 or 4; HCT_EINVAL or HCT_ENOMEM. */
int hct_ibm_alloc(struct hct_ibm **out, long nx, long ny, enum hct_ibm_kernel k, size_t nodes_max)
{
	struct hct_ibm *ib;
	int st;
	*out = NULL;
	if ((st = hct_ibm_kernel_check((int)k)))
		return st;
	if (nx < 1 || ny < 1)
		return hct_error(HCT_EINVAL, "IBM on a %ld x %ld lattice", nx, ny);
	if (!(ib = calloc(1, sizeof *ib)))
		return hct_error(HCT_ENOMEM, "no memory for the IBM weights");
	ib->nx = nx;
	ib->ny = ny;
	ib->k = k;
	ib->n = (int)k;
	ib->cap = nodes_max;
	size_t m = (nodes_max ? nodes_max : 1) * KMAX;
	ib->col = malloc(m * sizeof *ib->col);
	ib->row = malloc(m * sizeof *ib->row);
	ib->wx = malloc(m * sizeof *ib->wx);
	ib->wy = malloc(m * sizeof *ib->wy);
	ib->touched = calloc((size_t)ny, 1);
	ib->rowbuf = malloc(2 * (size_t)nx * sizeof(double));
	if (!ib->col || !ib->row || !ib->wx || !ib->wy || !ib->touched || !ib->rowbuf) {
		hct_ibm_free(ib);
		return hct_error(HCT_ENOMEM, "no memory for the IBM weights of %zu nodes", nodes_max);
	}
	*out = ib;
	return HCT_OK;
}

void hct_ibm_free(struct hct_ibm *ib)
{
	if (!ib)
		return;
	free(ib->col);
	free(ib->row);
	free(ib->wx);
	free(ib->wy);
	free(ib->touched);
	free(ib->rowbuf);
	free(ib);
}

int hct_ibm_width(const struct hct_ibm *ib)
{
	return ib->n;
}

size_t hct_ibm_nodes(const struct hct_ibm *ib)
{
	return ib->nodes;
}

/* The n weights of the points i0 + a + 1/2 (a = 0..n-1) around X, with
 * i0 = floor(X + 1/2 - n/2) returned.  Each kernel's weights share one
 * square root: with t the offset of X from the point the formulas of
 * ibm.h centre on, the arguments under the roots of all the branches are
 * the same polynomial in t. */
static long stencil(enum hct_ibm_kernel k, double X, double *w)
{
	double i0, t, q;
	switch (k) {
	case HCT_IBM_K2:
		i0 = floor(X - 0.5);
		t = X - (i0 + 0.5);               /* in [0, 1) */
		w[0] = 1.0 - t;
		w[1] = t;
		break;
	case HCT_IBM_K3:
		i0 = floor(X - 1.0);
		t = X - (i0 + 1.5);               /* in [-1/2, 1/2) */
		q = sqrt(fmax(0.0, 1.0 - 3.0 * t * t));
		w[0] = (2.0 - 3.0 * t - q) / 6.0;  /* phi(1 + t) */
		w[1] = (1.0 + q) / 3.0;            /* phi(t) */
		w[2] = (2.0 + 3.0 * t - q) / 6.0;  /* phi(1 - t) */
		break;
	default:
		i0 = floor(X - 1.5);
		t = X - (i0 + 1.5);               /* in [0, 1) */
		q = sqrt(fmax(0.0, 1.0 + 4.0 * t - 4.0 * t * t));
		w[0] = (3.0 - 2.0 * t - q) / 8.0;  /* phi(1 + t) */
		w[1] = (3.0 - 2.0 * t + q) / 8.0;  /* phi(t) */
		w[2] = (1.0 + 2.0 * t + q) / 8.0;  /* phi(1 - t) */
		w[3] = (1.0 + 2.0 * t - q) / 8.0;  /* phi(2 - t) */
		break;
	}
	return (long)i0;
}

/* Contract: see ibm.h. */
int hct_ibm_weights(struct hct_ibm *ib, size_t n, const double *x, const double *y)
{
	const long nx = ib->nx, ny = ib->ny;
	const int w = ib->n;
	const double W = (double)ny, L = (double)nx;
	if (n > ib->cap)
		return hct_error(HCT_EINVAL, "%zu IBM nodes: at most %zu", n, ib->cap);
	ib->nodes = 0;
	memset(ib->touched, 0, (size_t)ny);
	for (size_t i = 0; i < n; i++) {
		const double X = x[i], Y = y[i];
		if (!isfinite(X) || !(Y >= 0.0 && Y <= W))
			return hct_error(HCT_EDOMAIN,
					 "membrane node %zu at (%.10g, %.10g) is outside the channel "
					 "0 <= y <= %g",
					 i, X, Y, W);
		long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
		double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
		const double xr = X - L * floor(X / L);
		const long i0 = stencil(ib->k, xr, wx), j0 = stencil(ib->k, Y, wy);
		bool clipped = false;
		for (int a = 0; a < w; a++) {
			long c = i0 + a;
			while (c < 0)
				c += nx;
			while (c >= nx)
				c -= nx;
			col[a] = c;
			long r = j0 + a;
			if (r < 0 || r >= ny) {
				wy[a] = 0.0;
				row[a] = r < 0 ? 0 : ny - 1;
				clipped = true;
			} else {
				row[a] = r;
				ib->touched[r] = 1;
			}
		}
		/* Behind a wall: the rows inside share the weight.  Their sum is
		 * > 0 for every Y in [0, W]: the row nearest to Y is within 1/2
		 * and has a positive weight in every kernel. */
		if (clipped) {
			double sy = 0.0;
			for (int a = 0; a < w; a++)
				sy += wy[a];
			for (int a = 0; a < w; a++)
				wy[a] /= sy;
		}
		ib->nodes = i + 1;
	}
	return HCT_OK;
}

void hct_ibm_spread(const struct hct_ibm *ib, const double *Fx, const double *Fy, double *fx,
		    double *fy)
{
	const long nx = ib->nx;
	const int w = ib->n;
	for (size_t i = 0; i < ib->nodes; i++) {
		const long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
		const double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
		for (int b = 0; b < w; b++) {
			const double gx = wy[b] * Fx[i], gy = wy[b] * Fy[i];
			const size_t r = (size_t)row[b] * (size_t)nx;
			for (int a = 0; a < w; a++) {
				fx[r + (size_t)col[a]] += wx[a] * gx;
				fy[r + (size_t)col[a]] += wx[a] * gy;
			}
		}
	}
}

void hct_ibm_interpolate(const struct hct_ibm *ib, const double *uv, double *Ux, double *Uy)
{
	const long nx = ib->nx;
	const int w = ib->n;
	for (size_t i = 0; i < ib->nodes; i++) {
		const long *col = ib->col + i * KMAX, *row = ib->row + i * KMAX;
		const double *wx = ib->wx + i * KMAX, *wy = ib->wy + i * KMAX;
		double u = 0.0, v = 0.0;
		for (int b = 0; b < w; b++) {
			const double *r = uv + 2 * (size_t)row[b] * (size_t)nx;
			double su = 0.0, sv = 0.0;
			for (int a = 0; a < w; a++) {
				su += wx[a] * r[2 * col[a]];
				sv += wx[a] * r[2 * col[a] + 1];
			}
			u += wy[b] * su;
			v += wy[b] * sv;
		}
		Ux[i] = u;
		Uy[i] = v;
	}
}

void hct_ibm_fluid_velocity(const struct hct_ibm *ib, const struct hct_lbm *lb, double *uv)
{
	const long nx = ib->nx;
	double *bx = ib->rowbuf, *by = ib->rowbuf + nx;
	for (long j = 0; j < ib->ny; j++) {
		if (!ib->touched[j])
			continue;
		double *r = uv + 2 * (size_t)j * (size_t)nx;
		hct_lbm_velocity_row(lb, j, bx, by);
		for (long x = 0; x < nx; x++) {
			r[2 * x] = bx[x];
			r[2 * x + 1] = by[x];
		}
	}
}
