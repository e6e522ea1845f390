/* network_file.c — hct-network's general-network mode: read a network
 * (native or NetFlowV2 format) or generate one, solve flow, hematocrit
 * and phase separation with KINSOL, and print the per-segment table, the
 * node pressures, the red-cell delivery against a common inflow
 * hematocrit, or its optimum.  Equations in src/net/network_solve.h.
 *
 * Units of the tables: D, L in µm; Q in the network's flow unit; dP and p
 * in its pressure unit (nl/min and mmHg for NetFlowV2 files); v, the mean
 * velocity Q/(pi D^2/4), in mm/s; tau_w = dP D/(4 L), the wall shear
 * stress, in dyn/cm^2.  The whole output is built in memory and written
 * only when every step succeeded: a failure leaves stdout empty.
 */
#include "tools/network_file.h"
#include "core/parse.h"
#include "core/status.h"
#include "core/table.h"
#include "net/netread.h"
#include "net/network_gen.h"
#include "net/network_solve.h"
#include "net/segment.h"
#include "tools/front.h"
#include "tools/lawopt.h"

#include <getopt.h>
#include <math.h>
#include <omp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PROG "hct-network"
/* --optimum: where a network solve fails, the upper end of the range is
 * bisected down to the largest solvable H_r to this absolute width. */
#define OPT_HR_RES 0.01

/* The general-network modes' front end. */
static struct hct_front fe;

static int usage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	hct_front_vusage(&fe, fmt, ap);
	va_end(ap);
	return 2;
}

static int fail(int code)
{
	return hct_front_fail(&fe, code);
}

/* The solver's iterations (opts.progress) on the progress line: after a
 * second of work, twice a second, only on a terminal (front.h). */
static void show_progress(void *ctx, const struct hct_netprogress *p)
{
	struct hct_front *f = ctx;
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	const double t = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
	if (!f->prog_on || t < f->prog_next)
		return;
	if (p->change > 0)
		hct_front_progressf(f, "%s iteration %ld, change %.3g\033[K", p->method,
				    p->iter, p->change);
	else
		hct_front_progressf(f, "%s iteration %ld\033[K", p->method, p->iter);
	f->prog_next = t + 0.5;
}

static void help(const struct hct_lawopt *lo)
{
	fputs("Usage: hct-network file NET [OPTION]...\n"
	      "   or: hct-network generate tree|mesh [--solve] [OPTION]...\n"
	      "   (the old spellings --file NET and --generate tree|mesh still work)\n"
	      "Blood flow, discharge hematocrit and phase separation in a vascular network\n"
	      "(KINSOL Newton with a sparse exact Jacobian), and the inflow hematocrit that\n"
	      "maximises its red-cell delivery.\n\n"
	      "Network:\n"
	      "  file NET                   a network file (hct-network(5), or NetFlowV2)\n"
	      "      --format auto|native|netflow   file format (default auto)\n"
	      "  generate tree|mesh         build a synthetic network and print it in the\n"
	      "                             native format (or solve it with --solve)\n"
	      "      --solve                with generate: solve instead of printing\n"
	      "  tree: --d1 UM (100) --l1 UM (1000) --levels N (6) -a A (1/3) -b B (0.5)\n"
	      "  mesh: --segments N (10000) --dmin UM (6) --dmax UM (30) --length UM (100)\n"
	      "        --seed N (1)\n"
	      "  both: --p-in P (60 mmHg) --p-out P (20 mmHg) --hd H (0.45)\n\n"
	      "Rheology:\n", stdout);
	hct_lawopt_help(lo, false, stdout);
	fputs(
	      "      --plasma-viscosity CP  plasma viscosity, cP (default 1.2)\n"
	      "      --mcv FL               mean cell volume, fL: diameters scaled by\n"
	      "                             (92/mcv)^(1/3) in the law (default 92)\n"
	      "      --phase-separation pries2005|pries1990|none   (default pries2005)\n\n"
	      "Output:\n"
	      "      --nodes                add the node table (node p)\n"
	      "  -o, --optimum              the common inflow hematocrit maximising the\n"
	      "                             red-cell delivery: Ho Q_rbc Q_in Q_rbc_rel\n"
	      "  -r, --hr LIST|RANGE        delivery against a common inflow hematocrit:\n"
	      "                             Hr Q_rbc Q_in Q_rbc_rel\n"
	      "      --hr-min H, --hr-max H  interval of --optimum (0.01, 0.95)\n\n"
	      "Solver:\n"
	      "      --tol TOL              scaled residual (relative conservation) (1e-10)\n"
	      "      --method auto|LIST     methods in turn, LIST of newton, fixedpoint, ptc,\n"
	      "                             continuation (default auto: Newton, then the\n"
	      "                             Anderson fixed point, then pseudo-transient\n"
	      "                             continuation, each if the last fails)\n"
	      "      --linear-solver auto|klu|gmres   KLU on the Jacobian, or GMRES with a\n"
	      "                             block preconditioner (CHOLMOD on the pressures)\n"
	      "                             (default auto: klu up to 1e5 unknowns)\n"
	      "      --maxiter N            Newton iterations (100)\n"
	      "      --anderson M           Anderson depth of the fixed point\n"
	      "                             (default 5; 2 above 1e5 unknowns)\n"
	      "      --relax-radius R       the fixed point relaxes a stalled spot on its\n"
	      "                             own, within R segments of it (default 4;\n"
	      "                             0: never)\n"
	      "      --threads N            threads of the fixed point (its sweep of the node\n"
	      "                             rules, its relaxed parts) (default 0: OpenMP's,\n"
	      "                             all cores, at most 8, fewer when the machine is\n"
	      "                             busy); the results are the same for every N\n"
	      "  -q, --quiet                no warnings on stderr\n"
	      "  -h, --help                 this help\n"
	      "  -V, --version              version\n\n"
	      "Default columns: seg from to D L Q Hd Ht eta_app dP v tau_w\n"
	      "Exit status: 0 success, 1 computation failed, 2 bad usage or input.\n"
	      "See hct-network(1), hct-network(5).\n", stdout);
}

enum {
	O_OPT = 'o', O_HR = 'r', O_QUIET = 'q', O_HELP = 'h', O_VERSION = 'V',
	O_A = 'a', O_B = 'b',
	O_FORMAT = 3000, O_FILE, O_GENERATE, O_SOLVE, O_D1, O_L1, O_LEVELS, O_SEGMENTS, O_DMIN, O_DMAX,
	O_LENGTH, O_SEED, O_PIN, O_POUT, O_HD, O_PLASMA, O_MCV, O_PS, O_NODES, O_HRMIN, O_HRMAX,
	O_TOL, O_METHOD, O_LINSOL, O_MAXITER, O_MAA, O_RELAX, O_THREADS,
};

struct opts {
	const char *file, *format, *generate, *hr_arg, *method, *linsol, *ps;
	bool solve, nodes, optimum, quiet;
	struct hct_netgen_tree tree;
	struct hct_netgen_mesh mesh;
	bool gen_opt_tree, gen_opt_mesh;
	struct hct_netsolve_opts so;
	double hr_min, hr_max;
	struct hct_lawopt lo;
	struct hct_list hr;
};

static int number(const char *opt, const char *arg, double lo, double hi, bool lo_open,
		  double *v)
{
	struct hct_bounds b = {opt, lo, hi, lo_open, false};
	if (hct_parse_bounded(arg, &b, v))
		return usage("%s", hct_errmsg());
	return 0;
}

static int integer(const char *opt, const char *arg, long lo, long hi, long *v)
{
	if (hct_parse_long(arg, v) || *v < lo || *v > hi)
		return usage("%s: '%s' must be an integer in %ld..%ld", opt, arg, lo, hi);
	return 0;
}

/* The pressure bound of network.h in the generators' mmHg. */
#define PMAX_MMHG (HCT_NET_P_MAX / HCT_MMHG_PA)

static int option(struct opts *o, int c, const char *arg)
{
	long n;
	int r = 0;
	switch (c) {
	case O_FILE: o->file = arg; break;
	case O_FORMAT: o->format = arg; break;
	case O_GENERATE: o->generate = arg; break;
	case O_SOLVE: o->solve = true; break;
	case O_NODES: o->nodes = true; break;
	case O_OPT: o->optimum = true; break;
	case O_HR: o->hr_arg = arg; break;
	case O_QUIET: o->quiet = fe.quiet = true; break;
	case O_METHOD: o->method = arg; break;
	case O_LINSOL: o->linsol = arg; break;
	case O_PS: o->ps = arg; break;
	case O_D1: o->gen_opt_tree = true; r = number("--d1", arg, HCT_NET_D_MIN, HCT_NET_D_MAX, false, &o->tree.d1); break;
	case O_L1: o->gen_opt_tree = true; r = number("--l1", arg, HCT_NET_L_MIN, HCT_NET_L_MAX, false, &o->tree.l1); break;
	case O_A: o->gen_opt_tree = true; r = number("-a", arg, NAN, NAN, false, &o->tree.a); break;
	case O_B: o->gen_opt_tree = true; r = number("-b", arg, NAN, NAN, false, &o->tree.b); break;
	case O_LEVELS:
		o->gen_opt_tree = true;
		r = integer("--levels", arg, 1, 22, &o->tree.levels);
		break;
	case O_SEGMENTS:
		o->gen_opt_mesh = true;
		r = integer("--segments", arg, 10, 20000000, &o->mesh.segments);
		break;
	case O_SEED:
		o->gen_opt_mesh = true;
		if (!(r = integer("--seed", arg, 0, 2147483647, &n)))
			o->mesh.seed = (unsigned long long)n;
		break;
	case O_DMIN: o->gen_opt_mesh = true; r = number("--dmin", arg, HCT_NET_D_MIN, HCT_NET_D_MAX, false, &o->mesh.dmin); break;
	case O_DMAX: o->gen_opt_mesh = true; r = number("--dmax", arg, HCT_NET_D_MIN, HCT_NET_D_MAX, false, &o->mesh.dmax); break;
	case O_LENGTH: o->gen_opt_mesh = true; r = number("--length", arg, HCT_NET_L_MIN, HCT_NET_L_MAX, false, &o->mesh.length); break;
	case O_PIN: r = number("--p-in", arg, -PMAX_MMHG, PMAX_MMHG, false, &o->tree.p_in); o->mesh.p_in = o->tree.p_in; break;
	case O_POUT: r = number("--p-out", arg, -PMAX_MMHG, PMAX_MMHG, false, &o->tree.p_out); o->mesh.p_out = o->tree.p_out; break;
	case O_HD:
		if (!(r = number("--hd", arg, 0, 1, false, &o->tree.hd)) && !(o->tree.hd < 1))
			r = usage("--hd: '%s' must be below 1", arg);
		o->mesh.hd = o->tree.hd;
		break;
	case O_PLASMA: r = number("--plasma-viscosity", arg, 0, NAN, true, &o->so.plasma_visc); break;
	case O_MCV: r = number("--mcv", arg, 0, NAN, true, &o->so.mcv); break;
	case O_HRMIN: r = number("--hr-min", arg, 0, 1, false, &o->hr_min); break;
	case O_HRMAX: r = number("--hr-max", arg, 0, 1, false, &o->hr_max); break;
	case O_TOL: r = number("--tol", arg, 1e-15, 0.1, false, &o->so.tol); break;
	case O_MAXITER: r = integer("--maxiter", arg, 1, 100000, &o->so.maxiter); break;
	case O_MAA: r = integer("--anderson", arg, 0, 100, &o->so.maa); break;
	case O_RELAX: r = integer("--relax-radius", arg, 0, 50, &o->so.relax_radius); break;
	case O_THREADS:
		if (!(r = integer("--threads", arg, 0, HCT_NETSOLVE_MAXTHREADS, &n)))
			o->so.threads = (int)n;
		break;
	default: return -1;
	}
	return r;
}

static int finish(struct opts *o)
{
	int k;
	if (!o->file == !o->generate)
		return usage(o->file ? "--file and --generate exclude each other"
				     : "give a network: hct-network file NET or hct-network "
				       "generate tree|mesh");
	if (o->generate && strcmp(o->generate, "tree") && strcmp(o->generate, "mesh"))
		return usage("--generate: unknown kind '%s' (tree, mesh)", o->generate);
	if (o->generate && ((!strcmp(o->generate, "tree") && o->gen_opt_mesh) ||
			    (!strcmp(o->generate, "mesh") && o->gen_opt_tree)))
		return usage("--generate %s: options of the other generator given", o->generate);
	if (o->file && (o->gen_opt_mesh || o->gen_opt_tree || o->solve))
		return usage("generator options and --solve need --generate");
	if (o->format && (k = hct_netformat_parse(o->format)) < 0)
		return usage("--format: unknown format '%s' (auto, native, netflow)", o->format);
	if (o->format && o->generate)
		return usage("--format needs --file");
	if (o->ps) {
		if ((k = hct_phasesep_parse(o->ps)) < 0)
			return usage("--phase-separation: unknown law '%s' (pries2005, pries1990, "
				     "none)", o->ps);
		o->so.phasesep = (enum hct_phasesep)k;
	}
	if (o->method && hct_netsolve_methods_parse(&o->so, o->method))
		return usage("--method: %s", hct_errmsg());
	if (o->linsol) {
		if (!strcmp(o->linsol, "auto"))
			o->so.linsol = HCT_NETSOLVE_LSAUTO;
		else if (!strcmp(o->linsol, "klu"))
			o->so.linsol = HCT_NETSOLVE_KLU;
		else if (!strcmp(o->linsol, "gmres"))
			o->so.linsol = HCT_NETSOLVE_GMRES;

		else
			return usage("--linear-solver: unknown solver '%s' (auto, klu, gmres)", o->linsol);
	}
	if (o->optimum && o->hr_arg)
		return usage("--optimum and --hr print different tables: give one");
	if ((o->optimum || o->hr_arg) && o->nodes)
		return usage("--nodes belongs to the segment table: not with --optimum or --hr");
	if (!(o->hr_min < o->hr_max) || !(o->hr_max < 1))
		return usage("--hr-min %g must be below --hr-max %g, and both below 1", o->hr_min,
			     o->hr_max);
	if (o->hr_arg) {
		struct hct_bounds b = {"--hr", 0, 1, false, true};
		if (hct_list_parse(o->hr_arg, &b, &o->hr))
			return usage("%s", hct_errmsg());
	}
	if (o->generate && !o->solve && (o->optimum || o->hr_arg || o->nodes))
		return usage("--generate prints the network; add --solve to solve it");
	if (hct_lawopt_finish(&o->lo, false))
		return usage("%s", hct_errmsg());
	o->so.law = o->lo.law[0];
	return 0;
}

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void describe(const struct opts *o, const struct hct_network *net,
		     const struct hct_netread_info *info, const struct hct_netsolver *sv,
		     struct hct_table *t)
{
	hct_table_comment(t, PROG " " HCT_VERSION " (general network)");
	if (o->file)
		hct_table_comment(t, "file = %s, format = %s%s%s", o->file,
				  hct_netformat_name(info->format), info->title[0] ? ", title: " : "",
				  info->title);
	else if (!strcmp(o->generate, "tree"))
		hct_table_comment(t, "generated tree: d1 = %.10g um, l1 = %.10g um, levels = %ld, "
				  "a = %.10g, b = %.10g, p_in = %.10g, p_out = %.10g mmHg, hd = %.10g",
				  o->tree.d1, o->tree.l1, o->tree.levels, o->tree.a, o->tree.b,
				  o->tree.p_in, o->tree.p_out, o->tree.hd);
	else
		hct_table_comment(t, "generated mesh: segments ~ %ld, dmin = %.10g, dmax = %.10g, "
				  "length = %.10g um, seed = %llu, p_in = %.10g, p_out = %.10g mmHg, "
				  "hd = %.10g", o->mesh.segments, o->mesh.dmin, o->mesh.dmax,
				  o->mesh.length, o->mesh.seed, o->mesh.p_in, o->mesh.p_out,
				  o->mesh.hd);
	hct_table_comment(t, "%zu nodes, %zu segments, %zu nodes of more than 3 segments "
			  "(successive bifurcations)%s", net->nnode, net->nseg,
			  hct_network_count_multi(net),
			  info->skipped_segments ? ", non-flowing segments skipped" : "");
	if (info->skipped_segments)
		hct_table_comment(t, "skipped %zu non-flowing segments, %zu nodes, %zu boundary "
				  "conditions on them", info->skipped_segments, info->dropped_nodes,
				  info->dropped_bc);
	hct_lawopt_describe(&o->lo, t);
	hct_table_comment(t, "plasma viscosity = %.10g cP, mcv = %.10g fL (law diameter factor "
			  "%.10g), phase separation = %s", o->so.plasma_visc, o->so.mcv,
			  hct_segment_mcv_factor(o->so.mcv), hct_phasesep_name(o->so.phasesep));
	char methods[128];
	hct_table_comment(t, "solver: tol = %.3g, method = %s, linear solver = %s", o->so.tol,
			  hct_netsolve_methods_str(&o->so, methods, sizeof methods),
			  hct_netsolver_linear_solver(sv));
	hct_table_comment(t, "units: D, L um; Q %s; p, dP %s; v mm/s; tau_w dyn/cm^2",
			  net->flow_name, net->pressure_name);
}

static void stats(const struct hct_network *net, const struct hct_netsol *s, double secs,
		  bool autom, struct hct_table *t)
{
	hct_table_comment(t, "solve: %ld Newton iterations, %ld pseudo-transient steps, %ld "
			  "fixed-point iterations%s, %ld residual and %ld Jacobian evaluations, %ld "
			  "linear iterations, %.3g s", s->newton_iters, s->ptc_iters, s->fp_iters,
			  s->fp_first ? " (fixed point first: a large network)" :
			  autom && s->used_ptc ? " (Newton and the fixed point failed first)" :
			  autom && s->used_fp ? " (Newton failed first)" : "",
			  s->fevals, s->jevals, s->lin_iters, secs);
	if (s->used_fp)
		hct_table_comment(t, "fixed point: %ld factorisations of the pressure Laplacian, %ld "
				  "conjugate-gradient iterations on them; %ld local relaxations of "
				  "stalled spots (%ld converged), %ld pseudo-transient steps in them; "
				  "%ld of %ld sweeps of the node rules on %d thread%s",
				  s->fp_factorisations, s->fp_cg_iters, s->relax_solves,
				  s->relax_converged, s->relax_steps, s->par_sweeps, s->sweeps,
				  s->threads, s->threads == 1 ? "" : "s");
	if (s->used_continuation)
		hct_table_comment(t, "continuation in the phase separation: %ld steps",
				  s->continuation_steps);
	hct_table_comment(t, "final scaled residual = %.3g; largest relative conservation "
			  "error: blood %.3g at node %ld, red cells %.3g at node %ld", s->fnorm,
			  s->err_blood, net->node[s->worst_blood].id, s->err_rbc,
			  net->node[s->worst_rbc].id);
	hct_table_comment(t, "blood in = %.10g, out = %.10g; red cells in = %.10g, out = %.10g "
			  "(%s)", s->q_in, s->q_out, s->rbc_in, s->rbc_out, net->flow_name);
	hct_table_comment(t, "%zu segments with reversed flow (to -> from), %zu with zero flow",
			  s->nreversed, s->nzero);
}

static int segment_table(const struct hct_network *net, const struct hct_netsol *s,
			 bool nodes, struct hct_table *t)
{
	static const char *const cols[] = {"seg", "from", "to", "D", "L", "Q", "Hd", "Ht",
					   "eta_app", "dP", "v", "tau_w"};
	static const char *const ncols[] = {"node", "p"};
	int st;
	if ((st = hct_table_columns(t, 12, cols)))
		return st;
	for (size_t k = 0; k < net->nseg; k++) {
		const struct hct_net_segment *g = &net->seg[k];
		double dp = s->p[g->from] - s->p[g->to];
		double v = hct_segment_velocity(net, k, s->q[k]);
		double tau = hct_segment_wall_shear(net, k, dp);
		double row[] = {(double)g->id, (double)net->node[g->from].id,
				(double)net->node[g->to].id, g->d, g->l, s->q[k], s->hd[k], s->ht[k],
				s->eta[k], dp, v, tau};
		if ((st = hct_table_row(t, row)))
			return st;
	}
	if (!nodes)
		return HCT_OK;
	fputs("\n\n", t->out);
	if ((st = hct_table_columns(t, 2, ncols)))
		return st;
	for (size_t i = 0; i < net->nnode; i++) {
		double row[] = {(double)net->node[i].id, s->p[i]};
		if ((st = hct_table_row(t, row)))
			return st;
	}
	return HCT_OK;
}

/* Every diameter inside the viscosity law's and the phase-separation
 * law's domain (the solver's own check), a failure prefixed with the
 * file and line of the segment. */
static int check_diameters(const struct opts *o, const struct hct_network *net)
{
	for (size_t k = 0; k < net->nseg; k++) {
		const struct hct_net_segment *g = &net->seg[k];
		int st;
		if (g->line && (st = hct_netsolve_check_segment(net, &o->so, k, NULL)))
			return hct_error_prefix(st, "%s:%zu: ", o->file, g->line);
	}
	return HCT_OK;
}

static int delivery_tables(const struct opts *o, struct hct_netsolver *sv,
			   const struct hct_network *net, struct hct_table *t)
{
	static const char *const cols_hr[] = {"Hr", "Q_rbc", "Q_in", "Q_rbc_rel"};
	static const char *const cols_opt[] = {"Ho", "Q_rbc", "Q_in", "Q_rbc_rel"};
	struct hct_netsol s;
	double q0, d;
	int st;
	double t0 = now();
	/* Q_0: the blood inflow of the plasma-filled network. */
	if ((st = hct_netsolver_plasma_inflow(net, &o->so, &q0)))
		return st;
	if (!(q0 > 0))
		return hct_error(HCT_EDOMAIN, "the plasma-filled network takes in no flow: no "
				 "delivery relative to it");
	if (o->optimum) {
		struct hct_netopt r;
		if ((st = hct_netsolver_optimum(sv, o->hr_min, o->hr_max, 1e-10, OPT_HR_RES, 200,
						&r, &s)))
			return st;
		if (r.hi < o->hr_max) {
			char msg[1024];
			snprintf(msg, sizeof msg, "the network solve fails at H_r = %.10g (%s): the "
				 "optimum was sought on [%.10g, %.10g], up to the largest H_r solved "
				 "within %g below it", r.hi_fail, r.fail_msg, o->hr_min, r.hi,
				 OPT_HR_RES);
			hct_table_comment(t, "warning: %s", msg);
			hct_front_warn(&fe, "%s", msg);
		}
		hct_table_comment(t, "optimum over [%.10g, %.10g]: %s, %d network solves, %.3g s "
				  "(NLopt SLSQP + derivative zero by the sensitivity system, xtol 1e-10)",
				  o->hr_min, r.hi,
				  r.edge ? (r.edge > 0 ? "on the upper bound" : "on the lower bound")
					 : "interior", r.nsolve, now() - t0);
		hct_table_comment(t, "Q_rbc, Q_in in %s; Q_rbc_rel = Q_rbc/Q_0, Q_0 = %.10g the "
				  "inflow of the plasma-filled network", net->flow_name, q0);
		if ((st = hct_table_columns(t, 4, cols_opt)))
			return st;
		double row[] = {r.ho, r.delivery, s.q_in, r.delivery / q0};
		return hct_table_row(t, row);
	}
	hct_table_comment(t, "Q_rbc, Q_in in %s; Q_rbc_rel = Q_rbc/Q_0, Q_0 = %.10g the inflow "
			  "of the plasma-filled network", net->flow_name, q0);
	if ((st = hct_table_columns(t, 4, cols_hr)))
		return st;
	for (size_t k = 0; k < o->hr.n; k++) {
		if ((st = hct_netsolver_delivery(sv, o->hr.v[k], &d, NULL, &s)))
			return hct_error_prefix(st, "Hr = %g: ", o->hr.v[k]);
		double row[] = {o->hr.v[k], d, s.q_in, d / q0};
		if ((st = hct_table_row(t, row)))
			return st;
	}
	return HCT_OK;
}

static const struct option file_longopts[] = {
		{"file", required_argument, NULL, O_FILE},
		{"format", required_argument, NULL, O_FORMAT},
		{"generate", required_argument, NULL, O_GENERATE},
		{"solve", no_argument, NULL, O_SOLVE},
		{"d1", required_argument, NULL, O_D1},
		{"l1", required_argument, NULL, O_L1},
		{"levels", required_argument, NULL, O_LEVELS},
		{"segments", required_argument, NULL, O_SEGMENTS},
		{"dmin", required_argument, NULL, O_DMIN},
		{"dmax", required_argument, NULL, O_DMAX},
		{"length", required_argument, NULL, O_LENGTH},
		{"seed", required_argument, NULL, O_SEED},
		{"p-in", required_argument, NULL, O_PIN},
		{"p-out", required_argument, NULL, O_POUT},
		{"hd", required_argument, NULL, O_HD},
		{"plasma-viscosity", required_argument, NULL, O_PLASMA},
		{"mcv", required_argument, NULL, O_MCV},
		{"phase-separation", required_argument, NULL, O_PS},
		{"nodes", no_argument, NULL, O_NODES},
		{"optimum", no_argument, NULL, O_OPT},
		{"hr", required_argument, NULL, O_HR},
		{"hr-min", required_argument, NULL, O_HRMIN},
		{"hr-max", required_argument, NULL, O_HRMAX},
		{"tol", required_argument, NULL, O_TOL},
		{"method", required_argument, NULL, O_METHOD},
		{"linear-solver", required_argument, NULL, O_LINSOL},
		{"maxiter", required_argument, NULL, O_MAXITER},
		{"anderson", required_argument, NULL, O_MAA},
		{"relax-radius", required_argument, NULL, O_RELAX},
		{"threads", required_argument, NULL, O_THREADS},
		{"quiet", no_argument, NULL, O_QUIET},
		{"help", no_argument, NULL, O_HELP},
		{"version", no_argument, NULL, O_VERSION},
		{NULL, 0, NULL, 0},
};

/* The old spellings name the mode by an option (--file NET, --generate
 * KIND): one getopt pass over every option of both modes (the tree's
 * own too, so that their values are skipped as values) finds it. */
bool hct_network_file_asked(int argc, char **argv, const char *tree_shortopts,
			    const struct option *tree_longopts)
{
	struct option all[HCT_LAWOPT_NLONG];
	struct hct_lawopt lo;
	size_t k = 0;
	bool asked = false;
	int c;
	hct_lawopt_init(&lo, NULL, "vivo1994");
	const char *shortopts = hct_lawopt_shortopts(&lo, tree_shortopts);
	for (size_t i = 0; file_longopts[i].name && k + 1 < HCT_LAWOPT_NLONG; i++)
		all[k++] = file_longopts[i];
	for (size_t i = 0; tree_longopts[i].name && k + 1 < HCT_LAWOPT_NLONG; i++)
		all[k++] = tree_longopts[i];
	all[k] = (struct option){NULL, 0, NULL, 0};
	const struct option *longopts = hct_lawopt_longopts(&lo, all);
	optind = 0;
	opterr = 0;
	while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1)
		asked |= c == O_FILE || c == O_GENERATE;
	optind = 0;
	return asked;
}

int hct_network_file_main(int argc, char **argv, enum hct_netmode mode)
{
	struct opts o;
	struct hct_network net;
	struct hct_netread_info info;
	int c, r;

	hct_front_init(&fe, PROG);
	fe.help = PROG " file";  /* this help, not the tree's */
	memset(&o, 0, sizeof o);
	o.tree = hct_netgen_tree_default();
	o.mesh = hct_netgen_mesh_default();
	o.so = hct_netsolve_default();
	o.hr_min = 0.01;
	o.hr_max = 0.95;
	hct_lawopt_init(&o.lo, NULL, "vivo1994");
	const char *shortopts = hct_lawopt_shortopts(&o.lo, "or:qhVa:b:");
	const struct option *longopts = hct_lawopt_longopts(&o.lo, file_longopts);
	optind = 0;
	opterr = 0;
	while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
		if (c == O_HELP) {
			help(&o.lo);
			return hct_front_written(&fe);
		}
		if (c == O_VERSION) {
			return hct_front_version(&fe);
		}
		if (c == '?')
			return hct_front_bad_option(&fe, argv[optind - 1], shortopts);
		if (hct_lawopt_option(&o.lo, c, optarg) == 0)
			continue;
		if ((r = option(&o, c, optarg)) != 0)
			return r < 0 ? usage("unexpected option") : r;
	}
	/* hct-network file NET, hct-network generate KIND: the operand */
	if (mode != HCT_NETMODE_OPTION) {
		const char **dst = mode == HCT_NETMODE_FILE ? &o.file : &o.generate;
		const char *what = mode == HCT_NETMODE_FILE ? "--file" : "--generate";
		if (*dst)
			return usage("%s: %s names a second network: give it once, as the operand",
				     argv[0], what);
		if (optind == argc)
			return usage(mode == HCT_NETMODE_FILE ? "file: give the network: "
					   "hct-network file NET" : "generate: give the kind: "
					   "hct-network generate tree|mesh");
		*dst = argv[optind++];
	}
	if (optind < argc)
		return usage("unexpected argument '%s'", argv[optind]);
	if ((r = finish(&o)))
		return r;
	/* Without an explicit thread count, let the OpenMP runtime use fewer
	 * threads when the machine is busy (as hct-lbm does): the sweep ends
	 * every level at a barrier, and a thread that has lost its core
	 * stalls the others (a 1e4-segment mesh beside two busy cores: 20 s
	 * on two threads, 0.9 s on one).  The results do not depend on the
	 * number of threads. */
	if (o.so.threads == 0)
		omp_set_dynamic(1);
	memset(&info, 0, sizeof info);
	int st;
	if (o.file)
		st = hct_netread_file(o.file, o.format ? hct_netformat_parse(o.format) :
						      HCT_NETFORMAT_AUTO, &net, &info);
	else if (!strcmp(o.generate, "tree"))
		st = hct_netgen_tree(&o.tree, &net);
	else
		st = hct_netgen_mesh(&o.mesh, &net);
	if (st) {
		hct_list_free(&o.hr);
		return o.file ? fail(2) : usage("%s", hct_errmsg());
	}
	if (o.generate && !o.solve) {
		char buf[512];
		snprintf(buf, sizeof buf, PROG " " HCT_VERSION " generate %s: %zu nodes, %zu "
			 "segments", o.generate, net.nnode, net.nseg);
		struct hct_table t;
		if ((st = hct_front_table(&fe, &t, false))) {
			hct_network_free(&net);
			return fail(1);
		}
		st = hct_netread_write(t.out, &net, buf);
		hct_network_free(&net);
		return hct_front_commit(&fe, &t, st, 1);
	}
	bool need_hd = !o.optimum && !o.hr_arg;
	size_t line;
	if ((st = hct_network_check_line(&net, need_hd, &line))) {
		hct_network_free(&net);
		hct_list_free(&o.hr);
		if (o.file && line)
			hct_error_prefix(st, "%s:%zu: ", o.file, line);
		else if (o.file)
			hct_error_prefix(st, "%s: ", o.file);
		return fail(2);
	}
	double p_all;
	if ((o.optimum || o.hr_arg) && hct_network_no_drive(&net, &p_all)) {
		hct_network_free(&net);
		hct_list_free(&o.hr);
		hct_error(HCT_EINVAL, "%s: no flow: every pressure boundary is at %g %s and no flow "
			  "boundary carries any, so no red cells are delivered and there is no "
			  "delivery to %s", o.file ? o.file : "the generated network", p_all,
			  net.pressure_name, o.optimum ? "optimise" : "tabulate");
		return fail(2);
	}
	if (o.file && (st = check_diameters(&o, &net))) {
		hct_network_free(&net);
		hct_list_free(&o.hr);
		return fail(2);
	}
	struct hct_fitrange fr = {0, 0, 0};
	for (size_t k = 0; k < net.nseg; k++)
		hct_fitrange_add(&fr, o.so.law.type, net.seg[k].d * hct_segment_mcv_factor(o.so.mcv));
	char fitmsg[512];
	if (hct_fitrange_message(&fr, o.so.law.type, "segments of law diameter", fitmsg,
				 sizeof fitmsg))
		hct_front_warn(&fe, "%s", fitmsg);
	if (hct_network_count_multi(&net))
		hct_front_warn(&fe, "%zu nodes join more than three segments: treated "
			"as successive bifurcations", hct_network_count_multi(&net));
	struct hct_netsolver *sv;
	hct_front_progress_start(&fe, "iterations", 2);
	if (fe.prog_on) {
		o.so.progress = show_progress;
		o.so.progress_ctx = &fe;
	}
	if ((st = hct_netsolver_alloc(&net, &o.so, &sv))) {
		hct_network_free(&net);
		hct_list_free(&o.hr);
		return fail(2);
	}
	struct hct_table t;
	struct hct_netsol s;
	if ((st = hct_front_table(&fe, &t, false))) {
		hct_netsolver_free(sv);
		hct_network_free(&net);
		hct_list_free(&o.hr);
		return fail(1);
	}
	describe(&o, &net, &info, sv, &t);
	if (fitmsg[0])
		hct_table_comment(&t, "warning: %s", fitmsg);
	double t0 = now();
	if (o.optimum || o.hr_arg) {
		st = delivery_tables(&o, sv, &net, &t);
		hct_front_progress_end(&fe);
	} else if (!(st = hct_netsolver_solve(sv, NAN, &s))) {
		hct_front_progress_end(&fe);
		stats(&net, &s, now() - t0, !o.so.method[0], &t);
		if (s.nzero)
			hct_front_warn(&fe, "%zu segments carry no flow (segment %ld "
				"first): their hematocrit is arbitrary", s.nzero,
				net.seg[s.first_zero].id);
		st = segment_table(&net, &s, o.nodes, &t);
	}
	hct_front_progress_end(&fe);
	hct_netsolver_free(sv);
	hct_network_free(&net);
	hct_list_free(&o.hr);
	return hct_front_commit(&fe, &t, st, 1);
}
