#!/bin/sh
# test_rti_import.sh PTLF - `ptlf import` of CHI .rti files and relight
# folders into profile 4 containers, their relight against the independent
# double-precision reference (tests/reference/rti_ref.py, written from the
# viewers' published formulas, not from this code), and `ptlf export` back:
# a .rti byte for byte, a relight folder that the reference reads the way
# openlime does. Uses ../shared/data (PTLF_SHARED); skips with a message
# when it is absent.
set -u
P=${1:-build/ptlf}
SH=${PTLF_SHARED:-../shared}
D=$SH/data
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fail=1; }

if ! $PY -c 'import numpy, PIL' 2>/dev/null; then
    echo "test_rti_import: SKIPPED (needs python3-numpy and python3-pil: sh tools/deps.sh)"
    exit 0
fi

# A synthetic .rti made here (4 terms, 5x3, CR LF, a comment line): the
# round trip needs no shared data.
$PY - "$T/syn4.rti" <<'EOF'
import struct, sys, random
random.seed(4)
w, h, t = 5, 3, 4
hdr = b"#HSH1.2\r\n# made by test_rti_import\r\n3\r\n%d %d 3\r\n%d 2 1\r\n" % (w, h, t)
sc = [1.5, 0.9, 0.7, 0.8]
bi = [0.01, -0.45, -0.35, -0.4]
body = bytes(random.randrange(256) for _ in range(w * h * 3 * t))
open(sys.argv[1], "wb").write(hdr + struct.pack("<4f", *sc) + struct.pack("<4f", *bi) + body)
EOF
if $P import "$T/syn4.rti" -o "$T/syn4.ptlf" 2>"$T/err" &&
   $P export "$T/syn4.ptlf" -o "$T/syn4_back.rti" 2>>"$T/err" &&
   cmp -s "$T/syn4.rti" "$T/syn4_back.rti"; then
    ok "synthetic 4-term .rti: import, export byte-identical"
else
    bad "synthetic .rti round trip: $(cat "$T/err")"
fi
$P info "$T/syn4.ptlf" > "$T/info" 2>&1
if grep -q 'model: *hsh, 4 terms, layout rgb, 12 planes' "$T/info" &&
   grep -q 'source file: *rti' "$T/info"; then
    ok "info names the basis (hsh, 4 terms, rgb) and the source (.rti)"
else
    bad "info of an imported .rti: $(cat "$T/info")"
fi

# Bad input: a cut .rti and a folder whose info.json lies; exit 1, a
# message naming the file, no output.
head -c 60 "$T/syn4.rti" > "$T/cut.rti"
$P import "$T/cut.rti" -o "$T/cut.ptlf" 2>"$T/err"; rc=$?
if [ $rc = 1 ] && [ ! -e "$T/cut.ptlf" ] && grep -q 'cut.rti' "$T/err"; then
    ok "a cut .rti: exit 1, named, nothing written ($(head -1 "$T/err"))"
else
    bad "cut .rti: rc $rc, $(cat "$T/err")"
fi

if [ ! -r "$D/rti/vase.rti" ] || [ ! -d "$D/relight/ptm" ]; then
    echo "test_rti_import: shared data ($D/rti, $D/relight) absent: real files SKIPPED"
    [ $fail = 0 ] && echo "test_rti_import: passed" || echo "test_rti_import: FAILED"
    exit $fail
fi

mkdir "$T/liar"
cp "$D/relight/lptm/"* "$T/liar/"
chmod u+w "$T/liar/info.json"
sed 's/"nplanes" *: *9/"nplanes": 12/' "$D/relight/lptm/info.json" > "$T/liar/info.json"
$P import "$T/liar" -o "$T/liar.ptlf" 2>"$T/err"; rc=$?
if [ $rc = 1 ] && [ ! -e "$T/liar.ptlf" ] && grep -q 'info.json\|plane' "$T/err"; then
    ok "info.json that lies about nplanes: exit 1, nothing written ($(head -1 "$T/err"))"
else
    bad "lying info.json: rc $rc, $(cat "$T/err")"
fi

# Every source: import, then relight at lights from straight on to grazing
# (one below RTIViewer's and openlime's lowest HSH elevation), against the
# reference with the viewer whose conventions the import follows.
cat > "$T/cmp.py" <<'EOF'
import sys, numpy as np
from PIL import Image
a = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(np.int64)
ref = np.load(sys.argv[2])
r = np.clip(np.floor(ref + 0.5), 0, 255).astype(np.int64)
d = np.abs(a - r)
within = float(np.mean(d <= 1))
print("%.4f %d %.2f" % (100 * within, int(d.max()), 100 * float(np.mean(d == 0))))
sys.exit(0 if within >= 0.999 and d.max() <= 2 else 1)
EOF
for s in "vase $D/rti/vase.rti rtiviewer" "ptm $D/relight/ptm openlime" \
         "lptm $D/relight/lptm relight" "hsh $D/relight/hsh openlime" \
         "rbf27 $D/relight/rbf27 openlime"; do
    set -- $s
    name=$1 src=$2 viewer=$3
    if ! $P import "$src" -o "$T/$name.ptlf" --zstd 3 2>"$T/err"; then
        bad "import $name: $(cat "$T/err")"
        continue
    fi
    worst=""
    for L in "0 0 1" "0.5 0.3 0.81" "-0.7 0.1 0.3" "0.2 -0.95 0.05"; do
        $P relight "$T/$name.ptlf" --light "$(echo $L | tr ' ' ',')" -o "$T/o.png" 2>"$T/err" ||
            { bad "relight $name [$L]: $(cat "$T/err")"; continue; }
        $PY tests/reference/rti_ref.py relight "$src" --light $L --out "$T/r.npy" \
            --viewer $viewer >/dev/null 2>"$T/err" ||
            { bad "reference $name [$L]: $(cat "$T/err")"; continue; }
        if r=$($PY "$T/cmp.py" "$T/o.png" "$T/r.npy"); then
            worst="$worst [$L] $r;"
        else
            bad "$name at [$L]: within 1 LSB / max / exact: $r (need 99.9% and max 2)"
        fi
    done
    [ -n "$worst" ] && ok "$name: relight vs reference ($viewer), % within 1 LSB, max, % exact:$worst"
done

if $P export "$T/vase.ptlf" -o "$T/vase_back.rti" 2>"$T/err" &&
   cmp -s "$T/vase_back.rti" "$D/rti/vase.rti"; then
    ok "vase.rti: import, export byte-identical ($(wc -c < "$D/rti/vase.rti") bytes; container $(wc -c < "$T/vase.ptlf"))"
else
    bad "vase.rti round trip: $(cat "$T/err")"
fi

# Export to relight folders: the reference reads them as openlime does;
# the JPEG planes cost some accuracy (PSNR against our relight).
cat > "$T/psnr.py" <<'EOF'
import sys, numpy as np
from PIL import Image
a = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(np.float64)
r = np.clip(np.floor(np.load(sys.argv[2]) + 0.5), 0, 255)
m = np.mean((a - r) ** 2)
p = 99.0 if m == 0 else 10 * np.log10(255 ** 2 / m)
print("%.1f" % p)
sys.exit(0 if p >= 30 else 1)
EOF
for name in vase ptm hsh rbf27; do
    rm -rf "$T/ex_$name"
    if ! $P export "$T/$name.ptlf" -o "$T/ex_$name" 2>"$T/err"; then
        bad "export $name to a relight folder: $(cat "$T/err")"
        continue
    fi
    $P relight "$T/$name.ptlf" --light 0.4,0.2,0.89 -o "$T/o.png" 2>/dev/null
    $PY tests/reference/rti_ref.py relight "$T/ex_$name" --light 0.4 0.2 0.89 \
        --out "$T/r.npy" --viewer openlime >/dev/null 2>"$T/err" ||
        { bad "reference on exported $name: $(cat "$T/err")"; continue; }
    if p=$($PY "$T/psnr.py" "$T/o.png" "$T/r.npy"); then
        ok "$name exported to a relight folder, read as openlime does: $p dB against the container's relight"
    else
        bad "$name export: $p dB (need 30)"
    fi
done
# A relight HSH folder has per-channel biases: no .rti holds it.
$P export "$T/hsh.ptlf" -o "$T/hsh.rti" 2>"$T/err"; rc=$?
if [ $rc = 1 ] && [ ! -e "$T/hsh.rti" ] && grep -q 'scale/bias' "$T/err"; then
    ok "relight hsh to .rti refused: $(cat "$T/err")"
else
    bad "relight hsh to .rti: rc $rc, $(cat "$T/err")"
fi

[ $fail = 0 ] && echo "test_rti_import: passed" || echo "test_rti_import: FAILED"
exit $fail
