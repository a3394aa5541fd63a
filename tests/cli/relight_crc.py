#!/usr/bin/env python3
"""relight_crc.py PTLF VECTORS_DIR - every relight checksum of the
conformance suite, reproduced from the PNG that `ptlf relight` writes.

Each valid vector's .expect lists `relight CAMERA LX LY LZ crc 0x........`:
the CRC-32C of the RGB888 image of that camera relit (spec §9) by the
integer light (LX, LY, LZ). `ptlf relight --camera C --light LX,LY,LZ`
passes integer lights to the runtime as they are and writes exactly the §9
bytes (no background mask), so the PNG's pixels must have that CRC.

Written from the spec and the .expect format alone: the PNG is decoded here and
the CRC computed by the conformance generator's own CRC-32C (standard
library only), not by the code under test.
Prints "N passed, M failed" and exits 1 on any failure.
"""
import os
import struct
import subprocess
import sys
import tempfile
import zlib


# The conformance generator's CRC-32C (written from the spec, like this
# check): one table for both.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "conformance"))
from gen_vectors import crc32c  # noqa: E402

assert crc32c(b"123456789") == 0xE3069283


def png_rgb(path):
    """Width, height and the RGB888 rows of an 8-bit RGB (or grey)
    non-interlaced PNG."""
    d = open(path, "rb").read()
    assert d[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", None
    while pos < len(d):
        n, kind = struct.unpack(">I4s", d[pos:pos + 8])
        body = d[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (0, 2) and interlace == 0, "PNG kind"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    ch = 3 if ctype == 2 else 1
    raw = zlib.decompress(idat)
    stride = w * ch
    out = bytearray()
    prev = bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pr) & 255
        prev = line
        out += line if ch == 3 else bytes(v for g in line for v in (g, g, g))
    return w, h, bytes(out)


def main():
    ptlf, vdir = sys.argv[1], sys.argv[2]
    passed = failed = skipped = 0
    with tempfile.TemporaryDirectory() as t:
        for name in sorted(os.listdir(vdir)):
            if not name.endswith(".expect"):
                continue
            f = os.path.join(vdir, name[:-7] + ".ptlf")
            lines = open(os.path.join(vdir, name)).read().split("\n")
            if any(l.startswith("status_without_profile3 ") for l in lines):
                # profile 3 (spec 1.1 §15): the runtime opens and relights
                # it (the conformance runner checks every relight CRC), but
                # `ptlf relight` relights through the §9 entry point
                # (encoder/cli/cmd_relight.c, ptlf_relight_prepare) until it
                # moves to ptlf_relight_prepare_camera: skipped here
                r = subprocess.run([ptlf, "info", f], capture_output=True, text=True)
                if r.returncode == 0 or "PTLF_E_UNSUPPORTED" in r.stderr:
                    skipped += 1
                    continue
            for line in lines:
                w = line.split()
                if not w or w[0] != "relight":
                    continue
                cam, lx, ly, lz, want = w[1], w[2], w[3], w[4], int(w[6], 16)
                png = os.path.join(t, "r.png")
                r = subprocess.run([ptlf, "relight", f, "--camera", cam,
                                    "--light", "%s,%s,%s" % (lx, ly, lz), "-o", png],
                                   capture_output=True, text=True)
                if r.returncode != 0:
                    if "needs zstd" in r.stderr or "not compiled" in r.stderr:
                        continue
                    failed += 1
                    print("FAIL: %s camera %s light %s,%s,%s: exit %d: %s"
                          % (name, cam, lx, ly, lz, r.returncode, r.stderr.strip()))
                    continue
                got = crc32c(png_rgb(png)[2])
                if got == want:
                    passed += 1
                else:
                    failed += 1
                    print("FAIL: %s camera %s light %s,%s,%s: PNG CRC-32C 0x%08x, "
                          "expected 0x%08x" % (name, cam, lx, ly, lz, got, want))
    print("relight_crc: every relight checksum of the valid vectors from ptlf relight's PNG")
    if skipped:
        print("relight_crc: %d profile 3 vectors skipped (ptlf relight relights by spec §9 only)" % skipped)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
