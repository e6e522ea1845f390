#!/bin/bash
#SBATCH --job-name=hct-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@300
#SBATCH --output=hct-sweep-%A_%a.log
# sweep.sbatch — the runs of an hct-lbm sweep as a Slurm job array: array
# task I runs line I of the commands file (lines counted from 1).
#
#   hct-lbm --sweep base.scene -s cells.ht=0.05:0.6:12 -o runs >commands
#   sbatch --array=1-$(wc -l <commands) models/sweep.sbatch commands
#   hct-lbm --collect runs >ht.tsv
#
# Submit from the directory the commands were made in (their paths are
# relative to it); the #SBATCH lines above are defaults, options given to
# sbatch win (--time, --cpus-per-task, --partition, --array=1-500%50 for
# at most 50 at once).  Each run gets OMP_NUM_THREADS = the task's CPUs.
# Resumable: 300 s before the time limit the run gets SIGTERM and writes
# its checkpoint; submit the same array again and finished runs are
# skipped, the others restart from their checkpoints (each command
# carries --resume).
# SWEEP_OFFSET=K runs line I + K (for sweeps longer than the cluster's
# largest array: --array=1-1000 with SWEEP_OFFSET=0, 1000, ...).
# SWEEP_DRY_RUN=1 prints the line the task would run and runs nothing:
#   SLURM_ARRAY_TASK_ID=3 SWEEP_DRY_RUN=1 bash models/sweep.sbatch commands
# Exit status: the run's; 2 for a task without its line.
set -eu
me=sweep.sbatch
if [ $# -ne 1 ]; then
	echo "$me: usage: sbatch --array=1-N $me COMMANDS" >&2
	exit 2
fi
file=$1
id=${SLURM_ARRAY_TASK_ID:-}
offset=${SWEEP_OFFSET:-0}
case $id in
'' | *[!0-9]*)
	echo "$me: SLURM_ARRAY_TASK_ID is '$id': not an array task (sbatch --array=1-N)" >&2
	exit 2 ;;
esac
case $offset in
'' | *[!0-9]*)
	echo "$me: SWEEP_OFFSET is '$offset': expected a whole number" >&2
	exit 2 ;;
esac
if [ ! -r "$file" ]; then
	echo "$me: $file: cannot read the commands" >&2
	exit 2
fi
line=$((10#$id + 10#$offset))
cmd=
if [ "$line" -ge 1 ]; then
	cmd=$(sed -n "${line}p" "$file")
fi
if [ -z "$cmd" ]; then
	echo "$me: $file has no line $line (task $id, offset $offset): $(wc -l <"$file") commands" >&2
	exit 2
fi
if [ "${SWEEP_DRY_RUN:-0}" = 1 ]; then
	printf '%s\n' "$cmd"
	exit 0
fi
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${OMP_NUM_THREADS:-1}}
# exec, and bash -c of one command execs it: the run itself receives
# Slurm's SIGTERM and writes its checkpoint
exec bash -c "$cmd"
