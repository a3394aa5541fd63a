#!/bin/sh
# mesh_views_all.sh DIR [CAMERA COUNTS] - bench/mesh_view_quality.sh on
# the built-in torus and on every mesh in DIR (and its folders one level
# down) that has UVs or can get them: .drc, .obj, .ply, .gltf, .glb. The
# options: the bust's `--uv spherical` and the car's `--flip-v` as the
# other benchmarks give them, `--uv box` for any other mesh without UVs
# (what `ptlf render-mesh` says when it refuses one); a mesh the tools
# refuse otherwise is skipped with their message. Environment as for
# mesh_view_quality.sh (SIZE, OUT, MODELS, VIEWS, LF_CACHE, SHEETS).
set -u
B=${B:-build}
DIR=$1
COUNTS=${2:-"12 42 162"}
sh bench/mesh_view_quality.sh builtin "" "$COUNTS" || exit 1
if [ ! -d "$DIR" ]; then
    echo "bench-mesh-views: $DIR absent, only the built-in mesh measured"
    exit 0
fi
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
for f in "$DIR"/* "$DIR"/*/*; do
    case $f in
        *.drc | *.obj | *.ply | *.gltf | *.glb) ;;
        *) continue ;;
    esac
    [ -f "$f" ] || continue
    case $(basename "$f") in
        demosthenes*) o="--uv spherical" ;;
        car.drc) o="--flip-v" ;;
        *) o="" ;;
    esac
    if ! "$B/ptlf" render-mesh "$f" $o --size 16 -o "$T/probe.png" 2>"$T/err" >/dev/null; then
        if grep -q "no texture coordinates" "$T/err"; then
            o="$o --uv box"
        else
            echo "bench-mesh-views: $f skipped: $(cat "$T/err")"
            continue
        fi
    fi
    sh bench/mesh_view_quality.sh "$f" "$o" "$COUNTS" ||
        echo "bench-mesh-views: $f ($o) failed"
done
