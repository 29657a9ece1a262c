//! f32 against f64 positions (issue 5): the `lanes` model marches `ideal`'s photons, the same
//! random numbers, with f32 positions; `fast` solves the same flights in f64. With the same
//! photons on both sides, the difference of two images is only what the arithmetic changed:
//! part noise (landings moved to a neighbouring cell at random, which falls as 1/√N like any
//! noise) and part bias (landings moved one way, which does not fall). Measuring it at two
//! photon counts tells the two apart.
//!
//! The larger measurement (scale 1 to 16 M photons, scale 15) is `#[ignore]`d; run it with
//! `cargo test --release --test photon_precision -- --ignored --nocapture`.

use dweet::photon::error::rel_rmse;
use dweet::photon::models::ModelKind;
use dweet::photon::{Config, PhotonDweet};

/// The images of `model` after each of `ns` photons, cumulative: counts summed over blocks of
/// `scale` x `scale` pixels (one pixel of the dweet's own 128-wide image), over the blocks
/// that see a surface. At scale 1 a block is a pixel.
fn images(model: ModelKind, scale: u32, seed: u64, ns: &[u64]) -> Vec<Vec<u32>> {
    let mut d = PhotonDweet::new(Config {
        model,
        scale,
        seed,
        ..Config::default()
    })
    .unwrap();
    let (w, k) = (d.table().width as usize, scale as usize);
    let blocks = |d: &PhotonDweet| {
        let mut sums = vec![None; (w / k) * (d.table().rows as usize / k + 1)];
        for (i, c) in d.table().cells.iter().enumerate() {
            if let Some(c) = c {
                let b = (i / w / k) * (w / k) + (i % w) / k;
                *sums[b].get_or_insert(0) += d.map().get(*c);
            }
        }
        sums.into_iter().flatten().collect::<Vec<u32>>()
    };
    ns.iter()
        .map(|&n| {
            d.trace(n - d.emitted());
            blocks(&d)
        })
        .collect()
}

/// For each count in `ns`: (model against ideal on the same photons, ideal against ideal on
/// other photons), both as the relative RMSE of the images.
fn differences(model: ModelKind, scale: u32, ns: &[u64]) -> Vec<(f64, f64)> {
    let a = images(model, scale, 0, ns);
    let b = images(ModelKind::Ideal, scale, 0, ns);
    let other = images(ModelKind::Ideal, scale, 1, ns);
    ns.iter()
        .enumerate()
        .map(|(k, &n)| {
            (
                rel_rmse(&a[k], n, &b[k], n),
                rel_rmse(&other[k], n, &b[k], n),
            )
        })
        .collect()
}

#[test]
fn f32_positions_add_noise_not_bias_at_scale_1() {
    let ns = [250_000, 1_000_000];
    let d = differences(ModelKind::Lanes, 1, &ns);
    eprintln!("lanes - ideal, same photons / ideal - ideal, other photons: {d:?}");
    for &(same, other) in &d {
        // f32 changes far less than a different set of photons does...
        assert!(same < 0.25 * other, "{same} against {other}");
        assert!(same > 0.0);
    }
    // ...and falls as noise does: 4x the photons, about half the difference. A bias would
    // leave it where it is.
    assert!(d[1].0 < 0.65 * d[0].0, "{d:?}");
}

#[test]
fn closed_form_f64_is_the_march_to_rounding() {
    let ns = [250_000];
    let d = differences(ModelKind::Fast, 1, &ns);
    let (same, other) = d[0];
    assert!(same < 1e-3 * other, "{same} against {other}");
}

/// Prints the figures docs/photon.md quotes: both models against `ideal` at 1, 4 and 16 M photons
/// at scale 1, and at 1 and 4 M photons at scale 15 (in blocks of 15 x 15 pixels), with the
/// photons' own noise beside.
#[test]
#[ignore]
fn precision_figures() {
    for (scale, ns) in [
        (1, vec![1_000_000, 4_000_000, 16_000_000]),
        (15, vec![1_000_000, 4_000_000]),
    ] {
        for model in [ModelKind::Lanes, ModelKind::Fast] {
            let d = differences(model, scale, &ns);
            for (n, (same, other)) in ns.iter().zip(d) {
                println!(
                    "scale {scale:2} {model:5} {n:>9} photons: against ideal on the same photons \
                     {same:.5}, ideal on other photons {other:.5}, ratio {:.4}",
                    same / other
                );
            }
        }
    }
}
