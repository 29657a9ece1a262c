// Checks that harness.mjs runs a dweet as dwitter.net does: each test runs a small dweet and
// reads back what it saw or drew. Run with `node --test tests/harness/skia/selftest.mjs`.

import test from 'node:test';
import assert from 'node:assert/strict';
import { DweetRunner, renderDweet, siteTime, seededRandom, unpremultiply } from './harness.mjs';

/** A value the dweet made (in its own realm), copied into Node's realm for deepEqual. */
const plain = (v) => structuredClone(v);

/** Straight RGBA of pixel (px, py) of a renderDweet record. */
function pixel(f, px, py) {
  const i = (py * f.width + px) * 4;
  return Array.from(unpremultiply(f.data.subarray(i, i + 4)));
}

test('t and frame follow the site clock', () => {
  const r = new DweetRunner('u.ts=u.ts||[];u.ts.push([t,frame,time])');
  for (let k = 0; k < 62; k++) r.step();
  const seen = plain(r.global.u.ts);
  assert.deepEqual(seen[0], [0, 1, 0]);
  assert.equal(seen[1][0], 1 / 60 + 0.000001);
  assert.equal(seen[1][1], 2);
  assert.equal(seen[60][0], 1.000001);
  for (let n = 0; n < seen.length; n++) {
    assert.equal(seen[n][0], siteTime(n));
    assert.equal((seen[n][0] * 60) | 0, n, `t*60|0 == n at n=${n}`);
  }
});

test('a dweet that assigns frame moves the clock, as on the site', () => {
  const r = new DweetRunner('u.ts=u.ts||[];u.ts.push(t);if(frame==3)frame=0');
  for (let k = 0; k < 5; k++) r.step();
  assert.deepEqual(plain(r.global.u.ts), [siteTime(0), siteTime(1), siteTime(2), siteTime(0), siteTime(1)]);
});

test('R is the site function', () => {
  const r = new DweetRunner('u.out=[R(1.9,-2.5,300),R(0,0,0,0.5),R(NaN,1/0,2**32+7,1e-7),R(1,2,3,undefined),R(1,2,3,null)]');
  r.step();
  assert.deepEqual(plain(r.global.u.out), [
    'rgba(1,-2,300,1)',
    'rgba(0,0,0,0.5)',
    'rgba(0,0,7,1e-7)',
    'rgba(1,2,3,1)',
    'rgba(1,2,3,null)',
  ]);
  const s = new DweetRunner('u.v=[S(1),C(1),T(1)]');
  s.step();
  assert.deepEqual(plain(s.global.u.v), [Math.sin(1), Math.cos(1), Math.tan(1)]);
});

test('implicit globals and u properties persist across frames, not across dweets', () => {
  const r = new DweetRunner('k=(typeof k=="undefined"?0:k)+1;u.n=(u.n|0)+1;u.k=k');
  for (let n = 0; n < 5; n++) r.step();
  assert.equal(r.global.u.k, 5);
  assert.equal(r.global.u.n, 5);
  const other = new DweetRunner('u.seen=typeof k');
  other.step();
  assert.equal(other.global.u.seen, 'undefined');
  assert.equal(typeof globalThis.k, 'undefined', 'a dweet global leaked into Node');
});

test('the canvas accumulates, and c.width resets bitmap and state', () => {
  const code = 'if(frame==1){x.fillStyle="red";x.translate(10,0);x.fillRect(0,0,5,5)}' +
    'if(frame==3){c.width=1920;x.fillRect(0,0,5,5)}';
  const [f1, f2, f3] = renderDweet(code, [0, 1, 2]);
  assert.deepEqual(pixel(f1, 12, 2), [255, 0, 0, 255]);
  assert.deepEqual(pixel(f2, 12, 2), [255, 0, 0, 255], 'frame 1 still shows frame 0');
  assert.deepEqual(pixel(f3, 12, 2), [0, 0, 0, 0], 'cleared by c.width=1920');
  assert.deepEqual(pixel(f3, 2, 2), [0, 0, 0, 255], 'fillStyle and transform reset');
  assert.deepEqual([f3.width, f3.height], [1920, 1080]);
});

test('c.width idioms size the canvas as in a browser', () => {
  const sizes = (code) => renderDweet(code, [0]).map((f) => [f.width, f.height])[0];
  assert.deepEqual(sizes('c.width&=i=8320'), [128, 1080]);
  assert.deepEqual(sizes('c.width=w=120;c.height=68'), [120, 68]);
  assert.deepEqual(sizes('c.width|=0'), [1920, 1080]);
  assert.deepEqual(sizes('c.width=0.5'), [0, 1080]);
  assert.deepEqual(sizes('c.width=-1'), [300, 1080]);
  const [empty] = renderDweet('c.width=0', [0]);
  assert.equal(empty.data.length, 0);
});

test('c.style takes properties and whole strings without touching the bitmap', () => {
  const [f] = renderDweet('c.style.filter="invert(1)";c.style.background="#ff0";x.fillRect(0,0,1,1)', [0]);
  assert.equal(f.style.filter, 'invert(1)');
  assert.deepEqual(pixel(f, 0, 0), [0, 0, 0, 255]);
  const [g] = renderDweet('c.style="filter:invert(1"', [0]);
  assert.equal(g.style.cssText, 'filter:invert(1');
  assert.equal(g.error, null);
});

test('drawImage of the canvas onto itself draws a snapshot', () => {
  const code = 'c.width=20;c.height=1;for(i=0;i<10;i++){x.fillStyle=R(i*20,0,0);x.fillRect(i,0,1,1)}x.drawImage(c,1,0)';
  const [f] = renderDweet(code, [0]);
  const reds = [];
  for (let i = 0; i < 12; i++) reds.push(pixel(f, i, 0)[0]);
  assert.deepEqual(reds, [0, 0, 20, 40, 60, 80, 100, 120, 140, 160, 180, 0]);
});

test('an exception is recorded and u goes on being called', () => {
  const r = new DweetRunner('u.n=(u.n|0)+1;if(frame==2)throw new Error("boom");x.fillRect(0,0,1,1)');
  assert.equal(r.step(), null);
  assert.match(r.step(), /boom/);
  assert.equal(r.step(), null);
  assert.equal(r.global.u.n, 3);
  const bad = renderDweet('for(;;', [0, 1]);
  assert.match(bad[1].error, /SyntaxError/);
});

test('a frame past the time limit pauses the dweet, keeping what it drew', () => {
  const r = new DweetRunner('u.n=(u.n|0)+1;x.fillRect(frame,0,1,1);if(frame==2)for(;;);', { timeoutMs: 50 });
  r.step();
  assert.match(r.step(), /timed out/);
  r.step();
  assert.equal(r.global.u.n, 2, 'no call after the pause');
  // As with the site's loopbuster, what the stopped frame drew before the limit stays.
  const f = r.pixels();
  assert.deepEqual([pixel(f, 1, 0)[3], pixel(f, 2, 0)[3], pixel(f, 3, 0)[3]], [255, 255, 0]);
});

test('the dweet runs on an ordinary global object of its own realm', () => {
  const r = new DweetRunner('k=1;u.same=globalThis===window&&window===self;u.g=globalThis;u.d=Object.getOwnPropertyDescriptor(globalThis,"k")');
  r.step();
  // No contextified proxy in between: the dweet's globalThis is the runner's global itself, so an
  // implicit global is a plain property on it (a vm proxy costs ~30x on global-heavy dweets).
  assert.equal(r.global.u.g, r.global);
  assert.equal(r.global.u.same, true);
  assert.deepEqual(plain(r.global.u.d), { value: 1, writable: true, enumerable: true, configurable: true });
  assert.notEqual(r.global.Math, Math, 'its own Math, not Node\'s');
  assert.equal(r.global.u instanceof r.global.Function, true, 'u belongs to the dweet realm');
});

test('Math.random can be seeded per dweet', () => {
  const code = 'u.v=(u.v||[]);u.v.push(Math.random())';
  const run = (seed) => {
    const r = new DweetRunner(code, { seed });
    for (let k = 0; k < 3; k++) r.step();
    return plain(r.global.u.v);
  };
  assert.deepEqual(run(7), run(7));
  assert.notDeepEqual(run(7), run(8));
  const g = seededRandom(7);
  assert.deepEqual(run(7), [g(), g(), g()]);
  assert.ok(run(7).every((v) => v >= 0 && v < 1));
  assert.match(Math.random.toString(), /native code/, "Node's own Math.random is untouched");
});
