/* sim.h — a channel simulation assembled from a scene: the lattice plus
 * one pointer per optional stage (output files, VTK snapshots,
 * checkpoints), each created only when the scene has its section, and a
 * run loop of guarded stages between blocks of kernel steps.
 *
 * Observables of a sample, lattice units: the flux per unit depth
 * Q = (1/L) sum_nodes u_x, the same node sum of the analytic start-up
 * profile of the channel started from rest (Q_exact), the mass sum rho and
 * its relative drift (M - M_0)/M_0, the largest |u|.  The midpoint sum of
 * the exact parabola is Q_0 (1 + 1/(2 W^2)) with Q_0 = g W^3/(12 nu): that
 * is the lattice's quadrature, not an error of the flow.
 */
#ifndef HCT_LBM_SIM_H
#define HCT_LBM_SIM_H

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>

#include "lbm/lattice.h"
#include "lbm/scene.h"

struct hct_lbm_sim;

/* Counters that show which stages ran (the bare-kernel test reads them). */
struct hct_lbm_sim_stats {
	long kernel_calls;      /* hct_lbm_step() calls */
	long kernel_steps;      /* steps they made */
	long observations;      /* whole-lattice reductions */
	long series_rows, vtk_files, checkpoints;
	long analytic_terms;    /* series terms of the analytic reference */
	long cells_steps;       /* coupled steps of the cells' stage */
	bool restart_unchecked; /* restarted from a checkpoint without its scene
				 * (version 1 or 2): only the lattice, tau, the
				 * force and the cells' count were checked */
};

struct hct_lbm_progress {
	long step, steps;
	double mlups, eta;      /* seconds left at the current speed */
};

struct hct_lbm_hooks {
	const volatile sig_atomic_t *stop;  /* set by a signal handler: stop */
	void (*progress)(void *ctx, const struct hct_lbm_progress *p);
	void *ctx;
	double progress_every;              /* seconds between progress calls */
};

struct hct_lbm_result {
	long step;              /* the lattice time at the end */
	long steps_run;         /* steps made by this run */
	bool converged;         /* the steady-state test stopped the run */
	double wall, mlups;     /* seconds, million node updates per second */
	struct hct_lbm_obs obs; /* at the end */
	double mass_drift;
	double flux0;           /* Q_0 = g W^3 / (12 nu) */
	double flux_exact;      /* node sum of the analytic start-up profile */
	int signal;             /* the stop flag's value if interrupted, else 0 */
	char checkpoint[1100];  /* the last checkpoint written, "" if none */
};

/* Contract: sc derived and checked (scene.h); dir holds the output files
 * and relative checkpoint names, and is created when a stage needs it.
 * HCT_EINVAL for a directory name of 1024 bytes or more or a checkpoint
 * path of 1100 or more, HCT_EIO when the directory cannot be made,
 * HCT_ENOMEM. */
int hct_lbm_sim_alloc(struct hct_lbm_sim **s, const struct hct_lbm_scene *sc, const char *dir);
void hct_lbm_sim_free(struct hct_lbm_sim *s);
/* Continue from a checkpoint written for the same scene.  Besides the
 * file's own checks (checkpoint.h), the restored state must pass the
 * run's guards (finite populations, max |u| <= umax_stop, mass drift <=
 * mass_tol): HCT_EINVAL naming the file otherwise, and the simulation is
 * then not to be run. */
int hct_lbm_sim_restart(struct hct_lbm_sim *s, const char *path);

/* Run to run.steps total (or the steady state).  HCT_OK; HCT_EUNSTABLE
 * when a guard stops the run (message names the step; no checkpoint is
 * written over the last good one); HCT_EINTR when *hooks->stop became
 * nonzero (after writing a checkpoint if the scene has the stage).  The
 * flag is looked at after every block of steps (about 0.1 s at the speed
 * measured so far, at least one step) and every 65536 rows of the
 * profile;
 * HCT_EIO for a failed write.  r is filled in every case. */
int hct_lbm_sim_run(struct hct_lbm_sim *s, const struct hct_lbm_hooks *hooks,
		    struct hct_lbm_result *r);

struct hct_lbm *hct_lbm_sim_lattice(struct hct_lbm_sim *s);
const struct hct_lbm_sim_stats *hct_lbm_sim_stats(const struct hct_lbm_sim *s);
/* Which optional stages exist (were allocated). */
bool hct_lbm_sim_has_output(const struct hct_lbm_sim *s);
bool hct_lbm_sim_has_vtk(const struct hct_lbm_sim *s);
bool hct_lbm_sim_has_checkpoint(const struct hct_lbm_sim *s);
bool hct_lbm_sim_has_cells(const struct hct_lbm_sim *s);
/* The cells of a scene with [cells] (NULL otherwise). */
struct hct_cells *hct_lbm_sim_cells(struct hct_lbm_sim *s);

/* Whether the cells of sc can be placed as it asks: HCT_OK (also without
 * [cells]), or the HCT_EINVAL hct_lbm_sim_alloc would give, named at the
 * key; the cells alone, without a lattice or files (a sweep checks its
 * points with it before it writes any). */
int hct_lbm_sim_check_placement(const struct hct_lbm_scene *sc);

/* The summary row (one line of parameters and results) as a table on out;
 * tool names the producer in the first comment line. */
int hct_lbm_sim_summary(const struct hct_lbm_sim *s, const struct hct_lbm_result *r,
			FILE *out, const char *tool);

#endif
