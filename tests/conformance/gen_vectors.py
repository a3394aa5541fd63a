#!/usr/bin/env python3
"""Independent conformance-vector generator for the .ptlf container.

Written from spec/ptlf-format.md alone (document revision 1.0.1, 1.1.0
for profile 3 LIGHT_FIELD_MODEL, spec section 15, and 1.2.0 for profile 4
IMAGE_MODEL, section 16; no C code of the project was read).
Python 3 standard library only; zstd frames are produced by the `zstd`
command line tool (v1.5.4 was used to make the checked-in vectors).

Usage:
    python3 tests/conformance/gen_vectors.py           # (re)write valid/ and invalid/
    python3 tests/conformance/gen_vectors.py --check   # regenerate into a temp dir, compare
    python3 tests/conformance/gen_vectors.py --table   # print the README vector table
    python3 tests/conformance/gen_vectors.py --bounds  # print the section 16 bound checks

Besides writing the vectors the generator runs its own reference checker
(phases A-E of spec section 10, written from the spec) over every vector and
asserts that valid vectors pass and that every invalid vector fails exactly
at the clause it was built for. It also cross-checks the integer relight of
spec section 9 against a float64 evaluation of the same mathematics.
"""

import copy
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------
# basics
# ---------------------------------------------------------------------------

def _crc_table():
    t = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
        t.append(c)
    return t

_CRC_T = _crc_table()


def crc32c(data):
    c = 0xFFFFFFFF
    t = _CRC_T
    for b in data:
        c = t[(c ^ b) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF

assert crc32c(b"123456789") == 0xE3069283
assert crc32c(b"") == 0


def align64(x):
    return (x + 63) // 64 * 64


def hx(v):
    return "0x%08x" % v


class XorShift32:
    def __init__(self, seed):
        assert seed != 0
        self.x = seed & 0xFFFFFFFF

    def next(self):
        x = self.x
        x ^= (x << 13) & 0xFFFFFFFF
        x ^= x >> 17
        x ^= (x << 5) & 0xFFFFFFFF
        self.x = x
        return x

    def byte(self):
        return self.next() >> 24

    def range(self, lo, hi):  # inclusive
        return lo + self.next() % (hi - lo + 1)


IDENT = bytes([0xAB, 0x50, 0x54, 0x4C, 0x46, 0x20, 0x31, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A])
GLOBAL = 0xFFFFFFFF
KNOWN_G = [b"CAMS", b"LGHT", b"TOPO", b"META", b"MODL", b"QUAN", b"VDIR", b"QLIN", b"BTAB"]
KNOWN_C = [b"LUMF", b"LUMB", b"CHRM", b"DPTH", b"LUMQ", b"HNRM", b"VISB"]
NEW_TYPES = (b"MODL", b"QUAN", b"VDIR", b"LUMQ", b"HNRM", b"VISB")   # version 1.1, profile 3 only
NEW12_TYPES = (b"QLIN", b"BTAB")                                     # version 1.2, profile 4 only
# spec 1.2 section 4: forbidden in IMAGE_MODEL (BTAB and CHRM: when MODL does not name them)
P4_FORBIDDEN = (b"TOPO", b"QUAN", b"VDIR", b"LUMF", b"LUMB", b"DPTH", b"HNRM", b"VISB")
HAS_BACK, HAS_DEPTH = 1, 2
LIGHT_FIELD, PTM_2D, LIGHT_FIELD_MODEL, IMAGE_MODEL = 1, 2, 3, 4
PLANAR, PARABOLIC = 0, 1
Q30 = 1 << 30


def fourcc(t):
    return int.from_bytes(t, "little")


def tname(u):
    b = u.to_bytes(4, "little")
    try:
        s = b.decode("ascii")
        if s.isprintable():
            return s
    except UnicodeDecodeError:
        pass
    return "0x%08x" % u

# ---------------------------------------------------------------------------
# zstd
# ---------------------------------------------------------------------------

ZSTD = shutil.which("zstd") or "/usr/bin/zstd"
ZMAGIC = 0xFD2FB528
_zcache = {}


def zstd_compress(data, level=19, check=False, stream_size=True):
    key = (bytes(data), level, check, stream_size)
    if key in _zcache:
        return _zcache[key]
    cmd = [ZSTD, "-q", "-c", "--single-thread", "-%d" % level,
           "--check" if check else "--no-check"]
    if stream_size:
        cmd.append("--stream-size=%d" % len(data))
    r = subprocess.run(cmd, input=bytes(data), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, check=True)
    _zcache[key] = r.stdout
    return r.stdout


def zstd_decompress(data):
    """Decode with the zstd tool; returns bytes or None on failure. The
    content checksum is not checked here (--no-check): the reference checker
    verifies it itself with xxh64 (zstd_step2)."""
    r = subprocess.run([ZSTD, "-d", "-q", "-c", "--no-check"], input=bytes(data),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if r.returncode != 0:
        return None
    return r.stdout


class ZFrameError(Exception):
    pass


def zstd_parse(buf):
    """Parse one zstd frame header and walk its block headers (RFC 8878).
    Raises ZFrameError for a header that cannot be read (bad or skippable
    magic, reserved Frame_Header_Descriptor bit, header cut short). The block
    walk never raises: a frame whose blocks or checksum run past the end of
    buf gets extent_error set. A reserved block type (3) is walked over with
    its Block_Size as content length and only recorded."""
    if len(buf) < 4:
        raise ZFrameError("too short")
    magic = int.from_bytes(buf[0:4], "little")
    if 0x184D2A50 <= magic <= 0x184D2A5F:
        raise ZFrameError("skippable frame")
    if magic != ZMAGIC:
        raise ZFrameError("bad magic")
    if len(buf) < 5:
        raise ZFrameError("truncated header")
    fhd = buf[4]
    fcs_flag = fhd >> 6
    single = (fhd >> 5) & 1
    reserved = (fhd >> 3) & 1
    checksum = (fhd >> 2) & 1
    did_flag = fhd & 3
    if reserved:
        raise ZFrameError("Frame_Header_Descriptor reserved bit")
    p = 5
    window = None
    wdesc = None
    if not single:
        if p >= len(buf):
            raise ZFrameError("truncated header")
        wdesc = buf[p]
        p += 1
        wlog = 10 + (wdesc >> 3)
        base = 1 << wlog
        window = base + (base // 8) * (wdesc & 7)
    did_size = [0, 1, 2, 4][did_flag]
    dictid = int.from_bytes(buf[p:p + did_size], "little")
    p += did_size
    fcs_size = [1 if single else 0, 2, 4, 8][fcs_flag]
    fcs = None
    if fcs_size:
        fcs = int.from_bytes(buf[p:p + fcs_size], "little")
        if fcs_size == 2:
            fcs += 256
    p += fcs_size
    if p > len(buf):
        raise ZFrameError("truncated header")
    if single:
        window = fcs
    hdr_end = p
    blocks = []
    extent_error = None
    while True:
        if p + 3 > len(buf):
            extent_error = "truncated block header"
            break
        bh = int.from_bytes(buf[p:p + 3], "little")
        last, btype, bsize = bh & 1, (bh >> 1) & 3, bh >> 3
        clen = 1 if btype == 1 else bsize
        if p + 3 + clen > len(buf):
            extent_error = "truncated block"
            break
        blocks.append((btype, bsize, p))
        p += 3 + clen
        if last:
            break
    blocks_end = p
    if checksum and extent_error is None:
        p += 4
        if p > len(buf):
            extent_error = "truncated checksum"
    return dict(fcs=fcs, single=single, window=window, wdesc=wdesc,
                dictid=dictid, did_size=did_size, checksum=checksum,
                hdr_end=hdr_end, blocks_end=blocks_end, end=p,
                extent_error=extent_error,
                block_bytes=bytes(buf[hdr_end:blocks_end]),
                checksum_bytes=bytes(buf[blocks_end:p]), blocks=blocks)


# XXH64 (for the zstd content checksum: its low 32 bits, little-endian)
_P64 = (0x9E3779B185EBCA87, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9,
        0x85EBCA77C2B2AE63, 0x27D4EB2F165667C5)
_M64 = (1 << 64) - 1


def _rotl64(x, r):
    return ((x << r) | (x >> (64 - r))) & _M64


def _xxround(acc, v):
    acc = (acc + v * _P64[1]) & _M64
    return (_rotl64(acc, 31) * _P64[0]) & _M64


def xxh64(data, seed=0):
    P1, P2, P3, P4, P5 = _P64
    n = len(data)
    p = 0
    if n >= 32:
        v = [(seed + P1 + P2) & _M64, (seed + P2) & _M64, seed & _M64, (seed - P1) & _M64]
        while p + 32 <= n:
            for k in range(4):
                v[k] = _xxround(v[k], int.from_bytes(data[p:p + 8], "little"))
                p += 8
        h = (_rotl64(v[0], 1) + _rotl64(v[1], 7) + _rotl64(v[2], 12) + _rotl64(v[3], 18)) & _M64
        for k in range(4):
            h = ((h ^ _xxround(0, v[k])) * P1 + P4) & _M64
    else:
        h = (seed + P5) & _M64
    h = (h + n) & _M64
    while p + 8 <= n:
        h ^= _xxround(0, int.from_bytes(data[p:p + 8], "little"))
        h = (_rotl64(h, 27) * P1 + P4) & _M64
        p += 8
    if p + 4 <= n:
        h ^= (int.from_bytes(data[p:p + 4], "little") * P1) & _M64
        h = (_rotl64(h, 23) * P2 + P3) & _M64
        p += 4
    while p < n:
        h ^= (data[p] * P5) & _M64
        h = (_rotl64(h, 11) * P1) & _M64
        p += 1
    h ^= h >> 33
    h = (h * P2) & _M64
    h ^= h >> 29
    h = (h * P3) & _M64
    h ^= h >> 32
    return h

assert xxh64(b"") == 0xEF46DB3751D8E999


def zstd_frame(block_bytes, fcs, single=True, fcs_size=None, wdesc=None,
               dictid=None, did_size=0, checksum_bytes=b"", unused_bit=False):
    """Assemble a frame from block bytes with a chosen header form."""
    if fcs_size is None:
        if fcs is None:
            fcs_size = 0
        elif single and fcs < 256:
            fcs_size = 1
        elif 256 <= fcs < 65536 + 256:
            fcs_size = 2
        elif fcs < (1 << 32):
            fcs_size = 4
        else:
            fcs_size = 8
    if single:
        assert fcs_size in (1, 2, 4, 8) and wdesc is None
        fcs_flag = {1: 0, 2: 1, 4: 2, 8: 3}[fcs_size]
    else:
        assert fcs_size in (0, 2, 4, 8) and wdesc is not None
        fcs_flag = {0: 0, 2: 1, 4: 2, 8: 3}[fcs_size]
    did_flag = {0: 0, 1: 1, 2: 2, 4: 3}[did_size]
    fhd = (fcs_flag << 6) | (single << 5) | ((1 if checksum_bytes else 0) << 2) | did_flag
    if unused_bit:
        fhd |= 0x10   # RFC 8878 3.1.1.1.1.4: decoders shall not interpret it
    out = bytearray(struct.pack("<IB", ZMAGIC, fhd))
    if not single:
        out.append(wdesc)
    if did_size:
        out += (dictid or 0).to_bytes(did_size, "little")
    if fcs_size:
        v = fcs - 256 if fcs_size == 2 else fcs
        out += v.to_bytes(fcs_size, "little")
    out += block_bytes
    out += checksum_bytes
    return bytes(out)


def zblock(btype, content, last, rle_size=None):
    if btype == 1:
        bsize = rle_size
        assert len(content) == 1
    else:
        bsize = len(content)
    return (((bsize << 3) | (btype << 1) | (1 if last else 0))).to_bytes(3, "little") + content


def raw_literals(data):
    """Literals_Section of Literals_Block_Type Raw (RFC 8878 3.1.1.3.1.1)"""
    n = len(data)
    if n < 32:
        h = bytes([n << 3])                                  # Size_Format 00, 5-bit size
    elif n < 4096:
        h = ((n << 4) | (1 << 2)).to_bytes(2, "little")     # Size_Format 01, 12 bits
    else:
        h = ((n << 4) | (3 << 2)).to_bytes(3, "little")     # Size_Format 11, 20 bits
    return h + bytes(data)


def rle_literals(byte, n):
    """Literals_Section of Literals_Block_Type RLE: byte repeated n times"""
    if n < 32:
        h = bytes([(n << 3) | 1])
    elif n < 4096:
        h = ((n << 4) | (1 << 2) | 1).to_bytes(2, "little")
    else:
        h = ((n << 4) | (3 << 2) | 1).to_bytes(3, "little")
    return h + bytes([byte])


def literals_only_block(literals, last):
    """a Compressed_Block of a literals section and Number_of_Sequences 0:
    it decodes to the literals"""
    return zblock(2, literals + b"\x00", last)


def zstd_step1(stored, raw_length):
    """Spec section 7 step 1 (R28, PTLF_E_ZSTD_FRAME): the header rules, then
    the block walk W1-W5 (zstd_parse walks every block header first, a
    reserved-type block with its Block_Size as length). Returns (reject or
    None, parsed frame or None). Nothing here looks inside a block."""
    try:
        f = zstd_parse(stored)
    except ZFrameError as e:
        return ("R28", str(e)), None
    if f["fcs"] is None:
        return ("R28", "no Frame_Content_Size"), f
    if f["dictid"] != 0:
        return ("R28", "dictionary"), f
    if f["window"] > (1 << 23):
        return ("R28", "window too large"), f
    if f["fcs"] != raw_length:
        return ("R28", "content size differs from raw_length"), f
    if f["extent_error"]:                   # W1, W2, W4: cut short
        return ("R28", f["extent_error"]), f
    if f["end"] != len(stored):             # W5: bytes left over
        return ("R28", "frame does not end at stored_length"), f
    return None, f


_prefix_cache = {}


def zstd_prefix_length(stored, f, k):
    """Decoded length of the frame's blocks 0..k (the oracle for the size of a
    compressed block): those blocks, block k marked last, behind a header
    with no content size, no checksum and a 2^23 window, decoded by the zstd
    tool. None when it fails to decode."""
    key = (bytes(stored), k)
    if key not in _prefix_cache:
        end = f["blocks"][k + 1][2] if k + 1 < len(f["blocks"]) else f["blocks_end"]
        blocks = bytearray(stored[f["hdr_end"]:end])
        blocks[f["blocks"][k][2] - f["hdr_end"]] |= 1     # Last_Block
        fr = struct.pack("<IBB", ZMAGIC, 0x00, 0x68) + bytes(blocks)
        d = zstd_decompress(fr)
        _prefix_cache[key] = None if d is None else len(d)
    return _prefix_cache[key]


def zstd_step2(stored, raw_length, f):
    """Spec section 7 step 2 (R29, PTLF_E_ZSTD_DATA), for a frame that passed
    step 1, in frame order: reserved block type; Block_Size over
    Block_Maximum_Size = min(Window_Size, 131072) (an RLE block's Block_Size
    is its regenerated size); a compressed block of Block_Size 131072 (1.0.1:
    checked here, not left to zstd -d, which since libzstd 1.5.4 decodes
    it); a compressed block that fails to decode or whose decompressed size
    is over Block_Maximum_Size (one that is not smaller than its Block_Size
    is legal: RFC 8878 erratum 5786, spec 1.0.1 section 7); content beyond
    raw_length; a total other than raw_length; a wrong content checksum.
    Returns (reject or None, content or None)."""
    bmax = min(f["window"], 1 << 17)
    total = 0
    for k, (btype, bsize, _) in enumerate(f["blocks"]):
        if btype == 3:
            return ("R29", "reserved block type"), None
        if bsize > bmax:
            return ("R29", "Block_Size over Block_Maximum_Size"), None
        if btype == 2 and bsize == 1 << 17:
            return ("R29", "compressed block of Block_Size 131072"), None
        if btype == 2:
            n = zstd_prefix_length(stored, f, k)
            if n is None:
                return ("R29", "compressed block fails to decode"), None
            n -= total
            if n > bmax:
                return ("R29", "compressed block decompresses over Block_Maximum_Size"), None
        else:
            n = bsize
        total += n
        if total > raw_length:
            return ("R29", "content beyond raw_length"), None
    if total != raw_length:
        return ("R29", "blocks decode to a length other than raw_length"), None
    d = zstd_decompress(stored)
    if d is None or len(d) != raw_length:
        return ("R29", "zstd data"), None
    if f["checksum"]:
        want = int.from_bytes(f["checksum_bytes"], "little")
        if xxh64(d) & 0xFFFFFFFF != want:
            return ("R29", "content checksum"), None
    return None, d


def zstd_frame_check(stored, raw_length):
    """Both steps of section 7; None or ('R28'|'R29', reason)."""
    r, f = zstd_step1(stored, raw_length)
    if r:
        return r
    return zstd_step2(stored, raw_length, f)[0]


def zstd_assert_legal(stored, raw_length):
    r = zstd_frame_check(stored, raw_length)
    assert r is None, r
    f = zstd_parse(stored)
    assert f["window"] <= 1 << 23
    assert len(stored) <= raw_length + raw_length // 256 + 1024
    d = zstd_decompress(stored)
    assert d is not None and len(d) == raw_length

# ---------------------------------------------------------------------------
# filters
# ---------------------------------------------------------------------------

def row_delta(raw, width, ss):
    out = bytearray(len(raw))
    mod = 1 << (8 * ss)
    row = width * ss
    assert len(raw) % row == 0
    for r0 in range(0, len(raw), row):
        prev = 0
        for i in range(width):
            o = r0 + i * ss
            v = int.from_bytes(raw[o:o + ss], "little")
            out[o:o + ss] = ((v - prev) % mod if i else v).to_bytes(ss, "little")
            prev = v
    return bytes(out)


def row_undelta(filt, width, ss):
    out = bytearray(len(filt))
    mod = 1 << (8 * ss)
    row = width * ss
    for r0 in range(0, len(filt), row):
        acc = 0
        for i in range(width):
            o = r0 + i * ss
            v = int.from_bytes(filt[o:o + ss], "little")
            acc = (acc + v) % mod if i else v
            out[o:o + ss] = acc.to_bytes(ss, "little")
    return bytes(out)

# ---------------------------------------------------------------------------
# structures
# ---------------------------------------------------------------------------

CAM_FMT = "<IIB3sI3i3i3i3iii6I6I6h6h"
assert struct.calcsize(CAM_FMT) == 144
HDR_FMT = "<12sHHIIIIIIQQII"
assert struct.calcsize(HDR_FMT) == 64
IDX_FMT = "<IIBBHIQQQ"
assert struct.calcsize(IDX_FMT) == 40


def pack_cam(c):
    return struct.pack(CAM_FMT, c["width"], c["height"], c["projection"],
                       c.get("reserved", b"\0\0\0"), c["extent"],
                       *c["pos"], *c["ax"], *c["ay"], *c["az"],
                       c["near"], c["far"], *c["fs"], *c["bs"], *c["fb"], *c["bb"])


def unpack_cam(b):
    v = struct.unpack(CAM_FMT, b)
    return dict(width=v[0], height=v[1], projection=v[2], reserved=v[3],
                extent=v[4], pos=list(v[5:8]), ax=list(v[8:11]),
                ay=list(v[11:14]), az=list(v[14:17]), near=v[17], far=v[18],
                fs=list(v[19:25]), bs=list(v[25:31]), fb=list(v[31:37]),
                bb=list(v[37:43]))


def pack_lght(m):
    out = struct.pack("<HHI", m["tau"], m.get("lght_res", 0),
                      m.get("light_count", len(m["lights"])))
    for l in m["lights"]:
        x, y, z, use = l[:4]
        res = l[4] if len(l) > 4 else 0
        out += struct.pack("<3hBB", x, y, z, use, res)
    return out


def pack_topo(m):
    out = struct.pack("<I", m.get("tri_count", len(m["tris"])))
    for t in m["tris"]:
        out += struct.pack("<3H", *t)
    return out


def pack_meta(m):
    out = struct.pack("<I", m.get("meta_count", len(m["meta"])))
    for k, v in m["meta"]:
        out += struct.pack("<HH", len(k), len(v)) + k + v
    return out


def pack_modl(m):
    assert len(m["modl"]) == 16
    return bytes(m["modl"])


def pack_quan(m):
    return b"".join(struct.pack("<IhH", *r) for r in m["quan"])


def pack_vdir(m):
    v = m["vdir"]
    out = struct.pack("<II", v.get("D", len(v["dirs"])), v.get("T", len(v["tris"])))
    for d in v["dirs"]:
        out += struct.pack("<3hH", *d)
    for t in v["tris"]:
        out += struct.pack("<3H", *t)
    return out + v.get("extra", b"")


def pack_qlin(m):
    return b"".join(struct.pack("<ii", *r) for r in m["qlin"])


def pack_btab(m):
    t = m["btab"]
    out = struct.pack("<IIII", t.get("N", t["N0"]), t["grid"], t["K"], t.get("res", 0))
    for d in t.get("samples", []):
        out += struct.pack("<3hH", *d)
    out += b"".join(struct.pack("<i", v) for v in t["values"])
    return out + t.get("extra", b"")


def store(raw, codec, filt, width=None, ss=1, zlevel=19):
    data = raw
    if filt == 1:
        data = row_delta(raw, width, ss)
    if codec == 1:
        s = zstd_compress(data, zlevel)
        zstd_assert_legal(s, len(raw))
        return s
    return data


def E(t, camera, raw, codec=0, filt=0, width=None, ss=1):
    return dict(type=fourcc(t), camera=camera, codec=codec, filter=filt,
                reserved=0, raw=raw, raw_length=len(raw),
                stored=store(raw, codec, filt, width, ss))


def encode(m):
    """Model -> (header dict, list of index entries with stored bytes)."""
    es = []
    gcf = m.get("gcf", {})
    es.append(E(b"CAMS", GLOBAL, m.get("cams_raw") or b"".join(pack_cam(c) for c in m["cams"]),
                *gcf.get(b"CAMS", (0, 0))))
    es.append(E(b"LGHT", GLOBAL, m.get("lght_raw") or pack_lght(m), *gcf.get(b"LGHT", (0, 0))))
    if m.get("tris") is not None:
        es.append(E(b"TOPO", GLOBAL, m.get("topo_raw") or pack_topo(m), *gcf.get(b"TOPO", (0, 0))))
    if m.get("meta") is not None:
        es.append(E(b"META", GLOBAL, m.get("meta_raw") or pack_meta(m), *gcf.get(b"META", (0, 0))))
    for t in (b"MODL", b"QUAN", b"VDIR", b"QLIN", b"BTAB"):
        raw = m.get(t.decode().lower() + "_raw")
        if raw is None and m.get(t.decode().lower()) is not None:
            raw = {b"MODL": pack_modl, b"QUAN": pack_quan, b"VDIR": pack_vdir,
                   b"QLIN": pack_qlin, b"BTAB": pack_btab}[t](m)
        if raw is not None:
            es.append(E(t, GLOBAL, raw, *gcf.get(t, (0, 0))))
    for t, raw, codec, filt in sorted(m.get("ganc", []), key=lambda a: fourcc(a[0])):
        es.append(E(t, GLOBAL, raw, codec, filt))
    for ci, c in enumerate(m["cams"]):
        for t in KNOWN_C:
            if t in c["planes"]:
                codec, filt = c.get("cf", {}).get(t, m.get("cf", (0, 0)))
                e = E(t, ci, c["planes"][t], codec, filt, c["width"], 2 if t == b"DPTH" else 1)
                if t in c.get("frames", {}):
                    e["stored"] = c["frames"][t]
                es.append(e)
        for t, raw, codec, filt in sorted(c.get("anc", []), key=lambda a: fourcc(a[0])):
            es.append(E(t, ci, raw, codec, filt, c["width"], 1))
    h = dict(ident=IDENT, vmaj=m.get("vmaj", 1), vmin=m.get("vmin", 0), header_size=64,
             profile=m["profile"], flags=m["flags"], camera_count=len(m["cams"]),
             reserved=0, index_offset=64)
    return h, es


def serialize(h, es, first_offset=None, trailing=b""):
    n = len(es)
    pos = align64(64 + 40 * n) if first_offset is None else first_offset
    places = []
    for e in es:
        off = pos + e.get("gap", 0)
        places.append(off)
        end = off + len(e["stored"])
        pos = end if e.get("no_pad_after") else align64(end)
    end = places[-1] + len(es[-1]["stored"]) if es else 64 + 40 * n
    buf = bytearray(max(end, 64 + 40 * n))
    idx = bytearray()
    for e, off in zip(es, places):
        buf[off:off + len(e["stored"])] = e["stored"]
        idx += struct.pack(IDX_FMT, e["type"], e["camera"], e["codec"], e["filter"],
                           e["reserved"], e.get("crc", crc32c(e["stored"])),
                           e.get("offset", off), e.get("stored_length", len(e["stored"])),
                           e["raw_length"])
    buf[64:64 + len(idx)] = idx
    buf += trailing
    hdr = struct.pack(HDR_FMT[:-1], h["ident"], h["vmaj"], h["vmin"], h["header_size"],
                      h["profile"], h["flags"], h["camera_count"], h.get("chunk_count", n),
                      h["reserved"], h["index_offset"], h.get("file_size", len(buf)),
                      h.get("index_crc", crc32c(idx)))
    hdr += struct.pack("<I", h.get("header_crc", crc32c(hdr)))
    buf[0:64] = hdr
    return bytes(buf)


def fix_header_crc(data):
    d = bytearray(data)
    d[60:64] = struct.pack("<I", crc32c(d[0:60]))
    return bytes(d)


def fix_index_crc(data):
    d = bytearray(data)
    n = struct.unpack_from("<I", d, 32)[0]
    d[56:60] = struct.pack("<I", crc32c(d[64:64 + 40 * n]))
    return fix_header_crc(bytes(d))


def index_entries(data):
    n = struct.unpack_from("<I", data, 32)[0]
    out = []
    for i in range(n):
        v = struct.unpack_from(IDX_FMT, data, 64 + 40 * i)
        out.append(dict(type=v[0], camera=v[1], codec=v[2], filter=v[3], reserved=v[4],
                        crc=v[5], offset=v[6], stored_length=v[7], raw_length=v[8]))
    return out

# ---------------------------------------------------------------------------
# reference checker (spec section 10, phases A-E)
# ---------------------------------------------------------------------------

STATUS = {
    "R1": "PTLF_E_TRUNCATED", "R2": "PTLF_E_SIGNATURE", "R3": "PTLF_E_VERSION",
    "R4": "PTLF_E_HEADER_CRC", "R5": "PTLF_E_RESERVED", "R6": "PTLF_E_HEADER",
    "R7": "PTLF_E_TRUNCATED", "R8": "PTLF_E_FILE_SIZE", "R9": "PTLF_E_LAYOUT",
    "R10": "PTLF_E_INDEX_CRC", "R11": "PTLF_E_RESERVED", "R12": "PTLF_E_CHUNK_UNKNOWN",
    "R13": "PTLF_E_CHUNK_ORDER", "R14": "PTLF_E_CODEC", "R15": "PTLF_E_CHUNK_LENGTH",
    "R16": "PTLF_E_LAYOUT", "R17": "PTLF_E_CHUNK_MISSING", "R18": "PTLF_E_LAYOUT",
    "R19": "PTLF_E_CHUNK_CRC", "R20": "PTLF_E_CHUNK_LENGTH", "R21": "PTLF_E_CAMERA",
    "R22": "PTLF_E_RESERVED", "R23": "PTLF_E_LIGHTS", "R24": "PTLF_E_TOPOLOGY",
    "R25": "PTLF_E_METADATA", "R26": "PTLF_E_CHUNK_LENGTH", "R27": "PTLF_E_CHUNK_CRC",
    "R28": "PTLF_E_ZSTD_FRAME", "R29": "PTLF_E_ZSTD_DATA", "R30": "PTLF_E_PADDING",
    # version 1.1 (profile 3); R32's status depends on the clause (given with the Reject)
    "R10a": "PTLF_E_UNSUPPORTED", "R31": "PTLF_E_MODEL", "R32": "PTLF_E_CAMERA",
    "R33": "PTLF_E_LIGHTS",
    # version 1.2 (profile 4); R36 and R37 depend on the clause (given with the Reject)
    "R35": "PTLF_E_MODEL", "R36": "PTLF_E_MODEL", "R37": "PTLF_E_MODEL",
}


def stage_of(rule):
    n = int(rule[1:].rstrip("a"))
    if 27 <= n <= 29:
        return "decode"
    return "verify" if n == 30 else "open"   # R31-R33 run on open (phase C)


class Reject(Exception):
    def __init__(self, rule, why, status=None):
        super().__init__("%s %s" % (rule, why))
        self.rule, self.why = rule, why
        self.status = status or STATUS[rule]


def frame_c3(c):
    x, y, z = c["ax"], c["ay"], c["az"]
    dot = lambda a, b: a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    for a in (x, y, z):
        if abs(dot(a, a) - (1 << 60)) > (1 << 50):
            return False
    for a, b in ((x, y), (y, z), (z, x)):
        if abs(dot(a, b)) > (1 << 50):
            return False
    cr = (x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0])
    return dot(cr, z) > 0


def c5_ok(scales, biases):
    return all(s >= 1 and s * (255 + abs(b)) <= (1 << 27) for s, b in zip(scales, biases))


def open_file(data, p3=True, p4=True):
    """spec section 10 phases A-C (open): returns the opened file's context,
    or raises Reject. p3=False is a 1.1 decoder built without profile 3: it
    refuses a profile 3 file by R10a after phase A."""
    # Phase A
    if len(data) < 64:
        raise Reject("R1", "short")
    (ident, vmaj, vmin, hsize, profile, flags, ncam, nch, hres, idxoff, fsize,
     icrc, hcrc) = struct.unpack_from(HDR_FMT, data, 0)
    if ident != IDENT:
        raise Reject("R2", "identifier")
    if vmaj != 1:
        raise Reject("R3", "version")
    if hcrc != crc32c(data[0:60]):
        raise Reject("R4", "header crc")
    if hres != 0 or flags & ~3:
        raise Reject("R5", "header reserved")
    if hsize != 64 or idxoff != 64 or profile not in (1, 2, 3, 4) or not 1 <= ncam <= 16384 \
            or not 3 <= nch <= 131072:
        raise Reject("R6", "header field")
    if profile == LIGHT_FIELD and not (ncam >= 3 and flags & HAS_DEPTH):
        raise Reject("R6", "LF combination")
    if profile == LIGHT_FIELD_MODEL and not (ncam >= 3 and flags == HAS_DEPTH):
        raise Reject("R6", "LIGHT_FIELD_MODEL combination")
    if profile == PTM_2D and not (ncam == 1 and flags == 0):
        raise Reject("R6", "PTM_2D combination")
    if profile == IMAGE_MODEL and not (ncam == 1 and flags == 0):
        raise Reject("R6", "IMAGE_MODEL combination")
    if len(data) < fsize:
        raise Reject("R7", "truncated")
    if len(data) > fsize:
        raise Reject("R8", "too long")
    if 64 + 40 * nch > fsize:
        raise Reject("R9", "index does not fit")
    if icrc != crc32c(data[64:64 + 40 * nch]):
        raise Reject("R10", "index crc")
    if profile == LIGHT_FIELD_MODEL and not p3:
        raise Reject("R10a", "profile 3 not implemented")
    if profile == IMAGE_MODEL and not p4:
        raise Reject("R10a", "profile 4 not implemented")
    ents = index_entries(data)
    # Phase B
    prev_key = None
    prev = None
    for i, e in enumerate(ents):
        if e["reserved"]:
            raise Reject("R11", "index reserved")
        t = e["type"]
        first = t & 0xFF
        tb = t.to_bytes(4, "little")
        crit = 0x41 <= first <= 0x5A
        anc = 0x61 <= first <= 0x7A
        if not (crit or anc):
            raise Reject("R12", "type first byte")
        if crit and tb not in KNOWN_G + KNOWN_C:
            raise Reject("R12", "unknown critical")
        cam = e["camera"]
        if cam != GLOBAL and cam >= ncam:
            raise Reject("R12", "camera number")
        if tb in KNOWN_G and cam != GLOBAL or tb in KNOWN_C and cam == GLOBAL:
            raise Reject("R12", "wrong group")
        if profile == PTM_2D and tb in (b"TOPO", b"LUMB", b"DPTH"):
            raise Reject("R12", "forbidden by profile")
        if profile in (LIGHT_FIELD, PTM_2D) and tb in NEW_TYPES:
            raise Reject("R12", "1.1 type forbidden outside profile 3")
        if profile != IMAGE_MODEL and tb in NEW12_TYPES:
            raise Reject("R12", "1.2 type forbidden in profiles 1-3")
        if profile == IMAGE_MODEL and tb in P4_FORBIDDEN:
            raise Reject("R12", "%s forbidden in profile 4" % tb.decode())
        if profile == LIGHT_FIELD_MODEL and tb in (b"LUMF", b"LUMB"):
            raise Reject("R12", "LUMF/LUMB forbidden in profile 3")
        if tb == b"LUMB" and not flags & HAS_BACK:
            raise Reject("R12", "LUMB without HAS_BACK")
        grp = 0 if cam == GLOBAL else cam + 1
        if crit:
            rank = (KNOWN_G if cam == GLOBAL else KNOWN_C).index(tb)
        else:
            rank = len(KNOWN_G) + t
        key = (grp, rank)
        if prev_key is not None and key <= prev_key:
            raise Reject("R13", "order")
        prev_key = key
        if e["codec"] not in (0, 1) or e["filter"] not in (0, 1):
            raise Reject("R14", "codec/filter unknown")
        if cam == GLOBAL and (e["codec"] or e["filter"]):
            raise Reject("R14", "global chunk not RAW/NONE")
        if tb == b"VISB" and e["filter"] != 0:
            raise Reject("R14", "VISB filter not NONE")
        sl, rl = e["stored_length"], e["raw_length"]
        if sl == 0:
            raise Reject("R15", "stored_length 0")
        if e["codec"] == 0 and sl != rl:
            raise Reject("R15", "RAW stored != raw")
        if e["codec"] == 1 and sl > rl + rl // 256 + 1024:
            raise Reject("R15", "zstd bound")
        want = align64(64 + 40 * nch) if i == 0 else align64(prev["offset"] + prev["stored_length"])
        if e["offset"] != want:
            raise Reject("R16", "offset")
        prev = e
    # Phase C
    have = set((e["camera"], e["type"].to_bytes(4, "little")) for e in ents)
    req = [(GLOBAL, b"CAMS"), (GLOBAL, b"LGHT")]
    if profile == LIGHT_FIELD_MODEL:
        # the MODL-independent part of the section 4 row; VDIR, HNRM, VISB
        # are required or forbidden by MODL's contents, checked after R31
        # (reading Q31)
        req += [(GLOBAL, b"TOPO"), (GLOBAL, b"MODL"), (GLOBAL, b"QUAN")]
        for c in range(ncam):
            req += [(c, b"LUMQ"), (c, b"CHRM"), (c, b"DPTH")]
    elif profile == LIGHT_FIELD:
        req.append((GLOBAL, b"TOPO"))
        for c in range(ncam):
            req += [(c, b"LUMF"), (c, b"CHRM"), (c, b"DPTH")]
            if flags & HAS_BACK:
                req.append((c, b"LUMB"))
    elif profile == IMAGE_MODEL:
        # BTAB and CHRM are required or forbidden by MODL's contents: after R35
        req += [(GLOBAL, b"MODL"), (GLOBAL, b"QLIN"), (0, b"LUMQ")]
    else:
        req += [(0, b"LUMF"), (0, b"CHRM")]
    for r in req:
        if r not in have:
            raise Reject("R17", "missing %s" % (r,))
    last = ents[-1]
    if last["offset"] + last["stored_length"] != fsize:
        raise Reject("R18", "last chunk end")
    chunk = lambda e: data[e["offset"]:e["offset"] + e["stored_length"]]
    g = {}
    for e in ents:
        if e["camera"] == GLOBAL:
            if crc32c(chunk(e)) != e["crc"]:
                raise Reject("R19", "global crc")
            g[e["type"].to_bytes(4, "little")] = e
    cams_e = g[b"CAMS"]
    if cams_e["raw_length"] != 144 * ncam:
        raise Reject("R20", "CAMS length")
    cb = chunk(cams_e)
    cams = [unpack_cam(cb[144 * i:144 * i + 144]) for i in range(ncam)]
    for c in cams:
        if not (1 <= c["width"] <= 8192 and 1 <= c["height"] <= 8192):
            raise Reject("R21", "C1 size")
        planar = profile in (PTM_2D, IMAGE_MODEL)
        if c["projection"] != (PLANAR if planar else PARABOLIC):
            raise Reject("R21", "C1 projection")
        if not planar and not 1 <= c["extent"] <= 65536:
            raise Reject("R21", "C2 extent")
        if planar and c["extent"] != 65536:
            raise Reject("R21", "C2 extent planar")
        if not frame_c3(c):
            raise Reject("R21", "C3 frame")
        # C4 names LIGHT_FIELD; profile 3 read as a light field (Q32)
        if not planar and not 0 <= c["near"] < c["far"]:
            raise Reject("R21", "C4 depth range")
        if planar and (c["near"] or c["far"] or c["pos"] != [0, 0, 0] or
                                  c["ax"] != [Q30, 0, 0] or c["ay"] != [0, Q30, 0] or
                                  c["az"] != [0, 0, Q30]):
            raise Reject("R21", "C4 planar")
        if profile in (LIGHT_FIELD, PTM_2D) and not c5_ok(c["fs"], c["fb"]):
            raise Reject("R21", "C5 front")
        if flags & HAS_BACK and not c5_ok(c["bs"], c["bb"]):
            raise Reject("R21", "C5 back")
        # camera-major (spec section 10: cameras in their order): R22 of
        # camera i before R21 of camera i+1
        if c["reserved"] != b"\0\0\0":
            raise Reject("R22", "camera reserved")
        if not flags & HAS_BACK and (any(c["bs"]) or any(c["bb"])):
            raise Reject("R22", "C6")
        if profile == LIGHT_FIELD_MODEL and (any(c["fs"]) or any(c["fb"])):
            raise Reject("R22", "C6 front set in profile 3")
        if profile == IMAGE_MODEL and (any(c["fs"]) or any(c["fb"])):
            raise Reject("R22", "C6 front set in profile 4")
    le = g[b"LGHT"]
    lb = chunk(le)
    if len(lb) < 8:
        raise Reject("R23", "LGHT short")
    tau, lres, nl = struct.unpack_from("<HHI", lb, 0)
    # L0: light_count <= 65536, and raw_length = 8 + 8*light_count computed
    # without overflow (Python integers do not wrap; a 32-bit sum would for
    # light_count >= 2^29 - 1)
    if nl > 65536:
        raise Reject("R23", "L0 light_count over 65536")
    if len(lb) != 8 + 8 * nl:
        raise Reject("R23", "L0 raw_length != 8 + 8*light_count")
    if lres:
        raise Reject("R23", "LGHT reserved", "PTLF_E_RESERVED")
    # section 15: in profile 3 "LGHT's tau_q14 is 0" (reading Q33: an L1 fault)
    if tau >= 16384 or (profile in (PTM_2D, LIGHT_FIELD_MODEL, IMAGE_MODEL) and tau != 0):
        raise Reject("R23", "L1 tau")
    lights = []
    for i in range(nl):
        x, y, z, use, res = struct.unpack_from("<3hBB", lb, 8 + 8 * i)
        if res or use & 0xFC:
            raise Reject("R23", "light reserved", "PTLF_E_RESERVED")
        if abs(x * x + y * y + z * z - (1 << 28)) > (1 << 18):
            raise Reject("R23", "L2 unit")
        if use == 0 or (use & 2 and not flags & HAS_BACK):
            raise Reject("R23", "L3 use")
        lights.append((x, y, z, use))
    tris = []
    if b"TOPO" in g:
        tb = chunk(g[b"TOPO"])
        if len(tb) < 4:
            raise Reject("R24", "TOPO short")
        T = struct.unpack_from("<I", tb, 0)[0]
        if not 1 <= T <= 2 * ncam:
            raise Reject("R24", "T1")
        if len(tb) != 4 + 6 * T:
            raise Reject("R24", "TOPO length")
        for i in range(T):
            t = struct.unpack_from("<3H", tb, 4 + 6 * i)
            if max(t) >= ncam:
                raise Reject("R24", "T2")
            if len(set(t)) != 3:
                raise Reject("R24", "T3")
            tris.append(t)
    meta = []
    if b"META" in g:
        mb = chunk(g[b"META"])
        if len(mb) > 1048576 or len(mb) < 4:
            raise Reject("R25", "META size")
        cnt = struct.unpack_from("<I", mb, 0)[0]
        if not 1 <= cnt <= 256:
            raise Reject("R25", "M1 count")
        p = 4
        prevk = None
        for i in range(cnt):
            if p + 4 > len(mb):
                raise Reject("R25", "M1 fill")
            kl, vl = struct.unpack_from("<HH", mb, p)
            p += 4
            if not 1 <= kl <= 255 or p + kl + vl > len(mb):
                raise Reject("R25", "M1 lengths")
            k = mb[p:p + kl]
            v = mb[p + kl:p + kl + vl]
            p += kl + vl
            if any(not 0x21 <= b <= 0x7E for b in k):
                raise Reject("R25", "M2 key bytes")
            if prevk is not None and not k > prevk:
                raise Reject("R25", "M3 order")
            prevk = k
            meta.append((k, v))
        if p != len(mb):
            raise Reject("R25", "M1 fill")
    model4 = None
    if profile == IMAGE_MODEL:
        # spec 1.2 phase C: R35 after R25 and before R26, then the presence of
        # BTAB and CHRM as MODL names them
        model4 = open_p4_modl(ents, g, chunk)
    sizes = {b"LUMF": 6, b"LUMB": 6, b"CHRM": 3, b"DPTH": 2, b"HNRM": 2}
    for e in ents:
        tb = e["type"].to_bytes(4, "little")
        if e["camera"] == GLOBAL:
            continue
        c = cams[e["camera"]]
        if tb in sizes:
            if e["raw_length"] != sizes[tb] * c["width"] * c["height"]:
                raise Reject("R26", "plane length")
        elif tb == b"LUMQ" and profile == IMAGE_MODEL:
            if e["raw_length"] != model4["P"] * c["width"] * c["height"]:
                raise Reject("R26", "LUMQ length (P planes)")
        elif tb in (b"LUMQ", b"VISB"):
            pass    # need k (MODL) and D (VDIR): after R33 (reading Q34)
        elif e["filter"] == 1 and e["raw_length"] % c["width"]:
            raise Reject("R26", "ROW_DELTA ancillary raw_length not a multiple of width")
    model = quan = vdir = qlin = btab = None
    if profile == LIGHT_FIELD_MODEL:
        model, quan, vdir = open_profile3(ents, g, chunk, cams, ncam)
    if profile == IMAGE_MODEL:
        model = model4
        qlin, btab = open_p4_tables(g, chunk, model4)
    return dict(data=data, profile=profile, vmaj=vmaj, vmin=vmin, flags=flags, ncam=ncam,
                nch=nch, fsize=fsize, tau=tau, lights=lights, tris=tris, meta=meta, cams=cams,
                ents=ents, model=model, quan=quan, vdir=vdir, qlin=qlin, btab=btab)


def det3(a, b, c):
    """the exact integer triple product (a x b) . c"""
    return ((a[1] * b[2] - a[2] * b[1]) * c[0] + (a[2] * b[0] - a[0] * b[2]) * c[1] +
            (a[0] * b[1] - a[1] * b[0]) * c[2])


def open_profile3(ents, g, chunk, cams, ncam):
    """spec 1.1 phase C for profile 3: R31 (MODL), then the chunks MODL
    requires or forbids (section 4's row: VDIR, HNRM, VISB; reading Q31),
    R32 (QUAN), R33 (VDIR), then the clauses of R26 that need k and D
    (LUMQ, VISB; reading Q34)"""
    mb = chunk(g[b"MODL"])
    if len(mb) != 16:
        raise Reject("R31", "MODL raw_length")
    basis, k, hor, vis = mb[0], mb[1], mb[2], mb[3]
    if basis != 1:
        raise Reject("R31", "P1 basis")
    if k != 9:
        raise Reject("R31", "P2 coef_count")
    if hor not in (0, 1):
        raise Reject("R31", "P3 horizon")
    if vis not in (0, 1):
        raise Reject("R31", "P4 visibility")
    if any(mb[4:16]):
        raise Reject("R31", "MODL reserved", "PTLF_E_RESERVED")
    named = {b"VDIR": vis, b"HNRM": hor, b"VISB": vis}
    for e in ents:
        tb = e["type"].to_bytes(4, "little")
        if tb in named and not named[tb]:
            raise Reject("R12", "%s forbidden: MODL does not name it" % tb.decode())
    have = set((e["camera"], e["type"].to_bytes(4, "little")) for e in ents)
    req = [(GLOBAL, b"VDIR")] if vis else []
    for c in range(ncam):
        if hor:
            req.append((c, b"HNRM"))
        if vis:
            req.append((c, b"VISB"))
    for r in req:
        if r not in have:
            raise Reject("R17", "missing %s (named by MODL)" % (r,))
    qb = chunk(g[b"QUAN"])
    if len(qb) != 8 * k * ncam:
        raise Reject("R32", "QUAN raw_length", "PTLF_E_CHUNK_LENGTH")
    quan = []
    for r in range(k * ncam):
        s, b, res = struct.unpack_from("<IhH", qb, 8 * r)
        if not (s >= 1 and s * (255 + abs(b)) <= 1 << 27):
            raise Reject("R32", "Q1 record %d" % r, "PTLF_E_CAMERA")
        if res:
            raise Reject("R32", "QUAN reserved record %d" % r, "PTLF_E_RESERVED")
        quan.append((s, b))
    quan = [quan[k * c:k * c + k] for c in range(ncam)]
    vdir = None
    D = 0
    if vis:
        vb = chunk(g[b"VDIR"])
        if len(vb) < 8:
            raise Reject("R33", "VDIR raw_length < 8")
        D, T = struct.unpack_from("<II", vb, 0)
        if not 4 <= D <= 2562:
            raise Reject("R33", "V1 direction_count")
        if not 1 <= T <= 2 * D:
            raise Reject("R33", "V1 triangle_count")
        if len(vb) != 8 + 8 * D + 6 * T:
            raise Reject("R33", "V1 raw_length")
        dirs = []
        for i in range(D):
            x, y, z, res = struct.unpack_from("<3hH", vb, 8 + 8 * i)
            if abs(x * x + y * y + z * z - (1 << 28)) > 1 << 18:
                raise Reject("R33", "V2 direction %d not unit" % i)
            if res:
                raise Reject("R33", "VDIR reserved direction %d" % i, "PTLF_E_RESERVED")
            dirs.append((x, y, z))
        vt = []
        for i in range(T):
            t = struct.unpack_from("<3H", vb, 8 + 8 * D + 6 * i)
            if max(t) >= D or len(set(t)) != 3:
                raise Reject("R33", "V3 triangle %d" % i)
            if det3(dirs[t[0]], dirs[t[1]], dirs[t[2]]) <= 0:
                raise Reject("R33", "V4 triangle %d not counter-clockwise" % i)
            vt.append(t)
        vdir = dict(dirs=dirs, tris=vt)
    for e in ents:
        tb = e["type"].to_bytes(4, "little")
        if e["camera"] == GLOBAL:
            continue
        c = cams[e["camera"]]
        if tb == b"LUMQ" and e["raw_length"] != k * c["width"] * c["height"]:
            raise Reject("R26", "LUMQ length")
        if tb == b"VISB" and e["raw_length"] != D * ((c["width"] + 7) // 8) * c["height"]:
            raise Reject("R26", "VISB length")
    return dict(basis=basis, k=k, horizon=hor, visibility=vis), quan, vdir


# ---------------------------------------------------------------------------
# profile 4 (IMAGE_MODEL, spec 1.2 section 16): R35, presence, R36, R37
# ---------------------------------------------------------------------------

QUAD9, PTM6, HSH, SH, RBF, BILINEAR = 1, 2, 3, 4, 16, 17
BASIS_NAME = {QUAD9: "QUAD9", PTM6: "PTM6", HSH: "HSH", SH: "SH", RBF: "RBF", BILINEAR: "BILINEAR"}
BASIS_K = {QUAD9: (9,), PTM6: (6,), HSH: (4, 9, 16), SH: (4, 9), RBF: tuple(range(1, 49)),
           BILINEAR: tuple(range(1, 49))}
LUM, RGB, MRGB = 0, 1, 2
BASIS_LAYOUTS = {QUAD9: (LUM, RGB), PTM6: (LUM, RGB), HSH: (LUM, RGB), SH: (LUM, RGB),
                 RBF: (MRGB,), BILINEAR: (MRGB,)}
SAMPLED = (RBF, BILINEAR)


def open_p4_modl(ents, g, chunk):
    """R35 (MODL in profile 4: P5-P9, reserved bytes 7-15 after them), then
    the presence of BTAB (iff sampled basis) and CHRM (iff layout LUM):
    a forbidden one PTLF_E_CHUNK_UNKNOWN (R12), a missing one
    PTLF_E_CHUNK_MISSING (R17), as profile 3's VDIR/HNRM/VISB"""
    mb = chunk(g[b"MODL"])
    if len(mb) != 16:
        raise Reject("R35", "MODL raw_length")
    basis, k, hor, vis, layout = mb[0], mb[1], mb[2], mb[3], mb[4]
    min_lz = struct.unpack_from("<H", mb, 5)[0]
    if basis not in BASIS_K:
        raise Reject("R35", "P5 basis")
    if k not in BASIS_K[basis]:
        raise Reject("R35", "P6 coef_count")
    if hor != 0 or vis != 0:
        raise Reject("R35", "P7 horizon/visibility")
    if layout not in BASIS_LAYOUTS[basis]:
        raise Reject("R35", "P8 layout")
    if (basis == HSH and min_lz > 16384) or (basis != HSH and min_lz != 0):
        raise Reject("R35", "P9 min_lz_q14")
    if any(mb[7:16]):
        raise Reject("R35", "MODL reserved", "PTLF_E_RESERVED")
    P = 3 * k if layout == RGB else k
    assert P <= 48
    named = {b"BTAB": basis in SAMPLED, b"CHRM": layout == LUM}
    for e in ents:
        tb = e["type"].to_bytes(4, "little")
        if tb in named and not named[tb]:
            raise Reject("R12", "%s forbidden: MODL does not name it" % tb.decode())
    have = set((e["camera"], e["type"].to_bytes(4, "little")) for e in ents)
    req = ([(GLOBAL, b"BTAB")] if named[b"BTAB"] else []) + ([(0, b"CHRM")] if named[b"CHRM"] else [])
    for r in req:
        if r not in have:
            raise Reject("R17", "missing %s (named by MODL)" % (r,))
    return dict(basis=basis, k=k, horizon=hor, visibility=vis, layout=layout, min_lz=min_lz, P=P)


def open_p4_tables(g, chunk, md):
    """R36 (QLIN: Q2 length, Q3 records in order), R37 (BTAB: raw_length <
    16, B1 before the length, B2, the reserved field, B3 per sample then its
    reserved field, B4)"""
    P, k = md["P"], md["k"]
    qb = chunk(g[b"QLIN"])
    nrec = P + 3 if md["layout"] == LUM else P
    if len(qb) != 8 * nrec:
        raise Reject("R36", "Q2 QLIN raw_length", "PTLF_E_CHUNK_LENGTH")
    qlin = []
    for r in range(nrec):
        s, o = struct.unpack_from("<ii", qb, 8 * r)
        if abs(s) > 1 << 27 or abs(o) > 1 << 28:
            raise Reject("R36", "Q3 record %d" % r, "PTLF_E_MODEL")
        qlin.append((s, o))
    btab = None
    if md["basis"] in SAMPLED:
        bb = chunk(g[b"BTAB"])
        if len(bb) < 16:
            # reading Q43: a length fault, as B2
            raise Reject("R37", "BTAB raw_length < 16", "PTLF_E_CHUNK_LENGTH")
        N, G, K, res = struct.unpack_from("<IIII", bb, 0)
        rbf = md["basis"] == RBF
        if rbf and not (1 <= N <= 4096 and G == 0 and 1 <= K <= 1 << 26):
            raise Reject("R37", "B1 RBF N/grid/K", "PTLF_E_MODEL")
        if not rbf and not (2 <= G <= 64 and N == G * G and K == 0):
            raise Reject("R37", "B1 BILINEAR grid/N/K", "PTLF_E_MODEL")
        if len(bb) != 16 + (8 * N if rbf else 0) + 12 * (k + 1) * N:
            raise Reject("R37", "B2 BTAB raw_length", "PTLF_E_CHUNK_LENGTH")
        if res:
            raise Reject("R37", "BTAB reserved", "PTLF_E_RESERVED")
        samples = []
        off = 16
        if rbf:
            for n in range(N):
                x, y, z, sres = struct.unpack_from("<3hH", bb, off + 8 * n)
                if abs(x * x + y * y + z * z - (1 << 28)) > 1 << 18:
                    raise Reject("R37", "B3 sample %d not unit" % n, "PTLF_E_MODEL")
                if sres:
                    raise Reject("R37", "BTAB reserved sample %d" % n, "PTLF_E_RESERVED")
                samples.append((x, y, z))
            off += 8 * N
        vals = list(struct.unpack_from("<%di" % (3 * (k + 1) * N), bb, off))
        for i, v in enumerate(vals):
            if abs(v) > 1 << 24:
                raise Reject("R37", "B4 value %d" % i, "PTLF_E_MODEL")
        btab = dict(N=N, G=G, K=K, samples=samples, t=vals)
    return qlin, btab


def _chunk(ctx, e):
    return ctx["data"][e["offset"]:e["offset"] + e["stored_length"]]


def chunk_r27(ctx, e):
    if crc32c(_chunk(ctx, e)) != e["crc"]:
        raise Reject("R27", "chunk crc")


def chunk_r28(ctx, e):
    if e["codec"] == 1:
        r, _ = zstd_step1(_chunk(ctx, e), e["raw_length"])
        if r:
            raise Reject(r[0], r[1])


def chunk_r29(ctx, e):
    """decode one per-camera chunk that passed R28: returns its raw bytes"""
    s = _chunk(ctx, e)
    if e["codec"] == 1:
        _, f = zstd_step1(s, e["raw_length"])
        r, d = zstd_step2(s, e["raw_length"], f)
        if r:
            raise Reject(r[0], r[1])
    else:
        d = s
    if e["filter"] == 1:
        w = ctx["cams"][e["camera"]]["width"]
        ss = 2 if e["type"] == fourcc(b"DPTH") else 1
        assert len(d) % (w * ss) == 0   # R26 (and R29: decoded length = raw_length)
        d = row_undelta(d, w, ss)
    return d


def per_camera(ctx):
    return [e for e in ctx["ents"] if e["camera"] != GLOBAL]


def decode_all(ctx):
    """stage decode: every per-camera chunk in index order, each with R27,
    R28 and R29 in that order (spec section 10, phase D)"""
    planes = {}
    for e in per_camera(ctx):
        chunk_r27(ctx, e)
        chunk_r28(ctx, e)
        planes[(e["camera"], e["type"].to_bytes(4, "little"))] = chunk_r29(ctx, e)
    return planes


def padding_r30(ctx):
    data, ents, nch = ctx["data"], ctx["ents"], ctx["nch"]
    ends = [align64(64 + 40 * nch)] + [e["offset"] for e in ents]
    starts = [64 + 40 * nch] + [e["offset"] + e["stored_length"] for e in ents]
    for a, b in zip(starts, ends[1:]):
        if any(data[a:b]):
            raise Reject("R30", "padding")


def verify_all(ctx):
    """verify's three passes of spec section 10 on an opened file: (1) R27
    then R28 per chunk, entry by entry in index order; (2) R30 in file order;
    (3) R29, every per-camera chunk decoded in index order"""
    for e in per_camera(ctx):
        chunk_r27(ctx, e)
        chunk_r28(ctx, e)
    padding_r30(ctx)
    for e in per_camera(ctx):
        chunk_r29(ctx, e)


def check_file(data, p3=True, p4=True):
    """open, decode every per-camera chunk, verify: returns a dict describing
    the decoded file, or raises Reject (the first of the three stages to
    fail)"""
    ctx = open_file(data, p3, p4)
    ctx["planes"] = decode_all(ctx)
    verify_all(ctx)
    return ctx


def verify_status(data):
    """the status verify gives (None for success); verify opens the file first"""
    try:
        verify_all(open_file(data))
    except Reject as r:
        return r.status
    return None

# ---------------------------------------------------------------------------
# relight (spec section 9), integer and float64
# ---------------------------------------------------------------------------

def rshr(x, n):
    if n == 0:
        return x    # spec 1.2 section 16.8 uses rshr(x, e) with e = 0 (reading Q42)
    return (x + (1 << (n - 1))) >> n  # Python >> floors, also for negatives


def rdiv(a, b):
    assert b > 0
    s = -1 if a < 0 else 1
    return s * ((2 * abs(a) + b) // (2 * b))


def norm_light(L):
    """spec section 9.1: scale up by 2^s so that 2^23 < max|L'| <= 2^24, then
    divide by n = isqrt(|L'|^2) with round-half-away-from-zero."""
    assert all(abs(v) <= 1 << 24 for v in L) and any(L)
    m = max(abs(v) for v in L)
    s = 0
    while m << (s + 1) <= 1 << 24:
        s += 1
    Lx, Ly, Lz = (v << s for v in L)   # << on a negative int is exact multiplication
    assert (1 << 23) < max(abs(Lx), abs(Ly), abs(Lz)) <= 1 << 24
    S = Lx * Lx + Ly * Ly + Lz * Lz
    assert S < 1 << 51
    n = math.isqrt(S)
    assert n >= 1 << 23
    l = (rdiv(Lx * 16384, n), rdiv(Ly * 16384, n), rdiv(Lz * 16384, n))
    assert all(abs(v) <= 16384 for v in l)
    return l, n


def hemi(flags, tau, lz):
    """('front'|'back'|'blend', alpha)"""
    if not flags & HAS_BACK or (tau > 0 and lz >= tau) or (tau == 0 and lz >= 0):
        return "front", 0
    if (tau > 0 and lz <= -tau) or (tau == 0 and lz < 0):
        return "back", 16384
    alpha = ((tau - lz) * 16384 + tau) // (2 * tau)
    assert 0 <= alpha <= 16384
    return "blend", alpha


def relight_int(cam, planes, flags, tau, L):
    (lx, ly, lz), _ = norm_light(L)
    m = [rshr(lx * lx, 14), rshr(ly * ly, 14), rshr(lx * ly, 14), lx, ly, 16384]
    Wf = [rshr(s * mk, 14) for s, mk in zip(cam["fs"], m)]
    Wb = [rshr(s * mk, 14) for s, mk in zip(cam["bs"], m)]
    for W, S in ((Wf, cam["fs"]), (Wb, cam["bs"])):
        assert all(abs(w) <= s for w, s in zip(W, S))
    mode, alpha = hemi(flags, tau, lz)
    if mode == "front":
        F, B = Wf, [0] * 6
    elif mode == "back":
        F, B = [0] * 6, Wb
    else:
        F = [rshr(w * (16384 - alpha), 14) for w in Wf]
        B = [rshr(w * alpha, 14) for w in Wb]
    w, h = cam["width"], cam["height"]
    n = w * h
    lf = planes.get(b"LUMF")
    lb = planes.get(b"LUMB")
    ch = planes[b"CHRM"]
    out = bytearray(3 * n)
    for p in range(n):
        Ls = 0
        for k in range(6):
            if F[k]:
                Ls += F[k] * (lf[k * n + p] - cam["fb"][k])
            if B[k]:
                Ls += B[k] * (lb[k * n + p] - cam["bb"][k])
        assert abs(Ls) < 1 << 31
        Y = max(0, rshr(Ls, 10))
        for c in range(3):
            cc = ch[c * n + p]
            assert Y * cc < 1 << 31
            out[3 * p + c] = min(255, rshr(Y * cc, 14))
    return bytes(out)


def relight_float(cam, planes, flags, tau, L):
    """float64 evaluation of the same mathematics: the light divided by its
    true length (independent of the caller's scale), exact (unrounded)
    monomials and blend weight, a_k = scale*(c-bias)/2^24, out =
    clamp(round(L*chroma)). The hemisphere decision uses the integer lz (so
    both sides choose the same branch)."""
    (_, _, lzi), _ = norm_light(L)
    ln = math.sqrt(sum(float(v) * float(v) for v in L))
    lx, ly, lz = (v / ln for v in L)
    m = [lx * lx, ly * ly, lx * ly, lx, ly, 1.0]
    mode, _ = hemi(flags, tau, lzi)
    if mode == "front":
        af, ab = 1.0, 0.0
    elif mode == "back":
        af, ab = 0.0, 1.0
    else:
        t = tau / 16384.0
        ab = min(1.0, max(0.0, (t - lz) / (2 * t)))
        af = 1.0 - ab
    w, h = cam["width"], cam["height"]
    npx = w * h
    lf = planes.get(b"LUMF")
    lb = planes.get(b"LUMB")
    ch = planes[b"CHRM"]
    out = []
    for p in range(npx):
        Ls = 0.0
        for k in range(6):
            if af:
                Ls += af * cam["fs"][k] * (lf[k * npx + p] - cam["fb"][k]) / 2 ** 24 * m[k]
            if ab:
                Ls += ab * cam["bs"][k] * (lb[k * npx + p] - cam["bb"][k]) / 2 ** 24 * m[k]
        Y = max(0.0, Ls)
        for c in range(3):
            out.append(min(255, max(0, int(math.floor(Y * ch[c * npx + p] + 0.5)))))
    return out


# ---------------------------------------------------------------------------
# relight of a profile 3 camera (spec 1.1 section 15.5), integer and float64
# ---------------------------------------------------------------------------

def p3_monomials(l):
    lx, ly, lz = l
    m = [16384, lx, ly, lz, rshr(lx * ly, 14), rshr(ly * lz, 14), rshr(lz * lx, 14),
         rshr(lx * lx - ly * ly, 14), rshr(3 * lz * lz - (1 << 28), 15)]
    for v in (lx * ly, ly * lz, lz * lx, lx * lx - ly * ly, 3 * lz * lz - (1 << 28)):
        assert -(1 << 31) <= v < 1 << 31
    assert all(abs(v) <= 16384 for v in m)
    return m


def p3_visibility_triangle(vdir, l):
    """the first VDIR triangle with d0, d1, d2 >= 0 and its floor weights,
    or None when no triangle holds the light"""
    for t in vdir["tris"]:
        a, b, c = (vdir["dirs"][e] for e in t)
        d = (det3(l, b, c), det3(a, l, c), det3(a, b, l))
        assert all(abs(v) < 1 << 45 for v in d)
        if min(d) >= 0:
            S = sum(d)
            assert S > 0
            w0 = 16384 * d[0] // S
            w1 = 16384 * d[1] // S
            assert 16384 * d[0] < 1 << 59
            w = (w0, w1, 16384 - w0 - w1)
            assert all(0 <= v <= 16384 for v in w)
            return dict(tri=t, d=d, omega=w)
    return None


def p3_setup(quan_cam, vdir, L):
    """the per-camera and per-light part of section 15.5"""
    l, _ = norm_light(L)
    m = p3_monomials(l)
    W = [rshr(s * mj, 14) for (s, _), mj in zip(quan_cam, m)]
    assert all(abs(w) <= s for w, (s, _) in zip(W, quan_cam))
    vt = p3_visibility_triangle(vdir, l) if vdir is not None else None
    return dict(l=l, m=m, W=W, vt=vt)


def oct_decode(cu, cv):
    U, V = 2 * cu - 255, 2 * cv - 255
    if abs(U) + abs(V) <= 255:
        return (U, V, 255 - abs(U) - abs(V))
    sg = lambda x: 1 if x > 0 else -1      # U, V' are odd: never 0
    return (sg(U) * (255 - abs(V)), sg(V) * (255 - abs(U)), 255 - abs(U) - abs(V))


def p3_pixel(st, quan_cam, codes, hn, bits, chroma, stats=None):
    """one pixel of section 15.5: codes the k LUMQ codes, hn (cu, cv) or None,
    bits a function e -> VISB bit (or None), chroma (R, G, B)"""
    L = sum(w * (c - b) for w, c, (_, b) in zip(st["W"], codes, quan_cam))
    assert abs(L) < 1 << 31
    Y = min(max(0, rshr(L, 10)), 1 << 17)
    r = dict(L=L, Y=Y, H=1, h=None, n=None, V=16384)
    if hn is not None:
        n = oct_decode(*hn)
        h = n[0] * st["l"][0] + n[1] * st["l"][1] + n[2] * st["l"][2]
        assert abs(h) < 1 << 24
        r.update(n=n, h=h, H=1 if h > 0 else 0)
    if bits is not None and st["vt"] is not None:
        r["V"] = sum(w * bits(e) for w, e in zip(st["vt"]["omega"], st["vt"]["tri"]))
    assert 0 <= r["V"] <= 16384 and Y * r["V"] <= 1 << 31
    Yp = rshr(Y * r["V"], 14) if r["H"] else 0
    r["Yp"] = Yp
    r["rgb"] = tuple(min(255, rshr(Yp * c, 14)) for c in chroma)
    if stats is not None:
        if rshr(L, 10) > 1 << 17:
            stats["clamp_high"] += 1
        if L < 0:
            stats["clamp_low"] += 1
        if r["h"] == 0 and Y > 0:
            stats["h_zero"] += 1
        if st["vt"] is not None and bits is not None and 0 < r["V"] < 16384:
            stats["v_partial"] += 1
    return r


def visb_bit(plane, w, h, i, j):
    R = (w + 7) // 8
    return lambda e: (plane[e * R * h + j * R + i // 8] >> (i % 8)) & 1


def p3_pixel_inputs(model, planes, w, h, p, k):
    n = w * h
    i, j = p % w, p // w
    codes = [planes[b"LUMQ"][q * n + p] for q in range(k)]
    hn = (planes[b"HNRM"][p], planes[b"HNRM"][n + p]) if model["horizon"] else None
    bits = visb_bit(planes[b"VISB"], w, h, i, j) if model["visibility"] else None
    chroma = [planes[b"CHRM"][c * n + p] for c in range(3)]
    return codes, hn, bits, chroma


def relight_p3_int(cam, planes, model, quan_cam, vdir, L, stats=None):
    st = p3_setup(quan_cam, vdir if model["visibility"] else None, L)
    w, h = cam["width"], cam["height"]
    out = bytearray(3 * w * h)
    for p in range(w * h):
        r = p3_pixel(st, quan_cam, *p3_pixel_inputs(model, planes, w, h, p, model["k"]), stats=stats)
        out[3 * p:3 * p + 3] = bytes(r["rgb"])
    return bytes(out)


def relight_p3_float(cam, planes, model, quan_cam, vdir, L):
    """float64 evaluation of the same mathematics: the light divided by its
    true length, the exact basis 1, x, y, z, xy, yz, zx, x^2-y^2,
    (3z^2-1)/2, a_j = s_j (c_j - b_j) / 2^24, Y clamped to [0, 8],
    barycentric weights from float determinants, out = clamp(round(Y V c)).
    Two decisions are taken from the integer side so that both take the same
    branch (as the hemisphere branch of section 9): the horizon test H (its
    sign on the integer normal and light, also when h = 0 exactly) and which
    VDIR triangle holds the light."""
    st = p3_setup(quan_cam, vdir if model["visibility"] else None, L)
    ln = math.sqrt(sum(float(v) * float(v) for v in L))
    x, y, z = (v / ln for v in L)
    f = [1.0, x, y, z, x * y, y * z, z * x, x * x - y * y, (3 * z * z - 1) / 2]
    wts = None
    if st["vt"] is not None:
        a, b, c = ([q / 16384.0 for q in vdir["dirs"][e]] for e in st["vt"]["tri"])
        lf = (x, y, z)
        d = (det3(lf, b, c), det3(a, lf, c), det3(a, b, lf))
        wts = [max(0.0, v) / sum(max(0.0, u) for u in d) for v in d]
    w, h = cam["width"], cam["height"]
    out = []
    for p in range(w * h):
        codes, hn, bits, chroma = p3_pixel_inputs(model, planes, w, h, p, model["k"])
        Ls = sum(s * (cj - bj) / 2.0 ** 24 * fj for (s, bj), cj, fj in zip(quan_cam, codes, f))
        Y = min(8.0, max(0.0, Ls))
        H = 1
        if hn is not None:
            n = oct_decode(*hn)
            H = 1 if n[0] * st["l"][0] + n[1] * st["l"][1] + n[2] * st["l"][2] > 0 else 0
        V = 1.0
        if wts is not None and bits is not None:
            V = sum(wt * bits(e) for wt, e in zip(wts, st["vt"]["tri"]))
        for cc in chroma:
            out.append(min(255, max(0, int(math.floor(Y * V * H * cc + 0.5)))))
    return out


# ---------------------------------------------------------------------------
# relight of a profile 4 image (spec 1.2 sections 16.5-16.8), integer and float64
# ---------------------------------------------------------------------------

SH_K = [18487, 32021, 32021, 32021, 71601, 71601, 41339, 71601, 35801]
HSH_K = [26145, 90569, 45285, 90569, 202519, 202519, 58462, 202519, 202519, 437491, 535815,
         338879, 69173, 338879, 535815, 437491]
# the factors of the "function" columns of section 16.5 (K_j = round(factor * 2^16))
SH_F = [1 / (2 * math.sqrt(math.pi))] + [math.sqrt(3) / (2 * math.sqrt(math.pi))] * 3 + \
    [math.sqrt(15) / (2 * math.sqrt(math.pi))] * 2 + [math.sqrt(5) / (2 * math.sqrt(math.pi))] + \
    [math.sqrt(15) / (2 * math.sqrt(math.pi)), math.sqrt(15) / (4 * math.sqrt(math.pi))]
HSH_F = [1 / math.sqrt(2 * math.pi), math.sqrt(6 / math.pi), math.sqrt(3 / (2 * math.pi)),
         math.sqrt(6 / math.pi)] + [math.sqrt(30 / math.pi)] * 2 + [math.sqrt(5 / (2 * math.pi))] + \
    [math.sqrt(30 / math.pi)] * 2 + [2 * math.sqrt(35 / math.pi), math.sqrt(210 / math.pi),
                                     2 * math.sqrt(21 / math.pi), math.sqrt(7 / (2 * math.pi)),
                                     2 * math.sqrt(21 / math.pi), math.sqrt(210 / math.pi),
                                     2 * math.sqrt(35 / math.pi)]
RBF_T = [1073741824, 947573834, 836230973, 737971244, 651257337, 574732583,
         507199724, 447602185, 395007542, 348592932, 307632183, 271484449,
         239584185, 211432301, 186588351, 164663642, 145315154, 128240173,
         113171556, 99873547, 88138096, 77781597, 68642018, 60576369,
         53458458, 47176923, 41633489, 36741425, 32424194, 28614250,
         25251987, 22284801, 19666268, 17355420, 15316105, 13516415,
         11928194, 10526594, 9289687, 8198120, 7234816, 6384702, 5634480,
         4972411, 4388137, 3872518, 3417485, 3015920, 2661540, 2348801,
         2072809, 1829248, 1614306, 1424620, 1257222, 1109495, 979126,
         864075, 762544, 672943, 593870, 524088, 462506, 408160]
B21 = 1 << 21
P4_STATS = dict(beta_max=0, w_max=0, k_max=0, e_max=0, e_min=99, ux_max=0, f_lt_14=0, rbf_dropped=0,
                rbf_zero=0, rbf_exact=0, bil_node=0, bil_edge=0, bil_far=0, hsh_minlz=0,
                lum_y_clamp=0, lum_c_clamp=0, out_clamp_lo=0, out_clamp_hi=0)


def i32ok(v):
    return -(1 << 31) <= v < 1 << 31


def hsh_ints(l, min_lz):
    """the intermediate quantities of section 16.5's HSH"""
    lx, ly, lz = l
    c = max(lz, min_lz)
    assert 0 <= c <= 16384
    q = 16384 * c - c * c
    assert 0 <= q <= 1 << 26
    s = math.isqrt(q)
    p = -rshr(q, 14)
    d = 2 * c - 16384
    r2 = lx * lx + ly * ly
    if r2 == 0:
        ux, uy = 16384, 0
    else:
        R = math.isqrt(r2 << 28)
        assert R >= 1 << 14
        ux, uy = rdiv(lx << 28, R), rdiv(ly << 28, R)
    assert abs(ux) <= 16385 and abs(uy) <= 16385
    P4_STATS["ux_max"] = max(P4_STATS["ux_max"], abs(ux), abs(uy))
    for v in (ux * ux - uy * uy, ux * uy, 5 * c * c - 81920 * c, 6 * c * c - 98304 * c, c * c):
        assert i32ok(v)
    c2 = rshr(ux * ux - uy * uy, 14)
    s2 = rshr(ux * uy, 13)
    assert i32ok(c2 * ux - s2 * uy) and i32ok(s2 * ux + c2 * uy)
    c3 = rshr(c2 * ux - s2 * uy, 14)
    s3 = rshr(s2 * ux + c2 * uy, 14)
    t = rshr(rshr(s * s, 14) * s, 14)
    g = rshr(5 * c * c - 81920 * c, 14) + 16384
    cc = rshr(c * c, 14)
    ccc = rshr(cc * c, 14)
    return dict(c=c, q=q, s=s, p=p, d=d, ux=ux, uy=uy, c2=c2, s2=s2, c3=c3, s3=s3, t=t, g=g, cc=cc, ccc=ccc)


def hsh_P(h, k):
    c, s, p, d, ux, uy = h["c"], h["s"], h["p"], h["d"], h["ux"], h["uy"]
    c2, s2, c3, s3, t, g, cc, ccc = h["c2"], h["s2"], h["c3"], h["s3"], h["t"], h["g"], h["cc"], h["ccc"]
    P1 = rshr(ux * s, 14)
    P3 = rshr(uy * s, 14)
    Pj = [16384, P1, d, P3, rshr(c2 * p, 14), rshr(rshr(ux * d, 14) * s, 14),
          rshr(6 * c * c - 98304 * c, 14) + 16384, rshr(rshr(uy * d, 14) * s, 14), rshr(s2 * p, 14),
          rshr(c3 * t, 14), rshr(rshr(c2 * d, 14) * p, 14), rshr(P1 * g, 14),
          20 * ccc - 30 * cc + 12 * c - 16384, rshr(P3 * g, 14), rshr(rshr(s2 * d, 14) * p, 14),
          rshr(s3 * t, 14)]
    return Pj[:k]


def sh_P(l, k):
    x, y, z = l
    Pj = [16384, x, z, y, rshr(x * y, 14), rshr(x * z, 14), rshr(3 * z * z - (1 << 28), 14),
          rshr(y * z, 14), rshr(y * y - x * x, 14)]
    return Pj[:k]


def rbf_E(u):
    """section 16.6: exp(-u/2^16) in q30 for 0 <= u < 2^19"""
    assert 0 <= u < 1 << 19
    h = u >> 13
    f = u - 8192 * h
    A = (1 << 30) - f * (1 << 14) + rshr(f * f, 3) - f ** 3 // 1572864 + f ** 4 // 412316860416
    return rshr(RBF_T[h] * A, 30)


def rbf_weights(btab, l):
    """the normalised weights omega_n (q30) of section 16.6"""
    K = btab["K"]
    xs = []
    for X in btab["samples"]:
        d2 = sum((a - b) ** 2 for a, b in zip(l, X))
        assert d2 < 1 << 33 and d2 * K < 1 << 59
        xs.append(rshr(d2 * K, 28))
    x0 = min(xs)
    w = [rbf_E(x - x0) if x - x0 < 1 << 19 else 0 for x in xs]
    S = sum(w)
    keep = [1000 * wn > S for wn in w]
    Sp = sum(wn for wn, kp in zip(w, keep) if kp)
    om = [wn * (1 << 30) // Sp if kp else 0 for wn, kp in zip(w, keep)]
    P4_STATS["rbf_zero"] += sum(1 for x in xs if x - x0 >= 1 << 19)
    P4_STATS["rbf_dropped"] += sum(1 for wn, kp in zip(w, keep) if wn and not kp)
    P4_STATS["rbf_exact"] += x0 == 0
    return om, keep


def rbf_betas(btab, k, l):
    om, _ = rbf_weights(btab, l)
    N, t = btab["N"], btab["t"]
    out = []
    for p in range(k + 1):
        row = []
        for ch in range(3):
            acc = sum(om[n] * t[(p * N + n) * 3 + ch] for n in range(N) if om[n])
            assert abs(acc) <= (1 << 30) * (1 << 24)
            row.append(rshr(acc, 34))
        out.append(row)
    return out


def bil_coords(G, l):
    lx, ly, lz = l
    a = abs(lx) + abs(ly) + abs(lz)
    assert a >= 16384, l
    X = (lx + ly + a) * (G - 1) * (1 << 16) // (2 * a)
    Y = (ly - lx + a) * (G - 1) * (1 << 16) // (2 * a)
    assert 0 <= X <= (G - 1) << 16 and 0 <= Y <= (G - 1) << 16
    sx, sy = min(G - 2, X >> 16), min(G - 2, Y >> 16)
    fx, fy = X - (sx << 16), Y - (sy << 16)
    assert 0 <= fx <= 1 << 16 and 0 <= fy <= 1 << 16
    return sx, sy, fx, fy


def bil_betas(btab, k, l):
    G, N, t = btab["G"], btab["N"], btab["t"]
    sx, sy, fx, fy = bil_coords(G, l)
    E16 = 1 << 16
    w00 = rshr((E16 - fx) * (E16 - fy), 16)
    w10 = rshr(fx * (E16 - fy), 16)
    w01 = rshr((E16 - fx) * fy, 16)
    w11 = rshr(fx * fy, 16)
    nodes = [(w00, sx + G * sy), (w10, sx + 1 + G * sy), (w01, sx + G * (sy + 1)), (w11, sx + 1 + G * (sy + 1))]
    if fx in (0, E16) and fy in (0, E16):
        P4_STATS["bil_node"] += 1
    elif fx in (0, E16) or fy in (0, E16):
        P4_STATS["bil_edge"] += 1
    if fx == E16 or fy == E16:
        P4_STATS["bil_far"] += 1
    return [[rshr(sum(w * t[(p * N + n) * 3 + ch] for w, n in nodes), 20) for ch in range(3)]
            for p in range(k + 1)]


def p4_betas(md, btab, l):
    """analytic: [beta_j] (q16); sampled: [[beta(p, ch)] for p = 0..k]"""
    b, k = md["basis"], md["k"]
    if b == QUAD9:
        out = [4 * m for m in p3_monomials(l)]
    elif b == PTM6:
        lx, ly, _ = l
        out = [4 * m for m in (rshr(lx * lx, 14), rshr(ly * ly, 14), rshr(lx * ly, 14), lx, ly, 16384)]
    elif b == SH:
        out = [rshr(K * P, 14) for K, P in zip(SH_K, sh_P(l, k))]
    elif b == HSH:
        h = hsh_ints(l, md["min_lz"])
        if l[2] < md["min_lz"]:
            P4_STATS["hsh_minlz"] += 1
        out = [rshr(K * P, 14) for K, P in zip(HSH_K, hsh_P(h, k))]
    elif b == RBF:
        out = rbf_betas(btab, k, l)
    else:
        out = bil_betas(btab, k, l)
    flat = out if b not in SAMPLED else [v for row in out for v in row]
    assert all(abs(v) < B21 for v in flat), (b, flat)
    P4_STATS["beta_max"] = max([P4_STATS["beta_max"]] + [abs(v) for v in flat])
    return out


def p4_setup(md, qlin, btab, L):
    """section 16.8's per-light part: the betas, w, k, the shift e, W, K"""
    l, _ = norm_light(L)
    beta = p4_betas(md, btab, l)
    k, P, lay = md["k"], md["P"], md["layout"]
    if lay == LUM:
        chans = [(list(range(P)), {p: beta[p] for p in range(P)}, 0)]
    elif lay == RGB:
        chans = [(list(range(ch * k, ch * k + k)), {ch * k + j: beta[j] for j in range(k)}, 0)
                 for ch in range(3)]
    else:
        chans = [(list(range(P)), {p: beta[p + 1][ch] for p in range(P)}, beta[0][ch]) for ch in range(3)]
    ws, ks = [], []
    for planes, bch, mu in chans:
        w = {p: 255 * bch[p] * qlin[p][0] for p in planes}
        kk = 255 * (mu * (1 << 24) + sum(bch[p] * qlin[p][1] for p in planes))
        assert all(abs(v) < 1 << 56 for v in w.values()) and abs(kk) < 1 << 63
        P4_STATS["w_max"] = max([P4_STATS["w_max"]] + [abs(v) for v in w.values()])
        P4_STATS["k_max"] = max(P4_STATS["k_max"], abs(kk))
        ws.append(w)
        ks.append(kk)

    def passes(e):
        return all(abs(rshr(kk, e)) + 255 * sum(abs(rshr(v, e)) for v in w.values()) <= (1 << 31) - 1
                   for w, kk in zip(ws, ks))
    e = next((e for e in range(40) if passes(e)), None)
    assert e is not None, "no shift e <= 39 passes"
    P4_STATS["e_max"] = max(P4_STATS["e_max"], e)
    P4_STATS["e_min"] = min(P4_STATS["e_min"], e)
    F = 40 - e
    if F < 14:
        P4_STATS["f_lt_14"] += 1
    W = [{p: rshr(v, e) for p, v in w.items()} for w in ws]
    Kc = [rshr(kk, e) for kk in ks]
    return dict(l=l, beta=beta, chans=chans, w=ws, k=ks, e=e, F=F, W=W, K=Kc)


def p4_pixel(md, qlin, st, codes, chroma=None):
    """codes: the P LUMQ codes of the pixel; chroma: its 3 CHRM codes (LUM)"""
    F = st["F"]
    As = []
    for (planes, _, _), W, K in zip(st["chans"], st["W"], st["K"]):
        A = K
        assert i32ok(A)
        for p in planes:
            A += W[p] * codes[p]
            assert i32ok(A)     # every partial sum is a 32-bit value
        As.append(A)
    if md["layout"] != LUM:
        out = []
        for A in As:
            v = rshr(A, F)
            P4_STATS["out_clamp_lo"] += v < 0
            P4_STATS["out_clamp_hi"] += v > 255
            out.append(min(max(v, 0), 255))
        return tuple(out), As
    A = As[0]
    Y = rshr(A, F - 14) if F > 14 else (A if F == 14 else A * (1 << (14 - F)))
    if Y > 1 << 25:
        P4_STATS["lum_y_clamp"] += 1
    Y = min(max(Y, 0), 1 << 25)
    out = []
    P = md["P"]
    for ch in range(3):
        s, o = qlin[P + ch]
        Cr = s * chroma[ch] + o
        if Cr > 1 << 27:
            P4_STATS["lum_c_clamp"] += 1
        C = min(max(Cr, 0), 1 << 27)
        assert Y * C <= 1 << 52
        v = rshr(Y * C, 38)
        P4_STATS["out_clamp_hi"] += v > 255
        out.append(min(255, v))
    return tuple(out), As


def p4_image_inputs(md, planes, w, h):
    n = w * h
    lumq = planes[b"LUMQ"]
    ch = planes.get(b"CHRM")
    for px in range(n):
        yield px, [lumq[p * n + px] for p in range(md["P"])], \
            ([ch[c * n + px] for c in range(3)] if md["layout"] == LUM else None)


def relight_p4_int(cam, planes, md, qlin, btab, L):
    st = p4_setup(md, qlin, btab, L)
    w, h = cam["width"], cam["height"]
    out = bytearray(3 * w * h)
    for px, codes, chroma in p4_image_inputs(md, planes, w, h):
        rgb, _ = p4_pixel(md, qlin, st, codes, chroma)
        out[3 * px:3 * px + 3] = bytes(rgb)
    return bytes(out), st


def p4_float_basis(md, btab, L, l_int):
    """the real functions of section 16.5-16.7 at the light over its true
    length (sampled bases: float RBF weights over the samples the integer side
    keeps, float bilinear weights)"""
    ln = math.sqrt(sum(float(v) * float(v) for v in L))
    x, y, z = (v / ln for v in L)
    b, k = md["basis"], md["k"]
    if b == QUAD9:
        return [1.0, x, y, z, x * y, y * z, z * x, x * x - y * y, (3 * z * z - 1) / 2]
    if b == PTM6:
        return [x * x, y * y, x * y, x, y, 1.0]
    if b == SH:
        f = [1.0, x, z, y, x * y, x * z, 3 * z * z - 1, y * z, y * y - x * x]
        return [F * v for F, v in zip(SH_F, f)][:k]
    if b == HSH:
        c = max(z, md["min_lz"] / 16384.0)
        c = min(c, 1.0)
        ph = math.atan2(y, x) if (x or y) else 0.0
        sq = math.sqrt(max(0.0, c - c * c))
        d = 2 * c - 1
        p = c * c - c
        g = 5 * c * c - 5 * c + 1
        cp, sp = math.cos(ph), math.sin(ph)
        f = [1.0, cp * sq, d, sp * sq, math.cos(2 * ph) * p, cp * d * sq, 6 * c * c - 6 * c + 1, sp * d * sq,
             math.sin(2 * ph) * p, math.cos(3 * ph) * sq ** 3, math.cos(2 * ph) * d * p, cp * sq * g,
             20 * c ** 3 - 30 * c * c + 12 * c - 1, sp * sq * g, math.sin(2 * ph) * d * p, math.sin(3 * ph) * sq ** 3]
        return [F * v for F, v in zip(HSH_F, f)][:k]
    N, t = btab["N"], btab["t"]
    if b == RBF:
        _, keep = rbf_weights(btab, l_int)
        sig2 = 65536.0 / btab["K"]
        d2 = [((x - X / 16384) ** 2 + (y - Y / 16384) ** 2 + (z - Z / 16384) ** 2) for X, Y, Z in btab["samples"]]
        m0 = min(d2)
        wts = [math.exp(-(v - m0) / sig2) if kp else 0.0 for v, kp in zip(d2, keep)]
        S = sum(wts)
        wts = [v / S for v in wts]
    else:
        G = btab["G"]
        a = abs(x) + abs(y) + abs(z)
        X = (x + y + a) / (2 * a) * (G - 1)
        Y = (y - x + a) / (2 * a) * (G - 1)
        sx, sy = min(G - 2, int(X)), min(G - 2, int(Y))
        fx, fy = X - sx, Y - sy
        wts = [0.0] * N
        for wv, n in (((1 - fx) * (1 - fy), sx + G * sy), (fx * (1 - fy), sx + 1 + G * sy),
                      ((1 - fx) * fy, sx + G * (sy + 1)), (fx * fy, sx + 1 + G * (sy + 1))):
            wts[n] += wv
    return [[sum(wts[n] * t[(p * N + n) * 3 + ch] for n in range(N)) / 2.0 ** 20 for ch in range(3)]
            for p in range(k + 1)]


def relight_p4_float(cam, planes, md, qlin, btab, L):
    l_int, _ = norm_light(L)
    f = p4_float_basis(md, btab, L, l_int)
    k, P, lay = md["k"], md["P"], md["layout"]
    w, h = cam["width"], cam["height"]
    out = []
    for px, codes, chroma in p4_image_inputs(md, planes, w, h):
        a = [(s * c + o) / 2.0 ** 24 for (s, o), c in zip(qlin, codes)]
        if lay == LUM:
            Y = min(max(sum(fj * aj for fj, aj in zip(f, a)), 0.0), 2.0 ** 11 / 255)
            for ch in range(3):
                s, o = qlin[P + ch]
                C = min(max((s * chroma[ch] + o) / 2.0 ** 24, 0.0), 8.0)
                out.append(min(255, max(0, int(math.floor(255 * Y * C + 0.5)))))
        else:
            for ch in range(3):
                if lay == RGB:
                    v = sum(f[j] * a[ch * k + j] for j in range(k))
                else:
                    v = f[0][ch] + sum(f[p + 1][ch] * a[p] for p in range(P))
                out.append(min(255, max(0, int(math.floor(255 * v + 0.5)))))
    return out


def p4_worked_example():
    """spec 1.2 section 16.10, number for number"""
    md = dict(basis=HSH, k=9, layout=RGB, min_lz=655, P=27)
    assert norm_light((0, 0, 1))[0] == (0, 0, 16384)
    h = hsh_ints((0, 0, 16384), 655)
    assert (h["c"], h["q"], h["s"], h["p"], h["d"], h["ux"], h["uy"], h["g"]) == \
        (16384, 0, 0, 0, 16384, 16384, 0, 16384), h
    assert hsh_P(h, 9) == [16384, 0, 16384, 0, 0, 0, 16384, 0, 0]
    qlin = [(65793, 0)] * 27
    assert round((1 << 24) / 255) == 65793
    st = p4_setup(md, qlin, None, (0, 0, 1))
    assert st["beta"] == [26145, 0, 45285, 0, 0, 0, 58462, 0, 0], st["beta"]
    wR = [st["w"][0][p] for p in (0, 2, 6)]
    assert wR == [438640286175, 759756181275, 980829543330], wR
    assert st["K"] == [0, 0, 0]
    assert st["e"] == 18 and st["F"] == 22, st["e"]
    WR = [st["W"][0][p] for p in (0, 2, 6)]
    assert WR == [1673280, 2898240, 3741568], WR
    assert 255 * sum(WR) == 2119837440
    assert 255 * sum(rshr(v, 17) for v in wR) == 4239674880
    codes = [0] * 27
    codes[0], codes[2], codes[6] = 255, 128, 64
    for j in (1, 3, 4, 5, 7, 8):    # "the other six do not matter for this light"
        codes[j] = 200 + j
    rgb, As = p4_pixel(md, qlin, st, codes)
    assert As[0] == 1037121472 and rgb[0] == 247, (As, rgb)
    exact = Fraction(255 * (26145 * 255 + 45285 * 128 + 58462 * 64) * 65793, 1 << 40)
    assert abs(float(exact) - 247.27) < 0.005, float(exact)
    return codes


def p4_bound_checks():
    """numerical checks of the bounds section 16 claims; returns a report"""
    rep = {}
    # K_j = round(factor * 2^16)
    rep["sh_K"] = [(j, K, round(F * 65536)) for j, (K, F) in enumerate(zip(SH_K, SH_F)) if K != round(F * 65536)]
    rep["hsh_K"] = [(j, K, round(F * 65536)) for j, (K, F) in enumerate(zip(HSH_K, HSH_F)) if K != round(F * 65536)]
    # T[h] = round(2^30 exp(-h/8))
    rep["T"] = [h for h in range(64) if RBF_T[h] != round(Q30 * math.exp(-h / 8))]
    # E(u) against exp(-u/2^16) over every u in [0, 2^19)
    worst, wu = 0.0, 0
    for u in range(1 << 19):
        d = abs(rbf_E(u) / Q30 - math.exp(-u / 65536.0))
        if d > worst:
            worst, wu = d, u
    rep["E_err"] = (worst, wu)
    # analytic betas over a dense set of normalised lights, every min_lz
    lights = set()
    for i in range(-64, 65):
        for j in range(-64, 65):
            for zs in (1, -1):
                x, y = i * 256, j * 256
                r = x * x + y * y
                if r <= 1 << 28:
                    lights.add((x, y, zs * math.isqrt((1 << 28) - r)))
    for v in range(0, 200):         # near the axes (rounding of the normalisation)
        for L in ((1 << 24, v, 0), (1 << 24, v, v), (v, 1 << 24, -v), (v, -v, 1 << 24), (-v, v, -(1 << 24))):
            lights.add(norm_light(L)[0])
    bmax = {}
    for l in lights:
        for b, k in ((QUAD9, 9), (PTM6, 6), (SH, 9)):
            bmax[b] = max(bmax.get(b, 0), max(abs(v) for v in p4_betas(dict(basis=b, k=k, min_lz=0), None, l)))
        for mz in (0, 655, 8192, 16384):
            bb = p4_betas(dict(basis=HSH, k=16, min_lz=mz), None, l)
            bmax[HSH] = max(bmax.get(HSH, 0), max(abs(v) for v in bb))
    rep["beta_max"] = {BASIS_NAME[b]: v for b, v in bmax.items()}
    rep["ux_max"] = P4_STATS["ux_max"]
    # the worst case of section 16.8 at the bounds: |beta| < 2^21, Q3, B4, P = 48
    bw = B21 - 1
    wmax = 255 * bw * (1 << 27)
    kmax = 255 * (bw * (1 << 24) + 48 * bw * (1 << 28))
    rep["w_bound"] = wmax < 1 << 56
    rep["k_bound"] = kmax < 1 << 63
    rep["e39_worst"] = abs(rshr(kmax, 39)) + 255 * 48 * rshr(wmax, 39)
    rep["e39_ok"] = rep["e39_worst"] <= (1 << 31) - 1
    # sampled betas at the bounds: |sum of weights * t| with t = 2^24
    rep["bil_wsum_max"] = max(sum(rshr(a * b, 16) for a, b in (((1 << 16) - fx, (1 << 16) - fy), (fx, (1 << 16) - fy),
                                                               ((1 << 16) - fx, fy), (fx, fy)))
                              for fx in range(0, 1 << 16, 97) for fy in range(0, 1 << 16, 89))
    rep["bil_beta_max"] = rshr(rep["bil_wsum_max"] * (1 << 24), 20)
    # LUM: Y <= 2^25 and C <= 2^27: the product reaches 2^52 (the text says < 2^52)
    rep["lum_YC_max"] = (1 << 25) * (1 << 27)
    # BILINEAR: a >= 16384 for every normalised light
    rep["bil_a_min"] = min(abs(x) + abs(y) + abs(z) for x, y, z in lights)
    for l in lights:                # 0 <= X, Y <= (G - 1) 2^16 and 0 <= fx, fy <= 2^16 (asserted inside)
        for G in (2, 5, 64):
            bil_coords(G, l)
    rep["bil_lights"] = len(lights)
    return rep


# spec section 15.6, the worked example, number for number
EX_LIGHT = (20000, 10000, 50000)
EX_QUAN = list(zip([40000, 30000, 30000, 40000, 20000, 20000, 20000, 20000, 30000],
                   [10, 128, 128, 100, 128, 128, 128, 128, 128]))
EX_CODES = [200, 150, 140, 180, 130, 120, 135, 126, 160]
EX_CHROMA = (200, 180, 160)
EX_BITS = {0: 1, 1: 0, 2: 1}
OCTA_DIRS = [(16384, 0, 0), (0, 16384, 0), (0, 0, 16384), (-16384, 0, 0), (0, -16384, 0), (0, 0, -16384)]
OCTA_TRIS = [(0, 1, 2), (1, 3, 2), (3, 4, 2), (4, 0, 2), (1, 0, 5), (3, 1, 5), (4, 3, 5), (0, 4, 5)]


def worked_example():
    """reproduce spec section 15.6 and assert every number it gives"""
    vdir = dict(dirs=OCTA_DIRS, tris=OCTA_TRIS)
    for t in OCTA_TRIS:
        assert det3(*(OCTA_DIRS[e] for e in t)) > 0          # V4
    for s, b in EX_QUAN:
        assert s * (255 + abs(b)) <= 1 << 27                  # Q1
    assert 40000 * 265 <= 1 << 27
    st = p3_setup(EX_QUAN, vdir, EX_LIGHT)
    assert st["l"] == (5983, 2991, 14956), st["l"]
    assert st["m"] == [16384, 5983, 2991, 14956, 1092, 2730, 5462, 1639, 12287], st["m"]
    assert st["W"] == [40000, 10955, 5477, 36514, 1333, 3333, 6667, 2001, 22498], st["W"]
    assert st["vt"]["tri"] == (0, 1, 2)
    assert st["vt"]["d"] == (5983 << 28, 2991 << 28, 14956 << 28)
    assert st["vt"]["omega"] == (4096, 2047, 10241), st["vt"]["omega"]
    r = p3_pixel(st, EX_QUAN, EX_CODES, (200, 150), lambda e: EX_BITS[e], EX_CHROMA)
    assert r["L"] == 11566459 and r["Y"] == 11295, r
    assert oct_decode(200, 150) == (145, 45, 65) and r["h"] == 1974270 and r["H"] == 1
    assert r["V"] == 14337 and r["Yp"] == 9884 and r["rgb"] == (121, 109, 97), r
    r2 = p3_pixel(st, EX_QUAN, EX_CODES, (20, 10), lambda e: EX_BITS[e], EX_CHROMA)
    assert r2["n"] == (-20, -40, -195) and r2["h"] == -3155720 and r2["rgb"] == (0, 0, 0), r2
    modl = bytes([1, 9, 1, 1]) + bytes(12)
    assert modl.hex(" ") == "01 09 01 01 00 00 00 00 00 00 00 00 00 00 00 00"
    assert struct.pack("<IhH", 40000, 10, 0).hex(" ") == "40 9c 00 00 0a 00 00 00"
    return True


MAXDIFF = [0]

# ---------------------------------------------------------------------------
# geometry and content
# ---------------------------------------------------------------------------

def rot_from_quat(a, b, c, d):
    n = a * a + b * b + c * c + d * d
    M = [[a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
         [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
         [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d]]
    return [[Fraction(v, n) for v in row] for row in M]


def matvec(M, v):
    return [sum(M[i][j] * v[j] for j in range(3)) for i in range(3)]


def fnorm(v):
    l = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return [x / l for x in v]


def fcross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def fdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def camera_frame(p):
    z = fnorm(p)
    up = [0.0, 0.0, 1.0] if abs(z[2]) < 0.9 else [0.0, 1.0, 0.0]
    x = fnorm(fcross(up, z))
    y = fcross(z, x)
    return x, y, z


def oriented(tris, pts):
    out = []
    for a, b, c in tris:
        pa, pb, pc = pts[a], pts[b], pts[c]
        nrm = fcross([pb[i] - pa[i] for i in range(3)], [pc[i] - pa[i] for i in range(3)])
        out.append((a, b, c) if fdot(nrm, pa) > 0 else (a, c, b))
    return out


ROT = rot_from_quat(1, 2, 3, 4)


def octahedron():
    base = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    pts = [[float(v) for v in matvec(ROT, b)] for b in base]
    tris = []
    for xi in (0, 1):
        for yi in (2, 3):
            for zi in (4, 5):
                tris.append((xi, yi, zi))
    return pts, oriented(tris, pts)


def tetrahedron():
    base = [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]
    pts = [fnorm([float(v) for v in matvec(ROT, b)]) for b in base]
    tris = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
    return pts, oriented(tris, pts)


def triangle_ring():
    pts = [fnorm([float(v) for v in matvec(ROT, b)])
           for b in ([2, 0, 0], [-1, Fraction(17, 10), 0], [-1, Fraction(-17, 10), 0])]
    return pts, oriented([(0, 1, 2), (0, 2, 1)], pts)


def is_background_geom(i, j, w, h, extent):
    """r^2 >= 1 of spec section 8.2, decided exactly in integers:
    u = e*s, s = (2i+1-w)/w, t = (h-2j-1)/h, e = extent/65536."""
    sn, tn = 2 * i + 1 - w, h - 2 * j - 1
    return extent * extent * (sn * sn * h * h + tn * tn * w * w) >= (1 << 32) * w * w * h * h


def q30(v):
    return [int(round(x * Q30)) for x in v]


def q14(v):
    return [int(round(x * 16384)) for x in v]


def rand_scales(rng):
    fs, fb = [], []
    for k in range(6):
        if k < 5:
            b = rng.range(96, 160)
            s = rng.range(60000, 140000)
        else:
            b = rng.range(-24, 24)
            s = rng.range(50000, 70000)
        assert s * (255 + abs(b)) <= 1 << 27
        fs.append(s)
        fb.append(b)
    return fs, fb


EXTREME_F = ([524288, 4064, 262144, 526344, 1, 524288], [-1, -32768, 257, 0, 32767, 1])
EXTREME_B = ([4064, 524288, 1, 262144, 526344, 524288], [32767, 1, -32768, -257, 0, -1])


def make_planes(rng, w, h, bg, has_back, depth, nonzero_bg=False, smooth=False):
    n = w * h
    lumf, lumb, chrm = bytearray(6 * n), bytearray(6 * n), bytearray(3 * n)
    for p in range(n):
        if bg[p] and not nonzero_bg:
            continue
        for k in range(6):
            if smooth:
                i, j = p % w, p // w
                lumf[k * n + p] = (60 + 11 * k + 9 * i + 5 * j + rng.range(0, 3)) & 0xFF
                lumb[k * n + p] = (200 - 13 * k - 7 * i + 3 * j + rng.range(0, 3)) & 0xFF
            else:
                lumf[k * n + p] = rng.byte()
                lumb[k * n + p] = rng.byte()
        for c in range(3):
            chrm[c * n + p] = rng.range(40, 255)
    planes = {b"LUMF": bytes(lumf), b"CHRM": bytes(chrm)}
    if has_back:
        planes[b"LUMB"] = bytes(lumb)
    if depth is not None:
        planes[b"DPTH"] = b"".join(struct.pack("<H", d) for d in depth)
    return planes


def ptm2d_model(w, h, seed, lights=(), extreme=False, meta=None, cf=(0, 0)):
    rng = XorShift32(seed)
    fs, fb = EXTREME_F if extreme else rand_scales(rng)
    cam = dict(width=w, height=h, projection=PLANAR, extent=65536, pos=[0, 0, 0],
               ax=[Q30, 0, 0], ay=[0, Q30, 0], az=[0, 0, Q30], near=0, far=0,
               fs=list(fs), bs=[0] * 6, fb=list(fb), bb=[0] * 6)
    cam["planes"] = make_planes(rng, w, h, [False] * (w * h), False, None)
    return dict(profile=PTM_2D, flags=0, tau=0, lights=list(lights), tris=None,
                meta=meta, cams=[cam], cf=cf)


OBJ_R = 1.5
RADIUS = 2.0


def lf_model(shape, sizes, seed, flags=HAS_BACK | HAS_DEPTH, tau=4096, lights=None,
             extents=None, cf=(0, 0), extreme_cams=(), nonzero_bg_cams=(), smooth=False,
             perturb_cams=()):
    rng = XorShift32(seed)
    pts, tris = shape()
    cams = []
    for ci, p in enumerate(pts):
        w, h = sizes[ci % len(sizes)]
        extent = extents[ci % len(extents)] if extents else 65536
        x, y, z = camera_frame(p)
        pos = [int(round(v * RADIUS * 65536)) for v in z]
        ax, ay, az = q30(x), q30(y), q30(z)
        if ci in perturb_cams:
            # stretch x by 2^-12 and tilt y towards z by 2^-12: still inside the C3 tolerance
            ax = [v + (v >> 12) for v in ax]
            ay = [a + (b >> 12) for a, b in zip(ay, az)]
        near = int(round((RADIUS - OBJ_R) * 65536))
        far = int(round((RADIUS + OBJ_R) * 65536))
        if ci in extreme_cams:
            fs, fb = EXTREME_F
            bs, bb = EXTREME_B
        else:
            fs, fb = rand_scales(rng)
            bs, bb = rand_scales(rng)
        if not flags & HAS_BACK:
            bs, bb = [0] * 6, [0] * 6
        cam = dict(width=w, height=h, projection=PARABOLIC, extent=extent, pos=pos,
                   ax=ax, ay=ay, az=az, near=near, far=far, fs=list(fs), bs=list(bs),
                   fb=list(fb), bb=list(bb))
        assert frame_c3(cam), ci
        # depth by casting the pixel rays at a sphere of radius OBJ_R at the origin
        e = extent / 65536.0
        C = [v / 65536.0 for v in pos]
        X = [v / Q30 for v in ax]
        Y = [v / Q30 for v in ay]
        Z = [v / Q30 for v in az]
        depth, bg = [], []
        for j in range(h):
            for i in range(w):
                if is_background_geom(i, j, w, h, extent):
                    depth.append(0xFFFF)
                    bg.append(True)
                    continue
                s = 2 * (i + 0.5) / w - 1
                t = 1 - 2 * (j + 0.5) / h
                u, v = e * s, e * t
                r2 = u * u + v * v
                d = [2 * u / (1 + r2), 2 * v / (1 + r2), -(1 - r2) / (1 + r2)]
                dw = [d[0] * X[k] + d[1] * Y[k] + d[2] * Z[k] for k in range(3)]
                b = fdot(C, dw)
                cc = fdot(C, C) - OBJ_R * OBJ_R
                disc = b * b - cc
                if disc < 0:
                    depth.append(0xFFFF)
                    bg.append(True)
                    continue
                tt = -b - math.sqrt(disc)
                code = int(round((tt - (near / 65536.0)) / ((far - near) / 65536.0) * 65534))
                depth.append(min(65534, max(0, code)))
                bg.append(False)
        assert not all(bg), "camera %d sees no object" % ci
        cam["planes"] = make_planes(rng, w, h, bg, flags & HAS_BACK, depth,
                                    nonzero_bg=ci in nonzero_bg_cams, smooth=smooth)
        cam["bgmask"] = bg
        cams.append(cam)
    if lights is None:
        lights = default_lights(flags)
    return dict(profile=LIGHT_FIELD, flags=flags, tau=tau, lights=lights, tris=tris,
                meta=None, cams=cams, cf=cf)


def default_lights(flags):
    dirs = [(0, 0, 1), (1, 0, 2), (0, 1, 2), (-1, 0, 2), (0, -1, 2), (2, 2, 1), (-3, 1, 1),
            (1, -3, 1), (1, 0, 0), (0, 1, -1), (-1, 1, -2), (0, 0, -1)]
    out = []
    for d in dirs:
        v = q14(fnorm([float(x) for x in d]))
        if not flags & HAS_BACK:
            if v[2] < 0:
                continue
            use = 1
        else:
            use = 1 if v[2] > 0 else (2 if v[2] < 0 else 3)
        out.append((v[0], v[1], v[2], use))
    # a legal near-tolerance light: |v|^2 - 2^28 = 229425 <= 2^18
    out.append((16391, 0, 0, 3 if flags & HAS_BACK else 1))
    return out

# ---------------------------------------------------------------------------
# relight light sets for the .expect files
# ---------------------------------------------------------------------------

def find_lz(target, xmax=3000):
    """smallest-magnitude (x, 0, z), x > 0, whose normalised lz equals target exactly"""
    sgn = 1 if target >= 0 else -1
    for x in range(1, xmax):
        for z in range(1, 4 * xmax):
            (lx, ly, lz), _ = norm_light((x, 0, sgn * z))
            if lz == target:
                return (x, 0, sgn * z)
            if abs(lz) > abs(target):
                break
    raise AssertionError("no light for lz=%d" % target)


E20 = 1 << 20
# spec section 9.1: a small light and the same direction scaled by 2^20 give
# the same normalised light, so the same relit bytes
SCALE_PAIRS = [((1, 1, 0), (E20, E20, 0)),
               ((1, 1, 1), (E20, E20, E20)),
               ((-7, 3, 2), (-7 * E20, 3 * E20, 2 * E20))]


def relight_lights(tau, flags):
    E24 = 1 << 24
    L = [(0, 0, 65536),                 # straight on
         (65536, 0, 1),                 # grazing, just in front
         (0, -65536, 0),                # grazing, lz = 0 exactly
         (1000, -2000, -60000),         # strictly back
         (3, 4, 12),                    # small, non-normalised (scaled up by 2^20)
         (1000000, -2000000, 500000),   # non-normalised
         (E24, -E24, E24),              # edge values
         (-E24, E24, -E24),
         (E24, 0, -1)]                  # lz rounds to 0 from below
    for small, big in SCALE_PAIRS:
        L += [small, big]
    L.append((-40000, 30000, 20000))
    if flags & HAS_BACK and tau > 0:
        L += [(65536, 0, 4 * tau),          # inside the band
              (65536, -30000, -3 * tau),    # inside the band, negative
              find_lz(tau), find_lz(-tau)]  # exactly on the band edges
        if tau > 1:
            L.append(find_lz(tau - 1))
    seen, out = set(), []
    for l in L:
        if l not in seen:
            seen.add(l)
            out.append(l)
    return out


def relight_subset(tau, flags):
    """the lights for cameras that do not get the full set: straight on,
    back, non-normalised, and inside the blend band when there is one"""
    L = [(0, 0, 65536), (1000, -2000, -60000), (1000000, -2000000, 500000)]
    if flags & HAS_BACK and tau > 0:
        L.append((65536, 0, 4 * tau))
    return L

# ---------------------------------------------------------------------------
# valid vectors
# ---------------------------------------------------------------------------

def meta_entries():
    kv = [(b"Zeta", b"upper-case keys sort first"), (b"author", b"ptlf conformance"),
          (b"date", b"2026-12-13"), (b"object", b"\xc3\xa9toile (UTF-8 value)"),
          (b"producer", b"tests/conformance/gen_vectors.py"), (b"units", b"mm"),
          (b"x-a", b""), (b"x-ab", b"prefix sorts after x-a")]
    keys = [k for k, _ in kv]
    assert keys == sorted(keys)
    return kv


def v_ptm2d_minimal():
    m = ptm2d_model(2, 1, 0x1001)
    m["subset_only"] = True
    return m, "PTM_2D 2x1 raw, no lights: the annotated example of spec section 12 (file_size 582)"


def v_ptm2d_raw_lights():
    lights = [(0, 0, 16384, 1), (11585, 0, 11585, 1), (0, -11585, 11585, 1),
              (-9459, 9459, 9459, 1), (16384, 0, 0, 1)]
    m = ptm2d_model(8, 6, 0x1002, lights=lights, extreme=True)
    return m, "PTM_2D 8x6 raw, 5 lights (use 1), extreme legal scales/biases (C5 bound, bias -32768/32767)"


def v_ptm2d_zstd():
    m = ptm2d_model(8, 6, 0x1003, lights=[(0, 0, 16384, 1)], cf=(1, 0))
    m["subset_only"] = True
    return m, "PTM_2D 8x6, LUMF and CHRM zstd"


def v_ptm2d_meta():
    m = ptm2d_model(4, 3, 0x1004, lights=[(0, 0, 16384, 1), (0, 16384, 0, 1)], meta=meta_entries())
    m["subset_only"] = True
    return m, "PTM_2D 4x3 raw with META: 8 sorted keys (upper-case first, prefix, empty value, UTF-8)"


def v_lf_octa_raw():
    m = lf_model(octahedron, [(3, 3)], 0x2001, tau=4096,
                 extents=[65536, 16384, 45000, 30000, 65536, 40000])
    return m, "LIGHT_FIELD octahedron 6 cams 3x3, HAS_BACK|HAS_DEPTH, raw, tau 4096, 13 lights use 1/2/3, TOPO 8"


def v_lf_rowdelta_raw():
    m = lf_model(tetrahedron, [(5, 3)], 0x2003, tau=2048, extents=[40000], cf=(0, 1), smooth=True)
    return m, "LIGHT_FIELD tetrahedron 4 cams 5x3, every plane ROW_DELTA, RAW"


def v_lf_rowdelta_zstd():
    m = lf_model(tetrahedron, [(5, 3)], 0x2004, tau=2048, extents=[40000], cf=(1, 1), smooth=True)
    m["cams"][1]["cf"] = {b"LUMF": (0, 0), b"CHRM": (1, 0), b"DPTH": (0, 1)}
    m["subset_only"] = True
    return m, "tetrahedron, ROW_DELTA+zstd planes, camera 1 mixing RAW/NONE, ZSTD/NONE, RAW/ROW_DELTA"


def v_lf_noback():
    m = lf_model(tetrahedron, [(4, 3)], 0x2005, flags=HAS_DEPTH, tau=0, extents=[45000, 20000])
    return m, "LIGHT_FIELD without HAS_BACK (no LUMB, back scales 0), tau 0: back lights use the front set"


def v_lf_ancillary():
    m = lf_model(tetrahedron, [(3, 2)], 0x2006, tau=1000, extents=[30000])
    m["ganc"] = [(b"xtra", b"global ancillary chunk, RAW", 0, 0)]
    c0 = m["cams"][0]
    c0["anc"] = [(b"zaaa", b"numerically first (0x6161617a)", 0, 0),
                 (b"abcz", b"numerically second (0x7a636261)", 0, 0)]
    m["cams"][1]["anc"] = [(b"nul0", b"", 1, 1)]   # ZSTD/ROW_DELTA, raw_length 0 (a 9-byte frame)
    m["cams"][2]["anc"] = [(b"xtra", bytes(range(60)) * 4, 1, 0),          # zstd ancillary
                           (b"ydlt", bytes((7 * i) & 0xFF for i in range(12)), 0, 1)]  # ROW_DELTA, 12 = 4*width
    m["subset_only"] = True
    return m, ("ancillary chunks to skip: global 'xtra'; camera 0 'zaaa' then 'abcz' (numeric, not "
               "lexicographic order); camera 1 ZSTD/ROW_DELTA 'nul0' of raw_length 0; camera 2 zstd 'xtra' "
               "and ROW_DELTA 'ydlt'")


def v_version_1_3():
    m = lf_model(triangle_ring, [(2, 2)], 0x2007, tau=500, extents=[40000])
    m["vmin"] = 3
    m["cams"][1]["anc"] = [(b"nvel", b"a chunk type a later minor version might define", 0, 0)]
    return m, "version 1.3 (must be accepted), 3 cameras (minimum), T = 2 closed ring, ancillary 'nvel'"


def v_lf_mixed():
    m = lf_model(tetrahedron, [(2, 1), (3, 5), (8, 6), (7, 2)], 0x2008, tau=3000,
                 extents=[30000, 16384, 65536, 1], extreme_cams=(1,), nonzero_bg_cams=(2,),
                 perturb_cams=(3,))
    m["full_cams"] = (1,)   # only the camera with extreme scales gets every light
    return m, ("cameras 2x1, 3x5, 8x6, 7x2, extents 30000/16384/65536/1; camera 1 extreme C5 values; "
               "camera 2 non-zero codes in background pixels; camera 3 frame near the C3 tolerance")


def v_lf_blend():
    m = lf_model(tetrahedron, [(4, 4)], 0x2009, tau=12000, extents=[50000])
    return m, "tau_q14 12000 (wide blend band); relights inside the band and on its edges"


def v_zstd_frames():
    # camera 1 is 8x6 so that its LUMF (288 bytes) can use the 2-byte FCS field
    m = lf_model(tetrahedron, [(4, 3), (8, 6)], 0x200A, tau=4096, extents=[65536, 35000], cf=(1, 0))
    notes = []
    c = m["cams"]
    # camera 0: LUMF with content checksum; LUMB dictionary id field present but 0;
    # CHRM FCS in the 8-byte field; DPTH non-single-segment, window 2^23 exactly
    def reframe(cam, t, **kw):
        raw = cam["planes"][t]
        f = zstd_parse(zstd_compress(raw, 19, check=kw.pop("check", False)))
        fr = zstd_frame(f["block_bytes"], len(raw), checksum_bytes=f["checksum_bytes"], **kw)
        zstd_assert_legal(fr, len(raw))
        assert zstd_decompress(fr) == raw
        cam.setdefault("frames", {})[t] = fr
    reframe(c[0], b"LUMF", check=True)
    reframe(c[0], b"LUMB", dictid=0, did_size=1)
    reframe(c[0], b"CHRM", fcs_size=8)
    reframe(c[0], b"DPTH", single=False, wdesc=0x68, fcs_size=4)   # 0x68: 2^23
    # camera 1: LUMF FCS in the 2-byte form (value - 256); LUMB dict id 4-byte field 0;
    # CHRM hand-made frame of raw + RLE blocks; DPTH window 1 KiB (smallest) non-single-segment
    reframe(c[1], b"LUMF", fcs_size=2)
    reframe(c[1], b"LUMB", dictid=0, did_size=4, check=True)
    raw = c[1]["planes"][b"CHRM"]
    blocks = zblock(0, raw[:50], False) + zblock(1, raw[50:51], False, rle_size=1) + \
        zblock(0, raw[51:], True)
    fr = zstd_frame(blocks, len(raw))
    zstd_assert_legal(fr, len(raw))
    assert zstd_decompress(fr) == raw
    c[1].setdefault("frames", {})[b"CHRM"] = fr
    reframe(c[1], b"DPTH", single=False, wdesc=0x00, fcs_size=4)
    assert len(c[1]["planes"][b"DPTH"]) <= 1024
    # camera 2: LUMF with the Frame_Header_Descriptor unused bit (bit 4) set
    reframe(c[2], b"LUMF", unused_bit=True)
    m["subset_only"] = True
    return m, ("zstd frame variants that are legal: checksum, Dictionary_ID field = 0 (1 and 4 bytes), "
               "8- and 2-byte FCS fields, non-single-segment window 2^23 and 1 KiB, raw+RLE blocks, "
               "FHD unused bit set (camera 2 LUMF)")


def big_ptm2d(seed):
    """PTM_2D 3x7282: a LUMF plane of 131076 bytes (4 more than 128 KiB) and a
    CHRM plane of 65538; the codes follow a pattern (cheap to store in git)"""
    w, h = 3, 7282
    m = ptm2d_model(1, 1, seed, lights=[(0, 0, 16384, 1)], cf=(1, 0))
    c = m["cams"][0]
    c["width"], c["height"] = w, h
    n = w * h
    lumf = bytearray(6 * n)
    chrm = bytearray(3 * n)
    for p in range(n):
        i, j = p % w, p // w
        for k in range(6):
            lumf[k * n + p] = (96 + 23 * k + 37 * i + (5 * j) % 61 + (j // 61) % 7) & 0xFF
        for k in range(3):
            chrm[k * n + p] = 40 + (11 * k + 29 * i + (3 * j) % 150) % 200
    c["planes"] = {b"LUMF": bytes(lumf), b"CHRM": bytes(chrm)}
    assert len(lumf) == 131076 and len(chrm) == 65538
    return m


def blocks_at_1k_limits(n):
    """content and blocks of n bytes for a 1 KiB window (Block_Maximum_Size
    1024), each block kind at its limit: a compressed block decoding to one
    byte more than its Block_Size (RLE literals of 4, Block_Size 3), a raw
    block of 1024, an RLE block of 1024, a compressed block decoding to 1024
    (RLE literals, Block_Size 4), then RLE blocks of 1024 and a shorter last
    one"""
    content, blocks = bytearray(), bytearray()

    def put(b, data):
        blocks.extend(b)
        content.extend(data)
    put(literals_only_block(rle_literals(77, 4), False), bytes([77]) * 4)
    raw = bytes(40 + (7 * i) % 200 for i in range(1024))
    put(zblock(0, raw, False), raw)
    put(zblock(1, bytes([150]), False, rle_size=1024), bytes([150]) * 1024)
    put(literals_only_block(rle_literals(201, 1024), False), bytes([201]) * 1024)
    k = 0
    while len(content) < n:
        size = min(1024, n - len(content))
        v = 40 + (37 * k) % 200
        put(zblock(1, bytes([v]), len(content) + size == n, rle_size=size), bytes([v]) * size)
        k += 1
    return bytes(content), bytes(blocks)


def v_zstd_block_limits():
    m = big_ptm2d(0x100E)
    c = m["cams"][0]
    lumf = c["planes"][b"LUMF"]
    # LUMF: single-segment, Window_Size = 131076, Block_Maximum_Size 131072:
    # a raw block of exactly 131072 bytes, then one of 4
    fr = zstd_frame(zblock(0, lumf[:131072], False) + zblock(0, lumf[131072:], True), len(lumf),
                    fcs_size=4)
    # CHRM: 1 KiB window (Window_Descriptor 0x00), every block at a limit, checksum
    chrm, blocks = blocks_at_1k_limits(len(c["planes"][b"CHRM"]))
    c["planes"][b"CHRM"] = chrm
    fc = zstd_frame(blocks, len(chrm), single=False, wdesc=0x00, fcs_size=4,
                    checksum_bytes=struct.pack("<I", xxh64(chrm) & 0xFFFFFFFF))
    for f, raw in ((fr, lumf), (fc, chrm)):
        zstd_assert_legal(f, len(raw))
        assert zstd_decompress(f) == raw
    c["frames"] = {b"LUMF": fr, b"CHRM": fc}
    m["subset_only"] = True
    return m, ("zstd blocks at their size limits (spec 1.0.1 section 7): PTM_2D 3x7282; LUMF single-segment "
               "(window 131076) with a raw block of exactly 131072 bytes (Block_Maximum_Size = 128 KiB) and one "
               "of 4; CHRM in a 1 KiB window: raw and RLE blocks of exactly 1024, a compressed block decoding "
               "to 1024 and one decoding to Block_Size + 1, content checksum")


def frame_not_smaller(raw):
    """a frame for the P25 LUMF content: a compressed block of a raw literals
    section of 400 bytes and 0 sequences (Block_Size 403 for 400 bytes), then
    an RLE block of 1100 (until spec 1.0.1's answer to Q22 the invalid vector
    r29_compressed_block_not_smaller; same bytes)"""
    assert len(raw) == 1500 and raw[400:] == bytes([0x80]) * 1100
    return zstd_frame(literals_only_block(raw_literals(raw[:400]), False) +
                      zblock(1, b"\x80", True, rle_size=1100), 1500)


def frame_equal_size(raw):
    """a frame for the P25 LUMF content: a raw block of 400, a compressed
    block of Block_Size 3 decoding to 3 bytes (RLE literals, 0 sequences),
    an RLE block of 1097 (formerly r29_compressed_block_equal_size; same
    bytes)"""
    assert len(raw) == 1500 and raw[400:] == bytes([0x80]) * 1100
    return zstd_frame(zblock(0, raw[:400], False) + literals_only_block(rle_literals(0x80, 3), False) +
                      zblock(1, b"\x80", True, rle_size=1097), 1500)


def v_zstd_compressed_not_smaller():
    # spec 1.0.1 section 7: "A compressed block need not be smaller than its
    # content" (RFC 8878 erratum 5786)
    m = lf_model(triangle_ring, [(25, 10)], 0x100F, tau=4096, cf=(1, 0))
    c = m["cams"]
    p25 = base("P25")["cams"][0]["planes"][b"LUMF"]
    frames = []
    # camera 0: LUMF and LUMB hold the P25 content (non-zero codes in background pixels)
    c[0]["planes"][b"LUMF"] = p25
    c[0]["planes"][b"LUMB"] = p25
    frames.append((0, b"LUMF", frame_not_smaller(p25)))
    frames.append((0, b"LUMB", frame_equal_size(p25)))
    # camera 1 LUMF: raw block of 750, an empty compressed block (Block_Size 2:
    # a raw literals section of 0 bytes, 0 sequences), raw block of 750
    raw = c[1]["planes"][b"LUMF"]
    frames.append((1, b"LUMF", zstd_frame(zblock(0, raw[:750], False) +
                                          literals_only_block(raw_literals(b""), False) +
                                          zblock(0, raw[750:], True), len(raw))))
    # camera 2 LUMF (single-segment: Block_Maximum_Size = content size 1500):
    # a compressed block of raw literals of 1497 bytes, Block_Size 1500 =
    # Block_Maximum_Size (only 131072 is refused), then a raw block of 3,
    # content checksum
    raw = c[2]["planes"][b"LUMF"]
    blk = literals_only_block(raw_literals(raw[:1497]), False)
    assert len(blk) == 3 + 1500 == 3 + len(raw)
    frames.append((2, b"LUMF", zstd_frame(blk + zblock(0, raw[1497:], True), len(raw),
                                          checksum_bytes=struct.pack("<I", xxh64(raw) & 0xFFFFFFFF))))
    for ci, t, fr in frames:
        raw = c[ci]["planes"][t]
        zstd_assert_legal(fr, len(raw))
        assert zstd_decompress(fr) == raw
        f = zstd_parse(fr)
        assert any(bt == 2 and bs >= zstd_prefix_length(fr, f, k) - (
            zstd_prefix_length(fr, f, k - 1) if k else 0) for k, (bt, bs, _) in enumerate(f["blocks"]))
        c[ci].setdefault("frames", {})[t] = fr
    m["subset_only"] = True
    return m, ("compressed blocks not smaller than their content are valid (spec 1.0.1 section 7, RFC 8878 "
               "erratum 5786): LIGHT_FIELD ring of 3 cameras 25x10; camera 0 LUMF a compressed block of "
               "Block_Size 403 decoding to 400, LUMB one of Block_Size 3 decoding to 3 (the frames of the "
               "former r29_compressed_block_not_smaller and r29_compressed_block_equal_size); camera 1 LUMF "
               "an empty compressed block (Block_Size 2) between two raw blocks; camera 2 LUMF (single-segment, "
               "content size 1500) a compressed block of Block_Size 1500 = Block_Maximum_Size decoding to "
               "1497, then a raw block of 3, content checksum")


# ---------------------------------------------------------------------------
# profile 3 (spec 1.1 section 15) content
# ---------------------------------------------------------------------------

def oct_encode(n):
    """the writer's octahedral mapping of section 15.5 (informative), with
    sgn(0) = +1 and halves rounded up (reading Q37: with sgn(0) = 0 a normal
    with n_z < 0 and n_x or n_y = 0 would fold onto the wrong cell)"""
    a = abs(n[0]) + abs(n[1]) + abs(n[2])
    px, py = n[0] / a, n[1] / a
    if n[2] < 0:
        sg = lambda v: 1.0 if v >= 0 else -1.0
        px, py = (1 - abs(py)) * sg(px), (1 - abs(px)) * sg(py)
    return tuple(min(255, max(0, int(math.floor((255 * q + 255) / 2 + 0.5)))) for q in (px, py))


# Q1 at its bounds: s (255 + |b|) = 2^27 or just below, bias -32768 / 32767, scale 1 and 2
EXTREME_Q = list(zip([524288, 4064, 262144, 526344, 1, 524288, 262144, 4064, 2],
                     [-1, -32768, 257, 0, 32767, 1, -257, 32767, -32768]))
assert all(s * (255 + abs(b)) <= 1 << 27 for s, b in EXTREME_Q)
# HNRM codes on and next to the edges and the inner diamond |U| + |V'| = 255
# of the octahedral map
EDGE_CODES = [(0, 0), (255, 255), (0, 255), (255, 0), (0, 128), (128, 0), (255, 128), (128, 255),
              (0, 127), (127, 0), (255, 127), (127, 255), (191, 191), (192, 191), (191, 192),
              (192, 192), (64, 64), (63, 64), (64, 63), (63, 63), (128, 128), (127, 127), (1, 254),
              (254, 1)]
H0_LIGHTS = [(1, 0, 1), (65536, 0, 1), (3, 4, 12), (-40000, 30000, 20000), EX_LIGHT, (0, 3, -4),
             (1000000, -2000000, 500000)]
# lights on the octahedron's vertices (-z, +y), edges (z = 0, x = 0, y = 0 planes) and inside
OCTA_LIGHTS = [EX_LIGHT, (1, 0, 1), (0, 3, -4), (1, 2, 0), (-5, 0, 2), (0, 0, -1), (0, 1, 0),
               (-1, -1, -1), (2, -1, -3)]


_H0 = {}


def h_zero_code(l):
    """an HNRM code whose decoded normal n has n . l = 0 exactly (None if none)"""
    if l not in _H0:
        found = [(cu, cv) for cu in range(256) for cv in range(256)
                 if sum(a * b for a, b in zip(oct_decode(cu, cv), l)) == 0]
        _H0[l] = found[len(found) // 2] if found else None
    return _H0[l]


def icosa_dirs():
    g = (1 + math.sqrt(5)) / 2
    base = [(0, 1, g), (0, -1, g), (0, 1, -g), (0, -1, -g), (1, g, 0), (-1, g, 0), (1, -g, 0),
            (-1, -g, 0), (g, 0, 1), (-g, 0, 1), (g, 0, -1), (-g, 0, -1)]
    pts = [fnorm([float(v) for v in matvec(ROT, [Fraction(x).limit_denominator(10 ** 9) for x in b])])
           for b in base]
    faces = []
    n = len(pts)
    d2 = lambda a, b: sum((a[i] - b[i]) ** 2 for i in range(3))
    e2 = min(d2(pts[0], pts[j]) for j in range(1, n))
    close = lambda a, b: abs(d2(pts[a], pts[b]) - e2) < 1e-6
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                if close(i, j) and close(j, k) and close(i, k):
                    faces.append((i, j, k))
    assert len(faces) == 20
    return pts, faces


def p3_model(shape, sizes, seed, horizon, visibility, vdir=None, extents=None, cams_cf=None,
             extreme_q=(), example_cam=None, plant_cam=0, unused_bits_cams=(), cf=(0, 0)):
    """a LIGHT_FIELD_MODEL file: the geometry, depth and CHRM of lf_model
    (HAS_DEPTH, tau 0, lights use 1); LUMQ codes around their biases, HNRM from
    the object sphere's normal by the writer's octahedral mapping, VISB bits
    from the normal against each VDIR direction (some flipped)"""
    m = lf_model(shape, sizes, seed, flags=HAS_DEPTH, tau=0, extents=extents, cf=cf,
                 lights=[(0, 0, 16384, 1), (11585, 0, 11585, 1), (0, -11585, 11585, 1),
                         (-9459, 9459, 9459, 1)])
    rng = XorShift32(seed ^ 0x5A5A5A5A)
    m.update(profile=LIGHT_FIELD_MODEL, vmin=1, modl=[1, 9, horizon, visibility] + [0] * 12)
    m["quan"] = []
    if visibility:
        m["vdir"] = dict(dirs=[list(d) + [0] for d in vdir["dirs"]], tris=list(vdir["tris"]))
    D = len(vdir["dirs"]) if visibility else 0
    for ci, c in enumerate(m["cams"]):
        w, h = c["width"], c["height"]
        n = w * h
        c["fs"], c["fb"] = [0] * 6, [0] * 6
        if ci in extreme_q:
            q = list(EXTREME_Q)
        elif ci == example_cam:
            q = list(EX_QUAN)
        else:
            q = []
            for j in range(9):
                b = rng.range(10, 40) if j == 0 else rng.range(100, 150)
                q.append((rng.range(15000, 60000), b))
        m["quan"] += [[s_, b_, 0] for s_, b_ in q]
        # camera-frame sphere centre and pixel rays, for normals
        C = [v / 65536.0 for v in c["pos"]]
        X, Yv, Z = ([v / Q30 for v in c[a]] for a in ("ax", "ay", "az"))
        ctr = [-fdot(C, X), -fdot(C, Yv), -fdot(C, Z)]
        e = c["extent"] / 65536.0
        lumq, hn, chrm = bytearray(9 * n), bytearray(2 * n), bytearray(c["planes"][b"CHRM"])
        R = (w + 7) // 8
        visb = bytearray(D * R * h)
        obj = []
        for p in range(n):
            if c["bgmask"][p]:
                continue
            obj.append(p)
            i, j = p % w, p // w
            u, v = e * (2 * (i + 0.5) / w - 1), e * (1 - 2 * (j + 0.5) / h)
            r2 = u * u + v * v
            d = [2 * u / (1 + r2), 2 * v / (1 + r2), -(1 - r2) / (1 + r2)]
            b_ = fdot(ctr, d)
            disc = b_ * b_ - (fdot(ctr, ctr) - OBJ_R * OBJ_R)
            t = b_ - math.sqrt(max(0.0, disc))
            nrm = fnorm([t * d[k] - ctr[k] for k in range(3)])
            for q_ in range(9):
                bq = q[q_][1]
                if ci in extreme_q:
                    lumq[q_ * n + p] = rng.byte()
                else:
                    off = rng.range(20, 110) if q_ == 0 else rng.range(-70, 70)
                    lumq[q_ * n + p] = min(255, max(0, bq + off))
            cu, cv = oct_encode(nrm)
            hn[p], hn[n + p] = cu, cv
            for dd in range(D):
                dv = [x / 16384.0 for x in vdir["dirs"][dd]]
                bit = 1 if fdot(nrm, dv) > -0.3 else 0
                if rng.range(0, 7) == 0:
                    bit ^= 1
                visb[dd * R * h + j * R + i // 8] |= bit << (i % 8)
        if ci in unused_bits_cams:
            # bits of columns i >= width: unused (written 0, ignored); set here (reading Q36)
            for dd in range(D):
                for j in range(h):
                    for i in range(w, 8 * R):
                        visb[dd * R * h + j * R + i // 8] |= 1 << (i % 8)
        if ci == plant_cam:
            k = 0

            def plant(codes, hnc, bits=None, rgb=None):
                nonlocal k
                p = obj[k]
                k += 1
                i, j = p % w, p // w
                for q_ in range(9):
                    lumq[q_ * n + p] = codes[q_]
                hn[p], hn[n + p] = hnc
                if rgb:
                    for cc in range(3):
                        chrm[cc * n + p] = rgb[cc]
                for dd, bit in (bits or {}).items():
                    byte = dd * R * h + j * R + i // 8
                    visb[byte] = (visb[byte] & ~(1 << (i % 8))) | (bit << (i % 8))
                return p
            if ci == example_cam:
                m["example_pixels"] = (plant(EX_CODES, (200, 150), EX_BITS, EX_CHROMA),
                                       plant(EX_CODES, (20, 10), EX_BITS, EX_CHROMA))
            lit = [min(255, q[0][1] + 100)] + [min(255, max(0, b_)) for _, b_ in q[1:]]
            for code in (EDGE_CODES if horizon else ()):
                plant(lit, code)
            for L in (H0_LIGHTS if horizon else ()):
                code = h_zero_code(norm_light(L)[0])
                if code is not None:
                    plant(lit, code)
        c["planes"] = {b"CHRM": bytes(chrm), b"DPTH": c["planes"][b"DPTH"], b"LUMQ": bytes(lumq)}
        if horizon:
            c["planes"][b"HNRM"] = bytes(hn)
        if visibility:
            c["planes"][b"VISB"] = bytes(visb)
        if cams_cf and ci in cams_cf:
            c["cf"] = cams_cf[ci]
    return m


def v_p3_horizon():
    m = p3_model(tetrahedron, [(16, 12), (8, 6), (12, 8), (10, 7)], 0x4001, horizon=1, visibility=0,
                 extents=[65536, 45000, 30000, 52000], extreme_q=(1,),
                 cams_cf={0: {b"LUMQ": (1, 1), b"HNRM": (1, 1), b"CHRM": (1, 1), b"DPTH": (1, 1)},
                          2: {b"LUMQ": (0, 1), b"HNRM": (0, 0), b"CHRM": (1, 0), b"DPTH": (0, 1)},
                          3: {b"LUMQ": (1, 0), b"HNRM": (1, 0), b"CHRM": (1, 0), b"DPTH": (1, 0)}})
    m["full_cams"] = (0, 1)
    return m, ("READING-DEPENDENT (Q35: ROW_DELTA LUMQ/HNRM read with 1-byte samples). "
               "LIGHT_FIELD_MODEL (profile 3, version 1.1) QUAD9 with horizon OCT8, no visibility: "
               "tetrahedron 4 cams 16x12/8x6/12x8/10x7; camera 0 ZSTD/ROW_DELTA planes, HNRM codes on the "
               "octahedral map's edges and codes with n.l = 0 exactly for 7 lights; camera 1 RAW with QUAN "
               "at the Q1 bounds (Y clamped at 0 and 8); camera 2 RAW/ROW_DELTA LUMQ; camera 3 ZSTD/NONE")


def v_p3_visibility():
    m = p3_model(triangle_ring, [(16, 12), (9, 6), (12, 8)], 0x4002, horizon=1, visibility=1,
                 vdir=dict(dirs=OCTA_DIRS, tris=OCTA_TRIS), extents=[65536, 40000, 58000],
                 extreme_q=(2,), example_cam=0,
                 cams_cf={1: {b"LUMQ": (1, 1), b"HNRM": (1, 0), b"VISB": (1, 0), b"CHRM": (1, 1)},
                          2: {b"LUMQ": (0, 1), b"VISB": (1, 0)}})
    m["full_cams"] = (0, 2)
    m["extra_lights"] = OCTA_LIGHTS
    return m, ("READING-DEPENDENT (Q35: ROW_DELTA LUMQ read with 1-byte samples). "
               "profile 3 QUAD9 with horizon and visibility BITS: ring of 3 cams 16x12/9x6/12x8, VDIR the "
               "octahedron of spec section 15.6 (6 axis directions, 8 triangles); camera 0 RAW with the "
               "worked example of section 15.6 (QUAN, pixel codes, bits) giving RGB (121,109,97) and "
               "(0,0,0), octahedral edge codes, n.l = 0 codes; lights on VDIR vertices and edges; "
               "camera 1 ZSTD/ROW_DELTA LUMQ, ZSTD VISB (9 columns: R = 2); camera 2 QUAN at the Q1 bounds")


def v_p3_visibility_only():
    pts, faces = icosa_dirs()
    dirs = [q14(p) for p in pts]
    # a direction near the V2 tolerance (|v|^2 - 2^28 close to 2^18)
    dirs[3] = [int(round(v * (1 + 0.9 / 2048))) for v in dirs[3]]
    assert (1 << 17) < sum(v * v for v in dirs[3]) - (1 << 28) <= 1 << 18
    for d in dirs:
        assert abs(sum(v * v for v in d) - (1 << 28)) <= 1 << 18
    # only the faces above the camera-frame equator: lights below have no triangle
    tris = []
    for f in faces:
        if sum(pts[e][2] for e in f) > 0:
            tris.append(f if det3(*(dirs[e] for e in f)) > 0 else (f[0], f[2], f[1]))
    assert 5 <= len(tris) < 20
    m = p3_model(triangle_ring, [(8, 6), (11, 7), (8, 8)], 0x4003, horizon=0, visibility=1,
                 vdir=dict(dirs=dirs, tris=tris), extents=[50000, 65536, 36000],
                 unused_bits_cams=(1,),
                 cams_cf={1: {b"LUMQ": (1, 1), b"VISB": (1, 0), b"CHRM": (1, 0), b"DPTH": (1, 1)},
                          2: {b"VISB": (1, 0)}})
    # lights exactly on a VDIR direction (where normalisation returns the direction itself)
    vl = [tuple(d) for d in dirs if norm_light(tuple(d))[0] == tuple(d)]
    assert len(vl) >= 3, vl
    m["extra_lights"] = vl[:4] + [(0, 0, -1), (1, 1, -1)]
    m["vertex_lights"] = vl[:4]
    return m, ("READING-DEPENDENT (Q36: unused VISB bits set in camera 1; Q35: ROW_DELTA LUMQ). profile 3 QUAD9 with visibility, "
               "no horizon: ring of 3 cams 8x6/11x7/8x8, VDIR the 12 directions of a rotated icosahedron "
               "(one near the V2 tolerance) with only its %d faces above the equator (lights below: no "
               "triangle, V = 16384); lights exactly on VDIR directions; camera 1 (11 columns) with its "
               "unused VISB bits set to 1" % len(tris))


# ---------------------------------------------------------------------------
# profile 4 (IMAGE_MODEL, spec 1.2 section 16) valid vectors
# ---------------------------------------------------------------------------

U255 = 65793                 # round(2^24 / 255): a code c stands for c/255
Q3_S, Q3_O = 1 << 27, 1 << 28


def hemi_dirs(n, seed, lo_z=0.15):
    """n unit directions (q14) on the upper hemisphere (z >= lo_z), a spiral"""
    out = []
    ga = math.pi * (3 - math.sqrt(5))
    for i in range(n):
        z = 1 - (1 - lo_z) * (i + 0.5) / n
        r = math.sqrt(1 - z * z)
        a = ga * i + seed
        out.append(q14([r * math.cos(a), r * math.sin(a), z]))
    for d in out:
        assert abs(sum(v * v for v in d) - (1 << 28)) <= 1 << 18
    return out


def p4_model(basis, k, layout, w, h, seed, min_lz=0, qlin_bounds=False, chrm_bounds=False,
             N=None, G=None, K=None, cf=(0, 0), cams_cf=None, meta=None, ganc=(), t_bounds=False):
    rng = XorShift32(seed)
    P = 3 * k if layout == RGB else k
    n = w * h
    cam = dict(width=w, height=h, projection=PLANAR, extent=65536, pos=[0, 0, 0],
               ax=[Q30, 0, 0], ay=[0, Q30, 0], az=[0, 0, Q30], near=0, far=0,
               fs=[0] * 6, bs=[0] * 6, fb=[0] * 6, bb=[0] * 6)
    dc = 5 if basis == PTM6 else 0
    qlin = []
    for p in range(P):
        j = p % k
        if basis in SAMPLED:
            s, o = rng.range(2 * U255 - 20000, 2 * U255), -rng.range(15000000, 1 << 24)
        elif j == dc:
            s, o = rng.range(int(1.6 * U255), int(2.4 * U255)), rng.range(-2000000, 2000000)
        else:
            s, o = rng.range(U255, 2 * U255), -rng.range(int(0.8 * (1 << 24)), 1 << 24) // (2 if basis == HSH else 1)
        qlin.append([s, o])
    if qlin_bounds:
        # Q3 at its bounds, |s| = 2^27 and |o| = 2^28 (valid), on planes that
        # feed every channel
        for p, (s, o) in zip(range(0, P, max(1, P // 6)), [(Q3_S, -Q3_O), (-Q3_S, Q3_O), (Q3_S, Q3_O),
                                                           (-Q3_S, -Q3_O), (Q3_S // 2, 0), (1, -1)]):
            qlin[p] = [s, o]
    if layout == LUM:
        for ch in range(3):
            qlin.append([rng.range(U255, int(1.5 * U255)), rng.range(-100000, 100000)])
        if chrm_bounds:
            qlin[P] = [Q3_S, Q3_O]          # C clamped at 2^27
            qlin[P + 1] = [-Q3_S, Q3_O]      # C from 2^28 down to below 0
            qlin[P + 2] = [Q3_S // 255, 0]
    lumq = bytearray(P * n)
    for i in range(P * n):
        lumq[i] = rng.byte()
    cam["planes"] = {b"LUMQ": bytes(lumq)}
    if layout == LUM:
        cam["planes"][b"CHRM"] = bytes(rng.range(40, 255) for _ in range(3 * n))
    if cams_cf:
        cam["cf"] = cams_cf
    m = dict(profile=IMAGE_MODEL, vmin=2, flags=0, tau=0, tris=None, meta=meta, cams=[cam], cf=cf,
             lights=[(0, 0, 16384, 1), (11585, 0, 11585, 1), (0, -11585, 11585, 1), (-9459, 9459, 9459, 1)],
             modl=[basis, k, 0, 0, layout, min_lz & 0xFF, min_lz >> 8] + [0] * 9, qlin=qlin,
             ganc=list(ganc))
    if basis in SAMPLED:
        if basis == RBF:
            samples = [list(d) + [0] for d in hemi_dirs(N, seed % 7)]
            Nn, grid = N, 0
        else:
            samples, Nn, grid, K = [], G * G, G, 0
        vals = []
        for p in range(k + 1):
            for nn in range(Nn):
                for ch in range(3):
                    if p == 0:
                        vals.append(rng.range(1 << 18, 3 << 18))            # the mean, 0.25 .. 0.75
                    else:
                        vals.append(rng.range(-(1 << 18), 1 << 18))
        if t_bounds:
            vals[0], vals[4], vals[-1], vals[-5] = 1 << 24, -(1 << 24), 1 << 24, -(1 << 24)
        m["btab"] = dict(N0=Nn, grid=grid, K=K, samples=samples, values=vals)
    return m


def lz_lights(targets):
    return [find_lz(t) for t in targets]


def bil_lights(G):
    """lights (small integer vectors) whose bilinear coordinates fall on grid
    nodes, on cell edges, and on the far edge (fx or fy = 2^16)"""
    node, edge, far = [], [], []
    for x in range(-4, 5):
        for y in range(-4, 5):
            for z in (1, 2, 3, -1, 0):
                if not (x or y or z):
                    continue
                L = (x, y, z)
                sx, sy, fx, fy = bil_coords(G, norm_light(L)[0])
                if fx in (0, 1 << 16) and fy in (0, 1 << 16):
                    node.append(L)
                elif fx in (0, 1 << 16) or fy in (0, 1 << 16):
                    edge.append(L)
                if fx == 1 << 16 or fy == 1 << 16:
                    far.append(L)
    return node[:5] + edge[:5] + [f for f in far[:3] if f not in node[:5] + edge[:5]]


def rbf_lights(m):
    """lights exactly on RBF samples, near them, between two, and far from all"""
    s = [tuple(d[:3]) for d in m["btab"]["samples"]]
    on = [d for d in s if norm_light(d)[0] == d][:3]
    near = [(d[0] + 300, d[1] - 200, d[2]) for d in s[:2]]
    mid = [tuple(a + b for a, b in zip(s[0], s[1]))] if len(s) > 1 else []
    far = [(0, 0, -1), (0, -1, -3), (1, 0, 0)]
    return on + near + mid + far


def v_p4_ptm6_lum():
    m = p4_model(PTM6, 6, LUM, 7, 5, 0x6001)
    return m, "IMAGE_MODEL (profile 4, version 1.2) PTM6 LUM 7x5, RAW LUMQ and CHRM"


def v_p4_ptm6_rgb():
    m = p4_model(PTM6, 6, RGB, 5, 3, 0x6002, cf=(1, 0))
    return m, "profile 4 PTM6 RGB (P = 18) 5x3, ZSTD LUMQ"


def v_p4_quad9_lum():
    m = p4_model(QUAD9, 9, LUM, 9, 7, 0x6003, cams_cf={b"LUMQ": (0, 1), b"CHRM": (1, 1)})
    return m, "profile 4 QUAD9 LUM 9x7, RAW/ROW_DELTA LUMQ, ZSTD/ROW_DELTA CHRM"


def v_p4_quad9_rgb_bounds():
    m = p4_model(QUAD9, 9, RGB, 3, 5, 0x6004, qlin_bounds=True)
    m["bounds"] = True
    return m, ("profile 4 QUAD9 RGB 3x5 with QLIN records at the Q3 bounds (s = +-2^27, o = +-2^28: valid), "
               "every light's shift e large")


def v_p4_hsh4_lum():
    m = p4_model(HSH, 4, LUM, 5, 5, 0x6005, cf=(1, 0))
    m["extra_lights"] = [(65536, 0, 4), (0, 65536, -4), (-3, -4, 0)]   # lz = 1, -1, 0
    return m, "profile 4 HSH k=4 LUM 5x5, min_lz_q14 0, ZSTD planes"


def v_p4_hsh9_rgb_example():
    m = p4_model(HSH, 9, RGB, 7, 3, 0x6006, min_lz=655, cf=(1, 1))
    # the pixel of section 16.10 at pixel 4: every QLIN record 65793/0, R codes
    # 255, 128, 64 for terms 0, 2, 6
    m["qlin"] = [[U255, 0]] * 27
    codes = p4_worked_example()
    lumq = bytearray(m["cams"][0]["planes"][b"LUMQ"])
    for p in range(27):
        lumq[p * 21 + 4] = codes[p % 9]     # G and B as R
    m["cams"][0]["planes"][b"LUMQ"] = bytes(lumq)
    m["example_pixel"] = 4
    m["extra_lights"] = lz_lights([654, 655, 656])
    return m, ("profile 4 HSH k=9 RGB 7x3, min_lz_q14 655, every QLIN record 65793/0; pixel 4 is the worked "
               "example of section 16.10 (light (0,0,1): e = 18, R = 247); ZSTD/ROW_DELTA LUMQ")


def v_p4_hsh16_rgb():
    m = p4_model(HSH, 16, RGB, 5, 3, 0x6007, min_lz=4000)
    m["extra_lights"] = lz_lights([3999, 4000, 4001])
    return m, "profile 4 HSH k=16 RGB (P = 48, the largest) 5x3, min_lz_q14 4000, RAW"


def v_p4_hsh16_lum_minlz_max():
    m = p4_model(HSH, 16, LUM, 3, 3, 0x6008, min_lz=16384)
    return m, "profile 4 HSH k=16 LUM 3x3, min_lz_q14 16384 (P9's bound, valid: every light evaluates at the pole)"


def v_p4_sh4_lum_bounds():
    m = p4_model(SH, 4, LUM, 3, 3, 0x6009, qlin_bounds=True, chrm_bounds=True)
    m["bounds"] = True
    return m, ("profile 4 SH k=4 LUM 3x3, QLIN at the Q3 bounds on LUMQ and CHRM records (F < 14, Y clamped at "
               "2^25, C clamped at 0 and 2^27)")


def v_p4_sh9_rgb():
    m = p4_model(SH, 9, RGB, 7, 5, 0x600A, cf=(1, 0))
    return m, "profile 4 SH k=9 RGB 7x5, ZSTD LUMQ"


def v_p4_rbf():
    m = p4_model(RBF, 3, MRGB, 7, 5, 0x600B, N=24, K=180000, t_bounds=True,
                 cams_cf={b"LUMQ": (1, 1)})
    m["extra_lights"] = rbf_lights(m)
    return m, ("profile 4 RBF MRGB k=3, N = 24 samples (a spiral over the upper hemisphere), K = 180000, "
               "BTAB values at the B4 bound +-2^24; lights on samples, near them, between two and far from "
               "all (samples dropped by the 0.001 threshold and by x - x0 >= 2^19); 7x5 ZSTD/ROW_DELTA")


def v_p4_rbf_single():
    m = p4_model(RBF, 1, MRGB, 3, 1, 0x600C, N=1, K=1 << 26)
    m["extra_lights"] = rbf_lights(m)
    return m, "profile 4 RBF MRGB k=1, N = 1 and K = 2^26 (the B1 bounds, valid), 3x1"


def v_p4_bilinear():
    m = p4_model(BILINEAR, 4, MRGB, 5, 7, 0x600D, G=5)
    m["extra_lights"] = bil_lights(5)
    return m, "profile 4 BILINEAR MRGB k=4, G = 5; lights on grid nodes, cell edges and the far edge; 5x7 RAW"


def v_p4_bilinear_g2():
    m = p4_model(BILINEAR, 48, MRGB, 3, 1, 0x600E, G=2, cf=(1, 0))
    m["extra_lights"] = bil_lights(2)
    return m, "profile 4 BILINEAR MRGB k=48 (P = 48) with G = 2 (the B1 bound, valid), 3x1 ZSTD"


SRCF_RTI = (b"#HSH1.2\n#generated by tests/conformance/gen_vectors.py\n3\n"
            b"1 1 3\n9 2 1\n1.0 1.0 1.0 1.0 1.0 1.0 1.0 1.0 1.0\n0 0 0 0 0 0 0 0 0\n")


def v_p4_srcf_meta():
    m = p4_model(HSH, 9, RGB, 1, 1, 0x600F, min_lz=655,
                 meta=[(b"producer", b"tests/conformance/gen_vectors.py"), (b"source", b"example.rti")],
                 ganc=[(b"srcf", struct.pack("<II", 1, 0) + SRCF_RTI, 0, 0)])
    return m, ("profile 4 HSH k=9 RGB 1x1 with META (producer, source) and the ancillary srcf chunk of "
               "section 16.9 (format 1, a CHI .rti text header; decoders skip it)")


def v_p4_shift_0():
    m = p4_model(PTM6, 6, RGB, 3, 1, 0x6010)
    r = XorShift32(0x6011)
    m["qlin"] = [[0, r.range(-16, 16)] for _ in range(18)]
    m["shift_0"] = True
    return m, ("READING-DEPENDENT (Q42: rshr(x, 0) = x). profile 4 PTM6 RGB 3x1 whose QLIN scales are 0 and "
               "offsets in -16..16 (valid, Q3): every light's shift is e = 0 (F = 40), every pixel 0")


P4_VALID = [
    ("v19_p4_ptm6_lum", v_p4_ptm6_lum),
    ("v20_p4_ptm6_rgb_zstd", v_p4_ptm6_rgb),
    ("v21_p4_quad9_lum_rowdelta", v_p4_quad9_lum),
    ("v22_p4_quad9_rgb_qlin_bounds", v_p4_quad9_rgb_bounds),
    ("v23_p4_hsh4_lum", v_p4_hsh4_lum),
    ("v24_p4_hsh9_rgb_example", v_p4_hsh9_rgb_example),
    ("v25_p4_hsh16_rgb", v_p4_hsh16_rgb),
    ("v26_p4_hsh16_lum_minlz_16384", v_p4_hsh16_lum_minlz_max),
    ("v27_p4_sh4_lum_bounds", v_p4_sh4_lum_bounds),
    ("v28_p4_sh9_rgb", v_p4_sh9_rgb),
    ("v29_p4_rbf", v_p4_rbf),
    ("v30_p4_rbf_single_sample", v_p4_rbf_single),
    ("v31_p4_bilinear", v_p4_bilinear),
    ("v32_p4_bilinear_g2_k48", v_p4_bilinear_g2),
    ("v33_p4_srcf_meta", v_p4_srcf_meta),
    ("v34_p4_shift_0", v_p4_shift_0),
]


def expect_p4_lines(name, m, info):
    """the profile 4 lines after meta: model, image_model, btab"""
    md, bt = info["model"], info["btab"]
    return ["model %d %d %d %d" % (md["basis"], md["k"], md["horizon"], md["visibility"]),
            "image_model %d %d %d" % (md["layout"], md["min_lz"], md["P"]),
            "btab %d %d %d" % ((bt["N"], bt["G"], bt["K"]) if bt else (0, 0, 0))]


P4_MAXDIFF = {}


def expect_p4_relights(name, m, info):
    md, qlin, btab = info["model"], info["qlin"], info["btab"]
    c = info["cams"][0]
    planes = {t: info["planes"][(0, t)] for t in KNOWN_C if (0, t) in info["planes"]}
    lights = relight_lights(0, 0)
    lights += [l for l in m.get("extra_lights", []) if l not in lights]
    for key in P4_STATS:
        if key not in ("beta_max", "w_max", "k_max", "e_max", "e_min", "ux_max"):
            P4_STATS[key] = 0
    L, outs, crcs, es = [], {}, set(), []
    tol = m.get("tol", 2)
    for l in lights:
        out, st = relight_p4_int(c, planes, md, qlin, btab, l)
        es.append(st["e"])
        ref = relight_p4_float(c, planes, md, qlin, btab, l)
        d = max(abs(a - b) for a, b in zip(out, ref))
        P4_MAXDIFF[name] = max(P4_MAXDIFF.get(name, 0), d)
        assert d <= tol, (name, l, d, list(out), ref)
        L.append("relight 0 %d %d %d crc %s" % (l[0], l[1], l[2], hx(crc32c(out))))
        crcs.add(crc32c(out))
        outs[l] = out
        if l == (0, 0, 65536) and "example_pixel" in m:
            assert out[3 * m["example_pixel"]] == 247, out[3 * m["example_pixel"]]
    for small, big in SCALE_PAIRS:
        assert outs[small] == outs[big], (name, small)
    if m.get("shift_0"):
        assert set(es) == {0} and not any(any(o) for o in outs.values()), (name, es)
        m["e_range"] = (0, 0)
        return L
    if md["min_lz"] < 16384 and not (btab and btab["N"] == 1):   # else every light relights alike
        assert len(crcs) >= 3, (name, "relights hardly differ")
    assert any(any(o) for o in outs.values()), name
    b = md["basis"]
    S = P4_STATS
    if b == RBF:
        assert S["rbf_exact"] > 0, (name, S)
        if btab["N"] > 1:
            assert S["rbf_dropped"] > 0 and S["rbf_zero"] > 0, (name, S)
    if b == BILINEAR:
        assert S["bil_node"] > 0 and S["bil_edge"] > 0 and S["bil_far"] > 0, (name, S)
    if b == HSH and 0 < md["min_lz"] < 16384:
        assert S["hsh_minlz"] > 0
    if m.get("bounds"):     # the bounds vectors: they reach what they are for
        assert S["out_clamp_lo"] + S["out_clamp_hi"] + S["lum_y_clamp"] > 0, (name, S)
        if md["layout"] == LUM:
            assert S["f_lt_14"] > 0 and S["lum_y_clamp"] > 0 and S["lum_c_clamp"] > 0, (name, S)
    m["e_range"] = (min(es), max(es))
    return L


VALID = [
    ("v01_ptm2d_minimal", v_ptm2d_minimal),
    ("v02_ptm2d_raw_lights", v_ptm2d_raw_lights),
    ("v03_ptm2d_zstd", v_ptm2d_zstd),
    ("v04_ptm2d_meta", v_ptm2d_meta),
    ("v05_lf_octa_raw", v_lf_octa_raw),
    ("v06_lf_rowdelta_raw", v_lf_rowdelta_raw),
    ("v07_lf_rowdelta_zstd", v_lf_rowdelta_zstd),
    ("v08_lf_noback", v_lf_noback),
    ("v09_lf_ancillary", v_lf_ancillary),
    ("v10_version_1_3", v_version_1_3),
    ("v11_lf_mixed_sizes", v_lf_mixed),
    ("v12_lf_blend_band", v_lf_blend),
    ("v13_zstd_frame_variants", v_zstd_frames),
    ("v14_zstd_block_limits", v_zstd_block_limits),
    ("v15_zstd_compressed_not_smaller", v_zstd_compressed_not_smaller),
    ("v16_p3_horizon", v_p3_horizon),
    ("v17_p3_visibility", v_p3_visibility),
    ("v18_p3_visibility_only", v_p3_visibility_only),
] + P4_VALID


def build(m, **kw):
    h, es = encode(m)
    return serialize(h, es, **kw)


def expect_valid(name, m, data):
    info = check_file(data)
    # decoded planes equal the model's planes
    for ci, c in enumerate(m["cams"]):
        for t, raw in c["planes"].items():
            assert info["planes"][(ci, t)] == raw, (name, ci, t)
        for t, raw, _, _ in c.get("anc", []):
            assert info["planes"][(ci, t)] == raw, (name, ci, t)
        if "bgmask" in c:
            d = c["planes"][b"DPTH"]
            for p in range(c["width"] * c["height"]):
                if is_background_geom(p % c["width"], p // c["width"], c["width"], c["height"],
                                      c["extent"]):
                    assert d[2 * p:2 * p + 2] == b"\xff\xff"
    L = ["# %s: generated by tests/conformance/gen_vectors.py from spec/ptlf-format.md" % name,
         "expect valid",
         "profile %d" % info["profile"],
         "version %d %d" % (info["vmaj"], info["vmin"]),
         "flags %d" % info["flags"],
         "camera_count %d" % info["ncam"],
         "chunk_count %d" % info["nch"],
         "file_size %d" % info["fsize"],
         "tau_q14 %d" % info["tau"],
         "light_count %d" % len(info["lights"]),
         "triangle_count %d" % len(info["tris"]),
         "meta_count %d" % len(info["meta"])]
    for k, v in info["meta"]:
        L.append("meta %s %d %s" % (k.decode("ascii"), len(v), hx(crc32c(v))))
    if info["profile"] == IMAGE_MODEL:
        L.insert(2, "status_without_profile4 PTLF_E_UNSUPPORTED")
        L += expect_p4_lines(name, m, info)
    if info["profile"] == LIGHT_FIELD_MODEL:
        md, vd = info["model"], info["vdir"]
        L.insert(2, "status_without_profile3 PTLF_E_UNSUPPORTED")
        L.append("model %d %d %d %d" % (md["basis"], md["k"], md["horizon"], md["visibility"]))
        L.append("vdir %d %d" % ((len(vd["dirs"]), len(vd["tris"])) if vd else (0, 0)))
    for ci, c in enumerate(info["cams"]):
        L.append("camera %d width %d height %d projection %d extent_q16 %d" %
                 (ci, c["width"], c["height"], c["projection"], c["extent"]))
    for e in info["ents"]:
        tb = e["type"].to_bytes(4, "little")
        if e["camera"] != GLOBAL and tb in KNOWN_C:
            raw = info["planes"][(e["camera"], tb)]
            L.append("plane %d %s raw_length %d crc %s" % (e["camera"], tb.decode(), len(raw),
                                                           hx(crc32c(raw))))
    if info["profile"] == LIGHT_FIELD_MODEL:
        return "\n".join(L + expect_p3_relights(name, m, info)) + "\n"
    if info["profile"] == IMAGE_MODEL:
        return "\n".join(L + expect_p4_relights(name, m, info)) + "\n"
    lights = relight_lights(info["tau"], info["flags"])
    subset = relight_subset(info["tau"], info["flags"])
    # every light for camera 0 and the model's extra cameras (extreme scales);
    # a subset for the others (and for every camera of a "subset" model)
    full = set() if m.get("subset_only") else set(m.get("full_cams", (0,)))
    lit = set()
    for ci, c in enumerate(info["cams"]):
        planes = {t: info["planes"][(ci, t)] for t in KNOWN_C if (ci, t) in info["planes"]}
        crcs, outs = set(), {}
        for l in (lights if ci in full else subset):
            out = relight_int(c, planes, info["flags"], info["tau"], l)
            ref = relight_float(c, planes, info["flags"], info["tau"], l)
            d = max(abs(a - b) for a, b in zip(out, ref))
            MAXDIFF[0] = max(MAXDIFF[0], d)
            assert d <= 2, (name, ci, l, d)
            L.append("relight %d %d %d %d crc %s" % (ci, l[0], l[1], l[2], hx(crc32c(out))))
            crcs.add(crc32c(out))
            outs[l] = out
            if any(out):
                lit.add(ci)
        for small, big in SCALE_PAIRS:
            if small in outs:
                assert outs[small] == outs[big], (name, ci, small)
        assert len(crcs) >= 3, (name, ci, "relights hardly differ")
    assert len(lit) == info["ncam"], (name, "some camera relights to all black")
    return "\n".join(L) + "\n"

def expect_p3_relights(name, m, info):
    """relight lines of a profile 3 vector (spec 1.1 section 15.5), checked
    against the float64 evaluation, the worked example and the edge cases
    the vector is meant to reach"""
    model, vdir = info["model"], info["vdir"]
    full_set = relight_lights(0, HAS_DEPTH) + [l for l in m.get("extra_lights", []) + [EX_LIGHT]
                                                if l not in relight_lights(0, HAS_DEPTH)]
    subset = relight_subset(0, HAS_DEPTH) + [EX_LIGHT]
    full = set(m.get("full_cams", (0,)))
    stats = dict(clamp_high=0, clamp_low=0, h_zero=0, v_partial=0)
    L, lit, no_tri, vertex = [], set(), 0, 0
    for ci, c in enumerate(info["cams"]):
        planes = {t: info["planes"][(ci, t)] for t in KNOWN_C if (ci, t) in info["planes"]}
        crcs, outs = set(), {}
        for l in (full_set if ci in full else subset):
            out = relight_p3_int(c, planes, model, info["quan"][ci], vdir, l, stats)
            ref = relight_p3_float(c, planes, model, info["quan"][ci], vdir, l)
            d = max(abs(a - b) for a, b in zip(out, ref))
            MAXDIFF[0] = max(MAXDIFF[0], d)
            assert d <= 2, (name, ci, l, d)
            L.append("relight %d %d %d %d crc %s" % (ci, l[0], l[1], l[2], hx(crc32c(out))))
            crcs.add(crc32c(out))
            outs[l] = out
            if any(out):
                lit.add(ci)
            if vdir is not None:
                st = p3_setup(info["quan"][ci], vdir, l)
                no_tri += st["vt"] is None
                vertex += st["vt"] is not None and st["vt"]["d"].count(0) == 2
            if l == EX_LIGHT and "example_pixels" in m and ci == 0:
                p0, p1 = m["example_pixels"]
                assert tuple(out[3 * p0:3 * p0 + 3]) == (121, 109, 97), (name, out[3 * p0:3 * p0 + 3])
                assert tuple(out[3 * p1:3 * p1 + 3]) == (0, 0, 0)
        for small, big in SCALE_PAIRS:
            if small in outs:
                assert outs[small] == outs[big], (name, ci, small)
        assert len(crcs) >= 3, (name, ci, "relights hardly differ")
    assert len(lit) == info["ncam"], (name, "some camera relights to all black")
    if model["horizon"]:
        assert stats["h_zero"] > 0, (name, stats)
    if vdir is not None:
        assert stats["v_partial"] > 0 and vertex > 0, (name, stats, vertex)
    if m.get("vertex_lights"):
        assert no_tri > 0, name
    if any(r[:2] == list(EXTREME_Q[0]) for r in m["quan"]):
        assert stats["clamp_high"] > 0 and stats["clamp_low"] > 0, (name, stats)
    return L


# ---------------------------------------------------------------------------
# invalid vectors
# ---------------------------------------------------------------------------

def _P2():
    return ptm2d_model(2, 1, 0x3001, lights=[(0, 0, 16384, 1), (11585, 0, 11585, 1)])


def _P2Z():
    return ptm2d_model(2, 1, 0x3002, lights=[(0, 0, 16384, 1)], cf=(1, 0))


def _P2M():
    m = ptm2d_model(2, 2, 0x3003, lights=[(0, 0, 16384, 1)])
    m["meta"] = [(b"author", b"x"), (b"units", b"mm"), (b"x-a", b"1"), (b"x-ab", b"2")]
    return m


def _LF():
    return lf_model(triangle_ring, [(3, 2), (2, 1)], 0x3004, tau=2048, extents=[40000, 30000],
                    lights=[(0, 0, 16384, 1), (11585, 0, 11585, 1), (16384, 0, 0, 3), (0, 0, -16384, 2)])


def _LFN():
    return lf_model(triangle_ring, [(2, 1)], 0x3005, flags=HAS_DEPTH, tau=0, extents=[40000],
                    lights=[(0, 0, 16384, 1), (16384, 0, 0, 1)])


def _P25():
    # PTM_2D 25x10, LUMF (1500 bytes: 400 varied, then 1100 bytes of 0x80) and
    # CHRM zstd: the base of the block-size vectors
    m = ptm2d_model(25, 10, 0x3007, lights=[(0, 0, 16384, 1)], cf=(1, 0))
    c = m["cams"][0]
    c["planes"][b"LUMF"] = c["planes"][b"LUMF"][:400] + bytes([0x80]) * 1100
    return m


def _P131():
    return big_ptm2d(0x3008)


def _P3N():
    # profile 3 without horizon and visibility: MODL 01 09 00 00
    return p3_model(triangle_ring, [(3, 2)], 0x3011, horizon=0, visibility=0, extents=[40000],
                    plant_cam=None)


def _P3HV():
    # profile 3 with horizon and visibility, VDIR the octahedron of section 15.6
    return p3_model(triangle_ring, [(3, 2), (4, 2)], 0x3012, horizon=1, visibility=1,
                    vdir=dict(dirs=OCTA_DIRS, tris=OCTA_TRIS), extents=[40000, 30000], plant_cam=None)


def _P3Z():
    # as P3HV, every plane ZSTD
    return p3_model(triangle_ring, [(3, 2), (4, 2)], 0x3013, horizon=1, visibility=1,
                    vdir=dict(dirs=OCTA_DIRS, tris=OCTA_TRIS), extents=[40000, 30000], plant_cam=None,
                    cf=(1, 0))


def _P4(basis, k, layout, w, h, seed, **kw):
    m = p4_model(basis, k, layout, w, h, seed, **kw)
    m["lights"] = m["lights"][:3]
    return m


_P4_BASES = {
    "P4L": lambda: _P4(PTM6, 6, LUM, 3, 2, 0x3101),                   # PTM6 LUM: CHRM, QLIN of P + 3
    "P4R": lambda: _P4(HSH, 9, RGB, 3, 1, 0x3102, min_lz=655),        # HSH k = 9 RGB, P = 27
    "P4RBF": lambda: _P4(RBF, 2, MRGB, 2, 2, 0x3103, N=6, K=200000),  # RBF MRGB k = 2, N = 6
    "P4BIL": lambda: _P4(BILINEAR, 2, MRGB, 2, 2, 0x3104, G=3),       # BILINEAR MRGB k = 2, G = 3
    "P4Q9": lambda: _P4(QUAD9, 9, RGB, 1, 2, 0x3105),                 # QUAD9 RGB
    "P4S": lambda: _P4(SH, 4, LUM, 2, 1, 0x3106),                     # SH k = 4 LUM
    "P4M": lambda: _P4(PTM6, 6, LUM, 2, 1, 0x3107, meta=[(b"source", b"x.ptm")],
                       ganc=[(b"srcf", struct.pack("<II", 1, 0) + SRCF_RTI, 0, 0)]),
    "P4Z": lambda: _P4(PTM6, 6, LUM, 4, 3, 0x3108, cf=(1, 0)),        # every plane ZSTD
}

_BASES = {}


def base(name):
    if name not in _BASES:
        _BASES[name] = {"P2": _P2, "P2Z": _P2Z, "P2M": _P2M, "LF": _LF, "LFN": _LFN, "P25": _P25,
                        "P131": _P131, "P3N": _P3N, "P3HV": _P3HV, "P3Z": _P3Z,
                        **_P4_BASES}[name]()
    return copy.deepcopy(_BASES[name])


def B(name, mut=None, ents=None, hdr=None, post=None, **kw):
    m = base(name)
    if mut:
        mut(m)
    h, es = encode(m)
    if hdr:
        hdr(h)
    if ents:
        es = ents(es) or es
    data = serialize(h, es, **kw)
    if post:
        data = post(data)
    return data


def set_hdr(**f):
    def fn(h):
        h.update(f)
    return fn


def patch(off, b):
    def fn(d):
        d = bytearray(d)
        d[off:off + len(b)] = b
        return bytes(d)
    return fn


def find(es, t, cam=None):
    t = fourcc(t)
    for i, e in enumerate(es):
        if e["type"] == t and (cam is None or e["camera"] == cam):
            return i
    raise KeyError(t)


def ent_set(t, cam=None, **f):
    def fn(es):
        es[find(es, t, cam)].update(f)
    return fn


def ent_del(t, cam=None):
    def fn(es):
        del es[find(es, t, cam)]
    return fn


def cam_set(ci=0, **f):
    def fn(m):
        m["cams"][ci].update(f)
    return fn


def seq(*fns):
    def fn(x):
        for f in fns:
            r = f(x)
            if r is not None:
                x = r
        return x
    return fn


def flip_chunk_byte(t, cam, at=0, keep_index=True):
    """change one stored byte of a chunk, leaving its index crc as it was"""
    def fn(d):
        es = index_entries(d)
        e = next(e for e in es if e["type"] == fourcc(t) and e["camera"] == cam)
        d = bytearray(d)
        d[e["offset"] + at] ^= 0x01
        return bytes(d)
    return fn


def set_frame(t, make, ci=0):
    """replace the stored bytes of camera ci's plane t (a ZSTD chunk) with make(raw)"""
    def fn(m):
        c = m["cams"][ci]
        c.setdefault("frames", {})[t] = make(c["planes"][t])
    return fn


def reheader(raw, **kw):
    f = zstd_parse(zstd_compress(raw))
    return zstd_frame(f["block_bytes"], kw.pop("fcs", len(raw)), **kw)


def add_entry_after(t_after, cam_after, newe):
    def fn(es):
        es.insert(find(es, t_after, cam_after) + 1, newe)
    return fn


def move_entry(t, cam, t_after, cam_after):
    def fn(es):
        e = es.pop(find(es, t, cam))
        es.insert(find(es, t_after, cam_after) + 1, e)
    return fn


def swap_entries(t1, c1, t2, c2):
    def fn(es):
        i, j = find(es, t1, c1), find(es, t2, c2)
        es[i], es[j] = es[j], es[i]
    return fn


def text_mode(a, b):
    def fn(d):
        return d.replace(a, b)
    return fn


def bigcam_model():
    # 1183*1183*6 = 8396934 > 2^23: a single-segment LUMF frame has a window over 2^23
    m = ptm2d_model(1, 1, 0x3006, lights=[(0, 0, 16384, 1)], cf=(1, 0))
    c = m["cams"][0]
    c["width"] = c["height"] = 1183
    n = 1183 * 1183
    c["planes"] = {b"LUMF": bytes(6 * n), b"CHRM": bytes(3 * n)}
    raw = c["planes"][b"LUMF"]
    f = zstd_parse(zstd_compress(raw, 3))
    fr = zstd_frame(f["block_bytes"], len(raw), single=True, fcs_size=4)
    assert zstd_frame_check(fr, len(raw)) == ("R28", "window too large")
    c["frames"] = {b"LUMF": fr}
    return m


def gen_bigcam():
    m = bigcam_model()
    c = m["cams"][0]
    h, es = encode_lazy(m)
    return serialize(h, es)


def encode_lazy(m):
    # like encode, but the big planes are compressed at a low level to keep it quick
    c = m["cams"][0]
    es = [E(b"CAMS", GLOBAL, pack_cam(c)), E(b"LGHT", GLOBAL, pack_lght(m))]
    for t in (b"LUMF", b"CHRM"):
        raw = c["planes"][t]
        e = dict(type=fourcc(t), camera=0, codec=1, filter=0, reserved=0, raw=raw,
                 raw_length=len(raw), stored=c["frames"][t] if t in c["frames"] else zstd_compress(raw, 3))
        es.append(e)
    zstd_assert_legal(es[-1]["stored"], len(c["planes"][b"CHRM"]))
    h = dict(ident=IDENT, vmaj=1, vmin=0, header_size=64, profile=PTM_2D, flags=0,
             camera_count=1, reserved=0, index_offset=64)
    return h, es


def lit_overrun(raw):
    # compressed block: raw literals header claiming 5 literals, only 2 bytes follow
    return zstd_frame(zblock(2, bytes([5 << 3, 0x41, 0x42]), True), len(raw))


def short_frame(raw):
    f = zstd_parse(zstd_compress(raw[:-1]))
    return zstd_frame(f["block_bytes"], len(raw))


def long_frame(raw):
    f = zstd_parse(zstd_compress(raw + b"\x00"))
    return zstd_frame(f["block_bytes"], len(raw))


W1K = dict(single=False, wdesc=0x00, fcs_size=2)   # Window_Size 1 KiB: Block_Maximum_Size 1024


def lumf25(make):
    """a frame for the P25 LUMF (1500 bytes: raw[400:] is 1100 bytes of 0x80)"""
    def mk(raw):
        assert len(raw) == 1500 and raw[400:] == bytes([0x80]) * 1100
        return make(raw)
    return mk


def set_block_size(k, delta):
    """change the Block_Size field of block k of a frame by delta (one change)"""
    def fn(fr):
        f = zstd_parse(fr)
        pos = f["blocks"][k][2]
        bh = int.from_bytes(fr[pos:pos + 3], "little")
        bh = (bh & 7) | (((bh >> 3) + delta) << 3)
        return fr[:pos] + bh.to_bytes(3, "little") + fr[pos + 3:]
    return fn


def compressed_128k(raw):
    """a compressed block of Block_Size exactly 131072 (spec 1.0.1 section 7
    step 2: PTLF_E_ZSTD_DATA) in a frame whose Block_Maximum_Size is 131072,
    then a raw block; every other part of the frame is legal"""
    assert len(raw) == 131076
    blk = literals_only_block(raw_literals(raw[:131068]), False)
    assert len(blk) == 3 + (1 << 17)
    fr = zstd_frame(blk + zblock(0, raw[131068:], True), len(raw), fcs_size=4)
    f = zstd_parse(fr)
    assert f["window"] == 131076 and [b[:2] for b in f["blocks"]] == [(2, 1 << 17), (0, 8)]
    d = zstd_decompress(fr)   # libzstd >= 1.5.4 decodes it; older ones refuse it
    assert d is None or d == raw
    return fr


def two_raw(raw):
    return zstd_frame(zblock(0, raw[:400], False) + zblock(0, raw[400:], True), len(raw))


def raw_rle(raw, **kw):
    return zstd_frame(zblock(0, raw[:400], False) + zblock(1, raw[400:401], True, rle_size=1100),
                      len(raw), **kw)


def window_frame(wdesc):
    def mk(raw):
        f = zstd_parse(zstd_compress(raw))
        return zstd_frame(f["block_bytes"], len(raw), single=False, wdesc=wdesc, fcs_size=4)
    return mk


def bad_frame_mutations():
    return dict(
        no_fcs=lambda raw: zstd_compress(raw, stream_size=False),
        fcs_mismatch=lambda raw: zstd_compress(raw + b"\x07"),
        dictid=lambda raw: reheader(raw, dictid=7, did_size=1),
        trailing=lambda raw: zstd_compress(raw) + b"\x00\x01\x02",
        second=lambda raw: zstd_compress(raw) + zstd_compress(raw[:1]),
        skip_after=lambda raw: zstd_compress(raw) + struct.pack("<II", 0x184D2A50, 4) + b"skip",
        skip_before=lambda raw: struct.pack("<II", 0x184D2A5F, 4) + b"skip" + zstd_compress(raw),
        truncated=lambda raw: zstd_compress(raw)[:-2],
        bad_magic=lambda raw: b"\x29" + zstd_compress(raw)[1:],
        fhd_reserved=lambda raw: (lambda f: f[:4] + bytes([f[4] | 0x08]) + f[5:])(zstd_compress(raw)),
        reserved_block=lambda raw: zstd_frame(zblock(3, raw, True), len(raw)),
        bad_checksum=lambda raw: (lambda f: f[:-4] + struct.pack("<I", struct.unpack("<I", f[-4:])[0] ^ 1))(
            zstd_compress(raw, check=True)),
    )


def meta_raw(entries, count=None):
    out = struct.pack("<I", len(entries) if count is None else count)
    for k, v in entries:
        out += struct.pack("<HH", len(k), len(v)) + k + v
    return out


# the clause each profile 3 invalid vector is for (the checker's reason), as reviewed
P3_WHY = {
    'r04_p3_header_crc': 'header crc',
    'r06_p3_has_back': 'LIGHT_FIELD_MODEL combination',
    'r06_p3_no_depth': 'LIGHT_FIELD_MODEL combination',
    'r06_p3_two_cameras': 'LIGHT_FIELD_MODEL combination',
    'r06_profile_4': 'IMAGE_MODEL combination',
    'r10_p3_index_crc': 'index crc',
    'r11_p3_index_reserved': 'index reserved',
    'r12_modl_in_lf': '1.1 type forbidden outside profile 3',
    'r12_quan_in_ptm2d': '1.1 type forbidden outside profile 3',
    'r12_vdir_in_lf': '1.1 type forbidden outside profile 3',
    'r12_lumq_in_ptm2d': '1.1 type forbidden outside profile 3',
    'r12_hnrm_in_lf': '1.1 type forbidden outside profile 3',
    'r12_visb_in_ptm2d': '1.1 type forbidden outside profile 3',
    'r12_p3_lumf': 'LUMF/LUMB forbidden in profile 3',
    'r12_p3_lumb': 'LUMF/LUMB forbidden in profile 3',
    'r12_p3_hnrm_not_named': 'HNRM forbidden: MODL does not name it',
    'r12_p3_visb_not_named': 'VISB forbidden: MODL does not name it',
    'r12_p3_vdir_not_named': 'VDIR forbidden: MODL does not name it',
    'r12_p3_modl_horizon_0': 'HNRM forbidden: MODL does not name it',
    'r12_p3_modl_in_camera_group': 'wrong group',
    'r12_p3_lumq_global': 'wrong group',
    'r13_p3_quan_before_modl': 'order',
    'r13_p3_vdir_before_quan': 'order',
    'r13_p3_modl_before_topo': 'order',
    'r13_p3_lumq_before_dpth': 'order',
    'r13_p3_visb_before_hnrm': 'order',
    'r13_p3_ancillary_before_visb': 'order',
    'r13_p3_duplicate_lumq': 'order',
    'r14_visb_row_delta': 'VISB filter not NONE',
    'r14_visb_zstd_row_delta': 'VISB filter not NONE',
    'r14_modl_zstd': 'global chunk not RAW/NONE',
    'r14_quan_row_delta': 'global chunk not RAW/NONE',
    'r14_vdir_zstd': 'global chunk not RAW/NONE',
    'r17_p3_missing_modl': "missing (4294967295, b'MODL')",
    'r17_p3_missing_quan': "missing (4294967295, b'QUAN')",
    'r17_p3_missing_vdir': "missing (4294967295, b'VDIR') (named by MODL)",
    'r17_p3_missing_lumq': "missing (1, b'LUMQ')",
    'r17_p3_missing_hnrm': "missing (2, b'HNRM') (named by MODL)",
    'r17_p3_missing_visb': "missing (0, b'VISB') (named by MODL)",
    'r17_p3_missing_dpth': "missing (0, b'DPTH')",
    'r17_p3_missing_topo': "missing (4294967295, b'TOPO')",
    'r17_p3_modl_horizon_1': "missing (0, b'HNRM') (named by MODL)",
    'r19_modl_data': 'global crc',
    'r19_quan_data': 'global crc',
    'r19_vdir_data': 'global crc',
    'r21_p3_planar': 'C1 projection',
    'r21_p3_extent_0': 'C2 extent',
    'r21_p3_near_equals_far': 'C4 depth range',
    'r22_p3_front_scale': 'C6 front set in profile 3',
    'r22_p3_front_bias': 'C6 front set in profile 3',
    'r22_p3_back_scale': 'C6',
    'r23_p3_tau_1': 'L1 tau',
    'r23_p3_use_3': 'L3 use',
    'r23_p3_use_2': 'L3 use',
    'r26_p3_lumq_length': 'LUMQ length',
    'r26_p3_hnrm_length': 'plane length',
    'r26_p3_visb_length': 'VISB length',
    'r31_modl_length_15': 'MODL raw_length',
    'r31_modl_length_17': 'MODL raw_length',
    'r31_basis_0': 'P1 basis',
    'r31_basis_2': 'P1 basis',
    'r31_basis_255': 'P1 basis',
    'r31_coef_count_8': 'P2 coef_count',
    'r31_coef_count_10': 'P2 coef_count',
    'r31_horizon_2': 'P3 horizon',
    'r31_visibility_2': 'P4 visibility',
    'r31_visibility_255': 'P4 visibility',
    'r31_reserved_byte_4': 'MODL reserved',
    'r31_reserved_byte_15': 'MODL reserved',
    'r31_order_basis_before_reserved': 'P1 basis',
    'r32_quan_short': 'QUAN raw_length',
    'r32_quan_long': 'QUAN raw_length',
    'r32_scale_0': 'Q1 record 13',
    'r32_scale_over_q1': 'Q1 record 0',
    'r32_scale_over_q1_bias_min': 'Q1 record 26',
    'r32_scale_over_q1_bias_0': 'Q1 record 8',
    'r32_reserved': 'QUAN reserved record 20',
    'r32_order_q1_before_reserved': 'Q1 record 5',
    'r32_order_records_in_order': 'QUAN reserved record 3',
    'r33_vdir_short': 'VDIR raw_length < 8',
    'r33_d_3': 'V1 direction_count',
    'r33_d_2563': 'V1 direction_count',
    'r33_t_0': 'V1 triangle_count',
    'r33_t_over_2d': 'V1 triangle_count',
    'r33_length_extra_byte': 'V1 raw_length',
    'r33_length_t_9': 'V1 raw_length',
    'r33_direction_not_unit': 'V2 direction 3 not unit',
    'r33_direction_reserved': 'VDIR reserved direction 5',
    'r33_triangle_index_d': 'V3 triangle 4',
    'r33_triangle_repeated': 'V3 triangle 2',
    'r33_triangle_clockwise': 'V4 triangle 7 not counter-clockwise',
    'r33_triangle_degenerate': 'V4 triangle 1 not counter-clockwise',
    'r33_order_v2_before_reserved': 'V2 direction 2 not unit',
    'r33_order_directions_before_triangles': 'VDIR reserved direction 5',
    'r27_p3_lumq_data': 'chunk crc',
    'r27_p3_visb_crc': 'chunk crc',
    'r28_p3_hnrm_frame': 'frame does not end at stored_length',
    'r29_p3_visb_decodes_short': 'blocks decode to a length other than raw_length',
}


def invalid_vectors():
    Z = bad_frame_mutations()
    V = []

    def add(name, rule, desc, data, status=None, why=None, verify=None):
        """why: a substring the checker's reason must contain (the clause
        the vector is for); verify: the status verify gives when it differs
        from status (the two-fault ordering vectors of section 10)"""
        V.append(dict(name=name, rule=rule, status=status or STATUS[rule], desc=desc, mk=data,
                      why=why or P3_WHY.get(name), verify=verify))

    add("r01_empty", "R1", "empty file", lambda: b"")
    add("r01_truncated_40", "R1", "valid PTM_2D cut to 40 bytes", lambda: B("P2")[:40])
    add("r01_truncated_63", "R1", "valid PTM_2D cut to 63 bytes", lambda: B("P2")[:63])
    add("r01_truncated_11", "R1",
        "valid PTM_2D cut to 11 bytes, inside the identifier (R1 before the identifier is looked at, section 4)",
        lambda: B("P2")[:11])
    add("r02_first_byte", "R2", "identifier byte 0 is 0xAC instead of 0xAB", lambda: B("P2", post=patch(0, b"\xac")))
    add("r02_crlf_to_lf", "R2", "text-mode damage CR LF -> LF over the whole file",
        lambda: B("P2", post=text_mode(b"\r\n", b"\n")))
    add("r02_lf_to_crlf", "R2", "text-mode damage LF -> CR LF over the whole file",
        lambda: B("P2", post=text_mode(b"\n", b"\r\n")))
    add("r02_ptlf_2", "R2", "identifier reads 'PTLF 2'", lambda: B("P2", post=seq(patch(6, b"2"), fix_header_crc)))
    add("r03_version_2_0", "R3", "version 2.0", lambda: B("P2", hdr=set_hdr(vmaj=2)))
    add("r04_header_crc", "R4", "header_crc with one bit flipped",
        lambda: B("P2", post=lambda d: patch(60, bytes([d[60] ^ 0x10]))(d)))
    add("r04_stale_crc", "R4", "file_size changed by +1, header_crc not updated (R4 precedes R7)",
        lambda: B("P2", post=lambda d: patch(48, struct.pack("<Q", len(d) + 1))(d)))
    add("r05_header_reserved", "R5", "header reserved field (offset 36) = 1", lambda: B("P2", hdr=set_hdr(reserved=1)))
    add("r05_flag_bit2", "R5", "flags bit 2 set (PTM_2D; R5 precedes the R6 profile/flags check)",
        lambda: B("P2", hdr=set_hdr(flags=4)))
    add("r05_flag_bit31", "R5", "flags bit 31 set (PTM_2D)", lambda: B("P2", hdr=set_hdr(flags=1 << 31)))
    add("r06_header_size_68", "R6", "header_size 68", lambda: B("P2", hdr=set_hdr(header_size=68)))
    add("r06_index_offset_128", "R6", "index_offset 128", lambda: B("P2", hdr=set_hdr(index_offset=128)))
    add("r06_profile_3", "R6", "profile 3", lambda: B("P2", hdr=set_hdr(profile=3)))
    add("r06_profile_0", "R6", "profile 0", lambda: B("P2", hdr=set_hdr(profile=0)))
    add("r06_camera_count_0", "R6", "camera_count 0 (PTM_2D)", lambda: B("P2", hdr=set_hdr(camera_count=0)))
    add("r06_camera_count_16385", "R6", "camera_count 16385 (LIGHT_FIELD)",
        lambda: B("LFN", hdr=set_hdr(camera_count=16385)))
    add("r06_ptm2d_two_cameras", "R6", "PTM_2D with camera_count 2", lambda: B("P2", hdr=set_hdr(camera_count=2)))
    add("r06_ptm2d_has_depth", "R6", "PTM_2D with flags HAS_DEPTH", lambda: B("P2", hdr=set_hdr(flags=2)))
    add("r06_ptm2d_has_back", "R6", "PTM_2D with flags HAS_BACK", lambda: B("P2", hdr=set_hdr(flags=1)))
    add("r06_lf_two_cameras", "R6", "LIGHT_FIELD with camera_count 2", lambda: B("LFN", hdr=set_hdr(camera_count=2)))
    add("r06_lf_no_depth", "R6", "LIGHT_FIELD with flags HAS_BACK only (no HAS_DEPTH)",
        lambda: B("LFN", hdr=set_hdr(flags=1)))
    add("r06_chunk_count_2", "R6", "chunk_count 2", lambda: B("P2", hdr=set_hdr(chunk_count=2)))
    add("r06_chunk_count_131073", "R6", "chunk_count 131073", lambda: B("P2", hdr=set_hdr(chunk_count=131073)))
    add("r07_cut_last_chunk", "R7", "file cut in the middle of the last chunk, file_size unchanged",
        lambda: (lambda d: d[:len(d) - 3])(B("P2")))
    add("r07_header_only", "R7", "only the 64 header bytes of a valid file", lambda: B("P2")[:64])
    add("r08_one_trailing_byte", "R8", "one byte appended", lambda: B("P2") + b"\x00")
    add("r09_chunk_count_13", "R9", "chunk_count 13: 64+40*13 = 584 > file_size 582 (v01-sized file)",
        lambda: serialize(*(lambda h, es: (dict(h, chunk_count=13), es))(*encode(ptm2d_model(2, 1, 0x1001)))))
    add("r09_chunk_count_1000", "R9", "chunk_count 1000", lambda: B("P2", hdr=set_hdr(chunk_count=1000)))
    add("r10_index_crc", "R10", "index_crc with one bit flipped",
        lambda: B("P2", post=seq(lambda d: patch(56, bytes([d[56] ^ 1]))(d), fix_header_crc)))
    add("r10_index_byte", "R10", "an index byte (CHRM crc) changed, index_crc not updated",
        lambda: B("P2", post=lambda d: patch(64 + 3 * 40 + 12, bytes([d[64 + 3 * 40 + 12] ^ 0x80]))(d)))
    add("r11_index_reserved", "R11", "reserved u16 of index entry 2 (LUMF) = 1",
        lambda: B("P2", ents=ent_set(b"LUMF", reserved=1)))
    def anc(t, cam, raw=b"\x01\x02\x03", codec=0, filt=0):
        e = dict(type=fourcc(t), camera=cam, codec=codec, filter=filt, reserved=0, raw=raw,
                 raw_length=len(raw), stored=raw)
        return e

    def anc_zstd(t, cam, raw, trailing=b""):
        fr = zstd_compress(raw)
        zstd_assert_legal(fr, len(raw))
        return dict(type=fourcc(t), camera=cam, codec=1, filter=0, reserved=0, raw=raw,
                    raw_length=len(raw), stored=fr + trailing)
    add("r12_unknown_critical", "R12", "unknown critical type 'ABCD' in the global group after LGHT",
        lambda: B("P2", ents=add_entry_after(b"LGHT", GLOBAL, anc(b"ABCD", GLOBAL))))
    add("r12_type_digit", "R12", "type '9xyz' (first byte not a letter), camera 0 after CHRM",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc(b"9xyz", 0))))
    add("r12_type_underscore", "R12", "type '_abc' (0x5F between the letter ranges), global",
        lambda: B("P2", ents=add_entry_after(b"LGHT", GLOBAL, anc(b"_abc", GLOBAL))))
    add("r12_lumb_in_ptm2d", "R12", "LUMB chunk in a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"LUMF", 0, anc(b"LUMB", 0, bytes(72)))))
    add("r12_dpth_in_ptm2d", "R12", "DPTH chunk in a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc(b"DPTH", 0, bytes(24)))))
    add("r12_topo_in_ptm2d", "R12", "TOPO chunk in a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"LGHT", GLOBAL, anc(b"TOPO", GLOBAL, struct.pack("<I3H", 1, 0, 0, 0)))))
    add("r12_lumb_without_has_back", "R12", "LIGHT_FIELD without HAS_BACK carrying a LUMB for camera 0",
        lambda: B("LFN", ents=add_entry_after(b"LUMF", 0, anc(b"LUMB", 0, bytes(36)))))
    add("r12_camera_out_of_range", "R12", "CHRM with camera 1 in a one-camera file",
        lambda: B("P2", ents=ent_set(b"CHRM", 0, camera=1)))
    add("r12_cams_in_camera_group", "R12", "CAMS with camera 0 (a global type in a camera group)",
        lambda: B("P2", ents=ent_set(b"CAMS", camera=0)))
    add("r12_lumf_global", "R12", "LUMF with camera 0xFFFFFFFF (a plane type in the global group)",
        lambda: B("P2", ents=ent_set(b"LUMF", camera=GLOBAL)))

    add("r13_swap_lumf_chrm", "R13", "LUMF and CHRM of camera 0 swapped (index and data)",
        lambda: B("P2", ents=swap_entries(b"LUMF", 0, b"CHRM", 0)))
    add("r13_swap_cams_lght", "R13", "CAMS and LGHT swapped",
        lambda: B("P2", ents=swap_entries(b"CAMS", GLOBAL, b"LGHT", GLOBAL)))
    add("r13_duplicate_chrm", "R13", "CHRM of camera 0 twice",
        lambda: B("P2", ents=lambda es: es.insert(find(es, b"CHRM", 0), copy.deepcopy(es[find(es, b"CHRM", 0)]))))
    add("r13_camera_groups_swapped", "R13", "group of camera 1 before the group of camera 0",
        lambda: B("LFN", ents=lambda es: [e for e in es if e["camera"] == GLOBAL] +
                  [e for e in es if e["camera"] == 1] + [e for e in es if e["camera"] not in (GLOBAL, 1)]))
    add("r13_global_after_camera", "R13", "LGHT (global) after the group of camera 0",
        lambda: B("P2", ents=move_entry(b"LGHT", GLOBAL, b"CHRM", 0)))
    add("r13_ancillary_before_critical", "R13", "ancillary 'xtra' before CHRM in camera 0's group",
        lambda: B("P2", ents=add_entry_after(b"LUMF", 0, anc(b"xtra", 0))))
    add("r13_ancillary_lexicographic", "R13",
        "camera 0 ancillary 'abcz' then 'zaaa' (lexicographic, but numerically 0x7a636261 > 0x6161617a)",
        lambda: B("P2", ents=seq(add_entry_after(b"CHRM", 0, anc(b"abcz", 0)),
                                 add_entry_after(b"abcz", 0, anc(b"zaaa", 0)))))
    add("r13_ancillary_duplicate", "R13", "global ancillary 'xtra' twice",
        lambda: B("P2", ents=seq(add_entry_after(b"LGHT", GLOBAL, anc(b"xtra", GLOBAL)),
                                 add_entry_after(b"xtra", GLOBAL, anc(b"xtra", GLOBAL)))))

    add("r14_codec_2", "R14", "LUMF codec 2", lambda: B("P2", ents=ent_set(b"LUMF", codec=2)))
    add("r14_filter_2", "R14", "CHRM filter 2", lambda: B("P2", ents=ent_set(b"CHRM", filter=2)))
    add("r14_global_zstd", "R14", "LGHT stored as a (well-formed) zstd frame",
        lambda: B("P2", mut=lambda m: m.update(gcf={b"LGHT": (1, 0)})))
    add("r14_global_row_delta", "R14", "CAMS with filter ROW_DELTA",
        lambda: B("P2", ents=ent_set(b"CAMS", filter=1)))
    add("r14_global_ancillary_zstd", "R14", "global ancillary chunk 'xtra' with codec ZSTD (X2: global chunks are RAW/NONE)",
        lambda: B("P2", mut=lambda m: m.update(ganc=[(b"xtra", bytes(40), 1, 0)])))
    add("r15_raw_length_mismatch", "R15", "RAW LUMF with raw_length = stored_length + 1",
        lambda: B("P2", ents=lambda es: es[find(es, b"LUMF")].update(raw_length=len(es[find(es, b"LUMF")]["stored"]) + 1)))
    add("r15_stored_length_zero", "R15", "ZSTD LUMF with stored_length 0 (empty stored bytes)",
        lambda: B("P2Z", ents=ent_set(b"LUMF", stored=b"")))
    add("r15_zstd_over_bound", "R15", "ZSTD CHRM of raw_length 6 with stored_length 1031 > 6+0+1024",
        lambda: B("P2Z", ents=lambda es: es[find(es, b"CHRM", 0)].update(
            stored=es[find(es, b"CHRM", 0)]["stored"] + bytes(1031 - len(es[find(es, b"CHRM", 0)]["stored"])))))
    add("r16_offset_plus_64", "R16", "CHRM placed 64 bytes later than prescribed (offsets, file_size consistent)",
        lambda: B("P2", ents=ent_set(b"CHRM", gap=64)))
    add("r16_first_chunk_unaligned", "R16", "first chunk right after the index at 224 instead of 256",
        lambda: B("P2", first_offset=224))
    add("r16_no_padding", "R16", "CHRM directly after LUMF without padding (unaligned offset)",
        lambda: B("P2", ents=ent_set(b"LUMF", no_pad_after=True)))
    add("r17_missing_chrm", "R17", "PTM_2D without CHRM", lambda: B("P2", ents=ent_del(b"CHRM")))
    add("r17_missing_lumf", "R17", "PTM_2D without LUMF", lambda: B("P2", ents=ent_del(b"LUMF")))
    add("r17_missing_lght", "R17", "PTM_2D without LGHT", lambda: B("P2", ents=ent_del(b"LGHT")))
    add("r17_missing_cams", "R17", "PTM_2D without CAMS", lambda: B("P2", ents=ent_del(b"CAMS")))
    add("r17_missing_topo", "R17", "LIGHT_FIELD without TOPO", lambda: B("LFN", ents=ent_del(b"TOPO")))
    add("r17_missing_dpth", "R17", "LIGHT_FIELD, camera 2 without DPTH", lambda: B("LFN", ents=ent_del(b"DPTH", 2)))
    add("r17_missing_lumb", "R17", "LIGHT_FIELD with HAS_BACK, camera 1 without LUMB",
        lambda: B("LF", ents=ent_del(b"LUMB", 1)))
    add("r17_missing_camera_group", "R17", "LIGHT_FIELD, no chunks at all for the last camera",
        lambda: B("LFN", ents=lambda es: [e for e in es if e["camera"] != 2]))
    add("r18_bytes_after_last_chunk", "R18", "5 bytes after the last chunk, counted in file_size",
        lambda: B("P2", trailing=b"\x00\x00\x00\x00\x00"))
    add("r18_last_chunk_past_end", "R18", "last chunk (ZSTD CHRM) stored_length 8 more than the file holds",
        lambda: B("P2Z", ents=lambda es: es[-1].update(stored_length=len(es[-1]["stored"]) + 8)))
    add("r19_cams_crc", "R19", "CAMS index crc wrong (index_crc recomputed)",
        lambda: B("P2", ents=lambda es: es[0].update(crc=crc32c(es[0]["stored"]) ^ 1)))
    add("r19_lght_data", "R19", "one LGHT data byte changed, its crc left", lambda: B("P2", post=flip_chunk_byte(b"LGHT", GLOBAL, 9)))
    add("r19_topo_data", "R19", "one TOPO data byte changed, its crc left", lambda: B("LFN", post=flip_chunk_byte(b"TOPO", GLOBAL, 4)))
    add("r19_meta_data", "R19", "one META key byte changed, its crc left", lambda: B("P2M", post=flip_chunk_byte(b"META", GLOBAL, 12)))
    add("r19_global_ancillary_crc", "R19", "global ancillary 'xtra' with a wrong crc (R19 covers global ancillary chunks)",
        lambda: B("P2", mut=lambda m: m.update(ganc=[(b"xtra", b"ancillary", 0, 0)]),
                  ents=lambda es: es[find(es, b"xtra")].update(crc=crc32c(b"ancillary") ^ 0x100)))
    add("r20_cams_extra_record", "R20", "CAMS with 2 records (288 bytes) in a one-camera file",
        lambda: B("P2", mut=lambda m: m.update(cams_raw=pack_cam(m["cams"][0]) * 2)))
    add("r20_cams_short", "R20", "CAMS of 143 bytes", lambda: B("P2", mut=lambda m: m.update(cams_raw=pack_cam(m["cams"][0])[:143])))

    def lfc(ci, **f):
        return cam_set(ci, **f)
    add("r21_width_0", "R21", "width 0", lambda: B("P2", mut=cam_set(0, width=0)))
    add("r21_width_9000", "R21", "width 9000", lambda: B("P2", mut=cam_set(0, width=9000)))
    add("r21_height_8193", "R21", "height 8193", lambda: B("P2", mut=cam_set(0, height=8193)))
    add("r21_ptm2d_parabolic", "R21", "PTM_2D camera with projection PARABOLIC", lambda: B("P2", mut=cam_set(0, projection=1)))
    add("r21_lf_planar", "R21", "LIGHT_FIELD camera 2 with projection PLANAR", lambda: B("LFN", mut=lfc(2, projection=0)))
    add("r21_projection_2", "R21", "PTM_2D camera with projection 2", lambda: B("P2", mut=cam_set(0, projection=2)))
    add("r21_extent_0", "R21", "LIGHT_FIELD extent_q16 0", lambda: B("LFN", mut=lfc(1, extent=0)))
    add("r21_extent_65537", "R21", "LIGHT_FIELD extent_q16 65537", lambda: B("LFN", mut=lfc(0, extent=65537)))
    add("r21_ptm2d_extent", "R21", "PTM_2D extent_q16 65535", lambda: B("P2", mut=cam_set(0, extent=65535)))

    def lfframe(ci, fn):
        return lambda m: fn(m["cams"][ci])

    def stretch(c):   # |x|^2 = 2^60 (1 + 2^-10)^2: off by ~2^51 > 2^50
        c["ax"] = [v + (v >> 10) for v in c["ax"]]

    def skew(c):      # y tilted towards x by 2^-9: x.y ~ 2^51 > 2^50
        c["ay"] = [a + (b >> 9) for a, b in zip(c["ay"], c["ax"])]

    def lefthanded(c):
        c["ax"] = [-v for v in c["ax"]]
    add("r21_axis_not_unit", "R21", "camera 1 axis_x 2^-10 too long (|x.x-2^60| > 2^50)",
        lambda: B("LFN", mut=lfframe(1, stretch)))
    add("r21_axes_not_orthogonal", "R21", "camera 2 axis_y tilted towards axis_x (|x.y| > 2^50)",
        lambda: B("LFN", mut=lfframe(2, skew)))
    add("r21_left_handed", "R21", "camera 0 axis_x negated: orthonormal but det < 0",
        lambda: B("LFN", mut=lfframe(0, lefthanded)))
    add("r21_ptm2d_frame_rotated", "R21", "PTM_2D frame a 90-degree rotation about z (orthonormal, not identity)",
        lambda: B("P2", mut=cam_set(0, ax=[0, Q30, 0], ay=[-Q30, 0, 0])))
    add("r21_ptm2d_position", "R21", "PTM_2D position (0,0,1)", lambda: B("P2", mut=cam_set(0, pos=[0, 0, 1])))
    add("r21_ptm2d_depth_range", "R21", "PTM_2D depth_far_q16 65536", lambda: B("P2", mut=cam_set(0, far=65536)))
    add("r21_near_equals_far", "R21", "LIGHT_FIELD depth_near = depth_far",
        lambda: B("LFN", mut=lambda m: m["cams"][1].update(near=m["cams"][1]["far"])))
    add("r21_near_negative", "R21", "LIGHT_FIELD depth_near_q16 -1", lambda: B("LFN", mut=lfc(2, near=-1)))

    def setk(key, k, v, ci=0):
        def fn(m):
            m["cams"][ci][key][k] = v
        return fn
    add("r21_scale_zero", "R21", "front_scale_q24[3] = 0", lambda: B("P2", mut=setk("fs", 3, 0)))
    add("r21_scale_over_c5", "R21", "front scale 524289 with bias -1: 524289*256 > 2^27",
        lambda: B("P2", mut=seq(setk("fs", 0, 524289), setk("fb", 0, -1))))
    add("r21_scale_over_c5_bias_min", "R21", "front scale 4065 with bias -32768: 4065*33023 > 2^27",
        lambda: B("P2", mut=seq(setk("fs", 5, 4065), setk("fb", 5, -32768))))
    add("r21_back_scale_over_c5", "R21", "HAS_BACK set, camera 2 back scale 262145 with bias 257",
        lambda: B("LF", mut=seq(setk("bs", 4, 262145, 2), setk("bb", 4, 257, 2))))
    add("r22_camera_reserved", "R22", "camera record reserved byte 10 = 1", lambda: B("P2", mut=cam_set(0, reserved=b"\0\1\0")))
    add("r22_back_scale_without_back", "R22", "PTM_2D back_scale_q24[0] = 1 (reserved without HAS_BACK)",
        lambda: B("P2", mut=setk("bs", 0, 1)))
    add("r22_back_bias_without_back", "R22", "PTM_2D back_bias[5] = -1 (reserved without HAS_BACK)",
        lambda: B("P2", mut=setk("bb", 5, -1)))

    def lights(fn):
        def mut(m):
            fn(m)
        return mut
    add("r23_light_count_mismatch", "R23", "light_count 3 with 2 light records", lambda: B("P2", mut=lambda m: m.update(light_count=3)))
    add("r23_lght_short", "R23", "LGHT of 4 bytes", lambda: B("P2", mut=lambda m: m.update(lght_raw=b"\0\0\0\0")))
    add("r23_light_not_unit", "R23", "light (16392,0,0): |v|^2-2^28 = 262208 > 2^18",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 1), (16392, 0, 0, 1)])))
    add("r23_tau_16384", "R23", "LIGHT_FIELD tau_q14 16384", lambda: B("LFN", mut=lambda m: m.update(tau=16384)))
    add("r23_tau_in_ptm2d", "R23", "PTM_2D tau_q14 1", lambda: B("P2", mut=lambda m: m.update(tau=1)))
    add("r23_use_zero", "R23", "a light with use 0", lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 0)])))
    add("r23_use_back_without_back", "R23", "PTM_2D light with use 3 (bit 1 without HAS_BACK)",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 3)])))
    add("r23_use_reserved_bit", "R23", "light use 0x05 (reserved bit 2)",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 5)])), "PTLF_E_RESERVED")
    add("r23_light_reserved_byte", "R23", "light record reserved byte = 1",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 1, 1)])), "PTLF_E_RESERVED")
    add("r23_lght_reserved", "R23", "LGHT reserved u16 = 1",
        lambda: B("P2", mut=lambda m: m.update(lght_res=1)), "PTLF_E_RESERVED")
    assert (8 + 8 * (2 ** 29 + 1)) & 0xFFFFFFFF == 16
    add("r23_light_count_wraps_32bit", "R23",
        "light_count 2^29+1 with raw_length 16 (one record): 8 + 8*light_count wraps to 16 in 32 bits (L0)",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 1)], light_count=2 ** 29 + 1)),
        why="L0 light_count")
    add("r23_light_count_65537", "R23",
        "light_count 65537 with 65537 legal records, raw_length 524304 = 8 + 8*65537 (L0: light_count <= 65536)",
        lambda: B("P2", mut=lambda m: m.update(lights=[(0, 0, 16384, 1)] * 65537)), why="L0 light_count")

    def tris(t, count=None):
        def fn(m):
            m["tris"] = t
            if count is not None:
                m["tri_count"] = count
        return fn
    TT = [(0, 1, 2), (0, 2, 1)]
    add("r24_length_mismatch", "R24", "TOPO triangle_count 2 with 1 triangle",
        lambda: B("LFN", mut=tris(TT[:1], 2)))
    add("r24_triangle_count_0", "R24", "TOPO triangle_count 0 (raw_length 4)", lambda: B("LFN", mut=tris([])))
    add("r24_triangle_count_7", "R24", "TOPO with 7 triangles for 3 cameras (> 2*camera_count)",
        lambda: B("LFN", mut=tris(TT * 3 + [TT[0]])))
    add("r24_camera_out_of_range", "R24", "triangle (0,1,3) with camera_count 3", lambda: B("LFN", mut=tris(TT[:1] + [(0, 1, 3)])))
    add("r24_topo_short", "R24", "TOPO of 2 bytes (raw_length < 4)", lambda: B("LFN", mut=lambda m: m.update(topo_raw=b"\x01\x00")))
    add("r24_repeated_camera", "R24", "triangle (2,1,2)", lambda: B("LFN", mut=tris([(2, 1, 2)] + TT[1:])))
    MB = [(b"author", b"x"), (b"units", b"mm"), (b"x-a", b"1"), (b"x-ab", b"2")]

    def meta(raw):
        return lambda m: m.update(meta_raw=raw)
    add("r25_keys_unsorted", "R25", "META keys 'units' before 'author'",
        lambda: B("P2M", mut=meta(meta_raw([MB[1], MB[0], MB[2], MB[3]]))))
    add("r25_prefix_after", "R25", "META key 'x-ab' before its prefix 'x-a'",
        lambda: B("P2M", mut=meta(meta_raw([MB[0], MB[1], MB[3], MB[2]]))))
    add("r25_duplicate_key", "R25", "META key 'units' twice", lambda: B("P2M", mut=meta(meta_raw([MB[0], MB[1], MB[1]]))))
    add("r25_key_space", "R25", "META key 'my key' (0x20)", lambda: B("P2M", mut=meta(meta_raw([MB[0], (b"my key", b"v")]))))
    add("r25_key_0x7f", "R25", "META key with byte 0x7F", lambda: B("P2M", mut=meta(meta_raw([MB[0], (b"x\x7f", b"v")]))))
    add("r25_key_length_0", "R25", "META entry with key_length 0", lambda: B("P2M", mut=meta(meta_raw([(b"", b"v"), MB[0]]))))
    add("r25_entry_count_0", "R25", "META entry_count 0 (raw_length 4)", lambda: B("P2M", mut=meta(meta_raw([]))))
    add("r25_count_too_big", "R25", "META entry_count 5 with 4 entries", lambda: B("P2M", mut=meta(meta_raw(MB, 5))))
    add("r25_trailing_byte", "R25", "META with one byte after its last entry", lambda: B("P2M", mut=meta(meta_raw(MB) + b"\0")))
    add("r25_meta_short", "R25", "META of 3 bytes (raw_length < 4)", lambda: B("P2M", mut=meta(b"\x01\x00\x00")))
    add("r25_value_overrun", "R25", "META last value_length 1 past raw_length",
        lambda: B("P2M", mut=meta(meta_raw(MB)[:-1])))
    add("r26_lumf_raw_length", "R26", "RAW LUMF of 18 bytes (6*2*1 + 6) for a 2x1 camera",
        lambda: B("P2", mut=lambda m: m["cams"][0]["planes"].update({b"LUMF": m["cams"][0]["planes"][b"LUMF"] + bytes(6)})))
    add("r26_dpth_short", "R26", "RAW DPTH of 2*w*h - 2 bytes (LIGHT_FIELD camera 2)",
        lambda: B("LFN", mut=lambda m: m["cams"][2]["planes"].update({b"DPTH": m["cams"][2]["planes"][b"DPTH"][:-2]})))
    add("r26_ancillary_row_delta", "R26",
        "camera 0 ancillary 'xtra' RAW/ROW_DELTA with raw_length 3, not a multiple of width 2",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc(b"xtra", 0, b"\x01\x02\x03", filt=1))))
    add("r26_zstd_raw_length", "R26", "ZSTD CHRM whose raw_length field (and frame content size) is 7 for 6",
        lambda: B("P2Z", mut=lambda m: m["cams"][0]["planes"].update({b"CHRM": m["cams"][0]["planes"][b"CHRM"] + b"\x05"})))
    add("r27_lumf_data", "R27", "one LUMF data byte changed (RAW), its crc left",
        lambda: B("P2", post=flip_chunk_byte(b"LUMF", 0, 5)))
    add("r27_chrm_crc", "R27", "last chunk's (CHRM) index crc wrong (index_crc recomputed)",
        lambda: B("P2", ents=lambda es: es[-1].update(crc=crc32c(es[-1]["stored"]) ^ 0x80000000)))
    add("r27_zstd_data", "R27", "one byte of a ZSTD CHRM frame changed, its crc left",
        lambda: B("P2Z", post=flip_chunk_byte(b"CHRM", 0, 6)))
    add("r27_ancillary_crc", "R27", "per-camera ancillary 'xtra' with a wrong crc (decoded in phase D)",
        lambda: B("P2", mut=lambda m: m["cams"][0].update(anc=[(b"xtra", b"ancillary", 0, 0)]),
                  ents=lambda es: es[-1].update(crc=crc32c(b"ancillary") ^ 1)))
    add("r28_no_content_size", "R28", "LUMF frame without Frame_Content_Size (zstd from a pipe)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["no_fcs"])))
    add("r28_content_size_mismatch", "R28", "CHRM frame with Frame_Content_Size raw_length+1",
        lambda: B("P2Z", mut=set_frame(b"CHRM", Z["fcs_mismatch"])))
    add("r28_dictionary_id", "R28", "LUMF frame with Dictionary_ID 7",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["dictid"])))
    add("r28_window_2_24", "R28", "LUMF non-single-segment frame, window 2^24",
        lambda: B("P2Z", mut=set_frame(b"LUMF", window_frame(0x70))))
    add("r28_window_just_over", "R28", "LUMF non-single-segment frame, window 2^23 + 2^20",
        lambda: B("P2Z", mut=set_frame(b"LUMF", window_frame(0x69))))
    add("r28_single_segment_over", "R28",
        "PTM_2D 1183x1183: single-segment LUMF frame, window = content size 8396934 > 2^23",
        gen_bigcam)
    add("r28_trailing_garbage", "R28", "LUMF frame followed by 3 garbage bytes (inside stored_length)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["trailing"])))
    add("r28_second_frame", "R28", "CHRM frame followed by a second complete frame",
        lambda: B("P2Z", mut=set_frame(b"CHRM", Z["second"])))
    add("r28_skippable_after", "R28", "LUMF frame followed by a skippable frame",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["skip_after"])))
    add("r28_skippable_before", "R28", "skippable frame before the LUMF frame",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["skip_before"])))
    add("r28_bad_magic", "R28", "LUMF frame whose magic number starts 0x29 instead of 0x28",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["bad_magic"])))
    add("r28_fhd_reserved_bit", "R28", "LUMF frame with the Frame_Header_Descriptor reserved bit (bit 3) set",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["fhd_reserved"])))
    add("r28_ancillary_frame", "R28", "camera 0 ancillary 'xtra' ZSTD frame followed by one garbage byte",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc_zstd(b"xtra", 0, bytes(range(20)), b"\x00"))))
    add("r28_truncated_frame", "R28", "LUMF frame missing its last 2 bytes (frame ends past stored_length)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["truncated"])))
    add("r29_literals_overrun", "R29", "CHRM compressed block whose raw literals claim 5 bytes, block holds 2",
        lambda: B("P2Z", mut=set_frame(b"CHRM", lit_overrun)))
    add("r29_decodes_short", "R29", "LUMF frame with content size raw_length whose blocks give raw_length-1 bytes",
        lambda: B("P2Z", mut=set_frame(b"LUMF", short_frame)))
    add("r29_reserved_block_type", "R29",
        "LUMF frame whose only block has the reserved Block_Type 3 (its Block_Size ends the frame at stored_length)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["reserved_block"])))
    add("r29_content_checksum", "R29", "LUMF frame with a wrong Content_Checksum (decoders MUST verify it: section 7, 1.0.1)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", Z["bad_checksum"])))
    add("r29_decodes_long", "R29", "LUMF frame with content size raw_length whose blocks give raw_length+1 bytes",
        lambda: B("P2Z", mut=set_frame(b"LUMF", long_frame)))

    # spec 1.0.1 section 7 step 2: Block_Maximum_Size = min(Window_Size, 131072)
    add("r29_raw_block_over_window", "R29",
        "LUMF frame with a 1 KiB window (Window_Descriptor 0x00, not single-segment, content size 1500) "
        "whose one raw block holds 1500 bytes (Block_Maximum_Size 1024; libzstd 1.5.4 accepts it)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: zstd_frame(zblock(0, raw, True), 1500, **W1K)))),
        why="Block_Size over Block_Maximum_Size")
    add("r29_rle_block_over_window", "R29",
        "LUMF frame with a 1 KiB window: a raw block of 400 bytes, then an RLE block of 1100 regenerated "
        "bytes (its Block_Size, over Block_Maximum_Size 1024, though it stores 1 byte; libzstd 1.5.4 accepts it)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: raw_rle(raw, **W1K)))),
        why="Block_Size over Block_Maximum_Size")
    add("r29_raw_block_over_128k", "R29",
        "PTM_2D 3x7282: single-segment LUMF frame (window 131076) whose one raw block holds all 131076 bytes, "
        "over the absolute Block_Maximum_Size 131072",
        lambda: B("P131", mut=set_frame(b"LUMF", lambda raw: zstd_frame(zblock(0, raw, True), len(raw), fcs_size=4))),
        why="Block_Size over Block_Maximum_Size")
    add("r29_compressed_block_over_window", "R29",
        "LUMF frame with a 1 KiB window: a raw block of 400, then a compressed block of Block_Size 4 "
        "(RLE literals section of 1100 bytes, 0 sequences) that decompresses to 1100 > 1024",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: zstd_frame(
            zblock(0, raw[:400], False) + literals_only_block(rle_literals(0x80, 1100), True), 1500, **W1K)))),
        why="decompresses over Block_Maximum_Size")
    add("r29_compressed_block_128k", "R29",
        "PTM_2D 3x7282: single-segment LUMF frame (window 131076, Block_Maximum_Size 131072) whose first "
        "block is a compressed block of Block_Size 131072 (raw literals section of 131068 bytes, 0 "
        "sequences; it decodes to 131068), then a raw block of 8 (spec 1.0.1: DATA; libzstd 1.5.4 decodes it)",
        lambda: B("P131", mut=set_frame(b"LUMF", compressed_128k)),
        why="Block_Size 131072")
    # the walk (step 1) after a changed Block_Size
    add("r28_block_size_last_minus_1", "R28",
        "LUMF frame of two raw blocks (400, 1100) whose last Block_Size reads 1099: the walk ends one byte "
        "before stored_length (W5), though the blocks would also decode to 1499 bytes",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: set_block_size(1, -1)(two_raw(raw))))),
        why="does not end at stored_length")
    add("r28_block_size_last_plus_1", "R28",
        "LUMF frame of two raw blocks (400, 1100) whose last Block_Size reads 1101: the block does not fit "
        "before stored_length (W2)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: set_block_size(1, 1)(two_raw(raw))))),
        why="truncated block")
    add("r28_block_size_first_minus_1", "R28",
        "LUMF frame of two raw blocks (400, 1100) whose first Block_Size reads 399: the walk reads its next "
        "block header from the last content byte and the real header, a raw block too long to fit (W2)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: set_block_size(0, -1)(two_raw(raw))))),
        why="truncated block")
    add("r29_rle_block_size_minus_1", "R29",
        "LUMF frame of a raw block of 400 and an RLE block whose Block_Size reads 1099: the walk is unchanged "
        "(an RLE block stores 1 byte), the blocks decode to 1499 bytes for raw_length 1500",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: set_block_size(1, -1)(raw_rle(raw))))),
        why="other than raw_length")
    # two faults in one frame: every step-1 fault before any step-2 fault
    add("r28_order_reserved_then_trailing", "R28",
        "TWO FAULTS (ordering, section 7): LUMF frame whose first block has the reserved Block_Type 3 "
        "(step 2), followed after its last block by 2 bytes (W5, step 1)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: zstd_frame(
            zblock(3, raw[:400], False) + zblock(1, b"\x80", True, rle_size=1100), 1500) + b"\x00\x00"))),
        why="does not end at stored_length")
    add("r28_order_corrupt_then_cut", "R28",
        "TWO FAULTS (ordering, section 7): LUMF frame whose first block is a corrupt compressed block (raw "
        "literals claim 5 bytes, it holds 2; step 2) and whose last raw block is cut 1 byte short (W2, step 1)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: zstd_frame(
            zblock(2, bytes([5 << 3, 0x41, 0x42]), False) + zblock(0, raw[:400], True), 1500)[:-1]))),
        why="truncated block")
    add("r28_order_oversized_then_checksum_cut", "R28",
        "TWO FAULTS (ordering, section 7): LUMF frame with a 1 KiB window whose RLE block of 1100 is oversized "
        "(step 2) and whose Content_Checksum has 2 of its 4 bytes (W4, step 1)",
        lambda: B("P25", mut=set_frame(b"LUMF", lumf25(lambda raw: raw_rle(
            raw, checksum_bytes=struct.pack("<I", xxh64(raw) & 0xFFFFFFFF), **W1K)[:-2]))),
        why="truncated checksum")
    # two faults in two places: decode (chunk by chunk) and verify (three passes) differ
    add("r29_order_verify_padding", "R29",
        "TWO FAULTS (ordering, section 10): LUMF frame with a corrupt compressed block (decode: "
        "PTLF_E_ZSTD_DATA) and the padding byte after LUMF = 0x01 (verify: R30 before R29)",
        lambda: B("P2Z", mut=set_frame(b"LUMF", lit_overrun), post=lambda d: patch(
            next(e["offset"] + e["stored_length"] for e in index_entries(d) if e["type"] == fourcc(b"LUMF")),
            b"\x01")(d)),
        why="fails to decode", verify="PTLF_E_PADDING")
    add("r29_order_verify_chunk_crc", "R29",
        "TWO FAULTS (ordering, section 10): LUMF (chunk 2) frame with a corrupt compressed block and CHRM "
        "(chunk 3) index crc wrong: decode stops at LUMF (PTLF_E_ZSTD_DATA), verify's pass 1 finds R27 first",
        lambda: B("P2Z", mut=set_frame(b"LUMF", lit_overrun),
                  ents=lambda es: es[-1].update(crc=crc32c(es[-1]["stored"]) ^ 0x40)),
        why="fails to decode", verify="PTLF_E_CHUNK_CRC")
    add("r29_order_verify_frame", "R29",
        "TWO FAULTS (ordering, section 10): LUMF (chunk 2) frame with a corrupt compressed block and CHRM "
        "(chunk 3) frame followed by 3 garbage bytes: decode gives PTLF_E_ZSTD_DATA, verify's pass 1 R28",
        lambda: B("P2Z", mut=seq(set_frame(b"LUMF", lit_overrun), set_frame(b"CHRM", Z["trailing"]))),
        why="fails to decode", verify="PTLF_E_ZSTD_FRAME")
    add("r27_order_crc_before_padding", "R27",
        "TWO FAULTS (ordering, section 10): padding byte after the index = 0x01 and one LUMF byte changed "
        "(crc left): decode and verify (pass 1 before pass 2) both PTLF_E_CHUNK_CRC",
        lambda: B("P2", post=seq(patch(230, b"\x01"), flip_chunk_byte(b"LUMF", 0, 5))), why="chunk crc")
    add("r28_order_frame_before_padding", "R28",
        "TWO FAULTS (ordering, section 10): padding byte after the index = 0x01 and the CHRM frame followed "
        "by 3 garbage bytes: decode and verify (pass 1 before pass 2) both PTLF_E_ZSTD_FRAME",
        lambda: B("P2Z", mut=set_frame(b"CHRM", Z["trailing"]), post=patch(230, b"\x01")),
        why="does not end at stored_length")
    add("r30_pad_after_index", "R30", "padding byte between index and first chunk = 0x01",
        lambda: B("P2", post=patch(230, b"\x01")))
    add("r30_pad_between_chunks", "R30", "last padding byte before the LUMF chunk = 0x80",
        lambda: (lambda d: patch(next(e["offset"] for e in index_entries(d) if e["type"] == fourcc(b"LUMF")) - 1, b"\x80")(d))(B("P2")))

    # ------------------------------------------------------------------
    # version 1.1, profile 3 (LIGHT_FIELD_MODEL, spec section 15)
    # ------------------------------------------------------------------
    MODL_RAW = bytes([1, 9, 0, 0]) + bytes(12)
    QUAN_RAW = b"".join(struct.pack("<IhH", 30000, 128, 0) for _ in range(9))
    VDIR_RAW = struct.pack("<II", 6, 8) + b"".join(struct.pack("<3hH", *d, 0) for d in OCTA_DIRS) + \
        b"".join(struct.pack("<3H", *t) for t in OCTA_TRIS)

    def modl(i, v):
        def fn(m):
            m["modl"][i] = v
        return fn

    def quan(r, **f):
        def fn(m):
            q = m["quan"][r]
            for key, v in f.items():
                q[{"s": 0, "b": 1, "res": 2}[key]] = v
        return fn

    def vdir(**f):
        def fn(m):
            m["vdir"].update(f)
        return fn

    def vdir_dir(i, j, v):
        def fn(m):
            m["vdir"]["dirs"][i][j] = v
        return fn

    def vdir_tri(i, t):
        def fn(m):
            m["vdir"]["tris"][i] = t
        return fn

    def plane_len(t, ci, delta):
        def fn(m):
            c = m["cams"][ci]
            raw = c["planes"][t]
            c["planes"][t] = raw[:len(raw) + delta] if delta < 0 else raw + bytes(delta)
        return fn

    add("r04_p3_header_crc", "R4", "profile 3: header_crc with one bit flipped (a decoder without profile 3 "
        "also reports PTLF_E_HEADER_CRC: R10a only after phase A)",
        lambda: B("P3HV", post=lambda d: patch(60, bytes([d[60] ^ 0x01]))(d)))
    add("r06_p3_has_back", "R6", "profile 3 with flags HAS_BACK|HAS_DEPTH (section 4: HAS_BACK clear)",
        lambda: B("P3N", hdr=set_hdr(flags=3)))
    add("r06_p3_no_depth", "R6", "profile 3 with flags 0 (section 4: HAS_DEPTH set)",
        lambda: B("P3N", hdr=set_hdr(flags=0)))
    add("r06_p3_two_cameras", "R6", "profile 3 with camera_count 2 (section 4: 3 ..= 16384)",
        lambda: B("P3N", hdr=set_hdr(camera_count=2)))
    add("r06_profile_4", "R6", "a profile 3 file whose profile reads 4 (spec 1.2: IMAGE_MODEL needs camera_count 1 "
        "and flags 0; was 'not in {1,2,3}' under 1.1)",
        lambda: B("P3N", hdr=set_hdr(profile=4)))
    add("r10_p3_index_crc", "R10", "profile 3: index_crc with one bit flipped (without profile 3 also "
        "PTLF_E_INDEX_CRC: R10 before R10a)",
        lambda: B("P3HV", post=seq(lambda d: patch(56, bytes([d[56] ^ 1]))(d), fix_header_crc)))
    add("r11_p3_index_reserved", "R11", "profile 3: reserved u16 of the MODL index entry = 1 (a decoder "
        "without profile 3: PTLF_E_UNSUPPORTED, R10a before phase B)",
        lambda: B("P3HV", ents=ent_set(b"MODL", reserved=1)))
    # R12: the 1.1 types outside profile 3
    add("r12_modl_in_lf", "R12", "MODL (a valid 16-byte one) in a LIGHT_FIELD file (1.1 types are forbidden "
        "in profiles 1 and 2)", lambda: B("LFN", ents=add_entry_after(b"TOPO", GLOBAL, anc(b"MODL", GLOBAL, MODL_RAW))))
    add("r12_quan_in_ptm2d", "R12", "QUAN (9 legal records) in a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"LGHT", GLOBAL, anc(b"QUAN", GLOBAL, QUAN_RAW))))
    add("r12_vdir_in_lf", "R12", "VDIR (the octahedron) in a LIGHT_FIELD file",
        lambda: B("LFN", ents=add_entry_after(b"TOPO", GLOBAL, anc(b"VDIR", GLOBAL, VDIR_RAW))))
    add("r12_lumq_in_ptm2d", "R12", "LUMQ (9 planes of 2x1) for camera 0 of a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc(b"LUMQ", 0, bytes(18)))))
    add("r12_hnrm_in_lf", "R12", "HNRM for camera 1 of a LIGHT_FIELD file",
        lambda: B("LFN", ents=add_entry_after(b"DPTH", 1, anc(b"HNRM", 1, bytes([128]) * 4))))
    add("r12_visb_in_ptm2d", "R12", "VISB for camera 0 of a PTM_2D file",
        lambda: B("P2", ents=add_entry_after(b"CHRM", 0, anc(b"VISB", 0, bytes(6)))))
    # R12 in profile 3
    add("r12_p3_lumf", "R12", "profile 3 with a LUMF for camera 0 (forbidden in profile 3)",
        lambda: B("P3N", ents=lambda es: es.insert(find(es, b"CHRM", 0), anc(b"LUMF", 0, bytes(36)))))
    add("r12_p3_lumb", "R12", "profile 3 with a LUMB for camera 1 (forbidden by profile and by flags)",
        lambda: B("P3N", ents=lambda es: es.insert(find(es, b"CHRM", 1), anc(b"LUMB", 1, bytes(36)))))
    add("r12_p3_hnrm_not_named", "R12", "profile 3, MODL horizon 0, with an HNRM for camera 2 (section 4: "
        "forbidden when MODL does not name it; status as read in Q31)",
        lambda: B("P3N", ents=add_entry_after(b"LUMQ", 2, anc(b"HNRM", 2, bytes([128]) * 12))))
    add("r12_p3_visb_not_named", "R12", "profile 3, MODL visibility 0, with a VISB for camera 0",
        lambda: B("P3N", ents=add_entry_after(b"LUMQ", 0, anc(b"VISB", 0, bytes(12)))))
    add("r12_p3_vdir_not_named", "R12", "profile 3, MODL visibility 0, with a (valid) VDIR",
        lambda: B("P3N", ents=add_entry_after(b"QUAN", GLOBAL, anc(b"VDIR", GLOBAL, VDIR_RAW))))
    add("r12_p3_modl_horizon_0", "R12", "MODL horizon changed 1 -> 0 in a file with HNRM planes (they are "
        "no longer named)", lambda: B("P3HV", mut=modl(2, 0)))
    add("r12_p3_modl_in_camera_group", "R12", "MODL with camera 0 (a global type in a camera group)",
        lambda: B("P3N", ents=ent_set(b"MODL", camera=0)))
    add("r12_p3_lumq_global", "R12", "camera 0's LUMQ with camera 0xFFFFFFFF (a plane type in the global group)",
        lambda: B("P3N", ents=ent_set(b"LUMQ", 0, camera=GLOBAL)))
    # R13
    add("r13_p3_quan_before_modl", "R13", "QUAN and MODL swapped (global order ... META, MODL, QUAN, VDIR)",
        lambda: B("P3HV", ents=swap_entries(b"MODL", GLOBAL, b"QUAN", GLOBAL)))
    add("r13_p3_vdir_before_quan", "R13", "VDIR and QUAN swapped",
        lambda: B("P3HV", ents=swap_entries(b"QUAN", GLOBAL, b"VDIR", GLOBAL)))
    add("r13_p3_modl_before_topo", "R13", "MODL moved before TOPO",
        lambda: B("P3N", ents=move_entry(b"MODL", GLOBAL, b"LGHT", GLOBAL)))
    add("r13_p3_lumq_before_dpth", "R13", "camera 1's LUMQ and DPTH swapped (camera order ... DPTH, LUMQ, HNRM, VISB)",
        lambda: B("P3HV", ents=swap_entries(b"DPTH", 1, b"LUMQ", 1)))
    add("r13_p3_visb_before_hnrm", "R13", "camera 2's VISB and HNRM swapped",
        lambda: B("P3HV", ents=swap_entries(b"HNRM", 2, b"VISB", 2)))
    add("r13_p3_ancillary_before_visb", "R13", "camera 0 ancillary 'xtra' between HNRM and VISB",
        lambda: B("P3HV", ents=add_entry_after(b"HNRM", 0, anc(b"xtra", 0))))
    add("r13_p3_duplicate_lumq", "R13", "camera 1's LUMQ twice",
        lambda: B("P3N", ents=lambda es: es.insert(find(es, b"LUMQ", 1), copy.deepcopy(es[find(es, b"LUMQ", 1)]))))
    # R14
    add("r14_visb_row_delta", "R14", "camera 1's VISB (RAW) with filter ROW_DELTA (section 15.4: filter MUST be NONE)",
        lambda: B("P3HV", ents=ent_set(b"VISB", 1, filter=1)))
    add("r14_visb_zstd_row_delta", "R14", "camera 0's VISB ZSTD with filter ROW_DELTA",
        lambda: B("P3Z", mut=lambda m: m["cams"][0].update(cf={b"VISB": (1, 1)})))
    add("r14_modl_zstd", "R14", "MODL stored as a (well-formed) zstd frame (X2)",
        lambda: B("P3N", mut=lambda m: m.update(gcf={b"MODL": (1, 0)})))
    add("r14_quan_row_delta", "R14", "QUAN with filter ROW_DELTA (X2)",
        lambda: B("P3N", ents=ent_set(b"QUAN", filter=1)))
    add("r14_vdir_zstd", "R14", "VDIR stored as a zstd frame (X2)",
        lambda: B("P3HV", mut=lambda m: m.update(gcf={b"VDIR": (1, 0)})))
    # R17
    add("r17_p3_missing_modl", "R17", "profile 3 (no horizon, no visibility) without MODL",
        lambda: B("P3N", ents=ent_del(b"MODL")))
    add("r17_p3_missing_quan", "R17", "profile 3 without QUAN", lambda: B("P3HV", ents=ent_del(b"QUAN")))
    add("r17_p3_missing_vdir", "R17", "profile 3, MODL visibility 1, without VDIR",
        lambda: B("P3HV", ents=ent_del(b"VDIR")))
    add("r17_p3_missing_lumq", "R17", "profile 3, camera 1 without LUMQ", lambda: B("P3HV", ents=ent_del(b"LUMQ", 1)))
    add("r17_p3_missing_hnrm", "R17", "profile 3, MODL horizon 1, camera 2 without HNRM",
        lambda: B("P3HV", ents=ent_del(b"HNRM", 2)))
    add("r17_p3_missing_visb", "R17", "profile 3, MODL visibility 1, camera 0 without VISB",
        lambda: B("P3HV", ents=ent_del(b"VISB", 0)))
    add("r17_p3_missing_dpth", "R17", "profile 3, camera 0 without DPTH", lambda: B("P3N", ents=ent_del(b"DPTH", 0)))
    add("r17_p3_missing_topo", "R17", "profile 3 without TOPO", lambda: B("P3N", ents=ent_del(b"TOPO")))
    add("r17_p3_modl_horizon_1", "R17", "MODL horizon changed 0 -> 1 in a file without HNRM planes (now "
        "required; status as read in Q31)", lambda: B("P3N", mut=modl(2, 1)))
    # R19
    add("r19_modl_data", "R19", "one MODL byte (coef_count) changed, its crc left",
        lambda: B("P3N", post=flip_chunk_byte(b"MODL", GLOBAL, 1)))
    add("r19_quan_data", "R19", "one QUAN byte changed, its crc left",
        lambda: B("P3HV", post=flip_chunk_byte(b"QUAN", GLOBAL, 100)))
    add("r19_vdir_data", "R19", "one VDIR byte changed, its crc left",
        lambda: B("P3HV", post=flip_chunk_byte(b"VDIR", GLOBAL, 60)))
    # R21, R22, R23 in profile 3
    add("r21_p3_planar", "R21", "profile 3, camera 1 with projection PLANAR",
        lambda: B("P3N", mut=cam_set(1, projection=0)))
    add("r21_p3_extent_0", "R21", "profile 3, camera 2 extent_q16 0", lambda: B("P3N", mut=cam_set(2, extent=0)))
    add("r21_p3_near_equals_far", "R21", "READING-DEPENDENT (Q32): profile 3, camera 1 depth_near = depth_far "
        "(C4 names LIGHT_FIELD; read as applying to profile 3)",
        lambda: B("P3N", mut=lambda m: m["cams"][1].update(near=m["cams"][1]["far"])))
    add("r22_p3_front_scale", "R22", "profile 3, camera 0 front_scale_q24[0] = 1 (C6: reserved in profile 3)",
        lambda: B("P3N", mut=lambda m: m["cams"][0]["fs"].__setitem__(0, 1)))
    add("r22_p3_front_bias", "R22", "profile 3, camera 2 front_bias[5] = -1 (C6)",
        lambda: B("P3N", mut=lambda m: m["cams"][2]["fb"].__setitem__(5, -1)))
    add("r22_p3_back_scale", "R22", "profile 3, camera 1 back_scale_q24[2] = 1 (C6: HAS_BACK clear)",
        lambda: B("P3N", mut=lambda m: m["cams"][1]["bs"].__setitem__(2, 1)))
    add("r23_p3_tau_1", "R23", "READING-DEPENDENT (Q33): profile 3 with tau_q14 1 (section 15: 'tau_q14 is 0')",
        lambda: B("P3N", mut=lambda m: m.update(tau=1)))
    add("r23_p3_use_3", "R23", "profile 3, a light with use 3 (L3: bit 1 without HAS_BACK)",
        lambda: B("P3N", mut=lambda m: m["lights"].__setitem__(1, m["lights"][1][:3] + (3,))))
    add("r23_p3_use_2", "R23", "profile 3, a light with use 2",
        lambda: B("P3N", mut=lambda m: m["lights"].__setitem__(2, m["lights"][2][:3] + (2,))))
    # R26
    add("r26_p3_lumq_length", "R26", "profile 3, camera 0 RAW LUMQ of 8*w*h bytes (k = 9)",
        lambda: B("P3HV", mut=plane_len(b"LUMQ", 0, -6)))
    add("r26_p3_hnrm_length", "R26", "profile 3, camera 1 RAW HNRM of 2*w*h - 1 bytes",
        lambda: B("P3HV", mut=plane_len(b"HNRM", 1, -1)))
    add("r26_p3_visb_length", "R26", "profile 3, camera 2 RAW VISB of D*ceil(w/8)*h + 1 bytes",
        lambda: B("P3HV", mut=plane_len(b"VISB", 2, 1)))
    # R31
    add("r31_modl_length_15", "R31", "MODL of 15 bytes", lambda: B("P3N", mut=lambda m: m.update(modl_raw=MODL_RAW[:15])))
    add("r31_modl_length_17", "R31", "MODL of 17 bytes (one more zero byte)",
        lambda: B("P3N", mut=lambda m: m.update(modl_raw=MODL_RAW + b"\\0")))
    add("r31_basis_0", "R31", "MODL basis 0 (the paper's pair: not a MODL basis, P1)", lambda: B("P3N", mut=modl(0, 0)))
    add("r31_basis_2", "R31", "MODL basis 2 (kept for later bases, P1)", lambda: B("P3HV", mut=modl(0, 2)))
    add("r31_basis_255", "R31", "MODL basis 255 (P1)", lambda: B("P3N", mut=modl(0, 255)))
    add("r31_coef_count_8", "R31", "READING-DEPENDENT (Q34): MODL coef_count 8 (P2), LUMQ planes of 9*w*h",
        lambda: B("P3N", mut=modl(1, 8)))
    add("r31_coef_count_10", "R31", "READING-DEPENDENT (Q34): MODL coef_count 10 (P2)",
        lambda: B("P3HV", mut=modl(1, 10)))
    add("r31_horizon_2", "R31", "READING-DEPENDENT (Q31): MODL horizon 2 (P3) in a file with HNRM planes",
        lambda: B("P3HV", mut=modl(2, 2)))
    add("r31_visibility_2", "R31", "READING-DEPENDENT (Q31): MODL visibility 2 (P4) in a file without VDIR/VISB",
        lambda: B("P3N", mut=modl(3, 2)))
    add("r31_visibility_255", "R31", "READING-DEPENDENT (Q31): MODL visibility 255 (P4) in a file with VDIR/VISB",
        lambda: B("P3HV", mut=modl(3, 255)))
    add("r31_reserved_byte_4", "R31", "MODL reserved byte 4 = 1", lambda: B("P3N", mut=modl(4, 1)),
        status="PTLF_E_RESERVED")
    add("r31_reserved_byte_15", "R31", "MODL reserved byte 15 = 0x80", lambda: B("P3HV", mut=modl(15, 0x80)),
        status="PTLF_E_RESERVED")
    add("r31_order_basis_before_reserved", "R31", "TWO FAULTS (ordering, section 15.1: reserved bytes after "
        "P1-P4): MODL basis 2 and reserved byte 9 = 1", lambda: B("P3N", mut=seq(modl(0, 2), modl(9, 1))),
        why="P1")
    # R32
    add("r32_quan_short", "R32", "QUAN one record (8 bytes) short of 8*k*camera_count",
        lambda: B("P3HV", mut=lambda m: m["quan"].pop()), status="PTLF_E_CHUNK_LENGTH")
    add("r32_quan_long", "R32", "QUAN with one legal record more than 8*k*camera_count",
        lambda: B("P3N", mut=lambda m: m["quan"].append([30000, 128, 0])), status="PTLF_E_CHUNK_LENGTH")
    add("r32_scale_0", "R32", "QUAN record 13 (camera 1 coefficient 4) scale 0 (Q1)",
        lambda: B("P3HV", mut=quan(13, s=0)))
    add("r32_scale_over_q1", "R32", "QUAN record 0 scale 524289 with bias -1: 524289*256 > 2^27 (Q1)",
        lambda: B("P3N", mut=quan(0, s=524289, b=-1)))
    add("r32_scale_over_q1_bias_min", "R32", "QUAN record 26 (the last) scale 4065 with bias -32768 (Q1)",
        lambda: B("P3N", mut=quan(26, s=4065, b=-32768)))
    add("r32_scale_over_q1_bias_0", "R32", "QUAN record 8 scale 526345 with bias 0: 526345*255 > 2^27 (Q1)",
        lambda: B("P3HV", mut=quan(8, s=526345, b=0)))
    add("r32_reserved", "R32", "QUAN record 20 reserved u16 = 1", lambda: B("P3HV", mut=quan(20, res=1)),
        status="PTLF_E_RESERVED")
    add("r32_order_q1_before_reserved", "R32", "TWO FAULTS (ordering, section 15.2: a record's Q1 before its "
        "reserved field): QUAN record 5 scale 0 and reserved 1", lambda: B("P3N", mut=quan(5, s=0, res=1)),
        why="Q1")
    add("r32_order_records_in_order", "R32", "TWO FAULTS (ordering, section 15.2: records in order): QUAN "
        "record 3 reserved 1, record 4 scale 0", lambda: B("P3N", mut=seq(quan(3, res=1), quan(4, s=0))),
        status="PTLF_E_RESERVED", why="reserved record 3")
    # R33
    add("r33_vdir_short", "R33", "VDIR of 4 bytes (raw_length < 8)",
        lambda: B("P3HV", mut=lambda m: m.update(vdir_raw=VDIR_RAW[:4])))
    add("r33_d_3", "R33", "READING-DEPENDENT (Q34): VDIR direction_count 3 (V1: 4 <= D)", lambda: B("P3HV", mut=vdir(D=3)))
    add("r33_d_2563", "R33", "READING-DEPENDENT (Q34): VDIR direction_count 2563 (V1: D <= 2562, before the length)",
        lambda: B("P3HV", mut=vdir(D=2563)))
    add("r33_t_0", "R33", "VDIR triangle_count 0 (V1)", lambda: B("P3HV", mut=vdir(T=0)))
    add("r33_t_over_2d", "R33", "VDIR triangle_count 13 > 2*D = 12 (V1, before the length)",
        lambda: B("P3HV", mut=vdir(T=13)))
    add("r33_length_extra_byte", "R33", "VDIR with one byte after its last triangle",
        lambda: B("P3HV", mut=vdir(extra=b"\\0")))
    add("r33_length_t_9", "R33", "VDIR triangle_count 9 with 8 triangles (raw_length != 8 + 8*D + 6*T)",
        lambda: B("P3HV", mut=vdir(T=9)))
    add("r33_direction_not_unit", "R33", "VDIR direction 3 = (-16392,0,0): |v|^2-2^28 = 262208 > 2^18 (V2)",
        lambda: B("P3HV", mut=vdir_dir(3, 0, -16392)))
    add("r33_direction_reserved", "R33", "VDIR direction 5 reserved u16 = 1", lambda: B("P3HV", mut=vdir_dir(5, 3, 1)),
        status="PTLF_E_RESERVED")
    add("r33_triangle_index_d", "R33", "VDIR triangle 4 = (1,0,6): 6 = D (V3)", lambda: B("P3HV", mut=vdir_tri(4, (1, 0, 6))))
    add("r33_triangle_repeated", "R33", "VDIR triangle 2 = (3,3,2) (V3)", lambda: B("P3HV", mut=vdir_tri(2, (3, 3, 2))))
    add("r33_triangle_clockwise", "R33", "VDIR triangle 7 = (0,5,4), clockwise: det < 0 (V4)",
        lambda: B("P3HV", mut=vdir_tri(7, (0, 5, 4))))
    add("r33_triangle_degenerate", "R33", "VDIR triangle 1 = (0,3,2): +x, -x, +z, det = 0 (V4)",
        lambda: B("P3HV", mut=vdir_tri(1, (0, 3, 2))))
    add("r33_order_v2_before_reserved", "R33", "TWO FAULTS (ordering, section 15.3: V2 then the reserved "
        "field): VDIR direction 2 = (0,0,16392) with reserved 1",
        lambda: B("P3HV", mut=seq(vdir_dir(2, 2, 16392), vdir_dir(2, 3, 1))), why="V2")
    add("r33_order_directions_before_triangles", "R33", "TWO FAULTS (ordering, section 15.3: directions, "
        "then triangles): VDIR triangle 0 = (0,1,9) (V3) and direction 5 reserved 1",
        lambda: B("P3HV", mut=seq(vdir_tri(0, (0, 1, 9)), vdir_dir(5, 3, 1))), status="PTLF_E_RESERVED")
    # phase D on the new planes
    add("r27_p3_lumq_data", "R27", "one byte of camera 1's RAW LUMQ changed, its crc left",
        lambda: B("P3HV", post=flip_chunk_byte(b"LUMQ", 1, 7)))
    add("r27_p3_visb_crc", "R27", "camera 2's VISB index crc wrong (index_crc recomputed)",
        lambda: B("P3HV", ents=lambda es: es[find(es, b"VISB", 2)].update(
            crc=crc32c(es[find(es, b"VISB", 2)]["stored"]) ^ 4)))
    add("r28_p3_hnrm_frame", "R28", "camera 0's ZSTD HNRM frame followed by 3 garbage bytes",
        lambda: B("P3Z", mut=set_frame(b"HNRM", Z["trailing"])))
    add("r29_p3_visb_decodes_short", "R29", "camera 1's ZSTD VISB frame with content size raw_length whose "
        "blocks give raw_length-1 bytes", lambda: B("P3Z", mut=set_frame(b"VISB", short_frame, ci=1)))

    # ------------------------------------------------------------------
    # version 1.2, profile 4 (IMAGE_MODEL, spec section 16)
    # ------------------------------------------------------------------
    QLIN_RAW = b"".join(struct.pack("<ii", U255, 0) for _ in range(9))
    BTAB_RAW = struct.pack("<IIII", 4, 2, 0, 0) + b"".join(struct.pack("<i", 1 << 19) for _ in range(3 * 2 * 4))   # BILINEAR G = 2, k = 1

    def a4(name, rule, desc, mk, why, status=None, verify=None):
        add(name, rule, desc, mk, status=status, why=why, verify=verify)

    def modl_lz(v):
        def fn(m):
            m["modl"][5], m["modl"][6] = v & 0xFF, v >> 8
        return fn

    def qlin(r, s=None, o=None):
        def fn(m):
            if s is not None:
                m["qlin"][r][0] = s
            if o is not None:
                m["qlin"][r][1] = o
        return fn

    def btab(**f):
        def fn(m):
            m["btab"].update(f)
        return fn

    def btab_sample(i, j, v):
        def fn(m):
            m["btab"]["samples"][i][j] = v
        return fn

    def btab_value(i, v):
        def fn(m):
            m["btab"]["values"][i] = v
        return fn

    def p4_plane(t, raw):
        return lambda es: es.append(anc(t, 0, raw))

    def insert_global(t, raw, after):
        return add_entry_after(after, GLOBAL, anc(t, GLOBAL, raw))

    # R4, R6, R10 (phase A: a decoder without profile 4 gives the same status)
    a4("r04_p4_header_crc", "R4", "profile 4: header_crc with one bit flipped (without profile 4 also "
       "PTLF_E_HEADER_CRC: R10a only after phase A)",
       lambda: B("P4L", post=lambda d: patch(60, bytes([d[60] ^ 0x02]))(d)), "header crc")
    a4("r06_p4_two_cameras", "R6", "profile 4 with camera_count 2 (section 4: 1)",
       lambda: B("P4L", hdr=set_hdr(camera_count=2)), "IMAGE_MODEL combination")
    a4("r06_p4_has_depth", "R6", "profile 4 with flags HAS_DEPTH (section 4: 0)",
       lambda: B("P4R", hdr=set_hdr(flags=2)), "IMAGE_MODEL combination")
    a4("r06_p4_has_back", "R6", "profile 4 with flags HAS_BACK (section 4: 0)",
       lambda: B("P4RBF", hdr=set_hdr(flags=1)), "IMAGE_MODEL combination")
    a4("r06_p4_flags_3", "R6", "profile 4 with flags HAS_BACK|HAS_DEPTH",
       lambda: B("P4BIL", hdr=set_hdr(flags=3)), "IMAGE_MODEL combination")
    a4("r06_profile_5", "R6", "a profile 4 file whose profile reads 5 (not in {1,2,3,4})",
       lambda: B("P4L", hdr=set_hdr(profile=5)), "header field")
    a4("r10_p4_index_crc", "R10", "profile 4: index_crc with one bit flipped (without profile 4 also "
       "PTLF_E_INDEX_CRC: R10 before R10a)",
       lambda: B("P4R", post=seq(lambda d: patch(56, bytes([d[56] ^ 1]))(d), fix_header_crc)), "index crc")
    a4("r11_p4_index_reserved", "R11", "profile 4: reserved u16 of the QLIN index entry = 1 (without "
       "profile 4: PTLF_E_UNSUPPORTED, R10a before phase B)",
       lambda: B("P4L", ents=ent_set(b"QLIN", reserved=1)), "index reserved")
    # R12: the chunks section 4 forbids in profile 4
    a4("r12_p4_topo", "R12", "profile 4 with a (legal) TOPO",
       lambda: B("P4L", ents=insert_global(b"TOPO", struct.pack("<I3H", 1, 0, 0, 0), b"LGHT")),
       "TOPO forbidden in profile 4")
    a4("r12_p4_quan", "R12", "profile 4 with a QUAN of 9 legal records",
       lambda: B("P4R", ents=insert_global(b"QUAN", QUAN_RAW, b"MODL")), "QUAN forbidden in profile 4")
    a4("r12_p4_vdir", "R12", "profile 4 with a VDIR (the octahedron)",
       lambda: B("P4R", ents=insert_global(b"VDIR", VDIR_RAW, b"MODL")), "VDIR forbidden in profile 4")
    a4("r12_p4_lumf", "R12", "profile 4 (LUM) with a LUMF for camera 0",
       lambda: B("P4L", ents=add_entry_after(b"QLIN", GLOBAL, anc(b"LUMF", 0, bytes(36)))),
       "LUMF forbidden in profile 4")
    a4("r12_p4_lumb", "R12", "profile 4 with a LUMB for camera 0",
       lambda: B("P4R", ents=add_entry_after(b"QLIN", GLOBAL, anc(b"LUMB", 0, bytes(18)))),
       "LUMB forbidden in profile 4")
    a4("r12_p4_dpth", "R12", "profile 4 with a DPTH for camera 0 (between CHRM and LUMQ)",
       lambda: B("P4L", ents=add_entry_after(b"CHRM", 0, anc(b"DPTH", 0, b"\xff" * 12))),
       "DPTH forbidden in profile 4")
    a4("r12_p4_hnrm", "R12", "profile 4 with an HNRM for camera 0 after LUMQ",
       lambda: B("P4R", ents=p4_plane(b"HNRM", bytes([128]) * 6)), "HNRM forbidden in profile 4")
    a4("r12_p4_visb", "R12", "profile 4 with a VISB for camera 0 after LUMQ",
       lambda: B("P4RBF", ents=p4_plane(b"VISB", bytes(8))), "VISB forbidden in profile 4")
    # R12: the 1.2 types in profiles 1-3
    a4("r12_qlin_in_ptm2d", "R12", "QLIN (9 legal records) in a PTM_2D file",
       lambda: B("P2", ents=insert_global(b"QLIN", QLIN_RAW, b"LGHT")), "1.2 type forbidden in profiles 1-3")
    a4("r12_qlin_in_lf", "R12", "QLIN in a LIGHT_FIELD file",
       lambda: B("LFN", ents=insert_global(b"QLIN", QLIN_RAW, b"TOPO")), "1.2 type forbidden in profiles 1-3")
    a4("r12_qlin_in_p3", "R12", "QLIN in a LIGHT_FIELD_MODEL file, after QUAN",
       lambda: B("P3N", ents=insert_global(b"QLIN", QLIN_RAW, b"QUAN")), "1.2 type forbidden in profiles 1-3")
    a4("r12_btab_in_ptm2d", "R12", "BTAB (a legal BILINEAR table) in a PTM_2D file",
       lambda: B("P2", ents=insert_global(b"BTAB", BTAB_RAW, b"LGHT")), "1.2 type forbidden in profiles 1-3")
    a4("r12_btab_in_lf", "R12", "BTAB in a LIGHT_FIELD file",
       lambda: B("LFN", ents=insert_global(b"BTAB", BTAB_RAW, b"TOPO")), "1.2 type forbidden in profiles 1-3")
    a4("r12_btab_in_p3", "R12", "BTAB in a LIGHT_FIELD_MODEL file, after VDIR",
       lambda: B("P3HV", ents=insert_global(b"BTAB", BTAB_RAW, b"VDIR")), "1.2 type forbidden in profiles 1-3")
    a4("r12_p4_qlin_in_camera_group", "R12", "profile 4: QLIN with camera 0 (a global type in a camera group)",
       lambda: B("P4L", ents=ent_set(b"QLIN", camera=0)), "wrong group")
    a4("r12_p4_btab_in_camera_group", "R12", "profile 4: BTAB with camera 0",
       lambda: B("P4RBF", ents=ent_set(b"BTAB", camera=0)), "wrong group")
    a4("r12_p4_lumq_global", "R12", "profile 4: LUMQ with camera 0xFFFFFFFF",
       lambda: B("P4R", ents=ent_set(b"LUMQ", camera=GLOBAL)), "wrong group")
    # the presence rule (after R35): CHRM iff LUM, BTAB iff sampled
    a4("r12_p4_chrm_with_rgb", "R12", "profile 4 HSH layout RGB with a (legal) CHRM for camera 0 (section 4: "
       "forbidden when not required)",
       lambda: B("P4R", ents=add_entry_after(b"QLIN", GLOBAL, anc(b"CHRM", 0, bytes(9)))),
       "CHRM forbidden: MODL does not name it")
    a4("r12_p4_chrm_with_mrgb", "R12", "profile 4 RBF layout MRGB with a CHRM for camera 0",
       lambda: B("P4RBF", ents=add_entry_after(b"BTAB", GLOBAL, anc(b"CHRM", 0, bytes(12)))),
       "CHRM forbidden: MODL does not name it")
    a4("r12_p4_btab_with_hsh", "R12", "profile 4 HSH (analytic) with a (legal) BTAB",
       lambda: B("P4R", ents=insert_global(b"BTAB", BTAB_RAW, b"QLIN")), "BTAB forbidden: MODL does not name it")
    a4("r12_p4_btab_with_ptm6", "R12", "profile 4 PTM6 with a BTAB",
       lambda: B("P4L", ents=insert_global(b"BTAB", BTAB_RAW, b"QLIN")), "BTAB forbidden: MODL does not name it")
    a4("r12_p4_layout_lum_to_rgb", "R12", "MODL layout changed LUM -> RGB in a file with CHRM (now forbidden; "
       "the presence check runs before R26 and R36)", lambda: B("P4L", mut=modl(4, RGB)),
       "CHRM forbidden: MODL does not name it")
    # R13
    a4("r13_p4_qlin_before_modl", "R13", "QLIN and MODL swapped (global order ... MODL, QUAN, VDIR, QLIN, BTAB)",
       lambda: B("P4L", ents=swap_entries(b"MODL", GLOBAL, b"QLIN", GLOBAL)), "order")
    a4("r13_p4_btab_before_qlin", "R13", "BTAB and QLIN swapped",
       lambda: B("P4RBF", ents=swap_entries(b"QLIN", GLOBAL, b"BTAB", GLOBAL)), "order")
    a4("r13_p4_meta_after_modl", "R13", "META moved after MODL",
       lambda: B("P4M", ents=move_entry(b"META", GLOBAL, b"MODL", GLOBAL)), "order")
    a4("r13_p4_lumq_before_chrm", "R13", "camera 0's LUMQ and CHRM swapped (camera order ... CHRM, DPTH, LUMQ)",
       lambda: B("P4L", ents=swap_entries(b"CHRM", 0, b"LUMQ", 0)), "order")
    a4("r13_p4_srcf_before_btab", "R13", "the ancillary srcf between QLIN and BTAB (ancillary chunks after the "
       "critical ones of the group)",
       lambda: B("P4BIL", ents=add_entry_after(b"QLIN", GLOBAL, anc(b"srcf", GLOBAL, struct.pack("<II", 2, 0) + b"{}"))),
       "order")
    a4("r13_p4_duplicate_qlin", "R13", "QLIN twice",
       lambda: B("P4R", ents=lambda es: es.insert(find(es, b"QLIN") + 1, dict(es[find(es, b"QLIN")]))), "order")
    # R14
    a4("r14_p4_qlin_zstd", "R14", "QLIN stored as a (well-formed) zstd frame (X2)",
       lambda: B("P4L", mut=lambda m: m.setdefault("gcf", {}).update({b"QLIN": (1, 0)})),
       "global chunk not RAW/NONE")
    a4("r14_p4_btab_row_delta", "R14", "BTAB with filter ROW_DELTA (X2)",
       lambda: B("P4BIL", ents=ent_set(b"BTAB", filter=1)), "global chunk not RAW/NONE")
    a4("r14_p4_srcf_zstd", "R14", "the global ancillary srcf stored as a zstd frame (X2)",
       lambda: B("P4M", ents=lambda es: es.__setitem__(find(es, b"srcf"), anc_zstd(b"srcf", GLOBAL, es[find(es, b"srcf")]["raw"]))),
       "global chunk not RAW/NONE")
    # R17
    a4("r17_p4_missing_modl", "R17", "profile 4 without MODL", lambda: B("P4R", ents=ent_del(b"MODL")),
       "missing (4294967295, b'MODL')")
    a4("r17_p4_missing_qlin", "R17", "profile 4 without QLIN", lambda: B("P4L", ents=ent_del(b"QLIN")),
       "missing (4294967295, b'QLIN')")
    a4("r17_p4_missing_lumq", "R17", "profile 4 without camera 0's LUMQ", lambda: B("P4L", ents=ent_del(b"LUMQ", 0)),
       "missing (0, b'LUMQ')")
    a4("r17_p4_missing_lumq_rgb", "R17", "profile 4 RGB whose camera 0 has no plane at all",
       lambda: B("P4R", ents=ent_del(b"LUMQ", 0)), "missing (0, b'LUMQ')")
    a4("r17_p4_missing_btab_rbf", "R17", "profile 4 RBF without BTAB", lambda: B("P4RBF", ents=ent_del(b"BTAB")),
       "missing (4294967295, b'BTAB') (named by MODL)")
    a4("r17_p4_missing_btab_bilinear", "R17", "profile 4 BILINEAR without BTAB",
       lambda: B("P4BIL", ents=ent_del(b"BTAB")), "missing (4294967295, b'BTAB') (named by MODL)")
    a4("r17_p4_missing_chrm", "R17", "profile 4 LUM without camera 0's CHRM",
       lambda: B("P4L", ents=ent_del(b"CHRM", 0)), "missing (0, b'CHRM') (named by MODL)")
    a4("r17_p4_layout_rgb_to_lum", "R17", "MODL layout changed RGB -> LUM in a file without CHRM (now required)",
       lambda: B("P4R", mut=modl(4, LUM)), "missing (0, b'CHRM') (named by MODL)")
    a4("r17_p4_missing_lght", "R17", "profile 4 without LGHT", lambda: B("P4L", ents=ent_del(b"LGHT")),
       "missing (4294967295, b'LGHT')")
    # R19
    a4("r19_qlin_data", "R19", "one QLIN byte changed, its crc left",
       lambda: B("P4L", post=flip_chunk_byte(b"QLIN", GLOBAL, 9)), "global crc")
    a4("r19_btab_data", "R19", "one BTAB byte changed, its crc left",
       lambda: B("P4RBF", post=flip_chunk_byte(b"BTAB", GLOBAL, 40)), "global crc")
    a4("r19_srcf_data", "R19", "one byte of the global ancillary srcf changed, its crc left",
       lambda: B("P4M", post=flip_chunk_byte(b"srcf", GLOBAL, 12)), "global crc")
    # R21, R22, R23 in profile 4 (camera 0 of profile 2)
    a4("r21_p4_parabolic", "R21", "profile 4, camera 0 projection PARABOLIC",
       lambda: B("P4L", mut=cam_set(0, projection=1)), "C1 projection")
    a4("r21_p4_extent", "R21", "profile 4, camera 0 extent_q16 65535 (PLANAR: exactly 65536)",
       lambda: B("P4R", mut=cam_set(0, extent=65535)), "C2 extent planar")
    a4("r21_p4_frame_rotated", "R21", "profile 4, camera 0 frame a (legal, orthonormal) rotation: x and y "
       "swapped, z negated (C4: exactly the identity)",
       lambda: B("P4L", mut=cam_set(0, ax=[0, Q30, 0], ay=[Q30, 0, 0], az=[0, 0, -Q30])), "C4 planar")
    a4("r21_p4_position", "R21", "profile 4, camera 0 position (0,0,1)",
       lambda: B("P4RBF", mut=cam_set(0, pos=[0, 0, 1])), "C4 planar")
    a4("r21_p4_depth_far", "R21", "profile 4, camera 0 depth_far_q16 65536 (C4: both 0)",
       lambda: B("P4BIL", mut=cam_set(0, far=65536)), "C4 planar")
    a4("r22_p4_front_scale", "R22", "profile 4, camera 0 front_scale_q24[3] = 1 (C6: reserved in profile 4)",
       lambda: B("P4L", mut=lambda m: m["cams"][0]["fs"].__setitem__(3, 1)), "C6 front set in profile 4")
    a4("r22_p4_front_bias", "R22", "profile 4, camera 0 front_bias[0] = 1 (C6)",
       lambda: B("P4R", mut=lambda m: m["cams"][0]["fb"].__setitem__(0, 1)), "C6 front set in profile 4")
    a4("r22_p4_back_bias", "R22", "profile 4, camera 0 back_bias[5] = -1 (C6: HAS_BACK clear)",
       lambda: B("P4RBF", mut=lambda m: m["cams"][0]["bb"].__setitem__(5, -1)), "C6")
    a4("r22_p4_camera_reserved", "R22", "profile 4, camera 0 reserved byte 9 = 1",
       lambda: B("P4BIL", mut=cam_set(0, reserved=b"\x01\0\0")), "camera reserved")
    a4("r23_p4_tau_1", "R23", "profile 4 with tau_q14 1 (L1: 0 for IMAGE_MODEL)",
       lambda: B("P4L", mut=lambda m: m.update(tau=1)), "L1 tau")
    a4("r23_p4_use_3", "R23", "profile 4, a light with use 3 (L3: bit 1 without HAS_BACK)",
       lambda: B("P4R", mut=lambda m: m["lights"].__setitem__(1, m["lights"][1][:3] + (3,))), "L3 use")
    a4("r23_p4_light_not_unit", "R23", "profile 4, light 2 = (0,-11585,11599): |v|^2-2^28 = 313570 > 2^18 (L2)",
       lambda: B("P4RBF", mut=lambda m: m["lights"].__setitem__(2, (0, -11585, 11599, 1))), "L2 unit")
    # R26: LUMQ against P, CHRM
    a4("r26_p4_lumq_k_planes_rgb", "R26", "profile 4 RGB (k = 9, P = 27): camera 0 LUMQ of k*w*h bytes",
       lambda: B("P4R", mut=plane_len(b"LUMQ", 0, -54)), "LUMQ length (P planes)")
    a4("r26_p4_lumq_one_more", "R26", "profile 4 LUM: camera 0 LUMQ of P*w*h + 1 bytes",
       lambda: B("P4L", mut=plane_len(b"LUMQ", 0, 1)), "LUMQ length (P planes)")
    a4("r26_p4_lumq_mean_plane", "R26", "profile 4 MRGB (k = 2): camera 0 LUMQ of (k+1)*w*h bytes (the mean "
       "term counted as a plane)", lambda: B("P4RBF", mut=plane_len(b"LUMQ", 0, 4)), "LUMQ length (P planes)")
    a4("r26_p4_lumq_3k_bilinear", "R26", "profile 4 BILINEAR MRGB (k = 2, P = k): camera 0 LUMQ of 3*k*w*h bytes",
       lambda: B("P4BIL", mut=plane_len(b"LUMQ", 0, 16)), "LUMQ length (P planes)")
    a4("r26_p4_chrm_length", "R26", "profile 4 LUM: camera 0 CHRM of 3*w*h - 1 bytes",
       lambda: B("P4L", mut=plane_len(b"CHRM", 0, -1)), "plane length")
    a4("r26_p4_coef_count_16", "R26", "MODL coef_count 9 -> 16 in an HSH RGB file (valid MODL, P = 48: the "
       "LUMQ no longer fits; R26 before R36)", lambda: B("P4R", mut=modl(1, 16)), "LUMQ length (P planes)")
    # R35
    MODL4 = bytes([HSH, 9, 0, 0, RGB, 655 & 0xFF, 655 >> 8]) + bytes(9)
    a4("r35_modl_length_15", "R35", "profile 4 MODL of 15 bytes",
       lambda: B("P4R", mut=lambda m: m.update(modl_raw=MODL4[:15])), "MODL raw_length")
    a4("r35_modl_length_17", "R35", "profile 4 MODL of 17 bytes",
       lambda: B("P4R", mut=lambda m: m.update(modl_raw=MODL4 + b"\0")), "MODL raw_length")
    for bv in (0, 5, 15, 18, 255):
        a4("r35_basis_%d" % bv, "R35", "profile 4 MODL basis %d (P5: in {1,2,3,4,16,17})" % bv,
           (lambda bv: lambda: B("P4L", mut=modl(0, bv)))(bv), "P5 basis")
    for base_, k_, what in (("P4Q9", 6, "QUAD9 with coef_count 6"), ("P4L", 9, "PTM6 with coef_count 9"),
                            ("P4R", 5, "HSH with coef_count 5"), ("P4R", 25, "HSH with coef_count 25"),
                            ("P4R", 0, "HSH with coef_count 0"), ("P4S", 16, "SH with coef_count 16"),
                            ("P4S", 1, "SH with coef_count 1"), ("P4RBF", 0, "RBF with coef_count 0"),
                            ("P4RBF", 49, "RBF with coef_count 49"), ("P4BIL", 0, "BILINEAR with coef_count 0"),
                            ("P4BIL", 49, "BILINEAR with coef_count 49")):
        nm = "r35_%s_coef_count_%d" % (what.split()[0].lower(), k_)
        a4(nm, "R35", "profile 4 MODL %s (P6)" % what, (lambda b_, k_: lambda: B(b_, mut=modl(1, k_)))(base_, k_),
           "P6 coef_count")
    a4("r35_horizon_1", "R35", "profile 4 MODL horizon 1 (P7)", lambda: B("P4L", mut=modl(2, 1)),
       "P7 horizon/visibility")
    a4("r35_visibility_1", "R35", "profile 4 MODL visibility 1 (P7)", lambda: B("P4R", mut=modl(3, 1)),
       "P7 horizon/visibility")
    for base_, lay, what in (("P4RBF", RGB, "RBF with layout RGB"), ("P4RBF", LUM, "RBF with layout LUM"),
                             ("P4BIL", LUM, "BILINEAR with layout LUM"), ("P4R", MRGB, "HSH with layout MRGB"),
                             ("P4L", MRGB, "PTM6 with layout MRGB"), ("P4S", 3, "SH with layout 3"),
                             ("P4Q9", 255, "QUAD9 with layout 255")):
        nm = "r35_%s_layout_%d" % (what.split()[0].lower(), lay)
        a4(nm, "R35", "profile 4 MODL %s (P8)" % what, (lambda b_, l_: lambda: B(b_, mut=modl(4, l_)))(base_, lay),
           "P8 layout")
    a4("r35_hsh_min_lz_16385", "R35", "profile 4 HSH min_lz_q14 16385 (P9: 0 ..= 16384; 16384 is valid, v26)",
       lambda: B("P4R", mut=modl_lz(16385)), "P9 min_lz_q14")
    a4("r35_hsh_min_lz_65535", "R35", "profile 4 HSH min_lz_q14 65535 (P9)",
       lambda: B("P4R", mut=modl_lz(65535)), "P9 min_lz_q14")
    a4("r35_ptm6_min_lz_1", "R35", "profile 4 PTM6 min_lz_q14 1 (P9: 0 for every basis but HSH)",
       lambda: B("P4L", mut=modl_lz(1)), "P9 min_lz_q14")
    a4("r35_sh_min_lz_655", "R35", "profile 4 SH min_lz_q14 655 (P9)",
       lambda: B("P4S", mut=modl_lz(655)), "P9 min_lz_q14")
    a4("r35_rbf_min_lz_256", "R35", "profile 4 RBF min_lz_q14 256 (byte 6 = 1; P9)",
       lambda: B("P4RBF", mut=modl_lz(256)), "P9 min_lz_q14")
    for i in range(7, 16):
        a4("r35_reserved_byte_%d" % i, "R35", "profile 4 MODL reserved byte %d = %s" % (i, "0x80" if i == 15 else "1"),
           (lambda i: lambda: B(("P4L", "P4R", "P4RBF", "P4BIL")[i % 4], mut=modl(i, 0x80 if i == 15 else 1)))(i),
           "MODL reserved", status="PTLF_E_RESERVED")
    a4("r35_order_p5_before_reserved", "R35", "TWO FAULTS (ordering, section 16.1: reserved bytes checked after "
       "the others): MODL basis 5 and reserved byte 8 = 1", lambda: B("P4L", mut=seq(modl(0, 5), modl(8, 1))),
       "P5 basis")
    # profile 3: MODL bytes 4-6 are reserved there (section 16.1)
    a4("r31_p3_layout_byte_4_2", "R31", "profile 3 MODL byte 4 (layout in profile 4) = 2 (reserved in profile 3)",
       lambda: B("P3HV", mut=modl(4, 2)), "MODL reserved", status="PTLF_E_RESERVED")
    a4("r31_p3_min_lz_byte_5", "R31", "profile 3 MODL byte 5 (min_lz_q14 low byte in profile 4) = 0x8f",
       lambda: B("P3N", mut=modl(5, 0x8f)), "MODL reserved", status="PTLF_E_RESERVED")
    a4("r31_p3_min_lz_byte_6", "R31", "profile 3 MODL byte 6 (min_lz_q14 high byte in profile 4) = 2",
       lambda: B("P3HV", mut=modl(6, 2)), "MODL reserved", status="PTLF_E_RESERVED")
    a4("r31_p3_basis_hsh", "R31", "profile 3 MODL basis 3 (HSH: a profile 4 basis, still P1 in profile 3)",
       lambda: B("P3N", mut=modl(0, 3)), "P1 basis")
    # R36: Q2, Q3
    a4("r36_qlin_lum_no_chrm_records", "R36", "profile 4 LUM QLIN of 8*P bytes (the three CHRM records "
       "missing; Q2: 8*(P+3))", lambda: B("P4L", mut=lambda m: m.update(qlin=m["qlin"][:-3])),
       "Q2 QLIN raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r36_qlin_rgb_chrm_records", "R36", "profile 4 RGB QLIN of 8*(P+3) bytes (three legal records too many; "
       "Q2: 8*P)", lambda: B("P4R", mut=lambda m: m["qlin"].extend([[U255, 0]] * 3)),
       "Q2 QLIN raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r36_qlin_mrgb_short", "R36", "profile 4 MRGB QLIN one record short",
       lambda: B("P4RBF", mut=lambda m: m["qlin"].pop()), "Q2 QLIN raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r36_qlin_one_byte_more", "R36", "profile 4 QLIN of 8*P + 1 bytes",
       lambda: B("P4BIL", mut=lambda m: m.update(qlin_raw=b"".join(struct.pack("<ii", *r) for r in m["qlin"]) + b"\0")),
       "Q2 QLIN raw_length", status="PTLF_E_CHUNK_LENGTH")
    for nm, base_, r, s_, o_, what in (
            ("r36_scale_over", "P4L", 2, Q3_S + 1, None, "record 2 scale 2^27 + 1"),
            ("r36_scale_under", "P4R", 26, -Q3_S - 1, None, "record 26 (the last) scale -2^27 - 1"),
            ("r36_offset_over", "P4RBF", 0, None, Q3_O + 1, "record 0 offset 2^28 + 1"),
            ("r36_offset_under", "P4L", 8, None, -Q3_O - 1, "record 8 (the last, a CHRM record) offset -2^28 - 1"),
            ("r36_scale_int_min", "P4BIL", 1, -(1 << 31), None, "record 1 scale -2^31 (|s| overflows in 32 bits)"),
            ("r36_chrm_scale_over", "P4L", 6, Q3_S + 1, 0, "record 6 (CHRM R) scale 2^27 + 1")):
        a4(nm, "R36", "profile 4 QLIN %s (Q3: |s| <= 2^27, |o| <= 2^28; the bounds themselves are valid, v22, v27)" % what,
           (lambda b_, r, s_, o_: lambda: B(b_, mut=qlin(r, s_, o_)))(base_, r, s_, o_), "Q3 record %d" % r,
           status="PTLF_E_MODEL")
    a4("r36_order_records_in_order", "R36", "TWO FAULTS (ordering, section 16.2: records in order): QLIN "
       "record 1 offset 2^28 + 1 and record 3 scale 2^27 + 1",
       lambda: B("P4L", mut=seq(qlin(3, Q3_S + 1), qlin(1, None, Q3_O + 1))), "Q3 record 1", status="PTLF_E_MODEL")
    a4("r36_order_q2_before_q3", "R36", "TWO FAULTS (ordering, section 16.2: Q2 before Q3): QLIN one record "
       "short and record 0 scale 2^27 + 1", lambda: B("P4R", mut=seq(qlin(0, Q3_S + 1), lambda m: m["qlin"].pop())),
       "Q2 QLIN raw_length", status="PTLF_E_CHUNK_LENGTH")
    # R37
    a4("r37_btab_short", "R37", "READING-DEPENDENT (Q43): BTAB of 12 bytes (raw_length < 16, read as a length "
       "fault: PTLF_E_CHUNK_LENGTH)", lambda: B("P4RBF", mut=lambda m: m.update(btab_raw=struct.pack("<III", 6, 0, 200000))),
       "BTAB raw_length < 16", status="PTLF_E_CHUNK_LENGTH")
    for nm, base_, f, what in (
            ("r37_rbf_n_0", "P4RBF", dict(N=0), "RBF sample_count 0 (B1: 1 <= N, before the length)"),
            ("r37_rbf_n_4097", "P4RBF", dict(N=4097), "RBF sample_count 4097 (B1: N <= 4096, before the length)"),
            ("r37_rbf_grid_1", "P4RBF", dict(grid=1), "RBF grid 1 (B1: 0)"),
            ("r37_rbf_k_0", "P4RBF", dict(K=0), "RBF rbf_k_q16 0 (B1: 1 <= K)"),
            ("r37_rbf_k_over", "P4RBF", dict(K=(1 << 26) + 1), "RBF rbf_k_q16 2^26 + 1 (B1; 2^26 is valid, v30)"),
            ("r37_bilinear_g_1", "P4BIL", dict(grid=1, N=1), "BILINEAR grid 1, sample_count 1 (B1: 2 <= G)"),
            ("r37_bilinear_g_65", "P4BIL", dict(grid=65, N=65 * 65), "BILINEAR grid 65, sample_count 4225 (B1: G <= 64)"),
            ("r37_bilinear_n_not_g2", "P4BIL", dict(N=10), "BILINEAR grid 3 with sample_count 10 (B1: N = G^2)"),
            ("r37_bilinear_k_1", "P4BIL", dict(K=1), "BILINEAR rbf_k_q16 1 (B1: 0)")):
        a4(nm, "R37", "profile 4 BTAB %s" % what, (lambda b_, f: lambda: B(b_, mut=btab(**f)))(base_, f),
           "B1", status="PTLF_E_MODEL")
    a4("r37_length_one_more", "R37", "profile 4 RBF BTAB with one byte after its values (B2)",
       lambda: B("P4RBF", mut=btab(extra=b"\0")), "B2 BTAB raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r37_length_value_short", "R37", "profile 4 BILINEAR BTAB one value (4 bytes) short (B2)",
       lambda: B("P4BIL", mut=lambda m: m["btab"]["values"].pop()), "B2 BTAB raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r37_rbf_without_samples", "R37", "profile 4 RBF BTAB without its 8*N sample bytes (B2)",
       lambda: B("P4RBF", mut=btab(samples=[])), "B2 BTAB raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r37_bilinear_with_samples", "R37", "profile 4 BILINEAR BTAB with 8*N sample bytes (legal directions) "
       "before its values (B2: RBF only)",
       lambda: B("P4BIL", mut=btab(samples=[[0, 0, 16384, 0]] * 9)), "B2 BTAB raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r37_length_k_mismatch", "R37", "profile 4 RBF BTAB with values for k+2 terms (12*(k+2)*N bytes, B2)",
       lambda: B("P4RBF", mut=lambda m: m["btab"]["values"].extend([0] * 3 * m["btab"]["N0"])),
       "B2 BTAB raw_length", status="PTLF_E_CHUNK_LENGTH")
    a4("r37_reserved", "R37", "profile 4 BTAB reserved u32 (offset 12) = 1",
       lambda: B("P4RBF", mut=btab(res=1)), "BTAB reserved", status="PTLF_E_RESERVED")
    a4("r37_reserved_bilinear", "R37", "profile 4 BILINEAR BTAB reserved u32 = 0x80000000",
       lambda: B("P4BIL", mut=btab(res=0x80000000)), "BTAB reserved", status="PTLF_E_RESERVED")
    a4("r37_sample_not_unit", "R37", "profile 4 RBF sample 3 = (0,0,16392): |v|^2-2^28 = 262208 > 2^18 (B3)",
       lambda: B("P4RBF", mut=lambda m: m["btab"]["samples"].__setitem__(3, [0, 0, 16392, 0])),
       "B3 sample 3 not unit", status="PTLF_E_MODEL")
    a4("r37_sample_zero", "R37", "profile 4 RBF sample 0 = (0,0,0) (B3)",
       lambda: B("P4RBF", mut=lambda m: m["btab"]["samples"].__setitem__(0, [0, 0, 0, 0])),
       "B3 sample 0 not unit", status="PTLF_E_MODEL")
    a4("r37_sample_reserved", "R37", "profile 4 RBF sample 5 (the last) reserved u16 = 1",
       lambda: B("P4RBF", mut=btab_sample(5, 3, 1)), "BTAB reserved sample 5", status="PTLF_E_RESERVED")
    a4("r37_value_over", "R37", "profile 4 RBF BTAB value 7 = 2^24 + 1 (B4; 2^24 is valid, v29)",
       lambda: B("P4RBF", mut=btab_value(7, (1 << 24) + 1)), "B4 value 7", status="PTLF_E_MODEL")
    a4("r37_value_under", "R37", "profile 4 BILINEAR BTAB value 0 (the mean, R, node 0) = -2^24 - 1 (B4)",
       lambda: B("P4BIL", mut=btab_value(0, -(1 << 24) - 1)), "B4 value 0", status="PTLF_E_MODEL")
    a4("r37_value_last", "R37", "profile 4 BILINEAR BTAB last value = 2^31 - 1 (B4)",
       lambda: B("P4BIL", mut=btab_value(-1, (1 << 31) - 1)), "B4 value 80", status="PTLF_E_MODEL")
    a4("r37_order_b3_before_reserved", "R37", "TWO FAULTS (ordering, section 16.3: B3 then the sample's "
       "reserved field): RBF sample 2 = (16392,0,0) with reserved 1",
       lambda: B("P4RBF", mut=lambda m: m["btab"]["samples"].__setitem__(2, [16392, 0, 0, 1])),
       "B3 sample 2 not unit", status="PTLF_E_MODEL")
    a4("r37_order_b1_before_b2", "R37", "TWO FAULTS (ordering, section 16.3: B1 before the length): RBF "
       "sample_count 0 and one extra byte", lambda: B("P4RBF", mut=btab(N=0, extra=b"\0")), "B1",
       status="PTLF_E_MODEL")
    # phase D on the profile 4 planes
    a4("r27_p4_lumq_data", "R27", "one byte of camera 0's RAW LUMQ changed, its crc left",
       lambda: B("P4R", post=flip_chunk_byte(b"LUMQ", 0, 5)), "chunk crc")
    a4("r27_p4_chrm_crc", "R27", "camera 0's CHRM index crc wrong (index_crc recomputed)",
       lambda: B("P4L", ents=lambda es: es[find(es, b"CHRM", 0)].update(crc=crc32c(es[find(es, b"CHRM", 0)]["stored"]) ^ 8)),
       "chunk crc")
    a4("r28_p4_lumq_frame", "R28", "camera 0's ZSTD LUMQ frame followed by 3 garbage bytes",
       lambda: B("P4Z", mut=set_frame(b"LUMQ", Z["trailing"])), "frame does not end at stored_length")
    a4("r29_p4_chrm_decodes_short", "R29", "camera 0's ZSTD CHRM frame with content size raw_length whose blocks "
       "give raw_length-1 bytes", lambda: B("P4Z", mut=set_frame(b"CHRM", short_frame)),
       "blocks decode to a length other than raw_length")
    a4("r29_p4_lumq_reserved_block", "R29", "camera 0's ZSTD LUMQ frame made of one reserved block (type 3)",
       lambda: B("P4Z", mut=set_frame(b"LUMQ", Z["reserved_block"])), None)
    a4("r30_p4_padding", "R30", "profile 4: the padding byte after QLIN = 0x01",
       lambda: (lambda d: patch(next(e["offset"] + e["stored_length"] for e in index_entries(d)
                                     if e["type"] == fourcc(b"QLIN")), b"\x01")(d))(B("P4L")), "padding")
    return V

# ---------------------------------------------------------------------------
# driver
# ---------------------------------------------------------------------------

def generate(outdir):
    table = []
    os.makedirs(os.path.join(outdir, "valid"), exist_ok=True)
    os.makedirs(os.path.join(outdir, "invalid"), exist_ok=True)
    for name, fn in VALID:
        m, desc = fn()
        data = build(m)
        exp = expect_valid(name, m, data)
        for prof, kw in ((LIGHT_FIELD_MODEL, dict(p3=False)), (IMAGE_MODEL, dict(p4=False))):
            try:
                check_file(data, **kw)
                assert m["profile"] != prof, name
            except Reject as r:
                assert m["profile"] == prof and r.rule == "R10a", (name, r.rule)
        with open(os.path.join(outdir, "valid", name + ".ptlf"), "wb") as f:
            f.write(data)
        with open(os.path.join(outdir, "valid", name + ".expect"), "w") as f:
            f.write(exp)
        table.append(("valid/" + name, "valid", desc, len(data)))
    names = set()
    for v in invalid_vectors():
        name, rule, status, desc = v["name"], v["rule"], v["status"], v["desc"]
        assert name not in names, name
        names.add(name)
        data = v["mk"]()
        stage = stage_of(rule)
        try:
            check_file(data)
            raise AssertionError("%s: checker accepted an invalid vector" % name)
        except Reject as r:
            got = (r.rule, r.status, stage_of(r.rule) if r.rule.startswith("R") else "?")
            assert got == (rule, status, stage), (name, got, (rule, status, stage), r.why)
            assert v["why"] is None or v["why"] in r.why, (name, r.why, v["why"])
        # verify (section 10's three passes) gives the same status unless the
        # vector says otherwise; only a decode-stage vector can differ
        vs = verify_status(data)
        assert vs == (v["verify"] or status), (name, vs, v["verify"] or status)
        assert v["verify"] is None or (stage == "decode" and v["verify"] != status), name
        # a 1.1 decoder without profile 3 (R10a): the status of phase A, else
        # PTLF_E_UNSUPPORTED, on open
        nf = None
        if len(data) >= 24 and struct.unpack_from("<I", data, 20)[0] == LIGHT_FIELD_MODEL:
            try:
                check_file(data, p3=False)
                raise AssertionError(name)
            except Reject as r:
                nf = r.status
            want = status if rule in ["R%d" % i for i in range(1, 11)] else "PTLF_E_UNSUPPORTED"
            assert nf == want, (name, nf, want)
        # the same for a 1.2 decoder without profile 4
        nf4 = None
        if len(data) >= 24 and struct.unpack_from("<I", data, 20)[0] == IMAGE_MODEL:
            try:
                check_file(data, p4=False)
                raise AssertionError(name)
            except Reject as r:
                nf4 = r.status
            want = status if rule in ["R%d" % i for i in range(1, 11)] else "PTLF_E_UNSUPPORTED"
            assert nf4 == want, (name, nf4, want)
        with open(os.path.join(outdir, "invalid", name + ".ptlf"), "wb") as f:
            f.write(data)
        with open(os.path.join(outdir, "invalid", name + ".expect"), "w") as f:
            f.write("# %s: %s\nexpect invalid\nrule %s\nstatus %s\nstage %s\n" %
                    (name, desc, rule, status, stage))
            if v["verify"]:
                f.write("verify_status %s\n" % v["verify"])
            if nf and nf != status:     # as verify_status: only when it differs
                f.write("status_without_profile3 %s\n" % nf)
            if nf4 and nf4 != status:
                f.write("status_without_profile4 %s\n" % nf4)
        ex = "%s %s (%s)" % (rule, status, stage)
        if v["verify"]:
            ex += "; verify %s" % v["verify"]
        if nf and nf != status:
            ex += "; without profile 3 %s" % nf
        if nf4 and nf4 != status:
            ex += "; without profile 4 %s" % nf4
        table.append(("invalid/" + name, ex, desc, len(data)))
    return table


def tree_files(d):
    out = {}
    for sub in ("valid", "invalid"):
        p = os.path.join(d, sub)
        if os.path.isdir(p):
            for n in sorted(os.listdir(p)):
                with open(os.path.join(p, n), "rb") as f:
                    out[sub + "/" + n] = f.read()
    return out


def selftest():
    # spec section 12: the minimal example is 582 bytes with chunks at 256, 448, 512, 576
    d = build(ptm2d_model(2, 1, 0x1001))
    assert len(d) == 582
    assert [e["offset"] for e in index_entries(d)] == [256, 448, 512, 576]
    assert d[0x40:0x44] == b"CAMS" and struct.unpack_from("<I", d, 0x40)[0] == 0x534D4143
    # rshr / rdiv semantics
    assert rshr(-3, 1) == -1 and rshr(-1, 1) == 0 and rshr(3, 1) == 2 and rshr(-2, 2) == 0
    assert rdiv(-3, 2) == -2 and rdiv(3, 2) == 2 and rdiv(-1, 3) == 0 and rdiv(5, 10) == 1
    # spec section 9.1: the example of the text, and scale invariance
    assert norm_light((1, 1, 0))[0] == norm_light((E20, E20, 0))[0] == (11585, 11585, 0)
    for small, big in SCALE_PAIRS:
        assert norm_light(small) == norm_light(big)
    assert norm_light((1 << 24, 0, -1))[0] == (16384, 0, 0)
    assert row_undelta(row_delta(bytes(range(12)), 4, 1), 4, 1) == bytes(range(12))
    assert row_undelta(row_delta(bytes(range(16)), 2, 2), 2, 2) == bytes(range(16))


def p4_assert_bounds():
    """the bounds section 16 claims, checked numerically (see SPEC-QUESTIONS.md Q42-Q52)"""
    r = p4_bound_checks()
    assert not r["sh_K"] and not r["hsh_K"] and not r["T"], r      # K_j and T[h] as the text derives them
    assert r["E_err"][0] < 3e-7, r["E_err"]                          # "within 3*10^-7 of exp"
    assert all(v < B21 for v in r["beta_max"].values()) and r["bil_beta_max"] < B21   # |beta| < 2^21
    assert r["ux_max"] <= 16385                                       # |ux|, |uy| <= 16385 (in fact <= 16384)
    assert r["w_bound"] and r["k_bound"] and r["e39_ok"], r           # |w| < 2^56, |k| < 2^63, e = 39 passes
    assert r["bil_a_min"] >= 16384                                    # a >= 16384
    assert r["lum_YC_max"] == 1 << 52                                 # "< 2^52": reached exactly (Q50)
    return r


def main(argv):
    selftest()
    assert worked_example()
    p4_worked_example()
    bounds = p4_assert_bounds()
    if "--bounds" in argv:
        for k, v in bounds.items():
            print("%s: %s" % (k, v))
        return 0
    if "--check" in argv:
        tmp = tempfile.mkdtemp(prefix="ptlf-vectors-")
        try:
            generate(tmp)
            a, b = tree_files(tmp), tree_files(HERE)
            bad = sorted(set(a) ^ set(b)) + sorted(k for k in set(a) & set(b) if a[k] != b[k])
            if bad:
                for k in bad:
                    print("differs: " + k, file=sys.stderr)
                return 1
            print("conformance vectors up to date (%d files), max relight |int-float| = %d LSB, "
                  "profile 4: %d LSB" % (len(a), MAXDIFF[0], max(P4_MAXDIFF.values())))
            return 0
        finally:
            shutil.rmtree(tmp)
    if "--table" in argv:
        tmp = tempfile.mkdtemp(prefix="ptlf-vectors-")
        try:
            table = generate(tmp)
        finally:
            shutil.rmtree(tmp)
        print("| vector | expect | what it exercises / which rule it breaks | bytes |")
        print("|---|---|---|---:|")
        for n, e, d, sz in table:
            print("| `%s` | %s | %s | %d |" % (n, e, d.replace("|", "\\|"), sz))
        return 0
    table = generate(HERE)
    # stale files from earlier runs
    made = set()
    for n, _, _, _ in table:
        made.add(n + ".ptlf")
        made.add(n + ".expect")
    for k in tree_files(HERE):
        if k not in made:
            os.remove(os.path.join(HERE, k))
    total = sum(len(v) for v in tree_files(HERE).values())
    print("wrote %d vectors (%d bytes), max relight |int-float| = %d LSB, profile 4: %d LSB"
          % (len(table), total, MAXDIFF[0], max(P4_MAXDIFF.values())))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
