/* vtk.h — density and velocity snapshots as legacy VTK files.
 *
 * Binary legacy VTK (format version 3.0), STRUCTURED_POINTS with the
 * nodes at (x + 1/2, y + 1/2, 0), lattice units: a scalar "density" and a
 * vector "velocity" (u_x, u_y, 0), doubles, big-endian as the legacy
 * format requires (VTK User's Guide, "VTK File Formats").  ParaView and
 * VisIt read it as is.  The membranes of the cells go to a POLYDATA file
 * of their own (a legacy file holds one dataset).
 */
#ifndef HCT_LBM_VTK_H
#define HCT_LBM_VTK_H

#include "lbm/lattice.h"

struct hct_lbm_vtk;

/* Buffers for a writer of this lattice's size: allocate once, write many. */
int hct_lbm_vtk_alloc(struct hct_lbm_vtk **v, const struct hct_lbm *lb);
void hct_lbm_vtk_free(struct hct_lbm_vtk *v);
/* Write the current moments to path (HCT_EIO with the reason on failure). */
int hct_lbm_vtk_write(struct hct_lbm_vtk *v, const struct hct_lbm *lb, const char *path);

/* The membranes of n cells of m nodes (x, y: cell k's nodes from k m) at
 * step t as legacy ASCII POLYDATA: the nodes as POINTS (z = 0), one
 * closed polyline per cell in LINES (m + 1 indices, the first repeated),
 * and the cell number as CELL_DATA scalar "cell".  Beside the field file
 * of the same step in ParaView.  HCT_EIO on failure. */
int hct_lbm_vtk_write_cells(const char *path, long t, long n, long m, const double *x,
			    const double *y);

#endif
