//! `dweet verify NAME` for every dweet in the registry: each file's JavaScript, run in the
//! engine, against its Rust port. For the photon dweet the maps must also agree cell for cell.
#![cfg(feature = "js")]

use dweet::registry;
use std::process::Command;

fn verify(name: &str, frames: &str) -> (bool, serde_json::Value) {
    // Identical, photon included: its port draws each pixel with the canvas's own fillRect.
    let args = vec!["verify", name, "--frames", frames, "--json"];
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(&args)
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{name}: {e}: {}", String::from_utf8_lossy(&o.stderr)));
    (o.status.success(), j)
}

#[test]
fn every_ported_dweet_verifies() {
    // Each dweet's `dweet verify` is its own process, so they run side by side, one per core
    // (vortex, squares and tiles take half a minute each); the checks are made below, in order.
    let entries: Vec<_> = registry::all().iter().collect();
    let frames_of = |name: &str| {
        // The photon dweet's JavaScript is slow in an interpreter (8320 rays and photons a
        // frame): its first frames hold what it does (the map fills from frame 1).
        if name == "photon" {
            "0,1,3"
        } else {
            "0,1,30,60,120"
        }
    };
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(entries.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![None; entries.len()]);
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(e) = entries.get(i) else { break };
                let got = verify(e.name, frames_of(e.name));
                results.lock().unwrap()[i] = Some(got);
            });
        }
    });
    let results = results.into_inner().unwrap();
    for (e, got) in entries.iter().zip(results) {
        let frames = frames_of(e.name);
        let (ok, j) = got.expect("every dweet was verified");
        assert!(ok, "{}: {j:#}", e.name);
        let checked = j["frames"].as_array().unwrap();
        assert_eq!(checked.len(), frames.split(',').count(), "{}", e.name);
        for f in checked {
            assert_eq!(f["pass"], true, "{}: {f}", e.name);
            assert_eq!(f["differing_pixels"], 0, "{}: {f}", e.name);
            assert_eq!(f["site"]["differing_pixels"], 0, "{}: {f}", e.name);
            if e.name == "photon" {
                assert_eq!(f["map"]["differing"], 0, "{f}");
                assert!(f["map"]["js_cells"].as_u64().unwrap() > 10_000, "{f}");
            }
        }
    }
}

#[test]
fn a_wrong_port_fails_and_bad_input_is_refused() {
    // A port that is wrong by a little: photon's port against its JavaScript with the tone's
    // `/7` made `/7.01`, so most partial pixels move by a level. 95 dB is a threshold no frame
    // that differs that much reaches, and identical (the default) fails too.
    let js =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/dweets/photon.js")).unwrap();
    let wrong = js.replace("**.5/7}", "**.5/7.01}");
    assert_ne!(
        wrong, js,
        "the photon JavaScript changed: pick another small change"
    );
    // The wrong JavaScript fails with identical required and with 95 dB; the real one passes.
    for (code, extra, want) in [
        (&wrong, &["--min-psnr", "95"][..], 1),
        (&wrong, &[][..], 1),
        (&js, &["--min-psnr", "95"][..], 0),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
            .args(["verify", "photon", "--code", code, "--frames", "1"])
            .args(extra)
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(want), "{extra:?}: {out}");
        assert_eq!(out.contains("FAIL"), want == 1, "{out}");
    }
    for args in [
        vec!["verify", "nope"],
        vec!["verify", "default", "--frames", "abc"],
        vec!["verify", "default", "--min-psnr=-3"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{args:?}: {e}");
    }
}

/// The off-by-one of issue 16: the loop body reads `j` before `j++<50` increments it, where the
/// JavaScript's body sees it after. It scored 44-51 dB under the old 40 dB rule and passed.
const OFF_BY_ONE_JS: &str = "c.width=1920;for(j=0;j++<50;)x.fillRect(j*30,500+S(t+j)*99,2,2)";

fn off_by_one(wrong: bool) -> Box<dyn dweet::Dweet> {
    Box::new(move |t: f64, x: &mut dweet::Context| {
        x.set_canvas_width(1920.0);
        let mut j = 0.0;
        loop {
            let before = j;
            j += 1.0;
            if before >= 50.0 {
                break;
            }
            let k = if wrong { before } else { j };
            x.fill_rect(k * 30.0, 500.0 + dweet::S(t + k) * 99.0, 2.0, 2.0);
        }
    })
}

#[test]
fn a_deliberately_wrong_port_fails_through_the_library_call() {
    use dweet::verify::{verify_dweet, VerifyOptions};
    let opts = VerifyOptions {
        frames: vec![0, 30],
        ..Default::default()
    };
    let good = verify_dweet("good", off_by_one(false), OFF_BY_ONE_JS, &opts).unwrap();
    assert!(good.passed(), "{good:#?}");
    let bad = verify_dweet("bad", off_by_one(true), OFF_BY_ONE_JS, &opts).unwrap();
    assert!(!bad.passed());
    for f in &bad.frames {
        assert!(!f.pass);
        // Frame 0 draws few of the misplaced squares yet; every frame has some wrong.
        assert!(f.differing_pixels > 0, "{f:?}");
        assert!(f.site.unwrap().differing_pixels > 0, "{f:?}");
    }
    // The old rule would have let it through: its PSNR is far above 40 dB.
    assert!(bad.frames[0].psnr.unwrap() > 40.0, "{:?}", bad.frames[0]);
    // As an explicit opt-out, a threshold still works.
    let lax = VerifyOptions {
        min_psnr: Some(40.0),
        ..opts.clone()
    };
    assert!(verify_dweet("bad", off_by_one(true), OFF_BY_ONE_JS, &lax)
        .unwrap()
        .passed());
}

#[test]
fn dropping_the_css_filter_fails_in_the_site_view() {
    use dweet::verify::{verify_dweet, VerifyOptions};
    let js = "c.style.filter='invert(1)';x.fillRect(0,0,99,99)";
    let port = |_t: f64, x: &mut dweet::Context| x.fill_rect(0.0, 0.0, 99.0, 99.0);
    let opts = VerifyOptions {
        frames: vec![0],
        ..Default::default()
    };
    let r = verify_dweet("nofilter", Box::new(port), js, &opts).unwrap();
    let f = &r.frames[0];
    assert_eq!(f.differing_pixels, 0, "the raw bitmaps agree");
    assert!(!f.pass, "{f:?}");
    assert_eq!(f.site.unwrap().differing_pixels, 1920 * 1080, "{f:?}");
}

#[test]
fn the_cli_verifies_a_port_against_other_javascript_and_says_how_many_pixels() {
    // `default`'s port against its own JavaScript with one bar missing.
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args([
            "verify",
            "default",
            "--frames",
            "0",
            "--code",
            "c.width=1920;for(i=0;i<8;i++)x.fillRect(400+i*100+S(t)*300,400,50,200)",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("FAIL") && out.contains("10000"), "{out}");
    assert!(out.contains("identical canvases required"), "{out}");
}

#[test]
fn closed_pipes_exit_quietly() {
    for (args, keep) in [
        (vec!["verify", "default", "--frames", "0", "--json"], 0usize),
        (
            vec!["verify", "default", "--frames", "0,1,2", "--json"],
            600,
        ),
        (vec!["list"], 10),
        (vec!["list", "--json"], 0),
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dweet"))
            .args(&args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = child.stdout.take().unwrap();
        if keep > 0 {
            let mut buf = vec![0u8; keep];
            std::io::Read::read_exact(&mut stdout, &mut buf).unwrap();
        }
        drop(stdout); // the reader goes away, as `| head -c 600` or `| true` does
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{args:?}: {:?} {err}", o.status);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
    }
}
