/* network_solve.c — the network flow solver of network_solve.h: the
 * core's alloc and free, the automatic method that chains the methods,
 * the solution and its balances, the plasma reference, the delivery with
 * its sensitivity, and the optimum (the method: hct-network(1),
 * "Solver").  The parts it owns and the files they are in:
 * netsolver_impl.h.
 *
 * Units inside: pressures and flows in the network's units, lengths in
 * µm, plasma viscosity in Pa s.  The plasma conductance of a segment,
 *     c = pi D^4 / (128 mu_pl L)  [m^3/(s Pa)] x pressure_unit / flow_unit,
 * times Q_T/Q_0 = 1/eta_app of the law gives its conductance G(H).
 *
 * Unknown vector u = (p_0 .. p_{N-1}, H_0 .. H_{S-1}).  Residuals:
 *     F_i   = sum_in Q - sum_out Q + q_i   (or p_i - P_i at pressure nodes)
 *     F_N+s = H_s - rule_u(s)
 * Jacobian: each node rule's gradient over its node's local variables
 * (netrules.c) chained to the global unknowns through
 *     d|Q_t| = sgn(Q_t) [G_t (dp_a - dp_b) + G_t'(H_t) (p_a - p_b) dH_t].
 */
#include "net/netsolver_impl.h"
#include "net/netkin.h"
#include "net/netlevels.h"
#include "net/netmethod.h"
#include "net/netprec.h"
#include "net/netrelax.h"
#include "net/netrules.h"
#include "net/netsweep.h"
#include "net/segment.h"
#include "core/solve.h"
#include "core/status.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* GMRES: relative tolerance of the sensitivity solve (the derivative of
 * the delivery that the optimiser uses). */
#define SENS_RTOL 1e-10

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
		.method = {NULL},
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
	return hct_netmethod_check(o);
}

/* ---- allocation ------------------------------------------------------------ */

void hct_netsolver_free(struct hct_netsolver *s)
{
	if (!s)
		return;
	hct_netkin_free(s->kin);
	hct_netrelax_free(s);
	hct_netprec_free(s->prec);
	hct_netlevels_free(s->lev);
	hct_netrules_ws_free(s);
	hct_laplace_free(s->lap);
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
	free(s->nb);
	free(s->npbc);
	free(s->order);
	free(s->sens);
	free(s->p_out);
	free(s->q_out);
	free(s->hd_out);
	free(s->ht_out);
	free(s->eta_out);
	free(s);
}

/* Contract in network_solve.h. */
int hct_netsolve_check_segment(const struct hct_network *net, const struct hct_netsolve_opts *o,
			       size_t k, double *hcap)
{
	const struct hct_net_segment *g = &net->seg[k];
	const double D = g->d, dlaw = D * hct_segment_mcv_factor(o->mcv);
	const double dmin_ps = hct_phasesep_dmin(o->phasesep);
	struct hct_interval iv;
	int st;
	if ((st = hct_law_domain(&o->law, dlaw, NULL, &iv)) == HCT_OK &&
	    o->law.type->var == HCT_VAR_HT) {
		/* the H_d interval of a H_t law */
		struct hct_vessel v;
		st = o->law.type->eval(o->law.params, dlaw, hct_interval_top(&iv), &v);
		iv.hi = v.hd;
		iv.hi_open = false;
	}
	if (st)
		return hct_error_prefix(st, "segment %ld: diameter %g um (%g um in the law) "
					"is not admissible: ", g->id, D, dlaw);
	if (D <= dmin_ps)
		return hct_error(HCT_EINVAL, "segment %ld: diameter %g um is below the %g um "
				 "the %s phase-separation law needs", g->id, D, dmin_ps,
				 hct_phasesep_name(o->phasesep));
	if (hcap)
		*hcap = fmin(o->hd_cap, hct_interval_top(&iv));
	return HCT_OK;
}

/* Per segment: the plasma conductance, the law's diameter and its
 * hematocrit cap, checked against the law's and the phase separation's
 * domains; and the law's diameter-only part once per segment, a third of
 * the law's cost in the fixed point (1e5-segment honeycomb, in vivo
 * 1994). */
static int segment_data(struct hct_netsolver *s)
{
	const struct hct_network *net = s->net;
	const struct hct_netsolve_opts *o = &s->o;
	const double fmcv = hct_segment_mcv_factor(o->mcv), mu = o->plasma_visc * 1e-3;
	int st;
	for (size_t k = 0; k < s->S; k++) {
		const struct hct_net_segment *g = &net->seg[k];
		double D = g->d;
		s->dlaw[k] = D * fmcv;
		/* pi D^4/(128 mu L): µm^3 -> m^3 is 1e-18. */
		s->c[k] = PI * D * D * D * D / (128 * mu * g->l) * 1e-18 * net->pressure_unit /
			  net->flow_unit;
		if ((st = hct_netsolve_check_segment(net, o, k, &s->hcap[k])))
			return st;
	}
	if (!(o->law.type->prepare && o->law.type->eval_aux && o->law.type->var == HCT_VAR_HD))
		return HCT_OK;
	if (!(s->aux = malloc((s->S ? s->S : 1) * HCT_LAW_AUX * sizeof *s->aux)))
		return hct_error(HCT_ENOMEM, "out of memory for the network solver");
	for (size_t k = 0; k < s->S; k++)
		if ((st = o->law.type->prepare(o->law.params, s->dlaw[k], s->aux + k * HCT_LAW_AUX)))
			return hct_error_prefix(st, "segment %ld: ", net->seg[k].id);
	return HCT_OK;
}

/* Contract in network_solve.h. */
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
	s->maxK = 2 * net->maxdeg + 1;
	const size_t S = s->S, N = s->N, n = s->n;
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
	s->order = malloc(N * sizeof *s->order);
	s->nb = malloc(N * sizeof *s->nb);
	s->npbc = malloc(N * sizeof *s->npbc);
	const bool use_gmres = o->linsol == HCT_NETSOLVE_GMRES ||
			       (o->linsol == HCT_NETSOLVE_LSAUTO && n > HCT_NETSOLVER_LARGE);
	if (!s->c || !s->dlaw || !s->hcap || !s->G || !s->dG || !s->Q || !s->Ht || !s->sens ||
	    !s->p_out || !s->q_out || !s->hd_out || !s->ht_out || !s->eta_out || !s->order ||
	    !s->nb || !s->npbc || hct_netrules_ws_alloc(s, o->threads) ||
	    (s->nws > 1 && hct_netlevels_alloc(N, S, &s->lev)) ||
	    (use_gmres && hct_netprec_alloc(net, n, &s->prec)) ||
	    (o->relax_radius > 0 && o->phasesep != HCT_PHASESEP_NONE &&
	     hct_netrelax_alloc(s, &s->relax))) {
		st = hct_error(HCT_ENOMEM, "out of memory for the network solver (%zu unknowns)", n);
		goto fail;
	}
	for (size_t i = 0; i < N; i++)
		s->order[i] = (struct pkey){0, i};  /* hct_netsweep_order() reorders it */
	if ((st = segment_data(s)) || (st = hct_netrules_pattern(s)) ||
	    (st = hct_laplace_alloc(net, &s->lap)) || (st = hct_netkin_alloc(s, use_gmres, &s->kin)))
		goto fail;
	*out = s;
	return HCT_OK;
fail:
	hct_netsolver_free(s);
	return st;
}

/* ---- solve ----------------------------------------------------------------- */

static int fill_solution(struct hct_netsolver *s, struct hct_netsol *sol)
{
	const struct hct_network *net = s->net;
	double *u = N_VGetArrayPointer(s->kin->u);
	const double *p = u, *H = u + s->N;
	int st;
	/* A plasma-skimmed segment's hematocrit is zero to the tolerance of
	 * its (absolute) row: Newton may leave it at -1e-38 (seen after the
	 * fixed point's hand-over on a 1e4-segment mesh). */
	for (size_t k = 0; k < s->S; k++)
		if (u[s->N + k] < 0 && u[s->N + k] >= -s->o.tol)
			u[s->N + k] = 0;
	if ((st = hct_netrules_eval_flows(s, p, H)))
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

static int no_convergence(struct hct_netsolver *s, const struct hct_netsol *sol)
{
	double norm;
	size_t r;
	int st = hct_netkin_residual_norm(s, &norm, &r);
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
	/* the flag of the last KINSOL solve, which need not be the method
	 * that failed last (pseudo-transient steps are not KINSOL's) */
	char *fname = s->kin->have_flag ? KINGetReturnFlagName(s->kin->last_flag) : NULL;
	st = hct_error(HCT_ENOCONV, "the network solve did not converge (%ld Newton, %ld "
		       "fixed-point iterations, %ld pseudo-transient, %ld continuation steps; "
		       "last KINSOL flag %s): largest scaled residual %.3g > %g at %s %ld (%s)%s%s",
		       sol->newton_iters, sol->fp_iters, sol->ptc_iters, sol->continuation_steps,
		       s->kin->have_flag ? (fname ? fname : "?") : "none (no KINSOL solve)", norm,
		       s->o.tol, r < s->N ? "node" : "segment", id,
		       what, s->kin->kinmsg[0] ? "; KINSOL: " : "", s->kin->kinmsg);
	free(fname);
	return st;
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
	s->kin->kinmsg[0] = 0;
	s->kin->have_flag = false;
	s->status = HCT_OK;
	const long sw0 = s->sweeps, ps0 = s->par_sweeps;
	if (s->relax)
		hct_netrelax_reset(s);
	/* Nothing drives a flow: zero flow is exact, and the red-cell balances
	 * (0 = 0) leave every Jacobian singular (the rat mesentery with every
	 * boundary at 30 mmHg: no convergence).  The boundaries' pressure
	 * everywhere, and the hematocrit the node rules give a segment
	 * without flow: zero. */
	double p0;
	if (hct_network_no_drive(net, &p0)) {
		double *u = N_VGetArrayPointer(s->kin->u);
		for (size_t i = 0; i < s->N; i++)
			u[i] = p0;
		for (size_t k = 0; k < s->S; k++)
			u[s->N + k] = 0;
		if ((st = hct_netkin_eval_flows(s)))
			return st;
		hct_netkin_scales(s);
		if ((st = hct_netkin_residual_norm(s, &norm, &where)))
			return st;
		sol->fnorm = norm;
		s->have_solution = (st = fill_solution(s, sol)) == HCT_OK;
		return st;
	}
	if (!s->have_solution && (st = hct_netkin_initial_guess(s)))
		return st;
	if ((st = hct_netkin_eval_flows(s)))
		return st;
	hct_netkin_scales(s);
	bool ok = false, fp_first;
	const struct hct_netmethod *const *list;
	size_t nm;
	hct_netmethod_list(s, &list, &nm, &fp_first);
	sol->fp_first = fp_first;
	for (size_t j = 0; !ok && j < nm; j++) {
		s->prog_method = hct_netmethod_name(list[j]);
		s->prog_iter = 0;
		if (list[j]->applies(s) && (st = list[j]->run(s, j + 1 == nm, sol, &ok)))
			return st;
	}
	/* The scales came from the initial guess: measured against the
	 * solution's own throughputs, the residual may exceed tol at nodes
	 * whose flow grew small.  Rescale and polish (quadratic: one or two
	 * steps) until it does not. */
	for (int pass = 0; ok && pass < 3; pass++) {
		if ((st = hct_netkin_eval_flows(s)))
			return st;
		hct_netkin_scales(s);
		if ((st = hct_netkin_residual_norm(s, &norm, &where)))
			return st;
		if (norm <= s->o.tol)
			break;
		if ((st = hct_netkin_newton(s, sol, &flag)))
			return st;
		ok = flag >= 0;
	}
	sol->sweeps = s->sweeps - sw0;
	sol->par_sweeps = s->par_sweeps - ps0;
	sol->threads = s->nws;
	if (!ok) {
		s->have_solution = false;
		return no_convergence(s, sol);
	}
	if ((st = hct_netkin_residual_norm(s, &norm, &where)))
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
	return s->kin->use_gmres ? "gmres" : "klu";
}

/* Contract in network_solve.h. */
int hct_netsolver_guess(struct hct_netsolver *s, const double *hd, double hr)
{
	double *u = N_VGetArrayPointer(s->kin->u);
	s->hr = hr;
	for (size_t k = 0; k < s->S; k++) {
		if (!(hd[k] >= 0 && hd[k] < 1))
			return hct_error(HCT_EINVAL, "initial guess: segment %ld has hematocrit %g",
					 s->net->seg[k].id, hd[k]);
		u[s->N + k] = hd[k];
	}
	int st = hct_netrules_solve_pressure(s, u + s->N, u, false);
	s->have_solution = st == HCT_OK;
	return st;
}

/* Contract in network_solve.h. */
int hct_netsolver_residual(struct hct_netsolver *s, double *norm, long *id, bool *is_node)
{
	size_t r;
	double *u = N_VGetArrayPointer(s->kin->u);
	int st = hct_netrules_eval_flows(s, u, u + s->N);
	if (st)
		return st;
	hct_netkin_scales(s);
	if ((st = hct_netkin_residual_norm(s, norm, &r)))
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
	double *u = N_VGetArrayPointer(s->kin->u);
	double *rhs = malloc(s->n * sizeof *rhs), *du = malloc(s->n * sizeof *du);
	if (!rhs || !du) {
		free(rhs);
		free(du);
		return hct_error(HCT_ENOMEM, "out of memory for the sensitivity");
	}
	if (!(st = hct_netkin_lin_setup(s, u, 0, du))) {
		for (size_t r = 0; r < s->n; r++)
			rhs[r] = -du[r];
		if ((st = hct_netkin_lin_solve(s, rhs, du, SENS_RTOL, true)))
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
	double ok_h;       /* the largest H_r solved (below fail_h), -1: none */
	double *ok_hd;     /* its discharge hematocrits, S */
	double fail_h;     /* the smallest H_r whose solve failed, NAN: none */
	char fail_msg[512];
};

/* A failure of the network solve itself, which the optimum answers by
 * shrinking its range; any other failure ends it. */
static bool solve_failure(int st)
{
	return st == HCT_ENOCONV || st == HCT_EDOMAIN || st == HCT_EUNSTABLE;
}

/* The delivery at x, with the bookkeeping of the range: the solution at
 * the largest H_r solved below the smallest failure is kept as the next
 * bisection's start, the failure's message kept before a prefix. */
static int opt_delivery(struct optctx *c, double x, double *fx, double *dfx)
{
	int st;
	c->n++;
	if ((st = hct_netsolver_delivery(c->s, x, fx, dfx, c->sol))) {
		if (solve_failure(st) && !(x >= c->fail_h)) {
			c->fail_h = x;
			snprintf(c->fail_msg, sizeof c->fail_msg, "%s", hct_errmsg());
			if (c->ok_h >= x)
				c->ok_h = -1;  /* not below the failure: no start */
		}
		return st;
	}
	if (x > c->ok_h && !(x >= c->fail_h)) {
		c->ok_h = x;
		memcpy(c->ok_hd, c->sol->hd, c->s->S * sizeof *c->ok_hd);
	}
	return HCT_OK;
}

static int opt_fn(double x, void *params, double *fx, double *dfx)
{
	struct optctx *c = params;
	int st;
	/* NLopt proposes a non-number after a non-finite value or slope. */
	if (!isfinite(x))
		return hct_error(HCT_ENOCONV, "the optimiser proposed no inflow hematocrit (not "
				 "a number) after %d network solves: the delivery or its slope was "
				 "not finite", c->n);
	if ((st = opt_delivery(c, x, fx, dfx)))
		return hct_error_prefix(st, "at H_o = %.10g: ", x);
	if (!isfinite(*fx) || (dfx && !isfinite(*dfx)))
		return hct_error(HCT_ENOCONV, "at H_o = %.10g the %s of the red-cell delivery is "
				 "not finite", x, isfinite(*fx) ? "slope" : "value");
	return HCT_OK;
}

/* The largest solvable H_r in [lo, c->fail_h): bisected until a failing
 * one lies within htol above it, each solve from the solution at the
 * largest H_r solved so far (continuation in H_r); into *h. */
static int shrink_range(struct optctx *c, double lo, double htol, double *h)
{
	double d;
	int st;
	if (c->ok_h < lo) {
		/* nothing solved below the failure yet: the lower end must be */
		if ((st = opt_delivery(c, lo, &d, NULL)))
			return hct_error_prefix(st, "at the lower end H_r = %.10g: ", lo);
	}
	while (c->fail_h - c->ok_h > htol) {
		double m = 0.5 * (c->ok_h + c->fail_h);
		if ((st = hct_netsolver_guess(c->s, c->ok_hd, m)))
			return hct_error_prefix(st, "the start at H_o = %.10g: ", m);
		st = opt_delivery(c, m, &d, NULL);
		if (st && !solve_failure(st))
			return hct_error_prefix(st, "at H_o = %.10g: ", m);
	}
	*h = c->ok_h;
	return HCT_OK;
}

/* Contract in network_solve.h. */
int hct_netsolver_optimum(struct hct_netsolver *s, double lo, double hi, double xtol,
			  double htol, int maxeval, struct hct_netopt *res, struct hct_netsol *sol)
{
	struct optctx c = {s, sol, 0, -1, NULL, NAN, ""};
	struct hct_fn fn = {opt_fn, &c};
	struct hct_max1d m;
	int st;
	if (!(lo >= 0 && hi < 1 && lo < hi))
		return hct_error(HCT_EINVAL, "optimum: inflow hematocrit interval [%g, %g] is not "
				 "inside [0, 1)", lo, hi);
	if (!(htol > 0 && htol < 1))
		return hct_error(HCT_EINVAL, "optimum: range resolution %g is not in (0, 1)", htol);
	if (!(c.ok_hd = malloc((s->S ? s->S : 1) * sizeof *c.ok_hd)))
		return hct_error(HCT_ENOMEM, "out of memory for the optimum");
	res->hi = hi;
	res->hi_fail = NAN;
	res->fail_msg[0] = 0;
	st = hct_maximize_1d(&fn, lo, hi, xtol, maxeval, &m);
	if (st && solve_failure(st) && !isnan(c.fail_h)) {
		double h = lo;
		if ((st = shrink_range(&c, lo, htol, &h)))
			goto fail;
		res->hi = h;
		res->hi_fail = c.fail_h;
		snprintf(res->fail_msg, sizeof res->fail_msg, "%s", c.fail_msg);
		if (!(h > lo)) {
			st = hct_error(HCT_ENOCONV, "the network solve fails at H_r = %.10g, within "
				       "%g of the lower end %.10g: no range left to search (%s)",
				       c.fail_h, htol, lo, c.fail_msg);
			goto fail;
		}
		if (!(st = hct_maximize_1d(&fn, lo, h, xtol, maxeval, &m)) && m.edge > 0)
			st = hct_error(HCT_ENOCONV, "the red-cell delivery still rises at H_r = "
				       "%.10g, the largest inflow hematocrit in [%.10g, %.10g] the "
				       "network solve reaches (it fails at H_r = %.10g: %s): the "
				       "optimum lies where the solve fails", h, lo, hi, c.fail_h,
				       c.fail_msg);
	}
	if (st)
		goto fail;
	res->ho = m.x;
	res->delivery = m.fx;
	res->edge = m.edge;
	res->nsolve = c.n;
	free(c.ok_hd);
	/* Leave sol at the optimum. */
	double d;
	return hct_netsolver_delivery(s, m.x, &d, NULL, sol);
fail:
	free(c.ok_hd);
	return hct_error_prefix(st, "network optimum: ");
}
