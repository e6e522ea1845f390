/* bench_law.c — the cost of one evaluation of each Pries law at many
 * vessels, by eval(D, H_d) and by eval_aux() after prepare() once per
 * vessel (as the network solver does): 1e5 vessels, D log-uniform in
 * 10-30 µm, H_d uniform in [0, 0.6), median of 7 passes; the two must
 * agree bit for bit.
 *
 * Usage: bench_law
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/status.h"
#include "rheo/law.h"
#include "rheo/pries.h"

#define NV 100000
#define REPEAT 7

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

int main(void)
{
	static double D[NV], H[NV], aux[NV * HCT_LAW_AUX];
	unsigned long long r = 88172645463325252ULL;
	for (int i = 0; i < NV; i++) {
		r ^= r << 13, r ^= r >> 7, r ^= r << 17;
		D[i] = 10 * pow(3.0, (double)(r >> 11) / 9007199254740992.0);
		r ^= r << 13, r ^= r >> 7, r ^= r << 17;
		H[i] = 0.6 * (double)(r >> 11) / 9007199254740992.0;
	}
	const char *names[] = {"vitro", "vivo1994", "vivo2005"};
	struct hct_pries_params pp = hct_pries_default();
	printf("%-9s %12s %12s %7s\n", "law", "eval_ns", "eval_aux_ns", "ratio");
	for (int l = 0; l < 3; l++) {
		const struct hct_law_type *t = hct_pries_law(names[l]);
		double te[REPEAT], ta[REPEAT], sum_e = 0, sum_a = 0;
		for (int i = 0; i < NV; i++)
			if (t->prepare(&pp, D[i], aux + (size_t)i * HCT_LAW_AUX)) {
				fprintf(stderr, "bench_law: %s\n", hct_errmsg());
				return 1;
			}
		for (int k = 0; k < REPEAT; k++) {
			struct hct_vessel v, w;
			double t0 = hct_clock_now();
			for (int i = 0; i < NV; i++) {
				t->eval(&pp, D[i], H[i], &v);
				sum_e += v.qt;
			}
			double t1 = hct_clock_now();
			for (int i = 0; i < NV; i++) {
				t->eval_aux(&pp, aux + (size_t)i * HCT_LAW_AUX, H[i], &w);
				sum_a += w.qt;
			}
			double t2 = hct_clock_now();
			te[k] = (t1 - t0) / NV * 1e9;
			ta[k] = (t2 - t1) / NV * 1e9;
		}
		if (sum_e != sum_a) {
			fprintf(stderr, "bench_law: %s: eval and eval_aux differ\n", names[l]);
			return 1;
		}
		qsort(te, REPEAT, sizeof *te, cmp);
		qsort(ta, REPEAT, sizeof *ta, cmp);
		printf("%-9s %12.1f %12.1f %7.2f\n", names[l], te[REPEAT / 2], ta[REPEAT / 2],
		       te[REPEAT / 2] / ta[REPEAT / 2]);
	}
	return 0;
}
