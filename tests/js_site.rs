//! The site's semantics for a dweet's JavaScript (dwitter-runtime.md): sloppy mode, writable
//! globals, implicit globals and `u`'s properties persisting, `frame`, `with(x)`, unicode-packed
//! `eval`, the compile fallback, and seeded `Math.random`.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsErrorKind, JsOptions};
use dweet::{Context, Dweet, Runner};

/// Runs `code` for `frames` frames and returns the runner (whose context holds the pixels).
fn run(code: &str, frames: u64) -> (Runner, *const JsDweet) {
    let d = Box::new(JsDweet::new(code, JsOptions::default()).expect("engine starts"));
    let p: *const JsDweet = &*d;
    let mut r = Runner::new(d);
    r.run_to(frames, |f| {
        assert!(f.error.is_none(), "no panic: {:?}", f.error)
    });
    (r, p)
}

/// Runs `code` directly on a context, frame by frame, returning the dweet and the context.
fn frames(code: &str, n: u64) -> (JsDweet, Context) {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    for i in 0..n {
        x.set_frame(i + 1);
        d.frame(dweet::clock::t_of(i), &mut x);
    }
    (d, x)
}

fn alpha(x: &Context, px: u32, py: u32) -> u8 {
    x.pixmap().unwrap().pixel(px, py).unwrap().alpha()
}

#[test]
fn a_rect_is_drawn() {
    let (d, x) = frames("x.fillRect(1,2,3,4)", 1);
    assert_eq!(d.last_error(), None);
    assert_eq!(alpha(&x, 1, 2), 255);
    assert_eq!(alpha(&x, 4, 2), 0);
    let _ = run;
}
