// Compares our engine's raw corpus frames with Node+Skia's (node_run.mjs): PSNR per dweet over
// the frames both sides wrote, the distribution over dweets, the worst ten, and a JSON summary.
//
// Usage: node tests/harness/corpus/compare.mjs --ours DIR_A --node DIR_B [--json FILE]
//          [--min-median DB] [--min-share30 PCT]
// DIR_x holds frames/ID-FFFFFF.png (or the PNGs directly) and, for the Node side, results.json.
//
// What is compared: the raw canvas bitmap (`capture --raw`), both sides over the page's white,
// with tests/harness/skia's metrics (PSNR over R, G, B of the whole frame). Not the site view: Node has no
// CSS renderer, so the view's scaling and `c.style` filters would have to be written a second
// time in JS to make the reference, and the comparison would then test that copy; the bitmap is
// what each engine makes on its own. A small canvas is compared at its own size, so each of its
// pixels counts once, not once per screen pixel it covers.
// A dweet's PSNR is its lowest over its frames. A frame whose sizes differ counts 0 dB.
// Dweets that call Math.random are included (both sides seed prelude.js's generator the same way)
// and flagged.

import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { compareBitmaps, premultiply, readPng } from '../skia/metrics.mjs';

function parseArgs(argv) {
  const a = { ours: null, node: null, json: null, minMedian: null, minShare30: null };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    const num = () => {
      const v = Number(val());
      if (!Number.isFinite(v)) throw new Error(`${k} needs a number`);
      return v;
    };
    if (k === '--ours') a.ours = val();
    else if (k === '--node') a.node = val();
    else if (k === '--json') a.json = val();
    else if (k === '--min-median') a.minMedian = num();
    else if (k === '--min-share30') a.minShare30 = num();
    else throw new Error(`unknown argument ${k}`);
  }
  if (!a.ours || !a.node) throw new Error('usage: compare.mjs --ours DIR_A --node DIR_B [--json FILE] [--min-median DB] [--min-share30 PCT]');
  return a;
}

/** The raw frames in DIR (or DIR/frames): Map id -> Map frame -> path. */
export function listFrames(dir) {
  const d = existsSync(join(dir, 'frames')) ? join(dir, 'frames') : dir;
  const out = new Map();
  for (const f of readdirSync(d)) {
    const m = /^(\d+)-(\d{6})\.png$/.exec(f);
    if (!m) continue;
    const id = Number(m[1]);
    if (!out.has(id)) out.set(id, new Map());
    out.get(id).set(Number(m[2]), join(d, f));
  }
  return out;
}

/** The p-quantile (0..1) of sorted numbers, nearest rank. */
export function quantile(sorted, p) {
  if (sorted.length === 0) return null;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(p * sorted.length) - 1))];
}

/** Compares one frame's two PNG files. */
export function compareFiles(pathA, pathB) {
  const a = readPng(pathA);
  const b = readPng(pathB);
  if (a.width !== b.width || a.height !== b.height) {
    return { psnr: 0, size: [`${a.width}x${a.height}`, `${b.width}x${b.height}`] };
  }
  const r = compareBitmaps(a.width, a.height, premultiply(a.data), premultiply(b.data));
  return { psnr: r.psnr, maxDiff: r.maxDiff, maxAlphaDiff: r.maxAlphaDiff, diffShare: r.diffPixels / Math.max(1, r.pixels) };
}

const fmt = (v) => (v === null || v === undefined ? '-' : v === Infinity ? 'inf' : v.toFixed(2));
const jsonNum = (v) => (v === Infinity ? 'inf' : v === null ? null : Math.round(v * 100) / 100);

function main() {
  const a = parseArgs(process.argv.slice(2));
  const ours = listFrames(a.ours);
  const node = listFrames(a.node);
  const nodeResults = existsSync(join(a.node, 'results.json')) ? JSON.parse(readFileSync(join(a.node, 'results.json'), 'utf8')) : null;
  const oursResults = existsSync(join(a.ours, 'results.json')) ? JSON.parse(readFileSync(join(a.ours, 'results.json'), 'utf8')) : null;
  const nodeRec = new Map((nodeResults?.dweets ?? []).map((r) => [r.id, r]));
  const oursRec = new Map((oursResults?.dweets ?? []).map((r) => [r.id, r]));
  // The dweets ours was asked to run (its results.json), else every dweet the Node side has.
  const ids = (oursResults ? [...oursRec.keys()] : [...new Set([...node.keys(), ...nodeRec.keys()])]).sort((p, q) => q - p);

  const rows = [];
  const missing = [];
  for (const id of ids) {
    const nf = node.get(id) ?? new Map();
    const of = ours.get(id) ?? new Map();
    const common = [...nf.keys()].filter((f) => of.has(f)).sort((p, q) => p - q);
    const rec = nodeRec.get(id);
    if (common.length === 0) {
      if (nf.size > 0) missing.push({ id, why: oursRec.get(id)?.error ?? 'no frames of ours', node_frames: [...nf.keys()] });
      continue;
    }
    const frames = common.map((f) => ({ frame: f, ...compareFiles(of.get(f), nf.get(f)) }));
    const worst = frames.reduce((w, f) => (f.psnr < w.psnr ? f : w));
    rows.push({
      id,
      psnr: worst.psnr,
      worst_frame: worst.frame,
      max_diff: worst.maxDiff ?? null,
      size: worst.size ?? null,
      uses_random: rec?.uses_random ?? null,
      node_status: rec?.status ?? null,
      node_error: rec?.error ?? null,
      ours_error: oursRec.get(id)?.error ?? null,
      frames: frames.map((f) => ({ frame: f.frame, psnr: jsonNum(f.psnr), max_diff: f.maxDiff ?? null, diff_share: f.diffShare === undefined ? null : Math.round(f.diffShare * 1e4) / 1e4, size: f.size ?? null })),
    });
  }
  const ps = rows.map((r) => r.psnr).sort((p, q) => p - q);
  const share = (db) => (ps.length ? Math.round((1000 * ps.filter((v) => v >= db).length) / ps.length) / 10 : null);
  const summary = {
    compared: rows.length,
    missing: missing.length,
    median_db: jsonNum(quantile(ps, 0.5)),
    p10_db: jsonNum(quantile(ps, 0.1)),
    share_ge_30: share(30),
    share_ge_40: share(40),
    identical: rows.filter((r) => r.psnr === Infinity).length,
    uses_random: rows.filter((r) => r.uses_random).length,
    uses_random_median_db: jsonNum(quantile(rows.filter((r) => r.uses_random).map((r) => r.psnr).sort((p, q) => p - q), 0.5)),
  };
  const worst = [...rows].sort((p, q) => p.psnr - q.psnr).slice(0, 10);

  console.log(`compared ${summary.compared} dweets (${summary.missing} with Node frames but none of ours), frames ${[...new Set(rows.flatMap((r) => r.frames.map((f) => f.frame)))].sort((p, q) => p - q).join(',')}`);
  console.log(`PSNR per dweet (its lowest frame): median ${fmt(quantile(ps, 0.5))} dB, 10th percentile ${fmt(quantile(ps, 0.1))} dB, >=30 dB ${summary.share_ge_30}%, >=40 dB ${summary.share_ge_40}%, identical ${summary.identical}`);
  console.log(`Math.random dweets: ${summary.uses_random} (median ${summary.uses_random_median_db ?? '-'} dB), included with the same seeded generator on both sides`);
  console.log('worst ten:');
  for (const r of worst) {
    const why = r.size ? `size ${r.size[0]} (ours) vs ${r.size[1]} (node)` : `max diff ${r.max_diff}`;
    const err = r.ours_error ?? r.node_error;
    console.log(`  ${String(r.id).padStart(6)}  ${fmt(r.psnr).padStart(6)} dB  frame ${r.worst_frame}  ${why}${r.uses_random ? '  [Math.random]' : ''}${err ? `  error: ${err.slice(0, 70)}` : ''}`);
  }
  for (const m of missing.slice(0, 10)) console.log(`  missing ${m.id}: ${String(m.why).slice(0, 100)}`);
  const out = { summary, worst: worst.map((r) => r.id), missing, dweets: rows.map((r) => ({ ...r, psnr: jsonNum(r.psnr) })) };
  const jsonPath = a.json ?? join(a.ours, 'compare.json');
  writeFileSync(jsonPath, JSON.stringify(out, null, 1) + '\n');
  console.log(`summary: ${jsonPath}`);
  let fail = false;
  if (a.minMedian !== null && !(quantile(ps, 0.5) >= a.minMedian)) {
    console.log(`FAIL: median ${fmt(quantile(ps, 0.5))} dB is below --min-median ${a.minMedian}`);
    fail = true;
  }
  if (a.minShare30 !== null && !(summary.share_ge_30 >= a.minShare30)) {
    console.log(`FAIL: ${summary.share_ge_30}% at >=30 dB is below --min-share30 ${a.minShare30}`);
    fail = true;
  }
  process.exit(fail ? 1 : 0);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  try {
    main();
  } catch (e) {
    console.error(`compare: ${e.message}`);
    process.exit(2);
  }
}
