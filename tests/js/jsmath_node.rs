//! `dweet::jsmath` against Node 20's V8, bit for bit: `Math.sin`, `Math.cos`, `Math.tan` on
//! 150k arguments each and `Math.pow` / `**` on 150k pairs, spread over the ranges dweets use
//! (small angles, `t*1e3`-like values up to 1e5, multiples of π/2 and their neighbours, the
//! medium range up to 2^19·π/2, huge and negative arguments; pow with fractional, integer,
//! negative and special exponents). Node computes the results from a binary file of the
//! arguments; every one of ours must have the same bits (NaN matches any NaN). For the record
//! the test prints how often `libm` and the C library (`f64` methods) differ from V8.
//!
//! Without `node` on PATH the test is skipped with a printed reason, unless
//! `DWEET_REQUIRE_NODE=1`, where it fails instead.

use std::path::PathBuf;
use std::process::Command;

/// Node's side: reads `[count, ...f64 args]` for each function and writes the results.
const NODE_SCRIPT: &str = r#"
const fs = require('fs');
const [inPath, outPath] = process.argv.slice(-2);
const buf = fs.readFileSync(inPath);
const a = new Float64Array(buf.buffer, buf.byteOffset, buf.length / 8);
const n = a.length / 5;
const out = new Float64Array(n * 5);
for (let i = 0; i < n; i++) {
  out[i] = Math.sin(a[i]);
  out[n + i] = Math.cos(a[n + i]);
  out[2 * n + i] = Math.tan(a[2 * n + i]);
}
for (let i = 0; i < n; i++) {
  const x = a[3 * n + i], y = a[4 * n + i];
  out[3 * n + i] = Math.pow(x, y);
  const e = x ** y;
  if (!Object.is(e, out[3 * n + i])) { console.error('** differs from Math.pow', x, y); process.exit(2); }
  out[4 * n + i] = 0;
}
fs.writeFileSync(outPath, Buffer.from(out.buffer));
"#;

/// A small deterministic PRNG (xorshift64*), uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    /// Log-uniform magnitude in [10^a, 10^b), random sign.
    fn log(&mut self, a: f64, b: f64) -> f64 {
        let m = 10f64.powf(self.range(a, b));
        if self.next() < 0.5 {
            -m
        } else {
            m
        }
    }
}

const N: usize = 150_000;

/// Arguments for sin, cos, tan.
fn trig_args(seed: u64) -> Vec<f64> {
    let mut r = Rng(seed);
    let pi2 = std::f64::consts::FRAC_PI_2;
    let mut v = vec![
        0.0,
        -0.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        5e-324,
        -5e-324,
        1e-300,
        f64::MAX,
        -f64::MAX,
        f64::MIN_POSITIVE,
    ];
    let mut i = 0u64;
    while v.len() < N {
        let x = match i % 10 {
            0 => r.range(-7.0, 7.0),                                // angles
            1 => r.range(-1e-3, 1e-3),                              // tiny
            2 => (r.range(0.0, 120.0) * 60.0).round() / 60.0 * 1e3, // t*1e3 at frame times
            3 => r.range(1e3, 1e5) * if r.next() < 0.3 { -1.0 } else { 1.0 },
            4 => {
                // multiples of π/2 and their neighbours
                let k = (r.range(-3e5, 3e5)).round();
                let m = k * pi2;
                let d = (r.next() * 5.0) as i64 - 2;
                f64::from_bits((m.to_bits() as i64 + d) as u64)
            }
            5 => r.range(1e5, 823_550.0), // medium range
            6 => r.log(5.9, 9.0),         // just past 2^19·π/2 and up
            7 => r.log(9.0, 22.0),        // huge
            8 => r.log(22.0, 308.0),      // enormous
            _ => r.range(-1e2, 1e2) + r.range(0.0, 2.0) * 1e4, // x*k+t style
        };
        v.push(x);
        i += 1;
    }
    v
}

/// (base, exponent) pairs for pow.
fn pow_args() -> (Vec<f64>, Vec<f64>) {
    let mut r = Rng(0x9E37_79B9_7F4A_7C15);
    let (nan, inf) = (f64::NAN, f64::INFINITY);
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        -0.5,
        2.0,
        -2.0,
        3.0,
        -3.0,
        nan,
        inf,
        -inf,
        5e-324,
        1e308,
        -8.0,
        1.0 / 3.0,
        1e-300,
    ];
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for &a in &specials {
        for &b in &specials {
            xs.push(a);
            ys.push(b);
        }
    }
    let mut i = 0u64;
    while xs.len() < N {
        let (x, y) = match i % 10 {
            0 => (r.range(0.0, 10.0), r.range(-3.0, 3.0)), // fractional exponents
            1 => (r.range(0.0, 2.0), r.range(-30.0, 30.0)),
            2 => (r.range(-20.0, 20.0), (r.range(-12.0, 12.0)).round()), // integer exponents
            3 => (r.range(0.0, 1e4), r.range(-2.0, 2.0)),                // big bases
            4 => (r.log(-300.0, 300.0).abs(), r.range(-1.5, 1.5)),
            5 => (r.range(0.9, 1.1), r.range(-1e4, 1e4)), // near 1, big exponents
            6 => (r.range(-100.0, 100.0), (r.range(-40.0, 40.0)).round()),
            7 => (r.range(0.0, 3.0), 1.0 / (r.range(1.0, 8.0)).round()), // roots
            8 => ((r.range(-1e3, 1e3)).round(), (r.range(0.0, 8.0)).round()), // integer powers
            _ => (r.log(-5.0, 5.0), r.range(-400.0, 400.0)),             // over/underflow
        };
        xs.push(x);
        ys.push(y);
        i += 1;
    }
    (xs, ys)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Node's results, or why they are unavailable.
fn node_results(args: &[f64]) -> Result<Vec<f64>, String> {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (inp, out) = (dir.join("jsmath_in.bin"), dir.join("jsmath_out.bin"));
    let bytes: Vec<u8> = args.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(&inp, bytes).unwrap();
    let o = Command::new("node")
        .arg("-e")
        .arg(NODE_SCRIPT)
        .arg(&inp)
        .arg(&out)
        .output()
        .map_err(|e| format!("node is not installed ({e})"))?;
    assert!(
        o.status.success(),
        "node failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let b = std::fs::read(&out).unwrap();
    Ok(b.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect())
}

#[test]
fn jsmath_matches_node_bit_for_bit() {
    let required = std::env::var("DWEET_REQUIRE_NODE").is_ok_and(|v| v == "1");
    let (sa, ca, ta) = (trig_args(1), trig_args(2), trig_args(3));
    let (px, py) = pow_args();
    let mut all = Vec::with_capacity(5 * N);
    for v in [&sa, &ca, &ta, &px, &py] {
        all.extend_from_slice(v);
    }
    let node = match node_results(&all) {
        Ok(r) => r,
        Err(why) => {
            assert!(!required, "DWEET_REQUIRE_NODE=1 but {why}");
            eprintln!("skipping the jsmath check against Node: {why}");
            return;
        }
    };
    assert_eq!(node.len(), 5 * N);

    type Un = fn(f64) -> f64;
    let trig: [(&str, &[f64], Un, Un, Un); 3] = [
        ("sin", &sa, dweet::jsmath::sin, libm::sin, f64::sin),
        ("cos", &ca, dweet::jsmath::cos, libm::cos, f64::cos),
        ("tan", &ta, dweet::jsmath::tan, libm::tan, f64::tan),
    ];
    let mut failures = Vec::new();
    for (k, (name, args, ours, lm, sys)) in trig.into_iter().enumerate() {
        let want = &node[k * N..(k + 1) * N];
        let (mut bad, mut bad_libm, mut bad_sys) = (0, 0, 0);
        let mut first = None;
        for (&x, &w) in args.iter().zip(want) {
            if !same(ours(x), w) {
                bad += 1;
                first.get_or_insert((x, w, ours(x)));
            }
            bad_libm += !same(lm(x), w) as u32;
            bad_sys += !same(sys(x), w) as u32;
        }
        eprintln!("{name}: {N} arguments; differ from V8: ours {bad}, libm {bad_libm}, f64::{name} {bad_sys}");
        if bad > 0 {
            failures.push(format!(
                "{name}: {bad} differ, first {first:?} (arg, V8, ours)"
            ));
        }
    }
    let want = &node[3 * N..4 * N];
    let (mut bad, mut bad_libm, mut bad_sys) = (0, 0, 0);
    let mut first = None;
    for ((&x, &y), &w) in px.iter().zip(&py).zip(want) {
        let ours = dweet::jsmath::pow(x, y);
        if !same(ours, w) {
            bad += 1;
            first.get_or_insert((x, y, w, ours));
        }
        bad_libm += !same(libm::pow(x, y), w) as u32;
        bad_sys += !same(x.powf(y), w) as u32;
    }
    eprintln!("pow: {N} pairs; differ from V8: ours {bad}, libm {bad_libm}, f64::powf {bad_sys}");
    if bad > 0 {
        failures.push(format!(
            "pow: {bad} differ, first {first:?} (x, y, V8, ours)"
        ));
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
