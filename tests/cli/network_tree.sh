# network_tree.sh — hct-network's symmetric tree from the shell: the three
# tables, values from independent routes (an awk transcription of the
# tree formula with the Pries in vitro law, the homogeneous fluid's
# analytic optimum, the single-vessel tools), the domain rules, and the
# bad-input discipline (exit 2, a message on stderr, nothing on stdout).
. "$(dirname "$0")/lib.sh"
T=hct-network
rows() { printf '%s\n' "$1" | grep -vc '^#'; }

# --help and --version
t_exit 0 $T --help; t_grep '^Usage: hct-network' "$T_OUT"
t_grep 'levels-table' "$T_OUT"
t_exit 0 $T --version; t_grep '^hct-network [0-9]' "$T_OUT"

# Default table: vitro, 1000 -> 5 um, a = 1/3, b = 1/2: 23 levels, 95 rows
t_exit 0 $T
t_grep '^# Hr Q_rbc Q_T$' "$T_OUT"
t_grep '^# law 1 = vitro ' "$T_OUT"
t_grep '^# a = 0.3333333333, b = 0.5, 4a-b-1 = -0.1666666667, levels N = 23, D\(N\) = 6.200785359 um$' "$T_OUT"
t_ok "95 rows" [ "$(rows "$T_OUT")" -eq 95 ]
t_ok "3 numeric columns, Q_rbc = Hr Q_T" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { if (NF != 3) exit 1; d = \$2 - \$1 * \$3; if (d < 0) d = -d; if (d > 1e-9 * \$2) exit 1 }'" _ "$T_OUT"

# Independent route: the tree formula and the in vitro law (Pries et al.
# 1992) written out in awk, at H_r = 0.45 and 0.2385: q(H) the tree's
# red-cell flux, 23 levels of 1000 um and on, a = 1/3, b = 1/2
TREE_Q='function q(H,   c, S, P, i, D, e45, s, C, eta, w) {
		c = 4 / 3 - 0.5 - 1; S = 0; P = 0
		for (i = 1; i <= 23; i++) {
			D = 1000 * 2 ^ (-(i - 1) / 3)
			e45 = 220 * exp(-1.3 * D) + 3.2 - 2.44 * exp(-0.06 * D ^ 0.645)
			s = 1 / (1 + 1e-11 * D ^ 12)
			C = (0.8 + exp(-0.075 * D)) * (-1 + s) + s
			eta = 1 + (e45 - 1) * ((1 - H) ^ C - 1) / (0.55 ^ C - 1)
			w = 2 ^ (c * (i - 1)); S += w * eta; P += w
		}
		return H * P / S }'
for h in 0.45 0.2385; do
	t_exit 0 $T --hr $h
	got=$(printf '%s\n' "$T_OUT" | awk '!/^#/ { print $2 }')
	ref=$(awk -v H=$h "$TREE_Q"' BEGIN { printf "%.17g", q(H) }')
	t_ok "vitro tree at H_r = $h: $got vs awk $ref" awk -v a="$got" -v b="$ref" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b != "" && d <= 1e-9 * b) }'
done

# Golden values (regression): the default optimum
t_exit 0 $T -o
t_grep '^# a b law N Ho Q_opt Q_T Hr_min Hr_max$' "$T_OUT"
t_grep '^0.3333333333 0.5 1 23 0.4214231457 0.1652904028 0.3922195648 0 1$' "$T_OUT"
# and by another route: q(H) maximised by golden section to 1e-12 in
# H_r (the tool's optimiser is NLopt's): H_o within 1e-8 (measured
# 1.2e-9; the flux is flat at its top), Q_opt to the 10 digits printed
got=$(printf '%s\n' "$T_OUT" | awk '!/^#/ { print $5, $6; exit }')
ref=$(awk "$TREE_Q"'
	BEGIN { a = 0.05; b = 0.95; r = (sqrt(5) - 1) / 2
		x1 = b - r * (b - a); x2 = a + r * (b - a); f1 = q(x1); f2 = q(x2)
		while (b - a > 1e-12)
			if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - r * (b - a); f1 = q(x1) }
			else { a = x1; x1 = x2; f1 = f2; x2 = a + r * (b - a); f2 = q(x2) }
		printf "%.12f %.15g", (a + b) / 2, q((a + b) / 2) }')
t_ok "vitro tree optimum: $got vs golden section $ref" awk -v g="$got" -v r="$ref" 'BEGIN { split(g, x, " "); split(r, y, " ")
	dh = x[1] - y[1]; dq = x[2] - y[2]; if (dh < 0) dh = -dh; if (dq < 0) dq = -dq
	exit !(x[1] != "" && y[2] != "" && dh <= 1e-8 && dq <= 5e-10 * y[2]) }'
t_exit 0 $T -o --law vivo2005 -a 0.5 -b 0.17
t_grep '^0.5 0.17 1 16 0.512090386 0.08595605187 0.1678532818 0 1$' "$T_OUT"

# The homogeneous Krieger-Dougherty fluid (two-fluid, e0 = 0): viscosity
# independent of D, so the tree optimum is the vessel's H_m/(1 + [eta] H_m)
ho_kd=$(awk 'BEGIN { printf "%.8f", 0.83 / (1 + 2.385 * 0.83) }')
t_exit 0 $T -o --law twofluid --e0 0 --intrinsic 2.385 --hmax 0.83 -a 0.33,0.5 -b 0.17,0.9,1.4
t_ok "6 rows" [ "$(rows "$T_OUT")" -eq 6 ]
t_ok "every Ho = $ho_kd" sh -c "printf '%s\n' \"\$1\" | awk -v w=$ho_kd '!/^#/ { if (sprintf(\"%.8f\", \$5) != w) exit 1 }'" _ "$T_OUT"

# One level is one vessel: the same optimum as hct-twofluid and hct-pries
t_run hct-twofluid -d 23.85 -o
hr1=$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%.8f", $4 }')
t_exit 0 $T --law twofluid --levels 1 --d1 23.85 -o
t_ok "one level = hct-twofluid ($hr1)" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%.8f", $5 }')" = "$hr1" ]
if command -v hct-pries >/dev/null; then
	t_run hct-pries -d 23.85 -o --law vivo1994
	hr1=$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%.8f", $4 }')
	t_exit 0 $T --law vivo1994 --levels 1 --d1 23.85 -o
	t_ok "one level = hct-pries ($hr1)" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%.8f", $5 }')" = "$hr1" ]
fi

# The sweep: a x b x law rows, law numbers with a legend
t_exit 0 $T -o -a 0.3333333333,0.5 -b 0.17:1.4:5 --law vitro,vivo1994,vivo2005
t_ok "30 rows" [ "$(rows "$T_OUT")" -eq 30 ]
t_grep '^# law 2 = vivo1994 .*, w = 1.1 um$' "$T_OUT"
t_grep '^# law 3 = vivo2005 ' "$T_OUT"
t_grep '^# a = 0.3333333333,0.5 \(2 values\)$' "$T_OUT"
t_ok "laws 1..3, 10 rows each" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { n[\$3]++ } END { exit !(n[1] == 10 && n[2] == 10 && n[3] == 10) }'" _ "$T_OUT"
t_exit 0 $T -o --fahraeus 2005
t_grep 'fahraeus = 2005 \(Pries & Secomb 2005\)' "$T_OUT"

# The level table: shares sum to 1, weights 2^((4a-b-1)(i-1))
t_exit 0 $T -L --hr 0.45 -a 0.45 -b 0.9
t_grep '^# level D L weight eta_app share Ht$' "$T_OUT"
t_grep '^# at H_r = 0.45: Q_rbc = ' "$T_OUT"
t_ok "17 levels" [ "$(rows "$T_OUT")" -eq 17 ]
t_ok "shares sum to 1, weights" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { s += \$6; w = 2 ^ ((4 * 0.45 - 0.9 - 1) * (\$1 - 1)); d = \$4 - w; if (d < 0) d = -d; if (d > 1e-9 * w) exit 1 } END { d = s - 1; if (d < 0) d = -d; exit !(d < 1e-8) }'" _ "$T_OUT"
t_exit 0 $T -L -o
t_grep '^# optimum: Ho = 0.4214231457, Q_opt = 0.1652904028' "$T_OUT"
t_ok "23 levels" [ "$(rows "$T_OUT")" -eq 23 ]
t_exit 0 $T --levels 60 -a 0.1 -L -o
t_ok "60 levels" [ "$(rows "$T_OUT")" -eq 60 ]
t_exit 0 $T -a 0.375 -b 0.5 -o
t_grep '4a-b-1 = 0, ' "$T_OUT"
t_exit 0 $T -b 0 -o

# Domain rules.  The two-fluid layer (e0 = 2 um) bounds H_r by the smallest
# vessel: rows beyond are skipped, named in a comment and on stderr
t_exit 0 $T --law twofluid
t_grep '^# skipped: 49 rows with H_r in \[0.47, 0.95\] are outside the interval \[0, 0.4647459761\)' "$T_OUT"
t_grep 'warning: skipped: 49 rows' "$T_ERR"
t_ok "46 rows" [ "$(rows "$T_OUT")" -eq 46 ]
t_exit 0 $T --law twofluid -q
t_ok "--quiet: no warning" [ -z "$T_ERR" ]
t_exit 0 $T --law twofluid -a 0.5 -o
t_grep '^# boundary optimum: a = 0.5, b = 0.5, twofluid: .*upper end.*H_r -> 0.2535996328' "$T_OUT"
t_grep 'warning: a = 0.5, b = 0.5, twofluid: boundary optimum' "$T_ERR"
t_exit 1 $T --law twofluid --hr 0.5
t_grep 'error: no admissible row' "$T_ERR"
t_ok "no stdout on failure" [ -z "$T_OUT" ]
t_exit 1 $T --law twofluid -L --hr 0.5
t_grep 'H_r = 0.5 is outside' "$T_ERR"
# deeper than the law admits: bad input (exit 2, as for a file's segment
# below the law), the level named, in every table
t_usage $T --law twofluid --dmin 3 -o
t_grep 'error: level 25 of 26 \(D = 3.90625 um\): the twofluid law is not admissible: D = 3.90625 <= 2 e0 = 4: the core radius c = D/2 - e' "$T_ERR"
t_usage $T --law vivo1994 --dmin 0.9 -a 1
t_grep 'error: level 11 of 11 \(D = 0.9765625 um\).*needs D > W' "$T_ERR"
t_usage $T --law twofluid --d1 1.5 --levels 1 --hr 0.4
t_grep 'error: level 1 of 1 \(D = 1.5 um\): the twofluid law is not admissible' "$T_ERR"
t_usage $T --law twofluid --d1 1.5 --levels 1 --hr 0.4 --levels-table
# outside the fitted diameters: extrapolated, with a warning
t_exit 0 $T --d1 3000 -o
t_grep '^# warning: a = 0.3333333333: 2 levels \(1..2, D = 3000..2381.101578 um\) are outside the range 3.3-1978 um' "$T_OUT"
t_grep 'warning: a = 0.3333333333: 2 levels' "$T_ERR"

# Parameter files (two-fluid): the seed file reproduces the defaults
t_run $T --law twofluid -o; def=$(printf '%s\n' "$T_OUT" | grep -v '^#')
t_exit 0 $T --law twofluid -o --params "$(dirname "$0")/../../models/default.params"
t_ok "default.params = defaults" [ "$(printf '%s\n' "$T_OUT" | grep -v '^#')" = "$def" ]
t_grep 'params = .*default.params' "$T_OUT"
printf '[twofluid]\ne0 = 1.5\n' >"$T_TMP/a.params"
t_exit 0 $T --law twofluid -o -p "$T_TMP/a.params" --e0 1.7
t_grep 'e0 = 1.7 um' "$T_OUT"
printf '[twofluid]\ne0 = 1.5x\n' >"$T_TMP/bad1.params"
t_usage $T --law twofluid -p "$T_TMP/bad1.params"
t_grep "bad1.params:2: \[twofluid\] e0: '1.5x': trailing garbage" "$T_ERR"
printf '[pries]\n' >"$T_TMP/bad2.params"
t_usage $T --law twofluid -p "$T_TMP/bad2.params"
t_grep 'section \[pries\] holds parameters of vitro, vivo1994 and vivo2005, which --law twofluid does not name' "$T_ERR"
printf '[twofluid]\n[kinetics]\n' >"$T_TMP/bad4.params"
t_usage $T --law twofluid -p "$T_TMP/bad4.params"
t_grep 'bad4.params:2: \[kinetics\]: unknown section' "$T_ERR"
# a [pries] section for the Pries laws: options on the command line win
printf '[pries]\nfahraeus = 2005\nw = 0.9\n' >"$T_TMP/p.params"
t_exit 0 $T -o --law vivo1994 -p "$T_TMP/p.params" --w 1.3
t_grep '^# law 1 = vivo1994 .*fahraeus = 2005 .*, w = 1.3 um, params = ' "$T_OUT"
t_usage $T -o --law vitro -p "$T_TMP/p.params"
t_grep 'p.params:3: \[pries\] w: unknown key' "$T_ERR"
t_usage $T --law twofluid -p "$T_TMP/missing.params"
t_grep 'missing.params: cannot open' "$T_ERR"

# Bad input: every one exit 2, a message, nothing on stdout
for v in -5 0 nan inf -inf 10x '' 1e999 0x10 2e5 1000,2000; do t_usage $T --d1 "$v"; done
for v in -5 0 nan inf 5x ''; do t_usage $T --dmin "$v"; done
t_usage $T --dmin 2000
t_grep 'larger than D\(1\)' "$T_ERR"
for v in 0 -3 2.5 10001 99999999999999999999 1e3 x ''; do t_usage $T --levels "$v"; done
t_usage $T --levels 5 --dmin 5
for v in -1 2.5 nan inf 0.3x '' 0.3:0.5 0.3:0.5:0 0.3:0.5:2.5 0.5:0.3:1; do
	t_usage $T -o -a "$v"
done
for v in -0.1 3.5 nan inf 0.5y '' 0:1 0:1:-2 0:1:3:lin 1:2:3:log:x; do
	t_usage $T -o -b "$v"
done
t_usage $T -a 1e-5
t_grep 'more than 10000 levels' "$T_ERR"
t_usage $T -a 0
t_grep 'a = 0 keeps every level' "$T_ERR"
t_usage $T -a 2 -b 0 --levels 1000 -o
t_grep 'weights' "$T_ERR"
for v in -0.1 1 1.5 nan 0.2x '' 0:1:5 0:0.5:0 0.1:0.2 0.1:0.2:3:lin 0:0.9:20000000 ,; do
	t_usage $T --hr "$v"
done
t_usage $T -o -a 0.3:0.5:1001 -b 0.17:1.4:1001
t_grep 'more than 1000000 rows' "$T_ERR"
for v in 0 1 1e-16 abc nan; do t_usage $T -o --tol "$v"; done
for v in 3 0 1e3 x 1000000; do t_usage $T -o --maxeval "$v"; done
for v in foo '' vitro,foo vitro,,vivo1994 vitro,vitro; do t_usage $T -o --law "$v"; done
t_usage $T --law vitro,vivo1994
t_grep 'takes one law' "$T_ERR"
t_usage $T -L -o --law vitro,vivo1994
t_usage $T --law vitro --e0 1
t_grep '^hct-network: --e0 applies to the twofluid law, which --law vitro does not name' "$T_ERR"
t_usage $T --law vitro --params "$(dirname "$0")/../../models/default.params"
t_usage $T --law twofluid --fahraeus 2005
t_grep '--fahraeus applies to the laws vitro, vivo1994 and vivo2005, which --law twofluid does not name' "$T_ERR"
t_usage $T --fahraeus 1999
for v in -1 nan 2x; do t_usage $T --law twofluid --e0 "$v"; done
for v in 0 1.01 x; do t_usage $T --law twofluid --hmax "$v"; done
for v in 0 -2.5 nan; do t_usage $T --law twofluid --intrinsic "$v"; done
t_usage $T --law twofluid --geometry cone
t_usage $T -o --hr 0.3
t_usage $T -L
t_usage $T -L --hr 0.1,0.2
t_usage $T -a 0.3,0.4
t_grep 'need --optimum' "$T_ERR"
t_usage $T -L -o -b 0.2,0.3
t_usage $T --bogus
t_grep "Try 'hct-network --help'" "$T_ERR"
t_usage $T -Z
t_usage $T --levels
t_grep "^hct-network: option '--levels' needs a value$" "$T_ERR"
t_usage $T --d1
t_grep "^hct-network: option '--d1' needs a value$" "$T_ERR"
t_usage $T -a
t_grep "^hct-network: option '-a' needs a value$" "$T_ERR"
t_usage $T --optimum=3
t_grep "^hct-network: option '--optimum=3' takes no value$" "$T_ERR"
t_usage $T --bogus=1
t_grep "^hct-network: unknown option '--bogus=1'$" "$T_ERR"
t_usage $T --hr
t_usage $T extra

# A full disk is an error (exit 1), not a silent truncation
if [ -w /dev/full ]; then
	$T --hr 0:0.9:20000 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "full disk exits 1" [ "$rc" -eq 1 ]
	t_grep 'write error' "$(cat "$T_TMP/err")"
fi

t_done
