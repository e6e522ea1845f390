# 30-network.sh — accuracy against time for the optimal hematocrit of the
# symmetric tree (hct-network), per law, and the whole-process time of the
# seed study's sweep.
set -e
echo "== hct-network (tree): optimum accuracy against cost"
for law in vitro vivo1994 vivo2005 twofluid; do
	"$HCT_BENCH/bench_tree" $law 12 5
done

# Whole process, median of 11 runs, beside /bin/true as the floor of
# starting any process here.
. "$(dirname "$0")/timing.inc"
cmd="hct-network --optimum -a 0.3333333333333333,0.5 -b 0.17:1.4:50 --law vitro,vivo1994,vivo2005"
t=$(median_ms 11 "$HCT_BIN"/hct-network --optimum -a 0.3333333333333333,0.5 -b 0.17:1.4:50 \
	--law vitro,vivo1994,vivo2005)
f=$(median_ms 11 /bin/true)
echo "== whole process: $cmd (300 optima)"
echo "median of 11 runs: $t ms, $(ratio "$t" "$f") x the process start floor (/bin/true: $f ms)"
