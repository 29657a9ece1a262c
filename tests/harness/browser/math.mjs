// Which Math functions give the same bits in Node, headless Chromium and headless Firefox on this
// machine: the table in docs/browsers.md, and the data tests/browser/math.rs checks dweet's Math
// profiles against, bit for bit.
//
//   node tests/harness/browser/math.mjs [--n 40000] [--engines node,chromium,firefox] [--json FILE]
//
// Prints, per function, how many inputs give different bits between each pair of engines.
// --json writes {probe, versions, functions: {NAME: {expr, inputs: [[hex, ...]], engines: {ENGINE:
// [hex]}}}}: every input and result as the 16 hex digits of its IEEE 754 bits, so -0, NaN and
// the last bit survive. A browser that is missing is left out with its reason on stderr (exit 3
// when --require names it).
//
// Inputs: per function, the arguments of ../shared/tools/browser-math/compare.js (the photon
// dweet's PRNG input `X*1e3+t` with X up to 129 000, small angles within ±10, large ones within
// ±1e6, and 0..4), mapped into the function's domain as that script does, a second argument
// where the function takes two, and special values (±0, ±∞, NaN, subnormals, huge, the edges of
// exp's range).

import { execFileSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { inFirefox, launchChromium } from './browsers.mjs';

/** The probe, as source text so every engine runs the same code: spec -> JSON text of results. */
export const PROBE = `(function (spec) {
  var buf = new DataView(new ArrayBuffer(8));
  function num(h) { buf.setUint32(0, parseInt(h.slice(0, 8), 16)); buf.setUint32(4, parseInt(h.slice(8), 16)); return buf.getFloat64(0); }
  function hex(v) { buf.setFloat64(0, v); return ('0000000' + buf.getUint32(0).toString(16)).slice(-8) + ('0000000' + buf.getUint32(4).toString(16)).slice(-8); }
  var out = {};
  for (var k in spec) {
    var f = new Function('a', 'b', 'c', 'return ' + spec[k].expr);
    var ins = spec[k].inputs, r = new Array(ins.length);
    for (var i = 0; i < ins.length; i++) {
      var a = num(ins[i][0]), b = ins[i].length > 1 ? num(ins[i][1]) : 0, c = ins[i].length > 2 ? num(ins[i][2]) : 0;
      r[i] = hex(f(a, b, c));
    }
    out[k] = r;
  }
  return JSON.stringify(out);
})`;

const hexOf = (v) => {
  const b = Buffer.alloc(8);
  b.writeDoubleBE(v);
  return b.toString('hex');
};

const SPECIAL = [0, -0, NaN, Infinity, -Infinity, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, -1e-300, 1e-8, -1e-8,
  0.5, -0.5, 1, -1, 2, -2, 3, 0.7, Math.PI, -Math.PI, Math.PI / 2, Math.PI / 4, 10, 100, 709.78, 709.8, -745.1, -745.2,
  710, 1e5, 1e10, 1e22, 2 ** 52, 2 ** 53 + 2, 1e300, -1e300, 1.7976931348623157e308];

/** The functions: the expression every engine evaluates, its arity and how an argument maps into its domain. */
export const FUNCTIONS = {
  sin: ['Math.sin(a)', 1, (v) => v],
  cos: ['Math.cos(a)', 1, (v) => v],
  tan: ['Math.tan(a)', 1, (v) => v],
  exp: ['Math.exp(a)', 1, (v) => v / 1e5],
  log: ['Math.log(a)', 1, (v) => Math.abs(v) + 1],
  pow: ['Math.pow(a, b)', 2, (v) => Math.abs(v)],
  '**': ['a ** b', 2, (v) => Math.abs(v)],
  atan2: ['Math.atan2(a, b)', 2, (v) => v],
  atan: ['Math.atan(a)', 1, (v) => v],
  asin: ['Math.asin(a)', 1, (v) => v % 1],
  acos: ['Math.acos(a)', 1, (v) => v % 1],
  sinh: ['Math.sinh(a)', 1, (v) => v % 20],
  cosh: ['Math.cosh(a)', 1, (v) => v % 20],
  tanh: ['Math.tanh(a)', 1, (v) => v % 20],
  asinh: ['Math.asinh(a)', 1, (v) => v],
  acosh: ['Math.acosh(a)', 1, (v) => Math.abs(v) + 1],
  atanh: ['Math.atanh(a)', 1, (v) => v % 1],
  sqrt: ['Math.sqrt(a)', 1, (v) => Math.abs(v)],
  cbrt: ['Math.cbrt(a)', 1, (v) => v],
  hypot: ['Math.hypot(a, b)', 2, (v) => v],
  hypot3: ['Math.hypot(a, b, c)', 3, (v) => v],
  log2: ['Math.log2(a)', 1, (v) => Math.abs(v) + 1],
  log10: ['Math.log10(a)', 1, (v) => Math.abs(v) + 1],
  expm1: ['Math.expm1(a)', 1, (v) => v % 20],
  log1p: ['Math.log1p(a)', 1, (v) => Math.abs(v)],
};

/** The inputs: `n` generated arguments per function (compare.js's generator) plus the special values. */
export function makeSpec(n) {
  let s = 12345;
  const rnd = () => (s = (s * 1103515245 + 12345) % 2147483648) / 2147483648;
  const base = [];
  for (let i = 0; i < n; i++) {
    const k = i % 4;
    if (k === 0) base.push(rnd() * 129e3 + (i >> 2) / 60 + 1e-6);
    else if (k === 1) base.push((rnd() - 0.5) * 20);
    else if (k === 2) base.push((rnd() - 0.5) * 2e6);
    else base.push(rnd() * 4);
  }
  // Second arguments: exponents a dweet uses (whole, halves, fractions, negative) and ranges.
  const second = (i) => {
    const k = i % 4;
    if (k === 0) return 0.37;
    if (k === 1) return Math.round((rnd() - 0.5) * 16);
    if (k === 2) return (rnd() - 0.5) * 8;
    return (rnd() - 0.5) * 2e3;
  };
  const spec = {};
  for (const [name, [expr, arity, map]] of Object.entries(FUNCTIONS)) {
    const inputs = [];
    base.forEach((v, i) => {
      const row = [map(v)];
      if (arity >= 2) row.push(name === 'atan2' || name.startsWith('hypot') ? (i % 3 === 0 ? 3 : (rnd() - 0.5) * 2e3) : second(i));
      if (arity >= 3) row.push((rnd() - 0.5) * 50);
      inputs.push(row.map(hexOf));
    });
    for (const v of SPECIAL) for (const w of arity >= 2 ? [0, -0, 0.5, -1, 2, 3, Infinity, -Infinity, NaN, 1e-300] : [0]) {
      const row = [v];
      if (arity >= 2) row.push(w);
      if (arity >= 3) row.push(1);
      inputs.push(row.map(hexOf));
    }
    spec[name] = { expr, inputs };
  }
  return spec;
}

/** Runs the probe in Node itself. */
function inNode(spec) {
  return { results: JSON.parse((0, eval)(PROBE)(spec)), version: `node ${process.version} (V8 ${process.versions.v8})` };
}

async function inChromium(spec) {
  const b = await launchChromium();
  try {
    const p = await b.newPage();
    const text = await p.evaluate(([src, s]) => (0, eval)(src)(s), [PROBE, spec]);
    return { results: JSON.parse(text), version: `chromium ${b.version()}` };
  } finally {
    await b.close();
  }
}

async function inFirefoxProbe(spec) {
  const page = '<!doctype html><meta charset="utf-8"><script>fetch("/spec").then(r=>r.json()).then(s=>fetch("/answer",{method:"POST",body:' +
    `(0, eval)(${JSON.stringify(PROBE)})(s)}))</script>`;
  const r = await inFirefox(page, { routes: { '/spec': () => ({ type: 'application/json', body: JSON.stringify(spec) }) } });
  const m = /Firefox\/([\d.]+)/.exec(r.userAgent ?? '');
  return { results: r.answer, version: `firefox ${m ? m[1] : r.userAgent}` };
}

/** Runs the probe in the named engines; missing browsers are left out with `skipped[name] = reason`. */
export async function runEngines(spec, names) {
  const engines = {};
  const skipped = {};
  for (const name of names) {
    try {
      if (name === 'node') engines.node = inNode(spec);
      else if (name === 'chromium') engines.chromium = await inChromium(spec);
      else if (name === 'firefox') engines.firefox = await inFirefoxProbe(spec);
      else throw new Error(`unknown engine ${name} (node, chromium, firefox)`);
    } catch (e) {
      if (!e.skip && !/Executable doesn't exist|no .* on PATH|not installed/.test(e.message)) throw e;
      skipped[name] = e.message.split('\n')[0];
    }
  }
  return { engines, skipped };
}

async function main() {
  const argv = process.argv.slice(2);
  const opt = (k, d) => {
    const i = argv.indexOf('--' + k);
    return i >= 0 ? argv[i + 1] : d;
  };
  const n = Number(opt('n', 40000));
  const names = opt('engines', 'node,chromium,firefox').split(',').filter(Boolean);
  const require = opt('require', '').split(',').filter(Boolean);
  const json = opt('json', null);
  const spec = makeSpec(n);
  const { engines, skipped } = await runEngines(spec, names);
  for (const [k, why] of Object.entries(skipped)) console.error(`${k}: skipped: ${why}`);
  const got = Object.keys(engines);
  for (const k of got) console.log(`${k}: ${engines[k].version}`);
  let glibc = null;
  try {
    glibc = execFileSync('ldd', ['--version'], { encoding: 'utf8' }).split('\n')[0];
  } catch {
    // not a glibc system
  }
  if (glibc) console.log(`C library: ${glibc}`);
  const pairs = [];
  for (let i = 0; i < got.length; i++) for (let j = i + 1; j < got.length; j++) pairs.push([got[i], got[j]]);
  const count = spec.sin.inputs.length;
  console.log(`| function | ${pairs.map(([x, y]) => `${x} / ${y}`).join(' | ')} |`);
  console.log(`|---|${pairs.map(() => '---:').join('|')}|`);
  for (const f of Object.keys(spec)) {
    const row = pairs.map(([x, y]) => {
      const a = engines[x].results[f], b = engines[y].results[f];
      let d = 0;
      for (let i = 0; i < a.length; i++) if (a[i] !== b[i] && !(isNaNHex(a[i]) && isNaNHex(b[i]))) d++;
      return d;
    });
    console.log(`| ${f === '**' ? '`**`' : f} | ${row.join(' | ')} |`);
  }
  console.log(`(inputs whose results differ, of ${count} per function)`);
  if (json) {
    const functions = {};
    for (const [f, s] of Object.entries(spec)) functions[f] = { expr: s.expr, inputs: s.inputs, engines: Object.fromEntries(got.map((k) => [k, engines[k].results[f]])) };
    writeFileSync(json, JSON.stringify({ probe: PROBE, versions: Object.fromEntries(got.map((k) => [k, engines[k].version])), c_library: glibc, skipped, functions }));
    console.log(`data: ${json}`);
  }
  const missing = require.filter((k) => !engines[k]);
  if (missing.length) {
    console.error(`required engine(s) missing: ${missing.map((k) => `${k} (${skipped[k] ?? 'not asked for'})`).join(', ')}`);
    process.exit(3);
  }
}

/** A NaN's bits (any payload). */
function isNaNHex(h) {
  const hi = parseInt(h.slice(0, 8), 16);
  return (hi & 0x7ff00000) === 0x7ff00000 && ((hi & 0xfffff) !== 0 || parseInt(h.slice(8), 16) !== 0);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`math: ${e.stack}`);
    process.exit(2);
  });
}
