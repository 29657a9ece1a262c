//! The speed half of the photon dweet: `dweet bench photon --json` reports the figures it
//! claims, and the parallel models give the same map whatever the thread count and however
//! the photons are split into calls.

use dweet::photon::models::ModelKind;
use dweet::photon::{Config, PhotonDweet};
use std::process::Command;

fn bench_json(args: &[&str]) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["bench", "photon", "--json"])
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("bench --json prints JSON")
}

#[test]
fn bench_json_has_its_fields() {
    // `dweet` is the replay model's old name, still accepted; the JSON names it `replay`.
    for (model, named) in [("fast", "fast"), ("dweet", "replay")] {
        let j = bench_json(&[
            "--model",
            model,
            "--threads",
            "2",
            "--seconds",
            "0.3",
            "--repeats",
            "3",
            "--frames",
            "2",
        ]);
        assert_eq!(j["model"], named);
        assert_eq!(j["threads"], 2);
        assert_eq!(j["repeats"], 3);
        let num = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k} in {j}"));
        for k in [
            "steps_per_second",
            "photons_per_second",
            "display_ms",
            "pixels_ms",
            "frame_ms",
        ] {
            assert!(num(k) > 0.0 && num(k).is_finite(), "{k} = {}", j[k]);
        }
        let samples = j["samples"].as_array().unwrap();
        assert_eq!(samples.len(), 3);
        // The medians are medians of the samples' rates.
        let mut rates: Vec<f64> = samples
            .iter()
            .map(|s| s["steps"].as_f64().unwrap() / s["seconds"].as_f64().unwrap())
            .collect();
        rates.sort_by(f64::total_cmp);
        // (serde_json parses floats to within an ulp, not always to the printed value.)
        let rel = (num("steps_per_second") - rates[1]).abs() / rates[1];
        assert!(
            rel < 1e-12,
            "{} against {}",
            num("steps_per_second"),
            rates[1]
        );
        // Steps per photon is what the samples add up to, and it is a flight through the room
        // (a straight flight across it is over 60 steps).
        let (steps, photons) = samples.iter().fold((0.0, 0.0), |(a, b), s| {
            (
                a + s["steps"].as_f64().unwrap(),
                b + s["photons"].as_f64().unwrap(),
            )
        });
        assert!((num("steps_per_photon") - steps / photons).abs() < 1e-9);
        assert!((60.0..200.0).contains(&num("steps_per_photon")), "{j}");
        // Capped photons are reported; the closed room has none.
        assert_eq!(j["capped"].as_u64(), Some(0), "{j}");
        assert!(num("display_ms") >= num("pixels_ms"));
        // The loop that ran is named: fast's is chosen at run time (AVX2 lanes or not).
        let kernel = j["kernel"]
            .as_str()
            .unwrap_or_else(|| panic!("kernel in {j}"));
        if model == "fast" {
            assert!(kernel.starts_with("fast"), "{kernel}");
        } else {
            assert_eq!(kernel, named);
        }
    }
}

#[test]
fn bench_rejects_bad_input() {
    for (args, needle) in [
        (vec!["bench", "default"], "photon"),
        (
            vec!["bench", "photon", "--model", "nope"],
            "replay, chains, cube",
        ),
        (vec!["bench", "photon", "--seconds", "0"], "--seconds"),
        (vec!["bench", "photon", "--scale", "0"], "--scale"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

fn traced(model: ModelKind, threads: usize, chunks: &[u64]) -> PhotonDweet {
    let mut d = PhotonDweet::new(Config {
        model,
        threads,
        ..Config::default()
    })
    .unwrap();
    for &n in chunks {
        d.trace(n);
    }
    d
}

#[test]
fn maps_do_not_depend_on_threads_or_chunks() {
    for model in [
        ModelKind::Cube,
        ModelKind::Ideal,
        ModelKind::Fast,
        ModelKind::Lanes,
    ] {
        let one = traced(model, 1, &[20_000]);
        for (threads, chunks) in [(2, vec![20_000]), (3, vec![1, 2047, 7_000, 10_952])] {
            let other = traced(model, threads, &chunks);
            assert_eq!(other.threads(), threads);
            assert_eq!(one.map().cells(), other.map().cells(), "{model} {threads}");
            assert_eq!(
                (one.steps(), one.capped(), one.emitted()),
                (other.steps(), other.capped(), other.emitted()),
                "{model}"
            );
        }
        assert!(one.map().total() > 20_000, "{model}: {}", one.map().total());
    }
}

/// Counts that differ between two maps, summed over cells.
fn count_difference(a: &PhotonDweet, b: &PhotonDweet) -> u64 {
    let mut m = std::collections::BTreeMap::new();
    for (c, n) in a.map().cells() {
        *m.entry(c).or_insert(0i64) += n as i64;
    }
    for (c, n) in b.map().cells() {
        *m.entry(c).or_insert(0i64) -= n as i64;
    }
    m.values().map(|v| v.unsigned_abs()).sum()
}

#[test]
fn lanes_is_ideal_in_f32() {
    // The same random numbers with f32 positions: the maps agree closely, not exactly.
    let (lanes, ideal) = (
        traced(ModelKind::Lanes, 0, &[40_000]),
        traced(ModelKind::Ideal, 0, &[40_000]),
    );
    let diff = count_difference(&lanes, &ideal);
    let total = ideal.map().total();
    assert!(lanes.map().total().abs_diff(total) * 100 < total, "totals");
    assert!(diff * 50 < total, "{diff} of {total} counts differ");
    assert!(diff > 0, "f32 and f64 positions should differ somewhere");
}

#[test]
fn fast_is_ideal_solved() {
    // The same random numbers and f64 positions, each flight solved rather than marched: the
    // maps agree but for the rare landing the march's rounding moves (none in these photons,
    // at most a few counts), and every photon takes the same steps.
    for scale in [1, 3] {
        let run = |model| {
            let mut d = PhotonDweet::new(Config {
                model,
                scale,
                ..Config::default()
            })
            .unwrap();
            d.trace(40_000);
            d
        };
        let (fast, ideal) = (run(ModelKind::Fast), run(ModelKind::Ideal));
        let diff = count_difference(&fast, &ideal);
        assert!(diff <= 4, "scale {scale}: {diff} counts differ");
        assert_eq!(fast.map().total(), ideal.map().total());
        assert!(fast.steps().abs_diff(ideal.steps()) <= 4, "steps");
        assert!(fast.steps() > 40_000 * 60 * scale as u64);
    }
}
