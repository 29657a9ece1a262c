// Runs corpus dweets through our engine, `dweet capture --js FILE --seed S --frames LIST --raw
// --out DIR`, one process per dweet, and lays the raw frames out as node_run.mjs does
// (DIR/frames/ID-FFFFFF.png) with DIR/results.json ({id, exit, error, error_frame, ms}), so
// compare.mjs can set the two side by side.
//
// Usage: node tests/harness/corpus/ours_run.mjs --bin PATH [--ids a,b | --sample K] [--frames N=120]
//          [--png-frames 0,30,60,119] [--seed 0] [--out DIR=target/corpus/ours] [--jobs J=1]
//          [--corpus FILE]
// Each dweet's code goes to a file of its own, byte for byte as posted (UTF-8), never into the
// repository. A capture over (frames x 4.1 s + 60 s) is killed and recorded as such.

import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { corpusPath, frameFile, loadCorpus, select } from './corpus.mjs';

function parseArgs(argv) {
  const a = { bin: null, ids: null, sample: 0, frames: 120, pngFrames: [0, 30, 60, 119], seed: 0, out: 'target/corpus/ours', jobs: 1, corpus: null };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    const whole = (v) => {
      const n = Number(v);
      if (!Number.isInteger(n) || n < 0) throw new Error(`${k} needs whole numbers, not ${JSON.stringify(v)}`);
      return n;
    };
    if (k === '--bin') a.bin = val();
    else if (k === '--ids') a.ids = val().split(',').filter(Boolean).map(whole);
    else if (k === '--sample') a.sample = whole(val());
    else if (k === '--frames') a.frames = whole(val());
    else if (k === '--png-frames') a.pngFrames = val().split(',').filter(Boolean).map(whole);
    else if (k === '--seed') a.seed = whole(val());
    else if (k === '--out') a.out = val();
    else if (k === '--jobs') a.jobs = Math.max(1, whole(val()));
    else if (k === '--corpus') a.corpus = val();
    else if (k === '--browser') a.browser = val(); // whose Math: node20 against Node's Skia
    else throw new Error(`unknown argument ${k}`);
  }
  if (!a.bin) throw new Error('--bin PATH (the dweet binary, with capture --js) is required');
  a.pngFrames = [...new Set(a.pngFrames.filter((f) => f < a.frames))].sort((p, q) => p - q);
  return a;
}

/** Captures one dweet; resolves to its record. */
function captureOne(bin, d, a, framesDir, work) {
  const dir = join(work, String(d.id));
  mkdirSync(dir, { recursive: true });
  const file = join(dir, `${d.id}.js`);
  writeFileSync(file, d.code, 'utf8');
  const out = join(dir, 'out');
  const args = [...(a.browser ? ['--browser', a.browser] : []), 'capture', '--js', file, '--seed', String(a.seed), '--frames', a.pngFrames.join(','), '--raw', '--out', out];
  const t0 = performance.now();
  return new Promise((resolve) => {
    const p = spawn(bin, args, { stdio: ['ignore', 'ignore', 'pipe'] });
    let stderr = '';
    p.stderr.on('data', (b) => {
      if (stderr.length < 100_000) stderr += b;
    });
    let killed = false;
    const timer = setTimeout(() => {
      killed = true;
      p.kill('SIGKILL');
    }, a.frames * 4100 + 60_000);
    const done = (code, signal) => {
      clearTimeout(timer);
      const written = [];
      try {
        for (const f of readdirSync(out)) {
          const m = /-(\d{6})(?:-raw)?\.png$/.exec(f); // `--raw` frames are NAME-000030-raw.png
          if (!m) continue;
          renameSync(join(out, f), join(framesDir, frameFile(d.id, Number(m[1]))));
          written.push(Number(m[1]));
        }
      } catch {
        // no output directory: nothing was written
      }
      // `capture` reports a dweet's errors as "dweet: NAME frame N: TEXT".
      const m = /^dweet: .*? frame (\d+): (.*)$/m.exec(stderr);
      const last = stderr.trim().split('\n').filter(Boolean).pop() ?? null;
      resolve({
        id: d.id,
        exit: signal ?? code,
        killed,
        error: m ? m[2] : code === 0 ? null : last,
        error_frame: m ? Number(m[1]) : null,
        frames_written: written.sort((p, q) => p - q),
        ms: Math.round(performance.now() - t0),
      });
      rmSync(dir, { recursive: true, force: true });
    };
    p.on('error', (e) => done(`spawn failed: ${e.message}`, null));
    p.on('close', done);
  });
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const path = corpusPath(a.corpus);
  const dweets = select(loadCorpus(path).dweets, { ids: a.ids, k: a.sample });
  const framesDir = join(a.out, 'frames');
  rmSync(framesDir, { recursive: true, force: true });
  mkdirSync(framesDir, { recursive: true });
  const work = mkdtempSync(join(tmpdir(), 'dweet-corpus-'));
  const recs = new Array(dweets.length);
  let next = 0;
  let done = 0;
  const t0 = Date.now();
  const worker = async () => {
    while (next < dweets.length) {
      const i = next++;
      recs[i] = await captureOne(a.bin, dweets[i], a, framesDir, work);
      done++;
      const r = recs[i];
      console.error(`[${done}/${dweets.length}] ${r.id} exit ${r.exit} ${r.ms} ms${r.error ? `  ${r.error.slice(0, 90)}` : ''}`);
    }
  };
  try {
    await Promise.all(Array.from({ length: Math.min(a.jobs, dweets.length) }, worker));
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
  const failed = recs.filter((r) => r.exit !== 0).length;
  writeFileSync(join(a.out, 'results.json'), JSON.stringify({ frames: a.frames, seed: a.seed, png_frames: a.pngFrames, bin: a.bin, wall_s: (Date.now() - t0) / 1000, dweets: recs }, null, 1) + '\n');
  console.log(`ours: ${recs.length} dweets captured in ${((Date.now() - t0) / 1000).toFixed(1)} s, ${failed} exited non-zero; ${join(a.out, 'results.json')}`);
}

main().catch((e) => {
  console.error(`ours_run: ${e.message}`);
  process.exit(2);
});
