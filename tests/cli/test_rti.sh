#!/bin/sh
# test_rti.sh - `ptlf rti`: .rti files and relight folders described and
# converted end to end; refusals exit 1 with a message naming the file and
# write nothing. Files are made here; the shared data is used when present
# (PTLF_SHARED, default ../shared). Usage: test_rti.sh path/to/ptlf
set -u
PTLF=${1:-build/ptlf}
SHARED=${PTLF_SHARED:-../shared}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
expect() {
    code_want=$1
    shift
    "$@" >"$T/out" 2>"$T/err"
    code_got=$?
    if [ "$code_got" -eq "$code_want" ]; then ok; else no "'$*' exited $code_got, expected $code_want: $(head -c 300 "$T/err")"; fi
}

# a 5x3 HSH .rti with 4 terms, CR LF, made here
python3 - "$T/small.rti" <<'PY'
import struct, sys
t, w, h = 4, 5, 3
b = b"#HSH1.2\r\n3\r\n%d %d 3\r\n%d 2 1\r\n" % (w, h, t)
b += struct.pack("<4f", 1.0, 0.5, 0.5, 0.25) + struct.pack("<4f", 0.0, -0.25, -0.25, -0.125)
b += bytes((i * 11) & 255 for i in range(w * h * 3 * t))
open(sys.argv[1], "wb").write(b)
PY

expect 2 "$PTLF" rti
expect 0 "$PTLF" rti --help
expect 2 "$PTLF" rti "$T/small.rti" --quality 0
expect 0 "$PTLF" rti "$T/small.rti"
grep -q "5x3 hsh rgb, 4 terms, 12 planes" "$T/out" && ok || no "rti: summary: $(cat "$T/out")"
# .rti -> folder -> .rti: the folder reads back; the .rti is relight's form
expect 0 "$PTLF" rti "$T/small.rti" -o "$T/folder" --quality 100
[ -f "$T/folder/info.json" ] && [ -f "$T/folder/plane_3.jpg" ] && [ ! -e "$T/folder/plane_4.jpg" ] && ok || no "folder files"
expect 0 "$PTLF" rti "$T/folder"
grep -q "values (c/255-bias)\*scale" "$T/out" && ok || no "folder: convention: $(cat "$T/out")"
expect 0 "$PTLF" rti "$T/small.rti" -o "$T/copy.rti"
cmp -s "$T/small.rti" "$T/copy.rti" && ok || no ".rti -> .rti is not byte-identical"
# refusals write nothing
head -c 100 "$T/small.rti" > "$T/cut.rti"
expect 1 "$PTLF" rti "$T/cut.rti" -o "$T/never"
grep -q "cut.rti: payload truncated" "$T/err" && ok || no "truncated: $(cat "$T/err")"
[ ! -e "$T/never" ] && ok || no "a refused input left output"
expect 1 "$PTLF" rti "$T/folder" -o "$T/folder"
grep -q "not empty" "$T/err" && ok || no "non-empty destination: $(cat "$T/err")"
# back to .rti: relight's header form, the same size
expect 0 "$PTLF" rti "$T/folder" -o "$T/back.rti"
[ "$(head -n 4 "$T/back.rti" | tr '\n' '|')" = '#HSH1.2|3|5 3 3|4 2 1|' ] && ok || no "back.rti header"
# as long as the source but for the 4 CRs of its header
[ "$(wc -c < "$T/back.rti")" -eq $(( $(wc -c < "$T/small.rti") - 4 )) ] && ok || no "back.rti size"
rm "$T/folder/plane_2.jpg"
expect 1 "$PTLF" rti "$T/folder"
grep -q "plane_2.jpg: missing" "$T/err" && ok || no "missing plane: $(cat "$T/err")"
expect 1 "$PTLF" rti "$T/nonexistent.rti"

# the shared data, when present
if [ -f "$SHARED/data/rti/vase.rti" ]; then
    expect 0 "$PTLF" rti "$SHARED/data/rti/vase.rti" -o "$T/vase.rti"
    cmp -s "$SHARED/data/rti/vase.rti" "$T/vase.rti" && ok || no "vase.rti round trip differs"
else
    echo "test_rti.sh: $SHARED/data/rti absent, vase skipped"
fi
if [ -d "$SHARED/data/relight/lptm" ]; then
    expect 1 "$PTLF" rti "$SHARED/data/relight/lptm" -o "$T/never.rti"
    grep -q "a .rti holds HSH RGB; this image is ptm lrgb" "$T/err" && ok || no "lptm -> .rti: $(cat "$T/err")"
    [ ! -e "$T/never.rti" ] && ok || no "a refused write left a file"
fi
if [ -d "$SHARED/data/relight/rbf27" ]; then
    expect 0 "$PTLF" rti "$SHARED/data/relight/rbf27" -o "$T/rbf"
    grep -q "512x512 rbf mrgb, 27 terms, 27 planes, 116 lights" "$T/out" && ok || no "rbf27: $(cat "$T/out")"
    cmp -s "$SHARED/data/relight/rbf27/materials.bin" "$T/rbf/materials.bin" && ok || no "materials.bin differs"
fi

echo "test_rti.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
