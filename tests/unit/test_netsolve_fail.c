/* test_netsolve_fail.c — the fixed point's lagged pressure solves
 * failing: conjugate gradients that break down or do not converge are the
 * lagged preconditioner's failure, and the solve goes on by a
 * factorisation to the same solution.  Good networks never break the
 * iteration, so hct_laplace_solve_cg is replaced, for this program only,
 * by a wrapper (linked with -Wl,--wrap=hct_laplace_solve_cg) that fails
 * with a chosen status. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "core/status.h"
#include "net/laplace.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "rheo/pries.h"
#include "../testutil.h"
#include "../nettest.h"
#include "../netmesh.h"

int __real_hct_laplace_solve_cg(struct hct_laplace *L, const double *G, const double *b,
				const double *pbc, double *p, double rtol, int maxit, int *iters);
int __wrap_hct_laplace_solve_cg(struct hct_laplace *L, const double *G, const double *b,
				const double *pbc, double *p, double rtol, int maxit, int *iters);

static int inject = HCT_OK;   /* the status every call fails with; HCT_OK: none */
static long calls;

int __wrap_hct_laplace_solve_cg(struct hct_laplace *L, const double *G, const double *b,
				const double *pbc, double *p, double rtol, int maxit, int *iters)
{
	calls++;
	if (inject == HCT_OK)
		return __real_hct_laplace_solve_cg(L, G, b, pbc, p, rtol, maxit, iters);
	*iters = 1;
	return inject == HCT_EUNSTABLE ? hct_error(inject, "injected breakdown")
				       : hct_error(inject, "injected failure");
}

/* A honeycomb with phase separation, by the fixed point alone: with the
 * iteration failing every time (status st), the solution is the one of
 * the iteration that works to 1e-9 relative (both meet tol 1e-12 on the
 * scaled residual), by more factorisations; a failure that is not the
 * iteration's (HCT_ENOMEM) still ends the solve. */
static void solve_with(int st, struct hct_netsol *ref, const struct hct_network *net,
		       bool expect_ok)
{
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	struct hct_netsolver *sv;
	struct hct_netsol b;
	assert_ok(hct_netsolve_methods_parse(&o, "fixedpoint"));
	assert_ok(hct_netsolver_alloc(net, &o, &sv));
	inject = st;
	calls = 0;
	int rc = hct_netsolver_solve(sv, NAN, &b);
	inject = HCT_OK;
	assert_true(calls > 0);
	if (!expect_ok) {
		assert_int_equal(rc, st);
		assert_non_null(strstr(hct_errmsg(), "injected failure"));
		hct_netsolver_free(sv);
		return;
	}
	assert_ok(rc);
	assert_true(b.used_fp && b.fp_factorisations > ref->fp_factorisations);
	for (size_t i = 0; i < net->nnode; i++)
		near_rel(b.p[i], ref->p[i], 1e-9, "pressure");
	for (size_t k = 0; k < net->nseg; k++) {
		near_abs(b.q[k], ref->q[k], 1e-9 * fabs(ref->q_in), "flow");
		near_abs(b.hd[k], ref->hd[k], 1e-9, "discharge hematocrit");
	}
	hct_netsolver_free(sv);
}

static void test_cg_failures(void **state)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_network net;
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	struct hct_netsolver *sv;
	struct hct_netsol a;
	(void)state;
	g.segments = 600;
	g.seed = 7;
	assert_ok(hct_netgen_mesh(&g, &net));
	assert_ok(hct_network_check(&net, true));
	assert_ok(hct_netsolve_methods_parse(&o, "fixedpoint"));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &a));
	print_message("reference: %ld fixed-point iterations, %ld factorisations, %ld CG "
		      "iterations\n", a.fp_iters, a.fp_factorisations, a.fp_cg_iters);
	assert_true(a.used_fp && a.fp_cg_iters > 0);   /* the iteration ran and saved some */
	solve_with(HCT_EUNSTABLE, &a, &net, true);
	solve_with(HCT_ENOCONV, &a, &net, true);
	solve_with(HCT_ENOMEM, &a, &net, false);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_cg_failures),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
