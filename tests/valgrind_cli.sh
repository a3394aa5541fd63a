#!/bin/sh
# valgrind_cli.sh - the ptlf tool's paths under valgrind memcheck: no
# invalid read or write, no use of uninitialised memory, no leak, on valid
# and invalid input. Usage: valgrind_cli.sh path/to/ptlf
set -u
PTLF=${1:-build/ptlf}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
command -v valgrind >/dev/null || { echo "valgrind_cli: valgrind not installed" >&2; exit 1; }
pass=0
fail=0
VG="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect"
# run EXPECTED_EXIT ARGS...: valgrind errors give 99, which never matches
run() {
    want=$1
    shift
    $VG "$PTLF" "$@" >/dev/null 2>"$T/err"
    rc=$?
    if [ $rc -eq "$want" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); echo "FAIL (exit $rc, want $want): ptlf $*" >&2; head -n 20 "$T/err" >&2; fi
}
V=tests/conformance/valid
# the paper's model (the RTI modes are defined on it) and the default quad9
"$PTLF" synth --model paper --cameras 12 --lights 12 --size 16 -q -o "$T/lf.ptlf" >/dev/null
run 0 synth --cameras 12 --lights 12 --size 8 -q -o "$T/lf2.ptlf"
run 0 info "$T/lf.ptlf"
run 0 info "$T/lf2.ptlf"
run 0 relight "$T/lf2.ptlf" --camera 3 --light 0.3,0.4,0.8 -o "$T/r2.png"
run 1 relight "$T/lf2.ptlf" --light 0,0,1 --mode specular -o "$T/s2.png"
run 0 view "$T/lf2.ptlf" --size 24x16 --light-orbit 2 -o "$T/v2.png"
run 0 info --json "$V/v05_lf_octa_raw.ptlf"
# every valid vector, profile 3 ones (spec 1.1 §15) included
run 0 verify "$V"/*.ptlf
run 1 verify tests/conformance/invalid/r28_bad_magic.ptlf tests/conformance/invalid/r10_index_crc.ptlf
run 0 relight "$T/lf.ptlf" --camera 3 --light 0.3,0.4,0.8 -o "$T/r.png"
run 0 relight "$T/lf.ptlf" --light 0,0,1 --mode specular -o "$T/s.png"
run 0 view "$T/lf.ptlf" --size 24x16 --light-orbit 2 -o "$T/v.png" --gif "$T/v.gif"
run 1 view "$V/v01_ptm2d_minimal.ptlf" -o "$T/x.png"
run 0 import fuzz/corpus-ptm/lrgb12.ptm -o "$T/p.ptlf"
run 0 import fuzz/corpus-ptm/rgb12.ptm -o "$T/q.ptlf"
run 1 import fuzz/corpus-ptm/jpeg_header.ptm -o "$T/j.ptlf"
run 0 export "$T/p.ptlf" -o "$T/p.ptm"
# single-image RTIs (encoder/rti): a .rti made here, to a relight folder
# (JPEG encode), back (JPEG decode, cJSON), and refusals
python3 fuzz/make_rti_seeds.py "$T/seeds-rti" "$T/seeds-relight"
run 0 rti "$T/seeds-rti/hsh16_comments.rti" -o "$T/rti-web"
run 0 rti "$T/rti-web" -o "$T/rti-back.rti"
run 1 rti "$T/seeds-rti/hsh_short.rti"
run 1 rti "$T/rti-web" -o "$T/rti-web"
rm "$T/rti-web/plane_1.jpg"
run 1 rti "$T/rti-web"
run 2 frobnicate
echo "valgrind cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
