/* scene.h — what a scene file asks the channel solver to do, as plain
 * option structs (no file parsing here: see lbm_conf.c).
 *
 * A scene has the sections
 *   [lattice]     W, L, tau, collision, magic        (required)
 *   [drive]       one of g, umax, reynolds, shear    (required)
 *   [run]         steps, warmup, sample, tol, guards (required)
 *   [output]      files in the output directory      (optional stage)
 *   [checkpoint]  periodic and final checkpoints     (optional stage)
 *   [cells]       red cells: count or ht, R, nu2d, nodes, seed, or
 *                 given positions x, y, angle        (optional stage)
 *   [membrane]    Ca or kappa, stretching, area, kernel   (with [cells])
 *   [interaction] range, strength of the repulsion        (with [cells])
 * An absent optional section is a stage that is neither allocated nor run.
 * Derived drive quantities, lattice units: nu = (tau - 1/2)/3,
 * U_max = g W^2/(8 nu), Mach = U_max/c_s with c_s = 1/sqrt(3),
 * Re = U_max W/nu.  Simple shear (shear = gammadot): no body force, the
 * walls y = 0 and y = W move at -U and +U with U = gammadot W / 2, and
 * U_max = U.
 *
 * Cells: the shear rate of the capillary number Ca = eta gammadot R^3 /
 * kappa (eta = nu, density 1) is gammadot = 2 U_max / W in the channel
 * and the wall shear rate in simple shear.  Given Ca, kappa follows; if
 * that kappa exceeds the bending limit of the explicit coupling (cells.h),
 * the drive is lowered to the largest stable one at the same Ca
 * (hct_cells_umax_for_ca) and steps, warmup and sample are multiplied by
 * the factor it was lowered by (rounded up), so that the run covers the
 * same strain; cells.lowered says it happened.  Given kappa, Ca follows
 * and a kappa beyond the limit is refused.
 */
#ifndef HCT_LBM_SCENE_H
#define HCT_LBM_SCENE_H

#include <stdbool.h>
#include <stdio.h>

#include "lbm/cells.h"
#include "lbm/lattice.h"

/* The largest lattice, W L <= 2^32 nodes (309 GB of populations), and
 * the largest run, W L steps <= 2^53 node updates (exact in a double;
 * about 100 days at 10^9 updates a second). */
#define HCT_LBM_MAX_NODES 4294967296.0
#define HCT_LBM_MAX_UPDATES 9007199254740992.0

enum hct_lbm_drive_kind {
	HCT_LBM_DRIVE_G = 0, HCT_LBM_DRIVE_UMAX = 1, HCT_LBM_DRIVE_RE = 2, HCT_LBM_DRIVE_SHEAR = 3
};

struct hct_lbm_drive_opts {
	enum hct_lbm_drive_kind kind;
	double value;       /* g, U_max, Re or the wall shear rate, by kind */
};

struct hct_lbm_run_opts {
	long steps;         /* total steps (a restart continues to the same total) */
	long warmup;        /* steps before sampling starts */
	long sample;        /* sampling interval, 0 = no samples */
	double tol;         /* stop when |dQ|/|Q| between samples <= tol, 0 = off */
	double rel_err;     /* with cells: stop when the relative error of Q_rbc <= rel_err, 0 = off */
	double min_strain;  /* the rel_err stop only from the strain gammadot t = min_strain on */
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

/* Cells at given positions: at most this many. */
#define HCT_LBM_CELLS_PLACED_MAX 64

struct hct_lbm_cells_opts {
	struct hct_cells_params p;  /* R, nu2d, nodes, membrane, kernel, range, strength */
	long count;                 /* cells */
	double ht_asked;            /* [cells] ht, 0 when count or positions were given */
	unsigned long seed;         /* random placement */
	long nplaced;               /* > 0: the cells at x, y, angle (count = nplaced) */
	double x[HCT_LBM_CELLS_PLACED_MAX], y[HCT_LBM_CELLS_PLACED_MAX];
	double angle[HCT_LBM_CELLS_PLACED_MAX];   /* radians */
	double angle_deg[HCT_LBM_CELLS_PLACED_MAX];   /* the same as given, degrees */
	bool ca_given;              /* Ca given and kappa derived, or the reverse */
	double ca;                  /* capillary number (given or derived) */
	double gammadot;            /* the shear rate of Ca */
	bool lowered;               /* the drive was lowered for stability */
	double umax_asked;          /* U_max the drive asked for */
	double factor;              /* umax_asked / umax, 1 if not lowered */
	long steps_asked;           /* [run] steps before the strain scaling */
	long warmup_asked, sample_asked;   /* [run] warmup, sample before it */
	/* "FILE:LINE: [section] key: " of the key a placement failure goes
	 * back to (the positions, count or ht), for the messages of the
	 * simulation, which no longer sees the file. */
	char at_place[512];
};

struct hct_lbm_cells_opts hct_lbm_cells_opts_default(void);

struct hct_lbm_scene {
	struct hct_lbm_params lattice;   /* gx set from the drive */
	struct hct_lbm_drive_opts drive;
	struct hct_lbm_run_opts run;
	bool has_output;
	struct hct_lbm_output_opts output;
	bool has_checkpoint;
	struct hct_lbm_ckpt_opts checkpoint;
	bool has_cells;
	struct hct_lbm_cells_opts cells;
	/* derived */
	double nu, umax, mach, reynolds;
};

struct hct_lbm_run_opts hct_lbm_run_opts_default(void);
struct hct_lbm_output_opts hct_lbm_output_opts_default(void);
struct hct_lbm_ckpt_opts hct_lbm_ckpt_opts_default(void);

/* Fill the derived quantities, the body force or the wall velocities
 * from the drive, and with cells the capillary number or kappa (lowering
 * the drive as above when Ca is given). */
int hct_lbm_scene_derive(struct hct_lbm_scene *sc);
/* The stability guards before a run: Mach <= 0.1 and Re <= 1 unless
 * run.unsafe (HCT_EDOMAIN with the numbers otherwise). */
int hct_lbm_scene_check(const struct hct_lbm_scene *sc);
/* The same, and *tau_at_fault whether tau (outside the cells' range) is
 * what it refuses rather than the drive. */
int hct_lbm_scene_check_tau(const struct hct_lbm_scene *sc, bool *tau_at_fault);

/* The conf layer (lbm_conf.c): a scene from an INI file, every key
 * checked, unknown sections and keys refused with file, line and key. */
struct hct_ini;
int hct_lbm_scene_from_ini(struct hct_ini *ini, const char *name, struct hct_lbm_scene *sc);
/* hct_lbm_scene_check() of the scene read from ini, its refusal named at
 * the key to change ("refused before the run: ..."): [lattice] tau for a
 * tau the cells do not stand, else the drive's key. */
int hct_lbm_scene_check_ini(struct hct_ini *ini, const struct hct_lbm_scene *sc);

/* The writer (scene_write.c): a scene as a scene file that reads back
 * into the same scene (every key written, the values as the file gave
 * them: the drive, steps, warmup and sample asked, ht or count or the
 * positions, Ca or kappa; numbers in the fewest digits that read back
 * exactly).  HCT_LBM_SCENE_PHYSICS writes only what decides the
 * results: [lattice], [drive], [run] without its guards, threads and
 * unsafe, and the cells' sections; not [output] or [checkpoint].  That
 * rendering is canonical: scenes of the same physics, however written
 * (keys in any order, defaults given or not, -s overrides), give the
 * same text, and its SHA-256 is the scene's hash.  HCT_EIO when f fails. */
#define HCT_LBM_SCENE_PHYSICS 1u
/* HCT_LBM_SCENE_CONTINUED (hct_lbm_scene_text only) is PHYSICS without
 * the [run] lines hct_lbm_scene_extensible() names: what a restart from
 * a checkpoint must continue (a run made longer, or stopped by another
 * test, is the same run; sweep --extend changes only those). */
#define HCT_LBM_SCENE_CONTINUED 2u
int hct_lbm_scene_write(const struct hct_lbm_scene *sc, unsigned flags, FILE *f);
/* The hex SHA-256 of the canonical (PHYSICS) rendering. */
void hct_lbm_scene_sha256(const struct hct_lbm_scene *sc, char hex[65]);
/* The [run] keys a continuation may change, steps, rel_err, min_strain
 * and tol: the length of the "KEY = " a rendered line of one of them
 * starts with, else 0. */
size_t hct_lbm_scene_extensible(const char *line);
/* Whether a rendered [run] line is of a key written only when given
 * (min_strain: so that the scenes before it keep their hashes). */
bool hct_lbm_scene_optional(const char *line);
/* The rendering as a malloc'ed string in *text (HCT_ENOMEM). */
int hct_lbm_scene_text(const struct hct_lbm_scene *sc, unsigned flags, char **text);
/* Whether two renderings differ; if so what names the first line that
 * does, with its section: "[membrane] 'Ca = 0.9' against 'Ca = 9'". */
bool hct_lbm_scene_text_diff(const char *a, const char *b, char *what, size_t size);

#endif
