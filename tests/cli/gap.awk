# gap.awk -v L=LENGTH cells_T.vtk: the smallest distance between membrane
# nodes of different cells (periodic in x over L), the smallest and the
# largest node y, and the number of cells, of an hct-lbm membranes file;
# nodes binned in squares of side 2, so that only neighbours are compared
/^POINTS/ { np = $2; mode = "p"; i = 0; next }
/^LINES/ { mode = "l"; c = 0; next }
/^CELL_DATA/ { mode = "" }
mode == "p" && NF { for (k = 1; k <= NF; k += 3) { x[i] = $k - L * int($k / L); if (x[i] < 0) x[i] += L; y[i] = $(k + 1); i++ } }
mode == "l" && NF { for (k = 2; k <= NF; k++) cell[$k] = c; c++ }
END {
	nb = int(L / 2); if (nb < 1) nb = 1
	for (a = 0; a < np; a++) { bx = int(x[a] / 2) % nb; by = int(y[a] / 2); bin[bx, by] = bin[bx, by] " " a }
	g = 1e300; ylo = 1e300; yhi = -1e300
	for (a = 0; a < np; a++) {
		if (y[a] < ylo) ylo = y[a]; if (y[a] > yhi) yhi = y[a]
		bx = int(x[a] / 2) % nb; by = int(y[a] / 2)
		for (dx = -1; dx <= 1; dx++) for (dy = -1; dy <= 1; dy++) {
			n = split(bin[(bx + dx + nb) % nb, by + dy], list, " ")
			for (j = 1; j <= n; j++) { b = list[j]; if (cell[a] == cell[b]) continue
				ddx = x[a] - x[b]; if (ddx > L / 2) ddx -= L; if (ddx < -L / 2) ddx += L
				d = ddx * ddx + (y[a] - y[b]) ^ 2; if (d < g) g = d }
		}
	}
	printf "%.6g %.6g %.6g %d\n", sqrt(g), ylo, yhi, c
}
