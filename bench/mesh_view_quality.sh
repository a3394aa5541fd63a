#!/bin/sh
# mesh_view_quality.sh - novel views of an acquired mesh against ground
# truth: `ptlf encode` acquires MESH as a light field for each camera
# count, then for VIEWS views and lights outside the acquisition sets the
# runtime's `ptlf view` is compared with the OSMesa render of the mesh
# itself (`ptlf render-mesh`, same camera and light). Prints PSNR and SSIM
# over the pixels where either image shows the object (both rendered on a
# magenta background, so that shadowed object pixels count); and, when the
# views magnify the cameras an integer factor, what that magnification
# alone costs: the ground truth rendered that much smaller and magnified.
# usage: mesh_view_quality.sh MESH "ENCODE OPTIONS" [CAMERA COUNTS]
# (environment: VIEWS 20, SIZE 128 camera pixels, OUT 256 view pixels,
# LIGHTS 42 acquisition lights)
set -eu
B=${B:-build}
MESH=$1
OPTS=$2
COUNTS=${3:-"12 42 162"}
VIEWS=${VIEWS:-20}
SIZE=${SIZE:-128}
OUT=${OUT:-256}
LIGHTS=${LIGHTS:-42}
# the views magnify the cameras about OUT/SIZE times (both frame the object
# alike: cameras fill 92% with the bounding sphere, views at 4.2 with 30
# degrees about 91%)
MAG=$((OUT / SIZE))
[ $((MAG * SIZE)) -eq "$OUT" ] || MAG=1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "novel views of $MESH ($OPTS), $VIEWS views ${OUT}x${OUT}, cameras ${SIZE}x${SIZE}, $LIGHTS lights"
printf '%8s %10s %9s %8s %10s\n' cameras "file MB" "PSNR dB" SSIM "ms/view"
for n in $COUNTS; do
    "$B/ptlf" encode "$MESH" $OPTS --cameras "$n" --lights "$LIGHTS" --size "$SIZE" -q -o "$T/lf.ptlf" >/dev/null
    psnr_sum=0
    sse_list=""
    i=0
    while [ $i -lt "$VIEWS" ]; do
        # eyes on a sphere of radius 4.2 (outside the cameras' 3.0), lights
        # all around: golden-angle spirals, so none is an acquisition one
        eye=$(awk -v i=$i -v n="$VIEWS" 'BEGIN{z=0.6*(1-2*(i+0.5)/n); r=sqrt(1-z*z); a=i*2.39996323+0.3; printf "%.5f,%.5f,%.5f", 4.2*r*cos(a), 4.2*z, 4.2*r*sin(a)}')
        light=$(awk -v i=$i -v n="$VIEWS" 'BEGIN{z=1-2*(i+0.5)/n; r=sqrt(1-z*z); a=i*2.39996323+1.9; printf "%.5f,%.5f,%.5f", r*cos(a), z, r*sin(a)}')
        # magenta background on both: black is a legitimate shadow colour,
        # so the object mask must not be "not black"
        "$B/ptlf" render-mesh "$MESH" $OPTS --eye "$eye" --light "$light" --fov 30 --size "$OUT" --background 255,0,255 -o "$T/gt.png" >/dev/null 2>&1
        "$B/ptlf" view "$T/lf.ptlf" --eye "$eye" --light "$light" --fov 30 --size "${OUT}x${OUT}" --background 255,0,255 -o "$T/lf.png" 2>"$T/view.log" >/dev/null
        "$B/bench/img_compare" "$T/lf.png" "$T/gt.png" 255,0,255 >>"$T/scores"
        # once per mesh: the ground truth itself at 1/MAG of the view size,
        # magnified back (what magnifying the cameras costs on its own)
        if [ "$MAG" -gt 1 ] && [ ! -f "$T/mag.done" ]; then
            "$B/ptlf" render-mesh "$MESH" $OPTS --eye "$eye" --light "$light" --fov 30 --size $((OUT / MAG)) --background 255,0,255 -o "$T/gt-small.png" >/dev/null 2>&1
            "$B/bench/img_compare" --magnify "$T/gt-small.png" "$T/gt.png" 255,0,255 >>"$T/mag"
        fi
        sed -n 's/.* \([0-9.]*\) ms per frame.*/\1/p' "$T/view.log" >>"$T/ms"
        i=$((i + 1))
    done
    # PSNR of the summed squared error (not the mean of per-view PSNRs)
    awk -v n="$n" -v mb="$(wc -c <"$T/lf.ptlf")" 'NR==FNR { px += $3; sse += $3 * 3 * 65025 / exp(log(10) * $1 / 10); ss += $2; k++; next } { ms += $1; m++ }
        END { printf "%8d %10.2f %9.2f %8.4f %10.1f\n", n, mb/1e6, 10*log(65025/(sse/(3*px)))/log(10), ss/k, ms/m }' "$T/scores" "$T/ms"
    rm -f "$T/scores" "$T/ms"
    [ "$MAG" -gt 1 ] && touch "$T/mag.done"
done
if [ "$MAG" -gt 1 ]; then
    awk -v s=$((OUT / MAG)) -v o="$OUT" '{ px += $3; sse += $3 * 3 * 65025 / exp(log(10) * $1 / 10); ss += $2; k++ }
        END { printf "ground truth rendered %dx%d, magnified to %dx%d: %.2f dB, SSIM %.4f (the magnification alone)\n", s, s, o, o, 10*log(65025/(sse/(3*px)))/log(10), ss/k }' "$T/mag"
fi
