#!/bin/sh
# encode_slurm.sh - one part of a sharded `ptlf encode` as a Slurm array
# task. Submit N tasks, then merge when they are done:
#
#   sbatch --array=0-$((N-1)) --cpus-per-task=4 tools/cluster/encode_slurm.sh \
#       N OUTDIR MESH [ENCODE ARGS...]
#   ptlf merge --status OUTDIR/part-*.ptlf        # which cameras are done
#   ptlf merge OUTDIR/part-*.ptlf -o OUT.ptlf
#
# or in one go: sbatch --wait --array=... (waits for all tasks), then the
# merge. Task K writes OUTDIR/part-K.ptlf atomically; an interrupted job is
# finished by submitting the same array again: tasks whose part exists and
# verifies return at once. OUTDIR must be on a file system every node sees.
# PTLF names the tool (default `ptlf` on PATH, or build/ptlf of the
# directory sbatch was called from).
#SBATCH --job-name=ptlf-encode
#SBATCH --output=ptlf-encode-%A_%a.log
set -eu
[ $# -ge 3 ] || { echo "usage: sbatch --array=0-N-1 $0 N OUTDIR MESH [ENCODE ARGS...]" >&2; exit 2; }
n=$1 outdir=$2
shift 2
k=${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task (sbatch --array=0-$((n-1)))}
ptlf=${PTLF:-}
if [ -z "$ptlf" ]; then
    if [ -x "${SLURM_SUBMIT_DIR:-.}/build/ptlf" ]; then ptlf=${SLURM_SUBMIT_DIR:-.}/build/ptlf; else ptlf=ptlf; fi
fi
mkdir -p "$outdir"
exec "$ptlf" encode "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" -q \
    --part "$k/$n" -o "$outdir/part-$k.ptlf"
