// bench_web.mjs - `make bench-web`: the runtime in headless chromium
// against the native runtime on this machine, in one run (the machine is
// shared and noisy): 2D relight 512x512 and novel views 512x512 of the
// 42-camera benchmark light fields (bench/bench_views.h's views) of the
// paper's model (speed-42, profile 1) and of quad9 (speed-q9-42, profile
// 3: horizon, visibility bits on 162 directions); profile 4 relights
// 512x512 of bench/image_bench.c's own HSH9 RGB and RBF MRGB k=27 files
// (written by it, the same bytes natively and in the page); both
// WebAssembly builds; the module sizes, raw and gzipped; the time to the
// first image of the demo light field (build/demo/scene.ptlf) from a local
// server. Figures, not tests: nothing here fails on a slow machine.
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { execFileSync } from 'node:child_process';
import puppeteer from 'puppeteer-core';
import { serve } from '../test/serve.mjs';

const B = path.resolve(process.env.B || '../build');
const WEB = path.resolve(process.env.PTLF_WEB || path.join(B, 'web'));
const PTLF = path.resolve(process.env.PTLF || path.join(B, 'ptlf'));
const DATA = path.join(WEB, 'bench-data');
const VIEWS = 20, PASSES = 3;
fs.mkdirSync(DATA, { recursive: true });
const run = (cmd, ...a) => execFileSync(cmd, a, { encoding: 'utf8' });

// A 512x512 HP PTM of pseudo-random coefficients (relight_bench.c's scales
// and biases), imported as a 2D PTM.
function ptm512() {
  const out = path.join(DATA, 'ptm512.ptlf');
  if (fs.existsSync(out)) return out;
  const w = 512, h = 512;
  const head = `PTM_1.2\nPTM_FORMAT_LRGB\n${w}\n${h}\n${'1.215820 '.repeat(6)}\n${'128 '.repeat(5)}0 \n`;
  const body = Buffer.alloc(9 * w * h);
  let x = 12345;
  for (let i = 0; i < body.length; i++) {
    x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0;
    body[i] = i >= 6 * w * h ? (i * 31) & 255 : x & 255;
  }
  fs.writeFileSync(path.join(DATA, 'ptm512.ptm'), Buffer.concat([Buffer.from(head), body]));
  run(PTLF, 'import', path.join(DATA, 'ptm512.ptm'), '-o', out);
  return out;
}

const LFS = [{ name: 'paper', file: 'speed-42.ptlf' }, { name: 'quad9', file: 'speed-q9-42.ptlf' }];
for (const l of LFS) fs.copyFileSync(path.join(B, 'bench', l.file), path.join(DATA, l.file));
ptm512();
const viewFps = (out) => Number(/([\d.]+) fps 1 thread/.exec(out)[1]);
// Profile 4: image_bench's cases 0 and 4, written by it.
const P4 = [{ c: 0, name: 'HSH9 RGB', file: 'p4-hsh9-rgb.ptlf' },
  { c: 4, name: 'RBF MRGB k=27 N=60', file: 'p4-rbf27-mrgb.ptlf' }];
for (const q of P4) run(path.join(B, 'bench/image_bench_native'), '--write', String(q.c), path.join(DATA, q.file));
const imageFps = (out, name) => {
  const l = out.split('\n').find((x) => x.trim().startsWith(name + ' '));
  return Number(/([\d.]+) frames\/s/.exec(l)[1]);
};

console.log('== native (bench/relight_bench.c, bench/view_speed.c; runtime -O3 -march=native)');
const nr = run(path.join(B, 'bench/relight_bench_native'));
const nativeRelight = Number(/(\d+) frames\/s/.exec(nr)[1]);
process.stdout.write(nr.split('\n').find((l) => l.startsWith('relight')) + '\n');
const ni = run(path.join(B, 'bench/image_bench_native'));
process.stdout.write(ni);
const nativeImage = Object.fromEntries(P4.map((q) => [q.name, imageFps(ni, q.name)]));
const nativeView = {};
for (const l of LFS) {
  const nv = run(path.join(B, 'bench/view_speed'), path.join(B, 'bench', l.file), '--size', '512',
    '--views', String(VIEWS), '--passes', String(PASSES));
  nativeView[l.name] = viewFps(nv);
  process.stdout.write(`-- ${l.file}\n${nv}`);
}
// The library as `make` builds it (-O3, generic x86-64: SSE2), the build a
// page's WebAssembly is most fairly set against; -march=native above uses
// this machine's widest vectors (AVX-512 where present), which wasm's
// 128-bit SIMD cannot.
console.log('== native, generic x86-64 (runtime -O3, no -march)');
const gr = run(path.join(B, 'bench/relight_bench_generic'));
const genericRelight = Number(/(\d+) frames\/s/.exec(gr)[1]);
process.stdout.write(gr.split('\n').find((l) => l.startsWith('relight')) + '\n');
const gi = run(path.join(B, 'bench/image_bench_generic'));
process.stdout.write(gi);
const genericImage = Object.fromEntries(P4.map((q) => [q.name, imageFps(gi, q.name)]));
const genericView = {};
for (const l of LFS) {
  const gv = run(path.join(B, 'bench/view_speed_generic'), path.join(B, 'bench', l.file), '--size', '512',
    '--views', String(VIEWS), '--passes', String(PASSES));
  genericView[l.name] = viewFps(gv);
  process.stdout.write(`-- ${l.file}\n${gv}`);
}

const srv = await serve(B); // build/: the page at web/, the demo at demo/
const browser = await puppeteer.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true, args: ['--no-sandbox', '--disable-dev-shm-usage'] });
const rows = [];
for (const simd of [true, false]) {
  const page = await browser.newPage();
  await page.goto(`${srv.url}web/index.html?simd=${simd ? 1 : 0}`);
  await page.waitForFunction(() => window.ptlfViewer !== undefined);
  const r = await page.evaluate(async (views, passes, lfs, p4) => {
    const V = window.ptlfViewer, p = V.ptlf;
    const out = {};
    // 2D relight: the runtime's relight of the 512x512 camera into the
    // module's RGBA buffer (web_relight), a light moving each frame
    if (await V.openUrl('bench-data/ptm512.ptlf') !== 0) return { error: V.status().text };
    const buf = p.scratch(512 * 512 * 4);
    const lq = [3000000, -2000000, 14000000];
    let best = Infinity;
    for (let k = 0; k < 15; k++) {
      const t = performance.now();
      for (let f = 0; f < 10; f++) p.x.web_relight(0, lq[0] + f, lq[1], lq[2], 0, 0, 0, 0, 0, buf);
      best = Math.min(best, (performance.now() - t) / 10);
    }
    out.relight = 1000 / best;
    // the page's own frames (relight + canvas), for reference
    out.relightPage = V.bench(60);
    // profile 4: web_relight (prepare + §16.8 rows + RGBA) of image_bench's
    // files, its light moving each frame; the median of 11 rounds of 8
    // frames, as image_bench takes its medians (not the best round)
    out.image = {};
    out.imagePage = {};
    for (const q of p4) {
      if (await V.openUrl(`bench-data/${q.file}`) !== 0) return { error: `${q.file}: ${V.status().text}` };
      const ms = [];
      for (let k = 0; k < 11; k++) {
        const t = performance.now();
        for (let f = 0; f < 8; f++) {
          const s = p.x.web_relight(0, lq[0] + f, lq[1], lq[2], 0, 0, 0, 0, 0, buf);
          if (s !== 0) return { error: `${q.file}: ${p.statusName(s)}` };
        }
        ms.push((performance.now() - t) / 8);
      }
      ms.sort((x, y) => x - y);
      out.image[q.name] = 1000 / ms[5];
      out.imagePage[q.name] = V.bench(30);
    }
    // novel views: bench_views.h's eyes and lights, 30 degrees, 512x512
    const rgba = new Uint8ClampedArray(512 * 512 * 4);
    const view = (v) => {
      const az = 0.7 + 2.39996 * v, el = -0.5 + 1.0 * (v % 7) / 6;
      const laz = 2.0 + 1.7 * v, lel = -0.3 + 0.9 * (v % 5) / 4;
      return { eye: [3 * Math.cos(el) * Math.sin(az), 3 * Math.sin(el), 3 * Math.cos(el) * Math.cos(az)],
        target: [0, 0, 0], up: [0, 1, 0],
        light: [Math.cos(lel) * Math.sin(laz), Math.sin(lel), Math.cos(lel) * Math.cos(laz)],
        tanHalfFov: Math.tan(30 * Math.PI / 360), width: 512, height: 512, background: [0, 0, 0] };
    };
    let failed = '';
    const pass = () => {
      const t = performance.now();
      for (let v = 0; v < views; v++) {
        const s = p.render(view(v), rgba);
        if (s !== 0) { failed = p.statusName(s); return -1; }
      }
      return (performance.now() - t) / 1000;
    };
    out.view = {};
    out.viewPage = {};
    for (const l of lfs) {
      if (await V.openUrl(`bench-data/${l.file}`) !== 0) return { error: `${l.file}: ${V.status().text}` };
      if (pass() < 0) return { error: `${l.file}: ${failed}` }; // warm-up, as view_speed
      let tb = Infinity;
      for (let k = 0; k < passes; k++) tb = Math.min(tb, pass());
      out.view[l.name] = views / tb;
      out.viewPage[l.name] = V.bench(20);
    }
    return out;
  }, VIEWS, PASSES, LFS, P4);
  if (r.error) throw new Error(r.error);
  rows.push({ simd, ...r });
  await page.close();
}

console.log('== headless chromium', (await browser.version()));
for (const r of rows) {
  console.log(`${r.simd ? 'ptlf-simd.wasm' : 'ptlf.wasm     '}: relight 512x512 ${r.relight.toFixed(0)} frames/s ` +
    `(${(r.relight / nativeRelight).toFixed(2)}x native, ${(r.relight / genericRelight).toFixed(2)}x generic; ` +
    `page with canvas ${r.relightPage.toFixed(0)})`);
  for (const q of P4) {
    const v = r.image[q.name];
    console.log(`${' '.repeat(16)}profile 4 relight 512x512, ${q.name.padEnd(18)}: ${v.toFixed(0)} frames/s ` +
      `(${(v / nativeImage[q.name]).toFixed(2)}x native ${nativeImage[q.name].toFixed(0)}, ` +
      `${(v / genericImage[q.name]).toFixed(2)}x generic ${genericImage[q.name].toFixed(0)}; ` +
      `page with canvas ${r.imagePage[q.name].toFixed(0)})`);
  }
  for (const l of LFS) {
    const v = r.view[l.name];
    console.log(`${' '.repeat(16)}views 512x512 42 cameras, ${l.name.padEnd(5)} (${l.file}): ${v.toFixed(1)} frames/s ` +
      `(${(v / nativeView[l.name]).toFixed(2)}x native ${nativeView[l.name].toFixed(1)}, ` +
      `${(v / genericView[l.name]).toFixed(2)}x generic ${genericView[l.name].toFixed(1)}; ` +
      `page with canvas ${r.viewPage[l.name].toFixed(1)})`);
  }
}

for (const f of ['ptlf.wasm', 'ptlf-simd.wasm']) {
  const b = fs.readFileSync(path.join(WEB, f));
  console.log(`${f}: ${b.length} bytes, ${zlib.gzipSync(b, { level: 9 }).length} gzipped`);
}

// Time to first image: navigation to the demo light field's first frame.
const demo = path.join(B, 'demo/scene.ptlf');
if (fs.existsSync(demo)) {
  const size = fs.statSync(demo).size;
  for (let k = 0; k < 2; k++) {
    const page = await browser.newPage();
    await page.setCacheEnabled(false);
    const t0 = Date.now();
    await page.goto(`${srv.url}web/index.html?src=../demo/scene.ptlf`);
    await page.waitForFunction(() => window.ptlfViewer && window.ptlfViewer.stats().firstImageMs > 0,
      { timeout: 60000 });
    const t1 = Date.now();
    const s = await page.evaluate(() => window.ptlfViewer.stats());
    console.log(`time to first image, demo (${(size / 1048576).toFixed(1)} MiB, zstd): ${t1 - t0} ms from navigation; ` +
      `${s.firstImageMs.toFixed(0)} ms from fetch start (open ${s.openMs.toFixed(1)} ms, zstd ${s.zstdMs.toFixed(0)} ms)`);
    await page.close();
  }
} else {
  console.log(`time to first image: ${demo} absent (make demo)`);
}
await browser.close();
srv.server.close();
