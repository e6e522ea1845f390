# 40-network-file.sh — a real network: the rat mesentery of Pries et al.
# (1990) with NetFlowV2's settings, compared with the solution NetFlowV2
# stored in the file; what phase separation does to its hematocrits; and
# the tree question asked of a real network: the red-cell delivery against
# a common inflow hematocrit at the file's boundary conditions (35 of its
# 36 boundaries impose the flow, so delivery grows with H_r: the optimum
# is on the upper bound), and the same for a tree with pressure
# boundaries, whose optimum is interior.
set -e
PATH=$HCT_BIN:$PATH
RAT="$(cd "$(dirname "$0")/../.." && pwd)/data/rat-mesentery-netflow.dat"
NF="--plasma-viscosity 1.0466 --mcv 55 --law vivo1994"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "== hct-network file rat-mesentery-netflow.dat $NF --phase-separation pries2005"
hct-network file "$RAT" $NF --phase-separation pries2005 >"$TMP/ps"
grep '^#' "$TMP/ps"
echo "first segments:"
grep -v '^#' "$TMP/ps" | head -n 5
echo
echo "== against NetFlowV2's stored solution (flows within 1%, hematocrits within 0.01)"
for ps in pries2005 none; do
	hct-network file "$RAT" $NF --phase-separation $ps | grep -v '^#' >"$TMP/o"
	awk -v f="$RAT" -v ps=$ps '
		BEGIN { while ((getline l < f) > 0) { n++; if (n >= 9 && n <= 1138) { split(l, a); q[a[1]] = a[6]; h[a[1]] = a[7] } } }
		{ e = ($6 - q[$1]) / q[$1]; if (e < 0) e = -e; if (e > eq) eq = e
		  d = $7 - h[$1]; if (d < 0) d = -d; if (d > eh) eh = d
		  if ($7 < 0.1) low++ }
		END { printf "%-9s max |dQ|/Q = %.3g, max |dHd| = %.3g, %d segments with Hd < 0.1\n", ps, eq, eh, low }' "$TMP/o"
done
echo
echo "== delivery against a common inflow hematocrit (rat mesentery)"
hct-network file "$RAT" $NF --hr 0.1:0.7:7 | grep -v '^# \(law\|solver\|units\|972\)'
hct-network file "$RAT" $NF --optimum | tail -n 3
echo
echo "== the same question for a 10-level tree with pressure boundaries"
hct-network generate tree --levels 10 --d1 200 --solve --optimum --law vivo1994 | tail -n 3
