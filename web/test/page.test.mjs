// The page in headless chromium: a light field (synth, zstd chunks through
// the hook), a small 2D PTM made from it, and the coin of ../shared when
// present render to exactly the bytes of `ptlf view` / `ptlf relight`, with
// the SIMD and the scalar build; bad files show their status and no
// uncaught error reaches the console.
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

function png(file) {
  const p = PNG.sync.read(fs.readFileSync(file));
  const rgb = Buffer.alloc(p.width * p.height * 3);
  for (let i = 0, j = 0; i < p.data.length; i += 4, j += 3) p.data.copy(rgb, j, i, i + 3);
  return { width: p.width, height: p.height, rgb };
}

before(async () => {
  fs.mkdirSync(DATA, { recursive: true });
  const lf = path.join(DATA, 'lf.ptlf');
  if (!fs.existsSync(lf)) ptlf('synth', '--cameras', '42', '--lights', '42', '--size', '64', '-q', '-o', lf);
  ptlf('export', lf, '--camera', '0', '-o', path.join(DATA, 'cam0.ptm'));
  ptlf('import', path.join(DATA, 'cam0.ptm'), '-o', path.join(DATA, 'ptm2d.ptlf'));
  for (const c of coins) ptlf('import', path.join(SHARED, 'data/ptm', c), '-o', path.join(DATA, c.replace(/\.ptm$/, '.ptlf')));
  // bad files
  const good = fs.readFileSync(path.join(DATA, 'ptm2d.ptlf'));
  fs.writeFileSync(path.join(DATA, 'bad-truncated.ptlf'), good.subarray(0, good.length - 1000));
  const flip = Buffer.from(good);
  flip[flip.length - 200] ^= 0x10;
  fs.writeFileSync(path.join(DATA, 'bad-bitflip.ptlf'), flip);
  fs.writeFileSync(path.join(DATA, 'bad-notptlf.ptlf'), '<html>not a ptlf file</html>\n');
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
  test(`page, ${build} build: light field views equal ptlf view byte for byte`, async () => {
    const { page, errors } = await openPage(simd);
    assert.equal(await page.evaluate(() => window.ptlfViewer.openUrl('test-data/lf.ptlf')), 0);
    for (const [k, v] of LF_VIEWS.entries()) {
      const out = path.join(DATA, `view${k}.png`);
      ptlf('view', path.join(DATA, 'lf.ptlf'), '--eye', v.eye.join(','), '--light', v.light.join(','),
        '--fov', String(v.fov), '--size', `${v.width}x${v.height}`, '-o', out);
      assert.equal(await page.evaluate((o) => window.ptlfViewer.show(o), v), 0);
      same(await page.evaluate(() => window.ptlfViewer.pixels()), png(out), `view ${k}`);
    }
    assert.deepEqual(errors, []);
    await page.close();
  });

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

test('page: bad files show the runtime status, no uncaught error', async () => {
  const { page, errors } = await openPage(true);
  const cases = { 'bad-truncated.ptlf': 'PTLF_E_TRUNCATED', 'bad-bitflip.ptlf': 'PTLF_E_CHUNK_CRC',
    'bad-notptlf.ptlf': 'PTLF_E_', 'missing.ptlf': 'HTTP 404' };
  for (const [f, want] of Object.entries(cases)) {
    await page.evaluate((u) => window.ptlfViewer.openUrl(u), `test-data/${f}`);
    const s = await page.evaluate(() => window.ptlfViewer.status());
    assert.ok(s.error, `${f}: no error shown (${s.text})`);
    assert.ok(s.text.includes(want), `${f}: "${s.text}" lacks ${want}`);
  }
  // a bad file after a good one, and a good one after the bad ones
  assert.equal(await page.evaluate(() => window.ptlfViewer.openUrl('test-data/ptm2d.ptlf')), 0);
  // the 404 of missing.ptlf is the browser's own resource log line, not an error of the page
  assert.deepEqual(errors.filter((e) => !/Failed to load resource.*404/.test(e)), []);
  await page.close();
});
