#!/bin/sh
# run-unit.sh — run cmocka test programs, JOBS at a time (default: the
# number of cores), print each one's output in the order given, and fail
# if any failed.  Usage: sh tests/run-unit.sh PROGRAM...
# The programs are independent; those that start threads of their own
# compare results across thread counts bit for bit, which holds however
# busy the cores are.
out=$(mktemp -d) || exit 1
trap 'rm -rf "$out"' EXIT
n=0
for t in "$@"; do
	n=$((n + 1))
	printf '%s %s\n' "$n" "$t"
done | OUT=$out xargs -P "${JOBS:-$(nproc 2>/dev/null || echo 2)}" -L 1 \
	sh -c '"$2" >"$OUT/$1" 2>&1; echo $? >"$OUT/$1.rc"' sh
fail=0 i=0
for t in "$@"; do
	i=$((i + 1))
	echo "== $t"
	cat "$out/$i"
	rc=$(cat "$out/$i.rc" 2>/dev/null || echo 127)
	[ "$rc" -eq 0 ] || { echo "$t exited $rc"; fail=1; }
done
exit $fail
