#!/bin/sh
# sweep-parallel.sh — the runs of an hct-lbm sweep with GNU parallel: on
# the cores of this machine, or across machines.
#
# The commands are read on stdin, one per line, as `hct-lbm --sweep`
# prints them; the options given are GNU parallel's.
#
#   hct-lbm --sweep base.scene -s cells.ht=0.05:0.6:12 -o runs >commands
#   models/sweep-parallel.sh <commands >summaries.tsv
#   hct-lbm --collect runs >ht.tsv
#
# This machine: one run per core (parallel's default, --jobs 100%), each
# run on one OpenMP thread (OMP_NUM_THREADS, 1 unless set); --jobs N for
# N runs at once.
# Several machines: --sshlogin 8/node1,8/node2 (8 runs at once on each;
# ':' is this machine) with --workdir . when the directory of the runs
# is on a file system every machine shares (the same path everywhere),
# hct-lbm in the PATH of each and ssh without a password.  OMP_NUM_THREADS
# is passed on.
# Interrupted (a machine lost, Ctrl-C, a time limit): run the same again.
# Each command carries --resume, so finished runs are skipped and the
# others restart from their checkpoints.
# SWEEP_JOBLOG=FILE keeps parallel's log of every run (its time, exit
# status); SWEEP_DRY_RUN=1 prints what would run, and runs nothing.
# Exit status: parallel's (0 when every run succeeded, else the number of
# runs that failed, up to 100; 255 on other errors).
set -eu
if ! command -v parallel >/dev/null 2>&1; then
	echo "sweep-parallel.sh: GNU parallel is not installed (make deps, or apt-get install parallel)" >&2
	exit 2
fi
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
export OMP_NUM_THREADS
set -- --will-cite --halt never --env OMP_NUM_THREADS "$@"
if [ -n "${SWEEP_JOBLOG:-}" ]; then
	set -- --joblog "$SWEEP_JOBLOG" "$@"
fi
if [ "${SWEEP_DRY_RUN:-0}" = 1 ]; then
	set -- --dry-run "$@"
fi
exec parallel "$@"
