# run.sh — run every shell test given, tally them, fail if any failed.
# Usage: HCT_BIN=DIR sh tests/cli/run.sh tests/cli/*.sh
# The scripts are independent (each has its own temporary folder): they run
# at the same time, and their reports are printed in the order given.
out=$(mktemp -d) || exit 1
trap 'rm -rf "$out"' EXIT
n=0
for t in "$@"; do
	case $t in */lib.sh|*/run.sh) continue ;; esac
	n=$((n + 1))
	echo "$t" >"$out/$n.name"
	{ sh "$t" >"$out/$n" 2>&1; echo $? >"$out/$n.rc"; } &
done
wait
pass=0 fail=0 bad=0
i=0
while [ "$i" -lt "$n" ]; do
	i=$((i + 1))
	grep -v '^ok' "$out/$i"
	line=$(grep -E '[0-9]+ passed, [0-9]+ failed$' "$out/$i" | tail -n 1)
	p=$(printf '%s' "$line" | sed -E 's/.* ([0-9]+) passed.*/\1/')
	f=$(printf '%s' "$line" | sed -E 's/.* ([0-9]+) failed.*/\1/')
	pass=$((pass + ${p:-0})); fail=$((fail + ${f:-0}))
	rc=$(cat "$out/$i.rc")
	[ "$rc" -eq 0 ] || { bad=$((bad + 1)); echo "$(cat "$out/$i.name") exited $rc"; }
done
echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$bad" -eq 0 ]
