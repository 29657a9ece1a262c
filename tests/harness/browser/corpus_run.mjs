// Runs corpus dweets in headless Chromium, each in a fresh page that runs it as dwitter.net does
// (site.js), and writes what tests/corpus/node_run.mjs writes, so tests/corpus/compare.mjs sets
// our frames beside Chromium's unchanged: DIR/results.json and the raw canvas at chosen frames as
// DIR/frames/ID-FFFFFF.png (straight RGBA with tiny-skia's unpremultiply, the form of
// `dweet capture --raw`).
//
// Usage: node tests/harness/browser/corpus_run.mjs [--frames N=120] [--ids a,b | --sample K]
//          [--out DIR=target/corpus-chromium] [--png-frames 0,30,60,119] [--seed 0]
//          [--corpus FILE] [--quiet] [--resume] [--jobs J=1]
// --jobs runs J dweets at a time, each worker with a Chromium of its own; the records keep the
// sample's order. Frame times are measured in each page and J pages share the cores, so a dweet
// near the 4.1 s limit could time out with J > 1 where it would not alone (the CI sample's
// slowest median frame is about 130 ms).
// --resume keeps DIR's frames and the records of dweets already done (results.partial.jsonl,
// written one line per dweet as they finish), so a long run can be stopped and picked up.
//
// Reading a frame: getImageData gives Chromium's straight RGBA (its own unpremultiply, which
// rounds); premultiplying with rounding gives back its premultiplied bytes, and those are stored
// with tiny-skia's unpremultiply, so compare.mjs's premultiply recovers them exactly.
// Frames run in the page in chunks between the PNG frames (a driver round trip per frame lets
// Chromium paint between frames, which costs more than most dweets' frames). A frame that runs
// past the site's 4.1 s pauses the dweet (recorded as timed out; later frames are not read); a
// chunk that never returns is abandoned and its page closed.

import { appendFileSync, existsSync, mkdirSync, readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { ROOT, Server, dweetPage, launchChromium } from './browsers.mjs';

const require = createRequire(import.meta.url);
const { PNG } = require('pngjs');

/** The site's frame time limit (loopbuster), in milliseconds. */
export const FRAME_TIMEOUT_MS = 4100;

function parseArgs(argv) {
  const a = { frames: 120, ids: null, sample: 0, out: join(ROOT, 'target', 'corpus-chromium'), pngFrames: [0, 30, 60, 119], seed: 0, corpus: null, quiet: false, resume: false, jobs: 1 };
  const whole = (k, v) => {
    const n = Number(v);
    if (!Number.isInteger(n) || n < 0) throw new Error(`${k} needs whole numbers, not ${JSON.stringify(v)}`);
    return n;
  };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    if (k === '--frames') a.frames = whole(k, val());
    else if (k === '--ids') a.ids = val().split(',').filter(Boolean).map((v) => whole(k, v));
    else if (k === '--sample') a.sample = whole(k, val());
    else if (k === '--out') a.out = val();
    else if (k === '--png-frames') a.pngFrames = val().split(',').filter(Boolean).map((v) => whole(k, v));
    else if (k === '--seed') a.seed = whole(k, val());
    else if (k === '--corpus') a.corpus = val();
    else if (k === '--quiet') a.quiet = true;
    else if (k === '--resume') a.resume = true;
    else if (k === '--jobs') a.jobs = Math.max(1, whole(k, val()));
    else throw new Error(`unknown argument ${k}`);
  }
  a.pngFrames = [...new Set(a.pngFrames.filter((f) => f < a.frames))].sort((p, q) => p - q);
  return a;
}

/** Chromium's straight RGBA to the stored form: premultiplied (rounded), then tiny-skia's unpremultiply. */
export function toStored(straight) {
  const out = new Uint8Array(straight.length);
  for (let i = 0; i < straight.length; i += 4) {
    const a = straight[i + 3];
    out[i + 3] = a;
    if (a === 0) continue;
    if (a === 255) {
      out[i] = straight[i];
      out[i + 1] = straight[i + 1];
      out[i + 2] = straight[i + 2];
      continue;
    }
    const af = a / 255;
    for (let k = 0; k < 3; k++) {
      const p = Math.round((straight[i + k] * a) / 255);
      out[i + k] = Math.min(255, Math.floor(p / af + 0.5));
    }
  }
  return out;
}

function encodePng(width, height, data) {
  const png = new PNG({ width, height });
  png.data = Buffer.from(data.buffer, data.byteOffset, data.length);
  return PNG.sync.write(png, { deflateLevel: 1, filterType: 0 });
}

const median = (v) => {
  if (v.length === 0) return null;
  const s = [...v].sort((p, q) => p - q);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const round3 = (v) => (v === null ? null : Math.round(v * 1000) / 1000);
const frameFile = (id, n) => `${id}-${String(n).padStart(6, '0')}.png`;

/** Runs one dweet in a fresh page of `browser`; writes its frames; resolves to its record. */
export async function runDweet(browser, srv, d, { frames, pngFrames, seed, framesDir }) {
  const page = `/dweet/${d.id}`;
  srv.route(page, () => ({ type: 'text/html; charset=utf-8', body: dweetPage(d.code, seed) }));
  const pending = new Map();
  srv.route(`/frame/${d.id}/*`, (q, body) => {
    const n = Number(q.url.split('/').pop());
    pending.set(n, body);
    return { body: 'ok' };
  });
  const ctx = await browser.newContext({ viewport: { width: 1920, height: 1080 }, timezoneId: 'UTC' });
  const p = await ctx.newPage();
  const rec = { id: d.id, author: d.author, status: 'clean', error: null, error_frame: null, error_frames: 0, ms_per_frame: null, ms_total: 0, frames_run: 0, uses_random: false, random_calls: 0, size: null, empty_frames: [] };
  const times = [];
  const t0 = performance.now();
  const within = (promise, ms) => {
    let timer;
    return Promise.race([promise, new Promise((resolve) => (timer = setTimeout(() => resolve('__timeout'), ms)))]).finally(() => clearTimeout(timer));
  };
  try {
    await p.goto(srv.url(page));
    const info = await p.evaluate(() => window.__dweetInfo());
    if (info.loadError) {
      rec.status = 'error';
      rec.error = info.loadError;
      rec.error_frame = 0;
    }
    // Frames run in chunks up to each PNG frame, in the page, so nothing is painted between them.
    const stops = [...pngFrames, frames - 1].filter((f, i, v) => f < frames && v.indexOf(f) === i).sort((p, q) => p - q);
    const want = new Set(pngFrames);
    let n = 0;
    for (const stop of stops) {
      const count = stop + 1 - n;
      if (count <= 0) continue;
      const got = await within(p.evaluate(([k, lim]) => window.__dweetSteps(k, lim), [count, FRAME_TIMEOUT_MS]), count * FRAME_TIMEOUT_MS + 10_000);
      if (got === '__timeout') {
        rec.status = 'timeout';
        rec.error = 'Frame timed out, paused dweet.';
        rec.timeout_frame = n;
        break;
      }
      for (const f of got) {
        times.push(f.ms);
        rec.frames_run++;
        if (f.error !== null) {
          rec.error_frames++;
          if (rec.error === null) {
            rec.status = 'error';
            rec.error = f.error;
            rec.error_frame = n;
          }
        }
        if (f.ms > FRAME_TIMEOUT_MS) {
          rec.status = 'timeout';
          rec.error = 'Frame timed out, paused dweet.';
          rec.timeout_frame = n;
        }
        n++;
      }
      if (rec.status === 'timeout') break;
      if (want.has(stop)) {
        const r = await p.evaluate((url) => window.__dweetFrame(url), `/frame/${d.id}/${stop}`);
        rec.size = [r.w, r.h];
        rec.random_calls = r.calls;
        if (r.w === 0 || r.h === 0) rec.empty_frames.push(stop);
        else {
          const bytes = pending.get(stop);
          pending.delete(stop);
          if (!bytes || bytes.length !== r.w * r.h * 4) throw new Error(`frame ${stop}: got ${bytes?.length} bytes for ${r.w}x${r.h}`);
          const file = join(framesDir, frameFile(d.id, stop));
          writeFileSync(file + '.partial', encodePng(r.w, r.h, toStored(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.length))));
          renameSync(file + '.partial', file);
        }
      }
    }
    if (rec.status !== 'timeout') {
      const info2 = await p.evaluate(() => window.__dweetInfo());
      rec.random_calls = info2.calls;
    }
  } catch (e) {
    rec.status = 'crash';
    rec.error = `harness error: ${e && e.message ? e.message.split('\n')[0] : e}`;
  } finally {
    // A page stuck in a frame that never ends: closing the context ends it.
    await within(ctx.close(), 10_000);
    srv.routes.delete(page);
    srv.routes.delete(`/frame/${d.id}/*`);
  }
  rec.uses_random = rec.random_calls > 0;
  rec.ms_per_frame = round3(median(times));
  rec.ms_total = round3(performance.now() - t0);
  return rec;
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  // tests/corpus's own finder and sample (no npm package needed for those).
  const { corpusPath, loadCorpus, select } = await import('../corpus/corpus.mjs');
  const path = corpusPath(a.corpus);
  const corpus = loadCorpus(path);
  // The whole corpus runs in van der Corput order (index i at the bit-reversed fraction of i),
  // so the dweets done so far in a long run are always spread over the corpus.
  const chosen = select(corpus.dweets, { ids: a.ids, k: a.sample });
  const vdc = (i) => {
    let f = 0;
    for (let b = 0.5; i > 0; i >>= 1, b /= 2) if (i & 1) f += b;
    return f;
  };
  const dweets = a.ids || a.sample ? chosen : chosen.map((d, i) => [vdc(i), d]).sort((p, q) => p[0] - q[0]).map(([, d]) => d);
  const framesDir = join(a.out, 'frames');
  const partial = join(a.out, 'results.partial.jsonl');
  const done = new Map();
  if (a.resume && existsSync(partial)) {
    for (const line of readFileSync(partial, 'utf8').split('\n')) if (line.trim()) done.set(JSON.parse(line).id, JSON.parse(line));
  } else {
    rmSync(a.out, { recursive: true, force: true });
  }
  mkdirSync(framesDir, { recursive: true });
  const first = await launchChromium();
  const version = first.version();
  const srv = await new Server().start();
  console.error(`corpus_run: ${dweets.length} dweets from ${path} in Chromium ${version}, ${a.frames} frames, seed ${a.seed}, PNG frames [${a.pngFrames}]${done.size ? `, ${done.size} done before` : ''}, ${a.jobs} job(s), into ${a.out}`);
  const t0 = Date.now();
  const recs = new Array(dweets.length);
  let next = 0;
  let finished = 0;
  // Each worker takes the next dweet not yet taken, in its own browser.
  const worker = async (browser) => {
    try {
      for (;;) {
        const i = next++;
        if (i >= dweets.length) return;
        const d = dweets[i];
        if (done.has(d.id)) {
          recs[i] = done.get(d.id);
          finished++;
          continue;
        }
        if (!browser.isConnected()) browser = await launchChromium();
        const rec = await runDweet(browser, srv, d, { frames: a.frames, pngFrames: a.pngFrames, seed: a.seed, framesDir });
        recs[i] = rec;
        finished++;
        appendFileSync(partial, JSON.stringify(rec) + '\n');
        if (rec.status === 'timeout' || rec.status === 'crash') {
          // Start afresh after a page that would not stop.
          await browser.close().catch(() => {});
          browser = await launchChromium();
        }
        if (!a.quiet) console.error(`[${finished}/${dweets.length}] ${d.id} ${rec.status} ${rec.ms_per_frame ?? '-'} ms/frame${rec.error ? `  ${rec.error.slice(0, 90)} (frame ${rec.error_frame ?? rec.timeout_frame})` : ''}`);
      }
    } finally {
      await browser.close().catch(() => {});
    }
  };
  const jobs = Math.max(1, Math.min(a.jobs, dweets.length));
  const browsers = [first];
  for (let j = 1; j < jobs; j++) browsers.push(await launchChromium());
  await Promise.all(browsers.map(worker));
  srv.close();
  const by = {};
  for (const r of recs) by[r.status] = (by[r.status] ?? 0) + 1;
  const out = { frames: a.frames, seed: a.seed, png_frames: a.pngFrames, corpus: path, browser: `chromium ${version}`, wall_s: Math.round((Date.now() - t0) / 100) / 10, summary: { dweets: recs.length, status: by }, dweets: recs };
  writeFileSync(join(a.out, 'results.json'), JSON.stringify(out, null, 1) + '\n');
  console.log(`${recs.length} dweets in Chromium ${version}, ${a.frames} frames each, ${out.wall_s} s: ${Object.entries(by).map(([s, n]) => `${s} ${n}`).join(', ')}`);
  console.log(`results: ${join(a.out, 'results.json')}`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`corpus_run: ${e.message}`);
    process.exit(e.skip ? 3 : 2);
  });
}
