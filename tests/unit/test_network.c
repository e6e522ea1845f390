/* test_network.c — the general-network solver against independent
 * routes: the symmetric tree's closed form (tree library), conservation
 * of blood and red cells at every node of a heterogeneous mesh (1e3
 * segments), flow reversal in a loop, successive bifurcations at a node
 * of five segments, the delivery's derivative against central
 * differences and the stationarity of the optimum, a solve from the
 * solution a few ulps of H_r away, the optimum where the top of its
 * range has no solution, failures inside the
 * threaded parts, validation messages, and the readers.  The larger
 * meshes (conservation on 3e3 segments, the pseudo-transient continuation,
 * the local relaxation against none, the threaded sweep to the bit) are
 * in tests/slow/test_network_slow.c, run by make check-slow. */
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
#include "net/netread.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "net/tree.h"
#include "rheo/pries.h"
#include "../testutil.h"
#include "../nettest.h"
#include "../netmesh.h"

static void test_tree_closed_form(void **state)
{
	struct hct_netgen_tree g = hct_netgen_tree_default();
	struct hct_tree_params tp = hct_tree_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_tree *tree;
	struct hct_tree_state ts;
	g.d1 = 83.7;
	g.levels = 7;
	g.a = 0.3861;
	g.b = 0.613;
	g.l1 = 731.5;
	tp.d1 = g.d1;
	tp.levels = g.levels;
	tp.a = g.a;
	tp.b = g.b;
	for (int ps = 0; ps < 2; ps++) {
		struct hct_netsolve_opts o = mesh_opts(ps ? HCT_PHASESEP_PRIES2005 : HCT_PHASESEP_NONE);
		assert_ok(hct_netgen_tree(&g, &net));
		assert_ok(hct_network_check(&net, true));
		assert_ok(hct_netsolver_alloc(&net, &o, &sv));
		assert_ok(hct_tree_alloc(&tp, &o.law, &tree));
		double d, q0, r = 0;
		/* Q_0 by hand: the levels in series, 2^(i-1) vessels in parallel */
		for (int i = 0; i < g.levels; i++) {
			double D = g.d1 * exp2(-g.a * i), L = g.l1 * exp2(-g.b * i);
			r += 128 * o.plasma_visc * 1e-3 * L * 1e-6 /
			     (3.14159265358979323846 * pow(D * 1e-6, 4) * exp2(i));
		}
		q0 = (g.p_in - g.p_out) * HCT_MMHG_PA / r / HCT_NL_MIN_M3_S;
		double q0s;
		assert_ok(hct_netsolver_plasma_inflow(&net, &o, &q0s));
		assert_rel(q0s, q0, 1e-12);
		for (double hr = 0.0731; hr < 0.9; hr += 0.1377) {
			assert_ok(hct_netsolver_delivery(sv, hr, &d, NULL, &s));
			assert_ok(hct_tree_eval(tree, hr, 1e-14, &ts));
			assert_rel(d / q0, ts.q_rbc, 1e-10);
			assert_rel(s.q_in / q0, ts.q_t, 1e-10);
			/* a symmetric split keeps H_d at every level */
			for (size_t k = 0; k < net.nseg; k++)
				assert_close(s.hd[k], hr, 1e-12);
		}
		hct_tree_free(tree);
		hct_netsolver_free(sv);
		hct_network_free(&net);
	}
}

/* Conservation on two 1e3-segment honeycombs (the slow suite has the 3e3
 * ones): seeds 7 and 3, on which every method converges at this size. */
static void test_mesh_conservation(void **state)
{
	mesh_conservation(1000, (const unsigned long long[2]){7, 3}, mesh_opts);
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

/* A law that refuses H_d above a bound: eta_app = 1 + 2 H_d below it. */
static double refuse_above;
static int refuse_domain(const void *params, double D, struct hct_interval *iv)
{
	*iv = (struct hct_interval){0, 1, false, true};
	return HCT_OK;
}

static int refuse_eval(const void *params, double D, double x, struct hct_vessel *v)
{
	if (x > refuse_above)
		return hct_error(HCT_EDOMAIN, "test law: H_d %.17g above %g", x, refuse_above);
	double e = 1 + 2 * x;
	*v = (struct hct_vessel){.ht = x, .hd = x, .qt = 1 / e, .dht = 1, .dhd = 1,
				 .dqt = -2 / (e * e)};
	return HCT_OK;
}

static const struct hct_law_type refuse_law = {
	.name = "refuse", .var = HCT_VAR_HD, .fit_dmin = NAN, .fit_dmax = NAN,
	.domain = refuse_domain, .eval = refuse_eval};

/* A law that fails inside the threaded parts (the conductances of every
 * segment, the sweep's local splits): the failure is reported, with its
 * segment, the same on every run; the conductances' one is that of the
 * first segment, as one thread finds it. */
static char *failed_solve(const struct hct_network *net, int threads, double bound)
{
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	struct hct_netsolver *sv;
	struct hct_netsol s;
	o.law = (struct hct_law){&refuse_law, NULL};
	o.method[0] = hct_netmethod_fixedpoint;
	o.threads = threads;
	refuse_above = 2;  /* admissible at every diameter */
	assert_ok(hct_netsolver_alloc(net, &o, &sv));
	refuse_above = bound;
	assert_int_equal(hct_netsolver_solve(sv, NAN, &s), HCT_EDOMAIN);
	char *msg = strdup(hct_errmsg());
	assert_non_null(msg);
	hct_netsolver_free(sv);
	return msg;
}

static void test_threads_failure(void **state)
{
	struct hct_network net;
	honeycomb(10000, hct_netgen_mesh_default().dmin, 2, &net);
	/* every segment fails at the initial guess (0.45): the first */
	char first[64];
	snprintf(first, sizeof first, "segment %ld ", net.seg[0].id);
	for (int t = 1; t <= 2; t++) {
		char *m = failed_solve(&net, t, 0.4);
		assert_non_null(strstr(m, "test law: H_d 0.45"));
		assert_non_null(strstr(m, first));
		free(m);
	}
	/* the first sweep's splits raise some outflows above 0.6 */
	char *m1 = failed_solve(&net, 1, 0.6), *m2 = failed_solve(&net, 2, 0.6),
	     *m3 = failed_solve(&net, 2, 0.6);
	assert_non_null(strstr(m1, "above 0.6"));
	assert_non_null(strstr(m2, "above 0.6"));
	assert_string_equal(m2, m3);
	free(m1);
	free(m2);
	free(m3);
	hct_network_free(&net);
}

/* A viscosity independent of the hematocrit: the conductances do not
 * depend on H, the Jacobian's block B = dF_p/dH vanishes, and the block
 * preconditioner [A 0; C D] is the Jacobian itself.  GMRES must then
 * converge in one iteration per Newton step, and Newton (the flows fixed
 * by the pressures alone) in few steps: a wrong sign, order or block in
 * the preconditioner shows as more iterations. */
static int flat_domain(const void *params, double D, struct hct_interval *iv)
{
	*iv = (struct hct_interval){0, 1, false, true};
	return HCT_OK;
}

static int flat_eval(const void *params, double D, double x, struct hct_vessel *v)
{
	*v = (struct hct_vessel){.ht = x, .hd = x, .qt = 0.5, .dht = 1, .dhd = 1, .dqt = 0};
	return HCT_OK;
}

static const struct hct_law_type flat_law = {
	.name = "flat", .var = HCT_VAR_HD, .fit_dmin = NAN, .fit_dmax = NAN,
	.domain = flat_domain, .eval = flat_eval};

static void test_block_preconditioner_exact(void **state)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_network net;
	struct hct_netsolver *sv, *sk;
	struct hct_netsol s, k;
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	o.law = (struct hct_law){&flat_law, NULL};
	o.method[0] = hct_netmethod_newton;
	o.linsol = HCT_NETSOLVE_GMRES;
	o.tol = 1e-11;
	g.segments = 3000;
	g.seed = 6;
	assert_ok(hct_netgen_mesh(&g, &net));
	assert_ok(hct_network_check(&net, true));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	assert_true(s.newton_iters >= 1 && s.newton_iters <= 4);
	assert_int_equal(s.lin_iters, s.newton_iters);
	check_conservation(&net, &s, 0, 1e-11);
	/* the same solution as KLU on the whole Jacobian */
	o.linsol = HCT_NETSOLVE_KLU;
	assert_ok(hct_netsolver_alloc(&net, &o, &sk));
	assert_ok(hct_netsolver_solve(sk, NAN, &k));
	for (size_t t = 0; t < net.nseg; t++) {
		assert_close(k.q[t], s.q[t], 1e-10 * s.q_in);
		assert_close(k.hd[t], s.hd[t], 1e-10);
	}
	hct_netsolver_free(sk);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

/* A loop 1 -> 3 -> 4 <- 2 with a bridge 3 - 4 and outlet 5.  At a uniform
 * hematocrit the wider inlet 2 drives the bridge flow 4 -> 3; with a
 * dilute inlet 1 and a concentrated inlet 2 it runs 3 -> 4. */
static void build_loop(struct hct_network *net, double h1, double h2)
{
	hct_network_init(net);
	for (int i = 1; i <= 5; i++)
		assert_ok(hct_network_add_node(net, i, NULL));
	assert_ok(hct_network_add_segment(net, 10, 0, 2, 12, 1500, NULL));
	assert_ok(hct_network_add_segment(net, 11, 1, 3, 12.5, 1500, NULL));
	assert_ok(hct_network_add_segment(net, 12, 2, 3, 10, 300, NULL));  /* the bridge 3 -> 4 */
	assert_ok(hct_network_add_segment(net, 13, 2, 4, 30, 300, NULL));
	assert_ok(hct_network_add_segment(net, 14, 3, 4, 30, 300, NULL));
	net->node[0].bc = net->node[1].bc = net->node[4].bc = HCT_BC_PRESSURE;
	net->node[0].value = 45.3;
	net->node[1].value = 45.3;
	net->node[4].value = 12.1;
	net->node[0].hd = h1;
	net->node[1].hd = h2;
	net->node[4].hd = 0.45;
	assert_ok(hct_network_check(net, true));
}

static void test_flow_reversal(void **state)
{
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	build_loop(&net, 0.45, 0.45);
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	assert_true(s.q[2] < 0);  /* uniform: 4 -> 3 */
	hct_netsolver_free(sv);
	hct_network_free(&net);

	build_loop(&net, 0.05, 0.75);
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	double h[5] = {0.45, 0.45, 0.45, 0.45, 0.45};
	assert_ok(hct_netsolver_guess(sv, h, NAN));  /* start from the uniform state */
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	assert_true(s.q[2] > 0);  /* reversed during the solve: 3 -> 4 */
	assert_close(s.hd[0], 0.05, 1e-14);
	assert_close(s.hd[1], 0.75, 1e-14);
	check_conservation(&net, &s, 0, 1e-12);
	assert_true(s.newton_iters > 1);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

/* A node of five segments (one inflow, four outflows) is a chain of
 * bifurcations: red cells are conserved and the widest outflow, taking
 * most of the flow, gets the highest hematocrit. */
static void test_successive_bifurcations(void **state)
{
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	const double d[4] = {7.1, 13.3, 9.2, 5.4};
	hct_network_init(&net);
	for (int i = 0; i < 6; i++)
		assert_ok(hct_network_add_node(&net, 100 + i, NULL));
	assert_ok(hct_network_add_segment(&net, 1, 0, 1, 16.3, 400, NULL));
	for (int k = 0; k < 4; k++) {
		assert_ok(hct_network_add_segment(&net, 2 + k, 1, 2 + k, d[k], 350, NULL));
		net.node[2 + k].bc = HCT_BC_PRESSURE;
		net.node[2 + k].value = 10 + k;
		net.node[2 + k].hd = 0.4;
	}
	net.node[0].bc = HCT_BC_FLOW;
	net.node[0].value = 31.7;
	net.node[0].hd = 0.423;
	assert_ok(hct_network_check(&net, true));
	assert_int_equal(hct_network_count_multi(&net), 1);
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	check_conservation(&net, &s, 0, 1e-12);
	assert_rel(s.q[0], 31.7, 1e-12);
	double rbc = 0;
	for (int k = 1; k < 5; k++)
		rbc += s.q[k] * s.hd[k];
	assert_rel(rbc, 31.7 * 0.423, 1e-12);
	assert_true(s.hd[2] > s.hd[1] && s.hd[2] > s.hd[3] && s.hd[2] > s.hd[4]);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

static void test_delivery_derivative(void **state)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	o.tol = 1e-10;
	g.segments = 400;
	g.seed = 5;
	assert_ok(hct_netgen_mesh(&g, &net));
	assert_ok(hct_network_check(&net, false));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	for (double hr = 0.15; hr < 0.8; hr += 0.2137) {
		double d, dd, dp, dm, h = 1e-5;
		assert_ok(hct_netsolver_delivery(sv, hr, &d, &dd, &s));
		assert_ok(hct_netsolver_delivery(sv, hr + h, &dp, NULL, &s));
		assert_ok(hct_netsolver_delivery(sv, hr - h, &dm, NULL, &s));
		assert_close(dd, (dp - dm) / (2 * h), 1e-6 * fabs(dd) + 1e-8 * d);
	}
	struct hct_netopt r;
	assert_ok(hct_netsolver_optimum(sv, 0.05, 0.95, 1e-10, 0.01, 200, &r, &s));
	assert_int_equal(r.edge, 0);
	double d, dd;
	assert_ok(hct_netsolver_delivery(sv, r.ho, &d, &dd, &s));
	assert_true(fabs(dd) <= 1e-6 * d);
	double dl, dh;
	assert_ok(hct_netsolver_delivery(sv, r.ho - 0.01, &dl, NULL, &s));
	assert_ok(hct_netsolver_delivery(sv, r.ho + 0.01, &dh, NULL, &s));
	assert_true(dl < d && dh < d);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

/* A tube between two pressures (its delivery has an interior maximum,
 * near H_r = 0.33) and, beside it, a bifurcation whose flows the
 * boundaries fix: 1 nl/min into a 5.5 um parent, 0.55 of it out of a
 * 5.5 um daughter, the rest into a 30 um one.  The 2005 phase-separation
 * law sends that narrow daughter H_F FQE/FQB >= 1 from H_F ~ 0.87 on:
 * above it the network has no admissible solution.  flow_only: the
 * bifurcation alone (its delivery H_r x 1 nl/min rises everywhere). */
#define SEP_FQB 0.55
static void sep_net(struct hct_network *net, bool flow_only)
{
	/* nodes 3..6 at indices 0..3, the tube's 1 and 2 at 4 and 5 */
	const long id[6] = {3, 4, 5, 6, 1, 2};
	const enum hct_bc bc[6] = {HCT_BC_FLOW, HCT_BC_NONE, HCT_BC_FLOW, HCT_BC_PRESSURE,
				   HCT_BC_PRESSURE, HCT_BC_PRESSURE};
	const double v[6] = {1, 0, -SEP_FQB, 20, 60, 20};
	const size_t nn = flow_only ? 4 : 6;
	hct_network_init(net);
	for (size_t i = 0; i < nn; i++) {
		assert_ok(hct_network_add_node(net, id[i], NULL));
		net->node[i].bc = bc[i];
		net->node[i].value = v[i];
		net->node[i].hd = 0.45;
	}
	assert_ok(hct_network_add_segment(net, 2, 0, 1, 5.5, 100, NULL));
	assert_ok(hct_network_add_segment(net, 3, 1, 2, 5.5, 100, NULL));
	assert_ok(hct_network_add_segment(net, 4, 1, 3, 30, 100, NULL));
	if (!flow_only)
		assert_ok(hct_network_add_segment(net, 1, 4, 5, 10, 500, NULL));
}

/* The daughter's discharge hematocrit by the law itself at H_F = h. */
static double sep_daughter(double h)
{
	struct hct_phasesep_split ps;
	assert_ok(hct_phasesep_eval(HCT_PHASESEP_PRIES2005, 5.5, 30, 5.5, h, SEP_FQB, &ps));
	return h * ps.fqe / SEP_FQB;
}

static void expect_msg(const char *needle)
{
	if (!strstr(hct_errmsg(), needle)) {
		print_error("message '%s' lacks '%s'\n", hct_errmsg(), needle);
		fail();
	}
}

/* A solve from the solution at an H_r 5 ulps away starts within the
 * tolerance but not within the hundredth of it where KINSOL accepts a
 * start: its line search finds no step.  That is convergence, not a
 * failure for the next method (the fixed point, from an exact fixed
 * point, diverged to 1e136 here, and the linear flow problem broke
 * down); seen in the optimum's refinement. */
static void test_resolve_nearby(void **state)
{
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	double d0, d, dd;
	o.tol = 1e-10;
	sep_net(&net, false);
	assert_ok(hct_network_check(&net, false));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_delivery(sv, 0x1.4f872785ebff8p-2, &d0, &dd, &s));
	assert_ok(hct_netsolver_delivery(sv, 0x1.4f872785ebff3p-2, &d, &dd, &s));
	assert_false(s.used_fp || s.used_ptc || s.used_continuation);
	assert_true(s.fnorm <= o.tol);
	assert_rel(d, d0, 1e-12);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

/* The optimum when the top of its range has no solution: the range is
 * shrunk to the largest solvable H_r, the optimum the same as on a range
 * the solve covers; an optimum beyond the solvable range, a lower end
 * that fails, and no range left are errors that say so. */
static void test_optimum_unsolvable_top(void **state)
{
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
	struct hct_network net, net1;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_netopt r, r8;
	double d;
	o.tol = 1e-10;
	sep_net(&net, false);
	assert_ok(hct_network_check(&net, false));
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_int_equal(hct_netsolver_delivery(sv, 0.95, &d, NULL, &s), HCT_EDOMAIN);
	assert_ok(hct_netsolver_optimum(sv, 0.01, 0.8, 1e-10, 0.01, 200, &r8, &s));
	assert_int_equal(r8.edge, 0);
	assert_true(r8.hi == 0.8 && isnan(r8.hi_fail) && r8.fail_msg[0] == 0);
	assert_ok(hct_netsolver_optimum(sv, 0.01, 0.95, 1e-10, 0.01, 200, &r, &s));
	assert_int_equal(r.edge, 0);
	assert_rel(r.ho, r8.ho, 1e-9);
	assert_rel(r.delivery, r8.delivery, 1e-12);
	assert_close(s.hd[3], r.ho, 1e-15);  /* sol left at the optimum: the tube's H_d */
	/* the range ends within 0.01 below a failing H_r, where the law's own
	 * daughter hematocrit reaches 1 (and not at the end) */
	assert_true(r.hi < r.hi_fail && r.hi_fail - r.hi <= 0.01 && r.hi_fail < 0.95);
	assert_true(sep_daughter(r.hi) < 1 && sep_daughter(r.hi_fail) >= 1);
	assert_non_null(strstr(r.fail_msg, "segment 3"));
	assert_ok(hct_netsolver_delivery(sv, r.hi, &d, NULL, &s));
	assert_int_equal(hct_netsolver_delivery(sv, r.hi_fail, &d, NULL, &s), HCT_EDOMAIN);
	/* a lower end that fails: its own failure */
	assert_int_equal(hct_netsolver_optimum(sv, 0.9, 0.95, 1e-10, 0.01, 200, &r, &s),
			 HCT_EDOMAIN);
	expect_msg("at the lower end H_r = 0.9: ");
	/* a failure within htol of the lower end: nothing left to search */
	assert_int_equal(hct_netsolver_optimum(sv, 0.86, 0.949, 1e-10, 0.05, 200, &r, &s),
			 HCT_ENOCONV);
	expect_msg("within 0.05 of the lower end 0.86: no range left");
	assert_int_equal(hct_netsolver_optimum(sv, 0.01, 0.95, 1e-10, 0, 200, &r, &s),
			 HCT_EINVAL);
	hct_netsolver_free(sv);
	hct_network_free(&net);

	/* the delivery rises up to the failure: the optimum is beyond it */
	sep_net(&net1, true);
	assert_ok(hct_network_check(&net1, false));
	assert_ok(hct_netsolver_alloc(&net1, &o, &sv));
	assert_int_equal(hct_netsolver_optimum(sv, 0.01, 0.95, 1e-10, 0.01, 200, &r, &s),
			 HCT_ENOCONV);
	expect_msg("the red-cell delivery still rises at H_r = 0.8");
	expect_msg("the optimum lies where the solve fails");
	hct_netsolver_free(sv);
	hct_network_free(&net1);
}

/* Validation: each failure names its element. */
static void expect_fail(struct hct_network *net, const char *needle)
{
	int st = hct_network_check(net, true);
	assert_int_not_equal(st, HCT_OK);
	if (!strstr(hct_errmsg(), needle)) {
		print_error("message '%s' lacks '%s'\n", hct_errmsg(), needle);
		fail();
	}
	hct_network_free(net);
}

static void small(struct hct_network *net)
{
	hct_network_init(net);
	for (int i = 1; i <= 4; i++)
		assert_ok(hct_network_add_node(net, 10 * i, NULL));
	assert_ok(hct_network_add_segment(net, 1, 0, 1, 10, 100, NULL));
	assert_ok(hct_network_add_segment(net, 2, 1, 2, 10, 100, NULL));
	assert_ok(hct_network_add_segment(net, 3, 1, 3, 10, 100, NULL));
	for (int i = 0; i < 4; i += 2) {
		net->node[i].bc = HCT_BC_PRESSURE;
		net->node[i].value = 30 - i;
		net->node[i].hd = 0.4;
	}
	net->node[3].bc = HCT_BC_FLOW;
	net->node[3].value = -1;
}

static void test_validation(void **state)
{
	struct hct_network net;
	small(&net);
	assert_ok(hct_network_check(&net, true));
	hct_network_free(&net);

	small(&net);
	net.node[0].bc = net.node[2].bc = HCT_BC_FLOW;
	expect_fail(&net, "no pressure boundary");

	small(&net);
	assert_ok(hct_network_add_node(&net, 77, NULL));
	assert_ok(hct_network_add_node(&net, 78, NULL));
	assert_ok(hct_network_add_segment(&net, 9, 4, 5, 10, 100, NULL));
	net.node[5].bc = HCT_BC_FLOW;
	net.node[5].value = 0.5;
	net.node[5].hd = 0.3;
	expect_fail(&net, "node 77 among them");

	small(&net);
	net.node[3].bc = HCT_BC_NONE;
	expect_fail(&net, "node 40 is a dead end");

	small(&net);
	net.node[0].hd = 1.0;
	expect_fail(&net, "node 10: inflow hematocrit 1");

	small(&net);
	net.node[2].hd = NAN;
	expect_fail(&net, "node 30: a pressure boundary needs an inflow hematocrit");

	small(&net);
	net.seg[1].d = -3;
	expect_fail(&net, "segment 2: diameter");

	small(&net);
	net.seg[2].to = 0;
	net.seg[2].from = 0;
	expect_fail(&net, "segment 3 starts and ends at node 10");

	small(&net);
	net.seg[2].id = 2;
	expect_fail(&net, "segment 2 is defined twice");

	/* a law that does not admit a diameter, named by segment */
	small(&net);
	net.seg[1].d = 1.05;
	assert_ok(hct_network_check(&net, true));
	struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_NONE);
	struct hct_netsolver *sv;
	assert_int_not_equal(hct_netsolver_alloc(&net, &o, &sv), HCT_OK);
	assert_non_null(strstr(hct_errmsg(), "segment 2"));
	hct_network_free(&net);

	/* the Anderson depth: -1 (the default) chooses it, below is an error */
	o = mesh_opts(HCT_PHASESEP_NONE);
	assert_int_equal(hct_netsolve_default().maa, -1);
	assert_ok(hct_netsolve_check(&o));
	o.maa = 0;
	assert_ok(hct_netsolve_check(&o));
	o.maa = -2;
	assert_int_equal(hct_netsolve_check(&o), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "Anderson depth -2"));
	/* the relaxation radius: 4 by default, 0 (off) to 50 */
	o = mesh_opts(HCT_PHASESEP_NONE);
	assert_int_equal(o.relax_radius, 4);
	o.relax_radius = 0;
	assert_ok(hct_netsolve_check(&o));
	o.relax_radius = 50;
	assert_ok(hct_netsolve_check(&o));
	for (int k = 0; k < 2; k++) {
		o.relax_radius = k ? 51 : -1;
		assert_int_equal(hct_netsolve_check(&o), HCT_EINVAL);
		assert_non_null(strstr(hct_errmsg(), k ? "relaxation radius 51 is not in [0, 50]"
						       : "relaxation radius -1"));
	}
	/* threads: 0 (OpenMP's default) to HCT_NETSOLVE_MAXTHREADS */
	o = mesh_opts(HCT_PHASESEP_NONE);
	assert_int_equal(o.threads, 0);
	o.threads = HCT_NETSOLVE_MAXTHREADS;
	assert_ok(hct_netsolve_check(&o));
	for (int k = 0; k < 2; k++) {
		o.threads = k ? HCT_NETSOLVE_MAXTHREADS + 1 : -1;
		assert_int_equal(hct_netsolve_check(&o), HCT_EINVAL);
		assert_non_null(strstr(hct_errmsg(), k ? "thread count 257 is not in [0, 256]"
						       : "thread count -1"));
	}
}

static int read_text(const char *text, struct hct_network *net, struct hct_netread_info *info)
{
	FILE *f = fmemopen((void *)text, strlen(text), "r");
	assert_non_null(f);
	int st = hct_netread_stream(f, "t.net", HCT_NETFORMAT_AUTO, net, info);
	fclose(f);
	return st;
}

static void expect_read(const char *text, const char *needle)
{
	struct hct_network net;
	struct hct_netread_info info;
	int st = read_text(text, &net, &info);
	assert_int_equal(st, HCT_ESYNTAX);
	if (!strstr(hct_errmsg(), needle)) {
		print_error("message '%s' lacks '%s'\n", hct_errmsg(), needle);
		fail();
	}
}

/* The methods by name: a list parsed, printed back, checked; bad lists
 * rejected with the options unchanged. */
static void test_method_list(void **state)
{
	struct hct_netsolve_opts o = hct_netsolve_default();
	char buf[64];
	o.law = (struct hct_law){&hct_law_vivo1994, NULL};
	assert_null(o.method[0]);
	assert_string_equal(hct_netsolve_methods_str(&o, buf, sizeof buf), "auto");
	assert_ok(hct_netsolve_methods_parse(&o, "ptc,newton"));
	assert_ptr_equal(o.method[0], hct_netmethod_ptc);
	assert_ptr_equal(o.method[1], hct_netmethod_newton);
	assert_null(o.method[2]);
	assert_string_equal(hct_netsolve_methods_str(&o, buf, sizeof buf), "ptc,newton");
	assert_string_equal(hct_netsolve_methods_str(&o, buf, 6), "ptc,n");
	assert_ok(hct_netsolve_check(&o));
	const char *bad[] = {"magic", "newton,", "", "auto,newton", "newton,newton",
			     "fixedpoint,ptc,newton,continuation,ptc"};
	for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
		assert_int_equal(hct_netsolve_methods_parse(&o, bad[k]), HCT_EINVAL);
		assert_ptr_equal(o.method[0], hct_netmethod_ptc);
		assert_ptr_equal(o.method[1], hct_netmethod_newton);
	}
	assert_ok(hct_netsolve_methods_parse(&o, "fixedpoint,ptc,newton,continuation"));
	assert_string_equal(hct_netsolve_methods_str(&o, buf, sizeof buf),
			    "fixedpoint,ptc,newton,continuation");
	assert_ptr_equal(hct_netmethod_find("continuation"), hct_netmethod_continuation);
	assert_string_equal(hct_netmethod_name(hct_netmethod_fixedpoint), "fixedpoint");
	assert_null(hct_netmethod_find("auto"));
	/* set by hand: a method twice is refused by the check */
	o.method[1] = hct_netmethod_fixedpoint;
	assert_int_equal(hct_netsolve_check(&o), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "'fixedpoint' given twice"));
	/* and a pointer that is no method (compared, not followed) */
	o.method[1] = (const struct hct_netmethod *)&o;
	assert_int_equal(hct_netsolve_check(&o), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "method 2 is not a method"));
	assert_ok(hct_netsolve_methods_parse(&o, "auto"));
	assert_null(o.method[0]);
	assert_ok(hct_netsolve_check(&o));
}

/* opts.progress: once per iteration of each method, its iterations
 * counted from 1 in each method, names from the method list, a finite
 * change; and the solution bit for bit that without it. */
struct progress_log {
	long calls, bad;
	long last_iter;
	const char *last_method;
	bool seen[3];   /* newton, fixedpoint, ptc */
};

static void progress_count(void *ctx, const struct hct_netprogress *p)
{
	struct progress_log *g = ctx;
	static const char *const names[3] = {"newton", "fixedpoint", "ptc"};
	bool known = false;
	for (int k = 0; k < 3; k++)
		if (strcmp(p->method, names[k]) == 0)
			known = g->seen[k] = true;
	if (!known || !isfinite(p->change) || p->change < 0)
		g->bad++;
	/* within a method the count goes up by one; a new method starts at 1 */
	if (g->last_method && strcmp(g->last_method, p->method) == 0 ? p->iter != g->last_iter + 1
								       : p->iter != 1)
		g->bad++;
	g->last_method = p->method;
	g->last_iter = p->iter;
	g->calls++;
}

static void test_progress(void **state)
{
	struct hct_network net;
	honeycomb(200, hct_netgen_mesh_default().dmin, 7, &net);
	const char *lists[] = {"newton", "fixedpoint", "ptc"};
	for (int k = 0; k < 3; k++) {
		struct hct_netsolve_opts o = mesh_opts(HCT_PHASESEP_PRIES2005);
		struct hct_netsolver *sv, *sp;
		struct hct_netsol a, b;
		struct progress_log g = {0};
		assert_ok(hct_netsolve_methods_parse(&o, lists[k]));
		assert_null(o.progress);
		assert_ok(hct_netsolver_alloc(&net, &o, &sv));
		assert_ok(hct_netsolver_solve(sv, NAN, &a));
		o.progress = progress_count;
		o.progress_ctx = &g;
		assert_ok(hct_netsolver_alloc(&net, &o, &sp));
		assert_ok(hct_netsolver_solve(sp, NAN, &b));
		assert_true(g.calls >= 1);
		assert_int_equal(g.bad, 0);
		assert_true(g.seen[k]);
		if (k == 0)
			assert_true(g.calls <= b.newton_iters);
		if (k == 2)
			assert_true(g.calls >= b.ptc_iters && b.ptc_iters > 0);
		assert_memory_equal(a.p, b.p, net.nnode * sizeof *a.p);
		assert_memory_equal(a.q, b.q, net.nseg * sizeof *a.q);
		assert_memory_equal(a.hd, b.hd, net.nseg * sizeof *a.hd);
		assert_true(a.fnorm == b.fnorm && a.newton_iters == b.newton_iters &&
			    a.fp_iters == b.fp_iters && a.ptc_iters == b.ptc_iters);
		hct_netsolver_free(sv);
		hct_netsolver_free(sp);
	}
	hct_network_free(&net);
}

static void test_native_reader(void **state)
{
	struct hct_network net, back;
	struct hct_netread_info info;
	const char *text = "# a test\nhct-network 1\nunits Pa um3/s\n"
			   "node 1 0 0 0\nnode 2 30 40 0\n"
			   "seg 5 1 2 9.5 -   # length from coordinates\n"
			   "seg 6 2 3 8.25 61.5\nseg 7 2 4 7 80\n"
			   "pressure 1 2000 0.41\npressure 3 500\nflow 4 -1e4\n";
	assert_ok(read_text(text, &net, &info));
	assert_int_equal(info.format, HCT_NETFORMAT_NATIVE);
	assert_int_equal(net.nseg, 3);
	assert_int_equal(net.nnode, 4);
	assert_close(net.seg[0].l, 50, 1e-12);
	assert_close(net.pressure_unit, 1, 0);
	assert_close(net.flow_unit, 1e-18, 0);
	assert_true(net.node[2].bc == HCT_BC_PRESSURE && isnan(net.node[2].hd));
	/* written and read back */
	char *buf = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&buf, &len);
	assert_ok(hct_netread_write(m, &net, "round trip"));
	fclose(m);
	assert_ok(read_text(buf, &back, &info));
	assert_int_equal(back.nseg, 3);
	for (size_t k = 0; k < 3; k++) {
		assert_true(back.seg[k].d == net.seg[k].d && back.seg[k].l == net.seg[k].l);
		assert_int_equal(back.node[back.seg[k].to].id, net.node[net.seg[k].to].id);
	}
	free(buf);
	hct_network_free(&back);
	hct_network_free(&net);

	expect_read("hct-network 1\nseg 1 1 2 10 x\n", "t.net:2: length: 'x' is not a number");
	expect_read("hct-network 1\nseg 1 1 2 10\n", "t.net:2: seg: expected");
	expect_read("hct-network 1\nseg 1 1 2 10 5\npipe 3\n", "t.net:3: unknown keyword 'pipe'");
	expect_read("hct-network 1\nseg 1 1 2 10 5\npressure 9 3\n", "t.net:3: pressure: node 9");
	expect_read("hct-network 1\nseg 1 1 2 10 5\nflow 1 3 1.5\n", "t.net:3: node 1: inflow");
	expect_read("hct-network 1\nseg 1 1 2 10 -\n", "t.net:2: segment 1 has no length");
	expect_read("hct-network 1\nunits psi nl/min\n", "t.net:2: unknown pressure unit 'psi'");
	expect_read("hct-network 2\n", "t.net:1: a native network file starts");
	expect_read("just text\n", "cannot tell the format");
}

static void test_netflow_reader(void **state)
{
	const char *text = "title\n1 1 1 box\n1 1 1 grid\n1. x\n1. y\n4 z\n3 total\n"
			   "name type from to diam flow hd\n"
			   "1 5 1 2 10.5 3.0 0.4 *\n2 5 2 3 8.0 2.0 0.41 *\n3 1 2 4 8.0 1.0 0.4 *\n"
			   "4 number of nodes\nname x y z\n1 0 0 0 *\n2 100 0 0 *\n3 100 50 0 *\n"
			   "4 100 0 70 *\n"
			   "2 boundary nodes\nname type value hd po2\n1 2 3.0 0.4 40 *\n3 0 10 0.45 40 *\n";
	struct hct_network net;
	struct hct_netread_info info;
	assert_ok(read_text(text, &net, &info));
	assert_int_equal(info.format, HCT_NETFORMAT_NETFLOW);
	assert_int_equal(info.skipped_segments, 1);
	assert_int_equal(info.dropped_nodes, 1);
	assert_int_equal(net.nseg, 2);
	assert_close(net.seg[1].l, 50, 1e-12);
	assert_close(net.seg[0].q_ref, 3.0, 0);
	assert_ok(hct_network_check(&net, true));
	hct_network_free(&net);
	char bad[2048];
	snprintf(bad, sizeof bad, "%s", text);
	char *p = strstr(bad, "2 5 2 3 8.0");
	memcpy(p, "2 5 2 3 8.x", 11);
	expect_read(bad, "t.net:10: diameter: '8.x' is not a number");
	snprintf(bad, sizeof bad, "%s", text);
	p = strstr(bad, "3 0 10 0.45");
	memcpy(p, "3 7 10 0.45", 11);
	expect_read(bad, "t.net:21: node 3: boundary type 7");
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_tree_closed_form),
		cmocka_unit_test(test_mesh_conservation),
		cmocka_unit_test(test_threads_failure),
		cmocka_unit_test(test_block_preconditioner_exact),
		cmocka_unit_test(test_flow_reversal),
		cmocka_unit_test(test_successive_bifurcations),
		cmocka_unit_test(test_delivery_derivative),
		cmocka_unit_test(test_resolve_nearby),
		cmocka_unit_test(test_optimum_unsolvable_top),
		cmocka_unit_test(test_validation),
		cmocka_unit_test(test_method_list),
		cmocka_unit_test(test_progress),
		cmocka_unit_test(test_native_reader),
		cmocka_unit_test(test_netflow_reader),
	};
	return cmocka_run_group_tests_name("network", tests, NULL, NULL);
}
