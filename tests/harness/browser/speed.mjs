// The corpus speed table against headless Chromium (docs/performance.md, "JavaScript speed
// against Chromium"): for every K-th dweet of the corpus (deterministic), one after the other on
// the same machine,
// - Chromium: the dweet on the site's page (site.js, seeded Math.random), its frames called back
//   to back in the page for about SECONDS (at most MAX frames), each followed by a 1x1
//   getImageData so that the frame is rasterised inside its timing;
// - ours: `dweet bench --code CODE --json --frames N` with N the frames Chromium ran (capped at
//   OURS_SECONDS a pass), which times each u(t) call (ours rasterises inside the call) and
//   reports the split into interpreter, bindings and raster;
// and writes DIR/speed.json and DIR/speed.md: per dweet the median ms per frame on both sides and
// their ratio (ours / Chromium), the median ratio, the worst ten with our split, and how many
// dweets hold 60 fps (median frame <= 16.7 ms) on each side.
//
// Usage: node tests/harness/browser/speed.mjs --bin target/release/dweet [--every 16]
//          [--ids a,b] [--seconds 2.5] [--ours-seconds 4] [--max-frames 600] [--out DIR]
//          [--corpus FILE] [--label TEXT]

import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, Server, dweetPage, launchChromium } from './browsers.mjs';

const FRAME_TIMEOUT_MS = 4100;
const FPS60_MS = 1000 / 60;

function parseArgs(argv) {
  const a = { bin: join(ROOT, 'target', 'release', 'dweet'), every: 16, ids: null, seconds: 2.5, oursSeconds: 4, maxFrames: 600, out: join(ROOT, 'target', 'speed'), corpus: null, label: '' };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    const num = (v) => {
      const n = Number(v);
      if (!Number.isFinite(n) || n <= 0) throw new Error(`${k} needs a positive number, not ${JSON.stringify(v)}`);
      return n;
    };
    if (k === '--bin') a.bin = val();
    else if (k === '--every') a.every = Math.round(num(val()));
    else if (k === '--ids') a.ids = val().split(',').filter(Boolean).map(Number);
    else if (k === '--seconds') a.seconds = num(val());
    else if (k === '--ours-seconds') a.oursSeconds = num(val());
    else if (k === '--max-frames') a.maxFrames = Math.round(num(val()));
    else if (k === '--out') a.out = val();
    else if (k === '--corpus') a.corpus = val();
    else if (k === '--label') a.label = val();
    else throw new Error(`unknown argument ${k}`);
  }
  return a;
}

const median = (v) => {
  if (!v.length) return null;
  const s = [...v].sort((p, q) => p - q);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const quant = (v, q) => {
  if (!v.length) return null;
  const s = [...v].sort((p, q2) => p - q2);
  return s[Math.min(s.length - 1, Math.round((s.length - 1) * q))];
};
const r3 = (v) => (v === null || v === undefined ? null : Math.round(v * 1000) / 1000);

function within(promise, ms) {
  let timer;
  return Promise.race([promise, new Promise((resolve) => (timer = setTimeout(() => resolve('__timeout'), ms)))]).finally(() => clearTimeout(timer));
}

/** Chromium's frames for `code`: {frames, ms: [...], error, timed_out}. */
async function chromium(browser, srv, d, a) {
  const path = `/speed/${d.id}`;
  srv.route(path, () => ({ type: 'text/html; charset=utf-8', body: dweetPage(d.code, 0) }));
  const ctx = await browser.newContext({ viewport: { width: 1920, height: 1080 } });
  const p = await ctx.newPage();
  const rec = { frames: 0, ms: [], error: null, timed_out: false };
  try {
    await p.goto(srv.url(path));
    const got = await within(
      p.evaluate(([seconds, max, limit]) => {
        // The page's canvas, whatever the dweet did to `c` and `x`.
        const canvas = document.querySelector('#c');
        const ctx2 = canvas.getContext('2d');
        const out = [];
        let error = null;
        // The real clock: the page's performance.now() is the dweet's frame clock (site.js).
        const now = window.__realNow;
        const start = now();
        while (out.length < max && (out.length === 0 || now() - start < seconds * 1000)) {
          const t0 = now();
          const e = window.__dweetStep();
          try {
            ctx2.getImageData(0, 0, 1, 1);
          } catch (_) {
            // a 0-sized canvas: nothing to read
          }
          const ms = now() - t0;
          out.push(ms);
          if (e !== null && error === null) error = e;
          if (ms > limit) break;
        }
        return { ms: out, error };
      }, [a.seconds, a.maxFrames, FRAME_TIMEOUT_MS]),
      a.seconds * 1000 + FRAME_TIMEOUT_MS + 15_000,
    );
    if (got === '__timeout') rec.timed_out = true;
    else {
      rec.ms = got.ms;
      rec.frames = got.ms.length;
      rec.error = got.error;
      rec.timed_out = got.ms.some((m) => m > FRAME_TIMEOUT_MS);
    }
  } catch (e) {
    rec.error = `harness error: ${e && e.message ? e.message.split('\n')[0] : e}`;
  } finally {
    await within(ctx.close(), 10_000);
    srv.routes.delete(path);
  }
  return rec;
}

/** Ours: `dweet bench --code ... --json`. */
function ours(a, d, frames) {
  const r = spawnSync(a.bin, ['bench', '--code', d.code, '--json', '--frames', String(Math.max(1, frames)), '--seconds', String(a.oursSeconds)], {
    encoding: 'utf8',
    timeout: (a.oursSeconds * 2 + 2 * FRAME_TIMEOUT_MS / 1000 + 30) * 1000,
    maxBuffer: 16 << 20,
  });
  if (r.status !== 0) return { error: `exit ${r.status ?? r.signal}: ${(r.stderr || '').trim().split('\n')[0]}` };
  try {
    return JSON.parse(r.stdout);
  } catch (e) {
    return { error: `bad JSON: ${e.message}` };
  }
}

function markdown(out) {
  const L = [];
  const s = out.summary;
  L.push(`${s.dweets} dweets (every ${out.every}th of the corpus), ${out.date}, ${out.machine}, load before: ${out.uptime_before}${out.label ? `, ${out.label}` : ''}`);
  L.push('');
  L.push(`- median ratio (ours / Chromium, median ms per frame): **${s.median_ratio}x**`);
  L.push(`- median ms per frame: ours ${s.ours_median_ms} ms, Chromium ${s.chromium_median_ms} ms`);
  L.push(`- holding 60 fps (median frame <= 16.7 ms): ours ${s.ours_60fps}, Chromium ${s.chromium_60fps}; held by Chromium but not ours: ${s.missed_60fps.join(', ') || 'none'}`);
  L.push('');
  L.push('Worst ten:');
  L.push('');
  L.push('| dweet | ours ms | Chromium ms | ratio | interpreter | bindings | raster | calls/frame (methods, setters, Math) |');
  L.push('|---|---:|---:|---:|---:|---:|---:|---|');
  for (const r of out.worst_ten) {
    const sp = r.split;
    L.push(`| ${r.id} | ${r.ours_ms} | ${r.chromium_ms} | ${r.ratio}x | ${sp ? Math.round(sp.interpreter_share * 100) + '%' : '-'} | ${sp ? Math.round(sp.bindings_share * 100) + '%' : '-'} | ${sp ? Math.round(sp.raster_share * 100) + '%' : '-'} | ${sp ? `${Math.round(sp.method_calls)}, ${Math.round(sp.setter_calls)}, ${Math.round(sp.math_calls)}` : '-'} |`);
  }
  L.push('');
  L.push('All dweets:');
  L.push('');
  L.push('| dweet | ours ms | Chromium ms | ratio | largest share | note |');
  L.push('|---|---:|---:|---:|---|---|');
  for (const r of out.dweets) L.push(`| ${r.id} | ${r.ours_ms ?? '-'} | ${r.chromium_ms ?? '-'} | ${r.ratio ?? '-'}${r.ratio ? 'x' : ''} | ${r.split?.largest ?? '-'} | ${r.note ?? ''} |`);
  return L.join('\n') + '\n';
}

/** The corpus file: --corpus, else $DWEET_CORPUS, else shared/ beside the repository, else /work/shared. */
function corpusPath(explicit) {
  const tried = [explicit, process.env.DWEET_CORPUS, join(ROOT, '..', 'shared', 'dweets-corpus.json'), '/work/shared/dweets-corpus.json'].filter(Boolean);
  for (const p of tried) if (existsSync(p)) return p;
  throw new Error(`dweets-corpus.json not found; tried ${tried.join(', ')} (set DWEET_CORPUS or pass --corpus FILE)`);
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const path = corpusPath(a.corpus);
  const all = JSON.parse(readFileSync(path, 'utf8')).dweets;
  const ids = a.ids ? new Set(a.ids) : null;
  const chosen = ids ? all.filter((d) => ids.has(d.id)) : all.filter((_, i) => i % a.every === 0);
  mkdirSync(a.out, { recursive: true });
  const uptime = () => spawnSync('uptime', { encoding: 'utf8' }).stdout.trim();
  const before = uptime();
  let browser = await launchChromium();
  const version = browser.version();
  const srv = await new Server().start();
  console.error(`speed: ${chosen.length} dweets in Chromium ${version} and ${a.bin}; ${before}`);
  const rows = [];
  let k = 0;
  for (const d of chosen) {
    k++;
    if (!browser.isConnected()) browser = await launchChromium();
    const ch = await chromium(browser, srv, d, a);
    if (ch.timed_out) {
      await browser.close().catch(() => {});
      browser = await launchChromium();
    }
    const us = ours(a, d, ch.frames || 1);
    const row = { id: d.id, index: all.indexOf(d), chromium_frames: ch.frames, chromium_ms: r3(median(ch.ms)), chromium_p95: r3(quant(ch.ms, 0.95)), chromium_error: ch.error, chromium_timed_out: ch.timed_out };
    if (us.error) row.ours_error = us.error;
    else {
      Object.assign(row, { ours_frames: us.frames, ours_ms: r3(us.ms_median), ours_p95: r3(us.ms_p95), ours_first_error: us.first_error, ours_timed_out: us.timed_out, split: us.split, calibration: us.calibration });
    }
    if (row.ours_ms !== undefined && row.chromium_ms && !ch.timed_out && !us.timed_out) row.ratio = r3(row.ours_ms / Math.max(row.chromium_ms, 0.001));
    const notes = [];
    if (ch.timed_out) notes.push('Chromium: timed out');
    if (row.ours_timed_out) notes.push('ours: timed out');
    if (row.ours_error) notes.push(`ours: ${row.ours_error.slice(0, 60)}`);
    if (ch.error) notes.push('throws in Chromium');
    if (row.ours_first_error) notes.push('throws in ours');
    row.note = notes.join('; ');
    rows.push(row);
    console.error(`[${k}/${chosen.length}] ${d.id} ours ${row.ours_ms ?? '-'} ms (${row.ours_frames ?? 0} f)  chromium ${row.chromium_ms ?? '-'} ms (${ch.frames} f)  ratio ${row.ratio ?? '-'}  ${row.split?.largest ?? ''} ${row.note}`);
  }
  await browser.close();
  srv.close();
  const timed = rows.filter((r) => r.ratio !== undefined);
  const worst = [...timed].sort((p, q) => q.ratio - p.ratio).slice(0, 10);
  const holds = (v) => v !== null && v !== undefined && v <= FPS60_MS;
  const out = {
    date: new Date().toISOString(),
    machine: `${spawnSync('nproc', { encoding: 'utf8' }).stdout.trim()}-core ${spawnSync('uname', ['-sm'], { encoding: 'utf8' }).stdout.trim()}`,
    uptime_before: before,
    uptime_after: uptime(),
    browser: `chromium ${version}`,
    bin: a.bin,
    every: a.every,
    seconds: a.seconds,
    label: a.label,
    summary: {
      dweets: rows.length,
      timed: timed.length,
      median_ratio: r3(median(timed.map((r) => r.ratio))),
      ours_median_ms: r3(median(timed.map((r) => r.ours_ms))),
      chromium_median_ms: r3(median(timed.map((r) => r.chromium_ms))),
      ours_60fps: timed.filter((r) => holds(r.ours_ms)).length,
      chromium_60fps: timed.filter((r) => holds(r.chromium_ms)).length,
      missed_60fps: timed.filter((r) => holds(r.chromium_ms) && !holds(r.ours_ms)).map((r) => r.id),
    },
    worst_ten: worst,
    dweets: rows,
  };
  writeFileSync(join(a.out, 'speed.json'), JSON.stringify(out, null, 1) + '\n');
  writeFileSync(join(a.out, 'speed.md'), markdown(out));
  console.error(`speed: median ratio ${out.summary.median_ratio}x; 60 fps: ours ${out.summary.ours_60fps}, Chromium ${out.summary.chromium_60fps} of ${timed.length}; ${join(a.out, 'speed.md')}`);
}

main().catch((e) => {
  console.error(`speed: ${e && e.stack ? e.stack : e}`);
  process.exit(2);
});
