// The dwitter.net dweet page, as a real browser page: what the harness serves to headless
// Chromium (and Firefox) to run one dweet the way the site does (shared/dwitter-runtime.md;
// lionleaf/dwitter dwitter/templates/dweet/dweet.html). The server (browsers.mjs) puts this
// script after `<canvas id=c>` with `__DWEET = {code, seed, prelude}` set before it.
//
// - `c` is the page's canvas, 1920x1080 (`c.width=1920; c.height=1080`), `x` its 2D context,
//   `S`/`C`/`T` the browser's own Math.sin/cos/tan, `R` the site's function text, `time`,
//   `frame` and `FPS` the page's globals: all plain globals of the window (top-level `var`).
// - Math.random is seeded with src/js/prelude.js (mulberry32), the file our engine runs, so
//   dweets that call it draw the same numbers on both sides.
// - `Date` and `performance.now()` run on the frame clock, as our engine's do (src/js/driver.js):
//   Date.now() is 2024-01-02 00:00 UTC plus 1000 t, and performance.now() is 1000 t. The site
//   leaves both on the visitor's wall clock, which no two runs share; the driver also sets the
//   page's time zone to UTC (corpus_run.mjs), our engine's.
// - `u` is made as the page's `newCode(code)` makes it: `eval("function u(t) {\n"+code+"\n}")`,
//   a direct sloppy eval inside a function, its `u` installed as the global `u`. Code that does
//   not compile: `u` throws its error every frame (the page's fallback).
// - One frame is the page's loop body: `time = frame/FPS; if (time*FPS|0 == frame-1)
//   time += 0.000001; frame++; u(time)`, so t = n/60 + (n>0 ? 1e-6 : 0) on call n. An exception
//   is caught per frame and u goes on being called. (The 4.1 s limit is the driver's: a frame
//   that runs longer is abandoned and the dweet recorded as timed out.)
// The driver calls `__dweetStep()` per frame and `__dweetFrame()` to read the canvas.
var c = document.querySelector("#c");
c.width = 1920;
c.height = 1080;
var S = Math.sin, C = Math.cos, T = Math.tan;
function R(r, g, b, a) {
  a = a === undefined ? 1 : a;
  return "rgba(" + (r | 0) + "," + (g | 0) + "," + (b | 0) + "," + a + ")";
}
var x = c.getContext("2d");
var time = 0, frame = 0, FPS = 60;
(function () {
  "use strict";
  var D = window.__DWEET;
  var canvas = c, ctx = x, def = Object.defineProperty;
  (0, eval)(D.prelude)(D.seed);
  var calls = 0, real = Math.random;
  Math.random = function random() { calls++; return real(); };
  var EPOCH = 1704153600000, RealDate = Date;
  var FrameDate = function Date(a, b, c, d, e, f, g) {
    var n = arguments.length, now = EPOCH + time * 1000;
    if (new.target === undefined) return String(new RealDate(now));
    var args = n === 0 ? [now] : Array.prototype.slice.call(arguments);
    return Reflect.construct(RealDate, args, new.target);
  };
  FrameDate.prototype = RealDate.prototype;
  def(RealDate.prototype, "constructor", { value: FrameDate, writable: true, configurable: true });
  FrameDate.now = function now() { return EPOCH + time * 1000; };
  FrameDate.UTC = RealDate.UTC;
  FrameDate.parse = RealDate.parse;
  window.Date = FrameDate;
  var realNow = performance.now.bind(performance); // the harness's own timings
  def(window, "__realNow", { value: realNow });
  def(performance, "now", { value: function now() { return time * 1000; }, configurable: true });
  var newCode = (0, eval)('(function (code) {\n  eval("function u(t) {\\n" + code + "\\n}");\n  return u;\n})');
  var loadError = null;
  try {
    window.u = newCode(D.code);
  } catch (e) {
    loadError = e;
    window.u = function (t) { throw e; };
  }
  var text = function (e) {
    try { return String(e); } catch (_) { try { return Object.prototype.toString.call(e); } catch (__) { return "uncaught exception"; } }
  };
  var loop = (0, eval)("(function () { time = frame/FPS; if (time * FPS | 0 == frame - 1) { time += 0.000001; } frame++; u(time); })");
  // One frame; returns null or String(e) of what it threw.
  def(window, "__dweetStep", { value: function () {
    try { loop(); return null; } catch (e) { return text(e); }
  } });
  // `n` frames in one go (no painting between them, as in one call from the driver); stops
  // after a frame over `limitMs`. Returns [{ms, error}] per frame run.
  def(window, "__dweetSteps", { value: function (n, limitMs) {
    var out = [];
    for (var i = 0; i < n; i++) {
      var t0 = realNow();
      var e = window.__dweetStep();
      var ms = realNow() - t0;
      out.push({ ms: ms, error: e });
      if (ms > limitMs) break;
    }
    return out;
  } });
  // The canvas now: {w, h, calls} and, unless empty, its straight RGBA bytes POSTed to `url`.
  def(window, "__dweetFrame", { value: function (url) {
    var w = canvas.width, h = canvas.height;
    if (w === 0 || h === 0) return Promise.resolve({ w: w, h: h, calls: calls });
    var d = ctx.getImageData(0, 0, w, h).data;
    // As a Blob: a typed-array body is copied into the DevTools protocol's request events for
    // the driver (about 1.5 s per 1920x1080 frame); a Blob body is not. Same bytes either way.
    return fetch(url, { method: "POST", body: new Blob([d]) }).then(function (r) {
      if (!r.ok) throw new Error("POST " + url + ": " + r.status);
      return { w: w, h: h, calls: calls };
    });
  } });
  def(window, "__dweetInfo", { value: function () {
    return { loadError: loadError === null ? null : text(loadError), calls: calls };
  } });
})();
