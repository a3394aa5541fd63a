#!/bin/sh
# view_oracle.sh [CAMERAS] - how far fewer probes could take the novel
# views: callgrind instructions per pixel of the bench views (512x512,
# generic x86-64, as bench-view-speed counts them) with the renderer as it
# is, and with two oracles patched into a copy of it
# (bench/view_oracle.patch): each view is rendered once to record every
# pixel's hit, then counted again with the background pixels skipped for
# free (mode 3), and with the object pixels given their hit too, no depth
# search at all (mode 2: what is left is the ray, the triangle, the
# cameras' frames, the shading probes, the relight and the blend). No
# search, however clever, costs less than mode 2.
# usage: sh bench/view_oracle.sh 42   (after make build; VIEWS=20)
set -eu
B=${B:-build}
N=${1:-42}
VIEWS=${VIEWS:-20}
CC=${CC:-cc}
command -v valgrind >/dev/null || { echo "view_oracle: no valgrind"; exit 0; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/src" "$T/obj"
cp -r runtime bench "$T/src/"
if ! (cd "$T/src" && patch -s -p1 --no-backup-if-mismatch) <bench/view_oracle.patch; then
    echo "view_oracle: bench/view_oracle.patch no longer applies to runtime/render_rows.c and bench/view_speed.c: remake it"
    exit 1
fi
for f in "$T"/src/runtime/*.c; do
    $CC -std=c99 -O3 -I"$T/src/runtime" -c "$f" -o "$T/obj/$(basename "$f" .c).o"
done
ENC_INC=$(for d in encoder/*/; do printf -- '-I%s ' "${d%/}"; done)
LIBS="-lzstd -llapacke -llapack -lpng -ljpeg -lgif -lm -ldraco -lOSMesa -lstdc++ -lpthread"
# shellcheck disable=SC2086
$CC -std=c11 -O2 -D_GNU_SOURCE -I"$T/src/runtime" $ENC_INC -o "$T/vs" \
    "$T/src/bench/view_speed.c" "$B/libptlf_encoder.a" "$T"/obj/*.o $LIBS
echo "== novel views 512x512, $N cameras, $VIEWS views: callgrind instructions per pixel (generic x86-64)"
printf '%-26s %10s %18s %22s\n' file "as it is" "background free" "background, hits free"
for f in "$B/bench/speed-$N.ptlf" "$B/bench/speed-q9-$N.ptlf"; do
    printf '%-26s' "$(basename "$f")"
    for mw in 0:10 3:18 2:22; do # mode:column width
        ORACLE=${mw%:*} valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$T/cg" \
            "$T/vs" "$f" --size 512 --views "$VIEWS" --callgrind >/dev/null 2>"$T/log"
        c=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$T/log")
        printf ' %*d' "${mw#*:}" $((c / VIEWS / 262144))
    done
    echo
done
