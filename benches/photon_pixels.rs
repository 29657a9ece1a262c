//! The photon dweet's pixel pass (count → tone → ink for every pixel,
//! `PhotonDweet::draw_pixels`) and the display pass into a 1920x1080 frame, at scales 1, 4
//! and 15, after 2 M photons of the fast model. Run: `cargo bench --bench photon_pixels`.

use criterion::{criterion_group, criterion_main, Criterion};
use dweet::photon::models::ModelKind;
use dweet::photon::{Config, PhotonDweet};
use dweet::Context;

fn pixel_pass(c: &mut Criterion) {
    let mut g = c.benchmark_group("photon_pixels");
    g.sample_size(20);
    for scale in [1, 4, 15] {
        let mut d = PhotonDweet::new(Config {
            model: ModelKind::Fast,
            scale,
            ..Config::default()
        })
        .unwrap();
        d.trace(2_000_000);
        let mut x = Context::new();
        d.draw_pixels(&mut x);
        g.bench_function(format!("pixel_pass_scale{scale}"), |b| {
            b.iter(|| d.draw_pixels(&mut x))
        });
        let mut frame = tiny_skia::Pixmap::new(1920, 1080).unwrap();
        g.bench_function(format!("pixels_and_display_1920x1080_scale{scale}"), |b| {
            b.iter(|| {
                d.draw_pixels(&mut x);
                dweet::display::render_frame_into(&x, &mut frame);
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotter needs a system font this machine may not have.
    config = Criterion::default().without_plots();
    targets = pixel_pass
}
criterion_main!(benches);
