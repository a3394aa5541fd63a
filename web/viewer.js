// viewer.js - the ptlf page: open a file (picker, drag and drop, ?src=URL),
// relight a 2D PTM or a profile 4 image (PTM6, HSH, SH, QUAD9, RBF,
// BILINEAR) by dragging the light, orbit a light field (profile 1, or
// profile 3's QUAD9 model), or relight one of its cameras. All pixels come
// from the runtime in ptlf.wasm; this file handles input and timing.
import { loadPtlf, lightQ24, imageModelName, PROFILE_PTM_2D, PROFILE_LIGHT_FIELD_MODEL,
  PROFILE_IMAGE_MODEL } from './ptlf.js';
import { ZSTDDecoder } from './zstddec.mjs';

const $ = (id) => document.getElementById(id);
const canvas = $('view');
const ctx = canvas.getContext('2d');
const low = document.createElement('canvas'); // half-resolution frames while moving
const lowCtx = low.getContext('2d');

const DEFAULT_VIEW = { eye: [0, 0.6, 3.1], target: [0, 0, 0], up: [0, 1, 0],
  light: [0.5, 0.6, 0.6], fov: 28, width: 512, height: 512, background: [40, 40, 40] };

const st = {
  ptlf: null, open: false, profile: 0, info: null,
  light2d: [0, 0, 1], mode: 0,
  camera: -1, // a light field's camera relit by light2d; -1: novel views
  model: null,
  view: structuredClone(DEFAULT_VIEW),
  moving: false, stillTimer: 0, pending: false,
  frames: [], lastMs: 0, decodeMs: 0, openMs: 0, firstImageMs: 0, t0: 0,
  image: null, lowImage: null,
};

// A single image (a 2D PTM, profile 2, or a profile 4 IMAGE_MODEL file):
// one camera, relit, no novel views.
const singleImage = () => st.profile === PROFILE_PTM_2D || st.profile === PROFILE_IMAGE_MODEL;
// A camera image relit by light2d (a single image, or a light field's
// camera), not a novel view.
const cameraImage = () => singleImage() || st.camera >= 0;
// The RTIViewer modes are the paper's PTMs' (profiles 1 and 2); profiles 3
// and 4 relight in the default mode only (`ptlf relight` refuses the rest).
const modesapply = () => st.profile !== PROFILE_IMAGE_MODEL;

function kind() {
  if (st.profile === PROFILE_PTM_2D) return '2D PTM';
  if (st.profile === PROFILE_IMAGE_MODEL) return `image model ${imageModelName(st.model)}`;
  if (st.profile !== PROFILE_LIGHT_FIELD_MODEL) return 'light field';
  const m = st.model;
  return `light field, QUAD9 model${m.horizon ? ', horizon' : ''}` +
    `${m.visibility ? `, visibility on ${m.directionCount} directions` : ''}`;
}

function setStatus(text, error = false) {
  $('status').textContent = text;
  $('status').classList.toggle('error', error);
}

function showStatusError(what, s) {
  const p = st.ptlf;
  setStatus(`${what}: ${p.statusName(s)}: ${p.statusMessage(s)}`, true);
}

function stats() {
  const now = performance.now();
  st.frames = st.frames.filter((t) => now - t < 1000);
  const i = st.info;
  const lines = [];
  if (i) {
    const m = st.model;
    lines.push(i.profile === PROFILE_PTM_2D ? `2D PTM ${i.width}x${i.height}`
      : i.profile === PROFILE_IMAGE_MODEL ? `${kind()}\n${i.width}x${i.height}, ${m.planeCount} planes` +
        `${m.minLzQ14 ? `, min_lz ${(m.minLzQ14 / 16384).toFixed(3)}` : ''}`
      : `${kind()}: ${i.cameraCount} cameras ${i.width}x${i.height}, ${i.lightCount} lights`);
    lines.push(`file ${(i.fileSize / 1048576).toFixed(2)} MiB, open ${st.openMs.toFixed(1)} ms`);
  }
  if (i && cameraImage()) {
    const [x, y, z] = st.light2d;
    lines.push(`light ${x.toFixed(2)},${y.toFixed(2)},${z.toFixed(2)} ` +
      `(elevation ${(Math.asin(Math.max(-1, Math.min(1, z))) * 180 / Math.PI).toFixed(0)}°)`);
  }
  if (i) lines.push(`${singleImage() ? 'decode planes' : 'renderer set-up'} ${st.decodeMs.toFixed(1)} ms, ` +
    `zstd so far ${st.ptlf.zstdMs.toFixed(1)} ms`);
  lines.push(`frame ${st.lastMs.toFixed(1)} ms, ${st.frames.length} frames/s`);
  if (st.firstImageMs) lines.push(`first image ${st.firstImageMs.toFixed(0)} ms after load start`);
  $('stats').textContent = lines.join('\n');
}

// ---- drawing ----

function image(w, h, lowRes) {
  const key = lowRes ? 'lowImage' : 'image';
  if (!st[key] || st[key].width !== w || st[key].height !== h) st[key] = new ImageData(w, h);
  return st[key];
}

function draw() {
  st.pending = false;
  if (!st.open) return 0;
  const t = performance.now();
  let s;
  if (cameraImage()) {
    const k = Math.max(st.camera, 0);
    const c = st.ptlf.camera(k);
    s = c.status;
    if (s === 0) {
      if (canvas.width !== c.width || canvas.height !== c.height) { canvas.width = c.width; canvas.height = c.height; }
      const img = image(c.width, c.height, false);
      s = st.ptlf.relight(k, lightQ24(st.light2d), img.data, st.mode);
      if (s === 0) ctx.putImageData(img, 0, 0);
    }
  } else {
    const v = st.view;
    const lowRes = st.moving;
    const w = lowRes ? v.width >> 1 : v.width, h = lowRes ? v.height >> 1 : v.height;
    const img = image(w, h, lowRes);
    s = st.ptlf.render({ ...v, width: w, height: h,
      tanHalfFov: Math.tan(v.fov * Math.PI / 360) }, img.data);
    if (s === 0) {
      if (lowRes) {
        low.width = w; low.height = h;
        lowCtx.putImageData(img, 0, 0);
        ctx.imageSmoothingEnabled = true;
        ctx.drawImage(low, 0, 0, v.width, v.height);
      } else {
        ctx.putImageData(img, 0, 0);
      }
    }
  }
  st.lastMs = performance.now() - t;
  st.frames.push(performance.now());
  if (s !== 0) showStatusError('render', s);
  else if (!st.firstImageMs && st.t0) st.firstImageMs = performance.now() - st.t0;
  stats();
  return s;
}

function request() {
  if (!st.pending) { st.pending = true; requestAnimationFrame(() => safe(draw)); }
}

// Moving: half resolution; 150 ms after the last change, full resolution.
function moved() {
  st.moving = true;
  clearTimeout(st.stillTimer);
  st.stillTimer = setTimeout(() => { st.moving = false; request(); }, 150);
  request();
}

function safe(fn) {
  try { return fn(); } catch (e) { setStatus(`error: ${e.message}`, true); return -1; }
}

// ---- opening ----

async function openBytes(bytes, name) {
  const p = st.ptlf;
  st.open = false;
  const t = performance.now();
  p.zstdMs = 0;
  let s = p.open(bytes);
  st.openMs = performance.now() - t;
  if (s !== 0) { st.info = null; showStatusError(`${name}`, s); stats(); return s; }
  st.info = p.info();
  st.profile = st.info.profile;
  st.model = p.model();
  st.camera = -1;
  $('camera').value = '-1';
  $('camera').max = String(st.info.cameraCount - 1);
  $('camera-box').classList.toggle('hidden', singleImage());
  if (!modesapply()) { st.mode = 0; $('mode').value = '0'; }
  showControls();
  const td = performance.now();
  if (singleImage()) { // decode the planes now: the first frame only relights
    canvas.width = st.info.width; canvas.height = st.info.height;
    s = p.x.web_relight(0, 0, 0, 1 << 24, 0, 0, 0, 0, 0, p.scratch(st.info.width * st.info.height * 4));
  } else {
    canvas.width = st.view.width; canvas.height = st.view.height;
    s = p.renderInit();
  }
  st.decodeMs = performance.now() - td;
  if (s !== 0) { showStatusError(`${name}`, s); stats(); return s; }
  st.open = true;
  setStatus(`${name}: ${kind()}, version ${st.info.versionMajor}.${st.info.versionMinor}`);
  return draw();
}

function showControls() {
  $('mode-box').classList.toggle('hidden', !cameraImage() || !modesapply());
}

// A light field's camera k relit (-1: back to novel views).
function setCamera(k) {
  if (!st.open || singleImage()) return;
  st.camera = Math.max(-1, Math.min(st.info.cameraCount - 1, Math.trunc(Number(k)) || 0));
  $('camera').value = String(st.camera);
  if (st.camera < 0) { canvas.width = st.view.width; canvas.height = st.view.height; }
  showControls();
  request();
}

async function openUrl(url) {
  st.t0 = performance.now();
  st.firstImageMs = 0;
  setStatus(`loading ${url} ...`);
  const r = await fetch(url);
  if (!r.ok) { setStatus(`${url}: HTTP ${r.status}`, true); return -1; }
  return openBytes(new Uint8Array(await r.arrayBuffer()), url);
}

async function openFile(f) {
  st.t0 = performance.now();
  st.firstImageMs = 0;
  return openBytes(new Uint8Array(await f.arrayBuffer()), f.name);
}

// ---- input ----

// The light from the pointer, as openlime's (Controller2D and ShaderRTI's
// setLight) and RTIViewer's: the canvas is [-1, 1] on both axes (y up),
// the square is mapped onto the unit disk (a point outside it is pulled to
// the rim) and the disk onto the upper hemisphere, z = sqrt(1 - x^2 - y^2):
// the centre is the light from the camera, the rim the horizon. A basis
// with an elevation limit (HSH's min_lz) is held there by the runtime
// (spec §16.5: cos θ = max(lz, min_lz)), as `ptlf relight` is.
function diskLight(ev) {
  const r = canvas.getBoundingClientRect();
  let x = 2 * (ev.clientX - r.left) / r.width - 1;
  let y = 1 - 2 * (ev.clientY - r.top) / r.height;
  const d = x * x + y * y;
  if (d > 1) { const n = Math.sqrt(d); x /= n; y /= n; }
  st.light2d = [x, y, Math.sqrt(Math.max(0, 1 - x * x - y * y))];
}

function rotateAbout(v, axis, a) { // Rodrigues: v rotated by a about a unit axis
  const [x, y, z] = axis, c = Math.cos(a), s = Math.sin(a), d = v[0] * x + v[1] * y + v[2] * z;
  return [v[0] * c + (y * v[2] - z * v[1]) * s + x * d * (1 - c),
    v[1] * c + (z * v[0] - x * v[2]) * s + y * d * (1 - c),
    v[2] * c + (x * v[1] - y * v[0]) * s + z * d * (1 - c)];
}

function orbit(vec, dx, dy) { // yaw about world up, pitch about the view's right
  let v = rotateAbout(vec, [0, 1, 0], -dx);
  const len = Math.hypot(...v);
  const right = [v[2], 0, -v[0]];
  const rl = Math.hypot(...right);
  if (rl > 1e-6) {
    const w = rotateAbout(v, right.map((c) => c / rl), dy);
    if (Math.abs(w[1]) / len < 0.98) v = w; // stay off the poles
  }
  return v;
}

function orbitEye(dx, dy) { st.view.eye = orbit(st.view.eye, dx, dy); moved(); }
function moveLight(dx, dy) { st.view.light = orbit(st.view.light, dx, dy); moved(); }
function zoom(f) {
  const old = st.view.eye;
  st.view.eye = old.map((c) => c * f);
  if (Math.hypot(...st.view.eye) > 60) st.view.eye = old;
  moved();
  // the runtime refuses an eye inside the camera sphere: step back
  setTimeout(() => { if ($('status').classList.contains('error') && f < 1) { st.view.eye = old; request(); } }, 0);
}

let drag = null;
canvas.addEventListener('pointerdown', (ev) => {
  if (!st.open) return;
  canvas.setPointerCapture(ev.pointerId);
  drag = { x: ev.clientX, y: ev.clientY };
  if (cameraImage()) { diskLight(ev); moved(); }
});
canvas.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  if (cameraImage()) { diskLight(ev); moved(); return; }
  const dx = (ev.clientX - drag.x) * 0.01, dy = (ev.clientY - drag.y) * 0.01;
  drag = { x: ev.clientX, y: ev.clientY };
  if (ev.shiftKey) moveLight(dx, dy); else orbitEye(dx, dy);
});
canvas.addEventListener('pointerup', () => { drag = null; });
canvas.addEventListener('wheel', (ev) => {
  if (!st.open || cameraImage()) return;
  ev.preventDefault();
  zoom(ev.deltaY > 0 ? 1.08 : 1 / 1.08);
}, { passive: false });

window.addEventListener('keydown', (ev) => safe(() => {
  if (!st.open || ev.target.tagName === 'SELECT' || ev.target.tagName === 'INPUT') return;
  const k = ev.key, step = 0.08;
  const arrows = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
  if (arrows[k]) {
    ev.preventDefault();
    const [dx, dy] = arrows[k];
    if (cameraImage()) {
      let [x, y] = st.light2d;
      x += dx; y -= dy;
      const d = Math.hypot(x, y);
      if (d > 1) { x /= d; y /= d; }
      st.light2d = [x, y, Math.sqrt(Math.max(0, 1 - x * x - y * y))];
      moved();
    } else if (ev.shiftKey) moveLight(dx, dy); else orbitEye(dx, dy);
  } else if (k === '+' || k === '=') zoom(1 / 1.08);
  else if (k === '-' || k === '_') zoom(1.08);
  else if (k === 'm' && cameraImage() && modesapply()) {
    st.mode = (st.mode + 1) % 4; $('mode').value = String(st.mode); request();
  } else if (k === 'c' && !singleImage()) {
    setCamera(st.camera + 1 < st.info.cameraCount ? st.camera + 1 : -1);
  } else if (k === 'r') {
    st.view = structuredClone(DEFAULT_VIEW); st.light2d = [0, 0, 1]; request();
  }
}));

$('mode').addEventListener('change', () => { st.mode = Number($('mode').value); request(); });
$('camera').addEventListener('change', () => safe(() => setCamera($('camera').value)));
$('file').addEventListener('change', (ev) => {
  const f = ev.target.files[0];
  if (f) openFile(f).catch((e) => setStatus(`error: ${e.message}`, true));
});
const stage = $('stage');
stage.addEventListener('dragover', (ev) => { ev.preventDefault(); stage.classList.add('drop'); });
stage.addEventListener('dragleave', () => stage.classList.remove('drop'));
stage.addEventListener('drop', (ev) => {
  ev.preventDefault();
  stage.classList.remove('drop');
  const f = ev.dataTransfer.files[0];
  if (f) openFile(f).catch((e) => setStatus(`error: ${e.message}`, true));
});

// ---- the API the tests and benchmarks drive (window.ptlfViewer) ----

function pixels() { // the canvas as RGB bytes, base64
  const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  const rgb = new Uint8Array(canvas.width * canvas.height * 3);
  for (let i = 0, j = 0; i < d.length; i += 4, j += 3) { rgb[j] = d[i]; rgb[j + 1] = d[i + 1]; rgb[j + 2] = d[i + 2]; }
  let s = '';
  for (let i = 0; i < rgb.length; i += 0x8000) s += String.fromCharCode(...rgb.subarray(i, i + 0x8000));
  return { width: canvas.width, height: canvas.height, rgb: btoa(s) };
}

async function init() {
  const zd = new ZSTDDecoder();
  await zd.init();
  const q = new URLSearchParams(location.search);
  const simd = q.has('simd') ? q.get('simd') === '1' : undefined;
  st.ptlf = await loadPtlf({ simd, zstd: (frame, raw) => zd.decode(frame, raw) });
  $('build').textContent = st.ptlf.simd ? 'WebAssembly SIMD128 build' : 'WebAssembly scalar build';
  window.ptlfViewer = {
    simd: st.ptlf.simd,
    ptlf: st.ptlf,
    openUrl: (u) => openUrl(u),
    // set { eye, light, fov, width, height, light2d, mode, camera } and
    // draw at full resolution (camera: a light field's camera relit by
    // light2d, -1 novel views; kept until changed or a file is opened)
    show(o) {
      Object.assign(st.view, Object.fromEntries(Object.entries(o).filter(([k]) => k in DEFAULT_VIEW)));
      if (o.light2d) st.light2d = o.light2d;
      if (o.mode !== undefined) { st.mode = o.mode; $('mode').value = String(o.mode); }
      if (o.camera !== undefined && !singleImage()) {
        st.camera = o.camera; $('camera').value = String(o.camera); showControls();
      }
      if (!cameraImage() && st.open) { canvas.width = st.view.width; canvas.height = st.view.height; }
      st.moving = false;
      return draw();
    },
    // n frames as fast as possible (moving the eye or the light a little each)
    bench(n, moveLight2d) {
      const t = performance.now();
      for (let i = 0; i < n; i++) {
        if (cameraImage()) { const a = i * 0.1; st.light2d = lightAt(a, moveLight2d); }
        else st.view.eye = rotateAbout(st.view.eye, [0, 1, 0], 0.01);
        if (draw() !== 0) return -1;
      }
      return n / ((performance.now() - t) / 1000);
    },
    pixels,
    light: () => st.light2d.slice(), // the camera-frame light of the camera image
    status: () => ({ text: $('status').textContent, error: $('status').classList.contains('error') }),
    stats: () => ({ firstImageMs: st.firstImageMs, openMs: st.openMs, decodeMs: st.decodeMs,
      zstdMs: st.ptlf.zstdMs }),
  };
  function lightAt(a) { const x = 0.5 * Math.cos(a), y = 0.5 * Math.sin(a); return [x, y, Math.sqrt(1 - x * x - y * y)]; }
  const src = q.get('src');
  if (src) await openUrl(src);
}

init().catch((e) => setStatus(`error: ${e.message}`, true));
