/* sweep.h — many independent channel runs from one base scene: the
 * scenes of a sweep, the state of a run's output directory (for
 * resuming), and the runs' summaries joined into one table.
 *
 * A sweep is the base scene and a list of keys, each with values: a list
 * a,b,c, a range START:STOP:N or START:STOP:N:log (core/parse.h; the
 * points written with %.10g, whole numbers without a fraction), or one
 * value.  Its points are the product of the keys' values, the first key
 * varying slowest.  Each point is the base file with the "section.key=
 * value" overrides applied in the order given, read and checked as
 * hct-lbm reads a scene; it is written as DIR/NAME/scene, the scene
 * rendered whole (scene.h) under comment lines naming the base and the
 * values.  NAME is "key=value" of every key with more than one value,
 * joined by '_' (section.key when two keys share a name; characters
 * other than letters, digits and . + - as '_'), "run" when no key has
 * more than one, the zero-padded index "run0001" when these names would
 * not be distinct.  DIR/sweep.tsv lists them: comment lines (the tool,
 * the base, the keys, the sweep's SHA-256 over the base file's digest and
 * the keys' values), then a column line "# run KEY..." and one
 * tab-separated row per run,
 * the name and the values.
 *
 * A base without [checkpoint] gets one for the sweep (every 600 wall
 * seconds, no final one; the hash leaves checkpoints out), so that an
 * interrupted run restarts where it was; a checkpoint file given by an
 * absolute name is refused (the runs would share it).
 */
#ifndef HCT_LBM_SWEEP_H
#define HCT_LBM_SWEEP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "lbm/sim.h"

/* The most points a sweep may have. */
#define HCT_LBM_SWEEP_MAX 100000

struct hct_lbm_sweep;

/* base: the scene file (read when the sweep is expanded); tool names the
 * producer in the comment lines. */
int hct_lbm_sweep_alloc(struct hct_lbm_sweep **sw, const char *base, const char *tool);
void hct_lbm_sweep_free(struct hct_lbm_sweep *sw);

/* Add "section.key=VALUES".  HCT_EINVAL naming the argument for a
 * malformed one, a key given twice, an empty or repeated value, a value
 * with a blank, or more than HCT_LBM_SWEEP_MAX points in all. */
int hct_lbm_sweep_add(struct hct_lbm_sweep *sw, const char *spec);

/* Read and check the scene of every point and name them.  The first
 * point that is not a valid scene is the error, its message led by the
 * point's values ("cells.ht=0.95: -s cells.ht: ..."): the reader's
 * status (HCT_ESYNTAX, HCT_EINVAL, HCT_EDOMAIN...), HCT_EIO for an
 * unreadable base, HCT_ENOMEM. */
int hct_lbm_sweep_expand(struct hct_lbm_sweep *sw);

size_t hct_lbm_sweep_count(const struct hct_lbm_sweep *sw);
const char *hct_lbm_sweep_name(const struct hct_lbm_sweep *sw, size_t i);
/* The scene file of point i (its text, comment lines included). */
const char *hct_lbm_sweep_scene(const struct hct_lbm_sweep *sw, size_t i);
/* The sweep's SHA-256 (hex): of the base file's digest and each key with
 * its values, in order; the same description gives the same id. */
const char *hct_lbm_sweep_id(const struct hct_lbm_sweep *sw);

/* Write DIR/sweep.tsv and every DIR/NAME/scene (each file written whole
 * under a temporary name, then renamed).  DIR is created if need be.
 * Over a DIR that holds the same sweep (the same id in its sweep.tsv),
 * the scenes that are there are kept (*kept counts them) and the others
 * written: a rerun never touches a run.  HCT_EINVAL when DIR holds
 * another sweep, or is not empty and holds none, or when a scene there
 * is not the one the sweep has for the run but for its comment lines
 * (edited, or damaged by a crash while it was written); HCT_EIO.
 * With extending, DIR must hold a sweep, and when it is another one it
 * must have the same runs, each scene the same but for [run] steps (not
 * fewer), rel_err, min_strain and tol: a run whose scene differs gets this sweep's
 * scene and loses its summary.tsv (its checkpoint stays, for --resume to
 * continue from; *extended counts them), the others are kept, and
 * sweep.tsv becomes this sweep's.  Every run is checked before any file
 * changes; HCT_EINVAL names the file and line that may not change. */
int hct_lbm_sweep_write(const struct hct_lbm_sweep *sw, const char *dir, bool extending,
			size_t *kept, size_t *extended);

/* ---- a run's output directory ---- */

enum hct_lbm_run_state {
	HCT_LBM_RUN_NONE,      /* no summary.tsv */
	HCT_LBM_RUN_PARTIAL,   /* a summary.tsv that is not a complete one */
	HCT_LBM_RUN_DONE       /* a complete summary: one row, newline-ended */
};

/* The state of the summary at path, and the scene hash its comment line
 * names in sha ("" when it names none: then it is PARTIAL).  HCT_EIO only
 * for a file that exists and cannot be read. */
int hct_lbm_summary_state(const char *path, enum hct_lbm_run_state *state, char sha[65]);

/* The run's summary written to DIR/summary.tsv whole: to a temporary
 * file, flushed to disk, renamed over it.  HCT_EIO, HCT_EINVAL for a
 * path too long. */
int hct_lbm_summary_write(const struct hct_lbm_sim *s, const struct hct_lbm_result *r,
			  const char *dir, const char *tool);

/* ---- the summaries joined ---- */

/* What --collect found missing: "PATH: why", one per run. */
struct hct_lbm_collect_notes {
	char **missing;
	size_t nmissing;
};
void hct_lbm_collect_notes_free(struct hct_lbm_collect_notes *n);

/* Join the summaries of args into one table on out: each arg a
 * summary.tsv, a run's directory (its summary.tsv), or a sweep's
 * directory (every run sweep.tsv lists).  One row per complete summary,
 * its columns followed by the swept values (a column SECTION_KEY per
 * key of the runs' sweep.tsv, found two levels up from a summary; a key
 * whose values are not all numbers gets the index of its value, in the
 * order first met, and a comment saying which is which).  The comment
 * lines that every summary has are written once, then one line per run
 * with its file and scene hash.  Runs that are absent or unfinished
 * (including the runs of a sweep.tsv that were not given) go to notes,
 * not into the table.  HCT_ESYNTAX naming both files when the columns or
 * the swept keys of two runs differ, or for a summary of more than one
 * row; HCT_EINVAL when no run is complete; HCT_EIO. */
int hct_lbm_collect(const char *const *args, size_t nargs, FILE *out, const char *tool,
		    struct hct_lbm_collect_notes *notes);

#endif
