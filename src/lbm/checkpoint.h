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
 * The checksum is a 64-bit FNV-1a over 8-byte words followed by a final
 * avalanche; it catches truncation, bit flips and torn writes.
 * A file is written to PATH.tmp.PID, fsync'ed, renamed over PATH and the
 * directory fsync'ed, so PATH always holds a complete checkpoint.
 */
#ifndef HCT_LBM_CHECKPOINT_H
#define HCT_LBM_CHECKPOINT_H

#include "lbm/lattice.h"

#define HCT_LBM_CKPT_VERSION 1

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

#endif
