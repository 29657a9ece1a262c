//! `fillRect`'s fast path against the general path (tiny-skia's rasteriser and blend), on the
//! integer-aligned opaque rects that take it: 1x1 pixels (as the photon dweet writes them) and
//! 100x100 blocks; and the legacy-blend path against the general path on the hottest dweet
//! op, a full-canvas translucent fade (`fillStyle=R(0,0,0,.1);fillRect(0,0,2e3,2e3)`), and on
//! a fractional 100x100 rect.
//!
//! Run: `cargo bench --bench fill_rect -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dweet::Context;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("fill_rect");
    for size in [1.0, 100.0] {
        let mut x = Context::new();
        x.set_fill_style("#3a7");
        let mut i = 0u32;
        g.bench_function(BenchmarkId::new("fast", size), |b| {
            b.iter(|| {
                i = (i + 7) % 1000;
                x.fill_rect(black_box(i as f64), black_box(300.0), size, size);
            })
        });
        let mut y = Context::new();
        y.set_fill_style("#3a7");
        g.bench_function(BenchmarkId::new("general", size), |b| {
            b.iter(|| {
                i = (i + 7) % 1000;
                y.fill_rect_general(black_box(i as f64), black_box(300.0), size, size);
            })
        });
        assert_eq!(
            x.pixmap().unwrap().pixel(500, 300),
            y.pixmap().unwrap().pixel(500, 300)
        );
    }
    for (name, x0, size) in [("fade", 0.0, 2e3), ("frac100", 10.25, 100.5)] {
        let mut x = Context::new();
        x.set_fill_style("rgba(0,0,0,.1)");
        g.bench_function(BenchmarkId::new("legacy", name), |b| {
            b.iter(|| x.fill_rect(black_box(x0), black_box(x0), size, size))
        });
        let mut y = Context::new();
        y.set_fill_style("rgba(0,0,0,.1)");
        g.bench_function(BenchmarkId::new("general", name), |b| {
            b.iter(|| y.fill_rect_general(black_box(x0), black_box(x0), size, size))
        });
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
