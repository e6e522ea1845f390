# calibrate.sh — hct-calibrate from the shell: summary files written
# from a known slit model (hct-twofluid's own table, in lattice units
# W = 40, R = 5.4) fitted back, the parameter file read back by
# hct-twofluid, and every bad input (exit 2, the reason on stderr,
# nothing on stdout).
. "$(dirname "$0")/lib.sh"
T=hct-calibrate
D=$T_TMP

# --help and --version
t_exit 0 $T --help; t_grep '^Usage: hct-calibrate' "$T_OUT"
t_exit 0 $T --version; t_grep '^hct-calibrate [0-9]' "$T_OUT"
# built in a git tree, the version names the commit
if id=$(git -C "$(dirname "$0")" describe --always 2>/dev/null); then
	t_grep "^hct-calibrate [0-9.]+ \($id(-dirty)?\)$" "$T_OUT"
fi

# summary files of a known model: e0/R = 0.6183 (e0 = 3.33882 lattice
# units at R = 5.4), [eta] = 2.147, H_m = 0.8716, W/R = 40/5.4 = 7.407;
# errors of 1 % (Q_rbc, H_r) and 2 % (e) plus a floor, no noise
# summ DIR HT_RANGE [W] [CA] [E0]: one summary.tsv per H_t in DIR/NN/
summ() {
	mkdir -p "$1"
	hct-twofluid -g slit -d "${3:-40}" -e "${5:-3.33882}" -i 2.147 -m 0.8716 -t "$2" |
	awk -v dir="$1" -v ca="${4:-0.5}" '!/^#/ && NF {
		f = sprintf("%s/%02d.tsv", dir, ++k); q0 = 12.5
		print "# hct-lbm 0.1.0: summary of a channel run with cells" > f
		print "# W R Ht Ca nu2d Q_0 Q_rbc Q_rbc_err H_r H_r_err e e_err flags" > f
		printf "%s 5.4 %s %s 0.7 %.17g %.17g %.17g %.17g %.17g %.17g %.17g 0\n", $1, $2, ca,
			q0, $6 * q0, 0.01 * $6 * q0 + 0.01, $7, 0.01 * $7 + 0.001, $4, 0.02 * $4 + 0.02 > f
		close(f) }'
}
summ "$D/w20" 0.05:0.6:12

# the fit recovers the parameters (noise-free data: to 1e-6)
t_exit 0 $T "$D"/w20/*.tsv
FIT=$T_OUT
t_layout 1 "$FIT"
t_grep '^# Ht W_R Q_rbc Q_rbc_err Q_model r_Q H_r H_r_err H_r_model r_Hr e e_err e_model r_e used$' "$FIT"
t_ok "12 rows" [ "$(printf '%s\n' "$FIT" | grep -vc '^#')" -eq 12 ]
est() { printf '%s\n' "$1" | sed -n "s/^# estimate: $2 = \([^ ,]*\).*/\1/p"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= t * (b < 0 ? -b : b)) }'; }
t_ok "e0/R recovered" near "$(est "$FIT" 'e0\/R')" 0.6183 1e-6
t_ok "intrinsic recovered" near "$(est "$FIT" intrinsic)" 2.147 1e-6
t_ok "hmax recovered" near "$(est "$FIT" hmax)" 0.8716 1e-6
t_grep '^# estimate: e0/R = 0\.618[0-9]* \+- 0\.006[0-9]* \(\+- 0\.006[0-9]* scaled by 1: chi2/dof <= 1\), e0 = 1\.669[0-9]* \+- [0-9.]* \(\+- [0-9.]* scaled by 1: chi2/dof <= 1\) um$' "$FIT"
t_grep '^# estimate: hmax = 0\.871[0-9]* \+- 0\.00[0-9]+ \(\+- 0\.00[0-9]+ scaled by 1: chi2/dof <= 1\)$' "$FIT"
# chi2/dof <= 1 (here 0): the scaled errors are the unscaled ones
printf '%s\n' "$FIT" >"$D/w20.fit"
t_ok "scaled = unscaled at chi2/dof <= 1" awk '/^# estimate: / { n = split($0, f, " ")
	for (i = 2; i < n; i++) if (f[i] == "(+-") { k++; if (f[i + 1] != f[i - 1]) exit 1 } }
	END { exit k != 4 }' "$D/w20.fit"
t_grep '^# correlation: e0-intrinsic = -?0\.[0-9]+, e0-hmax = -?0\.[0-9]+, intrinsic-hmax = -?0\.[0-9]+$' "$FIT"
t_grep '^# chi2 = [0-9.e-]+, dof = 33, chi2/dof = [0-9.e-]+, p = 1 \(the errors above: \+- from the unscaled covariance, then times sqrt\(max\(1, chi2/dof\)\) = 1\)$' "$FIT"
t_grep '^# optimum at W/R = 7\.40741 \(W = 20 um\): H_o model 0\.36[0-9]* \+- (0\.00[0-9]+) \(\+- 0\.00[0-9]+ scaled by 1: chi2/dof <= 1; Q_rbc/Q_0 = [0-9.]+\), data 0\.36[0-9]* \+- 0\.0[0-9]+ .*a quadratic through 5 points on H_t in \[0\.25, 0\.45\]\), model - data = -?[0-9.e-]+ sigma \(-?[0-9.e-]+ with the model.s scaled error\)$' "$FIT"
t_ok "H_o: scaled = unscaled at chi2/dof <= 1" awk '/^# optimum at/ { split($0, a, "H_o model ")
	split(a[2], m, " "); k = m[4] == "(+-" && m[5] == m[3] } END { exit !k }' "$D/w20.fit"
# the residuals of noise-free data vanish; every observable used
t_ok "residuals ~ 0" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { for (i = 6; i <= 14; i += 4) if (\$i > 1e-6 || \$i < -1e-6) exit 1; if (\$15 != 7) exit 1 }'" _ "$FIT"
# provenance: each file's digest as sha256sum has it
if command -v sha256sum >/dev/null; then
	sum=$(sha256sum "$D/w20/03.tsv" | cut -d ' ' -f 1)
	t_grep "^# input: $D/w20/03.tsv sha256 $sum \\(1 row\\)$" "$FIT"
fi
# the summaries concatenated are one table, and the same fit
cat "$D"/w20/*.tsv >"$D/all.tsv"
t_exit 0 $T "$D/all.tsv"
t_grep '^# input: .*/all.tsv sha256 [0-9a-f]{64} \(12 rows\)$' "$T_OUT"
t_ok "same estimates" [ "$(printf '%s\n' "$T_OUT" | grep '^# estimate')" = "$(printf '%s\n' "$FIT" | grep '^# estimate')" ]
# data the model cannot follow: every other Q_rbc 10 % high, chi2/dof
# about 4: the scaled errors are the unscaled ones times sqrt(chi2/dof)
awk '!/^#/ { n++; if (n % 2) $7 *= 1.1 } { print }' "$D/all.tsv" >"$D/wig.tsv"
t_exit 0 $T -q "$D/wig.tsv"
WIG=$T_OUT
t_grep '^# estimate: e0/R = [0-9.]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by sqrt\(chi2/dof\)\), e0 = [0-9.]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by sqrt\(chi2/dof\)\) um$' "$WIG"
t_grep '^# estimate: intrinsic = [0-9.]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by sqrt\(chi2/dof\)\)$' "$WIG"
t_grep '^# chi2 = [0-9.]+, dof = 33, chi2/dof = 4\.[0-9]+, p = [0-9.e-]+ \(the errors above: \+- from the unscaled covariance, then times sqrt\(max\(1, chi2/dof\)\) = 2\.0[0-9]+\)$' "$WIG"
t_grep '^# optimum at W/R = 7\.40741 \(W = 20 um\): H_o model 0\.3[0-9]* \+- 0\.00[0-9]+ \(\+- 0\.00[0-9]+ scaled by sqrt\(chi2/dof\); Q_rbc/Q_0 = ' "$WIG"
t_grep '^# note: chi2/dof = 4\.[0-9]+ \(p = [0-9.e-]+\): the error bars or the model do not describe the data; the unscaled errors assume they do, the scaled ones measure the errors by the scatter$' "$WIG"
# each scaled error (4 estimates and H_o) = unscaled x sqrt(chi2/dof),
# to the printed digits (6 for the estimates, 3 for H_o)
printf '%s\n' "$WIG" >"$D/wig.fit"
t_ok "scaled = unscaled x sqrt(chi2/dof)" awk '
	/^# chi2 = / { s = sqrt($4 / $7) }
	/^# estimate: |^# optimum at/ { n = split($0, f, " ")
		for (i = 3; i < n; i++) if (f[i] == "(+-" && f[i - 2] == "+-") {
			k++; e[k] = f[i - 1]; es[k] = f[i + 1]; tol[k] = /optimum/ ? 1e-2 : 2e-4 } }
	END { if (k != 5 || !(s > 1)) exit 1
		for (j = 1; j <= k; j++) { d = es[j] / (e[j] * s) - 1
			if (d > tol[j] || -d > tol[j]) exit 1 } }' "$D/wig.fit"
# the parameter file's comments hold both
t_exit 0 $T -q "$D/wig.tsv" -o "$D/wig.params"
t_grep '^# estimate: hmax = [0-9.]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by sqrt\(chi2/dof\)\)$' "$(cat "$D/wig.params")"
t_grep '^# optimum at .*scaled by sqrt\(chi2/dof\); ' "$(cat "$D/wig.params")"
# models/study.sh OUT fit: a study's tables fitted again, nothing run
# (here the tables above as the two series of a study of R = 5.4)
mkdir -p "$D/st"
cp "$D/all.tsv" "$D/st/w20_ca0.5.tsv"
cp "$D/wig.tsv" "$D/st/w20_ca5.tsv"
printf '# series W_um Ca W L umax steps Ht (R = 5.4, strain 0, rel_err 0)\nw20_ca0.5\t20\t0.5\t40\t80\t0\t0\t0.05:0.6\nw20_ca5\t20\t5\t40\t80\t0\t0\t0.05:0.6\n' \
	>"$D/st/series.tsv"
BIN=$(dirname "$(command -v hct-calibrate)")
MODELS=$(cd "$(dirname "$0")/../../models" && pwd)
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/st" fit
t_grep "study fit: the series of .*/st/series.tsv \(R = 5.4\) fitted again" "$T_ERR"
t_grep "^w20_ca0.5 20 0.5 12 none 1\.669[0-9]* [0-9.e-]+ 2\.14[67][0-9]* [0-9.e-]+ 0\.87[0-9]* " \
	"$(cat "$D/st/optima.tsv")"
# the scaled errors, columns 21-24 after the 20 that were there before
t_grep '^# series W_um Ca runs held e0_um e0_err intrinsic intrinsic_err hmax hmax_err chi2_dof Ho_model Ho_model_err Ho_data Ho_data_err Ht_Hr045_model Ht_Hr045_data Ho_data3 Ho_data3_err e0_err_scaled intrinsic_err_scaled hmax_err_scaled Ho_model_err_scaled$' \
	"$(cat "$D/st/optima.tsv")"
t_grep '^# hct study: .*the \*_err_scaled ones the same times sqrt\(max\(1, chi2_dof\)\)' "$(cat "$D/st/optima.tsv")"
t_ok "optima.tsv: 2 rows of 24 columns" awk '!/^#/ { n++; if (NF != 24) exit 1 } END { exit n != 2 }' \
	"$D/st/optima.tsv"
t_ok "optima.tsv: scaled = unscaled at chi2/dof <= 1" awk '$1 == "w20_ca0.5" { k = 1
	if ($21 != $7 || $22 != $9 || $23 != $11 || $24 != $14 || $7 <= 0) exit 1 } END { exit !k }' \
	"$D/st/optima.tsv"
t_ok "optima.tsv: scaled = unscaled x sqrt(chi2_dof) at chi2/dof 4" awk '
	function off(a, b) { d = a / (b * sqrt($12)) - 1; return d < 0 ? -d : d }
	$1 == "w20_ca5" { k = 1; if ($12 < 3 || off($21, $7) > 2e-3 || off($22, $9) > 2e-3 ||
		off($23, $11) > 2e-3 || off($24, $14) > 1e-2) exit 1 } END { exit !k }' "$D/st/optima.tsv"
# the numbers are the fit's: e0's scaled error in um as its .fit prints it
e0s=$(sed -n 's/^# estimate: e0\/R = .*, e0 = [^ ]* +- [^ ]* (+- \([^ ]*\) scaled.*/\1/p' "$D/st/w20_ca5.fit")
t_ok "optima.tsv: e0_err_scaled '$e0s' from w20_ca5.fit" awk -v want="$e0s" \
	'$1 == "w20_ca5" { k = 1; if ($21 != want || want == "") exit 1 } END { exit !k }' \
	"$D/st/optima.tsv"
t_ok "fit: nothing run" [ ! -e "$D/st/commands" ]
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/none" fit
t_grep "none/series.tsv: no study's series table there to fit" "$T_ERR"

# the parameter file: hct-twofluid reads it back and gives the fitted
# model's Q_rbc at D = W/R x 2.7 um = 20 um
t_exit 0 $T "$D"/w20/*.tsv -o "$D/w20.params"
t_ok "same table with -o" [ "$T_OUT" = "$FIT" ]
t_grep '^\[twofluid\]$' "$(cat "$D/w20.params")"
t_grep '^geometry = slit$' "$(cat "$D/w20.params")"
t_grep '^# input: .*/w20/12.tsv sha256 [0-9a-f]{64}' "$(cat "$D/w20.params")"
t_grep '^# hct-calibrate [0-9.]+( \([0-9a-z-]+\))?: ' "$(cat "$D/w20.params")"
t_exit 0 hct-twofluid --params "$D/w20.params" -d 20 -t 0.05:0.6:12
TF=$T_OUT
t_grep 'geometry = slit, e0 = 1\.669[0-9]* um' "$TF"
t_ok "Q_rbc read back" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ && NF { print \$6 }' >\"\$3/q1\"; printf '%s\n' \"\$2\" | awk '!/^#/ { print \$5 }' >\"\$3/q2\"; paste \"\$3/q1\" \"\$3/q2\" | awk '{ d = \$1 - \$2; if (d < 0) d = -d; if (d > 1e-9 * \$2) exit 1; n++ } END { exit n != 12 }'" _ "$TF" "$FIT" "$D"
t_exit 0 hct-twofluid --params "$D/w20.params" --geometry tube -d 20 -o
t_exit 0 hct-network --law twofluid --params "$D/w20.params" --generate tree --levels 2

# runs below the optimum only: no optimum of the data, the model's still
t_exit 0 $T "$D"/w20/0[1-6].tsv
t_grep '^# optimum at W/R = 7\.40741 \(W = 20 um\): H_o model 0\.36[0-9]* \+- [0-9.]+ .*, data: none \(the largest Q_RBC/Q_0 of the data, 0\.188[0-9]*, is at the largest H_t, 0\.3: no maximum inside the range of the data\)$' "$T_OUT"

# a file name with a newline stays on its comment line
nl="$D/a
b.tsv"
cat "$D"/w20/*.tsv >"$nl"
t_exit 0 $T "$nl" -o "$D/nl.params"
t_grep '^# input: .*/a\?b.tsv sha256 ' "$T_OUT"
t_exit 0 hct-twofluid --params "$D/nl.params" -d 20 -o

# held parameters
t_exit 0 $T --fix hmax "$D"/w20/*.tsv
t_grep '^# estimate: hmax = 1 \(held\)$' "$T_OUT"
t_grep 'dof = 34' "$T_OUT"
t_grep '^# correlation: e0-intrinsic = ' "$T_OUT"
t_exit 0 $T --fix hmax=0.8716 --fix e0=0.6183 "$D"/w20/*.tsv
t_ok "intrinsic alone" near "$(est "$T_OUT" intrinsic)" 2.147 1e-6
t_ok "no correlation line for one free parameter" sh -c "! printf '%s\n' \"\$1\" | grep -q correlation" _ "$T_OUT"
t_exit 0 $T --fix e0 --radius-um 2.5 "$D"/w20/*.tsv
t_grep '^# estimate: e0/R = 0\.8 \(held\), e0 = 2 um$' "$T_OUT"
t_exit 0 $T --start e0=0.3,intrinsic=4 --start hmax=0.95 "$D"/w20/*.tsv
t_ok "same estimates from another start" [ "$(printf '%s\n' "$T_OUT" | grep '^# estimate' | cut -c1-30)" = "$(printf '%s\n' "$FIT" | grep '^# estimate' | cut -c1-30)" ]

# an estimate on its bound (no layer: e0 = 0), and flagged runs: warned
summ "$D/e0" 0.05:0.6:12 40 0.5 0
sed 's/ 0$/ 4/' "$D/e0/03.tsv" >"$D/e0/03f.tsv"
rm "$D/e0/03.tsv"
t_exit 0 $T "$D"/e0/*.tsv
t_grep '^# estimate: e0/R = [0-9.e-]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by [^)]*\), e0 = [0-9.e-]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by [^)]*\) um \(on its bound: the error is not a normal one\)$' "$T_OUT"
t_grep 'warning: e0 = [0-9.e-]+ um is on its bound' "$T_ERR"
t_grep '^# note: 1 run has nonzero flags' "$T_OUT"
t_grep 'warning: 1 run has nonzero flags' "$T_ERR"
t_exit 0 $T -q "$D"/e0/*.tsv
t_ok "no warnings with -q" [ -z "$T_ERR" ]
t_grep '^# note: 1 run has nonzero flags' "$T_OUT"
# a summary without a statistic (too few samples, or no mean flux)
sed 's/ 4$/ 5/' "$D/e0/03f.tsv" >"$D/e0/03g.tsv"
t_usage $T "$D/e0/03g.tsv" "$D"/e0/0[4-9].tsv
t_grep "error: .*/03g.tsv:3: flags = 5: too few samples for a statistic \(flag 1\); run longer, or leave this run out" "$T_ERR"
sed 's/ 4$/ 8/' "$D/e0/03f.tsv" >"$D/e0/03g.tsv"
t_usage $T "$D"/e0/0[4-9].tsv "$D/e0/03g.tsv"
t_grep "error: .*/03g.tsv:3: flags = 8: no mean flux above its error \(flag 8\)" "$T_ERR"
rm "$D/e0/03g.tsv"

# a model that does not describe the runs: chi2/dof far above 1, noted
t_exit 0 $T --fix e0=0.2 "$D"/w20/*.tsv
t_grep '^# note: chi2/dof = [0-9.e+]+ \(p = [0-9.e-]+\): the error bars or the model do not describe the data' "$T_OUT"
t_grep '^# estimate: e0/R = 0\.2 \(held\), e0 = 0\.54 um$' "$T_OUT"
t_grep '^# estimate: intrinsic = [0-9.]+ \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by sqrt\(chi2/dof\)\)$' "$T_OUT"
t_grep 'warning: chi2/dof = ' "$T_ERR"

# mixed widths and capillary numbers: refused unless allowed
summ "$D/w40" 0.1:0.5:5 80
summ "$D/ca" 0.1:0.5:5 40 5
t_exit 2 $T "$D"/w20/*.tsv "$D"/w40/*.tsv
t_grep "error: $D/w40/01.tsv:3: W/R = 14.81481481 differs from W/R = 7.407407407 of $D/w20/01.tsv:3: one fit is of one W/R, Ca and nu2d \(--allow-mixed fits them together\)" "$T_ERR"
t_ok "no stdout" [ -z "$T_OUT" ]
t_exit 0 $T --allow-mixed "$D"/w20/*.tsv "$D"/w40/*.tsv
t_grep '^# optimum at W/R = 14\.8148 \(W = 40 um\)' "$T_OUT"
t_exit 2 $T "$D"/w20/*.tsv "$D"/ca/*.tsv
t_grep "error: $D/ca/01.tsv:3: Ca = 5 differs from Ca = 0.5 of $D/w20/01.tsv:3" "$T_ERR"
t_exit 0 $T --allow-mixed "$D"/w20/*.tsv "$D"/ca/*.tsv

# ill-posed fits
t_exit 2 $T "$D/w20/01.tsv" "$D/w20/02.tsv"
t_grep 'error: 2 points for 3 free parameters' "$T_ERR"
t_exit 2 $T "$D/w20/01.tsv" "$D/w20/01.tsv" "$D/w20/01.tsv"
t_grep 'error: all 3 points are at H_t = 0.05' "$T_ERR"
t_exit 2 $T --fix hmax=0.5 "$D"/w20/*.tsv
t_grep "error: $D/w20/12.tsv:3: held hmax = 0.5 <= H_t = 0.6 of a point" "$T_ERR"
t_exit 2 $T --start hmax=1 "$D"/w20/*.tsv
t_grep 'error: start hmax = 1 must be < 1 \(hold it to use 1\)' "$T_ERR"
t_exit 2 $T --start e0=4 "$D"/w20/*.tsv
t_grep 'error: start e0/R = 4 >= W/\(2R\) = 3.7037' "$T_ERR"
# a fit that does not converge: exit 1
t_exit 1 $T --maxiter 1 --start intrinsic=8 "$D"/w20/*.tsv
t_grep 'error: the fit did not converge within 1 iterations' "$T_ERR"
t_ok "no stdout" [ -z "$T_OUT" ]

# a real summary of hct-lbm (a short run with cells) is read by its
# column names: the row is its H_t, W/R, Q_rbc/Q_0, H_r and e/R; with all
# three held the fit is the chi2 of the given model
cat >"$D/tiny.scene" <<EOF
[lattice]
W = 30
L = 60
tau = 1
[drive]
umax = 0.004
[run]
steps = 400
sample = 10
[cells]
ht = 0.3
R = 4
nu2d = 0.7
seed = 1
[membrane]
Ca = 0.9
stretching = inextensible
[interaction]
range = 1
[output]
vtk = 0
EOF
t_exit 0 hct-lbm "$D/tiny.scene" -q -o "$D/tiny"
t_exit 0 $T -q --fix e0 --fix intrinsic --fix hmax "$D/tiny/summary.tsv"
t_grep 'chi2 = [0-9.e+-]+, dof = 3, ' "$T_OUT"
want=$(awk '/^# W L / { for (i = 2; i <= NF; i++) c[$i] = i - 1; next }
	!/^#/ { printf "%.10g %.10g %.10g %.10g %.10g", $c["Ht"], $c["W"] / $c["R"],
		$c["Q_rbc"] / $c["Q_0"], $c["H_r"], $c["e"] / $c["R"] }' "$D/tiny/summary.tsv")
got=$(printf '%s\n' "$T_OUT" | awk '!/^#/ { printf "%s %s %s %s %s", $1, $2, $3, $7, $11 }')
t_ok "the summary's row as a point: '$got' = '$want'" [ "$got" = "$want" ]

# bad files
t_exit 2 $T "$D/none.tsv"
t_grep "error: $D/none.tsv: cannot open" "$T_ERR"
t_exit 2 $T "$D"
t_grep "error: $D: read error" "$T_ERR"
hct-lbm "$(dirname "$0")/../../models/poiseuille.scene" -s run.steps=10 -q -o "$D/nocells" >"$D/nocells.tsv" 2>/dev/null
t_exit 2 $T "$D/nocells.tsv"
t_grep "error: $D/nocells.tsv: no column Ht: not a summary of an hct-lbm run with cells" "$T_ERR"
sed 's/^40 5.4 0.15 /40 5.4 nan /' "$D/w20/03.tsv" >"$D/nan.tsv"
t_exit 2 $T "$D/nan.tsv"
t_grep "error: $D/nan.tsv:3: column Ht: 'nan' is not a number" "$T_ERR"
sed 's/^40 5.4 /40 0 /' "$D/w20/03.tsv" >"$D/r0.tsv"
t_exit 2 $T "$D"/w20/0[12].tsv "$D/r0.tsv"
t_grep "error: $D/r0.tsv:3: R = 0 must be positive" "$T_ERR"
awk '!/^#/ { $10 = 0 } { print }' "$D/w20/03.tsv" >"$D/err0.tsv"
t_exit 2 $T "$D"/w20/0[1245].tsv "$D/err0.tsv"
t_grep "error: $D/err0.tsv:3: H_t = 0.15: the error of H_r is 0: it must be finite and positive" "$T_ERR"
printf '# a b\n1 2\n# a c\n3 4\n' >"$D/cols.tsv"
t_exit 2 $T "$D/cols.tsv"
t_grep "error: $D/cols.tsv:3: the column line differs from the first one \(line 1\)" "$T_ERR"

# bad usage
t_usage $T
t_grep 'no input file' "$T_ERR"
t_usage $T --bogus x
t_grep "unknown option '--bogus'" "$T_ERR"
t_usage $T --fix e1 "$D/all.tsv"
t_grep "fix: 'e1' is not e0, intrinsic or hmax" "$T_ERR"
t_usage $T --fix hmax=x "$D/all.tsv"
t_grep "fix: hmax: 'x' is not a number" "$T_ERR"
t_usage $T --start e0 "$D/all.tsv"
t_grep "start: 'e0' needs a value" "$T_ERR"
t_usage $T --start e0=0.5, "$D/all.tsv"
t_usage $T --radius-um 0 "$D/all.tsv"
t_grep 'radius-um' "$T_ERR"
t_usage $T --window 0 "$D/all.tsv"
t_usage $T --maxiter 0 "$D/all.tsv"
t_usage $T --tol 1 "$D/all.tsv"
t_usage $T -o

# write failures: exit 1, nothing on stdout
t_exit 1 $T "$D/all.tsv" -o "$D/no/such/dir.params"
t_grep "error: $D/no/such/dir.params: cannot create" "$T_ERR"
t_ok "no stdout" [ -z "$T_OUT" ]
if [ -w /dev/full ]; then
	t_exit 1 sh -c "$T '$D/all.tsv' >/dev/full"
	t_grep 'write error' "$T_ERR"
fi

t_done
