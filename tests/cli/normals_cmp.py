#!/usr/bin/python3
"""normals_cmp.py - angles between normal maps, for test_image_modes.sh.

  normals_cmp.py A B [--max-mean DEG] [--max-p95 DEG]

A and B are normal maps: a PNG written as RGB = (n + 1) / 2 * 255 (what
`ptlf relight --mode normals` writes), a .npy of unit normals (H, W, 3), or
a .npy of rti_ref.py's --mode normals output (0..255 units, detected by
its range), or raw little-endian float64 H*W*3 with --raw-shape H,W for B.
Prints the mean, median and 95th percentile angle in degrees over the
pixels where both normals are defined (a grey-free pixel: |n| > 0.5), and
exits 1 when a bound is exceeded.
"""
import argparse
import sys

import numpy as np


def load(path, shape=None):
    if path.endswith(".png"):
        from PIL import Image
        a = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)
        return a / 127.5 - 1.0
    if path.endswith(".npy"):
        a = np.load(path).astype(np.float64)
        if a.max() > 1.5:
            a = a / 127.5 - 1.0
        return a
    h, w = shape
    return np.fromfile(path, dtype="<f8").reshape(h, w, 3)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--raw-shape")
    ap.add_argument("--max-mean", type=float)
    ap.add_argument("--max-p95", type=float)
    ap.add_argument("--label", default="")
    o = ap.parse_args()
    shape = tuple(int(v) for v in o.raw_shape.split(",")) if o.raw_shape else None
    a, b = load(o.a, shape), load(o.b, shape)
    if a.shape != b.shape:
        print("shapes differ: %s %s" % (a.shape, b.shape))
        return 1
    na, nb = np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1)
    ok = (na > 0.5) & (nb > 0.5)
    c = np.sum(a * b, axis=-1)[ok] / (na[ok] * nb[ok])
    ang = np.degrees(np.arccos(np.clip(c, -1, 1)))
    mean, med, p95 = ang.mean(), np.median(ang), np.percentile(ang, 95)
    print("%s mean %.2f median %.2f p95 %.2f deg over %d pixels" %
          (o.label, mean, med, p95, ang.size))
    if o.max_mean is not None and mean > o.max_mean:
        return 1
    if o.max_p95 is not None and p95 > o.max_p95:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
