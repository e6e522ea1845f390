# 40-network-file.sh — hct-network on real and synthetic networks: the rat
# mesentery solve (median of 11), KLU against GMRES, accuracy against time
# (solver tolerance against the flow error relative to a 1e-12 solve), and
# a scaling table of honeycomb meshes with Pries 2005 phase separation
# (iterations, time, peak memory), and the fixed point with and without
# its local relaxation.  HCT_BENCH_BIG=1 adds three meshes of 1e5
# segments with phase separation and 1e6 without, and one of them on one
# and two threads.
set -e
. "$(dirname "$0")/timing.inc"
N="$HCT_BIN/hct-network"
RAT="$(cd "$(dirname "$0")/../.." && pwd)/data/rat-mesentery-netflow.dat"
NF="--plasma-viscosity 1.0466 --mcv 55 --law vivo1994 --phase-separation pries2005"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
solve_line() { grep '^# solve:' "$1" | sed 's/^# solve: //'; }

echo "== hct-network file: rat mesentery (1130 segments), NetFlowV2's settings"
t=$(median_ms 11 "$N" file "$RAT" $NF)
f=$(median_ms 11 /bin/true)
"$N" file "$RAT" $NF >"$TMP/rat"
echo "whole process, median of 11: $t ms, $(ratio "$t" "$f") x the process start floor (/bin/true: $f ms)"
echo "solver: $(solve_line "$TMP/rat")"
for ls in klu gmres; do
	"$N" file "$RAT" $NF --linear-solver $ls --tol 1e-10 >"$TMP/ls"
	echo "linear solver $ls: $(solve_line "$TMP/ls")"
done

echo "== accuracy against time (rat mesentery): max |Q - Q_ref|/max|Q|, Q_ref at tol 1e-12"
"$N" file "$RAT" $NF --tol 1e-12 | grep -v '^#' >"$TMP/ref"
printf '%8s %12s %12s %s\n' tol flow_err hd_err solve
for tol in 1e-2 1e-3 1e-4 1e-6 1e-8 1e-10 1e-11; do
	"$N" file "$RAT" $NF --tol $tol >"$TMP/o"
	err=$(grep -v '^#' "$TMP/o" | paste - "$TMP/ref" | awk '{
		d = $6 - $18; if (d < 0) d = -d; if (d > e) e = d
		q = $18; if (q < 0) q = -q; if (q > m) m = q
		h = $7 - $19; if (h < 0) h = -h; if (h > eh) eh = h }
		END { printf "%12.3g %12.3g", e / m, eh }')
	printf '%8s %s %s\n' $tol "$err" "$(solve_line "$TMP/o" | sed 's/, [0-9]* residual.*iterations, / /')"
done

echo "== scaling: honeycomb meshes, D DMIN-30 um log-uniform, tol 1e-10 (one run a row: compare rows of one run only)"
printf '%9s %4s %4s %9s %6s %5s %6s %5s %8s %8s %7s  %s\n' segments seed dmin unknowns newton ptc fp \
	relax wall_s solve_s rss_MB method
# segments:seed:dmin:phase-separation; seed 6 at 3000 with D 6-30 is a
# mesh on which only the pseudo-transient continuation converges
sizes="1000:1:10:pries2005 3000:1:10:pries2005 3000:6:6:pries2005 10000:1:10:pries2005
	10000:2:10:pries2005 30000:1:10:pries2005 100000:1:10:none"
[ -n "$HCT_BENCH_BIG" ] && sizes="$sizes 100000:1:10:pries2005 100000:2:10:pries2005
	100000:3:10:pries2005 1000000:1:10:none"
for spec in $sizes; do
	set -- $(echo "$spec" | tr : ' ')
	n=$1 seed=$2 dmin=$3 ps=$4
	/usr/bin/time -f '%e %M' -o "$TMP/time" "$N" generate mesh --segments $n --seed $seed \
		--dmin $dmin --dmax 30 --phase-separation $ps --solve >"$TMP/m" 2>"$TMP/err" ||
		{ echo "$n seed $seed $ps: $(cat "$TMP/err")"; continue; }
	segs=$(sed -n 's/^# \([0-9]*\) nodes, \([0-9]*\) segments.*/\1 \2/p' "$TMP/m")
	set -- $segs
	nodes=$1 nseg=$2
	line=$(solve_line "$TMP/m")
	newton=$(echo "$line" | sed 's/^\([0-9]*\) Newton.*/\1/')
	ptc=$(echo "$line" | sed 's/.*, \([0-9]*\) pseudo-transient.*/\1/')
	fp=$(echo "$line" | sed 's/.*, \([0-9]*\) fixed-point.*/\1/')
	secs=$(echo "$line" | sed 's/.*iterations, \([0-9.e+-]*\) s$/\1/')
	method=$(echo "$line" | sed -n 's/.*(\([^)]*\)).*/\1/p')
	# the fixed point's local relaxations of stalled spots (0 without it)
	relax=$(sed -n 's/^# fixed point: .*; \([0-9]*\) local relaxations.*/\1/p' "$TMP/m")
	set -- $(cat "$TMP/time")
	printf '%9s %4s %4s %9s %6s %5s %6s %5s %8s %8s %7.0f  %s%s\n' $nseg $seed $dmin \
		$((nseg + nodes)) $newton $ptc $fp "${relax:-0}" $1 $secs $(echo "$2 / 1024" | bc -l) \
		$ps "${method:+, $method}"
done

# The fixed point's local relaxation of stalled spots against none
# (--relax-radius 0, the solver without it), on two meshes where the
# fixed point stalls.
echo "== the fixed point with and without its local relaxation (--method fixedpoint)"
printf '%9s %4s %4s %6s %6s %5s %7s %8s\n' segments seed dmin radius fp relax steps solve_s
for spec in 3000:6:6 10000:2:10; do
	set -- $(echo "$spec" | tr : ' ')
	for r in 4 0; do
		"$N" generate mesh --segments $1 --seed $2 --dmin $3 --dmax 30 --method fixedpoint \
			--relax-radius $r --solve >"$TMP/m"
		line=$(solve_line "$TMP/m")
		fp=$(echo "$line" | sed 's/.*, \([0-9]*\) fixed-point.*/\1/')
		secs=$(echo "$line" | sed 's/.*iterations, \([0-9.e+-]*\) s$/\1/')
		set -- $1 $2 $3 $(sed -n 's/^# fixed point: .*; \([0-9]*\) local relaxations.*, \([0-9]*\) pseudo-transient steps in them;.*/\1 \2/p' "$TMP/m")
		printf '%9s %4s %4s %6s %6s %5s %7s %8s\n' $1 $2 $3 $r $fp $4 $5 $secs
	done
done

# The fixed point on one and two threads (--threads): solve times,
# alternating, and the tables compared.
if [ -n "$HCT_BENCH_BIG" ]; then
	echo "== threads: 1e5 segments, seed 3, pries2005, solve time on 1 and 2 threads (3 runs each, alternating)"
	for rep in 1 2 3; do
		for j in 1 2; do
			"$N" generate mesh --segments 100000 --seed 3 --dmin 10 --dmax 30 \
				--phase-separation pries2005 --solve --threads $j >"$TMP/t$j"
			echo "$j $(solve_line "$TMP/t$j" | sed 's/.*iterations, \([0-9.e+-]*\) s$/\1/')"
		done
	done | awk '{ t[$1] = t[$1] " " $2 } END { for (j = 1; j <= 2; j++) print j " thread(s):" t[j] }'
	for j in 1 2; do
		grep -v '^# solve:' "$TMP/t$j" | sed 's/; [0-9]* of [0-9]* sweeps .*//' >"$TMP/c$j"
	done
	cmp -s "$TMP/c1" "$TMP/c2" && echo "the tables are the same" || echo "THE TABLES DIFFER"
fi

echo "== the pressure Laplacian (CHOLMOD, simplicial, nested dissection), medians of 7"
"$HCT_BENCH/bench_laplace" 1000 10000 100000
