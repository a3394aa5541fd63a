#!/usr/bin/python3
"""modes_check.py - value checks of `ptlf relight --mode specular` and
`--mode diffuse-gain` on p4_normals files (test_image_modes.sh).

  modes_check.py specular NORMALS.f64 W,H DEFAULT.png SPEC.png LX,LY,LZ KD KS EXP
      every pixel: SPEC = kd I + ks Y s with I the default relight at the
      light, Y its luminance (mean of I; 'lum' files have colour (1, .8, .6)
      so Y = I_R), s = clamp(n.h, 0, 1)^exp from the true normal: within 3
      steps; and the brightest highlight's pixel has n.h > 0.999.
  modes_check.py gain W,H D0.png D.png G.png GAIN
      plane pixels (the image's corners): G = D0 + g (D - D0) within
      (g + 1) / 2 + 1 steps (the gained biquadratic keeps its maximum's value D0, taken at
      the light along the normal, and multiplies the fall-off by g).
"""
import sys

import numpy as np
from PIL import Image


def png(path):
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


def specular(a):
    w, h = (int(v) for v in a[1].split(","))
    n = np.fromfile(a[0], dtype="<f8").reshape(h, w, 3)
    I, S = png(a[2]), png(a[3])
    l = np.array([float(v) for v in a[4].split(",")])
    kd, ks, ex = float(a[5]), float(a[6]), float(a[7])
    l /= np.linalg.norm(l)
    hv = l + np.array([0, 0, 1.0])
    hv /= np.linalg.norm(hv)
    d = np.clip(n @ hv, 0, 1)
    s = d ** ex
    Y = I.mean(axis=2) if a[8] == "rgb" else I[:, :, 0]
    want = np.clip(kd * I + (ks * Y * s)[:, :, None], 0, 255)
    err = np.abs(S - want)
    # where n.h ~ 1, a step of I or of the normal moves the highlight most
    print("specular: max |err| %.2f (mean %.3f); highlight n.h max %.5f"
          % (err.max(), err.mean(), d.max()))
    peak = np.unravel_index(np.argmax(S.sum(axis=2) - kd * I.sum(axis=2)), d.shape)
    print("specular: brightest highlight at pixel %s, n.h there %.5f"
          % (peak, d[peak]))
    return 0 if err.max() <= 3 and d[peak] > 0.999 else 1


def gain(a):
    w, h = (int(v) for v in a[0].split(","))
    D0, D, G = png(a[1]), png(a[2]), png(a[3])
    g = float(a[4])
    m = np.zeros((h, w), bool)
    c = max(2, min(w, h) // 10)
    m[:c, :c] = m[:c, -c:] = m[-c:, :c] = m[-c:, -c:] = True
    want = np.clip(D0 + g * (D - D0), 0, 255)
    err = np.abs(G - want)[m]
    print("diffuse-gain %.1f: plane pixels max |err| %.2f (mean %.3f), "
          "mean D0 %.1f D %.1f G %.1f" % (g, err.max(), err.mean(),
                                         D0[m].mean(), D[m].mean(), G[m].mean()))
    # D and D0 are rounded bytes: g + 1 half steps, and one for G's own
    return 0 if err.max() <= 0.5 * (g + 1) + 1 else 1


if __name__ == "__main__":
    sys.exit({"specular": specular, "gain": gain}[sys.argv[1]](sys.argv[2:]))
