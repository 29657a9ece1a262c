// Checks that runner.mjs runs a dweet as dwitter.net does, on small inline dweets, and that the
// survey's records and raw frames come out as node_run.mjs and compare.mjs expect.
// Run: `node tests/harness/corpus/selftest.mjs` (or `node --test tests/harness/corpus/selftest.mjs`); non-zero
// exit status on any failure. tests/js/corpus_node.rs runs it from `cargo test`.

import test from 'node:test';
import assert from 'node:assert/strict';
import vm from 'node:vm';
import { mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { CorpusRunner, PRELUDE_JS, TIMEOUT_MESSAGE, unpremultiply } from './runner.mjs';
import { frameFile, sample, select } from './corpus.mjs';
import { median, runDweet, summarise } from './node_run.mjs';
import { premultiply, readPng } from '../skia/metrics.mjs';

/** A value made in the dweet's realm, copied into this realm for deepEqual. */
const plain = (v) => structuredClone(v);

/** Runs `code` for `frames` frames and returns the runner. */
function run(code, frames = 1, opts = {}) {
  const r = new CorpusRunner(code, opts);
  for (let n = 0; n < frames; n++) r.step();
  return r;
}

/** Straight RGBA of pixel (px, py) of the runner's canvas. */
function pixel(r, px, py) {
  const p = r.premultiplied();
  const i = (py * p.width + px) * 4;
  return Array.from(unpremultiply(p.data.subarray(i, i + 4)));
}

test('t and frame follow the site clock: t = n/60 + (n > 0 ? 1e-6 : 0), frame = n+1', () => {
  const r = run('u.s=u.s||[];u.s.push([t,frame])', 130);
  const seen = plain(r.global.u.s);
  assert.equal(seen.length, 130);
  assert.deepEqual(seen[0], [0, 1]);
  for (let n = 0; n < seen.length; n++) {
    assert.equal(seen[n][0], n / 60 + (n > 0 ? 1e-6 : 0), `t at n=${n}`);
    assert.equal(seen[n][1], n + 1, `frame at n=${n}`);
    assert.equal((seen[n][0] * 60) | 0, n, `t*60|0 == n at n=${n}`);
  }
});

test('R is the site function, and S, C, T are Math.sin, cos, tan', () => {
  const r = run('u.o=[R(1.9,-2.5,300),R(0,0,0,.5),R(NaN,1/0,2**32+7,1e-7),R(1,2,3,undefined),R(1,2,3,null),R(1,2,3)];u.m=[S===Math.sin,C===Math.cos,T===Math.tan]');
  assert.deepEqual(plain(r.global.u.o), ['rgba(1,-2,300,1)', 'rgba(0,0,0,0.5)', 'rgba(0,0,7,1e-7)', 'rgba(1,2,3,1)', 'rgba(1,2,3,null)', 'rgba(1,2,3,1)']);
  assert.deepEqual(plain(r.global.u.m), [true, true, true]);
});

test('implicit globals and u properties persist across frames, and never leak to another dweet', () => {
  const r = run('k=(typeof k=="undefined"?0:k)+1;u.n=(u.n|0)+1;u.k=k', 7);
  assert.equal(r.global.u.k, 7);
  assert.equal(r.global.u.n, 7);
  assert.equal(run('u.seen=typeof k').global.u.seen, 'undefined');
  assert.equal(typeof globalThis.k, 'undefined', 'a dweet global leaked into Node');
});

test('u is made as the page\'s newCode makes it: a direct eval of function u(t), sloppy, at global scope', () => {
  const code = 'u.src=u+"";u.sloppy=(function(){return this})()===globalThis;u.realm=u instanceof Function;u.code=typeof code;with(x)fillStyle="red",fillRect(0,0,2,2)';
  const r = run(code);
  // u's source text is the eval's `function u(t) {` line, the code, and the closing brace.
  assert.equal(r.global.u.src, `function u(t) {\n${code}\n}`);
  assert.equal(r.global.u.sloppy, true);
  assert.equal(r.global.u.realm, true);
  assert.equal(r.global.u.code, 'string', "newCode's parameter is visible to the dweet");
  assert.deepEqual(pixel(r, 1, 1), [255, 0, 0, 255], 'with(x) found the context members');
});

test('a dweet that reassigns u keeps running (u in the body is the eval\'s local binding)', () => {
  const r = run('for(u=3;u--;)x.fillRect(frame,u,1,1)', 4);
  assert.equal(r.firstError, null);
  assert.equal(typeof r.global.u, 'function');
  assert.equal(pixel(r, 4, 2)[3], 255, 'the fourth frame drew');
});

test('code after a closing brace of the dweet runs once at load, before the first frame (the }{ idiom)', () => {
  const r = run('u.s=u.s||[];u.s.push(P.length);P.push(frame)}{P=[I=typeof x]', 3);
  assert.equal(r.firstError, null);
  assert.equal(r.global.I, 'object', 'the tail ran with the page globals in place');
  assert.deepEqual(plain(r.global.u.s), [1, 2, 3]);
  assert.deepEqual(plain(r.global.P), ['object', 1, 2, 3]);
  assert.ok(!String(r.global.u).includes('P=['), 'u holds only the code before the brace');
});

test('an exception is recorded with its frame, and u goes on being called', () => {
  const r = run('u.n=(u.n|0)+1;if(frame==3)null.f();if(frame==5)throw "plain";x.fillRect(frame,0,1,1)', 6);
  assert.equal(r.global.u.n, 6);
  assert.equal(r.firstError, "TypeError: Cannot read properties of null (reading 'f')");
  assert.equal(r.firstErrorFrame, 2);
  assert.equal(r.errorFrames, 2);
  assert.equal(r.lastError, null, 'the last frame ran cleanly');
  assert.equal(pixel(r, 6, 0)[3], 255, 'frame 5 (n=5, frame=6) drew');
  const s = run('x.fillRect(0,0,1,1);throw "plain"', 2);
  assert.equal(s.firstError, 'plain');
});

test('a code that does not compile throws its SyntaxError every frame (the site fallback)', () => {
  const r = run('for(;;', 3);
  assert.match(r.firstError, /^SyntaxError: /);
  assert.equal(r.firstErrorFrame, 0);
  assert.equal(r.errorFrames, 3);
});

test('a frame past the limit pauses the dweet with the site message, keeping what it drew', () => {
  const r = run('u.n=(u.n|0)+1;x.fillRect(frame,0,1,1);if(frame==2)for(;;);', 4, { timeoutMs: 50 });
  assert.equal(r.paused, true);
  assert.equal(r.firstError, TIMEOUT_MESSAGE);
  assert.equal(r.firstErrorFrame, 1);
  assert.equal(r.global.u.n, 2, 'no call after the pause');
  assert.deepEqual([pixel(r, 1, 0)[3], pixel(r, 2, 0)[3], pixel(r, 3, 0)[3]], [255, 255, 0]);
});

test('Math.random is seeded as a direct evaluation of src/js/prelude.js, and its use is noted', () => {
  const direct = (seed, k) => {
    // A plain contextified realm, nothing of runner.mjs: the prelude's own text, called with seed.
    const g = vm.createContext();
    vm.runInContext(PRELUDE_JS, g)(seed);
    return Array.from({ length: k }, () => vm.runInContext('Math.random()', g));
  };
  const r = run('u.v=u.v||[];u.v.push(Math.random(),Math.random())', 3, { seed: 42 });
  assert.deepEqual(plain(r.global.u.v), direct(42, 6));
  assert.equal(r.randomCalls, 6);
  assert.deepEqual(plain(run('u.v=Math.random()', 1).global.u.v), direct(0, 1)[0], 'seed 0 by default');
  assert.notDeepEqual(direct(1, 3), direct(2, 3));
  assert.equal(run('x.fillRect(0,0,1,1)', 2).randomCalls, 0);
  assert.match(Math.random.toString(), /native code/, "Node's own Math.random is untouched");
});

test('c.width assignment clears the bitmap and resets the context state; sizes convert as in a browser', () => {
  const r = run('if(frame==1){x.fillStyle="red";x.translate(10,0);x.globalAlpha=.5;x.fillRect(0,0,5,5)}if(frame==3){c.width=1920;x.fillRect(0,0,5,5)}', 2);
  assert.deepEqual(pixel(r, 12, 2), [255, 0, 0, 128], 'frame 1 still shows frame 0');
  r.step();
  assert.deepEqual(pixel(r, 12, 2), [0, 0, 0, 0], 'cleared');
  assert.deepEqual(pixel(r, 2, 2), [0, 0, 0, 255], 'fillStyle, transform and alpha reset');
  const size = (code) => Object.values(run(code).size());
  assert.deepEqual(size('c.width&=i=8320'), [128, 1080]);
  assert.deepEqual(size('c.width=w=120;c.height=68'), [120, 68]);
  assert.deepEqual(size('c.width=-1'), [300, 1080]);
  assert.equal(run('c.width=0').premultiplied(), null, 'an empty canvas has no bitmap');
});

test('c.style takes properties and the string shorthand, without touching the bitmap', () => {
  const r = run('c.style.filter="invert(1)";x.fillRect(0,0,1,1)');
  assert.equal(r.canvas.style.filter, 'invert(1)');
  assert.deepEqual(pixel(r, 0, 0), [0, 0, 0, 255]);
  const s = run('c.style="filter:invert(1";x.fillRect(0,0,1,1)');
  assert.equal(s.canvas.style.cssText, 'filter:invert(1');
  assert.equal(s.firstError, null);
});

test('the browser stand-ins: window is the global, document finds c, event handlers may be assigned', () => {
  const r = run('u.w=[window===globalThis,self===window,top===window];u.d=document.getElementById("c")===c&&document.querySelector("#c")===c;onclick=e=>1;c.onmousemove=e=>1;u.e=typeof onclick;d=document.createElement("canvas");d.width=5;u.cv=d.getContext("2d")!=null;u.p=new Path2D("M0 0h9")instanceof Path2D');
  assert.equal(r.firstError, null);
  assert.deepEqual(plain(r.global.u.w), [true, true, true]);
  assert.equal(r.global.u.d, true);
  assert.equal(r.global.u.e, 'function');
  assert.equal(r.global.u.cv, true);
  assert.equal(r.global.u.p, true);
  const m = run('u.p=new DOMMatrix([..."3000030000350000"]).transformPoint(new DOMPoint(1,2,3));u.q=[u.p.x,u.p.y,u.p.z,u.p.w]');
  assert.equal(m.firstError, null, 'DOMMatrix converts a sequence of strings, as in a browser');
  assert.deepEqual(plain(m.global.u.q), [3, 6, 9, 15], "m34=5 puts 5z in w");
  assert.match(run('new AudioContext').firstError, /^ReferenceError: AudioContext is not defined/);
});

test('--apis records the context members used, and for(k in x) and with(x) still see them', () => {
  const r = run('for(k in x)k=="fillRect"&&(u.f=1);with(x)fillStyle="red",arc(9,9,3,0,7),fill();x.fillRect(0,0,1,1)', 1, { apis: true });
  assert.equal(r.firstError, null);
  assert.equal(r.global.u.f, 1);
  assert.deepEqual([...r.apis].sort(), ['arc', 'fill', 'fillRect', 'fillStyle']);
  assert.deepEqual(pixel(r, 9, 9), [255, 0, 0, 255]);
});

test('raw frames: unpremultiply then premultiply gives back every premultiplied value', () => {
  const n = 256 * 257 / 2;
  const premul = new Uint8Array(n * 4);
  let i = 0;
  for (let a = 0; a < 256; a++)
    for (let p = 0; p <= a; p++, i += 4) premul.set([p, p, a - p, a], i);
  assert.deepEqual(premultiply(unpremultiply(premul)), premul);
});

test('runDweet writes the record and the raw PNG frames in capture --raw form', () => {
  const dir = mkdtempSync(join(tmpdir(), 'corpus-selftest-'));
  try {
    const rec = runDweet(
      { id: 7, author: 'a', code: 'c.width=64;c.height=36;x.fillStyle=R(255,0,0,.5);x.fillRect(0,0,8,8);if(frame==3)throw Error("e3")' },
      { frames: 5, pngFrames: [0, 4], seed: 0, apis: false, framesDir: dir },
    );
    assert.equal(rec.status, 'error');
    assert.equal(rec.error, 'Error: e3');
    assert.equal(rec.error_frame, 2);
    assert.equal(rec.frames_run, 5);
    assert.deepEqual(rec.size, [64, 36]);
    assert.equal(rec.uses_random, false);
    assert.deepEqual(readdirSync(dir).sort(), [frameFile(7, 0), frameFile(7, 4)]);
    assert.equal(frameFile(7, 4), '7-000004.png');
    const png = readPng(join(dir, frameFile(7, 4)));
    assert.deepEqual([png.width, png.height], [64, 36]);
    assert.deepEqual(Array.from(png.data.subarray(0, 4)), [255, 0, 0, 128], 'straight RGBA, redrawn each frame after the clear');
    assert.deepEqual(Array.from(png.data.subarray(8 * 4, 8 * 4 + 4)), [0, 0, 0, 0]);
    const t = runDweet({ id: 8, author: 'a', code: 'for(;;);' }, { frames: 3, pngFrames: [], seed: 0, apis: false, framesDir: null, timeoutMs: 50 });
    assert.deepEqual([t.status, t.error, t.error_frame, t.timeout_frame, t.frames_run], ['timeout', TIMEOUT_MESSAGE, 0, 0, 1]);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the sample is deterministic and spread over the corpus; the summary counts shares', () => {
  const ds = Array.from({ length: 100 }, (_, i) => ({ id: 1000 - i, code: '' }));
  assert.deepEqual(sample(ds, 4).map((d) => d.id), [1000, 975, 950, 925]);
  assert.deepEqual(sample(ds, 4), sample(ds, 4));
  assert.equal(sample(ds, 500).length, 100);
  assert.deepEqual(select(ds, { ids: [990, 1000] }).map((d) => d.id), [990, 1000]);
  assert.throws(() => select(ds, { ids: [5] }), /not in the corpus/);
  assert.equal(median([3, 1, 2]), 2);
  assert.equal(median([4, 1, 2, 3]), 2.5);
  const s = summarise([
    { status: 'clean', error: null, ms_per_frame: 1 },
    { status: 'error', error: 'E', id: 1, ms_per_frame: 3 },
    { status: 'error', error: 'E', id: 2, ms_per_frame: 2 },
    { status: 'timeout', error: TIMEOUT_MESSAGE, id: 3, ms_per_frame: 4100 },
  ]);
  assert.deepEqual(s.status, { clean: 1, error: 2, timeout: 1 });
  assert.equal(s.share.error, 50);
  assert.equal(s.median_ms_per_frame, 2.5);
  assert.deepEqual(s.top_errors[0], { error: 'E', count: 2, ids: [1, 2] });
});
