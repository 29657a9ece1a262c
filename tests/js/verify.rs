//! `dweet verify NAME` for every dweet in the registry: each file's JavaScript, run in the
//! engine, against its Rust port. For the photon dweet the maps must also agree cell for cell.
#![cfg(feature = "js")]

use dweet::registry;
use std::process::Command;

fn verify(name: &str, frames: &str) -> (bool, serde_json::Value) {
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["verify", name, "--frames", frames, "--json"])
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{name}: {e}: {}", String::from_utf8_lossy(&o.stderr)));
    (o.status.success(), j)
}

#[test]
fn every_ported_dweet_verifies() {
    for e in registry::all() {
        // The photon dweet's JavaScript is slow in an interpreter (8320 rays and photons a
        // frame): its first frames hold what it does (the map fills from frame 1).
        let frames = if e.name == "photon" {
            "0,1,3"
        } else {
            "0,1,30,60,120"
        };
        let (ok, j) = verify(e.name, frames);
        assert!(ok, "{}: {j:#}", e.name);
        let checked = j["frames"].as_array().unwrap();
        assert_eq!(checked.len(), frames.split(',').count(), "{}", e.name);
        for f in checked {
            assert_eq!(f["pass"], true, "{}: {f}", e.name);
            if e.name == "photon" {
                assert_eq!(f["map"]["differing"], 0, "{f}");
                assert!(f["map"]["js_cells"].as_u64().unwrap() > 10_000, "{f}");
            }
        }
    }
}

#[test]
fn a_wrong_port_fails_and_bad_input_is_refused() {
    // A threshold no real port reaches on a frame that differs at all: vortex is exact, so use
    // photon's pixel pass (80.5 dB at frame 1, largest difference 1, see docs/javascript.md) against
    // 95 dB.
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["verify", "photon", "--frames", "1", "--min-psnr", "95"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAIL"));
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
