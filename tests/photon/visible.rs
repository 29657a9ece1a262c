//! The map of what the image needs (`dweet::photon::visible`) and the `chains` model: the
//! visible map's counts are the full map's for the same photons; `chains` gives the same
//! pixels for any thread count; its image is the replay's, within the noise of two replays;
//! and a scale-15 run stays within a stated memory figure, measured in a child process.

use dweet::photon::error::{counts, rel_rmse, surface_cells};
use dweet::photon::{Config, MapChoice, PhotonDweet};
use dweet::{Context, Dweet, Settings};

fn cfg(s: &[(&str, &str)]) -> Config {
    let mut st = Settings::new();
    for (k, v) in s {
        st.set(k, v);
    }
    Config::from_settings(&st).unwrap()
}

fn run(cfg: Config, frames: u64, t0: f64) -> (PhotonDweet, Context) {
    let mut d = PhotonDweet::new(cfg).unwrap();
    let mut x = Context::new();
    for n in 0..frames {
        x.set_frame(n + 1);
        d.frame(t0 + dweet::clock::t_of(n), &mut x);
    }
    (d, x)
}

#[test]
fn visible_counts_are_the_full_maps() {
    for (model, scale) in [
        ("fast", "1"),
        ("chains", "1"),
        ("cube", "2"),
        ("chains", "3"),
    ] {
        let s = [("model", model), ("scale", scale), ("photons", "40000")];
        let mut full = cfg(&s);
        full.map = MapChoice::Full;
        let (f, fx) = run(full, 2, 0.0);
        let (v, vx) = run(cfg(&s), 2, 0.0);
        assert_eq!(v.map().kind(), "visible cells", "{model} {scale}");
        assert_ne!(f.map().kind(), "visible cells");
        // The visible dweet drew its frames without its camera table (it reads the map's
        // slots); the table it builds again on demand is the full dweet's, which kept it.
        assert!(!v.holds_table(), "{model} {scale}: the table was kept");
        assert!(f.holds_table());
        assert_eq!(
            v.table(),
            f.table(),
            "{model} {scale}: rebuilt table differs"
        );
        assert!(v.holds_table());
        let cells = surface_cells(v.table());
        let (a, b) = (counts(&cells, f.map()), counts(&cells, v.map()));
        assert_eq!(a, b, "{model} at scale {scale}: visible counts differ");
        let vm = v.map().as_visible().expect("a visible map");
        assert_eq!(dweet::photon::error::visible_counts(vm), a);
        assert!(a.iter().filter(|&&c| c > 0).count() > cells.len() / 10);
        // Every landing is in the total, stored or not; the visible map stores fewer.
        assert_eq!(f.map().total(), v.map().total());
        let stored: u64 = v.map().cells().iter().map(|c| c.1 as u64).sum();
        assert!(
            stored < v.map().total(),
            "{model}: landings off camera are not stored"
        );
        assert_eq!(fx.pixmap().unwrap().data(), vx.pixmap().unwrap().data());
        // The cells it keeps are exactly the full map's cells that a pixel reads.
        let mut seen = cells.clone();
        seen.sort_unstable();
        seen.dedup();
        let want: Vec<_> = f
            .map()
            .cells()
            .into_iter()
            .filter(|(c, _)| seen.binary_search(c).is_ok())
            .collect();
        assert_eq!(v.map().cells(), want);
    }
}

#[test]
fn the_javascript_exact_replay_keeps_every_cell() {
    let d = PhotonDweet::new(Config::default()).unwrap();
    assert_eq!(d.map().kind(), "dense grid");
    let d = PhotonDweet::new(cfg(&[("model", "replay"), ("photons", "100")])).unwrap();
    assert_eq!(d.map().kind(), "visible cells");
    let d = PhotonDweet::new(cfg(&[("model", "fast"), ("scale", "15")])).unwrap();
    assert_eq!(d.map().kind(), "visible cells", "no hash map at scale 15");
}

#[test]
fn chains_give_the_same_pixels_for_any_thread_count() {
    let one = run(
        cfg(&[("model", "chains"), ("photons", "30000"), ("threads", "1")]),
        3,
        0.0,
    );
    let two = run(
        cfg(&[("model", "chains"), ("photons", "30000"), ("threads", "2")]),
        3,
        0.0,
    );
    let three = run(
        cfg(&[("model", "chains"), ("photons", "30000"), ("threads", "3")]),
        3,
        0.0,
    );
    assert_eq!(one.0.map().cells(), two.0.map().cells());
    assert_eq!(one.0.map().cells(), three.0.map().cells());
    assert_eq!(
        one.1.pixmap().unwrap().data(),
        two.1.pixmap().unwrap().data()
    );
    assert_eq!(one.0.emitted(), 90_000);
}

/// Per-pixel counts of `frames` calls of `per_call` photons.
fn image(model: &str, per_call: u64, frames: u64, t0: f64) -> (Vec<u32>, u64) {
    let c = cfg(&[("model", model), ("photons", &per_call.to_string())]);
    let (d, _) = run(c, frames, t0);
    (counts(&surface_cells(d.table()), d.map()), d.emitted())
}

#[test]
fn chains_converge_to_the_replays_image() {
    // Two replays of independent randomness (t offset by 10^6 s, as the reference's halves)
    // differ by their noise; chains against a replay must differ by no more than that (the
    // same image, each with its own noise), where the fast model (ideal's physics) differs
    // by its bias as well.
    let (per_call, frames) = (50_000, 24); // 1.2 M photons each
    let (r1, n1) = image("replay", per_call, frames, 0.0);
    let (r2, n2) = image("replay", per_call, frames, 1.0e6);
    let (ch, nc) = image("chains", per_call, frames, 0.0);
    let (fa, nf) = image("fast", per_call, frames, 0.0);
    let noise = rel_rmse(&r1, n1, &r2, n2);
    let chains = rel_rmse(&ch, nc, &r1, n1);
    let fast = rel_rmse(&fa, nf, &r1, n1);
    eprintln!("replay/replay {noise:.4}  chains/replay {chains:.4}  fast/replay {fast:.4}");
    assert!(noise > 0.01 && noise < 0.5, "{noise}");
    assert!(
        chains < 1.15 * noise,
        "chains {chains} against replay noise {noise}"
    );
    assert!(
        fast > 1.5 * noise,
        "fast {fast} should show ideal's bias over {noise}"
    );
    // Brightness too: the total landings per photon agree within a percent.
    let sum = |v: &[u32], n: u64| v.iter().map(|&c| c as f64).sum::<f64>() / n as f64;
    let (a, b) = (sum(&ch, nc), sum(&r1, n1));
    assert!((a / b - 1.0).abs() < 0.01, "{a} {b}");
}

/// Peak resident memory of a scale-15 run, in MiB, from a child process per model: this test
/// binary run again with `DWEET_RSS_CHILD` set to the model, tracing and drawing at scale 15
/// and printing its `VmHWM`.
#[test]
fn scale_15_peak_rss_is_under_80_mib() {
    if let Some(model) = std::env::var_os("DWEET_RSS_CHILD") {
        return rss_child(model.to_str().unwrap());
    }
    for model in ["fast", "chains"] {
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "visible::scale_15_peak_rss_is_under_80_mib",
                "--nocapture",
                "--test-threads",
                "1",
            ])
            .env("DWEET_RSS_CHILD", model)
            .output()
            .expect("running the child");
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{text}");
        let mib: f64 = text
            .split("peak rss MiB: ")
            .nth(1)
            .and_then(|v| v.split_whitespace().next()?.parse().ok())
            .unwrap_or_else(|| panic!("no figure in {text}"));
        eprintln!("scale 15 peak RSS, {model}: {mib:.0} MiB");
        // A full dense map at scale 15 would be 2187 MiB (and the hash map it fell back to,
        // more). The map and the estimator hold 38 MB (12-byte rows, 2-byte X keys, a sample
        // of the slots in the snapshots), the canvas 8 MB, and the camera table is never
        // built. Measured here (2026-12-24, 2 cores, this debug test build): 56 MiB for
        // fast and 53 for chains, three runs each; 120 to 122 MiB for both in one process,
        // with 20-byte rows, 4-byte keys and whole snapshots, before. CI has read up to 22
        // MiB more than this machine for the same build (the allocator's arenas vary by run
        // and machine), hence the margin.
        assert!(mib < 80.0, "peak RSS {mib:.0} MiB at scale 15 ({model})");
    }
}

fn rss_child(model: &str) {
    let (d, _) = run(
        cfg(&[("model", model), ("scale", "15"), ("photons", "400000")]),
        3,
        0.0,
    );
    assert_eq!(d.map().kind(), "visible cells");
    // The map itself: 35.4 MB at scale 15 (47.6 MB with 20-byte rows and 4-byte X keys).
    let bytes = d.map().as_visible().unwrap().heap_bytes();
    println!("map bytes: {bytes}");
    assert!(bytes < 37_000_000, "the visible map holds {bytes} bytes");
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    println!("peak rss MiB: {:.1}", kib / 1024.0);
}
