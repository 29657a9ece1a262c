// DOMPoint and DOMMatrix (the Geometry Interfaces spec, as Chrome has them): plain JavaScript
// numbers, no native code. Evaluated once per engine, after path2d.js and before context.js;
// it installs the globals DOMPoint, DOMPointReadOnly, DOMMatrix and DOMMatrixReadOnly.
//
// A matrix is 16 numbers, column-major as the spec names them (m11 m12 m13 m14, m21 ... m44),
// and a flag for 2D. Points are column vectors: transformPoint gives M·p, multiply(B) gives
// A·B, and translate, scale, rotate, rotateAxisAngle and skew post-multiply (their *Self forms
// change the matrix itself). rotateAxisAngle is CSS's rotate3d(x, y, z, angle), in degrees.
// The string forms (`new DOMMatrix("matrix(...)")`) are not parsed: they throw a TypeError.
(function () {
  "use strict";
  var G = globalThis, def = Object.defineProperty;
  var NAMES = ["m11", "m12", "m13", "m14", "m21", "m22", "m23", "m24",
    "m31", "m32", "m33", "m34", "m41", "m42", "m43", "m44"];
  var ALIAS = { a: 0, b: 1, c: 4, d: 5, e: 12, f: 13 };
  var RAD = Math.PI / 180;
  var sin = Math.sin, cos = Math.cos, sqrt = Math.sqrt, tan = Math.tan;

  function fail(iface, text) {
    return new TypeError("Failed to construct '" + iface + "': " + text);
  }

  // -- points --------------------------------------------------------------------------------
  function initPoint(self, x, y, z, w) {
    self._p = [x === undefined ? 0 : +x, y === undefined ? 0 : +y, z === undefined ? 0 : +z, w === undefined ? 1 : +w];
  }
  function DOMPointReadOnly(x, y, z, w) {
    if (new.target === undefined) throw fail("DOMPointReadOnly", "Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    initPoint(this, x, y, z, w);
  }
  function DOMPoint(x, y, z, w) {
    if (new.target === undefined) throw fail("DOMPoint", "Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    initPoint(this, x, y, z, w);
  }
  DOMPoint.prototype = Object.create(DOMPointReadOnly.prototype, { constructor: { value: DOMPoint, writable: true, configurable: true } });
  ["x", "y", "z", "w"].forEach(function (k, i) {
    def(DOMPointReadOnly.prototype, k, { get: function () { return this._p[i]; }, configurable: true, enumerable: true });
    def(DOMPoint.prototype, k, {
      get: function () { return this._p[i]; },
      set: function (v) { this._p[i] = +v; },
      configurable: true, enumerable: true,
    });
  });
  function pointOf(p) {
    p = p || {};
    return [p.x === undefined ? 0 : +p.x, p.y === undefined ? 0 : +p.y, p.z === undefined ? 0 : +p.z, p.w === undefined ? 1 : +p.w];
  }
  DOMPointReadOnly.fromPoint = DOMPoint.fromPoint = function fromPoint(p) {
    var v = pointOf(p);
    return new this(v[0], v[1], v[2], v[3]);
  };
  DOMPointReadOnly.prototype.matrixTransform = function matrixTransform(m) {
    return fromInit(m, "DOMPointReadOnly").transformPoint(this);
  };
  DOMPointReadOnly.prototype.toJSON = function toJSON() {
    return { x: this._p[0], y: this._p[1], z: this._p[2], w: this._p[3] };
  };

  // -- matrices ------------------------------------------------------------------------------
  function identity() { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]; }
  // a·b, both column-major: (a·b)[col c, row r] = sum_k a[k][r] * b[c][k].
  function mul(a, b) {
    var o = new Array(16);
    for (var c = 0; c < 4; c++) {
      for (var r = 0; r < 4; r++) {
        o[c * 4 + r] = a[r] * b[c * 4] + a[4 + r] * b[c * 4 + 1] + a[8 + r] * b[c * 4 + 2] + a[12 + r] * b[c * 4 + 3];
      }
    }
    return o;
  }
  function from2d(a, b, c, d, e, f) { return [a, b, 0, 0, c, d, 0, 0, 0, 0, 1, 0, e, f, 0, 1]; }

  function init(self, iface, v) {
    self._m = identity();
    self._2d = true;
    if (v === undefined) return;
    if (typeof v === "string") throw fail(iface, "dweet does not parse transform lists; pass a sequence of 6 or 16 numbers.");
    if (v === null || typeof v !== "object" || typeof v[Symbol.iterator] !== "function") {
      throw fail(iface, "The provided value cannot be converted to a sequence.");
    }
    var n = Array.from(v, Number);
    if (n.length === 6) {
      self._m = from2d(n[0], n[1], n[2], n[3], n[4], n[5]);
    } else if (n.length === 16) {
      self._m = n;
      self._2d = false;
    } else {
      throw fail(iface, "The sequence must contain 6 elements for a 2D matrix or 16 elements for a 3D matrix.");
    }
  }
  function make(Ctor, m, is2d) {
    var o = Object.create(Ctor.prototype);
    o._m = m;
    o._2d = is2d;
    return o;
  }
  // A DOMMatrixInit or matrix: a matrix is taken as it is; a dictionary by its a..f / m11..m44.
  function fromInit(v, iface) {
    if (v instanceof DOMMatrixReadOnly) return v;
    if (v === undefined || v === null) return make(DOMMatrix, identity(), true);
    if (typeof v !== "object") throw new TypeError("Failed to execute on '" + iface + "': The provided value is not of type 'DOMMatrixInit'.");
    var m = identity(), is2d = v.is2D === undefined ? true : !!v.is2D;
    for (var k in ALIAS) if (v[k] !== undefined) m[ALIAS[k]] = +v[k];
    NAMES.forEach(function (k, i) {
      if (v[k] !== undefined) {
        m[i] = +v[k];
        if ([2, 3, 6, 7, 8, 9, 11, 14].indexOf(i) >= 0 && m[i] !== 0) is2d = false;
        if ((i === 10 || i === 15) && m[i] !== 1) is2d = false;
      }
    });
    return make(DOMMatrix, m, is2d);
  }

  function DOMMatrixReadOnly(v) {
    if (new.target === undefined) throw fail("DOMMatrixReadOnly", "Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    init(this, "DOMMatrixReadOnly", v);
  }
  function DOMMatrix(v) {
    if (new.target === undefined) throw fail("DOMMatrix", "Please use the 'new' operator, this DOM object constructor cannot be called as a function.");
    init(this, "DOMMatrix", v);
  }
  DOMMatrix.prototype = Object.create(DOMMatrixReadOnly.prototype, { constructor: { value: DOMMatrix, writable: true, configurable: true } });
  var RO = DOMMatrixReadOnly.prototype, RW = DOMMatrix.prototype;

  NAMES.forEach(function (k, i) {
    def(RO, k, { get: function () { return this._m[i]; }, configurable: true, enumerable: true });
    def(RW, k, {
      get: function () { return this._m[i]; },
      set: function (v) {
        this._m[i] = +v;
        if (i !== 0 && i !== 1 && i !== 4 && i !== 5 && i !== 12 && i !== 13) this._2d = false;
      },
      configurable: true, enumerable: true,
    });
  });
  Object.keys(ALIAS).forEach(function (k) {
    var i = ALIAS[k];
    def(RO, k, { get: function () { return this._m[i]; }, configurable: true, enumerable: true });
    def(RW, k, { get: function () { return this._m[i]; }, set: function (v) { this._m[i] = +v; }, configurable: true, enumerable: true });
  });
  def(RO, "is2D", { get: function () { return this._2d; }, configurable: true, enumerable: true });
  def(RO, "isIdentity", {
    get: function () {
      var id = identity(), m = this._m;
      for (var i = 0; i < 16; i++) if (m[i] !== id[i]) return false;
      return true;
    },
    configurable: true, enumerable: true,
  });

  // The self-changing forms; the read-only ones copy first.
  function post(self, b, stays2d) {
    self._m = mul(self._m, b);
    self._2d = self._2d && stays2d;
    return self;
  }
  function translation(tx, ty, tz) { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, tx, ty, tz, 1]; }
  function scaling(sx, sy, sz) { return [sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, sz, 0, 0, 0, 0, 1]; }
  // CSS rotate3d(x, y, z, deg) for a normalised axis; the identity for a zero axis.
  function axisRotation(x, y, z, deg) {
    var len = sqrt(x * x + y * y + z * z);
    if (len === 0) return identity();
    x /= len; y /= len; z /= len;
    var half = deg * RAD / 2, sc = sin(half) * cos(half), sq = sin(half) * sin(half);
    return [
      1 - 2 * (y * y + z * z) * sq, 2 * (x * y * sq + z * sc), 2 * (x * z * sq - y * sc), 0,
      2 * (x * y * sq - z * sc), 1 - 2 * (x * x + z * z) * sq, 2 * (y * z * sq + x * sc), 0,
      2 * (x * z * sq + y * sc), 2 * (y * z * sq - x * sc), 1 - 2 * (x * x + y * y) * sq, 0,
      0, 0, 0, 1,
    ];
  }
  var self = {
    multiplySelf: function (o) { var b = fromInit(o, "DOMMatrix"); return post(this, b._m, b._2d); },
    preMultiplySelf: function (o) {
      var b = fromInit(o, "DOMMatrix");
      this._m = mul(b._m, this._m);
      this._2d = this._2d && b._2d;
      return this;
    },
    translateSelf: function (tx, ty, tz) {
      tz = tz === undefined ? 0 : +tz;
      return post(this, translation(+tx || 0, +ty || 0, tz), tz === 0);
    },
    scaleSelf: function (sx, sy, sz, ox, oy, oz) {
      sx = sx === undefined ? 1 : +sx;
      sy = sy === undefined ? sx : +sy;
      sz = sz === undefined ? 1 : +sz;
      ox = +ox || 0; oy = +oy || 0; oz = +oz || 0;
      this.translateSelf(ox, oy, oz);
      post(this, scaling(sx, sy, sz), sz === 1 && oz === 0);
      return this.translateSelf(-ox, -oy, -oz);
    },
    scale3dSelf: function (s, ox, oy, oz) {
      s = s === undefined ? 1 : +s;
      return this.scaleSelf(s, s, s, ox, oy, oz);
    },
    rotateSelf: function (rx, ry, rz) {
      rx = rx === undefined ? 0 : +rx;
      if (ry === undefined && rz === undefined) { rz = rx; rx = 0; ry = 0; }
      ry = ry === undefined ? 0 : +ry;
      rz = rz === undefined ? 0 : +rz;
      var is2d = rx === 0 && ry === 0;
      if (rz) post(this, axisRotation(0, 0, 1, rz), true);
      if (ry) post(this, axisRotation(0, 1, 0, ry), false);
      if (rx) post(this, axisRotation(1, 0, 0, rx), false);
      this._2d = this._2d && is2d;
      return this;
    },
    rotateFromVectorSelf: function (x, y) {
      x = x === undefined ? 0 : +x; y = y === undefined ? 0 : +y;
      return post(this, axisRotation(0, 0, 1, Math.atan2(y, x) / RAD), true);
    },
    rotateAxisAngleSelf: function (x, y, z, angle) {
      x = +x || 0; y = +y || 0; z = +z || 0; angle = +angle || 0;
      return post(this, axisRotation(x, y, z, angle), x === 0 && y === 0);
    },
    skewXSelf: function (sx) { return post(this, from2d(1, 0, tan((+sx || 0) * RAD), 1, 0, 0), true); },
    skewYSelf: function (sy) { return post(this, from2d(1, tan((+sy || 0) * RAD), 0, 1, 0, 0), true); },
    invertSelf: function () {
      var inv = invert(this._m);
      if (!inv) { this._m = this._m.map(function () { return NaN; }); this._2d = false; } else this._m = inv;
      return this;
    },
    setMatrixValue: function () { throw new TypeError("Failed to execute 'setMatrixValue' on 'DOMMatrix': dweet does not parse transform lists."); },
  };
  Object.keys(self).forEach(function (k) {
    def(RW, k, { value: self[k], writable: true, configurable: true });
    // The read-only forms: translate for translateSelf, inverse for invertSelf (no
    // preMultiply, setMatrixValue: those exist only on DOMMatrix).
    var ro = k === "invertSelf" ? "inverse" : k.replace(/Self$/, "");
    if (ro !== k && k !== "preMultiplySelf") {
      def(RO, ro, {
        value: function () {
          var copy = make(DOMMatrix, this._m.slice(), this._2d);
          return self[k].apply(copy, arguments);
        },
        writable: true, configurable: true,
      });
    }
  });
  def(RO, "flipX", { value: function flipX() { return this.scale(-1, 1); }, writable: true, configurable: true });
  def(RO, "flipY", { value: function flipY() { return this.scale(1, -1); }, writable: true, configurable: true });
  def(RO, "transformPoint", {
    value: function transformPoint(p) {
      var v = pointOf(p), m = this._m, o = [0, 0, 0, 0];
      for (var r = 0; r < 4; r++) o[r] = m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3];
      return new DOMPoint(o[0], o[1], o[2], o[3]);
    },
    writable: true, configurable: true,
  });
  def(RO, "toFloat64Array", { value: function () { return new Float64Array(this._m); }, writable: true, configurable: true });
  def(RO, "toFloat32Array", { value: function () { return new Float32Array(this._m); }, writable: true, configurable: true });
  def(RO, "toJSON", {
    value: function toJSON() {
      var o = {}, m = this._m;
      for (var k in ALIAS) o[k] = m[ALIAS[k]];
      NAMES.forEach(function (k, i) { o[k] = m[i]; });
      o.is2D = this._2d;
      o.isIdentity = this.isIdentity;
      return o;
    },
    writable: true, configurable: true,
  });
  def(RO, "toString", {
    value: function toString() {
      var m = this._m;
      if (this._2d) return "matrix(" + [m[0], m[1], m[4], m[5], m[12], m[13]].join(", ") + ")";
      return "matrix3d(" + m.join(", ") + ")";
    },
    writable: true, configurable: true,
  });

  // The inverse of a 4x4 matrix by cofactors, or null when it is singular.
  function invert(m) {
    var inv = new Array(16);
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    var det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    if (det === 0 || !isFinite(det)) return null;
    return inv.map(function (v) { return v / det; });
  }

  DOMMatrixReadOnly.fromMatrix = DOMMatrix.fromMatrix = function fromMatrix(o) {
    var b = fromInit(o, "DOMMatrix");
    return make(this, b._m.slice(), b._2d);
  };
  DOMMatrixReadOnly.fromFloat64Array = DOMMatrix.fromFloat64Array =
    DOMMatrixReadOnly.fromFloat32Array = DOMMatrix.fromFloat32Array = function (a) { return new this(Array.from(a)); };

  [["DOMPointReadOnly", DOMPointReadOnly], ["DOMPoint", DOMPoint],
    ["DOMMatrixReadOnly", DOMMatrixReadOnly], ["DOMMatrix", DOMMatrix]].forEach(function (e) {
    def(G, e[0], { value: e[1], writable: true, configurable: true });
  });
})();
