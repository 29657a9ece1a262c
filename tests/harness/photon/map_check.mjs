// Runs dweets/photon.js as dwitter.net would, for N frames, and prints what the Rust port must
// reproduce: every map cell with its count, the pixel heights of the last frame (as f64 bit
// patterns, NaN-free ones only), and the first arguments and results of S (Math.sin) as bits.
//
// Usage: node tests/harness/photon/map_check.mjs FRAMES [SIN_SAMPLES]
// The page's globals are mocked only as far as this dweet uses them: c.width (a setter that
// truncates as the IDL does and clears), c.style, x.fillRect (recording v), S. `u` is the
// dweet function itself, so the map lives on it exactly as on the site.
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';

const here = path.dirname(fileURLToPath(import.meta.url));
const code = fs.readFileSync(path.join(here, '..', '..', '..', 'dweets', 'photon.js'), 'utf8');
const frames = +(process.argv[2] || 3);
const sinSamples = +(process.argv[3] || 20000);

let width = 1920;
let heights = new Map();
const c = {
  get width() { return width; },
  set width(v) { width = v >>> 0; heights = new Map(); },
  height: 1080,
  style: '',
};
const x = { fillRect(X, Y, w, h) { heights.set(Y * 128 + X, h); } };
const sins = [];
const S = (v) => { const r = Math.sin(v); if (sins.length < sinSamples) sins.push([v, r]); return r; };
const R = (r, g, b, a) => `rgba(${r | 0},${g | 0},${b | 0},${a === undefined ? 1 : a})`;
const u = new Function('c', 'x', 'S', 'C', 'T', 'R', `return function u(t){${code}}`)(c, x, S, Math.cos, Math.tan, R);

for (let n = 0; n < frames; n++) u(n / 60 + (n > 0 ? 0.000001 : 0));

const bits = (v) => {
  const b = new DataView(new ArrayBuffer(8));
  b.setFloat64(0, v);
  return b.getBigUint64(0).toString(16).padStart(16, '0');
};
const cells = [];
for (const k of Object.keys(u)) {
  const p = k.split(',');
  if (p.length === 3) cells.push([+p[0], +p[1], +p[2], u[k]]);
}
cells.sort((a, b) => a[0] - b[0] || a[1] - b[1] || a[2] - b[2]);
const hs = [...heights.entries()].filter(([, h]) => Number.isFinite(h) && h !== 0)
  .sort((a, b) => a[0] - b[0]).map(([i, h]) => [i, bits(h)]);
process.stdout.write(JSON.stringify({
  frames, width, style: c.style,
  cells, heights: hs,
  sin: sins.map(([v, r]) => [bits(v), bits(r)]),
  state: [globalThis.a, globalThis.b, globalThis.z].map(bits),
}));
