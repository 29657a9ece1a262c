//! The window keeps the site's pace for a cheap JavaScript dweet (issue 15): `u` is called about
//! 60 times a second, never more (no catch-up), and the frame counter in the title follows the
//! wall clock (no drift).

use super::*;

/// The lowest call rate accepted, in calls per second: the site's pace is 60. The test-profile
/// binary measured 60.3 calls/s here on 2026-12-24 (the project's 2-core AMD EPYC VM, under
/// Xvfb, the window tests one at a time); on the 2026-12-17 machine it passed 50, and measured
/// 26.4 with a third of the VM's CPU stolen by its host (when a frame cost several times what
/// it does now). A runner paced at half the site's rate (30 calls/s) fails; a third of the
/// pace is left for a busy CI host.
const JS_PACE_FLOOR: f64 = 40.0;
/// The highest: a runner that catches up after a slow frame, or runs unpaced, goes past it.
const JS_PACE_CEILING: f64 = 62.0;

/// Measured at 18-20 calls/s while the display pass dominated (`display::scale::scale_over`
/// shrinking a 1920-wide canvas into a 960-wide window one pixel at a time); it passes since
/// that pass gathers four pixels at a time (issue 11).
#[test]
fn a_cheap_javascript_dweet_runs_at_the_sites_60_calls_a_second() {
    let _one_at_a_time = one_window_at_a_time();
    let Some(x) = x_server() else { return };
    let dir = TempDir::new("js-pace");
    let code = "c.width|=0;x.fillRect(960+S(t)*400,500,80,80)";
    let live = Live::start_titled(&x, &dir.0, &["run", "--code", code], "^dweet code");
    std::thread::sleep(Duration::from_secs(2)); // the first meter period
    let read = || {
        let t = live.title();
        (Instant::now(), title_frame(&t), t)
    };
    let (t0, f0, title0) = read();
    std::thread::sleep(Duration::from_secs(5));
    let (t1, f1, title1) = read();
    let (f0, f1) = (
        f0.unwrap_or_else(|| panic!("no frame in the title: {title0}")),
        f1.unwrap_or_else(|| panic!("no frame in the title: {title1}")),
    );
    let rate = (f1 - f0) as f64 / (t1 - t0).as_secs_f64();
    eprintln!("{rate:.1} calls/s ({f0} -> {f1}); {title1}");
    assert!(
        (JS_PACE_FLOOR..=JS_PACE_CEILING).contains(&rate),
        "u was called {rate:.1} times a second ({f0} -> {f1} in {:.2} s), not about 60: {title1}",
        (t1 - t0).as_secs_f64()
    );
    let mut fps = fps_readings(&live, 2);
    assert!(!fps.is_empty(), "no fps in the title: {}", live.title());
    fps.sort_by(f64::total_cmp);
    let median = fps[fps.len() / 2];
    assert!(
        median >= JS_PACE_FLOOR,
        "the title shows {median} fps: {}",
        live.title()
    );
    live.keys(&["Escape"]);
    let (status, err) = live.exit(30);
    assert!(status.success(), "{status}: {err}");
}
