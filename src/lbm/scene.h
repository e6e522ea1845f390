/* scene.h — what a scene file asks the channel solver to do, as plain
 * option structs (no file parsing here: see lbm_conf.c).
 *
 * A scene has the sections
 *   [lattice]     W, L, tau, collision, magic        (required)
 *   [drive]       one of g, umax, reynolds           (required)
 *   [run]         steps, warmup, sample, tol, guards (required)
 *   [output]      files in the output directory      (optional stage)
 *   [checkpoint]  periodic and final checkpoints     (optional stage)
 * An absent optional section is a stage that is neither allocated nor run.
 * Derived drive quantities, lattice units: nu = (tau - 1/2)/3,
 * U_max = g W^2/(8 nu), Mach = U_max/c_s with c_s = 1/sqrt(3),
 * Re = U_max W/nu.
 */
#ifndef HCT_LBM_SCENE_H
#define HCT_LBM_SCENE_H

#include <stdbool.h>

#include "lbm/lattice.h"

/* The largest lattice, W L <= 2^32 nodes (309 GB of populations), and
 * the largest run, W L steps <= 2^53 node updates (exact in a double;
 * about 100 days at 10^9 updates a second). */
#define HCT_LBM_MAX_NODES 4294967296.0
#define HCT_LBM_MAX_UPDATES 9007199254740992.0

enum hct_lbm_drive_kind { HCT_LBM_DRIVE_G = 0, HCT_LBM_DRIVE_UMAX = 1, HCT_LBM_DRIVE_RE = 2 };

struct hct_lbm_drive_opts {
	/* The largest lattice, W L <= 2^32 nodes (309 GB of populations), and
 * the largest run, W L steps <= 2^53 node updates (exact in a double;
 * about 100 days at 10^9 updates a second). */
#define HCT_LBM_MAX_NODES 4294967296.0
#define HCT_LBM_MAX_UPDATES 9007199254740992.0

enum hct_lbm_drive_kind kind;
	double value;       /* g, U_max or Re, by kind */
};

struct hct_lbm_run_opts {
	long steps;         /* total steps (a restart continues to the same total) */
	long warmup;        /* steps before sampling starts */
	long sample;        /* sampling interval, 0 = no samples */
	double tol;         /* stop when |dQ|/|Q| between samples <= tol, 0 = off */
	long check;         /* interval of the NaN / runaway / mass guards */
	double umax_stop;   /* runaway: max |u| above this stops the run */
	double mass_tol;    /* |mass drift| above this stops the run */
	bool unsafe;        /* run despite Mach > 0.1 or Re > 1 */
	int threads;        /* 0 = OpenMP default */
};

struct hct_lbm_output_opts {
	long vtk;           /* snapshot interval, 0 = none */
	bool series, profile;
};

struct hct_lbm_ckpt_opts {
	long every;         /* steps between checkpoints, 0 = none */
	double seconds;     /* wall seconds between checkpoints, 0 = none */
	bool final;         /* one at the end of the run */
	char file[1024];    /* relative to the output directory */
};

struct hct_lbm_scene {
	struct hct_lbm_params lattice;   /* gx set from the drive */
	struct hct_lbm_drive_opts drive;
	struct hct_lbm_run_opts run;
	bool has_output;
	struct hct_lbm_output_opts output;
	bool has_checkpoint;
	struct hct_lbm_ckpt_opts checkpoint;
	/* derived */
	double nu, umax, mach, reynolds;
};

struct hct_lbm_run_opts hct_lbm_run_opts_default(void);
struct hct_lbm_output_opts hct_lbm_output_opts_default(void);
struct hct_lbm_ckpt_opts hct_lbm_ckpt_opts_default(void);

/* Fill the derived quantities and the body force from the drive. */
int hct_lbm_scene_derive(struct hct_lbm_scene *sc);
/* The stability guards before a run: Mach <= 0.1 and Re <= 1 unless
 * run.unsafe (HCT_EDOMAIN with the numbers otherwise). */
int hct_lbm_scene_check(const struct hct_lbm_scene *sc);

/* The conf layer (lbm_conf.c): a scene from an INI file, every key
 * checked, unknown sections and keys refused with file, line and key. */
struct hct_ini;
int hct_lbm_scene_from_ini(struct hct_ini *ini, const char *name, struct hct_lbm_scene *sc);

#endif
