/* netmethod.c — the network solver's methods (netmethod.h) and the
 * automatic list of them (the methods: hct-network(1), "Solver").
 *
 * Each is a type object {name, applies, run}: Newton (KINSOL's, with the
 * exact Jacobian), the Anderson fixed point with its hand-over to Newton,
 * pseudo-transient continuation, and continuation in the strength of
 * phase separation.  The solve (network_solve.c) tries a list of them in
 * turn until one converges.
 */
#include "net/netmethod.h"
#include "net/netkin.h"
#include "net/netrelax.h"
#include "net/netrules.h"
#include "core/status.h"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* Newton iterations of the automatic method's first attempt. */
#define NEWTON_FIRST_MAXITER 20

/* Newton iterations of one continuation step: a step that needs more is
 * better halved. */
#define CONT_MAXITER 25

/* Continuation in the strength of phase separation: from none (lambda =
 * 0, where flow directions settle) to the full law (lambda = 1), each
 * Newton solve starting from the last, the step halved on failure. */
static int continuation(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	double lam = 0, step = 0.25, *u = N_VGetArrayPointer(s->kin->u);
	double ctol = fmax(s->o.tol, 1e-8);
	double *save = malloc(s->n * sizeof *save);
	int st;
	*ok = false;
	if (!save)
		return hct_error(HCT_ENOMEM, "out of memory for the continuation");
	s->lambda = 0;
	if ((st = hct_netkin_initial_guess(s)) || (st = hct_netkin_newton_ok(s, sol, ctol, s->o.maxiter, ok)) || !*ok)
		goto done;
	while (lam < 1) {
		double next = fmin(1, lam + step);
		memcpy(save, u, s->n * sizeof *save);
		s->lambda = next;
		sol->continuation_steps++;
		if ((st = hct_netkin_newton_ok(s, sol, next < 1 ? ctol : s->o.tol, CONT_MAXITER, ok)))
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
	double *u = N_VGetArrayPointer(s->kin->u), norm;
	size_t where;
	int st, flag;
	*ok = false;
	if ((st = hct_netkin_initial_guess(s)) || (st = hct_netrules_eval_flows(s, u, u + s->N)))
		return st;
	hct_netkin_scales(s);
	/* Near a solution the fixed point converges linearly and slowly (0.7
	 * a step on a 1e4-segment mesh), Newton quadratically: the fixed
	 * point runs to FP_HANDOVER, Newton from there; if Newton fails, the
	 * fixed point goes on to the tolerance from where it stopped. */
	double hand = fmax(s->o.tol, FP_HANDOVER);
	KINSetFuncNormTol(s->kin->kfp, hand);
	st = hct_netkin_fixed_point(s, sol, &flag);
	KINSetFuncNormTol(s->kin->kfp, s->o.tol);
	if (st || (st = hct_netrules_eval_flows(s, u, u + s->N)))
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
	if (flag >= 0 && hand > s->o.tol && !s->plain_split && hct_netrelax_unsettled(s->relax))
		return HCT_OK;
	if (flag >= 0 && hand > s->o.tol) {
		double *save = malloc(s->n * sizeof *save);
		if (!save)
			return hct_error(HCT_ENOMEM, "out of memory for the fixed point");
		memcpy(save, u, s->n * sizeof *save);
		KINSetEtaForm(s->kin->kmem, KIN_ETACONSTANT);
		KINSetEtaConstValue(s->kin->kmem, FP_NEWTON_ETA);
		st = hct_netkin_newton_ok(s, sol, s->o.tol, FP_NEWTON_MAXITER, ok);
		KINSetEtaForm(s->kin->kmem, KIN_ETACHOICE1);
		if (!st && !*ok) {
			memcpy(u, save, s->n * sizeof *save);
			if (!(st = hct_netrules_eval_flows(s, u, u + s->N))) {
				hct_netkin_scales(s);
				if (!(st = hct_netkin_fixed_point(s, sol, &flag)))
					st = hct_netrules_eval_flows(s, u, u + s->N);
			}
		}
		free(save);
		if (st || *ok)
			return st;
	}
	if (flag < 0)
		return HCT_OK;
	hct_netkin_scales(s);
	if ((st = hct_netkin_residual_norm(s, &norm, &where)))
		return st;
	if (norm <= s->o.tol)
		return *ok = true, HCT_OK;
	/* From a false fixed point (above) Newton needs no more than the
	 * handover's steps to fail. */
	return hct_netkin_newton_ok(s, sol, s->o.tol,
			 hct_netrelax_unsettled(s->relax) ? FP_NEWTON_MAXITER : s->o.maxiter, ok);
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

static int ptc(struct hct_netsolver *s, struct hct_netsol *sol, bool *ok)
{
	double *u = N_VGetArrayPointer(s->kin->u), *fs = N_VGetArrayPointer(s->kin->fscale);
	double *F = malloc(2 * s->n * sizeof *F), *du = F + s->n;
	double dt = 1, fprev = -1, best = INFINITY;
	long since = 0;
	int st = HCT_OK;
	*ok = false;
	if (!F)
		return hct_error(HCT_ENOMEM, "out of memory for the continuation");
	sol->used_ptc = true;
	const long lin0 = s->kin->lin_iters;
	for (long it = 0; it <= PTC_MAXITER; it++) {
		if ((st = hct_netrules_residual(s, u, F)))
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
		if (s->o.progress && it > 0) {
			const struct hct_netprogress p = {s->prog_method ? s->prog_method : "ptc",
							  ++s->prog_iter, fmax_};
			s->o.progress(s->o.progress_ctx, &p);
		}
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
		if ((st = hct_netkin_lin_setup(s, u, 1 / dt, NULL)) ||
		    (st = hct_netkin_lin_solve(s, F, du, PTC_RTOL, false)))
			break;
		for (size_t r = 0; r < s->n; r++)
			u[r] += du[r];
		sol->ptc_iters++;
		sol->jevals++;
	}
	sol->fevals += sol->ptc_iters + 1;
	sol->lin_iters += s->kin->lin_iters - lin0;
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

/* ---- the type objects ------------------------------------------------------ */

static bool applies_always(const struct hct_netsolver *s)
{
	(void)s;
	return true;
}

static bool applies_phasesep(const struct hct_netsolver *s)
{
	return s->o.phasesep != HCT_PHASESEP_NONE;
}

/* Newton from the current iterate, with the constraint H >= 0
 * (netkin.c): alone, it solves trees and real networks in a few steps;
 * as a first attempt, on meshes it gives up at once. */
static int newton_run(struct hct_netsolver *s, bool last, struct hct_netsol *sol, bool *ok)
{
	long maxit = last ? s->o.maxiter : NEWTON_FIRST_MAXITER;
	hct_netkin_constraints(s, true);
	int st = hct_netkin_newton_ok(s, sol, s->o.tol, maxit, ok);
	hct_netkin_constraints(s, false);
	return st;
}

/* The fixed point is fast where it converges: a tenth of the
 * pseudo-transient continuation's time at 1e4 segments, and its
 * factorisation is of the pressure Laplacian only (CHOLMOD), where a
 * Newton or pseudo-transient step factors the whole Jacobian, some
 * hundred times as costly at 1e5 segments. */
static int fixedpoint_run(struct hct_netsolver *s, bool last, struct hct_netsol *sol, bool *ok)
{
	(void)last;
	return fixed_points(s, sol, ok);
}

/* From a fresh initial guess: it converges on some meshes where the
 * fixed point wanders. */
static int ptc_run(struct hct_netsolver *s, bool last, struct hct_netsol *sol, bool *ok)
{
	int st;
	(void)last;
	if ((st = hct_netkin_initial_guess(s)) || (st = hct_netkin_eval_flows(s)))
		return st;
	hct_netkin_scales(s);
	return ptc(s, sol, ok);
}

static int continuation_run(struct hct_netsolver *s, bool last, struct hct_netsol *sol, bool *ok)
{
	(void)last;
	int st = continuation(s, sol, ok);
	if (!st)
		sol->used_continuation = true;
	return st;
}

static const struct hct_netmethod newton_type = {"newton", applies_always, newton_run};
static const struct hct_netmethod fixedpoint_type = {"fixedpoint", applies_always,
						     fixedpoint_run};
static const struct hct_netmethod ptc_type = {"ptc", applies_always, ptc_run};
static const struct hct_netmethod continuation_type = {"continuation", applies_phasesep,
						       continuation_run};

const struct hct_netmethod *const hct_netmethod_newton = &newton_type;
const struct hct_netmethod *const hct_netmethod_fixedpoint = &fixedpoint_type;
const struct hct_netmethod *const hct_netmethod_ptc = &ptc_type;
const struct hct_netmethod *const hct_netmethod_continuation = &continuation_type;

/* Every method, in the order the messages name them. */
static const struct hct_netmethod *const all_methods[] = {&newton_type, &ptc_type,
							  &fixedpoint_type, &continuation_type};
#define NMETHODS (sizeof all_methods / sizeof *all_methods)

/* "auto": Newton first, which solves trees and real networks in a few
 * steps; where it stalls the fixed point, then the pseudo-transient
 * continuation, then the continuation in the phase separation.  Large
 * networks without a previous solution start with the fixed point and
 * skip Newton (see fixedpoint_run). */
static const struct hct_netmethod *const auto_methods[] = {&newton_type, &fixedpoint_type,
							   &ptc_type, &continuation_type};
static const struct hct_netmethod *const auto_large[] = {&fixedpoint_type, &ptc_type,
							 &continuation_type};

/* Contract in netmethod.h. */
void hct_netmethod_list(const struct hct_netsolver *s, const struct hct_netmethod *const **list,
			size_t *n, bool *fp_first)
{
	*fp_first = false;
	if (s->o.method[0]) {
		size_t k = 0;
		while (k < HCT_NETSOLVE_MAXMETHODS && s->o.method[k])
			k++;
		*list = s->o.method;
		*n = k;
	} else if (s->n > HCT_NETSOLVER_LARGE && !s->have_solution) {
		*fp_first = true;
		*list = auto_large;
		*n = sizeof auto_large / sizeof *auto_large;
	} else {
		*list = auto_methods;
		*n = sizeof auto_methods / sizeof *auto_methods;
	}
}

/* Contract in network_solve.h. */
const char *hct_netmethod_name(const struct hct_netmethod *m)
{
	return m->name;
}

/* Contract in network_solve.h. */
const struct hct_netmethod *hct_netmethod_find(const char *name)
{
	for (size_t k = 0; k < NMETHODS; k++)
		if (!strcmp(all_methods[k]->name, name))
			return all_methods[k];
	return NULL;
}

/* Contract in network_solve.h. */
int hct_netsolve_methods_parse(struct hct_netsolve_opts *o, const char *list)
{
	const struct hct_netmethod *m[HCT_NETSOLVE_MAXMETHODS] = {NULL};
	size_t k = 0;
	if (!strcmp(list, "auto")) {
		memcpy(o->method, m, sizeof m);
		return HCT_OK;
	}
	for (const char *p = list;;) {
		size_t len = strcspn(p, ",");
		char name[32];
		const struct hct_netmethod *t = NULL;
		if (len < sizeof name) {
			memcpy(name, p, len);
			name[len] = 0;
			t = hct_netmethod_find(name);
		}
		if (!t)
			return hct_error(HCT_EINVAL, "unknown method '%.*s' (auto, newton, ptc, "
					 "fixedpoint, continuation, or a comma list of the last "
					 "four)", (int)len, p);
		for (size_t j = 0; j < k; j++)
			if (m[j] == t)
				return hct_error(HCT_EINVAL, "method '%s' given twice", t->name);
		m[k++] = t;  /* k < HCT_NETSOLVE_MAXMETHODS: no method twice */
		if (!p[len])
			break;
		p += len + 1;
	}
	memcpy(o->method, m, sizeof m);
	return HCT_OK;
}

/* Contract in network_solve.h. */
char *hct_netsolve_methods_str(const struct hct_netsolve_opts *o, char *buf, size_t n)
{
	size_t len = 0;
	if (!n)
		return buf;
	buf[0] = 0;
	if (!o->method[0]) {
		snprintf(buf, n, "auto");
		return buf;
	}
	for (size_t k = 0; k < HCT_NETSOLVE_MAXMETHODS && o->method[k] && len < n; k++) {
		int w = snprintf(buf + len, n - len, "%s%s", k ? "," : "", o->method[k]->name);
		if (w < 0)
			break;
		len += (size_t)w;
	}
	return buf;
}

/* Contract in netmethod.h: the methods are known, each at most once. */
int hct_netmethod_check(const struct hct_netsolve_opts *o)
{
	for (size_t k = 0; k < HCT_NETSOLVE_MAXMETHODS && o->method[k]; k++) {
		bool known = false;
		for (size_t j = 0; j < NMETHODS; j++)
			known = known || o->method[k] == all_methods[j];
		if (!known)
			return hct_error(HCT_EINVAL, "network solve: method %zu is not a method",
					 k + 1);
		for (size_t j = 0; j < k; j++)
			if (o->method[j] == o->method[k])
				return hct_error(HCT_EINVAL, "network solve: method '%s' given twice",
						 o->method[k]->name);
	}
	return HCT_OK;
}
