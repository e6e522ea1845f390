#!/bin/bash
# join.sh MAIN CONT... — one series' table at the full strain: the rows
# of MAIN (a table of hct-lbm --collect) whose runs the 2 % stop did not
# end early, then the rows of the CONT tables (those runs continued to
# the scene's steps, rel_err 0), each row with its run line.  A row of
# MAIN is replaced by the CONT row of its channel (W, L, Ca, R) and H_t
# (the CONT tables' rows of other channels are left out); every other row of
# MAIN must have run at least MIN_STRAIN (default 240) strain units,
# steps * gammadot with gammadot = Ca kappa / (nu R^3) (eta = nu), else
# the join fails naming it.  The columns written are the summary's own
# (a collected table's swept-value columns are left out: the continued
# copies have none), taken by name from every table.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: join.sh MAIN CONT..." >&2; exit 2; }
awk -v min="${MIN_STRAIN:-240}" -v main="$1" '
function same(a, b) { return a - b < 1e-6 && b - a < 1e-6 }
function die(m) { print "join.sh: " m > "/dev/stderr"; bad = 1; exit 2 }
FNR == 1 { nf++; file[nf] = FILENAME; nrun = 0; delete col }
/^# run [0-9]+: / { nrun++; runline[nf, nrun - 1] = substr($0, index($0, ":") + 2); next }
/^# W L / { ncol[nf] = NF - 1
	for (i = 2; i <= NF; i++) { col[$i] = i - 1; name[nf, i - 1] = $i }
	if (nf == 1) { hdr = $0; for (i = 2; i <= NF && $i != "lattice_W"; i++) keep = i - 1 }
	next }
/^#/ { if (nf == 1 && !/runs collected/) shared[++nshared] = $0; next }
NF { r = ++nrow[nf]; ht[nf, r] = $col["Ht"] + 0
	chan[nf, r] = $col["W"] " " $col["L"] " " $col["Ca"] " " $col["R"]
	strain[nf, r] = $col["steps"] * $col["Ca"] * $col["kappa"] / ($col["nu"] * $col["R"] ^ 3)
	run[nf, r] = runline[nf, r - 1]
	for (i = 1; i <= keep; i++) {
		if (!(name[1, i] in col)) die(FILENAME ": no column " name[1, i])
		v[nf, r, i] = $col[name[1, i]] } }
END { if (bad) exit 2
	if (nf < 2) die("no continued table")
	k = 0
	for (r = 1; r <= nrow[1]; r++) {
		repl = 0
		for (g = 2; g <= nf; g++) for (q = 1; q <= nrow[g]; q++)
			if (chan[g, q] == chan[1, r] && same(ht[g, q], ht[1, r])) {
				if (used[g, q]++ || repl) die(sprintf("two rows for H_t %g", ht[1, r]))
				repl = 1; out[++k] = g SUBSEP q; key[k] = ht[g, q] }
		if (repl) continue
		if (strain[1, r] < min) die(sprintf("%s: the run at H_t %g covered %.4g strain, fewer than %g, and no continued table has it", file[1], ht[1, r], strain[1, r], min))
		out[++k] = 1 SUBSEP r; key[k] = ht[1, r] }
	for (g = 2; g <= nf; g++) for (q = 1; q <= nrow[g]; q++)
		for (r = 1; r <= nrow[1]; r++)
			if (chan[g, q] == chan[1, r] && !used[g, q]) die(sprintf("%s: a run at H_t %g of the channel that %s has no row for", file[g], ht[g, q], file[1]))
	for (i = 2; i <= k; i++)   # by H_t
		for (j = i; j > 1 && key[j - 1] > key[j]; j--) {
			t = key[j]; key[j] = key[j - 1]; key[j - 1] = t
			t = out[j]; out[j] = out[j - 1]; out[j - 1] = t }
	printf "# %s: one row per run at the full strain, joined by data/study/full-strain/join.sh\n", main
	printf "# from %s (its rows at >= %g strain)", file[1], min
	for (j = 1; j <= k; j++) { split(out[j], fr, SUBSEP); nused[fr[1]]++ }
	for (f = 2; f <= nf; f++) if (nused[f]) printf " and %s (%d run%s continued to their steps, rel_err 0, in place of the row of their channel and H_t)", file[f], nused[f], (nused[f] > 1 ? "s" : "")
	printf "\n"
	for (i = 1; i <= nshared; i++) print shared[i]
	for (j = 1; j <= k; j++) { split(out[j], fr, SUBSEP)
		printf "# run %d: %s (strain %.4g)\n", j - 1, run[fr[1], fr[2]], strain[fr[1], fr[2]] }
	line = "#"; for (i = 1; i <= keep; i++) line = line " " name[1, i]; print line
	for (j = 1; j <= k; j++) { split(out[j], fr, SUBSEP); line = ""
		for (i = 1; i <= keep; i++) line = line (i > 1 ? " " : "") v[fr[1], fr[2], i]
		print line } }' "$@"
