//! The QuickJS-NG engine behind a JavaScript dweet: one runtime and context per dweet, the
//! bindings evaluated into it, Math.random seeded, and the time limit.
//!
//! Setup, in order: the helpers (support.js), `Path2D` and the shared path methods
//! (path2d.js), `DOMPoint` and `DOMMatrix` (geometry.js), the context and canvas bindings
//! (context.js), the
//! page's globals and entry points (driver.js), then the seeded `Math.random` (prelude.js,
//! called with the seed). The dweet's own code is compiled later, on the first frame, with the
//! canvas in place, since the site's fallback form can run code at compile time.
//!
//! The time limit is QuickJS's interrupt handler: it is polled while JavaScript runs, and once
//! the deadline of the current call has passed it interrupts the call with an exception that no
//! `try` in the dweet can catch.

use super::host::HostRef;
use crate::budget::Budget;
use rquickjs::allocator::{Allocator, RustAllocator};
use rquickjs::{context::EvalOptions, Context, Ctx, Function, Object, Persistent, Runtime, Value};
use std::cell::Cell;
use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};

const SUPPORT_JS: &str = include_str!("support.js");
const PATH2D_JS: &str = include_str!("path2d.js");
const CONTEXT_JS: &str = include_str!("context.js");
const GEOMETRY_JS: &str = include_str!("geometry.js");
const DRIVER_JS: &str = include_str!("driver.js");
/// The seeded `Math.random` (mulberry32), shared with the Node comparison harness.
pub const PRELUDE_JS: &str = include_str!("prelude.js");

/// The most memory the dweet's JavaScript may allocate by itself (QuickJS's own heap limit);
/// the dweet's [`Budget`], shared with the canvas, is charged for every block too.
pub const MEMORY_LIMIT: usize = 2 << 30;

/// Bytes the allocator adds to each block (rquickjs's size header, with alignment).
const HEADER: usize = 8;

/// The engine's allocator: Rust's, with every block charged to the dweet's budget, so the
/// JavaScript heap and the canvas share one limit. A block that does not fit is not allocated,
/// and QuickJS throws its out-of-memory error.
struct BudgetAlloc {
    budget: Arc<Budget>,
}

fn rounded(size: usize) -> Option<usize> {
    size.checked_add(7).map(|s| s / 8 * 8 + HEADER)
}

impl BudgetAlloc {
    /// Charges `n` bytes of heap, or records the refusal, so that an out-of-memory error the
    /// dweet's code never sees (one inside a Promise job becomes a rejection nobody handles)
    /// is still reported by the host.
    fn charge(&self, n: usize) -> bool {
        let ok = self.budget.try_charge(n);
        if !ok {
            let b = &self.budget;
            b.refuse(|| {
                format!(
                    "the JavaScript heap could not grow by {}: {} of the {} memory budget in use",
                    crate::budget::bytes_text(n as u64),
                    crate::budget::bytes_text(b.used() as u64),
                    crate::budget::bytes_text(b.limit() as u64),
                )
            });
        }
        ok
    }
}

unsafe impl Allocator for BudgetAlloc {
    fn alloc(&mut self, size: usize) -> *mut u8 {
        let Some(n) = rounded(size).filter(|&n| self.charge(n)) else {
            return std::ptr::null_mut();
        };
        let p = RustAllocator.alloc(size);
        if p.is_null() {
            self.budget.release(n);
        }
        p
    }

    fn calloc(&mut self, count: usize, size: usize) -> *mut u8 {
        let Some(total) = count.checked_mul(size).filter(|&t| t > 0) else {
            return std::ptr::null_mut();
        };
        let Some(n) = rounded(total).filter(|&n| self.charge(n)) else {
            return std::ptr::null_mut();
        };
        let p = RustAllocator.calloc(1, total);
        if p.is_null() {
            self.budget.release(n);
        }
        p
    }

    unsafe fn dealloc(&mut self, ptr: *mut u8) {
        if ptr.is_null() {
            return;
        }
        let n = RustAllocator::usable_size(ptr) + HEADER;
        RustAllocator.dealloc(ptr);
        self.budget.release(n);
    }

    unsafe fn realloc(&mut self, ptr: *mut u8, new_size: usize) -> *mut u8 {
        if ptr.is_null() {
            return self.alloc(new_size);
        }
        let old = RustAllocator::usable_size(ptr) + HEADER;
        let Some(new) = rounded(new_size) else {
            return std::ptr::null_mut();
        };
        if new > old && !self.charge(new - old) {
            return std::ptr::null_mut();
        }
        let p = RustAllocator.realloc(ptr, new_size);
        if p.is_null() {
            if new > old {
                self.budget.release(new - old);
            }
        } else if new < old {
            self.budget.release(old - new);
        }
        p
    }

    unsafe fn usable_size(ptr: *mut u8) -> usize {
        RustAllocator::usable_size(ptr)
    }
}

/// The most native stack the dweet's JavaScript may use; deeper recursion throws RangeError.
pub const STACK_LIMIT: usize = 1 << 20;

/// What one call into JavaScript ended with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// It returned normally.
    Clean,
    /// It threw: `String(e)`, and whether it was a missing-API error.
    Threw {
        /// The text the site shows.
        message: String,
        /// A MissingApiError from a stub.
        missing: bool,
    },
    /// The deadline passed and the call was interrupted.
    TimedOut,
}

/// The engine: runtime, context and the entry points of driver.js.
pub struct Engine {
    // Dropped before the context and runtime they live in.
    compile: Persistent<Function<'static>>,
    step: Persistent<Function<'static>>,
    pointer: Persistent<Function<'static>>,
    context: Context,
    runtime: Runtime,
    deadline: Rc<Cell<Option<Instant>>>,
    interrupted: Rc<Cell<bool>>,
    budget: Arc<Budget>,
    /// The Math profile, which `**` follows too ([`super::pow`]).
    math: crate::jsmath::MathProfile,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine").finish_non_exhaustive()
    }
}

fn sloppy() -> EvalOptions {
    let mut o = EvalOptions::default();
    o.global = true;
    o.strict = false;
    o
}

/// The text of a caught exception value: `String(e)`, as the site shows it.
fn text_of<'js>(ctx: &Ctx<'js>, v: Value<'js>) -> String {
    use rquickjs::FromJs;
    match rquickjs::Coerced::<String>::from_js(ctx, v) {
        Ok(s) => s.0,
        Err(_) => {
            let _ = ctx.catch();
            "Uncaught exception (its String() threw)".into()
        }
    }
}

impl Engine {
    /// Starts an engine bound to `host`, with `Math.random` seeded by `seed`, `math`'s
    /// functions as `Math.*`, and its heap charged to `budget`.
    pub fn new(
        host: &HostRef,
        seed: u32,
        budget: &Arc<Budget>,
        math: crate::jsmath::MathProfile,
    ) -> anyhow::Result<Engine> {
        let runtime = Runtime::new_with_alloc(BudgetAlloc {
            budget: budget.clone(),
        })
        .map_err(|e| anyhow::anyhow!("starting QuickJS: {e}"))?;
        runtime.set_memory_limit(MEMORY_LIMIT.min(budget.limit()));
        runtime.set_max_stack_size(STACK_LIMIT);
        let deadline: Rc<Cell<Option<Instant>>> = Rc::new(Cell::new(None));
        let interrupted = Rc::new(Cell::new(false));
        {
            let (deadline, interrupted) = (deadline.clone(), interrupted.clone());
            runtime.set_interrupt_handler(Some(Box::new(move || {
                let over = deadline.get().is_some_and(|d| Instant::now() >= d);
                if over {
                    interrupted.set(true);
                }
                over
            })));
        }
        let _pow = super::pow::Scope::enter(math);
        let context =
            Context::full(&runtime).map_err(|e| anyhow::anyhow!("starting QuickJS: {e}"))?;
        let (compile, step, pointer) = context
            .with(|ctx| -> rquickjs::Result<_> {
                let fail = |ctx: &Ctx<'_>, e: rquickjs::Error| {
                    if matches!(e, rquickjs::Error::Exception) {
                        let v = ctx.catch();
                        rquickjs::Error::new_from_js_message("script", "bindings", text_of(ctx, v))
                    } else {
                        e
                    }
                };
                let run = |src: &str| -> rquickjs::Result<Function<'_>> {
                    ctx.eval_with_options(src, sloppy())
                        .map_err(|e| fail(&ctx, e))
                };
                let native = super::native::table(&ctx, host, math)?;
                let helpers: Object = run(SUPPORT_JS)?
                    .call((native.clone(),))
                    .map_err(|e| fail(&ctx, e))?;
                run(PATH2D_JS)?
                    .call::<_, ()>((native.clone(), helpers.clone()))
                    .map_err(|e| fail(&ctx, e))?;
                ctx.eval_with_options::<(), _>(GEOMETRY_JS, sloppy())
                    .map_err(|e| fail(&ctx, e))?;
                let bound: Object = run(CONTEXT_JS)?
                    .call((native.clone(), helpers.clone()))
                    .map_err(|e| fail(&ctx, e))?;
                let entry: Object = run(DRIVER_JS)?
                    .call((native, helpers, bound))
                    .map_err(|e| fail(&ctx, e))?;
                run(PRELUDE_JS)?
                    .call::<_, ()>((seed,))
                    .map_err(|e| fail(&ctx, e))?;
                let get = |k: &str| -> rquickjs::Result<Persistent<Function<'static>>> {
                    let f: Function = entry.get(k)?;
                    Ok(Persistent::save(&ctx, f))
                };
                Ok((get("compile")?, get("step")?, get("pointer")?))
            })
            .map_err(|e| anyhow::anyhow!("setting up the dweet's JavaScript globals: {e}"))?;
        Ok(Engine {
            compile,
            step,
            pointer,
            context,
            runtime,
            deadline,
            interrupted,
            budget: budget.clone(),
            math,
        })
    }

    /// Runs the queued Promise jobs (microtasks) until none is left, as a browser does after
    /// each task, or until the deadline passes. A job's exception is dropped, as the browser
    /// only logs an unhandled rejection.
    fn run_microtasks(&self) {
        if !self.runtime.is_job_pending() || self.interrupted.get() {
            return;
        }
        self.context.with(|ctx| {
            // Each failing job returns here; the queue goes on after it.
            while ctx.drain_jobs().is_err() {
                if self.interrupted.get() {
                    return;
                }
            }
        });
    }

    /// Runs `f` in the context with the deadline `limit` from now, and classifies the result.
    fn call(
        &self,
        limit: Duration,
        f: impl for<'js> FnOnce(&Ctx<'js>) -> rquickjs::Result<Value<'js>>,
    ) -> (Outcome, Option<String>) {
        let _pow = super::pow::Scope::enter(self.math);
        self.interrupted.set(false);
        let at = Instant::now().checked_add(limit);
        self.deadline.set(at);
        self.budget.set_deadline(at);
        let r = self.context.with(|ctx| match f(&ctx) {
            Ok(v) => (Outcome::Clean, value_result(&v)),
            Err(rquickjs::Error::Exception) => {
                let v = ctx.catch();
                if self.interrupted.get() {
                    (Outcome::TimedOut, None)
                } else {
                    (
                        Outcome::Threw {
                            message: text_of(&ctx, v),
                            missing: false,
                        },
                        None,
                    )
                }
            }
            Err(e) => (
                Outcome::Threw {
                    message: format!("InternalError: {e}"),
                    missing: false,
                },
                None,
            ),
        });
        self.run_microtasks();
        self.deadline.set(None);
        self.budget.set_deadline(None);
        if self.interrupted.get() {
            return (Outcome::TimedOut, None);
        }
        r
    }

    /// Compiles the dweet as the site does; `Some(text)` is the syntax error, which `u` then
    /// throws on every call.
    pub fn compile(&self, code: &str, limit: Duration) -> Result<Option<String>, Outcome> {
        let (o, v) = self.call(limit, |ctx| {
            let f = self.compile.clone().restore(ctx)?;
            f.call((code,))
        });
        match o {
            Outcome::Clean => Ok(v),
            other => Err(other),
        }
    }

    /// Calls `u(t)` with the global `frame` set to `frame`.
    pub fn step(&self, t: f64, frame: u64, limit: Duration) -> Outcome {
        let (o, v) = self.call(limit, |ctx| {
            let f = self.step.clone().restore(ctx)?;
            f.call((t, frame as f64))
        });
        match (o, v) {
            (Outcome::Clean, Some(kind_text)) => parse_threw(&kind_text),
            (o, _) => o,
        }
    }

    /// Evaluates `src` at global scope (sloppy) and returns `String()` of its value, or the
    /// error's text: for tools that read the dweet's state, such as `dweet verify` reading the
    /// photon dweet's map from `u`.
    pub fn eval_string(&self, src: &str, limit: Duration) -> Result<String, String> {
        let wrapped = format!(
            "String(eval({}))",
            serde_json::to_string(src).unwrap_or_default()
        );
        let (o, v) = self.call(limit, |ctx| {
            ctx.eval_with_options(wrapped.as_str(), sloppy())
        });
        match o {
            Outcome::Clean => Ok(v.unwrap_or_default()),
            Outcome::Threw { message, .. } => Err(message),
            Outcome::TimedOut => Err("timed out".into()),
        }
    }

    /// Delivers a mouse event of `type` to the handlers; `props` as driver.js's `pointer` takes.
    pub fn pointer(&self, kind: &str, p: &PointerProps, limit: Duration) -> Outcome {
        let (o, v) = self.call(limit, |ctx| {
            let f = self.pointer.clone().restore(ctx)?;
            let o = Object::new(ctx.clone())?;
            o.set("x", p.x)?;
            o.set("y", p.y)?;
            o.set("dx", p.dx)?;
            o.set("dy", p.dy)?;
            o.set("button", p.button)?;
            o.set("buttons", p.buttons)?;
            o.set("time", p.time)?;
            f.call((kind, o))
        });
        match (o, v) {
            (Outcome::Clean, Some(text)) => Outcome::Threw {
                message: text,
                missing: false,
            },
            (o, _) => o,
        }
    }
}

/// The numbers of a mouse event as driver.js reads them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointerProps {
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
    /// Movement since the last event.
    pub dx: f64,
    /// Movement since the last event.
    pub dy: f64,
    /// The button that changed (0 main).
    pub button: i32,
    /// Buttons held, as a bit mask.
    pub buttons: i32,
    /// Milliseconds since the dweet started.
    pub time: f64,
}

/// A non-null result of step(): `[kind, text]` joined as `kind\ntext` by value_result.
fn parse_threw(s: &str) -> Outcome {
    let (kind, text) = s.split_once('\n').unwrap_or(("exception", s));
    Outcome::Threw {
        message: text.to_string(),
        missing: kind == "missing",
    }
}

/// A returned value as text: null/undefined → None; `[kind, text]` → `kind\ntext`; a string →
/// itself.
fn value_result(v: &Value<'_>) -> Option<String> {
    if v.is_null() || v.is_undefined() {
        return None;
    }
    if let Some(a) = v.as_array() {
        let kind: String = a.get(0).unwrap_or_default();
        let text: String = a.get(1).unwrap_or_default();
        return Some(format!("{kind}\n{text}"));
    }
    v.as_string().and_then(|s| s.to_string().ok())
}
