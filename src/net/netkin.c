/* netkin.c — the network solver's KINSOL state (netkin.h): the SUNDIALS
 * vectors, the Jacobian and its linear solvers (KLU, or GMRES with the
 * block preconditioner of netprec.h), KINSOL's Newton and its Anderson
 * fixed point with their callbacks, and the steps every method takes on
 * them: the initial guess, the scales, the residual's norm, a Newton
 * solve, a run of the fixed point.
 *
 * KINSOL sees the residuals scaled (hct_netkin_scales): node rows by
 * 1/throughput of the node in the initial guess, so that the tolerance
 * is a relative conservation error, pressures by 1/(pressure range).
 */
#include "net/netkin.h"
#include "net/netprec.h"
#include "net/netrelax.h"
#include "net/netrules.h"
#include "net/netsweep.h"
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

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Above this many unknowns KLU orders by nested dissection, below by AMD:
 * on small networks METIS costs more than it saves (the crossover is
 * near 5e3 unknowns). */
#define KLU_ND_UNKNOWNS 8000

static int gm_atimes(void *data, N_Vector v, N_Vector z)
{
	struct hct_netsolver *s = data;
	hct_netprec_jtimes(s->prec, s, SUNSparseMatrix_Data(s->kin->J), N_VGetArrayPointer(v),
			   N_VGetArrayPointer(z));
	return 0;
}

static int gm_psolve(void *data, N_Vector r, N_Vector z, realtype tol, int lr)
{
	struct hct_netsolver *s = data;
	int st = hct_netprec_solve(s->prec, s, SUNSparseMatrix_Data(s->kin->J), N_VGetArrayPointer(r),
				   N_VGetArrayPointer(z));
	if (st && !s->status)
		s->status = st;
	return st ? -1 : 0;
}

/* GMRES iterations of one solve, and restarts. */
#define GM_MAXL 60
#define GM_RESTARTS 4

/* x = (J + shift)^-1 b to a relative tolerance rtol of the scaled
 * residual, with J, the preconditioner (hct_netprec_setup) and the scales
 * current.  A solve that only reduces the residual is accepted (an
 * inexact step); none at all is an error. */
static int gm_solve(struct hct_netsolver *s, const double *b, double *x, double rtol,
		    bool strict)
{
	const double *fs = N_VGetArrayPointer(s->kin->fscale);
	double *bv = N_VGetArrayPointer(s->kin->gb), *xv = N_VGetArrayPointer(s->kin->gx), bn = 0;
	for (size_t r = 0; r < s->n; r++) {
		bv[r] = b[r];
		xv[r] = 0;
		bn += b[r] * fs[r] * b[r] * fs[r];
	}
	s->status = HCT_OK;
	int f = SUNLinSolSolve(s->kin->LSP, NULL, s->kin->gx, s->kin->gb, rtol * sqrt(bn));
	s->kin->lin_iters += SUNLinSolNumIters(s->kin->LSP);
	if (s->status)
		return s->status;
	if (f != SUNLS_SUCCESS && (strict || f != SUNLS_RES_REDUCED))
		return hct_error(HCT_ENOCONV, "GMRES did not reach relative residual %g in %d "
				 "iterations (SUNDIALS flag %d)", rtol, GM_MAXL * (GM_RESTARTS + 1), f);
	memcpy(x, xv, s->n * sizeof *x);
	return HCT_OK;
}

/* The Jacobian at u (values into s->kin->J) and its linear solver, with shift
 * on the hematocrit diagonal: KLU factors it, GMRES sets up P. */
int hct_netkin_lin_setup(struct hct_netsolver *s, const double *u, double shift, double *dhr)
{
	int st;
	double *val = SUNSparseMatrix_Data(s->kin->J);
	memcpy(SUNSparseMatrix_IndexPointers(s->kin->J), s->rowptr, (s->n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(s->kin->J), s->colidx, s->nnz * sizeof *s->colidx);
	if ((st = hct_netrules_jacobian(s, u, val, dhr)))
		return st;
	if (s->kin->use_gmres)
		return hct_netprec_setup(s->prec, s, u, shift);
	if (shift != 0)
		for (size_t r = s->N; r < s->n; r++)
			*hct_netrules_jpos(s, val, r, r) += shift;
	if (SUNLinSolSetup(s->kin->LSK, s->kin->J))
		return hct_error(HCT_EUNSTABLE, "the Jacobian is singular (KLU)");
	return HCT_OK;
}

/* x = (J + shift)^-1 b after hct_netkin_lin_setup; GMRES to relative tolerance rtol
 * (strict: or fail). */
int hct_netkin_lin_solve(struct hct_netsolver *s, const double *b, double *x, double rtol,
		     bool strict)
{
	if (s->kin->use_gmres)
		return gm_solve(s, b, x, rtol, strict);
	N_Vector xv = N_VMake_Serial((sunindextype)s->n, x, s->kin->ctx);
	N_Vector bv = N_VMake_Serial((sunindextype)s->n, (double *)b, s->kin->ctx);
	int f = !xv || !bv ? -1 : SUNLinSolSolve(s->kin->LSK, s->kin->J, xv, bv, 0);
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

/* opts.progress at the first evaluation after an iteration of KINSOL
 * (kmem's iteration count grown since the last): read-only calls. */
static void kin_progress(struct hct_netsolver *s, void *kmem)
{
	long nni = 0;
	double fnorm = 0;
	if (!s->o.progress)
		return;
	KINGetNumNonlinSolvIters(kmem, &nni);
	if (nni <= s->prog_nni)
		return;
	s->prog_nni = nni;
	KINGetFuncNorm(kmem, &fnorm);
	const struct hct_netprogress p = {s->prog_method ? s->prog_method : "newton",
					  ++s->prog_iter, fnorm};
	s->o.progress(s->o.progress_ctx, &p);
}

static int kin_fn(N_Vector u, N_Vector f, void *data)
{
	struct hct_netsolver *s = data;
	kin_progress(s, s->kin->kmem);
	return hct_netsolver_cb_status(s, hct_netrules_residual(s, N_VGetArrayPointer(u), N_VGetArrayPointer(f)));
}

static int kin_jac(N_Vector u, N_Vector fu, SUNMatrix J, void *data, N_Vector t1, N_Vector t2)
{
	struct hct_netsolver *s = data;
	memcpy(SUNSparseMatrix_IndexPointers(J), s->rowptr, (s->n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(J), s->colidx, s->nnz * sizeof *s->colidx);
	return hct_netsolver_cb_status(s, hct_netrules_jacobian(s, N_VGetArrayPointer(u), SUNSparseMatrix_Data(J),
						   NULL));
}

static int kin_psetup(N_Vector u, N_Vector us, N_Vector f, N_Vector fs, void *data)
{
	struct hct_netsolver *s = data;
	return hct_netsolver_cb_status(s, hct_netkin_lin_setup(s, N_VGetArrayPointer(u), 0, NULL));
}

static int kin_psolve(N_Vector u, N_Vector us, N_Vector f, N_Vector fs, N_Vector v, void *data)
{
	struct hct_netsolver *s = data;
	double *x = N_VGetArrayPointer(v);
	return hct_netsolver_cb_status(s, hct_netprec_solve(s->prec, s, SUNSparseMatrix_Data(s->kin->J),
							    x, x));
}

static int kin_jtimes(N_Vector v, N_Vector jv, N_Vector u, booleantype *new_u, void *data)
{
	struct hct_netsolver *s = data;
	hct_netprec_jtimes(s->prec, s, SUNSparseMatrix_Data(s->kin->J), N_VGetArrayPointer(v),
			   N_VGetArrayPointer(jv));
	return 0;
}


/* Fixed point on the hematocrits: the linear flow problem at the
 * viscosities of H, then one ordered sweep of the rules. */
static int kin_fp(N_Vector hv, N_Vector gv, void *data)
{
	struct hct_netsolver *s = data;
	const double *H = N_VGetArrayPointer(hv);
	double *g = N_VGetArrayPointer(gv), *u = N_VGetArrayPointer(s->kin->u);
	int st;
	kin_progress(s, s->kin->kfp);
	s->fp_evals++;
	if ((st = hct_netrules_solve_pressure(s, H, u, true)))
		return hct_netsolver_cb_status(s, st);
	/* solve_pressure left the conductances of H in s->G: the sweep needs
	 * only the flows, not the law again (a tenth of an iteration). */
	for (size_t k = 0; k < s->S; k++)
		s->Q[k] = s->G[k] * (u[s->net->seg[k].from] - u[s->net->seg[k].to]);
	memcpy(g, H, s->S * sizeof *g);
	const double *fs = N_VGetArrayPointer(s->kin->fscale);
	bool stop = false;
	if ((st = hct_netsweep_sweep(s, u, g)) ||
	    (hct_netrelax_active(s->relax) && (st = hct_netrelax_eliminate(s, fs, H, u, g))) ||
	    (s->relax && (st = hct_netrelax_watch(s, H, g, &stop))))
		return hct_netsolver_cb_status(s, st);
	return stop ? -1 : 0;  /* stalled: the relaxation takes over */
}

static void kin_err(int code, const char *module, const char *function, char *msg, void *data)
{
	struct hct_netsolver *s = data;
	if (code < 0 || !s->kin->kinmsg[0])
		snprintf(s->kin->kinmsg, sizeof s->kin->kinmsg, "%s: %s", function, msg);
}

/* H >= 0 on (a copy in KINSOL) or off (all entries 0: no constraint;
 * KINSOL 6.4 double-frees after KINSetConstraints(NULL)). */
int hct_netkin_constraints(struct hct_netsolver *s, bool on)
{
	double *cv = N_VGetArrayPointer(s->kin->constr);
	for (size_t i = 0; i < s->n; i++)
		cv[i] = on && i >= s->N ? 1 : 0;
	return KINSetConstraints(s->kin->kmem, s->kin->constr);
}



/* ---- allocation ------------------------------------------------------------ */

/* Contract in netkin.h. */
void hct_netkin_free(struct hct_netkin *k)
{
	if (!k)
		return;
	if (k->kmem)
		KINFree(&k->kmem);
	if (k->kfp)
		KINFree(&k->kfp);
	if (k->LSK)
		SUNLinSolFree(k->LSK);
	if (k->LSG)
		SUNLinSolFree(k->LSG);
	if (k->LSP)
		SUNLinSolFree(k->LSP);
	if (k->J)
		SUNMatDestroy(k->J);
	N_Vector *vs[] = {&k->u, &k->uscale, &k->fscale, &k->constr,
			  &k->h, &k->hscale, &k->gx,     &k->gb};
	for (size_t q = 0; q < sizeof vs / sizeof *vs; q++)
		if (*vs[q])
			N_VDestroy(*vs[q]);
	if (k->ctx)
		SUNContext_Free(&k->ctx);
	free(k);
}

/* Contract in netkin.h. */
int hct_netkin_alloc(struct hct_netsolver *s, bool use_gmres, struct hct_netkin **out)
{
	const struct hct_netsolve_opts *o = &s->o;
	const size_t n = s->n, S = s->S;
	struct hct_netkin *k = calloc(1, sizeof *k);
	int st;
	*out = NULL;
	if (!k)
		return hct_error(HCT_ENOMEM, "out of memory for the network solver");
	/* s->kin before the callbacks are attached: they reach it through s */
	s->kin = k;
	k->use_gmres = use_gmres;
	if (SUNContext_Create(NULL, &k->ctx)) {
		st = hct_error(HCT_ENOMEM, "SUNDIALS: no context");
		goto fail;
	}
	k->u = N_VNew_Serial((sunindextype)n, k->ctx);
	k->uscale = N_VNew_Serial((sunindextype)n, k->ctx);
	k->fscale = N_VNew_Serial((sunindextype)n, k->ctx);
	k->gx = N_VNew_Serial((sunindextype)n, k->ctx);
	k->gb = N_VNew_Serial((sunindextype)n, k->ctx);
	k->constr = N_VNew_Serial((sunindextype)n, k->ctx);
	k->h = N_VNew_Serial((sunindextype)S, k->ctx);
	k->hscale = N_VNew_Serial((sunindextype)S, k->ctx);
	k->J = SUNSparseMatrix((sunindextype)n, (sunindextype)n, (sunindextype)s->nnz, CSR_MAT,
			       k->ctx);
	if (!k->u || !k->uscale || !k->fscale || !k->gx || !k->gb || !k->constr || !k->h ||
	    !k->hscale || !k->J) {
		st = hct_error(HCT_ENOMEM, "out of memory for SUNDIALS vectors (%zu unknowns, "
			       "%zu Jacobian entries)", n, s->nnz);
		goto fail;
	}
	memcpy(SUNSparseMatrix_IndexPointers(k->J), s->rowptr, (n + 1) * sizeof *s->rowptr);
	memcpy(SUNSparseMatrix_IndexValues(k->J), s->colidx, s->nnz * sizeof *s->colidx);
	if (use_gmres) {
		/* Right-preconditioned GMRES iterates on S1 J P^-1 S2^-1: its
		 * Krylov vectors are residuals, so both scales are the residuals'
		 * (as KINSOL sets them for LSG).  With the unknowns' scale as S2
		 * the operator is near diag(fscale/uscale), which spans four
		 * decades on networks with flow boundaries (node throughputs
		 * far apart), however good P is. */
		k->LSG = SUNLinSol_SPGMR(k->u, SUN_PREC_RIGHT, GM_MAXL, k->ctx);
		k->LSP = SUNLinSol_SPGMR(k->u, SUN_PREC_RIGHT, GM_MAXL, k->ctx);
		if (k->LSG && k->LSP &&
		    (SUNLinSol_SPGMRSetMaxRestarts(k->LSG, GM_RESTARTS) ||
		     SUNLinSol_SPGMRSetMaxRestarts(k->LSP, GM_RESTARTS) ||
		     SUNLinSolSetATimes(k->LSP, s, gm_atimes) ||
		     SUNLinSolSetPreconditioner(k->LSP, s, NULL, gm_psolve) ||
		     SUNLinSolSetScalingVectors(k->LSP, k->fscale, k->fscale) ||
		     SUNLinSolInitialize(k->LSP))) {
			st = hct_error(HCT_ENOMEM, "SUNDIALS: cannot set up GMRES");
			goto fail;
		}
	} else if ((k->LSK = SUNLinSol_KLU(k->u, k->J, k->ctx))) {
		/* AMD halves the fill and the time of KLU's default COLAMD on
		 * honeycombs; nested dissection (klu_nd_order) does better above
		 * KLU_ND_UNKNOWNS */
		SUNLinSol_KLUSetOrdering(k->LSK, 0);
		if (n > KLU_ND_UNKNOWNS) {
			klu_l_common *kc = SUNLinSol_KLUGetCommon(k->LSK);
			kc->ordering = 3;
			kc->user_order = klu_nd_order;
		}
	}
	if (use_gmres ? !k->LSG || !k->LSP : !k->LSK) {
		st = hct_error(HCT_ENOMEM, "SUNDIALS: no linear solver");
		goto fail;
	}
	/* Newton.  The H >= 0 constraint is set for the first attempt only
	 * (netmethod.c): it keeps Newton out of the non-physical region (on a
	 * 1e3-segment honeycomb: 10 iterations with it, none converging
	 * without), but plasma-skimmed segments sit at H = 0 and the
	 * constraint cuts every step that would move one below to nothing, so
	 * on larger meshes that attempt stops at once; every later Newton runs
	 * without it, on the law continued below 0 (hct_netrules_seg_law); a
	 * solution is non-negative by itself. */
	if (!(k->kmem = KINCreate(k->ctx)) || KINInit(k->kmem, kin_fn, k->u) ||
	    KINSetUserData(k->kmem, s) || KINSetErrHandlerFn(k->kmem, kin_err, s) ||
	    hct_netkin_constraints(s, false) || KINSetFuncNormTol(k->kmem, o->tol) ||
	    KINSetScaledStepTol(k->kmem, o->tol * 1e-3) ||
	    KINSetNumMaxIters(k->kmem, o->maxiter)) {
		st = hct_error(HCT_ENOMEM, "KINSOL: cannot set up the Newton solver");
		goto fail;
	}
	if (!use_gmres) {
		if (KINSetLinearSolver(k->kmem, k->LSK, k->J) || KINSetJacFn(k->kmem, kin_jac) ||
		    KINSetMaxSetupCalls(k->kmem, 1)) {
			st = hct_error(HCT_ENOMEM, "KINSOL: cannot attach KLU");
			goto fail;
		}
	} else if (KINSetLinearSolver(k->kmem, k->LSG, NULL) ||
		   KINSetPreconditioner(k->kmem, kin_psetup, kin_psolve) ||
		   KINSetJacTimesVecFn(k->kmem, kin_jtimes) || KINSetMaxSetupCalls(k->kmem, 1)) {
		st = hct_error(HCT_ENOMEM, "KINSOL: cannot attach GMRES");
		goto fail;
	}
	/* Fixed point with Anderson acceleration (KINSetMAA before KINInit).
	 * Automatic depth: 5, and 2 above HCT_NETSOLVER_LARGE.  Deep histories
	 * can mix iterates from either side of the switches (cut-offs, flow
	 * reversals) and stall: on the largest honeycombs only depth 2
	 * converged, on smaller ones depth 5 costs fewer iterations. */
	long maa = o->maa >= 0 ? o->maa : n > HCT_NETSOLVER_LARGE ? 2 : 5;
	if (!(k->kfp = KINCreate(k->ctx)) || KINSetMAA(k->kfp, maa) ||
	    KINInit(k->kfp, kin_fp, k->h) || KINSetUserData(k->kfp, s) ||
	    KINSetErrHandlerFn(k->kfp, kin_err, s) || KINSetFuncNormTol(k->kfp, o->tol) ||
	    KINSetNumMaxIters(k->kfp, o->fp_maxiter)) {
		st = hct_error(HCT_ENOMEM, "KINSOL: cannot set up the fixed-point solver");
		goto fail;
	}
	*out = k;
	return HCT_OK;
fail:
	s->kin = NULL;
	hct_netkin_free(k);
	return st;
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

int hct_netkin_initial_guess(struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	double *u = N_VGetArrayPointer(s->kin->u), h0 = 0, w = 0;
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
	if ((st = hct_netrules_solve_pressure(s, u + s->N, u, false)) ||
	    (st = hct_netrules_eval_flows(s, u, u + s->N)))
		return st;
	/* Hematocrits consistent with these flows, then the flows of those
	 * hematocrits: two steps of the fixed point. */
	for (int pass = 0; pass < 2; pass++)
		if ((st = hct_netsweep_sweep(s, u, u + s->N)) ||
		    (st = hct_netrules_solve_pressure(s, u + s->N, u, false)) ||
		    (st = hct_netrules_eval_flows(s, u, u + s->N)))
			return st;
	return HCT_OK;
}

/* Scales: pressures by their range, node residuals by the node's
 * throughput (floored at 1e-9 of the largest flow). */
void hct_netkin_scales(struct hct_netsolver *s)
{
	double *u = N_VGetArrayPointer(s->kin->u), *us = N_VGetArrayPointer(s->kin->uscale),
	       *fs = N_VGetArrayPointer(s->kin->fscale), *hs = N_VGetArrayPointer(s->kin->hscale);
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

/* Max-norm of the scaled residual at s->kin->u; its row in *where. */
int hct_netkin_residual_norm(struct hct_netsolver *s, double *norm, size_t *where)
{
	double *u = N_VGetArrayPointer(s->kin->u), *fs = N_VGetArrayPointer(s->kin->fscale);
	double *F = s->sens;  /* scratch */
	int st = hct_netrules_residual(s, u, F);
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

int hct_netkin_newton(struct hct_netsolver *s, struct hct_netsol *sol, int *flag)
{
	long nni = 0, nfe = 0, nje = 0, nli = 0, nbt = 0;
	s->status = HCT_OK;
	s->prog_nni = 0;
	*flag = KINSol(s->kin->kmem, s->kin->u, KIN_LINESEARCH, s->kin->uscale, s->kin->fscale);
	s->kin->last_flag = *flag;
	s->kin->have_flag = true;
	KINGetNumNonlinSolvIters(s->kin->kmem, &nni);
	KINGetNumFuncEvals(s->kin->kmem, &nfe);
	KINGetNumBacktrackOps(s->kin->kmem, &nbt);
	KINGetNumLinIters(s->kin->kmem, &nli);
	if (!s->kin->use_gmres)
		KINGetNumJacEvals(s->kin->kmem, &nje);
	else
		KINGetNumPrecEvals(s->kin->kmem, &nje);
	sol->newton_iters += nni;
	sol->fevals += nfe;
	sol->jevals += nje;
	sol->lin_iters += nli;
	sol->backtracks += nbt;
	return s->status;
}

int hct_netkin_fixed_point(struct hct_netsolver *s, struct hct_netsol *sol, int *flag)
{
	long nni = 0;
	double *u = N_VGetArrayPointer(s->kin->u);
	int st = HCT_OK;
	s->status = HCT_OK;
	memcpy(N_VGetArrayPointer(s->kin->h), u + s->N, s->S * sizeof *u);
	s->fp_evals = 0;
	const long f0 = s->factorisations, c0 = s->cg_iters;
	struct hct_netrelax *rx = s->relax;
	const long r0 = rx ? rx->relax_solves : 0, rs0 = rx ? rx->relax_steps : 0,
		   rc0 = rx ? rx->relax_converged : 0;
	long left = s->o.fp_maxiter;
	for (;;) {
		if (rx)
			hct_netrelax_watch_start(rx);
		KINSetNumMaxIters(s->kin->kfp, left);
		s->prog_nni = 0;
		*flag = KINSol(s->kin->kfp, s->kin->h, KIN_FP, s->kin->hscale, s->kin->hscale);
		s->kin->last_flag = *flag;
		s->kin->have_flag = true;
		KINGetNumNonlinSolvIters(s->kin->kfp, &nni);
		sol->fp_iters += nni;
		left -= nni;
		if (!rx || !rx->stalled || s->status)
			break;
		s->kin->kinmsg[0] = 0;  /* KINSOL's note of the stop we asked for */
		if ((st = hct_netrelax_run(s, N_VGetArrayPointer(s->kin->fscale), u,
					   N_VGetArrayPointer(s->kin->h))))
			break;
		if (left <= 0) {
			*flag = KIN_MAXITER_REACHED;
			break;
		}
	}
	KINSetNumMaxIters(s->kin->kfp, s->o.fp_maxiter);
	if (rx) {
		sol->relax_solves += rx->relax_solves - r0;
		sol->relax_steps += rx->relax_steps - rs0;
		sol->relax_converged += rx->relax_converged - rc0;
	}
	sol->fp_factorisations += s->factorisations - f0;
	sol->fp_cg_iters += s->cg_iters - c0;
	if (st)
		return st;
	sol->fevals += s->fp_evals;
	sol->used_fp = true;
	if (s->status)
		return s->status;
	memcpy(u + s->N, N_VGetArrayPointer(s->kin->h), s->S * sizeof *u);
	/* Anderson's iterate is a combination of rule outputs with
	 * coefficients of either sign: a hematocrit of zero may come back as
	 * -1e-15.  Project onto H >= 0 (the residual is checked after). */
	for (size_t k = 0; k < s->S; k++)
		if (u[s->N + k] < 0)
			u[s->N + k] = 0;
	if ((st = hct_netrules_solve_pressure(s, u + s->N, u, false)))
		return st;
	return HCT_OK;
}

/* Newton at the current lambda; ok when the scaled residual (with scales
 * from the starting point) is below tol. */
int hct_netkin_newton_ok(struct hct_netsolver *s, struct hct_netsol *sol, double tol, long maxiter,
		     bool *ok)
{
	double norm;
	size_t where;
	int st, flag;
	double *u = N_VGetArrayPointer(s->kin->u);
	*ok = false;
	if ((st = hct_netrules_eval_flows(s, u, u + s->N)))
		return st;
	hct_netkin_scales(s);
	KINSetFuncNormTol(s->kin->kmem, tol);
	KINSetNumMaxIters(s->kin->kmem, maxiter);
	st = hct_netkin_newton(s, sol, &flag);
	KINSetFuncNormTol(s->kin->kmem, s->o.tol);
	KINSetNumMaxIters(s->kin->kmem, s->o.maxiter);
	if (st == HCT_EDOMAIN || st == HCT_EUNSTABLE)
		return HCT_OK;
	if (st)
		return st;
	/* The tolerance is ours, on the max-norm: a line search that finds
	 * no step from an iterate that meets it (KINSOL accepts a start only
	 * at a hundredth of its tolerance: a solve from the solution at an
	 * H_r a few ulps away, in the optimum's refinement) has converged. */
	st = hct_netkin_residual_norm(s, &norm, &where);
	if (st && flag < 0)
		return HCT_OK;  /* a failed Newton's iterate the rules reject */
	if (!st && norm <= tol)
		*ok = true;
	return st;
}

/* The flows at the current iterate s->kin->u. */
int hct_netkin_eval_flows(struct hct_netsolver *s)
{
	double *u = N_VGetArrayPointer(s->kin->u);
	return hct_netrules_eval_flows(s, u, u + s->N);
}

