//! One-shot timing of a 1M-point `lineTo` path (issue 5, "paths with millions of points"):
//! build, fill and stroke, for a spiral (mostly disjoint edges) and a zigzag whose edges cross
//! the whole canvas (the scan converter's worst case). The criterion version is
//! `benches/big_path.rs`; this prints one run of each, for shapes too slow to sample.
//!
//! Run: `cargo run --release --no-default-features --example big_path [points]`.

use dweet::Context;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let shapes: [(&str, Box<dyn Fn(usize) -> (f64, f64)>); 2] = [
        (
            "spiral",
            Box::new(move |i| {
                let t = i as f64 / n as f64;
                let a = t * 400.0;
                (960.0 + 500.0 * t * a.cos(), 540.0 + 500.0 * t * a.sin())
            }),
        ),
        (
            "zigzag",
            Box::new(|i| ((i % 1920) as f64 + 0.5, ((i * 7919) % 1080) as f64)),
        ),
    ];
    for (name, f) in &shapes {
        let mut x = Context::new();
        let t0 = Instant::now();
        x.begin_path();
        for i in 0..n {
            let (a, b) = f(i);
            x.line_to(a, b);
        }
        let t1 = Instant::now();
        x.fill();
        let t2 = Instant::now();
        x.stroke();
        let t3 = Instant::now();
        println!(
            "{name}: {n} points: build {:.3} s, fill {:.3} s, stroke {:.3} s",
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            (t3 - t2).as_secs_f64()
        );
    }
}
