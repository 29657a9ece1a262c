//! A dweet that panics in its first frame, on one frame, or on every frame: the runner keeps
//! going, capture reports each kind of message once and counts repeats (a message whose
//! numbers change every frame is one kind), and 100k panicking frames leak nothing.

use dweet::ErrorLog;
use dweet::{Context, Runner};
use std::process::Command;

fn rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = s.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4)
}

#[test]
fn first_frame_panic_then_the_dweet_runs_on() {
    let mut r = Runner::new(Box::new(|_t: f64, x: &mut Context| {
        if x.frame() == 1 {
            panic!("first frame");
        }
        x.fill_rect(x.frame() as f64, 0.0, 1.0, 1.0);
    }));
    let e = r.step().error.expect("the first call panics");
    assert!(e.starts_with("first frame"), "{e}");
    r.run_to(10, |f| assert!(f.error.is_none()));
    assert_eq!(
        r.context().pixmap().unwrap().pixel(9, 0).unwrap().alpha(),
        255
    );
}

/// Runs the ignored test `name` of this binary alone in a child process (the other tests of
/// the binary would share its memory and its stderr), with `env` set; its output.
fn child(name: &str, env: (&str, &str)) -> std::process::Output {
    Command::new(std::env::current_exe().unwrap())
        .args(["--exact", name, "--ignored", "--nocapture", "--test-threads", "1"])
        .env(env.0, env.1)
        .output()
        .unwrap()
}

#[test]
fn a_hundred_thousand_panicking_frames_leak_nothing() {
    let o = child("panics::child_hundred_thousand_panics", ("DWEET_CHILD", "1"));
    let err = String::from_utf8_lossy(&o.stderr);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("1 passed"), "the child ran: {out}");
}

/// Not run by itself: the child process of `a_hundred_thousand_panicking_frames_leak_nothing`,
/// alone in its process so that its resident memory is its own.
#[test]
#[ignore]
fn child_hundred_thousand_panics() {
    let mut r = Runner::new(Box::new(|t: f64, x: &mut Context| {
        x.fill_rect(0.0, 0.0, 2.0, 2.0);
        panic!("always, t>{}", t.floor().min(0.0)); // the same message, from a formatted panic
    }));
    let mut log = ErrorLog::default();
    let mut printed = 0;
    let mut step = |r: &mut Runner, n: u64| {
        for _ in 0..n {
            let e = r.step().error.expect("every call panics");
            printed += log.record(&e).is_some() as u64;
        }
    };
    step(&mut r, 2_000); // warm up allocator pools
    let before = rss_kib();
    step(&mut r, 100_000);
    let after = rss_kib();
    assert_eq!(r.next_frame(), 102_000);
    assert_eq!(log.total(), 102_000);
    if let (Some(b), Some(a)) = (before, after) {
        assert!(
            a <= b + 2048,
            "resident memory grew from {b} KiB to {a} KiB"
        );
    }
    // Printed: the message, then at 10, 100, 1000, 10^4 and 10^5 repeats.
    assert_eq!(printed, 6);
}

/// Not run by itself: the child process of `capture_counts_repeats`.
#[test]
#[ignore]
fn child_capture_of_a_panicking_dweet() {
    let mode = std::env::var("DWEET_PANIC_MODE").unwrap_or_default();
    let mut r = Runner::new(Box::new(move |t: f64, x: &mut Context| {
        match mode.as_str() {
            "every" => panic!("boom"),
            // A message that changes every frame: the frame number and t in it.
            "varying" => panic!("boom in frame {} at t={t}", x.frame()),
            _ if x.frame() == 1 => panic!("boom"),
            _ => {}
        }
    }));
    let dir = std::env::temp_dir().join(format!("dweet-panics-{}", std::process::id()));
    let paths = dweet::capture(&mut r, "p", &[1999], &dir, false, |e| {
        if let Some(line) = e.stderr_line() {
            eprintln!("{line}");
        }
    })
    .unwrap();
    assert_eq!(paths.len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn capture_counts_repeats() {
    for (mode, lines) in [("every", 4), ("varying", 4), ("first", 1)] {
        let o = child("panics::child_capture_of_a_panicking_dweet", ("DWEET_PANIC_MODE", mode));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        let reports: Vec<&str> = err.lines().filter(|l| l.contains("boom")).collect();
        // 2000 panics: the message once, then at 10, 100 and 1000 repeats, whether or not
        // its numbers change each frame (they are one kind; the count line says so).
        assert_eq!(reports.len(), lines, "{mode}: {reports:#?}");
        if mode == "varying" {
            assert!(
                reports[0].contains("boom in frame 1 at t=0 at "),
                "{reports:#?}"
            );
            assert!(
                reports[3].contains("boom in frame 1000 at t=16.65")
                    && reports[3].contains("(repeated 1000 times with varying numbers"),
                "{reports:#?}"
            );
        }
    }
}
