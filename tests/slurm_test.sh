#!/bin/sh
# slurm_test.sh - `make test-slurm`: a real one-node Slurm cluster on
# localhost (Debian's slurmctld, slurmd, munge; configured here, in a
# temporary directory, with its own munge socket and ports, so nothing of
# the machine's own Slurm or munge is touched), running the array job
# script tools/cluster/encode_slurm.sh as a 4-part encode. The merged file
# must equal the one-run encode byte for byte; resubmitting the array must
# keep every part (resume); the daemons are stopped at the end, whatever
# happens (the cluster itself: tests/slurm_cluster.sh).
set -eu
ptlf=$(realpath "${1:-build/ptlf}")
repo=$(pwd)
me=slurm_test
. "$repo/tests/slurm_cluster.sh"
args="builtin --cameras 12 --lights 12 --size 32"
t0=$(date +%s)
# shellcheck disable=SC2086
sbatch --wait --array=0-3 --cpus-per-task=1 --chdir="$repo" \
    --output="$tmp/jobs/task-%a.log" --export=ALL,PTLF="$ptlf" \
    tools/cluster/encode_slurm.sh 4 "$tmp/parts" $args >/dev/null \
    || fail "the array job failed"
echo "slurm_test: 4 array tasks done in $(( $(date +%s) - t0 )) s"
"$ptlf" merge --status "$tmp"/parts/part-*.ptlf || fail "merge --status: incomplete"
"$ptlf" merge -q "$tmp"/parts/part-*.ptlf -o "$tmp/merged.ptlf" || fail "merge failed"
# shellcheck disable=SC2086
"$ptlf" encode $args -q -o "$tmp/one.ptlf"
cmp "$tmp/merged.ptlf" "$tmp/one.ptlf" || fail "the merged file differs from the one-run encode"
echo "slurm_test: merged file equals the one-run encode ($(stat -c %s "$tmp/one.ptlf") bytes)"
# resume: a resubmitted array keeps the parts that exist and verify
rm "$tmp/parts/part-2.ptlf"
before=$(stat -c %Y.%i "$tmp/parts/part-0.ptlf")
# shellcheck disable=SC2086
sbatch --wait --array=0-3 --cpus-per-task=1 --chdir="$repo" \
    --output="$tmp/jobs/again-%a.log" --export=ALL,PTLF="$ptlf" \
    tools/cluster/encode_slurm.sh 4 "$tmp/parts" $args >/dev/null \
    || fail "the resubmitted array failed"
[ "$(stat -c %Y.%i "$tmp/parts/part-0.ptlf")" = "$before" ] || fail "a finished part was encoded again"
"$ptlf" merge -q "$tmp"/parts/part-*.ptlf -o "$tmp/merged2.ptlf" || fail "merge after resume failed"
cmp "$tmp/merged2.ptlf" "$tmp/one.ptlf" || fail "after resume: differs"
echo "slurm_test: resubmitted array kept 3 parts, redid the missing one; merge equal again"
echo "slurm_test: passed"
