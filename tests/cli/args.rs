//! The command line: help, listing, and one-line errors with a non-zero exit for bad input.

use std::process::{Command, Output};

fn dweet(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn list_shows_every_dweet() {
    let o = dweet(&["list"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    for e in dweet::registry::all() {
        assert!(
            out.lines()
                .any(|l| l.starts_with(e.name) && l.contains(e.description)),
            "{out}"
        );
    }
    let j: serde_json::Value = serde_json::from_slice(&dweet(&["list", "--json"]).stdout).unwrap();
    assert_eq!(j.as_array().unwrap().len(), dweet::registry::all().len());
    assert!(j[0]["js"].as_str().is_some());
}

fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success());
    let e = stderr(o);
    assert!(e.contains(needle), "expected {needle:?} in {e:?}");
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
}

#[test]
fn unknown_dweet() {
    let dir = std::env::temp_dir().join(format!("dweet-cli-{}", std::process::id()));
    let o = dweet(&["capture", "nope", "--out", dir.to_str().unwrap()]);
    assert_one_line_error(&o, "no dweet called \"nope\"");
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.exists(), "nothing is created for a bad name");
}

#[test]
fn bad_frame_lists() {
    for (list, needle) in [
        ("5,-1", "\"-1\""),
        ("abc", "\"abc\""),
        ("0..=99999999", "more than 100000"),
        ("1,,2", "empty item"),
    ] {
        let o = dweet(&[
            "capture",
            "default",
            "--frames",
            list,
            "--out",
            "/tmp/dweet-never",
        ]);
        assert_one_line_error(&o, needle);
    }
}

#[test]
fn unwritable_output_directory() {
    let o = dweet(&[
        "capture",
        "default",
        "--frames",
        "0",
        "--out",
        "/proc/dweet-cannot-write",
    ]);
    assert_one_line_error(&o, "creating output directory /proc/dweet-cannot-write");
}

#[test]
fn clap_rejects_unknown_flags_with_usage() {
    let o = dweet(&["capture", "default", "--bogus"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--bogus"));
}

/// A full disk: a small tmpfs mounted for the test (root only; skipped with the reason
/// otherwise). The capture fails with one line naming ENOSPC and a non-zero exit; the frames
/// written before it are kept whole, and no partial PNG is left (capture writes each frame to
/// a `.png.partial` file and renames it).
#[test]
fn full_disk() {
    let base = std::env::temp_dir().join(format!("dweet-cli-full-{}", std::process::id()));
    let probe = base.join("probe");
    let o = dweet(&[
        "capture",
        "default",
        "--frames",
        "0",
        "--out",
        probe.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let frame_size = std::fs::metadata(probe.join("default-000000.png"))
        .unwrap()
        .len();
    let mnt = base.join("mnt");
    std::fs::create_dir_all(&mnt).unwrap();
    let size = format!("size={}", frame_size * 5 / 2);
    let m = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &size, "tmpfs"])
        .arg(&mnt)
        .output();
    match m {
        Ok(m) if m.status.success() => {}
        other => {
            eprintln!("full_disk skipped: cannot mount a tmpfs here ({other:?})");
            let _ = std::fs::remove_dir_all(&base);
            return;
        }
    }
    let o = dweet(&[
        "capture",
        "default",
        "--frames",
        "0..8",
        "--out",
        mnt.to_str().unwrap(),
    ]);
    let names: Vec<String> = std::fs::read_dir(&mnt)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let pngs: Vec<tiny_skia::Pixmap> = names
        .iter()
        .filter(|n| n.ends_with(".png"))
        .map(|n| tiny_skia::Pixmap::load_png(mnt.join(n)).expect("a kept frame is a whole PNG"))
        .collect();
    let _ = Command::new("umount").arg(&mnt).status();
    let _ = std::fs::remove_dir_all(&base);
    assert_one_line_error(&o, "No space left on device");
    assert!(!pngs.is_empty() && pngs.len() < 8, "{names:?}");
    assert!(
        names.iter().all(|n| n.ends_with(".png")),
        "no partial file left: {names:?}"
    );
}
