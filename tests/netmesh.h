/* netmesh.h — the mesh case that the fast and the slow network tests both
 * run, on a honeycomb of a size each chooses: conservation of blood and
 * red cells at every node, with and without phase separation, and two
 * methods that solve the same equations.  Include after nettest.h. */
#ifndef HCT_NETMESH_H
#define HCT_NETMESH_H

static struct hct_pries_params mesh_pp;

/* The options the network tests solve with: the 1994 in vivo law, plasma
 * viscosity 1.137, tolerance 1e-12, phase separation ps. */
static inline struct hct_netsolve_opts mesh_opts(enum hct_phasesep ps)
{
	struct hct_netsolve_opts o = hct_netsolve_default();
	mesh_pp = hct_pries_default();
	o.law = (struct hct_law){&hct_law_vivo1994, &mesh_pp};
	o.phasesep = ps;
	o.plasma_visc = 1.137;
	o.tol = 1e-12;
	return o;
}

/* Two honeycombs of `segments` segments, seed[0] without phase separation
 * and seed[1] with it; opts gives the solver's options for a kind. */
static inline void mesh_conservation(size_t segments, const unsigned long long seed[2],
			      struct hct_netsolve_opts (*opts)(enum hct_phasesep))
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_network net;
	struct hct_netsolver *sv;
	struct hct_netsol s;
	g.segments = segments;
	const enum hct_phasesep kind[2] = {HCT_PHASESEP_NONE, HCT_PHASESEP_PRIES2005};
	for (int ps = 0; ps < 2; ps++) {
		struct hct_netsolve_opts o = opts(kind[ps]);
		g.seed = seed[ps];
		/* The pressures are absolute: a segment with a tiny pressure drop
		 * has its flow only to eps p/dp relative, which floors the residual
		 * of its nodes near 1e-11 here: solve to 1e-11 and require 1e-11
		 * (1e-12 holds on the rat mesentery, test_network_rat.c). */
		o.tol = 1e-11;
		assert_ok(hct_netgen_mesh(&g, &net));
		assert_ok(hct_network_check(&net, true));
		assert_ok(hct_netsolver_alloc(&net, &o, &sv));
		assert_ok(hct_netsolver_solve(sv, NAN, &s));
		check_conservation(&net, &s, 0, 1e-11);
		assert_true(s.err_blood <= 1e-11 && s.err_rbc <= 1e-11);
		assert_rel(s.q_in, s.q_out, 1e-12);
		assert_rel(s.rbc_in, s.rbc_out, 1e-12);
		assert_true(s.nreversed > 0);  /* the mesh has flow both ways */
		/* The fixed point (without phase separation) and the
		 * pseudo-transient continuation (with) solve the same equations:
		 * without phase separation the solution is unique and they agree;
		 * with it a mesh may have several steady states (on 3e3 segments,
		 * seed 1, the automatic method and the continuation reach two
		 * that differ by 6e-4 of the inflow in a flow), and each is a
		 * solution for the other. */
		struct hct_netsolve_opts of = o;
		struct hct_netsolver *sf;
		struct hct_netsol f;
		of.method[0] = ps ? hct_netmethod_ptc : hct_netmethod_fixedpoint;
		assert_ok(hct_netsolver_alloc(&net, &of, &sf));
		assert_ok(hct_netsolver_solve(sf, NAN, &f));
		check_conservation(&net, &f, 0, 1e-11);
		if (!ps)
			for (size_t k = 0; k < net.nseg; k++) {
				assert_close(f.q[k], s.q[k], 1e-9 * s.q_in);
				assert_close(f.hd[k], s.hd[k], 1e-9);
			}
		same_equations(&net, o, &f, 1e-9);
		same_equations(&net, of, &s, 1e-9);
		hct_netsolver_free(sf);
		hct_netsolver_free(sv);
		hct_network_free(&net);
	}
}

#endif
