/* test_netrelax.c — the fixed point's local relaxation on a mesh small
 * enough for valgrind (make memcheck): a 1000-segment honeycomb (D 6-30
 * um, seed 3) on which the fixed point stalls once; the relaxation runs,
 * converges, and the solution it leads to conserves blood and red cells
 * and is one Newton accepts at once.  test_network.c has the larger
 * meshes and the comparison with the relaxation off. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>

#include "core/status.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "rheo/pries.h"
#include "../testutil.h"
#include "../nettest.h"

static void test_relaxation_small(void **state)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_pries_params pp = hct_pries_default();
	struct hct_netsolve_opts o = hct_netsolve_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	g.segments = 1000;
	g.dmin = 6;
	g.seed = 3;
	o.law = (struct hct_law){&hct_law_vivo1994, &pp};
	o.method = HCT_NETSOLVE_FIXEDPOINT;
	assert_ok(hct_netgen_mesh(&g, &net));
	assert_ok(hct_network_check(&net, true));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	/* measured: one relaxation, 96 pseudo-transient steps in all */
	assert_true(s.used_fp && s.relax_solves >= 1 && s.relax_converged >= 1);
	assert_true(s.err_blood <= 1e-9 && s.err_rbc <= 1e-9);
	assert_rel(s.q_in, s.q_out, 1e-10);
	assert_rel(s.rbc_in, s.rbc_out, 1e-10);
	for (size_t k = 0; k < net.nseg; k++)
		assert_true(s.hd[k] >= 0 && s.hd[k] < 1);
	check_conservation(&net, &s, 0, 1e-9);
	/* Newton from it stops at once, on the same solution */
	same_equations(&net, o, &s, 1e-8);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_relaxation_small),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
