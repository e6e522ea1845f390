/* test_laplace.c — the CHOLMOD pressure Laplacian against hand-solved
 * resistor networks: series and parallel conductances, parallel segments
 * between the same two free nodes (one matrix entry), prescribed flows,
 * refactorisation at new conductances, a network with no free node, and
 * conjugate gradients on a lagged factorisation (a honeycomb mesh: a
 * perturbation of rank k resolved in k + 1 iterations to the direct
 * solution, a perturbation of every conductance refused). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "core/status.h"
#include "net/laplace.h"
#include "net/network.h"
#include "net/network_gen.h"

#include <stdlib.h>
#include "../testutil.h"

/* 0 (p = 10) -- a -- 1 == b, c (parallel) == 2 -- d -- 3 (p = 0), and a
 * flow q into node 1. */
static void chain(struct hct_network *net)
{
	hct_network_init(net);
	for (int i = 0; i < 4; i++)
		assert_ok(hct_network_add_node(net, i + 1, NULL));
	assert_ok(hct_network_add_segment(net, 1, 0, 1, 10, 100, NULL));
	assert_ok(hct_network_add_segment(net, 2, 1, 2, 10, 100, NULL));
	assert_ok(hct_network_add_segment(net, 3, 2, 1, 10, 100, NULL));
	assert_ok(hct_network_add_segment(net, 4, 2, 3, 10, 100, NULL));
	net->node[0].bc = HCT_BC_PRESSURE;
	net->node[0].value = 10;
	net->node[0].hd = 0.4;
	net->node[3].bc = HCT_BC_PRESSURE;
	net->node[3].value = 0;
	net->node[3].hd = 0.4;
	assert_ok(hct_network_check(net, true));
}

static void test_series_parallel(void **state)
{
	struct hct_network net;
	struct hct_laplace *L;
	chain(&net);
	assert_ok(hct_laplace_alloc(&net, &L));
	const double pbc[4] = {10, NAN, NAN, 0};
	double b[4] = {0, 0, 0, 0}, p[4];
	/* G = 1, 2 + 3 in parallel, 0.5: resistances 1, 0.2, 2 in series */
	const double G1[4] = {1, 2, 3, 0.5};
	assert_false(hct_laplace_factored(L));
	assert_ok(hct_laplace_factor(L, G1));
	assert_true(hct_laplace_factored(L));
	assert_ok(hct_laplace_solve(L, b, pbc, p));
	double q = 10 / (1 + 0.2 + 2);
	assert_close(p[0], 10, 0);
	assert_close(p[3], 0, 0);
	assert_close(p[1], 10 - q * 1, 1e-14);
	assert_close(p[2], 2 * q, 1e-14);
	/* a flow of 3.2 into node 1: superposition with the same factor */
	b[1] = 3.2;
	assert_ok(hct_laplace_solve(L, b, pbc, p));
	/* node 1 sees 1 | (0.2 + 2) to the fixed pressures */
	double r = 1.0 * 2.2 / 3.2, dp1 = 3.2 * r;
	assert_close(p[1], 10 - q + dp1, 1e-13);
	assert_close(p[2], 2 * q + dp1 * 2 / 2.2, 1e-13);
	/* refactor at new conductances */
	const double G2[4] = {4, 1, 1, 4};
	b[1] = 0;
	assert_ok(hct_laplace_factor(L, G2));
	assert_ok(hct_laplace_solve(L, b, pbc, p));
	q = 10 / (0.25 + 0.5 + 0.25);
	assert_close(p[1], 10 - 0.25 * q, 1e-14);
	assert_close(p[2], 0.25 * q, 1e-14);
	/* a conductance that is not positive is refused, naming the segment */
	const double G3[4] = {1, 0, 1, 1};
	assert_int_equal(hct_laplace_factor(L, G3), HCT_EUNSTABLE);
	assert_false(hct_laplace_factored(L));  /* the old factor is gone too */
	assert_non_null(strstr(hct_errmsg(), "segment 2"));
	assert_int_equal(hct_laplace_solve(L, b, pbc, p), HCT_EINVAL);
	hct_laplace_free(L);
	hct_network_free(&net);
}

static void test_no_free_node(void **state)
{
	struct hct_network net;
	struct hct_laplace *L;
	hct_network_init(&net);
	assert_ok(hct_network_add_node(&net, 1, NULL));
	assert_ok(hct_network_add_node(&net, 2, NULL));
	assert_ok(hct_network_add_segment(&net, 1, 0, 1, 10, 100, NULL));
	for (int i = 0; i < 2; i++) {
		net.node[i].bc = HCT_BC_PRESSURE;
		net.node[i].value = 5 - i;
		net.node[i].hd = 0.4;
	}
	assert_ok(hct_network_check(&net, true));
	assert_ok(hct_laplace_alloc(&net, &L));
	const double G[1] = {1}, b[2] = {0, 0}, pbc[2] = {5, 4};
	double p[2];
	assert_ok(hct_laplace_factor(L, G));
	assert_ok(hct_laplace_solve(L, b, pbc, p));
	assert_close(p[0], 5, 0);
	assert_close(p[1], 4, 0);
	hct_laplace_free(L);
	hct_network_free(&net);
}

static void test_cg_lagged(void **state)
{
	struct hct_network net;
	struct hct_laplace *L;
	struct hct_netgen_mesh mp = hct_netgen_mesh_default();
	mp.segments = 3000;
	mp.seed = 3;
	assert_ok(hct_netgen_mesh(&mp, &net));
	assert_ok(hct_network_check(&net, true));
	const size_t N = net.nnode, S = net.nseg;
	double *G = malloc(S * sizeof *G), *b = malloc(N * sizeof *b), *pbc = malloc(N * sizeof *pbc),
	       *p = malloc(N * sizeof *p), *pd = malloc(N * sizeof *pd);
	assert_non_null(G && b && pbc && p && pd);
	for (size_t t = 0; t < S; t++)
		G[t] = pow(net.seg[t].d, 4) / net.seg[t].l;
	for (size_t i = 0; i < N; i++) {
		b[i] = 0;
		pbc[i] = net.node[i].value;
	}
	int it = -1;
	assert_ok(hct_laplace_alloc(&net, &L));
	assert_int_equal(hct_laplace_solve_cg(L, G, b, pbc, p, 1e-13, 5, &it), HCT_EINVAL);
	assert_ok(hct_laplace_factor(L, G));
	/* at the factored conductances: the first iterate is the solution */
	assert_ok(hct_laplace_solve_cg(L, G, b, pbc, p, 1e-13, 5, &it));
	assert_int_equal(it, 0);
	/* three conductances changed (one at a pressure node): rank 3 */
	size_t bnd = 0;
	while (net.node[net.seg[bnd].from].bc != HCT_BC_PRESSURE)
		bnd++;
	G[S / 3] *= 0.2;
	G[S / 2] *= 3;
	G[bnd] *= 0.5;
	assert_ok(hct_laplace_solve_cg(L, G, b, pbc, p, 1e-13, 10, &it));
	assert_true(it >= 1 && it <= 4);
	struct hct_laplace *D;
	assert_ok(hct_laplace_alloc(&net, &D));
	assert_ok(hct_laplace_factor(D, G));
	assert_ok(hct_laplace_solve(D, b, pbc, pd));
	double pmax = 0, err = 0;
	for (size_t i = 0; i < N; i++) {
		pmax = fmax(pmax, fabs(pd[i]));
		err = fmax(err, fabs(p[i] - pd[i]));
	}
	assert_true(err <= 1e-12 * pmax);
	/* every conductance changed by up to a factor 2: not in 3 iterations */
	unsigned long long x = 88172645463325252ULL;
	for (size_t t = 0; t < S; t++) {
		x ^= x << 13, x ^= x >> 7, x ^= x << 17;
		G[t] *= 0.5 + 1.5 * (double)(x >> 11) / 9007199254740992.0;
	}
	assert_int_equal(hct_laplace_solve_cg(L, G, b, pbc, p, 1e-13, 3, &it), HCT_ENOCONV);
	assert_int_equal(it, 3);
	assert_non_null(strstr(hct_errmsg(), "conjugate gradients"));
	hct_laplace_free(D);
	hct_laplace_free(L);
	free(G);
	free(b);
	free(pbc);
	free(p);
	free(pd);
	hct_network_free(&net);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_series_parallel),
		cmocka_unit_test(test_no_free_node),
		cmocka_unit_test(test_cg_lagged),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
