# twofluid.sh — hct-twofluid from the shell: tables, optimum, reservoir,
# crossing, the domain rules, and the bad-input discipline (exit 2, a
# message on stderr, nothing on stdout).
. "$(dirname "$0")/lib.sh"
T=hct-twofluid

# --help and --version
t_exit 0 $T --help; t_grep '^Usage: hct-twofluid' "$T_OUT"
t_exit 0 $T --version; t_grep '^hct-twofluid [0-9]' "$T_OUT"

# Default table: header, column line, 96 rows per diameter
t_exit 0 $T -d 20
t_grep '^# D Ht H_core e eta_core Q_rbc H_r$' "$T_OUT"
t_ok "96 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 96 ]
t_grep 'geometry = tube, e0 = 2 um, intrinsic = 2.5, hmax = 1' "$T_OUT"
# gnuplot/awk readable: every data row has 7 finite numbers
t_ok "7 numeric columns" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { if (NF != 7) exit 1; for (i = 1; i <= NF; i++) if (\$i !~ /^-?[0-9.]+(e[-+][0-9]+)?\$/) exit 1 }'" _ "$T_OUT"

# --optimum: e0 = 0 is the homogeneous fluid, H_o = H_m/(1 + [eta] H_m)
t_exit 0 $T -d 50 -o --e0 0 --intrinsic 2.385 --hmax 0.83
want=$(awk 'BEGIN { printf "%.10g", 0.83 / (1 + 2.385 * 0.83) }')
t_grep "^50 $want " "$T_OUT"

# --optimum --reservoir columns
t_exit 0 $T -d 8,100 -o -r 0.45
t_grep '^# D Ho Q_opt Hr_opt Ht_min Ht_max Ht_HR Q_HR Q_HR_rel$' "$T_OUT"
t_ok "2 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 2 ]
t_exit 0 $T -d 8,100 -r 0.45
t_grep '^# D Ht_HR Q_HR Q_HR_rel$' "$T_OUT"

# W = 6: admissible only for H_t < 0.25; the optimum is on that edge
t_exit 0 $T -d 6 -o
t_grep '^# boundary optimum: D = 6: .*upper end.*H_t -> 0.25' "$T_OUT"
t_grep 'warning: boundary optimum: D = 6: ' "$T_ERR"
t_grep '^6 0\.25 0\.375 0\.4 0 0\.25$' "$T_OUT"
# partly admissible: the admissible rows, the others named in a comment and on stderr
t_exit 0 $T -d 6 -t 0.1,0.2,0.3,0.4
t_ok "2 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 2 ]
t_grep '^# skipped: D = 6: 2 rows with H_t in \[0.3, 0.4\] are outside the admissible H_t interval \[0, 0.25\)' "$T_OUT"
t_grep 'skipped: D = 6' "$T_ERR"
# nothing admissible: exit 1 with the reason
t_exit 1 $T -d 6 -t 0.3
t_grep 'error: no admissible row: .*\[0, 0.25\)' "$T_ERR"
t_ok "no stdout on failure" [ -z "$T_OUT" ]
# each geometry's own quantity: a tube's diameter and radius, a slit's
# width and half-width
t_exit 1 $T -d 4 -o
t_grep 'D = 4 <= 2 e0 = 4: the core radius c = D/2 - e would need' "$T_ERR"
t_ok "a tube: no slit width W" sh -c "! printf '%s\n' \"\$1\" | grep -q 'W = \|W/2'" _ "$T_ERR"
t_exit 1 $T -d 3,3.5 --geometry slit
t_grep 'W = 3\.5 <= 2 e0 = 4: the core half-width c = W/2 - e would need' "$T_ERR"

# a diameter range partly below W = 2 e0
t_exit 0 $T -d 2:10:5 -o
t_ok "3 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 3 ]
t_grep '^# skipped: D = 2 <= 2 e0 = 4: the core radius' "$T_OUT"   # D named once

# gnuplot's data convention: one block per diameter, two blank lines
# between blocks, every note above the column line (a boundary optimum
# was noted between the column line and the rows)
t_exit 0 $T --optimum -d 6,8
t_layout 1 "$T_OUT"
t_grep '^# boundary optimum: D = 6: ' "$T_OUT"
t_exit 0 $T -d 6,8,20 -t 0.1,0.3 -g slit
t_layout 3 "$T_OUT"
t_exit 0 $T -d 6,8,20 -t 0.1,0.3
t_layout 3 "$T_OUT"
t_grep '^# skipped: D = 6: 1 rows' "$T_OUT"
t_ok "two separators" [ "$(printf '%s\n' "$T_OUT" | grep -c '^$')" -eq 4 ]
# a diameter left out entirely leaves no block, and none before the first
t_exit 0 $T -d 3,20,3.5,40 -t 0.2
t_layout 2 "$T_OUT"
t_ok "one separator" [ "$(printf '%s\n' "$T_OUT" | grep -c '^$')" -eq 2 ]
t_exit 0 $T -d 20
t_layout 1 "$T_OUT"
t_exit 0 $T -d 8:1000:5 -o -r 0.45
t_layout 1 "$T_OUT"
# awk and sort -g read the blocks as rows; blank lines are skipped
t_exit 0 $T -d 10,20,40 -g slit
t_ok "sort -g keeps every row" [ "$(printf '%s\n' "$T_OUT" | grep -v '^#' | sort -g | grep -c .)" -eq 288 ]

# Crossing: one root, and it satisfies its equation
t_exit 0 $T -d 8:1000:100:log -x 0.45
t_grep '^# D_star Ho Q_opt$' "$T_OUT"
dstar=$(printf '%s\n' "$T_OUT" | awk '!/^#/ && NF { print $1 }')
t_ok "one crossing" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 1 ]
t_exit 0 $T -d "$dstar" -o -r 0.45
t_ok "H_t(0.45) = H_o at D*" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ && NF { k = 1; d = \$2 - \$7; if (d < 0) d = -d; if (!(d < 1e-8)) bad = 1 } END { exit bad || !k }'" _ "$T_OUT"
t_exit 0 $T -d 500:1000:10 -x 0.45
t_grep '0 found' "$T_OUT"
t_grep 'no crossing' "$T_ERR"

# Parameter files: seed values reproduce the defaults; errors name file:line:key
t_run $T -d 20 -o; def=$(printf '%s\n' "$T_OUT" | grep -v '^#')
t_exit 0 $T -d 20 -o --params "$(dirname "$0")/../../models/default.params"
t_ok "default.params = defaults" [ "$(printf '%s\n' "$T_OUT" | grep -v '^#')" = "$def" ]
printf '[twofluid]\ne0 = 1.5\n' >"$T_TMP/a.params"
t_exit 0 $T -d 20 -o -p "$T_TMP/a.params" --e0 1.7
t_grep 'e0 = 1.7 um' "$T_OUT"
printf '[twofluid]\ne0 = 1.5x\n' >"$T_TMP/bad1.params"
t_usage $T -d 20 -p "$T_TMP/bad1.params"
t_grep "bad1.params:2: \[twofluid\] e0: '1.5x': trailing garbage" "$T_ERR"
printf '[twofluid]\nhmaks = 0.9\n' >"$T_TMP/bad2.params"
t_usage $T -d 20 -p "$T_TMP/bad2.params"
t_grep 'bad2.params:2: \[twofluid\] hmaks: unknown key' "$T_ERR"
printf '[twofluid]\nhmax = 1.5\n' >"$T_TMP/bad3.params"
t_usage $T -d 20 -p "$T_TMP/bad3.params"
t_grep 'bad3.params:2: \[twofluid\] hmax:' "$T_ERR"
printf '[other]\n' >"$T_TMP/bad4.params"
t_usage $T -d 20 -p "$T_TMP/bad4.params"
t_grep 'bad4.params:1: \[other\]: unknown section' "$T_ERR"
printf 'e0 = 1\n' >"$T_TMP/bad5.params"
t_usage $T -d 20 -p "$T_TMP/bad5.params"
t_usage $T -d 20 -p "$T_TMP/missing.params"
t_grep 'missing.params: cannot open' "$T_ERR"

# Bad input: every one exit 2, a message, nothing on stdout
for d in -8 0 nan inf -inf 8x '' 1e999 0x10 , 8,,9 5:2000 5:2000:0 5:2000:-1 \
	 5:2000:2.5 5:2000:20000000 0:10:5:log 5:10:3:lin 5:2:3:log:x 5:7:1; do
	t_usage $T --diameter "$d"
done
for h in -0.1 1 1.5 nan 0.2x 0:1:5 0:0.5:0 ''; do t_usage $T -d 20 --ht "$h"; done
t_usage $T -d 20 --ht 0.85 --hmax 0.8
t_grep '^hct-twofluid: --ht: 0.85 is outside \[0, 0.8\): the twofluid law admits H_t there at no diameter$' "$T_ERR"
t_usage $T -d 20 -o --reservoir 0.85 --hmax 0.8
t_grep '^hct-twofluid: --reservoir: 0.85 is outside \[0, 0.8\): the twofluid law admits H_d there at no diameter$' "$T_ERR"
t_usage $T -d 20 -p "$(dirname "$0")/../../models/default.params" --hmax 0.6 --ht 0.6
# the default grid is cut where no diameter admits H_t: no row, no note
t_exit 0 $T -d 20 --hmax 0.5
t_ok "default grid cut at H_m" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ && NF && $2 > 0.5' | wc -l)" -eq 0 ]
t_ok "default grid cut at H_m: no note" [ -z "$T_ERR" ]
for m in 0 -0.1 1.01 nan 0.9y; do t_usage $T -d 20 --hmax "$m"; done
for e in -1 nan 2x inf; do t_usage $T -d 20 --e0 "$e"; done
for k in 0 -2.5 nan; do t_usage $T -d 20 --intrinsic "$k"; done
for r in 0 1 -0.2 nan 0.45q; do t_usage $T -d 20 -o --reservoir "$r"; done
for tol in 0 1 1e-16 abc; do t_usage $T -d 20 -o --tol "$tol"; done
t_usage $T -d 20 --geometry cone
t_usage $T -d 20 --bogus
t_grep "Try 'hct-twofluid --help'" "$T_ERR"
t_usage $T -d 20 -Z
t_usage $T -d
t_usage $T
t_usage $T -d 20 extra
t_usage $T -d 20,30 -x 0.45
t_grep 'needs a diameter range' "$T_ERR"
t_usage $T -d 30:20:5 -x 0.45
t_usage $T -d 10:20:5 -x 0.45 -o
t_usage $T -d 20 -o --ht 0.3
t_usage $T -d 1:1000:10000 --ht 0:0.9:10000
t_grep '10000 diameters x 10000 hematocrits is more than 10000000 rows' "$T_ERR"
t_usage $T -d 8:1000:104167
t_grep '104167 diameters x 96 hematocrits' "$T_ERR"
# --optimum prints one row per diameter: the hematocrit grid does not
# count (these diameters are all but one below 2 e0, skipped quickly)
t_exit 0 $T -q -d 3.9:4.0000001:200000 --optimum
t_ok "one row" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#\|^$')" -eq 1 ]
t_exit 1 $T -q -d 0.5:3.9:200000 -r 0.45
t_grep 'no admissible row' "$T_ERR"
t_usage $T -d 20 --maxeval 3

# Subnormal numbers are taken where they are harmless; --hmax starts at
# 1e-100 (below about 1e-150 the optimiser's steps and the flux's
# derivatives leave the range of a double), and says so
t_exit 0 $T -q -d 20 --e0 1e-310 -o
t_grep '^20 0\.2857142857 ' "$T_OUT"
t_exit 0 $T -q -d 20 -o -r 1e-310
for m in 1e-310 2.225073859e-308 9.999999999e-101; do
	t_usage $T -d 20 --hmax $m -o
	t_grep "^hct-twofluid: --hmax: $m must be >= 1e-100$" "$T_ERR"
done
for g in tube slit; do
	t_exit 0 $T -q -d 20 --hmax 1e-100 -g $g -o
	t_grep '^20 1e-100 1e-100 1e-100 0 1e-100$' "$T_OUT"
	t_exit 0 $T -q -d 20 --hmax 1e-100 -g $g
done
printf '[twofluid]\nhmax = 1e-310\n' >"$T_TMP/sub.params"
t_usage $T -d 20 -p "$T_TMP/sub.params"
t_grep 'hmax' "$T_ERR"

# A full disk is an error (exit 1), not a silent truncation
if [ -w /dev/full ]; then
	$T -d 1:100:2000 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "full disk exits 1" [ "$rc" -eq 1 ]
	t_grep 'write error' "$(cat "$T_TMP/err")"
fi

t_done
