// Image metrics for the Skia comparison: what a viewer sees is the canvas over the page's white
// background, so both bitmaps are composited over white before PSNR and channel differences are
// taken. A transparent pixel's colour is meaningless in straight RGBA and is never compared.

import { PNG } from 'pngjs';
import { readFileSync } from 'node:fs';

/** Decodes a PNG file to straight 8-bit RGBA: { width, height, data }. */
export function readPng(path) {
  const png = PNG.sync.read(readFileSync(path));
  return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
}

/**
 * Encodes straight 8-bit RGBA as PNG bytes. These are images to look at, so speed wins over size:
 * no row filter and the fastest deflate level (about 60 ms a 1920x1080 frame instead of 400).
 */
export function encodePng(width, height, data) {
  const png = new PNG({ width, height });
  png.data = Buffer.from(data.buffer, data.byteOffset, data.length);
  return PNG.sync.write(png, { deflateLevel: 1, filterType: 0 });
}

/**
 * Premultiplied RGBA from straight RGBA. For 8-bit values written by an unpremultiply that rounds
 * to nearest (tiny-skia's and Skia's), this gives back the stored premultiplied bytes exactly:
 * the rounding error of s = p*255/a is at most 0.5, and times a/255 it stays under 0.5.
 */
export function premultiply(straight) {
  const out = new Uint8Array(straight.length);
  for (let i = 0; i < straight.length; i += 4) {
    const a = straight[i + 3];
    out[i + 3] = a;
    for (let k = 0; k < 3; k++) out[i + k] = Math.round((straight[i + k] * a) / 255);
  }
  return out;
}

/** RGB over white from premultiplied RGBA: each channel is p + (255 - alpha), as the page shows it. */
export function overWhite(premul) {
  const n = premul.length / 4;
  const out = new Uint8Array(n * 3);
  for (let i = 0, j = 0; i < premul.length; i += 4, j += 3) {
    const w = 255 - premul[i + 3];
    out[j] = Math.min(255, premul[i] + w);
    out[j + 1] = Math.min(255, premul[i + 1] + w);
    out[j + 2] = Math.min(255, premul[i + 2] + w);
  }
  return out;
}

/**
 * Compares two premultiplied RGBA bitmaps of the same size. Returns { psnr (dB over RGB on white;
 * Infinity when equal), maxDiff (largest RGB channel difference on white), maxAlphaDiff,
 * diffPixels (pixels whose colour on white differs at all), pixels, worst: {x, y} }.
 */
export function compareBitmaps(width, height, premulA, premulB) {
  const a = overWhite(premulA);
  const b = overWhite(premulB);
  let se = 0;
  let maxDiff = 0;
  let maxAlphaDiff = 0;
  let diffPixels = 0;
  let worst = null;
  for (let p = 0; p < width * height; p++) {
    let pixelMax = 0;
    for (let k = 0; k < 3; k++) {
      const d = Math.abs(a[p * 3 + k] - b[p * 3 + k]);
      se += d * d;
      if (d > pixelMax) pixelMax = d;
    }
    if (pixelMax > 0) diffPixels++;
    if (pixelMax > maxDiff) {
      maxDiff = pixelMax;
      worst = { x: p % width, y: Math.floor(p / width) };
    }
    const da = Math.abs(premulA[p * 4 + 3] - premulB[p * 4 + 3]);
    if (da > maxAlphaDiff) maxAlphaDiff = da;
  }
  const n = width * height * 3;
  const mse = n > 0 ? se / n : 0;
  const psnr = mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse);
  return { psnr, maxDiff, maxAlphaDiff, diffPixels, pixels: width * height, worst };
}

/**
 * A picture of where two bitmaps differ on white: black where equal, the difference scaled up
 * (x8, capped) in red where not. Straight RGBA, opaque.
 */
export function diffImage(width, height, premulA, premulB) {
  const a = overWhite(premulA);
  const b = overWhite(premulB);
  const out = new Uint8Array(width * height * 4);
  for (let p = 0; p < width * height; p++) {
    let d = 0;
    for (let k = 0; k < 3; k++) d = Math.max(d, Math.abs(a[p * 3 + k] - b[p * 3 + k]));
    out[p * 4] = d === 0 ? 0 : Math.min(255, 64 + d * 8);
    out[p * 4 + 3] = 255;
  }
  return out;
}
