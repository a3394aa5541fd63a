#!/bin/sh
# rti_import_bench.sh PTLF [SHARED] - `ptlf import` of every .rti file and
# relight folder in SHARED/data (rti/*.rti, relight/*/): wall time and
# container size at zstd 3 and 19, in bytes per pixel against the source's
# own size on disk. One run each on a shared machine: a rough figure.
set -eu
P=${1:-build/ptlf}
SH=${2:-../shared}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
printf "%-10s %9s %11s %8s | %9s %7s %8s | %9s %7s %8s\n" source pixels "source B" "B/px" \
    "zstd 3 B" "B/px" "time s" "zstd 19 B" "B/px" "time s"
for src in "$SH"/data/rti/*.rti "$SH"/data/relight/*/; do
    [ -e "$src" ] || continue
    name=$(basename "$src" .rti)
    if [ -d "$src" ]; then sb=$(cat "$src"/* | wc -c); else sb=$(wc -c < "$src"); fi
    line=""
    for z in 3 19; do
        t0=$(date +%s.%N)
        "$P" import "$src" -o "$T/$name.ptlf" --zstd $z 2>/dev/null
        t1=$(date +%s.%N)
        b=$(wc -c < "$T/$name.ptlf")
        px=$("$P" info "$T/$name.ptlf" | sed -n 's/^ *0: \([0-9]*\)x\([0-9]*\) planar.*/\1 \2/p')
        set -- $px
        n=$(( $1 * $2 ))
        line="$line $(echo "$b $n $t0 $t1" | awk '{printf "| %9d %7.2f %8.2f ", $1, $1/$2, $4-$3}')"
    done
    printf "%-10s %9d %11d %8.2f %s\n" "$name" "$n" "$sb" "$(echo "$sb $n" | awk '{print $1/$2}')" "$line"
done
