#!/usr/bin/env python3
"""model_check.py FILE [--expect K=V ...] [--relight PNG CAMERA LX LY LZ]

A profile 3 file written by `ptlf encode/synth --model quad9`, read by the
spec-only conformance generator's own reader (tests/conformance/
gen_vectors.py: phases A-E of spec section 10, no C code of the project):
it must open, decode and verify; then what spec 1.1 section 15 asks of a
writer is checked here: version 1.1, HAS_BACK clear, tau 0, every light's
use 1, VISB filter NONE, the VISB bits of columns beyond the width 0, and
the MODL fields given with --expect (basis, k, horizon, visibility, dirs).
With --relight, the PNG that `ptlf relight --camera C --light LX,LY,LZ`
wrote must equal the generator's integer relight of section 15.5 byte for
byte. Prints what it checked; exits 1 on the first failure.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "conformance"))
sys.path.insert(0, HERE)
import gen_vectors as g  # noqa: E402


def fail(msg):
    print("model_check: FAIL: " + msg)
    sys.exit(1)


def main():
    a = sys.argv[1:]
    path = a.pop(0)
    expect, relight = {}, None
    while a:
        o = a.pop(0)
        if o == "--expect":
            k, v = a.pop(0).split("=")
            expect[k] = int(v)
        elif o == "--relight":
            relight = (a.pop(0), int(a.pop(0)), int(a.pop(0)), int(a.pop(0)),
                       int(a.pop(0)))
    data = open(path, "rb").read()
    try:
        ctx = g.check_file(data)
    except g.Reject as r:
        fail("%s: rejected by the spec-only reader: %s %s" % (path, r.rule, r.why))
    if ctx["profile"] != 3 or ctx["vmaj"] != 1 or ctx["vmin"] < 1:
        fail("profile %d version %d.%d" % (ctx["profile"], ctx["vmaj"], ctx["vmin"]))
    if ctx["flags"] & 1 or not ctx["flags"] & 2:
        fail("flags %d: HAS_BACK must be clear, HAS_DEPTH set" % ctx["flags"])
    if ctx["tau"] != 0:
        fail("tau_q14 %d, not 0" % ctx["tau"])
    if any(l[3] != 1 for l in ctx["lights"]):
        fail("a light's use is not 1")
    m = ctx["model"]
    got = dict(basis=m["basis"], k=m["k"], horizon=m["horizon"], visibility=m["visibility"],
               dirs=len(ctx["vdir"]["dirs"]) if ctx.get("vdir") else 0)
    for k, v in expect.items():
        if got[k] != v:
            fail("MODL/VDIR %s = %d, expected %d" % (k, got[k], v))
    vis = 0
    for e in ctx["ents"]:
        if e["type"] == g.fourcc(b"VISB"):
            if e["filter"] != 0:
                fail("VISB of camera %d filtered" % e["camera"])
            cam = ctx["cams"][e["camera"]]
            w, h = cam["width"], cam["height"]
            plane = ctx["planes"][(e["camera"], b"VISB")]
            R = (w + 7) // 8
            if w % 8:
                mask = 0xFF & ~((1 << (w % 8)) - 1)
                for p in range(len(plane) // R):
                    if plane[p * R + R - 1] & mask:
                        fail("VISB of camera %d: unused bits set" % e["camera"])
            vis += 1
    print("model_check: %s opens, decodes and verifies by the spec-only reader; "
          "version 1.%d, MODL %s, %d VISB planes" % (path, ctx["vmin"], got, vis))
    if relight:
        from relight_crc import png_rgb
        png, c, lx, ly, lz = relight
        cam = ctx["cams"][c]
        planes = {t: ctx["planes"][(c, t)] for t in (b"CHRM", b"DPTH", b"LUMQ", b"HNRM", b"VISB")
                  if (c, t) in ctx["planes"]}
        quan_cam = ctx["quan"][c] if isinstance(ctx["quan"][0], list) else \
            ctx["quan"][m["k"] * c:m["k"] * (c + 1)]
        want = g.relight_p3_int(cam, planes, m, quan_cam, ctx.get("vdir"), (lx, ly, lz))
        w, h, rows = png_rgb(png)
        if (w, h) != (cam["width"], cam["height"]) or bytes(rows) != want:
            fail("ptlf relight's camera %d differs from the spec-only relight" % c)
        print("model_check: camera %d relit by (%d, %d, %d): ptlf relight equals "
              "the spec-only relight" % (c, lx, ly, lz))


main()
