//! How fast the photon dweet converges, read from code: build a reference, run the dweet, and
//! print its error against photons, next to the window's own estimate and the 1/√photons law.
//!
//! Run with `cargo run --example photon_convergence` (a few seconds, even in debug: the
//! reference is 1 M photons and is not cached). `cargo run --release --example
//! photon_convergence -- dweet 4000000` measures the faithful model against a larger reference.

use dweet::photon::converge::{self, ConvergeConfig};
use dweet::photon::models::ModelKind;
use dweet::photon::reference::{self, RefKey};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let model = ModelKind::parse(args.next().as_deref().unwrap_or("ideal"))?;
    let ref_photons: u64 = args.next().map_or(Ok(1_000_000), |s| s.parse())?;
    let per_call = 2000;

    // The same model and scene with independent randomness, in two halves.
    let key = RefKey::new(model, 1, per_call, ref_photons)?;
    let r = reference::build(key, 0, |_, _| {})?;
    println!(
        "{model}: reference of {} photons, its own rel RMSE {:.4}",
        r.photons(),
        r.noise()
    );

    // A run of a tenth of the reference's photons, judged after calls 1, 2, 4, 5, 8, ...
    let cfg = ConvergeConfig {
        model,
        scale: 1,
        per_call,
        threads: 0,
        seconds: f64::INFINITY,
        max_photons: Some(ref_photons / 10),
        seed: 0,
    };
    println!("  photons  rel_rmse  net_rmse  estimate  1/sqrt(n) law");
    let mut first = None;
    let rep = converge::run(&cfg, &r, None, |row| {
        let (n0, e0) = *first.get_or_insert((row.photons as f64, row.rel_rmse_net));
        println!(
            "{:9} {:9.4} {:9.4} {:9.4} {:9.4}",
            row.photons,
            row.rel_rmse,
            row.rel_rmse_net,
            row.estimate,
            e0 * (n0 / row.photons as f64).sqrt()
        );
    })?;
    println!("fitted log-log slope {:.3} (1/sqrt(n): -0.5)", rep.slope);
    Ok(())
}
