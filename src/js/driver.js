// The page around a dweet, as dwitter.net's dweet.html sets it up: the globals `c`, `x`, `S`,
// `C`, `T`, `R`, `time`, `frame` (all plain writable globals), a few browser globals, stubs
// that name the browser APIs dweet lacks, and the three entry points Rust calls:
// `compile(code)`, `step(t, frame)` and `pointer(type, props)`. Evaluated once per engine as a
// function of `N`, `H` and the `{ c, x, ... }` from context.js; returns the entry points.
(function (N, H, B) {
  "use strict";
  var G = globalThis;
  var def = Object.defineProperty;

  G.c = B.c;
  G.x = B.x;
  // The math profile's bits (src/jsmath/profile.rs, bound in native.rs): ordinary writable
  // Math properties, as the builtins are, so dweets may reassign them. sqrt stays QuickJS's
  // (IEEE's, the same everywhere). `**` is QuickJS's own: the C library's pow with
  // ECMAScript's special cases, which is the chromium profile's pow on glibc.
  ["sin", "cos", "tan", "exp", "log", "atan", "asin", "acos", "sinh", "cosh", "tanh", "asinh",
    "acosh", "atanh", "cbrt", "log2", "log10", "expm1", "log1p"].forEach(function (k) {
    var f = N[k];
    var m = function (v) { return f(+v); };
    def(m, "name", { value: k, configurable: true });
    Math[k] = m;
  });
  Math.pow = function pow(a, b) { return N.pow(+a, +b); };
  Math.atan2 = function atan2(y, x) { return N.atan2(+y, +x); };
  Math.hypot = function hypot(a, b) {
    var n = arguments.length, v = new Array(n);
    for (var i = 0; i < n; i++) v[i] = +arguments[i];
    return N.hypot(v);
  };
  G.S = Math.sin;
  G.C = Math.cos;
  G.T = Math.tan;
  G.R = function R(r, g, b, a) {
    a = a === undefined ? 1 : a;
    return "rgba(" + (r | 0) + "," + (g | 0) + "," + (b | 0) + "," + a + ")";
  };
  G.time = 0;
  G.frame = 0;
  G.FPS = 60;
  G.window = G;
  G.self = G;
  G.parent = G;
  G.top = G;
  G.ImageData = H.ImageData;
  G.DOMException = H.DOMException;
  // For the native methods that throw a DOMException (src/js/fast.rs, DOM_ERROR_KEY).
  Object.defineProperty(G, "\u0000dweetDomError", { value: H.domError });
  G.CanvasRenderingContext2D = B.CanvasRenderingContext2D;
  G.HTMLCanvasElement = B.HTMLCanvasElement;
  var noop = function () {};
  G.console = { log: noop, info: noop, warn: noop, error: noop, debug: noop, clear: noop, table: noop };
  H.events.install(G);
  ["onclick", "onmousemove", "onmousedown", "onmouseup", "onpointermove", "onpointerdown",
    "onpointerup", "ondblclick", "onwheel", "onkeydown", "onkeyup"].forEach(function (k) { G[k] = null; });

  // Browser globals dweet lacks. Reading an object stub, or calling a function stub, records it
  // and throws MissingApiError; assigning the name makes it an ordinary global, as a dweet's
  // own variable of that name would be.
  function stubObject(name) {
    def(G, name, {
      get: function () { H.missing(name); },
      set: function (v) { def(G, name, { value: v, writable: true, enumerable: true, configurable: true }); },
      enumerable: false, configurable: true,
    });
  }
  function stubFunction(name) {
    G[name] = function () { H.missing(name); };
  }
  // The clock a dweet reads: `Date` and `performance.now()` run on the frame clock, not the
  // wall clock, so that reruns are byte-identical: Date.now() is a fixed epoch (2024-01-02
  // UTC, DATE_EPOCH_MS in src/js/mod.rs) plus 1000 t, and the local time zone is UTC. (The
  // site leaves both on the visitor's wall clock.)
  var EPOCH = 1704153600000, nowMs = 0;
  var RealDate = Date;
  var Dp = RealDate.prototype;
  function FrameDate(a, b, c, d, e, f, g) {
    var n = arguments.length;
    if (new.target === undefined) return Dp.toString.call(new RealDate(EPOCH + nowMs));
    var args = n === 0 ? [EPOCH + nowMs] : n === 1 ? [a] :
      [RealDate.UTC.apply(null, Array.prototype.slice.call(arguments))];
    return Reflect.construct(RealDate, args, new.target);
  }
  FrameDate.prototype = Dp;
  def(Dp, "constructor", { value: FrameDate, writable: true, configurable: true });
  FrameDate.now = function now() { return EPOCH + nowMs; };
  FrameDate.UTC = RealDate.UTC;
  FrameDate.parse = RealDate.parse;
  ["FullYear", "Month", "Date", "Day", "Hours", "Minutes", "Seconds", "Milliseconds"].forEach(function (k) {
    def(Dp, "get" + k, { value: Dp["getUTC" + k], writable: true, configurable: true });
    if (k !== "Day") def(Dp, "set" + k, { value: Dp["setUTC" + k], writable: true, configurable: true });
  });
  def(Dp, "getTimezoneOffset", { value: function getTimezoneOffset() { return 0; }, writable: true, configurable: true });
  var days = ["Sun", "Mon", "Tue", "Wed", "Thu", "Fri", "Sat"];
  var months = ["Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"];
  function pad(v, n) { v = String(v); while (v.length < n) v = "0" + v; return v; }
  function dateText(d) {
    return days[d.getUTCDay()] + " " + months[d.getUTCMonth()] + " " + pad(d.getUTCDate(), 2) + " " +
      (d.getUTCFullYear() < 0 ? "-" + pad(-d.getUTCFullYear(), 6) : pad(d.getUTCFullYear(), 4));
  }
  function timeText(d) {
    return pad(d.getUTCHours(), 2) + ":" + pad(d.getUTCMinutes(), 2) + ":" + pad(d.getUTCSeconds(), 2) +
      " GMT+0000 (Coordinated Universal Time)";
  }
  function valid(d, f) { return isNaN(d.getTime()) ? "Invalid Date" : f(d); }
  def(Dp, "toString", { value: function toString() { return valid(this, function (d) { return dateText(d) + " " + timeText(d); }); }, writable: true, configurable: true });
  def(Dp, "toDateString", { value: function toDateString() { return valid(this, dateText); }, writable: true, configurable: true });
  def(Dp, "toTimeString", { value: function toTimeString() { return valid(this, timeText); }, writable: true, configurable: true });
  G.Date = FrameDate;
  G.performance = {
    now: function now() { return nowMs; },
    timeOrigin: EPOCH,
  };

  ["document", "navigator", "location", "speechSynthesis", "localStorage",
    "screen", "history", "crypto"].forEach(stubObject);
  ["Image", "Audio", "OffscreenCanvas",
    "requestAnimationFrame", "cancelAnimationFrame", "setTimeout", "setInterval", "clearTimeout",
    "clearInterval", "fetch", "createImageBitmap", "Blob", "alert", "btoa", "atob", "FontFace",
    "SpeechSynthesisUtterance", "MediaRecorder", "WebSocket", "Worker", "XMLHttpRequest",
    "matchMedia", "getComputedStyle", "prompt", "confirm", "open"].forEach(stubFunction);

  // Web Audio without sound: `AudioContext` (and `webkitAudioContext`) make the nodes dweets
  // use (oscillator, gain, biquad filter, delay, stereo panner, analyser), which connect, start
  // and stop and take parameter values (stored as 32-bit floats, as an AudioParam does), but
  // play nothing. A dweet that plays a tone as it draws draws what it draws in the browser.
  // Other Web Audio methods are missing APIs.
  function AudioParam(v) { this.defaultValue = v; this._v = Math.fround(v); }
  def(AudioParam.prototype, "value", {
    get: function () { return this._v; },
    set: function (v) { this._v = Math.fround(+v); },
    configurable: true,
  });
  ["setValueAtTime", "linearRampToValueAtTime", "exponentialRampToValueAtTime", "setTargetAtTime",
    "setValueCurveAtTime", "cancelScheduledValues", "cancelAndHoldAtTime"].forEach(function (m) {
    AudioParam.prototype[m] = function () { return this; };
  });
  function audioNode(ctx, params, extra) {
    var n = {
      context: ctx, numberOfInputs: 1, numberOfOutputs: 1,
      connect: function (d) { return d; }, disconnect: function () {},
    };
    for (var k in params) n[k] = new AudioParam(params[k]);
    for (var e in extra) n[e] = extra[e];
    return n;
  }
  function sourceExtra(type) {
    var started = false;
    return {
      type: type, onended: null, stop: function () {},
      start: function () {
        if (started) {
          throw H.domError("InvalidStateError", "Failed to execute 'start' on 'AudioScheduledSourceNode': cannot call start more than once.");
        }
        started = true;
      },
    };
  }
  function AudioContext() {
    if (new.target === undefined) throw new TypeError("Failed to construct 'AudioContext': Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    var ctx = this;
    this.sampleRate = 48000;
    this.state = "running";
    this.destination = { context: ctx, maxChannelCount: 2, numberOfInputs: 1, numberOfOutputs: 0 };
    this.listener = {};
    def(this, "currentTime", { get: function () { return nowMs / 1000; }, enumerable: true });
  }
  var AC = AudioContext.prototype;
  AC.createOscillator = function () { return audioNode(this, { frequency: 440, detune: 0 }, sourceExtra("sine")); };
  AC.createGain = function () { return audioNode(this, { gain: 1 }, {}); };
  AC.createBiquadFilter = function () { return audioNode(this, { frequency: 350, detune: 0, Q: 1, gain: 0 }, { type: "lowpass" }); };
  AC.createDelay = function () { return audioNode(this, { delayTime: 0 }, {}); };
  AC.createStereoPanner = function () { return audioNode(this, { pan: 0 }, {}); };
  AC.createAnalyser = function () {
    return audioNode(this, {}, { fftSize: 2048, frequencyBinCount: 1024,
      getByteFrequencyData: function (a) { a.fill(0); }, getByteTimeDomainData: function (a) { a.fill(128); },
      getFloatFrequencyData: function (a) { a.fill(-Infinity); }, getFloatTimeDomainData: function (a) { a.fill(0); } });
  };
  ["resume", "suspend", "close"].forEach(function (m) {
    AC[m] = function () { return Promise.resolve(); };
  });
  ["createBuffer", "createBufferSource", "createScriptProcessor", "createConvolver",
    "createDynamicsCompressor", "createWaveShaper", "createPeriodicWave", "createMediaElementSource",
    "decodeAudioData"].forEach(function (m) {
    AC[m] = function () { H.missing("AudioContext." + m); };
  });
  G.AudioContext = G.webkitAudioContext = AudioContext;

  // The site's newCode(code): the body evaluated as `function u(t) {\ncode\n}` by a direct,
  // sloppy eval inside a function, and that function installed as the global `u`. So the name
  // `u` inside the body is the wrapper's local binding (the site's own comment: a dweet that
  // reassigns `u` reassigns the local, leaving window.u working), and the wrapper's parameter
  // `code` is visible to the dweet, as on the site. If it does not compile, `u` throws the
  // error on every call. Returns null or the error text.
  var newCode = (0, eval)('(function (code) {\n  eval("function u(t) {\\n" + code + "\\n}");\n  return u;\n})');
  function compile(code) {
    try {
      G.u = newCode(code);
      return null;
    } catch (e) {
      G.u = function (t) { throw e; };
      return H.describe(e)[1];
    }
  }

  // One frame: sets `frame` and `time` as the site's loop does, then calls the global `u`.
  // Returns null, or [kind, String(e)] for an exception ("missing" or "exception").
  function step(t, f) {
    G.frame = f;
    G.time = t;
    nowMs = t * 1000;
    try {
      if (typeof G.u !== "function") throw new TypeError("u is not a function");
      G.u(t);
      return null;
    } catch (e) {
      return H.describe(e);
    }
  }

  // A mouse event delivered to the canvas's handlers, then the window's. Returns null or the
  // first handler exception's text.
  function pointer(type, p) {
    var ev = {
      type: type, target: B.c, srcElement: B.c, bubbles: true, cancelable: true, isTrusted: true,
      clientX: p.x, clientY: p.y, x: p.x, y: p.y, pageX: p.x, pageY: p.y, offsetX: p.x, offsetY: p.y,
      layerX: p.x, layerY: p.y, screenX: p.x, screenY: p.y, movementX: p.dx, movementY: p.dy,
      button: p.button, buttons: p.buttons, which: p.button + 1, detail: type === "click" ? 1 : 0,
      pointerId: 1, pointerType: "mouse", isPrimary: true, timeStamp: p.time,
      altKey: false, ctrlKey: false, metaKey: false, shiftKey: false,
      preventDefault: function () {}, stopPropagation: function () {}, stopImmediatePropagation: function () {},
    };
    return H.events.dispatch([B.c, G], type, ev);
  }

  return { compile: compile, step: step, pointer: pointer };
})
