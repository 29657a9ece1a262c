// The photon dweet's frames, Chromium against ours: PSNR per frame (tests/skia's metrics, RGB over
// the page's white), from photon_check.mjs's JSON and `dweet capture photon --raw` PNGs.
//
// Usage: node tests/harness/browser/photon_check.mjs 31 0,1,3,30 > target/photon-chromium.json
//        dweet capture photon --frames 0,1,3,30 --raw --out target/photon-ours
//        node tests/harness/browser/photon_frames.mjs target/photon-chromium.json target/photon-ours
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { compareBitmaps, premultiply, readPng } from '../skia/metrics.mjs';

const [jsonPath, dir] = process.argv.slice(2);
if (!jsonPath || !dir) {
  console.error('usage: photon_frames.mjs CHROMIUM.json OURS_DIR');
  process.exit(2);
}
const js = JSON.parse(readFileSync(jsonPath, 'utf8'));
const files = readdirSync(dir);
console.log(`${js.browser} against ${dir}`);
console.log('| frame | PSNR | differing pixels |');
console.log('|---:|---:|---:|');
for (const [n, c] of Object.entries(js.canvas).sort((a, b) => a[0] - b[0])) {
  const f = files.find((x) => x.endsWith(`-${String(n).padStart(6, '0')}.png`) || x.endsWith(`-${String(n).padStart(6, '0')}-raw.png`));
  if (!f) {
    console.log(`| ${n} | (no frame of ours) | |`);
    continue;
  }
  const ours = readPng(join(dir, f));
  const theirs = Buffer.from(c.rgba, 'hex');
  if (ours.width !== c.width || ours.height !== c.height) {
    console.log(`| ${n} | size ${ours.width}x${ours.height} vs ${c.width}x${c.height} | |`);
    continue;
  }
  const r = compareBitmaps(c.width, c.height, premultiply(ours.data), premultiply(new Uint8Array(theirs)));
  console.log(`| ${n} | ${r.psnr === Infinity ? 'identical' : r.psnr.toFixed(1) + ' dB'} | ${r.diffPixels} of ${r.pixels} |`);
}
