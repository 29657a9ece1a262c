//! Real dweets: their JavaScript run in an embedded QuickJS-NG engine (rquickjs), drawing on
//! the same [`Context`] as the Rust ports. Behind the cargo feature `js`.
//!
//! [`JsDweet`] runs a dweet as dwitter.net's page does (docs/javascript.md):
//! - the body is compiled as the site's `newCode(code)` does it (dweet.html, lionleaf/dwitter
//!   master): `eval("function u(t) {\n"+code+"\n}")`, a direct sloppy eval inside a function,
//!   whose result becomes the global `u`. So `u` inside the body is that function's local
//!   binding: a dweet that reassigns `u` (`for(u=0;...)`, common in golfed dweets) keeps
//!   running, as the site's comment says it must. (`new Function("t", code)`, the site's older
//!   form, would break them.) A code error is shown on every frame and the canvas left alone;
//! - the globals `c`, `x`, `S`, `C`, `T`, `R`, `u`, `time`, `frame` are plain writable globals;
//!   implicit globals and properties on `u` persist across frames; `frame` is n+1 in call n;
//! - `x` and `c` are objects whose prototypes carry the methods, getters and setters (so
//!   `with(x)` finds them), converting arguments as WebIDL does before calling the
//!   [`Context`] method of the same name (see context.js and `native.rs`);
//! - `Math.random` is mulberry32 seeded with [`JsOptions::seed`] (default 0) before the dweet
//!   runs (prelude.js, the same file the Node harness installs), so runs are deterministic;
//! - `Math.*` and the `**` operator follow the Math profile ([`crate::jsmath::MathProfile`]):
//!   `**` through a hook in QuickJS's C build, see [`exponent_follows_profile`];
//! - an exception in `u` is kept as [`JsDweet::last_error`] and shown as the status; the next
//!   frame runs as usual, and a clean frame clears it;
//! - a call longer than [`JsOptions::frame_limit`] (4.1 s, the site's) is interrupted, and the
//!   dweet is paused for good with the site's message [`TIMED_OUT`]: later frames do not call
//!   `u`. A native call past the limit (a huge `fillText`, a chain of blurs) stops drawing at
//!   the deadline, and the call times out the same way;
//! - Promise jobs (microtasks) run after each call of `u` and each event dispatch, within the
//!   same deadline;
//! - the engine's heap and the canvas share one memory budget ([`JsOptions::memory`],
//!   [`crate::budget`]): a request over it fails as in a browser (an out-of-memory
//!   `RangeError`/`InternalError`, or nothing drawn) and is reported ([`JsDweet::last_refusal`]);
//! - `Date` and `performance.now()` run on the frame clock: `Date.now()` is
//!   [`DATE_EPOCH_MS`] + 1000 t, in UTC, so reruns are byte-identical (the site leaves both on
//!   the visitor's wall clock);
//! - browser APIs this runtime lacks (gradients, patterns, `getTransform`,
//!   `document`, `Image`, ...) are stubs that record their name ([`JsDweet::missing_apis`]) and
//!   throw a `MissingApiError`. Text, shadows, filters, Path2D, clipping, dashes, `DOMPoint` and
//!   `DOMMatrix` are bound.
//!
//! Nothing a dweet does can panic the host: every failure is a [`JsError`].

pub mod bench;
pub mod corpus;
mod engine;
mod error;
mod fast;
mod host;
pub(crate) mod native;
mod pow;
pub mod profile;

pub use crate::runner::TIMED_OUT;
pub use engine::PRELUDE_JS;
pub use error::{JsError, JsErrorKind};
pub use pow::exponent_follows_profile;

use crate::budget::{Budget, Refusal};
use crate::canvas::Context;
use crate::program::{Dweet, PointerEvent, PointerKind};
use engine::{Engine, Outcome, PointerProps};
use host::HostRef;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `Date.now()` at `t = 0`: 2024-01-02T00:00:00Z, the day the site's runner page last changed.
pub const DATE_EPOCH_MS: f64 = 1_704_153_600_000.0;

/// How to run a JavaScript dweet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JsOptions {
    /// The `Math.random` seed (mulberry32). Default 0.
    pub seed: u32,
    /// The longest a call of `u` may run before it is interrupted. Default: the site's 4.1 s.
    pub frame_limit: Duration,
    /// The dweet's memory budget in bytes, for its JavaScript heap and its canvas together
    /// ([`crate::budget`]). Default [`crate::budget::DEFAULT_MEMORY`].
    pub memory: usize,
}

impl Default for JsOptions {
    fn default() -> Self {
        JsOptions {
            seed: 0,
            frame_limit: crate::runner::FRAME_LIMIT,
            memory: crate::budget::DEFAULT_MEMORY,
        }
    }
}

/// A dweet's JavaScript, run in its own QuickJS-NG engine.
#[derive(Debug)]
pub struct JsDweet {
    code: String,
    opts: JsOptions,
    host: HostRef,
    engine: Engine,
    compiled: bool,
    syntax_error: Option<String>,
    last_error: Option<JsError>,
    timed_out: bool,
    started: Instant,
    last_pointer: Option<(f64, f64)>,
    budget: Arc<Budget>,
    last_refusal: Option<Refusal>,
}

impl JsDweet {
    /// An engine for `code` with this thread's math profile
    /// ([`MathProfile::current`](crate::MathProfile::current)) as its `Math`. Errs only if the
    /// engine cannot start; a syntax error in `code` is reported on every frame, as the site does.
    pub fn new(code: &str, opts: JsOptions) -> anyhow::Result<JsDweet> {
        Self::with_math(code, opts, crate::MathProfile::current())
    }

    /// An engine for `code` whose `Math.*`, `S`, `C` and `T` are `math`'s.
    pub fn with_math(
        code: &str,
        opts: JsOptions,
        math: crate::MathProfile,
    ) -> anyhow::Result<JsDweet> {
        let host = host::Host::new_ref();
        let budget = Budget::new(opts.memory);
        let engine = Engine::new(&host, opts.seed, &budget, math)?;
        Ok(JsDweet {
            code: code.to_string(),
            opts,
            host,
            engine,
            compiled: false,
            syntax_error: None,
            last_error: None,
            timed_out: false,
            started: Instant::now(),
            last_pointer: None,
            budget,
            last_refusal: None,
        })
    }

    /// The memory budget the dweet's engine and canvas share.
    pub fn budget(&self) -> &Arc<Budget> {
        &self.budget
    }

    /// What the budget refused during the last frame (or event): buffers not allocated, a
    /// draw stopped at the deadline. `None` when nothing was.
    pub fn last_refusal(&self) -> Option<&Refusal> {
        self.last_refusal.as_ref()
    }

    /// Turns profiling on or off: while on, each call into the canvas and `Math` natives is
    /// counted and its time inside the canvas method added up ([`profile`]). The pixels do not
    /// depend on it.
    pub fn set_profiling(&mut self, on: bool) {
        self.host.borrow().probe.set_on(on);
    }

    /// What profiling counted since the last take (zero when it was off), and resets it.
    pub fn take_profile(&mut self) -> profile::CallProfile {
        self.host.borrow().probe.take()
    }

    /// The last frame's error; `None` after a clean frame.
    pub fn last_error(&self) -> Option<&JsError> {
        self.last_error.as_ref()
    }

    /// The browser APIs the dweet touched that this runtime lacks, by name (`x.fillText`,
    /// `document`), sorted.
    pub fn missing_apis(&self) -> Vec<String> {
        self.host.borrow().missing.keys().cloned().collect()
    }

    /// True once a frame ran past the limit; the dweet is then paused.
    pub fn timed_out(&self) -> bool {
        self.timed_out
    }

    /// Evaluates `expr` in the dweet's global scope and returns `String()` of it, or the
    /// error's text (for tools: `dweet verify photon` reads the map off `u` with it).
    pub fn eval_string(&self, expr: &str) -> Result<String, String> {
        self.engine.eval_string(expr, self.opts.frame_limit)
    }

    /// The syntax error of the code, once the first frame has compiled it.
    pub fn syntax_error(&self) -> Option<&str> {
        self.syntax_error.as_deref()
    }

    /// Compiles the code now, as the first frame would, and returns its syntax error if it
    /// has one (so a reload can refuse code that would only throw).
    pub fn check_syntax(&mut self) -> Option<String> {
        if !self.compiled {
            let host = self.host.clone();
            let mut scratch = Context::new();
            host::with_canvas(&host, &mut scratch, || {
                self.ensure_compiled();
            });
        }
        self.syntax_error.clone()
    }

    fn classify(&mut self, o: Outcome) -> Option<JsError> {
        let missing_now = std::mem::take(&mut self.host.borrow_mut().missing_now);
        match o {
            Outcome::Clean => None,
            Outcome::TimedOut => {
                self.timed_out = true;
                Some(JsError::new(JsErrorKind::Timeout, TIMED_OUT))
            }
            Outcome::Threw { message, missing } => {
                let message = crate::output::message(&message);
                let kind = if self.syntax_error.is_some() {
                    JsErrorKind::Syntax
                } else if missing || missing_now {
                    JsErrorKind::MissingApi
                } else {
                    JsErrorKind::Exception
                };
                Some(JsError::new(kind, message))
            }
        }
    }

    /// Compiles on the first frame (with the canvas in place); false if that timed out.
    fn ensure_compiled(&mut self) -> bool {
        if self.compiled {
            return true;
        }
        self.compiled = true;
        match self.engine.compile(&self.code, self.opts.frame_limit) {
            Ok(err) => {
                self.syntax_error = err;
                true
            }
            Err(o) => {
                self.last_error = self.classify(o);
                false
            }
        }
    }

    /// Delivers a mouse event to the dweet's handlers (`c.onmousemove`, `onclick`, listeners
    /// added with `addEventListener`), drawing on `x`. A button release also sends `click`.
    /// A handler's exception is not shown, as the browser only logs it; a handler past the time
    /// limit pauses the dweet like a frame.
    pub fn pointer_event(&mut self, ev: &PointerEvent, x: &mut Context) {
        if self.timed_out {
            return;
        }
        let (dx, dy) = match self.last_pointer {
            Some((px, py)) => (ev.x - px, ev.y - py),
            None => (0.0, 0.0),
        };
        self.last_pointer = Some((ev.x, ev.y));
        let p = PointerProps {
            x: ev.x,
            y: ev.y,
            dx,
            dy,
            button: ev.button as i32,
            buttons: ev.buttons as i32,
            time: self.started.elapsed().as_secs_f64() * 1000.0,
        };
        let types: &[&str] = match ev.kind {
            PointerKind::Move => &["pointermove", "mousemove"],
            PointerKind::Down => &["pointerdown", "mousedown"],
            PointerKind::Up if ev.button == 0 => &["pointerup", "mouseup", "click"],
            PointerKind::Up => &["pointerup", "mouseup"],
        };
        x.set_budget(Some(self.budget.clone()));
        let started = Instant::now();
        let (host, engine, limit) = (self.host.clone(), &self.engine, self.opts.frame_limit);
        let outcome = host::with_canvas(&host, x, || {
            for ty in types {
                if let o @ Outcome::TimedOut = engine.pointer(ty, &p, limit) {
                    return o;
                }
            }
            Outcome::Clean
        });
        let outcome = over_limit(outcome, started, limit);
        self.last_refusal = self.budget.take_refusal();
        if outcome == Outcome::TimedOut {
            self.last_error = self.classify(outcome);
        } else {
            self.host.borrow_mut().missing_now = false;
        }
    }
}

impl Dweet for JsDweet {
    fn frame(&mut self, t: f64, x: &mut Context) {
        if self.timed_out {
            return; // paused, as the site pauses a dweet that timed out
        }
        x.set_budget(Some(self.budget.clone()));
        let host = self.host.clone();
        let started = Instant::now();
        let outcome = host::with_canvas(&host, x, || {
            if !self.ensure_compiled() {
                return None;
            }
            Some(
                self.engine
                    .step(t, x_frame(&self.host), self.opts.frame_limit),
            )
        });
        self.last_refusal = self.budget.take_refusal();
        if let Some(o) = outcome {
            let o = over_limit(o, started, self.opts.frame_limit);
            self.last_error = self.classify(o);
        }
    }

    fn status(&self) -> Option<String> {
        self.last_error.as_ref().map(|e| e.message.clone())
    }

    fn pointer(&mut self, ev: &PointerEvent, x: &mut Context) {
        self.pointer_event(ev, x);
    }
}

/// A call that ran past the limit without being interrupted (a long native call: the engine
/// polls its deadline only while JavaScript runs) times out all the same, as the site's loop
/// buster pauses a dweet whose frame ran over 4.1 s.
fn over_limit(o: Outcome, started: Instant, limit: Duration) -> Outcome {
    if started.elapsed() > limit {
        Outcome::TimedOut
    } else {
        o
    }
}

/// The global `frame` for this call, as the runner set it on the context.
fn x_frame(host: &HostRef) -> u64 {
    host.borrow().x.frame()
}
