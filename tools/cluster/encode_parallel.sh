#!/bin/sh
# encode_parallel.sh - a sharded `ptlf encode` with GNU parallel, then the
# merge. Every part is its own process and its own atomic file, so a rerun
# after an interruption encodes only the parts that are missing or do not
# verify (ptlf encode keeps a part that exists and verifies).
#
#   tools/cluster/encode_parallel.sh PARTS JOBS OUT.ptlf [ENCODE ARGS...]
#
#   PARTS  number of parts N (each encodes about C/N of the C cameras)
#   JOBS   parts run at once (on one machine: cores / --threads)
#   ENCODE ARGS  what `ptlf encode` would get, without -o and --part
#
# Parts go to OUT.parts/part-K.ptlf; they are removed after a merge that
# succeeded (KEEP_PARTS=1 keeps them). PTLF names the tool (default: the
# ptlf beside this script's repository's build/, else `ptlf` on PATH).
#
# On several machines: the same command with GNU parallel's --sshlogin,
# every machine seeing OUT.parts on a shared file system (NFS) and having
# the same ptlf build and Mesa (the merge refuses parts of another encoder
# or renderer version):
#
#   seq 0 $((N-1)) | parallel --sshlogin 8/node1,8/node2,: --workdir . \
#       ptlf encode MESH --ptm TEX --cameras 642 --threads 1 -q \
#           --part {}/$N -o OUT.parts/part-{}.ptlf
#   ptlf merge OUT.parts/part-*.ptlf -o OUT.ptlf
#
# ("8/node1": 8 jobs on node1; ":" is this machine.)
set -eu
[ $# -ge 3 ] || { sed -n '2,30p' "$0" >&2; exit 2; }
n=$1 jobs=$2 out=$3
shift 3
here=$(cd "$(dirname "$0")/../.." && pwd)
ptlf=${PTLF:-$here/build/ptlf}
[ -x "$ptlf" ] || ptlf=ptlf
command -v parallel >/dev/null || { echo "encode_parallel.sh: needs GNU parallel (apt-get install parallel)" >&2; exit 1; }
dir=$out.parts
mkdir -p "$dir"
# --halt now,fail=1: the first failing part stops the others; its message
# is on stderr. Threads: the cores shared out among the jobs.
cores=$(nproc)
threads=$(( cores / jobs )); [ "$threads" -ge 1 ] || threads=1
seq 0 $((n - 1)) | parallel --will-cite --halt now,fail=1 -j "$jobs" \
    "$ptlf" encode "$@" --threads "$threads" -q --part {}/"$n" -o "$dir"/part-{}.ptlf
parts=$(seq 0 $((n - 1)) | sed "s|.*|$dir/part-&.ptlf|")
# shellcheck disable=SC2086
"$ptlf" merge --status $parts >&2
# shellcheck disable=SC2086
"$ptlf" merge $parts -o "$out"
[ "${KEEP_PARTS:-0}" = 1 ] || { rm -f $parts; rmdir "$dir" 2>/dev/null || true; }
