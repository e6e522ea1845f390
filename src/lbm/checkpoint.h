/* checkpoint.h — saving and restoring the lattice state.
 *
 * File format (version 1), all integers and doubles in the byte order of
 * the machine that wrote it, which an order mark checks:
 *   bytes  0..7   magic "HCTLBMCK"
 *          8..11  uint32 version (1)
 *         12..15  uint32 byte-order mark 0x01020304
 *         16..23  uint64 header size H (bytes, from offset 0)
 *         24..31  uint64 payload size P = 9 nx ny * 8
 *         32..39  uint64 checksum of bytes 40..H+P-1
 *         40..    int64 nx, ny, step, collision; double tau, magic, gx, gy,
 *                 and the run's bookkeeping (reference mass, last flux)
 *   bytes H..H+P-1  the populations f_q - w_q (SoA) in the lattice's in-place
 *                  (AA) layout at the stored step
 * Version 2 is version 1 with an extension: the payload holds the
 * populations followed by E = P/8 - 9 nx ny doubles that the run loop
 * owns (the cells' state and the measurements of a run with cells; see
 * sim.c).  Version 3 adds the scene the state was computed for: the
 * header goes on at byte 128 with a uint64 text length T and T bytes of
 * text (no NUL), zero-padded to H = 136 + T rounded up to 8; its payload
 * is that of version 1 or 2 (E = 0 or more).  The run loop writes
 * version 3 (the text is what a restart must continue: the scene's
 * physics, sim.c); versions 1 and 2, written without a text, are read
 * too, and give none.
 * The checksum is a 64-bit FNV-1a over 8-byte words followed by a final
 * avalanche; it catches truncation, bit flips and torn writes.
 * A file is written to PATH.tmp.PID, fsync'ed, renamed over PATH and the
 * directory fsync'ed, so PATH always holds a complete checkpoint.
 */
#ifndef HCT_LBM_CHECKPOINT_H
#define HCT_LBM_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "lbm/lattice.h"

#define HCT_LBM_CKPT_VERSION 1
#define HCT_LBM_CKPT_VERSION_EXT 2
#define HCT_LBM_CKPT_VERSION_SCENE 3

/* The checksum a checkpoint stores at bytes 32..39, of its bytes from
 * 40 to the end (for tools and tests that repair or forge a file). */
uint64_t hct_lbm_ckpt_checksum(const void *p, size_t n);

/* What the run loop needs besides the populations to continue exactly. */
struct hct_lbm_ckpt_meta {
	double dmass0;      /* mass - nodes at the start of the first run */
	double flux_prev;   /* flux at the last sample (stop criterion) */
	long sample_prev;   /* step of that sample, -1 if none */
};

int hct_lbm_ckpt_write(const char *path, struct hct_lbm *lb,
		       const struct hct_lbm_ckpt_meta *m);
/* Refuses (HCT_EIO) a file that is short, long, corrupted, of another
 * version or byte order, or whose bookkeeping the run cannot use (a
 * reference mass that is not finite and positive, a flux that is not
 * finite, a sample step outside -1..step), or (HCT_EINVAL) written for
 * other lattice parameters; the lattice is untouched unless HCT_OK is
 * returned. */
int hct_lbm_ckpt_read(const char *path, struct hct_lbm *lb, struct hct_lbm_ckpt_meta *m);

/* The same with the extension ext[0..n-1] and the scene text (version 3
 * when scene is not NULL; else version 2, or 1 for n = 0).  The reader
 * returns malloc'ed copies of the extension in *ext (NULL and *n = 0 for
 * none) and of the text in *scene (NULL for a file of version 1 or 2),
 * to be freed by the caller; besides the checks of hct_lbm_ckpt_read()
 * it refuses (HCT_EIO) a text that is not one, or whose padding is not
 * zero. */
int hct_lbm_ckpt_write_ext(const char *path, struct hct_lbm *lb,
			   const struct hct_lbm_ckpt_meta *m, const double *ext, size_t n,
			   const char *scene);
int hct_lbm_ckpt_read_ext(const char *path, struct hct_lbm *lb, struct hct_lbm_ckpt_meta *m,
			  double **ext, size_t *n, char **scene);

#endif
