// `hsl()` fill colours as headless Chromium's canvas stores them: prints JSON
// [[h, s, l, r, g, b], ...] for N seeded colours (default 2000), half of them random and half
// with their largest channel within a hair of a half step of 1/255, where the precision of the
// conversion decides the byte. tests/browser/colors.rs compares them with dweet's colour parser.
//
//   node tests/harness/browser/colors.mjs [N]
import { launchChromium } from './browsers.mjs';

const n = Number(process.argv[2] || 2000);
const browser = await launchChromium();
try {
  const page = await browser.newPage();
  await page.setContent('<canvas id=c width=1 height=1></canvas>');
  const out = await page.evaluate((n) => {
    let seed = 7;
    const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
    const x = document.getElementById('c').getContext('2d', { willReadFrequently: true });
    const rows = [];
    for (let i = 0; i < n; i++) {
      let h, s, l;
      if (i % 2) {
        h = rnd() * 720 - 180; s = rnd() * 100; l = rnd() * 100;
      } else {
        // Largest channel l·(1+s) = (k + 1/2)/255, nudged by up to 3e-8 of itself.
        s = 0.01 + rnd() * 0.99;
        const k = 1 + Math.floor(rnd() * 250) + 0.5;
        l = k / 255 / (1 + s);
        if (l > 0.5) { i--; continue; }
        l *= 1 + (rnd() < 0.5 ? -1 : 1) * rnd() * 3e-8;
        h = [0, 120, 240, rnd() * 360][Math.floor(rnd() * 4)];
        s *= 100; l *= 100;
      }
      x.clearRect(0, 0, 1, 1);
      x.fillStyle = `hsl(${h} ${s}% ${l}%)`;
      x.fillRect(0, 0, 1, 1);
      const d = x.getImageData(0, 0, 1, 1).data;
      rows.push([h, s, l, d[0], d[1], d[2]]);
    }
    return rows;
  }, n);
  process.stdout.write(JSON.stringify(out));
} finally {
  await browser.close();
}
