//! "Paths with millions of points" (issue 5): a 1M-point `lineTo` path, built, filled and
//! stroked on the 1920x1080 canvas, as a spiral (long, mostly disjoint edges). The zigzag whose
//! edges cross the whole canvas (the scan converter's worst case, tens of seconds) is timed once
//! by `examples/big_path.rs` instead.
//!
//! Run: `cargo bench --no-default-features --bench big_path -- --warm-up-time 1 --measurement-time 5`
//! (add `--profile test` for the test profile's figure).

use criterion::{criterion_group, criterion_main, Criterion};
use dweet::Context;
use std::hint::black_box;

const N: usize = 1_000_000;

fn spiral(i: usize) -> (f64, f64) {
    let t = i as f64 / N as f64;
    let a = t * 400.0;
    (960.0 + 500.0 * t * a.cos(), 540.0 + 500.0 * t * a.sin())
}

fn build(x: &mut Context, f: fn(usize) -> (f64, f64)) {
    x.begin_path();
    for i in 0..N {
        let (a, b) = f(i);
        x.line_to(black_box(a), b);
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("path_1m");
    g.sample_size(10);
    for (name, f) in [("spiral", spiral as fn(usize) -> (f64, f64))] {
        let mut x = Context::new();
        g.bench_function(format!("{name}/build"), |b| b.iter(|| build(&mut x, f)));
        build(&mut x, f);
        g.bench_function(format!("{name}/fill"), |b| b.iter(|| x.fill()));
        g.bench_function(format!("{name}/stroke"), |b| b.iter(|| x.stroke()));
        assert!(x.pixmap().unwrap().pixels().iter().any(|p| p.alpha() > 0));
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotter needs a system font this machine may not have.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
