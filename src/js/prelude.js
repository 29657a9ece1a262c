// The seeded Math.random that dweet's JavaScript engine and the Node comparison harness both
// install before a dweet runs, so the two draw the same numbers: mulberry32, a 32-bit
// generator written with Math.imul and |0, whose results are exact in any JS engine.
// Call it as `(prelude)(seed)`; the same seed gives the same sequence from the first call.
(function (seed) {
  var a = seed | 0;
  Math.random = function random() {
    a = (a + 0x6D2B79F5) | 0;
    var t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
})
