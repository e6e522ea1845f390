# merge.awk -- the sections of `make bench` joined with those an earlier
# run left in tests/bench/results.md, so that a run of some of the jobs
# (BENCH_SH=...) replaces their sections and keeps the others.
#
#   awk -v order="tests/bench/10-a.sh tests/bench/20-b.sh ..." \
#       -f tests/bench/merge.awk NEW OLD
#
# A section runs from a line "## tests/bench/NAME.sh (...)" to the next
# such line: its notes and any "## " heading of its own go with it.  The
# sections come out in the order of `order` (every job there is), each
# from NEW if this run made it, else from OLD; lines of OLD before its
# first section (its header) are dropped, and so are sections of jobs
# that no longer exist.
FNR == 1 { src = (FILENAME == ARGV[1]) ? "new" : "old"; key = "" }
/^## tests\/bench\/[^ ]*\.sh / { key = $2 }
key != "" { text[src, key] = text[src, key] $0 "\n" }
END {
	n = split(order, job, " ")
	for (i = 1; i <= n; i++) {
		s = (("new", job[i]) in text) ? "new" : (("old", job[i]) in text) ? "old" : ""
		if (s == "")
			continue
		t = text[s, job[i]]
		sub(/\n+$/, "", t)   # one blank line between sections
		printf "\n%s\n", t
	}
}
