/* netkin.h — the network solver's KINSOL state (netkin.c): the SUNDIALS
 * vectors and Jacobian, the linear solvers (KLU, or GMRES with the block
 * preconditioner), KINSOL's Newton and Anderson fixed point, and the
 * steps the methods (netmethod.h) take on them.  Part of the network
 * solver (netsolver_impl.h); internal to src/net. */
#ifndef HCT_NETKIN_H
#define HCT_NETKIN_H

#include "net/netsolver_impl.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

struct hct_netkin {
	SUNContext ctx;
	void *kmem, *kfp;            /* KINSOL: Newton, fixed point */
	N_Vector u;                  /* n: the iterate (p, H) */
	N_Vector uscale, fscale;     /* n: scales of the unknowns and residuals */
	N_Vector constr;             /* n: H >= 0 or nothing */
	N_Vector h, hscale;          /* S: the fixed point's iterate and scale */
	N_Vector gx, gb;             /* n: GMRES's solution and right-hand side */
	SUNMatrix J;                 /* the Jacobian, in s's pattern */
	SUNLinearSolver LSK, LSG, LSP;  /* KLU; GMRES in Newton, GMRES alone */
	bool use_gmres;              /* GMRES with the block preconditioner (else KLU) */
	long lin_iters;              /* GMRES's iterations outside Newton */
	char kinmsg[512];            /* KINSOL's last message */
	int last_flag;               /* the return flag of the last KINSol of a solve */
	bool have_flag;              /* a KINSol ran in this solve */
};

/* s->kin (set here, before the callbacks, which reach it through s) for
 * the solver s, whose pattern and options are set, with GMRES (s->prec
 * then set before a solve) or KLU; HCT_ENOMEM with a message. */
int hct_netkin_alloc(struct hct_netsolver *s, bool use_gmres, struct hct_netkin **out);
void hct_netkin_free(struct hct_netkin *k);

/* The Jacobian at u (values into J) and its linear solver, with shift
 * on the hematocrit diagonal: KLU factors it, GMRES sets up the
 * preconditioner; dF/dhr into dhr (may be NULL). */
int hct_netkin_lin_setup(struct hct_netsolver *s, const double *u, double shift, double *dhr);
/* x = (J + shift)^-1 b after hct_netkin_lin_setup; GMRES to relative
 * tolerance rtol of the scaled residual (strict: or fail, else a solve
 * that only reduces the residual is accepted). */
int hct_netkin_lin_solve(struct hct_netsolver *s, const double *b, double *x, double rtol,
			 bool strict);
/* Newton's constraint H >= 0 on or off. */
int hct_netkin_constraints(struct hct_netsolver *s, bool on);

/* The initial guess into u: the linear flow problem at a uniform
 * hematocrit (hr, or the mean of the boundaries'), then two steps of the
 * fixed point. */
int hct_netkin_initial_guess(struct hct_netsolver *s);
/* The scales at u (flows current): pressures by their range, node
 * residuals by the node's throughput (floored at 1e-9 of the largest
 * flow); s->pscale, s->qscale. */
void hct_netkin_scales(struct hct_netsolver *s);
/* The flows at the iterate u. */
int hct_netkin_eval_flows(struct hct_netsolver *s);
/* Max-norm of the scaled residual at u; its row in *where. */
int hct_netkin_residual_norm(struct hct_netsolver *s, double *norm, size_t *where);
/* KINSOL's Newton from u, its counts added to sol, its flag in *flag;
 * a failure inside a callback returned. */
int hct_netkin_newton(struct hct_netsolver *s, struct hct_netsol *sol, int *flag);
/* Newton at the current lambda to tol in at most maxiter iterations,
 * with scales from the start; *ok when the scaled residual is below tol.
 * A domain error or a singular system is no error, only not ok. */
int hct_netkin_newton_ok(struct hct_netsolver *s, struct hct_netsol *sol, double tol,
			 long maxiter, bool *ok);
/* KINSOL's Anderson fixed point from the hematocrits of u, with the
 * local relaxation of its stalls (s->relax); the result into u with its
 * pressures, counts added to sol, KINSOL's flag in *flag. */
int hct_netkin_fixed_point(struct hct_netsolver *s, struct hct_netsol *sol, int *flag);

#endif
