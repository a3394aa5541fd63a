#!/bin/sh
# demo.sh - the whole chain on the built-in mesh: `ptlf encode builtin`
# acquires the built-in torus with the brick-relief PTM as a 42x42
# spherical light field (OSMesa renders of the mesh from 42 cameras under
# 42 lights, per-pixel fit, quantisation, the container), then the runtime
# renders a turntable and a light orbit from it (PNG frames, contact sheets,
# animated GIFs), relights one stored camera under a light sweep, and
# novel views outside the acquisition sets are set beside the ground truth
# (`ptlf render-mesh builtin`, same eye, light, fov and size) as
# truth | view | error sheets with PSNR and SSIM over the object's pixels.
# Environment: B (build), DEMO_DIR (B/demo), DEMO_CAMERA_SIZE (256),
# DEMO_VIEW_SIZE (256), DEMO_LIGHTS (42), DEMO_VIS_DIRS (162), DEMO_ZSTD (3),
# DEMO_SHADOW_SIZE (128; empty: the encoder's default, the camera size),
# DEMO_TRUTH_VIEWS (4).
# Measured on 2 loaded cores (load 4-6), `ptlf encode` at 256x256: 162
# visibility directions with 256 shadow maps 85 s; 128 shadow maps 73 s,
# the same PSNR within 0.2 dB; 42 directions 46 s but 2 dB worse (cast
# shadows inside the ring lit that the truth has dark).
set -eu
B=${B:-build}
OUT=${DEMO_DIR:-$B/demo}
SIZE=${DEMO_CAMERA_SIZE:-256}
VIEW=${DEMO_VIEW_SIZE:-256}
LIGHTS=${DEMO_LIGHTS:-42}
VIS=${DEMO_VIS_DIRS:-162}
ZSTD=${DEMO_ZSTD:-3}
SHADOW_SIZE=${DEMO_SHADOW_SIZE-128}
SHADOW=${SHADOW_SIZE:+--shadow-size $SHADOW_SIZE}
NTRUTH=${DEMO_TRUTH_VIEWS:-4}
LF=$OUT/scene.ptlf  # the name web/bench/*.mjs and the README expect
mkdir -p "$OUT"
now() { date +%s.%N; }
secs() { echo "$1 $2" | awk '{printf "%.1f", $2 - $1}'; }
t0=$(now)

# --model quad9 explicitly: spec 1.1 §15's model (profile 3), whatever the
# encoder's default is.
echo "== 1. acquisition: ptlf encode builtin, 42 cameras x $LIGHTS lights, ${SIZE}x${SIZE}, quad9, $VIS visibility directions (OSMesa render, fit, quantise, write)"
t=$(now)
"$B/ptlf" encode builtin --model quad9 --vis-dirs "$VIS" --cameras 42 --lights "$LIGHTS" \
    --size "$SIZE" --zstd "$ZSTD" $SHADOW -o "$LF"
t_acq=$(secs "$t" "$(now)")

echo "== 2. verify and info"
t=$(now)
"$B/ptlf" verify "$LF"
"$B/ptlf" info "$LF" | sed -n '1,14p'
t_ver=$(secs "$t" "$(now)")

# Views at distance 4.2 with a 30 degree field of view frame the object as
# the cameras do (about 91% of the frame), so a 256x256 view of 256x256
# cameras is not magnified.
echo "== 3. turntable: 24 views around the object, fixed light"
t=$(now)
"$B/ptlf" view "$LF" --turntable 24 --size "${VIEW}x${VIEW}" --fov 30 \
    --eye 0,1.6,3.9 --light 0.3,1,0.5 -o "$OUT/turntable.png" --gif "$OUT/turntable.gif"
t_turn=$(secs "$t" "$(now)")

echo "== 4. light orbit: 24 lights around the object, fixed view"
t=$(now)
"$B/ptlf" view "$LF" --light-orbit 24 --size "${VIEW}x${VIEW}" --fov 30 \
    --eye 1.1,1.8,3.6 --light 1,0.4,0.3 -o "$OUT/light-orbit.png" --gif "$OUT/light-orbit.gif"
t_orbit=$(secs "$t" "$(now)")

echo "== 5. one camera relit under a light sweep (the stored per-pixel models themselves)"
t=$(now)
"$B/ptlf" relight "$LF" --camera 0 --light-sweep 12 -o "$OUT/camera0-sweep.png"
t_sweep=$(secs "$t" "$(now)")

# As bench/mesh_view_quality.sh: eyes on a sphere of radius 4.2 (outside
# the cameras' 3.0) and lights all around, golden-angle spirals, so none is
# an acquisition one; both images on a magenta background, so that
# shadowed (black) object pixels count as object.
echo "== 6. truth | view | error: $NTRUTH novel eyes and lights, ptlf render-mesh builtin against ptlf view"
t=$(now)
rm -f "$OUT/truth-view.txt"
i=0
while [ $i -lt "$NTRUTH" ]; do
    eye=$(awk -v i=$i -v n="$NTRUTH" 'BEGIN{z=0.6*(1-2*(i+0.5)/n); r=sqrt(1-z*z); a=i*2.39996323+0.3; printf "%.5f,%.5f,%.5f", 4.2*r*cos(a), 4.2*z, 4.2*r*sin(a)}')
    light=$(awk -v i=$i -v n="$NTRUTH" 'BEGIN{z=1-2*(i+0.5)/n; r=sqrt(1-z*z); a=i*2.39996323+1.9; printf "%.5f,%.5f,%.5f", r*cos(a), z, r*sin(a)}')
    "$B/ptlf" render-mesh builtin --eye "$eye" --light "$light" --fov 30 --size "$VIEW" \
        --background 255,0,255 -o "$OUT/truth-$i.png" >/dev/null 2>&1
    "$B/ptlf" view "$LF" --eye "$eye" --light "$light" --fov 30 --size "${VIEW}x${VIEW}" \
        --background 255,0,255 -o "$OUT/view-$i.png" >/dev/null 2>&1
    set -- $(PTLF_SHEET="$OUT/truth-view-$i.png" "$B/bench/img_compare" "$OUT/view-$i.png" "$OUT/truth-$i.png" 255,0,255)
    echo "$1 $2 $3" >>"$OUT/truth-view.txt"
    printf 'view %d: eye %s light %s: PSNR %6.2f dB, SSIM %.4f over %d object pixels (%s)\n' \
        $i "$eye" "$light" "$1" "$2" "$3" "$OUT/truth-view-$i.png"
    i=$((i + 1))
done
# pooled: PSNR of the summed squared error (not the mean of the PSNRs), mean SSIM
pooled=$(awk '{ px += $3; sse += $3 * 3 * 65025 / exp(log(10) * $1 / 10); ss += $2; k++ }
    END { printf "PSNR %.2f dB, SSIM %.4f", 10 * log(65025 / (sse / (3 * px))) / log(10), ss / k }' "$OUT/truth-view.txt")
echo "all $NTRUTH: $pooled"
t_truth=$(secs "$t" "$(now)")

size=$(wc -c <"$LF")
echo "== summary"
echo "light field:   $LF, $size bytes ($(echo "$size $SIZE" | awk '{printf "%.2f", $1 / (42 * $2 * $2)}') bytes per camera-pixel; quad9, $VIS visibility directions, shadow maps ${SHADOW_SIZE:-$SIZE})"
echo "acquisition:   ${t_acq} s (ptlf encode builtin: render, fit, quantise, write)"
echo "verify, info:  ${t_ver} s"
echo "turntable:     ${t_turn} s for 24 frames ($OUT/turntable.png, turntable.gif, turntable-NNN.png)"
echo "light orbit:   ${t_orbit} s for 24 frames ($OUT/light-orbit.png, light-orbit.gif)"
echo "light sweep:   ${t_sweep} s ($OUT/camera0-sweep.png)"
echo "truth | view:  ${t_truth} s for $NTRUTH views ($OUT/truth-view-N.png): $pooled"
echo "demo total:    $(secs "$t0" "$(now)") s (load: $(uptime | sed 's/.*load average: //'))"
if [ -f "$B/web/index.html" ]; then
    echo "== in the browser (make web; the same runtime compiled to WebAssembly)"
    echo "serve:         (cd $B && python3 -m http.server 8000)"
    echo "open:          http://localhost:8000/web/index.html?src=../${OUT#$B/}/scene.ptlf"
    echo "               drag to orbit, shift-drag for the light, wheel to zoom"
fi
