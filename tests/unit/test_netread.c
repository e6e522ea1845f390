/* test_netread.c — hostile network files: counts that would wrap an
 * allocation's size or exceed the file, values outside the bounds of
 * network.h, segment names given twice, each refused with the file and
 * line, as are the check's failures after reading; the checked sizes of
 * core/mem; and a network with nothing to drive a flow, solved exactly
 * (zero flow) instead of not converging. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"
#include "core/status.h"
#include "net/netread.h"
#include "net/network_solve.h"
#include "rheo/pries.h"
#include "../testutil.h"

/* A NetFlowV2 file of three segments (one not flowing), four nodes and
 * two boundary nodes; the counts are format arguments. */
#define NETFLOW_FMT                                                                       \
	"title\n1 1 1 box\n1 1 1 grid\n1. x\n1. y\n4 z\n%s total\n"                        \
	"name type from to diam flow hd\n"                                                  \
	"1 5 1 2 %s 3.0 0.4 *\n%s 5 2 3 8.0 2.0 0.41 *\n3 1 2 4 8.0 1.0 0.4 *\n"             \
	"%s number of nodes\nname x y z\n1 %s 0 0 *\n2 100 0 0 *\n3 100 50 0 *\n"            \
	"4 100 0 70 *\n"                                                                    \
	"%s boundary nodes\nname type value hd po2\n1 2 %s 0.4 40 *\n3 0 10 0.45 40 *\n"

struct nf {
	const char *nseg, *d1, *name2, *nnod, *x1, *nbc, *q1;
};

static const struct nf nf_ok = {"3", "10.5", "2", "4", "0", "2", "3.0"};

static char *netflow(struct nf v)
{
	static char buf[4096];
	snprintf(buf, sizeof buf, NETFLOW_FMT, v.nseg, v.d1, v.name2, v.nnod, v.x1, v.nbc, v.q1);
	return buf;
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
	if (st != HCT_ESYNTAX)
		print_error("'%s' read with status %d: %s\n", text, st, st ? hct_errmsg() : "");
	assert_int_equal(st, HCT_ESYNTAX);
	if (!strstr(hct_errmsg(), needle)) {
		print_error("message '%s' lacks '%s'\n", hct_errmsg(), needle);
		fail();
	}
	assert_null(net.seg);
	assert_null(net.node);
}

static void test_mem(void **state)
{
	(void)state;
	size_t r = 7;
	void *p = (void *)&r;
	assert_true(hct_mem_mul(3, 5, &r));
	assert_int_equal(r, 15);
	assert_true(hct_mem_mul(SIZE_MAX, 1, &r));
	assert_int_equal(r, SIZE_MAX);
	assert_true(hct_mem_mul(SIZE_MAX, 0, &r));
	assert_int_equal(r, 0);
	r = 7;
	/* 2^61 + 1 elements of 8 bytes wrapped to 8 bytes unchecked */
	assert_false(hct_mem_mul(((size_t)1 << 61) + 1, 8, &r));
	assert_false(hct_mem_mul(SIZE_MAX / 2 + 1, 2, &r));
	assert_int_equal(r, 7);
	assert_int_equal(hct_mem_alloc_array(&p, ((size_t)1 << 61) + 1, 56, "the segments"),
			 HCT_ENOMEM);
	assert_null(p);
	assert_non_null(strstr(hct_errmsg(), "out of memory for the segments (2305843009213693953 "
				  "elements)"));
	assert_ok(hct_mem_alloc_array(&p, 0, 8, "nothing"));
	assert_non_null(p);
	free(p);
	double *q = NULL;
	assert_ok(hct_mem_alloc_array((void **)&q, 3, sizeof *q, "three"));
	q[2] = 2.5;
	assert_int_equal(hct_mem_resize((void **)&q, SIZE_MAX / 4, sizeof *q, "too many"),
			 HCT_ENOMEM);
	assert_close(q[2], 2.5, 0);  /* left as it was */
	free(q);
}

static void test_netflow_counts(void **state)
{
	(void)state;
	struct hct_network net;
	struct hct_netread_info info;
	struct nf v = nf_ok;
	assert_ok(read_text(netflow(v), &net, &info));
	assert_int_equal(net.nseg, 2);
	assert_int_equal(net.seg[0].line, 9);
	assert_int_equal(net.seg[1].line, 10);
	hct_network_free(&net);
	/* 2^61 + 1 segments: 56 bytes allocated and the segments written past */
	v.nseg = "2305843009213693953";
	expect_read(netflow(v), "t.net:7: 2305843009213693953 segments, but the file has only "
		    "13 lines after line 8");
	v.nseg = "9223372036854775807";
	expect_read(netflow(v), "t.net:7: 9223372036854775807 segments");
	v.nseg = "14";
	expect_read(netflow(v), "t.net:7: 14 segments, but the file has only 13 lines");
	/* node counts that wrapped (n + 1) * 8 to 0 */
	v = nf_ok;
	v.nnod = "2305843009213693951";
	expect_read(netflow(v), "t.net:12: 2305843009213693951 nodes, but the file has only 8 "
		    "lines after line 13");
	v.nnod = "9223372036854775807";
	expect_read(netflow(v), "t.net:12: 9223372036854775807 nodes");
	v.nnod = "-1";
	expect_read(netflow(v), "t.net:12: the number of nodes: -1 is negative");
	v = nf_ok;
	v.nbc = "3";
	expect_read(netflow(v), "t.net:18: 3 boundary nodes, but the file has only 2 lines after "
		    "line 19");
	v.nbc = "4611686018427387905";
	expect_read(netflow(v), "t.net:18: 4611686018427387905 boundary nodes");
	/* a count that fits, and lines that are not what it promises */
	v = nf_ok;
	v.nseg = "5";
	expect_read(netflow(v), "t.net:12: segment line: expected");
}

static void test_netflow_values(void **state)
{
	(void)state;
	struct nf v = nf_ok;
	v.name2 = "1";
	expect_read(netflow(v), "t.net:10: segment 1 is defined twice (first on line 9)");
	v = nf_ok;
	v.d1 = "1.5e14";
	expect_read(netflow(v), "t.net:9: segment 1: diameter 1.5e+14 um is outside [0.1, 100000] um");
	v.d1 = "0.05";
	expect_read(netflow(v), "t.net:9: segment 1: diameter 0.05 um is outside");
	v = nf_ok;
	v.x1 = "9e18";
	expect_read(netflow(v), "t.net:14: node 1: coordinate x = 9e+18 um is beyond +-1e+06 um");
	v.x1 = "99.9999";  /* 1e-4 um from node 2 */
	expect_read(netflow(v), "t.net:9: segment 1: length 0.0001 um is outside [0.001, 1e+07] um "
		    "(from the coordinates of nodes 1 and 2)");
	v = nf_ok;
	v.q1 = "1e308";
	expect_read(netflow(v), "t.net:20: node 1: flow 1e+308 nl/min is beyond +-6e+10 nl/min");
	v.q1 = "-6.1e10";
	expect_read(netflow(v), "t.net:20: node 1: flow -6.1e+10 nl/min is beyond");
}

static void test_native_values(void **state)
{
	(void)state;
	struct hct_network net;
	struct hct_netread_info info;
	assert_ok(read_text("hct-network 1\n# c\nseg 1 1 2 10 5\n\nseg 2 2 3 100000 1e7\n"
			    "pressure 1 75006 0.4\nflow 3 -6e10\n", &net, &info));
	assert_int_equal(net.seg[0].line, 3);
	assert_int_equal(net.seg[1].line, 5);
	assert_ok(hct_network_check(&net, true));
	hct_network_free(&net);
	expect_read("hct-network 1\nseg 1 1 2 10 5\nseg 2 2 3 10 5\nseg 1 3 4 10 5\n",
		    "t.net:4: segment 1 is defined twice (first on line 2)");
	expect_read("hct-network 1\nseg 1 1 2 100001 5\n", "t.net:2: segment 1: diameter 100001 um "
		    "is outside [0.1, 100000] um");
	expect_read("hct-network 1\nseg 1 1 2 10 1.1e7\n", "t.net:2: segment 1: length 1.1e+07 um "
		    "is outside [0.001, 1e+07] um");
	expect_read("hct-network 1\nnode 1 0 0 -1.1e6\n", "t.net:2: node 1: coordinate z = "
		    "-1.1e+06 um is beyond +-1e+06 um");
	expect_read("hct-network 1\nnode 1 0 0 0\nnode 2 2e6 0 0\n", "t.net:3: node 2: coordinate x");
	expect_read("hct-network 1\nnode 1 0 0 0\nnode 2 0 0 1e-4\nseg 1 1 2 10 -\n",
		    "t.net:4: segment 1: length 0.0001 um is outside [0.001, 1e+07] um (from the "
		    "coordinates of nodes 1 and 2)");
	expect_read("hct-network 1\nseg 1 1 2 10 5\npressure 1 -75007\n",
		    "t.net:3: node 1: pressure -75007 mmHg is beyond +-75006.2 mmHg (1e+07 Pa)");
	expect_read("hct-network 1\nunits kPa ul/min\nseg 1 1 2 10 5\npressure 1 1.1e4\n",
		    "t.net:4: node 1: pressure 11000 kPa is beyond +-10000 kPa");
	expect_read("hct-network 1\nunits kPa ul/min\nseg 1 1 2 10 5\nflow 2 1e308 0.4\n",
		    "t.net:4: node 2: flow 1e+308 ul/min is beyond +-6e+07 ul/min (0.001 m^3/s)");
}

/* A network built in memory is held to the same bounds by the check. */
static void test_check_bounds(void **state)
{
	(void)state;
	struct hct_network net;
	size_t a, b;
	hct_network_init(&net);
	assert_ok(hct_network_add_node(&net, 1, &a));
	assert_ok(hct_network_add_node(&net, 2, &b));
	assert_ok(hct_network_add_segment(&net, 7, a, b, 2e5, 100, NULL));
	net.node[a].bc = net.node[b].bc = HCT_BC_PRESSURE;
	net.node[a].value = 20;
	net.node[b].value = 10;
	assert_int_equal(hct_network_check(&net, false), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "segment 7: diameter 200000 um is outside"));
	net.seg[0].d = 10;
	net.seg[0].l = 1e-4;
	assert_int_equal(hct_network_check(&net, false), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "segment 7: length 0.0001 um is outside"));
	net.seg[0].l = 100;
	net.node[b].x = net.node[b].y = 0;
	net.node[b].z = 3e6;
	assert_int_equal(hct_network_check(&net, false), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "node 2: coordinate z = 3e+06 um is beyond"));
	net.node[b].z = 0;
	net.node[a].value = 1e300;
	assert_int_equal(hct_network_check(&net, false), HCT_EINVAL);
	assert_non_null(strstr(hct_errmsg(), "node 1: pressure 1e+300 mmHg is beyond"));
	net.node[a].value = 20;
	assert_ok(hct_network_check(&net, false));
	hct_network_free(&net);
}

/* The check after reading names the line of the element at fault: a
 * node's boundary line (else its coordinates line), the segment of a dead
 * end or of a disconnected part; none for a missing pressure boundary. */
static void expect_checked(const char *text, bool require_hd, size_t want, const char *needle)
{
	struct hct_network net;
	struct hct_netread_info info;
	size_t line = 99;
	assert_ok(read_text(text, &net, &info));
	assert_int_equal(hct_network_check_line(&net, require_hd, &line), HCT_EINVAL);
	if (!strstr(hct_errmsg(), needle)) {
		print_error("message '%s' lacks '%s'\n", hct_errmsg(), needle);
		fail();
	}
	assert_int_equal(line, want);
	hct_network_free(&net);
}

static size_t node_line(const struct hct_network *net, long id)
{
	for (size_t i = 0; i < net->nnode; i++)
		if (net->node[i].id == id)
			return net->node[i].line;
	fail();
	return 0;
}

static void test_check_lines(void **state)
{
	(void)state;
	struct hct_network net;
	struct hct_netread_info info;
	size_t line = 99;
	/* the boundary line wins over the coordinates line, in either order */
	assert_ok(read_text("hct-network 1\nnode 1 0 0 0\nnode 3 0 0 7\nseg 1 1 2 10 5\n"
			    "seg 2 2 3 10 -\npressure 1 30 0.4\npressure 3 20 0.4\nnode 2 0 0 2.5\n",
			    &net, &info));
	assert_int_equal(node_line(&net, 1), 6);
	assert_int_equal(node_line(&net, 2), 8);
	assert_int_equal(node_line(&net, 3), 7);
	assert_ok(hct_network_check_line(&net, true, &line));
	hct_network_free(&net);
	/* NetFlowV2: node 1 on its boundary line 20, node 2 on its line 15 */
	assert_ok(read_text(netflow(nf_ok), &net, &info));
	assert_int_equal(node_line(&net, 1), 20);
	assert_int_equal(node_line(&net, 2), 15);
	assert_int_equal(node_line(&net, 3), 21);
	hct_network_free(&net);

	expect_checked("hct-network 1\nseg 1 1 2 10 5\n\npressure 1 40\npressure 2 10 0.4\n", true,
		     4, "node 1: a pressure boundary needs an inflow hematocrit");
	expect_checked("hct-network 1\nseg 1 1 2 10 5\nseg 2 2 3 10 5\npressure 1 40 0.45\n"
		     "pressure 3 10 0.45\nflow 2 5\n", true, 6,
		     "node 2: a flow boundary with inflow needs an inflow hematocrit");
	expect_checked("hct-network 1\nseg 1 1 2 10 5\nnode 9 0 0 0\npressure 1 20 0.4\n"
		     "pressure 2 10 0.4\n", true, 3, "node 9 belongs to no segment");
	expect_checked("hct-network 1\nseg 1 1 2 10 5\nseg 2 2 3 10 5\npressure 1 20 0.4\n"
		     "pressure 2 10 0.4\n", true, 3, "node 3 is a dead end");
	expect_checked("hct-network 1\nseg 1 1 2 10 5\nseg 2 3 4 10 5\npressure 1 20 0.4\n"
		     "pressure 2 10 0.4\nflow 3 1 0.4\nflow 4 -1\n", true, 3, "node 3 among them");
	expect_checked("hct-network 1\nseg 1 1 2 10 5\nflow 1 2 0.4\nflow 2 -2\n", true, 0,
		     "no pressure boundary");
}

/* Every boundary at 30 mmHg, or a zero flow: zero flow is the exact
 * solution (the mesentery at 30 mmHg everywhere did not converge). */
static void test_no_drive(void **state)
{
	(void)state;
	struct hct_network net;
	struct hct_netread_info info;
	struct hct_pries_params pp = hct_pries_default();
	struct hct_netsolve_opts o = hct_netsolve_default();
	struct hct_netsolver *s;
	struct hct_netsol sol;
	double p;
	o.law = (struct hct_law){&hct_law_vivo1994, &pp};
	assert_ok(read_text("hct-network 1\nseg 1 1 2 10 100\nseg 2 2 3 12 100\nseg 3 2 4 8 100\n"
			    "seg 4 3 4 9 50\npressure 1 30.25 0.4\npressure 3 30.25 0.45\nflow 4 0\n",
			    &net, &info));
	assert_ok(hct_network_check(&net, true));
	assert_true(hct_network_no_drive(&net, &p));
	assert_close(p, 30.25, 0);
	assert_ok(hct_netsolver_alloc(&net, &o, &s));
	assert_ok(hct_netsolver_solve(s, NAN, &sol));
	assert_int_equal(sol.nzero, 4);
	assert_int_equal(sol.first_zero, 0);
	assert_close(sol.fnorm, 0, 0);
	assert_close(sol.q_in, 0, 0);
	assert_close(sol.rbc_in, 0, 0);
	for (size_t k = 0; k < net.nseg; k++) {
		assert_close(sol.q[k], 0, 0);
		assert_true(sol.hd[k] >= 0 && sol.hd[k] < 1);
	}
	for (size_t i = 0; i < net.nnode; i++)
		assert_close(sol.p[i], 30.25, 0);
	hct_netsolver_free(s);
	/* a pressure difference, or an inflow, drives a flow */
	net.node[net.nnode - 1].value = 1e-9;
	assert_false(hct_network_no_drive(&net, &p));
	net.node[net.nnode - 1].value = 0;
	for (size_t i = 0; i < net.nnode; i++)
		if (net.node[i].id == 3)
			net.node[i].value = 30.250001;
	assert_false(hct_network_no_drive(&net, &p));
	hct_network_free(&net);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_mem),
		cmocka_unit_test(test_netflow_counts),
		cmocka_unit_test(test_netflow_values),
		cmocka_unit_test(test_native_values),
		cmocka_unit_test(test_check_bounds),
		cmocka_unit_test(test_check_lines),
		cmocka_unit_test(test_no_drive),
	};
	return cmocka_run_group_tests_name("netread", tests, NULL, NULL);
}
