//! Session tests for a dweet that panics: in its first frame, on one frame, on every frame.
//! The session keeps calling `u`, the title shows the message until a call succeeds, and the
//! log prints a line per kind of message at 1, 10, 100, ... (no display needed).

use super::*;
use crate::Context;
use std::cell::Cell;
use std::rc::Rc;

fn session(d: impl crate::Dweet + 'static, paused: bool, t0: Instant) -> Session {
    let dir = std::env::temp_dir().join("dweet-session-panics");
    Session::new("p", Runner::new(Box::new(d)), dir, paused, None, t0)
}

#[test]
fn panics_every_frame_keep_running_and_do_not_flood_the_log() {
    // The message changes every frame (the frame number is in it), until `good` is set.
    let good = Rc::new(Cell::new(false));
    let g = good.clone();
    let d = move |_t: f64, x: &mut Context| {
        x.fill_rect(0.0, 0.0, 4.0, 4.0);
        if !g.get() {
            panic!("bad\nframe {}", x.frame());
        }
    };
    let t0 = Instant::now();
    let mut s = session(d, false, t0);
    for k in 0..2000u32 {
        let done = s.frame(t0 + FRAME_PERIOD * k, true);
        assert_eq!(done.calls, 1, "frame {k} was called");
        let title = s.title();
        assert!(
            title.contains(&format!("| bad frame {} at src/", k + 1)),
            "{title}"
        );
        assert!(!title.contains('\n'));
    }
    assert!(!s.paused() && s.next_due().is_some(), "still running");
    assert_eq!(s.runner().next_frame(), 2000);
    assert_eq!(s.runner().errors.total(), 2000);
    // The message once, then at 10, 100 and 1000 of its kind.
    assert_eq!(s.error_lines(), 4);
    let drawn = s.runner().context().pixmap().unwrap().pixel(1, 1).unwrap();
    assert_eq!(drawn.alpha(), 255, "what u drew before panicking is kept");
    // A good call clears the message.
    good.set(true);
    assert_eq!(s.frame(t0 + FRAME_PERIOD * 2000, true).calls, 1);
    assert!(!s.title().contains("bad"), "{}", s.title());
    assert_eq!(s.error_lines(), 4);
}

#[test]
fn a_panic_on_one_frame_shows_until_the_next_call() {
    let d = |_t: f64, x: &mut Context| {
        if x.frame() == 3 {
            panic!("only on frame 3");
        }
        x.fill_rect(x.frame() as f64, 0.0, 1.0, 1.0);
    };
    let t0 = Instant::now();
    let mut s = session(d, false, t0);
    let mut seen = Vec::new();
    for k in 0..6u32 {
        s.frame(t0 + FRAME_PERIOD * k, true);
        seen.push(s.title().contains("only on frame 3"));
    }
    assert_eq!(seen, [false, false, true, false, false, false]);
    assert_eq!((s.runner().errors.total(), s.error_lines()), (1, 1));
    let p = s.runner().context().pixmap().unwrap();
    assert_eq!(p.pixel(4, 0).unwrap().alpha(), 255, "frames after it drew");
    assert_eq!(p.pixel(3, 0).unwrap().alpha(), 0, "frame 3 drew nothing");
}

#[test]
fn a_panic_in_the_first_frame_shows_at_once_and_clears_on_a_step() {
    let d = |_t: f64, x: &mut Context| {
        if x.frame() == 1 {
            panic!("first");
        }
    };
    // Paused: frame 0 runs as the session starts, so the first title already says it.
    let t0 = Instant::now();
    let mut s = session(d, true, t0);
    assert!(
        s.title().contains("| paused | first at src/"),
        "{}",
        s.title()
    );
    s.push(Action::Step);
    assert_eq!(s.frame(t0, true).calls, 1);
    assert!(!s.title().contains("first"), "{}", s.title());
    // A restart runs frame 0 again: the panic comes back, and is counted, not printed again.
    s.push(Action::Restart);
    s.frame(t0, true);
    assert!(s.title().contains("| first at src/"), "{}", s.title());
    assert_eq!((s.runner().errors.total(), s.error_lines()), (2, 1));
    // Running: the first due frame panics, the next one clears it.
    let mut s = session(d, false, t0);
    s.frame(t0, true);
    assert!(s.title().contains("| first at src/"), "{}", s.title());
    s.frame(t0 + FRAME_PERIOD, true);
    assert!(!s.title().contains("first"));
    assert_eq!(s.runner().next_frame(), 2);
}
