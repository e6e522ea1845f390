/* segment.c — derived per-segment quantities (segment.h). */
#include "net/segment.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

double hct_segment_mcv_factor(double mcv)
{
	return cbrt(HCT_MCV_HUMAN / mcv);
}

double hct_segment_velocity(const struct hct_network *net, size_t k, double q)
{
	const double d = net->seg[k].d;
	const double area = 0.25 * PI * d * d * 1e-12;    /* m^2 */
	return q * net->flow_unit / area * 1e3;            /* m/s -> mm/s */
}

double hct_segment_wall_shear(const struct hct_network *net, size_t k, double dp)
{
	const struct hct_net_segment *g = &net->seg[k];
	return dp * net->pressure_unit * g->d / (4 * g->l) * 10; /* Pa -> dyn/cm^2 */
}
