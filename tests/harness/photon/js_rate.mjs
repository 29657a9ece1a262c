// Times dweets/photon.js in Node at its own 8320 photons per call, as fast as Node runs it:
// prints u(t) calls per second (and photons per second) for each second of wall time, and the
// median, so `dweet converge` can say what the JavaScript reaches in five minutes.
//
// Usage: node tests/harness/photon/js_rate.mjs [SECONDS]   (default 20)
// The page is mocked as in map_check.mjs: c.width clears, fillRect does nothing.
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';

const here = path.dirname(fileURLToPath(import.meta.url));
const code = fs.readFileSync(path.join(here, '..', '..', '..', 'dweets', 'photon.js'), 'utf8');
const seconds = +(process.argv[2] || 20);

let width = 1920;
const c = { get width() { return width; }, set width(v) { width = v >>> 0; }, height: 1080, style: '' };
const x = { fillRect() {} };
const R = (r, g, b, a) => `rgba(${r | 0},${g | 0},${b | 0},${a === undefined ? 1 : a})`;
const u = new Function('c', 'x', 'S', 'C', 'T', 'R', `return function u(t){${code}}`)(c, x, Math.sin, Math.cos, Math.tan, R);

const start = process.hrtime.bigint();
const el = () => Number(process.hrtime.bigint() - start) / 1e9;
const perSecond = [];
let n = 0, mark = 1, atMark = 0;
while (el() < seconds) {
  u(n / 60 + (n > 0 ? 0.000001 : 0));
  n++;
  if (el() >= mark) { perSecond.push(n - atMark); atMark = n; mark++; }
}
const sorted = [...perSecond].sort((a, b) => a - b);
const median = sorted[sorted.length >> 1];
process.stdout.write(JSON.stringify({
  node: process.version, seconds: el(), calls: n, photons: n * 8320,
  calls_per_second: perSecond, median_calls_per_second: median,
  median_photons_per_second: median * 8320,
}) + '\n');
