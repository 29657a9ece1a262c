//! The faithful model against the JavaScript itself: `dweets/photon.js` run in Node for a few
//! frames (tests/harness/photon/map_check.mjs) and the `dweet` model run for the same frames must give
//! the same map, cell for cell, the same pixel heights bit for bit, and the same step state;
//! and libm's `sin` must equal V8's `Math.sin` on every argument the dweet used.
//!
//! Needs `node` on PATH. Without it the test says so and passes, except under CI (`CI` set),
//! where node is required.

use dweet::photon::{Config, PhotonDweet};
use dweet::{Context, Dweet};
use std::process::Command;

/// Frames compared; `DWEET_PHOTON_JS_FRAMES` asks for more (each is ~0.25 s of Node).
fn frames() -> u64 {
    std::env::var("DWEET_PHOTON_JS_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4)
}

fn node_output() -> Option<serde_json::Value> {
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/harness/photon/map_check.mjs"
    );
    let out = match Command::new("node")
        .args([script, &frames().to_string(), "40000"])
        .output()
    {
        Ok(o) => o,
        Err(e) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "node is required under CI: {e}"
            );
            eprintln!("skipping: node is not available ({e})");
            return None;
        }
    };
    assert!(
        out.status.success(),
        "node failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(serde_json::from_slice(&out.stdout).expect("node printed JSON"))
}

fn bits(v: &serde_json::Value) -> u64 {
    u64::from_str_radix(v.as_str().unwrap(), 16).unwrap()
}

#[test]
fn dweet_model_matches_the_javascript() {
    let Some(js) = node_output() else { return };

    // 1. The port's sin is V8's on every argument the dweet passed to S (libm's is not).
    let sins = js["sin"].as_array().unwrap();
    assert!(sins.len() > 10_000, "only {} sin samples", sins.len());
    let (mut bad, mut libm_bad) = (0, 0);
    let mut first_bad = None;
    for s in sins {
        let (v, r) = (f64::from_bits(bits(&s[0])), bits(&s[1]));
        let ours = dweet::jsmath::sin(v);
        if ours.to_bits() != r {
            bad += 1;
            first_bad.get_or_insert((v, f64::from_bits(r), ours));
        }
        libm_bad += (libm::sin(v).to_bits() != r) as u32;
    }
    eprintln!(
        "sin: {} arguments, port differs {bad}, libm::sin differs {libm_bad}",
        sins.len()
    );
    assert_eq!(
        bad, 0,
        "jsmath::sin differs from Math.sin, first at {first_bad:?}"
    );
    assert!(
        libm_bad > 0,
        "libm now agrees with V8: update jsmath's note"
    );

    // 2. The same frames in Rust, with Node 20's Math (the model takes the thread's profile).
    let previous = dweet::MathProfile::Node20.set_current();
    let mut d = PhotonDweet::new(Config::default()).unwrap();
    previous.set_current();
    let mut x = Context::new();
    for n in 0..frames() {
        x.set_frame(n + 1);
        d.frame(dweet::clock::t_of(n), &mut x);
    }
    assert_eq!(js["width"].as_u64(), Some(x.canvas_width() as u64));
    assert_eq!(js["style"].as_str(), Some("filter:invert(1"));

    // 3. The maps, cell for cell.
    let js_cells: Vec<([i32; 3], u32)> = js["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let c = c.as_array().unwrap();
            let i = |k: usize| c[k].as_i64().unwrap() as i32;
            ([i(0), i(1), i(2)], c[3].as_u64().unwrap() as u32)
        })
        .collect();
    let rust_cells = d.map().cells();
    let first_diff = js_cells.iter().zip(&rust_cells).position(|(a, b)| a != b);
    assert_eq!(
        first_diff.map(|i| (js_cells[i], rust_cells[i])),
        None,
        "first differing cell"
    );
    assert_eq!(js_cells.len(), rust_cells.len());
    let total: u64 = js_cells.iter().map(|c| c.1 as u64).sum();
    assert_eq!(total, d.map().total());
    assert!(total > 50_000, "too few counts to mean much: {total}");
    eprintln!(
        "{} frames: {} cells, {total} counts agree",
        frames(),
        js_cells.len()
    );

    // 4. The last frame's pixel heights, bit for bit (NaN and Infinity are not drawn in JS).
    let drawn: Vec<(usize, u64)> = d
        .js_heights()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.is_finite() && **h != 0.0)
        .map(|(i, h)| (i, h.to_bits()))
        .collect();
    let js_drawn: Vec<(usize, u64)> = js["heights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| (h[0].as_u64().unwrap() as usize, bits(&h[1])))
        .collect();
    assert!(js_drawn.len() > 3000, "{} pixels drawn", js_drawn.len());
    assert_eq!(drawn, js_drawn);

    // 5. The step carried to the next frame's first photon.
    let st: Vec<u64> = js["state"].as_array().unwrap().iter().map(bits).collect();
    assert_eq!(d.dweet_step().map(f64::to_bits).to_vec(), st);
}
