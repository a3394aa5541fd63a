#!/bin/sh
# view_diag.sh - bench/view_diag.c on the light field and views of
# bench/mesh_view_quality.sh: where the novel views of MESH lose against
# the acquisition cameras relit. The light field comes from LF_CACHE (made
# there by mesh_view_quality.sh first when it is missing), so the views
# are those the benchmark scores.
# usage: view_diag.sh MESH "ENCODE OPTIONS" [CAMERAS]
# (environment as mesh_view_quality.sh: LF_CACHE (required), VIEWS 20,
# SIZE 128, OUT 256, LIGHTS 42, MODEL quad9; DIAG_OPTS more view_diag
# options, e.g. "--every 7 --test-lights 20 --sheets DIR" or "--truth-shadow 0")
set -eu
B=${B:-build}
MESH=$1
OPTS=$2
N=${3:-42}
VIEWS=${VIEWS:-20}
SIZE=${SIZE:-128}
OUT=${OUT:-256}
LIGHTS=${LIGHTS:-42}
MODEL=${MODEL:-quad9}
: "${LF_CACHE:?view_diag.sh: set LF_CACHE (the light fields of mesh_view_quality.sh)}"
KEY=$(printf '%s|%s|%s|%s|%s|%s' "$MESH" "$OPTS" "$VIEWS" "$SIZE" "$OUT" "$LIGHTS" | cksum | cut -d' ' -f1)
LF=$LF_CACHE/$KEY-lf-$N-$MODEL.ptlf
if [ ! -s "$LF" ]; then
    MODELS=$MODEL sh bench/mesh_view_quality.sh "$MESH" "$OPTS" "$N" >/dev/null
fi
"$B/bench/view_diag" "$MESH" $OPTS --lf "$LF" --views "$VIEWS" --out "$OUT" ${DIAG_OPTS:-}
