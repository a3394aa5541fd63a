// ptlf.js - the ptlf runtime (runtime/*.c compiled to WebAssembly) as an
// ES module for browsers and node. No framework, no bundler.
//
//   import { loadPtlf } from './ptlf.js';
//   const ptlf = await loadPtlf({ zstd: (frame, raw) => zstddec.decode(frame, raw) });
//   const s = ptlf.open(bytes);                       // a Uint8Array
//   if (s !== 0) console.log(ptlf.statusName(s), ptlf.statusMessage(s));
//
// Every pixel is computed by the same C as the native runtime: this file
// only moves bytes. Two builds of the module exist, ptlf-simd.wasm
// (-msimd128) and ptlf.wasm; loadPtlf picks by feature detection.

// (func (result v128) i32.const 0 i8x16.splat): valid only with SIMD128.
const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123,
  3, 2, 1, 0, 10, 8, 1, 6, 0, 65, 0, 253, 15, 11]);

export function simdSupported() {
  try { return WebAssembly.validate(SIMD_PROBE); } catch { return false; }
}

export const PTLF_OK = 0;
export const PROFILE_LIGHT_FIELD = 1;
export const PROFILE_PTM_2D = 2;
export const PROFILE_LIGHT_FIELD_MODEL = 3; // spec 1.1 §15: the QUAD9 per-pixel model
export const PROFILE_IMAGE_MODEL = 4;       // spec 1.2 §16: one image, a named basis per pixel
// MODL's basis and layout (runtime/ptlf.h PTLF_BASIS_*, PTLF_LAYOUT_*)
export const BASIS_NAMES = { 1: 'QUAD9', 2: 'PTM6', 3: 'HSH', 4: 'SH', 16: 'RBF', 17: 'BILINEAR' };
export const LAYOUT_NAMES = ['LUM', 'RGB', 'MRGB'];

// A profile 4 model (Ptlf.model()) as the page names it: "HSH9 RGB",
// "PTM6 LUM", "RBF MRGB k=27, 60 samples", "BILINEAR MRGB k=9, 8x8 grid".
export function imageModelName(m) {
  const b = BASIS_NAMES[m.basis] || `basis ${m.basis}`;
  const l = LAYOUT_NAMES[m.layout] || `layout ${m.layout}`;
  if (m.basis === 16) return `${b} ${l} k=${m.coefCount}, ${m.sampleCount} samples`;
  if (m.basis === 17) return `${b} ${l} k=${m.coefCount}, ${m.grid}x${m.grid} grid`;
  return `${b}${b.endsWith(String(m.coefCount)) ? '' : m.coefCount} ${l}`;
}
export const FLAG_HAS_BACK = 1;
export const FLAG_HAS_DEPTH = 2;
export const MODES = { default: 0, 'diffuse-gain': 1, specular: 2, normals: 3 };
export const fourcc = (t) => t.charCodeAt(0) | t.charCodeAt(1) << 8 |
  t.charCodeAt(2) << 16 | (t.charCodeAt(3) << 24 >>> 0);

// C's lround: half away from zero (the native tools convert this way).
export function lround(x) {
  const t = Math.trunc(x);
  return Math.abs(x - t) >= 0.5 ? t + Math.sign(x) : t;
}

// The runtime's integer light: the direction's unit vector times 2^24, as
// `ptlf relight` and `ptlf view` make it.
export function lightQ24(v) {
  const n = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return v.map((c) => lround(c / n * 16777216.0));
}

// Fetch (browser) or read (node) the module bytes.
async function moduleBytes(url) {
  if (typeof process !== 'undefined' && process.versions && process.versions.node &&
      url.protocol === 'file:') {
    const fs = await import('node:fs/promises');
    return fs.readFile(url);
  }
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
}

export class Ptlf {
  constructor(zstd, simd) {
    this.x = null; // the module's exports, set by loadPtlf
    this.zstd = zstd;
    this.simd = simd;
    this.fileBytes = null;   // the file of web_open_reader
    this.zstdMs = 0;         // time spent in the zstd hook
  }

  mem() { return new Uint8Array(this.x.memory.buffer); }
  u32(ptr, n) { return new Uint32Array(this.x.memory.buffer, ptr, n); }
  cstr(ptr) {
    const m = this.mem();
    let e = ptr;
    while (m[e]) e++;
    return new TextDecoder().decode(m.subarray(ptr, e));
  }
  statusName(s) { return this.cstr(this.x.web_status_name(s)); }
  statusMessage(s) { return this.cstr(this.x.web_status_message(s)); }
  alloc(n) {
    const p = this.x.web_alloc(n);
    if (!p) throw new Error('ptlf: out of WebAssembly memory');
    return p;
  }

  // Give back the module's memory (web_reset): the buffers this object
  // allocated (scratch, params) go with it and are allocated again.
  reset() {
    this.x.web_reset();
    this.scratchPtr = 0;
    this.scratchSize = 0;
    this.params = 0;
  }

  // Open a file held in memory: its bytes are copied into the module.
  open(bytes) {
    this.reset();
    const p = this.alloc(bytes.length);
    this.mem().set(bytes, p);
    this.fileBytes = null;
    return this.x.web_open(p, bytes.length);
  }

  // Open through the runtime's read callback (ptlf_open_reader), the
  // bytes staying in JavaScript.
  openReader(bytes) {
    this.reset();
    this.fileBytes = bytes;
    return this.x.web_open_reader(bytes.length);
  }

  info() {
    const v = Array.from(this.u32(this.x.web_info(), 15));
    return { profile: v[0], flags: v[1], cameraCount: v[2], chunkCount: v[3],
      fileSize: v[4] + v[5] * 4294967296, tauQ14: v[6], lightCount: v[7],
      triangleCount: v[8], metaCount: v[9], versionMajor: v[10], versionMinor: v[11],
      errorChunk: v[12], width: v[13], height: v[14] };
  }
  out(n) { return Array.from(this.u32(this.x.web_out(), n)); }

  camera(i) {
    const s = this.x.web_camera(i);
    const [width, height, projection, extentQ16] = this.out(4);
    return { status: s, width, height, projection, extentQ16 };
  }

  // The per-pixel model (ptlf_get_model): profile 3's MODL and VDIR's
  // counts; profile 4's MODL (basis, coefCount k, layout, minLzQ14), its
  // plane count P and BTAB's sample count N, grid G and rbfKQ16 K. All 0
  // for profiles 1 and 2.
  model() {
    const s = this.x.web_model();
    const [basis, coefCount, horizon, visibility, directionCount, vdirTriangleCount,
      layout, minLzQ14, planeCount, sampleCount, grid, rbfKQ16] = this.out(12);
    return { status: s, basis, coefCount, horizon, visibility, directionCount, vdirTriangleCount,
      layout, minLzQ14, planeCount, sampleCount, grid, rbfKQ16 };
  }

  // Relight camera (0 for a 2D PTM or a profile 4 image) for a camera-frame light given as the
  // runtime's integers (lightQ24), into rgba (a Uint8ClampedArray of
  // width*height*4, e.g. an ImageData's data). Returns the status.
  relight(camera, lq, rgba, mode = 0, mp = {}) {
    const p = this.scratch(rgba.length);
    const s = this.x.web_relight(camera, lq[0], lq[1], lq[2], mode, mp.gainQ8 || 0,
      mp.kdQ14 || 0, mp.ksQ14 || 0, mp.exponent || 0, p);
    if (s === 0) rgba.set(this.mem().subarray(p, p + rgba.length));
    return s;
  }

  renderInit() { return this.x.web_render_init(); }

  // A novel view: v = { eye, target, up, light (world, float), tanHalfFov,
  // width, height, background [r,g,b] }, converted as `ptlf view` does.
  render(v, rgba) {
    const q = [];
    for (const k of ['eye', 'target', 'up']) for (const c of v[k]) q.push(lround(c * 65536.0));
    for (const c of lightQ24(v.light)) q.push(c);
    q.push(lround(v.tanHalfFov * 65536));
    const pp = this.params ||= this.alloc(64);
    new Int32Array(this.x.memory.buffer, pp, 13).set(q);
    const bg = v.background || [40, 40, 40];
    const p = this.scratch(v.width * v.height * 4);
    const s = this.x.web_render(pp, v.width, v.height, bg[0] << 16 | bg[1] << 8 | bg[2], p);
    if (s === 0) rgba.set(this.mem().subarray(p, p + v.width * v.height * 4));
    return s;
  }

  // One output buffer in the module, grown when needed (allocations are
  // never freed until the next open).
  scratch(n) {
    if (!this.scratchPtr || this.scratchSize < n) {
      this.scratchPtr = this.alloc(n);
      this.scratchSize = n;
    }
    return this.scratchPtr;
  }

  imports() {
    return {
      env: {
        zstd_decompress: (frame, len, dst, raw) => {
          const t0 = performance.now();
          try {
            const out = this.zstd(this.mem().slice(frame, frame + len), raw);
            if (out.length !== raw) return 1;
            this.mem().set(out, dst);
            return 0;
          } catch {
            return 1; // the runtime reports PTLF_E_ZSTD_DATA
          } finally {
            this.zstdMs += performance.now() - t0;
          }
        },
        file_read: (offset, dst, len) => {
          const f = this.fileBytes;
          if (!f || offset + len > f.length) return 1;
          this.mem().set(f.subarray(offset, offset + len), dst);
          return 0;
        },
      },
    };
  }
}

// Load the module: opts.zstd(frame, rawLength) is a zstd frame
// decompressor (Uint8Array -> Uint8Array of rawLength bytes; throwing or
// another length means bad data); opts.simd true/false forces a build,
// undefined detects; opts.base is the URL of the folder holding the .wasm.
export async function loadPtlf(opts = {}) {
  const simd = opts.simd ?? simdSupported();
  const base = opts.base ? new URL(opts.base) : new URL('.', import.meta.url);
  const bytes = await moduleBytes(new URL(simd ? 'ptlf-simd.wasm' : 'ptlf.wasm', base));
  const ptlf = new Ptlf(opts.zstd || (() => { throw new Error('no zstd decoder'); }), simd);
  const { instance } = await WebAssembly.instantiate(bytes, ptlf.imports());
  ptlf.x = instance.exports;
  return ptlf;
}
