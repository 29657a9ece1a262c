//! The `dweet` model's feedback PRNG `S(X*1e3+t)*1e4%1` over long runs: its quality at
//! `t` = 0, an hour, a day, a year and past where f64 precision breaks it, and what each does
//! to the image (error against a cached `dweet` reference).
//!
//! `cargo run --profile test --example photon_prng -- [FRAMES] [REF_PHOTONS]` (defaults 60
//! frames of 8320 photons for the PRNG, 200 frames for the image, a 2^24-photon reference,
//! cached like `dweet converge`'s). Prints two markdown tables.

use dweet::photon::feedback::{image_error, sample, Quality, DAY, HOUR, YEAR};
use dweet::photon::models::ModelKind;
use dweet::photon::reference::{self, RefKey};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let frames: u64 = args.next().map_or(Ok(60), |s| s.parse())?;
    let ref_photons: u64 = args.next().map_or(Ok(1 << 24), |s| s.parse())?;
    let ts = [
        ("0", 0.0),
        ("1 hour", HOUR),
        ("1 day", DAY),
        ("1 year", YEAR),
        ("1e10", 1e10),
        ("1e13", 1e13),
        ("1e14", 1e14),
        ("2^53/60 (last exact frame)", 2f64.powi(53) / 60.0),
        ("2e14", 2e14),
        ("1e15", 1e15),
        ("1e16", 1e16),
        ("1e17", 1e17),
        ("1e19", 1e19),
        ("2^70", 2f64.powi(70)),
    ];
    println!("PRNG over {frames} calls of 8320 photons from t0 (chi-square 0.1% limit 103.5):\n");
    println!("| t0 (s) | values | distinct | distinct photon starts | chi² uniform | chi² formula | lag-1 corr | passes |");
    println!("|---|---:|---:|---:|---:|---:|---:|---|");
    for (name, t0) in ts {
        let q = Quality::of(&sample(t0, frames, 8320));
        println!(
            "| {name} | {} | {} | {} of {} | {:.0} | {:.1} | {:.5} | {} |",
            q.values,
            q.distinct,
            q.distinct_starts,
            q.photons,
            q.chi2_uniform,
            q.chi2,
            q.serial,
            if q.passes() { "yes" } else { "no" }
        );
    }
    let key = RefKey::new(ModelKind::Replay, 1, 8320, ref_photons)?;
    // The cache `dweet converge` uses by default when DWEET_CACHE_DIR is set, else target's.
    let cache = std::env::var_os("DWEET_CACHE_DIR")
        .map_or("target/dweet-cache".into(), std::path::PathBuf::from);
    let r = reference::load_or_build(key, &cache, 0, |_, _| {})?;
    let image_frames = frames * 10 / 3;
    println!(
        "\nImage after {image_frames} calls from t0, against a dweet reference of {} photons (its noise {:.4}):\n",
        r.photons(),
        r.noise()
    );
    println!("| t0 (s) | photons | cells lit | rel RMSE | net | run's own estimate |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (name, t0) in ts {
        let i = image_error(t0, image_frames, &r);
        println!(
            "| {name} | {} | {} | {:.4} | {:.4} | {:.4} |",
            i.photons, i.cells_lit, i.rel_rmse, i.rel_rmse_net, i.estimate
        );
    }
    Ok(())
}
