#!/bin/bash
# study.sh — the 2D study of the optimal hematocrit: hct-lbm sweeps of
# H_t at several channel widths (Ca = 0.9) and several capillary numbers
# (W = 20 um), their summaries collected, the slit two-fluid model fitted
# to each series by hct-calibrate, and one table of the optima.
#
#   models/study.sh OUT [full|quick]        (make study, make study QUICK=1)
#   models/study.sh OUT fit     the tables SERIES.tsv of OUT fitted again
#                               (e.g. after adding runs to one), nothing run
#   models/study.sh OUT extrapolate DIR1 DIR2...
#                               every series of DIR1/series.tsv whose table
#                               SERIES.tsv is in DIR1 and at least one other
#                               DIR (studies at other R, or tables of runs
#                               added by hand) extrapolated to R -> infinity
#                               (hct-calibrate --extrapolate --scale-errors:
#                               y = y_inf + a/R per asked H_t, each limit's
#                               error scaled by sqrt(max(1, chi2/dof)) of its
#                               line) into OUT/SERIES.tsv, in units
#                               of R, and fitted as by fit; OUT/series.tsv
#                               lists them at R = 1, W = W/R
#
# Widths are in um for cells of R = 2.7 um: W = W_um/2.7 R lattice units,
# L = 2 W (L = W above 80 um: data/study/L-check found L = W within 0.7
# sigma of 2 W at 80 um, and 160 um holds 112-673 cells in one width),
# or longer where that would hold fewer than NMIN = 8 cells at
# the series' smallest H_t (narrow channels: a periodic box of a few cells
# has H_t in coarse steps and correlations across its length).  Every run
# has the shear rate gammadot = 2 U_max/W = GDOT (9e-5, lowered by
# hct-lbm where Ca needs it) and covers the strain gammadot t = STRAIN,
# sampled every mode's strain/2000 (see models/study.scene).
#   full:  R = 6, STRAIN 250, W = 10 20 40 80 160 um, Ca = 0.09 0.3 0.9 3 9 90,
#          H_t = 0.1 0.2 0.3 0.35 0.4 0.45 0.5 0.6 (the widths),
#          0.2 0.3 0.35 0.4 0.45 0.5 (the Ca series, around the optimum)
#   quick: R = 4, STRAIN 60, W = 10 20 40 um, Ca = 0.09 0.9 9,
#          H_t = 0.1 0.2 0.35 0.45 (20 runs: the pipeline, not the physics;
#          0.5 does not fit in 10 um at R = 4, at most 0.486)
# STUDY_WIDTHS, STUDY_CAS (empty: no Ca series), STUDY_HTS, STUDY_CA_HTS,
# STUDY_R,
# STUDY_STRAIN override them (a larger STUDY_STRAIN over a study made
# extends it: its unfinished runs go on from their checkpoints);
# STUDY_REL_ERR the relative error of Q_rbc that stops a run (0.01),
# STUDY_MIN_STRAIN the strain before which it may not (the mode's strain:
# the runs of a study cover it all, and a larger STUDY_STRAIN lets them
# stop from there on; the stop after 1024 samples, 128 strain, gave
# errors 3-20 times too small in crowded channels: data/study/README);
# STUDY_GDOT the shear rate (faster drives make crowded cells diverge);
# STUDY_LW the periodic length in W at every width (default: 2, and 1
# above 80 um).
#
# OUT gets runs/SERIES/ (one sweep per series, resumable: run the same
# again after an interruption), SERIES.tsv (hct-lbm --collect),
# SERIES.fit and SERIES.params (hct-calibrate), optima.tsv (one row per
# series), commands (every run's command line), study.log (what ran, when,
# with which tools).  The runs go through models/sweep-parallel.sh: one
# per core here; SWEEP_ARGS adds GNU parallel options (e.g. --sshlogin).
# STUDY_DRY_RUN=1 writes the scenes and prints the commands, runs nothing.
# HCT_BIN is where the tools are (default build/bin).
set -euo pipefail

usage() {
	echo "usage: study.sh OUT [full|quick|fit] | study.sh OUT extrapolate DIR1 DIR2..." >&2
	exit 2
}
[ $# -ge 1 ] || usage
out=$1
mode=${2:-full}
if [ "$mode" = extrapolate ]; then
	[ $# -ge 4 ] || usage
	shift 2
	xdirs=("$@")
elif [ $# -gt 2 ]; then
	usage
fi
here=$(cd "$(dirname "$0")" && pwd)
bin=$(cd "${HCT_BIN:-$here/../build/bin}" && pwd)
base=$here/study.scene
R_UM=2.7
GDOT=9e-5   # the shear rate of study.scene (lowered by hct-lbm per Ca)

case $mode in
full)
	R=6 STRAIN=250 WIDTHS="10 20 40 80 160" CAS="0.09 0.3 0.9 3 9 90"
	HTS=0.1,0.2,0.3,0.35,0.4,0.45,0.5,0.6 CA_HTS=0.2,0.3,0.35,0.4,0.45,0.5 ;;
quick)
	R=4 STRAIN=60 WIDTHS="10 20 40" CAS="0.09 9"
	HTS=0.1,0.2,0.35,0.45 CA_HTS=$HTS ;;
extrapolate)
	# the series of DIR1 at every resolution the DIRs hold, extrapolated
	# into OUT/SERIES.tsv (rows at R = 1), then fitted as below
	mkdir -p "$out"
	first=${xdirs[0]}
	if [ ! -s "$first/series.tsv" ]; then
		echo "study.sh: $first/series.tsv: no study's series table there to extrapolate" >&2
		exit 2
	fi
	printf '# series W_um Ca W L umax steps Ht (R = 1, extrapolated in 1/R from %s)\n' \
		"${xdirs[*]}" >"$out/series.tsv.new"
	nx=0 xnotes=()
	while IFS=$'\t' read -r name wum ca _ _ _ _ hts; do
		case $name in '#'*) continue ;; esac
		tabs=()
		for d in "${xdirs[@]}"; do
			[ ! -s "$d/$name.tsv" ] || tabs+=("$d/$name.tsv")
		done
		if [ ${#tabs[@]} -lt 2 ]; then
			xnotes+=("$name: a table in ${#tabs[@]} of the directories, not extrapolated")
			continue
		fi
		if ! "$bin/hct-calibrate" -q --extrapolate --scale-errors "${tabs[@]}" >"$out/$name.tsv" \
			2>"$out/$name.tsv.err"; then
			xnotes+=("$name: not extrapolated: $(cat "$out/$name.tsv.err")")
			rm -f "$out/$name.tsv"
			continue
		fi
		wr=$(awk '/^# / { for (i = 2; i <= NF; i++) col[$i] = i - 1; next }
			!/^#/ && NF { print $col["W"]; exit }' "$out/$name.tsv")
		printf '%s\t%s\t%s\t%s\t-\t-\t-\t%s\n' "$name" "$wum" "$ca" "$wr" "$hts" \
			>>"$out/series.tsv.new"
		rm -f "$out/$name.tsv.err"
		nx=$((nx + 1))
	done <"$first/series.tsv"
	mv "$out/series.tsv.new" "$out/series.tsv"
	if [ "$nx" = 0 ]; then
		printf 'study.sh: %s\n' "${xnotes[@]}" >&2
		echo "study.sh: no series of $first/series.tsv extrapolated from ${xdirs[*]}" >&2
		exit 2
	fi
	R=1 STRAIN=0 WIDTHS='' CAS='' HTS='' CA_HTS='' ;;
fit)
	# the tables already in OUT fitted again, nothing run: R from the
	# header of its series.tsv
	R=$(sed -n '1s/.*(R = \([0-9.]*\),.*/\1/p' "$out/series.tsv" 2>/dev/null) || R=
	if [ -z "$R" ]; then
		echo "study.sh: $out/series.tsv: no study's series table there to fit" >&2
		exit 2
	fi
	STRAIN=0 WIDTHS='' CAS='' HTS='' CA_HTS='' ;;
*)
	echo "study.sh: mode '$mode' is neither full, quick, fit nor extrapolate" >&2
	exit 2 ;;
esac
[ "$mode" = extrapolate ] || R=${STUDY_R:-$R}   # extrapolated rows are at R = 1
SAMPLE_STRAIN=$STRAIN   # the sampling interval stays the mode's
STRAIN=${STUDY_STRAIN:-$STRAIN}
WIDTHS=${STUDY_WIDTHS:-$WIDTHS}
CAS=${STUDY_CAS-$CAS}
HTS=${STUDY_HTS:-$HTS}
CA_HTS=${STUDY_CA_HTS:-$CA_HTS}
REL_ERR=${STUDY_REL_ERR:-0.01}
MIN_STRAIN=${STUDY_MIN_STRAIN:-$SAMPLE_STRAIN}
GDOT=${STUDY_GDOT:-$GDOT}
LW=${STUDY_LW:-}   # empty: 2 W, and W above WIDE_UM
WIDE_UM=80
NMIN=8

mkdir -p "$out"
case $mode in fit | extrapolate) ;; *) mkdir -p "$out/runs" ;; esac
out=$(cd "$out" && pwd)
log=$out/study.log
say() { printf '%s %s\n' "$(date -u '+%Y-%m-%dT%H:%M:%SZ')" "$*" | tee -a "$log" >&2; }

# series NAME W_UM CA HTS: the sweep of H_t at one width and Ca
series_names=()
series() {
	local name=$1 wum=$2 ca=$3 hts=$4 W L steps sample umax htmin
	htmin=$(printf '%s\n' "$hts" | tr , '\n' | sort -g | head -1)
	W=$(awk -v w="$wum" -v r="$R" -v u="$R_UM" 'BEGIN { printf "%d", w / u * r + 0.5 }')
	L=$(awk -v w="$W" -v r="$R" -v n="$NMIN" -v h="$htmin" \
		-v f="$LW" -v wum="$wum" -v wide="$WIDE_UM" 'BEGIN { if (f == "") f = (wum > wide ? 1 : 2)
			 l = int(n * 3.141592653589793 * r * r / (h * w)) + 1
			 m = int(f * w + 0.5); printf "%d", (l > m ? l : m) }')
	umax=$(awk -v g="$GDOT" -v w="$W" 'BEGIN { printf "%.6g", g * w / 2 }')
	steps=$(awk -v s="$STRAIN" -v g="$GDOT" 'BEGIN { printf "%d", s / g + 0.999999 }')
	sample=$(awk -v s="$SAMPLE_STRAIN" -v g="$GDOT" \
		'BEGIN { n = int((s / g + 0.999999) / 2000); printf "%d", (n > 1 ? n : 1) }')
	# over a series there, more strain or another rel_err extends it
	ext=
	[ ! -f "$out/runs/$name/sweep.tsv" ] || ext=--extend
	"$bin/hct-lbm" --sweep "$base" -s lattice.W="$W" -s lattice.L="$L" -s drive.umax="$umax" \
		-s cells.R="$R" -s run.steps="$steps" -s run.sample="$sample" \
		-s run.rel_err="$REL_ERR" -s run.min_strain="$MIN_STRAIN" -s membrane.Ca="$ca" \
		-s cells.ht="$hts" \
		-o "$out/runs/$name" $ext >>"$out/commands"
	printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$wum" "$ca" "$W" "$L" "$umax" "$steps" \
		"$hts" >>"$out/series.tsv"
	series_names+=("$name")
}

if [ "$mode" != fit ] && [ "$mode" != extrapolate ]; then  # plan and run (to the else below)
: >"$out/commands"
printf '# series W_um Ca W L umax steps Ht (R = %s, strain %s, rel_err %s from strain %s)\n' \
	"$R" "$STRAIN" "$REL_ERR" "$MIN_STRAIN" >"$out/series.tsv"
# the plan, the tools (their directory: HCT_BIN may hold another build
# than the scripts') and the scripts' commit
wlist=$(printf '%s' "$WIDTHS" | xargs)
clist=$(printf '%s' "$CAS" | xargs)
say "study $mode: R = $R, strain $STRAIN, widths ${wlist:-(none)} um at Ca 0.9, Ca ${clist:-(none)} at 20 um," \
    "H_t $HTS (Ca series: $CA_HTS); $("$bin/hct-lbm" --version | head -1) in $bin;" \
    "scripts $(git -C "$here" describe --always --dirty 2>/dev/null || echo 'not in git')"
for w in $WIDTHS; do
	series "w${w}_ca0.9" "$w" 0.9 "$HTS"
done
for ca in $CAS; do
	[ "$ca" = 0.9 ] && case " $WIDTHS " in *" 20 "*) continue ;; esac
	series "w20_ca$ca" 20 "$ca" "$CA_HTS"
done
say "$(wc -l <"$out/commands") runs in ${#series_names[@]} series"
if [ "${STUDY_DRY_RUN:-0}" = 1 ]; then
	cat "$out/commands"
	exit 0
fi

start=$(date +%s)
# shellcheck disable=SC2086  # SWEEP_ARGS is a list of parallel's options
PATH=$bin:$PATH "$here/sweep-parallel.sh" ${SWEEP_ARGS:-} --joblog "$out/joblog" \
	<"$out/commands" >/dev/null || say "some runs failed: see $out/joblog"
say "runs done in $(( $(date +%s) - start )) s of wall time"
else
	start=$(date +%s)
	if [ "$mode" = extrapolate ]; then
		say "study extrapolate: $nx series of ${xdirs[0]}/series.tsv extrapolated in 1/R" \
		    "from the tables in ${xdirs[*]}; $("$bin/hct-calibrate" --version | head -1) in $bin"
		for n in "${xnotes[@]}"; do say "$n"; done
	fi
	say "study fit: the series of $out/series.tsv (R = $R) fitted again;" \
	    "$("$bin/hct-calibrate" --version | head -1) in $bin"
fi

# One row per series: the fitted parameters and both optima, and the
# H_t at which H_r = 0.45, the model's and the data's, against H_o.  A
# fit that cannot determine [eta] (a core that moves as a plug) is
# repeated with [eta] held at 2.5, and then with H_m held at 1 too; the
# column held says which.
fails=0
{
	echo "# hct study: one row per series; e0 in um (R = $R_UM um); held = the parameters held fixed (their err 0); H_o model from the fitted slit model, H_o data from a quadratic through the runs at 2 hematocrits on each side of the largest Q_rbc/Q_0 (0 0: the data have no interior maximum there), Ho_data3 the same through 3 on each side; Ht_Hr045 = the H_t whose H_r is 0.45, of the model and interpolated in the data (0: not reached); the *_err columns from the fit's unscaled covariance (right if the model and the runs' error bars are), the *_err_scaled ones the same times sqrt(max(1, chi2_dof)) (hct-calibrate(1): the errors to quote when chi2_dof >> 1); n_R = the fewest resolutions any H_t of the series was extrapolated through (its table's column n_R; 1: a table of runs at one R); e0_bound = 1 where the fitted e0 sits on its bound W/2 (no core: the model's H_o and errors are no normal estimates), else 0"
	echo "# series W_um Ca runs held e0_um e0_err intrinsic intrinsic_err hmax hmax_err chi2_dof Ho_model Ho_model_err Ho_data Ho_data_err Ht_Hr045_model Ht_Hr045_data Ho_data3 Ho_data3_err e0_err_scaled intrinsic_err_scaled hmax_err_scaled Ho_model_err_scaled n_R e0_bound"
} >"$out/optima.tsv"
while IFS=$'\t' read -r name wum ca W _; do
	case $name in '#'*) continue ;; esac
	if [ "$mode" = fit ] || [ "$mode" = extrapolate ]; then
		[ -s "$out/$name.tsv" ] || {
			say "$name: no table $name.tsv"; fails=$((fails + 1)); continue; }
	else
		"$bin/hct-lbm" --collect "$out/runs/$name" >"$out/$name.tsv" 2>>"$log" || {
			say "$name: collect failed"; fails=$((fails + 1)); continue; }
	fi
	held=
	tries=("" "--fix intrinsic" "--fix intrinsic --fix hmax")
	for t in 0 1 2; do
		fix=${tries[t]}
		# shellcheck disable=SC2086  # $fix is a list of options
		if "$bin/hct-calibrate" -q -R "$R_UM" $fix -o "$out/$name.params" "$out/$name.tsv" \
			>"$out/$name.fit" 2>"$out/$name.fit.err"; then
			held=${fix:-none}
			# (the failed tries' messages are in the log)
			[ -s "$out/$name.fit.err" ] || rm -f "$out/$name.fit.err"
			break
		fi
		if [ "$t" -lt 2 ]; then
			say "$name: fit${fix:+ with $fix} not made, so ${tries[t + 1]}: $(cat "$out/$name.fit.err")"
		else
			say "$name: fit failed, even with $fix: $(cat "$out/$name.fit.err")"
		fi
	done
	if [ -z "$held" ]; then
		fails=$((fails + 1))
		continue
	fi
	held=$(printf '%s\n' "$held" | sed 's/--fix //g; s/ /,/g')
	# the model's H_t at H_r = 0.45, in the channel as simulated (W/R R_UM)
	wact=$(awk -v w="$W" -v r="$R" -v u="$R_UM" 'BEGIN { printf "%.10g", w / r * u }')
	hr=$("$bin/hct-twofluid" -q -p "$out/$name.params" -g slit -d "$wact" -o -r 0.45 \
		2>>"$log" | awk '!/^#/ && NF { print $7; exit }') || hr=0
	# (the rows by H_t first: a sweep's are in the order asked for)
	hrd=$(awk '/^# / { for (i = 2; i <= NF; i++) col[$i] = i - 1; next }
		!/^#/ && NF { n++; ht[n] = $col["Ht"]; hr[n] = $col["H_r"] }
		END { x = 0
			for (i = 2; i <= n; i++)
				for (j = i; j > 1 && ht[j - 1] > ht[j]; j--) {
					t = ht[j]; ht[j] = ht[j - 1]; ht[j - 1] = t
					t = hr[j]; hr[j] = hr[j - 1]; hr[j - 1] = t }
			for (i = 2; i <= n; i++)
				if ((hr[i - 1] - 0.45) * (hr[i] - 0.45) <= 0 && hr[i] != hr[i - 1]) {
					x = ht[i - 1] + (0.45 - hr[i - 1]) * (ht[i] - ht[i - 1]) / (hr[i] - hr[i - 1])
					break }
			printf "%.6g\n", x }' "$out/$name.tsv")
	# the data's optimum again, through 3 hematocrits on each side of the
	# largest flux instead of 2: how much it depends on the window
	# shellcheck disable=SC2086  # $fix is a list of options
	ho3=$("$bin/hct-calibrate" -q -R "$R_UM" $fix --window 3 "$out/$name.tsv" 2>>"$log" |
		awk '/^# optimum at/ { if (split($0, c, ", data ") > 1) { split(c[2], d, " ")
			print d[1], d[3]; exit } }') || ho3=
	[ -n "$ho3" ] || ho3="0 0"
	# the fewest resolutions behind a row (the header is the comment
	# line before the first row; a table without n_R: runs at one R)
	nr=$(awk '/^#/ { hdr = $0; next }
		NF { if (!c) { m = split(hdr, h, " "); for (i = 2; i <= m; i++) if (h[i] == "n_R") c = i - 1
				if (!c) { print 1; exit } }
			if (lo == "" || $c + 0 < lo) lo = $c + 0 }
		END { if (c) print lo }' "$out/$name.tsv")
	[ -n "$nr" ] || nr=0
	awk -v name="$name" -v wum="$wum" -v ca="$ca" -v held="$held" -v hr="$hr" -v hrd="$hrd" \
		-v ho3="$ho3" -v nr="$nr" '
		function num(v) { return v ~ /^[-+0-9.eE]+$/ ? v : 0 }
		# VALUE [+- ERR (+- SCALED ...)] from field i of f: v, e and es
		function est(f, i) { v = f[i]; e = f[i + 1] == "+-" ? num(f[i + 2]) : 0
			es = f[i + 3] == "(+-" ? num(f[i + 4]) : 0 }
		/^# estimate: e0\/R/ { split($0, a, ", e0 = "); split(a[2], f, " "); est(f, 1)
			e0 = v; e0e = e; e0es = es; eb = /\(on its bound/ ? 1 : 0 }
		/^# estimate: intrinsic/ { split($0, f, " "); est(f, 5); k = v; ke = e; kes = es }
		/^# estimate: hmax/ { split($0, f, " "); est(f, 5); hm = v; hme = e; hmes = es }
		/^# chi2 =/ { split($0, a, "chi2/dof = "); split(a[2], b, ","); chi = b[1] }
		/^# optimum at/ { split($0, a, "H_o model "); split(a[2], m, " ")
			est(m, 1); hom = v; home = e; homes = es; hod = 0; hode = 0
			if (split($0, c, ", data ") > 1) { split(c[2], d, " "); hod = d[1]; hode = d[3] } }
		!/^#/ && NF { n++ }
		END { printf "%s %s %s %d %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %s %d\n",
			name, wum, ca, n, held, e0, e0e, k, ke, hm, hme, chi, hom, home, hod, hode,
			num(hr), hrd, ho3, e0es, kes, hmes, homes, nr, eb }' \
		"$out/$name.fit" >>"$out/optima.tsv"
done <"$out/series.tsv"
say "study $mode done in $(( $(date +%s) - start )) s; $fails series failed"
exit $(( fails > 0 ))
