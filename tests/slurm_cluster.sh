# slurm_cluster.sh - sourced (not run) by tests/slurm_test.sh and
# bench/slurm_bench.sh: brings up a real one-node Slurm cluster on
# localhost (Debian's slurmctld, slurmd, munge) in a temporary directory,
# with its own munge key and socket, ports and state, so nothing of the
# machine's own Slurm or munge is touched; an EXIT trap stops the daemons
# and removes the directory whatever happens. Needs root (slurmd runs jobs
# as their user) and the packages slurmctld slurmd slurm-client munge
# (tools/deps.sh slurm installs them).
#
# The caller sets `me` (its name for messages) before sourcing; after it
# `tmp` is the cluster's directory (jobs may write under it), SLURM_CONF
# is exported, and fail MESSAGE prints the daemons' logs and exits 1.
[ "$(id -u)" -eq 0 ] || { echo "$me: needs root (a slurmd of its own)" >&2; exit 1; }
for c in munged slurmctld slurmd sbatch sinfo; do
    command -v $c >/dev/null || { echo "$me: $c missing: apt-get install slurmctld slurmd slurm-client munge" >&2; exit 1; }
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
    echo "$me: FAIL: $*" >&2
    for f in "$tmp"/*.log "$tmp"/jobs/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
    exit 1
}
host=$(hostname -s)
cpus=$(nproc)
mem_mib=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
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
# cores only: without it memory is consumable too and a job asking for no
# --mem gets the whole node, so array tasks would run one at a time
SelectTypeParameters=CR_Core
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
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mib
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
echo "$me: one-node cluster up ($(sinfo -h -o '%P %D %T'), $cpus CPUs)"
