// The page in headless chromium: a light field of the paper's model
// (profile 1) and one of the QUAD9 model (profile 3, spec 1.1 §15: horizon
// and visibility bits; synth, zstd chunks through the hook), a small 2D PTM
// made from the first, and the coin of ../shared when present render to
// exactly the bytes of `ptlf view` / `ptlf relight` (novel views, and
// cameras of the light fields relit), with the SIMD and the scalar build;
// so do profile 4 images (spec 1.2 §16): `ptlf import` of ../shared's
// vase.rti and relight folders (HSH9 RGB, PTM6 LUM, PTM6 RGB, RBF MRGB
// k=27) when present, of synthetic .rti files written here (HSH9 and HSH16
// RGB) and the profile 4 conformance vectors (every basis and layout),
// lit from the page's inputs and from the mouse (openlime's hemisphere);
// bad files show their status and no uncaught error reaches the console.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { PNG } from 'pngjs';
import puppeteer from 'puppeteer-core';
import { serve } from './serve.mjs';

const WEB = path.resolve(process.env.PTLF_WEB || '../build/web');
const PTLF = path.resolve(process.env.PTLF || '../build/ptlf');
const SHARED = path.resolve(process.env.PTLF_SHARED || '../../shared');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const DATA = path.join(WEB, 'test-data');
const ptlf = (...a) => execFileSync(PTLF, a, { stdio: ['ignore', 'ignore', 'inherit'] });

let browser, srv;
const coins = fs.existsSync(path.join(SHARED, 'data/ptm'))
  ? fs.readdirSync(path.join(SHARED, 'data/ptm')).filter((f) => f.endsWith('.ptm')) : [];

// The cases: file, page parameters, the tool's command for the same image.
const LF_VIEWS = [
  { eye: [0, 0.6, 3.1], light: [0.5, 0.6, 0.6], fov: 28, width: 128, height: 128 },
  { eye: [1.9, -0.7, -2.4], light: [-0.3, 0.2, 0.9], fov: 40, width: 96, height: 64 },
];
const LIGHTS_2D = [
  { light2d: [0.5, 0.3, 0.8], mode: 'default' },
  { light2d: [-0.4, 0.6, 0.5], mode: 'specular' },
  { light2d: [0.1, -0.2, 0.9], mode: 'normals' },
  { light2d: [0.3, 0.3, 0.7], mode: 'diffuse-gain' },
];
const MODE = { default: 0, 'diffuse-gain': 1, specular: 2, normals: 3 };
// The light fields: profile 1 (--model paper, named: the encoder's default
// is to become quad9) and profile 3, with visibility on 162 directions and
// on 2562 (spec 1.1's maximum D: a renderer slot of 16 + 2562/8 bytes a
// pixel, which the runtime's limits alone do not tell).
const LFS = [
  { file: 'lf.ptlf', name: 'paper', profile: 1, cameras: 42, args: ['--model', 'paper', '--size', '64'] },
  { file: 'lf-q9.ptlf', name: 'quad9', profile: 3, cameras: 42, args: ['--model', 'quad9', '--size', '64'] },
  { file: 'lf-q9-2562.ptlf', name: 'quad9 D=2562', profile: 3, cameras: 12,
    args: ['--model', 'quad9', '--vis-dirs', '2562', '--size', '32'] },
];
// Cameras of a light field relit (camera-frame lights, as `ptlf relight`
// without --world); profile 3 relights in the default mode only.
const LF_CAMERAS = [
  { camera: 0, light2d: [0.5, 0.3, 0.8], mode: 'default' },
  { camera: 17, light2d: [-0.6, 0.1, 0.4], mode: 'default' },
  { camera: 41, light2d: [0.2, -0.7, -0.3], mode: 'default' },
  { camera: 5, light2d: [0.3, 0.3, 0.7], mode: 'specular', paperOnly: true },
];

// Profile 4 (IMAGE_MODEL) images: `ptlf import` of ../shared's sources
// (when present), of synthetic .rti files written here, and the valid
// profile 4 conformance vectors as they are. name: what the page's info
// line must show (ptlf_get_model's basis and layout).
const SHARED_P4 = [
  { src: 'rti/vase.rti', file: 'p4-vase.ptlf', name: 'HSH9 RGB' },
  { src: 'relight/hsh', file: 'p4-hsh.ptlf', name: 'HSH9 RGB' },
  { src: 'relight/lptm', file: 'p4-lptm.ptlf', name: 'PTM6 LUM' },
  { src: 'relight/ptm', file: 'p4-ptm.ptlf', name: 'PTM6 RGB' },
  { src: 'relight/rbf27', file: 'p4-rbf27.ptlf', name: 'RBF MRGB k=27' },
];
const SYN_P4 = [
  { terms: 9, w: 48, h: 32, file: 'p4-syn9.ptlf', name: 'HSH9 RGB', zstd: '3' },
  { terms: 16, w: 21, h: 13, file: 'p4-syn16.ptlf', name: 'HSH16 RGB', zstd: '0' },
];
const VEC_P4 = fs.readdirSync(path.resolve('../tests/conformance/valid'))
  .filter((f) => /^v\d+_p4_.*\.ptlf$/.test(f));
// Lights: overhead, mid, low (below HSH's elevation limits), near the
// horizon, each quadrant.
const LIGHTS_P4 = [[0.5, 0.3, 0.8], [-0.6, 0.7, 0.12], [0.9, -0.2, 0.05], [-0.3, -0.4, 0.86], [0.02, -0.01, 0.99]];
const p4Files = []; // { file, name } made in before()
let p4Note = '';

// A CHI .rti (HSH, RGB bands, 1 byte a term: encoder/rti/rti_file.h) of a
// smooth pattern with noise, T terms.
function synthRti(file, terms, w, h) {
  const head = Buffer.from(`#HSH1.2\n# written by web/test/page.test.mjs\n3\n${w} ${h} 3\n${terms} 2 1\n`);
  const f = Buffer.alloc(8 * terms);
  for (let t = 0; t < terms; t++) {
    f.writeFloatLE(t === 0 ? 1.5 : 0.9 / (1 + t / 4), 4 * t);
    f.writeFloatLE(t === 0 ? 0.01 : -0.45 / (1 + t / 4), 4 * (terms + t));
  }
  const body = Buffer.alloc(w * h * 3 * terms);
  let x = 2463534242;
  for (let i = 0; i < body.length; i++) {
    x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0;
    const px = Math.floor(i / (3 * terms)), t = i % terms;
    const smooth = 128 + 90 * Math.sin((px % w) / 5 + t) * Math.cos(Math.floor(px / w) / 4);
    body[i] = Math.max(0, Math.min(255, Math.round(smooth + (x & 31) - 16)));
  }
  fs.writeFileSync(file, Buffer.concat([head, f, body]));
}

function makeP4() {
  const tried = [];
  for (const c of SHARED_P4) {
    const src = path.join(SHARED, 'data', c.src);
    if (!fs.existsSync(src)) { tried.push(`${c.src} absent`); continue; }
    try {
      ptlf('import', src, '-o', path.join(DATA, c.file), '--zstd', '3');
      p4Files.push({ file: c.file, name: c.name, big: true });
    } catch (e) { tried.push(`import ${c.src}: ${e.message}`); }
  }
  for (const c of SYN_P4) {
    try {
      const rti = path.join(DATA, c.file.replace(/\.ptlf$/, '.rti'));
      synthRti(rti, c.terms, c.w, c.h);
      ptlf('import', rti, '-o', path.join(DATA, c.file), '--zstd', c.zstd);
      p4Files.push({ file: c.file, name: c.name });
    } catch (e) { tried.push(`synthetic .rti: ${e.message}`); }
  }
  for (const v of VEC_P4) {
    fs.copyFileSync(path.join('../tests/conformance/valid', v), path.join(DATA, v));
    p4Files.push({ file: v, name: 'image model' });
  }
  p4Note = tried.join('; ');
}

// `ptlf relight` of a profile 4 file, once per file and light.
const relit = new Map();
function toolRelight(f, l) {
  const key = `${f} ${l.join(',')}`;
  if (!relit.has(key)) {
    const out = path.join(DATA, `relight-${f}-${relit.size}.png`);
    ptlf('relight', path.join(DATA, f), '--light', l.join(','), '-o', out);
    relit.set(key, png(out));
  }
  return relit.get(key);
}

function png(file) {
  const p = PNG.sync.read(fs.readFileSync(file));
  const rgb = Buffer.alloc(p.width * p.height * 3);
  for (let i = 0, j = 0; i < p.data.length; i += 4, j += 3) p.data.copy(rgb, j, i, i + 3);
  return { width: p.width, height: p.height, rgb };
}

before(async () => {
  fs.mkdirSync(DATA, { recursive: true });
  for (const l of LFS) {
    const f = path.join(DATA, l.file);
    if (!fs.existsSync(f)) ptlf('synth', ...l.args, '--cameras', String(l.cameras), '--lights', '42', '-q', '-o', f);
  }
  ptlf('export', path.join(DATA, 'lf.ptlf'), '--camera', '0', '-o', path.join(DATA, 'cam0.ptm'));
  ptlf('import', path.join(DATA, 'cam0.ptm'), '-o', path.join(DATA, 'ptm2d.ptlf'));
  for (const c of coins) ptlf('import', path.join(SHARED, 'data/ptm', c), '-o', path.join(DATA, c.replace(/\.ptm$/, '.ptlf')));
  // bad files
  const good = fs.readFileSync(path.join(DATA, 'ptm2d.ptlf'));
  fs.writeFileSync(path.join(DATA, 'bad-truncated.ptlf'), good.subarray(0, good.length - 1000));
  const flip = Buffer.from(good);
  flip[flip.length - 200] ^= 0x10;
  fs.writeFileSync(path.join(DATA, 'bad-bitflip.ptlf'), flip);
  fs.writeFileSync(path.join(DATA, 'bad-notptlf.ptlf'), '<html>not a ptlf file</html>\n');
  const q9 = fs.readFileSync(path.join(DATA, 'lf-q9.ptlf'));
  fs.writeFileSync(path.join(DATA, 'bad-q9-truncated.ptlf'), q9.subarray(0, q9.length - 1000));
  makeP4();
  if (fs.existsSync(path.join(DATA, 'p4-syn9.ptlf'))) {
    const p4 = fs.readFileSync(path.join(DATA, 'p4-syn9.ptlf'));
    fs.writeFileSync(path.join(DATA, 'bad-p4-truncated.ptlf'), p4.subarray(0, p4.length - 500));
  }
  srv = await serve(WEB);
  browser = await puppeteer.launch({ executablePath: CHROMIUM, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'] });
});

after(async () => {
  if (browser) await browser.close();
  if (srv) srv.server.close();
});

async function openPage(simd) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  await page.goto(`${srv.url}index.html?simd=${simd ? 1 : 0}`);
  await page.waitForFunction(() => window.ptlfViewer !== undefined, { timeout: 20000 });
  assert.equal(await page.evaluate(() => window.ptlfViewer.simd), simd);
  return { page, errors };
}

function same(got, want, what) {
  assert.equal(got.width, want.width, `${what}: width`);
  assert.equal(got.height, want.height, `${what}: height`);
  const g = Buffer.from(got.rgb, 'base64');
  let diff = 0;
  for (let i = 0; i < g.length; i++) if (g[i] !== want.rgb[i]) diff++;
  assert.equal(diff, 0, `${what}: ${diff} of ${g.length} bytes differ`);
}

for (const simd of [true, false]) {
  const build = simd ? 'SIMD' : 'scalar';
  for (const l of LFS) {
    test(`page, ${build} build: ${l.name} light field (profile ${l.profile}): views equal ptlf view, ` +
      'cameras equal ptlf relight, byte for byte', async () => {
      const { page, errors } = await openPage(simd);
      const file = path.join(DATA, l.file);
      assert.equal(await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${l.file}`), 0);
      assert.equal(await page.evaluate(() => window.ptlfViewer.ptlf.info().profile), l.profile);
      for (const [k, v] of LF_VIEWS.entries()) {
        const out = path.join(DATA, `view-${l.file}-${k}.png`);
        ptlf('view', file, '--eye', v.eye.join(','), '--light', v.light.join(','),
          '--fov', String(v.fov), '--size', `${v.width}x${v.height}`, '-o', out);
        assert.equal(await page.evaluate((o) => window.ptlfViewer.show(o), { ...v, camera: -1 }), 0);
        same(await page.evaluate(() => window.ptlfViewer.pixels()), png(out), `${l.name} view ${k}`);
      }
      for (const c of LF_CAMERAS) {
        const cam = c.camera % l.cameras;
        const out = path.join(DATA, `relight-${l.file}-${cam}-${c.mode}.png`);
        const args = ['relight', file, '--camera', String(cam), '--light', c.light2d.join(','),
          '--mode', c.mode, '-o', out];
        const o = { camera: cam, light2d: c.light2d, mode: MODE[c.mode] };
        if (c.paperOnly && l.profile === 3) {
          // QUAD9 has no closed-form maximum: the tool and the page refuse alike
          fs.rmSync(out, { force: true });
          assert.throws(() => execFileSync(PTLF, args, { stdio: 'ignore' }), `${l.name}: ptlf relight --mode ${c.mode}`);
          assert.notEqual(await page.evaluate((x) => window.ptlfViewer.show(x), o), 0);
          const st = await page.evaluate(() => window.ptlfViewer.status());
          assert.ok(st.error && st.text.includes('PTLF_E_UNSUPPORTED'), `${l.name} ${c.mode}: "${st.text}"`);
          continue;
        }
        ptlf(...args);
        assert.equal(await page.evaluate((x) => window.ptlfViewer.show(x), o), 0, `${l.name} camera ${cam}`);
        same(await page.evaluate(() => window.ptlfViewer.pixels()), png(out), `${l.name} camera ${cam} ${c.mode}`);
      }
      // back to novel views after the cameras: the first view again
      const v0 = LF_VIEWS[0];
      assert.equal(await page.evaluate((o) => window.ptlfViewer.show(o), { ...v0, camera: -1, mode: 0 }), 0);
      same(await page.evaluate(() => window.ptlfViewer.pixels()), png(path.join(DATA, `view-${l.file}-0.png`)),
        `${l.name} view 0 again`);
      assert.deepEqual(errors, []);
      await page.close();
    });
  }

  test(`page, ${build} build: 2D PTMs equal ptlf relight byte for byte, every mode`, async (t) => {
    const { page, errors } = await openPage(simd);
    const files = ['ptm2d.ptlf', ...coins.map((c) => c.replace(/\.ptm$/, '.ptlf'))];
    if (!coins.length) t.diagnostic(`no coin: ${SHARED}/data/ptm absent, only the 2D PTM made from the light field`);
    for (const f of files) {
      assert.equal(await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${f}`), 0, f);
      for (const [k, l] of LIGHTS_2D.entries()) {
        const out = path.join(DATA, `relight-${f}-${k}.png`);
        ptlf('relight', path.join(DATA, f), '--light', l.light2d.join(','), '--mode', l.mode, '-o', out);
        assert.equal(await page.evaluate((o) => window.ptlfViewer.show(o), { light2d: l.light2d, mode: MODE[l.mode] }), 0);
        same(await page.evaluate(() => window.ptlfViewer.pixels()), png(out), `${f} ${l.mode}`);
      }
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
}

for (const simd of [true, false]) {
  const build = simd ? 'SIMD' : 'scalar';
  test(`page, ${build} build: profile 4 images (IMAGE_MODEL) equal ptlf relight byte for byte`, async (t) => {
    if (p4Note) t.diagnostic(`profile 4: ${p4Note}`);
    if (!p4Files.some((f) => !f.file.startsWith('v'))) {
      t.skip(`no profile 4 image could be made (${p4Note}); the conformance vectors only`);
    }
    const { page, errors } = await openPage(simd);
    for (const f of p4Files) {
      assert.equal(await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${f.file}`), 0, f.file);
      assert.equal(await page.evaluate(() => window.ptlfViewer.ptlf.info().profile), 4, f.file);
      const st = await page.evaluate(() => window.ptlfViewer.status());
      assert.ok(!st.error && st.text.includes(f.name), `${f.file}: status "${st.text}" lacks ${f.name}`);
      const stats = await page.evaluate(() => document.getElementById('stats').textContent);
      assert.ok(stats.includes(f.name), `${f.file}: info "${stats}" lacks ${f.name}`);
      for (const l of (f.big ? LIGHTS_P4.slice(0, 3) : LIGHTS_P4)) {
        assert.equal(await page.evaluate((o) => window.ptlfViewer.show(o), { light2d: l }), 0, `${f.file} ${l}`);
        same(await page.evaluate(() => window.ptlfViewer.pixels()), toolRelight(f.file, l), `${f.file} light ${l}`);
      }
      // the RTIViewer modes are the paper's: refused as `ptlf relight --mode` is
      assert.notEqual(await page.evaluate(() => window.ptlfViewer.show({ mode: 2 })), 0, `${f.file} mode 2`);
      assert.ok((await page.evaluate(() => window.ptlfViewer.status())).text.includes('PTLF_E_UNSUPPORTED'));
      await page.evaluate(() => window.ptlfViewer.show({ mode: 0 }));
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
}

// The light from the mouse, as openlime's: [-1, 1] on the canvas (y up),
// the square pulled onto the disk, z = sqrt(1 - x^2 - y^2); the drawn
// frame is `ptlf relight` of that light.
test('page: a profile 4 image lit from the mouse over the hemisphere, as openlime', async () => {
  const f = p4Files.find((x) => x.name.startsWith('RBF')) || p4Files.find((x) => !x.file.startsWith('v')) ||
    p4Files[0];
  const { page, errors } = await openPage(true);
  assert.equal(await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${f.file}`), 0);
  const r = await page.evaluate(() => {
    const b = document.getElementById('view').getBoundingClientRect();
    return { left: b.left, top: b.top, width: b.width, height: b.height };
  });
  const openlime = (cx, cy) => {
    let x = 2 * (cx - r.left) / r.width - 1, y = 1 - 2 * (cy - r.top) / r.height;
    const d = Math.sqrt(x * x + y * y);
    if (d > 1) { x /= d; y /= d; }
    return [x, y, Math.sqrt(Math.max(0, 1 - x * x - y * y))];
  };
  // centre, a point inside, a corner (outside the disk: the rim, z = 0), an edge
  const at = [[0.5, 0.5], [0.7, 0.3], [0.98, 0.02], [0.02, 0.6]];
  const frame = () => page.evaluate(() => new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(ok))));
  for (const [k, [fx, fy]] of at.entries()) {
    const cx = r.left + fx * r.width, cy = r.top + fy * r.height;
    if (k === 0) await page.mouse.move(cx, cy);
    if (k === 0) await page.mouse.down(); else await page.mouse.move(cx, cy, { steps: 2 });
    await frame();
    // the event's position is whole (or rounded) CSS pixels: x and y within
    // a pixel or two of the point's, z exactly openlime's of the page's x, y
    const want = openlime(cx, cy);
    const got = await page.evaluate(() => window.ptlfViewer.light());
    for (let i = 0; i < 2; i++) assert.ok(Math.abs(got[i] - want[i]) < 4 / r.width, `${f.file} at ${fx},${fy}: ${got} != ${want}`);
    assert.ok(Math.hypot(got[0], got[1]) <= 1 + 1e-12, `${got}: outside the disk`);
    assert.equal(got[2], Math.sqrt(Math.max(0, 1 - got[0] * got[0] - got[1] * got[1])), `${got}: z`);
    if (fx === 0.98) assert.ok(got[2] < 1e-6, `corner: z ${got[2]}`);
    same(await page.evaluate(() => window.ptlfViewer.pixels()), toolRelight(f.file, got), `${f.file} mouse ${fx},${fy}`);
  }
  await page.mouse.up();
  assert.deepEqual(errors, []);
  await page.close();
});

test('page: bad files show the runtime status, no uncaught error', async () => {
  const { page, errors } = await openPage(true);
  const cases = { 'bad-truncated.ptlf': 'PTLF_E_TRUNCATED', 'bad-bitflip.ptlf': 'PTLF_E_CHUNK_CRC',
    'bad-notptlf.ptlf': 'PTLF_E_', 'missing.ptlf': 'HTTP 404', 'bad-q9-truncated.ptlf': 'PTLF_E_TRUNCATED' };
  if (fs.existsSync(path.join(DATA, 'bad-p4-truncated.ptlf'))) cases['bad-p4-truncated.ptlf'] = 'PTLF_E_TRUNCATED';
  for (const [f, want] of Object.entries(cases)) {
    await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${f}`);
    const s = await page.evaluate(() => window.ptlfViewer.status());
    assert.ok(s.error, `${f}: no error shown (${s.text})`);
    assert.ok(s.text.includes(want), `${f}: "${s.text}" lacks ${want}`);
  }
  // a bad file after a good one, and a good one after the bad ones
  assert.equal(await page.evaluate(() => window.ptlfViewer.openUrl('test-data/ptm2d.ptlf')), 0);
  assert.equal(await page.evaluate(() => window.ptlfViewer.openUrl('test-data/lf-q9.ptlf')), 0);
  assert.equal(await page.evaluate(() => window.ptlfViewer.openUrl('test-data/v29_p4_rbf.ptlf')), 0);
  // the 404 of missing.ptlf is the browser's own resource log line, not an error of the page
  assert.deepEqual(errors.filter((e) => !/Failed to load resource.*404/.test(e)), []);
  await page.close();
});
