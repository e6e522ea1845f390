/* network_solve.c — the network flow solver of network_solve.h: the
 * residuals and the exact Jacobian, KINSOL's Newton (KLU, or GMRES with
 * the block preconditioner), the fixed point's driver, the
 * pseudo-transient and phase-separation continuations, and the automatic
 * method that chains them (the method: hct-network(1), "Solver").  The
 * node rules are in netrules.c, the fixed point's sweep in netsweep.c,
 * its local relaxation in netrelax.c.
 *
 * Units inside: pressures and flows in the network's units, lengths in
 * µm, plasma viscosity in Pa s.  The plasma conductance of a segment,
 *     c = pi D^4 / (128 mu_pl L)  [m^3/(s Pa)] x pressure_unit / flow_unit,
 * times Q_T/Q_0 = 1/eta_app of the law gives its conductance G(H).
 *
 * Unknown vector u = (p_0 .. p_{N-1}, H_0 .. H_{S-1}).  Residuals:
 *     F_i   = sum_in Q - sum_out Q + q_i   (or p_i - P_i at pressure nodes)
 *     F_N+s = H_s - rule_u(s)
 * KINSOL sees them scaled (set_scales): node rows by 1/throughput of the
 * node in the initial guess, so that the tolerance is a relative
 * conservation error, pressures by 1/(pressure range).
 *
 * Jacobian: each node rule's gradient over its node's local variables
 * (netrules.c) chained to the global unknowns through
 *     d|Q_t| = sgn(Q_t) [G_t (dp_a - dp_b) + G_t'(H_t) (p_a - p_b) dH_t].
 * The sparsity pattern is the union over both flow directions of every
 * segment, fixed for the whole solve, so that KLU's symbolic analysis is
 * done once and flow reversal never changes the pattern.
 */
#include "net/netsolver_impl.h"
#include "core/solve.h"
#include "core/status.h"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>
/* sunlinsol_klu.h includes <klu.h>, which Debian keeps in suitesparse/. */
#include <suitesparse/klu.h>
#include <suitesparse/amd.h>
#include <suitesparse/cholmod.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Above this many unknowns the automatic method starts with the fixed
 * point, with Anderson depth 2 instead of 5. */
#define FP_FIRST_UNKNOWNS 100000

/* The fixed point hands over to a Newton of at most FP_NEWTON_MAXITER
 * iterations when no hematocrit changes by more than FP_HANDOVER in a
 * step (fixed_point): the fixed point's tail is linear and slow, Newton's
 * quadratic.  A Newton from there that converges needs a few steps; one
 * that needs more has usually failed, and a larger cap is spent in full.
 * The handover was tuned together with the relaxation's window
 * (netrelax.c), in fixed-point iterations on 1e5-segment honeycombs. */
#define FP_HANDOVER 1e-5
#define FP_NEWTON_MAXITER 5
/* The forcing term of that Newton's GMRES: a constant relative tolerance,
 * since it starts in the quadratic basin, where Eisenstat and Walker's
 * first choice (KINSOL's default) starts loose and takes twice the steps;
 * tighter tolerances save no steps and cost more GMRES iterations. */
#define FP_NEWTON_ETA 1e-2

/* Above this many unknowns KLU orders by nested dissection, below by AMD:
 * on small networks METIS costs more than it saves (the crossover is
 * near 5e3 unknowns). */
#define KLU_ND_UNKNOWNS 8000

/* Newton iterations of the automatic method's first attempt. */
#define NEWTON_FIRST_MAXITER 20

/* Above this many unknowns the automatic linear solver is GMRES with the
 * block preconditioner instead of KLU on the whole Jacobian. */
#define GMRES_UNKNOWNS FP_FIRST_UNKNOWNS

struct hct_netsolve_opts hct_netsolve_default(void)
{
	return (struct hct_netsolve_opts){
		.law = {NULL, NULL},
		.plasma_visc = 1.2,
		.mcv = 92,
		.phasesep = HCT_PHASESEP_PRIES2005,
		.tol = 1e-10,
		.maxiter = 100,
		.fp_maxiter = 2000,
		.maa = -1,
		.method = HCT_NETSOLVE_AUTO,
		.linsol = HCT_NETSOLVE_LSAUTO,
		.hd_cap = 0.999,
		.relax_radius = 4,
	};
}

int hct_netsolve_check(const struct hct_netsolve_opts *o)
{
	if (!o->law.type)
		return hct_error(HCT_EINVAL, "network solve: no viscosity law");
	if (!(o->plasma_visc > 0) || !isfinite(o->plasma_visc))
		return hct_error(HCT_EINVAL, "plasma viscosity %g cP must be positive",
				 o->plasma_visc);
	if (!(o->mcv > 0) || !isfinite(o->mcv))
		return hct_error(HCT_EINVAL, "mean cell volume %g fL must be positive", o->mcv);
	if (!(o->tol >= 1e-15 && o->tol <= 0.1))
		return hct_error(HCT_EINVAL, "solver tolerance %g is not in [1e-15, 0.1]", o->tol);
	if (o->maxiter < 1 || o->fp_maxiter < 1)
		return hct_error(HCT_EINVAL, "iteration limits must be positive");
	if (o->maa < -1)
		return hct_error(HCT_EINVAL, "Anderson depth %ld is neither -1 (automatic) nor "
				 ">= 0", o->maa);
	if (!(o->hd_cap > 0 && o->hd_cap < 1))
		return hct_error(HCT_EINVAL, "hematocrit cap %g is not in (0, 1)", o->hd_cap);
	if (o->relax_radius < 0 || o->relax_radius > HCT_NETRELAX_MAXRADIUS)
		return hct_error(HCT_EINVAL, "relaxation radius %ld is not in [0, %d]",
				 o->relax_radius, HCT_NETRELAX_MAXRADIUS);
	if (o->threads < 0 || o->threads > HCT_NETSOLVE_MAXTHREADS)
		return hct_error(HCT_EINVAL, "thread count %d is not in [0, %d]", o->threads,
				 HCT_NETSOLVE_MAXTHREADS);
	return HCT_OK;
}

static int residual(struct hct_netsolver *s, const double *u, double *F)
{
	const double *p = u, *H = u + s->N;
	int st;
	if ((st = hct_netsolver_eval_flows(s, p, H)))
		return st;
	for (size_t i = 0; i < s->N; i++)
		F[i] = hct_netsolver_res_node(s, i, p);
	for (size_t i = 0; i < s->N; i++)
		if ((st = hct_netsolver_res_rules(s, 0, i, H, F)))
			return st;
	return HCT_OK;
}


static int jacobian(struct hct_netsolver *s, const double *u, double *val, double *dhr)
{
	const double *p = u, *H = u + s->N;
	int st;
	if ((st = hct_netsolver_eval_flows(s, p, H)))
		return st;
	memset(val, 0, s->nnz * sizeof *val);
	if (dhr)
		memset(dhr, 0, s->n * sizeof *dhr);
	for (size_t i = 0; i < s->N; i++)
		hct_netsolver_jac_node(s, i, p, val);
	for (size_t i = 0; i < s->N; i++)
		if ((st = hct_netsolver_jac_rules(s, 0, i, p, H, val, dhr)))
			return st;
	return HCT_OK;
}

/* ---- sparsity patterns ----------------------------------------------------- */

struct colbuf {
	sunindextype *v;
	size_t n, cap;
};

static int cb_push(struct colbuf *b, sunindextype c)
{
	if (b->n == b->cap) {
		size_t nc = b->cap ? 2 * b->cap : 1024;
		sunindextype *q = realloc(b->v, nc * sizeof *q);
		if (!q)
			return hct_error(HCT_ENOMEM, "out of memory for the Jacobian pattern");
		b->v = q;
		b->cap = nc;
	}
	b->v[b->n++] = c;
	return HCT_OK;
}

static int cmp_idx(const void *a, const void *b)
{
	sunindextype x = *(const sunindextype *)a, y = *(const sunindextype *)b;
	return (x > y) - (x < y);
}

/* Add column c to the row under construction, once (mark holds the row
 * stamp of each column). */
static int add_col(struct colbuf *b, size_t *mark, size_t stamp, size_t c)
{
	if (mark[c] == stamp)
		return HCT_OK;
	mark[c] = stamp;
	return cb_push(b, (sunindextype)c);
}

static int build_pattern(struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	struct colbuf b = {0};
	size_t *mark = malloc(s->n * sizeof *mark);
	int st = HCT_OK;
	s->rowptr = malloc((s->n + 1) * sizeof *s->rowptr);
	if (!mark || !s->rowptr) {
		free(mark);
		return hct_error(HCT_ENOMEM, "out of memory for the Jacobian pattern");
	}
	for (size_t i = 0; i < s->n; i++)
		mark[i] = SIZE_MAX;
	for (size_t r = 0; r < s->n && !st; r++) {
		size_t start = b.n;
		s->rowptr[r] = (sunindextype)start;
		if (r < s->N) {
			st = add_col(&b, mark, r, r);
			if (net->node[r].bc != HCT_BC_PRESSURE)
				for (size_t k = net->adj_ptr[r]; k < net->adj_ptr[r + 1] && !st; k++) {
					size_t t = net->adj[k];
					if ((st = add_col(&b, mark, r, net->seg[t].from)) ||
					    (st = add_col(&b, mark, r, net->seg[t].to)))
						break;
					st = add_col(&b, mark, r, s->N + t);
				}
		} else {
			size_t t = r - s->N, ends[2] = {net->seg[t].from, net->seg[t].to};
			st = add_col(&b, mark, r, r);
			for (int e = 0; e < 2 && !st; e++)
				for (size_t k = net->adj_ptr[ends[e]]; k < net->adj_ptr[ends[e] + 1];
				     k++) {
					size_t tt = net->adj[k];
					if ((st = add_col(&b, mark, r, s->N + tt)) ||
					    (st = add_col(&b, mark, r, net->seg[tt].from)) ||
					    (st = add_col(&b, mark, r, net->seg[tt].to)))
						break;
				}
		}
		if (!st)
			qsort(b.v + start, b.n - start, sizeof *b.v, cmp_idx);
	}
	free(mark);
	if (st) {
		free(b.v);
		return st;
	}
	s->rowptr[s->n] = (sunindextype)b.n;
	s->colidx = b.v;
	s->nnz = b.n;
	return HCT_OK;
}

/* The fixed point's pressure solves: conjugate gradients preconditioned
 * with the last factorisation of the Laplacian, to this relative
 * residual in at most this many iterations, else a factorisation (and
 * the next solve factors at once).  Near convergence the conductances
 * move on a few segments only, a perturbation of low rank that a few
 * iterations resolve, so most factorisations are saved. */
#define CG_RTOL 1e-13
#define CG_MAXIT 6


/* Pressures of the linear flow problem at hematocrits H into p (CHOLMOD
 * on the pressure Laplacian); the conductances and their derivatives
 * are left in s->G, s->dG.  With lagged, by conjugate gradients on the
 * last factorisation when they converge fast (hct_laplace_solve_cg). */
static int solve_pressure_lag(struct hct_netsolver *s, const double *H, double *p, bool lagged)
{
	const struct hct_network *net = s->net;
	int st;
	if ((st = hct_netsolver_eval_conductances(s, H)))
		return st;
	for (size_t i = 0; i < s->N; i++) {
		const struct hct_net_node *nd = &net->node[i];
		s->nb[i] = nd->bc == HCT_BC_FLOW ? nd->value : 0;
		s->npbc[i] = nd->value;
	}
	if (lagged && hct_laplace_factored(s->lap) && !s->cg_refactor) {
		int it;
		st = hct_laplace_solve_cg(s->lap, s->G, s->nb, s->npbc, p, CG_RTOL, CG_MAXIT, &it);
		s->cg_iters += it;
		if (st != HCT_ENOCONV && st != HCT_OK)
			return hct_error_prefix(st, "the linear flow problem: ");
		s->cg_refactor = st == HCT_ENOCONV;
	} else {
		s->cg_refactor = false;
		st = HCT_ENOCONV;
	}
	if (st == HCT_ENOCONV) {
		if ((st = hct_laplace_factor(s->lap, s->G)) ||
		    (st = hct_laplace_solve(s->lap, s->nb, s->npbc, p)))
			return hct_error_prefix(st, "the linear flow problem: ");
		s->factorisations++;
	}
	for (size_t i = 0; i < s->N; i++)
		if (!isfinite(p[i]))
			return hct_error(HCT_EUNSTABLE, "the linear flow problem is singular: "
					 "pressure at node %ld is not finite", net->node[i].id);
	return HCT_OK;
}

int hct_netsolver_solve_pressure(struct hct_netsolver *s, const double *H, double *p)
{
	return solve_pressure_lag(s, H, p, false);
}

/* ---- block preconditioner and GMRES ---------------------------------------
 *
 * J = [A B; C D] in (pressures, hematocrits).  A = -L(G) is the pressure
 * Laplacian (identity rows at pressure nodes); the hematocrit rows of the
 * outflows of a node depend on the hematocrits of that node's segments
 * only, so D is block lower triangular when the nodes are taken in order
 * of decreasing pressure (blood runs downhill), with one small block per
 * node (its outflows).  The preconditioner is the inverse of
 *     P = [A 0; C D_L + shift I]
 * (D_L: the blocks and what lies below them in that order): one CHOLMOD
 * solve for the pressures, then a forward sweep over the nodes, each a
 * dense solve of at most (degree - 1) unknowns.  P misses only B, the
 * change of conductance with hematocrit: the feedback that makes the
 * fixed point slow is what GMRES has left to resolve.
 */


/* After jacobian() at the current iterate: factor A, order the groups. */
static int prec_setup(struct hct_netsolver *s, const double *u, double shift)
{
	const struct hct_network *net = s->net;
	int st;
	s->shift = shift;
	if ((st = hct_laplace_factor(s->lap, s->G)))
		return st;
	hct_netsolver_order(s, u);
	size_t m = 0;
	for (size_t r = 0; r < s->N; r++) {
		size_t i = s->order[r].i;
		s->gptr[r] = m;
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			size_t t = net->adj[k];
			if (hct_netsolver_leaves(s, i, t))  /* node i's rule writes row t */
				s->gseg[m++] = t;
		}
	}
	s->gptr[s->N] = m;
	return m == s->S ? HCT_OK : hct_error(HCT_EUNSTABLE, "preconditioner: %zu of %zu "
					      "hematocrit rows placed", m, s->S);
}

/* z = P^-1 r (may alias). */
static int prec_solve(struct hct_netsolver *s, const double *r, double *z)
{
	const double *val = SUNSparseMatrix_Data(s->J);
	const size_t N = s->N;
	double *x = s->ptmp;
	int st;
	for (size_t i = 0; i < N; i++)
		s->nb[i] = -r[i];  /* A = -L: -L x = r */
	if ((st = hct_laplace_solve(s->lap, s->nb, r, x)))
		return st;
	for (size_t k = 0; k < s->S; k++)
		x[N + k] = 0;
	for (size_t g = 0; g < N; g++) {
		size_t b0 = s->gptr[g], m = s->gptr[g + 1] - b0;
		if (!m)
			continue;
		for (size_t j = 0; j < m; j++)
			s->gmark[s->gseg[b0 + j]] = j + 1;
		for (size_t j = 0; j < m; j++) {
			size_t row = N + s->gseg[b0 + j];
			double *Mj = s->gmat + j * m, rhs = r[row];
			for (size_t q = 0; q < m; q++)
				Mj[q] = 0;
			Mj[j] = s->shift;
			for (sunindextype e = s->rowptr[row]; e < s->rowptr[row + 1]; e++) {
				size_t c = (size_t)s->colidx[e];
				size_t in = c >= N ? s->gmark[c - N] : 0;
				if (in)
					Mj[in - 1] += val[e];
				else
					rhs -= val[e] * x[c];
			}
			s->grhs[j] = rhs;
		}
		for (size_t j = 0; j < m; j++)
			s->gmark[s->gseg[b0 + j]] = 0;
		if (hct_netsolver_dense_solve(s->gmat, s->grhs, m))
			return hct_error(HCT_EUNSTABLE, "preconditioner: singular hematocrit "
					 "block at node %ld", s->net->node[s->order[g].i].id);
		for (size_t c = 0; c < m; c++)
			x[N + s->gseg[b0 + c]] = s->grhs[c];
	}
	memcpy(z, x, s->n * sizeof *z);
	return HCT_OK;
}

/* z = (J + shift on the hematocrit rows) v */
static void jtimes(const struct hct_netsolver *s, const double *v, double *z)
{
	const double *val = SUNSparseMatrix_Data(s->J);
	for (size_t r = 0; r < s->n; r++) {
		double acc = r >= s->N ? s->shift * v[r] : 0;
		for (sunindextype e = s->rowptr[r]; e < s->rowptr[r + 1]; e++)
			acc += val[e] * v[s->colidx[e]];
		z[r] = acc;
	}
}

static int gm_atimes(void *data, N_Vector v, N_Vector z)
{
	jtimes(data, N_VGetArrayPointer(v), N_VGetArrayPointer(z));
	return 0;
}

static int gm_psolve(void *data, N_Vector r, N_Vector z, realtype tol, int lr)
{
	struct hct_netsolver *s = data;
	int st = prec_solve(s, N_VGetArrayPointer(r), N_VGetArrayPointer(z));
	if (st && !s->status)
		s->status = st;
	return st ? -1 : 0;
}

/* GMRES: relative tolerance of the sensitivity solve (the derivative of
 * the delivery that the optimiser uses). */
#define SENS_RTOL 1e-10

/* GMRES iterations of one solve, and restarts. */
#define GM_MAXL 60
#define GM_RESTARTS 4

/* x = (J + shift)^-1 b to a relative tolerance rtol of the scaled
 * residual, with J, the preconditioner (prec_setup) and the scales
 * current.  A solve that only reduces the residual is accepted (an
 * inexact step); none at all is an error. */
static int gm_solve(struct hct_netsolver *s, const double *b, double *x, double rtol,
		    bool strict)
{
	const double *fs = N_VGetArrayPointer(s->fscale);
	double *bv = N_VGetArrayPointer(s->gb), *xv = N_VGetArrayPointer(s->gx), bn = 0;
	for (size_t r = 0; r < s->n; r++) {
		bv[r] = b[r];
		xv[r] = 0;
		bn += b[r] * fs[r] * b[r] * fs[r];
	}
	s->status = HCT_OK;
	int f = SUNLinSolSolve(s->LSP, NULL, s->gx, s->gb, rtol * sqrt(bn));
	s->lin_iters += SUNLinSolNumIters(s->LSP);
	if (s->status)
		return s->status;
	if (f != SUNLS_SUCCESS && (strict || f != SUNLS_RES_REDUCED))
		return hct_error(HCT_ENOCONV, "GMRES did not reach relative residual %g in %d "
				 "iterations (SUNDIALS flag %d)", rtol, GM_MAXL * (GM_RESTARTS + 1), f);
	memcpy(x, xv, s->n * sizeof *x);
	return HCT_OK;
}

/* The Jacobian at u (values into s->J) and its linear solver, with shift
 * on the hematocrit diagonal: KLU factors it, GMRES sets up P. */
static int lin_setup(struct hct_netsolver *s, const double *u, double shift, double *dhr)
{
	int st;
	double *val = SUNSparseMatrix_Data(s->J);
	memcpy(SUNSparseMatrix_IndexPointers(s->J), s->rowptr, (s->n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(s->J), s->colidx, s->nnz * sizeof *s->colidx);
	if ((st = jacobian(s, u, val, dhr)))
		return st;
	if (s->use_gmres)
		return prec_setup(s, u, shift);
	s->shift = 0;
	if (shift != 0)
		for (size_t r = s->N; r < s->n; r++)
			*hct_netsolver_jpos(s, val, r, r) += shift;
	if (SUNLinSolSetup(s->LSK, s->J))
		return hct_error(HCT_EUNSTABLE, "the Jacobian is singular (KLU)");
	return HCT_OK;
}

/* x = (J + shift)^-1 b after lin_setup; GMRES to relative tolerance rtol
 * (strict: or fail). */
static int lin_solve(struct hct_netsolver *s, const double *b, double *x, double rtol,
		     bool strict)
{
	if (s->use_gmres)
		return gm_solve(s, b, x, rtol, strict);
	N_Vector xv = N_VMake_Serial((sunindextype)s->n, x, s->ctx);
	N_Vector bv = N_VMake_Serial((sunindextype)s->n, (double *)b, s->ctx);
	int f = !xv || !bv ? -1 : SUNLinSolSolve(s->LSK, s->J, xv, bv, 0);
	if (xv)
		N_VDestroy(xv);
	if (bv)
		N_VDestroy(bv);
	return f ? hct_error(HCT_EUNSTABLE, "the Jacobian is singular (KLU)") : HCT_OK;
}

/* KLU's ordering (its user function): nested dissection of the pattern
 * of A + A^T by METIS through CHOLMOD, AMD where CHOLMOD has no METIS.
 * On large meshes it halves the factorisation's time and cuts its memory
 * by a third against AMD.  Returns 0 on failure (KLU's convention),
 * else 1. */
static SuiteSparse_long klu_nd_order(SuiteSparse_long n, SuiteSparse_long *Ap,
				     SuiteSparse_long *Ai, SuiteSparse_long *Perm,
				     klu_l_common *kc)
{
	(void)kc;
	cholmod_common c;
	cholmod_l_start(&c);
	c.print = 0;
	c.error_handler = NULL;
	cholmod_sparse A = {
		.nrow = (size_t)n, .ncol = (size_t)n, .nzmax = (size_t)Ap[n], .p = Ap, .i = Ai,
		.stype = 0, .itype = CHOLMOD_LONG, .xtype = CHOLMOD_PATTERN,
		.dtype = CHOLMOD_DOUBLE, .sorted = 0, .packed = 1,
	};
	double one[2] = {1, 0};
	cholmod_sparse *At = cholmod_l_transpose(&A, 0, &c), *S = NULL;
	if (At)
		S = cholmod_l_add(&A, At, one, one, 0, 1, &c);
	int ok = 0;
	if (S) {
		S->stype = 1;
		ok = cholmod_l_metis(S, NULL, 0, 1, Perm, &c);
	}
	cholmod_l_free_sparse(&At, &c);
	cholmod_l_free_sparse(&S, &c);
	cholmod_l_finish(&c);
	if (!ok)
		ok = amd_l_order(n, Ap, Ai, Perm, NULL, NULL) >= AMD_OK;
	return ok ? 1 : 0;
}

/* ---- KINSOL callbacks --------------------------------------------------- */

int hct_netsolver_cb_status(struct hct_netsolver *s, int st)
{
	if (st && !s->status)
		s->status = st;
	return st ? -1 : 0;
}

static int kin_fn(N_Vector u, N_Vector f, void *data)
{
	struct hct_netsolver *s = data;
	return hct_netsolver_cb_status(s, residual(s, N_VGetArrayPointer(u), N_VGetArrayPointer(f)));
}

static int kin_jac(N_Vector u, N_Vector fu, SUNMatrix J, void *data, N_Vector t1, N_Vector t2)
{
	struct hct_netsolver *s = data;
	memcpy(SUNSparseMatrix_IndexPointers(J), s->rowptr, (s->n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(J), s->colidx, s->nnz * sizeof *s->colidx);
	return hct_netsolver_cb_status(s, jacobian(s, N_VGetArrayPointer(u), SUNSparseMatrix_Data(J),
						   NULL));
}

static int kin_psetup(N_Vector u, N_Vector us, N_Vector f, N_Vector fs, void *data)
{
	struct hct_netsolver *s = data;
	return hct_netsolver_cb_status(s, lin_setup(s, N_VGetArrayPointer(u), 0, NULL));
}

static int kin_psolve(N_Vector u, N_Vector us, N_Vector f, N_Vector fs, N_Vector v, void *data)
{
	struct hct_netsolver *s = data;
	double *x = N_VGetArrayPointer(v);
	return hct_netsolver_cb_status(s, prec_solve(s, x, x));
}

static int kin_jtimes(N_Vector v, N_Vector jv, N_Vector u, booleantype *new_u, void *data)
{
	jtimes(data, N_VGetArrayPointer(v), N_VGetArrayPointer(jv));
	return 0;
}


/* Fixed point on the hematocrits: the linear flow problem at the
 * viscosities of H, then one ordered sweep of the rules. */
static int kin_fp(N_Vector hv, N_Vector gv, void *data)
{
	struct hct_netsolver *s = data;
	const double *H = N_VGetArrayPointer(hv);
	double *g = N_VGetArrayPointer(gv), *u = N_VGetArrayPointer(s->u);
	int st;
	s->fp_evals++;
	if ((st = solve_pressure_lag(s, H, u, true)))
		return hct_netsolver_cb_status(s, st);
	/* solve_pressure left the conductances of H in s->G: the sweep needs
	 * only the flows, not the law again (a tenth of an iteration). */
	for (size_t k = 0; k < s->S; k++)
		s->Q[k] = s->G[k] * (u[s->net->seg[k].from] - u[s->net->seg[k].to]);
	memcpy(g, H, s->S * sizeof *g);
	if ((st = hct_netsolver_sweep(s, u, g)) ||
	    (hct_netrelax_active(s) && (st = hct_netrelax_eliminate(s, H, u, g))))
		return hct_netsolver_cb_status(s, st);
	if (s->o.relax_radius > 0 && s->o.phasesep != HCT_PHASESEP_NONE && hct_netrelax_watch(s, H, g))
		return -1;  /* stalled (or out of memory: s->status) */
	return 0;
}

static void kin_err(int code, const char *module, const char *function, char *msg, void *data)
{
	struct hct_netsolver *s = data;
	if (code < 0 || !s->kinmsg[0])
		snprintf(s->kinmsg, sizeof s->kinmsg, "%s: %s", function, msg);
}

/* H >= 0 on (a copy in KINSOL) or off (all entries 0: no constraint;
 * KINSOL 6.4 double-frees after KINSetConstraints(NULL)). */
static int set_constraints(struct hct_netsolver *s, bool on)
{
	double *cv = N_VGetArrayPointer(s->constr);
	for (size_t i = 0; i < s->n; i++)
		cv[i] = on && i >= s->N ? 1 : 0;
	return KINSetConstraints(s->kmem, s->constr);
}

/* ---- allocation ------------------------------------------------------------ */

void hct_netsolver_free(struct hct_netsolver *s)
{
	if (!s)
		return;
	if (s->kmem)
		KINFree(&s->kmem);
	if (s->kfp)
		KINFree(&s->kfp);
	if (s->LSK)
		SUNLinSolFree(s->LSK);
	if (s->LSG)
		SUNLinSolFree(s->LSG);
	if (s->LSP)
		SUNLinSolFree(s->LSP);
	if (s->J)
		SUNMatDestroy(s->J);
	N_Vector *vs[] = {&s->u,  &s->uscale, &s->fscale, &s->constr,
			  &s->h,  &s->hscale, &s->gx,     &s->gb};
	for (size_t k = 0; k < sizeof vs / sizeof *vs; k++)
		if (*vs[k])
			N_VDestroy(*vs[k]);
	if (s->ctx)
		SUNContext_Free(&s->ctx);
	free(s->c);
	free(s->dlaw);
	free(s->hcap);
	free(s->aux);
	free(s->G);
	free(s->dG);
	free(s->Q);
	free(s->Ht);
	free(s->rowptr);
	free(s->colidx);
	hct_laplace_free(s->lap);
	free(s->nb);
	free(s->npbc);
	free(s->gptr);
	free(s->gseg);
	free(s->gmark);
	free(s->gmat);
	free(s->grhs);
	free(s->ptmp);
	hct_netsolver_free_ws(s);
	free(s->order);
	free(s->sens);
	free(s->p_out);
	free(s->q_out);
	free(s->hd_out);
	free(s->ht_out);
	free(s->eta_out);
	hct_netrelax_free(s);
	free(s);
}


int hct_netsolver_alloc(const struct hct_network *net, const struct hct_netsolve_opts *o,
			struct hct_netsolver **out)
{
	struct hct_netsolver *s;
	int st;
	*out = NULL;
	if ((st = hct_netsolve_check(o)))
		return st;
	if (!net->adj_ptr)
		return hct_error(HCT_EINVAL, "network solve: the network has not been checked");
	if (!(s = calloc(1, sizeof *s)))
		return hct_error(HCT_ENOMEM, "out of memory for the network solver");
	s->net = net;
	s->o = *o;
	s->N = net->nnode;
	s->S = net->nseg;
	s->n = s->N + s->S;
	s->hr = NAN;
	s->lambda = 1;
	size_t S = s->S, N = s->N, n = s->n;
	s->c = malloc(S * sizeof *s->c);
	s->dlaw = malloc(S * sizeof *s->dlaw);
	s->hcap = malloc(S * sizeof *s->hcap);
	s->G = malloc(S * sizeof *s->G);
	s->dG = malloc(S * sizeof *s->dG);
	s->Q = malloc(S * sizeof *s->Q);
	s->Ht = malloc(S * sizeof *s->Ht);
	s->sens = malloc(n * sizeof *s->sens);
	s->p_out = malloc(N * sizeof *s->p_out);
	s->q_out = malloc(S * sizeof *s->q_out);
	s->hd_out = malloc(S * sizeof *s->hd_out);
	s->ht_out = malloc(S * sizeof *s->ht_out);
	s->eta_out = malloc(S * sizeof *s->eta_out);
	s->maxK = 2 * net->maxdeg + 1;
	s->order = malloc(N * sizeof *s->order);
	s->nb = malloc(N * sizeof *s->nb);
	s->npbc = malloc(N * sizeof *s->npbc);
	s->gptr = malloc((N + 1) * sizeof *s->gptr);
	s->gseg = malloc((S ? S : 1) * sizeof *s->gseg);
	s->gmark = calloc(S ? S : 1, sizeof *s->gmark);
	s->gmat = malloc((net->maxdeg + 1) * (net->maxdeg + 1) * sizeof *s->gmat);
	s->grhs = malloc((net->maxdeg + 1) * sizeof *s->grhs);
	s->ptmp = malloc(n * sizeof *s->ptmp);
	if (!s->c || !s->dlaw || !s->hcap || !s->G || !s->dG || !s->Q || !s->Ht || !s->sens ||
	    !s->p_out || !s->q_out || !s->hd_out || !s->ht_out || !s->eta_out || !s->order ||
	    !s->nb || !s->npbc || !s->gptr || !s->gseg || !s->gmark || !s->gmat || !s->grhs ||
	    !s->ptmp || (st = hct_netsolver_alloc_ws(s, o->threads))) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "out of memory for the network solver (%zu unknowns)",
				 n);
	}
	for (size_t i = 0; i < N; i++)
		s->order[i] = (struct pkey){0, i};  /* hct_netsolver_order() reorders it */
	const double fmcv = cbrt(92.0 / o->mcv), mu = o->plasma_visc * 1e-3;
	const double dmin_ps = hct_phasesep_dmin(o->phasesep);
	for (size_t k = 0; k < S; k++) {
		const struct hct_net_segment *g = &net->seg[k];
		struct hct_interval iv;
		double D = g->d;
		s->dlaw[k] = D * fmcv;
		/* pi D^4/(128 mu L): µm^3 -> m^3 is 1e-18. */
		s->c[k] = PI * D * D * D * D / (128 * mu * g->l) * 1e-18 * net->pressure_unit /
			  net->flow_unit;
		if ((st = hct_law_domain(&o->law, s->dlaw[k], NULL, &iv)) == HCT_OK &&
		    o->law.type->var == HCT_VAR_HT) {
			/* the H_d interval of a H_t law */
			struct hct_vessel v;
			st = o->law.type->eval(o->law.params, s->dlaw[k], hct_interval_top(&iv), &v);
			iv.hi = v.hd;
			iv.hi_open = false;
		}
		if (st) {
			hct_error_prefix(st, "segment %ld: diameter %g um (%g um in the law) is not "
					 "admissible: ", g->id, D, s->dlaw[k]);
			hct_netsolver_free(s);
			return st;
		}
		s->hcap[k] = fmin(o->hd_cap, hct_interval_top(&iv));
		if (D <= dmin_ps) {
			st = hct_error(HCT_EINVAL, "segment %ld: diameter %g um is below the %g um the "
				       "%s phase-separation law needs", g->id, D, dmin_ps,
				       hct_phasesep_name(o->phasesep));
			hct_netsolver_free(s);
			return st;
		}
	}
	/* The law's diameter-only part once per segment: a third of the law's
	 * cost in the fixed point (1e5-segment honeycomb, in vivo 1994). */
	if (o->law.type->prepare && o->law.type->eval_aux && o->law.type->var == HCT_VAR_HD) {
		if (!(s->aux = malloc((S ? S : 1) * HCT_LAW_AUX * sizeof *s->aux))) {
			hct_netsolver_free(s);
			return hct_error(HCT_ENOMEM, "out of memory for the network solver");
		}
		for (size_t k = 0; k < S; k++)
			if ((st = o->law.type->prepare(o->law.params, s->dlaw[k],
						       s->aux + k * HCT_LAW_AUX))) {
				hct_error_prefix(st, "segment %ld: ", net->seg[k].id);
				hct_netsolver_free(s);
				return st;
			}
	}
	s->use_gmres = o->linsol == HCT_NETSOLVE_GMRES ||
		       (o->linsol == HCT_NETSOLVE_LSAUTO && n > GMRES_UNKNOWNS);
	if ((st = build_pattern(s)) || (st = hct_laplace_alloc(net, &s->lap))) {
		hct_netsolver_free(s);
		return st;
	}
	if (SUNContext_Create(NULL, &s->ctx)) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "SUNDIALS: no context");
	}
	s->u = N_VNew_Serial((sunindextype)n, s->ctx);
	s->uscale = N_VNew_Serial((sunindextype)n, s->ctx);
	s->fscale = N_VNew_Serial((sunindextype)n, s->ctx);
	s->gx = N_VNew_Serial((sunindextype)n, s->ctx);
	s->gb = N_VNew_Serial((sunindextype)n, s->ctx);
	s->constr = N_VNew_Serial((sunindextype)n, s->ctx);
	s->h = N_VNew_Serial((sunindextype)S, s->ctx);
	s->hscale = N_VNew_Serial((sunindextype)S, s->ctx);
	s->J = SUNSparseMatrix((sunindextype)n, (sunindextype)n, (sunindextype)s->nnz, CSR_MAT,
			       s->ctx);
	if (!s->u || !s->uscale || !s->fscale || !s->gx || !s->gb || !s->constr || !s->h ||
	    !s->hscale || !s->J) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "out of memory for SUNDIALS vectors (%zu unknowns, "
				 "%zu Jacobian entries)", n, s->nnz);
	}
	memcpy(SUNSparseMatrix_IndexPointers(s->J), s->rowptr, (n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(s->J), s->colidx, s->nnz * sizeof *s->colidx);
	if (s->use_gmres) {
		s->LSG = SUNLinSol_SPGMR(s->u, SUN_PREC_RIGHT, GM_MAXL, s->ctx);
		s->LSP = SUNLinSol_SPGMR(s->u, SUN_PREC_RIGHT, GM_MAXL, s->ctx);
		if (s->LSG && s->LSP &&
		    (SUNLinSol_SPGMRSetMaxRestarts(s->LSG, GM_RESTARTS) ||
		     SUNLinSol_SPGMRSetMaxRestarts(s->LSP, GM_RESTARTS) ||
		     SUNLinSolSetATimes(s->LSP, s, gm_atimes) ||
		     SUNLinSolSetPreconditioner(s->LSP, s, NULL, gm_psolve) ||
		     SUNLinSolSetScalingVectors(s->LSP, s->fscale, s->uscale) ||
		     SUNLinSolInitialize(s->LSP))) {
			hct_netsolver_free(s);
			return hct_error(HCT_ENOMEM, "SUNDIALS: cannot set up GMRES");
		}
	} else if ((s->LSK = SUNLinSol_KLU(s->u, s->J, s->ctx))) {
		/* AMD halves the fill and the time of KLU's default COLAMD on
		 * honeycombs; nested dissection (klu_nd_order) does better above
		 * KLU_ND_UNKNOWNS */
		SUNLinSol_KLUSetOrdering(s->LSK, 0);
		if (n > KLU_ND_UNKNOWNS) {
			klu_l_common *kc = SUNLinSol_KLUGetCommon(s->LSK);
			kc->ordering = 3;
			kc->user_order = klu_nd_order;
		}
	}
	if (s->use_gmres ? !s->LSG || !s->LSP : !s->LSK) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "SUNDIALS: no linear solver");
	}
	/* Newton.  The H >= 0 constraint is set for the first attempt only:
	 * it keeps Newton out of the non-physical region (on a 1e3-segment
	 * honeycomb: 10 iterations with it, none converging without), but
	 * plasma-skimmed segments sit at H = 0 and the constraint cuts every
	 * step that would move one below to nothing, so on larger meshes that
	 * attempt stops at once; every later Newton runs without it, on the
	 * law continued below 0 (seg_law); a solution is non-negative by
	 * itself. */
	if (!(s->kmem = KINCreate(s->ctx)) || KINInit(s->kmem, kin_fn, s->u) ||
	    KINSetUserData(s->kmem, s) || KINSetErrHandlerFn(s->kmem, kin_err, s) ||
	    set_constraints(s, false) || KINSetFuncNormTol(s->kmem, o->tol) ||
	    KINSetScaledStepTol(s->kmem, o->tol * 1e-3) ||
	    KINSetNumMaxIters(s->kmem, o->maxiter)) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "KINSOL: cannot set up the Newton solver");
	}
	if (!s->use_gmres) {
		if (KINSetLinearSolver(s->kmem, s->LSK, s->J) || KINSetJacFn(s->kmem, kin_jac) ||
		    KINSetMaxSetupCalls(s->kmem, 1)) {
			hct_netsolver_free(s);
			return hct_error(HCT_ENOMEM, "KINSOL: cannot attach KLU");
		}
	} else if (KINSetLinearSolver(s->kmem, s->LSG, NULL) ||
		   KINSetPreconditioner(s->kmem, kin_psetup, kin_psolve) ||
		   KINSetJacTimesVecFn(s->kmem, kin_jtimes) || KINSetMaxSetupCalls(s->kmem, 1)) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "KINSOL: cannot attach GMRES");
	}
	/* Fixed point with Anderson acceleration (KINSetMAA before KINInit). */
	/* Automatic depth: 5, and 2 above FP_FIRST_UNKNOWNS.  Deep histories
	 * can mix iterates from either side of the switches (cut-offs, flow
	 * reversals) and stall: on the largest honeycombs only depth 2
	 * converged, on smaller ones depth 5 costs fewer iterations. */
	long maa = o->maa >= 0 ? o->maa : n > FP_FIRST_UNKNOWNS ? 2 : 5;
	if (!(s->kfp = KINCreate(s->ctx)) || KINSetMAA(s->kfp, maa) ||
	    KINInit(s->kfp, kin_fp, s->h) || KINSetUserData(s->kfp, s) ||
	    KINSetErrHandlerFn(s->kfp, kin_err, s) || KINSetFuncNormTol(s->kfp, o->tol) ||
	    KINSetNumMaxIters(s->kfp, o->fp_maxiter)) {
		hct_netsolver_free(s);
		return hct_error(HCT_ENOMEM, "KINSOL: cannot set up the fixed-point solver");
	}
	*out = s;
	return HCT_OK;
}

/* ---- solve ----------------------------------------------------------------- */

/* Node throughput and boundary inflow b_i at the flows s->Q. */
static void node_flows(const struct hct_netsolver *s, size_t i, double *in, double *out)
{
	const struct hct_network *net = s->net;
	*in = *out = 0;
	for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
		size_t t = net->adj[k];
		double f = net->seg[t].to == i ? s->Q[t] : -s->Q[t];  /* into i */
		if (f > 0)
			*in += f;
		else
			*out -= f;
	}
}

static int initial_guess(struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	double *u = N_VGetArrayPointer(s->u), h0 = 0, w = 0;
	int st;
	if (!isnan(s->hr))
		h0 = s->hr;
	else {
		for (size_t i = 0; i < s->N; i++)
			if (net->node[i].bc != HCT_BC_NONE && !isnan(net->node[i].hd)) {
				h0 += net->node[i].hd;
				w += 1;
			}
		h0 = w > 0 ? h0 / w : 0;
	}
	for (size_t k = 0; k < s->S; k++)
		u[s->N + k] = h0;
	if ((st = hct_netsolver_solve_pressure(s, u + s->N, u)) ||
	    (st = hct_netsolver_eval_flows(s, u, u + s->N)))
		return st;
	/* Hematocrits consistent with these flows, then the flows of those
	 * hematocrits: two steps of the fixed point. */
	for (int pass = 0; pass < 2; pass++)
		if ((st = hct_netsolver_sweep(s, u, u + s->N)) ||
		    (st = hct_netsolver_solve_pressure(s, u + s->N, u)) ||
		    (st = hct_netsolver_eval_flows(s, u, u + s->N)))
			return st;
	return HCT_OK;
}

/* Scales: pressures by their range, node residuals by the node's
 * throughput (floored at 1e-9 of the largest flow). */
static void set_scales(struct hct_netsolver *s)
{
	double *u = N_VGetArrayPointer(s->u), *us = N_VGetArrayPointer(s->uscale),
	       *fs = N_VGetArrayPointer(s->fscale), *hs = N_VGetArrayPointer(s->hscale);
	double pmin = INFINITY, pmax = -INFINITY, qmax = 0;
	for (size_t i = 0; i < s->N; i++) {
		pmin = fmin(pmin, u[i]);
		pmax = fmax(pmax, u[i]);
	}
	for (size_t k = 0; k < s->S; k++)
		qmax = fmax(qmax, fabs(s->Q[k]));
	s->pscale = pmax > pmin ? pmax - pmin : fmax(fabs(pmax), 1);
	s->qscale = qmax > 0 ? qmax : 1;
	for (size_t i = 0; i < s->N; i++) {
		double in, out;
		node_flows(s, i, &in, &out);
		us[i] = 1 / s->pscale;
		if (s->net->node[i].bc == HCT_BC_PRESSURE)
			fs[i] = 1 / s->pscale;
		else
			fs[i] = 1 / fmax(fmax(in, out), 1e-9 * s->qscale);
	}
	for (size_t k = 0; k < s->S; k++) {
		us[s->N + k] = 1;
		fs[s->N + k] = 1;
		hs[k] = 1;
	}
}

/* Max-norm of the scaled residual at s->u; its row in *where. */
static int residual_norm(struct hct_netsolver *s, double *norm, size_t *where)
{
	double *u = N_VGetArrayPointer(s->u), *fs = N_VGetArrayPointer(s->fscale);
	double *F = s->sens;  /* scratch */
	int st = residual(s, u, F);
	if (st)
		return st;
	*norm = 0;
	*where = 0;
	for (size_t r = 0; r < s->n; r++) {
		double v = fabs(F[r] * fs[r]);
		if (!(v <= *norm)) {
			*norm = v;
			*where = r;
			if (isnan(v))
				break;
		}
	}
	return HCT_OK;
}

static int run_newton(struct hct_netsolver *s, struct hct_netsol *sol, int *flag)
{
	long nni = 0, nfe = 0, nje = 0, nli = 0, nbt = 0;
	s->status = HCT_OK;
	*flag = KINSol(s->kmem, s->u, KIN_LINESEARCH, s->uscale, s->fscale);
	KINGetNumNonlinSolvIters(s->kmem, &nni);
	KINGetNumFuncEvals(s->kmem, &nfe);
	KINGetNumBacktrackOps(s->kmem, &nbt);
	KINGetNumLinIters(s->kmem, &nli);
	if (!s->use_gmres)
		KINGetNumJacEvals(s->kmem, &nje);
	else
		KINGetNumPrecEvals(s->kmem, &nje);
	sol->newton_iters += nni;
	sol->fevals += nfe;
	sol->jevals += nje;
	sol->lin_iters += nli;
	sol->backtracks += nbt;
	return s->status;
}

static int run_fp(struct hct_netsolver *s, struct hct_netsol *sol, int *flag)
{
	long nni = 0;
	double *u = N_VGetArrayPointer(s->u);
	int st = HCT_OK;
	s->status = HCT_OK;
	memcpy(N_VGetArrayPointer(s->h), u + s->N, s->S * sizeof *u);
	s->fp_evals = 0;
	const long f0 = s->factorisations, c0 = s->cg_iters;
	const long r0 = s->relax_solves, rs0 = s->relax_steps, rc0 = s->relax_converged;
	long left = s->o.fp_maxiter;
	for (;;) {
		s->stalled = false;
		s->st_ref = INFINITY;
		s->st_since = 0;
		KINSetNumMaxIters(s->kfp, left);
		*flag = KINSol(s->kfp, s->h, KIN_FP, s->hscale, s->hscale);
		KINGetNumNonlinSolvIters(s->kfp, &nni);
		sol->fp_iters += nni;
		left -= nni;
		if (!s->stalled || s->status)
			break;
		s->kinmsg[0] = 0;  /* KINSOL's note of the stop we asked for */
		if ((st = hct_netrelax_run(s)))
			break;
		if (left <= 0) {
			*flag = KIN_MAXITER_REACHED;
			break;
		}
	}
	KINSetNumMaxIters(s->kfp, s->o.fp_maxiter);
	sol->relax_solves += s->relax_solves - r0;
	sol->relax_steps += s->relax_steps - rs0;
	sol->relax_converged += s->relax_converged - rc0;
	sol->fp_factorisations += s->factorisations - f0;
	sol->fp_cg_iters += s->cg_iters - c0;
	if (st)
		return st;
	sol->fevals += s->fp_evals;
	sol->used_fp = true;
	if (s->status)
		return s->status;
	memcpy(u + s->N, N_VGetArrayPointer(s->h), s->S * sizeof *u);
	/* Anderson's iterate is a combination of rule outputs with
	 * coefficients of either sign: a hematocrit of zero may come back as
	 * -1e-15.  Project onto H >= 0 (the residual is checked after). */
	for (size_t k = 0; k < s->S; k++)
		if (u[s->N + k] < 0)
			u[s->N + k] = 0;
	if ((st = hct_netsolver_solve_pressure(s, u + s->N, u)))
		return st;
	return HCT_OK;
}

static int fill_solution(struct hct_netsolver *s, struct hct_netsol *sol)
{
	const struct hct_network *net = s->net;
	double *u = N_VGetArrayPointer(s->u);
	const double *p = u, *H = u + s->N;
	int st;
	/* A plasma-skimmed segment's hematocrit is zero to the tolerance of
	 * its (absolute) row: Newton may leave it at -1e-38 (seen after the
	 * fixed point's hand-over on a 1e4-segment mesh). */
	for (size_t k = 0; k < s->S; k++)
		if (u[s->N + k] < 0 && u[s->N + k] >= -s->o.tol)
			u[s->N + k] = 0;
	if ((st = hct_netsolver_eval_flows(s, p, H)))
		return st;
	memcpy(s->p_out, p, s->N * sizeof *p);
	memcpy(s->q_out, s->Q, s->S * sizeof *p);
	memcpy(s->hd_out, H, s->S * sizeof *p);
	memcpy(s->ht_out, s->Ht, s->S * sizeof *p);
	sol->nzero = sol->nreversed = 0;
	sol->first_zero = SIZE_MAX;
	for (size_t k = 0; k < s->S; k++) {
		s->eta_out[k] = s->c[k] / s->G[k];
		/* zero to round-off: counted as zero, in neither direction */
		if (fabs(s->Q[k]) <= 1e-14 * s->qscale) {
			if (!sol->nzero)
				sol->first_zero = k;
			sol->nzero++;
		} else if (s->Q[k] < 0)
			sol->nreversed++;
		if (!(H[k] >= 0 && H[k] < 1))
			return hct_error(HCT_EDOMAIN, "segment %ld: the solution has discharge "
					 "hematocrit %g, outside [0, 1) (phase separation at too high "
					 "a hematocrit)", net->seg[k].id, H[k]);
	}
	sol->p = s->p_out;
	sol->q = s->q_out;
	sol->hd = s->hd_out;
	sol->ht = s->ht_out;
	sol->eta = s->eta_out;
	sol->q_in = sol->q_out = sol->rbc_in = sol->rbc_out = 0;
	sol->err_blood = sol->err_rbc = 0;
	sol->worst_blood = sol->worst_rbc = 0;
	for (size_t i = 0; i < s->N; i++) {
		const struct hct_net_node *nd = &net->node[i];
		double in = 0, out = 0, rin = 0, rout = 0;
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			size_t t = net->adj[k];
			double f = net->seg[t].to == i ? s->Q[t] : -s->Q[t];
			if (f > 0)
				in += f, rin += f * H[t];
			else
				out -= f, rout -= f * H[t];
		}
		double b = nd->bc == HCT_BC_FLOW ? nd->value : nd->bc == HCT_BC_PRESSURE ? out - in : 0;
		double hb = hct_netsolver_hbc(s, i);
		if (b > 0) {
			in += b;
			rin += b * hb;
			sol->q_in += b;
			sol->rbc_in += b * hb;
		} else if (b < 0) {
			double hf = in > 0 ? rin / in : 0;
			out -= b;
			rout -= b * hf;
			sol->q_out -= b;
			sol->rbc_out -= b * hf;
		}
		double eb = fabs(in - out) / fmax(fmax(in, out), DBL_MIN);
		/* red cells relative to their flux, but not finer than a hematocrit
		 * of DBL_EPSILON in the node's blood flow (where H_d ~ 0) */
		double rf = fmax(fmax(rin, rout), DBL_EPSILON * fmax(in, out));
		double er = rf > 0 ? fabs(rin - rout) / rf : 0;
		if (eb > sol->err_blood)
			sol->err_blood = eb, sol->worst_blood = i;
		if (er > sol->err_rbc)
			sol->err_rbc = er, sol->worst_rbc = i;
	}
	return HCT_OK;
}

static int no_convergence(struct hct_netsolver *s, const struct hct_netsol *sol, int flag)
{
	double norm;
	size_t r;
	int st = residual_norm(s, &norm, &r);
	const char *what;
	long id;
	if (st)
		return st;
	if (r < s->N) {
		id = s->net->node[r].id;
		what = s->net->node[r].bc == HCT_BC_PRESSURE ? "pressure condition" :
							      "blood conservation";
	} else {
		id = s->net->seg[r - s->N].id;
		what = "hematocrit rule";
	}
	char *fname = KINGetReturnFlagName(flag);  /* malloc'd by KINSOL */
	st = hct_error(HCT_ENOCONV, "the network solve did not converge (%ld Newton, %ld "
		       "fixed-point iterations, %ld pseudo-transient, %ld continuation steps; "
		       "last KINSOL flag %s): largest scaled residual %.3g > %g at %s %ld (%s)%s%s",
		       sol->newton_iters, sol->fp_iters, sol->ptc_iters, sol->continuation_steps,
		       fname ? fname : "?", norm, s->o.tol, r < s->N ? "node" : "segment", id,
		       what, s->kinmsg[0] ? "; KINSOL: " : "", s->kinmsg);
	free(fname);
	return st;
}

/* Newton iterations of one continuation step: a step that needs more is
 * better halved. */
#define CONT_MAXITER 25

/* Newton at the current lambda; ok when the scaled residual (with scales
 * from the starting point) is below tol. */
static int newton_ok(struct hct_netsolver *s, struct hct_netsol *sol, double tol, long maxiter,
		     bool *ok)
{
	double norm;
	size_t where;
	int st, flag;
	double *u = N_VGetArrayPointer(s->u);
	*ok = false;
	if ((st = hct_netsolver_eval_flows(s, u, u + s->N)))
		return st;
	set_scales(s);
	KINSetFuncNormTol(s->kmem, tol);
	KINSetNumMaxIters(s->kmem, maxiter);
	st = run_newton(s, sol, &flag);
	KINSetFuncNormTol(s->kmem, s->o.tol);
	KINSetNumMaxIters(s->kmem, s->o.maxiter);
	if (st == HCT_EDOMAIN || st == HCT_EUNSTABLE)
		return HCT_OK;
	if (st)
		return st;
	if (flag >= 0 && !(st = residual_norm(s, &norm, &where)) && norm <= tol)
		*ok = true;
	return st;
}

/* Continuation in the strength of phase separation: from none (lambda =
 * 0, where flow directions settle) to the full law (lambda = 1), each
 * Newton solve starting from the last, the step halved on failure. */
static int run_continuation(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	double lam = 0, step = 0.25, *u = N_VGetArrayPointer(s->u);
	double ctol = fmax(s->o.tol, 1e-8);
	double *save = malloc(s->n * sizeof *save);
	int st;
	*ok = false;
	if (!save)
		return hct_error(HCT_ENOMEM, "out of memory for the continuation");
	s->lambda = 0;
	if ((st = initial_guess(s)) || (st = newton_ok(s, sol, ctol, s->o.maxiter, ok)) || !*ok)
		goto done;
	while (lam < 1) {
		double next = fmin(1, lam + step);
		memcpy(save, u, s->n * sizeof *save);
		s->lambda = next;
		sol->continuation_steps++;
		if ((st = newton_ok(s, sol, next < 1 ? ctol : s->o.tol, CONT_MAXITER, ok)))
			goto done;
		if (*ok) {
			lam = next;
			step = fmin(0.5, 1.5 * step);
		} else {
			memcpy(u, save, s->n * sizeof *save);
			step *= 0.5;
			if (step < 1.0 / 64)
				break;
		}
	}
done:
	s->lambda = 1;
	*ok = *ok && lam == 1;
	free(save);
	return st;
}

/* The Anderson fixed point from the initial guess, then Newton from
 * there unless it already meets the tolerance. */
static int fixed_point(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	double *u = N_VGetArrayPointer(s->u), norm;
	size_t where;
	int st, flag;
	*ok = false;
	if ((st = initial_guess(s)) || (st = hct_netsolver_eval_flows(s, u, u + s->N)))
		return st;
	set_scales(s);
	/* Near a solution the fixed point converges linearly and slowly (0.7
	 * a step on a 1e4-segment mesh), Newton quadratically: the fixed
	 * point runs to FP_HANDOVER, Newton from there; if Newton fails, the
	 * fixed point goes on to the tolerance from where it stopped. */
	double hand = fmax(s->o.tol, FP_HANDOVER);
	KINSetFuncNormTol(s->kfp, hand);
	st = run_fp(s, sol, &flag);
	KINSetFuncNormTol(s->kfp, s->o.tol);
	if (st || (st = hct_netsolver_eval_flows(s, u, u + s->N)))
		return st;
	/* A part of the eliminated region missed its tolerance: the map
	 * returns its best iterate, which can stand still where the part has
	 * no steady state, so the fixed point's convergence is not a
	 * solution.  Going on from there ends at the same false fixed point,
	 * and the Newton after it fails; the fixed point with the plain split
	 * (fixed_points) starts afresh instead, and solved every such mesh
	 * measured.  Newton is not tried first: from most such points it
	 * failed, and its steps cost more than the plain split saves where it
	 * succeeds. */
	if (flag >= 0 && hand > s->o.tol && !s->plain_split && hct_netrelax_unsettled(s))
		return HCT_OK;
	if (flag >= 0 && hand > s->o.tol) {
		double *save = malloc(s->n * sizeof *save);
		if (!save)
			return hct_error(HCT_ENOMEM, "out of memory for the fixed point");
		memcpy(save, u, s->n * sizeof *save);
		KINSetEtaForm(s->kmem, KIN_ETACONSTANT);
		KINSetEtaConstValue(s->kmem, FP_NEWTON_ETA);
		st = newton_ok(s, sol, s->o.tol, FP_NEWTON_MAXITER, ok);
		KINSetEtaForm(s->kmem, KIN_ETACHOICE1);
		if (!st && !*ok) {
			memcpy(u, save, s->n * sizeof *save);
			if (!(st = hct_netsolver_eval_flows(s, u, u + s->N))) {
				set_scales(s);
				if (!(st = run_fp(s, sol, &flag)))
					st = hct_netsolver_eval_flows(s, u, u + s->N);
			}
		}
		free(save);
		if (st || *ok)
			return st;
	}
	if (flag < 0)
		return HCT_OK;
	set_scales(s);
	if ((st = residual_norm(s, &norm, &where)))
		return st;
	if (norm <= s->o.tol)
		return *ok = true, HCT_OK;
	/* From a false fixed point (above) Newton needs no more than the
	 * handover's steps to fail. */
	return newton_ok(s, sol, s->o.tol,
			 hct_netrelax_unsettled(s) ? FP_NEWTON_MAXITER : s->o.maxiter, ok);
}

/* The fixed point with the local split, and if it fails, with the split
 * at fixed flows: the local split removes the circling that stalls it on
 * most meshes, but on some the plain one converges where it does not. */
static int fixed_points(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	int st = fixed_point(s, sol, ok);
	if (st || *ok || s->o.phasesep == HCT_PHASESEP_NONE)
		return st;
	s->plain_split = true;
	st = fixed_point(s, sol, ok);
	s->plain_split = false;
	return st;
}

/* Pseudo-transient continuation (Kelley & Keyes 1998): Newton steps on
 *     (J + I_H / dt) du = -F
 * with I_H the identity on the hematocrit rows, i.e. implicit Euler steps
 * of the relaxation dH/dt = rule(H) - H with the flows kept in balance.
 * Small dt follows the relaxation (robust where Newton's line search
 * stalls at the kinks of flow reversal and of the cut-offs of phase
 * separation), large dt is Newton.  dt by switched evolution relaxation
 * on the RMS of the scaled residual: dt *= min(4, |F_prev| / |F|) (the
 * RMS, not the max-norm: the max-norm, dominated by one node, needs
 * many times the steps). */
#define PTC_MAXITER 1000
#define PTC_STALL 10
/* GMRES's relative tolerance in a step: inexact steps make the path
 * erratic (the step count jumps by tens of times between nearby
 * tolerances), near-exact ones follow the exact steps of KLU. */
#define PTC_RTOL 1e-8

static int run_ptc(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	double *u = N_VGetArrayPointer(s->u), *fs = N_VGetArrayPointer(s->fscale);
	double *F = malloc(2 * s->n * sizeof *F), *du = F + s->n;
	double dt = 1, fprev = -1, best = INFINITY;
	long since = 0;
	int st = HCT_OK;
	*ok = false;
	if (!F)
		return hct_error(HCT_ENOMEM, "out of memory for the continuation");
	sol->used_ptc = true;
	const long lin0 = s->lin_iters;
	for (long it = 0; it <= PTC_MAXITER; it++) {
		if ((st = residual(s, u, F)))
			break;
		double fmax_ = 0, f2 = 0;
		for (size_t r = 0; r < s->n; r++) {
			double v = F[r] * fs[r];
			fmax_ = fmax(fmax_, fabs(v));
			f2 += v * v;
		}
		f2 = sqrt(f2 / (double)s->n);
		if (!isfinite(f2))
			break;
		if (fmax_ <= s->o.tol) {
			*ok = true;
			break;
		}
		/* No progress in Newton's regime (large dt), or for long: the
		 * residual has reached its round-off floor above tol, or the
		 * path circles. */
		if (fmax_ < 0.99 * best) {
			best = fmax_;
			since = 0;
		} else if ((++since > PTC_STALL && dt > 1e3) || since > 20 * PTC_STALL)
			break;
		if (it == PTC_MAXITER)
			break;
		if (fprev > 0)
			dt = fmin(1e12, dt * fmin(4, fprev / f2));
		fprev = f2;
		for (size_t r = 0; r < s->n; r++)
			F[r] = -F[r];
		if ((st = lin_setup(s, u, 1 / dt, NULL)) ||
		    (st = lin_solve(s, F, du, PTC_RTOL, false)))
			break;
		for (size_t r = 0; r < s->n; r++)
			u[r] += du[r];
		sol->ptc_iters++;
		sol->jevals++;
	}
	sol->fevals += sol->ptc_iters + 1;
	sol->lin_iters += s->lin_iters - lin0;
	free(F);
	/* A hematocrit of zero may come back as -1e-20: project. */
	for (size_t k = 0; k < s->S; k++)
		if (u[s->N + k] < 0)
			u[s->N + k] = 0;
	/* A step into a law's or the phase separation's domain error, or a
	 * singular system, ends the continuation unconverged. */
	if (st == HCT_EDOMAIN || st == HCT_EUNSTABLE || st == HCT_ENOCONV)
		st = HCT_OK;
	return st;
}

/* The flows at the current iterate s->u. */
static int eval_flows_at_u(struct hct_netsolver *s)
{
	double *u = N_VGetArrayPointer(s->u);
	return hct_netsolver_eval_flows(s, u, u + s->N);
}

/* Contract in network_solve.h. */
int hct_netsolver_solve(struct hct_netsolver *s, double hr, struct hct_netsol *sol)
{
	const struct hct_network *net = s->net;
	int st, flag = 0;
	double norm;
	size_t where;
	memset(sol, 0, sizeof *sol);
	if (!isnan(hr) && !(hr >= 0 && hr < 1))
		return hct_error(HCT_EINVAL, "inflow hematocrit %g is not in [0, 1)", hr);
	if (isnan(hr))
		for (size_t i = 0; i < s->N; i++) {
			const struct hct_net_node *nd = &net->node[i];
			if (isnan(nd->hd) && (nd->bc == HCT_BC_PRESSURE ||
					      (nd->bc == HCT_BC_FLOW && nd->value > 0)))
				return hct_error(HCT_EINVAL, "node %ld: boundary without an inflow "
						 "hematocrit", nd->id);
		}
	s->hr = hr;
	s->kinmsg[0] = 0;
	s->status = HCT_OK;
	const long sw0 = s->sweeps, ps0 = s->par_sweeps;
	hct_netrelax_reset(s);
	/* Nothing drives a flow: zero flow is exact, and the red-cell balances
	 * (0 = 0) leave every Jacobian singular (the rat mesentery with every
	 * boundary at 30 mmHg: no convergence).  The boundaries' pressure
	 * everywhere, and the hematocrit the node rules give a segment
	 * without flow: zero. */
	double p0;
	if (hct_network_no_drive(net, &p0)) {
		double *u = N_VGetArrayPointer(s->u);
		for (size_t i = 0; i < s->N; i++)
			u[i] = p0;
		for (size_t k = 0; k < s->S; k++)
			u[s->N + k] = 0;
		if ((st = eval_flows_at_u(s)))
			return st;
		set_scales(s);
		if ((st = residual_norm(s, &norm, &where)))
			return st;
		sol->fnorm = norm;
		s->have_solution = (st = fill_solution(s, sol)) == HCT_OK;
		return st;
	}
	if (!s->have_solution && (st = initial_guess(s)))
		return st;
	if ((st = eval_flows_at_u(s)))
		return st;
	set_scales(s);
	bool ok = false;
	const enum hct_netsolve_method m = s->o.method;
	/* Large networks start with the fixed point: its factorisation is of
	 * the pressure Laplacian only (CHOLMOD), where a Newton or
	 * pseudo-transient step factors the whole Jacobian, some hundred
	 * times as costly at 1e5 segments. */
	const bool fp_first = m == HCT_NETSOLVE_AUTO && s->n > FP_FIRST_UNKNOWNS &&
			      !s->have_solution;
	sol->fp_first = fp_first;
	if (fp_first && (st = fixed_points(s, sol, &ok)))
		return st;
	if (!ok && !fp_first && (m == HCT_NETSOLVE_AUTO || m == HCT_NETSOLVE_NEWTON)) {
		/* A Newton first, which solves trees and real networks in a few
		 * steps and on meshes gives up at once. */
		long maxit = m == HCT_NETSOLVE_AUTO ? NEWTON_FIRST_MAXITER : s->o.maxiter;
		set_constraints(s, true);
		st = newton_ok(s, sol, s->o.tol, maxit, &ok);
		set_constraints(s, false);
		if (st)
			return st;
	}
	/* Where it stalls, the fixed point (fast where it converges: a tenth
	 * of the pseudo-transient continuation's time at 1e4 segments), then
	 * the pseudo-transient continuation (which converges on some meshes
	 * where the fixed point wanders). */
	if (!ok && !fp_first && (m == HCT_NETSOLVE_AUTO || m == HCT_NETSOLVE_FIXEDPOINT) &&
	    (st = fixed_points(s, sol, &ok)))
		return st;
	if (!ok && (m == HCT_NETSOLVE_AUTO || m == HCT_NETSOLVE_PTC)) {
		if ((st = initial_guess(s)))
			return st;
		if ((st = eval_flows_at_u(s)))
			return st;
		set_scales(s);
		if ((st = run_ptc(s, sol, &ok)))
			return st;
	}
	if (!ok && s->o.method == HCT_NETSOLVE_AUTO && s->o.phasesep != HCT_PHASESEP_NONE) {
		if ((st = run_continuation(s, sol, &ok)))
			return st;
		sol->used_continuation = true;
	}
	/* The scales came from the initial guess: measured against the
	 * solution's own throughputs, the residual may exceed tol at nodes
	 * whose flow grew small.  Rescale and polish (quadratic: one or two
	 * steps) until it does not. */
	for (int pass = 0; ok && pass < 3; pass++) {
		if ((st = eval_flows_at_u(s)))
			return st;
		set_scales(s);
		if ((st = residual_norm(s, &norm, &where)))
			return st;
		if (norm <= s->o.tol)
			break;
		if ((st = run_newton(s, sol, &flag)))
			return st;
		ok = flag >= 0;
	}
	sol->sweeps = s->sweeps - sw0;
	sol->par_sweeps = s->par_sweeps - ps0;
	sol->threads = s->nws;
	if (!ok) {
		s->have_solution = false;
		return no_convergence(s, sol, flag);
	}
	if ((st = residual_norm(s, &norm, &where)))
		return st;
	sol->fnorm = norm;
	if ((st = fill_solution(s, sol))) {
		s->have_solution = false;
		return st;
	}
	s->have_solution = true;
	return HCT_OK;
}

static int plasma_domain(const void *params, double D, struct hct_interval *iv)
{
	*iv = (struct hct_interval){0, 1, false, true};
	return HCT_OK;
}

static int plasma_eval(const void *params, double D, double x, struct hct_vessel *v)
{
	*v = (struct hct_vessel){.ht = x, .hd = x, .qt = 1, .dht = 1, .dhd = 1, .dqt = 0};
	return HCT_OK;
}

/* eta_app = 1 whatever the hematocrit: the network filled with plasma. */
static const struct hct_law_type plasma_law = {
	.name = "plasma", .var = HCT_VAR_HD, .fit_dmin = NAN, .fit_dmax = NAN,
	.domain = plasma_domain, .eval = plasma_eval};

/* Contract in network_solve.h. */
int hct_netsolver_plasma_inflow(const struct hct_network *net,
				const struct hct_netsolve_opts *o, double *q0)
{
	struct hct_netsolve_opts po = *o;
	struct hct_netsolver *s;
	struct hct_netsol sol;
	int st;
	po.law = (struct hct_law){&plasma_law, NULL};
	po.phasesep = HCT_PHASESEP_NONE;
	if ((st = hct_netsolver_alloc(net, &po, &s)))
		return st;
	if (!(st = hct_netsolver_solve(s, 0, &sol)))
		*q0 = sol.q_in;
	hct_netsolver_free(s);
	return st;
}

const char *hct_netsolver_linear_solver(const struct hct_netsolver *s)
{
	return s->use_gmres ? "gmres" : "klu";
}

/* Contract in network_solve.h. */
int hct_netsolver_guess(struct hct_netsolver *s, const double *hd, double hr)
{
	double *u = N_VGetArrayPointer(s->u);
	s->hr = hr;
	for (size_t k = 0; k < s->S; k++) {
		if (!(hd[k] >= 0 && hd[k] < 1))
			return hct_error(HCT_EINVAL, "initial guess: segment %ld has hematocrit %g",
					 s->net->seg[k].id, hd[k]);
		u[s->N + k] = hd[k];
	}
	int st = hct_netsolver_solve_pressure(s, u + s->N, u);
	s->have_solution = st == HCT_OK;
	return st;
}

/* Contract in network_solve.h. */
int hct_netsolver_residual(struct hct_netsolver *s, double *norm, long *id, bool *is_node)
{
	size_t r;
	double *u = N_VGetArrayPointer(s->u);
	int st = hct_netsolver_eval_flows(s, u, u + s->N);
	if (st)
		return st;
	set_scales(s);
	if ((st = residual_norm(s, norm, &r)))
		return st;
	*is_node = r < s->N;
	*id = r < s->N ? s->net->node[r].id : s->net->seg[r - s->N].id;
	return HCT_OK;
}

/* ---- delivery and optimum ----------------------------------------------- */

int hct_netsolver_delivery(struct hct_netsolver *s, double hr, double *delivery,
			   double *ddelivery, struct hct_netsol *sol)
{
	const struct hct_network *net = s->net;
	int st;
	if (isnan(hr))
		return hct_error(HCT_EINVAL, "delivery: needs a common inflow hematocrit");
	if ((st = hct_netsolver_solve(s, hr, sol)))
		return st;
	*delivery = sol->rbc_in;
	if (!ddelivery)
		return HCT_OK;
	/* Sensitivity: J du = -dF/dhr, at the solution. */
	double *u = N_VGetArrayPointer(s->u);
	double *rhs = malloc(s->n * sizeof *rhs), *du = malloc(s->n * sizeof *du);
	if (!rhs || !du) {
		free(rhs);
		free(du);
		return hct_error(HCT_ENOMEM, "out of memory for the sensitivity");
	}
	if (!(st = lin_setup(s, u, 0, du))) {
		for (size_t r = 0; r < s->n; r++)
			rhs[r] = -du[r];
		if ((st = lin_solve(s, rhs, du, SENS_RTOL, true)))
			hct_error_prefix(st, "the sensitivity system: ");
	}
	free(rhs);
	if (st) {
		free(du);
		return st;
	}
	/* D = sum over inflow boundaries of b_i hr; b_i depends on u only at
	 * pressure boundaries. */
	const double *p = u, *dp = du, *dH = du + s->N;
	double dD = 0;
	for (size_t i = 0; i < s->N; i++) {
		const struct hct_net_node *nd = &net->node[i];
		if (nd->bc == HCT_BC_NONE)
			continue;
		double b = 0, db = 0;
		for (size_t k = net->adj_ptr[i]; k < net->adj_ptr[i + 1]; k++) {
			size_t t = net->adj[k];
			const struct hct_net_segment *g = &net->seg[t];
			double w = g->from == i ? 1 : -1;  /* out of i into the network */
			b += w * s->Q[t];
			db += w * (s->G[t] * (dp[g->from] - dp[g->to]) +
				   s->dG[t] * (p[g->from] - p[g->to]) * dH[t]);
		}
		if (nd->bc == HCT_BC_FLOW) {
			b = nd->value;
			db = 0;
		}
		if (b > 0)
			dD += b + hr * db;
	}
	free(du);
	*ddelivery = dD;
	return HCT_OK;
}

struct optctx {
	struct hct_netsolver *s;
	struct hct_netsol *sol;
	int n;
};

static int opt_fn(double x, void *params, double *fx, double *dfx)
{
	struct optctx *c = params;
	int st;
	c->n++;
	/* NLopt proposes a non-number after a non-finite value or slope. */
	if (!isfinite(x))
		return hct_error(HCT_ENOCONV, "the optimiser proposed no inflow hematocrit (not "
				 "a number) after %d network solves: the delivery or its slope was "
				 "not finite", c->n - 1);
	if ((st = hct_netsolver_delivery(c->s, x, fx, dfx, c->sol)))
		return hct_error_prefix(st, "at H_o = %.10g: ", x);
	if (!isfinite(*fx) || (dfx && !isfinite(*dfx)))
		return hct_error(HCT_ENOCONV, "at H_o = %.10g the %s of the red-cell delivery is "
				 "not finite", x, isfinite(*fx) ? "slope" : "value");
	return HCT_OK;
}

int hct_netsolver_optimum(struct hct_netsolver *s, double lo, double hi, double xtol,
			  int maxeval, struct hct_netopt *res, struct hct_netsol *sol)
{
	struct optctx c = {s, sol, 0};
	struct hct_fn fn = {opt_fn, &c};
	struct hct_max1d m;
	int st;
	if (!(lo >= 0 && hi < 1 && lo < hi))
		return hct_error(HCT_EINVAL, "optimum: inflow hematocrit interval [%g, %g] is not "
				 "inside [0, 1)", lo, hi);
	if ((st = hct_maximize_1d(&fn, lo, hi, xtol, maxeval, &m)))
		return hct_error_prefix(st, "network optimum: ");
	res->ho = m.x;
	res->delivery = m.fx;
	res->edge = m.edge;
	res->nsolve = c.n;
	/* Leave sol at the optimum. */
	double d;
	if ((st = hct_netsolver_delivery(s, m.x, &d, NULL, sol)))
		return st;
	return HCT_OK;
}
