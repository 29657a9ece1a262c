// A dwitter-faithful runner for Node: runs a dweet's JavaScript on a real Skia canvas
// (@napi-rs/canvas) the way dwitter.net's dweet page runs it, and hands back the bitmaps.
//
// What the site does (lionleaf/dwitter, dwitter/templates/dweet/dweet.html; summarised in the
// project's dwitter-runtime notes), and how it is reproduced here:
// - `c` is a 1920x1080 canvas and `x = c.getContext("2d")`. Assigning c.width/c.height, even the
//   same value, clears the bitmap and resets the context state: @napi-rs/canvas does this itself,
//   with the browser's WebIDL conversion (0.5 -> 0, -1 -> 300, 2^32+5 -> 5); selftest.mjs checks it.
// - `S`, `C`, `T` are Math.sin/cos/tan; `R` is the site's function, character for character in
//   effect: `a = a === undefined ? 1 : a; "rgba("+(r|0)+","+(g|0)+","+(b|0)+","+a+")"`.
// - `u` is the dweet compiled as `new Function("t", code)` in sloppy mode, in its own realm whose
//   global is an ordinary object (a `vm` context made with DONT_CONTEXTIFY, not a contextified
//   proxy), so implicit globals (`i=0` without `var`) are plain properties that persist across
//   frames, as on `window`, cost what they cost in a browser, and never leak into another dweet.
//   `u` is also a global, so `u.foo` persists.
// - The clock is the site's loop body, run on the dweet's globals:
//   `time = frame/FPS; if (time*FPS | 0 == frame-1) time += 0.000001; frame++; u(time)`.
//   By JS precedence that is `t = n/60 + (n > 0 ? 1e-6 : 0)` on call n, with `frame == n+1` inside
//   u, unless the dweet assigns `frame` itself, which moves the site's clock too.
// - The canvas is never cleared between frames. An exception thrown by u is recorded and u goes on
//   being called next frame. A code error at load time makes every frame throw it.
// - A frame running longer than the site's ~4.1 s limit pauses the dweet: later frames draw nothing.
// - `c.style` accepts `.filter`, `.background` and assignment of a whole CSS string; it only styles
//   the element on the site, never the bitmap, so here it is a plain record.
// - drawImage(c, ...) of the canvas onto itself draws a snapshot of the source, as in the browser
//   (@napi-rs/canvas does this; selftest.mjs checks it).
// Math.random can be seeded (option `seed`) for reproducible runs of dweets that use it.

import vm from 'node:vm';
import { createCanvas } from '@napi-rs/canvas';

/** vm's flag for a context whose global is an ordinary object (Node 20.18+ / 22.8+). */
const DONT_CONTEXTIFY = vm.constants?.DONT_CONTEXTIFY;
if (DONT_CONTEXTIFY === undefined) {
  throw new Error(
    `tests/harness/skia/harness.mjs needs vm.constants.DONT_CONTEXTIFY (Node 20.18+ or 22.8+); this is Node ${process.version}`,
  );
}

/** The site's frame rate. */
export const FPS = 60;
/** The site's frame time limit (loopbuster), in milliseconds. */
export const FRAME_TIMEOUT_MS = 4100;

/** `t` for call n, exactly as the site computes it (the precedence bug included). */
export function siteTime(n) {
  const frame = n; // the site's counter before its `frame++`
  let time = frame / FPS;
  // The site's line as written; `==` binds tighter than `|`: (time*FPS) | (0 == frame-1).
  if ((time * FPS) | (0 == frame - 1)) time += 0.000001;
  return time;
}

/** mulberry32: a small seeded PRNG returning floats in [0, 1), like Math.random. */
export function seededRandom(seed) {
  let a = seed >>> 0;
  return function random() {
    a = (a + 0x6d2b79f5) >>> 0;
    let r = Math.imul(a ^ (a >>> 15), 1 | a);
    r = (r + Math.imul(r ^ (r >>> 7), 61 | r)) ^ r;
    return ((r ^ (r >>> 14)) >>> 0) / 4294967296;
  };
}

/** The text the site would show for a thrown value: `Name: message` for errors (from any realm). */
function errorText(e) {
  if (e !== null && typeof e === 'object' && typeof e.message === 'string') return `${e.name}: ${e.message}`;
  return String(e);
}

/** A stand-in for the canvas element's CSSStyleDeclaration: records what the dweet sets. */
function makeStyle(cssText = '') {
  return { cssText: String(cssText), filter: '', background: '' };
}

/** Gives canvas `c` a `style` that behaves like an element's: a string assigns cssText. */
function attachStyle(c) {
  let style = makeStyle();
  Object.defineProperty(c, 'style', {
    configurable: true,
    enumerable: true,
    get: () => style,
    set: (v) => {
      style = makeStyle(v);
    },
  });
}

/**
 * A dweet loaded into a fresh dwitter-like global scope. Call `step()` once per frame; read the
 * bitmap with `pixels()`.
 */
export class DweetRunner {
  /**
   * @param {string} code the dweet's body (the text of u(t))
   * @param {object} [opts]
   * @param {number|null} [opts.seed] seed Math.random with mulberry32 (null: Node's own)
   * @param {number} [opts.timeoutMs] per-frame time limit; past it the dweet pauses, as on the site
   */
  constructor(code, opts = {}) {
    this.code = code;
    this.timeoutMs = opts.timeoutMs ?? FRAME_TIMEOUT_MS;
    this.n = 0;
    this.paused = false;
    this.lastError = null;
    const c = createCanvas(1920, 1080);
    c.width = 1920;
    c.height = 1080;
    attachStyle(c);
    const x = c.getContext('2d');
    this.canvas = c;
    // The dweet's realm has an ordinary global object (DONT_CONTEXTIFY): its implicit globals are
    // plain properties of it, as on the site's `window`. A contextified vm global would route every
    // global read and write through interceptors on a proxy, which made the photon dweet take
    // ~8.3 s a frame there (~0.28 s here, as in a plain Node realm) and trip the frame limit.
    const g = vm.createContext(DONT_CONTEXTIFY, { name: 'dweet' });
    Object.assign(g, { c, x, time: 0, frame: 0 });
    this.global = g;
    // S, C, T, R and u are made inside the context, so they belong to its realm, like the site's.
    vm.runInContext(
      'var S = Math.sin, C = Math.cos, T = Math.tan;' +
        'function R(r,g,b,a) { a = a === undefined ? 1 : a;' +
        ' return "rgba("+(r|0)+","+(g|0)+","+(b|0)+","+a+")"; }' +
        'var window = globalThis, self = globalThis, FPS = 60;',
      this.global,
    );
    if (opts.seed !== undefined && opts.seed !== null) {
      g.Math.random = seededRandom(opts.seed);
    }
    try {
      // As the site: the body goes into a sloppy function of t, compiled in the dweet's realm.
      this.global.u = vm.compileFunction(code, ['t'], { parsingContext: this.global });
      this.loadError = null;
    } catch (e) {
      this.loadError = e;
      this.global.u = () => {
        throw e;
      };
    }
    // The site's loop body, run in the dweet's realm on its globals: a dweet that changes
    // `frame` (some reset it) moves the clock on the site, and so it does here.
    this.callU = new vm.Script(
      'time = frame/FPS; if (time * FPS | 0 == frame - 1) { time += 0.000001; } frame++; u(time);',
      { filename: 'dweet-frame' },
    );
  }

  /** Runs the next frame (call n = this.n). Returns the error it threw, or null. */
  step() {
    const n = this.n++;
    if (this.paused) return this.lastError;
    const g = this.global;
    try {
      this.callU.runInContext(g, { timeout: this.timeoutMs });
      this.lastError = null;
    } catch (e) {
      if (e && e.code === 'ERR_SCRIPT_EXECUTION_TIMEOUT') {
        this.paused = true;
        this.lastError = 'Frame timed out, paused dweet.';
      } else {
        this.lastError = errorText(e);
      }
    }
    return this.lastError;
  }

  /** The canvas's size now. */
  size() {
    return { width: this.canvas.width, height: this.canvas.height };
  }

  /** A copy of the bitmap as premultiplied RGBA bytes (what Skia stores), with its size. */
  pixels() {
    const { width, height } = this.size();
    const data = width * height > 0 ? new Uint8Array(this.canvas.data()) : new Uint8Array(0);
    return { width, height, data, premultiplied: true, style: { ...this.canvas.style } };
  }
}

/**
 * Runs `code` from frame 0 through the largest of `frames`, calling u once per frame, and returns
 * one record per asked frame: { frame, width, height, data (premultiplied RGBA), error, style }.
 * `error` is the last frame's exception message (or null).
 */
export function renderDweet(code, frames, opts = {}) {
  const wanted = [...new Set(frames)].sort((a, b) => a - b);
  const out = [];
  if (wanted.length === 0) return out;
  const r = new DweetRunner(code, opts);
  const errors = [];
  for (const f of wanted) {
    while (r.n <= f) {
      const e = r.step();
      if (e && errors.length < 5 && !errors.includes(e)) errors.push(e);
    }
    out.push({ frame: f, ...r.pixels(), error: r.lastError, errors: [...errors] });
  }
  return out;
}

/** Straight (un-premultiplied) RGBA from premultiplied, rounding like Skia's unpremul. */
export function unpremultiply(premul) {
  const out = new Uint8Array(premul.length);
  for (let i = 0; i < premul.length; i += 4) {
    const a = premul[i + 3];
    out[i + 3] = a;
    if (a === 0) continue;
    for (let k = 0; k < 3; k++) out[i + k] = Math.min(255, Math.round((premul[i + k] * 255) / a));
  }
  return out;
}
