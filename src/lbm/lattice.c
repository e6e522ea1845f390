/* lattice.c — D2Q9 TRT/BGK lattice Boltzmann with Guo forcing: the fused
 * stream-and-collide kernel in the in-place AA pattern, and the moments
 * (see lattice.h).
 *
 * One time step at node r: the populations arrive from the neighbours,
 *     f_q(r, t) = f*_q(r - c_q, t - 1)         (streaming)
 *     f_q(r, t) = f*_qbar(r, t - 1)            (if r - c_q is behind a wall:
 *                                               half-way bounce-back, qbar = -q)
 * then the TRT collision with the force density F,
 *     rho = sum f,  u = (sum f c + F/2) / rho,
 *     f*_q = f_q - w+ (f+_q - e+_q) - w- (f-_q - e-_q)
 *                + (1 - w+/2) S+_q + (1 - w-/2) S-_q,
 * where f+- = (f_q +- f_qbar)/2 and the equilibrium
 *     e+_q = w_q rho (1 + 9/2 (c.u)^2 - 3/2 u.u),   e-_q = 3 w_q rho c.u,
 * and Guo's source S_q = w_q (3 (c - u).F + 9 (c.u)(c.F)) split as
 *     S+_q = w_q (9 (c.u)(c.F) - 3 u.F),            S-_q = 3 w_q c.F.
 * w+ = 1/tau sets nu = (tau - 1/2)/3; w- follows from the magic parameter
 * Lambda = (1/w+ - 1/2)(1/w- - 1/2).  BGK is w- = w+.  With Lambda = 3/16
 * the bounce-back wall of a Poiseuille flow lies exactly half-way between
 * nodes for every tau (Ginzburg & d'Humieres, Phys. Rev. E 68, 066614 (2003)),
 * so the computed parabola is exact to round-off.
 *
 * Memory: one array A, updated in place with the AA pattern (Bailey, Myre,
 * Walsh, Lilja & Saar, Proc. 38th ICPP, 550 (2009)).  At even t, A[q][x] is the
 * pre-collision f_q(x, t).  An even step is local: collide and store f*_q
 * in the opposite slot A[qbar][x].  An odd step reads the populations
 * arriving at x, f_q = A[qbar][x - c_q] (A[q][x] behind a wall), collides
 * and pushes f*_q to A[q][x + c_q] (A[qbar][x] towards a wall), which is
 * the natural pre-collision state of t + 1 again.  Every location is read
 * and written by one node only, so the rows can be updated in any order and
 * by any number of threads with the same bits.  Against two arrays with a
 * pull step it moves each cache line once in each direction and halves the
 * memory, and is the faster of the two on lattices that do not fit in
 * cache.
 */
#include "lbm/lattice.h"
#include "core/status.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#define ALWAYS_INLINE static inline __attribute__((always_inline))

/* Velocities c_q = (cx, cy): rest, four axes, four diagonals. */
static const int cx[HCT_LBM_Q] = {0, 1, 0, -1, 0, 1, -1, -1, 1};
static const int cy[HCT_LBM_Q] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
static const int opp[HCT_LBM_Q] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
#define W0 (4.0 / 9.0)
#define W1 (1.0 / 9.0)
#define W2 (1.0 / 36.0)

struct hct_lbm {
	struct hct_lbm_params p;
	long nx, ny;
	size_t n;                 /* nodes */
	double *A;                /* the populations f_q - w_q, AA layout */
	double *B;                /* second array of the copy benchmark only */
	double *fx, *fy;          /* per-node force field, NULL until enabled */
	double wp, wm, ap, am;    /* w+, w-, 1 - w+/2, 1 - w-/2 */
	bool moving;              /* a wall moves */
	double wallc[HCT_LBM_Q];  /* 6 w_q c_q.u_w of the wall population q comes from */
	long t;
	double *rowsum;           /* 6 * ny partial sums for hct_lbm_observe */
};

struct hct_lbm_params hct_lbm_params_default(void)
{
	struct hct_lbm_params p = {
		.nx = 4, .ny = 16, .tau = 1.0, .collision = HCT_LBM_TRT,
		.magic = 3.0 / 16.0, .gx = 0.0, .gy = 0.0, .wall_u = {0.0, 0.0}, .threads = 0,
	};
	return p;
}

double hct_lbm_viscosity(double tau)
{
	return (tau - 0.5) / 3.0;
}

/* Contract: HCT_OK or HCT_EINVAL/HCT_EDOMAIN naming the first bad field. */
int hct_lbm_params_check(const struct hct_lbm_params *p)
{
	if (p->nx < 1 || p->ny < 1)
		return hct_error(HCT_EINVAL, "lattice %ld x %ld: both sizes must be >= 1",
				 p->nx, p->ny);
	if ((double)p->nx * (double)p->ny * HCT_LBM_Q * 8.0 > 0.25 * (double)SIZE_MAX)
		return hct_error(HCT_EINVAL, "lattice %ld x %ld is too large", p->nx, p->ny);
	if (!(p->tau > 0.5) || !isfinite(p->tau))
		return hct_error(HCT_EDOMAIN,
				 "tau = %.10g: must be > 1/2 (viscosity (tau - 1/2)/3 > 0)",
				 p->tau);
	if (p->collision != HCT_LBM_TRT && p->collision != HCT_LBM_BGK)
		return hct_error(HCT_EINVAL, "unknown collision operator %d", (int)p->collision);
	if (p->collision == HCT_LBM_TRT && (!(p->magic > 0.0) || !isfinite(p->magic)))
		return hct_error(HCT_EDOMAIN, "magic parameter %.10g: must be > 0", p->magic);
	if (!isfinite(p->gx) || !isfinite(p->gy))
		return hct_error(HCT_EINVAL, "body force is not finite");
	for (int w = 0; w < 2; w++)
		if (!(fabs(p->wall_u[w]) < 0.3))
			return hct_error(HCT_EDOMAIN,
					 "wall velocity %.10g at y = %s: must be finite with |u| < 0.3 "
					 "(Mach number u/c_s < 0.5)",
					 p->wall_u[w], w ? "W" : "0");
	if (p->threads < 0)
		return hct_error(HCT_EINVAL, "threads = %d: must be >= 0", p->threads);
	return HCT_OK;
}

static double *alloc_doubles(size_t n)
{
	size_t bytes = n * sizeof(double);
	bytes = (bytes + 63) / 64 * 64;
	return aligned_alloc(64, bytes ? bytes : 64);
}

int hct_lbm_alloc(struct hct_lbm **out, const struct hct_lbm_params *p)
{
	struct hct_lbm *lb;
	int st = hct_lbm_params_check(p);
	*out = NULL;
	if (st)
		return st;
	if (!(lb = calloc(1, sizeof *lb)))
		return hct_error(HCT_ENOMEM, "no memory for the lattice");
	lb->p = *p;
	lb->nx = p->nx;
	lb->ny = p->ny;
	lb->n = (size_t)p->nx * (size_t)p->ny;
	lb->A = alloc_doubles(HCT_LBM_Q * lb->n);
	lb->rowsum = alloc_doubles(6 * (size_t)lb->ny);
	if (!lb->A || !lb->rowsum) {
		hct_lbm_free(lb);
		return hct_error(HCT_ENOMEM, "no memory for a %ld x %ld lattice (%.3g MB)",
				 p->nx, p->ny, HCT_LBM_Q * 8.0 * (double)p->nx * (double)p->ny / 1e6);
	}
	lb->wp = 1.0 / p->tau;
	if (p->collision == HCT_LBM_BGK)
		lb->wm = lb->wp;
	else
		lb->wm = 1.0 / (0.5 + p->magic / (p->tau - 0.5));
	lb->ap = 1.0 - 0.5 * lb->wp;
	lb->am = 1.0 - 0.5 * lb->wm;
	lb->moving = p->wall_u[0] != 0.0 || p->wall_u[1] != 0.0;
	for (int q = 0; q < HCT_LBM_Q; q++) {
		double w = q == 0 ? W0 : q < 5 ? W1 : W2;
		/* A population moving up (cy > 0) left the bottom wall. */
		double uw = cy[q] > 0 ? p->wall_u[0] : cy[q] < 0 ? p->wall_u[1] : 0.0;
		lb->wallc[q] = 6.0 * w * cx[q] * uw;
	}
	*out = lb;
	return hct_lbm_init(lb, 1.0, 0.0, 0.0);
}

void hct_lbm_free(struct hct_lbm *lb)
{
	if (!lb)
		return;
	free(lb->A);
	free(lb->B);
	free(lb->fx);
	free(lb->fy);
	free(lb->rowsum);
	free(lb);
}

const struct hct_lbm_params *hct_lbm_get_params(const struct hct_lbm *lb)
{
	return &lb->p;
}

void hct_lbm_set_threads(struct hct_lbm *lb, int threads)
{
	lb->p.threads = threads > 0 ? threads : 0;
}

/* By default a lattice below 2^14 nodes runs on one thread: a step then
 * takes tens of microseconds, and on a loaded machine each OpenMP barrier
 * can cost a scheduler time slice (a 240-node channel ran 10x slower on
 * two busy cores than on one).  An explicit thread count is obeyed. */
static int nthreads(const struct hct_lbm *lb)
{
	if (lb->p.threads > 0)
		return lb->p.threads;
	return lb->n < 16384 ? 1 : omp_get_max_threads();
}

/* The collision of one node, in place on its nine populations, stored as
 * deviations h_q = f_q - w_q from the rest state: the numbers are then of
 * the size of the flow, not of the density, and round-off in the mass is
 * smaller by the same factor (Skordos, Phys. Rev. E 48, 4823 (1993)).
 * Nine scalars rather than an array so that "omp simd" keeps them in
 * vector registers. */
#define H(k) (*h##k)
ALWAYS_INLINE void collide(double *restrict h0, double *restrict h1, double *restrict h2,
			   double *restrict h3, double *restrict h4, double *restrict h5,
			   double *restrict h6, double *restrict h7, double *restrict h8,
			   double Fx, double Fy, double wp, double wm, double ap, double am,
			   double *restrict uxo, double *restrict uyo)
{
	const double drho = H(0) + H(1) + H(2) + H(3) + H(4) + H(5) + H(6) + H(7) + H(8);
	const double rho = 1.0 + drho;
	const double mx = H(1) - H(3) + H(5) - H(6) - H(7) + H(8);
	const double my = H(2) - H(4) + H(5) + H(6) - H(7) - H(8);
	const double ir = 1.0 / rho;
	const double ux = (mx + 0.5 * Fx) * ir, uy = (my + 0.5 * Fy) * ir;
	*uxo = ux;
	*uyo = uy;
	const double usq = 1.5 * (ux * ux + uy * uy);
	const double uF = 3.0 * (ux * Fx + uy * Fy);
	/* The relaxation written with the per-node factors of each weight
	 * class w: w+ (e+ - w) + (1 - w+/2) S+ = w K + c.u (B c.u + C c.F) and
	 * w- e- + (1 - w-/2) S- = E c.u + G c.F, with
	 * K = w+ (drho - rho 3/2 u.u) - (1 - w+/2) 3 u.F, B = 9/2 w w+ rho,
	 * C = 9 w (1 - w+/2), E = 3 w w- rho, G = 3 w (1 - w-/2). */
	const double K = wp * (drho - rho * usq) - ap * uF;
	const double hp = 0.5 * wp, hm = 0.5 * wm;
	const double B1 = 0.5 * wp * rho, B2 = 0.125 * wp * rho;
	const double C1 = ap, C2 = 0.25 * ap;
	const double E1 = wm * rho * (1.0 / 3.0), E2 = wm * rho * (1.0 / 12.0);
	const double G1 = am * (1.0 / 3.0), G2 = am * (1.0 / 12.0);
	const double K1 = W1 * K, K2 = W2 * K;
	H(0) += W0 * K - wp * H(0);
#define HCT_LBM_PAIR(i, o, cu, cF, k)                                          \
	do {                                                                   \
		const double cu_ = (cu), cF_ = (cF);                           \
		const double dp = K##k + cu_ * (B##k * cu_ + C##k * cF_) - hp * (H(i) + H(o)); \
		const double dm = E##k * cu_ + G##k * cF_ - hm * (H(i) - H(o)); \
		H(i) += dp + dm;                                               \
		H(o) += dp - dm;                                               \
	} while (0)
	HCT_LBM_PAIR(1, 3, ux, Fx, 1);
	HCT_LBM_PAIR(2, 4, uy, Fy, 1);
	HCT_LBM_PAIR(5, 7, ux + uy, Fx + Fy, 2);
	HCT_LBM_PAIR(6, 8, uy - ux, Fy - Fx, 2);
#undef HCT_LBM_PAIR
}
#undef H
#define COLLIDE_ARRAY(f, Fx, Fy, lb, uxo, uyo)                                        \
	collide(&(f)[0], &(f)[1], &(f)[2], &(f)[3], &(f)[4], &(f)[5], &(f)[6], &(f)[7], \
		&(f)[8], Fx, Fy, (lb)->wp, (lb)->wm, (lb)->ap, (lb)->am, uxo, uyo)

/* The kernel is compute-bound at SSE2 width on recent x86 cores, so the
 * row functions are also compiled for AVX2 and AVX-512 and chosen at load
 * time by the CPU (GCC/Clang function multiversioning; other compilers and
 * machines get the baseline).  Without FMA contraction (off in ISO C mode)
 * every version rounds identically: results do not depend on the CPU. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HCT_LBM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define HCT_LBM_CLONES
#endif

/* The force at node i: the uniform density plus the field, if any. */
#define FORCE_X(lb, field, i) ((field) ? (lb)->p.gx + (lb)->fx[i] : (lb)->p.gx)
#define FORCE_Y(lb, field, i) ((field) ? (lb)->p.gy + (lb)->fy[i] : (lb)->p.gy)

/* Even step, row j: local collision, each f*_q stored in slot qbar.
 * With collide false (the copy reference) it only swaps the slots; with
 * store the collision's velocity goes to uo, vo. */
ALWAYS_INLINE void even_row(const struct hct_lbm *lb, double *A, long j, bool field,
			    bool do_collide, bool store, double *uo, double *vo)
{
	const size_t N = lb->n, r = (size_t)j * lb->nx;
	double *restrict a0 = A + r, *restrict a1 = A + N + r, *restrict a2 = A + 2 * N + r;
	double *restrict a3 = A + 3 * N + r, *restrict a4 = A + 4 * N + r;
	double *restrict a5 = A + 5 * N + r, *restrict a6 = A + 6 * N + r;
	double *restrict a7 = A + 7 * N + r, *restrict a8 = A + 8 * N + r;
	const double *restrict fxr = field ? lb->fx + r : NULL;
	const double *restrict fyr = field ? lb->fy + r : NULL;
	double *restrict uor = store ? uo + r : NULL, *restrict vor = store ? vo + r : NULL;
	const double gx = lb->p.gx, gy = lb->p.gy;
	const double wp = lb->wp, wm = lb->wm, ap = lb->ap, am = lb->am;
#pragma omp simd
	for (long x = 0; x < lb->nx; x++) {
		double h0 = a0[x], h1 = a1[x], h2 = a2[x], h3 = a3[x], h4 = a4[x];
		double h5 = a5[x], h6 = a6[x], h7 = a7[x], h8 = a8[x];
		if (do_collide) {
			double Fx = gx, Fy = gy, ux, uy;
			if (field) {
				Fx += fxr[x];
				Fy += fyr[x];
			}
			collide(&h0, &h1, &h2, &h3, &h4, &h5, &h6, &h7, &h8, Fx, Fy, wp, wm, ap, am,
				&ux, &uy);
			if (store) {
				uor[x] = ux;
				vor[x] = uy;
			}
		}
		a0[x] = h0;
		a3[x] = h1;
		a4[x] = h2;
		a1[x] = h3;
		a2[x] = h4;
		a7[x] = h5;
		a8[x] = h6;
		a5[x] = h7;
		a6[x] = h8;
	}
}

/* Odd step, row j: where node (x, j) reads population q (rd[q][x'] with
 * x' = x - c_q wrapped, or x behind a wall) and writes f*_q (wr[q][x'']
 * with x'' = x + c_q wrapped, or x towards a wall). */
ALWAYS_INLINE void odd_slots(const struct hct_lbm *lb, const double *A, long j, const double **rd,
			     size_t *wr, bool *rwall, bool *wwall)
{
	const size_t N = lb->n;
	const long nx = lb->nx;
	for (int q = 0; q < HCT_LBM_Q; q++) {
		long jr = j - cy[q], jw = j + cy[q];
		rwall[q] = jr < 0 || jr >= lb->ny;
		wwall[q] = jw < 0 || jw >= lb->ny;
		rd[q] = rwall[q] ? A + (size_t)q * N + (size_t)j * nx
				 : A + (size_t)opp[q] * N + (size_t)jr * nx;
		wr[q] = wwall[q] ? (size_t)opp[q] * N + (size_t)j * nx
				 : (size_t)q * N + (size_t)jw * nx;
	}
}

/* x + c with |c| <= 1 on the periodic axis 0..nx-1 (no division: on
 * narrow channels the end columns are a large part of the work). */
static inline long wrap(long x, long nx)
{
	return x < 0 ? x + nx : x >= nx ? x - nx : x;
}

ALWAYS_INLINE void odd_node(const struct hct_lbm *lb, double *A, const double **rd,
			    const size_t *wr, const bool *rwall, const bool *wwall, long j, long x,
			    bool field, bool do_collide, bool store, double *uo, double *vo)
{
	const long nx = lb->nx;
	const size_t i = (size_t)j * nx + x;
	double f[HCT_LBM_Q];
	for (int q = 0; q < HCT_LBM_Q; q++)
		f[q] = rd[q][rwall[q] ? x : wrap(x - cx[q], nx)];
	if (do_collide) {
		double ux, uy;
		COLLIDE_ARRAY(f, FORCE_X(lb, field, i), FORCE_Y(lb, field, i), lb, &ux, &uy);
		if (store) {
			uo[i] = ux;
			vo[i] = uy;
		}
	}
	for (int q = 0; q < HCT_LBM_Q; q++)
		A[wr[q] + (size_t)(wwall[q] ? x : wrap(x + cx[q], nx))] = f[q];
}

ALWAYS_INLINE void odd_row(const struct hct_lbm *lb, double *A, long j, bool field,
			   bool do_collide, bool store, double *uo, double *vo)
{
	const double *rd[HCT_LBM_Q];
	size_t wr[HCT_LBM_Q];
	bool rwall[HCT_LBM_Q], wwall[HCT_LBM_Q];
	const long nx = lb->nx;
	odd_slots(lb, A, j, rd, wr, rwall, wwall);
	odd_node(lb, A, rd, wr, rwall, wwall, j, 0, field, do_collide, store, uo, vo);
	if (nx > 1)
		odd_node(lb, A, rd, wr, rwall, wwall, j, nx - 1, field, do_collide, store, uo, vo);
	/* Interior columns: the row pointers shifted by -c_q (reads) and +c_q
	 * (writes) unless the link crosses a wall.  Reads and writes of
	 * different nodes never meet (see the top of the file), so the
	 * iterations are independent although the pointers alias. */
	const double *s[HCT_LBM_Q];
	double *d[HCT_LBM_Q];
	for (int q = 0; q < HCT_LBM_Q; q++) {
		s[q] = rwall[q] ? rd[q] : rd[q] - cx[q];
		d[q] = wwall[q] ? A + wr[q] : A + wr[q] + cx[q];
	}
	const double *s0 = s[0], *s1 = s[1], *s2 = s[2], *s3 = s[3], *s4 = s[4];
	const double *s5 = s[5], *s6 = s[6], *s7 = s[7], *s8 = s[8];
	double *d0 = d[0], *d1 = d[1], *d2 = d[2], *d3 = d[3], *d4 = d[4];
	double *d5 = d[5], *d6 = d[6], *d7 = d[7], *d8 = d[8];
	const double *fxr = field ? lb->fx + (size_t)j * nx : NULL;
	const double *fyr = field ? lb->fy + (size_t)j * nx : NULL;
	double *uor = store ? uo + (size_t)j * nx : NULL;
	double *vor = store ? vo + (size_t)j * nx : NULL;
	const double gx = lb->p.gx, gy = lb->p.gy;
	const double wp = lb->wp, wm = lb->wm, ap = lb->ap, am = lb->am;
#pragma omp simd
	for (long x = 1; x < nx - 1; x++) {
		double h0 = s0[x], h1 = s1[x], h2 = s2[x], h3 = s3[x], h4 = s4[x];
		double h5 = s5[x], h6 = s6[x], h7 = s7[x], h8 = s8[x];
		if (do_collide) {
			double Fx = gx, Fy = gy, ux, uy;
			if (field) {
				Fx += fxr[x];
				Fy += fyr[x];
			}
			collide(&h0, &h1, &h2, &h3, &h4, &h5, &h6, &h7, &h8, Fx, Fy, wp, wm, ap, am,
				&ux, &uy);
			if (store) {
				uor[x] = ux;
				vor[x] = uy;
			}
		}
		d0[x] = h0;
		d1[x] = h1;
		d2[x] = h2;
		d3[x] = h3;
		d4[x] = h4;
		d5[x] = h5;
		d6[x] = h6;
		d7[x] = h7;
		d8[x] = h8;
	}
}

/* One row's update; uo, vo receive the velocity (the _u variants) or are
 * ignored. */
typedef void row_fn(const struct hct_lbm *lb, double *A, long j, double *uo, double *vo);

/* The wall term of row j's populations that come from behind a wall: the
 * slot A[q][x] (q pointing into the fluid) is both what node x reads
 * bounced at an odd step and where it writes the population it sends into
 * the wall.  Adding 6 w_q c_q.u_w before the step turns the read f*_qbar
 * into the moving-wall bounce-back; adding it again after turns the
 * written f*_qbar into the next step's reflected f_q. */
static void wall_term(const struct hct_lbm *lb, double *A, long j)
{
	const size_t N = lb->n, r = (size_t)j * lb->nx;
	for (int q = 1; q < HCT_LBM_Q; q++) {
		long jr = j - cy[q];
		if (!(jr < 0 || jr >= lb->ny) || lb->wallc[q] == 0.0)
			continue;
		double *a = A + (size_t)q * N + r, c = lb->wallc[q];
		for (long x = 0; x < lb->nx; x++)
			a[x] += c;
	}
}

HCT_LBM_CLONES static void even_uniform(const struct hct_lbm *lb, double *A, long j, double *uo,
					double *vo)
{
	even_row(lb, A, j, false, true, false, uo, vo);
}

HCT_LBM_CLONES static void even_field(const struct hct_lbm *lb, double *A, long j, double *uo,
				      double *vo)
{
	even_row(lb, A, j, true, true, false, uo, vo);
}

HCT_LBM_CLONES static void odd_uniform(const struct hct_lbm *lb, double *A, long j, double *uo,
				       double *vo)
{
	odd_row(lb, A, j, false, true, false, uo, vo);
}

HCT_LBM_CLONES static void odd_field(const struct hct_lbm *lb, double *A, long j, double *uo,
				     double *vo)
{
	odd_row(lb, A, j, true, true, false, uo, vo);
}

HCT_LBM_CLONES static void even_nocollide(const struct hct_lbm *lb, double *A, long j, double *uo,
					  double *vo)
{
	even_row(lb, A, j, false, false, false, uo, vo);
}

HCT_LBM_CLONES static void odd_nocollide(const struct hct_lbm *lb, double *A, long j, double *uo,
					 double *vo)
{
	odd_row(lb, A, j, false, false, false, uo, vo);
}

HCT_LBM_CLONES static void even_uniform_u(const struct hct_lbm *lb, double *A, long j, double *uo,
					  double *vo)
{
	even_row(lb, A, j, false, true, true, uo, vo);
}

HCT_LBM_CLONES static void even_field_u(const struct hct_lbm *lb, double *A, long j, double *uo,
					double *vo)
{
	even_row(lb, A, j, true, true, true, uo, vo);
}

HCT_LBM_CLONES static void odd_uniform_u(const struct hct_lbm *lb, double *A, long j, double *uo,
					 double *vo)
{
	odd_row(lb, A, j, false, true, true, uo, vo);
}

HCT_LBM_CLONES static void odd_field_u(const struct hct_lbm *lb, double *A, long j, double *uo,
				       double *vo)
{
	odd_row(lb, A, j, true, true, true, uo, vo);
}

/* Row j of a step at time t (its parity), with the moving walls' terms
 * around the odd steps' wall rows. */
static inline void one_row(struct hct_lbm *lb, long t, long j, row_fn *even, row_fn *odd,
			   bool moving, double *uo, double *vo)
{
	const bool is_odd = t & 1;
	if (moving && is_odd && (j == 0 || j == lb->ny - 1)) {
		wall_term(lb, lb->A, j);
		odd(lb, lb->A, j, uo, vo);
		wall_term(lb, lb->A, j);
	} else {
		(is_odd ? odd : even)(lb, lb->A, j, uo, vo);
	}
}

/* n steps from lb->t (which the caller advances), on the lattice's
 * threads: one thread without a parallel region. */
static void run_steps(struct hct_lbm *lb, long n, row_fn *even, row_fn *odd, bool walls,
		      double *uo, double *vo)
{
	const long ny = lb->ny, t0 = lb->t;
	const bool moving = walls && lb->moving;
	const int nt = nthreads(lb);
	if (nt <= 1) {
		for (long s = 0; s < n; s++)
			for (long j = 0; j < ny; j++)
				one_row(lb, t0 + s, j, even, odd, moving, uo, vo);
		return;
	}
#pragma omp parallel num_threads(nt)
	for (long s = 0; s < n; s++) {
#pragma omp for schedule(static)
		for (long j = 0; j < ny; j++)
			one_row(lb, t0 + s, j, even, odd, moving, uo, vo);
	}
}

/* Contract: advances the state by n >= 0 steps; time += n. */
void hct_lbm_step(struct hct_lbm *lb, long n)
{
	if (n <= 0)
		return;
	if (lb->fx)
		run_steps(lb, n, even_field, odd_field, true, NULL, NULL);
	else
		run_steps(lb, n, even_uniform, odd_uniform, true, NULL, NULL);
	lb->t += n;
}

/* Contract: one step as hct_lbm_step(lb, 1), which also leaves in ux, uy
 * (nx*ny each, row-major) the velocity of the state before it, the one
 * the collision relaxes to: what hct_lbm_velocity_row gave before the
 * step, within one rounding (the collision multiplies by 1/rho where the
 * moments divide).  The immersed boundary reads it after the step, so the
 * separate pass over the populations is saved. */
void hct_lbm_step_velocity(struct hct_lbm *lb, double *ux, double *uy)
{
	if (lb->fx)
		run_steps(lb, 1, even_field_u, odd_field_u, true, ux, uy);
	else
		run_steps(lb, 1, even_uniform_u, odd_uniform_u, true, ux, uy);
	lb->t += 1;
}

/* Contract: see lattice.h.  Every thread reads the time on entry; the
 * closing barrier orders those reads before the master's update, and the
 * caller's next barrier orders the update before the next reads. */
void hct_lbm_step_velocity_in_region(struct hct_lbm *lb, double *ux, double *uy)
{
	const long t = lb->t, ny = lb->ny;
	const long r = omp_get_thread_num(), m = omp_get_num_threads();
	const long j0 = ny * r / m, j1 = ny * (r + 1) / m;
	row_fn *even = lb->fx ? even_field_u : even_uniform_u;
	row_fn *odd = lb->fx ? odd_field_u : odd_uniform_u;
	for (long j = j0; j < j1; j++)
		one_row(lb, t, j, even, odd, lb->moving, ux, uy);
#pragma omp barrier
	if (r == 0)
		lb->t = t + 1;
}

/* The in-place copy reference: the kernel's access pattern without the
 * collision, a permutation of the populations (the state stays valid;
 * walls are at rest for it). */
void hct_lbm_copy_inplace_step(struct hct_lbm *lb, long n)
{
	if (n <= 0)
		return;
	run_steps(lb, n, even_nocollide, odd_nocollide, false, NULL, NULL);
	lb->t += n;
}

/* The two-array copy reference: nine streams read from one array and
 * written to another, all nine populations of a node together, as the
 * kernel moves them (a copy population by population runs faster and
 * would overstate the limit). */
HCT_LBM_CLONES static void copy_row(const struct hct_lbm *lb, const double *src, double *dst,
				    long j)
{
	const size_t N = lb->n, r = (size_t)j * lb->nx;
	const double *restrict s0 = src + r, *restrict s1 = src + N + r;
	const double *restrict s2 = src + 2 * N + r, *restrict s3 = src + 3 * N + r;
	const double *restrict s4 = src + 4 * N + r, *restrict s5 = src + 5 * N + r;
	const double *restrict s6 = src + 6 * N + r, *restrict s7 = src + 7 * N + r;
	const double *restrict s8 = src + 8 * N + r;
	double *restrict d0 = dst + r, *restrict d1 = dst + N + r, *restrict d2 = dst + 2 * N + r;
	double *restrict d3 = dst + 3 * N + r, *restrict d4 = dst + 4 * N + r;
	double *restrict d5 = dst + 5 * N + r, *restrict d6 = dst + 6 * N + r;
	double *restrict d7 = dst + 7 * N + r, *restrict d8 = dst + 8 * N + r;
#pragma omp simd
	for (long x = 0; x < lb->nx; x++) {
		d0[x] = s0[x];
		d1[x] = s1[x];
		d2[x] = s2[x];
		d3[x] = s3[x];
		d4[x] = s4[x];
		d5[x] = s5[x];
		d6[x] = s6[x];
		d7[x] = s7[x];
		d8[x] = s8[x];
	}
}

int hct_lbm_copy_step(struct hct_lbm *lb, long n)
{
	if (n <= 0)
		return HCT_OK;
	if (!lb->B) {
		if (!(lb->B = alloc_doubles(HCT_LBM_Q * lb->n)))
			return hct_error(HCT_ENOMEM, "no memory for the copy benchmark");
		memset(lb->B, 0, HCT_LBM_Q * lb->n * sizeof(double));
	}
	const long ny = lb->ny;
	double *a = lb->A, *b = lb->B;
#pragma omp parallel num_threads(nthreads(lb))
	for (long s = 0; s < n; s++) {
		const double *src = s & 1 ? b : a;
		double *dst = s & 1 ? a : b;
#pragma omp for schedule(static)
		for (long j = 0; j < ny; j++)
			copy_row(lb, src, dst, j);
	}
	return HCT_OK;
}

long hct_lbm_time(const struct hct_lbm *lb)
{
	return lb->t;
}

void hct_lbm_set_time(struct hct_lbm *lb, long t)
{
	lb->t = t;
}

double *hct_lbm_state(struct hct_lbm *lb)
{
	return lb->A;
}

size_t hct_lbm_state_size(const struct hct_lbm *lb)
{
	return HCT_LBM_Q * lb->n;
}

/* Contract: rho > 0 and finite, |u| finite; HCT_EINVAL otherwise.  The
 * pre-collision populations at t = 0 are the equilibrium at u - F/(2 rho),
 * so that the Guo velocity (sum f c + F/2)/rho is exactly u (F the force in
 * effect now).  Each thread first-touches the rows it will update. */
int hct_lbm_init(struct hct_lbm *lb, double rho, double ux, double uy)
{
	if (!(rho > 0.0) || !isfinite(rho) || !isfinite(ux) || !isfinite(uy))
		return hct_error(HCT_EINVAL, "initial state rho = %g, u = (%g, %g) is not admissible",
				 rho, ux, uy);
	const long nx = lb->nx, ny = lb->ny;
	const size_t N = lb->n;
	const bool field = lb->fx != NULL;
	double *A = lb->A;
	lb->t = 0;
#pragma omp parallel for schedule(static) num_threads(nthreads(lb))
	for (long j = 0; j < ny; j++) {
		for (long x = 0; x < nx; x++) {
			size_t i = (size_t)j * nx + x;
			double vx = ux - 0.5 * FORCE_X(lb, field, i) / rho;
			double vy = uy - 0.5 * FORCE_Y(lb, field, i) / rho;
			double usq = 1.5 * (vx * vx + vy * vy);
			for (int q = 0; q < HCT_LBM_Q; q++) {
				double w = q == 0 ? W0 : q < 5 ? W1 : W2;
				double cu = cx[q] * vx + cy[q] * vy;
				A[(size_t)q * N + i] =
					w * (rho - 1.0) + w * rho * (3.0 * cu + 4.5 * cu * cu - usq);
			}
		}
	}
	return HCT_OK;
}

int hct_lbm_force_field(struct hct_lbm *lb, double **fx, double **fy)
{
	if (!lb->fx) {
		lb->fx = alloc_doubles(lb->n);
		lb->fy = alloc_doubles(lb->n);
		if (!lb->fx || !lb->fy) {
			free(lb->fx);
			free(lb->fy);
			lb->fx = lb->fy = NULL;
			return hct_error(HCT_ENOMEM, "no memory for the force field");
		}
		memset(lb->fx, 0, lb->n * sizeof(double));
		memset(lb->fy, 0, lb->n * sizeof(double));
	}
	*fx = lb->fx;
	*fy = lb->fy;
	return HCT_OK;
}

bool hct_lbm_has_force_field(const struct hct_lbm *lb)
{
	return lb->fx != NULL;
}

/* The pre-collision populations of node (x, j) at the current time: in
 * place at even t; at odd t gathered where the last (even) step left them,
 * f_q = A[qbar][x - c_q], or A[q][x] behind a wall. */
ALWAYS_INLINE void gather(const struct hct_lbm *lb, long x, long j, double *v)
{
	const size_t N = lb->n;
	const long nx = lb->nx;
	const double *A = lb->A;
	if (!(lb->t & 1)) {
		for (int q = 0; q < HCT_LBM_Q; q++)
			v[q] = A[(size_t)q * N + (size_t)j * nx + x];
		return;
	}
	for (int q = 0; q < HCT_LBM_Q; q++) {
		long jr = j - cy[q];
		if (jr < 0 || jr >= lb->ny) {
			v[q] = A[(size_t)q * N + (size_t)j * nx + x];
			if (lb->moving)
				v[q] += lb->wallc[q];
		} else
			v[q] = A[(size_t)opp[q] * N + (size_t)jr * nx + wrap(x - cx[q], nx)];
	}
}

/* Moments of node (x, j); also whether its populations are finite. */
ALWAYS_INLINE bool node_moments(const struct hct_lbm *lb, long x, long j, double *rho,
				double *drho, double *ux, double *uy)
{
	const size_t i = (size_t)j * lb->nx + x;
	const bool field = lb->fx != NULL;
	double v[HCT_LBM_Q];
	bool fin = true;
	gather(lb, x, j, v);
	for (int q = 0; q < HCT_LBM_Q; q++)
		fin = fin && isfinite(v[q]);
	double dr = v[0] + v[1] + v[2] + v[3] + v[4] + v[5] + v[6] + v[7] + v[8];
	double r = 1.0 + dr;
	double mx = v[1] - v[3] + v[5] - v[6] - v[7] + v[8];
	double my = v[2] - v[4] + v[5] + v[6] - v[7] - v[8];
	*rho = r;
	*drho = dr;
	*ux = (mx + 0.5 * FORCE_X(lb, field, i)) / r;
	*uy = (my + 0.5 * FORCE_Y(lb, field, i)) / r;
	return fin;
}

void hct_lbm_moments_row(const struct hct_lbm *lb, long j, double *rho, double *ux, double *uy)
{
	for (long x = 0; x < lb->nx; x++) {
		double r, dr, u, v;
		node_moments(lb, x, j, &r, &dr, &u, &v);
		if (rho)
			rho[x] = r;
		if (ux)
			ux[x] = u;
		if (uy)
			uy[x] = v;
	}
}

/* The same numbers as hct_lbm_moments_row's velocity, in the same order
 * of operations, but with the populations read through row pointers (at
 * odd t shifted by -c_q, as in the odd step) so that the interior columns
 * are one vectorisable loop; the two end columns wrap and go through
 * node_moments. */
HCT_LBM_CLONES static void velocity_row(const struct hct_lbm *lb, long j, double *restrict ux,
					double *restrict uy)
{
	const size_t N = lb->n, r = (size_t)j * lb->nx;
	const long nx = lb->nx;
	const double *A = lb->A;
	const double *s[HCT_LBM_Q];
	const bool odd = lb->t & 1;
	double rho, drho;
	if (odd && lb->moving && (j == 0 || j == lb->ny - 1)) {
		/* The wall terms: two rows, node by node. */
		for (long x = 0; x < nx; x++)
			node_moments(lb, x, j, &rho, &drho, &ux[x], &uy[x]);
		return;
	}
	for (int q = 0; q < HCT_LBM_Q; q++) {
		long jr = j - cy[q];
		if (!odd || jr < 0 || jr >= lb->ny)
			s[q] = A + (size_t)q * N + r;
		else
			s[q] = A + (size_t)opp[q] * N + (size_t)jr * nx - cx[q];
	}
	const bool field = lb->fx != NULL;
	const double *fxr = field ? lb->fx + r : NULL, *fyr = field ? lb->fy + r : NULL;
	const double gx = lb->p.gx, gy = lb->p.gy;
	const double *s0 = s[0], *s1 = s[1], *s2 = s[2], *s3 = s[3], *s4 = s[4];
	const double *s5 = s[5], *s6 = s[6], *s7 = s[7], *s8 = s[8];
	const long x0 = odd ? 1 : 0, x1 = odd ? nx - 1 : nx;
	/* Two loops, with and without the field: a load under a condition
	 * keeps the AVX2 and baseline versions from vectorising. */
#define HCT_LBM_VELOCITY_LOOP(FX, FY)                                                 \
	_Pragma("omp simd") for (long x = x0; x < x1; x++)                            \
	{                                                                             \
		const double v0 = s0[x], v1 = s1[x], v2 = s2[x], v3 = s3[x], v4 = s4[x]; \
		const double v5 = s5[x], v6 = s6[x], v7 = s7[x], v8 = s8[x];          \
		const double dr = v0 + v1 + v2 + v3 + v4 + v5 + v6 + v7 + v8;         \
		const double rr = 1.0 + dr;                                           \
		const double mx = v1 - v3 + v5 - v6 - v7 + v8;                        \
		const double my = v2 - v4 + v5 + v6 - v7 - v8;                        \
		const double Fx = (FX), Fy = (FY);                                    \
		ux[x] = (mx + 0.5 * Fx) / rr;                                         \
		uy[x] = (my + 0.5 * Fy) / rr;                                         \
	}
	if (field)
		HCT_LBM_VELOCITY_LOOP(gx + fxr[x], gy + fyr[x])
	else
		HCT_LBM_VELOCITY_LOOP(gx, gy)
#undef HCT_LBM_VELOCITY_LOOP
	if (odd) {
		node_moments(lb, 0, j, &rho, &drho, &ux[0], &uy[0]);
		if (nx > 1)
			node_moments(lb, nx - 1, j, &rho, &drho, &ux[nx - 1], &uy[nx - 1]);
	}
}

void hct_lbm_velocity_row(const struct hct_lbm *lb, long j, double *ux, double *uy)
{
	velocity_row(lb, j, ux, uy);
}

void hct_lbm_observe(const struct hct_lbm *lb, struct hct_lbm_obs *o)
{
	const long nx = lb->nx, ny = lb->ny;
	double *rs = lb->rowsum;
#pragma omp parallel for schedule(static) num_threads(nthreads(lb))
	for (long j = 0; j < ny; j++) {
		double m = 0, px = 0, py = 0, sx = 0, um2 = 0;
		bool fin = true;
		for (long x = 0; x < nx; x++) {
			double r, dr, u, v;
			fin = node_moments(lb, x, j, &r, &dr, &u, &v) && fin;
			m += dr;
			px += r * u;
			py += r * v;
			sx += u;
			if (u * u + v * v > um2)
				um2 = u * u + v * v;
		}
		rs[6 * j + 0] = m;
		rs[6 * j + 1] = px;
		rs[6 * j + 2] = py;
		rs[6 * j + 3] = sx;
		rs[6 * j + 4] = um2;
		rs[6 * j + 5] = fin ? 1.0 : 0.0;
	}
	o->step = lb->t;
	o->dmass = o->momx = o->momy = o->flux = o->umax = 0.0;
	o->finite = true;
	for (long j = 0; j < ny; j++) {
		o->dmass += rs[6 * j + 0];
		o->momx += rs[6 * j + 1];
		o->momy += rs[6 * j + 2];
		o->flux += rs[6 * j + 3];
		/* A NaN never compares greater: the finite flag catches it. */
		if (rs[6 * j + 4] > o->umax)
			o->umax = rs[6 * j + 4];
		o->finite = o->finite && rs[6 * j + 5] != 0.0;
	}
	o->mass = (double)lb->n + o->dmass;
	o->flux /= (double)nx;
	o->umax = sqrt(o->umax);
	if (!isfinite(o->dmass) || !isfinite(o->flux))
		o->finite = false;
}

void hct_lbm_profile(const struct hct_lbm *lb, double *ux)
{
	for (long j = 0; j < lb->ny; j++) {
		double s = 0;
		for (long x = 0; x < lb->nx; x++) {
			double r, dr, u, v;
			node_moments(lb, x, j, &r, &dr, &u, &v);
			s += u;
		}
		ux[j] = s / (double)lb->nx;
	}
}
