# timing.inc — sourced by the bench scripts.
# median_ms N CMD...: the median wall time of N runs of CMD, in ms
# (stdout and stderr discarded).  Medians, because the machines are
# shared and noisy; quote them beside /bin/true, the floor of starting
# any process, measured in the same run.
median_ms() {
	_n=$1; shift
	_i=0
	while [ $_i -lt "$_n" ]; do
		_t0=$(date +%s%N); "$@" >/dev/null 2>&1; _t1=$(date +%s%N)
		echo $(( (_t1 - _t0) / 1000 ))
		_i=$((_i + 1))
	done | sort -n | awk '{ a[NR] = $1 } END { printf "%.2f", a[int((NR + 1) / 2)] / 1000 }'
}

# ratio A B: A/B to three digits (a median against the floor measured
# beside it)
ratio() {
	awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.3g", a / b; else print "-" }'
}
