#!/bin/sh
# slurm_bench.sh - issue 18's "the same as 4 parts under Slurm plus merge":
# a real one-node Slurm cluster (tests/slurm_cluster.sh) runs a full-size
# encode as an array of PARTS tasks of one CPU each (tools/cluster/
# encode_slurm.sh), then `ptlf merge`; with ONE_RUN=1 the same encode runs
# once outside Slurm (--threads = all CPUs) and the two files are compared
# byte for byte. Prints the array's wall time, each task's wall time and
# peak memory, the merge's wall time, bytes, bytes per camera-pixel.
#
#   sudo sh bench/slurm_bench.sh [PARTS] ENCODE ARGS...
#   e.g. sh bench/slurm_bench.sh 4 builtin --cameras 642 --lights 42 --size 256
#
# (make bench-slurm runs the two configurations of the README.)
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
ptlf=$repo/build/ptlf
[ -x "$ptlf" ] || { echo "slurm_bench: build first (make)" >&2; exit 1; }
parts=4
case ${1:-} in [0-9]*) parts=$1; shift ;; esac
[ $# -ge 1 ] || { echo "usage: slurm_bench.sh [PARTS] ENCODE ARGS..." >&2; exit 2; }
me=slurm_bench
. "$repo/tests/slurm_cluster.sh"
# a copy of the tool, so a rebuild during this long run does not change it
cp "$ptlf" "$tmp/ptlf"
ptlf=$tmp/ptlf
export MESA_SHADER_CACHE_DISABLE=true
# each task under /usr/bin/time, so its peak memory is known
cat > "$tmp/timed_ptlf" <<W
#!/bin/sh
exec /usr/bin/time -f "task wall %e s, cpu %U+%S s, peak %M KiB" "$ptlf" "\$@"
W
chmod 755 "$tmp/timed_ptlf"
echo "slurm_bench: load $(cut -d' ' -f1-3 /proc/loadavg); $parts parts of: $*"
s=$(date +%s.%N)
sbatch --wait --array=0-$((parts - 1)) --cpus-per-task=1 --chdir="$repo" \
    --output="$tmp/jobs/task-%a.log" --export=ALL,PTLF="$tmp/timed_ptlf" \
    "$repo/tools/cluster/encode_slurm.sh" "$parts" "$tmp/parts" "$@" >/dev/null \
    || fail "the array job failed"
e=$(date +%s.%N)
echo "slurm_bench: array of $parts tasks: wall $(echo "$e - $s" | bc) s"
for f in "$tmp"/jobs/task-*.log; do echo "  $(basename "$f" .log): $(grep 'task wall' "$f")"; done
"$ptlf" merge --status "$tmp"/parts/part-*.ptlf | tail -1
s=$(date +%s.%N)
/usr/bin/time -f "merge wall %e s, peak %M KiB" "$ptlf" merge -q "$tmp"/parts/part-*.ptlf -o "$tmp/merged.ptlf"
e=$(date +%s.%N)
bytes=$(stat -c %s "$tmp/merged.ptlf")
echo "slurm_bench: merged $bytes bytes in $(echo "$e - $s" | bc) s"
echo "slurm_bench: $(echo "scale=3; $bytes / $("$ptlf" info "$tmp/merged.ptlf" | awk "/^cameras:/ {print \$2; exit}")" | bc) bytes a camera" 
if [ "${ONE_RUN:-0}" = 1 ]; then
    s=$(date +%s.%N)
    /usr/bin/time -f "one run wall %e s, peak %M KiB" "$ptlf" encode "$@" -q --threads "$cpus" -o "$tmp/one.ptlf"
    e=$(date +%s.%N)
    echo "slurm_bench: one run $(echo "$e - $s" | bc) s"
    cmp "$tmp/merged.ptlf" "$tmp/one.ptlf" || fail "the merged file differs from the one-run encode"
    echo "slurm_bench: merged file equals the one-run encode"
fi
echo "slurm_bench: load $(cut -d' ' -f1-3 /proc/loadavg)"
