// Runs dweets/photon.js in headless Chromium on the site's page (site.js) for FRAMES frames and
// prints what the Rust port must reproduce under the chromium profile: every map cell with its
// count (the keys the dweet stores on `u`), the step state (`a`, `b`, `z` as f64 bits) and the
// canvas after each frame in LIST as straight RGBA (hex).
//
// Usage: node tests/harness/browser/photon_check.mjs FRAMES [LIST=last]
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, Server, dweetPage, launchChromium } from './browsers.mjs';

const frames = +(process.argv[2] || 3);
const list = new Set((process.argv[3] || String(frames - 1)).split(',').map(Number));
const code = readFileSync(join(ROOT, 'dweets', 'photon.js'), 'utf8');
const b = await launchChromium();
const srv = await new Server().start();
const got = new Map();
srv.route('/d', () => ({ type: 'text/html; charset=utf-8', body: dweetPage(code, 0) }));
srv.route('/frame/*', (q, body) => {
  got.set(Number(q.url.split('/').pop()), body);
  return { body: 'ok' };
});
try {
  const p = await (await b.newContext()).newPage();
  await p.goto(srv.url('/d'));
  const out = { browser: `chromium ${b.version()}`, frames, canvas: {} };
  for (let n = 0; n < frames; n++) {
    const e = await p.evaluate(() => window.__dweetStep());
    if (e !== null) throw new Error(`frame ${n}: ${e}`);
    if (list.has(n)) {
      const r = await p.evaluate((url) => window.__dweetFrame(url), `/frame/${n}`);
      out.canvas[n] = { width: r.w, height: r.h, rgba: got.get(n).toString('hex') };
    }
  }
  Object.assign(out, await p.evaluate(() => {
    const bits = (v) => {
      const d = new DataView(new ArrayBuffer(8));
      d.setFloat64(0, v);
      return d.getBigUint64(0).toString(16).padStart(16, '0');
    };
    const cells = [];
    for (const k of Object.keys(window.u)) {
      const q = k.split(',');
      if (q.length === 3) cells.push([+q[0], +q[1], +q[2], window.u[k]]);
    }
    cells.sort((p, q) => p[0] - q[0] || p[1] - q[1] || p[2] - q[2]);
    return { cells, state: [window.a, window.b, window.z].map(bits), style: window.c.style.cssText };
  }));
  process.stdout.write(JSON.stringify(out));
} finally {
  await b.close();
  srv.close();
}
