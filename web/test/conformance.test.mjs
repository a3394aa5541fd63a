// The conformance vectors (tests/conformance, see its README) through both
// WebAssembly builds under node: the same statuses, stages, header values,
// model fields (profile 3's model/vdir, profile 4's image_model/btab lines),
// plane CRCs and relight CRCs as the .expect files, which the native runner
// (build/tests/conformance_runner) checks too. zstd frames go through
// ptlf_set_zstd_hook to zstddec; each vector runs memory-opened and through
// the reader callback (frames staged in the caller's buffer).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { decompress as fzstd } from 'fzstd';
import { ZSTDDecoder } from 'zstddec';

// The page's decoder is zstddec (libzstd in WebAssembly); ZSTD=fzstd runs
// the vectors through fzstd instead, which accepts r29_decodes_short and
// r29_literals_overrun (README, "In the browser").
const zd = new ZSTDDecoder();
await zd.init();
const decompress = process.env.ZSTD === 'fzstd' ? (f) => fzstd(f) : (f, raw) => zd.decode(f, raw);

const WEB = path.resolve(process.env.PTLF_WEB || '../build/web');
const VEC = path.resolve('../tests/conformance');
const { loadPtlf, fourcc } = await import(pathToFileURL(path.join(WEB, 'ptlf.js')));

function expectations(file) {
  return fs.readFileSync(file, 'utf8').split('\n')
    .filter((l) => l && !l.startsWith('#')).map((l) => l.trim().split(/\s+/));
}

function field(e, k) { const l = e.find((t) => t[0] === k); return l && l[1]; }

// Returns a list of mismatches for one vector in one open mode.
function runVector(p, dir, name, reader) {
  const bytes = new Uint8Array(fs.readFileSync(path.join(VEC, dir, name)));
  const e = expectations(path.join(VEC, dir, name.replace(/\.ptlf$/, '.expect')));
  const bad = [];
  const sname = (s) => p.statusName(s);
  const open = () => (reader ? p.openReader(bytes) : p.open(bytes));
  // Profiles 3 and 4 (spec 1.1 §15, 1.2 §16) are compiled in (web/web.mk),
  // so their vectors must give their own results, as the native runner's;
  // status_without_profile3/4 lines are for builds without the feature.
  let s = open();
  if (dir === 'invalid') {
    let stage = 'open';
    if (s === 0) { stage = 'decode'; s = p.x.web_decode_all(); }
    if (s === 0) { stage = 'verify'; s = p.x.web_verify(); }
    const want = `${field(e, 'status')} at ${field(e, 'stage')}`;
    const got = s === 0 ? 'accepted' : `${sname(s)} at ${stage}`;
    if (got !== want) bad.push(`${got}, expected ${want}`);
    if (field(e, 'stage') !== 'open') {
      // as the native runner: verify, then decode, on a fresh open
      s = open();
      if (s === 0) s = p.x.web_verify();
      if (s === 0) s = p.x.web_decode_all();
      const wantV = field(e, 'verify_status') || field(e, 'status');
      if (sname(s) !== wantV) bad.push(`verify of a fresh open: ${sname(s)}, expected ${wantV}`);
    }
    return bad;
  }
  if (s !== 0) return [`open: ${sname(s)}`];
  if ((s = p.x.web_verify()) !== 0) return [`verify: ${sname(s)}`];
  if ((s = p.x.web_decode_all()) !== 0) return [`decode: ${sname(s)}`];
  const inf = p.info();
  const keys = { profile: 'profile', flags: 'flags', camera_count: 'cameraCount',
    chunk_count: 'chunkCount', file_size: 'fileSize', tau_q14: 'tauQ14',
    light_count: 'lightCount', triangle_count: 'triangleCount', meta_count: 'metaCount' };
  const keyPtr = p.alloc(256);
  for (const t of e) {
    if (keys[t[0]] && inf[keys[t[0]]] !== Number(t[1])) bad.push(`${t[0]} ${inf[keys[t[0]]]}`);
    else if (t[0] === 'model' || t[0] === 'vdir' || t[0] === 'image_model' || t[0] === 'btab') {
      const m = p.model();
      const got = { model: [m.basis, m.coefCount, m.horizon, m.visibility],
        vdir: [m.directionCount, m.vdirTriangleCount],
        image_model: [m.layout, m.minLzQ14, m.planeCount], // profile 4: MODL bytes 4-6, P
        btab: [m.sampleCount, m.grid, m.rbfKQ16] }[t[0]];
      if (m.status || got.join(' ') !== t.slice(1).map(Number).join(' '))
        bad.push(`${t[0]} ${sname(m.status)} ${got.join(' ')}`);
    } else if (t[0] === 'version' && (inf.versionMajor !== +t[1] || inf.versionMinor !== +t[2]))
      bad.push('version');
    else if (t[0] === 'camera') {
      const c = p.camera(+t[1]);
      if (c.status || c.width !== +t[3] || c.height !== +t[5] || c.projection !== +t[7] ||
          c.extentQ16 !== +t[9]) bad.push(`camera ${t[1]}`);
    } else if (t[0] === 'meta') {
      let found = false;
      for (let i = 0; i < inf.metaCount; i++) {
        if (p.x.web_meta(i, keyPtr) !== 0 || p.cstr(keyPtr) !== t[1]) continue;
        found = true;
        const [vl, crc] = p.out(2);
        if (vl !== +t[2] || crc !== Number(t[3])) bad.push(`meta ${t[1]}`);
      }
      if (!found) bad.push(`meta ${t[1]} missing`);
    } else if (t[0] === 'plane') {
      s = p.x.web_plane(+t[1], fourcc(t[2]));
      const [len, crc] = p.out(2);
      if (s || len !== +t[4] || crc !== Number(t[6])) bad.push(`plane ${t[1]} ${t[2]}: ${sname(s)}`);
    } else if (t[0] === 'relight') {
      s = p.x.web_relight_crc(+t[1], +t[2], +t[3], +t[4]);
      const [crc] = p.out(1);
      if (s || crc !== Number(t[6])) bad.push(`relight ${t.slice(1, 5).join(' ')}: ${sname(s)} 0x${crc.toString(16)}`);
    }
  }
  return bad;
}

for (const simd of [false, true]) {
  test(`conformance vectors through ${simd ? 'ptlf-simd.wasm' : 'ptlf.wasm'}`, async () => {
    const p = await loadPtlf({ simd, zstd: decompress, base: pathToFileURL(WEB + '/') });
    assert.equal(p.simd, simd);
    const fails = [];
    let n = 0, checks = 0, p3 = 0, p4 = 0, p4valid = 0;
    for (const dir of ['valid', 'invalid']) {
      for (const name of fs.readdirSync(path.join(VEC, dir)).filter((f) => f.endsWith('.ptlf')).sort()) {
        n++;
        const ex = fs.readFileSync(path.join(VEC, dir, name.replace(/\.ptlf$/, '.expect')), 'utf8');
        if (/^(status_without_profile4 |profile 4$)/m.test(ex)) { p4++; if (dir === 'valid') p4valid++; }
        else if (/^status_without_profile3 /m.test(ex) || /_p3_/.test(name)) p3++;
        for (const reader of [false, true]) {
          checks++;
          for (const b of runVector(p, dir, name, reader))
            fails.push(`${dir}/${name} (${reader ? 'reader' : 'memory'}): ${b}`);
        }
      }
    }
    console.log(`# ${simd ? 'simd' : 'scalar'}: ${n} vectors (${p3} of profile 3, ${p4} of profile 4, ` +
      `${p4valid} of them valid), ${checks} runs, ${fails.length} mismatches`);
    // v19-v34: the valid profile 4 vectors (the vectors' README)
    assert.ok(p4valid >= 16, `only ${p4valid} valid profile 4 vectors`);
    assert.deepEqual(fails, []);
  });
}
