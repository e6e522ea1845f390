# 20-pries.sh — accuracy against time for the optimum of the three Pries
# laws (the bench_optimum table: --tol from 1e-3 to 1e-13 against
# evaluations, time per optimum and the achieved error against a solve at
# 1e-15), and the whole-process time of hct-pries' 1000-diameter tables.
set -e
for law in vitro vivo1994 vivo2005; do
	echo "== hct-pries --law $law: optimum accuracy against cost"
	"$HCT_BENCH/bench_optimum" $law 200 7
done

# Whole process, median of 21 runs, beside /bin/true as the floor of
# starting any process here.
. "$(dirname "$0")/timing.inc"
f=$(median_ms 21 /bin/true)
for args in "--optimum --reservoir 0.45 --diameter 5:2000:1000:log" \
	    "--law vivo2005 --optimum --reservoir 0.45 --diameter 5:2000:1000:log" \
	    "--crossing 0.45 --diameter 4:1000:200:log"; do
	# shellcheck disable=SC2086
	t=$(median_ms 21 "$HCT_BIN"/hct-pries $args)
	echo "== whole process: hct-pries $args"
	echo "median of 21 runs: $t ms, $(ratio "$t" "$f") x the process start floor (/bin/true: $f ms)"
done

# One law evaluation at 1e5 vessels: eval(D, H_d) against eval_aux after
# prepare() once per vessel (the network solver's way), medians of 7.
echo "== one evaluation of each Pries law, ns (bench_law)"
"$HCT_BENCH/bench_law"
