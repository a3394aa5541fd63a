#!/bin/sh
# test_cli.sh - the ptlf tool end to end: exit codes, messages, JSON,
# verify catching damage, atomic output. Usage: test_cli.sh path/to/ptlf
set -u
PTLF=${1:-build/ptlf}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# expect CODE CMD...: run, compare the exit code
expect() {
    code_want=$1
    shift
    "$@" >"$T/out" 2>"$T/err"
    code_got=$?
    if [ "$code_got" -eq "$code_want" ]; then ok; else no "'$*' exited $code_got, expected $code_want: $(head -c 300 "$T/err")"; fi
}

V=tests/conformance/valid
I=tests/conformance/invalid

expect 0 "$PTLF" --version
grep -q "container format 1.0" "$T/out" && ok || no "--version does not name the format"
expect 0 "$PTLF" --help
expect 2 "$PTLF"
expect 2 "$PTLF" frobnicate
expect 2 "$PTLF" info
expect 2 "$PTLF" info --bogus x
expect 1 "$PTLF" info "$T/does-not-exist.ptlf"
grep -q "cannot open" "$T/err" && ok || no "missing file: no clear message"
: >"$T/empty.ptlf"
expect 1 "$PTLF" verify "$T/empty.ptlf"
grep -q "truncated" "$T/err" && ok || no "empty file: message does not say truncated"
expect 1 "$PTLF" verify /
printf 'hello, this is text and not a light field at all, really, it is long enough to be read as a header\n' >"$T/text.ptlf"
expect 1 "$PTLF" verify "$T/text.ptlf"
grep -q "PTLF_E_SIGNATURE" "$T/err" && ok || no "text file: not reported as bad identifier"

for f in "$V"/*.ptlf; do
    [ -e "$f" ] || { no "no valid vectors in $V"; break; }
    # profile 3 (spec 1.1 §15) included: the runtime opens it (PTLF_MODEL
    # is on in the tool's build)
    expect 0 "$PTLF" verify "$f"
    expect 0 "$PTLF" info "$f"
    expect 0 "$PTLF" info --json "$f"
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["version"][0]==1 and len(d["chunks"])==d["chunk_count"] and len(d["cameras"])==d["camera_count"]' "$T/out" && ok || no "info --json of $f is not valid JSON with matching counts"
done
for f in "$I"/*.ptlf; do
    [ -e "$f" ] || { no "no invalid vectors in $I"; break; }
    # verify's status: verify_status where its passes (spec §10) find
    # another fault first than decoding does, else status
    status=$(sed -n 's/^verify_status //p' "${f%.ptlf}.expect")
    [ -n "$status" ] || status=$(sed -n 's/^status //p' "${f%.ptlf}.expect")
    expect 1 "$PTLF" verify "$f"
    grep -q "$status" "$T/err" && ok || no "verify $f: message lacks $status: $(cat "$T/err")"
done

# Every single-byte change of a valid file is reported by verify.
f=$(ls "$V"/*.ptlf 2>/dev/null | head -n 1)
if [ -n "$f" ]; then
    size=$(wc -c <"$f")
    python3 - "$f" "$T" <<'PY'
import sys
src, t = sys.argv[1], sys.argv[2]
data = bytearray(open(src, 'rb').read())
for i in range(len(data)):
    d = bytearray(data)
    d[i] ^= 0x10
    open('%s/flip-%06d.ptlf' % (t, i), 'wb').write(d)
PY
    missed=0
    for g in "$T"/flip-*.ptlf; do
        if "$PTLF" verify -q "$g" 2>/dev/null; then missed=$((missed + 1)); fi
        rm -f "$g"
    done
    [ $missed -eq 0 ] && ok || no "verify missed $missed of $size flipped bytes in $f"
fi

# Atomic output: a failing write leaves an existing destination intact.
if "$PTLF" synth --help >/dev/null 2>&1; then
    echo "precious" >"$T/keep.ptlf"
    expect 0 "$PTLF" synth -o "$T/scene.ptlf"
    expect 0 "$PTLF" verify "$T/scene.ptlf"
    # /dev/full-like failure: a directory we cannot write into.
    mkdir "$T/ro" && chmod 555 "$T/ro"
    if [ "$(id -u)" -ne 0 ]; then
        expect 1 "$PTLF" synth -o "$T/ro/x.ptlf"
    fi
    ls "$T" | grep -q '\.tmp\.' && no "temporary file left behind" || ok
    [ "$(cat "$T/keep.ptlf")" = "precious" ] && ok || no "existing file changed"
fi

# ptlf view: views the runtime cannot render are refused with a message
# that says why, and no image is written
expect 0 "$PTLF" synth -q --cameras 12 --lights 12 --size 16 -o "$T/lf.ptlf"
expect 0 "$PTLF" view "$T/lf.ptlf" --eye 0,0.5,3.5 --light 0,1,1 --size 32x32 -o "$T/v.png"
[ -s "$T/v.png" ] && ok || no "view wrote no image"
expect 1 "$PTLF" view "$T/lf.ptlf" --eye 0,0.5,3.5 --light 0,1,1 --size 8000x10 --fov 120 -o "$T/wide.png"
grep -q "horizontally" "$T/err" && ok || no "wide view: no reason given: $(cat "$T/err")"
[ ! -e "$T/wide.png" ] && ok || no "refused view wrote an image"
expect 2 "$PTLF" view "$T/lf.ptlf" --eye 0,0.5,3.5 --light 0,1,1 --fov 179 -o "$T/fov.png"
expect 1 "$PTLF" view "$T/lf.ptlf" --eye 0,0,0.5 --light 0,1,1 -o "$T/inside.png"
grep -q "outside the camera sphere" "$T/err" && ok || no "eye inside: no reason given: $(cat "$T/err")"

# ptlf relight writes exactly the bytes of spec §9: every relight checksum
# of the conformance suite comes back from its PNG (relight_crc.py decodes
# the PNG and computes the CRC itself). --background paints the light
# field's background pixels (depth 0xFFFF) and nothing else.
python3 tests/cli/relight_crc.py "$PTLF" "$V" >"$T/crc" 2>&1 && ok || no "relight CRCs: $(grep FAIL "$T/crc" | head -n 3)"
expect 0 "$PTLF" relight "$T/lf.ptlf" --camera 0 --light 0,0,1 -o "$T/r.png"
expect 0 "$PTLF" relight "$T/lf.ptlf" --camera 0 --light 0,0,1 --background 255,0,255 -o "$T/rb.png"
expect 2 "$PTLF" relight "$T/lf.ptlf" --light 0,0,1 --background 300,0,0 -o "$T/rx.png"
python3 - "$T/r.png" "$T/rb.png" <<'PY' && ok || no "relight --background: wrong pixels"
import sys
sys.path.insert(0, "tests/cli")
from relight_crc import png_rgb
w, h, a = png_rgb(sys.argv[1])
_, _, b = png_rgb(sys.argv[2])
painted = [i for i in range(w * h) if a[3 * i:3 * i + 3] != b[3 * i:3 * i + 3]]
# a 16x16 parabolic camera of a small object: its corners see no surface
assert b[0:3] == bytes((255, 0, 255)) and a[0:3] != bytes((255, 0, 255))
assert all(b[3 * i:3 * i + 3] == bytes((255, 0, 255)) for i in painted)
assert 0 < len(painted) < w * h
PY

# ptlf view and ptlf render-mesh share one default background (40,40,40),
# so a view and its ground truth compare as they are.
expect 0 "$PTLF" view "$T/lf.ptlf" --eye 0,0.5,3.5 --light 0,1,1 --size 32x32 -o "$T/vd.png"
if "$PTLF" render-mesh builtin --eye 0,0.5,3.5 --light 0,1,1 --size 32 -o "$T/md.png" >/dev/null 2>&1; then
    python3 - "$T/vd.png" "$T/md.png" <<'PY' && ok || no "view and render-mesh backgrounds differ"
import sys
sys.path.insert(0, "tests/cli")
from relight_crc import png_rgb
for f in sys.argv[1:]:
    w, h, p = png_rgb(f)
    assert p[0:3] == bytes((40, 40, 40)), (f, p[0:3])  # a corner sees no surface
PY
else
    echo "cli: render-mesh unavailable (no OSMesa?): background check skipped"
fi

# ptlf import: a header that disagrees with its payload is refused, naming
# both sizes (a .ptm exported from a vector, its width edited).
expect 0 "$PTLF" export tests/conformance/valid/v03_ptm2d_zstd.ptlf -o "$T/e.ptm"
for dims in "9 6" "8 5"; do
    python3 - "$T/e.ptm" "$T/bad.ptm" $dims <<'PY'
import sys
src, dst, w, h = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
lines = open(src, "rb").read().split(b"\n", 4)
assert lines[2:4] == [b"8", b"6"], lines[:4]
lines[2], lines[3] = w.encode(), h.encode()
open(dst, "wb").write(b"\n".join(lines))
PY
    expect 1 "$PTLF" import "$T/bad.ptm" -o "$T/bad.ptlf"
    grep -q "payload [a-z ]*: [0-9]* bytes.*implies [0-9]*" "$T/err" && ok || no "import of a ${dims} header: no sizes in '$(cat "$T/err")'"
    [ ! -e "$T/bad.ptlf" ] && ok || no "refused import wrote a file"
done
expect 0 "$PTLF" import "$T/e.ptm" -o "$T/e.ptlf"

# Metadata names input files, never their directories.
mkdir -p "$T/private/dir"
printf 'v -1 -1 -1\nv 1 -1 -1\nv 0 1 -1\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n' >"$T/private/dir/tet.obj"
cp "$T/e.ptm" "$T/private/dir/tex.ptm"
if "$PTLF" encode "$T/private/dir/tet.obj" --uv spherical --ptm "$T/private/dir/tex.ptm" --cameras 12 --lights 12 --size 16 -q -o "$T/tet.ptlf" >/dev/null 2>"$T/err"; then
    expect 0 "$PTLF" info --json "$T/tet.ptlf"
    grep -q "private" "$T/out" && no "metadata records a directory: $(grep -o '[^"]*private[^"]*' "$T/out" | head -n 2)" || ok
    grep -q '"tet.obj"' "$T/out" && ok || no "metadata lacks the mesh's file name"
else
    echo "cli: encode unavailable ($(head -c 200 "$T/err")): metadata check skipped"
fi

echo "cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
