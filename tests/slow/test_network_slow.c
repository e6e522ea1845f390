/* test_network_slow.c — the general-network solver on meshes too large
 * for make check (a few seconds each; make check-slow runs them):
 * conservation of blood and red cells on two 3e3-segment honeycombs, the
 * pseudo-transient continuation on three honeycombs where every other
 * method failed, the fixed point's local relaxation against none, and the
 * threaded sweep of the node rules to the bit on a 1e4-segment honeycomb.
 * tests/unit/test_network.c has the same conservation test on 1e3
 * segments and the rest of the solver's tests. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/status.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "rheo/pries.h"
#include "../testutil.h"
#include "../nettest.h"
#include "../netmesh.h"

/* Seeds 7 and 1 (4, 5, 6: test_mesh_ptc). */
static void test_mesh_conservation(void **state)
{
	mesh_conservation(3000, (const unsigned long long[2]){7, 1}, mesh_opts);
}

/* Honeycombs on which Newton (line search), the Anderson fixed point and
 * the continuation in the phase separation all failed before the
 * pseudo-transient continuation existed: it reaches a steady state (a
 * solution for the automatic method too), and GMRES with the block
 * preconditioner takes the same steps as KLU. */
static void test_mesh_ptc(void **state)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	g.segments = 3000;
	for (unsigned long long seed = 4; seed <= 6; seed++) {
		struct hct_network net;
		struct hct_netsolver *sv, *sa;
		struct hct_netsol s, a;
		struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
		o.tol = 1e-10;  /* seed 4 floors at 1.03e-11 (test_mesh_conservation) */
		o.method[0] = hct_netmethod_ptc;
		o.linsol = seed == 4 ? HCT_NETSOLVE_GMRES : HCT_NETSOLVE_KLU;
		g.seed = seed;
		assert_ok(hct_netgen_mesh(&g, &net));
		assert_ok(hct_network_check(&net, true));
		assert_ok(hct_netsolver_alloc(&net, &o, &sv));
		assert_string_equal(hct_netsolver_linear_solver(sv), seed == 4 ? "gmres" : "klu");
		assert_ok(hct_netsolver_solve(sv, NAN, &s));
		assert_true(s.used_ptc && s.ptc_iters > 0 && s.newton_iters == 0 && !s.used_fp);
		assert_true(seed != 4 || s.lin_iters > 0);
		/* the hematocrit rows' tolerance is absolute: red cells at a node
		 * of H ~ 0.01 balance to 1e-10 / 0.01 relative */
		check_conservation(&net, &s, 0, 1e-9);
		assert_rel(s.rbc_in, s.rbc_out, 1e-10);
		for (size_t k = 0; k < net.nseg; k++)
			assert_true(s.hd[k] >= 0 && s.hd[k] < 1);
		o.method[0] = NULL;
		o.linsol = HCT_NETSOLVE_KLU;
		assert_ok(hct_netsolver_alloc(&net, &o, &sa));
		assert_ok(hct_netsolver_solve(sa, NAN, &a));
		check_conservation(&net, &a, 0, 1e-9);
		same_equations(&net, o, &s, 1e-8);
		hct_netsolver_free(sa);
		hct_netsolver_free(sv);
		hct_network_free(&net);
	}
}

/* A checked honeycomb of about `segments` segments, D dmin-30 um. */
static void honeycomb(size_t segments, double dmin, unsigned long long seed,
		      struct hct_network *net)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	g.segments = segments;
	g.dmin = dmin;
	g.seed = seed;
	assert_ok(hct_netgen_mesh(&g, net));
	assert_ok(hct_network_check(net, true));
}

/* A honeycomb (3e3 segments, D 6-30 um, seed 6) on which the fixed point
 * stalls at one spot: without the local relaxation it takes 196
 * iterations, with it 30 (one relaxation, then the spot eliminated from
 * the map: 113 pseudo-transient steps in all, measured).  Both reach a
 * steady state; the test fails if the relaxation is not tried, does not
 * converge, or does not shorten the fixed point by half. */
static void test_mesh_relaxation(void **state)
{
	struct hct_network net;
	honeycomb(3000, 6, 6, &net);
	long iters[2];
	for (int on = 0; on < 2; on++) {
		struct hct_netsolver *sv;
		struct hct_netsol s;
		struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
		o.tol = 1e-10;
		o.method[0] = hct_netmethod_fixedpoint;
		o.relax_radius = on ? 4 : 0;
		assert_ok(hct_netsolver_alloc(&net, &o, &sv));
		assert_ok(hct_netsolver_solve(sv, NAN, &s));
		check_conservation(&net, &s, 0, 1e-9);
		assert_rel(s.rbc_in, s.rbc_out, 1e-10);
		for (size_t k = 0; k < net.nseg; k++)
			assert_true(s.hd[k] >= 0 && s.hd[k] < 1);
		if (on) {
			assert_true(s.relax_solves >= 1 && s.relax_converged >= 1 &&
				    s.relax_steps >= s.relax_solves);
			/* a fixed point of the map with the region eliminated is
			 * a solution of the whole system: Newton from it stops */
			same_equations(&net, o, &s, 1e-8);
		} else
			assert_true(s.relax_solves == 0 && s.relax_steps == 0);
		iters[on] = s.fp_iters;
		hct_netsolver_free(sv);
	}
	assert_true(2 * iters[1] < iters[0]);
	hct_network_free(&net);
}

/* The sweep of the node rules and the relaxed parts on two and three
 * threads, level by level, against one thread in pressure order: the
 * same solution to the bit, the same iterations, on a 1e4-segment
 * honeycomb (6.7e3 nodes, above the size where the sweep goes parallel)
 * whose flows reverse on the way (the levels are rebuilt) and whose
 * fixed point relaxes a region.  The test fails if a level held two
 * nodes that depend on each other, if two parts shared a workspace, or
 * if the parallel sweep was not used. */
static void test_sweep_threads(void **state)
{
	struct hct_network net;
	honeycomb(10000, 10, 2, &net);
	struct hct_netsolver *sv[3];
	struct hct_netsol s[3];
	for (int t = 0; t < 3; t++) {
		struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
		o.tol = 1e-10;
		o.method[0] = hct_netmethod_fixedpoint;
		o.threads = t + 1;
		assert_ok(hct_netsolver_alloc(&net, &o, &sv[t]));
		assert_ok(hct_netsolver_solve(sv[t], NAN, &s[t]));
		assert_int_equal(s[t].threads, t + 1);
	}
	assert_true(s[0].sweeps > 10 && s[0].par_sweeps == 0);
	assert_true(s[0].relax_solves >= 1);
	assert_true(s[0].nreversed > 0);
	for (int t = 1; t < 3; t++) {
		assert_int_equal(s[t].par_sweeps, s[t].sweeps);
		assert_int_equal(s[0].sweeps, s[t].sweeps);
		assert_int_equal(s[0].fp_iters, s[t].fp_iters);
		assert_int_equal(s[0].newton_iters, s[t].newton_iters);
		assert_int_equal(s[0].relax_steps, s[t].relax_steps);
		assert_memory_equal(s[0].p, s[t].p, net.nnode * sizeof *s[0].p);
		assert_memory_equal(s[0].q, s[t].q, net.nseg * sizeof *s[0].q);
		assert_memory_equal(s[0].hd, s[t].hd, net.nseg * sizeof *s[0].hd);
	}
	check_conservation(&net, &s[1], 0, 1e-9);
	for (int t = 0; t < 3; t++)
		hct_netsolver_free(sv[t]);
	hct_network_free(&net);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_mesh_conservation),
		cmocka_unit_test(test_mesh_ptc),
		cmocka_unit_test(test_mesh_relaxation),
		cmocka_unit_test(test_sweep_threads),
	};
	return cmocka_run_group_tests_name("network (slow)", tests, NULL, NULL);
}
