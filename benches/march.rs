//! The march kernels: the fast model's closed-form flights (photon by photon, and four at a time
//! in AVX2 lanes) and the lanes model's f32 lanes against the scalar f64 kernel (`ideal`, the
//! model it mirrors), and the faithful `dweet` model, in march steps per second.
//!
//! Run: `cargo bench --bench march -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use dweet::photon::march::{cell_of, fly, Event, Limits};
use dweet::photon::models::{fast, ideal::IdealModel, lanes, Model, ModelKind};
use dweet::photon::scene::Scene;
use dweet::photon::{Config, PhotonDweet};
use std::hint::black_box;

const PHOTONS: u64 = 2048;

fn ideal_scalar(s: &Scene, hits: &mut Vec<[i32; 3]>) -> u64 {
    let mut steps = 0;
    for i in 0..PHOTONS {
        let mut m = IdealModel::new(0, i);
        let (off, step) = m.emit();
        let start = [0, 1, 2].map(|a| s.light[a] + off[a]);
        let f = fly(
            |p| s.solid(p),
            &mut m,
            start,
            step,
            Limits::default(),
            |e| {
                if let Event::Hit(p) = e {
                    hits.push(cell_of(p));
                }
                true
            },
        );
        steps += f.steps;
    }
    steps
}

fn bench(c: &mut Criterion) {
    let s = Scene::dweet();
    let mut hits = Vec::with_capacity(16 * PHOTONS as usize);
    let mut g = c.benchmark_group("march");

    let steps = fast::trace_range(&s, 0, 0, PHOTONS, Limits::default(), &mut hits).steps;
    g.throughput(Throughput::Elements(steps));
    g.bench_function("fast_closed_form_2048_photons", |b| {
        b.iter(|| {
            hits.clear();
            black_box(fast::trace_range(
                &s,
                0,
                0,
                PHOTONS,
                Limits::default(),
                &mut hits,
            ))
        })
    });

    #[cfg(target_arch = "x86_64")]
    if dweet::photon::models::fast_x4::available() {
        use dweet::photon::models::fast_x4;
        g.bench_function("fast_closed_form_x4_avx2_2048_photons", |b| {
            b.iter(|| {
                hits.clear();
                black_box(fast_x4::trace_range(
                    &s,
                    0,
                    0,
                    PHOTONS,
                    Limits::default(),
                    &mut hits,
                ))
            })
        });
    }

    hits.clear();
    let steps = lanes::trace_range(&s, 0, 0, PHOTONS, Limits::default(), &mut hits).steps;
    g.throughput(Throughput::Elements(steps));
    g.bench_function("lanes_f32_2048_photons", |b| {
        b.iter(|| {
            hits.clear();
            black_box(lanes::trace_range(
                &s,
                0,
                0,
                PHOTONS,
                Limits::default(),
                &mut hits,
            ))
        })
    });

    hits.clear();
    let steps = ideal_scalar(&s, &mut hits);
    g.throughput(Throughput::Elements(steps));
    g.bench_function("ideal_scalar_f64_2048_photons", |b| {
        b.iter(|| {
            hits.clear();
            black_box(ideal_scalar(&s, &mut hits))
        })
    });

    // The faithful model, sequential: 8320 photons (one frame's) per iteration, into its map.
    let mut d = PhotonDweet::new(Config {
        model: ModelKind::Replay,
        ..Config::default()
    })
    .unwrap();
    let before = d.steps();
    d.trace(8320);
    g.throughput(Throughput::Elements(d.steps() - before));
    g.bench_function("dweet_8320_photons", |b| {
        b.iter(|| d.trace(black_box(8320)))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotter needs a system font this machine may not have.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
