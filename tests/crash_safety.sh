#!/bin/sh
# crash_safety.sh - output files are all or nothing: `kill -9` at random
# points of `ptlf synth` and `ptlf import`, a file size limit (a full
# quota) and a full file system leave an existing destination either
# untouched or replaced by a complete, valid file.
# Usage: crash_safety.sh path/to/ptlf
set -u
PTLF=${1:-build/ptlf}
T=$(mktemp -d)
trap 'umount "$T/small" 2>/dev/null; rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

"$PTLF" synth --cameras 12 --size 16 -q -o "$T/old.ptlf" || { echo "cannot make a file" >&2; exit 1; }

# The destination after an interrupted or failed write: the old file
# byte for byte, or a new file that verifies.
check_dest() {
    if cmp -s "$T/old.ptlf" "$T/dest.ptlf"; then
        ok
    elif "$PTLF" verify -q "$T/dest.ptlf" 2>/dev/null; then
        ok
    else
        no "$1: destination is neither the old file nor a valid new one"
    fi
}

# kill_at NAME "DELAYS" CMD...: for each delay, start CMD (which writes
# $T/dest.ptlf over a copy of the old file), kill -9 it after the delay,
# and check the destination; then drop the temporaries the kills left.
kill_at() {
    name=$1
    delays=$2
    shift 2
    for delay in $delays; do
        cp "$T/old.ptlf" "$T/dest.ptlf"
        "$@" 2>/dev/null &
        pid=$!
        sleep "$delay"
        kill -9 "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        check_dest "$name killed after ${delay}s"
    done
    rm -f "$T"/dest.ptlf.tmp.*
}

# 1. kill -9 at spread-out moments of a ~2 s acquisition.
kill_at synth "0.05 0.2 0.4 0.7 1.0 1.3 1.7 2.2 3.0" \
    "$PTLF" synth --cameras 42 --size 64 -q -o "$T/dest.ptlf"

# 2. The same for the OSMesa acquisition of the built-in mesh.
if "$PTLF" encode --help >/dev/null 2>&1; then
    kill_at encode "0.1 0.5 1.0 1.8 2.8" env MESA_SHADER_CACHE_DISABLE=true \
        "$PTLF" encode builtin --cameras 12 --lights 12 --size 96 -q -o "$T/dest.ptlf"
fi

# 3. The same for import of a real PTM, when the data is there.
PTM=${PTLF_SHARED:-../shared}/data/ptm/Athenian_Tetradrachma_Obv.ptm
if [ -r "$PTM" ]; then
    kill_at import "0.05 0.3 0.6 0.9 1.2" "$PTLF" import "$PTM" -o "$T/dest.ptlf"
else
    echo "crash_safety: skipped import kills: $PTM is absent"
fi

# 4. A file size limit: a clear error, exit 1, old file kept, no temporary.
cp "$T/old.ptlf" "$T/dest.ptlf"
( ulimit -f 64; "$PTLF" synth --cameras 42 --size 64 -q --zstd 0 -o "$T/dest.ptlf" ) 2>"$T/err"
rc=$?
[ $rc -eq 1 ] && ok || no "size limit: exit $rc, expected 1"
grep -qi "too large\|space" "$T/err" && ok || no "size limit: message '$(cat "$T/err")'"
cmp -s "$T/old.ptlf" "$T/dest.ptlf" && ok || no "size limit: destination changed"
ls "$T" | grep -q '\.tmp\.' && no "size limit: temporary file left" || ok

# 5. A full file system (a 256 KiB tmpfs), where mounting is allowed.
mkdir -p "$T/small"
if mount -t tmpfs -o size=256k tmpfs "$T/small" 2>/dev/null; then
    cp "$T/old.ptlf" "$T/small/dest.ptlf"
    "$PTLF" synth --cameras 42 --size 64 -q --zstd 0 -o "$T/small/dest.ptlf" 2>"$T/err"
    rc=$?
    [ $rc -eq 1 ] && ok || no "full disk: exit $rc, expected 1"
    grep -qi "space" "$T/err" && ok || no "full disk: message '$(cat "$T/err")'"
    cmp -s "$T/old.ptlf" "$T/small/dest.ptlf" && ok || no "full disk: destination changed"
    ls "$T/small" | grep -q '\.tmp\.' && no "full disk: temporary file left" || ok
else
    echo "crash_safety: skipped the full tmpfs: mount not permitted here"
fi

echo "crash safety: $pass passed, $fail failed"
[ $fail -eq 0 ]
