#!/usr/bin/python3
"""Self-checks of tests/reference/rti_ref.py (no network).

The analytic checks build their expected values by hand here (special
angles, quadrature of the basis functions, synthetic models whose answer is
known).  The data checks read ../shared/data (relative to the repository
root, or $PTLF_SHARED/data) and are skipped with a message when it is absent.
Run: /usr/bin/python3 tests/reference/test_rti_ref.py
"""

import itertools
import json
import math
import os
import struct
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import rti_ref as R  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.environ.get("PTLF_SHARED", os.path.join(ROOT, "..", "shared"))
DATA = os.path.join(SHARED, "data")
VASE = os.path.join(DATA, "rti", "vase.rti")
RELIGHT = os.path.join(DATA, "relight")
SETS = ("ptm", "lptm", "hsh", "rbf27")


def hemisphere_quadrature(n=48):
    """Nodes (theta, phi) and weights for the integral over the upper
    hemisphere, d omega = d(cos theta) d phi: Gauss-Legendre in t = cos theta
    on [0, 1] times the trapezoid (exact for trigonometric polynomials) in phi."""
    x, w = np.polynomial.legendre.leggauss(n)
    t = (x + 1) / 2
    wt = w / 2
    phi = np.arange(2 * n) * (2 * math.pi / (2 * n))
    wp = 2 * math.pi / (2 * n)
    T, P = np.meshgrid(t, phi, indexing="ij")
    W = np.outer(wt, np.full(len(phi), wp))
    return np.arccos(T).ravel(), P.ravel(), W.ravel()


def sphere_quadrature(n=32):
    x, w = np.polynomial.legendre.leggauss(n)
    phi = np.arange(2 * n) * (2 * math.pi / (2 * n))
    Z, P = np.meshgrid(x, phi, indexing="ij")
    W = np.outer(w, np.full(len(phi), 2 * math.pi / (2 * n)))
    s = np.sqrt(1 - Z ** 2)
    return (s * np.cos(P)).ravel(), (s * np.sin(P)).ravel(), Z.ravel(), W.ravel()


def synth_relight(info, raw, basis=None):
    base = {"width": raw.shape[2], "height": raw.shape[1], "format": "jpg"}
    base.update(info)
    return R.model_from_info(base, raw, basis)


class TestHSH(unittest.TestCase):
    def test_orthonormal_16(self):
        th, ph, w = hemisphere_quadrature()
        B = np.array([R.hsh_basis(a, b, 16) for a, b in zip(th, ph)])
        G = (B * w[:, None]).T @ B
        self.assertLess(np.abs(G - np.eye(16)).max(), 1e-10)

    def test_special_angles(self):
        # l = (0, 0, 1): theta = 0, t = 1, s = 0
        w = R.hsh_weights((0.0, 0.0, 1.0), 9, "rtiviewer")
        pi = 3.1415926535
        exp = [1 / math.sqrt(2 * pi), 0, math.sqrt(3 / (2 * pi)), 0, 0, 0,
               math.sqrt(5 / (2 * pi)), 0, 0]
        np.testing.assert_allclose(w, exp, atol=1e-15)
        # theta = 60 deg (t = 1/2, s = 1/2), phi = 0
        l = (math.sqrt(3) / 2, 0.0, 0.5)
        for viewer, pi in (("rtiviewer", 3.1415926535), ("openlime", 3.1415), ("relight", math.pi)):
            w = R.hsh_weights(l, 9, viewer)
            exp = [1 / math.sqrt(2 * pi), 0.5 * math.sqrt(6 / pi), 0, 0,
                   -0.25 * math.sqrt(30 / pi), 0, -0.5 * math.sqrt(5 / (2 * pi)), 0, 0]
            np.testing.assert_allclose(w, exp, atol=1e-12, err_msg=viewer)
        # theta = 60 deg, phi = 90 deg: cos 2phi = -1, sin 2phi = 0
        w = R.hsh_weights((0.0, math.sqrt(3) / 2, 0.5), 9, "relight")
        pi = math.pi
        exp = [1 / math.sqrt(2 * pi), 0, 0, 0.5 * math.sqrt(6 / pi),
               0.25 * math.sqrt(30 / pi), 0, -0.5 * math.sqrt(5 / (2 * pi)), 0, 0]
        np.testing.assert_allclose(w, exp, atol=1e-12)
        # phi from atan2 wraps to [0, 2pi): phi = 270 deg gives sin phi = -1
        w = R.hsh_weights((0.0, -math.sqrt(3) / 2, 0.5), 9, "relight")
        self.assertAlmostEqual(w[3], -0.5 * math.sqrt(6 / pi), places=12)

    def test_theta_clamp(self):
        # z = 0.1: acos = 1.4706 > pi/2 - 0.15 (openlime clamps) but
        # < pi/2 - 0.04 (RTIViewer does not).
        l = (math.sqrt(0.99), 0.0, 0.1)
        t_ol = math.cos(3.1415 / 2 - 0.15)
        w = R.hsh_weights(l, 9, "openlime")
        self.assertAlmostEqual(w[2], math.sqrt(3 / (2 * 3.1415)) * (2 * t_ol - 1), places=12)
        w = R.hsh_weights(l, 9, "rtiviewer")
        self.assertAlmostEqual(w[2], math.sqrt(3 / (2 * 3.1415926535)) * (2 * 0.1 - 1), places=12)
        # at the horizon RTIViewer clamps at pi/2 - 0.04
        w = R.hsh_weights((1.0, 0.0, 0.0), 9, "rtiviewer")
        t = math.cos(3.1415926535 / 2 - 0.04)
        self.assertAlmostEqual(w[2], math.sqrt(3 / (2 * 3.1415926535)) * (2 * t - 1), places=12)


class TestSH(unittest.TestCase):
    def test_real_sh_orthonormal(self):
        x, y, z, w = sphere_quadrature()
        B = np.array([R.sh_real(a, b, c) for a, b, c in zip(x, y, z)])
        G = (B * w[:, None]).T @ B
        self.assertLess(np.abs(G - np.eye(9)).max(), 1e-12)

    def test_relight_is_real_sh(self):
        l = R.unit_light((0.3, -0.4, 0.8))
        np.testing.assert_allclose(R.sh_weights(l, "relight"), R.sh_real(*l), atol=1e-12)

    def test_openlime_known_values(self):
        PI = 3.1415
        np.testing.assert_allclose(
            R.sh_weights((0.0, 0.0, 1.0), "openlime"),
            [0.5 / math.sqrt(PI), 0, 0.5 * math.sqrt(3 / PI), 0, 0, 0, math.sqrt(5 / PI), 0, 0],
            atol=1e-15)
        # openlime vs the orthonormal basis: x and y swapped in terms 1/3 and
        # 5/7, term 6 doubled, term 8 negated, PI = 3.1415.
        l = R.unit_light((0.3, -0.4, 0.8))
        o = R.sh_weights(l, "openlime")
        r = R.sh_real(*l) * np.sqrt(math.pi / 3.1415)
        np.testing.assert_allclose(o[[0, 1, 2, 3, 4, 5, 6, 7, 8]],
                                   r[[0, 3, 2, 1, 4, 7, 6, 5, 8]] * [1, 1, 1, 1, 1, 1, 2, 1, -1],
                                   atol=1e-12)


class TestPTM(unittest.TestCase):
    def test_weights(self):
        np.testing.assert_array_equal(R.ptm_weights((0.0, 0.0, 1.0)), [1, 0, 0, 0, 0, 0])
        np.testing.assert_allclose(R.ptm_weights((0.6, -0.2, 0.77)), [1, 0.6, -0.2, 0.36, -0.12, 0.04])
        np.testing.assert_allclose(R.ptm_weights((0.5, 0.25, 0.8), 10)[6:],
                                   [0.125, 0.0625, 0.03125, 0.015625])

    def test_zenith_is_constant_term(self):
        rng = np.random.default_rng(1)
        raw = rng.integers(0, 256, size=(18, 4, 5), dtype=np.uint8)
        scale = list(rng.uniform(0.5, 2, 18))
        bias = list(rng.uniform(0, 0.8, 18))
        m = synth_relight({"type": "ptm", "colorspace": "rgb", "nplanes": 18,
                           "materials": [{"scale": scale, "bias": bias}]}, raw)
        img = R.evaluate(m, (0.0, 0.0, 1.0))
        exp = 255 * (raw[:3].astype(float) / 255 - np.array(bias[:3])[:, None, None]) * \
            np.array(scale[:3])[:, None, None]
        np.testing.assert_allclose(img, exp.transpose(1, 2, 0), atol=1e-9)

    def test_rgb_lrgb_by_hand(self):
        # one pixel, hand values: light (0.6, 0, 0.8) -> w = 1, .6, 0, .36, 0, 0
        l = (0.6, 0.0, 0.8)
        raw = np.array([10, 20, 30, 40, 50, 60, 70, 80, 90], dtype=np.uint8).reshape(9, 1, 1)
        scale = [2.0] * 9
        bias = [0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2]
        m = synth_relight({"type": "ptm", "colorspace": "lrgb", "nplanes": 9,
                           "materials": [{"scale": scale, "bias": bias}]}, raw)
        # L = 1*(40/255-.1)*2 + .6*(50/255-.1)*2 + 0 + .36*(70/255-.2)*2
        L = (40 / 255 - .1) * 2 + .6 * (50 / 255 - .1) * 2 + .36 * (70 / 255 - .2) * 2
        got = R.evaluate(m, l, viewer="openlime")[0, 0]
        np.testing.assert_allclose(got, [255 * L * 2 * 10 / 255, 255 * L * 2 * 20 / 255,
                                         255 * L * 2 * 30 / 255], rtol=1e-12)
        got = R.evaluate(m, l, viewer="relight")[0, 0]
        np.testing.assert_allclose(got, [L * 10, L * 20, L * 30], rtol=1e-12)


class TestRBF(unittest.TestCase):
    def lights(self):
        rng = np.random.default_rng(7)
        v = rng.normal(size=(60, 3))
        v[:, 2] = np.abs(v[:, 2]) + 0.3
        return v / np.linalg.norm(v, axis=1, keepdims=True)

    def test_weights_sum_to_one(self):
        L = self.lights()
        for l in ((0, 0, 1), R.unit_light((0.5, -0.3, 0.6)), R.unit_light((0.95, 0.1, 0.2))):
            for mode in ("classic", "adaptive"):
                idx, w = R.rbf_light_weights(l, L, 0.125, mode)
                self.assertAlmostEqual(w.sum(), 1.0, places=12)
                self.assertTrue(np.all(w > 0))
            idx, w = R.rbf_light_weights(l, L, 0.125, "classic")
            # the kept weights are those above 0.001 after the first normalisation
            g = np.exp(-np.sum((L - l) ** 2, axis=1) / 0.125 ** 2)
            g /= g.sum()
            np.testing.assert_array_equal(idx, np.nonzero(g > 0.001)[0])
            np.testing.assert_allclose(w, g[idx] / g[idx].sum(), rtol=1e-12)

    def test_two_lights_by_hand(self):
        L = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
        # l = L0: d0 = 0, d1^2 = 0.36 + 0.04 = 0.4; sigma = 0.5: w1/w0 = e^-1.6
        idx, w = R.rbf_light_weights(L[0], L, 0.5, "classic")
        e = math.exp(-1.6)
        np.testing.assert_allclose(w, [1 / (1 + e), e / (1 + e)], rtol=1e-12)
        # adaptive: D = (0 + d e^{-2d}) / (1 + e^{-2d}), eps = 8/D
        d = math.sqrt(0.4)
        D = d * math.exp(-2 * d) / (1 + math.exp(-2 * d))
        e = math.exp(-8 / D * 0.4)
        idx, w = R.rbf_light_weights(L[0], L, 0.5, "adaptive")
        np.testing.assert_allclose(w, [1 / (1 + e), e / (1 + e)], rtol=1e-12)

    def test_mrgb_by_hand(self):
        L = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
        nplanes = 3
        rng = np.random.default_rng(3)
        bb = rng.integers(0, 256, size=(nplanes + 1) * 2 * 3).astype(np.uint8)
        rngs = [100.0, 200.0, 300.0]
        raw = rng.integers(0, 256, size=(nplanes, 2, 2), dtype=np.uint8)
        scale, bias = [1.5, 2.0, 2.5], [0.5, 0.4, 0.3]
        m = synth_relight({"type": "rbf", "colorspace": "mrgb", "nplanes": nplanes, "sigma": 0.5,
                           "lights": list(L.ravel()),
                           "materials": [{"scale": scale, "bias": bias, "range": rngs}]}, raw, bb)
        e = math.exp(-1.6)
        w = [1 / (1 + e), e / (1 + e)]
        b = bb.reshape(nplanes + 1, 2, 3).astype(float)
        basis = np.concatenate([b[:1] / 255, (b[1:] - 127) / np.array(rngs)[:, None, None]])
        Wc = w[0] * basis[:, 0, :] + w[1] * basis[:, 1, :]
        y, x = 1, 0
        P = [(raw[p, y, x] / 255 - bias[p]) * scale[p] for p in range(nplanes)]
        exp = 255 * (Wc[0] + sum(Wc[p + 1] * P[p] for p in range(nplanes)))
        np.testing.assert_allclose(R.evaluate(m, L[0])[y, x], exp, rtol=1e-12)


class TestBLN(unittest.TestCase):
    def test_nodes_reproduced(self):
        Rz = 5
        nplanes = 3
        rng = np.random.default_rng(5)
        bb = rng.integers(0, 256, size=(nplanes + 1) * Rz * Rz * 3).astype(np.uint8)
        raw = np.zeros((nplanes, 1, 1), dtype=np.uint8)
        m = synth_relight({"type": "bilinear", "colorspace": "mrgb", "nplanes": nplanes,
                           "resolution": Rz, "materials": [{"scale": [1] * 3, "bias": [0] * 3,
                                                            "range": [50.0, 60.0, 70.0]}]}, raw, bb)
        for i, j in itertools.product(range(Rz), repeat=2):
            u, v = 2 * i / (Rz - 1) - 1, 2 * j / (Rz - 1) - 1
            x, y = (u - v) / 2, (u + v) / 2
            z = 1 - abs(x) - abs(y)
            self.assertGreaterEqual(z, -1e-12)
            for scale in (1.0, 1 / math.sqrt(x * x + y * y + z * z)):  # L1 or L2 unit
                Wc = R.color_weights(m, (x * scale, y * scale, max(z, 0) * scale), "openlime")
                np.testing.assert_allclose(Wc, m.basis[:, i + j * Rz, :], atol=1e-12)

    def test_midpoint(self):
        (sx, sy), s = R.bln_node_weights((0.0, 0.0, 1.0), 4)  # u = v = 0 -> X = Y = 1.5
        self.assertEqual((sx, sy), (1, 1))
        np.testing.assert_allclose(s, [0.25] * 4)


class TestMYCC(unittest.TestCase):
    def test_to_rgb(self):
        # toRgb: G = Y + c2/2, B = Y - c2/2 - c1/2, R = B + c1
        np.testing.assert_allclose(R.ycc_to_rgb(np.array([0.5, 0.2, 0.1])), [0.55, 0.55, 0.35])
        np.testing.assert_allclose(R.ycc_to_rgb(np.array([0.3, 0.0, 0.0])), [0.3] * 3)


    def test_mycc_by_hand(self):
        """yccplanes (2, 1, 1): openlime reads jpegs below yccplanes[0] = 2 as
        Y/C1/C2 triples, relight those below yccplanes[1] = 1 (the rest Y)."""
        nplanes = 4
        bb = np.arange((nplanes + 1) * 3, dtype=np.uint8) * 10 + 5   # one light
        raw = np.array([30, 60, 90, 120], dtype=np.uint8).reshape(4, 1, 1)
        m = synth_relight({"type": "rbf", "colorspace": "mycc", "yccplanes": [2, 1, 1], "sigma": 0.2,
                           "lights": [0.0, 0.0, 1.0],
                           "materials": [{"scale": [2.0] * 4, "bias": [0.25] * 4,
                                          "range": [10.0, 20.0, 30.0, 40.0]}]}, raw, bb)
        b = bb.reshape(5, 3).astype(float)
        W = np.vstack([b[:1] / 255, (b[1:] - 127) / np.array([10.0, 20, 30, 40])[:, None]])
        P = [(v / 255 - 0.25) * 2 for v in (30, 60, 90, 120)]
        y_ol = W[0] + np.array([W[1, 0] * P[0], W[2, 1] * P[1], W[3, 2] * P[2]])
        y_ol[0] += W[4, 0] * P[3]          # plane 3 = jpeg 1 channel 0: j < 2, own channel 0
        y_rl = W[0] + np.array([W[1, 0] * P[0], W[2, 1] * P[1], W[3, 2] * P[2]])
        y_rl[0] += W[4, 0] * P[3]          # plane 3 is a Y plane: channel 0 too
        for viewer, y in (("openlime", y_ol), ("relight", y_rl)):
            np.testing.assert_allclose(R.evaluate(m, (0, 0, 1), viewer=viewer)[0, 0],
                                       255 * R.ycc_to_rgb(y), rtol=1e-12)
        # where they differ: yccplanes (1, 1, 1) + 3 more Y planes in jpeg 1
        raw = np.array([30, 60, 90, 120, 150, 180], dtype=np.uint8).reshape(6, 1, 1)
        bb = (np.arange(7 * 3) * 7 % 250).astype(np.uint8)
        m = synth_relight({"type": "rbf", "colorspace": "mycc", "yccplanes": [4, 1, 1], "sigma": 0.2,
                           "lights": [0.0, 0.0, 1.0],
                           "materials": [{"scale": [2.0] * 6, "bias": [0.25] * 6,
                                          "range": [10.0] * 6}]}, raw, bb)
        b = bb.reshape(7, 3).astype(float)
        W = np.vstack([b[:1] / 255, (b[1:] - 127) / 10.0])
        P = [(v / 255 - 0.25) * 2 for v in (30, 60, 90, 120, 150, 180)]
        y_ol = W[0] + np.array([W[1 + k, k] * P[k] + W[4 + k, k] * P[3 + k] for k in range(3)])
        y_rl = W[0] + np.array([W[1 + k, k] * P[k] for k in range(3)])
        y_rl[0] += sum(W[4 + k, 0] * P[3 + k] for k in range(3))
        np.testing.assert_allclose(R.evaluate(m, (0, 0, 1), viewer="openlime")[0, 0],
                                   255 * R.ycc_to_rgb(y_ol), rtol=1e-12)
        np.testing.assert_allclose(R.evaluate(m, (0, 0, 1), viewer="relight")[0, 0],
                                   255 * R.ycc_to_rgb(y_rl), rtol=1e-12)


class TestRTIFile(unittest.TestCase):
    def write_rti(self, path, w, h, nterms, scale, bias, px):
        with open(path, "wb") as f:
            f.write(b"#HSH1.2\r\n3\r\n%d %d 3\r\n%d 2 1\r\n" % (w, h, nterms))
            f.write(struct.pack("<%df" % nterms, *scale))
            f.write(struct.pack("<%df" % nterms, *bias))
            f.write(px.tobytes())

    def test_synthetic(self):
        w, h, n = 3, 2, 9
        rng = np.random.default_rng(11)
        px = rng.integers(0, 256, size=(h, w, 3, n), dtype=np.uint8)
        scale = list(rng.uniform(0.5, 3, n).astype(np.float32))
        bias = list(rng.uniform(-1, 1, n).astype(np.float32))
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "t.rti")
            self.write_rti(p, w, h, n, scale, bias, px)
            m = R.load(p)
            l = (math.sqrt(3) / 2, 0.0, 0.5)
            img = R.evaluate(m, l, viewer="rtiviewer")
            out = os.path.join(d, "o.npy")
            R.main(["relight", p, "--light", str(l[0]), "0", "0.5", "--out", out])
            np.testing.assert_allclose(np.load(out), img, atol=1e-12)
            R.main(["relight", p, "--light", str(l[0]), "0", "0.5", "--out", os.path.join(d, "o.png")])
        pi = 3.1415926535
        hw = [1 / math.sqrt(2 * pi), 0.5 * math.sqrt(6 / pi), 0, 0, -0.25 * math.sqrt(30 / pi),
              0, -0.5 * math.sqrt(5 / (2 * pi)), 0, 0]
        for y, x, c in itertools.product(range(h), range(w), range(3)):
            v = sum(hw[k] * (px[y, x, c, k] / 255.0 * float(scale[k]) + float(bias[k]))
                    for k in range(n))
            # file row y is image row y (top row first)
            self.assertAlmostEqual(img[y, x, c], 255 * v, places=9)

    def test_rejects_other_types(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "t.rti")
            with open(p, "wb") as f:
                f.write(b"#HSH1.2\n2\n1 1 3\n9 2 1\n" + bytes(72 + 27))
            with self.assertRaises(ValueError):
                R.load(p)


class TestNormals(unittest.TestCase):
    def test_T_inverts_lights(self):
        np.testing.assert_allclose(R.OPENLIME_T @ R.OPENLIME_NLIGHTS, np.eye(3), atol=2e-3)
        L, T = R.normal_lights("rtiviewer")
        np.testing.assert_allclose(L[0], [0.612372, 0.353553, 0.707107], atol=1e-6)
        np.testing.assert_allclose(L, R.OPENLIME_NLIGHTS, atol=1e-3)

    def lambert_sh(self, n, viewer):
        """An SH rgb model whose luminance is exactly 3 * (n . l)."""
        PI = 3.1415 if viewer == "openlime" else math.pi
        A = 0.5 * math.sqrt(3 / PI)
        c = np.zeros(9)
        if viewer == "openlime":
            c[1], c[3], c[2] = n[0] / A, n[1] / A, n[2] / A
        else:
            c[3], c[1], c[2] = n[0] / A, n[1] / A, n[2] / A
        m = R.Model()
        m.kind, m.type, m.colorspace = "relight", "sh", "rgb"
        m.width = m.height = 1
        m.nterms, m.nplanes = 9, 27
        m.planes = np.repeat(c, 3)[:, None, None]
        m.raw = np.full((27, 1, 1), 255, dtype=np.uint8)  # diffuse: plane_0 texture 1.0
        return m

    def test_lambertian_sh(self):
        n = R.unit_light((0.3, -0.5, 0.8))
        for viewer in ("openlime", "relight"):
            m = self.lambert_sh(n, viewer)
            l = R.unit_light((-0.2, 0.4, 0.9))
            self.assertAlmostEqual(R.render(m, l, viewer)[0, 0, 0], float(n @ l), places=12)
            np.testing.assert_allclose(R.normals_threelight(m, viewer)[0, 0], n, atol=2e-3)
            np.testing.assert_allclose(R.normals_analytic(m, viewer)[0, 0], n, atol=1e-12)
            img = R.evaluate(m, l, "diffuse", viewer)
            self.assertAlmostEqual(img[0, 0, 0] / 255.0, float(n @ l), delta=3e-3)
            img = R.evaluate(m, l, "specular", viewer)
            self.assertAlmostEqual(img[0, 0, 0] / 255.0, float(n @ l) ** 10, delta=5e-3)

    def test_ptm_maximum(self):
        u0, v0 = 0.3, -0.2
        c = np.array([1 - u0 * u0 - v0 * v0, 2 * u0, 2 * v0, -1, 0, -1])  # 1-(x-u0)^2-(y-v0)^2
        m = R.Model()
        m.kind, m.type, m.colorspace = "relight", "ptm", "lrgb"
        m.width = m.height = 1
        m.nterms, m.nplanes = 6, 9
        m.planes = np.concatenate([np.ones(3), c])[:, None, None]
        np.testing.assert_allclose(R.normals_analytic(m)[0, 0],
                                   [u0, v0, math.sqrt(1 - u0 * u0 - v0 * v0)], atol=1e-12)

    def test_hsh_first_order_argmax(self):
        rng = np.random.default_rng(2)
        th, ph, _ = hemisphere_quadrature(200)
        for _ in range(5):
            c = np.zeros(9)
            c[:4] = rng.normal(size=4)
            m = R.Model()
            m.kind, m.type, m.colorspace = "rti", "hsh", "rgb"
            m.width = m.height = 1
            m.nterms, m.nplanes = 9, 27
            m.planes = np.repeat(c, 3)[:, None, None]
            n = R.normals_analytic(m, "relight")[0, 0]
            f = np.array([R.hsh_basis(a, b, 4) @ c[:4] for a, b in zip(th, ph)])
            k = np.argmax(f)
            best = np.array([math.sin(th[k]) * math.cos(ph[k]), math.sin(th[k]) * math.sin(ph[k]),
                             math.cos(th[k])])
            self.assertGreater(float(n @ best), 0.999)
            fn = R.hsh_basis(math.acos(n[2]), math.atan2(n[1], n[0]), 4) @ c[:4]
            self.assertGreaterEqual(fn, f.max() - 1e-9)


@unittest.skipUnless(os.path.exists(VASE), "no %s: skipping the vase.rti checks" % VASE)
class TestVase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.m = R.load(VASE)

    def test_header(self):
        m = self.m
        self.assertEqual((m.width, m.height, m.nterms), (320, 470, 9))

    def test_brightness(self):
        img = R.evaluate(self.m, (0.0, 0.0, 1.0))
        mean = img.mean()
        out = np.mean((img < -0.5) | (img > 255.5))
        print("\n  vase.rti at (0,0,1): mean %.2f, %.3f%% of samples outside 0..255" % (mean, 100 * out))
        self.assertTrue(60 < mean < 160, mean)
        self.assertLess(out, 0.01)

    def test_frame(self):
        """+x right, +y up: on the vase (a body of revolution) the normals'
        x follows the column, and light from +x brightens the right half."""
        m = self.m
        img = R.evaluate(m, (0.0, 0.0, 1.0)).mean(axis=2)
        mask = img > 40
        H, W = mask.shape
        yy, xx = np.mgrid[0:H, 0:W]
        n = R.normals_threelight(m)
        cx = np.corrcoef(n[..., 0][mask], xx[mask])[0, 1]
        cy = np.corrcoef(n[..., 1][mask], -yy[mask])[0, 1]
        print("\n  vase.rti normals: corr(nx, column) %.3f, corr(ny, -row) %.3f" % (cx, cy))
        self.assertGreater(cx, 0.9)
        self.assertGreater(cy, 0.2)
        a = R.evaluate(m, R.unit_light((0.7, 0, 0.7))).mean(axis=2)
        b = R.evaluate(m, R.unit_light((-0.7, 0, 0.7))).mean(axis=2)
        d = a - b
        self.assertGreater(d[:, W // 2:][mask[:, W // 2:]].mean(), 50)
        self.assertLess(d[:, :W // 2][mask[:, :W // 2]].mean(), -50)
        na = R.normals_analytic(m)
        dot = np.sum(na * n, axis=2)[mask]
        print("  vase.rti: analytic vs three-light normals, mean dot %.3f" % dot.mean())
        self.assertGreater(dot.mean(), 0.9)

    def test_pixels_by_hand(self):
        """A second reading of the file, byte offsets by hand, at a few pixels."""
        with open(VASE, "rb") as f:
            data = f.read()
        hdr = b"#HSH1.2\r\n3\r\n320 470 3\r\n9 2 1\r\n"
        self.assertTrue(data.startswith(hdr))
        o = len(hdr)
        scale = struct.unpack_from("<9f", data, o)
        bias = struct.unpack_from("<9f", data, o + 36)
        o += 72
        l = R.unit_light((-0.4, 0.3, 0.8))
        img = R.evaluate(self.m, l, viewer="rtiviewer")
        pi = 3.1415926535
        th, ph = math.acos(l[2]), math.atan2(l[1], l[0]) % (2 * pi)
        w = R.hsh_basis(th, ph, 9, pi)
        for (y, x) in ((0, 0), (235, 160), (469, 319), (100, 37), (400, 250)):
            for c in range(3):
                base = o + ((y * 320 + x) * 3 + c) * 9
                v = sum(w[k] * (data[base + k] / 255.0 * scale[k] + bias[k]) for k in range(9))
                self.assertAlmostEqual(img[y, x, c], 255 * v, places=9)

    def test_viewers_agree_high(self):
        l = R.unit_light((0.3, 0.2, 0.9))
        a = R.evaluate(self.m, l, viewer="rtiviewer")
        b = R.evaluate(self.m, l, viewer="openlime")
        p = R.psnr(a, b)
        print("\n  vase.rti rtiviewer vs openlime HSH conventions at (0.3,0.2,0.9): %.1f dB" % p)
        self.assertGreater(p, 60)  # only PI = 3.1415 differs above both clamps


@unittest.skipUnless(all(os.path.exists(os.path.join(RELIGHT, s, "info.json")) for s in SETS),
                     "no %s/{ptm,lptm,hsh,rbf27}: skipping the relight set checks" % RELIGHT)
class TestRelightSets(unittest.TestCase):
    LIGHTS = [(0, 0, 1), (0.3, 0.3, 0.906), (-0.5, 0.2, 0.843), (0.6, -0.4, 0.693), (0.1, -0.7, 0.707)]
    MIN_PSNR = 19.0   # different fits of the same photos: measured 20.5 .. 31 dB

    @classmethod
    def setUpClass(cls):
        cls.m = {s: R.load(os.path.join(RELIGHT, s)) for s in SETS}

    def renders(self, l):
        m = self.m
        return {"ptm": R.evaluate(m["ptm"], l), "lptm": R.evaluate(m["lptm"], l, viewer="relight"),
                "hsh": R.evaluate(m["hsh"], l), "rbf27": R.evaluate(m["rbf27"], l)}

    def test_loaded(self):
        m = self.m
        self.assertEqual((m["ptm"].type, m["ptm"].colorspace, m["ptm"].nterms), ("ptm", "rgb", 6))
        self.assertEqual((m["lptm"].colorspace, m["lptm"].nterms), ("lrgb", 6))
        self.assertEqual((m["hsh"].type, m["hsh"].nterms), ("hsh", 9))
        self.assertEqual((m["rbf27"].type, m["rbf27"].colorspace, m["rbf27"].basis.shape),
                         ("rbf", "mrgb", (28, 116, 3)))

    def test_agreement(self):
        print("\n  relight sets, PSNR (dB) of the clamped float images at the same light:")
        worst = {}
        for l in self.LIGHTS:
            l = R.unit_light(l)
            imgs = self.renders(l)
            means = " ".join("%s %.1f" % (k, v.mean()) for k, v in imgs.items())
            row = []
            for a, b in itertools.combinations(SETS, 2):
                p = R.psnr(np.clip(imgs[a], 0, 255), np.clip(imgs[b], 0, 255))
                worst[a, b] = min(worst.get((a, b), 99), p)
                row.append("%s/%s %.1f" % (a, b, p))
            print("   l=(%.2f,%.2f,%.2f) mean: %s" % (tuple(l) + (means,)))
            print("      " + ", ".join(row))
            for k, v in imgs.items():
                self.assertTrue(50 < v.mean() < 200, (k, v.mean()))
        for k, p in worst.items():
            self.assertGreater(p, self.MIN_PSNR, k)

    def test_pixels_by_hand(self):
        """A second reading of the sets (info.json, PIL getpixel) at a few pixels."""
        from PIL import Image
        l = R.unit_light((0.25, -0.35, 0.9))
        x, y = l[0], l[1]
        ptmw = [1, x, y, x * x, x * y, y * y]
        for name in ("ptm", "hsh", "lptm"):
            folder = os.path.join(RELIGHT, name)
            with open(os.path.join(folder, "info.json")) as f:
                info = json.load(f)
            sc, bi = info["materials"][0]["scale"], info["materials"][0]["bias"]
            n = info["nplanes"]
            ims = [Image.open(os.path.join(folder, "plane_%d.jpg" % j)).convert("RGB")
                   for j in range((n + 2) // 3)]
            img = R.evaluate(self.m[name], l)
            for (py, px) in ((0, 0), (511, 511), (200, 300), (77, 450)):
                pl = [ims[p // 3].getpixel((px, py))[p % 3] for p in range(n)]
                q = [(pl[p] / 255.0 - bi[p]) * sc[p] for p in range(n)]
                if name == "ptm":
                    exp = [sum(ptmw[j] * q[3 * j + c] for j in range(6)) for c in range(3)]
                elif name == "hsh":
                    w = R.hsh_weights(l, 9, "openlime")
                    exp = [sum(w[j] * q[3 * j + c] for j in range(9)) for c in range(3)]
                else:
                    L = sum(ptmw[k] * q[3 + k] for k in range(6))
                    exp = [L * q[c] for c in range(3)]
                np.testing.assert_allclose(img[py, px], 255 * np.array(exp), rtol=1e-9, atol=1e-9)

    def test_lrgb_conventions(self):
        """openlime dequantises the lptm base colour ((c/255-bias)*scale,
        scale 1.3406 here), relight's Rti::render uses the raw byte: with
        bias 0 the two differ by exactly scale[0]."""
        m = self.m["lptm"]
        l = R.unit_light((0.2, 0.1, 0.97))
        a = R.evaluate(m, l, viewer="openlime")
        b = R.evaluate(m, l, viewer="relight")
        self.assertTrue(np.all(m.bias[:3] == 0))
        np.testing.assert_allclose(a, b * m.scale[0], rtol=1e-12, atol=1e-9)
        ref = R.evaluate(self.m["ptm"], l)
        pa, pb = (R.psnr(np.clip(x, 0, 255), np.clip(ref, 0, 255)) for x in (a, b))
        print("\n  lptm vs ptm at (0.2,0.1,0.97): openlime base %.1f dB, relight base %.1f dB" % (pa, pb))
        self.assertGreater(pb, pa)

    def test_rbf_reproduces_capture_neighbourhood(self):
        """At a capture light the classic RBF weight of that light dominates."""
        m = self.m["rbf27"]
        for i in (0, 40, 100):
            idx, w = R.rbf_light_weights(m.lights[i], m.lights, m.sigma, "classic")
            self.assertEqual(idx[np.argmax(w)], i)
            self.assertAlmostEqual(w.sum(), 1.0, places=12)
        l = R.unit_light((0.3, 0.3, 0.906))
        p = R.psnr(np.clip(R.evaluate(m, l), 0, 255), np.clip(R.evaluate(m, l, rbf="adaptive"), 0, 255))
        print("\n  rbf27 classic vs adaptive RBF at (0.3,0.3,0.906): %.1f dB" % p)
        self.assertGreater(p, 20)

    def test_normals_consistent(self):
        """ptm and hsh three-light normals agree; ptm analytic and three-light agree."""
        n1 = R.normals_threelight(self.m["ptm"])
        n2 = R.normals_threelight(self.m["hsh"])
        n3 = R.normals_analytic(self.m["ptm"])
        d12 = np.sum(n1 * n2, axis=2).mean()
        d13 = np.sum(n1 * n3, axis=2).mean()
        print("\n  ptm vs hsh three-light normals: mean dot %.3f; ptm analytic vs three-light %.3f"
              % (d12, d13))
        self.assertGreater(d12, 0.95)
        self.assertGreater(d13, 0.8)  # measured 0.855: a PTM maximum is not a Lambertian normal


if __name__ == "__main__":
    for path in [VASE] + [os.path.join(RELIGHT, s, "info.json") for s in SETS]:
        if not os.path.exists(path):
            print("test_rti_ref: %s absent, its checks are skipped" % path, file=sys.stderr)
    unittest.main(verbosity=1)
