// Path2D and the path-building methods it shares with the context (the CanvasPath mixin).
// Evaluated once per engine as a function of the native table `N` and the helpers `H`
// (support.js), after support.js and before context.js; it installs the global `Path2D` and
// adds to `H`: `Path2D`, `pathOps(p)` (the path's flat op list, or undefined for a non-path)
// and `installPath(proto, iface, check, emit, names)`, which context.js uses for its curves.
//
// A Path2D is kept as a flat list of numbers: op codes and their arguments, as
// src/canvas/path2d.rs (`op`) reads them. Arguments are converted as WebIDL does and checked
// (negative radii throw Chrome's errors) when the method is called; Rust ignores non-finite
// ones when the list is replayed at fill/stroke/clip time.
(function (N, H) {
  "use strict";
  var def = Object.defineProperty;
  var need = H.need, domError = H.domError;
  var MOVE = 0, LINE = 1, CLOSE = 2, QUAD = 3, CUBIC = 4, ARC_TO = 5, RECT = 6, ARC = 7,
    ELLIPSE = 8, ROUND_RECT = 9, ADD_PATH = 10;
  var opsOf = new WeakMap();

  function nums(args, n) {
    var v = new Array(n);
    for (var i = 0; i < n; i++) v[i] = +args[i];
    return v;
  }
  function fails(iface, name, text) {
    return "Failed to execute '" + name + "' on '" + iface + "': " + text;
  }

  // roundRect's radii: a number or DOMPointInit, or a list of one to four of them. Returns
  // the flat [n, rx0, ry0, ...] or null when a value is non-finite (the call is ignored).
  function radiiOf(v, iface) {
    var list;
    if (v === undefined) list = [0];
    else if (v !== null && typeof v === "object" && typeof v[Symbol.iterator] === "function") list = Array.from(v);
    else list = [v];
    var out = [list.length];
    var ok = true;
    if (list.length < 1 || list.length > 4)
      throw new RangeError(fails(iface, "roundRect", list.length +
        " radii provided. Between one and four radii are necessary."));
    list.forEach(function (r) {
      if (!ok) return;
      if (r !== null && typeof r === "object") {
        var rx = r.x === undefined ? 0 : +r.x, ry = r.y === undefined ? 0 : +r.y;
        if (!isFinite(rx) || !isFinite(ry)) { ok = false; return; }
        if (rx < 0) throw new RangeError(fails(iface, "roundRect", "X-radius value " + rx + " is negative."));
        if (ry < 0) throw new RangeError(fails(iface, "roundRect", "Y-radius value " + ry + " is negative."));
        out.push(rx, ry);
      } else {
        var a = +r;
        if (!isFinite(a)) { ok = false; return; }
        if (a < 0) throw new RangeError(fails(iface, "roundRect", "Radius value " + a + " is negative."));
        out.push(a, a);
      }
    });
    return ok ? out : null;
  }

  // The CanvasPath methods, for an interface named `iface`: each converts and checks its
  // arguments, then calls emit(self, [op, args...]).
  function pathMethods(iface, check, emit) {
    return {
      closePath: function closePath() { check(this); emit(this, [CLOSE]); },
      moveTo: function moveTo(a, b) {
        check(this); need(arguments, 2, "moveTo", iface);
        emit(this, [MOVE, +a, +b]);
      },
      lineTo: function lineTo(a, b) {
        check(this); need(arguments, 2, "lineTo", iface);
        emit(this, [LINE, +a, +b]);
      },
      quadraticCurveTo: function quadraticCurveTo(a, b, c, d) {
        check(this); need(arguments, 4, "quadraticCurveTo", iface);
        emit(this, [QUAD].concat(nums(arguments, 4)));
      },
      bezierCurveTo: function bezierCurveTo(a, b, c, d, e, f) {
        check(this); need(arguments, 6, "bezierCurveTo", iface);
        emit(this, [CUBIC].concat(nums(arguments, 6)));
      },
      arcTo: function arcTo(a, b, c, d, r) {
        check(this); need(arguments, 5, "arcTo", iface);
        var v = nums(arguments, 5);
        if (v.every(isFinite) && v[4] < 0)
          throw domError("IndexSizeError", fails(iface, "arcTo", "The radius provided (" + v[4] + ") is negative."));
        emit(this, [ARC_TO].concat(v));
      },
      rect: function rect(a, b, w, h) {
        check(this); need(arguments, 4, "rect", iface);
        emit(this, [RECT].concat(nums(arguments, 4)));
      },
      roundRect: function roundRect(a, b, w, h, radii) {
        check(this); need(arguments, 4, "roundRect", iface);
        var v = nums(arguments, 4);
        if (!v.every(isFinite)) return; // before the radii are looked at, as the spec says
        var r = radiiOf(radii, iface);
        if (r === null) return;
        emit(this, [ROUND_RECT].concat(v, r));
      },
      arc: function arc(a, b, r, a0, a1, ccw) {
        check(this); need(arguments, 5, "arc", iface);
        var v = nums(arguments, 5);
        if (v.every(isFinite) && v[2] < 0)
          throw domError("IndexSizeError", fails(iface, "arc", "The radius provided (" + v[2] + ") is negative."));
        emit(this, [ARC].concat(v, [ccw ? 1 : 0]));
      },
      ellipse: function ellipse(a, b, rx, ry, rot, a0, a1, ccw) {
        check(this); need(arguments, 7, "ellipse", iface);
        var v = nums(arguments, 7);
        if (v.every(isFinite) && (v[2] < 0 || v[3] < 0))
          throw domError("IndexSizeError", fails(iface, "ellipse", "The " +
            (v[2] < 0 ? "major-axis" : "minor-axis") + " radius provided (" + (v[2] < 0 ? v[2] : v[3]) +
            ") is negative."));
        emit(this, [ELLIPSE].concat(v, [ccw ? 1 : 0]));
      },
    };
  }
  function installPath(proto, iface, check, emit, names) {
    var all = pathMethods(iface, check, emit);
    names.forEach(function (k) {
      def(proto, k, { value: all[k], writable: true, enumerable: true, configurable: true });
    });
  }

  function Path2D(arg) {
    if (!new.target)
      throw new TypeError("Failed to construct 'Path2D': Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    var ops;
    if (arg === undefined) ops = [];
    else if (opsOf.has(arg)) ops = opsOf.get(arg).slice();
    else ops = N.svgOps(H.text(arg));
    opsOf.set(this, ops);
  }
  function own(p) {
    if (!opsOf.has(p)) throw new TypeError("Illegal invocation");
  }
  function push(p, v) {
    var o = opsOf.get(p);
    for (var i = 0; i < v.length; i++) o.push(v[i]);
  }
  installPath(Path2D.prototype, "Path2D", own, push, ["closePath", "moveTo", "lineTo",
    "quadraticCurveTo", "bezierCurveTo", "arcTo", "rect", "roundRect", "arc", "ellipse"]);
  def(Path2D.prototype, "addPath", {
    value: function addPath(path, m) {
      own(this); need(arguments, 1, "addPath", "Path2D");
      if (!opsOf.has(path))
        throw new TypeError("Failed to execute 'addPath' on 'Path2D': parameter 1 is not of type 'Path2D'.");
      var k = [1, 0, 0, 1, 0, 0];
      if (m !== undefined && m !== null) {
        if (typeof m !== "object")
          throw new TypeError("Failed to execute 'addPath' on 'Path2D': The provided value is not of type 'DOMMatrix2DInit'.");
        var pick = function (a, b, d) { return m[a] !== undefined ? +m[a] : m[b] !== undefined ? +m[b] : d; };
        k = [pick("a", "m11", 1), pick("b", "m12", 0), pick("c", "m21", 0), pick("d", "m22", 1),
          pick("e", "m41", 0), pick("f", "m42", 0)];
        if (!k.every(isFinite)) return;
      }
      var other = opsOf.get(path);
      push(this, [ADD_PATH].concat(k, [other.length], other));
    }, writable: true, enumerable: true, configurable: true,
  });
  def(Path2D.prototype, Symbol.toStringTag, { value: "Path2D", configurable: true });
  globalThis.Path2D = Path2D;

  H.Path2D = Path2D;
  H.pathOps = function (p) { return p !== null && typeof p === "object" ? opsOf.get(p) : undefined; };
  H.installPath = installPath;
})
