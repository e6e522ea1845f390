# 10-twofluid.sh — accuracy against time for the two-fluid optimum, and
# the whole-process time of the 1000-diameter optimum table.
set -e
echo "== hct-twofluid: optimum accuracy against cost"
"$HCT_BENCH/bench_optimum" twofluid-tube 200 7
"$HCT_BENCH/bench_optimum" twofluid-slit 200 7

# Whole process, median of 21 runs, beside /bin/true as the floor of
# starting any process here.
. "$(dirname "$0")/timing.inc"
cmd="hct-twofluid --optimum --reservoir 0.45 --diameter 5:2000:1000:log"
t=$(median_ms 21 "$HCT_BIN"/hct-twofluid --optimum --reservoir 0.45 --diameter 5:2000:1000:log)
f=$(median_ms 21 /bin/true)
echo "== whole process: $cmd"
echo "median of 21 runs: $t ms, $(ratio "$t" "$f") x the process start floor (/bin/true: $f ms); target < 50 ms"
