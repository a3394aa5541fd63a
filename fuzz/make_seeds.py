#!/usr/bin/env python3
"""make_seeds.py - write the hand-made fuzz seeds of fuzz/corpus/.

Written from spec/ptlf-format.md alone (not from the encoder or the
conformance generator): three small valid files with larger images than the
conformance vectors (zstd and ROW_DELTA planes, ancillary chunks, META; one
of profile 3, spec 1.1 §15, with horizon and visibility planes), and
copies of them followed by a parameter trailer for fuzz_container.c (the
bytes after file_size; layout in parse_params there).

    python3 fuzz/make_seeds.py [OUTDIR]      (default fuzz/corpus)
"""
import ctypes
import ctypes.util
import os
import struct
import sys

# ---- CRC-32C (spec §2) ----
_T = []
for i in range(256):
    c = i
    for _ in range(8):
        c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
    _T.append(c)


def crc32c(b):
    c = 0xFFFFFFFF
    for x in b:
        c = _T[(c ^ x) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF


assert crc32c(b"123456789") == 0xE3069283

# ---- zstd through libzstd ----
_Z = ctypes.CDLL(ctypes.util.find_library("zstd") or "libzstd.so.1")
_Z.ZSTD_compressBound.restype = ctypes.c_size_t
_Z.ZSTD_compressBound.argtypes = [ctypes.c_size_t]
_Z.ZSTD_compress.restype = ctypes.c_size_t
_Z.ZSTD_compress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p,
                             ctypes.c_size_t, ctypes.c_int]
_Z.ZSTD_isError.restype = ctypes.c_uint
_Z.ZSTD_isError.argtypes = [ctypes.c_size_t]


def zstd(b, level=19):
    cap = _Z.ZSTD_compressBound(len(b))
    buf = ctypes.create_string_buffer(cap)
    n = _Z.ZSTD_compress(buf, cap, bytes(b), len(b), level)
    assert not _Z.ZSTD_isError(n)
    return buf.raw[:n]  # one frame, content size present, no checksum


def fourcc(s):
    return struct.unpack("<I", s.encode())[0]


def align64(x):
    return (x + 63) & ~63


IDENT = bytes([0xAB, 0x50, 0x54, 0x4C, 0x46, 0x20, 0x31, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A])
GLOBAL = 0xFFFFFFFF
Q30 = 1 << 30


def camera(w, h, proj, extent, pos, axes, near, far, fs, bs, fb, bb):
    r = struct.pack("<II", w, h) + bytes([proj, 0, 0, 0]) + struct.pack("<I", extent)
    r += struct.pack("<3i", *pos) + struct.pack("<9i", *[v for a in axes for v in a])
    r += struct.pack("<ii", near, far) + struct.pack("<6I", *fs) + struct.pack("<6I", *bs)
    r += struct.pack("<6h", *fb) + struct.pack("<6h", *bb)
    assert len(r) == 144
    return r


def row_delta(raw, width, sample):
    out = bytearray(raw)
    row = width * sample
    for r0 in range(0, len(raw), row):
        for i in range(width - 1, 0, -1):
            if sample == 1:
                out[r0 + i] = (raw[r0 + i] - raw[r0 + i - 1]) & 0xFF
            else:
                a = raw[r0 + 2 * i] | raw[r0 + 2 * i + 1] << 8
                b = raw[r0 + 2 * i - 2] | raw[r0 + 2 * i - 1] << 8
                d = (a - b) & 0xFFFF
                out[r0 + 2 * i], out[r0 + 2 * i + 1] = d & 0xFF, d >> 8
    return bytes(out)


def chunk(type_, cam, raw, codec=0, filt=0, width=1, sample=1):
    """(type, camera, codec, filter, stored, raw_length)"""
    data = row_delta(raw, width, sample) if filt else raw
    stored = zstd(data) if codec else data
    return (fourcc(type_), cam, codec, filt, stored, len(raw))


def container(profile, flags, cameras, chunks, minor=0):
    n = len(chunks)
    off = align64(64 + 40 * n)
    index, body, pos = b"", b"", off
    for i, (t, cam, codec, filt, stored, raw) in enumerate(chunks):
        if i:
            pos = align64(pos)
        index += struct.pack("<IIBBHIQQQ", t, cam, codec, filt, 0, crc32c(stored),
                             pos, len(stored), raw)
        body += b"\0" * (pos - off - len(body)) + stored
        pos += len(stored)
    file_size = off + len(body)
    head = IDENT + struct.pack("<HHIIIIIIQQI", 1, minor, 64, profile, flags, cameras, n, 0,
                               64, file_size, crc32c(index))
    head += struct.pack("<I", crc32c(head))
    assert len(head) == 64
    return head + index + b"\0" * (off - 64 - len(index)) + body


def lights_chunk(tau, lights):
    b = struct.pack("<HHI", tau, 0, len(lights))
    for (x, y, z, use) in lights:
        b += struct.pack("<3hBB", x, y, z, use, 0)
    return b


def meta_chunk(entries):
    b = struct.pack("<I", len(entries))
    for k, v in sorted(entries):
        b += struct.pack("<HH", len(k), len(v)) + k + v
    return b


def planes(w, h, seed, n):
    """n component planes of w*h smooth codes."""
    out = bytearray()
    for k in range(n):
        for y in range(h):
            for x in range(w):
                out.append((seed * 37 + k * 41 + x * (3 + k) + y * (5 + 2 * k) +
                            ((x * y) >> 3)) & 0xFF)
    return bytes(out)


def ptm2d():
    w, h = 70, 5  # one full 64-pixel relight block and a partial one
    fs = [65000, 65000, 60000, 140000, 140000, 230000]
    fb = [128, 128, 128, 127, 127, 30]
    cams = camera(w, h, 0, 65536, (0, 0, 0), [(Q30, 0, 0), (0, Q30, 0), (0, 0, Q30)],
                  0, 0, fs, [0] * 6, fb, [0] * 6)
    lights = [(0, 0, 16384, 1), (16384, 0, 0, 1), (0, -16384, 0, 1),
              (9459, 9459, 9459, 1), (-11585, 0, 11585, 1)]
    meta = [(b"producer", b"fuzz/make_seeds.py"), (b"object", b"ramp"),
            (b"x-fuzz", bytes(range(0, 40)))]
    chunks = [
        chunk("CAMS", GLOBAL, cams),
        chunk("LGHT", GLOBAL, lights_chunk(0, lights)),
        chunk("META", GLOBAL, meta_chunk(meta)),
        chunk("note", GLOBAL, b"global ancillary, RAW/NONE"),
        chunk("LUMF", 0, planes(w, h, 1, 6), codec=1, filt=1, width=w),
        chunk("CHRM", 0, planes(w, h, 2, 3), codec=0, filt=0),
        chunk("xtra", 0, planes(w, 2, 3, 1), codec=1, filt=1, width=w),
    ]
    return container(2, 0, 1, chunks)


def light_field():
    w, h, ncam = 8, 6, 3
    dims = [(8, 6), (8, 6), (66, 2)]  # camera 2: a full relight block
    flags = 3  # HAS_BACK | HAS_DEPTH
    frames = [[(Q30, 0, 0), (0, Q30, 0), (0, 0, Q30)],
              [(0, Q30, 0), (0, 0, Q30), (Q30, 0, 0)],
              [(0, 0, Q30), (Q30, 0, 0), (0, Q30, 0)]]
    fs = [60000, 60000, 50000, 120000, 120000, 200000]
    fb = [128, 128, 128, 127, 127, 40]
    bs = [50000, 50000, 50000, 100000, 100000, 150000]
    bb = [100, 100, 130, 127, 127, 20]
    cams = b"".join(
        camera(dims[i][0], dims[i][1], 1, 30000, tuple(v * 4 >> 14 for v in frames[i][2]),
               frames[i], 3 << 16, 5 << 16, fs, bs, fb, bb) for i in range(ncam))
    lights = [(0, 0, 16384, 1), (16384, 0, 0, 3), (0, 0, -16384, 2),
              (11585, 0, -11585, 2), (0, 11585, 11585, 1)]
    chunks = [
        chunk("CAMS", GLOBAL, cams),
        chunk("LGHT", GLOBAL, lights_chunk(1200, lights)),
        chunk("TOPO", GLOBAL, struct.pack("<I3H3H", 2, 0, 1, 2, 2, 1, 0)),
    ]
    for c in range(ncam):
        w, h = dims[c]
        depth = b"".join(struct.pack("<H", 0xFFFF if (x + y) % 7 == 0 else 1000 * y + 37 * x)
                         for y in range(h) for x in range(w))
        chunks += [
            chunk("LUMF", c, planes(w, h, 10 + c, 6), codec=c % 2, filt=c != 1, width=w),
            chunk("LUMB", c, planes(w, h, 20 + c, 6), codec=1, filt=0, width=w),
            chunk("CHRM", c, planes(w, h, 30 + c, 3), codec=(c + 1) % 2, filt=1, width=w),
            chunk("DPTH", c, depth, codec=1, filt=1, width=w, sample=2),
        ]
    w = dims[2][0]
    chunks.append(chunk("side", 2, planes(w, 3, 40, 1), codec=0, filt=1, width=w))
    return container(1, flags, ncam, chunks, minor=0)


def model_field():
    """Profile 3 (§15): QUAD9 with a horizon and a visibility on the
    octahedron's 6 directions; LUMQ zstd and ROW_DELTA, HNRM ROW_DELTA,
    VISB zstd (filter NONE, §15.4)."""
    dims = [(8, 6), (9, 4), (66, 2)]  # camera 2: a full relight block
    ncam = 3
    frames = [[(Q30, 0, 0), (0, Q30, 0), (0, 0, Q30)],
              [(0, Q30, 0), (0, 0, Q30), (Q30, 0, 0)],
              [(0, 0, Q30), (Q30, 0, 0), (0, Q30, 0)]]
    cams = b"".join(
        camera(dims[i][0], dims[i][1], 1, 30000, tuple(v * 4 >> 14 for v in frames[i][2]),
               frames[i], 3 << 16, 5 << 16, [0] * 6, [0] * 6, [0] * 6, [0] * 6)
        for i in range(ncam))
    lights = [(0, 0, 16384, 1), (16384, 0, 0, 1), (0, 11585, 11585, 1)]
    quan = b""
    for c in range(ncam):
        for j in range(9):
            bias = [10, 128, 128, 100, 128, 128, 128, 128, 128][j] + c
            scale = (1 << 27) // (255 + abs(bias)) // (3 if j else 1)
            quan += struct.pack("<IhH", scale, bias, 0)
    axes = [(16384, 0, 0), (0, 16384, 0), (0, 0, 16384), (-16384, 0, 0),
            (0, -16384, 0), (0, 0, -16384)]
    octa = [(0, 1, 2), (1, 3, 2), (3, 4, 2), (4, 0, 2), (1, 0, 5), (3, 1, 5),
            (4, 3, 5), (0, 4, 5)]
    vdir = struct.pack("<II", 6, 8) + b"".join(struct.pack("<3hH", *a, 0) for a in axes)
    vdir += b"".join(struct.pack("<3H", *t) for t in octa)
    chunks = [
        chunk("CAMS", GLOBAL, cams),
        chunk("LGHT", GLOBAL, lights_chunk(0, lights)),
        chunk("TOPO", GLOBAL, struct.pack("<I3H3H", 2, 0, 1, 2, 2, 1, 0)),
        chunk("MODL", GLOBAL, bytes([1, 9, 1, 1]) + bytes(12)),
        chunk("QUAN", GLOBAL, quan),
        chunk("VDIR", GLOBAL, vdir),
    ]
    for c in range(ncam):
        w, h = dims[c]
        depth = b"".join(struct.pack("<H", 0xFFFF if (x + y) % 7 == 0 else 1000 * y + 37 * x)
                         for y in range(h) for x in range(w))
        rb = (w + 7) // 8
        visb = bytes(((x * 29 + d * 53 + y * 7) & 0xFF) for d in range(6)
                     for y in range(h) for x in range(rb))
        chunks += [
            chunk("CHRM", c, planes(w, h, 30 + c, 3), codec=c % 2, filt=1, width=w),
            chunk("DPTH", c, depth, codec=1, filt=1, width=w, sample=2),
            chunk("LUMQ", c, planes(w, h, 50 + c, 9), codec=(c + 1) % 2, filt=c != 1, width=w),
            chunk("HNRM", c, planes(w, h, 60 + c, 2), codec=0, filt=1, width=w),
            chunk("VISB", c, visb, codec=c % 2, filt=0),
        ]
    w = dims[2][0]
    chunks.append(chunk("side", 2, planes(w, 3, 40, 1), codec=1, filt=1, width=w))
    return container(3, 2, ncam, chunks, minor=1)


def image_model(basis, k, layout, w, h, minlz=0, n_or_g=0, seed=1):
    """Profile 4 (spec 1.2 §16): one PLANAR camera, MODL with its layout
    and min_lz_q14, QLIN (P records, + 3 for LUM), BTAB for RBF (16) and
    BILINEAR (17), CHRM for layout LUM (zstd, ROW_DELTA), LUMQ (zstd for
    odd seeds), a META entry and an srcf chunk (§16.9)."""
    P = 3 * k if layout == 1 else k
    cam = camera(w, h, 0, 65536, (0, 0, 0), [(Q30, 0, 0), (0, Q30, 0), (0, 0, Q30)],
                 0, 0, [0] * 6, [0] * 6, [0] * 6, [0] * 6)
    qlin = b""
    for p in range(P + (3 if layout == 0 else 0)):
        scale = 65793 * (p % 5 + 1) // (2 if p % k else 1)
        off = -(1 << 22) * (p % 3) if p < P else 0
        qlin += struct.pack("<ii", scale if p % 7 else -scale, off)
    modl = bytes([basis, k, 0, 0, layout]) + struct.pack("<H", minlz) + bytes(9)
    chunks = [
        chunk("CAMS", GLOBAL, cam),
        chunk("LGHT", GLOBAL, lights_chunk(0, [(0, 0, 16384, 1), (0, 11585, 11585, 1)])),
        chunk("META", GLOBAL, meta_chunk([(b"source", b"seed.rti")])),
        chunk("MODL", GLOBAL, modl),
        chunk("QLIN", GLOBAL, qlin),
    ]
    if basis in (16, 17):
        if basis == 16:
            dirs = [(0, 0, 16384), (16384, 0, 0), (0, 16384, 0), (-11585, 0, 11585),
                    (0, -11585, 11585), (9459, 9459, 9459), (-16384, 0, 0)][:n_or_g]
            N, G, K = len(dirs), 0, 400000
        else:
            N, G, K = n_or_g * n_or_g, n_or_g, 0
            dirs = []
        b = struct.pack("<IIII", N, G, K, 0)
        b += b"".join(struct.pack("<3hH", *d, 0) for d in dirs)
        vals = [((i * 7919 + seed * 104729) % 2000001) - 1000000 for i in range(3 * (k + 1) * N)]
        vals = [v + (1 << 19) if i < 3 * N else v >> 2 for i, v in enumerate(vals)]
        b += struct.pack("<%di" % len(vals), *vals)
        chunks.append(chunk("BTAB", GLOBAL, b))
    chunks.append(chunk("srcf", GLOBAL, struct.pack("<II", 1, 0) + b"PTM_1.2 header"))
    if layout == 0:
        chunks.append(chunk("CHRM", 0, planes(w, h, 70 + seed, 3), codec=1, filt=1, width=w))
    chunks.append(chunk("LUMQ", 0, planes(w, h, 80 + seed, P), codec=seed % 2,
                        filt=seed % 2, width=w))
    return container(4, 0, 1, chunks, minor=2)


# ---- parameter trailers (fuzz_container.c, parse_params) ----
def trailer(mode=0, trunc=0, fault_at=0, limit_bits=0, cams=0, w=0, h=0, chunks=0,
            io=0, ws_mode=0, light=(0, 0, 0), tau=0, relight_bits=0, fmt=0, row0=0,
            rows=0, stride_slack=0, dst_slack=0, key_cap=0, value_cap=0,
            extra_camera=0, cambuf_shrink=0, inval=0, mode_bits=0, gain=0, kd=0,
            ks=0, exponent=0):
    t = struct.pack("<BBHBHHHIIB3iHBBHHBBHHIIBBHHHH", mode, trunc, fault_at, limit_bits,
                    cams, w, h, chunks, io, ws_mode, *light, tau, relight_bits, fmt, row0,
                    rows, stride_slack, dst_slack, key_cap, value_cap, extra_camera,
                    cambuf_shrink, inval, mode_bits, gain, kd, ks, exponent)
    assert len(t) == 64
    return t


FIX = 7
VARIANTS = {
    "fix": trailer(mode=FIX),
    "limits": trailer(mode=FIX | 0x80, limit_bits=1 | 2 | 4 | 8, cams=2, w=8, h=5,
                      chunks=30, io=0),
    "limits2": trailer(mode=FIX | 0x80, limit_bits=1, cams=1),
    "faults": trailer(mode=FIX | 0x40, fault_at=9),
    "params": trailer(mode=FIX | 0x10, light=(3, -2, 1), tau=600, relight_bits=1 | 2,
                      fmt=1, row0=1, rows=3, stride_slack=7, dst_slack=9,
                      key_cap=0x8000 | 3, value_cap=0x8000 | 1, extra_camera=2,
                      cambuf_shrink=0x80000000 | 100, mode_bits=0x40 | 2, gain=900,
                      kd=5000, ks=12000, exponent=40),
    "modes_raw": trailer(mode=FIX, rows=2, mode_bits=0x80 | 1, gain=3000, exponent=0),
    "nozstd_ws": trailer(mode=FIX | 0x80, limit_bits=8 | 16 | 32, io=100, ws_mode=0x42),
    "trailing": trailer(mode=FIX | 0x08),
    "truncated": trailer(mode=FIX | 0x20, trunc=17),
    "badlimits": trailer(mode=FIX | 0x80, limit_bits=64, inval=4),
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus")
    os.makedirs(out, exist_ok=True)
    for name, data in (("ptm2d_70x5", ptm2d()), ("lf_3cam_back", light_field()),
                       ("p3_3cam_model", model_field()),
                       ("p4_hsh9_rgb", image_model(3, 9, 1, 67, 3, minlz=655, seed=1)),
                       ("p4_ptm6_lum", image_model(2, 6, 0, 9, 5, seed=2)),
                       ("p4_rbf5_mrgb", image_model(16, 5, 2, 11, 4, n_or_g=7, seed=3)),
                       ("p4_bilinear3_mrgb", image_model(17, 3, 2, 5, 6, n_or_g=3, seed=4))):
        with open(os.path.join(out, "seed_%s.ptlf" % name), "wb") as f:
            f.write(data)
        for v, t in VARIANTS.items():
            with open(os.path.join(out, "seed_%s+%s" % (name, v)), "wb") as f:
                f.write(data + t)


if __name__ == "__main__":
    main()
