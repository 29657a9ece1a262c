// The corpus runner: one real dweet, run in Node on a real Skia canvas (@napi-rs/canvas) the way
// dwitter.net's dweet page runs it (lionleaf/dwitter, dwitter/templates/dweet/dweet.html;
// /work/shared/dwitter-runtime.md), frame by frame, recording what a corpus survey needs: the
// first error and its frame, the time limit, time per frame, whether Math.random was called,
// and (optionally) which context members were used.
//
// How each site behaviour is reproduced:
// - A realm of its own whose global is an ordinary object (vm DONT_CONTEXTIFY, as tests/harness/skia's
//   harness): implicit globals are plain properties, persist across frames, and never leak into
//   another dweet. `window`, `self`, `top`, `parent` and `frames` are that global, as in the
//   site's iframe (where `parent` is the dwitter page; see `browserStandIns` for what else).
// - `c` is a 1920x1080 canvas (c.width=1920; c.height=1080 as the page does), `x` its 2D context,
//   `S`/`C`/`T` the realm's Math.sin/cos/tan, `R` the site's function text, `time`, `frame` and
//   `FPS` the page's globals. Assigning c.width/c.height clears the bitmap and resets the context
//   state: @napi-rs/canvas does that itself, with the browser's number conversion (selftest.mjs).
// - `u` is made as the page's `newCode(code)` makes it (dweet.html at lionleaf/dwitter master,
//   which calls `newCode(src)` with the dweet's code on load): `eval("function u(t) {\n" + code
//   + "\n}")`, a direct sloppy eval inside a function at global scope, whose result becomes the
//   global `u`. So `u` inside the body is that function's local binding: a dweet that reassigns
//   `u` (`for(u=0;...)`) keeps running, as the page's own comment says (its older form,
//   `u = new Function("t", src)`, broke them: "u is not a function" from the second frame).
//   Code after a `}` of the dweet's own runs once at load, before the first frame (the
//   `...}{init}` idiom), and the parameter `code` is visible to the dweet, as on the site. This
//   is the form src/js/driver.js uses. When the code does not compile, the site's fallback
//   (newCode's catch) applies: `u` becomes a function that throws that error, every frame.
// - Math.random is seeded by evaluating src/js/prelude.js, the same file the Rust engine runs, in
//   the dweet's realm and calling it with the seed before the first frame.
// - Each frame runs the page's loop body in the realm:
//   `time = frame/FPS; if (time*FPS | 0 == frame-1) time += 0.000001; frame++; u(time)`,
//   which gives t = n/60 + (n > 0 ? 1e-6 : 0) on call n and frame == n+1 inside u.
// - An exception is caught per frame (the site shows it and goes on calling u). A frame past
//   4.1 s is interrupted (vm `timeout`) and the dweet is paused with the site's message; what the
//   stopped frame drew stays, as with the site's loopbuster.
// - `c.style` takes properties and a whole string (`c.style='filter:invert(1'`) and never touches
//   the bitmap (on the site it styles the element only).

import vm from 'node:vm';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const here = dirname(fileURLToPath(import.meta.url));
/** The repository root. */
export const ROOT = join(here, '..', '..', '..');

/** The site's frame rate. */
export const FPS = 60;
/** The site's frame time limit (loopbuster), in milliseconds. */
export const FRAME_TIMEOUT_MS = 4100;
/** What the site shows when a frame runs past the limit. */
export const TIMEOUT_MESSAGE = 'Frame timed out, paused dweet.';

const DONT_CONTEXTIFY = vm.constants?.DONT_CONTEXTIFY;
if (DONT_CONTEXTIFY === undefined) {
  throw new Error(`tests/harness/corpus needs vm.constants.DONT_CONTEXTIFY (Node 20.18+ or 22.8+); this is Node ${process.version}`);
}

/**
 * The npm packages, installed once for tests/harness/skia (same pinned versions: @napi-rs/canvas 1.2.1,
 * pngjs 7.0.0) and resolved from there, so the two harnesses share one install.
 */
function loadCanvas() {
  const req = createRequire(join(ROOT, 'tests', 'harness', 'skia', 'package.json'));
  try {
    return req('@napi-rs/canvas');
  } catch (e) {
    throw new Error(
      `@napi-rs/canvas is not installed: run tests/harness/corpus/run.sh, or (cd tests/harness/skia && npm install --no-package-lock) (${e.message})`,
    );
  }
}
const canvasLib = loadCanvas();
export const { createCanvas } = canvasLib;

/** The text of src/js/prelude.js: `(function(seed){ ... Math.random = ... })`. */
export const PRELUDE_JS = readFileSync(join(ROOT, 'src', 'js', 'prelude.js'), 'utf8');

/** The page's globals and helpers, evaluated in the dweet's realm so they belong to it. */
const PAGE_GLOBALS =
  'var S = Math.sin, C = Math.cos, T = Math.tan;' +
  'function R(r,g,b,a) {\n  a = a === undefined ? 1 : a;\n  return "rgba("+(r|0)+","+(g|0)+","+(b|0)+","+a+")";\n}' +
  'var time = 0, frame = 0, FPS = 60;';

/**
 * The page's `newCode`, evaluated in the dweet's realm (the same text as src/js/driver.js's):
 * called with the code, it returns the new `u`.
 */
const NEW_CODE = '(function (code) {\n  eval("function u(t) {\\n" + code + "\\n}");\n  return u;\n})';

/** The page's loop body, run in the dweet's realm on its globals (a dweet that sets frame moves it). */
const LOOP_BODY = new vm.Script(
  'time = frame/FPS; if (time * FPS | 0 == frame - 1) { time += 0.000001; } frame++; u(time);',
  { filename: 'dweet-loop' },
);

/** What the site shows for a thrown value: String(e), guarded against a throwing toString. */
export function errorString(e) {
  try {
    return String(e);
  } catch {
    try {
      return Object.prototype.toString.call(e);
    } catch {
      return 'uncaught exception';
    }
  }
}

/** A stand-in for an element's CSSStyleDeclaration: a record; a string assigns cssText. */
function attachStyle(el) {
  let style = { cssText: '' };
  Object.defineProperty(el, 'style', {
    configurable: true,
    enumerable: true,
    get: () => style,
    set: (v) => {
      style = { cssText: String(v) };
    },
  });
  return el;
}

/**
 * The few browser globals of the site's iframe that corpus dweets reach for, beyond the page's
 * own. Everything else a browser has (AudioContext, speechSynthesis, location, ...) is absent and
 * gives a ReferenceError, which the survey reports as the dweet's error.
 * - `window`, `self`, `top`, `parent`, `frames`: the global (on the site `parent`/`top` are the
 *   dwitter page, cross-origin; no dweet can use them for more than a reference).
 * - `document`: `body` (style, innerHTML, appendChild), `createElement('canvas')` (a new Skia
 *   canvas with a style), `getElementById('c')`/`querySelector('#c'|'canvas')` giving `c`.
 * - `innerWidth`/`innerHeight` and `screen`: a 1920x1080 fullscreen view.
 * - `Path2D`, `ImageData`, `Image`, `DOMMatrix`, `DOMPoint`, `DOMRect` from @napi-rs/canvas
 *   (DOMMatrix converting a sequence's items to numbers, as the browser does); `console` as a no-op.
 * Event handlers (`onclick=`, `c.onmousemove=`) are plain properties and never fire (no input).
 */
function browserStandIns(g, c) {
  const elementStub = (tag) => attachStyle({ tagName: String(tag).toUpperCase(), innerHTML: '', appendChild: (n) => n, removeChild: (n) => n, setAttribute() {} });
  const body = elementStub('body');
  const document = {
    body,
    documentElement: elementStub('html'),
    createElement: (tag) => {
      if (String(tag).toLowerCase() === 'canvas') return attachStyle(createCanvas(300, 150));
      return elementStub(tag);
    },
    getElementById: (id) => (id === 'c' ? c : null),
    querySelector: (s) => (s === '#c' || s === 'canvas' ? c : null),
  };
  // The browser's DOMMatrix takes any sequence of numbers, converting each (ToNumber: strings
  // too); @napi-rs/canvas's throws "Expected number" for a string, so sequences are converted here.
  class DOMMatrix extends canvasLib.DOMMatrix {
    constructor(init) {
      const seq = init !== null && typeof init === 'object' && typeof init[Symbol.iterator] === 'function';
      super(seq ? Array.from(init, (v) => Number(v)) : init);
    }
  }
  const noop = () => {};
  Object.assign(g, {
    window: g,
    self: g,
    top: g,
    parent: g,
    frames: g,
    document,
    innerWidth: 1920,
    innerHeight: 1080,
    screen: { width: 1920, height: 1080, availWidth: 1920, availHeight: 1080 },
    Path2D: canvasLib.Path2D,
    ImageData: canvasLib.ImageData,
    Image: canvasLib.Image,
    DOMMatrix,
    DOMPoint: canvasLib.DOMPoint,
    DOMRect: canvasLib.DOMRect,
    console: { log: noop, warn: noop, error: noop, info: noop, debug: noop },
  });
}

/**
 * Records which members of context `x` a dweet uses, by shadowing each prototype member with an
 * own one on `x` that notes its name and forwards (same names, same order, same enumerability, so
 * `for(k in x)` and `with(x)` see what they saw). It adds a little to every call, so it is off by
 * default and timings are taken without it.
 */
function recordApis(x, used) {
  const proto = Object.getPrototypeOf(x);
  for (const name of Object.getOwnPropertyNames(proto)) {
    if (name === 'constructor') continue;
    const d = Object.getOwnPropertyDescriptor(proto, name);
    if (typeof d.value === 'function') {
      const f = d.value;
      Object.defineProperty(x, name, {
        configurable: true,
        enumerable: d.enumerable,
        writable: true,
        value: function (...args) {
          used.add(name);
          return f.apply(this === x || this === undefined ? x : this, args);
        },
      });
    } else if (d.get || d.set) {
      Object.defineProperty(x, name, {
        configurable: true,
        enumerable: d.enumerable,
        get: () => (used.add(name), d.get?.call(x)),
        set: (v) => (used.add(name), d.set?.call(x, v)),
      });
    }
  }
}

/**
 * One dweet loaded into a fresh dwitter-like realm. `step()` runs the next frame; `pixels()`
 * reads the bitmap back.
 */
export class CorpusRunner {
  /**
   * @param {string} code the dweet's body, exactly as posted
   * @param {object} [opts]
   * @param {number} [opts.seed=0] the seed given to prelude.js's Math.random
   * @param {number} [opts.timeoutMs=4100] the per-frame time limit
   * @param {boolean} [opts.apis=false] record the context members the dweet uses
   */
  constructor(code, opts = {}) {
    this.code = code;
    this.timeoutMs = opts.timeoutMs ?? FRAME_TIMEOUT_MS;
    this.n = 0;
    this.paused = false;
    this.lastError = null;
    this.firstError = null;
    this.firstErrorFrame = null;
    this.errorFrames = 0;
    this.randomCalls = 0;
    this.apis = opts.apis ? new Set() : null;

    const c = createCanvas(1920, 1080);
    c.width = 1920;
    c.height = 1080;
    attachStyle(c);
    const x = c.getContext('2d');
    if (this.apis) recordApis(x, this.apis);
    this.canvas = c;
    const g = vm.createContext(DONT_CONTEXTIFY, { name: 'dweet' });
    this.global = g;
    browserStandIns(g, c);
    g.c = c;
    g.x = x;
    vm.runInContext(PAGE_GLOBALS, g);

    // The seeded Math.random, from the very file the Rust engine evaluates; then a counting
    // wrapper (in the realm) so the survey can say whether the dweet drew random numbers.
    vm.runInContext(PRELUDE_JS, g, { filename: 'prelude.js' })(opts.seed ?? 0);
    const count = () => {
      this.randomCalls++;
    };
    vm.runInContext('(function (r, count) { Math.random = function random() { count(); return r(); }; })', g)(
      g.Math.random,
      count,
    );

    try {
      // The page's newCode(code) in the dweet's realm: the eval declares u (and runs any code
      // after a `}` of the dweet's own, once, before the first frame); it becomes the global u.
      const newCode = vm.runInContext(NEW_CODE, g, { filename: 'dweet-page' });
      g.__dweetNewCode = newCode;
      g.__dweetCode = code;
      try {
        vm.runInContext('u = __dweetNewCode(__dweetCode)', g, { filename: 'dweet-page', timeout: this.timeoutMs });
      } finally {
        delete g.__dweetNewCode;
        delete g.__dweetCode;
      }
      this.loadError = null;
    } catch (e) {
      // Code that does not compile: the site's fallback (newCode's catch) makes u throw that
      // error on every frame. (On a first page load the whole script fails and nothing is drawn.)
      this.loadError = e;
      g.u = vm.runInContext('(function (e) { return function u(t) { throw e; }; })', g)(e);
    }
  }

  /** Runs the next frame (call n = this.n). Returns the error text it gave, or null. */
  step() {
    const n = this.n++;
    if (this.paused) return this.lastError;
    try {
      LOOP_BODY.runInContext(this.global, { timeout: this.timeoutMs });
      this.lastError = null;
    } catch (e) {
      if (e && e.code === 'ERR_SCRIPT_EXECUTION_TIMEOUT') {
        this.paused = true;
        this.lastError = TIMEOUT_MESSAGE;
      } else {
        this.lastError = errorString(e);
        this.errorFrames++;
      }
      if (this.firstError === null) {
        this.firstError = this.lastError;
        this.firstErrorFrame = n;
      }
    }
    return this.lastError;
  }

  /** The canvas's size now. */
  size() {
    return { width: this.canvas.width, height: this.canvas.height };
  }

  /** The bitmap as premultiplied RGBA (what Skia stores), or null for an empty canvas. */
  premultiplied() {
    const { width, height } = this.size();
    if (width * height === 0) return null;
    return { width, height, data: new Uint8Array(this.canvas.data()) };
  }
}

/**
 * Straight RGBA from premultiplied, with tiny-skia's own formula (its PNG encoder, which
 * `dweet capture --raw` uses: `(p as f64 / (a/255) + 0.5) as u8`), so both sides write raw frames
 * the same way, and premultiplying again gives back the stored bytes exactly.
 */
export function unpremultiply(premul) {
  const out = new Uint8Array(premul.length);
  for (let i = 0; i < premul.length; i += 4) {
    const a = premul[i + 3];
    out[i + 3] = a;
    if (a === 0) continue;
    if (a === 255) {
      out[i] = premul[i];
      out[i + 1] = premul[i + 1];
      out[i + 2] = premul[i + 2];
      continue;
    }
    const af = a / 255;
    for (let k = 0; k < 3; k++) out[i + k] = Math.min(255, Math.floor(premul[i + k] / af + 0.5));
  }
  return out;
}
