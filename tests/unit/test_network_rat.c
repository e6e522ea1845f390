/* test_network_rat.c — regression against NetFlowV2 on the rat mesentery
 * (data/rat-mesentery-netflow.dat, 1130 segments): with NetFlowV2's
 * settings (in vivo 1994 law, W = 1.1 um, plasma 1.0466 cP, mcv 55 fL,
 * Pries & Secomb 2005 phase separation) the flows stored in the file are
 * reproduced within 1% and the hematocrits within 0.01 (NetFlowV2 ran in
 * single precision to tolerances of 1e-3), and blood and red cells are
 * conserved at every node to 1e-12 relative.  The sensitivity of the
 * delivery with GMRES: every inflow of the mesentery is a flow boundary,
 * so dQ_rbc/dH_o is the fixed inflow Q_in exactly, as KLU finds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>

#include "core/status.h"
#include "net/netread.h"
#include "net/network_solve.h"
#include "rheo/pries.h"
#include "../testutil.h"

static void test_rat_mesentery(void **state)
{
	struct hct_network net;
	struct hct_netread_info info;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	struct hct_pries_params pp = hct_pries_default();
	struct hct_netsolve_opts o = hct_netsolve_default();
	assert_ok(hct_netread_file("data/rat-mesentery-netflow.dat", HCT_NETFORMAT_AUTO, &net,
				   &info));
	assert_int_equal(info.format, HCT_NETFORMAT_NETFLOW);
	assert_int_equal(net.nseg, 1130);
	assert_int_equal(net.nnode, 972);
	assert_ok(hct_network_check(&net, true));
	pp.w = 1.1;
	o.law = (struct hct_law){&hct_law_vivo1994, &pp};
	o.plasma_visc = 1.0466;
	o.mcv = 55;
	o.phasesep = HCT_PHASESEP_PRIES2005;
	o.tol = 1e-12;
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	double dq = 0, dh = 0;
	for (size_t k = 0; k < net.nseg; k++) {
		dq = fmax(dq, fabs(s.q[k] - net.seg[k].q_ref) / fabs(net.seg[k].q_ref));
		dh = fmax(dh, fabs(s.hd[k] - net.seg[k].hd_ref));
		assert_true(s.q[k] * net.seg[k].q_ref > 0);  /* same directions */
	}
	printf("rat mesentery: max |dQ|/|Q| = %.3g, max |dHd| = %.3g, %ld Newton iterations, "
	       "conservation blood %.3g red cells %.3g\n", dq, dh, s.newton_iters, s.err_blood,
	       s.err_rbc);
	assert_true(dq <= 0.01);
	assert_true(dh <= 0.01);
	assert_true(s.err_blood <= 1e-12 && s.err_rbc <= 1e-12);
	assert_rel(s.rbc_in, s.rbc_out, 1e-12);
	/* without the mcv correction the agreement is lost: the test sees it */
	hct_netsolver_free(sv);
	o.mcv = 92;
	assert_ok(hct_netsolver_alloc(&net, &o, &sv));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	dh = 0;
	for (size_t k = 0; k < net.nseg; k++)
		dh = fmax(dh, fabs(s.hd[k] - net.seg[k].hd_ref));
	assert_true(dh > 0.01);
	hct_netsolver_free(sv);
	hct_network_free(&net);
}

/* GMRES's own sensitivity solve sees node rows scaled by 1/throughput,
 * over four decades on the mesentery (35 flow boundaries, one pressure
 * node).  With the unknowns' scales on the right of right-preconditioned
 * GMRES that spread entered its operator, and the solve stopped at
 * 300 iterations; with the residuals' scales on both sides the operator
 * is the preconditioned Jacobian, clustered near 1. */
static void test_rat_gmres_sensitivity(void **state)
{
	struct hct_network net;
	struct hct_netread_info info;
	struct hct_netsolver *sg, *sk;
	struct hct_netsol s;
	struct hct_pries_params pp = hct_pries_default();
	struct hct_netsolve_opts o = hct_netsolve_default();
	assert_ok(hct_netread_file("data/rat-mesentery-netflow.dat", HCT_NETFORMAT_AUTO, &net,
				   &info));
	assert_ok(hct_network_check(&net, true));
	pp.w = 1.1;
	o.law = (struct hct_law){&hct_law_vivo1994, &pp};
	o.linsol = HCT_NETSOLVE_GMRES;
	assert_ok(hct_netsolver_alloc(&net, &o, &sg));
	o.linsol = HCT_NETSOLVE_KLU;
	assert_ok(hct_netsolver_alloc(&net, &o, &sk));
	const double hr = 0.4817;
	double d, dd, dk, ddk;
	assert_ok(hct_netsolver_delivery(sg, hr, &d, &dd, &s));
	const double q_in = s.q_in;
	assert_ok(hct_netsolver_delivery(sk, hr, &dk, &ddk, &s));
	assert_rel(d, dk, 1e-10);
	assert_rel(d, hr * q_in, 1e-12);
	assert_rel(dd, q_in, 1e-10);
	assert_rel(dd, ddk, 1e-10);
	hct_netsolver_free(sk);
	hct_netsolver_free(sg);
	hct_network_free(&net);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rat_mesentery),
		cmocka_unit_test(test_rat_gmres_sensitivity),
	};
	return cmocka_run_group_tests_name("network_rat", tests, NULL, NULL);
}
