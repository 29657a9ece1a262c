// Random solid-colour source-over drawing cases rendered by real Skia (@napi-rs/canvas), for
// tests/canvas/legacy_blend_node.rs, which replays each case with the Rust canvas and compares bytes.
//
// usage: node tests/harness/skia/blend_cases.mjs [--n 400] [--seed 1] [--kinds rect,arc,poly,stroke]
//
// Prints one JSON case per line:
//   {id, kind, w, h, init, style, ga, ts:[a,b,c,d,e,f], op:{...}, out}
// `init` and `out` are the canvas's premultiplied RGBA bytes (what Skia stores, `c.data()`),
// base64, before and after the drawing. `style` is the fillStyle/strokeStyle CSS string, `ga`
// globalAlpha, `ts` the transform set with setTransform. `op` is one of
//   {type:'rect', x, y, w, h}                          fillRect
//   {type:'arc', x, y, r}                              beginPath; arc(x,y,r,0,2pi); fill()
//   {type:'poly', pts:[x0,y0,x1,y1,...]}               beginPath; moveTo/lineTo...; fill()
//   {type:'stroke', pts:[...], lw, closed}             beginPath; moveTo/lineTo...(closePath); stroke()
// The PRNG is seeded (mulberry32), so the same arguments give the same cases.
import { createCanvas } from '@napi-rs/canvas';

const args = process.argv.slice(2);
const arg = (name, def) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1] : def;
};
const N = Number(arg('n', 400));
const SEED = Number(arg('seed', 1));
const KINDS = arg('kinds', 'rect,arc,poly,stroke').split(',');

function mulberry32(a) {
  return () => {
    a |= 0;
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const rnd = mulberry32(SEED);
const uni = (a, b) => a + (b - a) * rnd();
const int = (a, b) => Math.floor(uni(a, b + 1));
const pick = (xs) => xs[Math.floor(rnd() * xs.length)];
// Coordinates: whole, halves, quarters, 1/256ths or any float, so edge coverages of every kind occur.
const coord = (a, b) => {
  const v = uni(a, b);
  switch (int(0, 4)) {
    case 0: return Math.round(v);
    case 1: return Math.round(v * 2) / 2;
    case 2: return Math.round(v * 4) / 4;
    case 3: return Math.round(v * 256) / 256;
    default: return v;
  }
};

function initCanvas(x, w, h) {
  const mode = int(0, 3);
  if (mode === 0) {
    x.fillStyle = `rgb(${int(0, 255)},${int(0, 255)},${int(0, 255)})`;
    x.fillRect(0, 0, w, h);
    return;
  }
  const img = x.createImageData(w, h);
  for (let i = 0; i < w * h; i++) {
    img.data[i * 4] = int(0, 255);
    img.data[i * 4 + 1] = int(0, 255);
    img.data[i * 4 + 2] = int(0, 255);
    // mode 1: opaque; 2: any alpha; 3: mostly transparent or opaque
    img.data[i * 4 + 3] = mode === 1 ? 255 : mode === 2 ? int(0, 255) : pick([0, 0, 255, int(1, 254)]);
  }
  x.putImageData(img, 0, 0);
}

function style() {
  const a = pick([1, 1, 0.1, 0.05, 0.5, 0.2, Math.round(uni(0, 1) * 1000) / 1000, 0.01, 0]);
  const [r, g, b] = [int(0, 255), int(0, 255), int(0, 255)];
  return a === 1 && rnd() < 0.5 ? `rgb(${r},${g},${b})` : `rgba(${r},${g},${b},${a})`;
}

function transform(kind) {
  const t = pick(kind === 'rect' ? ['id', 'id', 'int', 'frac', 'scale', 'scale', 'rot'] : ['id', 'frac', 'scale', 'rot']);
  switch (t) {
    case 'id': return [1, 0, 0, 1, 0, 0];
    case 'int': return [1, 0, 0, 1, int(-5, 5), int(-5, 5)];
    case 'frac': return [1, 0, 0, 1, coord(-5, 5), coord(-5, 5)];
    case 'scale': {
      const sx = pick([1, -1]) * coord(0.25, 3) || 0.5;
      const sy = pick([1, -1]) * coord(0.25, 3) || 0.5;
      const e = coord(-4, 16), f = coord(-4, 12);
      return [sx, 0, 0, sy, e, f];
    }
    default: {
      const a = uni(0, 6.3), s = uni(0.5, 2);
      return [s * Math.cos(a), s * Math.sin(a), -s * Math.sin(a), s * Math.cos(a), coord(0, 16), coord(0, 12)];
    }
  }
}

function op(kind, w, h) {
  switch (kind) {
    case 'rect': {
      if (rnd() < 0.1) return { type: 'rect', x: 0, y: 0, w: 2e3, h: 2e3 };
      return { type: 'rect', x: coord(-4, w), y: coord(-4, h), w: coord(-12, 20), h: coord(-12, 16) };
    }
    case 'arc': return { type: 'arc', x: coord(-2, w + 2), y: coord(-2, h + 2), r: coord(0.3, 8) };
    case 'poly': {
      const n = int(3, 6), pts = [];
      for (let i = 0; i < n; i++) pts.push(coord(-3, w + 3), coord(-3, h + 3));
      return { type: 'poly', pts };
    }
    default: {
      const n = int(2, 4), pts = [];
      for (let i = 0; i < n; i++) pts.push(coord(-2, w + 2), coord(-2, h + 2));
      return { type: 'stroke', pts, lw: pick([1, 2, coord(0.3, 5)]), closed: rnd() < 0.3 };
    }
  }
}

function draw(x, o) {
  switch (o.type) {
    case 'rect': x.fillRect(o.x, o.y, o.w, o.h); break;
    case 'arc': x.beginPath(); x.arc(o.x, o.y, o.r, 0, Math.PI * 2); x.fill(); break;
    case 'poly':
    case 'stroke': {
      x.beginPath();
      x.moveTo(o.pts[0], o.pts[1]);
      for (let i = 2; i < o.pts.length; i += 2) x.lineTo(o.pts[i], o.pts[i + 1]);
      if (o.type === 'poly') { x.fill(); break; }
      if (o.closed) x.closePath();
      x.lineWidth = o.lw;
      x.stroke();
      break;
    }
  }
}

const b64 = (c) => Buffer.from(c.data()).toString('base64');
for (let id = 0; id < N; id++) {
  const kind = KINDS[id % KINDS.length];
  const [w, h] = [int(4, 16), int(4, 12)];
  const c = createCanvas(w, h);
  const x = c.getContext('2d');
  initCanvas(x, w, h);
  const init = b64(c);
  const s = style(), ga = pick([1, 1, 1, 0.5, Math.round(uni(0, 1) * 1000) / 1000]);
  const ts = transform(kind), o = op(kind, w, h);
  x.globalAlpha = ga;
  x.setTransform(...ts);
  if (kind === 'stroke') x.strokeStyle = s; else x.fillStyle = s;
  draw(x, o);
  console.log(JSON.stringify({ id, kind, w, h, init, style: s, ga, ts, op: o, out: b64(c) }));
}
