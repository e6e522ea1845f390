# sweep.sh — hct-lbm --sweep, --resume, --collect and --canonical, and the
# runners in models/: the scenes and commands of a sweep, every refused
# sweep (exit 2 with the key and the value, nothing written), a rerun
# that keeps the runs and another sweep refused in the same directory,
# the scene hash (the same physics written differently hashes the same),
# an interrupted run restarted from its checkpoint bitwise the
# uninterrupted one, a sweep run with GNU parallel and rerun (the finished
# run skipped), collected and calibrated, the collect errors, and the
# Slurm script's array logic.
. "$(dirname "$0")/lib.sh"
T=hct-lbm
MODELS=$(cd "$(dirname "$0")/../../models" && pwd)
B=$T_TMP/base.scene
cd "$T_TMP" || exit 1

# A channel of 20 x 40 with cells of R = 4: 200 steps, a tenth of a second.
cat >"$B" <<EOF
# the test's base
[lattice]
W = 20
L = 40
tau = 1
[drive]
umax = 0.004
[run]
steps = 200
sample = 5
[cells]
ht = 0.2
R = 4
[membrane]
Ca = 0.9
stretching = inextensible
EOF

# usage
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2
t_grep "error: --sweep needs -o RUNS|--sweep needs -o RUNS" "$T_ERR"
t_usage $T --sweep "$B" --collect -o r
t_grep "give one" "$T_ERR"
t_usage $T --resume --restart x.ckpt "$B"
t_grep "not with --restart" "$T_ERR"
t_usage $T --collect
t_usage $T --collect -s a.b=1 x
t_usage $T --sweep "$B" -o r extra.scene
t_exit 0 $T --help
t_grep 'sweep BASE' "$T_OUT"

# Refused sweeps: exit 2 naming the key and the value; nothing written
t_usage $T --sweep "$B" -s cells.ht=0.1,0.95 -o bad
t_grep "error: --sweep .*base.scene: cells.ht=0.95: -s cells.ht: .*0.95 must be <= 0.9" "$T_ERR"
t_usage $T --sweep "$B" -s lattice.W=20:30:4 -o bad
t_grep "lattice.W=23.33333333: -s lattice.W: '23.33333333': trailing garbage" "$T_ERR"
t_usage $T --sweep "$B" -s cells.rr=1,2 -o bad
t_grep "cells.rr=1: -s cells.rr: unknown key" "$T_ERR"
t_usage $T --sweep "$B" -s membrane.Ca=1e4 -s drive.umax=0.004,0.15 -o bad
t_grep "drive.umax=0.15: -s drive.umax: refused before the run: Mach number" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.2,0.7 -o bad
t_grep "cells.ht=0.7: -s cells.ht: [0-9]+ cells \(H_t = 0.[0-9]+\) do not fit in the .* channel at the repulsion range 1: at most [0-9]+" "$T_ERR"
t_ok "a point whose cells cannot be placed: nothing written" [ ! -e bad ]
t_usage $T --sweep "$B" -s cells.ht=0.1:0.3:1000 -s membrane.Ca=1:10:1000 -o bad
t_grep "membrane.Ca=1:10:1000: 1000 x 1000 points, more than a sweep's 100000" "$T_ERR"
t_usage $T --sweep "$B" -s checkpoint.file=/tmp/x.ckpt -o bad
t_grep "checkpoint.file=/tmp/x.ckpt: .*need checkpoints of their own" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1:0.3 -o bad
t_grep "cells.ht=0.1:0.3: '0.1:0.3': a range is START:STOP:N" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht -o bad
t_grep "'cells.ht': expected SECTION.KEY=VALUES" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1,,0.2 -o bad
t_grep "empty value \(item 2\)" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1,0.1 -o bad
t_grep "the value '0.1' is given twice" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1 -s cells.ht=0.2 -o bad
t_grep "the key is swept twice" "$T_ERR"
t_usage $T --sweep "$T_TMP/none.scene" -s cells.ht=0.1 -o bad
t_grep "none.scene: cannot open" "$T_ERR"
t_ok "nothing written by refused sweeps" [ ! -e bad ]
mkdir full; : >full/x
t_usage $T --sweep "$B" -s cells.ht=0.1 -o full
t_grep "full: not empty, and no sweep's \(no sweep.tsv\)" "$T_ERR"

# The scenes, the runs table and the commands
t_exit 0 $T --sweep "$B" -s cells.ht=0.1:0.3:3 -s membrane.Ca=0.9 -o runs
CMDS=$T_OUT
printf '%s\n' "$CMDS" >cmds
t_ok "3 commands" [ "$(wc -l <cmds)" -eq 3 ]
t_grep "^hct-lbm --resume -o runs/ht=0.1 runs/ht=0.1/scene$" "$CMDS"
t_grep "^hct-lbm --resume -o runs/ht=0.3 runs/ht=0.3/scene$" "$CMDS"
t_grep "^# sweep: -s cells.ht=0.1:0.3:3 -s membrane.Ca=0.9$" "$(cat runs/sweep.tsv)"
t_grep "$(printf '^ht=0.2\t0.2\t0.9$')" "$(cat runs/sweep.tsv)"
t_grep "^# values: cells.ht=0.2, membrane.Ca=0.9$" "$(cat runs/ht=0.2/scene)"
t_grep "^# base: .*base.scene \(sha256 $(sha256sum "$B" | cut -c1-64)\)$" "$(cat runs/ht=0.2/scene)"
t_grep "^# \[checkpoint\]: added by the sweep" "$(cat runs/ht=0.2/scene)"
t_grep "^\[checkpoint\]$" "$(cat runs/ht=0.2/scene)"
t_grep "^final = yes$" "$(cat runs/ht=0.2/scene)"
# the scene whole: the same physics as the base with the values, the
# same hash; -j (threads) changes nothing, a step count does
h=$($T --canonical "$B" | sha256sum | cut -c1-64)
t_exit 0 $T --canonical runs/ht=0.2/scene
t_ok "the sweep's scene is the base's physics" [ "$(printf '%s\n' "$T_OUT" | sha256sum | cut -c1-64)" = "$h" ]
t_ok "threads: the same hash" [ "$($T --canonical "$B" -j 2 | sha256sum | cut -c1-64)" = "$h" ]
t_ok "steps: another hash" [ "$($T --canonical "$B" -s run.steps=201 | sha256sum | cut -c1-64)" != "$h" ]
# the same physics written otherwise: keys reordered, defaults given
cat >other.scene <<EOF
[run]
sample = 5
steps = 200
warmup = 0
[drive]
umax = 4e-3
[lattice]
tau = 1.0
L = 40
W = 20
collision = trt
[membrane]
stretching = inextensible
Ca = 0.90
[cells]
R = 4
ht = 0.2
seed = 1
[output]
EOF
t_ok "another layout: the same hash" [ "$($T --canonical other.scene | sha256sum | cut -c1-64)" = "$h" ]
# the same sweep again: nothing touched; another one refused
touch -d '2000-01-01' runs/ht=0.1/scene
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2,0.3 -s membrane.Ca=0.9 -o runs/
t_ok "the same commands" [ "$T_OUT" = "$CMDS" ]
t_grep "warning: runs: the same sweep: 3 of the 3 scenes were there and are kept" "$T_ERR"
t_ok "a kept scene is not rewritten" [ "$(date -r runs/ht=0.1/scene +%Y)" = 2000 ]
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -o runs
t_grep "error: --sweep: runs: holds another sweep \(runs/sweep.tsv: sweep sha256 [0-9a-f]{64}, this one's [0-9a-f]{64}\)" "$T_ERR"
t_ok "the runs table kept" grep -q '^ht=0.3' runs/sweep.tsv

# An interrupted run: its checkpoint at step 100 (written as SIGTERM
# would), then --resume restarts from it, bitwise the uninterrupted run
t_exit 0 $T -q -o runs/ht=0.1 runs/ht=0.1/scene -s run.steps=100 -s checkpoint.final=yes
t_ok "a checkpoint, no summary" sh -c '[ -f "$1" ] && [ ! -e "$2" ]' _ runs/ht=0.1/checkpoint.lbm runs/ht=0.1/summary.tsv
t_exit 0 $T --resume -o runs/ht=0.1 runs/ht=0.1/scene
t_grep "^hct-lbm: runs/ht=0.1: restarting from runs/ht=0.1/checkpoint.lbm$" "$T_ERR"
t_exit 0 $T -q -o ref runs/ht=0.1/scene
rows() { awk '!/^#/ { $13 = $14 = ""; print }' "$@"; } # without MLUPS, wall_s
t_ok "restarted = uninterrupted" [ "$(rows runs/ht=0.1/summary.tsv)" = "$(printf '%s\n' "$T_OUT" | rows)" ]
t_grep "^# scene: sha256 = $($T --canonical runs/ht=0.1/scene | sha256sum | cut -c1-64) \(of hct-lbm --canonical\)$" "$(cat runs/ht=0.1/summary.tsv)"

# --extend: the same runs longer; a finished run continues from its
# final checkpoint (the sweep's added [checkpoint] writes one), bitwise a
# run of the longer scene from the start
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -o ext
printf '%s\n' "$T_OUT" | sh >/dev/null 2>&1
t_ok "ext: both finished" sh -c '[ -s "$1" ] && [ -s "$2" ]' _ ext/ht=0.1/summary.tsv ext/ht=0.2/summary.tsv
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -o ext
t_grep "holds another sweep .*or --extend it when only \[run\] steps, rel_err, min_strain or tol differ" "$T_ERR"
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -o ext --extend
t_grep "warning: ext: extended: 2 of the 2 runs have their new scene and continue from their checkpoints, 0 are kept" "$T_ERR"
t_ok "ext: the summaries gone" sh -c '[ ! -e "$1" ] && [ ! -e "$2" ]' _ ext/ht=0.1/summary.tsv ext/ht=0.2/summary.tsv
t_exit 0 $T --resume -q -o ext/ht=0.2 ext/ht=0.2/scene
t_exit 0 $T --resume -o ext/ht=0.1 ext/ht=0.1/scene
t_grep "^hct-lbm: ext/ht=0.1: restarting from ext/ht=0.1/checkpoint.lbm$" "$T_ERR"
t_exit 0 $T -q -o ext-ref ext/ht=0.1/scene
t_ok "extended = the longer run" [ "$(awk '!/^#/ { $13 = $14 = ""; print }' ext/ht=0.1/summary.tsv)" = "$(printf '%s\n' "$T_OUT" | awk '!/^#/ { $13 = $14 = ""; print }')" ]
t_grep "^400 " "$(awk '!/^#/ { print $8 " " }' ext/ht=0.1/summary.tsv)"
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=300 -o ext --extend
t_grep "error: --sweep: ext/ht=0.1/scene:[0-9]+: steps = 400, this sweep's 300: an extension runs longer, never shorter" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -s lattice.tau=1.1 -o ext --extend
t_grep "ext/ht=0.1/scene:[0-9]+: 'tau = 1' against this sweep's 'tau = 1.1'" "$T_ERR"
# [run] min_strain, a line only when given: added by an extension (and
# the rel_err stop with it), then dropped again
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -s run.rel_err=0.5 -s run.min_strain=0.01 -o ext --extend
t_grep "warning: ext: extended: 2 of the 2 runs have their new scene" "$T_ERR"
t_grep "^min_strain = 0.01$" "$(cat ext/ht=0.1/scene)"
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -o ext --extend
t_grep "warning: ext: extended: 2 of the 2 runs have their new scene" "$T_ERR"
t_ok "min_strain dropped" sh -c '! grep -q min_strain "$1"' _ ext/ht=0.1/scene
t_usage $T --sweep "$B" -s cells.ht=0.1 -o new --extend
t_grep "new: no sweep to extend" "$T_ERR"
t_usage $T --collect ext --extend
t_grep "--extend is for --sweep" "$T_ERR"

# a sweep made before the added [checkpoint] wrote a final one (final =
# no): the same sweep again keeps its scenes, --extend gives the longer
# runs the new ones; another change in [checkpoint] is still refused
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -o old
sed -i 's/^final = yes$/final = no/' old/ht=0.1/scene old/ht=0.2/scene
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -o old
t_grep "warning: old: the same sweep: 2 of the 2 scenes were there and are kept" "$T_ERR"
t_grep "^final = no$" "$(cat old/ht=0.1/scene)"
t_exit 0 $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -o old --extend
t_grep "warning: old: extended: 2 of the 2 runs have their new scene" "$T_ERR"
t_grep "^final = yes$" "$(cat old/ht=0.2/scene)"
sed -i 's/^final = yes$/final = no/; s/^seconds = 600$/seconds = 601/' old/ht=0.1/scene
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=400 -o old
t_grep "error: --sweep: old/ht=0.1/scene: not the scene this sweep has for the run" "$T_ERR"
t_usage $T --sweep "$B" -s cells.ht=0.1,0.2 -s run.steps=800 -o old --extend
t_grep "old/ht=0.1/scene:[0-9]+: 'seconds = 601' against this sweep's 'seconds = 600'" "$T_ERR"

# The sweep with GNU parallel: the finished run is skipped, the others run
t_exit 0 sh "$MODELS/sweep-parallel.sh" -j 2 <cmds
t_grep "^hct-lbm: runs/ht=0.1: finished \(its summary.tsv\), skipped$" "$T_ERR"
t_ok "one skipped" [ "$(printf '%s\n' "$T_ERR" | grep -c skipped)" -eq 1 ]
t_ok "three summaries on stdout" [ "$(printf '%s\n' "$T_OUT" | grep -c '^# W L tau')" -eq 3 ]
for r in 0.1 0.2 0.3; do t_ok "runs/ht=$r/summary.tsv" [ -s "runs/ht=$r/summary.tsv" ]; done
t_ok "no temporary file left" [ -z "$(ls runs/*/ | grep tmp)" ]
# all finished: a rerun runs nothing
t_exit 0 sh "$MODELS/sweep-parallel.sh" <cmds
t_ok "all skipped" [ "$(printf '%s\n' "$T_ERR" | grep -c skipped)" -eq 3 ]
t_exit 0 env SWEEP_DRY_RUN=1 sh "$MODELS/sweep-parallel.sh" <cmds
t_ok "dry run: the commands" [ "$(printf '%s\n' "$T_OUT" | sort)" = "$(sort cmds)" ]

# A summary of another scene, and an incomplete one
cp runs/ht=0.2/summary.tsv keep.tsv
sed -i -E "s/^# scene: sha256 = [0-9a-f]{64}/# scene: sha256 = $(printf '%064d' 0)/" runs/ht=0.2/summary.tsv
t_usage $T --resume -o runs/ht=0.2 runs/ht=0.2/scene
t_grep "error: --resume: runs/ht=0.2/summary.tsv is the summary of another scene" "$T_ERR"
head -c 300 keep.tsv >runs/ht=0.2/summary.tsv
t_exit 0 $T --collect runs
t_grep "warning: 1 run missing or unfinished" "$T_ERR"
t_grep "warning:   runs/ht=0.2/summary.tsv: incomplete" "$T_ERR"
t_exit 0 $T --resume -q -o runs/ht=0.2 runs/ht=0.2/scene
t_ok "incomplete: run again" [ "$(rows runs/ht=0.2/summary.tsv)" = "$(rows keep.tsv)" ]

# --collect: one row per run, the swept values, each run's hash
t_exit 0 $T --collect runs/*/summary.tsv
COL=$T_OUT
t_ok "the column line last" [ "$(printf '%s\n' "$COL" | grep '^#' | tail -n 1 | cut -c1-9)" = '# W L tau' ]
t_ok "3 rows" [ "$(printf '%s\n' "$COL" | grep -vc '^#')" -eq 3 ]
t_grep '^# W L tau g .* flags converged cells_ht membrane_Ca$' "$COL"
t_grep '^# run 2: runs/ht=0.3/summary.tsv scene sha256 = [0-9a-f]{64}$' "$COL"
t_grep '^# hct-lbm [0-9.]+( \([0-9a-z-]+\))?: summary of a channel run with cells$' "$COL"
t_grep '^# sweep: -s cells.ht=0.1:0.3:3 -s membrane.Ca=0.9$' "$COL"
t_ok "one header" [ "$(printf '%s\n' "$COL" | grep -c 'lattice units')" -eq 1 ]
t_ok "the swept values" [ "$(printf '%s\n' "$COL" | awk '!/^#/ { printf "%s,", $(NF - 1) }')" = "0.1,0.2,0.3," ]
t_ok "a summary's row kept" [ "$(printf '%s\n' "$COL" | awk '!/^#/ { NF -= 2; print; exit }')" = "$(awk '!/^#/' runs/ht=0.1/summary.tsv)" ]
t_exit 0 $T --collect runs
t_ok "the sweep's directory: the same table" [ "$T_OUT" = "$COL" ]
printf '%s\n' "$COL" >ht.tsv
# read by hct-calibrate
t_exit 0 hct-calibrate -q --fix intrinsic --fix hmax ht.tsv
t_grep '^# estimate: e0/R = ' "$T_OUT"
# a run missing: a warning, the others collected
rm runs/ht=0.3/summary.tsv
t_exit 0 $T --collect runs/*/summary.tsv
t_grep "warning: 1 run missing or unfinished, not in the table:" "$T_ERR"
t_grep "warning:   runs/ht=0.3: not among the runs given" "$T_ERR"
t_ok "2 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#')" -eq 2 ]
# a word as a swept value: its index, and which is which
t_exit 0 $T --sweep "$B" -s lattice.collision=trt,bgk -s run.steps=20 -o coll
printf '%s\n' "$T_OUT" | sh 2>/dev/null >/dev/null
t_exit 0 $T --collect coll
t_grep '^# lattice_collision: the index of the value, 0 = trt, 1 = bgk$' "$T_OUT"
t_ok "the index" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%s,", $(NF - 1) }')" = "0,1," ]
# a directory name the shell must quote: the commands quote it
t_exit 0 $T --sweep "$B" -s run.steps=20 -o "sp ace's"
t_ok "quoted" [ "$T_OUT" = "hct-lbm --resume -o 'sp ace'\\''s/run' 'sp ace'\\''s/run/scene'" ]
printf '%s\n' "$T_OUT" | sh >/dev/null 2>&1
t_ok "the quoted command ran" [ -s "sp ace's/run/summary.tsv" ]
# collect errors: columns that differ (no cells), nothing finished
$T -q "$MODELS/poiseuille.scene" -s run.steps=10 -s output.vtk=0 -o plain >/dev/null
t_usage $T --collect runs/ht=0.1 plain
t_grep "error: plain/summary.tsv: its columns differ from those of runs/ht=0.1/summary.tsv" "$T_ERR"
t_usage $T --collect runs/ht=0.1 coll/collision=trt
t_grep "error: coll/collision=trt/summary.tsv: its swept keys" "$T_ERR"
t_usage $T --collect none/summary.tsv
t_grep "error: no finished run among the 1 given" "$T_ERR"
mkdir two
cat runs/ht=0.1/summary.tsv >two/summary.tsv
awk '!/^#/' runs/ht=0.2/summary.tsv >>two/summary.tsv
t_usage $T --collect two
t_grep "error: two/summary.tsv: 2 rows: a run's summary has one" "$T_ERR"

# The runners are valid shell
t_ok "sweep-parallel.sh: sh -n" sh -n "$MODELS/sweep-parallel.sh"
t_ok "sweep.sbatch: bash -n" bash -n "$MODELS/sweep.sbatch"
if command -v shellcheck >/dev/null 2>&1; then
	t_ok "shellcheck" shellcheck "$MODELS/sweep-parallel.sh" "$MODELS/sweep.sbatch"
fi
# the Slurm array: task I runs line I (+ SWEEP_OFFSET)
t_exit 0 env SLURM_ARRAY_TASK_ID=2 SWEEP_DRY_RUN=1 bash "$MODELS/sweep.sbatch" cmds
t_ok "task 2: line 2" [ "$T_OUT" = "$(sed -n 2p cmds)" ]
t_exit 0 env SLURM_ARRAY_TASK_ID=1 SWEEP_OFFSET=2 SWEEP_DRY_RUN=1 bash "$MODELS/sweep.sbatch" cmds
t_ok "task 1 + 2: line 3" [ "$T_OUT" = "$(sed -n 3p cmds)" ]
t_exit 2 env SLURM_ARRAY_TASK_ID=4 SWEEP_DRY_RUN=1 bash "$MODELS/sweep.sbatch" cmds
t_grep "sweep.sbatch: cmds has no line 4 \(task 4, offset 0\): 3 commands" "$T_ERR"
t_exit 2 env -u SLURM_ARRAY_TASK_ID bash "$MODELS/sweep.sbatch" cmds
t_grep "not an array task" "$T_ERR"
t_exit 2 env SLURM_ARRAY_TASK_ID=0 bash "$MODELS/sweep.sbatch" cmds
t_exit 2 env SLURM_ARRAY_TASK_ID=1 bash "$MODELS/sweep.sbatch" none
t_grep "none: cannot read the commands" "$T_ERR"
# not a dry run: the task runs its line (finished here: skipped)
t_exit 0 env SLURM_ARRAY_TASK_ID=1 bash "$MODELS/sweep.sbatch" cmds
t_grep "runs/ht=0.1: finished \(its summary.tsv\), skipped" "$T_ERR"
# The study (make study): valid shell, its sweeps as planned
t_ok "study.sh: bash -n" bash -n "$MODELS/study.sh"
if command -v shellcheck >/dev/null 2>&1; then
	t_ok "study.sh: shellcheck" shellcheck "$MODELS/study.sh"
fi
BIN=$(dirname "$(command -v hct-lbm)")
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 bash "$MODELS/study.sh" st quick
t_ok "quick: 5 series of 4 runs" [ "$(printf '%s\n' "$T_OUT" | grep -c -- '--resume')" -eq 20 ]
t_grep "^w10_ca0.9	10	0.9	15	269	0.000675	666667	0.1,0.2,0.35,0.45$" "$(cat st/series.tsv)"
t_grep "^w20_ca0.09	20	0.09	30	135	0.00135	666667	0.1,0.2,0.35,0.45$" "$(cat st/series.tsv)"
t_grep "^\[lattice\]" "$(cat st/runs/w40_ca0.9/ht=0.45/scene)"
t_grep "^W = 59$" "$(cat st/runs/w40_ca0.9/ht=0.45/scene)"
# narrow channels are longer than 2 W: 8 cells at the smallest H_t
t_grep "^L = 269$" "$(cat st/runs/w10_ca0.9/ht=0.1/scene)"
t_grep "^L = 118$" "$(cat st/runs/w40_ca0.9/ht=0.1/scene)"
# more strain over the study made: its series extended, the sampling kept
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_STRAIN=200 bash "$MODELS/study.sh" st quick
t_grep "st/runs/w40_ca0.9: extended: 4 of the 4 runs have their new scene" "$T_ERR"
t_grep "^steps = 2222223$" "$(cat st/runs/w40_ca0.9/ht=0.45/scene)"
t_grep "^sample = 333$" "$(cat st/runs/w40_ca0.9/ht=0.45/scene)"
t_grep "^min_strain = 60$" "$(cat st/runs/w40_ca0.9/ht=0.45/scene)"
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_WIDTHS=20 STUDY_CAS="0.9 90" \
	STUDY_HTS=0.3,0.4 STUDY_CA_HTS=0.3,0.4 STUDY_R=6 bash "$MODELS/study.sh" st2
t_ok "full, overridden: 2 series of 2 runs" [ "$(printf '%s\n' "$T_OUT" | grep -c -- '--resume')" -eq 4 ]
t_grep "^w20_ca90	20	90	44	88	0.00198	2777778	0.3,0.4$" "$(cat st2/series.tsv)"
t_grep "^umax = 0.00198$" "$(cat st2/runs/w20_ca90/ht=0.4/scene)"
t_grep "^rel_err = 0.01$" "$(cat st2/runs/w20_ca90/ht=0.4/scene)"
t_grep "^min_strain = 250$" "$(cat st2/runs/w20_ca90/ht=0.4/scene)"
t_grep "rel_err 0.01 from strain 250\)$" "$(head -1 st2/series.tsv)"
# the Ca series of the full plan: 6 H_t around the optimum, 8 cells at 0.2
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_WIDTHS=40 STUDY_CAS=9 bash "$MODELS/study.sh" st4
t_grep "^w20_ca9	20	9	44	103	0.00198	2777778	0.2,0.3,0.35,0.4,0.45,0.5$" "$(cat st4/series.tsv)"
# STUDY_LW: the periodic length in W (wide channels)
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_WIDTHS=80 STUDY_CAS= STUDY_HTS=0.3 STUDY_LW=1 bash "$MODELS/study.sh" st6
t_grep "^w80_ca0.9	80	0.9	178	178	0.00801	2777778	0.3$" "$(cat st6/series.tsv)"
# the full plan: 2 W up to 80 um, W above (160 um: 112 cells at H_t 0.1)
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_CAS= bash "$MODELS/study.sh" st7
t_ok "full widths: 5 series of 8 runs" [ "$(printf '%s\n' "$T_OUT" | grep -c -- '--resume')" -eq 40 ]
t_grep "^w80_ca0.9	80	0.9	178	356	0.00801	2777778	0.1,0.2,0.3,0.35,0.4,0.45,0.5,0.6$" "$(cat st7/series.tsv)"
t_grep "^w160_ca0.9	160	0.9	356	356	0.01602	2777778	0.1,0.2,0.3,0.35,0.4,0.45,0.5,0.6$" "$(cat st7/series.tsv)"
# no width series: Ca 0.9 at 20 um in the Ca series' box; the log names
# the tools' directory beside the scripts' commit
t_exit 0 env HCT_BIN="$BIN" STUDY_DRY_RUN=1 STUDY_WIDTHS=" " STUDY_CAS=0.9 bash "$MODELS/study.sh" st5
t_grep "^w20_ca0.9	20	0.9	44	103	0.00198	2777778	0.2,0.3,0.35,0.4,0.45,0.5$" "$(cat st5/series.tsv)"
t_grep "widths \(none\) um at Ca 0.9, Ca 0.9 at 20 um" "$(cat st5/study.log)"
t_grep "hct-lbm [0-9.]+( \([0-9a-z-]+\))? in $BIN; scripts " "$(cat st5/study.log)"
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" st3 fast
t_grep "mode 'fast' is neither full, quick, fit nor extrapolate" "$T_ERR"
t_exit 2 bash "$MODELS/study.sh"
t_done
