/* test_subptc.c — pseudo-transient continuation on a subset of the
 * unknowns: the subset's equations solved to the tolerance with the rest
 * untouched, the pseudo-time step that converges where Newton's diverges,
 * a singular Jacobian and a failing callback ending the solve at its best
 * iterate, and a part kept from one solve to the next. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "core/status.h"
#include "net/subptc.h"
#include "../testutil.h"

/* A chain: F_r = u_r^3 + u_r + (u_{r-1} + u_{r+1}) / 2 - b_r. */
#define NCHAIN 6
static sunindextype chain_ptr[NCHAIN + 1], chain_col[3 * NCHAIN];
static const double chain_b[NCHAIN] = {1, -2, 3, 0.5, -1, 2};

static void chain_pattern(void)
{
	sunindextype e = 0;
	for (int r = 0; r < NCHAIN; r++) {
		chain_ptr[r] = e;
		for (int c = r - 1; c <= r + 1; c++)
			if (c >= 0 && c < NCHAIN)
				chain_col[e++] = c;
	}
	chain_ptr[NCHAIN] = e;
}

static double chain_row(const double *u, int r)
{
	double nb = (r > 0 ? u[r - 1] : 0) + (r + 1 < NCHAIN ? u[r + 1] : 0);
	return u[r] * u[r] * u[r] + u[r] + nb / 2 - chain_b[r];
}

static int chain_res(void *ctx, const double *u, double *F)
{
	int *calls = ctx;
	++*calls;
	for (int r = 0; r < NCHAIN; r++)
		F[r] = chain_row(u, r);
	return HCT_OK;
}

static int chain_jac(void *ctx, const double *u, double *val)
{
	for (int r = 0; r < NCHAIN; r++)
		for (sunindextype q = chain_ptr[r]; q < chain_ptr[r + 1]; q++)
			val[q] = chain_col[q] == r ? 3 * u[r] * u[r] + 1 : 0.5;
	return HCT_OK;
}

static void test_chain_subset(void **state)
{
	static const double fs[NCHAIN] = {1, 1, 1, 1, 1, 1};
	int calls = 0;
	chain_pattern();
	struct hct_subptc *w;
	assert_ok(hct_subptc_alloc(NCHAIN, (size_t)chain_ptr[NCHAIN], &w));
	const struct hct_subptc_problem pb = {NCHAIN, chain_ptr, chain_col, fs, chain_res,
					      chain_jac, &calls};
	/* the subset out of order, both kinds of rows */
	const size_t idx[3] = {3, 1, 2};
	const unsigned char sh[3] = {1, 0, 1};
	double u[NCHAIN] = {0.3, 0, 0, 0, 0, -0.7}, u0[NCHAIN];
	memcpy(u0, u, sizeof u);
	const struct hct_subptc_opts o = {1, 1, 1e-13, 100, NULL};
	struct hct_subptc_stats st;
	assert_ok(hct_subptc_solve(w, &pb, idx, sh, 3, u, &o, &st));
	assert_true(st.converged && st.steps > 0 && st.f <= 1e-13 && st.f0 > 1);
	for (int a = 0; a < 3; a++)
		assert_true(fabs(chain_row(u, (int)idx[a])) <= 1e-13);
	/* the others untouched, bit for bit */
	assert_true(u[0] == u0[0] && u[4] == u0[4] && u[5] == u0[5]);
	/* a second subset with the same workspace: the local indices of the
	 * first were cleared */
	const size_t idx2[2] = {4, 5};
	const unsigned char sh2[2] = {1, 1};
	double u1[NCHAIN];
	memcpy(u1, u, sizeof u);
	assert_ok(hct_subptc_solve(w, &pb, idx2, sh2, 2, u, &o, &st));
	assert_true(st.converged);
	assert_true(fabs(chain_row(u, 4)) <= 1e-13 && fabs(chain_row(u, 5)) <= 1e-13);
	assert_memory_equal(u, u1, 4 * sizeof *u);
	/* a step that is not positive is refused */
	const struct hct_subptc_opts bad = {0, 1, 1e-13, 100, NULL};
	assert_int_equal(hct_subptc_solve(w, &pb, idx2, sh2, 2, u, &bad, &st), HCT_EINVAL);
	/* an empty subset is nothing to do */
	assert_ok(hct_subptc_solve(w, &pb, idx2, sh2, 0, u, &o, &st));
	assert_true(st.steps == 0 && !st.converged);
	hct_subptc_free(w);
}

/* A kept part: the second solve of the subset, from elsewhere, reuses
 * the pattern and analysis (none made) and the last factorisation's
 * pivots (none fresh), and reaches the same solution; the same part for
 * a subset of another size is refused. */
static void test_kept_part(void **state)
{
	static const double fs[NCHAIN] = {1, 1, 1, 1, 1, 1};
	int calls = 0;
	chain_pattern();
	struct hct_subptc *w;
	struct hct_subptc_part *keep = NULL;
	assert_ok(hct_subptc_alloc(NCHAIN, (size_t)chain_ptr[NCHAIN], &w));
	const struct hct_subptc_problem pb = {NCHAIN, chain_ptr, chain_col, fs, chain_res,
					      chain_jac, &calls};
	const size_t idx[4] = {1, 2, 3, 4};
	const unsigned char sh[4] = {1, 1, 1, 1};
	const struct hct_subptc_opts o = {1, 1, 1e-13, 100, &keep};
	struct hct_subptc_stats st;
	double u[NCHAIN] = {0.3, 0, 0, 0, 0, -0.7}, ref[NCHAIN];
	assert_ok(hct_subptc_solve(w, &pb, idx, sh, 4, u, &o, &st));
	assert_non_null(keep);
	assert_true(st.converged && st.analyses == 1 && st.factorisations >= 1);
	memcpy(ref, u, sizeof u);
	/* from elsewhere: the same equations and pivots */
	for (int a = 0; a < 4; a++)
		u[idx[a]] += 0.05 * (a + 1);
	assert_ok(hct_subptc_solve(w, &pb, idx, sh, 4, u, &o, &st));
	assert_true(st.converged && st.steps > 0);
	assert_int_equal(st.analyses, 0);
	assert_int_equal(st.factorisations, 0);
	for (int r = 0; r < NCHAIN; r++)
		assert_close(u[r], ref[r], 1e-12);
	/* another subset with the same workspace keeps none and is unharmed */
	const size_t idx2[2] = {4, 5};
	const unsigned char sh2[2] = {1, 1};
	const struct hct_subptc_opts o2 = {1, 1, 1e-13, 100, NULL};
	assert_ok(hct_subptc_solve(w, &pb, idx2, sh2, 2, u, &o2, &st));
	assert_true(st.converged && st.analyses == 1);
	/* the kept part given a subset of another size */
	assert_int_equal(hct_subptc_solve(w, &pb, idx2, sh2, 2, u, &o, &st), HCT_EINVAL);
	hct_subptc_part_free(keep);
	hct_subptc_part_free(NULL);
	hct_subptc_free(w);
}

/* One unknown; F = atan(u) (kind 0), u^2 + 1 (kind 1: no root, J = 0 at
 * 0), atan(u) failing with HCT_EDOMAIN on the third evaluation (2), or
 * 1 + 1e-320 u (3: a subnormal J, whose step overflows), refusing a u
 * that is not finite as the network's rules do. */
static const sunindextype one_ptr[2] = {0, 1}, one_col[1] = {0};
struct one {
	int kind, calls;
};

static int one_res(void *ctx, const double *u, double *F)
{
	struct one *p = ctx;
	if (p->kind == 2 && ++p->calls == 3)
		return hct_error(HCT_EDOMAIN, "test: out of the domain");
	if (p->kind == 3) {
		if (!isfinite(u[0]))
			return hct_error(HCT_EINVAL, "test: u = %g", u[0]);
		F[0] = 1 + 1e-320 * u[0];
		return HCT_OK;
	}
	F[0] = p->kind == 1 ? u[0] * u[0] + 1 : atan(u[0]);
	return HCT_OK;
}

static int one_jac(void *ctx, const double *u, double *val)
{
	const struct one *p = ctx;
	val[0] = p->kind == 3 ? 1e-320 : p->kind == 1 ? 2 * u[0] : 1 / (1 + u[0] * u[0]);
	return HCT_OK;
}

static void test_pseudo_time(void **state)
{
	static const double fs[1] = {1};
	struct one p = {0, 0};
	struct hct_subptc *w;
	assert_ok(hct_subptc_alloc(1, 1, &w));
	const struct hct_subptc_problem pb = {1, one_ptr, one_col, fs, one_res, one_jac, &p};
	const size_t idx[1] = {0};
	const unsigned char sh[1] = {1};
	struct hct_subptc_stats st;
	/* Newton (dt = 1e12) on atan from 10 diverges: the result is the
	 * best iterate, the start */
	double u = 10;
	struct hct_subptc_opts o = {1e12, 1e12, 1e-14, 50, NULL};
	assert_ok(hct_subptc_solve(w, &pb, idx, sh, 1, &u, &o, &st));
	assert_false(st.converged);
	assert_true(u == 10 && st.f == atan(10.0));
	/* steps of at least dt = 1 relax to the root */
	o.dt0 = o.dt_min = 1;
	assert_ok(hct_subptc_solve(w, &pb, idx, sh, 1, &u, &o, &st));
	assert_true(st.converged && fabs(u) <= 1e-14 && st.steps < 50);
	hct_subptc_free(w);
}

static void test_singular_and_failure(void **state)
{
	static const double fs[1] = {1};
	struct one p = {1, 0};
	struct hct_subptc *w;
	assert_ok(hct_subptc_alloc(1, 1, &w));
	const struct hct_subptc_problem pb = {1, one_ptr, one_col, fs, one_res, one_jac, &p};
	const size_t idx[1] = {0};
	const unsigned char unshifted[1] = {0}, sh[1] = {1};
	struct hct_subptc_stats st;
	/* unshifted row, J = 0 at the start: singular, no step taken */
	double u = 0;
	const struct hct_subptc_opts o = {1, 1, 1e-14, 50, NULL};
	assert_ok(hct_subptc_solve(w, &pb, idx, unshifted, 1, &u, &o, &st));
	assert_true(!st.converged && st.steps == 0 && u == 0 && st.f == 1);
	/* a callback's failure is returned; u holds the best iterate so far:
	 * the third evaluation fails, after two steps, and the best is the
	 * iterate of the first step, u1 = 10 - atan(10) / (1/101 + 1) */
	p.kind = 2;
	u = 10;
	assert_int_equal(hct_subptc_solve(w, &pb, idx, sh, 1, &u, &o, &st), HCT_EDOMAIN);
	assert_int_equal(st.steps, 2);
	assert_close(u, 10 - atan(10.0) / (1.0 / 101 + 1), 1e-14);
	/* a step that is not finite is not taken: the solve ends at the best
	 * iterate (the start), where taking it would pass u = -inf to the
	 * callback */
	p.kind = 3;
	u = 0;
	assert_ok(hct_subptc_solve(w, &pb, idx, unshifted, 1, &u, &o, &st));
	assert_true(!st.converged && st.steps == 0 && u == 0 && st.f == 1);
	hct_subptc_free(w);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_chain_subset),
		cmocka_unit_test(test_kept_part),
		cmocka_unit_test(test_pseudo_time),
		cmocka_unit_test(test_singular_and_failure),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
