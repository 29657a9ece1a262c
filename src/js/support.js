// Helpers the bindings share: argument checks, Chrome's error messages, the named "missing API"
// error, `ImageData`, the canvas element's `style`, and mouse events. Evaluated once per engine
// as a function of the native table `N`; returns the helper object `H`.
(function (N) {
  "use strict";
  var def = Object.defineProperty;

  // An API dweet's runtime lacks: recorded by name (N.missing) and thrown as this error, so a
  // corpus run can tell "uses what we lack" from the dweet's own errors.
  class MissingApiError extends Error {
    constructor(api) {
      super(api + " is not supported by dweet yet (missing API)");
      this.api = api;
    }
  }
  def(MissingApiError.prototype, "name", { value: "MissingApiError", configurable: true, writable: true });
  function missing(api) {
    N.missing(api);
    throw new MissingApiError(api);
  }

  // Chrome's TypeError for a call with too few arguments.
  function need(args, n, method, iface) {
    if (args.length < n)
      throw new TypeError("Failed to execute '" + method + "' on '" + iface + "': " + n + " argument" +
        (n > 1 ? "s" : "") + " required, but only " + args.length + " present.");
  }

  // A DOMException-like error: String(e) is "IndexSizeError: ...", as in Chrome.
  class DOMException extends Error {
    constructor(message, name) {
      super(message === undefined ? "" : String(message));
      def(this, "name", { value: name === undefined ? "Error" : String(name), configurable: true, writable: true });
    }
  }
  function domError(name, message) {
    return new DOMException(message, name);
  }

  // A DOMString for Rust: String(v) with each lone surrogate replaced by U+FFFD, as a browser
  // draws it (Rust strings are UTF-8, which cannot hold a lone surrogate: dweet 319 draws
  // String.fromCharCode of any 16-bit number).
  function text(v) {
    return String(v).toWellFormed();
  }

  // fillStyle/strokeStyle take a DOMString (or a gradient/pattern, which we lack).
  function styleString(v) {
    if (typeof v === "symbol") throw new TypeError("Cannot convert a Symbol value to a string");
    return text(v);
  }

  // ImageData: width, height and a Uint8ClampedArray of straight RGBA.
  class ImageData {
    constructor(a, b, c) {
      var data, w, h;
      if (a instanceof Uint8ClampedArray) {
        if (arguments.length < 2) throw new TypeError("Failed to construct 'ImageData': 2 arguments required, but only 1 present.");
        data = a; w = b >>> 0;
        if (w === 0) throw domError("IndexSizeError", "Failed to construct 'ImageData': The source width is zero or not a number.");
        if (data.length === 0 || data.length % 4) throw domError("InvalidStateError", "Failed to construct 'ImageData': The input data length is not a multiple of 4.");
        if ((data.length / 4) % w) throw domError("IndexSizeError", "Failed to construct 'ImageData': The input data length is not a multiple of (4 * width).");
        h = c === undefined ? data.length / 4 / w : c >>> 0;
        if (h * w * 4 !== data.length) throw domError("IndexSizeError", "Failed to construct 'ImageData': The input data length is not equal to (4 * width * height).");
      } else {
        if (arguments.length < 2) throw new TypeError("Failed to construct 'ImageData': 2 arguments required, but only " + arguments.length + " present.");
        w = a >>> 0; h = b >>> 0;
        if (w === 0) throw domError("IndexSizeError", "Failed to construct 'ImageData': The source width is zero or not a number.");
        if (h === 0) throw domError("IndexSizeError", "Failed to construct 'ImageData': The source height is zero or not a number.");
        if (w * h > 268435456 || w * h * 4 + 65536 > N.memoryLeft())
          throw new RangeError("Failed to construct 'ImageData': Out of memory at ImageData creation");
        data = new Uint8ClampedArray(w * h * 4);
      }
      fix(this, data, w, h);
    }
  }
  function fix(o, data, w, h) {
    def(o, "width", { value: w, enumerable: true });
    def(o, "height", { value: h, enumerable: true });
    def(o, "data", { value: data, enumerable: true });
    def(o, "colorSpace", { value: "srgb", enumerable: true });
    return o;
  }
  function wrapImageData(data, w, h) {
    return fix(Object.create(ImageData.prototype), data, w, h);
  }

  // c.style: a CSSStyleDeclaration-like object. Properties are read back as assigned; the
  // ones the display applies (filter, background, background-color) reach Rust.
  function kebab(k) {
    if (/^webkit[A-Z]/.test(k)) k = "-" + k[0].toUpperCase() + k.slice(1);
    return k.replace(/[A-Z]/g, function (m) { return "-" + m.toLowerCase(); });
  }
  function makeStyle(N) {
    var values = Object.create(null);
    var target = {
      setProperty: function (k, v) { N.styleSet(text(k), text(v)); values[String(k)] = String(v); },
      getPropertyValue: function (k) { return values[String(k)] || ""; },
      removeProperty: function (k) { var v = values[String(k)] || ""; delete values[String(k)]; N.styleSet(text(k), ""); return v; },
    };
    function setText(css) {
      values = Object.create(null);
      N.setStyle(css);
      css.split(";").forEach(function (decl) {
        var i = decl.indexOf(":");
        if (i > 0) values[decl.slice(0, i).trim().toLowerCase()] = decl.slice(i + 1).trim();
      });
    }
    var proxy = new Proxy(target, {
      get: function (t, k) {
        if (typeof k !== "string" || k in t) return t[k];
        if (k === "cssText") return Object.keys(values).map(function (p) { return p + ": " + values[p] + ";"; }).join(" ");
        var v = values[kebab(k)];
        return v === undefined ? "" : v;
      },
      set: function (t, k, v) {
        if (typeof k !== "string") return true;
        if (k === "cssText") { setText(text(v)); return true; }
        var p = kebab(k);
        values[p] = String(v);
        N.styleSet(text(p), text(v));
        return true;
      },
    });
    return { proxy: proxy, setText: setText };
  }

  // Mouse events: handlers assigned as c.onNAME / onNAME (window), or added with
  // addEventListener on either; c's come first, then the window's, as the event bubbles.
  var events = (function () {
    var listeners = new Map();
    function list(target, type) {
      var m = listeners.get(target);
      if (!m) listeners.set(target, (m = Object.create(null)));
      return m[type] || (m[type] = []);
    }
    function install(proto) {
      def(proto, "addEventListener", {
        value: function addEventListener(type, f) {
          if (typeof f === "function" || (f && typeof f === "object")) {
            var l = list(this, String(type));
            if (l.indexOf(f) < 0) l.push(f);
          }
        }, writable: true, configurable: true,
      });
      def(proto, "removeEventListener", {
        value: function removeEventListener(type, f) {
          var l = list(this, String(type)), i = l.indexOf(f);
          if (i >= 0) l.splice(i, 1);
        }, writable: true, configurable: true,
      });
    }
    // Calls every handler of `type` on `targets` with one event; a handler's exception is
    // reported (as the browser reports it to the console) and the others still run. Returns
    // the first exception's text, or null.
    function dispatch(targets, type, ev) {
      var first = null;
      targets.forEach(function (t) {
        var fs = list(t, type).slice();
        var h = t["on" + type];
        if (typeof h === "function") fs.unshift(h);
        fs.forEach(function (f) {
          def(ev, "currentTarget", { value: t, configurable: true });
          try {
            if (typeof f === "function") f.call(t, ev);
            else if (f && typeof f.handleEvent === "function") f.handleEvent(ev);
          } catch (e) {
            if (first === null) first = H.describe(e)[1];
          }
        });
      });
      return first;
    }
    return { install: install, dispatch: dispatch };
  })();

  // [kind, text] of a thrown value: kind "missing" for MissingApiError, else "exception"; the
  // text is String(e) as the site shows it.
  function describe(e) {
    var text;
    try {
      text = String(e).toWellFormed();
    } catch (e2) {
      text = "Uncaught exception (String() of it threw too)";
    }
    return [e instanceof MissingApiError ? "missing" : "exception", text];
  }

  var H = {
    need: need, missing: missing, domError: domError, styleString: styleString, text: text,
    ImageData: ImageData, wrapImageData: wrapImageData, makeStyle: makeStyle, events: events,
    describe: describe, MissingApiError: MissingApiError, DOMException: DOMException,
  };
  return H;
})
