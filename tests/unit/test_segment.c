/* test_segment.c — the derived per-segment quantities (net/segment.h)
 * against Poiseuille flow: a segment whose flow is the Poiseuille flow of
 * its pressure drop has wall shear stress 4 mu v / R, in any unit system
 * the network uses; and the mcv factor against its defining power law. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>

#include "core/status.h"
#include "net/network.h"
#include "net/segment.h"
#include "../testutil.h"

static const double PI = 3.14159265358979323846;

static void poiseuille(double pressure_unit, double flow_unit)
{
	struct hct_network net;
	size_t a, b, k;
	hct_network_init(&net);
	net.pressure_unit = pressure_unit;
	net.flow_unit = flow_unit;
	assert_ok(hct_network_add_node(&net, 1, &a));
	assert_ok(hct_network_add_node(&net, 2, &b));
	assert_ok(hct_network_add_segment(&net, 7, a, b, 23.85, 238.5, &k));
	const double mu = 1.2385e-3;                /* Pa s */
	const double R = 0.5 * 23.85e-6, L = 238.5e-6; /* m */
	const double dp = 2.385;                     /* network units */
	const double dp_pa = dp * pressure_unit;
	const double q_si = PI * pow(R, 4) * dp_pa / (8 * mu * L);
	const double v = hct_segment_velocity(&net, k, q_si / flow_unit);   /* mm/s */
	const double tau = hct_segment_wall_shear(&net, k, dp);             /* dyn/cm^2 */
	/* the mean velocity of Poiseuille flow: R^2 dP / (8 mu L) */
	assert_rel(v * 1e-3, R * R * dp_pa / (8 * mu * L), 1e-13);
	/* the wall stress: mu |du/dr| at r = R = 4 mu v / R, in Pa = 10 dyn/cm^2 */
	assert_rel(tau * 0.1, 4 * mu * (v * 1e-3) / R, 1e-13);
	/* reversed flow and pressure drop: signs follow */
	assert_true(hct_segment_velocity(&net, k, -q_si / flow_unit) == -v);
	assert_true(hct_segment_wall_shear(&net, k, -dp) == -tau);
	hct_network_free(&net);
}

static void test_poiseuille_mmhg(void **state)
{
	(void)state;
	poiseuille(HCT_MMHG_PA, 1e-12 / 60);   /* mmHg, nl/min */
}

static void test_poiseuille_si(void **state)
{
	(void)state;
	poiseuille(1.0, 1.0);
}

static void test_mcv(void **state)
{
	(void)state;
	assert_true(hct_segment_mcv_factor(HCT_MCV_HUMAN) == 1.0);
	/* a cell of 1/8 the volume: the law sees twice the diameter */
	assert_rel(hct_segment_mcv_factor(HCT_MCV_HUMAN / 8), 2.0, 1e-15);
	assert_rel(pow(hct_segment_mcv_factor(55), 3), 92.0 / 55, 1e-14);
}

int main(void)
{
	gsl_set_error_handler_off();
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_poiseuille_mmhg),
		cmocka_unit_test(test_poiseuille_si),
		cmocka_unit_test(test_mcv),
	};
	return cmocka_run_group_tests_name("segment", tests, NULL, NULL);
}
