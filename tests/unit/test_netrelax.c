/* test_netrelax.c — the fixed point's local relaxation on a mesh small
 * enough for valgrind (make memcheck): a 1000-segment honeycomb (D 6-30
 * um, seed 3) on which the fixed point stalls once; the relaxation runs,
 * converges, and the solution it leads to conserves blood and red cells
 * and is one Newton accepts at once; and a diverged iterate (flows that
 * overflow) is an instability to the rules, which the relaxation and
 * Newton answer with their best iterate, not an error of the input.
 * tests/slow/test_network_slow.c has the larger meshes and the
 * comparison with the relaxation off. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/status.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "net/netkin.h"
#include "net/netrules.h"
#include "rheo/pries.h"
#include "../testutil.h"
#include "../nettest.h"

static struct hct_pries_params pp;

/* A 1000-segment honeycomb of D dmin-30 um and its solver, with the in
 * vivo 1994 law; o is completed with the law. */
static void mesh_solver(double dmin, unsigned long long seed, struct hct_netsolve_opts *o,
			struct hct_network *net, struct hct_netsolver **sv)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	pp = hct_pries_default();
	g.segments = 1000;
	g.dmin = dmin;
	g.seed = seed;
	o->law = (struct hct_law){&hct_law_vivo1994, &pp};
	assert_ok(hct_netgen_mesh(&g, net));
	assert_ok(hct_network_check(net, true));
	assert_ok(hct_netsolver_alloc(net, o, sv));
}

static void test_relaxation_small(void **state)
{
	struct hct_netsolve_opts o = hct_netsolve_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	o.method[0] = hct_netmethod_fixedpoint;
	mesh_solver(6, 3, &o, &net, &sv);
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

/* Measured before the check: a relaxation step on a 1e5-segment mesh
 * gave flows of 1e292 and -inf, and the rule's phase separation refused
 * the -nan parent hematocrit as bad input (HCT_EINVAL), ending the solve. */
static void test_diverged_iterate(void **state)
{
	struct hct_netsolve_opts o = hct_netsolve_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	const struct hct_netgen_mesh g0 = hct_netgen_mesh_default();
	mesh_solver(g0.dmin, g0.seed, &o, &net, &sv);
	double *hd = malloc(net.nseg * sizeof *hd), *F = calloc(sv->n, sizeof *F);
	assert_non_null(hd);
	assert_non_null(F);
	for (size_t k = 0; k < net.nseg; k++)
		hd[k] = 0.45;
	assert_ok(hct_netsolver_guess(sv, hd, NAN));
	double norm;
	long id;
	bool is_node;
	assert_ok(hct_netsolver_residual(sv, &norm, &id, &is_node));
	/* a node of three segments with one inflow and two outflows; its
	 * rules are fine at the guess, and unstable with an inflow of inf */
	size_t node = net.nnode, in = 0;
	for (size_t i = 0; i < net.nnode && node == net.nnode; i++) {
		size_t nout = 0, nin = 0, last_in = 0;
		for (size_t b = net.adj_ptr[i]; b < net.adj_ptr[i + 1]; b++) {
			size_t t = net.adj[b];
			double f = net.seg[t].from == i ? sv->Q[t] : -sv->Q[t];
			if (f > 0)
				nout++;
			else if (f < 0) {
				nin++;
				last_in = t;
			}
		}
		if (nout == 2 && nin == 1 && net.node[i].bc == HCT_BC_NONE) {
			node = i;
			in = last_in;
		}
	}
	assert_true(node < net.nnode);
	const double *H = N_VGetArrayPointer(sv->kin->u) + sv->N;
	assert_ok(hct_netrules_res_rules(sv, 0, node, H, F));
	sv->Q[in] = net.seg[in].from == node ? -INFINITY : INFINITY;
	assert_int_equal(hct_netrules_res_rules(sv, 0, node, H, F), HCT_EUNSTABLE);
	assert_non_null(strstr(hct_errmsg(), "diverged"));
	free(hd);
	free(F);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_relaxation_small),
		cmocka_unit_test(test_diverged_iterate),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
