#!/bin/sh
# view_speed_vs.sh REV [CAMERAS] - novel-view speed of the runtime at git
# revision REV against the working tree's, side by side in one run: both
# built the same way (-O3 -march=native) into the same harness
# (bench/view_speed.c), run alternately three times over the same light
# field, so that a shared, noisy machine slows both alike. Prints each
# run's frames/s; the ratio is the figure to quote.
# usage: sh bench/view_speed_vs.sh 3d52fe8 42   (after `make build`)
set -eu
B=${B:-build}
REV=$1
N=${2:-42}
CC=${CC:-cc}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# every encoder folder is on the include path (the top Makefile's ENC_INC)
ENC_INC=$(for d in encoder/*/; do printf -- '-I%s ' "${d%/}"; done)
LIBS="-lzstd -llapacke -llapack -lpng -ljpeg -lgif -lm -ldraco -lOSMesa -lstdc++ -lpthread"
LF=$B/bench/speed-$N.ptlf
if [ ! -s "$LF" ]; then
    mkdir -p "$B/bench"
    "$B/ptlf" synth -q --model paper --cameras "$N" --lights 42 --size 128 --zstd 0 -o "$LF"
fi
mkdir -p "$T/old/src" "$T/new"
git archive "$REV" runtime | tar -x -C "$T/old/src"
for f in "$T"/old/src/runtime/*.c; do
    $CC -std=c99 -O3 -march=native -I"$T/old/src/runtime" -c "$f" -o "$T/old/$(basename "$f" .c).o"
done
for f in runtime/*.c; do
    $CC -std=c99 -O3 -march=native -Iruntime -c "$f" -o "$T/new/$(basename "$f" .c).o"
done
# the harness against each runtime's own header (struct layouts differ)
$CC -std=c11 -O2 -D_GNU_SOURCE -I"$T/old/src/runtime" $ENC_INC-o "$T/old/vs" \
    bench/view_speed.c "$B/libptlf_encoder.a" "$T"/old/*.o $LIBS
$CC -std=c11 -O2 -D_GNU_SOURCE -Iruntime $ENC_INC-o "$T/new/vs" \
    bench/view_speed.c "$B/libptlf_encoder.a" "$T"/new/*.o $LIBS
for i in 1 2 3; do
    printf '%-10s ' "$REV"; "$T/old/vs" "$LF" --size 512 | sed 's/;.*//'
    printf '%-10s ' "working"; "$T/new/vs" "$LF" --size 512 | sed 's/;.*//'
done
