#!/bin/sh
# test_model.sh - `ptlf encode` and `ptlf synth` with --model quad9 (spec
# 1.1 §15, profile 3): the files open, decode and verify by the spec-only
# reader of the conformance generator and keep §15's writer rules
# (model_check.py); `ptlf info`, `verify` and `relight` take them, and
# relight's pixels equal the spec-only relight of §15.5; bad model options
# exit 2 (a usage error, as every bad option value) naming the option;
# quad9 is the default and --model paper gives profile 1. Usage: test_model.sh path/to/ptlf
set -u
ptlf=$(realpath "${1:-build/ptlf}")
here=$(dirname "$0")
pass=0
fail=0
ok() { pass=$((pass + 1)); }
no() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
t=$(mktemp -d /tmp/ptlf-model.XXXXXX)
trap 'rm -rf "$t"' EXIT

# bad values: exit 2, the option and the value named, no file
for a in "--model quad" "--horizon oct" "--visibility yes" "--vis-dirs 100" "--vis-below maybe"; do
    for cmd in encode synth; do
        # shellcheck disable=SC2086
        "$ptlf" $cmd $a -o "$t/bad.ptlf" 2> "$t/err"; rc=$?
        opt=${a% *}
        val=${a#* }
        [ $rc -eq 2 ] && grep -q -- "$opt '$val': must be" "$t/err" && [ ! -e "$t/bad.ptlf" ] \
            && ok || no "$cmd $a: exit $rc, $(cat "$t/err")"
    done
done

# synth: 20x20 has unused VISB bits (20 = 2 x 8 + 4)
"$ptlf" synth -q --model quad9 --cameras 12 --lights 42 --size 20 -o "$t/s.ptlf" >/dev/null \
    && ok || no "synth --model quad9"
python3 "$here/model_check.py" "$t/s.ptlf" --expect basis=1 --expect k=9 --expect horizon=1 \
    --expect visibility=1 --expect dirs=162 > "$t/out" && ok || no "synth quad9: $(cat "$t/out")"
"$ptlf" synth -q --model quad9 --horizon none --visibility none --size 16 -o "$t/s0.ptlf" >/dev/null \
    && python3 "$here/model_check.py" "$t/s0.ptlf" --expect horizon=0 --expect visibility=0 \
        --expect dirs=0 > "$t/out" && ok || no "synth quad9, no horizon or visibility: $(cat "$t/out")"
"$ptlf" synth -q --model quad9 --vis-dirs 42 --size 16 -o "$t/s42.ptlf" >/dev/null \
    && python3 "$here/model_check.py" "$t/s42.ptlf" --expect dirs=42 > "$t/out" \
    && ok || no "synth --vis-dirs 42: $(cat "$t/out")"

# the default model is quad9 (profile 3, 162 directions); --model paper is profile 1
"$ptlf" synth -q --cameras 12 --lights 42 --size 16 -o "$t/sd.ptlf" >/dev/null \
    && python3 "$here/model_check.py" "$t/sd.ptlf" --expect basis=1 --expect horizon=1 \
        --expect visibility=1 --expect dirs=162 > "$t/out" && ok || no "synth default is not quad9: $(cat "$t/out")"
"$ptlf" synth -q --model paper --cameras 12 --lights 42 --size 16 -o "$t/sp.ptlf" >/dev/null \
    && "$ptlf" info --json "$t/sp.ptlf" > "$t/json" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["profile"] == "LIGHT_FIELD" and d["model"] == "paper", d' "$t/json" && ok || no "synth --model paper is not profile 1"
"$ptlf" synth -q --vis-dirs 2562 --cameras 12 --lights 42 --size 8 -o "$t/s2562.ptlf" >/dev/null \
    && python3 "$here/model_check.py" "$t/s2562.ptlf" --expect dirs=2562 > "$t/out" \
    && ok || no "synth --vis-dirs 2562: $(cat "$t/out")"

# the RTI viewer modes are the paper's: a profile 3 file says so, exit 1, no file
"$ptlf" relight "$t/sd.ptlf" --light 0,0,1 --mode specular -o "$t/spec.png" 2> "$t/err"; rc=$?
[ $rc -eq 1 ] && grep -q "sd.ptlf: --mode specular is defined for the paper's PTMs" "$t/err" \
    && [ ! -e "$t/spec.png" ] && ok || no "relight --mode specular of quad9: exit $rc, $(cat "$t/err")"

# encode: a small rig (12 cameras, 12 lights, 24x24, 42 directions)
enc="builtin --cameras 12 --lights 12 --size 24 --texture-size 32 -q --model quad9 --vis-dirs 42"
# shellcheck disable=SC2086
"$ptlf" encode $enc -o "$t/e.ptlf" && ok || no "encode --model quad9"
python3 "$here/model_check.py" "$t/e.ptlf" --expect basis=1 --expect dirs=42 > "$t/out" \
    && ok || no "encode quad9: $(cat "$t/out")"

# the runtime's side: info, verify, relight, views
if "$ptlf" info "$t/e.ptlf" > "$t/info" 2>&1; then :; else no "ptlf info of a quad9 file: $(head -c 200 "$t/info")"; fi
{
    grep -q "model: *quad9, 9 coefficients" "$t/info" && grep -q "horizon: *oct8" "$t/info" \
        && grep -q "visibility: *bits, 42 directions" "$t/info" && ok \
        || no "ptlf info does not name the model: $(cat "$t/info")"
    "$ptlf" info --json "$t/e.ptlf" > "$t/json" && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["model"] == "quad9" and d["horizon"] == "oct8" and d["visibility"] == "bits"
assert d["direction_count"] == 42 and d["coef_count"] == 9' "$t/json" && ok || no "info --json model fields"
    "$ptlf" verify "$t/e.ptlf" > /dev/null && "$ptlf" verify "$t/s.ptlf" > /dev/null \
        && ok || no "ptlf verify of quad9 files"
    for f in e s; do
        "$ptlf" relight "$t/$f.ptlf" --camera 5 --light 9000,-4000,12000 -o "$t/$f.png" \
            && python3 "$here/model_check.py" "$t/$f.ptlf" --relight "$t/$f.png" 5 9000 -4000 12000 > "$t/out" \
            && ok || no "relight of $f.ptlf: $(cat "$t/out")"
    done
    # novel views from decoding slots: s.ptlf's 162 bit planes make a
    # camera 16 + 162/8 bytes a pixel, more than the limits' 17 (zstd planes
    # are decoded, not used in place)
    "$ptlf" view "$t/s.ptlf" --size 64x64 -o "$t/v.png" > "$t/out" 2>&1 \
        && grep -Eq "[1-9][0-9]* refined" "$t/out" && [ -s "$t/v.png" ] \
        && ok || no "view of a quad9 file with 162 directions: $(cat "$t/out")"
}
echo "test_model: $pass passed, $fail failed"
[ $fail -eq 0 ]
