//! Error against run time (`dweet converge`): the error falls as photons grow, the `ideal`
//! model's fitted slope is -0.5 within a justified band, the rows do not depend on the thread
//! count, the reference's halves are independent samples (for `dweet` too, whose halves differ
//! only in `t`), the cache is keyed and reused, and the window's estimate tracks the error.
//!
//! Sizes are small (2000 photons per call, runs of at most 128 000 photons, references of
//! 4 M), so the file runs in seconds with the test profile's optimisation.

use dweet::photon::converge::{self, ConvergeConfig, Report};
use dweet::photon::models::ModelKind;
use dweet::photon::reference::{self, RefKey, Reference};
use dweet::photon::{Config, PhotonDweet};
use dweet::{Context, Dweet};
use std::sync::OnceLock;

const PER_CALL: u64 = 2000;

fn cfg(model: ModelKind, threads: usize, max_photons: u64, seed: u64) -> ConvergeConfig {
    ConvergeConfig {
        model,
        scale: 1,
        per_call: PER_CALL,
        threads,
        seconds: 600.0,
        max_photons: Some(max_photons),
        seed,
    }
}

/// The `ideal` reference of 4 M photons, built once for the whole file (no cache).
fn ideal_ref() -> &'static Reference {
    static R: OnceLock<Reference> = OnceLock::new();
    R.get_or_init(|| {
        let key = RefKey::new(ModelKind::Ideal, 1, PER_CALL, 4_000_000).unwrap();
        reference::build(key, 0, |_, _| {}).unwrap()
    })
}

fn run(c: &ConvergeConfig, r: &Reference) -> Report {
    converge::run(c, r, None, |_| {}).unwrap()
}

#[test]
fn error_falls_as_photons_grow() {
    let rep = run(&cfg(ModelKind::Ideal, 0, 128_000, 0), ideal_ref());
    let rows = &rep.rows;
    assert_eq!(rows.first().unwrap().photons, PER_CALL);
    assert_eq!(rows.last().unwrap().photons, 128_000);
    assert!(rows.len() >= 10, "{} rows", rows.len());
    for w in rows.windows(2) {
        assert!(w[1].photons > w[0].photons);
        assert!(
            w[1].rel_rmse < w[0].rel_rmse,
            "error rose from {} to {} photons",
            w[0].photons,
            w[1].photons
        );
        assert!(w[1].psnr > w[0].psnr);
        assert!(w[1].steps > w[0].steps && w[1].seconds >= w[0].seconds);
    }
    // 64 times the photons: an eighth of the error, give or take the reference's share.
    let ratio = rows.last().unwrap().rel_rmse_net / rows.first().unwrap().rel_rmse_net;
    assert!((0.10..0.16).contains(&ratio), "{ratio}");
}

/// The band: across seeds 0..8 of this very run (release build, `dweet converge photon
/// --model ideal --photons 2000 --max-photons 128000 --ref-photons 4000000 --seed S`), the
/// slopes had mean -0.502 and standard deviation 0.009. The reference's noise is removed
/// from each row (`rel_rmse_net`) and is at most a third of the error in every fitted row,
/// so what is left is the run's own scatter: ±0.04 is over four standard deviations.
#[test]
fn ideal_slope_is_minus_one_half() {
    for seed in [0, 1] {
        let rep = run(&cfg(ModelKind::Ideal, 0, 128_000, seed), ideal_ref());
        let fitted = rep.rows.iter().filter(|r| r.fitted).count();
        assert!(fitted >= 10, "only {fitted} rows fitted");
        assert!(
            (rep.slope + 0.5).abs() < 0.04,
            "seed {seed}: slope {}",
            rep.slope
        );
    }
}

#[test]
fn rows_do_not_depend_on_the_thread_count() {
    let r = ideal_ref();
    for model in [ModelKind::Ideal, ModelKind::Cube] {
        let one = run(&cfg(model, 1, 40_000, 0), r);
        let two = run(&cfg(model, 2, 40_000, 0), r);
        assert_eq!(one.rows.len(), two.rows.len());
        for (a, b) in one.rows.iter().zip(&two.rows) {
            let strip = |r: &converge::Row| (r.frames, r.photons, r.steps, r.fitted);
            assert_eq!(strip(a), strip(b), "{model}");
            // Bit-equal errors: the counts are the same, whatever thread traced them.
            assert_eq!(a.rel_rmse.to_bits(), b.rel_rmse.to_bits(), "{model}");
            assert_eq!(a.psnr.to_bits(), b.psnr.to_bits());
            assert_eq!(a.estimate.to_bits(), b.estimate.to_bits());
        }
        assert_eq!(one.slope.to_bits(), two.slope.to_bits());
    }
    // The reference itself is the same for any thread count.
    let key = RefKey::new(ModelKind::Cube, 1, PER_CALL, 40_000).unwrap();
    let a = reference::build(key, 1, |_, _| {}).unwrap();
    let b = reference::build(key, 2, |_, _| {}).unwrap();
    assert_eq!(a.halves, b.halves);
}

/// Against an independent reference of R photons, a run of N photons has expected squared
/// error c/N + c/R, where c/R is the reference's noise² as measured from its halves. So the
/// halves' difference must predict the run's error. It would not if the halves (or the run)
/// shared randomness: for `dweet`, whose halves differ only in `t`, this is the check that
/// offsetting `t` gives independent samples.
#[test]
fn reference_halves_are_independent_samples() {
    let dweet_key = RefKey::new(ModelKind::Dweet, 1, PER_CALL, 2_000_000).unwrap();
    let dweet_ref = reference::build(dweet_key, 0, |_, _| {}).unwrap();
    for (model, r) in [
        (ModelKind::Ideal, ideal_ref()),
        (ModelKind::Dweet, &dweet_ref),
    ] {
        let rep = run(&cfg(model, 0, 100_000, 0), r);
        let noise = rep.ref_noise;
        assert!(noise > 0.0 && noise < 0.1, "{model}: {noise}");
        // Half against half is twice the whole's noise.
        assert!(
            (r.halves_rel_rmse() / (2.0 * noise) - 1.0).abs() < 0.05,
            "{model}"
        );
        for row in rep.rows.iter().filter(|r| r.photons >= 20_000) {
            let predicted = noise * (r.photons() as f64 / row.photons as f64 + 1.0).sqrt();
            let q = row.rel_rmse / predicted;
            assert!(
                (0.9..1.1).contains(&q),
                "{model} at {} photons: error {} against {predicted} predicted",
                row.photons,
                row.rel_rmse
            );
        }
    }
}

#[test]
fn reference_is_cached_by_key() {
    let dir = std::env::temp_dir().join(format!("dweet-converge-cache-{}", std::process::id()));
    let key = RefKey::new(ModelKind::Cube, 1, PER_CALL, 20_000).unwrap();
    let built = reference::load_or_build(key, &dir, 0, |_, _| {}).unwrap();
    assert!(!built.loaded);
    let path = built.path.clone().unwrap();
    assert!(path.starts_with(&dir) && path.exists());
    let again = reference::load_or_build(key, &dir, 0, |_, _| {}).unwrap();
    assert!(again.loaded);
    assert_eq!(again.halves, built.halves);
    // Another photon count is another file, built anew.
    let more = RefKey::new(ModelKind::Cube, 1, PER_CALL, 40_000).unwrap();
    let other = reference::load_or_build(more, &dir, 0, |_, _| {}).unwrap();
    assert!(!other.loaded && other.path.as_ref() != Some(&path));
    assert_eq!(other.photons(), 40_000);
    // No partial files are left behind.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert!(names.iter().all(|n| n.ends_with(".bin")));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The window title's estimate (half split) against the real error (reference noise
/// removed): within 15% from the second call on, within 8% once the error is under 50%.
#[test]
fn window_estimate_tracks_the_error() {
    let rep = run(&cfg(ModelKind::Ideal, 0, 512_000, 3), ideal_ref());
    let mut checked = 0;
    for row in rep.rows.iter().skip(1) {
        let q = row.estimate / row.rel_rmse_net;
        let band = if row.rel_rmse_net < 0.5 { 0.08 } else { 0.15 };
        assert!((q - 1.0).abs() < band, "{} photons: {q}", row.photons);
        checked += 1;
    }
    assert!(checked >= 12, "{checked}");
    // And it is in the status line the window shows.
    let mut d = PhotonDweet::new(Config {
        model: ModelKind::Ideal,
        photons: PER_CALL,
        ..Config::default()
    })
    .unwrap();
    let mut x = Context::new();
    assert!(!d.status().unwrap().contains("err~"));
    for n in 0..8 {
        d.frame(dweet::clock::t_of(n), &mut x);
    }
    let status = d.status().unwrap();
    let shown: f64 = status
        .split("err~")
        .nth(1)
        .and_then(|s| s.trim_end_matches('%').parse().ok())
        .unwrap_or_else(|| panic!("no error in {status:?}"));
    let now = 100.0 * d.error_estimate().unwrap();
    assert!((shown - now).abs() < 0.05 * now + 0.06, "{shown} vs {now}");
}

#[test]
fn converge_command_writes_table_json_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("dweet-converge-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png) = (dir.join("rows.csv"), dir.join("plot.png"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["converge", "photon", "--seconds", "60", "--model", "cube"])
        .args(["--photons", "2000", "--max-photons", "32000"])
        .args(["--ref-photons", "400000", "--json", "--cache-dir"])
        .arg(dir.join("cache"))
        .arg("--csv")
        .arg(&csv)
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["model"], "cube");
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(rows.last().unwrap()["photons"], 32000);
    for k in ["seconds", "photons", "rel_rmse", "psnr"] {
        assert!(rows[0][k].is_number(), "{k}");
    }
    assert!(j["slope"].as_f64().unwrap() < -0.3);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), rows.len() + 1);
    assert!(text.starts_with("seconds,frames,photons"));
    let img = tiny_skia::Pixmap::load_png(&png).unwrap();
    assert_eq!((img.width(), img.height()), (900, 600));
    // The table form, from the cached reference, and a clear error for a bad model.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["converge", "photon", "--seconds", "60", "--model", "cube"])
        .args(["--photons", "2000", "--max-photons", "8000"])
        .args(["--ref-photons", "400000", "--cache-dir"])
        .arg(dir.join("cache"))
        .output()
        .unwrap();
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("loaded") && table.contains("fitted slope"),
        "{table}"
    );
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["converge", "photon", "--seconds", "1", "--model", "nope"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--model"));
    let _ = std::fs::remove_dir_all(&dir);
}
