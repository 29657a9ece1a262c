// Runs corpus dweets in Node on a real Skia canvas (runner.mjs) as dwitter.net does, and writes
// DIR/results.json (per dweet: status, first error and its frame, median ms per frame, whether
// it used Math.random) and the raw canvas at chosen frames as DIR/frames/ID-FFFFFF.png (straight
// RGBA with tiny-skia's unpremultiply, the form of `dweet capture --raw`).
//
// Usage: node tests/harness/corpus/node_run.mjs [--frames N=120] [--ids a,b,..] [--sample K]
//          [--out DIR=target/corpus-node] [--png-frames 0,30,60,119|none] [--seed 0]
//          [--jobs J=1] [--apis] [--corpus FILE] [--quiet] [--update]
// --update keeps DIR's results.json and frames and replaces only the dweets run now (to rerun a
// few after a harness change); their frames and settings must match the earlier run's.
//
// Each dweet runs in a child process (a pool of J), so a dweet that brings the process down (an
// allocation that fails in native code, say) is recorded as "crash" and the run goes on.

import { fork } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, readFileSync, writeFileSync, renameSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CorpusRunner, FRAME_TIMEOUT_MS, ROOT, unpremultiply } from './runner.mjs';
import { corpusPath, frameFile, loadCorpus, select } from './corpus.mjs';
import { encodePng } from '../skia/metrics.mjs';

const USAGE = 'usage: node tests/harness/corpus/node_run.mjs [--frames N] [--ids a,b] [--sample K] [--out DIR] [--png-frames 0,30,60,119|none] [--seed S] [--jobs J] [--apis] [--corpus FILE] [--quiet] [--update]';

function parseArgs(argv) {
  const a = { frames: 120, ids: null, sample: 0, out: join(ROOT, 'target', 'corpus-node'), pngFrames: null, seed: 0, jobs: 1, apis: false, corpus: null, quiet: false, child: false, update: false };
  const whole = (k, v, min = 0) => {
    const n = Number(v);
    if (!Number.isInteger(n) || n < min) throw new Error(`${k} needs a whole number >= ${min}, not ${JSON.stringify(v)}`);
    return n;
  };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value\n${USAGE}`);
      return argv[++i];
    };
    if (k === '--frames') a.frames = whole(k, val(), 1);
    else if (k === '--ids') a.ids = val().split(',').filter(Boolean).map((v) => whole('--ids', v));
    else if (k === '--sample') a.sample = whole(k, val(), 1);
    else if (k === '--out') a.out = val();
    else if (k === '--png-frames') {
      const v = val();
      a.pngFrames = v === 'none' ? [] : v.split(',').filter(Boolean).map((f) => whole('--png-frames', f));
    } else if (k === '--seed') a.seed = whole(k, val());
    else if (k === '--jobs') a.jobs = whole(k, val(), 1);
    else if (k === '--apis') a.apis = true;
    else if (k === '--corpus') a.corpus = val();
    else if (k === '--quiet') a.quiet = true;
    else if (k === '--update') a.update = true;
    else if (k === '--child') a.child = true;
    else if (k === '--help' || k === '-h') {
      console.log(USAGE);
      process.exit(0);
    } else throw new Error(`unknown argument ${k}\n${USAGE}`);
  }
  if (a.pngFrames === null) a.pngFrames = [0, 30, 60, 119];
  a.pngFrames = [...new Set(a.pngFrames.filter((f) => f < a.frames))].sort((p, q) => p - q);
  return a;
}

/** The median of a list of numbers (null when empty). */
export function median(v) {
  if (v.length === 0) return null;
  const s = [...v].sort((p, q) => p - q);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/** Runs one dweet for `frames` frames; writes its PNG frames; returns its record. */
export function runDweet(d, { frames, pngFrames, seed, apis, framesDir, timeoutMs = FRAME_TIMEOUT_MS }) {
  const r = new CorpusRunner(d.code, { seed, apis, timeoutMs });
  const times = [];
  const emptyFrames = [];
  const want = new Set(pngFrames);
  const t0 = performance.now();
  for (let n = 0; n < frames; n++) {
    if (!r.paused) {
      const s = performance.now();
      r.step();
      times.push(performance.now() - s);
    } else r.step();
    if (want.has(n) && framesDir) {
      const p = r.premultiplied();
      if (p === null) emptyFrames.push(n);
      else {
        const file = join(framesDir, frameFile(d.id, n));
        writeFileSync(file + '.partial', encodePng(p.width, p.height, unpremultiply(p.data)));
        renameSync(file + '.partial', file);
      }
    }
  }
  const status = r.paused ? 'timeout' : r.firstError !== null ? 'error' : 'clean';
  const { width, height } = r.size();
  const rec = {
    id: d.id,
    author: d.author,
    status,
    error: r.firstError,
    error_frame: r.firstErrorFrame,
    error_frames: r.errorFrames,
    ms_per_frame: round3(median(times)),
    ms_total: round3(performance.now() - t0),
    frames_run: times.length,
    uses_random: r.randomCalls > 0,
    random_calls: r.randomCalls,
    size: [width, height],
    empty_frames: emptyFrames,
  };
  if (r.paused) rec.timeout_frame = times.length - 1;
  if (r.apis) rec.apis = [...r.apis].sort();
  return rec;
}

const round3 = (v) => (v === null ? null : Math.round(v * 1000) / 1000);

/** Child mode: runs the dweets the parent sends, one message each. */
function child() {
  process.on('message', (m) => {
    let rec;
    try {
      rec = runDweet(m.dweet, m.opts);
    } catch (e) {
      rec = { id: m.dweet.id, author: m.dweet.author, status: 'crash', error: `harness error: ${e && e.stack ? e.stack : e}` };
    }
    process.send({ rec });
  });
}

/** Runs `dweets` over a pool of `jobs` child processes; resolves to their records in order. */
function runAll(dweets, opts, jobs, onDone) {
  const recs = new Array(dweets.length);
  let next = 0;
  let done = 0;
  // The last resort against a native call that never returns (vm's timeout stops only JS).
  const budgetMs = opts.frames * (FRAME_TIMEOUT_MS + 1000) + 60_000;
  return new Promise((resolve) => {
    const start = () => {
      if (next >= dweets.length) return;
      const w = fork(fileURLToPath(import.meta.url), ['--child'], { stdio: ['ignore', 'inherit', 'inherit', 'ipc'] });
      let cur = -1;
      let timer = null;
      const give = () => {
        if (next >= dweets.length) {
          w.kill();
          return;
        }
        cur = next++;
        timer = setTimeout(() => w.kill('SIGKILL'), budgetMs);
        w.send({ dweet: dweets[cur], opts });
      };
      const finish = (rec) => {
        clearTimeout(timer);
        recs[cur] = rec;
        done++;
        onDone(rec, done, dweets.length);
        if (done === dweets.length) resolve(recs);
      };
      w.on('message', (m) => {
        finish(m.rec);
        give();
      });
      w.on('exit', (code, signal) => {
        if (cur >= 0 && recs[cur] === undefined) {
          const d = dweets[cur];
          finish({ id: d.id, author: d.author, status: 'crash', error: `the Node process died (${signal ?? `exit ${code}`})` });
          start();
        }
      });
      give();
    };
    for (let j = 0; j < Math.min(jobs, dweets.length); j++) start();
  });
}

/** The survey's figures from the records: shares, median ms per frame, the commonest errors. */
export function summarise(recs) {
  const by = {};
  for (const r of recs) by[r.status] = (by[r.status] ?? 0) + 1;
  const errors = new Map();
  for (const r of recs) {
    if (r.error == null) continue;
    const e = errors.get(r.error) ?? { error: r.error, count: 0, ids: [] };
    e.count++;
    if (e.ids.length < 8) e.ids.push(r.id);
    errors.set(r.error, e);
  }
  const ms = recs.map((r) => r.ms_per_frame).filter((v) => typeof v === 'number');
  return {
    dweets: recs.length,
    status: by,
    share: Object.fromEntries(Object.entries(by).map(([k, v]) => [k, Math.round((1000 * v) / recs.length) / 10])),
    median_ms_per_frame: round3(median(ms)),
    p90_ms_per_frame: round3([...ms].sort((p, q) => p - q)[Math.floor(ms.length * 0.9)] ?? null),
    uses_random: recs.filter((r) => r.uses_random).length,
    top_errors: [...errors.values()].sort((p, q) => q.count - p.count).slice(0, 15),
  };
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  if (a.child) return child();
  const path = corpusPath(a.corpus);
  const corpus = loadCorpus(path);
  const dweets = select(corpus.dweets, { ids: a.ids, k: a.sample });
  const framesDir = join(a.out, 'frames');
  const resultsPath = join(a.out, 'results.json');
  let earlier = null;
  if (a.update && existsSync(resultsPath)) {
    earlier = JSON.parse(readFileSync(resultsPath, 'utf8'));
    if (earlier.frames !== a.frames || earlier.seed !== a.seed || String(earlier.png_frames) !== String(a.pngFrames)) {
      throw new Error(`--update: ${resultsPath} was run with frames ${earlier.frames}, seed ${earlier.seed}, PNG frames [${earlier.png_frames}]; give the same`);
    }
    const ids = new Set(dweets.map((d) => d.id));
    for (const f of existsSync(framesDir) ? readdirSync(framesDir) : []) if (ids.has(Number(f.split('-')[0]))) rmSync(join(framesDir, f));
  } else rmSync(framesDir, { recursive: true, force: true });
  mkdirSync(framesDir, { recursive: true });
  const opts = { frames: a.frames, pngFrames: a.pngFrames, seed: a.seed, apis: a.apis, framesDir };
  console.error(`node_run: ${dweets.length} dweets from ${path}, ${a.frames} frames, seed ${a.seed}, PNG frames [${a.pngFrames}], ${a.jobs} job(s), into ${a.out}`);
  const t0 = Date.now();
  const recs = await runAll(dweets, opts, a.jobs, (r, done, total) => {
    if (!a.quiet) {
      const err = r.error ? `  ${r.error.slice(0, 90)}${r.error_frame != null ? ` (frame ${r.error_frame})` : ''}` : '';
      console.error(`[${done}/${total}] ${r.id} ${r.status} ${r.ms_per_frame ?? '-'} ms/frame${r.uses_random ? ' random' : ''}${err}`);
    }
  });
  let all = recs;
  if (earlier) {
    const fresh = new Map(recs.map((r) => [r.id, r]));
    all = earlier.dweets.map((r) => fresh.get(r.id) ?? r);
    const had = new Set(earlier.dweets.map((r) => r.id));
    all.push(...recs.filter((r) => !had.has(r.id)));
  }
  const summary = summarise(all);
  const out = { frames: a.frames, seed: a.seed, png_frames: a.pngFrames, corpus: path, node: process.version, wall_s: Math.round((Date.now() - t0) / 100 + (earlier?.wall_s ?? 0) * 10) / 10, summary, dweets: all };
  mkdirSync(a.out, { recursive: true });
  writeFileSync(resultsPath, JSON.stringify(out, null, 1) + '\n');
  const s = summary;
  console.log(`${s.dweets} dweets${earlier ? ` (${recs.length} run now, the rest from the earlier run)` : ''}, ${a.frames} frames each, ${out.wall_s} s`);
  for (const k of ['clean', 'error', 'timeout', 'crash']) if (s.status[k]) console.log(`  ${k.padEnd(8)} ${String(s.status[k]).padStart(4)}  ${s.share[k]}%`);
  console.log(`  median ms per frame ${s.median_ms_per_frame} (90th percentile ${s.p90_ms_per_frame}); ${s.uses_random} use Math.random`);
  console.log('  most common errors:');
  for (const e of s.top_errors.slice(0, 10)) console.log(`    ${String(e.count).padStart(3)}  ${e.error.slice(0, 100)}  (${e.ids.join(',')})`);
  console.log(`results: ${resultsPath}`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`node_run: ${e.message}`);
    process.exit(2);
  });
}
