#!/bin/sh
# slurm_test.sh - `make test-slurm`: a real one-node Slurm cluster on
# localhost (Debian's slurmctld, slurmd, munge; configured here, in a
# temporary directory, with its own munge socket and ports, so nothing of
# the machine's own Slurm or munge is touched), running the array job
# script tools/cluster/encode_slurm.sh as a 4-part encode. The merged file
# must equal the one-run encode byte for byte; resubmitting the array must
# keep every part (resume); the daemons are stopped at the end, whatever
# happens. Needs root (slurmd runs jobs as their user) and the packages
# slurmctld slurmd slurm-client munge (tools/deps.sh installs them).
set -eu
ptlf=$(realpath "${1:-build/ptlf}")
repo=$(pwd)
[ "$(id -u)" -eq 0 ] || { echo "slurm_test: needs root (a slurmd of its own)" >&2; exit 1; }
for c in munged slurmctld slurmd sbatch sinfo; do
    command -v $c >/dev/null || { echo "slurm_test: $c missing: apt-get install slurmctld slurmd slurm-client munge" >&2; exit 1; }
done
tmp=$(mktemp -d /tmp/ptlf-slurm.XXXXXX)
chmod 755 "$tmp"
stop() {
    for p in slurmd slurmctld munged; do
        [ -s "$tmp/$p.pid" ] && kill "$(cat "$tmp/$p.pid")" 2>/dev/null || true
    done
    sleep 1
    for p in slurmd slurmctld munged; do
        [ -s "$tmp/$p.pid" ] && kill -9 "$(cat "$tmp/$p.pid")" 2>/dev/null || true
    done
    rm -rf "$tmp"
}
trap stop EXIT INT TERM
fail() {
    echo "slurm_test: FAIL: $*" >&2
    for f in "$tmp"/*.log "$tmp"/jobs/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
    exit 1
}
host=$(hostname -s)
# munge: its own key and socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$tmp/munge.key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" \
    --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" \
    --seed-file="$tmp/munge.seed" 2>/dev/null || fail "munged did not start"
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/jobs"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=ptlftest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SlurmUser=root
SlurmdUser=root
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
i=0
until sinfo -h -o %T 2>/dev/null | grep -q idle; do
    i=$((i + 1)); [ $i -lt 60 ] || fail "the node did not come up (sinfo: $(sinfo -h 2>&1))"
    sleep 0.5
done
echo "slurm_test: one-node cluster up ($(sinfo -h -o '%P %D %T'))"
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
