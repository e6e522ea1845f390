/* subptc.h — pseudo-transient continuation on a subset of the unknowns of
 * a sparse nonlinear system F(u) = 0, the other unknowns held fixed
 * (nonlinear elimination: Lanzkron, Rose & Wilkes 1996; Cai & Keyes 2002).
 *
 * With R the subset (a row r of F pairs with the unknown u_r), the steps
 * are implicit Euler steps of du_R/dt = -F_R(u) on the shifted rows,
 * linearised (Kelley & Keyes 1998):
 *
 *     (J_RR + D / dt) du_R = -F_R(u),   D = diag(1 on shifted rows, else 0)
 *
 * with J_RR the block of the Jacobian on R x R, solved by sparse LU (KLU).
 * The step dt follows switched evolution relaxation on the RMS of the
 * scaled residual over R, dt <- max(dt_min, dt min(4, |F|_prev / |F|)),
 * never below dt_min: a floor keeps the relaxation moving through a
 * region where the residual must grow before it falls (a fold, a flow
 * that reverses), where plain SER would stall at a small dt.
 *
 * The caller supplies the residual and the Jacobian as callbacks that
 * need only fill the rows of R (into arrays indexed by global row, the
 * Jacobian in the values of a fixed CSR pattern).  The iterate with the
 * smallest max-norm of the scaled residual over R is the result, whether
 * or not it meets the tolerance.
 */
#ifndef HCT_SUBPTC_H
#define HCT_SUBPTC_H

#include <stdbool.h>
#include <stddef.h>
#include <sundials/sundials_types.h>

struct hct_subptc_problem {
	size_t n;                         /* rows and unknowns of the whole system */
	const sunindextype *rowptr;       /* its CSR pattern (n + 1) */
	const sunindextype *colidx;       /* (rowptr[n]) */
	const double *fscale;             /* row scales of the convergence test (n) */
	/* F_r(u) for (at least) every r in the subset, into F[r]. */
	int (*residual)(void *ctx, const double *u, double *F);
	/* dF_r/du for (at least) every row r in the subset, into the values
	 * val[] of the pattern (rows of the subset are zeroed first by the
	 * callback itself: it owns what it accumulates). */
	int (*jacobian)(void *ctx, const double *u, double *val);
	void *ctx;
};

/* What one subset keeps from one solve to the next: its pattern, KLU's
 * analysis and its last factorisation (whose pivot order the next solve
 * tries first).  Made by the first solve that is given it, for that
 * subset only; freed by hct_subptc_part_free. */
struct hct_subptc_part;

struct hct_subptc_opts {
	double dt0;      /* first step */
	double dt_min;   /* floor of the step */
	double tol;      /* max-norm of the scaled residual over the subset */
	int maxsteps;
	/* Where the subset's part is kept between solves (*keep NULL: made
	 * here), or NULL: nothing is kept. */
	struct hct_subptc_part **keep;
};

struct hct_subptc_stats {
	int steps;
	int analyses;        /* symbolic analyses (0 or 1) */
	int factorisations;  /* fresh numeric factorisations (else refactored) */
	double f0, f;    /* scaled max-norm over the subset, first and result */
	double dt;       /* the step the next one would have taken: the start
	                    of a solve from nearby */
	bool converged;
};

struct hct_subptc;

/* Workspace for problems of n unknowns and nnz pattern entries; the
 * per-subset buffers grow on demand. */
int hct_subptc_alloc(size_t n, size_t nnz, struct hct_subptc **out);
void hct_subptc_free(struct hct_subptc *w);
void hct_subptc_part_free(struct hct_subptc_part *p);

/* Solve for u[idx[0..m-1]] (distinct indices; shifted[a] marks the rows
 * that get D = 1), u updated in place to the best iterate.  Callback
 * failures are returned as they are (u then holds the best iterate so
 * far); HCT_OK otherwise, converged or not (see stats).  A kept part
 * (o->keep) must come back with the same subset: one of another size is
 * refused (HCT_EINVAL). */
int hct_subptc_solve(struct hct_subptc *w, const struct hct_subptc_problem *pb,
		     const size_t *idx, const unsigned char *shifted, size_t m, double *u,
		     const struct hct_subptc_opts *o, struct hct_subptc_stats *st);

#endif
