//! The headless runner: calls a dweet frame after frame on the site's clock, and survives it.
//!
//! As on dwitter.net, an exception (here: a panic) in `u` is caught and reported, and the dweet
//! is called again on the next frame; the canvas keeps whatever the dweet drew before it failed.
//! A call over 4.1 s is reported as over dwitter's frame limit, and the dweet is paused, as the
//! site's loop buster pauses it: later steps move the clock without calling it.
//!
//! Panic messages are captured by a panic hook installed once, which stays silent for panics
//! inside a dweet call and defers to the previous hook for any other panic. Repeated messages
//! are counted by [`ErrorLog`] rather than printed again.

use crate::canvas::Context;
use crate::clock::Clock;
use crate::program::Dweet;
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;
use std::time::{Duration, Instant};

/// dwitter's frame time limit.
pub const FRAME_LIMIT: Duration = Duration::from_millis(4100);

/// The site's message when a call runs past [`FRAME_LIMIT`] and the dweet is paused.
pub const TIMED_OUT: &str = "Frame timed out, paused dweet.";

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
    /// True when the call took longer than [`FRAME_LIMIT`]; the dweet is then paused.
    pub over_limit: bool,
    /// What the canvas's memory budget refused during the call, if it has one.
    pub refused: Option<crate::budget::Refusal>,
    /// True when the call was skipped: the dweet is paused after a call over the limit.
    pub skipped: bool,
}

/// Counts errors so a dweet that fails every frame does not flood the log.
///
/// Messages are grouped by their *form*: the text with every run of digits (and the `.`, `e`
/// or sign inside a number) replaced by `#`, and a trailing panic location (` at file:line`)
/// kept as it is. So `t=0.05 too big` and `t=0.0666 too big` from one `panic!` are one form,
/// while the same text panicking at two lines is two. [`record`](ErrorLog::record) returns the
/// line to print: the first message of each form, then one line at each power of ten of its
/// count (10, 100, ...), which names the count and says when the numbers varied (the line then
/// shows the latest message). At most [`MAX_FORMS`] forms are kept; messages of further new
/// forms are counted together and said at 1, 10, 100, ... of them.
///
/// A form seen again after other errors is still a repeat: a dweet that alternates between
/// two panics prints each once, then their counts.
#[derive(Debug, Default, Clone)]
pub struct ErrorLog {
    forms: std::collections::HashMap<String, Form>,
    others: u64,
    total: u64,
}

/// The most distinct message forms [`ErrorLog`] keeps apart.
pub const MAX_FORMS: usize = 1024;

#[derive(Debug, Clone)]
struct Form {
    count: u64,
    first: String,
    varied: bool,
}

impl ErrorLog {
    /// Records one error; returns what to print, if anything.
    pub fn record(&mut self, msg: &str) -> Option<String> {
        // With room for the `… (N more characters)` of a message shortened before.
        let msg = &*crate::output::shorten(msg, crate::output::MAX_MESSAGE + 64);
        self.total += 1;
        let key = form_of(msg);
        if let Some(f) = self.forms.get_mut(&key) {
            f.count += 1;
            f.varied |= f.first != msg;
            let r = f.count;
            return (r >= 10 && one_or_power_of_ten(r)).then(|| {
                if f.varied {
                    format!("{msg} (repeated {r} times with varying numbers; the latest shown)")
                } else {
                    format!("{msg} (repeated {r} times)")
                }
            });
        }
        if self.forms.len() < MAX_FORMS {
            let first = msg.to_string();
            self.forms.insert(
                key,
                Form {
                    count: 1,
                    first: first.clone(),
                    varied: false,
                },
            );
            return Some(first);
        }
        self.others += 1;
        let n = self.others;
        one_or_power_of_ten(n).then(|| {
            format!(
                "{msg} ({n} errors of new kinds past the first {MAX_FORMS} kinds; not all shown)"
            )
        })
    }

    /// Errors recorded so far.
    pub fn total(&self) -> u64 {
        self.total
    }
}

/// True for 1, 10, 100, ...
pub fn one_or_power_of_ten(mut v: u64) -> bool {
    while v >= 10 && v % 10 == 0 {
        v /= 10;
    }
    v == 1
}

/// A message's form for [`ErrorLog`]: numbers as `#`, a trailing ` at file:line` kept.
pub fn form_of(msg: &str) -> String {
    let (text, at) = match msg.rsplit_once(" at ") {
        Some((text, at))
            if at.rsplit_once(':').is_some_and(|(file, line)| {
                !file.is_empty()
                    && !file.contains(' ')
                    && !line.is_empty()
                    && line.bytes().all(|b| b.is_ascii_digit())
            }) =>
        {
            (text, Some(at))
        }
        _ => (msg, None),
    };
    let mut out = String::with_capacity(msg.len());
    let mut chars = text.chars().peekable();
    let mut prev: Option<char> = None;
    while let Some(c) = chars.next() {
        // A number: digits, with a point, an exponent and signs inside it; a sign or point
        // just before the digits belongs to it.
        let starts = c.is_ascii_digit()
            || (matches!(c, '-' | '+' | '.')
                && chars.peek().is_some_and(|d| d.is_ascii_digit())
                && !prev.is_some_and(|p| p.is_ascii_alphanumeric()));
        if starts {
            let mut last = c;
            while let Some(&d) = chars.peek() {
                let exp_sign = matches!(d, '-' | '+') && matches!(last, 'e' | 'E');
                if d.is_ascii_digit() || d == '.' || matches!(d, 'e' | 'E') || exp_sign {
                    last = d;
                    chars.next();
                } else {
                    break;
                }
            }
            out.push('#');
            prev = Some('#');
        } else {
            out.push(c);
            prev = Some(c);
        }
    }
    if let Some(at) = at {
        out.push_str(" at ");
        out.push_str(at);
    }
    out
}

/// A dweet, its canvas and its clock: the state of one running dweet.
pub struct Runner {
    dweet: Box<dyn Dweet>,
    x: Context,
    clock: Clock,
    /// The errors seen so far.
    pub errors: ErrorLog,
    last_error: Option<String>,
    timed_out: bool,
    /// The pause rule's limit ([`FRAME_LIMIT`] unless set).
    frame_limit: Duration,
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
            timed_out: false,
            frame_limit: FRAME_LIMIT,
        }
    }

    /// Pauses the dweet after a call longer than `limit` instead of the site's [`FRAME_LIMIT`]
    /// (a slow machine, a dweet that is heavy on purpose). A JavaScript dweet's engine has a
    /// limit of its own ([`crate::js::JsOptions::frame_limit`]): set both alike.
    pub fn set_frame_limit(&mut self, limit: Duration) {
        self.frame_limit = limit;
    }

    /// The pause rule's limit: [`FRAME_LIMIT`] unless [`Runner::set_frame_limit`] changed it.
    pub fn frame_limit(&self) -> Duration {
        self.frame_limit
    }

    /// Charges the canvas's allocations to `budget` (see [`Context::set_budget`]).
    pub fn set_budget(&mut self, budget: Option<std::sync::Arc<crate::budget::Budget>>) {
        self.x.set_budget(budget);
    }

    /// True once a call ran over the frame limit ([`FRAME_LIMIT`]): the dweet is paused, as the site's loop
    /// buster pauses it, and later steps do not call it (the clock still moves on).
    pub fn timed_out(&self) -> bool {
        self.timed_out
    }

    /// Runs the next call of `u`, catching a panic; after a call over the limit, only moves
    /// the clock.
    pub fn step(&mut self) -> FrameReport {
        let (n, t) = self.clock.tick();
        self.x.set_frame(crate::clock::frame_of(n));
        if self.timed_out {
            return FrameReport {
                n,
                t,
                elapsed: Duration::ZERO,
                error: None,
                over_limit: false,
                refused: None,
                skipped: true,
            };
        }
        let start = Instant::now();
        let (dweet, x) = (&mut self.dweet, &mut self.x);
        let result = call_guarded(|| dweet.frame(t, x));
        let elapsed = start.elapsed();
        let error = result.err();
        self.last_error = error.clone();
        let over_limit = elapsed > self.frame_limit;
        self.timed_out |= over_limit;
        FrameReport {
            n,
            t,
            elapsed,
            error,
            over_limit,
            refused: self.x.budget().and_then(|b| b.take_refusal()),
            skipped: false,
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
        self.timed_out = false;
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

    /// Passes a mouse event to the dweet, which may draw on the canvas (window only).
    pub fn pointer(&mut self, event: &crate::program::PointerEvent) {
        let (dweet, x) = (&mut self.dweet, &mut self.x);
        if let Err(e) = call_guarded(|| dweet.pointer(event, x)) {
            self.errors.record(&e);
        }
    }

    /// Passes the live frame budget to the dweet (window only).
    pub fn set_live_budget(&mut self, budget: Option<Duration>) {
        self.dweet.set_live_budget(budget);
    }

    /// Tells the dweet the width the canvas is shown at (window only).
    pub fn set_view_width(&mut self, width: u32) {
        self.dweet.set_view_width(width);
    }

    /// The dweet's messages for the host to show once ([`Dweet::take_notes`]), taken.
    pub fn take_notes(&mut self) -> Vec<String> {
        self.dweet.take_notes()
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
    fn messages_that_differ_only_in_numbers_are_one_kind() {
        let mut log = ErrorLog::default();
        let printed: Vec<_> = (0..2000u64)
            .filter_map(|n| {
                let t = crate::clock::t_of(n);
                log.record(&format!("frame {n}: t={t} bad, -{n}e-3 at src/d.rs:7"))
            })
            .collect();
        assert_eq!(printed.len(), 4, "{printed:#?}");
        assert_eq!(printed[0], "frame 0: t=0 bad, -0e-3 at src/d.rs:7");
        let t = crate::clock::t_of(999);
        assert_eq!(
            printed[3],
            format!(
                "frame 999: t={t} bad, -999e-3 at src/d.rs:7 \
                 (repeated 1000 times with varying numbers; the latest shown)"
            )
        );
        // Another panic site, or other words, is another kind.
        assert!(log
            .record("frame 5: t=1 bad, -1e-3 at src/d.rs:8")
            .is_some());
        assert!(log
            .record("frame 5: t=1 worse, -1e-3 at src/d.rs:7")
            .is_some());
        // Alternating kinds are each counted, not printed each time.
        let mut log = ErrorLog::default();
        let n = (0..1000)
            .filter_map(|i| log.record(if i % 2 == 0 { "a" } else { "b" }))
            .count();
        assert_eq!(n, 2 * 3, "each once, then at 10 and 100");
        assert_eq!(form_of("x=1.5e+30, y=-2 at a.rs:12"), "x=#, y=# at a.rs:12");
        assert_eq!(form_of("v2 at 3"), "v# at #");
    }

    #[test]
    fn new_kinds_past_the_cap_are_counted_together() {
        let mut log = ErrorLog::default();
        let words = |i: usize| format!("kind {}", char::from_u32(0x4e00 + i as u32).unwrap());
        let printed = (0..MAX_FORMS + 100)
            .filter_map(|i| log.record(&words(i)))
            .collect::<Vec<_>>();
        assert_eq!(printed.len(), MAX_FORMS + 3); // then 1, 10, 100 of the others
        assert!(printed[MAX_FORMS]
            .ends_with("(1 errors of new kinds past the first 1024 kinds; not all shown)"));
        assert_eq!(log.total(), MAX_FORMS as u64 + 100);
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
