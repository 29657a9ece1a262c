//! Times `stroke()` of the fuzzer's slow input, reduced: an arc under a huge skew on a 64x48
//! canvas (docs/limits.md). Before the guard capped the stroker's resolution
//! scale, tiny-skia's stroker chased a tolerance finer than f32 and emitted millions of
//! segments. Run: `cargo run --profile test --example skewed_stroke`.

use dweet::Context;
use std::time::Instant;

fn main() {
    for (skew, (cx, cy, r)) in [
        (1e6, (30.0, 0.0, 10.0)),
        (1e8, (30.0, 0.0, 10.0)),
        (1e13, (30.0, 0.0, 10.0)),
        (3.3e16, (0.0, 0.0, 1.0)),
    ] {
        let mut x = Context::with_size(64, 48);
        x.transform(1.0, 0.0, skew, 1.0, 0.0, 0.0);
        x.arc(cx, cy, r, 0.0, 6.3, false);
        let start = Instant::now();
        x.stroke();
        println!(
            "skew {skew:e}, arc({cx}, {cy}, {r}): stroke() {:.3} ms",
            start.elapsed().as_secs_f64() * 1e3
        );
    }
}
