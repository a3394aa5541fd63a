// screenshot.mjs - docs/web-viewer.png: the page showing the demo light
// field (build/demo/scene.ptlf, make demo) in headless chromium.
//   cd web && node bench/screenshot.mjs [../docs/web-viewer.png]
import path from 'node:path';
import puppeteer from 'puppeteer-core';
import { serve } from '../test/serve.mjs';

const B = path.resolve(process.env.B || '../build');
const out = path.resolve(process.argv[2] || '../docs/web-viewer.png');
const srv = await serve(B);
const browser = await puppeteer.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true, args: ['--no-sandbox', '--disable-dev-shm-usage'] });
const page = await browser.newPage();
await page.setViewport({ width: 780, height: 430 });
await page.goto(`${srv.url}web/index.html?src=../demo/scene.ptlf`);
await page.waitForFunction(() => window.ptlfViewer && window.ptlfViewer.stats().firstImageMs > 0, { timeout: 60000 });
await page.evaluate(() => window.ptlfViewer.show({ eye: [0.9, 0.7, 2.9], light: [0.7, 0.6, 0.5], width: 360, height: 360 }));
await page.screenshot({ path: out });
await browser.close();
srv.server.close();
console.log(`wrote ${out}`);
