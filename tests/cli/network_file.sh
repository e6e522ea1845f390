# network_file.sh — hct-network's general networks from the shell: the rat
# mesentery against the flows stored in the file, a generated network
# written, read back and solved, the tables' columns and totals, and the
# bad-input discipline: every bad file or option exits 2 with a message
# naming the file and line (or the option), and prints nothing on stdout.
. "$(dirname "$0")/lib.sh"
T=hct-network
DATA=$(cd "$(dirname "$0")/../.." && pwd)/data/rat-mesentery-netflow.dat
NF="--plasma-viscosity 1.0466 --mcv 55 --law vivo1994 --phase-separation pries2005"
rows() { printf '%s\n' "$1" | grep -vc '^#'; }

t_exit 0 $T file "$DATA" $NF
t_grep '^# seg from to D L Q Hd Ht eta_app dP v tau_w$' "$T_OUT"
t_grep '^# file = .*format = netflow' "$T_OUT"
t_grep '^# units: D, L um; Q nl/min; p, dP mmHg' "$T_OUT"
t_ok "1130 rows" [ "$(rows "$T_OUT")" -eq 1130 ]
# the flows and hematocrits NetFlowV2 stored: within 1% and 0.01
printf '%s\n' "$T_OUT" >"$T_TMP/rat.out"
t_ok "rat: flows within 1%, Hd within 0.01 of NetFlowV2" awk -v f="$DATA" '
	BEGIN { while ((getline l < f) > 0) { n++; if (n >= 9 && n <= 1138) { split(l, a); q[a[1]] = a[6]; h[a[1]] = a[7] } } }
	!/^#/ { e = ($6 - q[$1]) / q[$1]; if (e < 0) e = -e; if (e > 0.01) exit 1
		d = $7 - h[$1]; if (d < 0) d = -d; if (d > 0.01) exit 1; k++ }
	END { exit k != 1130 }' "$T_TMP/rat.out"
# Q = dP/R with the printed eta_app: dP = 128 mu eta L Q / (pi D^4)
t_ok "dP = 128 mu eta L Q/(pi D^4)" awk '!/^#/ {
	q = $6 * 1e-12 / 60; r = 128 * 1.0466e-3 * $9 * $5 * 1e-6 / (3.14159265358979 * ($4 * 1e-6)^4)
	dp = q * r / 133.322387415; e = dp - $10; if (e < 0) e = -e; if (e > 1e-8 * ($10 < 0 ? -$10 : $10) + 1e-14) exit 1 }' "$T_TMP/rat.out"
t_exit 0 $T file "$DATA" $NF --nodes
t_grep '^# node p$' "$T_OUT"
t_grep '^825 13.8$' "$T_OUT"

# generate, write, read back: the same table as solving directly
t_exit 0 $T generate mesh --segments 500 --seed 4 --phase-separation none --solve
direct=$(printf '%s\n' "$T_OUT" | grep -v '^#')
t_exit 0 $T generate mesh --segments 500 --seed 4
printf '%s\n' "$T_OUT" >"$T_TMP/m.net"
t_grep '^hct-network 1$' "$T_OUT"
t_exit 0 $T file "$T_TMP/m.net" --phase-separation none
printf '%s\n' "$direct" >"$T_TMP/direct"
printf '%s\n' "$T_OUT" | grep -v '^#' >"$T_TMP/back"
# the same solution to rounding (node numbering differs: KLU pivots differ)
t_ok "generated network read back gives the same solution" awk '
	NR == FNR { for (i = 1; i <= NF; i++) a[FNR, i] = $i; n = FNR; next }
	{ for (i = 1; i <= NF; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d
		m = a[FNR, i]; if (m < 0) m = -m; if (d > 1e-9 * m + 1e-12) exit 1 } k++ }
	END { exit k != n || n < 500 }' "$T_TMP/direct" "$T_TMP/back"
# the symmetric tree: H_d conserved at every level, optimum interior
t_exit 0 $T generate tree --levels 5 --solve --hr 0.2,0.45
t_grep '^# Hr Q_rbc Q_in Q_rbc_rel$' "$T_OUT"
t_ok "2 rows" [ "$(rows "$T_OUT")" -eq 2 ]
t_exit 0 $T generate tree --levels 5 --solve --optimum
t_grep '^# Ho Q_rbc Q_in Q_rbc_rel$' "$T_OUT"
t_grep '^# optimum over .*interior' "$T_OUT"

# the optimum does not depend on the size of the flows: a tree fed 60
# nl/min and one fed at the flow bound, 6e10 nl/min (the optimiser sees
# the delivery in units of its value at the start)
$T generate tree --levels 3 | sed 's/^pressure 0 60 /flow 0 60 /' >"$T_TMP/q60.net"
sed 's/^flow 0 60 /flow 0 6e10 /' "$T_TMP/q60.net" >"$T_TMP/qbig.net"
t_exit 0 $T file "$T_TMP/q60.net" --optimum
H60=$(printf '%s\n' "$T_OUT" | awk '!/^#/ && NF { print $1 }')
t_exit 0 $T file "$T_TMP/qbig.net" --optimum
t_ok "6e10 nl/min: the same H_o" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ && NF { print $1 }')" = "$H60" ]
t_grep '^6e\+10' "$(printf '%s\n' "$T_OUT" | awk '!/^#/ && NF { print $3 }')"

# the top of the optimum's range unsolvable: a tube (its optimum near 0.33)
# beside a bifurcation whose flows the boundaries fix, where the phase
# separation sends the narrow daughter H_d >= 1 from H_r ~ 0.87 on.  The
# range is shrunk to the largest solvable H_r, said on stderr and in a
# comment, and the optimum is the one on a range the solve covers; the
# bifurcation alone, whose delivery rises up to the failure: exit 1
printf 'hct-network 1\nseg 1 1 2 10 500\nseg 2 3 4 5.5 100\nseg 3 4 5 5.5 100\nseg 4 4 6 30 100\npressure 1 60 0.45\npressure 2 20 0.45\nflow 3 1 0.45\nflow 5 -0.55\npressure 6 20 0.45\n' >"$T_TMP/sep.net"
t_exit 1 $T file "$T_TMP/sep.net" --hr 0.95
t_grep 'segment 3: the solution has discharge hematocrit 1\.0[0-9]*, outside \[0, 1\)' "$T_ERR"
t_exit 0 $T file "$T_TMP/sep.net" --optimum --hr-max 0.8
H08=$(printf '%s\n' "$T_OUT" | tail -n 1)
t_exit 0 $T file "$T_TMP/sep.net" --optimum
t_grep '^hct-network: warning: the network solve fails at H_r = 0\.8[0-9]* \(segment 3: the solution has discharge hematocrit 1\.0[0-9]*, .*\): the optimum was sought on \[0\.01, 0\.8[0-9]*\], up to the largest H_r solved within 0\.01 below it$' "$T_ERR"
t_grep '^# warning: the network solve fails at H_r = 0\.8' "$T_OUT"
t_grep '^# optimum over \[0\.01, 0\.8[0-9]*\]: interior, ' "$T_OUT"
t_ok "unsolvable top: the optimum of a range the solve covers" [ "$(printf '%s\n' "$T_OUT" | tail -n 1)" = "$H08" ]
t_layout 1 "$T_OUT"
t_exit 0 $T file "$T_TMP/sep.net" --optimum --quiet
t_ok "--quiet: no warning, the comment stays" [ -z "$T_ERR" ]
t_grep '^# warning: the network solve fails at H_r = 0\.8' "$T_OUT"
grep -v '^seg 1 \|^pressure [12] ' "$T_TMP/sep.net" >"$T_TMP/sep1.net"
t_exit 1 $T file "$T_TMP/sep1.net" --optimum
t_ok "optimum beyond the solvable range: nothing on stdout" [ -z "$T_OUT" ]
t_grep '^hct-network: error: network optimum: the red-cell delivery still rises at H_r = 0\.8[0-9]*, the largest inflow hematocrit in \[0\.01, 0\.95\] the network solve reaches \(it fails at H_r = 0\.8[0-9]*: segment 3: .*\): the optimum lies where the solve fails$' "$T_ERR"

# a symmetric bridge carries no flow: solved, with a warning naming it
printf 'hct-network 1\nseg 1 1 2 10 100\nseg 2 1 3 10 100\nseg 3 2 4 10 100\nseg 4 3 4 10 100\nseg 5 2 3 8 50\npressure 1 20 0.4\npressure 4 10 0.4\n' >"$T_TMP/zero.net"
t_exit 0 $T file "$T_TMP/zero.net"
t_grep 'warning: 1 segments carry no flow \(segment 5 first\)' "$T_ERR"
t_grep '^# 0 segments with reversed flow \(to -> from\), 1 with zero flow$' "$T_OUT"
t_exit 0 $T file "$T_TMP/zero.net" --quiet
t_ok "--quiet: no warning" [ -z "$T_ERR" ]
# no pressure difference at all: zero flow is exact (the rat mesentery with
# every boundary at 30 mmHg did not converge), with the same warning; no
# delivery to tabulate or optimise (exit 2: the input's doing)
awk 'NR >= 2115 { $2 = 0; $3 = 30 } { print }' "$DATA" >"$T_TMP/still.dat"
t_exit 0 $T file "$T_TMP/still.dat" --nodes
t_grep 'warning: 1130 segments carry no flow \(segment 1 first\)' "$T_ERR"
t_grep '^# final scaled residual = 0;' "$T_OUT"
t_grep '^# blood in = 0, out = 0; red cells in = 0, out = 0 \(nl/min\)$' "$T_OUT"
t_ok "every Q 0, every p 30" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ && NF == 12 { if (\$6 != 0) exit 1; n++ } !/^#/ && NF == 2 { if (\$2 != 30) exit 1; m++ } END { exit n != 1130 || m != 972 }'" _ "$T_OUT"
printf 'hct-network 1\nseg 1 1 2 10 100\nseg 2 2 3 10 100\nseg 3 2 4 10 100\npressure 1 30 0.4\npressure 3 30 0.4\nflow 4 0 0.4\n' >"$T_TMP/still.net"
t_exit 0 $T file "$T_TMP/still.net"
t_grep 'warning: 3 segments carry no flow' "$T_ERR"
for f in still.net still.dat; do
	t_usage $T file "$T_TMP/$f" --hr 0.45
	t_grep "$f: no flow: every pressure boundary is at 30 mmHg and no flow boundary carries any, so no red cells are delivered and there is no delivery to tabulate" "$T_ERR"
	t_usage $T file "$T_TMP/$f" --optimum
	t_grep "$f: no flow: .* no delivery to optimise" "$T_ERR"
done

# bad files: exit 2, file:line in the message, nothing on stdout
bad() {  # bad NAME CONTENT PATTERN
	printf '%b' "$2" >"$T_TMP/$1"
	t_usage $T file "$T_TMP/$1"
	t_grep "$3" "$T_ERR"
}
bad b1.net 'hct-network 1\nseg 1 1 2 10 x\n' "b1.net:2: length: 'x' is not a number"
bad b2.net 'hct-network 1\nseg 1 1 2 10 5\nvalve 2\n' "b2.net:3: unknown keyword 'valve'"
bad b3.net 'hct-network 1\nseg 1 1 2 10 5\nflow 1 2 0.4\nflow 2 -2\n' 'no pressure boundary'
bad b4.net 'hct-network 1\nseg 1 1 2 10 5\nseg 2 2 3 10 5\npressure 1 20 0.4\npressure 2 10 0.4\n' 'b4.net:3: node 3 is a dead end .*segment 2'
bad b5.net 'hct-network 1\nseg 1 1 2 10 5\nseg 2 3 4 10 5\npressure 1 20 0.4\npressure 2 10 0.4\nflow 3 1 0.4\nflow 4 -1\n' 'b5.net:3: 2 nodes are not connected to any pressure boundary, node 3 among them'
bad b6.net 'hct-network 1\nseg 1 1 2 10 5\npressure 1 20 1.2\npressure 2 10\n' 'b6.net:3: node 1: inflow hematocrit 1.2'
# the checks after the whole file is read name the line too: a boundary
# without the inflow hematocrit it needs (unless --hr gives one), a node
# whose coordinates no segment uses
bad b6p.net 'hct-network 1\nseg 1 1 2 10 5\n\npressure 1 40\npressure 2 10 0.4\n' '^hct-network: error: [^ ]*/b6p\.net:4: node 1: a pressure boundary needs an inflow hematocrit$'
bad b6q.net 'hct-network 1\nseg 1 1 2 10 5\nseg 2 2 3 10 5\npressure 1 40 0.45\npressure 3 10 0.45\nflow 2 5\n' '^hct-network: error: [^ ]*/b6q\.net:6: node 2: a flow boundary with inflow needs an inflow hematocrit$'
t_exit 0 $T file "$T_TMP/b6p.net" --hr 0.45
bad b6n.net 'hct-network 1\nseg 1 1 2 10 5\nnode 9 0 0 0\npressure 1 20 0.4\npressure 2 10 0.4\n' 'b6n\.net:3: node 9 belongs to no segment'
bad b6m.net 'hct-network 1\nseg 1 1 2 10 5\nnode 9 0 0 0\npressure 1 20 0.4\npressure 9 10 0.4\npressure 2 10 0.4\n' 'b6m\.net:5: node 9 belongs to no segment'
bad b7.net 'hct-network 1\nseg 1 1 2 10 5\nseg 1 2 3 10 5\npressure 1 20 0.4\npressure 3 10 0.4\n' 'b7.net:3: segment 1 is defined twice \(first on line 2\)'
bad b8.net 'just a title\n' 'cannot tell the format'
bad b9.net 'hct-network 1\nseg 1 1 2 1.5 5\npressure 1 20 0.4\npressure 2 10 0.4\n' 'b9.net:2: segment 1: diameter 1.5 um is below the 1.928 um the pries2005 phase-separation law needs'
# a diameter the viscosity law does not admit: the same answer (exit 2, the line)
printf 'hct-network 1\nseg 1 1 2 1.5 5\npressure 1 20 0.4\npressure 2 10 0.4\n' >"$T_TMP/b10.net"
t_usage $T file "$T_TMP/b10.net" --law twofluid --phase-separation none
t_grep 'b10.net:2: segment 1: diameter 1.5 um \(1.5 um in the law\) is not admissible: ' "$T_ERR"
# values outside the bounds of hct-network(5): refused with file and line
bad v1.net 'hct-network 1\nseg 1 1 2 1.5e14 5\n' 'v1.net:2: segment 1: diameter 1.5e\+14 um is outside \[0.1, 100000\] um'
bad v2.net 'hct-network 1\nseg 1 1 2 10 0.0001\n' 'v2.net:2: segment 1: length 0.0001 um is outside \[0.001, 1e\+07\] um'
bad v3.net 'hct-network 1\nnode 1 0 9e18 0\n' 'v3.net:2: node 1: coordinate y = 9e\+18 um is beyond \+-1e\+06 um'
bad v4.net 'hct-network 1\nnode 1 0 0 0\nnode 2 0 0 0.0001\nseg 1 1 2 10 -\n' 'v4.net:4: segment 1: length 0.0001 um is outside .* \(from the coordinates of nodes 1 and 2\)'
bad v5.net 'hct-network 1\nseg 1 1 2 10 5\npressure 1 1e308 0.4\n' 'v5.net:3: node 1: pressure 1e\+308 mmHg is beyond \+-75006.2 mmHg \(1e\+07 Pa\)'
bad v6.net 'hct-network 1\nunits Pa nl/min\nseg 1 1 2 10 5\nseg 2 2 3 10 5\nflow 2 1e308 0.4\n' 'v6.net:5: node 2: flow 1e\+308 nl/min is beyond \+-6e\+10 nl/min \(0.001 m\^3/s\)'
bad v7.net 'hct-network 1\nunits Pa nl/min\nseg 1 1 2 10 5\npressure 1 2e7\n' 'v7.net:4: node 1: pressure 2e\+07 Pa is beyond \+-1e\+07 Pa'
sed '12s/ 5 / 5x /' "$DATA" >"$T_TMP/n1.dat"
t_usage $T file "$T_TMP/n1.dat"
t_grep 'n1.dat:12: segment type' "$T_ERR"
# a count more than the lines that follow it: refused before anything is
# allocated for it (2^61 + 1 segments wrapped the allocation's size)
head -n 100 "$DATA" >"$T_TMP/n2.dat"
t_usage $T file "$T_TMP/n2.dat"
t_grep 'n2.dat:7: 1130 segments, but the file has only 92 lines after line 8' "$T_ERR"
sed '7s/^1130/2305843009213693953/' "$DATA" >"$T_TMP/n3.dat"
t_usage $T file "$T_TMP/n3.dat"
t_grep 'n3.dat:7: 2305843009213693953 segments, but the file has only 2142 lines after line 8' "$T_ERR"
for n in 2305843009213693951 9223372036854775807 1011; do
	sed "1139s/^972/$n/" "$DATA" >"$T_TMP/n4.dat"
	t_usage $T file "$T_TMP/n4.dat"
	t_grep "n4.dat:1139: $n nodes, but the file has only 1010 lines after line 1140" "$T_ERR"
done
sed '2113s/^36/37/' "$DATA" >"$T_TMP/n5.dat"
t_usage $T file "$T_TMP/n5.dat"
t_grep 'n5.dat:2113: 37 boundary nodes, but the file has only 36 lines after line 2114' "$T_ERR"
sed '2113s/^36/1152921504606846977/' "$DATA" >"$T_TMP/n5.dat"
t_usage $T file "$T_TMP/n5.dat"
t_grep 'n5.dat:2113: 1152921504606846977 boundary nodes, but' "$T_ERR"
# NetFlowV2: a segment name twice, values outside the bounds, with the line
sed '10s/^2 5 /1 5 /' "$DATA" >"$T_TMP/n6.dat"
t_usage $T file "$T_TMP/n6.dat"
t_grep 'n6.dat:10: segment 1 is defined twice \(first on line 9\)' "$T_ERR"
sed '9s/27\.650000/1.5e14/' "$DATA" >"$T_TMP/n7.dat"
t_usage $T file "$T_TMP/n7.dat" --optimum --linear-solver gmres
t_grep 'n7.dat:9: segment 1: diameter 1.5e\+14 um is outside \[0.1, 100000\] um' "$T_ERR"
awk 'NR == 1141 { $2 = "9e18" } { print }' "$DATA" >"$T_TMP/n8.dat"
t_usage $T file "$T_TMP/n8.dat" --nodes --linear-solver gmres
t_grep 'n8.dat:1141: node 1: coordinate x = 9e\+18 um is beyond \+-1e\+06 um' "$T_ERR"
awk 'NR == 2115 { $3 = "1e308" } { print }' "$DATA" >"$T_TMP/n9.dat"
t_usage $T file "$T_TMP/n9.dat" --optimum
t_grep 'n9.dat:2115: node 801: flow 1e\+308 nl/min is beyond \+-6e\+10 nl/min' "$T_ERR"
awk 'NR == 2139 { $2 = 0; $3 = "-1e300" } { print }' "$DATA" >"$T_TMP/n9.dat"
t_usage $T file "$T_TMP/n9.dat"
t_grep 'n9.dat:2139: node 827: pressure -1e\+300 mmHg is beyond' "$T_ERR"
t_usage $T file "$T_TMP/nonexistent.net"
t_grep 'nonexistent.net: No such file' "$T_ERR"

# bad options: exit 2, the option named, nothing on stdout
t_usage $T file "$DATA" --phase-separation pries
t_grep "phase-separation: unknown law 'pries'" "$T_ERR"
t_usage $T file "$DATA" --format xml
t_grep "format: unknown format 'xml'" "$T_ERR"
t_usage $T file "$DATA" --mcv -3
t_grep 'mcv' "$T_ERR"
t_usage $T file "$DATA" --plasma-viscosity 0
t_grep 'plasma-viscosity' "$T_ERR"
t_usage $T file "$DATA" --tol 1
t_grep 'tol' "$T_ERR"
t_usage $T file "$DATA" --law water
t_grep 'water' "$T_ERR"
t_usage $T file "$DATA" --hr 0.3,1.2
t_grep 'hr' "$T_ERR"
t_usage $T file "$DATA" --optimum --hr 0.3
t_usage $T file "$DATA" --generate tree
t_usage $T file "$DATA" --levels 4
t_usage $T generate star
t_grep "generate: unknown kind 'star'" "$T_ERR"
t_usage $T generate mesh --segments 5
t_grep 'segments' "$T_ERR"
# the generators' geometry and pressures within the bounds of hct-network(5)
t_usage $T generate tree --d1 2e5
t_grep "d1" "$T_ERR"
t_usage $T generate mesh --length 1e-4
t_grep "length" "$T_ERR"
t_usage $T generate mesh --dmax 1e308
t_usage $T generate tree --p-in 1e6
t_grep "p-in" "$T_ERR"
t_usage $T generate tree --levels 22 -a 1 --solve
t_grep 'diameter .* um is outside \[0.1, 100000\] um' "$T_ERR"
t_usage $T generate tree --segments 100
t_usage $T file "$DATA" --method magic
t_grep "unknown method 'magic' \(auto, newton, ptc, fixedpoint, continuation, or a comma list" "$T_ERR"
# a list names each method once, and "auto" stands alone
for m in newton,magic newton, ,ptc auto,newton ''; do
	t_usage $T file "$DATA" --method "$m"
	t_grep "^hct-network: --method: unknown method '(magic|auto|)' " "$T_ERR"
done
t_usage $T file "$DATA" --method ptc,newton,ptc
t_grep "^hct-network: --method: method 'ptc' given twice" "$T_ERR"
t_usage $T file "$DATA" --linear-solver lu
t_grep "unknown solver 'lu' \(auto, klu, gmres\)" "$T_ERR"
t_usage $T file "$DATA" --relax-radius 51
t_grep "relax-radius: '51' must be an integer in 0\.\.50" "$T_ERR"
t_usage $T file "$DATA" --relax-radius -1
t_usage $T file "$DATA" extra
# the fixed point's local relaxation, on and off (3e3 segments, D 6-30,
# seed 6: one relaxation, and without it four times the iterations)
for r in 4 0; do
	t_exit 0 $T generate mesh --segments 3000 --dmin 6 --seed 6 --solve --method fixedpoint --relax-radius $r
	fp=$(printf '%s\n' "$T_OUT" | sed -n 's/^# solve: .*, \([0-9]*\) fixed-point iterations.*/\1/p')
	if [ $r = 4 ]; then
		t_grep '^# fixed point: .*; [1-9][0-9]* local relaxations of stalled spots \([1-9][0-9]* converged\)' "$T_OUT"
		fp_on=$fp
	else
		t_grep '^# fixed point: .*; 0 local relaxations of stalled spots \(0 converged\), 0 pseudo-transient steps in them; ' "$T_OUT"
		t_ok "the relaxation halves the fixed point ($fp_on against $fp iterations)" test $((2 * fp_on)) -lt "$fp"
	fi
done
# the sweep of the node rules on threads: the same table on one and two
# (1e4 segments, 6.7e3 nodes: large enough for the parallel sweep; a
# small network sweeps on one whatever it is given), bad counts refused
t_usage $T file "$DATA" --threads 257
t_grep "threads: '257' must be an integer in 0\.\.256" "$T_ERR"
t_usage $T file "$DATA" --threads -1
for j in 1 2; do
	t_exit 0 $T generate mesh --segments 10000 --seed 2 --solve --method fixedpoint --threads $j
	printf '%s\n' "$T_OUT" | grep -v '^# solve:' | sed 's/; [0-9]* of [0-9]* sweeps .*//' >"$T_TMP/threads$j"
	[ $j = 2 ] || t_grep '^# fixed point: .*; 0 of [1-9][0-9]* sweeps of the node rules on 1 thread$' "$T_OUT"
done
t_grep '^# fixed point: .*; ([1-9][0-9]*) of \1 sweeps of the node rules on 2 threads$' "$T_OUT"
t_ok "one and two threads, the same table" cmp -s "$T_TMP/threads1" "$T_TMP/threads2"
t_exit 0 $T file "$DATA" --help
t_grep "^Usage: hct-network file NET" "$T_OUT"

# every method and linear solver reaches the same rat-mesentery solution;
# the header names the solver in use (auto: klu at this size)
t_exit 0 $T file "$DATA" $NF --quiet
t_grep '^# solver: tol = 1e-10, method = auto, linear solver = klu$' "$T_OUT"
printf '%s\n' "$T_OUT" | grep -v '^#' >"$T_TMP/ref"
for m in newton ptc fixedpoint; do
	for ls in klu gmres; do
		t_exit 0 $T file "$DATA" $NF --quiet --method $m --linear-solver $ls
		t_grep "^# solver: tol = 1e-10, method = $m, linear solver = $ls\$" "$T_OUT"
		[ $m != ptc ] || t_grep ' 0 Newton iterations, [1-9][0-9]* pseudo-transient steps' "$T_OUT"
		# the fixed point counts its pressure factorisations, the
		# conjugate-gradient solves on a lagged one and its local
		# relaxations
		[ $m != fixedpoint ] || t_grep '^# fixed point: [1-9][0-9]* factorisations of the pressure Laplacian, [0-9]+ conjugate-gradient iterations on them; [0-9]+ local relaxations of stalled spots \([0-9]+ converged\), [0-9]+ pseudo-transient steps in them; 0 of [1-9][0-9]* sweeps of the node rules on [0-9]+ threads?$' "$T_OUT"
		printf '%s\n' "$T_OUT" | grep '^#' >"$T_TMP/head"
		[ $m = fixedpoint ] || t_ok "$m: no fixed-point line" sh -c "! grep -q '^# fixed point' '$T_TMP/head'"
		printf '%s\n' "$T_OUT" | grep -v '^#' >"$T_TMP/got"
		t_ok "$m/$ls: the same flows and hematocrits to 1e-6" awk -v f="$T_TMP/ref" '
			{ getline r < f; split(r, a); d = $6 - a[6]; h = $7 - a[7]
			  q = a[6] < 0 ? -a[6] : a[6]
			  if (d < 0) d = -d; if (h < 0) h = -h
			  if (d > 1e-6 * (q + 1) || h > 1e-6) bad = 1; n++ }
			END { exit bad || n != 1130 }' "$T_TMP/got"
	done
done
# the optimum with GMRES, its sensitivity system solved by GMRES too: 35
# flow boundaries, so on the upper bound, the same row as KLU's
t_exit 0 $T file "$DATA" --quiet --optimum
t_grep '^# optimum over \[0.01, 0.95\]: on the upper bound, ' "$T_OUT"
printf '%s\n' "$T_OUT" | tail -n 1 >"$T_TMP/optk"
t_exit 0 $T file "$DATA" --quiet --optimum --linear-solver gmres
t_grep '^# optimum over \[0.01, 0.95\]: on the upper bound, ' "$T_OUT"
printf '%s\n' "$T_OUT" | tail -n 1 >"$T_TMP/optg"
t_ok "optimum: gmres and klu, the same H_o and Q_rbc to 1e-9" awk -v f="$T_TMP/optk" '
	{ getline r < f; split(r, a); d = $2 - a[2]; if (d < 0) d = -d
	  exit !($1 == a[1] && $1 == 0.95 && d <= 1e-9 * a[2]) }' "$T_TMP/optg"
# a list of methods: "auto" is newton,fixedpoint,ptc,continuation, and
# Newton followed by another method is a first attempt (20 iterations)
t_exit 0 $T generate mesh --segments 3000 --seed 1 --solve --method auto
printf '%s\n' "$T_OUT" | grep -v '^# solve' | sed 's/method = auto/method = M/' >"$T_TMP/auto"
t_exit 0 $T generate mesh --segments 3000 --seed 1 --solve --method newton,fixedpoint,ptc,continuation
t_grep '^# solver: tol = 1e-10, method = newton,fixedpoint,ptc,continuation, linear solver = klu$' "$T_OUT"
t_grep '^# solve: [1-9][0-9]* Newton iterations, 0 pseudo-transient steps, [1-9][0-9]* fixed-point iterations, ' "$T_OUT"
printf '%s\n' "$T_OUT" | grep -v '^# solve' | sed 's/method = [a-z,]*/method = M/' >"$T_TMP/list"
t_ok "auto and its list: the same table" cmp -s "$T_TMP/auto" "$T_TMP/list"
# the first that converges ends the list; the continuation needs phase
# separation, and a list of it alone fails without
t_exit 0 $T file "$DATA" $NF --quiet --method ptc,newton
t_grep ' 0 Newton iterations, [1-9][0-9]* pseudo-transient steps' "$T_OUT"
t_exit 0 $T file "$DATA" $NF --quiet --method continuation
t_grep '^# continuation in the phase separation: [1-9][0-9]* steps$' "$T_OUT"
t_exit 1 $T file "$DATA" $NF --quiet --method continuation --phase-separation none
t_grep 'did not converge' "$T_ERR"
# a failed computation: exit 1, nothing on stdout
t_exit 1 $T file "$DATA" $NF --maxiter 1 --method newton
t_ok "failed solve prints nothing" [ -z "$T_OUT" ]
t_grep 'did not converge.*largest scaled residual .* at (node|segment) [0-9]+' "$T_ERR"
# the flag named is that of the KINSOL solve that stopped, not of none
t_grep 'last KINSOL flag KIN_MAXITER_REACHED\): ' "$T_ERR"
t_exit 1 $T file "$DATA" $NF --quiet --method continuation --maxiter 1
t_grep 'continuation steps; last KINSOL flag KIN_[A-Z_]+\): ' "$T_ERR"
t_ok "no success named in a failure" sh -c "! printf '%s' \"\$1\" | grep -q KIN_SUCCESS" sh "$T_ERR"
# The modes: subcommands, and the old spellings --file and --generate,
# found by getopt wherever they are and however they are bundled
t_exit 0 $T file "$DATA" --quiet
t_grep '^# 972 nodes, 1130 segments' "$T_OUT"
def=$(printf '%s\n' "$T_OUT" | grep -v '^# solve:')
for a in "--file $DATA -q" "-q --file $DATA" "-q --file=$DATA" "--law vivo1994 -q --file $DATA"; do
	t_exit 0 $T $a
	t_ok "$a = file NET" [ "$(printf '%s\n' "$T_OUT" | grep -v '^# solve:')" = "$def" ]
done
t_exit 0 $T generate mesh --segments 100
gen=$T_OUT
t_exit 0 $T --segments 100 --generate=mesh
t_ok "--generate=mesh = generate mesh" [ "$T_OUT" = "$gen" ]
# -f is --fahraeus here as in every tool: a file after it is a bad value
t_usage $T -qf "$DATA"
t_grep "^hct-network: --fahraeus: '.*rat-mesentery-netflow.dat' is not 1992 or 2005" "$T_ERR"
t_exit 0 $T file "$DATA" -q -f 2005
t_grep '^# law 1 = vivo1994 .*fahraeus = 2005 ' "$T_OUT"
t_exit 0 $T file "$DATA" -q -w 0.9
t_grep '^# law 1 = vivo1994 .*w = 0.9 um' "$T_OUT"
# the operand: exactly one
t_usage $T file
t_grep 'file: give the network: hct-network file NET' "$T_ERR"
t_usage $T file "$DATA" "$DATA"
t_grep "unexpected argument" "$T_ERR"
t_usage $T file "$DATA" --file "$DATA"
t_grep 'file: --file names a second network' "$T_ERR"
t_usage $T generate
t_grep 'generate: give the kind' "$T_ERR"
t_usage $T generate cube
t_grep "unknown kind 'cube'" "$T_ERR"
# a tree option is not a general network's
t_usage $T file "$DATA" --maxeval 100
t_grep "unknown option '--maxeval'" "$T_ERR"

# segments whose law diameter is outside the range the law was fitted on:
# one warning (and a comment in the table), none with -q
t_exit 0 $T generate mesh --solve --segments 100 --dmin 3
t_grep '^hct-network: warning: [0-9]+ segments of law diameter in \[3\.[0-9]+, 3\.[0-9]+\] are outside the range 3.3-1978 um the vivo1994 law was fitted on: extrapolated$' "$T_ERR"
t_grep '^# warning: [0-9]+ segments of law diameter in ' "$T_OUT"
t_exit 0 $T generate mesh --solve --segments 100 --dmin 3 -q
t_ok "-q: no fitted-range warning" [ -z "$T_ERR" ]
t_exit 0 $T generate mesh --solve --segments 100
t_ok "within the fitted range: no warning" [ -z "$T_ERR" ]

# the table is buffered: a full disk is a failure, exit 1, named
if [ -w /dev/full ]; then
	hct-network generate mesh --solve --segments 100 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "solve > /dev/full exits 1" [ "$rc" -eq 1 ]
	t_grep '^hct-network: error: write error' "$(cat "$T_TMP/err")"
fi

# a usage error of the file and generate modes points to their own help,
# in every spelling; the tree's to the tree's
for m in "file $DATA" "generate tree" "--file $DATA"; do
	t_usage $T $m --bogus
	t_grep "^Try 'hct-network file --help' for more information\.$" "$T_ERR"
done
t_usage $T file
t_grep "^Try 'hct-network file --help'" "$T_ERR"
t_exit 0 $T file --help; t_grep '^Usage: hct-network file NET' "$T_OUT"
t_exit 0 $T generate --help; t_grep '^Usage: hct-network file NET' "$T_OUT"
t_usage $T --bogus
t_grep "^Try 'hct-network --help' for more information\.$" "$T_ERR"

t_done
