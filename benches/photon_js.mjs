// Times dweets/photon.js in Node (V8) as dwitter.net runs it: u(t) for frames 0..N with the
// site's t (n/60 + 1e-6 after frame 0), the same photons as `dweet bench photon --model dweet
// --frames N` traces. Prints JSON: the median, mean and total ms per u(t) call.
//
// Usage: node benches/photon_js.mjs [FRAMES=30]
// The globals are the site's as far as this dweet uses them (as in tests/harness/photon/map_check.mjs):
// c.width (a setter that truncates and clears), c.style, x.fillRect (records v into a typed
// array, so the call and its argument are kept), S = Math.sin. `u` is the dweet function.
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';

const here = path.dirname(fileURLToPath(import.meta.url));
const code = fs.readFileSync(path.join(here, '..', 'dweets', 'photon.js'), 'utf8');
const frames = +(process.argv[2] || 30);

let width = 1920;
const heights = new Float64Array(8320);
const c = {
  get width() { return width; },
  set width(v) { width = v >>> 0; },
  height: 1080,
  style: '',
};
const x = { fillRect(X, Y, w, h) { heights[(Y << 7) + X] = h; } };
const R = (r, g, b, a) => `rgba(${r | 0},${g | 0},${b | 0},${a === undefined ? 1 : a})`;
const u = new Function('c', 'x', 'S', 'C', 'T', 'R', `return function u(t){${code}}`)(c, x, Math.sin, Math.cos, Math.tan, R);

const ms = [];
for (let n = 0; n < frames; n++) {
  const t = n / 60 + (n > 0 ? 0.000001 : 0);
  const t0 = process.hrtime.bigint();
  u(t);
  ms.push(Number(process.hrtime.bigint() - t0) / 1e6);
}
const sorted = [...ms].sort((a, b) => a - b);
const mid = sorted.length >> 1;
const median = sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
const total = ms.reduce((a, b) => a + b, 0);
let sum = 0;
for (const h of heights) if (Number.isFinite(h)) sum += h;
process.stdout.write(JSON.stringify({ frames, median_ms: median, mean_ms: total / frames, total_ms: total, node: process.version, checksum: sum }) + '\n');
