//! The headless runner: calls a dweet frame after frame on the site's clock, and survives it.
//!
//! As on dwitter.net, an exception (here: a panic) in `u` is caught and reported, and the dweet
//! is called again on the next frame; the canvas keeps whatever the dweet drew before it failed.
//! A call over 4.1 s is reported as over dwitter's frame limit (the site would pause the
//! dweet; headless runs report it and go on, and the window pauses).
//!
//! Panic messages are captured by a panic hook installed once, which stays silent for panics
//! inside a dweet call and defers to the previous hook for any other panic. Repeated messages
//! are counted by [`ErrorLog`] rather than printed again.

use crate::canvas::Context;
use crate::clock::Clock;
use crate::dweet::Dweet;
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;
use std::time::{Duration, Instant};

/// dwitter's frame time limit.
pub const FRAME_LIMIT: Duration = Duration::from_millis(4100);

thread_local! {
    static IN_DWEET: Cell<bool> = const { Cell::new(false) };
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_DWEET.with(Cell::get) {
                let msg = if let Some(s) = info.payload().downcast_ref::<&str>() {
                    s.to_string()
                } else if let Some(s) = info.payload().downcast_ref::<String>() {
                    s.clone()
                } else {
                    "panic".to_string()
                };
                let at = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{msg}{at}")));
            } else {
                prev(info);
            }
        }));
    });
}

/// Calls `f` with panics caught; returns the panic message on failure.
pub fn call_guarded<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    install_hook();
    IN_DWEET.with(|c| c.set(true));
    let r = catch_unwind(AssertUnwindSafe(f));
    IN_DWEET.with(|c| c.set(false));
    r.map_err(|_| {
        LAST_PANIC
            .with(|p| p.borrow_mut().take())
            .unwrap_or_else(|| "panic".into())
    })
}

/// What happened in one call of `u`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    /// The call number, from 0.
    pub n: u64,
    /// The `t` it received.
    pub t: f64,
    /// Time spent in `u`.
    pub elapsed: Duration,
    /// The panic message, if the call panicked.
    pub error: Option<String>,
    /// True when the call took longer than [`FRAME_LIMIT`].
    pub over_limit: bool,
}

/// Counts errors so a dweet that fails every frame does not flood the log.
///
/// [`record`](ErrorLog::record) returns the line to print: the first occurrence of a message,
/// then one line at each power of ten of repeats (`(repeated 10 times)`, 100, ...).
#[derive(Debug, Default, Clone)]
pub struct ErrorLog {
    last: Option<String>,
    repeats: u64,
    total: u64,
}

impl ErrorLog {
    /// Records one error; returns what to print, if anything.
    pub fn record(&mut self, msg: &str) -> Option<String> {
        self.total += 1;
        if self.last.as_deref() == Some(msg) {
            self.repeats += 1;
            let r = self.repeats + 1;
            return (r >= 10 && r.is_power_of_ten()).then(|| format!("{msg} (repeated {r} times)"));
        }
        self.last = Some(msg.to_string());
        self.repeats = 0;
        Some(msg.to_string())
    }

    /// Errors recorded so far.
    pub fn total(&self) -> u64 {
        self.total
    }
}

trait PowerOfTen {
    fn is_power_of_ten(self) -> bool;
}
impl PowerOfTen for u64 {
    fn is_power_of_ten(self) -> bool {
        let mut v = self;
        while v >= 10 && v % 10 == 0 {
            v /= 10;
        }
        v == 1
    }
}

/// A dweet, its canvas and its clock: the state of one running dweet.
pub struct Runner {
    dweet: Box<dyn Dweet>,
    x: Context,
    clock: Clock,
    /// The errors seen so far.
    pub errors: ErrorLog,
    last_error: Option<String>,
}

impl std::fmt::Debug for Runner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Runner")
            .field("n", &self.clock.n())
            .field("errors", &self.errors)
            .finish()
    }
}

impl Runner {
    /// A runner at frame 0 on a fresh 1920x1080 canvas.
    pub fn new(dweet: Box<dyn Dweet>) -> Self {
        Runner {
            dweet,
            x: Context::new(),
            clock: Clock::new(),
            errors: ErrorLog::default(),
            last_error: None,
        }
    }

    /// Runs the next call of `u`, catching a panic.
    pub fn step(&mut self) -> FrameReport {
        let (n, t) = self.clock.tick();
        self.x.set_frame(crate::clock::frame_of(n));
        let start = Instant::now();
        let (dweet, x) = (&mut self.dweet, &mut self.x);
        let result = call_guarded(|| dweet.frame(t, x));
        let elapsed = start.elapsed();
        let error = result.err();
        self.last_error = error.clone();
        FrameReport {
            n,
            t,
            elapsed,
            error,
            over_limit: elapsed > FRAME_LIMIT,
        }
    }

    /// Runs calls until the next one would be frame `n` (nothing if already there or past).
    pub fn run_to(&mut self, n: u64, mut on_frame: impl FnMut(&FrameReport)) {
        while self.clock.n() < n {
            let r = self.step();
            on_frame(&r);
        }
    }

    /// Back to frame 0 with a cleared 1920x1080 canvas, as the site's restart does. The dweet's
    /// own state is kept, as `u`'s properties survive a restart on the site.
    pub fn restart(&mut self) {
        self.clock.restart();
        self.x
            .resize(crate::canvas::DEFAULT_WIDTH, crate::canvas::DEFAULT_HEIGHT);
        *self.x.style_mut() = Default::default();
    }

    /// Replaces the dweet (restart with new code) and restarts.
    pub fn replace(&mut self, dweet: Box<dyn Dweet>) {
        self.dweet = dweet;
        self.restart();
    }

    /// The canvas and context.
    pub fn context(&self) -> &Context {
        &self.x
    }

    /// The number of the next call.
    pub fn next_frame(&self) -> u64 {
        self.clock.n()
    }

    /// The `t` of the last call made (0 before any).
    pub fn last_t(&self) -> f64 {
        crate::clock::t_of(self.clock.n().saturating_sub(1))
    }

    /// The dweet's status line.
    pub fn status(&self) -> Option<String> {
        self.dweet.status()
    }

    /// The last call's panic message, if it panicked.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    /// Passes the live frame budget to the dweet (window only).
    pub fn set_live_budget(&mut self, budget: Option<Duration>) {
        self.dweet.set_live_budget(budget);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panics_are_caught_and_the_next_frame_runs() {
        let d = |t: f64, x: &mut Context| {
            if x.frame() == 2 {
                panic!("boom at {t}");
            }
            x.fill_rect(x.frame() as f64, 0.0, 1.0, 1.0);
        };
        let mut r = Runner::new(Box::new(d));
        assert!(r.step().error.is_none());
        let e = r.step().error.expect("frame 2 panics");
        assert!(e.starts_with("boom at 0.01666"), "{e}");
        assert!(r.step().error.is_none());
        let p = r.context().pixmap().unwrap();
        assert_eq!(p.pixel(1, 0).unwrap().alpha(), 255);
        assert_eq!(p.pixel(3, 0).unwrap().alpha(), 255);
    }

    #[test]
    fn repeated_errors_are_counted_not_printed() {
        let mut log = ErrorLog::default();
        let printed: Vec<_> = (0..1000).filter_map(|_| log.record("same")).collect();
        assert_eq!(
            printed,
            vec![
                "same",
                "same (repeated 10 times)",
                "same (repeated 100 times)",
                "same (repeated 1000 times)"
            ]
        );
        assert_eq!(log.record("other").as_deref(), Some("other"));
        assert_eq!(log.total(), 1001);
    }

    #[test]
    fn restart_clears_and_rewinds() {
        let mut r = Runner::new(Box::new(|_t: f64, x: &mut Context| {
            x.set_canvas_width(64.0);
            x.fill_rect(0.0, 0.0, 5.0, 5.0)
        }));
        r.run_to(3, |_| {});
        assert_eq!(r.next_frame(), 3);
        r.restart();
        assert_eq!(r.next_frame(), 0);
        assert_eq!(r.context().canvas_width(), 1920);
    }
}
