// drawImage of the canvas onto itself in headless Chromium, for tests/browser/draw_image.rs:
// each case (a JavaScript body run with `c` and `x` on a 64x64 canvas) is run in a fresh
// canvas and its pixels printed as JSON [[r, g, b, a, ...], ...] (getImageData: straight RGBA).
//
//   node tests/harness/browser/draw_image.mjs CODE...
import { launchChromium } from './browsers.mjs';

const cases = process.argv.slice(2);
const browser = await launchChromium();
try {
  const page = await browser.newPage();
  await page.setContent('<body></body>');
  const out = await page.evaluate((cases) => cases.map((code) => {
    const c = document.createElement('canvas');
    c.width = c.height = 64;
    const x = c.getContext('2d', { willReadFrequently: true });
    new Function('c', 'x', code)(c, x);
    return Array.from(x.getImageData(0, 0, 64, 64).data);
  }), cases);
  process.stdout.write(JSON.stringify(out));
} finally {
  await browser.close();
}
