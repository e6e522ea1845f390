# lib.sh — helpers for the shell tests of the tools.  Sourced by each
# tests/cli/*.sh, which run with HCT_BIN set to the folder of the built
# tools.  Each check prints "ok"/"FAIL" lines; t_done prints the tally
# and sets the script's exit status.
#
#   t_run CMD...          run, capturing $T_OUT, $T_ERR and $T_RC
#   t_exit N CMD...       CMD exits with N
#   t_usage CMD...        exit 2, a message on stderr, nothing on stdout
#   t_grep PATTERN TEXT   TEXT matches the extended regexp PATTERN
#   t_ok NAME COND...     COND (a shell command) succeeds
#   t_layout N TEXT       TEXT is a table of N blocks: every comment before
#                         the rows, the last one names the columns, blocks
#                         separated by exactly two blank lines
# Their own variables start with _t_ or T_: a test's are never overwritten.
set -u
T_PASS=0
T_FAIL=0
T_TMP=$(mktemp -d)
trap 'rm -rf "$T_TMP"' EXIT
PATH=$HCT_BIN:$PATH

t_pass() { T_PASS=$((T_PASS + 1)); }
t_fail() { T_FAIL=$((T_FAIL + 1)); printf 'FAIL: %s\n' "$*"; }

t_run() {
	"$@" >"$T_TMP/out" 2>"$T_TMP/err"
	T_RC=$?
	T_OUT=$(cat "$T_TMP/out")
	T_ERR=$(cat "$T_TMP/err")
}

t_exit() {
	_t_want=$1; shift
	t_run "$@"
	if [ "$T_RC" -eq "$_t_want" ]; then t_pass; else
		t_fail "$* exited $T_RC, want $_t_want; stderr: $T_ERR"; fi
}

t_usage() {
	t_run "$@"
	if [ "$T_RC" -eq 2 ] && [ -z "$T_OUT" ] && [ -n "$T_ERR" ]; then t_pass; else
		t_fail "$* should be a usage error (exit 2, silent stdout); rc=$T_RC stdout='$(printf '%s' "$T_OUT" | head -c 200)' stderr='$T_ERR'"; fi
}

t_grep() {
	if printf '%s\n' "$2" | grep -Eq -- "$1"; then t_pass; else
		t_fail "expected /$1/ in: $(printf '%s' "$2" | head -c 400)"; fi
}

t_ok() {
	_t_name=$1; shift
	if "$@"; then t_pass; else t_fail "$_t_name"; fi
}

t_layout() {
	if printf '%s\n' "$2" | awk -v want="$1" '
		/^#/ { if (rows) bad = "a comment after the rows: " $0; last = $0; next }
		/^$/ { if (!rows) bad = "a blank line before the rows"; blank++; next }
		{ if (!rows && last !~ /^# [A-Za-z_]+( [A-Za-z_]+)*$/) bad = "no column line before the rows"
		  if (blank && blank != 2) bad = blank " blank lines between blocks"
		  if (!rows || blank) blocks++; rows++; blank = 0 }
		END { if (blank) bad = "blank lines after the rows"
		      if (!bad && blocks != want) bad = blocks " blocks, want " want
		      if (bad) { print bad; exit 1 } }' >"$T_TMP/layout"; then t_pass; else
		t_fail "table layout: $(cat "$T_TMP/layout")"; fi
}

t_done() {
	printf '%s: %d passed, %d failed\n' "$(basename "$0" .sh)" "$T_PASS" "$T_FAIL"
	[ "$T_FAIL" -eq 0 ]
}
