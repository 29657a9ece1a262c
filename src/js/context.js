// The 2D context `x` and the canvas `c`, as the browser shapes them: methods on prototypes,
// properties as getters and setters, so `with(x)` finds them all. Evaluated once per engine as
// a function of the native table `N` (src/js/native.rs) and the helpers `H` (src/js/support.js);
// returns `{ c, x }`. Every argument is converted as WebIDL does (numbers with `+v`, strings with
// `String(v)`) before it reaches Rust, and too few arguments throw Chrome's TypeError.
(function (N, H) {
  "use strict";
  var def = Object.defineProperty;
  var need = H.need, missing = H.missing, domError = H.domError;
  var ctxName = "CanvasRenderingContext2D";

  function CanvasRenderingContext2D() {
    throw new TypeError("Illegal constructor");
  }
  function HTMLCanvasElement() {
    throw new TypeError("Illegal constructor");
  }
  var P = CanvasRenderingContext2D.prototype;
  var CP = HTMLCanvasElement.prototype;
  var X = Object.create(P);
  var C = Object.create(CP);

  function method(proto, name, f) {
    def(proto, name, { value: f, writable: true, enumerable: true, configurable: true });
  }
  function accessor(proto, name, get, set) {
    def(proto, name, { get: get, set: set, enumerable: true, configurable: true });
  }
  function own(o) {
    if (o !== X) throw new TypeError("Illegal invocation");
  }

  // --- drawing -----------------------------------------------------------------------------
  method(P, "fillRect", function fillRect(a, b, w, h) {
    own(this); need(arguments, 4, "fillRect", ctxName);
    N.fillRect(+a, +b, +w, +h);
  });
  method(P, "clearRect", function clearRect(a, b, w, h) {
    own(this); need(arguments, 4, "clearRect", ctxName);
    N.clearRect(+a, +b, +w, +h);
  });
  method(P, "strokeRect", function strokeRect(a, b, w, h) {
    own(this); need(arguments, 4, "strokeRect", ctxName);
    N.strokeRect(+a, +b, +w, +h);
  });
  method(P, "beginPath", function beginPath() { own(this); N.beginPath(); });
  method(P, "closePath", function closePath() { own(this); N.closePath(); });
  method(P, "moveTo", function moveTo(a, b) {
    own(this); need(arguments, 2, "moveTo", ctxName);
    N.moveTo(+a, +b);
  });
  method(P, "lineTo", function lineTo(a, b) {
    own(this); need(arguments, 2, "lineTo", ctxName);
    N.lineTo(+a, +b);
  });
  method(P, "rect", function rect(a, b, w, h) {
    own(this); need(arguments, 4, "rect", ctxName);
    N.rect(+a, +b, +w, +h);
  });
  method(P, "arc", function arc(a, b, r, a0, a1, ccw) {
    own(this); need(arguments, 5, "arc", ctxName);
    a = +a; b = +b; r = +r; a0 = +a0; a1 = +a1;
    if (isFinite(a) && isFinite(b) && isFinite(r) && isFinite(a0) && isFinite(a1) && r < 0)
      throw domError("IndexSizeError", "Failed to execute 'arc' on '" + ctxName +
        "': The radius provided (" + r + ") is negative.");
    N.arc(a, b, r, a0, a1, !!ccw);
  });
  method(P, "ellipse", function ellipse(a, b, rx, ry, rot, a0, a1, ccw) {
    own(this); need(arguments, 7, "ellipse", ctxName);
    a = +a; b = +b; rx = +rx; ry = +ry; rot = +rot; a0 = +a0; a1 = +a1;
    if ([a, b, rx, ry, rot, a0, a1].every(isFinite) && (rx < 0 || ry < 0))
      throw domError("IndexSizeError", "Failed to execute 'ellipse' on '" + ctxName +
        "': The " + (rx < 0 ? "major-axis" : "minor-axis") + " radius provided (" +
        (rx < 0 ? rx : ry) + ") is negative.");
    N.ellipse(a, b, rx, ry, rot, a0, a1, ccw ? 1 : 0);
  });
  function fillRule(v, name) {
    if (v === undefined) return "nonzero";
    v = String(v);
    if (v !== "nonzero" && v !== "evenodd")
      throw new TypeError("Failed to execute '" + name + "' on '" + ctxName + "': The provided value '" +
        v + "' is not a valid enum value of type CanvasFillRule.");
    return v;
  }
  // fill, clip and isPointInPath take an optional Path2D first (src/js/path2d.js).
  method(P, "fill", function fill(a, b) {
    // fill() and fill(undefined): what the general path below gives, without its calls.
    if (a === undefined && b === undefined && this === X) return N.fill("nonzero");
    own(this);
    var ops = H.pathOps(a);
    if (ops) N.fillPath(ops, fillRule(b, "fill"));
    else N.fill(fillRule(a, "fill"));
  });
  method(P, "stroke", function stroke(path) {
    if (path === undefined && this === X) return N.stroke();
    own(this);
    if (path === undefined) return N.stroke();
    var ops = H.pathOps(path);
    if (!ops)
      throw new TypeError("Failed to execute 'stroke' on '" + ctxName + "': parameter 1 is not of type 'Path2D'.");
    N.strokePath(ops);
  });
  method(P, "clip", function clip(a, b) {
    own(this);
    var ops = H.pathOps(a);
    if (ops) N.clipPath(ops, fillRule(b, "clip"));
    else N.clip(fillRule(a, "clip"));
  });
  method(P, "isPointInPath", function isPointInPath(a, b, c, d) {
    own(this);
    var ops = H.pathOps(a);
    if (ops) {
      need(arguments, 3, "isPointInPath", ctxName);
      return N.isPointInPath2d(ops, +b, +c, fillRule(d, "isPointInPath"));
    }
    need(arguments, 2, "isPointInPath", ctxName);
    return N.isPointInPath(+a, +b, fillRule(c, "isPointInPath"));
  });
  H.installPath(P, ctxName, own, function (self, v) { N.pathOps(v); },
    ["quadraticCurveTo", "bezierCurveTo", "arcTo", "roundRect"]);

  // --- state and transforms ------------------------------------------------------------------
  method(P, "save", function save() { own(this); N.save(); });
  method(P, "restore", function restore() { own(this); N.restore(); });
  method(P, "reset", function reset() { own(this); N.setWidth(N.width()); });
  method(P, "translate", function translate(a, b) {
    own(this); need(arguments, 2, "translate", ctxName);
    N.translate(+a, +b);
  });
  method(P, "scale", function scale(a, b) {
    own(this); need(arguments, 2, "scale", ctxName);
    N.scale(+a, +b);
  });
  method(P, "rotate", function rotate(a) {
    own(this); need(arguments, 1, "rotate", ctxName);
    N.rotate(+a);
  });
  method(P, "transform", function transform(a, b, c, d, e, f) {
    own(this); need(arguments, 6, "transform", ctxName);
    N.transform(+a, +b, +c, +d, +e, +f);
  });
  method(P, "setTransform", function setTransform(a, b, c, d, e, f) {
    own(this);
    if (arguments.length === 0) return N.resetTransform();
    if (arguments.length === 1) {
      // setTransform(DOMMatrix2DInit): a matrix or a dictionary of a..f / m11..m42.
      var m = DOMMatrix.fromMatrix(a);
      return N.setTransform(m.a, m.b, m.c, m.d, m.e, m.f);
    }
    if (arguments.length < 6) missing("x.setTransform(DOMMatrix)");
    N.setTransform(+a, +b, +c, +d, +e, +f);
  });
  method(P, "resetTransform", function resetTransform() { own(this); N.resetTransform(); });
  method(P, "isContextLost", function isContextLost() { own(this); return false; });
  // Line dashes (src/canvas/dash.rs): the list is a sequence<unrestricted double>; Rust
  // ignores it when an entry is negative or non-finite. getLineDash returns a new array.
  method(P, "getLineDash", function getLineDash() { own(this); return N.getLineDash(); });
  method(P, "setLineDash", function setLineDash(v) {
    own(this); need(arguments, 1, "setLineDash", ctxName);
    if (v === null || typeof v !== "object" || typeof v[Symbol.iterator] !== "function")
      throw new TypeError("Failed to execute 'setLineDash' on '" + ctxName +
        "': The provided value cannot be converted to a sequence.");
    N.setLineDash(Array.from(v, function (e) { return +e; }));
  });
  accessor(P, "lineDashOffset", function () { return N.getNum("lineDashOffset"); },
    function (v) { N.setLineDashOffset(+v); });

  // --- images --------------------------------------------------------------------------------
  method(P, "drawImage", function drawImage(img, a, b, cc, d, e, f, g, h) {
    own(this); need(arguments, 3, "drawImage", ctxName);
    if (img !== C) {
      if (img !== null && typeof img === "object" && !(img instanceof H.ImageData))
        missing("x.drawImage(image other than c)");
      throw new TypeError("Failed to execute 'drawImage' on '" + ctxName +
        "': The provided value is not of type '(CSSImageValue or HTMLCanvasElement or HTMLImageElement or " +
        "HTMLVideoElement or ImageBitmap or OffscreenCanvas or SVGImageElement or VideoFrame)'.");
    }
    var n = arguments.length;
    if (n === 3) N.drawImage3(+a, +b);
    else if (n === 5) N.drawImage5(+a, +b, +cc, +d);
    else if (n === 9) N.drawImage9(+a, +b, +cc, +d, +e, +f, +g, +h);
    else throw new TypeError("Failed to execute 'drawImage' on '" + ctxName +
      "': Valid arities are: [3, 5, 9], but " + n + " arguments provided.");
  });
  method(P, "createImageData", function createImageData(a, b) {
    own(this); need(arguments, 1, "createImageData", ctxName);
    if (a instanceof H.ImageData) return new H.ImageData(a.width, a.height);
    need(arguments, 2, "createImageData", ctxName);
    var w = Math.abs(+a | 0), h = Math.abs(+b | 0);
    if (w === 0) throw domError("IndexSizeError", "Failed to execute 'createImageData' on '" + ctxName + "': The source width is 0.");
    if (h === 0) throw domError("IndexSizeError", "Failed to execute 'createImageData' on '" + ctxName + "': The source height is 0.");
    return new H.ImageData(w, h);
  });
  method(P, "getImageData", function getImageData(sx, sy, sw, sh) {
    own(this); need(arguments, 4, "getImageData", ctxName);
    sx = +sx; sy = +sy; sw = +sw; sh = +sh;
    var w = Math.abs(sw | 0), h = Math.abs(sh | 0);
    if (w === 0) throw domError("IndexSizeError", "Failed to execute 'getImageData' on '" + ctxName + "': The source width is 0.");
    if (h === 0) throw domError("IndexSizeError", "Failed to execute 'getImageData' on '" + ctxName + "': The source height is 0.");
    // Chrome's limit and message for a buffer it cannot make. The buffer is made here, in the
    // engine's heap, so that it counts against the dweet's memory budget.
    var oom = "Failed to execute 'getImageData' on '" + ctxName + "': Out of memory at ImageData creation";
    if (w * h > 268435456 || w * h * 4 + 65536 > N.memoryLeft()) throw new RangeError(oom);
    var data = new Uint8ClampedArray(w * h * 4);
    N.getImageData(data, sx, sy, sw, sh);
    return H.wrapImageData(data, w, h);
  });
  method(P, "putImageData", function putImageData(d, dx, dy) {
    own(this); need(arguments, 3, "putImageData", ctxName);
    if (!(d instanceof H.ImageData) || !(d.data instanceof Uint8ClampedArray) ||
        typeof d.width !== "number" || typeof d.height !== "number")
      throw new TypeError("Failed to execute 'putImageData' on '" + ctxName + "': parameter 1 is not of type 'ImageData'.");
    if (arguments.length > 3) missing("x.putImageData(dirty rectangle)");
    N.putImageData(d.data, d.width, d.height, +dx, +dy);
  });

  // --- properties ----------------------------------------------------------------------------
  accessor(P, "canvas", function () { return C; }, undefined);
  accessor(P, "fillStyle", function () { return N.getStr("fillStyle"); },
    function (v) { N.setFillStyle(H.styleString(v, "fillStyle")); });
  accessor(P, "strokeStyle", function () { return N.getStr("strokeStyle"); },
    function (v) { N.setStrokeStyle(H.styleString(v, "strokeStyle")); });
  accessor(P, "globalAlpha", function () { return N.getNum("globalAlpha"); },
    function (v) { N.setGlobalAlpha(+v); });
  accessor(P, "globalCompositeOperation", function () { return N.getStr("globalCompositeOperation"); },
    function (v) { N.setComposite(H.text(v)); });
  accessor(P, "lineWidth", function () { return N.getNum("lineWidth"); },
    function (v) { N.setLineWidth(+v); });
  accessor(P, "lineCap", function () { return N.getStr("lineCap"); },
    function (v) { N.setLineCap(H.text(v)); });
  accessor(P, "lineJoin", function () { return N.getStr("lineJoin"); },
    function (v) { N.setLineJoin(H.text(v)); });
  accessor(P, "miterLimit", function () { return N.getNum("miterLimit"); },
    function (v) { N.setMiterLimit(+v); });
  accessor(P, "imageSmoothingEnabled", function () { return N.getNum("imageSmoothingEnabled") !== 0; },
    function (v) { N.setSmoothing(!!v); });

  // --- text (src/canvas/text.rs) --------------------------------------------------------------
  accessor(P, "font", function () { return N.getStr("font"); }, function (v) { N.setFont(H.text(v)); });
  accessor(P, "textAlign", function () { return N.getStr("textAlign"); },
    function (v) { N.setTextAlign(H.text(v)); });
  accessor(P, "textBaseline", function () { return N.getStr("textBaseline"); },
    function (v) { N.setTextBaseline(H.text(v)); });
  function TextMetrics() { throw new TypeError("Illegal constructor"); }
  var metricNames = ["width", "actualBoundingBoxLeft", "actualBoundingBoxRight",
    "actualBoundingBoxAscent", "actualBoundingBoxDescent", "fontBoundingBoxAscent",
    "fontBoundingBoxDescent"];
  method(P, "fillText", function fillText(s, a, b, m) {
    own(this); need(arguments, 3, "fillText", ctxName);
    N.fillText(H.text(s), +a, +b, arguments.length > 3 ? +m : NaN);
  });
  method(P, "strokeText", function strokeText(s, a, b, m) {
    own(this); need(arguments, 3, "strokeText", ctxName);
    N.strokeText(H.text(s), +a, +b, arguments.length > 3 ? +m : NaN);
  });
  method(P, "measureText", function measureText(s) {
    own(this); need(arguments, 1, "measureText", ctxName);
    var v = N.measureText(H.text(s)), m = Object.create(TextMetrics.prototype);
    metricNames.forEach(function (k, i) { def(m, k, { value: v[i], enumerable: true }); });
    return m;
  });

  // --- shadows and filter (src/canvas/shadow.rs, filter.rs) -------------------------------------
  accessor(P, "shadowColor", function () { return N.getStr("shadowColor"); },
    function (v) { N.setShadowColor(H.styleString(v, "shadowColor")); });
  accessor(P, "shadowBlur", function () { return N.getNum("shadowBlur"); },
    function (v) { N.setShadowBlur(+v); });
  accessor(P, "shadowOffsetX", function () { return N.getNum("shadowOffsetX"); },
    function (v) { N.setShadowOffsetX(+v); });
  accessor(P, "shadowOffsetY", function () { return N.getNum("shadowOffsetY"); },
    function (v) { N.setShadowOffsetY(+v); });
  accessor(P, "filter", function () { return N.getStr("filter"); },
    function (v) { N.setFilter(H.text(v)); });

  // Properties the Rust context does not have yet: reading gives the browser's default;
  // setting another value records the missing API and throws (see H.missing).
  var unbound = {
    direction: "inherit", imageSmoothingQuality: "low", letterSpacing: "0px",
    wordSpacing: "0px", fontKerning: "auto", fontStretch: "normal", fontVariantCaps: "normal",
    textRendering: "auto",
  };
  Object.keys(unbound).forEach(function (k) {
    var d = unbound[k];
    accessor(P, k, function () { return d; }, function (v) {
      var same = typeof d === "number" ? +v === d : String(v) === d;
      if (!same) missing("x." + k);
    });
  });
  ["createLinearGradient", "createRadialGradient", "createConicGradient", "createPattern",
    "isPointInStroke", "getTransform", "drawFocusIfNeeded", "getContextAttributes"].forEach(function (k) {
    method(P, k, function () { missing("x." + k); });
  });

  // --- the canvas element c ------------------------------------------------------------------
  accessor(CP, "width", function () { return N.width(); }, function (v) { N.setWidth(+v); });
  accessor(CP, "height", function () { return N.height(); }, function (v) { N.setHeight(+v); });
  var style = H.makeStyle(N);
  accessor(CP, "style", function () { return style.proxy; }, function (v) { style.setText(H.text(v)); });
  method(CP, "getContext", function getContext(type) {
    need(arguments, 1, "getContext", "HTMLCanvasElement");
    return String(type) === "2d" ? X : null;
  });
  ["toDataURL", "toBlob", "getBoundingClientRect", "requestFullscreen", "requestPointerLock",
    "captureStream", "transferControlToOffscreen", "appendChild", "remove"].forEach(function (k) {
    method(CP, k, function () { missing("c." + k); });
  });
  H.events.install(CP, C);
  ["onclick", "onmousemove", "onmousedown", "onmouseup", "onpointermove", "onpointerdown",
    "onpointerup", "ondblclick", "onwheel", "onkeydown", "onkeyup", "ontouchstart", "ontouchmove",
    "ontouchend"].forEach(function (k) { C[k] = null; });

  // The hot methods as native functions (src/js/fast.rs): the same checks, conversions and
  // errors as the wrappers above, which stay as the reference, without a wrapper's cost.
  N.setOwner(X);
  ["arc", "fillRect", "clearRect", "strokeRect", "rect", "moveTo", "lineTo", "translate", "scale",
    "rotate", "beginPath", "closePath"].forEach(function (k) {
    var f = N["fast_" + k];
    if (typeof f === "function") method(P, k, f);
  });

  return { c: C, x: X, CanvasRenderingContext2D: CanvasRenderingContext2D, HTMLCanvasElement: HTMLCanvasElement };
})
