// zstd_compare.mjs - the two npm zstd decoders behind ptlf_set_zstd_hook:
// time to decode every chunk of a file (default: the demo light field)
// through ptlf.wasm, best of 3, under node.
//   cd web && node bench/zstd_compare.mjs [FILE.ptlf]
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { decompress } from 'fzstd';
import { ZSTDDecoder } from 'zstddec';

const WEB = path.resolve(process.env.PTLF_WEB || '../build/web');
const file = process.argv[2] || '../build/demo/scene.ptlf';
const { loadPtlf } = await import(pathToFileURL(path.join(WEB, 'ptlf.js')));
const zd = new ZSTDDecoder();
await zd.init();
const bytes = new Uint8Array(fs.readFileSync(file));
for (const [name, fn] of [['zstddec', (f, raw) => zd.decode(f, raw)], ['fzstd', (f) => decompress(f)]]) {
  const p = await loadPtlf({ simd: true, zstd: fn, base: pathToFileURL(WEB + '/') });
  let best = Infinity, hook = 0;
  for (let k = 0; k < 3; k++) {
    p.open(bytes);
    p.zstdMs = 0;
    const t = performance.now();
    const s = p.x.web_decode_all();
    if (s !== 0) throw new Error(`${name}: ${p.statusName(s)}`);
    const ms = performance.now() - t;
    if (ms < best) { best = ms; hook = p.zstdMs; }
  }
  console.log(`${name}: every chunk of ${path.basename(file)} (${(bytes.length / 1048576).toFixed(1)} MiB) in ${best.toFixed(0)} ms, ${hook.toFixed(0)} ms of it in the decoder`);
}
