#!/bin/sh
# test_image.sh - `ptlf info`, `verify` and `relight` on profile 4
# IMAGE_MODEL files (spec 1.2 §16) of every basis and layout, written by
# the encoder's ptlf_image_write (tests/cli/p4_sample.c): info names the
# basis, k, layout, planes and min_lz, the srcf format and the META
# source; verify passes; relight writes a PNG of the image's size, and
# the viewer modes run (diffuse gain refused but for PTM6). Usage: test_image.sh path/to/ptlf path/to/p4_sample
set -u
ptlf=$(realpath "${1:-build/ptlf}")
sample=$(realpath "${2:-build/tests/p4_sample}")
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
t=$(mktemp -d /tmp/ptlf-image.XXXXXX)
trap 'rm -rf "$t"' EXIT

for spec in "quad9 9 lum 0" "quad9 9 rgb 0" "ptm6 6 lum 0" "ptm6 6 rgb 0" \
            "hsh 4 rgb 0" "hsh 9 rgb 0" "hsh 16 lum 0" "sh 4 lum 0" "sh 9 rgb 0" \
            "rbf 27 mrgb 30" "rbf 3 mrgb 1" "bilinear 9 mrgb 8"; do
    # shellcheck disable=SC2086
    set -- $spec
    f="$t/$1-$2-$3.ptlf"
    planes=$2
    [ "$3" = rgb ] && planes=$(($2 * 3))
    for z in 0 3; do
        "$sample" "$1" "$2" "$3" 33 17 "$4" 7 "$f" $z || { no "p4_sample $spec"; continue; }
        "$ptlf" info "$f" > "$t/info" 2>&1 \
            && grep -q "profile:       IMAGE_MODEL" "$t/info" \
            && grep -q "model:         $1, $2 terms, layout $3, $planes planes" "$t/info" \
            && grep -q "min_lz:" "$t/info" \
            && grep -q "source file:   rti (srcf" "$t/info" \
            && grep -q "source = p4_sample" "$t/info" \
            && grep -q "version:       1.2" "$t/info" \
            && ok || no "info $spec (zstd $z): $(cat "$t/info")"
        "$ptlf" info --json "$f" > "$t/json" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["profile"] == "IMAGE_MODEL" and d["model"] == sys.argv[2], d
assert d["coef_count"] == int(sys.argv[3]) and d["layout"] == sys.argv[4], d
assert d["plane_count"] == int(sys.argv[5]) and d["source_format"] == "rti", d
' "$t/json" "$1" "$2" "$3" "$planes" && ok || no "info --json $spec"
        "$ptlf" verify "$f" > "$t/out" 2>&1 && ok || no "verify $spec: $(cat "$t/out")"
        rm -f "$t/o.png"
        "$ptlf" relight "$f" --light 0.3,-0.2,1 -o "$t/o.png" > "$t/out" 2>&1 \
            && [ -s "$t/o.png" ] \
            && python3 -c '
import struct, sys
b = open(sys.argv[1], "rb").read()
assert b[:8] == b"\x89PNG\r\n\x1a\n"
w, h = struct.unpack(">II", b[16:24])
assert (w, h) == (33, 17), (w, h)
' "$t/o.png" && ok || no "relight $spec: $(cat "$t/out")"
        # the viewer modes (test_image_modes.sh checks their values):
        # normals and specular for every basis, diffuse gain for PTM6
        for mode in normals specular diffuse-gain; do
            rm -f "$t/m.png"
            "$ptlf" relight "$f" --light 0.3,0.2,1 --mode $mode -o "$t/m.png" > "$t/out" 2>&1
            rc=$?
            if [ $mode = diffuse-gain ] && [ "$1" != ptm6 ]; then
                [ $rc -eq 1 ] && grep -q "diffuse-gain is defined on the PTM biquadratic" "$t/out" \
                    && [ ! -e "$t/m.png" ] && ok || no "relight --mode $mode $spec refused: $(cat "$t/out")"
            else
                [ $rc -eq 0 ] && [ -s "$t/m.png" ] && ok || no "relight --mode $mode $spec: $(cat "$t/out")"
            fi
        done
    done
done
"$ptlf" relight "$t/hsh-9-rgb.ptlf" --light-sweep 4 -o "$t/sweep.gif" > "$t/out" 2>&1 \
    && ok || no "relight --light-sweep: $(cat "$t/out")"

echo "test_image.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
