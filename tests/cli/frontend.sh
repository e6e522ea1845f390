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
# hct-network's file mode has its own option loop
if [ -w /dev/full ]; then
	hct-network --file x --help >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "hct-network --file x --help > /dev/full exits 1" [ "$rc" -eq 1 ]
	hct-network --file x --version >/dev/full 2>"$T_TMP/err"; rc=$?
	t_ok "hct-network --file x --version > /dev/full exits 1" [ "$rc" -eq 1 ]
fi

t_done
