#!/bin/sh
# test_parts.sh - sharded encodes (issue 18): `ptlf encode --part K/N` and
# `--cameras-range`, `ptlf merge` (byte-identical to the one-run encode,
# in any order, mixed kinds of parts), `merge --status`, resume, the GNU
# parallel recipe, and every kind of bad input: exit 1, a message naming
# the part (and camera), no output file, an old destination untouched.
set -u
ptlf=$(realpath "${1:-build/ptlf}")
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
t=$(mktemp -d /tmp/ptlf-parts.XXXXXX)
trap 'rm -rf "$t"' EXIT
# the paper model here (profile 1); the quad9 default has its own section below
args="builtin --cameras 12 --lights 12 --size 32 --texture-size 32 --model paper -q"
# shellcheck disable=SC2086
enc() { "$ptlf" encode $args "$@"; }

enc -o "$t/one.ptlf" || no "one-run encode"
for k in 0 1 2; do enc --part $k/3 -o "$t/p$k.ptlf" || no "part $k/3"; done
"$ptlf" verify "$t/p1.ptlf" >/dev/null && ok || no "a part file is a valid container"
"$ptlf" merge -q "$t/p2.ptlf" "$t/p0.ptlf" "$t/p1.ptlf" -o "$t/m.ptlf" && cmp -s "$t/m.ptlf" "$t/one.ptlf" \
    && ok || no "3 parts merged (any order) differ from the one-run encode"
enc --cameras-range 0:5 -o "$t/r0.ptlf" && enc --cameras-range 5:12 -o "$t/r1.ptlf" || no "ranges"
"$ptlf" merge -q "$t/r1.ptlf" "$t/r0.ptlf" -o "$t/m2.ptlf" && cmp -s "$t/m2.ptlf" "$t/one.ptlf" \
    && ok || no "camera ranges merged differ"
enc --cameras-range 8:12 -o "$t/r2.ptlf" || no "range 8:12"
"$ptlf" merge -q "$t/p0.ptlf" "$t/p1.ptlf" "$t/r2.ptlf" -o "$t/m3.ptlf" && cmp -s "$t/m3.ptlf" "$t/one.ptlf" \
    && ok || no "a part redone as a range: merged differs"

# --status
"$ptlf" merge --status "$t/p0.ptlf" "$t/p1.ptlf" "$t/p2.ptlf" > "$t/st" && grep -q "12 of 12" "$t/st" \
    && ok || no "status of complete parts"
"$ptlf" merge --status "$t/p0.ptlf" "$t/nope.ptlf" "$t/p2.ptlf" > "$t/st"; rc=$?
[ $rc -eq 1 ] && grep -q "nope.ptlf: missing" "$t/st" && grep -q "8 of 12; missing: 4..7" "$t/st" \
    && ok || no "status of incomplete parts (rc $rc): $(cat "$t/st")"

# resume: a part that exists and verifies is kept; a corrupt one is redone
m0=$(stat -c %Y.%i "$t/p1.ptlf")
"$ptlf" encode builtin --cameras 12 --lights 12 --size 32 --texture-size 32 --model paper --part 1/3 -o "$t/p1.ptlf" 2> "$t/err" \
    && grep -q "kept" "$t/err" && [ "$(stat -c %Y.%i "$t/p1.ptlf")" = "$m0" ] \
    && ok || no "a finished part was not kept: $(cat "$t/err")"
cp "$t/p1.ptlf" "$t/c1.ptlf"
printf 'Z' | dd of="$t/c1.ptlf" bs=1 seek=20000 conv=notrunc 2>/dev/null
"$ptlf" encode builtin --cameras 12 --lights 12 --size 32 --texture-size 32 --model paper --part 1/3 -o "$t/c1.ptlf" 2> "$t/err" \
    && grep -q "encoded again" "$t/err" && cmp -s "$t/c1.ptlf" "$t/p1.ptlf" \
    && ok || no "a corrupt part was not redone: $(cat "$t/err")"
enc --part 1/3 --force -o "$t/p1.ptlf" && cmp -s "$t/c1.ptlf" "$t/p1.ptlf" && ok || no "--force"

# bad input: exit 1, the part and camera named, no output, old file kept
echo precious > "$t/out.ptlf"
bad() { # expected-message files...
    want=$1; shift
    "$ptlf" merge "$@" -o "$t/out.ptlf" 2> "$t/err"; rc=$?
    if [ $rc -eq 1 ] && grep -q -- "$want" "$t/err" && [ "$(cat "$t/out.ptlf")" = precious ] \
        && [ -z "$(ls "$t" | grep 'out.ptlf.tmp')" ]; then ok; else
        no "merge $*: rc $rc, want '$want': $(cat "$t/err")"; fi
}
bad "part 1/3 missing" "$t/p0.ptlf" "$t/p2.ptlf"
bad "given twice" "$t/p0.ptlf" "$t/p1.ptlf" "$t/p1.ptlf" "$t/p2.ptlf"
bad "camera 8 is in two parts" "$t/p0.ptlf" "$t/p1.ptlf" "$t/p2.ptlf" "$t/r2.ptlf"
bad "one.ptlf: not a part file" "$t/p0.ptlf" "$t/p1.ptlf" "$t/one.ptlf"
enc --zstd 3 --part 2/3 -o "$t/z2.ptlf"
bad "z2.ptlf: not from the same encode.*options: 'zstd=6' against 'zstd=3'" "$t/p0.ptlf" "$t/p1.ptlf" "$t/z2.ptlf"
enc --size 48 --part 2/3 -o "$t/s2.ptlf"
bad "s2.ptlf: not from the same encode" "$t/p0.ptlf" "$t/p1.ptlf" "$t/s2.ptlf"
"$ptlf" encode builtin --cameras 12 --lights 12 --size 32 --texture-size 32 --model paper -q --texture-size 48 --part 2/3 -o "$t/x2.ptlf"
bad "x2.ptlf: not from the same encode.*texture" "$t/p0.ptlf" "$t/p1.ptlf" "$t/x2.ptlf"
# another encoder version: the part chunk's version string changed, CRCs fixed
python3 - "$t/p2.ptlf" "$t/v2.ptlf" <<'PY'
import struct, sys
def crc32c(b, c=0):
    c ^= 0xffffffff
    for x in b:
        c ^= x
        for _ in range(8):
            c = (c >> 1) ^ (0x82f63b78 & -(c & 1))
    return c ^ 0xffffffff
d = bytearray(open(sys.argv[1], 'rb').read())
n = struct.unpack_from('<I', d, 32)[0]
for i in range(n):
    e = 64 + 40 * i
    if d[e:e + 4] == b'part':
        off, ln = struct.unpack_from('<QQ', d, e + 16)
        k = d.index(b'ptlf 0.', off)
        d[k + 5:k + 8] = b'9.9'
        struct.pack_into('<I', d, e + 12, crc32c(d[off:off + ln]))
struct.pack_into('<I', d, 56, crc32c(d[64:64 + 40 * n]))
struct.pack_into('<I', d, 60, crc32c(d[0:60]))
open(sys.argv[2], 'wb').write(d)
PY
"$ptlf" verify "$t/v2.ptlf" >/dev/null || no "forged part does not verify"
bad "v2.ptlf: not from the same encode.*encoder version" "$t/p0.ptlf" "$t/p1.ptlf" "$t/v2.ptlf"
head -c 30000 "$t/p2.ptlf" > "$t/t2.ptlf"
bad "t2.ptlf: truncated.*cut in camera" "$t/p0.ptlf" "$t/p1.ptlf" "$t/t2.ptlf"
cp "$t/p2.ptlf" "$t/b2.ptlf"
printf 'Z' | dd of="$t/b2.ptlf" bs=1 seek=20000 conv=notrunc 2>/dev/null
bad "b2.ptlf: camera [0-9]*: chunk .*corrupt" "$t/p0.ptlf" "$t/p1.ptlf" "$t/b2.ptlf"
bad "nope.ptlf: cannot open" "$t/p0.ptlf" "$t/p1.ptlf" "$t/nope.ptlf"

# usage: exit 2
for a in "--part 3/3" "--part 1/0" "--part x" "--cameras-range 5:5" "--cameras-range 0:13" "--part 0/13"; do
    # shellcheck disable=SC2086
    "$ptlf" encode builtin --cameras 12 $a -o "$t/u.ptlf" 2>/dev/null; rc=$?
    [ $rc -eq 2 ] && ok || no "encode $a: exit $rc, want 2"
done
"$ptlf" merge "$t/p0.ptlf" 2>/dev/null; [ $? -eq 2 ] && ok || no "merge without -o"
"$ptlf" merge --status 2>/dev/null; [ $? -eq 2 ] && ok || no "merge --status without parts"

# the GNU parallel recipe, local jobs
if command -v parallel >/dev/null; then
    sh tools/cluster/encode_parallel.sh 4 2 "$t/par.ptlf" builtin --cameras 12 --lights 12 --size 32 --texture-size 32 --model paper 2>/dev/null \
        && cmp -s "$t/par.ptlf" "$t/one.ptlf" && [ ! -d "$t/par.ptlf.parts" ] \
        && ok || no "tools/cluster/encode_parallel.sh: merged file differs or parts left"
else
    no "GNU parallel missing (tools/deps.sh installs it)"
fi
# profile 3 (spec 1.1 §15, --model quad9): parts merge to the one-run file
# too (QUAN records from the part holding each camera, MODL and VDIR
# checked equal); a paper part and a quad9 part do not mix
q9="--model quad9 --vis-dirs 42"
# shellcheck disable=SC2086
enc $q9 -o "$t/q.ptlf" || no "quad9 one-run encode"
if "$ptlf" info "$t/q.ptlf" >/dev/null 2>&1; then
    # shellcheck disable=SC2086
    for k in 0 1; do enc $q9 --part $k/2 -o "$t/q$k.ptlf" || no "quad9 part $k/2"; done
    "$ptlf" verify "$t/q0.ptlf" >/dev/null && ok || no "a quad9 part file is a valid container"
    "$ptlf" merge -q "$t/q1.ptlf" "$t/q0.ptlf" -o "$t/qm.ptlf" && cmp -s "$t/qm.ptlf" "$t/q.ptlf" \
        && ok || no "2 quad9 parts merged differ from the one-run encode"
    bad "q1.ptlf: not from the same encode.*'model=paper' against 'model=quad9" "$t/p0.ptlf" "$t/q1.ptlf" "$t/p2.ptlf"
else
    echo "test_parts: profile 3 parts skipped: this runtime does not open profile 3 files yet"
fi
echo "test_parts: $pass passed, $fail failed"
[ $fail -eq 0 ]
