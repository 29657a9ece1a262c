// Canvas text against real Skia: runs each case of text/cases.json call for call in
// @napi-rs/canvas and in the Rust Context (`examples/text_calls.rs`), compares the bitmaps over
// white (PSNR, as compare.mjs does) and every measureText result, prints both tables and exits 1
// when a case is below `minPsnr` or a width differs by more than `maxWidthDiff` px.
//
// Usage: node text.mjs --bin PATH/TO/text_calls [--out DIR]

import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createCanvas } from '@napi-rs/canvas';
import { compareBitmaps, diffImage, encodePng, premultiply, readPng } from './metrics.mjs';
import { unpremultiply } from './harness.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const METRICS = [
  'width',
  'actualBoundingBoxLeft',
  'actualBoundingBoxRight',
  'actualBoundingBoxAscent',
  'actualBoundingBoxDescent',
  'fontBoundingBoxAscent',
  'fontBoundingBoxDescent',
];

function parseArgs(argv) {
  const a = { bin: null, out: join(here, 'out', 'text') };
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === '--bin') a.bin = argv[++i];
    else if (argv[i] === '--out') a.out = argv[++i];
    else throw new Error(`unknown argument ${argv[i]}`);
  }
  if (!a.bin) throw new Error('--bin PATH (the text_calls example) is required');
  return a;
}

/** Runs a case's calls on a Skia canvas; returns { data (premultiplied), measures }. */
export function runNode(kase) {
  const c = createCanvas(kase.width, kase.height);
  const x = c.getContext('2d');
  const measures = [];
  for (const [name, ...args] of kase.calls) {
    if (name === 'measure') {
      const m = x.measureText(args[0]);
      const r = { font: x.font, text: args[0] };
      for (const k of METRICS) r[k] = m[k];
      measures.push(r);
    } else if (typeof x[name] === 'function') x[name](...args);
    else x[name] = args[0];
  }
  const data = x.getImageData(0, 0, kase.width, kase.height).data;
  return { data: premultiply(data), measures };
}

/** The box of pixels at least half covered (alpha > 127), and the total coverage in pixels. */
export function inkBox(width, height, premul) {
  let [l, t, r, b, ink] = [Infinity, Infinity, -1, -1, 0];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const a = premul[(y * width + x) * 4 + 3];
      ink += a / 255;
      if (a > 127) [l, t, r, b] = [Math.min(l, x), Math.min(t, y), Math.max(r, x), Math.max(b, y)];
    }
  }
  return { l, t, r, b, ink };
}

function fmt(v) {
  return v === Infinity ? 'inf' : v.toFixed(2);
}

function table(rows) {
  const w = rows[0].map((_, k) => Math.max(...rows.map((r) => String(r[k]).length)));
  for (const r of rows) console.log(r.map((v, k) => String(v).padEnd(w[k])).join('  ').trimEnd());
}

function main() {
  const args = parseArgs(process.argv.slice(2));
  const spec = JSON.parse(readFileSync(join(here, 'text', 'cases.json'), 'utf8'));
  const rustDir = join(args.out, 'rust');
  const nodeDir = join(args.out, 'node');
  const diffDir = join(args.out, 'diff');
  for (const d of [rustDir, nodeDir, diffDir]) mkdirSync(d, { recursive: true });
  const rust = JSON.parse(execFileSync(args.bin, [join(here, 'text', 'cases.json'), rustDir], { encoding: 'utf8' }));
  const failures = [];
  const rows = [['text case', 'size', 'PSNR dB', 'max diff', '% px differing', 'ink box skia', 'ink box rust', 'ink rust/skia']];
  const mrows = [['font', 'text', ...METRICS.map((k) => `${k.replace('BoundingBox', 'BB')} skia/rust`)]];
  for (const kase of spec.cases) {
    const node = runNode(kase);
    const r = rust.find((e) => e.name === kase.name);
    const rp = readPng(join(rustDir, `${kase.name}.png`));
    const rpre = premultiply(rp.data);
    writeFileSync(join(nodeDir, `${kase.name}.png`), encodePng(kase.width, kase.height, unpremultiply(node.data)));
    const m = compareBitmaps(kase.width, kase.height, node.data, rpre);
    if (m.maxDiff > 0) writeFileSync(join(diffDir, `${kase.name}.png`), encodePng(kase.width, kase.height, diffImage(kase.width, kase.height, node.data, rpre)));
    if (kase.calls.some(([n]) => n !== 'measure' && /Text|Rect/.test(n))) {
      const [bn, br] = [inkBox(kase.width, kase.height, node.data), inkBox(kase.width, kase.height, rpre)];
      const box = (q) => `${q.l},${q.t}-${q.r},${q.b}`;
      rows.push([kase.name, `${kase.width}x${kase.height}`, fmt(m.psnr), m.maxDiff, ((100 * m.diffPixels) / m.pixels).toFixed(2), box(bn), box(br), (br.ink / bn.ink).toFixed(3)]);
      if (m.psnr < spec.minPsnr) failures.push(`${kase.name}: PSNR ${fmt(m.psnr)} dB is below ${spec.minPsnr} dB`);
      const off = Math.max(...['l', 't', 'r', 'b'].map((k) => Math.abs(bn[k] - br[k])));
      if (off > spec.maxInkBoxDiff) failures.push(`${kase.name}: ink box ${box(br)} is ${off} px from Skia's ${box(bn)}`);
    }
    node.measures.forEach((nm, k) => {
      const rm = r.measures[k];
      if (nm.font !== rm.font) failures.push(`${kase.name}: font serialises as ${JSON.stringify(rm.font)}, Skia ${JSON.stringify(nm.font)}`);
      const dw = Math.abs(nm.width - rm.width);
      if (!(dw <= spec.maxWidthDiff)) failures.push(`${kase.name}: width of ${JSON.stringify(nm.text)} in ${nm.font}: Rust ${rm.width}, Skia ${nm.width}`);
      mrows.push([nm.font, JSON.stringify(nm.text), ...METRICS.map((key) => `${+nm[key].toFixed(3)}/${+rm[key].toFixed(3)}`)]);
    });
  }
  console.log('Canvas text, Skia (@napi-rs/canvas) against the Rust Context, both over white:');
  table(rows);
  console.log('\nmeasureText, Skia/Rust (textAlign/textBaseline as set in the case):');
  table(mrows);
  console.log(`\nimages: ${args.out}/{node,rust,diff}`);
  if (failures.length) {
    console.log('\nFAILED:');
    for (const f of failures) console.log(`  ${f}`);
    process.exit(1);
  }
  console.log('\nall text comparisons passed');
}

main();
