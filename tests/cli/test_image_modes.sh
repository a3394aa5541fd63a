#!/bin/sh
# test_image_modes.sh - `ptlf relight --mode normals|specular|diffuse-gain`
# on profile 4 files (issue 16; encoder/cli/image_modes.c).
#
# Synthetic files of known normals (tests/cli/p4_normals.c: a hemisphere
# and a tilted plane as PTM6, HSH 4/9/16 and SH 4/9 coefficients, LUM and
# RGB): both normal estimates (three-light, analytic) recover the true
# normals within 0.5 degrees mean and 1 degree at the 95th percentile (the
# PNG's 8-bit encoding alone costs ~0.2); specular equals kd I + ks Y
# (n.h)^e within 3 steps and peaks where n.h = 1; diffuse gain keeps the
# maximum's value and multiplies the fall-off by g (modes_check.py); the
# refusals exit 1 naming the basis. With the shared data ($PTLF_SHARED,
# default ../shared): the normals of the four relight sets (fits of the
# same photographs) agree within stated mean angles, and each set's and
# vase.rti's normals match tests/reference/rti_ref.py's --mode normals.
# Usage: test_image_modes.sh path/to/ptlf path/to/p4_normals
set -u
ptlf=$(realpath "${1:-build/ptlf}")
gen=$(realpath "${2:-build/tests/p4_normals}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
shared=${PTLF_SHARED:-../shared}
py=/usr/bin/python3
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
t=$(mktemp -d /tmp/ptlf-imodes.XXXXXX)
trap 'rm -rf "$t"' EXIT
if ! $py -c 'import numpy, PIL' 2>/dev/null; then
    echo "test_image_modes.sh: skipped (no numpy/PIL for $py)"
    exit 0
fi
W=64 H=48
for spec in "ptm6 6 lum" "ptm6 6 rgb" "hsh 4 lum" "hsh 9 rgb" "hsh 16 lum" \
            "sh 4 lum" "sh 9 rgb"; do
    # shellcheck disable=SC2086
    set -- $spec
    f="$t/$1-$2-$3.ptlf"
    "$gen" "$1" "$2" "$3" $W $H "$f" "$t/n.f64" || { no "p4_normals $spec"; continue; }
    for m in three-light analytic; do
        "$ptlf" relight "$f" --light 0,0,1 --mode normals --normals $m -o "$t/n.png" \
            && $py "$here/normals_cmp.py" "$t/n.png" "$t/n.f64" --raw-shape $H,$W \
                   --max-mean 0.5 --max-p95 1.0 --label "$spec $m:" \
            && ok || no "normals $m $spec"
    done
    L=0.4,0.3,0.866
    for lt in "$L" "0.56086,0.37391,0.73867"; do # the second: n.h = 1 on the plane
        "$ptlf" relight "$f" --light "$lt" -o "$t/d.png" \
            && "$ptlf" relight "$f" --light "$lt" --mode specular --kd 0.4 --ks 0.7 \
                   --exponent 75 -o "$t/s.png" \
            && $py "$here/modes_check.py" specular "$t/n.f64" $W,$H "$t/d.png" "$t/s.png" \
                   "$lt" 0.4 0.7 75 "$3" \
            && ok || no "specular $spec at $lt"
    done
    if [ "$1" = ptm6 ]; then
        "$ptlf" relight "$f" --light 0.3,0.2,0.93 -o "$t/d0.png" \
            && "$ptlf" relight "$f" --light -0.3,0.4,0.866 -o "$t/d.png" || no "relight $spec"
        for g in 1 2 4; do
            "$ptlf" relight "$f" --light -0.3,0.4,0.866 --mode diffuse-gain --gain $g -o "$t/g.png" \
                && $py "$here/modes_check.py" gain $W,$H "$t/d0.png" "$t/d.png" "$t/g.png" $g \
                && ok || no "diffuse-gain $g $spec"
        done
    else
        rm -f "$t/g.png"
        "$ptlf" relight "$f" --light 0,0,1 --mode diffuse-gain -o "$t/g.png" > "$t/err" 2>&1
        rc=$?
        b=$(echo "$1" | tr a-z A-Z)
        [ $rc -eq 1 ] && grep -q "diffuse-gain is defined on the PTM biquadratic (basis PTM6); this file's basis is $b" "$t/err" \
            && [ ! -e "$t/g.png" ] && ok || no "diffuse-gain refused on $spec: rc $rc $(cat "$t/err")"
    fi
done
# bad --normals values, and --normals outside profile 4
"$ptlf" relight "$t/sh-4-lum.ptlf" --light 0,0,1 --mode normals --normals best -o "$t/x.png" 2> "$t/err"
[ $? -eq 2 ] && grep -q "three-light or analytic" "$t/err" && ok || no "--normals best: $(cat "$t/err")"
v01="$root/tests/conformance/valid/v01_ptm2d_minimal.ptlf"
"$ptlf" relight "$v01" --light 0,0,1 --mode normals --normals analytic -o "$t/x.png" 2> "$t/err"
[ $? -eq 1 ] && grep -q "normals applies to profile 4 files" "$t/err" && ok || no "--normals on profile 2: $(cat "$t/err")"
"$ptlf" relight "$v01" --light 0,0,1 --mode normals -o "$t/x.png" && ok || no "--mode normals on profile 2"

if [ ! -d "$shared/data/relight" ] || [ ! -f "$shared/data/rti/vase.rti" ]; then
    echo "test_image_modes.sh: shared data not found under $shared: real-file checks skipped"
else
    for s in ptm lptm hsh rbf27; do
        "$ptlf" import "$shared/data/relight/$s" -o "$t/$s.ptlf" > /dev/null \
            && "$ptlf" relight "$t/$s.ptlf" --light 0,0,1 --mode normals -o "$t/$s.png" \
            && ok || no "import/normals $s"
    done
    "$ptlf" import "$shared/data/rti/vase.rti" -o "$t/vase.ptlf" > /dev/null \
        && "$ptlf" relight "$t/vase.ptlf" --light 0,0,1 --mode normals -o "$t/vase.png" \
        && ok || no "import/normals vase.rti"
    # refusals on the real bases
    for s in hsh rbf27; do
        "$ptlf" relight "$t/$s.ptlf" --light 0,0,1 --mode diffuse-gain -o "$t/x.png" 2> "$t/err"
        [ $? -eq 1 ] && grep -q "diffuse-gain is defined on the PTM biquadratic" "$t/err" \
            && ok || no "diffuse-gain on $s: $(cat "$t/err")"
    done
    "$ptlf" relight "$t/rbf27.ptlf" --light 0,0,1 --mode normals --normals analytic -o "$t/x.png" 2> "$t/err"
    [ $? -eq 1 ] && grep -q "defined for PTM6, HSH and SH; this file's basis is RBF" "$t/err" \
        && ok || no "--normals analytic on rbf27: $(cat "$t/err")"
    # agreement between the fits of the same photographs (measured: ptm/lptm
    # 1.9, hsh/rbf27 5.6, ptm or lptm against hsh or rbf27 10-11 degrees mean)
    for pair in "ptm lptm 3" "hsh rbf27 7" "ptm hsh 12" "ptm rbf27 12" \
                "lptm hsh 12" "lptm rbf27 12"; do
        # shellcheck disable=SC2086
        set -- $pair
        $py "$here/normals_cmp.py" "$t/$1.png" "$t/$2.png" --max-mean "$3" \
            --label "normals $1/$2:" && ok || no "normals $1/$2 beyond $3 degrees mean"
    done
    # the independent reference (float64, its own bases): within the PNG's
    # 8-bit step
    for s in ptm lptm hsh rbf27 vase; do
        src="$shared/data/relight/$s"
        [ $s = vase ] && src="$shared/data/rti/vase.rti"
        $py "$root/tests/reference/rti_ref.py" relight "$src" --light 0 0 1 \
                --mode normals --out "$t/ref.npy" \
            && $py "$here/normals_cmp.py" "$t/$s.png" "$t/ref.npy" --max-mean 0.3 \
                   --max-p95 0.5 --label "normals $s vs rti_ref.py:" \
            && ok || no "normals $s vs rti_ref.py"
    done
fi
echo "test_image_modes.sh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
