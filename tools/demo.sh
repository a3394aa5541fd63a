#!/bin/sh
# demo.sh - the main job on the built-in scene: acquire it as a light field
# and show what the container holds.
set -eu
B=${B:-build}
OUT=${DEMO_DIR:-$B/demo}
mkdir -p "$OUT"
echo "== acquiring the built-in scene (42 cameras x 42 lights, 96x96)"
"$B/ptlf" synth --cameras 42 --lights 42 --size 96 -o "$OUT/scene.ptlf"
echo "== ptlf info"
"$B/ptlf" info "$OUT/scene.ptlf" | head -n 40
echo "== ptlf verify"
"$B/ptlf" verify "$OUT/scene.ptlf"
