/* cells.c — placement, repulsion, the coupled immersed-boundary step,
 * capillary number and stability limits of a suspension of 2D cells (see
 * cells.h for the model, the units and the step).
 *
 * The stability constants of cells.h were measured with one cell (R = 6,
 * nu2d = 0.7, 36 nodes, ds = 1.25 unless said) in a 48 x 48 channel, its
 * nodes displaced at random by up to 5e-4 ("bulk"), or in a 40 x 30
 * channel with its lowest node 0.05 from the wall ("wall"): for each
 * energy alone (the others small) the largest modulus at which 4000
 * (bulk) or 2000 (wall) steps stay within the guards, bisected in log
 * between 1e-6 and 1e3.  Largest stable values, tau = 0.6, 1, 2:
 *   kappa  bulk 3-point: 0.00563, 0.0220, 0.0632;
 *               ds 0.94: 0.0226, ds 1.88: 0.182 (tau 1);
 *               2-point: 0.00513, 0.0179, 0.0502; 4-point: 0.00600, 0.0260, 0.0755
 *   ks     bulk 3-point: 0.338, 0.803, 1.40; ds 0.94: 0.435, ds 1.88: 5.77;
 *               2-point: 0.0719, 0.169, 0.291; 4-point: 3.66, 9.15, 7.00,
 *               ds 0.94: 8.82 (tau 1)
 *          wall 2-point: 0.0521, 0.117, 0.190; 3-point: 0.266, 0.680, 1.17;
 *               4-point: 2.44, 10.5, 5.95
 *   ka     bulk 3-point: 4.36, 10.3, 12.0, ds 0.94: 10.3, ds 1.88: 10.9;
 *               2-point 6.03 (tau 1); 4-point 4.19, 7.74, 11.1
 *   eps    wall (the other moduli at half their limits, d0 = 1)
 *               2-point: 0.0105, 0.0017, 0.0042; 3-point: 0.483, 1.04, 1.38;
 *               4-point: 1.37, 1.32, 1.43
 * The constants are below the smallest of each, scaled by eta or
 * sqrt(min(eta, 1/6)) as cells.h says.
 */
#include "lbm/cells.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Node spacing of the automatic node count. */
#define DS_AUTO 1.25
/* The coarsest node spacing: beyond two lattice spacings the 2- and
 * 3-point kernels leave gaps between nodes through which fluid leaks. */
#define DS_MAX 2.0
/* The finest node spacing.  Measured with one cell (nu2d = 0.7, Ca = 0.9
 * and 0.09, moduli automatic) in a 48 x 48 channel at U_max = 0.003 for
 * 4000 steps: with the 4-point kernel it diverges within 50 steps at
 * spacings 0.225 and below (R = 6, tau = 0.6; R = 12, tau = 1) and at
 * 0.2 and below for every R in 3, 6, 12 and tau in 0.6, 1, 2; 0.25 ran
 * in all of them; the 3-point kernel diverges at 0.225 and the 2-point
 * one at 0.25 (R = 6, tau = 0.6); 0.275 ran with every kernel for R = 3,
 * 6, 12.  The node forces
 * of the bending energy grow as kappa / ds^3 while the kernel, one
 * lattice spacing wide whatever ds, cannot resolve the modes that carry
 * them.  0.3 keeps a margin above the last failure. */
#define DS_MIN 0.3

/* The skin of the repulsion's pair list, in units of the range d0. */
#define SKIN 0.5

/* The walls' forces and the pair list's test compiled also for AVX2 and
 * AVX-512, chosen at load time (as in ibm.c and membrane.c): short loops
 * over all the nodes, whose wider vectors are several times faster.  The
 * test's sum is of 0s and 1s, exact in any order, and the walls go
 * element by element: every version gives the same bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HCT_CELLS_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HCT_CELLS_CLONES
#endif

struct hct_cells {
	struct hct_cells_params p;    /* moduli resolved */
	long N, M, nx, ny;
	double eta;
	struct hct_membrane_rest rest;
	double *tx, *ty;              /* the rest shape, centred, long axis along x */
	double *sx, *sy;              /* one cell's scratch contour */
	double rho_max;               /* largest node distance from the centroid */
	double *x, *y, *fx, *fy, *ux, *uy;
	double *fxs, *fys;            /* where steps_team puts the next step's forces */
	bool *placed;
	double *ccx, *ccy;            /* centroids of the placed cells */
	struct hct_ibm *ib;
	double *uv;                   /* fluid velocity, nx * ny (u_x, u_y) pairs */
	long nbx, nby;                /* cell list, bins of side >= (1 + SKIN) d0 */
	double bx, by;
	long *head, *next, *bin, *binx, *biny;
	long *pairs;                  /* the pair list: i, j pairs, i < j, in order */
	long npairs, pcap;            /* pairs; room; npairs < 0: no list */
	double *xref, *yref;          /* the positions the list was built at */
	long cand[64];                /* one node's candidates, sorted */
	unsigned char *bad;           /* N flags of the guards */
	double *dl, *ar;              /* N: largest |l - l0| and area, from the forces */
	int nt;                       /* threads of the last step (1 before) */
	long step;
};

struct hct_cells_params hct_cells_params_default(void)
{
	struct hct_cells_params p = {
		.R = 6.0,
		.nu2d = 0.7,
		.nodes = 0,
		.membrane = {.kappa = 0.005, .ks = 0.0, .ka = 0.0},
		.kernel = HCT_IBM_K4,
		.range = 1.0,
		.strength = 0.0,
		.safety = 0.5,
		.strain_max = 0.5,
		.area_max = 0.2,
	};
	return p;
}

/* Perimeter of the rest polygon: 4 pi A / p^2 = nu2d nu_M. */
static double perimeter(const struct hct_cells_params *p, long M)
{
	return 2.0 * M_PI * p->R / sqrt(p->nu2d * hct_membrane_polygon_nu(M));
}

long hct_cells_nodes(const struct hct_cells_params *p)
{
	if (p->nodes > 0)
		return p->nodes;
	long M = (long)ceil(2.0 * M_PI * p->R / sqrt(p->nu2d) / DS_AUTO);
	return M < HCT_MEMBRANE_NODES_MIN ? HCT_MEMBRANE_NODES_MIN : M;
}

/* The most nodes whose spacing perimeter/M is at least DS_MIN (the
 * perimeter of the polygon grows with M, towards that of the curve). */
static long max_nodes(const struct hct_cells_params *p)
{
	long M = (long)floor(2.0 * M_PI * p->R / sqrt(p->nu2d) / DS_MIN) + 2;
	while (M > HCT_MEMBRANE_NODES_MIN && perimeter(p, M) / (double)M < DS_MIN)
		M--;
	return M;
}

/* Contract: HCT_OK or an error naming the field and its value. */
int hct_cells_params_check(const struct hct_cells_params *p)
{
	int st;
	if (!(p->R >= 2.0) || !isfinite(p->R))
		return hct_error(HCT_EDOMAIN, "cell radius R = %.10g: must be >= 2 lattice units",
				 p->R);
	if (!(p->nu2d >= HCT_MEMBRANE_NU2D_MIN && p->nu2d <= 1.0))
		return hct_error(HCT_EDOMAIN, "reduced area nu2d = %.10g: must be in [%g, 1]", p->nu2d,
				 HCT_MEMBRANE_NU2D_MIN);
	if (p->nodes < 0 || (p->nodes > 0 && p->nodes < HCT_MEMBRANE_NODES_MIN))
		return hct_error(HCT_EDOMAIN, "nodes = %ld: a cell needs at least %d (0: automatic)",
				 p->nodes, HCT_MEMBRANE_NODES_MIN);
	if (p->nodes > 0) {
		double ds = perimeter(p, p->nodes) / (double)p->nodes;
		if (ds > DS_MAX)
			return hct_error(HCT_EDOMAIN,
					 "nodes = %ld are too few for R = %.10g: node spacing %.4g > %g "
					 "(at least %ld nodes)",
					 p->nodes, p->R, ds, DS_MAX,
					 (long)ceil(2.0 * M_PI * p->R / sqrt(p->nu2d) / DS_MAX));
		if (ds < DS_MIN)
			return hct_error(HCT_EDOMAIN,
					 "nodes = %ld are too many for R = %.10g: node spacing "
					 "perimeter/nodes = %.4g < %g, where the explicit coupling "
					 "diverges in the first steps (at most %ld nodes, or a larger R)",
					 p->nodes, p->R, ds, DS_MIN, max_nodes(p));
	}
	if ((st = hct_membrane_params_check(&p->membrane)))
		return st;
	if ((st = hct_ibm_kernel_check((int)p->kernel)))
		return st;
	if (!(p->range > 0.0) || !isfinite(p->range))
		return hct_error(HCT_EDOMAIN, "repulsion range %.10g: must be > 0", p->range);
	if (!(p->strength >= 0.0) || !isfinite(p->strength))
		return hct_error(HCT_EDOMAIN, "repulsion strength %.10g: must be >= 0 (0: automatic)",
				 p->strength);
	if (!(p->safety > 0.0 && p->safety <= 1.0))
		return hct_error(HCT_EDOMAIN, "safety factor %.10g: must be in (0, 1]", p->safety);
	if (!(p->strain_max > 0.0) || !isfinite(p->strain_max))
		return hct_error(HCT_EDOMAIN, "strain guard %.10g: must be > 0", p->strain_max);
	if (!(p->area_max > 0.0) || !isfinite(p->area_max))
		return hct_error(HCT_EDOMAIN, "area guard %.10g: must be > 0", p->area_max);
	return HCT_OK;
}

double hct_cells_c_bend(enum hct_ibm_kernel k)
{
	return k == HCT_IBM_K2 ? 0.095 : k == HCT_IBM_K3 ? 0.12 : 0.14;
}

double hct_cells_c_repulsion(enum hct_ibm_kernel k)
{
	return k == HCT_IBM_K4 ? 3.0 : 2.4;
}

double hct_cells_c_spring(enum hct_ibm_kernel k)
{
	return k == HCT_IBM_K2 ? 7.0 : k == HCT_IBM_K3 ? 10.0 : 12.0;
}

/* The stable moduli (see cells.h) at node spacing ds: the springs' limit
 * falls as ds^2 below the automatic spacing and is not raised above it
 * (coarse contours stand less than that law says). */
static void maxima(const struct hct_cells_params *p, double eta, struct hct_cells_limits *l)
{
	const long M = hct_cells_nodes(p);
	const double ds = perimeter(p, M) / (double)M,
		     f = fmin(1.0, (ds / DS_AUTO) * (ds / DS_AUTO));
	l->ds = ds;
	l->kappa_max = hct_cells_c_bend(p->kernel) * eta;
	l->ks_max = hct_cells_c_spring(p->kernel) * sqrt(fmin(eta, 1.0 / 6.0)) * f;
	l->ka_max = HCT_CELLS_C_AREA * sqrt(eta);
	l->strength_max = hct_cells_c_repulsion(p->kernel) * sqrt(fmin(eta, 1.0 / 6.0)) * p->range;
}

static void margins(const struct hct_cells_params *p, struct hct_cells_limits *l)
{
	const double m[4] = {
		p->membrane.kappa > 0.0 ? l->kappa_max / p->membrane.kappa : INFINITY,
		p->membrane.ks > 0.0 ? l->ks_max / p->membrane.ks : INFINITY,
		p->membrane.ka > 0.0 ? l->ka_max / p->membrane.ka : INFINITY,
		p->strength > 0.0 ? l->strength_max / p->strength : INFINITY,
	};
	static const char *const names[4] = {"bending", "stretching", "area", "repulsion"};
	l->margin = m[0];
	l->worst = names[0];
	for (int i = 1; i < 4; i++)
		if (m[i] < l->margin) {
			l->margin = m[i];
			l->worst = names[i];
		}
}

/* Contract: p checked; eta > 0.  HCT_EINVAL otherwise. */
int hct_cells_resolve(const struct hct_cells_params *p, double eta, struct hct_cells_params *out)
{
	int st;
	struct hct_cells_limits l;
	if ((st = hct_cells_params_check(p)))
		return st;
	if (!(eta > 0.0) || !isfinite(eta))
		return hct_error(HCT_EINVAL, "viscosity eta = %.10g: must be > 0", eta);
	*out = *p;
	maxima(p, eta, &l);
	if (out->membrane.ks == 0.0)
		out->membrane.ks = p->safety * l.ks_max;
	if (out->membrane.ka == 0.0)
		out->membrane.ka = p->safety * l.ka_max;
	if (out->strength == 0.0)
		out->strength = p->safety * l.strength_max;
	return HCT_OK;
}

int hct_cells_limits(const struct hct_cells_params *p, double eta, struct hct_cells_limits *lim)
{
	struct hct_cells_params r;
	int st = hct_cells_resolve(p, eta, &r);
	if (st)
		return st;
	maxima(&r, eta, lim);
	margins(&r, lim);
	return HCT_OK;
}

/* Contract: HCT_EUNSTABLE when safety * margin < 1 (a little slack for
 * round-off: a modulus set at exactly safety times its limit passes), the
 * message giving the limiting energy, its modulus, the limit and the
 * remedy. */
int hct_cells_check(const struct hct_cells_params *p, double eta)
{
	struct hct_cells_params r;
	struct hct_cells_limits l;
	int st = hct_cells_resolve(p, eta, &r);
	if (st)
		return st;
	maxima(&r, eta, &l);
	margins(&r, &l);
	if (p->safety * l.margin >= 1.0 - 1e-12)
		return HCT_OK;
	const double s = p->safety;
	switch (l.worst[0]) {
	case 'b':
		return hct_error(HCT_EUNSTABLE,
				 "bending modulus kappa = %.6g is too stiff for the explicit coupling "
				 "at eta = %.6g: stable steps need kappa <= %.6g (limit %.6g, safety %g); "
				 "give Ca instead of kappa, or lower the velocity at the same Ca",
				 r.membrane.kappa, eta, s * l.kappa_max, l.kappa_max, s);
	case 's':
		return hct_error(HCT_EUNSTABLE,
				 "stretching modulus ks = %.6g is too stiff for the explicit coupling "
				 "at eta = %.6g: stable steps need ks <= %.6g (limit %.6g, safety %g, "
				 "node spacing %.4g); leave ks automatic (0) for an inextensible "
				 "membrane, or use a wider kernel",
				 r.membrane.ks, eta, s * l.ks_max, l.ks_max, s, l.ds);
	case 'a':
		return hct_error(HCT_EUNSTABLE,
				 "area penalty ka = %.6g is too stiff for the explicit coupling at "
				 "eta = %.6g: stable steps need ka <= %.6g (limit %.6g, safety %g); "
				 "leave ka automatic (0)",
				 r.membrane.ka, eta, s * l.ka_max, l.ka_max, s);
	default:
		return hct_error(HCT_EUNSTABLE,
				 "repulsion strength %.6g is too stiff for the explicit coupling at "
				 "eta = %.6g: stable steps need strength <= %.6g (limit %.6g, safety "
				 "%g); leave it automatic (0)",
				 r.strength, eta, s * l.strength_max, l.strength_max, s);
	}
}

double hct_cells_ca(double eta, double gammadot, double R, double kappa)
{
	return eta * gammadot * R * R * R / kappa;
}

double hct_cells_kappa(double eta, double gammadot, double R, double ca)
{
	return eta * gammadot * R * R * R / ca;
}

double hct_cells_shear_rate(double umax, double W)
{
	return 2.0 * umax / W;
}

/* kappa = eta gammadot R^3 / Ca <= safety C_b eta gives
 * gammadot <= safety C_b Ca / R^3: eta cancels. */
double hct_cells_umax_for_ca(const struct hct_cells_params *p, double ca, double W, double umax)
{
	const double gmax = p->safety * hct_cells_c_bend(p->kernel) * ca / (p->R * p->R * p->R);
	const double um = 0.5 * gmax * W;
	return um < umax ? um : umax;
}

long hct_cells_count_for_ht(double ht, double R, long L, long W)
{
	return lround(ht * (double)L * (double)W / (M_PI * R * R));
}

/* Contract: p valid and stable at the lattice's viscosity (hct_cells_check),
 * count >= 0, lp valid; HCT_ENOMEM. */
int hct_cells_alloc(struct hct_cells **out, const struct hct_cells_params *p, long count,
		    const struct hct_lbm_params *lp)
{
	struct hct_cells *c;
	int st;
	*out = NULL;
	if ((st = hct_lbm_params_check(lp)))
		return st;
	const double eta = hct_lbm_viscosity(lp->tau);
	if ((st = hct_cells_check(p, eta)))
		return st;
	if (count < 0)
		return hct_error(HCT_EINVAL, "cell count %ld: must be >= 0", count);
	if (2.0 * p->R + 2.0 * p->range > (double)lp->ny)
		return hct_error(HCT_EDOMAIN,
				 "cells of radius R = %.10g do not fit across a channel of width %ld",
				 p->R, lp->ny);
	if (!(c = calloc(1, sizeof *c)))
		return hct_error(HCT_ENOMEM, "no memory for the cells");
	hct_cells_resolve(p, eta, &c->p);
	c->N = count;
	c->M = hct_cells_nodes(p);
	c->nx = lp->nx;
	c->ny = lp->ny;
	c->eta = eta;
	const size_t M = (size_t)c->M, nn = (size_t)count * M + 1;
	c->tx = malloc(M * sizeof(double));
	c->ty = malloc(M * sizeof(double));
	c->sx = malloc(M * sizeof(double));
	c->sy = malloc(M * sizeof(double));
	c->x = calloc(nn, sizeof(double));
	c->y = calloc(nn, sizeof(double));
	c->fx = calloc(nn, sizeof(double));
	c->fy = calloc(nn, sizeof(double));
	c->fxs = calloc(nn, sizeof(double));
	c->fys = calloc(nn, sizeof(double));
	c->ux = calloc(nn, sizeof(double));
	c->uy = calloc(nn, sizeof(double));
	c->placed = calloc((size_t)count + 1, sizeof(bool));
	c->ccx = calloc((size_t)count + 1, sizeof(double));
	c->ccy = calloc((size_t)count + 1, sizeof(double));
	c->uv = calloc(2 * (size_t)(lp->nx * lp->ny), sizeof(double));
	c->nbx = (long)floor((double)lp->nx / ((1.0 + SKIN) * p->range));
	c->nby = (long)floor((double)lp->ny / ((1.0 + SKIN) * p->range));
	if (c->nbx < 1)
		c->nbx = 1;
	if (c->nby < 1)
		c->nby = 1;
	c->bx = (double)lp->nx / (double)c->nbx;
	c->by = (double)lp->ny / (double)c->nby;
	c->head = malloc((size_t)(c->nbx * c->nby) * sizeof(long));
	c->next = malloc(nn * sizeof(long));
	c->bin = malloc(nn * sizeof(long));
	c->binx = malloc(nn * sizeof(long));
	c->biny = malloc(nn * sizeof(long));
	c->bad = calloc((size_t)count + 1, 1);
	c->dl = calloc((size_t)count + 1, sizeof(double));
	c->ar = calloc((size_t)count + 1, sizeof(double));
	c->pcap = 8 * (long)nn + 64;
	c->pairs = malloc(2 * (size_t)c->pcap * sizeof *c->pairs);
	c->npairs = -1;
	c->xref = malloc(nn * sizeof(double));
	c->yref = malloc(nn * sizeof(double));
	c->nt = 1;
	if (c->head)
		for (long b = 0; b < c->nbx * c->nby; b++)
			c->head[b] = -1;
	if (!c->binx || !c->biny || !c->bad || !c->dl || !c->ar || !c->pairs || !c->xref || !c->yref || !c->tx || !c->ty || !c->sx || !c->sy || !c->x || !c->y || !c->fx || !c->fy || !c->fxs || !c->fys || !c->ux ||
	    !c->uy || !c->placed || !c->ccx || !c->ccy || !c->uv || !c->head || !c->next || !c->bin) {
		hct_cells_free(c);
		return hct_error(HCT_ENOMEM, "no memory for %ld cells of %ld nodes", count, c->M);
	}
	if ((st = hct_ibm_alloc(&c->ib, lp->nx, lp->ny, p->kernel, nn)) ||
	    (st = hct_membrane_shape(c->M, p->R, p->nu2d, 1e-12, &c->rest, c->tx, c->ty))) {
		hct_cells_free(c);
		return st;
	}
	hct_ibm_set_contours(c->ib, c->M);
	c->rho_max = 0.0;
	for (size_t i = 0; i < M; i++)
		c->rho_max = fmax(c->rho_max, hypot(c->tx[i], c->ty[i]));
	*out = c;
	return HCT_OK;
}

void hct_cells_free(struct hct_cells *c)
{
	if (!c)
		return;
	free(c->tx);
	free(c->ty);
	free(c->sx);
	free(c->sy);
	free(c->x);
	free(c->y);
	free(c->fx);
	free(c->fy);
	free(c->fxs);
	free(c->fys);
	free(c->ux);
	free(c->uy);
	free(c->placed);
	free(c->ccx);
	free(c->ccy);
	free(c->uv);
	free(c->head);
	free(c->next);
	free(c->bin);
	free(c->binx);
	free(c->biny);
	free(c->bad);
	free(c->dl);
	free(c->ar);
	free(c->pairs);
	free(c->xref);
	free(c->yref);
	hct_ibm_free(c->ib);
	free(c);
}

const struct hct_cells_params *hct_cells_get_params(const struct hct_cells *c)
{
	return &c->p;
}

long hct_cells_count(const struct hct_cells *c)
{
	return c->N;
}

const struct hct_membrane_rest *hct_cells_rest(const struct hct_cells *c)
{
	return &c->rest;
}

const double *hct_cells_x(const struct hct_cells *c)
{
	return c->x;
}

const double *hct_cells_y(const struct hct_cells *c)
{
	return c->y;
}

double *hct_cells_xmut(struct hct_cells *c)
{
	return c->x;
}

double *hct_cells_ymut(struct hct_cells *c)
{
	return c->y;
}

const double *hct_cells_fx(const struct hct_cells *c)
{
	return c->fx;
}

const double *hct_cells_fy(const struct hct_cells *c)
{
	return c->fy;
}

const double *hct_cells_ux(const struct hct_cells *c)
{
	return c->ux;
}

const double *hct_cells_uy(const struct hct_cells *c)
{
	return c->uy;
}

void hct_cells_geometry(const struct hct_cells *c, long k, struct hct_membrane_geom *g)
{
	hct_membrane_geometry(&c->rest, c->x + k * c->M, c->y + k * c->M, g);
}

/* x - L round(x / L): the nearest periodic image of a separation. */
static double min_image(double dx, double L)
{
	return dx - L * nearbyint(dx / L);
}

/* The rest shape at (X, Y, theta) into x, y. */
static void pose(const struct hct_cells *c, double X, double Y, double th, double *x, double *y)
{
	const double co = cos(th), si = sin(th);
	for (long i = 0; i < c->M; i++) {
		x[i] = X + co * c->tx[i] - si * c->ty[i];
		y[i] = Y + si * c->tx[i] + co * c->ty[i];
	}
}

/* The smallest node distance between the contours a and b (b shifted by
 * the periodic image nearest to a), and from a to the walls. */
static double contour_gap(const struct hct_cells *c, const double *xa, const double *ya,
			  const double *xb, const double *yb)
{
	const double L = (double)c->nx;
	double d2 = INFINITY;
	const double sh = xb[0] - xa[0] - min_image(xb[0] - xa[0], L);
	for (long i = 0; i < c->M; i++)
		for (long j = 0; j < c->M; j++) {
			double dx = xa[i] - (xb[j] - sh), dy = ya[i] - yb[j];
			d2 = fmin(d2, dx * dx + dy * dy);
		}
	return sqrt(d2);
}

static double wall_gap(const struct hct_cells *c, const double *y)
{
	double g = INFINITY;
	for (long i = 0; i < c->M; i++)
		g = fmin(g, fmin(y[i], (double)c->ny - y[i]));
	return g;
}

/* The first placed cell (other than k) that the contour (x, y) centred
 * at (X, Y) comes closer than gap to, or -1. */
static long clash(const struct hct_cells *c, long k, double X, double Y, const double *x,
		  const double *y, double gap)
{
	const double L = (double)c->nx, reach = 2.0 * c->rho_max + gap;
	for (long m = 0; m < c->N; m++) {
		if (m == k || !c->placed[m])
			continue;
		double dx = min_image(c->ccx[m] - X, L), dy = c->ccy[m] - Y;
		if (dx * dx + dy * dy >= reach * reach)
			continue;
		if (contour_gap(c, x, y, c->x + m * c->M, c->y + m * c->M) < gap)
			return m;
	}
	return -1;
}

static void put(struct hct_cells *c, long k, double X, double Y, const double *x, const double *y)
{
	memcpy(c->x + k * c->M, x, (size_t)c->M * sizeof(double));
	memcpy(c->y + k * c->M, y, (size_t)c->M * sizeof(double));
	c->placed[k] = true;
	c->ccx[k] = X;
	c->ccy[k] = Y;
}

/* Contract: 0 <= k < count, position finite; HCT_EINVAL or HCT_EDOMAIN. */
int hct_cells_place_one(struct hct_cells *c, long k, double X, double Y, double theta)
{
	if (k < 0 || k >= c->N)
		return hct_error(HCT_EINVAL, "cell %ld: there are %ld cells", k, c->N);
	if (!isfinite(X) || !isfinite(Y) || !isfinite(theta))
		return hct_error(HCT_EINVAL, "cell %ld: position (%g, %g) angle %g is not finite", k,
				 X, Y, theta);
	double *x = c->sx, *y = c->sy;
	pose(c, X, Y, theta, x, y);
	const double d0 = c->p.range;
	if (wall_gap(c, y) < d0)
		return hct_error(HCT_EDOMAIN,
				 "cell %ld at (%.6g, %.6g): comes within %.4g of a wall (the "
				 "repulsion range is %g, the channel 0 < y < %ld)",
				 k, X, Y, wall_gap(c, y), d0, c->ny);
	long m = clash(c, k, X, Y, x, y, d0);
	if (m >= 0)
		return hct_error(HCT_EDOMAIN,
				 "cell %ld at (%.6g, %.6g) overlaps cell %ld at (%.6g, %.6g) (closer "
				 "than the repulsion range %g)",
				 k, X, Y, m, c->ccx[m], c->ccy[m], d0);
	put(c, k, X, Y, x, y);
	return HCT_OK;
}

/* A lattice of slots: nr rows of nc cells, odd rows shifted by half a
 * pitch when staggered, rows spread evenly between the two at d0 from the
 * walls.  Its clearance: the smallest node gap between two neighbouring
 * slots less d0 (by translation symmetry one slot against its neighbours
 * says it all), negative if they clash or the rows do not fit. */
struct slots {
	long nr, nc;
	bool stagger;
	double y0, dy, px;
	double clear;
};

static void slot_xy(const struct slots *s, long r, long k, double *X, double *Y)
{
	*X = s->px * ((double)k + 0.5 + (s->stagger && (r & 1) ? 0.5 : 0.0));
	*Y = s->y0 + s->dy * (double)r;
}

/* The node gap between the contours, b taken as it is (no periodic image). */
static double plain_gap(long M, const double *xa, const double *ya, const double *xb,
			const double *yb)
{
	double d2 = INFINITY;
	for (long i = 0; i < M; i++)
		for (long j = 0; j < M; j++) {
			double dx = xa[i] - xb[j], dy = ya[i] - yb[j];
			d2 = fmin(d2, dx * dx + dy * dy);
		}
	return sqrt(d2);
}

static double slots_clearance(const struct hct_cells *c, struct slots *s, double *xa, double *ya,
			      double *xb, double *yb)
{
	const double W = (double)c->ny, d0 = c->p.range;
	double ymin = INFINITY, ymax = -INFINITY;
	for (long i = 0; i < c->M; i++) {
		ymin = fmin(ymin, c->ty[i]);
		ymax = fmax(ymax, c->ty[i]);
	}
	const double lo = d0 - ymin, hi = W - d0 - ymax;
	if (hi < lo)
		return -1.0;
	if (s->nr == 1) {
		s->y0 = 0.5 * (lo + hi);
		s->dy = 0.0;
	} else {
		s->y0 = lo;
		s->dy = (hi - lo) / (double)(s->nr - 1);
	}
	s->px = (double)c->nx / (double)s->nc;
	double X, Y, gap = INFINITY;
	slot_xy(s, 0, 0, &X, &Y);
	pose(c, X, Y, 0.0, xa, ya);
	/* Neighbours two columns either way in the same row and the two rows
	 * above (explicit positions: with one or two columns these are the
	 * slot's own periodic images). */
	for (long r = 0; r <= 2 && r < s->nr; r++)
		for (long k = -2; k <= 2; k++) {
			if (r == 0 && k == 0)
				continue;
			double Xb, Yb;
			slot_xy(s, r, k, &Xb, &Yb);
			pose(c, Xb, Yb, 0.0, xb, yb);
			gap = fmin(gap, plain_gap(c->M, xa, ya, xb, yb));
		}
	return gap - d0;
}

/* Contract: see cells.h. */
int hct_cells_place_random(struct hct_cells *c, unsigned long seed)
{
	const long N = c->N, M = c->M;
	const double d0 = c->p.range;
	if (N == 0)
		return HCT_OK;
	double *xa = malloc(4 * (size_t)M * sizeof(double));
	long *slot = malloc((size_t)N * sizeof(long));
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	if (!xa || !slot || !rng) {
		free(xa);
		free(slot);
		if (rng)
			gsl_rng_free(rng);
		return hct_error(HCT_ENOMEM, "no memory to place %ld cells", N);
	}
	double *ya = xa + M, *xb = ya + M, *yb = xb + M;
	double wx = 0.0, wy = 0.0;
	for (long i = 0; i < M; i++) {
		wx = fmax(wx, 2.0 * fabs(c->tx[i]));
		wy = fmax(wy, 2.0 * fabs(c->ty[i]));
	}
	/* Same-row neighbours need px > wx + d0; staggered rows may nest, but
	 * every other row must clear: dy > (wy + d0)/2. */
	const long ncmax = (long)floor((double)c->nx / (wx + d0));
	const long nrmax = 1 + (long)floor(2.0 * ((double)c->ny - 2.0 * d0 - wy) / (wy + d0));
	struct slots best = {0, 0, false, 0, 0, 0, -1.0};
	long most = 0;
	for (long nr = 1; nr <= nrmax; nr++)
		for (int st = 0; st < 2; st++) {
			if (st && nr == 1)
				continue;
			/* The fewest columns that hold N cells; also the most that
			 * fit, for the message. */
			long nc = (N + nr - 1) / nr;
			if (nc <= ncmax) {
				struct slots s = {nr, nc, st == 1, 0, 0, 0, 0};
				s.clear = slots_clearance(c, &s, xa, ya, xb, yb);
				if (s.clear >= 0.0 && s.clear > best.clear)
					best = s;
			}
			if (best.clear < 0.0)
				for (long k = ncmax; k >= 1 && nr * k > most; k--) {
					struct slots s = {nr, k, st == 1, 0, 0, 0, 0};
					if (slots_clearance(c, &s, xa, ya, xb, yb) >= 0.0) {
						most = nr * k;
						break;
					}
				}
		}
	if (best.clear < 0.0) {
		free(xa);
		free(slot);
		gsl_rng_free(rng);
		const double A = M_PI * c->p.R * c->p.R, LW = (double)c->nx * (double)c->ny;
		return hct_error(HCT_EDOMAIN,
				 "%ld cells (H_t = %.4g) do not fit in the %ld x %ld channel at the "
				 "repulsion range %g: at most %ld (H_t = %.4g)",
				 N, (double)N * A / LW, c->nx, c->ny, d0, most, (double)most * A / LW);
	}
	gsl_rng_set(rng, seed);
	const long ns = best.nr * best.nc;
	long *all = malloc((size_t)ns * sizeof(long));
	if (!all) {
		free(xa);
		free(slot);
		gsl_rng_free(rng);
		return hct_error(HCT_ENOMEM, "no memory to place %ld cells", N);
	}
	for (long i = 0; i < ns; i++)
		all[i] = i;
	gsl_ran_choose(rng, slot, (size_t)N, all, (size_t)ns, sizeof(long));
	free(all);
	/* Each cell shifted and turned at random within half the clearance
	 * (the other half is its neighbour's); a move that clashes with a
	 * cell placed before or comes near a wall is redrawn, at half the
	 * amplitude every four tries, and after 40 the cell takes its slot,
	 * which never clashes. */
	memset(c->placed, 0, (size_t)N * sizeof(bool));
	const double budget = 0.5 * best.clear;
	for (long k = 0; k < N; k++) {
		double X0, Y0;
		slot_xy(&best, slot[k] / best.nc, slot[k] % best.nc, &X0, &Y0);
		double amp = 1.0;
		for (int tries = 0;; tries++) {
			double a = tries < 40 ? amp : 0.0;
			double u1 = gsl_rng_uniform(rng), u2 = gsl_rng_uniform(rng);
			double u3 = gsl_rng_uniform(rng);
			double X = X0 + a * 0.25 * budget * (2.0 * u1 - 1.0);
			double Y = Y0 + a * 0.25 * budget * (2.0 * u2 - 1.0);
			double th = a * 0.5 * budget / c->rho_max * (2.0 * u3 - 1.0);
			pose(c, X, Y, th, xa, ya);
			if (a == 0.0 || (wall_gap(c, ya) >= d0 && clash(c, k, X, Y, xa, ya, d0) < 0)) {
				put(c, k, X, Y, xa, ya);
				break;
			}
			if (tries % 4 == 3)
				amp *= 0.5;
		}
	}
	free(xa);
	free(slot);
	gsl_rng_free(rng);
	return HCT_OK;
}

/* The walls' repulsion of nodes [i0, i1) added to fy. */
HCT_CELLS_CLONES static void wall_forces(const double *restrict y, double *restrict fy, long i0,
					 long i1, double W, double d0, double eps)
{
	const double id0 = 1.0 / d0;
#pragma omp simd
	for (long i = i0; i < i1; i++) {
		const double s0 = 1.0 - y[i] * id0, s1 = 1.0 - (W - y[i]) * id0;
		const double f = y[i] < d0 ? eps * s0 * s0 : W - y[i] < d0 ? -(eps * s1 * s1) : 0.0;
		fy[i] = y[i] < d0 || W - y[i] < d0 ? fy[i] + f : fy[i];
	}
}

/* Membrane and wall forces of cells [k0, k1) into fx, fy (zeroed first;
 * c->fx, c->fy or the team's c->fxs, c->fys):
 * the membranes of all those cells in one call (its vector passes run
 * over many cells at once), the walls node by node.  The same pass gives
 * each cell's largest |l - l0| and area, and so the guards of the
 * positions (bit 1 of c->bad, see guards()). */
static void cell_forces(struct hct_cells *c, long k0, long k1, double *fx, double *fy)
{
	const long M = c->M, i0 = k0 * M, i1 = k1 * M;
	const double W = (double)c->ny, d0 = c->p.range, eps = c->p.strength;
	const double l0 = c->rest.l0, A0 = c->rest.A0;
	const double *y = c->y;
	for (long i = i0; i < i1; i++)
		fx[i] = fy[i] = 0.0;
	hct_membrane_forces_many(&c->p.membrane, &c->rest, k1 - k0, c->x + i0, y + i0, fx + i0,
				 fy + i0, c->dl + k0, c->ar + k0);
	/* Selects rather than branches (wall_forces), so that the loop goes
	 * in vectors; a node beyond the range of both walls adds nothing
	 * (the channel is wider than 2 d0: at most one wall is in range).
	 * Times 1/d0 rather than over d0: a vector division per node cost as
	 * much as the rest (the same bits at d0 = 1). */
	wall_forces(y, fy, i0, i1, W, d0, eps);
	for (long k = k0; k < k1; k++) {
		const double strain = l0 > 0.0 ? c->dl[k] / l0 : 0.0;
		const double da = fabs(c->ar[k] - A0) / A0;
		c->bad[k] = !(strain <= c->p.strain_max) || !(da <= c->p.area_max);
	}
}

/* The bins of all nodes and the cell list: nodes pushed on the head of
 * their bin in reverse order, so each bin lists its nodes in increasing
 * order.  The heads are -1 between searches: only the bins used are reset
 * after (unbin). */
static void link_bins(struct hct_cells *c)
{
	const long n = c->N * c->M;
	const double L = (double)c->nx;
	for (long i = 0; i < n; i++) {
		const double x = c->x[i];
		double xr = x >= 0.0 && x < L ? x : x - L * floor(x / L);
		long bx = (long)(xr / c->bx), by = (long)(c->y[i] / c->by);
		bx = bx < 0 ? 0 : bx >= c->nbx ? c->nbx - 1 : bx;
		by = by < 0 ? 0 : by >= c->nby ? c->nby - 1 : by;
		c->binx[i] = bx;
		c->biny[i] = by;
		c->bin[i] = by * c->nbx + bx;
	}
	for (long i = n - 1; i >= 0; i--) {
		c->next[i] = c->head[c->bin[i]];
		c->head[c->bin[i]] = i;
	}
}

static void unbin(struct hct_cells *c)
{
	for (long i = 0; i < c->N * c->M; i++)
		c->head[c->bin[i]] = -1;
}

/* Whether nodes i < j may repel: of different cells, or of one cell more
 * than two nodes apart along its contour. */
static inline bool may_repel(long M, long i, long j)
{
	const long ki = i / M, kj = j / M;
	if (ki != kj)
		return true;
	long sep = j - i;
	if (sep > M / 2)
		sep = M - sep;
	return sep > 2;
}

/* The pair i < j's repulsion eps (1 - d/d0)^2 along the separation, if
 * they are closer than d0 (nothing at all otherwise: pairs beyond the
 * range add no term, not even a zero). */
static inline void repel_pair(struct hct_cells *c, long i, long j, double L, double d0,
			      double eps)
{
	const double dy = c->y[i] - c->y[j];
	if (fabs(dy) >= d0)
		return;
	const double dx = min_image(c->x[i] - c->x[j], L);
	if (fabs(dx) >= d0)
		return;
	const double d2 = dx * dx + dy * dy;
	if (d2 >= d0 * d0 || d2 == 0.0)
		return;
	const double d = sqrt(d2), s = 1.0 - d / d0, f = eps * s * s / d;
	c->fx[i] += f * dx;
	c->fy[i] += f * dy;
	c->fx[j] -= f * dx;
	c->fy[j] -= f * dy;
}

/* The candidates j > i of node i closer than rc along both axes (the bins
 * around its own, every distinct one once), sorted, into c->cand: their
 * count, or -1 when there are more than the room. */
static int candidates(struct hct_cells *c, long i, double rc)
{
	enum { CMAX = (int)(sizeof c->cand / sizeof c->cand[0]) };
	const long M = c->M, nbx = c->nbx, nby = c->nby, bx = c->binx[i], by = c->biny[i];
	const double L = (double)c->nx, xi = c->x[i], yi = c->y[i];
	long cols[3];
	int nc = 0;
	if (nbx >= 3) {
		cols[0] = bx == 0 ? nbx - 1 : bx - 1;
		cols[1] = bx;
		cols[2] = bx == nbx - 1 ? 0 : bx + 1;
		nc = 3;
	} else {
		for (long q = 0; q < nbx; q++)
			cols[nc++] = q;
	}
	int m = 0;
	for (long qy = by > 0 ? by - 1 : 0; qy <= by + 1 && qy < nby; qy++)
		for (int a = 0; a < nc; a++)
			for (long j = c->head[qy * nbx + cols[a]]; j >= 0; j = c->next[j]) {
				if (j <= i || fabs(yi - c->y[j]) >= rc ||
				    fabs(min_image(xi - c->x[j], L)) >= rc || !may_repel(M, i, j))
					continue;
				if (m == CMAX)
					return -1;
				/* Insertion: the lists are short. */
				int p = m++;
				while (p > 0 && c->cand[p - 1] > j) {
					c->cand[p] = c->cand[p - 1];
					p--;
				}
				c->cand[p] = j;
			}
	return m;
}

/* The pair list: every pair i < j that may repel and is closer than
 * (1 + SKIN) d0 along both axes, in the order of i then j; npairs -1 when
 * it does not fit (or a node has more candidates than the room). */
static void build_pairs(struct hct_cells *c)
{
	const long n = c->N * c->M;
	const double rc = (1.0 + SKIN) * c->p.range;
	long np = 0;
	link_bins(c);
	for (long i = 0; i < n && np >= 0; i++) {
		const int m = candidates(c, i, rc);
		if (m < 0 || np + m > c->pcap) {
			np = -1;
			break;
		}
		for (int a = 0; a < m; a++) {
			c->pairs[2 * np] = i;
			c->pairs[2 * np + 1] = c->cand[a];
			np++;
		}
	}
	unbin(c);
	c->npairs = np;
	memcpy(c->xref, c->x, (size_t)n * sizeof(double));
	memcpy(c->yref, c->y, (size_t)n * sizeof(double));
}

/* Whether every node of [i0, i1) is still within SKIN d0 / 2 of where
 * the list was built (then no pair outside the list has come within d0:
 * each of its nodes moved less than half the skin).  Non-finite
 * positions fail. */
HCT_CELLS_CLONES static bool list_near(const struct hct_cells *c, long i0, long i1)
{
	const double h = 0.5 * SKIN * c->p.range, h2 = h * h;
	/* A count of the nodes not known to be within h (NaN compares
	 * false): exact in any order, so the loop goes in vectors; the
	 * arrays by restrict pointers, without which GCC vectorised the
	 * addresses and loaded the values one by one. */
	const double *restrict x = c->x, *restrict y = c->y;
	const double *restrict xr = c->xref, *restrict yr = c->yref;
	double far = 0.0;
#pragma omp simd reduction(+ : far)
	for (long i = i0; i < i1; i++) {
		const double dx = x[i] - xr[i], dy = y[i] - yr[i];
		far += dx * dx + dy * dy < h2 ? 0.0 : 1.0;
	}
	return far == 0.0;
}

/* The repulsion of all pairs closer than d0, added in the order of i then
 * j (i < j): from the pair list, rebuilt when a node has moved more than
 * half the skin since it was built, or, when the list does not fit, from
 * the same search done now.  Both give the terms in the same order, and
 * the list only adds pairs that add nothing: the forces do not depend on
 * when the list was built, so a restart gives the bits of an unbroken run,
 * and the thread count does not enter.  near: whether the list exists
 * and every node is within half the skin of where it was built. */
static void repulsion_near(struct hct_cells *c, bool near)
{
	const double L = (double)c->nx, d0 = c->p.range, eps = c->p.strength;
	if (!near)
		build_pairs(c);
	if (c->npairs >= 0) {
		const long *q = c->pairs;
		for (long m = 0; m < c->npairs; m++)
			repel_pair(c, q[2 * m], q[2 * m + 1], L, d0, eps);
		return;
	}
	const long n = c->N * c->M;
	link_bins(c);
	for (long i = 0; i < n; i++) {
		const int m = candidates(c, i, d0);
		if (m >= 0) {
			for (int a = 0; a < m; a++)
				repel_pair(c, i, c->cand[a], L, d0, eps);
			continue;
		}
		/* More than the room within d0 of one node: all of them, in
		 * order, by a scan of the nodes above it. */
		for (long j = i + 1; j < n; j++)
			if (may_repel(c->M, i, j))
				repel_pair(c, i, j, L, d0, eps);
	}
	unbin(c);
}

/* The repulsion, the list's validity tested here. */
static void repulsion(struct hct_cells *c)
{
	repulsion_near(c, c->npairs >= 0 && list_near(c, 0, c->N * c->M));
}

void hct_cells_forces(struct hct_cells *c)
{
	const long N = c->N;
	if (c->nt <= 1) {
		cell_forces(c, 0, N, c->fx, c->fy);
	} else {
		/* Each cell's own forces touch only its nodes. */
#pragma omp parallel num_threads(c->nt)
		{
			const long t = omp_get_thread_num(), nt = omp_get_num_threads();
			cell_forces(c, N * t / nt, N * (t + 1) / nt, c->fx, c->fy);
		}
	}
	repulsion(c);
}

/* X += U for cells [k0, k1), each shifted by L as a whole when its node 0
 * leaves [0, L); bit 2 of c->bad when a node of the cell is now outside
 * 0 <= y <= W (or not finite). */
static void advect(struct hct_cells *c, long k0, long k1, double L)
{
	const long M = c->M;
	const double W = (double)c->ny;
	for (long k = k0; k < k1; k++) {
		double *x = c->x + k * M, *y = c->y + k * M;
		const double *u = c->ux + k * M, *v = c->uy + k * M;
		double out = 0.0;
#pragma omp simd reduction(+ : out)
		for (long i = 0; i < M; i++) {
			x[i] += u[i];
			y[i] += v[i];
			out += x[i] - x[i] == 0.0 && y[i] >= 0.0 && y[i] <= W ? 0.0 : 1.0;
		}
		double sh = x[0] >= L ? -L : x[0] < 0.0 ? L : 0.0;
		if (sh != 0.0)
			for (long i = 0; i < M; i++)
				x[i] += sh;
		c->bad[k] = out != 0.0 ? 2 : 0;
	}
}

/* The guards of cells [k0, k1) into bit 1 of c->bad: the strain or the
 * area change beyond its guard (any non-finite position makes the area
 * non-finite and trips it).  The forces find the same from their own pass
 * (cell_forces); this is for the positions of the last step of a call,
 * and for a step that put a node out of the channel, whose guards come
 * before the message about the node. */
static void guards(struct hct_cells *c, long k0, long k1)
{
	const long M = c->M;
	for (long k = k0; k < k1; k++) {
		struct hct_membrane_geom g;
		hct_membrane_geometry(&c->rest, c->x + k * M, c->y + k * M, &g);
		const double da = fabs(g.area - c->rest.A0) / c->rest.A0;
		c->bad[k] = (unsigned char)((c->bad[k] & ~1) | (!(g.strain_max <= c->p.strain_max) ||
								 !(da <= c->p.area_max)));
	}
}

/* HCT_EUNSTABLE naming the first cell whose guard (bit 1 of c->bad)
 * tripped at step t, or HCT_OK. */
static int guard_error(const struct hct_cells *c, long t)
{
	for (long k = 0; k < c->N; k++) {
		if (!(c->bad[k] & 1))
			continue;
		struct hct_membrane_geom g;
		hct_cells_geometry(c, k, &g);
		double da = fabs(g.area - c->rest.A0) / c->rest.A0;
		return hct_error(HCT_EUNSTABLE,
				 "step %ld: cell %ld diverged (edge strain %.3g, guard %g; "
				 "area change %.3g, guard %g)",
				 t, k, g.strain_max, c->p.strain_max, da, c->p.area_max);
	}
	return HCT_OK;
}

/* The threads of the cells' part of the step: the lattice's (its rule for
 * the default 0: one below 2^14 nodes, where a barrier costs more than
 * the work it shares). */
static int threads(const struct hct_lbm *lb)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	if (p->threads > 0)
		return p->threads;
	return p->nx * p->ny < 16384 ? 1 : omp_get_max_threads();
}

/* The positions' checks at the start of step t: the guards of the
 * positions the last step left, if there was one (moved), then every
 * node within the channel and finite.  Its node test is advect's: a
 * step that flagged a node (bit 2 of c->bad) ends the call here. */
static int check_positions(struct hct_cells *c, long t, bool moved)
{
	const long nn = c->N * c->M, M = c->M;
	const double W = (double)c->ny;
	int st;
	if (moved) {
		guards(c, 0, c->N);
		if ((st = guard_error(c, t)))
			return st;
	}
	for (long i = 0; i < nn; i++)
		if (!isfinite(c->x[i]) || !(c->y[i] >= 0.0 && c->y[i] <= W))
			return hct_error(isfinite(c->x[i]) && isfinite(c->y[i]) ? HCT_EDOMAIN
										: HCT_EUNSTABLE,
					 "step %ld: cell %ld, node %ld at (%.6g, %.6g) "
					 "left the channel 0 <= y <= %g",
					 t, i / M, i % M, c->x[i], c->y[i], W);
	return HCT_OK;
}

/* Whether a node of cells [k0, k1) left the channel at the last step. */
static bool flagged(const struct hct_cells *c, long k0, long k1)
{
	for (long k = k0; k < k1; k++)
		if (c->bad[k] & 2)
			return true;
	return false;
}

/* Whether a guard of cells [k0, k1) tripped in the last forces. */
static bool tripped(const struct hct_cells *c, long k0, long k1)
{
	for (long k = k0; k < k1; k++)
		if (c->bad[k] & 1)
			return true;
	return false;
}

/* The n steps on one thread.  The guards of the positions a step leaves
 * come from the forces of the next step, which compute the lengths and
 * areas anyway: the failed step's state is still untouched then (the
 * forces are scratch), and the last step's positions get guards() of
 * their own.  A step that put a node outside (advect flags it) has the
 * positions' checks at the start of the next, the guards first. */
static int steps_one(struct hct_cells *c, struct hct_lbm *lb, long n, double *Fx, double *Fy,
		     double *u, double *v)
{
	const long N = c->N, M = c->M, nn = N * M;
	int st;
	for (long s = 0; s < n; s++) {
		const long t = hct_lbm_time(lb);
		if (s > 0 && flagged(c, 0, N))
			return check_positions(c, t, true);
		if ((st = hct_ibm_weights_begin(c->ib, (size_t)nn)))
			return st;
		cell_forces(c, 0, N, c->fx, c->fy);
		const long wbad = hct_ibm_weights_range(c->ib, 0, nn, c->x, c->y);
		repulsion(c);
		if (s > 0 && (st = guard_error(c, t)))
			return st;
		if ((st = hct_ibm_weights_end(c->ib, (size_t)nn, wbad, c->x, c->y)))
			return st;
		hct_ibm_spread_set(c->ib, c->fx, c->fy, Fx, Fy, 1);
		/* The lattice step leaves the velocity of the state it started
		 * from, with the half-force of the field just spread: the
		 * velocity at X(t) of step 3, taken from the collision rather
		 * than from a pass of its own; the positions are moved after
		 * the fluid, which does not read them. */
		hct_lbm_step_velocity(lb, u, v);
		hct_ibm_interpolate_range(c->ib, 0, nn, u, v, c->ux, c->uy);
		advect(c, 0, N, (double)c->nx);
	}
	if (n > 0) {
		guards(c, 0, N);
		return guard_error(c, hct_lbm_time(lb));
	}
	return HCT_OK;
}

/* The n steps of steps_one in one parallel region of nt threads.  Thread
 * r of m owns the cells [N r / m, N (r + 1) / m), their nodes, forces,
 * weights and motion, and the rows [ny r / m, ny (r + 1) / m) of the
 * force field and of the fluid (the lattice's bands in
 * hct_lbm_step_velocity_in_region), so that a step has three barriers:
 *   own cells' forces, weights and pair list test | barrier |
 *   one thread: the flags of the last step, repulsion (all nodes), the
 *   guards, the weights' end | barrier |
 *   own rows: field cleared and spread, fluid step | barrier |
 *   own cells: interpolation, advection,
 * and the next step's forces follow the advection of the same cells.
 * What stops a step (a flagged node, a tripped guard, a node outside for
 * the weights) is found by the one thread before any spreading and
 * leaves the region on every thread at once; the messages are made after
 * it, on the calling thread, as steps_one makes them.  A thread whose
 * cells were flagged skips their forces (which would clear the flags).
 * The forces go to the spare arrays c->fxs, c->fys, swapped in by the
 * one thread when the step goes on: a step stopped by a flag leaves
 * c->fx, c->fy those of the last step, as steps_one does. */
static int steps_team(struct hct_cells *c, struct hct_lbm *lb, long n, double *Fx, double *Fy,
		      double *u, double *v, int nt)
{
	enum { TMAX = 64 };
	const long N = c->N, M = c->M, nn = N * M, ny = c->ny;
	const double L = (double)c->nx;
	long first[TMAX];
	bool near[TMAX];
	long wbad = -1;
	bool flag = false, gbad = false;
	int st;
	if ((st = hct_ibm_weights_begin(c->ib, (size_t)nn)))
		return st;
#pragma omp parallel num_threads(nt < TMAX ? nt : TMAX)
	{
		const long r = omp_get_thread_num(), m = omp_get_num_threads();
		const long k0 = N * r / m, k1 = N * (r + 1) / m;
		const long j0 = ny * r / m, j1 = ny * (r + 1) / m;
		long s = 0;
		for (; s < n; s++) {
			first[r] = -1;
			near[r] = false;
			if (s == 0 || !flagged(c, k0, k1)) {
				cell_forces(c, k0, k1, c->fxs, c->fys);
				first[r] = hct_ibm_weights_range(c->ib, k0 * M, k1 * M, c->x, c->y);
				near[r] = c->npairs >= 0 && list_near(c, k0 * M, k1 * M);
			}
#pragma omp barrier
#pragma omp single
			{
				flag = s > 0 && flagged(c, 0, N);
				if (!flag) {
					double *fx = c->fx, *fy = c->fy;
					c->fx = c->fxs;
					c->fy = c->fys;
					c->fxs = fx;
					c->fys = fy;
					bool all = true;
					for (long q = 0; q < m; q++)
						all = all && near[q];
					repulsion_near(c, all);
					/* The bands are in node order: the first band
					 * with a bad node has the first one. */
					for (long q = 0; q < m && wbad < 0; q++)
						wbad = first[q];
					gbad = s > 0 && tripped(c, 0, N);
					if (!gbad && wbad < 0)
						hct_ibm_weights_end(c->ib, (size_t)nn, -1, c->x, c->y);
				}
			}
			if (flag || gbad || wbad >= 0)
				break;
			hct_ibm_spread_band(c->ib, c->fx, c->fy, Fx, Fy, j0, j1);
			hct_lbm_step_velocity_in_region(lb, u, v);
			hct_ibm_interpolate_range(c->ib, k0 * M, k1 * M, u, v, c->ux, c->uy);
			advect(c, k0, k1, L);
		}
		/* The last positions' guards, of the own cells. */
		if (s == n)
			guards(c, k0, k1);
	}
	const long t = hct_lbm_time(lb);
	if (flag)
		return check_positions(c, t, true);
	if (gbad)
		return guard_error(c, t);
	if (wbad >= 0) {
		hct_ibm_weights_begin(c->ib, (size_t)nn);
		return hct_ibm_weights_end(c->ib, (size_t)nn, wbad, c->x, c->y);
	}
	return guard_error(c, t);
}

/* Contract: see cells.h. */
int hct_cells_step(struct hct_cells *c, struct hct_lbm *lb, long n)
{
	int st;
	double *Fx, *Fy;
	if ((st = hct_lbm_force_field(lb, &Fx, &Fy)))
		return st;
	for (long k = 0; k < c->N; k++)
		if (!c->placed[k])
			return hct_error(HCT_EINVAL, "cell %ld has not been placed", k);
	const int nt = c->nt = threads(lb);
	double *u = c->uv, *v = c->uv + c->nx * c->ny;
	if (n <= 0)
		return HCT_OK;
	/* The positions before the first step (what an earlier call's last
	 * step flagged, or the caller moved since, is found here). */
	if ((st = check_positions(c, hct_lbm_time(lb), false)))
		return st;
	return nt > 1 ? steps_team(c, lb, n, Fx, Fy, u, v, nt) : steps_one(c, lb, n, Fx, Fy, u, v);
}
