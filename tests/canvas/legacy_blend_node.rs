//! Solid-colour `source-over` drawing against real Skia, case by case: `tests/harness/skia/blend_cases.mjs`
//! renders random cases with Node + `@napi-rs/canvas` (random premultiplied canvas contents,
//! colour, alpha, `globalAlpha`, transform, and a `fillRect`, an `arc` fill, a polygon fill or a
//! stroke) and prints the bytes before and after; each case is replayed here on a `Context`
//! given the same starting bytes, and the bytes compared.
//!
//! - `fillRect` under a scale/translate transform must match byte for byte (Skia's
//!   `AntiFillRect` coverage and legacy blend, `src/canvas/legacy_blend.rs`).
//! - Path fills and strokes (and rotated rects, which Skia fills as paths) blend the same way,
//!   but their edge coverage is tiny-skia's 4x4 supersampling where Skia's is analytic (and
//!   Skia's hairlines differ from tiny-skia's for strokes up to 1px), so they are held to the
//!   measured share of differing pixels, written beside each bound.
//!
//! Needs node and the npm packages of `tests/harness/skia` (`tests/harness/skia/run.sh` installs them). Without
//! them the test is skipped with a printed reason, unless `DWEET_REQUIRE_NODE=1`, where it
//! fails instead.

use crate::support::node;

use dweet::Context;
use std::path::Path;
use std::process::Command;

/// The cases, or None when the test must be skipped.
fn cases(n: usize, seed: u32, kinds: &str) -> Option<Vec<serde_json::Value>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !node::ready(root, "the Skia blend cases") {
        return None;
    }
    let out = Command::new("node")
        .arg(root.join("tests/harness/skia/blend_cases.mjs"))
        .args([
            "--n",
            &n.to_string(),
            "--seed",
            &seed.to_string(),
            "--kinds",
            kinds,
        ])
        .current_dir(root)
        .output()
        .expect("running node");
    assert!(
        out.status.success(),
        "blend_cases.mjs failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let v: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(v.len(), n, "one case a line");
    Some(v)
}

fn b64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    } as u32;
    let mut out = Vec::new();
    for chunk in s.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk
            .iter()
            .map(|&c| if c == b'=' { 0 } else { val(c) })
            .fold(0u32, |acc, v| acc << 6 | v);
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

/// Replays one case; returns (ours, Skia's) bytes.
fn replay(c: &serde_json::Value) -> (Vec<u8>, Vec<u8>) {
    let (w, h) = (
        c["w"].as_u64().unwrap() as u32,
        c["h"].as_u64().unwrap() as u32,
    );
    let mut x = Context::with_size(w, h);
    x.pixmap_mut()
        .unwrap()
        .data_mut()
        .copy_from_slice(&b64(c["init"].as_str().unwrap()));
    let ts: Vec<f64> = c["ts"].as_array().unwrap().iter().map(f).collect();
    x.set_global_alpha(f(&c["ga"]));
    x.set_transform(ts[0], ts[1], ts[2], ts[3], ts[4], ts[5]);
    let style = c["style"].as_str().unwrap();
    let op = &c["op"];
    let pts: Vec<f64> = op["pts"]
        .as_array()
        .map(|a| a.iter().map(f).collect())
        .unwrap_or_default();
    let poly = |x: &mut Context| {
        x.begin_path();
        x.move_to(pts[0], pts[1]);
        for p in pts[2..].chunks(2) {
            x.line_to(p[0], p[1]);
        }
    };
    match op["type"].as_str().unwrap() {
        "rect" => {
            x.set_fill_style(style);
            x.fill_rect(f(&op["x"]), f(&op["y"]), f(&op["w"]), f(&op["h"]));
        }
        "arc" => {
            x.set_fill_style(style);
            x.begin_path();
            x.arc(
                f(&op["x"]),
                f(&op["y"]),
                f(&op["r"]),
                0.0,
                std::f64::consts::TAU,
                false,
            );
            x.fill();
        }
        "poly" => {
            x.set_fill_style(style);
            poly(&mut x);
            x.fill();
        }
        "stroke" => {
            x.set_stroke_style(style);
            poly(&mut x);
            if op["closed"].as_bool().unwrap() {
                x.close_path();
            }
            x.set_line_width(f(&op["lw"]));
            x.stroke();
        }
        t => panic!("unknown op {t}"),
    }
    let ours = x.pixmap().unwrap().data().to_vec();
    (ours, b64(c["out"].as_str().unwrap()))
}

fn axis_aligned(c: &serde_json::Value) -> bool {
    let ts = c["ts"].as_array().unwrap();
    f(&ts[1]) == 0.0 && f(&ts[2]) == 0.0
}

#[test]
fn fill_rect_matches_skia_byte_for_byte() {
    let Some(cases) = cases(1500, 11, "rect") else {
        return;
    };
    let mut checked = 0;
    for c in cases.iter().filter(|c| axis_aligned(c)) {
        let (ours, skia) = replay(c);
        assert!(ours == skia, "case {c}\nours {ours:?}\nskia {skia:?}");
        checked += 1;
    }
    assert!(checked > 1000, "only {checked} axis-aligned cases");
}

/// Agreement over a set of cases: pixels compared, pixels that differ, the largest channel
/// difference, and the sum of channel differences.
#[derive(Debug, Default)]
struct Agreement {
    pixels: usize,
    differ: usize,
    max: u8,
    sum: u64,
}

impl Agreement {
    fn share_differ(&self) -> f64 {
        self.differ as f64 / self.pixels as f64
    }
}

/// Replays `n` cases of `kinds` (those `keep` accepts) and measures the agreement.
fn measure(kinds: &str, seed: u32, keep: impl Fn(&serde_json::Value) -> bool) -> Option<Agreement> {
    let cases = cases(600, seed, kinds)?;
    let mut a = Agreement::default();
    for c in cases.iter().filter(|c| keep(c)) {
        let (ours, skia) = replay(c);
        for (p, q) in ours.chunks(4).zip(skia.chunks(4)) {
            a.pixels += 1;
            let d = p.iter().zip(q).map(|(u, v)| u.abs_diff(*v));
            let (m, s) = d.fold((0, 0u64), |(m, s), v| (m.max(v), s + v as u64));
            if m > 0 {
                a.differ += 1;
                a.max = a.max.max(m);
                a.sum += s;
            }
        }
    }
    eprintln!(
        "{kinds}: {a:?}, {:.2}% of pixels differ",
        a.share_differ() * 100.0
    );
    Some(a)
}

// The bounds below are the measured agreement (seeds 5, 6, 7, 600 cases each) with a margin.
// With tiny-skia's blend instead of the legacy one the same cases measured: fills 15.8% of
// pixels differing, strokes 13.2%, rects (all transforms) 14.5%.

#[test]
fn path_fills_blend_like_skia_with_tiny_skia_coverage() {
    let Some(a) = measure("arc,poly", 5, |_| true) else {
        return;
    };
    assert!(a.pixels > 30_000);
    // measured: 6.04% (the edges of small shapes: analytic vs 4x4 supersampled coverage)
    assert!(a.share_differ() < 0.07, "{a:?}");
}

#[test]
fn strokes_and_rotated_rects_blend_like_skia() {
    let Some(a) = measure("stroke", 6, |_| true) else {
        return;
    };
    // measured: 7.91%. Strokes at most a pixel wide are tiny-skia's hairlines, blended by
    // tiny-skia (see `paint_shape_solid`), and Skia's hairlines cover other pixels anyway.
    assert!(a.share_differ() < 0.09, "{a:?}");
    let Some(r) = measure("rect", 7, |c| !axis_aligned(c)) else {
        return;
    };
    assert!(r.pixels > 3000);
    // measured: 3.47% (Skia fills a rotated rect as a path: the same edge coverage story)
    assert!(r.share_differ() < 0.05, "{r:?}");
}
