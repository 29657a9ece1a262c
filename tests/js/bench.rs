//! `dweet bench --js/--code` and the library's profile behind it: the split names the share
//! that really dominates (a raster-heavy dweet, a pure-JavaScript loop), the JSON has its
//! fields, profiling leaves the pixels alone, and bad input is a one-line error with exit 2.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use std::process::{Command, Output, Stdio};

fn dweet(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

fn bench_json(code: &str, frames: &str) -> serde_json::Value {
    let o = dweet(&[
        "bench",
        "--code",
        code,
        "--json",
        "--frames",
        frames,
        "--seconds",
        "5",
    ]);
    assert!(
        o.status.success(),
        "{code}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("bench --json prints JSON")
}

fn share(v: &serde_json::Value, k: &str) -> f64 {
    v["split"][k]
        .as_f64()
        .unwrap_or_else(|| panic!("split.{k} in {v}"))
}

#[test]
fn a_raster_heavy_dweet_reports_raster_as_its_largest_share() {
    // Thirty full-canvas fills a frame: almost all of it is tiny-skia's.
    let v = bench_json(
        "x.fillStyle=R(t*99,0,0);for(i=0;i<30;i++)x.fillRect(0,0,1920,1080)",
        "4",
    );
    assert_eq!(v["split"]["largest"], "raster", "{v}");
    assert!(share(&v, "raster_share") > 0.6, "{v}");
    // 30 fillRects a frame and one setter, counted.
    assert_eq!(v["split"]["method_calls"].as_f64(), Some(30.0), "{v}");
    assert_eq!(v["split"]["setter_calls"].as_f64(), Some(1.0), "{v}");
    assert_eq!(v["frames"].as_u64(), Some(4), "{v}");
}

#[test]
fn a_pure_javascript_loop_reports_the_interpreter_as_its_largest_share() {
    let v = bench_json("for(s=i=0;i<2e5;i++)s+=i*i%7;x.fillRect(0,0,s%9,1)", "4");
    assert_eq!(v["split"]["largest"], "interpreter", "{v}");
    assert!(share(&v, "interpreter_share") > 0.8, "{v}");
    assert!(share(&v, "raster_share") < 0.1, "{v}");
}

#[test]
fn the_json_has_every_figure_and_they_agree() {
    let v = bench_json("with(x)for(i=0;i<300;i++)fillRect(i,S(i)*99+500,3,3)", "6");
    for k in [
        "frames",
        "ms_median",
        "ms_p95",
        "ms_mean",
        "calls_per_second",
        "share_60fps",
        "split_frames",
        "error_frames",
        "timed_out",
        "load_average",
    ] {
        assert!(!v[k].is_null() || k == "load_average", "{k} missing in {v}");
    }
    let (med, p95) = (
        v["ms_median"].as_f64().unwrap(),
        v["ms_p95"].as_f64().unwrap(),
    );
    assert!(med > 0.0 && p95 >= med, "{v}");
    let sum =
        share(&v, "interpreter_share") + share(&v, "bindings_share") + share(&v, "raster_share");
    assert!((sum - 1.0).abs() < 1e-9, "shares sum to {sum}: {v}");
    assert_eq!(v["split"]["method_calls"].as_f64(), Some(300.0), "{v}");
    assert_eq!(v["split"]["math_calls"].as_f64(), Some(300.0), "{v}");
    assert!(share(&v, "bindings_share") > 0.0, "{v}");
    for k in ["method_ns", "setter_ns", "math_ns"] {
        assert!(v["calibration"][k].as_f64().unwrap() > 0.0, "{k}: {v}");
    }
    let cps = v["calls_per_second"].as_f64().unwrap();
    assert!(
        cps > 0.0 && cps < 1000.0 / med * 1.5,
        "{cps} calls/s for {med} ms: {v}"
    );
}

#[test]
fn the_table_names_the_split_and_errors_are_counted() {
    let o = dweet(&[
        "bench",
        "--code",
        "x.fillRect(0,0,9,9);if(t>0)throw 5",
        "--frames",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("interpreter") && out.contains("raster") && out.contains("bindings"),
        "{out}"
    );
    assert!(out.contains("2 frames threw; the first: 5"), "{out}");
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_2() {
    for args in [
        &["bench", "--js", "/nonexistent/dweet.js"][..],
        &["bench", "--code", "1", "--seconds", "0"][..],
        &["bench", "--code", "1", "--frames", "0"][..],
        &["bench", "nothing"][..],
    ] {
        let o = dweet(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    // Both a name and JavaScript: clap's own usage error, exit 2.
    let o = dweet(&["bench", "photon", "--code", "1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot be used with"), "{err}");
}

/// Frames 0..n of `code` with profiling on or off: the pixels, and the profile.
fn frames(code: &str, n: u64, profiling: bool) -> (Vec<u8>, dweet::js::profile::CallProfile) {
    let mut d = JsDweet::new(code, JsOptions::default()).unwrap();
    d.set_profiling(profiling);
    let mut x = Context::new();
    for k in 0..n {
        x.set_frame(k + 1);
        d.frame(k as f64 / 60.0, &mut x);
    }
    let px = x.pixmap().map(|p| p.data().to_vec()).unwrap_or_default();
    (px, d.take_profile())
}

#[test]
fn profiling_leaves_the_pixels_alone() {
    let code = "c.width|=0;for(i=0;i<99;i++){x.fillStyle=`hsl(${i*9+t*50},90%,50%)`;x.beginPath();\
                x.arc(960+S(i+t)*400,540+C(i)*300,40,0,7);x.fill()}d=x.getImageData(0,0,64,64);x.putImageData(d,99,99)";
    let (off, p_off) = frames(code, 3, false);
    let (on, p_on) = frames(code, 3, true);
    assert!(off.iter().any(|&b| b != 0), "it drew");
    assert!(off == on, "profiling changed the pixels");
    assert_eq!(
        p_off,
        Default::default(),
        "nothing counted with profiling off"
    );
    assert!(p_on.raster > std::time::Duration::ZERO);
    // Per frame: c.width|=0 (a getter and a setter), 99 fillStyle=, 99 x (beginPath, arc,
    // fill), getImageData (its memory check and the copy) and putImageData.
    assert_eq!(p_on.setter_calls, 3 * 100);
    assert_eq!(p_on.method_calls, 3 * (1 + 99 * 3 + 3));
    assert_eq!(p_on.math_calls, 3 * 99 * 2);
}
