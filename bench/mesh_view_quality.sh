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
# LIGHTS 42 acquisition lights, MODELS "quad9" the --model of each encode,
# e.g. "quad9 paper" for both against the same ground truth; SHEETS DIR: truth | result | error sheets
# of the first 4 views, render-mesh ones as sheet-gt-I.png (truth at the
# view size | the same truth at 1/MAG, magnified | error) and light field
# ones as sheet-lf-CAMERAS-MODEL-I.png; LF_CACHE DIR: keep the ground
# truths and light fields there and reuse them, so that runtimes can be
# compared on the same files without encoding again)
set -eu
B=${B:-build}
MESH=$1
OPTS=$2
COUNTS=${3:-"12 42 162"}
VIEWS=${VIEWS:-20}
SIZE=${SIZE:-128}
OUT=${OUT:-256}
LIGHTS=${LIGHTS:-42}
MODELS=${MODELS:-quad9}
# the views magnify the cameras about OUT/SIZE times (both frame the object
# alike: cameras fill 92% with the bounding sphere, views at 4.2 with 30
# degrees about 91%)
MAG=$((OUT / SIZE))
[ $((MAG * SIZE)) -eq "$OUT" ] || MAG=1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
KEY=""
if [ -n "${LF_CACHE:-}" ]; then
    mkdir -p "$LF_CACHE"
    KEY=$(printf '%s|%s|%s|%s|%s|%s' "$MESH" "$OPTS" "$VIEWS" "$SIZE" "$OUT" "$LIGHTS" | cksum | cut -d' ' -f1)
fi
# cached NAME: does LF_CACHE hold NAME? keep FILE NAME: put it there
cached() { [ -n "$KEY" ] && [ -s "$LF_CACHE/$KEY-$1" ]; }
keep() {
    if [ -n "$KEY" ]; then
        cp "$1" "$LF_CACHE/$KEY-$2.tmp.$$" && mv "$LF_CACHE/$KEY-$2.tmp.$$" "$LF_CACHE/$KEY-$2"
    fi
}
echo "novel views of $MESH ($OPTS), $VIEWS views ${OUT}x${OUT}, cameras ${SIZE}x${SIZE}, $LIGHTS lights"
# PSNR of the summed squared error of img_compare lines (not the mean of
# per-view PSNRs), and their mean SSIM
POOL='{ px += $3; sse += $3 * 3 * 65025 / exp(log(10) * $1 / 10); ss += $2; k++ }
    END { printf "%.2f %.4f\n", 10 * log(65025 / (sse / (3 * px))) / log(10), ss / k }'
# The views and their ground truth, the same for every camera count: eyes
# on a sphere of radius 4.2 (outside the cameras' 3.0), lights all around,
# golden-angle spirals, so none is an acquisition one. Magenta background:
# black is a legitimate shadow colour, so the object mask must not be "not
# black". With MAG > 1, also the ground truth at 1/MAG of the view size,
# magnified back: what magnifying the cameras costs on its own.
i=0
while [ $i -lt "$VIEWS" ]; do
    eye=$(awk -v i=$i -v n="$VIEWS" 'BEGIN{z=0.6*(1-2*(i+0.5)/n); r=sqrt(1-z*z); a=i*2.39996323+0.3; printf "%.5f,%.5f,%.5f", 4.2*r*cos(a), 4.2*z, 4.2*r*sin(a)}')
    light=$(awk -v i=$i -v n="$VIEWS" 'BEGIN{z=1-2*(i+0.5)/n; r=sqrt(1-z*z); a=i*2.39996323+1.9; printf "%.5f,%.5f,%.5f", r*cos(a), z, r*sin(a)}')
    echo "$eye $light" >>"$T/views"
    if cached "gt$i.png"; then
        cp "$LF_CACHE/$KEY-gt$i.png" "$T/gt$i.png"
    else
        "$B/ptlf" render-mesh "$MESH" $OPTS --eye "$eye" --light "$light" --fov 30 --size "$OUT" --background 255,0,255 -o "$T/gt$i.png" >/dev/null 2>&1
        keep "$T/gt$i.png" "gt$i.png"
    fi
    if [ "$MAG" -gt 1 ]; then
        "$B/ptlf" render-mesh "$MESH" $OPTS --eye "$eye" --light "$light" --fov 30 --size $((OUT / MAG)) --background 255,0,255 -o "$T/gt-small.png" >/dev/null 2>&1
        if [ -n "${SHEETS:-}" ] && [ $i -lt 4 ]; then
            PTLF_SHEET="$SHEETS/sheet-gt-$i.png" "$B/bench/img_compare" --magnify "$T/gt-small.png" "$T/gt$i.png" 255,0,255 >>"$T/mag"
        else
            "$B/bench/img_compare" --magnify "$T/gt-small.png" "$T/gt$i.png" 255,0,255 >>"$T/mag"
        fi
    fi
    i=$((i + 1))
done
printf '%8s %6s %10s %9s %8s %10s\n' cameras model "file MB" "PSNR dB" SSIM "ms/view"
for n in $COUNTS; do
  for model in $MODELS; do
    if cached "lf-$n-$model.ptlf"; then
        cp "$LF_CACHE/$KEY-lf-$n-$model.ptlf" "$T/lf.ptlf"
    else
        "$B/ptlf" encode "$MESH" $OPTS --model "$model" --cameras "$n" --lights "$LIGHTS" --size "$SIZE" -q -o "$T/lf.ptlf" >/dev/null
        keep "$T/lf.ptlf" "lf-$n-$model.ptlf"
    fi
    i=0
    while read -r eye light; do
        "$B/ptlf" view "$T/lf.ptlf" ${VIEW_OPTS:-} --eye "$eye" --light "$light" --fov 30 --size "${OUT}x${OUT}" --background 255,0,255 -o "$T/lf.png" 2>"$T/view.log" >/dev/null
        if [ -n "${SHEETS:-}" ] && [ $i -lt 4 ]; then
            PTLF_SHEET="$SHEETS/sheet-lf-$n-$model-$i.png" "$B/bench/img_compare" "$T/lf.png" "$T/gt$i.png" 255,0,255 >>"$T/scores"
        else
            "$B/bench/img_compare" "$T/lf.png" "$T/gt$i.png" 255,0,255 >>"$T/scores"
        fi
        sed -n 's/.* \([0-9.]*\) ms per frame.*/\1/p' "$T/view.log" >>"$T/ms"
        i=$((i + 1))
    done <"$T/views"
    set -- $(awk "$POOL" "$T/scores") $(awk '{ s += $1 } END { print s / NR }' "$T/ms")
    awk -v n="$n" -v m="$model" -v mb="$(wc -c <"$T/lf.ptlf")" -v p="$1" -v ss="$2" -v ms="$3" \
        'BEGIN { printf "%8d %6s %10.2f %9.2f %8.4f %10.1f\n", n, m, mb / 1e6, p, ss, ms }'
    rm -f "$T/scores" "$T/ms"
  done
done
if [ "$MAG" -gt 1 ]; then
    set -- $(awk "$POOL" "$T/mag")
    echo "ground truth rendered $((OUT / MAG))x$((OUT / MAG)), magnified to ${OUT}x${OUT}: $1 dB, SSIM $2 (the magnification alone)"
fi
