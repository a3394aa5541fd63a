#!/bin/sh
# parts_bench.sh - the measurements of README "Encoding on many machines"
# (issue 18), run once: per-camera cost of 642x42@256 and 162x162@512 from
# camera ranges, peak memory, a 4-part encode with GNU parallel plus the
# merge against the one-run file, and the merge against cp. About 15-25
# minutes on a 2-core machine. Usage: sh bench/parts_bench.sh (from the
# repository, after make).
cd "$(dirname "$0")/.."
P=$PWD/build/ptlf
B=${TMPDIR:-/tmp}/ptlf-parts-bench; mkdir -p $B
export MESA_SHADER_CACHE_DISABLE=true
t() { /usr/bin/time -f "wall %e s, peak %M KiB" "$@"; }
echo "== load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== A: 642 cameras x 42 lights @256, four ranges of 8 cameras"
for r in 0:8 160:168 320:328 480:488; do
  t $P encode builtin --cameras 642 --lights 42 --size 256 --cameras-range $r -o $B/a.ptlf 2>&1 | grep -E "bytes per|wall"
done
echo "== A0: setup only: 12 cameras x 42 @256, range 0:1"
t $P encode builtin --cameras 12 --lights 42 --size 256 --cameras-range 0:1 -o $B/a.ptlf 2>&1 | grep -E "bytes per|wall"
echo "== B: 162 cameras x 162 lights @512, two ranges of 2 cameras"
for r in 0:2 81:83; do
  t $P encode builtin --cameras 162 --lights 162 --size 512 --cameras-range $r -o $B/b.ptlf 2>&1 | grep -E "bytes per|wall"
done
rm -f $B/a.ptlf $B/b.ptlf
echo "== C: 162 cameras x 12 lights @256 zstd 0: one run, then 4 parts (GNU parallel -j2 --threads 1) + merge"
t $P encode builtin --cameras 162 --lights 12 --size 256 --zstd 0 -o $B/one.ptlf 2>&1 | grep -E "bytes per|wall"
rm -rf $B/four.ptlf.parts
s=$(date +%s.%N)
KEEP_PARTS=1 t sh tools/cluster/encode_parallel.sh 4 2 $B/four.ptlf builtin --cameras 162 --lights 12 --size 256 --zstd 0 2>&1 | grep -E "wall|merge:|cameras done"
e=$(date +%s.%N); echo "4 parts + merge: $(echo "$e - $s" | bc) s"
cmp $B/one.ptlf $B/four.ptlf && echo "cmp: identical ($(stat -c %s $B/one.ptlf) bytes)"
echo "== D: merge throughput against cp (same bytes, page cache warm, then sync)"
cat $B/four.ptlf.parts/*.ptlf > /dev/null
sync; s=$(date +%s.%N); t $P merge $B/four.ptlf.parts/part-*.ptlf -o $B/m.ptlf 2>&1 | grep -E "wall|merge:"; e=$(date +%s.%N); echo "merge: $(echo "$e - $s" | bc) s"
sync; s=$(date +%s.%N); t sh -c "cp $B/one.ptlf $B/c.ptlf && sync $B/c.ptlf" 2>&1; e=$(date +%s.%N); echo "cp+sync: $(echo "$e - $s" | bc) s"
rm -f $B/c.ptlf
sync; s=$(date +%s.%N); t sh -c "cat $B/four.ptlf.parts/part-*.ptlf > $B/c.ptlf && sync $B/c.ptlf" 2>&1; e=$(date +%s.%N); echo "cat parts+sync: $(echo "$e - $s" | bc) s ($(du -cb $B/four.ptlf.parts/part-*.ptlf | tail -1 | cut -f1) bytes)"
cmp $B/m.ptlf $B/one.ptlf && echo "merge output identical"
rm -f $B/c.ptlf $B/m.ptlf
echo "== load $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf $B
