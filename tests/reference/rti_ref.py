#!/usr/bin/python3
"""rti_ref.py - independent double-precision reference relighting for the
classic RTI formats (project issue 16).

Written from the formats' documentation and the viewers' published formulas,
not from this project's C code.  Everything is float64; nothing is rounded
or clamped until a PNG is written.

Inputs
------
* CHI / RTIViewer ``.rti`` (``#HSH1.2``, rti type 3 = HSH, 1/4/9/16 terms,
  3 colour channels, 1 byte per term).  Layout as read by RTIViewer
  (JedMills/RTIViewer src/ptmCreation/RTIParser.java, getTexelDataHSH) and by
  relight (cnr-isti-vclab/relight src/legacy_rti.cpp, LRti::loadHSH): a text
  header (``#`` comment lines, rti type, ``width height ncolors``,
  ``nterms basis_type element_size``), then nterms float32 LE scales,
  nterms float32 LE biases, then per pixel R terms, G terms, B terms.  A
  coefficient is ``c/255*scale[k] + bias[k]`` (RTIParser.java: "(stream.read()
  / 255.0f) * scale[k] + bias[k]"; legacy_rti.cpp: "in .rti system HSH its
  c*scale + bias").  Rows are stored TOP row first: RTIViewer
  (RTIParser.java) puts file row y in texture row y and its shader
  (defaultFragmentShaderHSH.glsl convertCoords) fetches row 0 at the top of
  the window.  (relight's legacy_rti.cpp flips them, Y = height-1-y, into its
  own bottom-up internal layout: "the image is flipped in the
  coefficients".)  CHI's sample HSH reader, as carried by an Android port of
  RTIViewer (package org.thadeus.rtiviewer, RTI.java loadHSH), stores file
  row j at OpenGL row height-1-j "for opengl pixel rendering", i.e. also
  top row first on screen.  Checked on vase.rti: read top row first, the
  vase stands upright and the estimated normals' y follows -row.
* relight web format: a folder with info.json + plane_k.jpg (+ materials.bin
  for mrgb/mycc), as written by relight-cli and read by openlime
  (cnr-isti-vclab/openlime src/ShaderRTI.js) and relight
  (cnr-isti-vclab/relight src/rti.cpp, Rti::load/loadData/render).  Plane p is
  channel p%3 of plane_{p//3}.jpg; it dequantises as ``(c/255 - bias[p]) *
  scale[p]`` (ShaderRTI.js render(): "(c.x - bias[j].x)*scale[j].x" on a
  texture value c/255; relight material.h Plane::dequantize:
  ``255*((c/255) - bias)*scale``, the same in 0..255 units).  JPEG rows are
  top row first and so is the returned image.  materials.bin is the uint8
  basis of (nplanes+1) x ndimensions x 3 values (index (p*ndim + l)*3 + k);
  plane 0 is byte/255, plane p>0 is (byte-127)/range[p-1]
  (ShaderRTI.js loadBasis).

Light frame
-----------
A light is a unit vector (x, y, z) in the image frame: +x towards the image's
right edge, +y towards the image's TOP edge (as displayed), +z out of the
image towards the viewer.  For .rti this is RTIViewer's light-sphere frame
(the CHI sample viewer: "ly = -(y-midy)/radius"); the test suite checks it
on vase.rti (normals' x follows the column, y follows -row).  For the
relight sets it is relight's (src/sphere.cpp Sphere::computeDirections:
"light[1] *= -1.0f; // lights coordinate have y up (image y is down)").
The viewers take only (x, y) and recompute z = sqrt(1-x^2-y^2)
(ShaderRTI.js setLight, the RTIViewer shader's lightZ, relight
Rti::lightWeights*); the CLI normalises the given (x, y, z), which is the same
for z >= 0.

Output scale
------------
The model's value in 0..1 units (what the GPU viewers write to an 8-bit
framebuffer as round(clamp(v)*255)), multiplied by 255: the .npy holds
float64 H x W x 3 in 0..255 units, unclamped and unrounded, top row first.
The PNG is clip(round(v), 0, 255).  (relight's CPU Rti::render and the CHI
sample renderImageHSH truncate with an integer cast instead; openlime's
srgb2linear/linear2srgb display transfer is not applied.)

Bases (weights w_k of light l = (x, y, z))
------------------------------------------
ptm   [1, x, y, x^2, xy, y^2] (ShaderRTI.js PTM.lightWeights; relight
      Rti::lightWeightsPtm, which continues the same degree order for more
      terms: x^3, x^2y, xy^2, y^3, ...).
hsh   phi = atan2(y, x) (+2pi if < 0), theta = min(acos(z), PI/2 - m),
      t = cos(theta), s = sqrt(t - t^2):
        1/sqrt(2PI), sqrt(6/PI) cos(phi) s, sqrt(3/(2PI)) (2t-1),
        sqrt(6/PI) sin(phi) s, sqrt(30/PI) cos(2phi) (t^2-t),
        sqrt(30/PI) cos(phi) (2t-1) s, sqrt(5/(2PI)) (1-6t+6t^2),
        sqrt(30/PI) sin(phi) (2t-1) s, sqrt(30/PI) sin(2phi) (t^2-t),
      and for 16 terms (RTIViewer only)
        2 sqrt(35/PI) cos(3phi) s^3, sqrt(210/PI) cos(2phi) (2t-1)(t^2-t),
        2 sqrt(21/PI) cos(phi) s (1-5t+5t^2),
        sqrt(7/(2PI)) (-1+12t-30t^2+20t^3),
        2 sqrt(21/PI) sin(phi) s (1-5t+5t^2),
        sqrt(210/PI) sin(2phi) (2t-1)(t^2-t), 2 sqrt(35/PI) sin(3phi) s^3.
      The conventions differ between viewers:
        viewer 'rtiviewer': PI = 3.1415926535, m = 0.04
          (JedMills/RTIViewer src/shaders/hshShaders/
          defaultFragmentShaderHSH.glsl, "#define PI 3.1415926535",
          "min(acos(lightZ), PI /2 - 0.04)"; its comment says the maths is
          the original RTIViewer's).
        viewer 'openlime': PI = 3.1415, m = HSH.minElevation = 0.15
          (openlime src/ShaderRTI.js, HSH.lightWeights).
        viewer 'relight': PI = M_PI, m = 0.01 (relight src/rti.cpp,
          Rti::lightWeightsHsh).
        viewer 'chi': PI = pi, no clamp (the CHI sample reader above,
          RTISurfaceView.java: "theta = acos(lz)").
      The order-4 terms 9 and 15 use s^3 (JedMills' pow(.., 1.5f); the
      orthonormal HSH).  The CHI sample code and joncooper/RTIViewer
      SURTI.m write pow(.., (3/2)), an integer 1 in C, i.e. s^2: not
      reproduced.
sh    viewer 'openlime' (ShaderRTI.js SH.lightWeights, PI = 3.1415,
      A = sqrt(3/PI)/2, B = sqrt(15/PI)/2):
        0.5/sqrt(PI), A x, A z, A y, B xy, B xz, 0.5 sqrt(5/PI)(3z^2-1),
        B yz, B/2 (y^2-x^2)
      (note: term 6 is twice the orthonormal Y_2^0 and term 8 is -Y_2^2).
      viewer 'relight' (relight rti.cpp Rti::lightWeightsSh, the angle form
      it returns; theta clamped to pi/2-0.01): the orthonormal real SH
        0.5/sqrt(pi), A y, A z, A x, B xy, B yz, sqrt(5/pi)/4 (3z^2-1),
        B xz, sqrt(15/pi)/4 (x^2-y^2)      (A, B with the true pi).
rbf   d_i = |l - L_i| over the capture lights L_i (info.json "lights"):
      --rbf classic (default; relight rti.cpp Rti::lightWeightsRbf and
        openlime ShaderRTI.js before commit ec4972f, 2025-02-17):
        w_i = exp(-d_i^2 / sigma^2), normalised to sum 1, weights <= 0.001
        dropped, renormalised.
      --rbf adaptive (openlime ShaderRTI.js since ec4972f, AdaptiveRBF with
        alpha = 8, beta = 2): D = sum d_i e^{-2 d_i} / sum e^{-2 d_i},
        eps = 8 / D, w_i = exp(-eps d_i^2), normalised, none dropped.
      The per-plane colour weights are W[p][k] = sum_i w_i basis[p][i][k].
bln   s = |x|+|y|+|z|; u = (x+y)/s, v = (y-x)/s (45-degree rotated
      octahedral map); X = (u+1)/2 (R-1), Y = (v+1)/2 (R-1), R = "resolution";
      sx = clamp(floor(X), 0, R-2), likewise sy; dx = X-sx, dy = Y-sy;
      W[p][k] = bilinear mix of basis node (sx+i) + (sy+j) R, i, j in {0,1}
      (ShaderRTI.js BLN.lightWeights; relight rti.cpp lightWeightsBilinear).

Colour spaces (P_p = dequantised plane p, 0..1 units)
-----------------------------------------------------
rgb   out_c = sum_j w_j P_{3j+c}    (ShaderRTI.js RGB.render; rti.cpp RGB).
      .rti HSH is evaluated the same way with P_{3k+c} = term k of channel c
      (the RTIViewer shader: r = sum_k redVals_k hWeights_k).
lrgb  L = sum_k w_k P_{3+k}; out_c = L * B_c with
        viewer 'openlime': B_c = P_c, the dequantised plane 0
          (ShaderRTI.js LRGB.render "basecolor = (plane0 - bias[0])*scale[0]")
        viewer 'relight': B_c = byte_c/255, the raw plane-0 byte
          (rti.cpp Rti::render case LRGB: "l*planes[0][i]" / 255).
mrgb  out_c = W[0][c] + sum_p W[p+1][c] P_p (ShaderRTI.js MRGB.render).
mycc  ycc = W[0]; for jpeg j below a threshold, ycc_c += W[3j+1+c][c]
      P_{3j+c} (a Y, C1, C2 triple); for later jpegs, Y planes:
      ycc_0 += sum_c W[3j+1+c][0] P_{3j+c}; then ShaderRTI.js toRgb:
      G = y0 + y2/2, B = y0 - y2/2 - y1/2, R = B + y1.
      Threshold: openlime yccplanes[0] (MYCC.render(njpegs, yccplanes[0])),
      relight yccplanes[1] (rti.cpp Rti::render case MYCC).  They differ
      when yccplanes[0] > yccplanes[1] (relight's test/ycc1044 is 10,4,4).

Modes
-----
light    the model at --light (default).
normals  openlime's three-light estimate (ShaderRTI.js fragShaderSrc): the
         luminance n_i = R+G+B of render() at the lights
         (0.612, 0.354, 0.707), (-0.612, 0.354, 0.707), (0, -0.707, 0.707)
         (for 'rtiviewer': the same lights as elevation 45 degrees, azimuths
         30, 150, 270 degrees, JedMills RTIObjectHSH.calculateNormals),
         normal = normalize(T n), T the inverse of those lights' matrix;
         written as (normal+1)/2 * 255.
normals-analytic  ptm: the maximum of the luminance biquadratic (Malzbender
         et al. 2001; RTIViewer RTIObject.calculateNormal), clamped to the
         unit disc; hsh: argmax of the luminance's first-order (4-term)
         truncation (derived here: phi = atan2(c3, c1), cos(theta) =
         (1+u)/2 with u = b c2 / sqrt((a R/2)^2 + (b c2)^2), R =
         hypot(c1, c3), a = sqrt(6/PI), b = sqrt(3/(2PI))); sh: normalize of
         the order-1 coefficients (x, y, z) (exact for a Lambertian fit).
diffuse  openlime: s = light . normal (three-light normal); rgb/lrgb:
         s * plane_0 texture (raw byte/255), other colour spaces and .rti:
         grey s.  Unclamped.
specular openlime: grey max(light . normal, 0) ^ specular_exp (default 10).
"""

import argparse
import json
import math
import os
import struct
import sys

import numpy as np

VIEWERS = ("rtiviewer", "openlime", "relight", "chi")

# ShaderRTI.js: the three lights of the normal estimate and its matrix T
# (a GLSL mat3 is column-major; here as rows).
OPENLIME_NLIGHTS = np.array([[0.612, 0.354, 0.707],
                             [-0.612, 0.354, 0.707],
                             [0.0, -0.707, 0.707]])
OPENLIME_T = np.array([[8.1650e-01, -8.1650e-01, -1.6222e-08],
                       [4.7140e-01, 4.7140e-01, -9.4281e-01],
                       [4.7140e-01, 4.7140e-01, 4.7140e-01]])


class Model:
    """A loaded RTI: planes are float64 (nplanes, H, W), dequantised, 0..1."""

    def __init__(self):
        self.kind = None          # 'rti' or 'relight'
        self.type = None          # ptm hsh sh rbf bln
        self.colorspace = None    # rgb lrgb mrgb mycc
        self.width = self.height = 0
        self.nplanes = 0
        self.planes = None        # (nplanes, H, W) float64
        self.raw = None           # (nplanes, H, W) uint8 bytes as stored
        self.lights = None        # (N, 3) capture lights (rbf)
        self.sigma = None
        self.basis = None         # (nplanes+1, ndim, 3) float64
        self.resolution = None
        self.yccplanes = (0, 0, 0)
        self.nterms = 0           # light-dependent weights per channel

    @property
    def default_viewer(self):
        return "rtiviewer" if self.kind == "rti" else "openlime"


# ---------------------------------------------------------------- loading

def load(src):
    if os.path.isdir(src):
        return load_relight(src)
    with open(src, "rb") as f:
        head = f.read(16)
    if head.startswith(b"#HSH"):
        return load_rti(src)
    raise ValueError("%s: not a relight folder nor an #HSH .rti file" % src)


def _header_lines(data, n):
    """The first n non-comment text lines of data and the offset after."""
    pos, lines = 0, []
    while len(lines) < n:
        end = data.index(b"\n", pos)
        line = data[pos:end].strip()
        pos = end + 1
        if line.startswith(b"#") or not line:
            continue
        lines.append(line.decode("ascii"))
    return lines, pos


def load_rti(path):
    with open(path, "rb") as f:
        data = f.read()
    lines, pos = _header_lines(data, 3)
    rti_type = int(lines[0])
    width, height, ncolors = (int(v) for v in lines[1].split())
    nterms, _btype, esize = (int(v) for v in lines[2].split())
    if rti_type != 3:
        raise ValueError("only rti type 3 (HSH) is supported, got %d" % rti_type)
    if ncolors != 3 or esize != 1:
        raise ValueError("need 3 colours of 1-byte terms")
    if nterms not in (1, 4, 9, 16):
        raise ValueError("HSH with %d terms" % nterms)
    scale = np.array(struct.unpack_from("<%df" % nterms, data, pos), dtype=np.float64)
    pos += 4 * nterms
    bias = np.array(struct.unpack_from("<%df" % nterms, data, pos), dtype=np.float64)
    pos += 4 * nterms
    n = width * height * 3 * nterms
    if len(data) - pos < n:
        raise ValueError("truncated .rti: %d bytes of %d" % (len(data) - pos, n))
    px = np.frombuffer(data, dtype=np.uint8, count=n, offset=pos)
    px = px.reshape(height, width, 3, nterms)   # top row stored first
    raw = np.ascontiguousarray(px.transpose(3, 2, 0, 1)).reshape(nterms * 3, height, width)
    m = Model()
    m.kind, m.type, m.colorspace = "rti", "hsh", "rgb"
    m.width, m.height, m.nterms, m.nplanes = width, height, nterms, 3 * nterms
    m.raw = raw
    s = np.repeat(scale, 3)[:, None, None]
    b = np.repeat(bias, 3)[:, None, None]
    m.planes = raw.astype(np.float64) / 255.0 * s + b
    m.scale, m.bias = scale, bias
    return m


def _read_jpeg(path):
    from PIL import Image
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=np.uint8)


def load_relight(folder):
    with open(os.path.join(folder, "info.json")) as f:
        info = json.load(f)
    nplanes = sum(info["yccplanes"]) if info["colorspace"] == "mycc" else int(info["nplanes"])
    height, width = int(info["height"]), int(info["width"])
    raw = np.zeros((nplanes, height, width), dtype=np.uint8)
    for j in range((nplanes + 2) // 3):
        img = _read_jpeg(os.path.join(folder, "plane_%d.jpg" % j))
        if img.shape[:2] != (height, width):
            raise ValueError("plane_%d.jpg is %s" % (j, img.shape))
        for c in range(3):
            if 3 * j + c < nplanes:
                raw[3 * j + c] = img[:, :, c]
    basis = None
    if info["colorspace"] in ("mrgb", "mycc") and "basis" not in info:
        basis = np.fromfile(os.path.join(folder, "materials.bin"), dtype=np.uint8)
    return model_from_info(info, raw, basis)


def model_from_info(info, raw, basis_bytes=None):
    """A relight-format model from its info.json dict, the plane bytes
    (nplanes, H, W) uint8 and, for mrgb/mycc, the materials.bin bytes (or
    info["basis"], as relight's Rti::load reads it)."""
    m = Model()
    m.kind = "relight"
    m.type = info["type"]
    if m.type == "bilinear":
        m.type = "bln"
    if m.type not in ("ptm", "hsh", "sh", "rbf", "bln"):
        raise ValueError("basis %s not supported" % m.type)
    m.colorspace = info["colorspace"]
    if m.colorspace not in ("rgb", "lrgb", "mrgb", "mycc"):
        raise ValueError("colour space %s not supported" % m.colorspace)
    m.width, m.height = int(info["width"]), int(info["height"])
    if m.colorspace == "mycc":
        m.yccplanes = tuple(int(v) for v in info["yccplanes"])
        m.nplanes = sum(m.yccplanes)
    else:
        m.nplanes = int(info["nplanes"])
    mat = info["materials"][0]
    scale = np.array(mat["scale"], dtype=np.float64)[:m.nplanes]
    bias = np.array(mat["bias"], dtype=np.float64)[:m.nplanes]
    if "lights" in info:
        m.lights = np.array(info["lights"], dtype=np.float64).reshape(-1, 3)
    m.sigma = info.get("sigma")
    if m.type == "bln":
        m.resolution = int(info["resolution"])
    raw = np.asarray(raw, dtype=np.uint8)
    if raw.shape != (m.nplanes, m.height, m.width):
        raise ValueError("planes are %s" % (raw.shape,))
    m.raw = raw
    m.scale, m.bias = scale, bias
    m.planes = (raw.astype(np.float64) / 255.0 - bias[:, None, None]) * scale[:, None, None]
    if m.colorspace == "lrgb":
        m.nterms = m.nplanes - 3
    elif m.colorspace == "rgb":
        m.nterms = m.nplanes // 3
    if m.colorspace in ("mrgb", "mycc"):
        ndim = m.resolution ** 2 if m.type == "bln" else len(m.lights)
        b = info["basis"] if basis_bytes is None else basis_bytes
        m.basis = dequantize_basis(b, m.nplanes, ndim, mat["range"])
    return m


def dequantize_basis(b, nplanes, ndim, rng):
    """materials.bin bytes -> (nplanes+1, ndim, 3): plane 0 byte/255, plane
    p>0 (byte-127)/range[p-1] (ShaderRTI.js loadBasis)."""
    b = np.asarray(b, dtype=np.float64)
    if b.size != (nplanes + 1) * ndim * 3:
        raise ValueError("basis has %d values, expected %d" % (b.size, (nplanes + 1) * ndim * 3))
    b = b.reshape(nplanes + 1, ndim, 3)
    out = np.empty_like(b)
    out[0] = b[0] / 255.0
    out[1:] = (b[1:] - 127.0) / np.asarray(rng, dtype=np.float64)[:nplanes, None, None]
    return out


# ---------------------------------------------------------------- weights

def ptm_weights(l, nterms=6):
    x, y = l[0], l[1]
    out, degree = [], 0
    while len(out) < nterms:
        for k in range(degree + 1):
            out.append(x ** (degree - k) * y ** k)
            if len(out) == nterms:
                break
        degree += 1
    return np.array(out)


HSH_CONV = {  # viewer: (PI, theta margin below pi/2)
    "rtiviewer": (3.1415926535, 0.04),
    "openlime": (3.1415, 0.15),
    "relight": (math.pi, 0.01),
    "chi": (math.pi, 0.0),
}


def hsh_weights(l, nterms=9, viewer="openlime"):
    PI, margin = HSH_CONV[viewer]
    phi = math.atan2(l[1], l[0])
    if phi < 0:
        phi = 2 * PI + phi
    theta = min(math.acos(max(-1.0, min(1.0, l[2]))), PI / 2 - margin)
    return hsh_basis(theta, phi, nterms, PI)


def hsh_basis(theta, phi, nterms=9, PI=math.pi):
    t = math.cos(theta)
    t2 = t * t
    s = math.sqrt(max(0.0, t - t2))
    cp, sp = math.cos(phi), math.sin(phi)
    w = [1.0 / math.sqrt(2 * PI),
         math.sqrt(6 / PI) * cp * s,
         math.sqrt(3 / (2 * PI)) * (-1 + 2 * t),
         math.sqrt(6 / PI) * s * sp,
         math.sqrt(30 / PI) * math.cos(2 * phi) * (-t + t2),
         math.sqrt(30 / PI) * cp * (-1 + 2 * t) * s,
         math.sqrt(5 / (2 * PI)) * (1 - 6 * t + 6 * t2),
         math.sqrt(30 / PI) * (-1 + 2 * t) * s * sp,
         math.sqrt(30 / PI) * (-t + t2) * math.sin(2 * phi),
         2 * math.sqrt(35 / PI) * math.cos(3 * phi) * s ** 3,
         math.sqrt(210 / PI) * math.cos(2 * phi) * (-1 + 2 * t) * (-t + t2),
         2 * math.sqrt(21 / PI) * cp * s * (1 - 5 * t + 5 * t2),
         math.sqrt(7 / (2 * PI)) * (-1 + 12 * t - 30 * t2 + 20 * t2 * t),
         2 * math.sqrt(21 / PI) * s * (1 - 5 * t + 5 * t2) * sp,
         math.sqrt(210 / PI) * (-1 + 2 * t) * (-t + t2) * math.sin(2 * phi),
         2 * math.sqrt(35 / PI) * s ** 3 * math.sin(3 * phi)]
    if nterms > 16:
        raise ValueError("HSH above order 4")
    return np.array(w[:nterms])


def sh_weights(l, viewer="openlime"):
    if viewer == "openlime":
        PI = 3.1415
        x, y, z = l
        A = 0.5 * math.sqrt(3.0 / PI)
        B = 0.5 * math.sqrt(15 / PI)
        return np.array([0.5 / math.sqrt(PI), A * x, A * z, A * y, B * x * y, B * x * z,
                         0.5 * math.sqrt(5 / PI) * (3 * z * z - 1), B * y * z,
                         0.5 * B * (y * y - x * x)])
    # relight: angles of (x, y, sqrt(1-x^2-y^2)), theta clamped.
    phi = math.atan2(l[1], l[0])
    if phi < 0:
        phi += 2 * math.pi
    lz = math.sqrt(max(0.0, 1 - l[0] ** 2 - l[1] ** 2))
    theta = min(math.acos(lz), math.pi / 2 - 0.01)
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    return sh_real(st * cp, st * sp, ct)


def sh_real(x, y, z):
    """Orthonormal real spherical harmonics, order 2, relight's order:
    Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), Y20, Y21 (xz), Y22."""
    pi = math.pi
    A = 0.5 * math.sqrt(3 / pi)
    B = 0.5 * math.sqrt(15 / pi)
    return np.array([0.5 / math.sqrt(pi), A * y, A * z, A * x, B * x * y, B * y * z,
                     0.25 * math.sqrt(5 / pi) * (3 * z * z - 1), B * x * z,
                     0.25 * math.sqrt(15 / pi) * (x * x - y * y)])


def rbf_light_weights(l, lights, sigma, rbf="classic"):
    """(index, weight) pairs over the capture lights; weights sum to 1."""
    lights = np.asarray(lights, dtype=np.float64)
    d2 = np.sum((lights - np.asarray(l, dtype=np.float64)) ** 2, axis=1)
    if rbf == "classic":
        w = np.exp(-d2 / (sigma * sigma))
        w /= w.sum()
        keep = np.nonzero(w > 0.001)[0]
        wk = w[keep] / w[keep].sum()
        return keep, wk
    if rbf == "adaptive":
        d = np.sqrt(d2)
        e = np.exp(-2.0 * d)
        mean = np.sum(d * e) / np.sum(e)
        eps = 8.0 / mean
        w = np.exp(-eps * d * d)
        return np.arange(len(lights)), w / w.sum()
    raise ValueError("rbf %s" % rbf)


def bln_node_weights(l, resolution):
    """((sx, sy), [s00, s10, s01, s11]) for the bilinear grid."""
    x, y, z = l
    s = abs(x) + abs(y) + abs(z)
    u = (x + y) / s
    v = (y - x) / s
    X = (u + 1.0) / 2.0 * (resolution - 1.0)
    Y = (v + 1.0) / 2.0 * (resolution - 1.0)
    sx = min(resolution - 2, max(0, int(math.floor(X))))
    sy = min(resolution - 2, max(0, int(math.floor(Y))))
    dx, dy = X - sx, Y - sy
    return (sx, sy), np.array([(1 - dx) * (1 - dy), dx * (1 - dy), (1 - dx) * dy, dx * dy])


def color_weights(m, l, viewer, rbf="classic"):
    """rbf/bln: W (nplanes+1, 3) = light-interpolated basis."""
    if m.type == "rbf":
        idx, w = rbf_light_weights(l, m.lights, m.sigma, rbf)
        return np.einsum("i,pik->pk", w, m.basis[:, idx, :])
    if m.type == "bln":
        (sx, sy), s = bln_node_weights(l, m.resolution)
        R = m.resolution
        nodes = [sx + sy * R, sx + 1 + sy * R, sx + (sy + 1) * R, sx + 1 + (sy + 1) * R]
        return np.einsum("i,pik->pk", s, m.basis[:, nodes, :])
    raise ValueError(m.type)


def term_weights(m, l, viewer):
    if m.type == "ptm":
        return ptm_weights(l, m.nterms)
    if m.type == "hsh":
        return hsh_weights(l, m.nterms, viewer)
    if m.type == "sh":
        if m.nterms != 9:
            raise ValueError("SH with %d terms" % m.nterms)
        return sh_weights(l, "relight" if viewer == "relight" else "openlime")
    raise ValueError(m.type)


# ---------------------------------------------------------------- render

def unit_light(l):
    l = np.asarray(l, dtype=np.float64)
    n = np.linalg.norm(l)
    if n == 0 or l[2] < 0:
        raise ValueError("light must be nonzero with z >= 0")
    return l / n


def render(m, l, viewer=None, rbf="classic"):
    """The model at light l (used as given): float64 (H, W, 3), 0..1 units."""
    viewer = viewer or m.default_viewer
    P = m.planes
    H, W = m.height, m.width
    cs = m.colorspace
    if cs == "rgb":
        w = term_weights(m, l, viewer)
        out = np.einsum("j,jchw->hwc", w, P[:3 * len(w)].reshape(len(w), 3, H, W))
    elif cs == "lrgb":
        w = term_weights(m, l, viewer)
        L = np.einsum("k,khw->hw", w, P[3:3 + len(w)])
        base = P[:3] if viewer != "relight" else m.raw[:3].astype(np.float64) / 255.0
        out = L[:, :, None] * base.transpose(1, 2, 0)
    elif cs == "mrgb":
        Wc = color_weights(m, l, viewer, rbf)
        out = Wc[0][None, None, :] + np.einsum("pk,phw->hwk", Wc[1:], P)
    elif cs == "mycc":
        Wc = color_weights(m, l, viewer, rbf)
        thr = m.yccplanes[1] if viewer == "relight" else m.yccplanes[0]
        ycc = np.broadcast_to(Wc[0], (H, W, 3)).copy()
        for p in range(m.nplanes):
            j, c = divmod(p, 3)
            if j < thr:
                ycc[:, :, c] += Wc[p + 1, c] * P[p]
            else:
                ycc[:, :, 0] += Wc[p + 1, 0] * P[p]
        out = ycc_to_rgb(ycc)
    else:
        raise ValueError(cs)
    return out


def ycc_to_rgb(ycc):
    """ShaderRTI.js MYCC toRgb."""
    out = np.empty_like(ycc)
    out[..., 1] = ycc[..., 0] + ycc[..., 2] / 2.0
    out[..., 2] = ycc[..., 0] - ycc[..., 2] / 2.0 - ycc[..., 1] / 2.0
    out[..., 0] = out[..., 2] + ycc[..., 1]
    return out


def normal_lights(viewer):
    if viewer == "rtiviewer":
        t = math.pi / 4
        L = np.array([[math.sin(t) * math.cos(a), math.sin(t) * math.sin(a), math.cos(t)]
                      for a in (math.pi / 6, 5 * math.pi / 6, 3 * math.pi / 2)])
        return L, np.linalg.inv(L)
    return OPENLIME_NLIGHTS, OPENLIME_T


def normals_threelight(m, viewer=None, rbf="classic"):
    """Unit normals (H, W, 3) from three renders (ShaderRTI.js)."""
    viewer = viewer or m.default_viewer
    L, T = normal_lights(viewer)
    n = np.stack([render(m, L[i], viewer, rbf).sum(axis=2) for i in range(3)], axis=-1)
    n = n @ T.T
    return _normalize(n)


def _normalize(n):
    r = np.linalg.norm(n, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(r > 0, n / np.where(r > 0, r, 1), np.array([0.0, 0.0, 1.0]))
    return out


def luminance_coeffs(m):
    """(nterms, H, W) luminance coefficients of a ptm/hsh/sh model."""
    if m.colorspace == "rgb":
        return m.planes[:3 * m.nterms].reshape(m.nterms, 3, m.height, m.width).sum(axis=1)
    if m.colorspace == "lrgb":
        return m.planes[3:3 + m.nterms]
    raise ValueError("no luminance coefficients in %s" % m.colorspace)


def normals_analytic(m, viewer=None):
    viewer = viewer or m.default_viewer
    c = luminance_coeffs(m)
    if m.type == "ptm":
        a0, a1, a2, a3, a4, a5 = c[:6]   # 1, x, y, x^2, xy, y^2
        den = 4 * a3 * a5 - a4 * a4
        with np.errstate(invalid="ignore", divide="ignore"):
            x = np.where(den != 0, (a4 * a2 - 2 * a5 * a1) / den, 0.0)
            y = np.where(den != 0, (a4 * a1 - 2 * a3 * a2) / den, 0.0)
        r = np.hypot(x, y)
        big = r > 1
        x = np.where(big, x / np.where(big, r, 1), x)
        y = np.where(big, y / np.where(big, r, 1), y)
        z = np.sqrt(np.maximum(0.0, 1 - x * x - y * y))
        return np.stack([x, y, z], axis=-1)
    if m.type == "hsh":
        PI = HSH_CONV[viewer][0]
        a, b = math.sqrt(6 / PI), math.sqrt(3 / (2 * PI))
        c1, c2, c3 = c[1], c[2], c[3]
        R = np.hypot(c1, c3)
        phi = np.arctan2(c3, c1)
        A, Bc = a * R / 2, b * c2
        den = np.hypot(A, Bc)
        u = np.where(den > 0, Bc / np.where(den > 0, den, 1), 1.0)
        ct = (1 + u) / 2
        st = np.sqrt(np.maximum(0.0, 1 - ct * ct))
        return np.stack([st * np.cos(phi), st * np.sin(phi), ct], axis=-1)
    if m.type == "sh":
        if viewer == "relight":
            v = np.stack([c[3], c[1], c[2]], axis=-1)
        else:
            v = np.stack([c[1], c[3], c[2]], axis=-1)
        return _normalize(v)
    raise ValueError("no analytic normal for %s" % m.type)


def evaluate(m, l, mode="light", viewer=None, rbf="classic", specular_exp=10.0):
    """The image for a mode in 0..255 units, float64 (H, W, 3), top row first."""
    viewer = viewer or m.default_viewer
    if mode == "light":
        return 255.0 * render(m, l, viewer, rbf)
    if mode == "normals":
        return 255.0 * (normals_threelight(m, viewer, rbf) + 1.0) / 2.0
    if mode == "normals-analytic":
        return 255.0 * (normals_analytic(m, viewer) + 1.0) / 2.0
    n = normals_threelight(m, viewer, rbf)
    s = n @ np.asarray(l, dtype=np.float64)
    if mode == "diffuse":
        if m.kind == "relight" and m.colorspace in ("rgb", "lrgb"):
            base = m.raw[:3].astype(np.float64).transpose(1, 2, 0)
            return s[:, :, None] * base
        return 255.0 * np.repeat(s[:, :, None], 3, axis=2)
    if mode == "specular":
        g = np.maximum(s, 0.0) ** specular_exp
        return 255.0 * np.repeat(g[:, :, None], 3, axis=2)
    raise ValueError("mode %s" % mode)


def to_png(img, path):
    from PIL import Image
    a = np.clip(np.rint(img), 0, 255).astype(np.uint8)
    Image.fromarray(a, "RGB").save(path)


def psnr(a, b, peak=255.0):
    mse = np.mean((np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)) ** 2)
    return float("inf") if mse == 0 else 10 * math.log10(peak * peak / mse)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("relight", help="evaluate the model at a light")
    r.add_argument("src", help=".rti file or relight folder (info.json + plane_k.jpg)")
    r.add_argument("--light", nargs=3, type=float, metavar=("X", "Y", "Z"), default=[0, 0, 1])
    r.add_argument("--out", required=True, help="FILE.npy (float, 0..255 units) or FILE.png")
    r.add_argument("--viewer", choices=VIEWERS, help="conventions (default: rtiviewer for .rti, openlime for relight)")
    r.add_argument("--mode", default="light", choices=["light", "normals", "normals-analytic", "diffuse", "specular"])
    r.add_argument("--rbf", default="classic", choices=["classic", "adaptive"])
    r.add_argument("--specular-exp", type=float, default=10.0)
    i = sub.add_parser("info", help="print what was loaded")
    i.add_argument("src")
    a = ap.parse_args(argv)
    try:
        return _run(ap, a)
    except (ValueError, OSError) as e:
        print("rti_ref: %s" % e, file=sys.stderr)
        return 1


def _run(ap, a):
    m = load(a.src)
    if a.cmd == "info":
        print("%s %s %s %dx%d planes=%d terms=%d" % (m.kind, m.type, m.colorspace, m.width,
                                                     m.height, m.nplanes, m.nterms))
        return 0
    img = evaluate(m, unit_light(a.light), a.mode, a.viewer, a.rbf, a.specular_exp)
    if a.out.endswith(".npy"):
        np.save(a.out, img)
    elif a.out.endswith(".png"):
        to_png(img, a.out)
    else:
        ap.error("--out must end in .npy or .png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
