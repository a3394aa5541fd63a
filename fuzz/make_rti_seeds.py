#!/usr/bin/env python3
"""make_rti_seeds.py OUT_RTI OUT_RELIGHT - seed inputs for the .rti and
relight info.json fuzz targets (fuzz/fuzz_parsers.c), made at build time
rather than kept as binary files: small HSH .rti files with 4, 9 and 16
terms, LF and CR LF, comment lines, odd sizes; and an info.json for every
basis and colour layout the reader accepts (rbf and bilinear with an
inline basis), plus a few near misses."""
import json
import os
import struct
import sys


def rti(head, w, h, t):
    out = head.encode()
    out += struct.pack("<%df" % t, *[0.5 + k / 8 for k in range(t)])
    out += struct.pack("<%df" % t, *[-0.25 + k / 16 for k in range(t)])
    out += bytes((i * 7 + 13) & 255 for i in range(w * h * 3 * t))
    return out


def info(kind, colour, nplanes, w=4, h=3, **extra):
    d = {"width": w, "height": h, "format": "jpg", "type": kind,
         "colorspace": colour, "nplanes": nplanes,
         "lights": [0.1, 0.2, 0.97, -0.3, 0.1, 0.95, 0.0, -0.4, 0.92],
         "materials": [{"scale": [1.25 + p / 10 for p in range(nplanes)],
                        "bias": [p / 50 for p in range(nplanes)]}]}
    d.update(extra)
    return json.dumps(d).encode()


def main():
    rdir, jdir = sys.argv[1], sys.argv[2]
    os.makedirs(rdir, exist_ok=True)
    os.makedirs(jdir, exist_ok=True)
    rtis = {
        "hsh4_lf.rti": rti("#HSH1.2\n3\n3 2 3\n4 2 1\n", 3, 2, 4),
        "hsh9_crlf.rti": rti("#HSH1.2\r\n3\r\n2 2 3\r\n9 2 1\r\n", 2, 2, 9),
        "hsh16_comments.rti": rti("#HSH1.2\n# seed\n3\n1 3 3\n16 2 1\n", 1, 3, 16),
        "hsh9_1x1.rti": rti("#HSH1.2\n3\n1 1 3\n9 2 1\n", 1, 1, 9),
        "ptm_type1.rti": rti("#PTM1.2\n1\n2 2 3\n6 1 1\n", 2, 2, 6),
        "hsh_short.rti": rti("#HSH1.2\n3\n3 3 3\n4 2 1\n", 2, 2, 4),
    }
    for name, data in rtis.items():
        with open(os.path.join(rdir, name), "wb") as f:
            f.write(data)
    np1 = 4
    rbf_basis = [(i * 37) & 255 for i in range((np1 + 1) * 3 * 3)]
    bln_basis = [(i * 11) & 255 for i in range((3 + 1) * 4 * 3)]
    infos = {
        "ptm_rgb.json": info("ptm", "rgb", 18),
        "ptm_lrgb.json": info("ptm", "lrgb", 9, quality=95),
        "ptm_ycc.json": info("ptm", "ycc", 18, yccplanes=[6, 1, 1]),
        "hsh_rgb.json": info("hsh", "rgb", 27),
        "hsh4_lrgb.json": info("hsh", "lrgb", 7),
        "sh_rgb.json": info("sh", "rgb", 27),
        "rbf_mrgb.json": info("rbf", "mrgb", np1, sigma=0.125,
                              basis=rbf_basis),
        "rbf_mrgb_bin.json": info("rbf", "mrgb", np1, sigma=0.125),
        "bln_mrgb.json": info("bilinear", "mrgb", 3, resolution=2,
                              basis=bln_basis),
        "rbf_mycc.json": info("rbf", "mycc", 0, sigma=0.2,
                              yccplanes=[2, 1, 1]),
        "bad_type.json": info("dmd", "rgb", 9),
        "bad_planes.json": info("hsh", "rgb", 26),
    }
    for name, data in infos.items():
        if name == "rbf_mycc.json":  # nplanes from yccplanes
            d = json.loads(data)
            del d["nplanes"]
            n = 4
            d["materials"] = [{"scale": [1.0] * n, "bias": [0.0] * n,
                               "range": [300.0] * n}]
            data = json.dumps(d).encode()
        elif name.startswith(("rbf", "bln")):
            d = json.loads(data)
            d["materials"][0]["range"] = [400.0 + p for p in
                                          range(d["nplanes"])]
            data = json.dumps(d).encode()
        with open(os.path.join(jdir, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
