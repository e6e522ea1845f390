# 50-lbm.sh — hct-lbm benchmarks: the production kernel against the memory
# bandwidth measured in the same run, and what accuracy costs in time.
# Run by `make bench` with HCT_BIN set; a few minutes on two cores.
# Timings on a shared machine are noisy: every speed is a median over
# alternating kernel/copy blocks, and the ratios are those of blocks
# measured back to back.  The run fails only if the tool fails.
set -u
T=${HCT_BIN:+$HCT_BIN/}hct-lbm
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
REPEAT=${HCT_BENCH_REPEAT:-7}

scene() { # W L tau collision umax steps extra...
	printf '[lattice]\nW = %s\nL = %s\ntau = %s\ncollision = %s\n[drive]\numax = %s\n[run]\nsteps = %s\n' \
		"$1" "$2" "$3" "$4" "$5" "$6" >"$TMP/s.scene"
	shift 6
	for x in "$@"; do printf '%b\n' "$x" >>"$TMP/s.scene"; done
}

echo "# hct-lbm bench 1: kernel MLUPS beside copies with the same 9 read + 9 write streams"
echo "# (144 B per update): in place (the kernel's AA pattern) and between two arrays"
echo "# command: hct-lbm --bench NXxNY --threads N --repeat $REPEAT"
echo "# nx ny threads steps repeat kernel_MLUPS copy_inplace_MLUPS copy_2array_MLUPS GBps_inplace ratio_inplace ratio_2array kernel_best speedup_2v1"
for size in 256x128 2048x1024; do
	one=
	for th in 1 2; do
		row=$($T --bench $size --threads $th --repeat "$REPEAT" | grep -v '^#') || exit 1
		[ -n "$row" ] || exit 1
		k=$(echo "$row" | awk '{ print $6 }')
		if [ "$th" = 1 ]; then one=$k; sp=1; else sp=$(awk -v a="$k" -v b="$one" 'BEGIN { printf "%.3g", a / b }'); fi
		echo "$row $sp"
	done
done

echo
echo "# hct-lbm bench 1b: a fluid-only scene (no [output], no [checkpoint]) at 2048x1024,"
echo "# 200 steps: the MLUPS of the whole run (summary row) beside the bare kernel's"
echo "# command: hct-lbm S --threads N (S: W = 1024, L = 2048, tau = 0.8, umax = 5e-5, steps = 200)"
echo "# threads run_MLUPS kernel_MLUPS ratio"
for th in 1 2; do
	scene 1024 2048 0.8 trt 0.00005 200
	r=$($T -q --threads $th "$TMP/s.scene" | grep -v '^#' | awk '{ print $17 }') || exit 1
	[ -n "$r" ] || exit 1
	k=$($T --bench 2048x1024 --threads $th --repeat 3 | grep -v '^#' | awk '{ print $6 }') || exit 1
	echo "$th $r $k $(awk -v a="$r" -v b="$k" 'BEGIN { printf "%.3g", a / b }')"
done

# max |u - u_exact| / U_max from profile.tsv
maxerr() { awk -v U="$1" '!/^#/ { e = $4 < 0 ? -$4 : $4; if (e > m) m = e } END { printf "%.4g", m / U }' "$TMP/o/profile.tsv"; }
col() { grep -v '^#' "$TMP/o/summary.tsv" | awk -v c="$1" '{ print $c }'; }

echo
echo "# hct-lbm bench 2: steady Poiseuille, BGK tau = 0.8, umax = 5e-4, L = 8,"
echo "# run to the steady state (sample 100, tol 1e-11): error and cost against W"
echo "# command: hct-lbm S -o DIR  (S: [lattice] W L tau collision=bgk, [run] sample=100 tol=1e-11, [output])"
echo "# W steps wall_s MLUPS err_max order   (one run a row; order - for the first W)"
prev=
for W in 8 16 32 64 128; do
	scene "$W" 8 0.8 bgk 0.0005 5000000 'sample = 100\ntol = 1e-11\n[output]\nseries = no'
	$T -q -o "$TMP/o" "$TMP/s.scene" >/dev/null || exit 1
	e=$(maxerr 0.0005)
	o=$(awk -v a="$prev" -v b="$e" 'BEGIN { if (a == "") print "-"; else printf "%.4g", log(a / b) / log(2) }')
	echo "$W $(col 10) $(col 18) $(col 17) $e $o"
	prev=$e
done

echo
echo "# hct-lbm bench 3: impulsively started channel, TRT tau = 0.8, umax = 5e-4, L = 8:"
echo "# error against the Fourier series at diffusive times T = nu t / W^2, against W"
echo "# command: hct-lbm S -o DIR -s run.steps=T*W^2/nu"
echo "# W T steps wall_s err_max order   (one run a row; order - for the first W)"
for T_ in 0.02 0.08 0.3; do
	prev=
	for W in 16 32 64 128; do
		n=$(awk -v T="$T_" -v W="$W" 'BEGIN { printf "%d", T * W * W / 0.1 + 0.5 }')
		scene "$W" 8 0.8 trt 0.0005 "$n" '[output]\nseries = no'
		$T -q -o "$TMP/o" "$TMP/s.scene" >/dev/null || exit 1
		e=$(maxerr 0.0005)
		o=$(awk -v a="$prev" -v b="$e" 'BEGIN { if (a == "") print "-"; else printf "%.4g", log(a / b) / log(2) }')
		echo "$W $T_ $n $(col 18) $e $o"
		prev=$e
	done
done
