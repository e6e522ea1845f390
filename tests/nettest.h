/* nettest.h — checks of network solutions shared by the network tests:
 * conservation recomputed from the solution, and a solution that Newton
 * accepts at once.  Include after <cmocka.h>, net/network_solve.h and
 * testutil.h. */
#ifndef HCT_NETTEST_H
#define HCT_NETTEST_H

/* Conservation at every node, recomputed here from the solution. */
static inline void check_conservation(const struct hct_network *net, const struct hct_netsol *s,
			       double qmin, double tol)
{
	for (size_t i = 0; i < net->nnode; i++) {
		const struct hct_net_node *nd = &net->node[i];
		double in = 0, out = 0, rin = 0, rout = 0;
		for (size_t k = 0; k < net->nseg; k++) {
			const struct hct_net_segment *g = &net->seg[k];
			double f = g->to == i ? s->q[k] : g->from == i ? -s->q[k] : 0;  /* into i */
			if (f > 0)
				in += f, rin += f * s->hd[k];
			else
				out -= f, rout -= f * s->hd[k];
		}
		if (nd->bc != HCT_BC_NONE || (qmin > 0 && fmax(in, out) < qmin))
			continue;  /* boundary nodes balance by definition */
		assert_close(in, out, tol * fmax(in, out));
		assert_close(rin, rout, tol * fmax(rin, rout) + 1e-15 * fmax(in, out));
	}
}

/* The solution ref (of another method) is a solution of o's equations
 * too: Newton started from its hematocrits stops at once, on it. */
static inline void same_equations(const struct hct_network *net, struct hct_netsolve_opts o,
			   const struct hct_netsol *ref, double tol)
{
	struct hct_netsolver *sv;
	struct hct_netsol s;
	o.method[0] = hct_netmethod_newton;
	o.tol = fmax(o.tol, 1e-10);  /* a restart lands on the round-off floor, 1.03e-11 */
	assert_ok(hct_netsolver_alloc(net, &o, &sv));
	assert_ok(hct_netsolver_guess(sv, ref->hd, NAN));
	assert_ok(hct_netsolver_solve(sv, NAN, &s));
	assert_true(s.newton_iters <= 2);
	for (size_t k = 0; k < net->nseg; k++) {
		assert_close(s.q[k], ref->q[k], tol * ref->q_in);
		assert_close(s.hd[k], ref->hd[k], tol);
	}
	hct_netsolver_free(sv);
}

#endif
