# pries.sh — hct-pries from the shell: the three laws, both Fåhræus
# relations, tables, optimum, reservoir, crossing, the fitted range and
# the domain rules, and the bad-input discipline (exit 2, a message on
# stderr, nothing on stdout).
#
# Golden values are the published formulas evaluated in 40-digit
# arithmetic (python3/mpmath, see tests/unit/test_pries.c), rounded to
# the tool's %.10g.
. "$(dirname "$0")/lib.sh"
T=hct-pries

rows() { printf '%s\n' "$1" | grep -vc '^#\|^$'; }

# --help and --version
t_exit 0 $T --help; t_grep '^Usage: hct-pries' "$T_OUT"
t_grep '--law vitro.vivo1994.vivo2005' "$T_OUT"
t_grep '--hd LIST' "$T_OUT"
t_exit 0 $T --version; t_grep '^hct-pries [0-9]' "$T_OUT"

# Default table: header, columns, 96 rows per diameter, numeric rows
t_exit 0 $T -d 23.85
t_grep '^# D Ht Hd eta_app Q_rbc$' "$T_OUT"
t_grep '^# law = vitro \(Pries, Neuhaus & Gaehtgens 1992, in vitro\): fahraeus = 1992 \(Pries et al. 1992\)$' "$T_OUT"
t_grep '^# Fahraeus relation: .*0\.35 D.*0\.01 D' "$T_OUT"
t_ok "96 rows" [ "$(rows "$T_OUT")" -eq 96 ]
t_ok "5 numeric columns" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { if (NF != 5) exit 1; for (i = 1; i <= NF; i++) if (\$i !~ /^-?[0-9.]+(e[-+][0-9]+)?\$/) exit 1 }'" _ "$T_OUT"
# Q_rbc = H_d / eta_app on every row, and H_t <= H_d (Fåhræus effect)
t_ok "Q_rbc = Hd/eta_app" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { q = \$3 / \$4; d = q - \$5; if (d < 0) d = -d; if (d > 1e-9 * (q + 1e-300)) exit 1; if (\$2 > \$3 + 1e-10) exit 1 }'" _ "$T_OUT"
# --law vitro is the default
t_run $T -d 23.85; def=$T_OUT
t_exit 0 $T -d 23.85 --law vitro
t_ok "--law vitro = default" [ "$T_OUT" = "$def" ]

# Golden rows by discharge hematocrit (mpmath)
t_exit 0 $T -d 23.85 --hd 0.2385
t_grep '^23\.85 0\.1527251453 0\.2385 1\.256503525 0\.1898124401$' "$T_OUT"
t_exit 0 $T -d 7.3 --hd 0.2385 --law vivo1994
t_grep '^7\.3 0\.1611882836 0\.2385 4\.692719525 0\.05082340821$' "$T_OUT"
t_grep '^# law = vivo1994 \(Pries et al. 1994, in vivo\): fahraeus = 1992 .*, w = 1.1 um$' "$T_OUT"
t_exit 0 $T -d 7.3 --hd 0.2385 --law vivo2005
t_grep '^7\.3 0\.1611882836 0\.2385 3\.947718017 0\.06041464942$' "$T_OUT"
t_exit 0 $T -d 23.85 --hd 0.2385 --fahraeus 2005
t_grep '^23\.85 0\.1546907537 0\.2385 ' "$T_OUT"
t_grep '^# law = vitro .*fahraeus = 2005 \(Pries & Secomb 2005\)' "$T_OUT"
t_grep '^# Fahraeus relation: .*0\.415 D.*0\.011 D' "$T_OUT"
# By tube hematocrit: the inverse relation gives back H_d
t_exit 0 $T -d 23.85 --ht 0.1527251453
t_grep '^23\.85 0\.1527251453 0\.2385 1\.256503525 ' "$T_OUT"
# D = 1e4 um: no Fåhræus effect left, H_t = H_d exactly
t_exit 0 $T -q -d 1e4 --ht 0.2385,0.6173
t_grep '^10000 0\.2385 0\.2385 ' "$T_OUT"
t_grep '^10000 0\.6173 0\.6173 ' "$T_OUT"

# --optimum (mpmath: D = 20, H_o = 0.4175076958, Q = 0.2926397966)
t_exit 0 $T -d 20 -o
t_grep '^# D Ho Q_opt Hr_opt Ht_min Ht_max$' "$T_OUT"
t_grep '^20 0\.4175076958 0\.2926397966 0\.5391781239 0 1$' "$T_OUT"
t_exit 0 $T -d 20,151.2 -o -r 0.45
t_grep '^# D Ho Q_opt Hr_opt Ht_min Ht_max Ht_HR Q_HR Q_HR_rel$' "$T_OUT"
t_ok "2 rows" [ "$(rows "$T_OUT")" -eq 2 ]
t_exit 0 $T -d 20 -r 0.45
t_grep '^# D Ht_HR Q_HR Q_HR_rel$' "$T_OUT"
# C(D) > 0 below 8 um: the flux rises to H_d -> 1, a boundary optimum
t_exit 0 $T -d 3.7 -o
t_grep '^# boundary optimum: D = 3\.7: .*upper end.*H_t -> 1' "$T_OUT"
t_grep 'warning: boundary optimum: D = 3\.7' "$T_ERR"
t_grep '^3\.7 1 ' "$T_OUT"
# ... and at 6 um an interior optimum 4.2e-9 below packing (mpmath: H_d = 0.9999999958)
t_exit 0 $T -d 6 -o
t_grep '^6 0\.9999999943 0\.6126791179 0\.9999999958 ' "$T_OUT"
t_ok "no boundary note at 6 um" sh -c "! printf '%s\n' \"\$1\" | grep -q boundary" _ "$T_OUT"

# Fitted range 3.3-1978 um: inside (ends included) silent, outside a warning and a comment
t_exit 0 $T -d 3.3,1978 --hd 0.45
t_ok "no fit-range note" sh -c "! printf '%s\n' \"\$1\$2\" | grep -q 'fitted on'" _ "$T_OUT" "$T_ERR"
t_exit 0 $T -d 3.29,1978.5 --hd 0.45
t_grep '^# warning: 2 diameters in \[3\.29, 1978\.5\] are outside the range 3\.3-1978 um the vitro law was fitted on' "$T_OUT"
t_grep 'warning: 2 diameters .*fitted on' "$T_ERR"
t_exit 0 $T -q -d 1e30 -o
t_ok "quiet" [ -z "$T_ERR" ]
t_grep '^1e\+30 0\.3918786093 ' "$T_OUT"

# Where the formula breaks: in vivo 1994 needs D > W
t_exit 0 $T --law vivo1994 -d 1,20 -o
t_ok "1 row" [ "$(rows "$T_OUT")" -eq 1 ]
t_grep '^# skipped: D = 1 <= W = 1\.1 um: ' "$T_OUT"   # D named once
t_exit 1 $T --law vivo1994 -d 1.1 -o
t_grep 'error: no admissible row: .*D = 1\.1 <= W = 1\.1 um' "$T_ERR"
t_ok "no stdout on failure" [ -z "$T_OUT" ]
t_exit 0 $T -q --law vivo1994 --w 0.5 -d 1 --hd 0.2385
t_grep 'w = 0\.5 um' "$T_OUT"
# Below 0.175 um, x > 2: H_d is bounded by 1/(x - 1); rows above are named
t_exit 0 $T -q -d 0.1 --hd 0.5,0.97
t_ok "1 row" [ "$(rows "$T_OUT")" -eq 1 ]
t_grep '^# skipped: D = 0\.1: 1 rows with H_d in \[0\.97, 0\.97\] are outside the admissible H_d interval \[0, 0\.959' "$T_OUT"

# Crossing (mpmath: D* = 90.34456993 um) and it satisfies its equation
t_exit 0 $T -d 4:1000:60:log -x 0.45
t_grep '^# D_star Ho Q_opt$' "$T_OUT"
t_grep '^90\.34456993 0\.3898320837 ' "$T_OUT"
t_ok "one crossing" [ "$(rows "$T_OUT")" -eq 1 ]
t_exit 0 $T -q -d 90.34456993 -o -r 0.45
t_ok "H_t(0.45) = H_o at D*" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ && NF { k = 1; d = \$2 - \$7; if (d < 0) d = -d; if (!(d < 1e-8)) bad = 1 } END { exit bad || !k }'" _ "$T_OUT"
t_exit 0 $T -d 4:1000:60:log -x 0.45 --law vivo1994
t_ok "three crossings in vivo 1994" [ "$(rows "$T_OUT")" -eq 3 ]
t_exit 0 $T -d 200:1000:10 -x 0.45
t_grep '0 found' "$T_OUT"
t_grep 'no crossing' "$T_ERR"

# Bad input: exit 2, a message, nothing on stdout
for d in -1 0 nan inf -inf 10x '' , 1:2 1:2:0 1:2:x 1:2:5:lg 0:10:5:log 1:2:99999999999 1,,2 0x10; do
	t_usage $T -d "$d"
done
t_grep "diameter" "$T_ERR"
for h in -0.1 1 1.5 nan 0.3x 0:1:0 ''; do
	t_usage $T -d 20 --ht "$h"
	t_usage $T -d 20 --hd "$h"
done
t_usage $T
t_grep '--diameter is required' "$T_ERR"
t_usage $T -d 20 --law vivo
t_grep "--law: 'vivo' is not vitro, vivo1994 or vivo2005" "$T_ERR"
t_usage $T -d 20 --law ''
t_usage $T -d 20 --fahraeus 1994
t_grep "--fahraeus: '1994' is not 1992 or 2005" "$T_ERR"
t_usage $T -d 20 --fahraeus 1992x
t_usage $T -d 20 --w 1.1
t_grep '--w applies to the vivo1994 law, which --law vitro does not name' "$T_ERR"
for w in -1 nan inf 1.1x ''; do t_usage $T -d 20 --law vivo1994 --w "$w"; done
for x in 0 1 -0.2 nan 0.45x; do
	t_usage $T -d 8:100:10 -x "$x"
	t_usage $T -d 20 -r "$x"
done
for tol in 0 1e-16 0.5 nan 1e-10x; do t_usage $T -d 20 -o --tol "$tol"; done
t_usage $T -d 20 -o --maxeval 5
t_usage $T -d 20 --bogus
t_usage $T -d 20 -Z
t_usage $T -d 20 --law
t_grep "option '--law' needs a value" "$T_ERR"
t_usage $T -d 20 extra
t_usage $T -d 20 -x 0.45
t_usage $T -d 8:100:10 -x 0.45 -o
t_usage $T -d 100:8:10 -x 0.45
t_usage $T -d 20 -o --hd 0.3
# The row limit counts rows printed: --crossing prints one per crossing,
# whatever the number of scan diameters (all but a few below W here)
t_usage $T -d 1:2:104167
t_grep '104167 diameters x 96 hematocrits is more than 10000000 rows' "$T_ERR"
t_exit 0 $T -q --law vivo1994 -d 0.5:1.1000001:104200 -x 0.45
t_grep 'scanned on 104200 diameters' "$T_OUT"
# --ht and --hd are alternatives (the last one silently won)
t_usage $T -d 20 --ht 0.3 --hd 0.3
t_grep "^hct-pries: --ht and --hd are alternatives: give one of them$" "$T_ERR"
t_usage $T -d 20 --hd 0.3 -t 0.3
t_grep "--ht and --hd are alternatives" "$T_ERR"
t_exit 0 $T -d 20 --hd 0.2 --hd 0.3
t_ok "the same option twice: the last" [ "$(rows "$T_OUT")" -eq 1 ]

# Subnormal numbers are doubles: taken (strtod's ERANGE there is no
# overflow); beyond the range of a double the message says the range
t_exit 0 $T -q -d 1e-310 --ht 0.3
t_grep '^1e-310 0\.3 ' "$T_OUT"
t_exit 0 $T -q -d 20 --hd 1e-310
t_grep '^20 [0-9.e-]+ 1e-310 1 1e-310$' "$T_OUT"
t_usage $T -d 1e400
t_grep "'1e400' is outside the range of a double \(magnitude at most 1\.797693135e\+308\)" "$T_ERR"
t_usage $T -d 1e-400
t_grep "'1e-400' is too small for a double \(nonzero magnitudes from 4\.9e-324\)" "$T_ERR"

# gnuplot's data convention: one block per diameter, two blank lines
# between blocks, every note above the column line
t_exit 0 $T -d 2.385,23.85,151.2 --ht 0.1,0.3,0.5
t_layout 3 "$T_OUT"
t_ok "9 rows" [ "$(rows "$T_OUT")" -eq 9 ]
t_grep 'warning: 1 diameters in \[2\.385' "$T_OUT"
t_exit 0 $T -d 23.85
t_layout 1 "$T_OUT"
t_ok "one diameter: no blank line" [ "$(printf '%s\n' "$T_OUT" | grep -c '^$')" -eq 0 ]
# --optimum, --reservoir, --crossing: one row per diameter, one block
t_exit 0 $T -d 2.385,23.85,151.2 -o -r 0.45
t_layout 1 "$T_OUT"
t_exit 0 $T -d 8:100:10 -x 0.45
t_layout 1 "$T_OUT"
# A diameter left out leaves no empty block: vivo1994 needs D > W
t_exit 0 $T --law vivo1994 -d 1,20,0.5,151.2 --hd 0.2385
t_layout 2 "$T_OUT"
t_grep '^# skipped: D = 0\.5 <= W = 1\.1 um: ' "$T_OUT"
t_exit 0 $T --law vivo1994 -d 20,1 --hd 0.2385
t_layout 1 "$T_OUT"

# The README's gnuplot one-liner reads the table as it is
if command -v gnuplot >/dev/null 2>&1; then
	$T -d 6,10,20,100 >"$T_TMP/q.tsv"
	t_exit 0 gnuplot -e "set terminal dumb 80 25; plot for [d in '6 10 20 100'] '$T_TMP/q.tsv' using 2:(\$1==d+0 ? \$5 : 1/0) with lines title d.' um'"
	t_grep '100 um' "$T_OUT"
	t_ok "gnuplot quiet" [ -z "$T_ERR" ]
	# index N is the N-th diameter; with lines, one curve per block
	t_exit 0 gnuplot -e "set table '$T_TMP/i2.tsv'; plot '$T_TMP/q.tsv' index 2 using 1:5 with lines"
	t_ok "index 2: 96 points" [ "$(grep -c ' i$' "$T_TMP/i2.tsv")" -eq 96 ]
	t_ok "index 2: all at D = 20" [ "$(awk '/ i$/ && $1 != 20' "$T_TMP/i2.tsv" | wc -l)" -eq 0 ]
	# gnuplot's own table breaks the curve between blocks: 4 pieces
	t_exit 0 gnuplot -e "set table '$T_TMP/all.tsv'; plot '$T_TMP/q.tsv' using 2:5 with lines"
	t_ok "4 pieces" [ "$(awk '/ i$/ { if (gap) n++; gap = 0; seen = 1 } /^$/ { gap = seen } END { print n + 1 }' "$T_TMP/all.tsv")" -eq 4 ]
fi

# The ESL law up to the largest double, as the others (W_max (D - D_off)
# overflowed above 6.9e307 and every row was NaN)
for l in vitro vivo1994 vivo2005; do
	t_exit 0 $T -q --law $l -d 6.9e307,1e308,1.7976931348623157e308 --optimum
	t_ok "$l: 3 optima at huge D" [ "$(rows "$T_OUT")" -eq 3 ]
	t_exit 0 $T -q --law $l -d 1.7976931348623157e308 --hd 0.2385
	t_grep '^1\.797693135e\+308 0\.2385 0\.2385 ' "$T_OUT"
done
# No "nan" or "inf" in any message or table of these runs
t_run $T --law vivo2005 -d 1e308 --optimum
t_ok "no nan in a message" sh -c '! printf "%s\n%s\n" "$1" "$2" | grep -qiE "nan|inf([^o]|$)"' _ "$T_OUT" "$T_ERR"

# A full disk is a failed computation
if [ -w /dev/full ]; then
	$T -d 20 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "write error exits 1" [ "$rc" -eq 1 ]
	t_grep 'write error' "$(cat "$T_TMP/err")"
fi

# the law's parameters from a [pries] section; the options win
printf '[pries]\nfahraeus = 2005\nw = 0.9\n' >"$T_TMP/p.params"
t_exit 0 $T -d 7.3 --hd 0.2385 --law vivo1994 -p "$T_TMP/p.params" -w 1.3
t_grep '^# law = vivo1994 .*fahraeus = 2005 \(Pries & Secomb 2005\), w = 1.3 um, params = ' "$T_OUT"
t_exit 0 $T -d 7.3 --hd 0.2385 --law vivo1994 -f 2005 --w 0.9
t_ok "-f/-w = the file's values" [ "$(printf '%s\n' "$T_OUT" | grep -v '^#')" = "$(hct-pries -d 7.3 --hd 0.2385 --law vivo1994 -p "$T_TMP/p.params" | grep -v '^#')" ]
t_usage $T -d 7.3 -p "$T_TMP/p.params"
t_grep 'p.params:3: \[pries\] w: unknown key' "$T_ERR"
printf '[twofluid]\ne0 = 1\n' >"$T_TMP/t.params"
t_usage $T -d 7.3 -p "$T_TMP/t.params"
t_grep 'p.params:1: \[twofluid\]: unknown section|t.params:1: \[twofluid\]: unknown section' "$T_ERR"

t_done
