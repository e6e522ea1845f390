# lbm_cells.sh — hct-lbm with red cells: refused cell scenes (exit 2,
# file:line:key; every bound of the new keys, the node spacing), the 2-
# and 3-point kernels on long runs, the lowered drive's warning, too few
# samples for a statistic,
# the [run] rel_err stop, the shipped cell models in
# short runs (summary columns, series, profile, membranes' VTK, no NaN),
# the hard cases (H_t = 0.6, single file, Ca = 0.09 and 90, near contact,
# touching a wall), a diverging run stopped naming step and cell, and a
# restart bitwise the uninterrupted run.
. "$(dirname "$0")/lib.sh"
T=hct-lbm
S=$T_TMP/s.scene
MODELS=$(cd "$(dirname "$0")/../../models" && pwd)

cells() { # cells LINES...: a 30 x 40 channel (lines 1-8) and the lines given
	printf '[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\numax = 0.004\n[run]\nsteps = 20\n' >"$S"
	for x in "$@"; do printf '%b\n' "$x" >>"$S"; done
}

nonan() { ! printf '%s' "$1" | grep -qiE 'nan|inf'; }

# Refused scenes: file, line, key; exit 2; nothing on stdout
cells '[cells]\nx = 10,14\ny = 15,15'
t_usage $T "$S"; t_grep "s.scene:10: \[cells\] x: cell 1 at \(14, 15\) overlaps cell 0 at \(10, 15\)" "$T_ERR"
cells '[cells]\nht = 0.8'
t_usage $T "$S"; t_grep "s.scene:10: \[cells\] ht: 8 cells \(H_t = 0.754\) do not fit in the 40 x 30 channel at the repulsion range 1: at most 6 \(H_t = 0.5655\)" "$T_ERR"
t_usage $T "$MODELS/healthy.scene" -s cells.ht=0.85
t_grep "\-s cells.ht: .* do not fit in the 178 x 89 channel" "$T_ERR"
cells '[cells]\ncount = 1\nnodes = 12'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] nodes: nodes = 12 are too few for R = 6: node spacing .* \(at least 23 nodes\)" "$T_ERR"
cells '[cells]\ncount = 1\nnodes = 200'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] nodes: nodes = 200 are too many for R = 6: node spacing perimeter/nodes = 0.2253 < 0.3, where the explicit coupling diverges in the first steps \(at most 150 nodes, or a larger R\)" "$T_ERR"
t_usage $T "$MODELS/healthy.scene" -s cells.nodes=151
t_grep "^hct-lbm: error: -s cells.nodes: nodes = 151 are too many for R = 6: .* \(at most 150 nodes, or a larger R\)" "$T_ERR"
t_ok "nothing on stdout" [ -z "$T_OUT" ]
# The 2- and 3-point kernels run beyond the 6000 and 12000 steps they
# were once refused after
cells '[cells]\ncount = 1\n[membrane]\nkernel = 2'
t_exit 0 $T -q "$S" -s run.steps=6001 -s drive.umax=0.001
t_ok "kernel 2 row finite" nonan "$T_OUT"
t_exit 0 $T -q "$S" -s run.steps=12001 -s drive.umax=0.001 -s membrane.kernel=3
t_ok "kernel 3 row finite" nonan "$T_OUT"
cells '[cells]\ncount = 1\n[membrane]\nkappa = -0.01'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] kappa: .*-0.01 must be > 0" "$T_ERR"
cells '[cells]\ncount = 1\n[membrane]\nstretching = -1'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] stretching: '-1': expected 'inextensible' or a stretching modulus > 0" "$T_ERR"
cells '[cells]\ncount = 1\n[membrane]\narea = -1'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] area: " "$T_ERR"
cells '[cells]\ncount = 1\n[interaction]\nstrength = -1'
t_usage $T "$S"; t_grep "s.scene:12: \[interaction\] strength: " "$T_ERR"
cells '[cells]\ncount = 1\n[membrane]\nkappa = 0.5'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] kappa: refused before the run: bending modulus kappa = 0.5 is too stiff for the explicit coupling" "$T_ERR"
# a tau the cells do not stand: named at tau (in the file, and as -s), not at the drive
cells '[cells]\ncount = 1'
t_usage $T "$S" -s lattice.tau=3
t_grep "error: -s lattice.tau: refused before the run: tau = 3 with cells: the stability limits of the membrane and the repulsion hold for tau in \[0.6, 2\]" "$T_ERR"
sed 's/^tau = 1$/tau = 0.55/' "$S" >"$S.t" && mv "$S.t" "$S"
t_usage $T "$S"; t_grep "s.scene:4: \[lattice\] tau: refused before the run: tau = 0.55 with cells" "$T_ERR"
printf '[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\ng = 1e-6\nshear = 1e-4\n[run]\nsteps = 1\n' >"$S"
t_usage $T "$S"; t_grep "s.scene:7: \[drive\] shear: conflicts with \[drive\] g at .*s.scene:6" "$T_ERR"
t_usage $T "$MODELS/healthy.scene" -s drive.shear=1e-4
t_grep "\-s drive.shear: conflicts with \[drive\] umax at .*healthy.scene" "$T_ERR"
cells '[membrane]\nCa = 1'
t_usage $T "$S"; t_grep "s.scene:9: \[membrane\]: needs a \[cells\] section" "$T_ERR"
t_usage $T "$MODELS/healthy.scene" -s cells.count=40
t_grep "healthy.scene:[0-9]+: \[cells\] ht: conflicts with \[cells\] count at -s" "$T_ERR"
# Bounds of the keys without a check above, each at its file, line and key
cells '[cells]\ncount = 1\nseed = 4294967296'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] seed: 4294967296 is outside 0..4294967295" "$T_ERR"
cells '[cells]\ncount = 1\nseed = -1'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] seed: -1 is outside 0..4294967295" "$T_ERR"
cells '[cells]\ncount = 1\nnodes = 100001'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] nodes: 100001 is outside 0..100000" "$T_ERR"
cells '[cells]\ncount = 1\nR = 1.9'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] R: " "$T_ERR"
cells '[cells]\ncount = 1\nnu2d = 0.29'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] nu2d: " "$T_ERR"
cells '[cells]\nht = 0.91'
t_usage $T "$S"; t_grep "s.scene:10: \[cells\] ht: " "$T_ERR"
cells "[cells]\nx = $(seq -s, 1 65)\ny = 15"
t_usage $T "$S"; t_grep "s.scene:10: \[cells\] x: 65 values: at most 64 cells are placed by position" "$T_ERR"
cells '[cells]\nx = nan\ny = 15'
t_usage $T "$S"; t_grep "s.scene:10: \[cells\] x: .*'nan' is not a number" "$T_ERR"
cells '[cells]\nx = 10\ny = 15\nangle = 1e999'
t_usage $T "$S"; t_grep "s.scene:12: \[cells\] angle: " "$T_ERR"
cells '[cells]\ncount = 1\n[membrane]\nCa = 0'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] Ca: " "$T_ERR"
cells '[cells]\ncount = 1\n[membrane]\nkernel = 1'
t_usage $T "$S"; t_grep "s.scene:12: \[membrane\] kernel: '1' is not one of 2\|3\|4" "$T_ERR"
cells '[cells]\ncount = 1\n[interaction]\nrange = 0'
t_usage $T "$S"; t_grep "s.scene:12: \[interaction\] range: " "$T_ERR"
cells '[cells]\ncount = 1\n[interaction]\nrange = 10'
t_usage $T "$S"; t_grep "s.scene:12: \[interaction\] range: range 10: cells of radius R = 6 do not fit across the channel of width 30 with this range \(2 R \+ 2 range = 32\)" "$T_ERR"
cells '[cells]\ncount = 1\nR = 14.5'
t_usage $T "$S"; t_grep "s.scene:11: \[cells\] R: cells of radius 14.5 do not fit across the channel of width 30 \(2 R \+ 2 range = 31\)" "$T_ERR"
cells 'sample = 5\nrel_err = -0.1\n[cells]\ncount = 1'
t_usage $T "$S"; t_grep "s.scene:10: \[run\] rel_err: " "$T_ERR"
printf '[lattice]\nW = 30\nL = 40\ntau = 1\n[drive]\nshear = 0\n[run]\nsteps = 1\n' >"$S"
t_usage $T "$S"; t_grep "s.scene:6: \[drive\] shear: " "$T_ERR"
t_ok "nothing on stdout" [ -z "$T_OUT" ]
t_ok "no nan in the messages" nonan "$T_ERR"

# -s cells.count=40 in place of ht
D=$T_TMP/count
sed '/^ht = /d' "$MODELS/healthy.scene" >"$T_TMP/nh.scene"
t_exit 0 $T -q -o "$D" "$T_TMP/nh.scene" -s cells.count=40 -s run.steps=20 -s output.vtk=0
t_grep '^# cells: N = 40 R = 6 nu2d = 0.7 ' "$T_OUT"

# Ca = 0.09: the drive lowered at the same Ca, the steps raised, a warning
# (none with -q)
D=$T_TMP/ca009
t_exit 0 $T -o "$D" "$MODELS/healthy.scene" -s membrane.Ca=0.09 -s run.steps=100 -s output.vtk=0
t_grep "^hct-lbm: warning: Ca = 0.09 asks for kappa = eta gammadot R\^3/Ca beyond the bending limit of the explicit coupling at U_max = 0.004: the drive is lowered 3.08[0-9]* times to U_max = 0.0012979" "$T_ERR"
t_grep "steps 100 -> 309" "$T_ERR"
t_grep '^# drive lowered 3.08[0-9]* times for the bending stability at this Ca: U_max asked = 0.004, steps asked = 100' "$T_OUT"
t_grep '^# membrane: Ca = 0.09 kappa = 0.028 \(Ca given' "$T_OUT"
t_ok "no nan at Ca = 0.09" nonan "$T_OUT"
t_ok "309 steps" awk '!/^#/ && NF { k = 1; if (!($8 == 309)) bad = 1 } END { exit bad || !k }' "$D/summary.tsv"
# Too few samples (one, at the start from rest, where Q_T is round-off):
# no statistic, 0 in its columns and flags 1, never eta_app = Q_0/1e-20
t_ok "309 steps: one sample, no statistic, flags 1" awk '!/^#/ && NF { n = 1; for (k = 21; k <= 33; k++) if ($k != 0) bad = 1; if (!($34 == 1 && $36 == 1)) bad = 1 } END { exit bad || !n }' "$D/summary.tsv"
t_ok "309 steps: no ratio at t = 0 in series.tsv" awk '!/^#/ && NF { k = 1; if (!($1 == 0 && $8 == 0 && $9 == 0)) bad = 1 } END { exit bad || !k }' "$D/series.tsv"
t_grep '^# flags: .* 1 = too few samples \(fewer than 32: no mean and no error, written as 0\)' "$(cat "$D/summary.tsv")"
# the same run with -q: no warning, the same summary (the comment lines
# keep the factor, U_max and steps asked, and those run)
OUT009=$T_OUT
t_exit 0 $T -q -o "$T_TMP/ca009q" "$MODELS/healthy.scene" -s membrane.Ca=0.09 -s run.steps=100 -s output.vtk=0
t_ok "no warning with -q" [ -z "$T_ERR" ]
t_grep '^# drive: umax = 0.004 .* U_max = 0.00129791' "$T_OUT"
t_grep '^# run: steps = 309 ' "$T_OUT"
rows() { printf '%s\n' "$1" | awk '!/^#/ { $13 = $14 = ""; print }'; } # no MLUPS, wall_s
t_ok "-q: the same rows" [ "$(rows "$OUT009")" = "$(rows "$T_OUT")" ]
t_ok "-q: the same comments" [ "$(printf '%s\n' "$OUT009" | grep '^#')" = "$(printf '%s\n' "$T_OUT" | grep '^#')" ]
D=$T_TMP/ca90
t_exit 0 $T -o "$D" "$MODELS/healthy.scene" -s membrane.Ca=90 -s run.steps=200 -s output.vtk=200
t_ok "no warning at Ca = 90" [ -z "$T_ERR" ]
t_ok "no nan at Ca = 90" nonan "$T_OUT"
# kappa = eta gammadot R^3/Ca with eta = nu = 0.4 (rho 1), gammadot =
# 2 U_max/W, U_max = 0.004 (not lowered), R = 6, W = 89: 8.629213483e-05
t_grep '^# membrane: Ca = 90 kappa = 8.629213483e-05 \(Ca given; Ca = eta gammadot R\^3/kappa, gammadot = 8.988764045e-05\)' "$T_OUT"
t_ok "Ca = 90: the summary's Ca and kappa" awk '!/^#/ && NF { k = 1; if (!($18 == 90 && $19 == 8.629213483e-05)) bad = 1 } END { exit bad || !k }' "$D/summary.tsv"
t_ok "Ca = 90 after 200 steps: 42 cells, apart by > 0.5, nodes within [0.9, W - 0.9]" sh -c "awk -v L=178 -f \"\$1\" \"\$2\" | awk '{ k = 1; ok = (\$1 > 0.5 && \$2 > 0.9 && \$3 < 88.1 && \$4 == 42) } END { exit !(k && ok) }'" _ "$(dirname "$0")/gap.awk" "$D/cells_00000200.vtk"

# The shipped models run (short), with every output
for m in healthy spherocytosis stiff capsule single-file; do
	D=$T_TMP/$m
	t_exit 0 $T -q -o "$D" "$MODELS/$m.scene" -s run.steps=200 -s run.sample=50 -s output.vtk=100
	t_grep '^# W L tau g nu Re Mach steps Q_T Q_0 U_max mass_drift MLUPS wall_s Ht R nu2d Ca kappa N_cells Q_rbc Q_rbc_err H_r H_r_err e e_err e_lo e_lo_err e_hi e_hi_err eta_app eta_app_err blocks samples warmup_samples flags converged$' "$T_OUT"
	t_ok "$m: no nan" nonan "$T_OUT$(cat "$D/series.tsv" "$D/profile.tsv")"
	for f in summary.tsv series.tsv profile.tsv field_00000100.vtk cells_00000100.vtk; do
		t_ok "$m: $f" [ -s "$D/$f" ]
	done
	t_grep '^# step Q Q_exact mass mass_drift umax Q_rbc H_r eta_app e_lo e_hi$' "$(cat "$D/series.tsv")"
	t_grep '^# y u_x u_exact error u_mean ht$' "$(cat "$D/profile.tsv")"
	t_ok "$m: 5 samples" [ "$(grep -vc '^#' "$D/series.tsv")" -eq 5 ]
done
t_grep '^# membrane: .* ks = 0.05 ' "$(cat "$T_TMP/capsule/summary.tsv")"
# Q_T is the mean that H_r and eta_app divide by, not the last sample: 40
# samples of a start from rest (the last one's Q_0/Q_T was 5.49, eta_app 7.04)
t_exit 0 $T -q -o "$T_TMP/qt" "$MODELS/healthy.scene" -s run.steps=400 -s run.sample=10 -s output.vtk=0
t_ok "Q_0/Q_T = eta_app (to the 10 digits written)" awk '!/^#/ && NF { k = 1; d = $10 / $9 - $31; if (!($36 < 8 && (d < 0 ? -d : d) < 1e-9 * $31)) bad = 1 } END { exit bad || !k }' "$T_TMP/qt/summary.tsv"
t_grep '^# Q_T = \(1/L\) sum u_x, its mean as for Q_rbc \(relative error that of eta_app; with flag 1 the last step.s\)' "$T_OUT"
t_grep '^# cells: N = 7 R = 6 ' "$(cat "$T_TMP/single-file/summary.tsv")"
# The membranes' file: POLYDATA, one closed line of M + 1 points per cell
V=$T_TMP/healthy/cells_00000100.vtk
t_grep '^DATASET POLYDATA$' "$(cat "$V")"
t_grep '^POINTS 1554 double$' "$(cat "$V")"
t_grep '^LINES 42 1638$' "$(cat "$V")"
t_ok "42 lines of 38 indices, first = last" awk '/^LINES/ { on = 1; next } /^CELL_DATA/ { on = 0 } on { if ($1 != 38 || $2 != $NF) exit 1; n++ } END { exit n != 42 }' "$V"
t_ok "row hematocrit sums to about H_t W" awk '!/^#/ { s += $6 } END { exit !(s > 0.29 * 89 * 0.97 && s < 0.3 * 89 * 1.03) }' "$T_TMP/healthy/profile.tsv"

# [run] rel_err: a circle on the centreline, whose samples all lie within
# 1e-4 of each other, stops at the first test on 1024 samples (converged = 1,
# Q_rbc_err <= rel_err Q_rbc); at 1e-9 it runs to the end
printf '[lattice]\nW = 24\nL = 40\ntau = 1\n[drive]\numax = 0.005\n[run]\nsteps = 20000\nwarmup = 3000\nsample = 7\nrel_err = 0.01\n[cells]\nx = 20\ny = 12\nR = 4\nnu2d = 1\n[membrane]\nCa = 1\n[output]\nprofile = no\n' >"$S"
t_exit 0 $T -q -o "$T_TMP/relerr" "$S"
t_ok "rel_err: stopped early, converged" awk '!/^#/ && NF { k = 1; if (!($8 == 10164 && $37 == 1 && $22 <= 0.01 * $21 && $34 == 1024)) bad = 1 } END { exit bad || !k }' "$T_TMP/relerr/summary.tsv"
t_grep '^# stop: when the relative error of Q_rbc <= rel_err = 0.01$' "$T_OUT"
t_exit 0 $T -q -o "$T_TMP/relerr" "$S" -s run.rel_err=1e-9
t_ok "rel_err 1e-9: all steps, not converged" awk '!/^#/ && NF { k = 1; if (!($8 == 20000 && $37 == 0)) bad = 1 } END { exit bad || !k }' "$T_TMP/relerr/summary.tsv"
# [run] min_strain: no stop before the strain gammadot t = 6, step
# 6/(2 U_max/W) = 14400; the next test, on 1664 samples, stops it; a run
# the stop ended at 10164, restarted with the minimum, goes on to the same
# step, bitwise; a minimum beyond the run is warned about
t_exit 0 $T -q -o "$T_TMP/minstr" "$S" -s run.min_strain=6 -s checkpoint.file=m.ckpt
t_ok "min_strain 6: stopped at the first test from step 14400" awk '!/^#/ && NF { k = 1; if (!($8 == 14644 && $37 == 1 && $34 == 1664)) bad = 1 } END { exit bad || !k }' "$T_TMP/minstr/summary.tsv"
t_grep '^# stop: when the relative error of Q_rbc <= rel_err = 0.01, from the strain gammadot t = min_strain = 6 on \(step 14400\)$' "$T_OUT"
t_grep '^min_strain = 6$' "$($T --canonical "$S" -s run.min_strain=6)"
t_ok "no min_strain line when not given: the scene hashes before it stay" sh -c "! $T --canonical \"\$1\" | grep -q min_strain" _ "$S"
mkdir "$T_TMP/minstr2"
t_exit 0 $T -q -o "$T_TMP/minstr2" "$S" -s checkpoint.file=m.ckpt
t_exit 0 $T -q -o "$T_TMP/minstr2" "$S" -s run.min_strain=6 -s checkpoint.file=m.ckpt --restart "$T_TMP/minstr2/m.ckpt"
t_ok "stopped at 10164, restarted with min_strain 6: the same run, bitwise" cmp -s "$T_TMP/minstr/m.ckpt" "$T_TMP/minstr2/m.ckpt"
t_ok "... and the same summary row" [ "$(grep -v '^#' "$T_TMP/minstr/summary.tsv" | cut -d' ' -f1-12,15-)" = "$(grep -v '^#' "$T_TMP/minstr2/summary.tsv" | cut -d' ' -f1-12,15-)" ]
t_exit 0 $T -o "$T_TMP/minstr" "$S" -s run.min_strain=9 -s run.steps=12000
t_grep "^hct-lbm: warning: \[run\] min_strain = 9 is beyond the strain of the run, gammadot steps = 5: the rel_err stop will not end it$" "$T_ERR"
t_ok "min_strain 9 over 12000 steps: all steps, not converged" awk '!/^#/ && NF { k = 1; if (!($8 == 12000 && $37 == 0)) bad = 1 } END { exit bad || !k }' "$T_TMP/minstr/summary.tsv"
t_usage $T -o "$T_TMP/minstr" "$S" -s run.min_strain=-1
t_grep "run.min_strain: .*must be >= 0" "$T_ERR"
printf '[lattice]\nW = 24\nL = 40\ntau = 1\n[drive]\ng = 0\n[run]\nsteps = 200\nsample = 7\nrel_err = 0.01\nmin_strain = 5\n[cells]\ncount = 1\nR = 4\n[membrane]\nkappa = 0.01\n' >"$S"
t_usage $T -o "$T_TMP/minstr" "$S"
t_grep "s.scene:11: \[run\] min_strain: a strain gammadot t needs a drive with a nonzero shear rate" "$T_ERR"

# Hard cases: crowded, near contact, touching a wall: a result, no NaN,
# and the membranes apart and off the walls at the end (gap.awk: the
# smallest distance between nodes of different cells, the nodes' y range;
# the repulsion acts within 1 of a membrane or a wall)
GAP=$(dirname "$0")/gap.awk
D=$T_TMP/crowd
t_exit 0 $T -q -o "$D" "$MODELS/healthy.scene" -s cells.ht=0.6 -s run.steps=300 -s output.vtk=300
t_grep '^# cells: N = 84 ' "$T_OUT"
t_ok "no nan at H_t = 0.6" nonan "$T_OUT"
t_ok "H_t = 0.6 after 300 steps: 84 cells, apart by > 0.5, nodes within [0.9, W - 0.9]" sh -c "awk -v L=178 -f \"\$1\" \"\$2\" | awk '{ k = 1; ok = (\$1 > 0.5 && \$2 > 0.9 && \$3 < 88.1 && \$4 == 84) } END { exit !(k && ok) }'" _ "$GAP" "$D/cells_00000300.vtk"
cells '[cells]\nx = 10,10\ny = 8,16.4\n[output]'
t_exit 0 $T -q -o "$T_TMP/near" "$S" -s run.steps=500 -s output.vtk=500
t_ok "no nan near contact" nonan "$T_OUT"
t_ok "near contact (1.17 apart at the start): still apart by > 0.5 at step 500" sh -c "awk -v L=40 -f \"\$1\" \"\$2\" | awk '{ k = 1; ok = (\$1 > 0.5 && \$1 < 1e3 && \$4 == 2) } END { exit !(k && ok) }'" _ "$GAP" "$T_TMP/near/cells_00000500.vtk"
cells '[cells]\nx = 10\ny = 5\n[output]'
t_exit 0 $T -q -o "$T_TMP/wall" "$S" -s run.steps=500 -s run.sample=10 -s output.vtk=500
t_ok "no nan at a wall" nonan "$T_OUT"
t_ok "at a wall: every node above y = 0.9 at step 500" sh -c "awk -v L=40 -f \"\$1\" \"\$2\" | awk '{ k = 1; ok = (\$2 > 0.9 && \$4 == 1) } END { exit !(k && ok) }'" _ "$GAP" "$T_TMP/wall/cells_00000500.vtk"
t_ok "e_lo about 1 at the wall" awk '!/^#/ && NF { k = 1; if (!($27 > 0.9 && $27 < 3)) bad = 1 } END { exit bad || !k }' "$T_TMP/wall/summary.tsv"

# A diverging run is stopped by the guards, naming the step and the cell
printf '[lattice]\nW = 30\nL = 40\ntau = 0.6\n[drive]\numax = 0.29\n[run]\nsteps = 3000\nunsafe = yes\n[cells]\ncount = 4\n[membrane]\nkappa = 0.0001\nstretching = 0.001\narea = 0.001\n' >"$S"
t_exit 1 $T "$S"
t_grep "^hct-lbm: error: the cells diverged: step [0-9]+: cell [0-3] diverged \(edge strain 0.5[0-9]*, guard 0.5;" "$T_ERR"
t_ok "nothing on stdout" [ -z "$T_OUT" ]
t_exit 1 $T "$S" -s membrane.stretching=inextensible -s membrane.area=0 -s run.umax_stop=0.05 -s run.check=100
t_grep "^hct-lbm: error: step [0-9]+: runaway velocity .*; worst cell [0-3] \(edge strain [0-9.e-]+, area change [0-9.e-]+\)" "$T_ERR"

# Restart identity with cells: 300 steps = 170 + 130 from the checkpoint
C=$T_TMP/ck; mkdir "$C"
cells '[cells]\nht = 0.3\nseed = 5\n[checkpoint]\nfile = c.ckpt\n[output]\nvtk = 0'
t_exit 0 $T -q -o "$C" "$S" -s run.steps=300 -s run.sample=10; cp "$C/c.ckpt" "$C/full.ckpt"; cp "$C/summary.tsv" "$C/full.tsv"
t_exit 0 $T -q -o "$C" "$S" -s run.steps=170 -s run.sample=10
t_exit 0 $T -q -o "$C" "$S" -s run.steps=300 -s run.sample=10 --restart "$C/c.ckpt"
t_ok "restart continues bitwise" cmp -s "$C/c.ckpt" "$C/full.ckpt"
t_ok "the same summary" [ "$(grep -v '^#' "$C/summary.tsv" | cut -d' ' -f1-12,15-)" = "$(grep -v '^#' "$C/full.tsv" | cut -d' ' -f1-12,15-)" ]
t_grep '^HCTLBMCK' "$(head -c 8 "$C/c.ckpt")"
# The checkpoint holds its scene: other physics is refused by --restart and
# by --resume (which restarts from the checkpoint it finds), naming the key
t_usage $T -q -o "$C" "$S" -s run.steps=300 -s run.sample=10 -s membrane.Ca=9 --restart "$C/full.ckpt"
t_grep "full.ckpt: written for another scene: \[membrane\] 'Ca = 0.9' against 'Ca = 9' \(the checkpoint's, then this scene's\): a restart continues the same run, in which only \[run\] steps, rel_err, min_strain and tol may change" "$T_ERR"
R=$T_TMP/ck-resume; mkdir "$R"; cp "$C/full.ckpt" "$R/c.ckpt"
t_usage $T -q -o "$R" "$S" -s run.steps=400 -s run.sample=10 -s cells.seed=6 --resume
t_grep "ck-resume/c.ckpt: written for another scene: \[cells\] 'seed = 5' against 'seed = 6'" "$T_ERR"
t_exit 0 $T -q -o "$R" "$S" -s run.steps=400 -s run.sample=10 -s run.rel_err=0.5 --resume
t_ok "a longer run with another rel_err restarts, without a warning" [ -z "$T_ERR" ]
t_usage $T -q -o "$C" "$S" -s cells.seed=6 -s run.steps=300 -s cells.R=5 --restart "$C/full.ckpt"
t_grep "written for other cells" "$T_ERR"
cells '[checkpoint]\nfile = c.ckpt'
t_usage $T -q -o "$C" "$S" -s run.steps=300 --restart "$C/full.ckpt"
t_grep "written by a run with cells; the scene has no \[cells\] section" "$T_ERR"
t_exit 0 $T -q -o "$C" "$S" -s run.steps=10
cells '[cells]\ncount = 1'
t_usage $T -q -o "$C" "$S" -s run.steps=300 --restart "$C/c.ckpt"
t_grep "written by a run without cells; the scene has \[cells\]" "$T_ERR"

# Threads: 1 and 2 give the same checkpoint
cells '[cells]\nht = 0.3\nseed = 5\n[checkpoint]\nfile = t.ckpt'
t_exit 0 $T -q -o "$C" "$S" -s run.steps=100 -j 1; cp "$C/t.ckpt" "$C/t1.ckpt"
t_exit 0 $T -q -o "$C" "$S" -s run.steps=100 -j 2
t_ok "1 and 2 threads bitwise" cmp -s "$C/t.ckpt" "$C/t1.ckpt"

t_done
