//! Headless capture: the CLI and the library give the same, deterministic PNGs.

use dweet::{capture, registry, Runner, Settings};
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dweet-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn decode(path: &std::path::Path) -> tiny_skia::Pixmap {
    tiny_skia::Pixmap::load_png(path).unwrap()
}

#[test]
fn cli_capture_writes_the_asked_frames_identically_each_run() {
    let (a, b) = (tmp("cap-a"), tmp("cap-b"));
    for dir in [&a, &b] {
        let out = Command::new(env!("CARGO_BIN_EXE_dweet"))
            .args(["capture", "default", "--frames", "0,90", "--out"])
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), 2, "{stdout}");
        assert!(lines[1].ends_with("default-000090.png"));
    }
    for f in ["default-000000.png", "default-000090.png"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert_eq!(x, y, "{f} differs between runs");
        let p = decode(&a.join(f));
        assert_eq!((p.width(), p.height()), (1920, 1080));
    }
}

#[test]
fn library_capture_matches_cli_bytes() {
    let dir = tmp("lib");
    let mut r = Runner::new(registry::build("default", &Settings::new()).unwrap());
    let written = capture(&mut r, "default", &[90], &dir, false, |_| {}).unwrap();
    let cli = tmp("lib-cli");
    let st = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["capture", "default", "--frames", "90", "--out"])
        .arg(&cli)
        .output()
        .unwrap();
    assert!(st.status.success());
    assert_eq!(
        std::fs::read(&written[0]).unwrap(),
        std::fs::read(cli.join("default-000090.png")).unwrap()
    );
}

#[test]
fn raw_capture_is_the_canvas_at_its_own_size() {
    let dir = tmp("raw");
    let mut r = Runner::new(Box::new(|_t: f64, x: &mut dweet::Context| {
        x.set_canvas_width(128.0);
        x.set_fill_style("#f00");
        x.fill_rect(0.0, 0.0, 1.0, 1.0);
    }));
    let p = capture(&mut r, "small", &[0], &dir, true, |_| {}).unwrap();
    let img = decode(&p[0]);
    assert_eq!((img.width(), img.height()), (128, 1080));
    let px = img.pixel(0, 0).unwrap();
    assert_eq!((px.red(), px.alpha()), (255, 255));
    assert_eq!(img.pixel(1, 0).unwrap().alpha(), 0);
}

#[test]
fn a_dweet_that_panics_still_captures() {
    let dir = tmp("panic");
    let mut r = Runner::new(Box::new(|t: f64, x: &mut dweet::Context| {
        x.fill_rect(0.0, 0.0, 10.0, 10.0);
        if t > 0.0 {
            panic!("dweet error");
        }
    }));
    let p = capture(&mut r, "p", &[0, 5], &dir, false, |_| {}).unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(r.errors.total(), 5);
}
