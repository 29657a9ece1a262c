//! The photon port against the photon dweet in real Chromium, under the chromium math profile:
//! `dweets/photon.js` run on the site's page in headless Chromium
//! (tests/harness/browser/photon_check.mjs) and the port's `dweet` model for the same frames
//! must give the same map, cell for cell, the same step state, and the same canvas, byte for
//! byte, after every frame (the canvas as the dweet leaves it, before the site's CSS filter).
//!
//! The dweet's PRNG is `S(X*1e3+t)*1e4%1`, so one last-bit difference in `sin` changes every
//! photon after it. Chromium 156 calls the C library's sin in its own process, as the chromium
//! profile does, so the two are compared as a user runs them. Chromium 148's sin was glibc's
//! generic build, which glibc on an x86-64 CPU with FMA does not pick, so under that build the
//! comparison runs in a child process with `GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA`, under the
//! chromium148 profile (see docs/browsers.md). Skips, saying why, when
//! Chromium or playwright-core is missing (fails under `DWEET_REQUIRE_BROWSER=chromium`).

use crate::browser;
use dweet::photon::{Config, PhotonDweet};
use dweet::{Context, Dweet, MathProfile};
use std::path::PathBuf;
use std::process::Command;

/// Frames compared; `DWEET_PHOTON_BROWSER_FRAMES` asks for more.
fn frames() -> u64 {
    std::env::var("DWEET_PHOTON_BROWSER_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4)
}

fn bits(v: &serde_json::Value) -> u64 {
    u64::from_str_radix(v.as_str().expect("hex"), 16).expect("hex")
}

fn hex_bytes(s: &str) -> Vec<u8> {
    (0..s.len() / 2)
        .map(|i| u8::from_str_radix(&s[2 * i..2 * i + 2], 16).expect("hex"))
        .collect()
}

/// The map cell for cell, the step state bit for bit, and the canvas byte for byte: the port
/// draws each pixel with the canvas's own `fillRect`, whose coverage of a fractional bottom
/// edge is Skia's (`SkScan::AntiFillRect`), as Chromium's is.
#[test]
fn photon_port_matches_chromium_frame_for_frame() {
    compare("photon::photon_port_matches_chromium_frame_for_frame");
}

fn compare(name: &str) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if !browser::ready(&root, "chromium", "the photon port against Chromium") {
        return;
    }
    let fma_off = std::env::var("GLIBC_TUNABLES").is_ok_and(|v| v.contains("-FMA"));
    let profile =
        browser::chromium_major().map_or(MathProfile::Chromium, browser::chromium_profile);
    if profile == MathProfile::Chromium148
        && cfg!(all(
            target_os = "linux",
            target_env = "gnu",
            target_arch = "x86_64"
        ))
        && !fma_off
    {
        let o = Command::new(std::env::current_exe().expect("test binary"))
            .args(["--exact", name, "--nocapture"])
            .env("GLIBC_TUNABLES", "glibc.cpu.hwcaps=-FMA")
            .output()
            .expect("rerun the test binary");
        let text =
            String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
        eprintln!("{text}");
        assert!(o.status.success(), "{text}");
        assert!(text.contains("1 passed"), "the child ran no test: {text}");
        return;
    }
    let n = frames();
    let list: Vec<String> = (0..n).map(|f| f.to_string()).collect();
    let out = browser::harness(&root, "photon_check.mjs", [n.to_string(), list.join(",")]);
    let js: serde_json::Value = serde_json::from_slice(&out).expect("JSON");

    let mut d = profile.scoped(|| PhotonDweet::new(Config::default()).unwrap());
    let mut x = Context::new();
    for f in 0..n {
        x.set_frame(f + 1);
        d.frame(dweet::clock::t_of(f), &mut x);
        let c = &js["canvas"][f.to_string()];
        let (w, h) = (c["width"].as_u64().unwrap(), c["height"].as_u64().unwrap());
        assert_eq!(
            (x.canvas_width() as u64, x.canvas_height() as u64),
            (w, h),
            "frame {f} size"
        );
        let theirs = hex_bytes(c["rgba"].as_str().unwrap());
        // Chromium's straight RGBA, premultiplied back (exact for its rounding unpremultiply).
        let theirs: Vec<u8> = theirs
            .chunks(4)
            .flat_map(|p| {
                let a = p[3] as f64;
                let m = |v: u8| (v as f64 * a / 255.0).round() as u8;
                [m(p[0]), m(p[1]), m(p[2]), p[3]]
            })
            .collect();
        let ours = x.pixmap().expect("a canvas").data();
        let differ = ours
            .chunks(4)
            .zip(theirs.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        let max = ours
            .iter()
            .zip(&theirs)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        eprintln!(
            "frame {f}: {differ} of {} pixels differ, by at most {max}",
            w * h
        );
        assert_eq!(differ, 0, "frame {f}: {differ} of {} pixels differ", w * h);
    }
    let cells: Vec<([i32; 3], u32)> = js["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let c = c.as_array().unwrap();
            let i = |k: usize| c[k].as_i64().unwrap() as i32;
            ([i(0), i(1), i(2)], c[3].as_u64().unwrap() as u32)
        })
        .collect();
    let ours = d.map().cells();
    let first = cells.iter().zip(&ours).position(|(a, b)| a != b);
    assert_eq!(
        first.map(|i| (cells[i], ours[i])),
        None,
        "first differing cell"
    );
    assert_eq!(cells.len(), ours.len());
    let state: Vec<u64> = js["state"].as_array().unwrap().iter().map(bits).collect();
    let step = d.dweet_step();
    assert_eq!(state, step.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    eprintln!(
        "{n} frames in {}: {} cells, canvas and step state identical",
        js["browser"],
        cells.len()
    );
}
