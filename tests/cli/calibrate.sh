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
t_grep '^# series W_um Ca runs held e0_um e0_err intrinsic intrinsic_err hmax hmax_err chi2_dof Ho_model Ho_model_err Ho_data Ho_data_err Ht_Hr045_model Ht_Hr045_data Ho_data3 Ho_data3_err e0_err_scaled intrinsic_err_scaled hmax_err_scaled Ho_model_err_scaled n_R e0_bound$' \
	"$(cat "$D/st/optima.tsv")"
t_grep '^# hct study: .*the \*_err_scaled ones the same times sqrt\(max\(1, chi2_dof\)\)' "$(cat "$D/st/optima.tsv")"
t_ok "optima.tsv: 2 rows of 26 columns, n_R 1, e0 inside" awk '!/^#/ { n++; if (NF != 26 || $25 != 1 || $26 != 0) exit 1 } END { exit n != 2 }' \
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
t_ok "fit: nothing run, no runs/" sh -c '[ ! -e "$1" ] && [ ! -e "$2" ]' _ "$D/st/commands" "$D/st/runs"
t_ok "fit: no empty .fit.err left" [ ! -e "$D/st/w20_ca0.5.fit.err" ]
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/none" fit
t_grep "none/series.tsv: no study's series table there to fit" "$T_ERR"
# a fit whose e0 ends on its bound W/2 (the R = 12, Ca 90 series of
# data/study, [eta] held): e0_bound 1
mkdir -p "$D/stb"
cp "$(dirname "$0")/../../data/study/R12/w20_ca90.tsv" "$D/stb/"
printf '# series W_um Ca W L umax steps Ht (R = 12, strain 250, rel_err 0.02)\nw20_ca90\t20\t90\t89\t204\t0.004005\t2777778\t0.2:0.6\n' \
	>"$D/stb/series.tsv"
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/stb" fit
t_grep 'e0 = 10\.0125 .* \(on its bound' "$(cat "$D/stb/w20_ca90.fit")"
t_ok "optima.tsv: e0_bound 1, intrinsic held" awk '!/^#/ { n++; if ($26 != 1 || $5 != "intrinsic") exit 1 } END { exit n != 1 }' \
	"$D/stb/optima.tsv"
t_grep 'w20_ca90: fit not made, so --fix intrinsic: hct-calibrate: error: ' "$(cat "$D/stb/study.log")"
# a sweep's rows in the order its runs were asked for (the 80 um series
# of data/study: 0.3, 0.4, 0.2, 0.5, ...): the H_t at H_r = 0.45 is
# interpolated between the neighbours in H_t, 0.4 and 0.45 (0.442366),
# not between the first rows whose H_r straddle 0.45 (0.2 and 0.5,
# 0.438633 before the rows were sorted)
mkdir -p "$D/stu"
cp "$(dirname "$0")/../../data/study/w80_ca0.9.tsv" "$D/stu/"
grep -v '^w[0-9]' "$(dirname "$0")/../../data/study/series.tsv" >"$D/stu/series.tsv"
grep '^w80_ca0.9' "$(dirname "$0")/../../data/study/series.tsv" >>"$D/stu/series.tsv"
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/stu" fit
t_ok "optima.tsv: unsorted rows, Ht_Hr045_data 0.442366" awk '!/^#/ { n++; if ($18 != 0.442366) exit 1 } END { exit n != 1 }' \
	"$D/stu/optima.tsv"
# data/study/full-strain: its tables are what its commands make of the
# study's (the runs the 2 % stop ended early replaced by their
# continuations), and join.sh refuses a short run left without one
FS=$(cd "$(dirname "$0")/../../data/study/full-strain" && pwd)
mkdir -p "$D/fs/full-strain"
cp -R "$FS/../"*.tsv "$FS/../stop-continued" "$FS/../w40-continued" "$FS/../w80-continued" "$FS/../w10-1000" "$D/fs/"
cp "$FS/join.sh" "$FS/ca9-0.4.tsv" "$D/fs/full-strain/"
t_exit 0 sh -c 'cd "$1" && sed -n "/^cp /,\$p" "$2" | bash' _ "$D/fs/full-strain" "$FS/commands"
for f in "$FS"/w*.tsv; do
	t_ok "full-strain/${f##*/}: made by its commands" cmp -s "$f" "$D/fs/full-strain/${f##*/}"
done
# and the resolution study's (R8/, R12/, R16/, resolution/) with its
# reruns at the full strain
cp -R "$FS/../R8" "$FS/../R12" "$FS/../R16" "$FS/../resolution" "$D/fs/"
cp "$FS/reruns.tsv" "$FS/reruns-ht0.6.tsv" "$D/fs/full-strain/"
t_exit 0 sh -c 'cd "$1" && awk "/^for /{on=1} /^# fits/{exit} on" "$2" | bash' _ "$D/fs/full-strain" "$FS/commands.resolution"
for f in "$FS"/R*/w*.tsv "$FS"/resolution/R*/w*.tsv "$FS"/resolution/ht0.6/w*.tsv; do
	g=${f#"$FS"/}
	t_ok "full-strain/$g: made by its commands" cmp -s "$f" "$D/fs/full-strain/$g"
done
t_exit 2 bash "$FS/join.sh" "$FS/../w40_ca0.9.tsv" "$FS/../stop-continued/continued.tsv"
t_grep "join.sh: .*w40_ca0.9.tsv: the run at H_t 0.299841 covered 167.8 strain, fewer than 240, and no continued table has it" "$T_ERR"
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/fs/full-strain" fit
t_ok "full-strain: optima.tsv as shipped (the fits' numbers)" sh -c 'diff -q "$1" "$2" >/dev/null' _ "$FS/optima.tsv" "$D/fs/full-strain/optima.tsv"
# a plug core (the 40 um limit through R = 6, 8 of data/study): free,
# [eta] has an error of 1e9 times its value, refused; held, the fit is made
XT=$(dirname "$0")/../../data/study/extrapolated/w40_ca0.9.tsv
t_exit 2 $T "$XT"
t_grep 'error: the data do not determine intrinsic: its standard error [0-9.e+]+ is more than 10 times its size [0-9.]+ \(the residuals hardly depend on it at intrinsic = [0-9.]+\); hold it fixed$' "$T_ERR"
t_ok "no stdout" [ -z "$T_OUT" ]
t_exit 0 $T -q --fix intrinsic "$XT"
t_grep '^# estimate: intrinsic = 2\.5 \(held\)$' "$T_OUT"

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
# (one run at R = 5.4, 10.8 and 16.2, one W/R)
for k in 2 3; do awk -v k=$k '!/^#/ { $1 *= k; $2 *= k } { print }' "$D/w20/01.tsv" >"$D/01x$k.tsv"; done
t_exit 2 $T "$D/w20/01.tsv" "$D/01x2.tsv" "$D/01x3.tsv"
t_grep 'error: all 3 points are at H_t = 0.05' "$T_ERR"
# the same run twice would count twice: a file given twice, a run in two
# tables, an extrapolated table twice (as --extrapolate refuses two runs
# at one R and asked H_t); runs at one R and H_t of other channels are
# fitted (--allow-mixed above)
t_usage $T "$D"/w20/*.tsv "$D/w20/07.tsv"
t_grep "error: $D/w20/07.tsv:3 and $D/w20/07.tsv:3: two runs at R = 5.4 and H_t = 0.35 of one channel, counted twice \\(the same run given twice\\? to average repeated runs, join them into one first\\)$" "$T_ERR"
t_usage $T "$D/all.tsv" "$D/w20/12.tsv"
t_grep "error: $D/all.tsv:36 and $D/w20/12.tsv:3: two runs at R = 5.4 and H_t = 0.6 of one channel, counted twice" "$T_ERR"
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
t_grep "error: $D/err0.tsv:3: H_r_err = 0 must be positive \\(an error bar\\)$" "$T_ERR"
# what no run can have measured, named by file, line and column: the
# runs' columns are W R Ht Ca nu2d Q_0 Q_rbc Q_rbc_err H_r H_r_err e e_err
# flags; fbad COL VALUE MESSAGE: column COL of 03.tsv set to VALUE
fbad() {
	awk -v c="$1" -v v="$2" '!/^#/ { $c = v } { print }' "$D/w20/03.tsv" >"$D/bad.tsv"
	t_usage $T "$D"/w20/0[1245].tsv "$D/bad.tsv"
	t_grep "error: $D/bad.tsv:3: $3\$" "$T_ERR"
}
fbad 9 1.5 'H_r = 1.5 is outside \[0, 1\] \(a hematocrit\)'
fbad 9 -0.01 'H_r = -0.01 is outside \[0, 1\] \(a hematocrit\)'
fbad 11 -0.3 'e = -0.3 is outside \[0, 20\] \(a layer at each wall, 0 to W/2\)'
fbad 11 20.5 'e = 20.5 is outside \[0, 20\] \(a layer at each wall, 0 to W/2\)'
fbad 7 -0.02 'Q_rbc = -0.02 must not be negative \(a flux down the channel\)'
fbad 8 -0.1 'Q_rbc_err = -0.1 must be positive \(an error bar\)'
fbad 10 -0.001 'H_r_err = -0.001 must be positive \(an error bar\)'
fbad 12 -0.02 'e_err = -0.02 must be positive \(an error bar\)'
fbad 4 -0.5 'Ca = -0.5 must be positive'
fbad 4 0 'Ca = 0 must be positive'
fbad 5 0 'nu2d = 0 is outside \(0, 1\] \(a reduced area\)'
fbad 5 1.2 'nu2d = 1.2 is outside \(0, 1\] \(a reduced area\)'
fbad 6 -12.5 'Q_0 = -12.5 must be positive'
fbad 1 0 'W = 0 must be positive'
# flags: a sum of hct-lbm's 1, 2, 4, 8; 2 + 4 is fitted (with a warning)
for fl in -1 2.5 16 32; do
	fbad 13 $fl "flags = $fl is not a sum of hct-lbm's flags 1, 2, 4 and 8 \\(an integer in 0\\.\\.15\\)"
done
awk '!/^#/ { $13 = 6 } { print }' "$D/w20/03.tsv" >"$D/bad.tsv"
t_exit 0 $T "$D"/w20/0[1245].tsv "$D"/w20/0[6-9].tsv "$D/bad.tsv"
t_grep 'warning: 1 run has nonzero flags' "$T_ERR"
awk '!/^#/ { $9 = 1; $11 = 0 } { print }' "$D/w20/03.tsv" >"$D/bad.tsv"
t_exit 0 $T --fix hmax "$D"/w20/0[1245].tsv "$D"/w20/0[6-9].tsv "$D/bad.tsv"
t_ok "H_r = 1, e = 0 are admissible: the run is fitted, all three observables used" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ && NF && \$7 == 1 && \$11 == 0 { k++; if (\$15 != 7) bad = 1 } END { exit bad || k != 1 }'" _ "$T_OUT"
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

# --extrapolate: runs at several R extrapolated per asked H_t to
# R -> infinity by y = y_inf + a/R, into rows at R = 1 that the fit reads.
# The real tables of data/study/resolution: Q_rbc/Q_0 at R = 6, 8, 12;
# the expected values from the closed form of the weighted line
# (uncentred normal equations, computed apart from the tool in double
# precision), to the digits the table prints
RES=$(cd "$(dirname "$0")/../../data/study/resolution" && pwd)
t_exit 0 $T --extrapolate "$RES/R6/w20_ca0.9.tsv" "$RES/R8/w20_ca0.9.tsv" \
	"$RES/R12/w20_ca0.9.tsv" "$RES/ht0.6/w20_ca0.9.tsv"
EX=$T_OUT
printf '%s\n' "$EX" >"$D/ex.tsv"
# (t_layout takes no digits in column names: Q_0, *_chi2) every comment
# before the rows, the last one the column line
t_ok "layout: comments, the column line, rows" awk '/^#/ { if (rows) exit 1; last = $0; next }
	{ if (!rows++ && last !~ /^# Ht R W /) exit 1 } END { exit !rows }' "$D/ex.tsv"
t_grep '^# Ht R W Q_0 Q_rbc Q_rbc_err H_r H_r_err e e_err eta_app eta_app_err Ca nu2d flags cells_ht n_R R_min R_max Ht_spread Q_rbc_slope Q_rbc_chi2 H_r_slope H_r_chi2 e_slope e_chi2 Q_T Q_T_err Q_T_slope Q_T_chi2$' "$EX"
t_grep '^# hct-calibrate [0-9.]+( \([0-9a-z-]+\))?: hct-lbm runs extrapolated to infinite resolution \(--extrapolate\), 21 runs, one row per asked H_t$' "$EX"
t_grep "^# input: $RES/R8/w20_ca0.9.tsv sha256 [0-9a-f]{64} \\(6 rows\\)$" "$EX"
t_grep "^# input: $RES/ht0.6/w20_ca0.9.tsv sha256 [0-9a-f]{64} \\(3 rows; no column cells_ht: the asked H_t is Ht rounded to 0.01, checked against N_cells\\)$" "$EX"
t_grep '^# law: y = y_inf \+ a/R for y = Q_rbc/Q_0, H_r, e/R and Q_T/Q_0, .*chi2 with n_R - 2 dof' "$EX"
t_grep '^# channel: W/R = 7\.416666667 of the finest R = 12 .*Ca = 0\.9, nu2d = 0\.7$' "$EX"
t_ok "7 rows at H_t 0.2 .. 0.6" [ "$(printf '%s\n' "$EX" | awk '!/^#/ { printf "%s ", $1 }')" = "0.2 0.3 0.35 0.4 0.45 0.5 0.6 " ]
# ROW HT COL WANT: column COL of the row at HT is WANT to 1e-9 relative
xcol() { printf '%s\n' "$EX" | awk -v h="$1" -v c="$2" -v w="$3" '!/^#/ && $1 == h { k = 1
	d = $c - w; if (d < 0) d = -d; if (!(d <= 1e-9 * (w < 0 ? -w : w))) exit 1 } END { exit !k }'; }
t_ok "Q_inf at 0.2 = 0.2620298126" xcol 0.2 5 0.2620298126
t_ok "its error 0.00950909044" xcol 0.2 6 0.00950909044
t_ok "its slope -0.2289289393" xcol 0.2 21 -0.2289289393
t_ok "its chi2 1.945980036" xcol 0.2 22 1.945980036
t_ok "Q_inf at 0.6 = 0.2885192427 (ht0.6/w20_ca0.9.tsv)" xcol 0.6 5 0.2885192427
t_ok "its error 0.003586249211" xcol 0.6 6 0.003586249211
t_ok "Q_inf at 0.5 = 0.3724280357" xcol 0.5 5 0.3724280357
t_ok "0.6: n_R 3, R 6..12, spread 0.5989267548 - 0.5969919975" sh -c "printf '%s\n' \"\$1\" | awk '\$1 == 0.6 { k = 1; if (\$2 != 1 || \$3 != 7.416666667 || \$4 != 1 || \$16 != 0.6 || \$17 != 3 || \$18 != 6 || \$19 != 12 || \$20 != 0.0019347573 || \$15 != 6) exit 1 } END { exit !k }'" _ "$EX"
# e/R: e at R = 6, 8, 12 over R, H_r as it is: the 0.2 row
t_ok "e/R at 0.2" xcol 0.2 9 2.79874749
t_ok "H_r at 0.2" xcol 0.2 7 0.2711599402
# the total flux Q_T/Q_0 = 1/eta_app, from eta_app +- err as
# 1/eta_app +- err/eta_app^2 (a viscosity extrapolated as it is would go
# negative at 0.6: 6.98, 4.71, 3.36 at R = 6, 8, 12), and eta_app = 1/Q_T
t_ok "Q_T at 0.6" xcol 0.6 27 0.4515775203
t_ok "its error" xcol 0.6 28 0.005350958706
t_ok "its slope" xcol 0.6 29 -1.852543197
t_ok "its chi2" xcol 0.6 30 0.6516848124
t_ok "eta_app at 0.6 = 1/Q_T" xcol 0.6 11 2.214459212
t_ok "its error Q_T_err/Q_T^2" xcol 0.6 12 0.02624018971
t_ok "eta_app at 0.2" xcol 0.2 11 1.03692864
# where the law fails (e/R at 0.6: p < 0.01), noted and warned
t_grep '^# note: the 1/R law fails for e/R at asked H_t = 0\.6: chi2 = 26\.24 with 1 dof \(p = 3\.01e-07\)$' "$EX"
t_ok "one note" [ "$(printf '%s\n' "$EX" | grep -c '^# note:')" = 1 ]
t_grep 'warning: the 1/R law fails \(chi2 with p < 0\.01\): e/R at asked H_t = 0\.6' "$T_ERR"
# four or more resolutions (the study's Ca 90 at R = 6, 8, 12, 16): where
# the law fails, from which R on it holds
SD=$(cd "$(dirname "$0")/../../data/study" && pwd)
t_exit 0 $T -q --extrapolate "$SD/w20_ca90.tsv" "$SD/ht0.6/w20_ca90.tsv" "$SD/R8/w20_ca90.tsv" \
	"$SD/R12/w20_ca90.tsv" "$SD/R16/w20_ca90.tsv"
t_grep '^# note: the 1/R law fails for Q_rbc/Q_0 at asked H_t = 0\.3: chi2 = 38\.09 with 2 dof \(p = 5\.35e-09\); from R = 8 on it holds \(chi2 = 1\.319 with 1 dof, 3 resolutions\)$' "$T_OUT"
t_grep '^# note: the 1/R law fails for e/R at asked H_t = 0\.6: chi2 = 20\.28 with 2 dof \(p = 3\.94e-05\); it fails from every R that leaves three resolutions too$' "$T_OUT"
# the warning counts the asked H_t, then the notes: at Ca 3 through R = 6,
# 8, 12, 16 the law fails at 4 of the 7 asked H_t, for 13 (observable, H_t)
t_exit 0 $T --extrapolate "$SD/w20_ca3.tsv" "$SD/R8/w20_ca3.tsv" "$SD/R12/w20_ca3.tsv" \
	"$SD/R16/w20_ca3.tsv"
t_grep 'warning: the 1/R law fails \(chi2 with p < 0\.01\) at 4 asked H_t in \[0\.3, 0\.5\] \(13 notes\), each named in a comment of the table; the first: Q_rbc/Q_0 at asked H_t = 0\.3: chi2 = ' "$T_ERR"
t_ok "13 notes at 4 of 7 asked H_t" [ "$(printf '%s\n' "$T_OUT" | grep -c '^# note: the 1/R law fails')/$(printf '%s\n' "$T_OUT" | sed -n 's/^# note: the 1\/R law fails for .* at asked H_t = \([0-9.]*\):.*/\1/p' | sort -u | wc -l)/$(printf '%s\n' "$T_OUT" | grep -vc '^#')" = 13/4/7 ]
t_ok "without R = 6: Q_rbc at 0.3 as from R = 8 on" [ "$($T -q --extrapolate "$SD/R8/w20_ca90.tsv" "$SD/R12/w20_ca90.tsv" "$SD/R16/w20_ca90.tsv" | awk '!/^#/ && $1 == 0.3 { print $22 }')" = 1.31914561 ]
# --scale-errors: each limit's error times sqrt(max(1, chi2)) of its own
# line (1 dof here), eta_app's from the scaled Q_T's; nothing else moves
t_exit 0 $T --extrapolate --scale-errors "$RES/R6/w20_ca0.9.tsv" "$RES/R8/w20_ca0.9.tsv" \
	"$RES/R12/w20_ca0.9.tsv" "$RES/ht0.6/w20_ca0.9.tsv"
printf '%s\n' "$T_OUT" >"$D/exs.tsv"
t_grep '^# law: .*covariance scaled by sqrt\(max\(1, chi2/dof\)\) of its observable and H_t \(--scale-errors\)' "$T_OUT"
t_ok "scaled errors: err x sqrt(max(1, chi2)), the rest the same" awk '
	function off(a, b) { d = a - b; if (d < 0) d = -d; return d > 2e-9 * (b < 0 ? -b : b) }
	function s(c) { return c > 1 ? sqrt(c) : 1 }
	/^#/ { next } NR == FNR { for (i = 1; i <= NF; i++) u[FNR, i] = $i; next }
	{ n++; scaled += $22 > 1
	  for (i = 1; i <= NF; i++)
		if (i != 6 && i != 8 && i != 10 && i != 12 && i != 28 && $i != u[FNR, i]) exit 1
	  if (off($6, u[FNR, 6] * s($22)) || off($8, u[FNR, 8] * s($24)) ||
	      off($10, u[FNR, 10] * s($26)) || off($28, u[FNR, 28] * s($30)) ||
	      off($12, $28 / ($27 * $27))) exit 1 }
	END { exit !(n == 7 && scaled >= 2) }' "$D/ex.tsv" "$D/exs.tsv"
t_usage $T --scale-errors "$RES/R6/w20_ca0.9.tsv"
t_grep -- '--scale-errors is an option of --extrapolate' "$T_ERR"
t_exit 0 $T -q --extrapolate "$RES/R6/w20_ca0.9.tsv" "$RES/R8/w20_ca0.9.tsv" \
	"$RES/R12/w20_ca0.9.tsv" "$RES/ht0.6/w20_ca0.9.tsv"
t_ok "no warnings with -q" [ -z "$T_ERR" ]
t_ok "the same table with -q" [ "$T_OUT" = "$EX" ]
# the fit reads it back: the rows' H_t and Q_rbc/Q_0 are the table's, and
# an optimum at the extrapolated W/R (20.025 um at 2.7 um)
t_exit 0 $T -q --fix intrinsic "$D/ex.tsv"
t_grep '^# estimate: e0/R = [0-9.]+ \+- ' "$T_OUT"
t_grep '^# optimum at W/R = 7\.41667 \(W = 20\.025 um\): H_o model 0\.[0-9]+ ' "$T_OUT"
t_grep "^# input: $D/ex.tsv sha256 [0-9a-f]{64} \\(7 rows\\)$" "$T_OUT"
t_ok "the fit's rows are the extrapolated ones" [ "$(printf '%s\n' "$T_OUT" | awk '!/^#/ { print $1, $2, $3, $4 }')" = "$(printf '%s\n' "$EX" | awk '!/^#/ { print $1, $3, $5, $6 }')" ]
t_usage $T -q --fix intrinsic "$D/ex.tsv" "$D/ex.tsv"
t_grep "error: $D/ex.tsv:[0-9]+ and $D/ex.tsv:[0-9]+: two runs at R = 1 and H_t = 0.2 of one channel, counted twice" "$T_ERR"

# runs of a known slit model (e0/R = 0.6183, [eta] = 2.147, H_m = 0.8716,
# W/R = 40/5.4) at R = 5.4, 8.1, 10.8 (W = 40, 60, 80), each observable
# off by an exact c/R: the extrapolation takes the offsets off and the
# fit recovers the model to 1e-6
# xsumm R DIR: one table of 12 runs at R in DIR/R.tsv
xsumm() {
	mkdir -p "$2"
	hct-twofluid -g slit -d 40 -e 3.33882 -i 2.147 -m 0.8716 -t 0.05:0.6:12 |
	awk -v r="$1" '!/^#/ && NF { if (!k++) {
		print "# hct-lbm 0.1.0 (test): 12 runs collected, one row each (--collect)"
		print "# W L R Ht Ca nu2d Q_0 Q_rbc Q_rbc_err H_r H_r_err e e_err eta_app eta_app_err N_cells flags cells_ht" }
		q0 = 12.5; w = 40 * r / 5.4; l = 2 * w; er = $4 / 5.4
		q = $6 + 0.21 / r; h = $7 - 0.13 / r; e = er - 0.7 / r; eta = 1 / (1 / (1 + 2 * $2) + 0.09 / r)
		printf "%.17g %.17g %s %s 0.5 0.7 %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.0f 0 %s\n",
			w, l, r, $2, q0, q * q0, (0.01 * q + 0.001) * q0, h, 0.01 * h + 0.001,
			e * r, (0.02 * e + 0.005) * r, eta, 0.01 * eta, $2 * l * w / (3.141592653589793 * r * r), $2 }' \
		>"$2/$1.tsv"
}
for r in 5.4 8.1 10.8; do xsumm $r "$D/x"; done
t_exit 0 $T --extrapolate "$D/x/5.4.tsv" "$D/x/8.1.tsv" "$D/x/10.8.tsv"
t_ok "no warnings" [ -z "$T_ERR" ]
printf '%s\n' "$T_OUT" >"$D/x.ext"
t_ok "12 rows at R = 1, Q_0 = 1, W = 40/5.4, 3 R each" awk '!/^#/ { n++; if ($2 != 1 || $4 != 1 || $3 != 7.407407407 || $17 != 3 || $18 != 5.4 || $19 != 10.8 || $20 != 0) exit 1 } END { exit n != 12 }' "$D/x.ext"
t_ok "the offsets' slopes: 0.21, -0.13, -0.7, 0.09 (of Q_T/Q_0)" awk '!/^#/ { if ($21 - 0.21 > 1e-8 || 0.21 - $21 > 1e-8 || $23 + 0.13 > 1e-8 || -0.13 - $23 > 1e-8 || $25 + 0.7 > 1e-8 || -0.7 - $25 > 1e-8 || $29 - 0.09 > 1e-8 || 0.09 - $29 > 1e-8) exit 1 }' "$D/x.ext"
t_ok "eta_app limit 1 + 2 H_t, Q_T its inverse" awk '!/^#/ { d = $11 - 1 - 2 * $1; if (d > 1e-8 || -d > 1e-8 || $27 * $11 - 1 > 1e-9 || 1 - $27 * $11 > 1e-9) exit 1 }' "$D/x.ext"
t_exit 0 $T "$D/x.ext"
t_ok "e0/R from the extrapolation" near "$(est "$T_OUT" 'e0\/R')" 0.6183 1e-6
t_ok "intrinsic from the extrapolation" near "$(est "$T_OUT" intrinsic)" 2.147 1e-6
t_ok "hmax from the extrapolation" near "$(est "$T_OUT" hmax)" 0.8716 1e-6
t_grep '^# optimum at W/R = 7\.40741 \(W = 20 um\): H_o model 0\.36' "$T_OUT"
# e0 in um: e0/R times --radius-um
t_exit 0 $T -R 2.5 "$D/x.ext"
t_grep '^# estimate: e0/R = 0\.6183[0-9]* \+- [0-9.e-]+ \(\+- [0-9.e-]+ scaled by 1: chi2/dof <= 1\), e0 = 1\.5457[45][0-9]* \+- ' "$T_OUT"
# rows of any R in any file: the same table from the runs shuffled
cat "$D/x/10.8.tsv" >"$D/x/mix1.tsv"
awk 'NR <= 2 || NR % 2' "$D/x/8.1.tsv" >>"$D/x/mix1.tsv"
awk 'NR <= 2 || !(NR % 2)' "$D/x/8.1.tsv" >"$D/x/mix2.tsv"
cat "$D/x/5.4.tsv" >>"$D/x/mix2.tsv"
t_exit 0 $T --extrapolate "$D/x/mix2.tsv" "$D/x/mix1.tsv"
# (the chi2 of exact data, ~1e-29, are rounding and depend on the order)
nochi() { awk '!/^#/ { for (i = 1; i <= 30; i++) if (i != 22 && i != 24 && i != 26 && i != 30) printf "%s ", $i; print "" }'; }
t_ok "same rows from shuffled files" [ "$(printf '%s\n' "$T_OUT" | nochi)" = "$(nochi <"$D/x.ext")" ]
# models/study.sh OUT extrapolate DIR1 DIR2...: the series of DIR1 with
# tables in other DIRs extrapolated, then fitted; one in DIR1 alone is
# logged and left out
for r in 5.4 8.1 10.8; do mkdir -p "$D/xs$r"; cp "$D/x/$r.tsv" "$D/xs$r/w20_ca0.5.tsv"; done
cp "$D/x/5.4.tsv" "$D/xs5.4/w20_ca7.tsv"
printf '# series W_um Ca W L umax steps Ht (R = 5.4, strain 0, rel_err 0)\nw20_ca0.5\t20\t0.5\t40\t80\t0\t0\t0.05:0.6\nw20_ca7\t20\t7\t40\t80\t0\t0\t0.05:0.6\n' \
	>"$D/xs5.4/series.tsv"
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/xst" extrapolate "$D/xs5.4" "$D/xs8.1" "$D/xs10.8"
t_grep "study extrapolate: 1 series of $D/xs5.4/series.tsv extrapolated in 1/R from the tables in $D/xs5.4 $D/xs8.1 $D/xs10.8" "$T_ERR"
t_grep "w20_ca7: a table in 1 of the directories, not extrapolated" "$(cat "$D/xst/study.log")"
t_grep '^# series W_um Ca W L umax steps Ht \(R = 1, extrapolated in 1/R from ' "$(cat "$D/xst/series.tsv")"
t_ok "series.tsv: the one series at W = W/R" [ "$(grep -v '^#' "$D/xst/series.tsv" | cut -f1-4)" = "$(printf 'w20_ca0.5\t20\t0.5\t7.407407407')" ]
t_ok "its table is the extrapolation" [ "$(nochi <"$D/xst/w20_ca0.5.tsv")" = "$(nochi <"$D/x.ext")" ]
t_grep '^# law: .*\(--scale-errors\)' "$(cat "$D/xst/w20_ca0.5.tsv")"
# the known model again: e0 = 0.6183 R = 1.66941 um, 12 runs, none held
t_grep "^w20_ca0.5 20 0.5 12 none 1\.6694[0-9]* [0-9.e-]+ 2\.147[0-9]* [0-9.e-]+ 0\.8716[0-9]* " \
	"$(cat "$D/xst/optima.tsv")"
t_ok "n_R 3: every H_t through the three resolutions" awk '!/^#/ { n++; if ($25 != 3) exit 1 } END { exit n != 1 }' \
	"$D/xst/optima.tsv"
t_ok "nothing run, no runs/" sh -c '[ ! -e "$1" ] && [ ! -e "$2" ]' _ "$D/xst/commands" "$D/xst/runs"
# STUDY_R is the plan's: the extrapolated rows stay at R = 1
t_exit 0 env HCT_BIN="$BIN" STUDY_R=8 bash "$MODELS/study.sh" "$D/xst3" extrapolate "$D/xs5.4" "$D/xs8.1" "$D/xs10.8"
t_ok "the same optima with STUDY_R=8" [ "$(grep -v '^#' "$D/xst3/optima.tsv")" = "$(grep -v '^#' "$D/xst/optima.tsv")" ]
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/xst2" extrapolate "$D/xs5.4"
t_grep 'usage: study.sh OUT' "$T_ERR"
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/xst2" extrapolate "$D/xs8.1" "$D/xs5.4"
t_grep "xs8.1/series.tsv: no study's series table there to extrapolate" "$T_ERR"
# an H_t at two of the three resolutions: the series' n_R is 2
grep -v ' 0\.6$' "$D/x/10.8.tsv" >"$D/xs10.8/w20_ca0.5.tsv"
t_exit 0 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/xst4" extrapolate "$D/xs5.4" "$D/xs8.1" "$D/xs10.8"
t_ok "n_R 2: the fewest of the series' H_t" awk '!/^#/ { n++; if ($25 != 2) exit 1 } END { exit n != 1 }' \
	"$D/xst4/optima.tsv"
rm "$D/xs8.1/w20_ca0.5.tsv" "$D/xs10.8/w20_ca0.5.tsv"
t_exit 2 env HCT_BIN="$BIN" bash "$MODELS/study.sh" "$D/xst2" extrapolate "$D/xs5.4" "$D/xs8.1"
t_grep "no series of $D/xs5.4/series.tsv extrapolated from $D/xs5.4 $D/xs8.1" "$T_ERR"
# two resolutions: no test of the law (chi2 0), the finest R's W/R
t_exit 0 $T --extrapolate "$D/x/5.4.tsv" "$D/x/8.1.tsv"
t_ok "n_R 2, chi2 0" sh -c "printf '%s\n' \"\$1\" | awk '!/^#/ { n++; if (\$17 != 2 || \$19 != 8.1 || \$22 != 0 || \$30 != 0) exit 1 } END { exit n != 12 }'" _ "$T_OUT"
# an H_t at one R is dropped, warned; actual H_t apart by more than 0.01 warned
grep -v ' 0\.6$' "$D/x/8.1.tsv" >"$D/x/8.1-06.tsv"
grep -v ' 0\.6$' "$D/x/10.8.tsv" | awk '!/^#/ { $4 += 0.015 } { print }' >"$D/x/10.8-06.tsv"
t_exit 0 $T --extrapolate "$D/x/5.4.tsv" "$D/x/8.1-06.tsv" "$D/x/10.8-06.tsv"
t_grep '^# dropped: 1 asked H_t with runs at one R only: 0\.6$' "$T_OUT"
t_ok "11 rows" [ "$(printf '%s\n' "$T_OUT" | grep -vc '^#')" -eq 11 ]
t_grep 'warning: 1 asked H_t dropped, with runs at one R only: 0\.6$' "$T_ERR"
t_grep '^# note: asked H_t = 0\.05: the runs. H_t spread by 0\.015 ' "$T_OUT"
t_grep 'warning: runs of one asked H_t whose actual H_t spread by more than 0\.01 at 11 asked H_t in \[0\.05, 0\.55\]' "$T_ERR"
t_exit 0 $T -q --extrapolate "$D/x/5.4.tsv" "$D/x/8.1-06.tsv" "$D/x/10.8-06.tsv"
t_ok "no warnings with -q" [ -z "$T_ERR" ]

# bad input: exit 2, the file and line, nothing on stdout
t_usage $T --extrapolate "$D/x/5.4.tsv"
t_grep 'error: no asked H_t has runs at two distinct R \(12 H_t, each at one R\): nothing to extrapolate' "$T_ERR"
cp "$D/x/8.1.tsv" "$D/x/dup.tsv"
t_usage $T --extrapolate "$D/x/5.4.tsv" "$D/x/8.1.tsv" "$D/x/dup.tsv"
t_grep "error: $D/x/8.1.tsv:3 and $D/x/dup.tsv:3: two runs at R = 8.1 and asked H_t = 0.05: one run per resolution" "$T_ERR"
# xbad NAME AWK FROM MESSAGE: the runs at R = FROM edited by AWK into
# NAME.tsv, extrapolated with those at 5.4: exit 2 with MESSAGE
xbad() {
	awk "$2" "$D/x/$3.tsv" >"$D/x/$1.tsv"
	t_usage $T --extrapolate "$D/x/5.4.tsv" "$D/x/$1.tsv"
	t_grep "$4" "$T_ERR"
}
xbad ca 'NR == 7 { $5 = 5 } { print }' 8.1 \
	"error: $D/x/ca.tsv:7 and $D/x/5.4.tsv:3: Ca = 5 differs from Ca = 0.5: runs of one channel are extrapolated together"
xbad w '!/^#/ { $1 = 82 } { print }' 10.8 \
	"error: $D/x/w.tsv:3 and $D/x/5.4.tsv:3: W/R = 7.592592593 at R = 10.8 and W/R = 7.407407407 at R = 5.4 differ by more than the rounding of W to whole lattice units \\(0.5/R each\\)"
xbad e0 'NR == 5 { $13 = 0 } { print }' 10.8 \
	"error: $D/x/e0.tsv:5: e_err = 0 must be positive \\(an error bar\\)$"
xbad etae 'NR == 4 { $15 = -0.01 } { print }' 10.8 \
	"error: $D/x/etae.tsv:4: eta_app_err = -0.01 must be positive \\(an error bar\\)$"
xbad fl16 'NR == 6 { $17 = 16 } { print }' 8.1 \
	"error: $D/x/fl16.tsv:6: flags = 16 is not a sum of hct-lbm's flags 1, 2, 4 and 8"
xbad hr 'NR == 6 { $10 = 1.01 } { print }' 8.1 \
	"error: $D/x/hr.tsv:6: H_r = 1.01 is outside \\[0, 1\\] \\(a hematocrit\\)$"
xbad eta0 'NR == 6 { $14 = 0 } { print }' 10.8 \
	"error: $D/x/eta0.tsv:6: eta_app = 0: a viscosity is finite and positive"
# a total flux that extrapolates below 0 (Q_T/Q_0 0.5 at R = 5.4, 0.3 at
# 8.1: -0.1 at R -> infinity) has no viscosity: a failed computation
awk '!/^#/ { $14 = 2; $15 = 0.02 } { print }' "$D/x/5.4.tsv" >"$D/x/q1.tsv"
awk '!/^#/ { $14 = 10 / 3; $15 = 0.02 } { print }' "$D/x/8.1.tsv" >"$D/x/q2.tsv"
t_exit 1 $T --extrapolate "$D/x/q1.tsv" "$D/x/q2.tsv"
t_grep "error: asked H_t = 0.05: the total flux Q_T/Q_0 extrapolates to -0.1 \\+- [0-9.e-]+, not above 0: no eta_app there \\(the 1/R law fails; chi2 = 0 with 0 dof\\)" "$T_ERR"
t_ok "nothing on stdout" [ -z "$T_OUT" ]
t_usage $T --extrapolate "$D"/w20/0[12].tsv
t_grep "error: $D/w20/01.tsv: no column eta_app: --extrapolate needs the summaries of hct-lbm runs with cells" "$T_ERR"
# no cells_ht: Ht rounded to 0.01 must give the run's N_cells
awk '!/^#/ && $20 == 24 && !k++ { $20 = 25 } { print }' "$RES/ht0.6/w20_ca0.9.tsv" >"$D/n.tsv"
t_usage $T --extrapolate "$D/n.tsv"
t_grep "error: $D/n.tsv:16: no column cells_ht, and Ht = 0.5989267548 rounded to 0.60 gives N = round\\(H_t L W/\\(pi R\\^2\\)\\) = 24 cells, not N_cells = 25: give the asked H_t in a column cells_ht" "$T_ERR"
sed 's/ N_cells / N_c /' "$RES/ht0.6/w20_ca0.9.tsv" >"$D/n.tsv"
t_usage $T --extrapolate "$D/n.tsv"
t_grep "error: $D/n.tsv: no column cells_ht \\(the asked H_t\\), nor L and N_cells to tell it from Ht" "$T_ERR"
# its own output is no runs at R = 1 (the fit above reads it): refused,
# named, whichever of its columns n_R and R_min it still has
t_usage $T --extrapolate "$D/x.ext" "$D/x/5.4.tsv"
t_grep "error: $D/x.ext: already an extrapolated table \\(R -> infinity: it has a column n_R\\), not runs: --extrapolate takes the tables of runs at each R \\(the fit reads this one\\)$" "$T_ERR"
awk '/^# Ht R W / { sub(/ n_R /, " nR ") } { print }' "$D/x.ext" >"$D/x/rmin.ext"
t_usage $T --extrapolate "$D/x/5.4.tsv" "$D/x/rmin.ext"
t_grep "error: $D/x/rmin.ext: already an extrapolated table \\(R -> infinity: it has a column R_min\\)" "$T_ERR"
t_usage $T --extrapolate "$D/x/none.tsv"
t_grep "error: $D/x/none.tsv: cannot open" "$T_ERR"
# the fit's options are not the extrapolation's
t_usage $T --extrapolate --fix hmax "$D/x/5.4.tsv" "$D/x/8.1.tsv"
t_grep "error: --extrapolate takes none of the fit's options \\(--fix\\): fit its table in a second run|--extrapolate takes none of the fit's options \\(--fix\\)" "$T_ERR"
t_usage $T -o "$D/x.params" --extrapolate "$D/x/5.4.tsv" "$D/x/8.1.tsv"
t_grep "\\(--output\\)" "$T_ERR"
t_ok "no parameter file" [ ! -e "$D/x.params" ]
t_usage $T --extrapolate -R 2.5 "$D/x/5.4.tsv" "$D/x/8.1.tsv"
t_grep "\\(--radius-um\\)" "$T_ERR"
t_usage $T --extrapolate
t_grep 'no input file' "$T_ERR"
if [ -w /dev/full ]; then
	t_exit 1 sh -c "$T --extrapolate '$D/x/5.4.tsv' '$D/x/8.1.tsv' >/dev/full"
	t_grep 'write error' "$T_ERR"
fi

t_done
