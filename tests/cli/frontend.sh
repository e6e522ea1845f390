# frontend.sh — what every tool does the same way: --help and --version
# on stdout, and a failed write of them is a failure (exit 1 with a
# message), as it is for a table.
. "$(dirname "$0")/lib.sh"

for T in hct-twofluid hct-pries hct-network hct-lbm; do
	t_exit 0 $T --help; t_grep "^Usage: $T" "$T_OUT"
	t_exit 0 $T --version; t_grep "^$T [0-9]" "$T_OUT"
	if [ -w /dev/full ]; then
		for o in --help --version -h -V; do
			$T $o >/dev/full 2>"$T_TMP/err"; rc=$?
			t_ok "$T $o > /dev/full exits 1" [ "$rc" -eq 1 ]
			t_grep "^$T: error: write error" "$(cat "$T_TMP/err")"
		done
	fi
done
# hct-network's modes have their own option loops
if [ -w /dev/full ]; then
	for m in "--file x" "file x" "generate mesh" "tree"; do
		for o in --help --version; do
			hct-network $m $o >/dev/full 2>"$T_TMP/err"; rc=$?
			t_ok "hct-network $m $o > /dev/full exits 1" [ "$rc" -eq 1 ]
			t_grep "^hct-network: error: write error" "$(cat "$T_TMP/err")"
		done
	done
	# the generated network is written whole or not at all
	hct-network generate mesh --segments 100 >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "generate > /dev/full exits 1" [ "$rc" -eq 1 ]
	t_grep "^hct-network: error: write error" "$(cat "$T_TMP/err")"
fi
t_exit 0 hct-network generate mesh --segments 100 --version
t_grep '^hct-network [0-9]' "$T_OUT"

# Warnings: one line per kind on stderr, none with -q (or --quiet); the
# progress line never reaches a stderr that is not a terminal.
for c in "hct-pries -d 1,2,3 -o" "hct-twofluid -d 3,3.5,5 -o" "hct-network --law twofluid" \
	 "hct-network generate mesh --solve --segments 100 --dmin 3"; do
	t_exit 0 $c
	t_ok "$c: one warning line per kind" [ "$(printf '%s\n' "$T_ERR" | grep -c warning)" -eq \
		"$(printf '%s\n' "$T_ERR" | sed 's/:.*warning: \([a-z ]*\).*/\1/' | sort -u | wc -l)" ]
	t_ok "$c: a warning" [ -n "$T_ERR" ]
	for q in -q --quiet; do
		t_exit 0 $c $q
		t_ok "$c $q: silent stderr" [ -z "$T_ERR" ]
	done
done

t_done
