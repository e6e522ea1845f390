# lbm.sh — hct-lbm from the shell: usage, every refused scene (exit 2,
# file:line:key), the guards before and during the run, outputs, the
# absent-stage rule, checkpoint/restart identity, damaged checkpoints
# and SIGTERM during a run.
. "$(dirname "$0")/lib.sh"
T=hct-lbm
S=$T_TMP/s.scene
MODELS=$(cd "$(dirname "$0")/../../models" && pwd)

scene() { # scene W L tau drive-line steps [extra sections...]
	printf '[lattice]\nW = %s\nL = %s\ntau = %s\n[drive]\n%b\n[run]\nsteps = %s\n' \
		"$1" "$2" "$3" "$4" "$5" >"$S"
	shift 5
	for x in "$@"; do printf '%b\n' "$x" >>"$S"; done
}

# --help, --version, usage errors
t_exit 0 $T --help; t_grep '^Usage: hct-lbm SCENE' "$T_OUT"
t_exit 0 $T --version; t_grep '^hct-lbm [0-9]' "$T_OUT"
t_usage $T
t_grep "Try 'hct-lbm --help'" "$T_ERR"
t_usage $T --frobnicate
t_grep "unknown option '--frobnicate'" "$T_ERR"
t_usage $T -o
t_grep "needs a value" "$T_ERR"
t_usage $T a.scene b.scene
t_usage $T --threads x "$MODELS/poiseuille.scene"
t_usage $T --bench 64y32
t_usage $T --bench 64x32 --repeat 0
t_usage $T "$T_TMP/none.scene"
t_grep "none.scene: cannot open" "$T_ERR"

# Refused scenes: each names file, line and key, exits 2, prints nothing
scene 12 10 0.9 'umax = 0.004' 100 '[cell]'
t_usage $T "$S"; t_grep "s.scene:9: \[cell\]: unknown section" "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 100 'sampel = 10'
t_usage $T "$S"; t_grep "s.scene:9: \[run\] sampel: unknown key" "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 100 'steps = 5'
t_usage $T "$S"; t_grep "s.scene:9: \[run\] steps: duplicate key" "$T_ERR"
scene 12 10 0.5 'umax = 0.004' 100
t_usage $T "$S"; t_grep "s.scene:4: \[lattice\] tau: .*0.5 must be > 0.5" "$T_ERR"
scene 12 10.5 0.9 'umax = 0.004' 100
t_usage $T "$S"; t_grep "s.scene:3: \[lattice\] L: " "$T_ERR"
scene 12 10 0.9 'umax = fast' 100
t_usage $T "$S"; t_grep "s.scene:6: \[drive\] umax: 'fast' is not a number" "$T_ERR"
printf '[lattice]\nW = 8\ntau = 1\n[drive]\ng = 1e-6\n[run]\nsteps = 1\n' >"$S"
t_usage $T "$S"; t_grep "s.scene:1: \[lattice\] L: missing required key" "$T_ERR"
printf '[lattice]\nW = 8\nL = 3\ntau = 1\n[drive]\ng = 1e-6\n' >"$S"
t_usage $T "$S"; t_grep "\[run\]: missing required section" "$T_ERR"
scene 12 10 0.9 'umax = 0.004\ng = 1e-6' 100
t_usage $T "$S"; t_grep "s.scene:6: \[drive\] umax: conflicts with \[drive\] g at .*s.scene:7" "$T_ERR"
t_usage $T "$S" -s drive.g=1e-6 -s drive.umax=0.004; t_grep "\-s drive.umax: conflicts with \[drive\] g at -s" "$T_ERR"
# Values in range whose combination is not: file, line and key
scene 12 10 1e308 'umax = 0.004' 100
t_usage $T "$S"; t_grep "s.scene:6: \[drive\] umax: gives a body force .* beyond the range of a double \(with \[lattice\] tau = 1e\+308 at .*s.scene:4, W = 12\)" "$T_ERR"
t_ok "no nan or inf in the message" sh -c "! printf '%s' \"\$1\" | grep -qiE 'nan|inf'" - "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 100 'tol = 1e-6'
t_usage $T "$S"; t_grep "s.scene:9: \[run\] tol: the steady-state test needs \[run\] sample > 0" "$T_ERR"
scene 12 10 0.9 '' 100
t_usage $T "$S"; t_grep "s.scene:5: \[drive\]: one of g, umax, reynolds, shear is required" "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 100 "[checkpoint]\nfile = $(printf '%01100d' 0)"
t_usage $T "$S"; t_grep "s.scene:10: \[checkpoint\] file: name longer than 1023 bytes" "$T_ERR"
# The largest lattice and the largest run
scene 65536 65537 0.9 'umax = 0.004' 1
t_usage $T "$S"; t_grep "s.scene:3: \[lattice\] L: W x L = 65536 x 65537 = 4.295e\+09 nodes: more than the largest lattice, 2\^32" "$T_ERR"
scene 65536 65536 0.9 'umax = 0.004' 2097153
t_usage $T "$S"; t_grep "s.scene:8: \[run\] steps: .* more than the largest run, 2\^53" "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 9223372036854775807
t_usage $T "$S"; t_grep "s.scene:8: \[run\] steps: 9223372036854775807 is outside 0..1125899906842624" "$T_ERR"
printf 'W = 8\n' >"$S"
t_usage $T "$S"; t_grep "s.scene:1: W: key outside any \[section\]" "$T_ERR"
scene 12 10 0.9 'umax = 0.004' 100
t_usage $T "$S" -s lattice.tau=0.3; t_grep "\-s lattice.tau: " "$T_ERR"
t_usage $T "$S" -s nonsense; t_grep "expected section.key=value" "$T_ERR"
t_usage $T "$S" -s run.colour=red; t_grep "\-s run.colour: unknown key" "$T_ERR"

# Guards before the run: Mach and Re, with the numbers; --force runs
scene 8 4 2 'umax = 0.06' 20
t_usage $T "$S"; t_grep "s.scene:6: \[drive\] umax: refused before the run: Mach number U_max/c_s = 0.1039 > 0.1" "$T_ERR"
t_exit 0 $T -q --force "$S"
scene 40 4 0.6 'umax = 0.01' 20
t_usage $T "$S"; t_grep "Reynolds number U_max W/nu = 12 > 1" "$T_ERR"
t_exit 0 $T "$S" -s run.unsafe=yes

# Guards during the run: a forced unstable scene is stopped, naming the step
printf '[lattice]\nW = 30\nL = 8\ntau = 0.5001\ncollision = bgk\n[drive]\ng = 0.01\n[run]\nsteps = 100000\ncheck = 100\nunsafe = yes\numax_stop = 1e6\n' >"$S"
t_exit 1 $T "$S"
t_grep "^hct-lbm: error: step [0-9]+00: mass drift [0-9.e-]+ exceeds mass_tol = 1e-08" "$T_ERR"
t_ok "no table after a failure" [ -z "$T_OUT" ]
printf '[lattice]\nW = 30\nL = 8\ntau = 0.51\n[drive]\ng = 0.002\n[run]\nsteps = 100000\ncheck = 50\nunsafe = yes\n' >"$S"
t_exit 1 $T "$S"
t_grep "^hct-lbm: error: step [0-9]+: runaway velocity max\|u\| = [0-9.]+ > umax_stop = 0.3" "$T_ERR"

# A fluid-only scene: a summary row on stdout, no file anywhere
D=$T_TMP/bare; mkdir "$D"
scene 16 8 0.8 'umax = 0.004' 3000
t_exit 0 $T -o "$D" "$S"
t_grep '^# W L tau collision magic g nu Re Mach steps Q_T Q_0 Q_exact U_max U_max_exact mass_drift MLUPS wall_s converged$' "$T_OUT"
t_ok "one data row" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#')" -eq 1 ]
t_ok "no files without [output]/[checkpoint]" [ -z "$(ls -A "$D")" ]
t_ok "no progress when stderr is not a terminal" [ -z "$T_ERR" ]

# An output directory that cannot be made is a failed run (exit 1)
scene 16 8 0.8 'umax = 0.004' 30 '[output]'
t_exit 1 $T -o "$T_TMP/no/such/dir" "$S"
t_grep "no/such/dir: cannot create the output directory" "$T_ERR"
# Names too long for the output directory or the checkpoint path: bad
# usage (exit 2), not a failed run
long=$(printf '%01030d' 0)
t_usage $T -o "$T_TMP/$long" "$S"; t_grep "output directory name longer than 1023 bytes" "$T_ERR"
scene 16 8 0.8 'umax = 0.004' 30 "[checkpoint]\nfile = $(printf '%01000d' 0)"
t_usage $T -o "$T_TMP/$(printf '%0200d' 0)" "$S"; t_grep "path longer than 1099 bytes" "$T_ERR"

# The example model with outputs: converged TRT Poiseuille
D=$T_TMP/model
t_exit 0 $T -q -o "$D" "$MODELS/poiseuille.scene"
for f in summary.tsv series.tsv profile.tsv field_00000000.vtk poiseuille.ckpt; do
	t_ok "$f written" [ -s "$D/$f" ]
done
t_grep '^# step Q Q_exact mass mass_drift umax$' "$(cat "$D/series.tsv")"
t_grep '^# y u_x u_exact error$' "$(cat "$D/profile.tsv")"
t_ok "profile error below 1e-12 of U_max" awk '!/^#/ && NF { k++; e = $4 < 0 ? -$4 : $4; if (e > 0.004e-12) bad = 1 } END { exit bad || k != 32 }' "$D/profile.tsv"
t_ok "converged flag" awk '!/^#/ && NF { k = 1; if (!($19 == 1)) bad = 1 } END { exit bad || !k }' "$D/summary.tsv"
# the model's header comment quotes the run's own U_max, Mach, Re and tau
# (to its two figures): it had kept those of an earlier drive
t_ok "poiseuille.scene: the comment's U_max, Mach, Re, tau are the run's" awk '
	function near(a, b) { d = a - b; if (d < 0) d = -d; return a != "" && d <= 0.01 * b }
	FNR == NR { t = t " " $0; next }
	!/^#/ { u = t; sub(/.*U_max = /, "", u); sub(/ .*/, "", u)
		m = t; sub(/.*\(Mach /, "", m); sub(/,.*/, "", m)
		r = t; sub(/.*Re = U_max W\/nu = /, "", r); sub(/ .*/, "", r)
		a = t; sub(/.* at tau = /, "", a); sub(/,.*/, "", a)
		ok = near(u, $15) && near(m, $9) && near(r, $8) && a == $3 }
	END { exit !ok }' "$MODELS/poiseuille.scene" "$D/summary.tsv"
t_ok "summary.tsv is the stdout row" [ "$(grep -v '^#' "$D/summary.tsv" | cut -d' ' -f1-16)" = "$(printf '%s\n' "$T_OUT" | grep -v '^#' | cut -d' ' -f1-16)" ]
t_grep 'BINARY' "$(head -c 300 "$D/field_00000000.vtk")"
t_grep 'DIMENSIONS 64 32 1' "$(head -c 300 "$D/field_00000000.vtk")"
# header + 2048 densities + "\nVECTORS velocity double\n" + 2048*3 doubles + "\n"
hdr=$(head -c 300 "$D/field_00000000.vtk" | awk '/LOOKUP_TABLE/ { n += length($0) + 1; exit } { n += length($0) + 1 } END { print n }')
t_ok "VTK size" [ "$(wc -c <"$D/field_00000000.vtk")" -eq $((hdr + 2048 * 8 + 25 + 2048 * 24 + 1)) ]

# Restart identity: 600 steps in one go = 300, then 300 from the checkpoint
C=$T_TMP/ck; mkdir "$C"
scene 14 9 0.77 'umax = 0.005' 600 '[checkpoint]\nfile = c.ckpt'
t_exit 0 $T -q -o "$C" "$S"; cp "$C/c.ckpt" "$C/full.ckpt"
t_exit 0 $T -q -o "$C" "$S" -s run.steps=300
t_exit 0 $T -q -o "$C" "$S" --restart "$C/c.ckpt"
t_ok "restart continues bitwise" cmp -s "$C/c.ckpt" "$C/full.ckpt"
t_usage $T -q -o "$C" "$S" -s run.steps=200 --restart "$C/full.ckpt"
t_grep "beyond the scene's \[run\] steps = 200" "$T_ERR"
t_usage $T -q -o "$C" "$S" -s lattice.tau=0.78 --restart "$C/full.ckpt"
t_grep "another tau" "$T_ERR"
# A truncated and a corrupted checkpoint are refused (exit 2, a message)
head -c 5000 "$C/full.ckpt" >"$C/short.ckpt"
t_usage $T -q -o "$C" "$S" --restart "$C/short.ckpt"
t_grep "short.ckpt: .* truncated or damaged" "$T_ERR"
cp "$C/full.ckpt" "$C/bad.ckpt"
printf '\377' | dd of="$C/bad.ckpt" bs=1 seek=3000 conv=notrunc 2>/dev/null
t_usage $T -q -o "$C" "$S" --restart "$C/bad.ckpt"
t_grep "bad.ckpt: checksum mismatch: the file is corrupted" "$T_ERR"
t_usage $T -q -o "$C" "$S" --restart "$S"
t_grep "bad magic" "$T_ERR"

# SIGTERM during a run: a checkpoint, a message, exit 1; it restarts
G=$T_TMP/sig; mkdir "$G"
scene 64 256 0.8 'umax = 0.001' 100000000 '[checkpoint]\nfile = s.ckpt'
$T -q -o "$G" "$S" >"$G/out" 2>"$G/err" &
pid=$!
sleep 1
kill -TERM $pid
wait $pid
rc=$?
t_ok "SIGTERM exits 1" [ "$rc" -eq 1 ]
err=$(cat "$G/err")
t_grep "^hct-lbm: error: SIGTERM: interrupted at step [0-9]+ of 100000000; checkpoint written to .*s.ckpt" "$err"
t_ok "nothing on stdout" [ ! -s "$G/out" ]
at=$(printf '%s\n' "$err" | sed -E 's/.*at step ([0-9]+) .*/\1/')
t_exit 0 $T -q -o "$G" "$S" -s run.steps=$((at + 10)) --restart "$G/s.ckpt"
t_grep " $((at + 10)) [0-9.e-]+ [0-9.e-]+ " "$T_OUT"
t_ok "no temporary file left" [ -z "$(ls "$G" | grep tmp)" ]

# The benchmark mode prints one row
t_exit 0 $T --bench 64x32 --steps 5 --repeat 1 --threads 1
t_grep '^# nx ny threads steps repeat kernel_MLUPS copy_inplace_MLUPS copy_2array_MLUPS GBps_inplace ratio_inplace ratio_2array kernel_best$' "$T_OUT"
t_grep '^64 32 1 6 1 ' "$T_OUT"
# Its bounds: --steps 1..2^36, and steps x NX x NY x repeat <= 2^36
t_usage $T --bench 64x32 --steps 9223372036854775807
t_grep "\-\-steps '9223372036854775807': expected an integer in 1..68719476736" "$T_ERR"
t_usage $T --bench 64x32 --steps 9223372036854775805
t_usage $T --bench 64x32 --steps 0
# a warm-up as long as the run: a warning (no sample), and -q silences it
t_exit 0 $T "$MODELS/poiseuille.scene" -s run.steps=1000 -s run.warmup=100000 -o "$T_TMP/warm"
t_grep "warning: \[run\] warmup = 100000 is not below steps = 1000: no sample will be taken \(series.tsv stays empty, the steady-state test never runs\)" "$T_ERR"
t_exit 0 $T -q "$MODELS/poiseuille.scene" -s run.steps=1000 -s run.warmup=100000 -o "$T_TMP/warm"
t_ok "-q: no warning" [ -z "$T_ERR" ]
# -o naming a file: bad usage (exit 2), as --sweep -o
: >"$T_TMP/afile"
t_usage $T "$MODELS/poiseuille.scene" -s run.steps=10 -o "$T_TMP/afile"
t_grep "afile: exists and is not a directory" "$T_ERR"
t_usage $T --sweep "$MODELS/healthy.scene" -s cells.ht=0.1,0.2 -o "$T_TMP/afile"
t_grep "\-\-sweep: .*afile: exists and is not a directory" "$T_ERR"
t_usage $T "$MODELS/poiseuille.scene" -s run.steps=
t_grep "error: -s 'run.steps=': no value for run.steps" "$T_ERR"
# the bench's options are the bench's, and the bench takes no run's
t_usage $T "$MODELS/poiseuille.scene" --steps 100
t_grep "error: --steps and --repeat are for --bench \(a run's length is its \[run\] steps: -s run.steps=N\)|--steps and --repeat are for --bench" "$T_ERR"
t_usage $T "$MODELS/poiseuille.scene" --repeat 3
t_usage $T --bench 64x32 -s run.steps=3
t_grep "bench takes no -s" "$T_ERR"
t_usage $T --bench 64x32 -o x
t_grep "bench takes no -o" "$T_ERR"
t_usage $T --collect -j 2 x
t_grep "collect takes no --threads" "$T_ERR"
t_usage $T --collect -f x
t_grep "collect takes no --force" "$T_ERR"
t_usage $T --bench 64x32 --steps 68719476736
t_grep "\-\-bench 64x32: 68719476736 steps x 5 blocks are 7.037e\+14 node updates of each kind, more than the benchmark's bound 2\^36" "$T_ERR"
t_usage $T --bench 64x32 --steps 100000 --repeat 1000
t_usage $T --bench 1048576x1048576
t_ok "nothing on stdout after a refused benchmark" [ -z "$T_OUT" ]
t_usage $T --bench 64x32 --repeat 1001

# The fuzzers' damaged checkpoints (valid checksums, tests/fuzz/crashes):
# refused at the restart, naming the file, never a nan.
FUZZ=$(cd "$(dirname "$0")/../fuzz" && pwd)
for f in "$FUZZ"/crashes/checkpoint/*.ckpt; do
	t_usage $T "$FUZZ/checkpoint.scene" -o "$T_TMP/fz" -q --restart "$f"
	t_grep "--restart: $f: " "$T_ERR"
	msg=$(printf '%s' "$T_ERR" | sed "s|$f||")
	t_ok "no nan in: $msg" sh -c '! printf "%s" "$1" | grep -qi nan' sh "$msg"
done

# the summary and the benchmark row reach stdout whole or not at all: a
# full disk is a failure, exit 1, named
if [ -w /dev/full ]; then
	scene 8 16 0.8 'g = 1e-6' 20
	mkdir -p "$T_TMP/full"
	hct-lbm -q -o "$T_TMP/full" "$S" >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "summary > /dev/full exits 1" [ "$rc" -eq 1 ]
	t_grep '^hct-lbm: error: write error' "$(cat "$T_TMP/err")"
	hct-lbm --bench 64x32 --steps 5 --repeat 1 --threads 1 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "--bench > /dev/full exits 1" [ "$rc" -eq 1 ]
	t_grep '^hct-lbm: error: write error' "$(cat "$T_TMP/err")"
fi

t_done
