/* bench_laplace.c — the pressure Laplacian of honeycomb meshes (CHOLMOD):
 * nodes, entries of the factor, and the median time of a numeric
 * factorisation and of a solve, at conductances pi D^4 / (128 L) of the
 * mesh's segments.
 *
 * Usage: bench_laplace [SEGMENTS...]   (default 1e4 1e5)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/clock.h"
#include "core/status.h"
#include "net/laplace.h"
#include "net/network_gen.h"

#define REPEAT 7

static int bench(long segments)
{
	struct hct_netgen_mesh g = hct_netgen_mesh_default();
	struct hct_network net;
	struct hct_laplace *L;
	g.segments = segments;
	if (hct_netgen_mesh(&g, &net) || hct_network_check(&net, true) ||
	    hct_laplace_alloc(&net, &L)) {
		fprintf(stderr, "bench_laplace: %s\n", hct_errmsg());
		return 1;
	}
	double *G = malloc(net.nseg * sizeof *G), *b = calloc(net.nnode, sizeof *b),
	       *pbc = malloc(net.nnode * sizeof *pbc), *p = malloc(net.nnode * sizeof *p);
	double tf[REPEAT], ts[REPEAT];
	for (size_t k = 0; k < net.nseg; k++)
		G[k] = pow(net.seg[k].d, 4) / (128 * net.seg[k].l);
	for (size_t i = 0; i < net.nnode; i++)
		pbc[i] = net.node[i].value;
	for (int r = 0; r < REPEAT; r++) {
		double t0 = hct_clock_now();
		if (hct_laplace_factor(L, G))
			break;
		double t1 = hct_clock_now();
		if (hct_laplace_solve(L, b, pbc, p))
			break;
		tf[r] = t1 - t0;
		ts[r] = hct_clock_now() - t1;
	}
	printf("%9zu %9zu %10.0f %12.3f %10.3f\n", net.nseg, net.nnode,
	       hct_laplace_factor_nnz(L), 1e3 * hct_median(tf, REPEAT),
	       1e3 * hct_median(ts, REPEAT));
	free(G);
	free(b);
	free(pbc);
	free(p);
	hct_laplace_free(L);
	hct_network_free(&net);
	return 0;
}

int main(int argc, char **argv)
{
	printf("%9s %9s %10s %12s %10s\n", "segments", "nodes", "nnz_L", "factor_ms", "solve_ms");
	if (argc < 2)
		return bench(10000) || bench(100000);
	for (int a = 1; a < argc; a++)
		if (bench(atol(argv[a])))
			return 1;
	return 0;
}
