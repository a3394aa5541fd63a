#!/bin/sh
# demo.sh - the main job on the built-in scene: acquire the procedural
# relief sphere as a 42x42 spherical PTM light field, render a turntable
# and a light orbit with the runtime, write PNG frames, contact sheets and
# animated GIFs, and measure quality against the ground truth.
set -eu
B=${B:-build}
OUT=${DEMO_DIR:-$B/demo}
SIZE=${DEMO_CAMERA_SIZE:-128}
VIEW=${DEMO_VIEW_SIZE:-256}
mkdir -p "$OUT"
t0=$(date +%s.%N)
now() { date +%s.%N; }
secs() { echo "$1 $2" | awk '{printf "%.1f", $2 - $1}'; }

echo "== 1. acquisition: 42 cameras x 42 lights, ${SIZE}x${SIZE} parabolic images"
t=$(now)
"$B/ptlf" synth --cameras 42 --lights 42 --size "$SIZE" --zstd 3 -o "$OUT/scene.ptlf"
t_acq=$(secs "$t" "$(now)")
"$B/ptlf" verify "$OUT/scene.ptlf"
"$B/ptlf" info "$OUT/scene.ptlf" | sed -n '1,12p'

echo "== 2. turntable: 24 views around the object, fixed light"
t=$(now)
"$B/ptlf" view "$OUT/scene.ptlf" --turntable 24 --size "${VIEW}x${VIEW}" --fov 28 \
    --eye 0,0.6,3.1 --light 0.5,0.6,0.6 -o "$OUT/turntable.png" --gif "$OUT/turntable.gif"
t_turn=$(secs "$t" "$(now)")

echo "== 3. light orbit: 24 lights around the object, fixed view"
t=$(now)
"$B/ptlf" view "$OUT/scene.ptlf" --light-orbit 24 --size "${VIEW}x${VIEW}" --fov 28 \
    --eye 0.8,0.5,3.0 --light 1,0.4,0.3 -o "$OUT/light-orbit.png" --gif "$OUT/light-orbit.gif"
t_orbit=$(secs "$t" "$(now)")

echo "== 4. one camera relit under a light sweep (the stored PTMs themselves)"
"$B/ptlf" relight "$OUT/scene.ptlf" --camera 0 --light-sweep 12 -o "$OUT/camera0-sweep.png"

echo "== 5. quality against the ground truth (novel views and lights outside the acquisition sets)"
if [ -x "$B/bench/view_quality" ]; then
    "$B/bench/view_quality" --views 8 --size "$SIZE" --out "$VIEW" --cameras 42
fi

size=$(wc -c <"$OUT/scene.ptlf")
echo "== summary"
echo "container:     $OUT/scene.ptlf, $size bytes ($(echo "$size $SIZE" | awk '{printf "%.2f", $1 / (42 * $2 * $2)}') bytes per camera-pixel)"
echo "acquisition:   ${t_acq} s"
echo "turntable:     ${t_turn} s for 24 frames ($OUT/turntable.png, turntable.gif, turntable-NNN.png)"
echo "light orbit:   ${t_orbit} s for 24 frames ($OUT/light-orbit.png, light-orbit.gif)"
echo "demo total:    $(secs "$t0" "$(now)") s"
if [ -f "$B/web/index.html" ]; then
    echo "== in the browser (make web; the same runtime compiled to WebAssembly)"
    echo "serve:         (cd $B && python3 -m http.server 8000)"
    echo "open:          http://localhost:8000/web/index.html?src=../${OUT#$B/}/scene.ptlf"
    echo "               drag to orbit, shift-drag for the light, wheel to zoom"
fi
