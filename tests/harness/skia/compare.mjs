// Canvas fidelity against real Skia: renders every registered dweet's JavaScript with
// @napi-rs/canvas (harness.mjs) and its Rust port with `dweet capture --raw`, compares the two
// bitmaps over white at the configured frames, prints a table and exits 1 if any dweet's PSNR
// is below its threshold (config.json). Also runs the JS cases in cases/ through the harness.
//
// Usage: node compare.mjs --bin PATH/TO/dweet [--out DIR] [--only a,b] [--config FILE]
//                         [--cases] [--no-registry]

import { spawn } from 'node:child_process';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { dirname, join, basename } from 'node:path';
import { fileURLToPath } from 'node:url';
import { renderDweet, unpremultiply } from './harness.mjs';
import { compareBitmaps, diffImage, encodePng, premultiply, readPng } from './metrics.mjs';

const here = dirname(fileURLToPath(import.meta.url));

function parseArgs(argv) {
  const a = { bin: null, out: join(here, 'out'), only: null, config: join(here, 'config.json') };
  a.cases = false;
  a.registry = true;
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    if (k === '--bin') a.bin = val();
    else if (k === '--out') a.out = val();
    else if (k === '--only') a.only = val().split(',').filter(Boolean);
    else if (k === '--config') a.config = val();
    else if (k === '--cases') a.cases = true;
    else if (k === '--no-registry') a.registry = false;
    else throw new Error(`unknown argument ${k}`);
  }
  if (a.registry && !a.bin) throw new Error('--bin PATH (the dweet binary) is required');
  return a;
}

/** The settings for one dweet: config.json's defaults with its per-dweet entry over them. */
export function dweetSettings(config, name) {
  const d = config.dweets?.[name] ?? {};
  if (d.minPsnr !== undefined && !d.why) {
    throw new Error(`config.json: dweets.${name}.minPsnr needs a "why" saying why it differs`);
  }
  const frames = d.frames ?? config.frames;
  if (!Array.isArray(frames) || frames.length === 0 || !frames.every((f) => Number.isInteger(f) && f >= 0)) {
    throw new Error(`config.json: frames for ${name} must be a non-empty list of whole numbers`);
  }
  return {
    frames: [...new Set(frames)].sort((p, q) => p - q),
    minPsnr: d.minPsnr ?? config.minPsnr,
    seed: d.seed ?? config.seed ?? null,
    skip: d.skip ?? null,
  };
}

function fileName(name, n) {
  return `${name}-${String(n).padStart(6, '0')}-raw.png`; // `capture --raw` names its frames so
}

/** Runs `dweet capture NAME --raw` for the frames; resolves to { ok, stderr }. */
function captureRust(bin, name, frames, dir) {
  return new Promise((resolve) => {
    // The harness is Node (V8, fdlibm): compare under the node20 Math profile.
    const p = spawn(bin, ['--browser', 'node20', 'capture', name, '--raw', '--frames', frames.join(','), '--out', dir], {
      stdio: ['ignore', 'ignore', 'pipe'],
    });
    let stderr = '';
    p.stderr.on('data', (d) => (stderr += d));
    p.on('error', (e) => resolve({ ok: false, stderr: String(e) }));
    p.on('close', (code) => resolve({ ok: code === 0, stderr: stderr.trim() }));
  });
}

function savePremul(path, width, height, premul) {
  if (width * height === 0) return;
  writeFileSync(path, encodePng(width, height, unpremultiply(premul)));
}

function fmtPsnr(v) {
  return v === Infinity ? 'inf' : v.toFixed(2);
}

/** Prints rows as an aligned table. */
function table(rows) {
  const w = rows[0].map((_, k) => Math.max(...rows.map((r) => String(r[k]).length)));
  for (const r of rows) console.log(r.map((v, k) => String(v).padEnd(w[k])).join('  ').trimEnd());
}

/** Compares one dweet's Node and Rust frames. Returns { rows, minPsnr, failures }. */
async function compareDweet(bin, entry, settings, outDir, label = entry.name) {
  const { name, js } = entry;
  const rustDir = join(outDir, 'rust');
  const nodeDir = join(outDir, 'node');
  const diffDir = join(outDir, 'diff');
  for (const d of [rustDir, nodeDir, diffDir]) mkdirSync(d, { recursive: true });
  for (const f of settings.frames) rmSync(join(rustDir, fileName(name, f)), { force: true });
  // The Rust capture runs in its own process while Node renders.
  const rustDone = captureRust(bin, name, settings.frames, rustDir);
  const started = Date.now();
  const nodeFrames = renderDweet(js, settings.frames, { seed: settings.seed });
  const nodeMs = Date.now() - started;
  const rust = await rustDone;
  const rows = [];
  const failures = [];
  let minPsnr = Infinity;
  for (const nf of nodeFrames) {
    savePremul(join(nodeDir, fileName(name, nf.frame)), nf.width, nf.height, nf.data);
    const rustPath = join(rustDir, fileName(name, nf.frame));
    const note = nf.error ? `js error: ${nf.error}` : '';
    if (!existsSync(rustPath)) {
      if (nf.width * nf.height === 0 && /empty/.test(rust.stderr)) {
        rows.push([label, nf.frame, `${nf.width}x${nf.height}`, 'inf', 0, 0, '0', 'both canvases empty']);
        continue;
      }
      minPsnr = -Infinity;
      const why = `no Rust frame (capture ${rust.ok ? 'ok' : 'failed'}): ${rust.stderr.split('\n').pop() || '?'}`;
      failures.push(`${name} frame ${nf.frame}: ${why}`);
      rows.push([label, nf.frame, `${nf.width}x${nf.height}`, '-', '-', '-', '-', why]);
      continue;
    }
    const r = readPng(rustPath);
    if (r.width !== nf.width || r.height !== nf.height) {
      minPsnr = -Infinity;
      const why = `size differs: Rust ${r.width}x${r.height}, Skia ${nf.width}x${nf.height}`;
      failures.push(`${name} frame ${nf.frame}: ${why}`);
      rows.push([label, nf.frame, `${nf.width}x${nf.height}`, '-', '-', '-', '-', why]);
      continue;
    }
    const rp = premultiply(r.data);
    const m = compareBitmaps(r.width, r.height, nf.data, rp);
    minPsnr = Math.min(minPsnr, m.psnr);
    if (m.maxDiff > 0) {
      writeFileSync(join(diffDir, fileName(name, nf.frame)), encodePng(r.width, r.height, diffImage(r.width, r.height, nf.data, rp)));
    }
    const pct = ((100 * m.diffPixels) / m.pixels).toFixed(3);
    const at = m.worst ? ` worst at ${m.worst.x},${m.worst.y}` : '';
    rows.push([label, nf.frame, `${r.width}x${r.height}`, fmtPsnr(m.psnr), m.maxDiff, m.maxAlphaDiff, pct, (note + at).trim()]);
  }
  if (minPsnr < settings.minPsnr && minPsnr !== -Infinity) {
    failures.push(`${name}: PSNR ${fmtPsnr(minPsnr)} dB is below the threshold of ${settings.minPsnr} dB`);
  }
  return { rows, minPsnr, failures, nodeMs };
}

/** Parses a case file: header comments `// frames: ...`, `// port: NAME`, `// expect: ...`. */
export function parseCase(text) {
  const c = { code: text, frames: null, port: null, expects: [] };
  for (const line of text.split('\n')) {
    const m = /^\s*\/\/\s*(frames|port|expect):\s*(.*)$/.exec(line);
    if (!m) continue;
    if (m[1] === 'frames') c.frames = m[2].split(',').map((s) => Number(s.trim()));
    else if (m[1] === 'port') c.port = m[2].trim();
    else {
      // expect: FRAME X Y R G B A  (straight RGBA of the Skia bitmap, +-2 per channel)
      const v = m[2].trim().split(/\s+/).map(Number);
      if (v.length !== 7 || v.some((n) => !Number.isFinite(n))) throw new Error(`bad expect line: ${line}`);
      c.expects.push({ frame: v[0], x: v[1], y: v[2], rgba: v.slice(3) });
    }
  }
  return c;
}

function sameBitmap(a, b) {
  if (a.width !== b.width || a.height !== b.height || a.data.length !== b.data.length) return false;
  for (let i = 0; i < a.data.length; i++) if (a.data[i] !== b.data[i]) return false;
  return true;
}

/** Runs the JS cases through the harness: no error, deterministic, expectations hold. */
function runCases(config, outDir, registry) {
  const dir = join(here, 'cases');
  const files = existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.js')).sort() : [];
  const failures = [];
  const rows = [['case', 'frames', 'size at last', 'errors', 'deterministic', 'expects', 'port']];
  const caseDir = join(outDir, 'cases');
  mkdirSync(caseDir, { recursive: true });
  const ports = [];
  for (const f of files) {
    const name = basename(f, '.js');
    const c = parseCase(readFileSync(join(dir, f), 'utf8'));
    const frames = c.frames ?? config.frames;
    const all = [...new Set([...frames, ...c.expects.map((e) => e.frame)])].sort((p, q) => p - q);
    const a = renderDweet(c.code, all, { seed: 1 });
    const b = renderDweet(c.code, all, { seed: 1 });
    const det = a.every((fa, k) => sameBitmap(fa, b[k]));
    const errs = [...new Set(a.flatMap((fa) => fa.errors))];
    let ok = 0;
    for (const e of c.expects) {
      const fr = a.find((fa) => fa.frame === e.frame);
      const px = unpremultiply(fr.data.subarray((e.y * fr.width + e.x) * 4, (e.y * fr.width + e.x) * 4 + 4));
      const got = Array.from(px);
      if (got.every((v, k) => Math.abs(v - e.rgba[k]) <= 2)) ok++;
      else failures.push(`case ${name}: frame ${e.frame} pixel ${e.x},${e.y} is ${got.join(',')}, expected ${e.rgba.join(',')}`);
    }
    if (errs.length) failures.push(`case ${name}: the JS threw: ${errs.join('; ')}`);
    if (!det) failures.push(`case ${name}: two runs with the same seed gave different pixels`);
    for (const fa of a) savePremul(join(caseDir, fileName(name, fa.frame)), fa.width, fa.height, fa.data);
    const last = a[a.length - 1];
    // A port: a `// port: NAME` header says this case is registry dweet NAME's program (perhaps
    // written out longer), so the case's JS is compared with that Rust port. A case whose JS is
    // a registered dweet's, character for character, is compared by the registry run already.
    const same = registry.find((e) => e.js.trim() === c.code.trim())?.name ?? null;
    const port = c.port ?? same;
    if (c.port && registry.some((e) => e.name === c.port)) ports.push({ name: c.port, js: c.code, frames, from: name });
    else if (c.port && registry.length) failures.push(`case ${name}: port ${c.port} is not in the registry`);
    rows.push([name, frames.join(','), `${last.width}x${last.height}`, errs.length, det ? 'yes' : 'NO', `${ok}/${c.expects.length}`, port ?? '-']);
  }
  return { rows, failures, ports, count: files.length };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const config = JSON.parse(readFileSync(args.config, 'utf8'));
  if (!(typeof config.minPsnr === 'number')) throw new Error('config.json: minPsnr must be a number');
  mkdirSync(args.out, { recursive: true });
  const registry = args.bin ? JSON.parse(execFileSync(args.bin, ['list', '--json'], { encoding: 'utf8' })) : [];
  const failures = [];
  const header = ['dweet', 'frame', 'size', 'PSNR dB', 'max diff', 'max alpha diff', '% px differing', 'note'];
  let toCompare = [];
  if (args.cases) {
    const cases = runCases(config, args.out, registry);
    console.log(`JS cases through the harness (${cases.count}):`);
    table(cases.rows);
    console.log();
    failures.push(...cases.failures);
    for (const p of cases.ports) {
      toCompare.push({ entry: { name: p.name, js: p.js }, settings: { ...dweetSettings(config, p.name), frames: p.frames }, label: `case ${p.from}` });
    }
  }
  if (args.registry) {
    const names = new Set(registry.map((e) => e.name));
    for (const n of args.only ?? []) if (!names.has(n)) failures.push(`--only ${n}: no such dweet in the registry`);
    for (const e of registry) {
      if (args.only && !args.only.includes(e.name)) continue;
      if (typeof e.js !== 'string' || !e.js.trim()) {
        failures.push(`${e.name}: the registry gives no JavaScript to compare with`);
        continue;
      }
      const s = dweetSettings(config, e.name);
      if (s.skip) {
        console.log(`skipping ${e.name}: ${s.skip}`);
        continue;
      }
      toCompare.push({ entry: e, settings: s, label: e.name });
    }
  }
  const rows = [header];
  const summary = [['dweet', 'frames', 'min PSNR dB', 'threshold', 'result', 'Skia time']];
  for (const { entry, settings, label } of toCompare) {
    let r;
    try {
      r = await compareDweet(args.bin, entry, settings, args.out, label);
    } catch (e) {
      // One dweet that breaks the harness (a canvas too large to allocate, ...) fails alone.
      r = { rows: [], minPsnr: -Infinity, failures: [`${label}: comparison failed: ${e.message}`], nodeMs: 0 };
    }
    rows.push(...r.rows);
    failures.push(...r.failures);
    const pass = r.failures.length === 0;
    summary.push([label, settings.frames.join(','), fmtPsnr(r.minPsnr), settings.minPsnr, pass ? 'pass' : 'FAIL', `${(r.nodeMs / 1000).toFixed(1)} s`]);
  }
  if (toCompare.length) {
    console.log('Skia (@napi-rs/canvas) against the Rust port, both over white:');
    table(rows);
    console.log();
    table(summary);
    console.log(`\nimages: ${args.out}/{node,rust,diff}`);
  } else if (args.registry) {
    failures.push('nothing was compared (empty registry, or --only matched nothing)');
  }
  if (failures.length) {
    console.log('\nFAILED:');
    for (const f of failures) console.log(`  ${f}`);
    process.exit(1);
  }
  console.log('\nall comparisons passed');
}

main().catch((e) => {
  console.error(`compare.mjs: ${e.message}`);
  process.exit(2);
});
