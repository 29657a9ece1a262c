//! `**` under the Math profile. QuickJS computes `a ** b`, `a **= b` and the constant folding
//! of `2 ** 0.5` with the C library's `pow`. Its C code is built with `-Dpow=dweet_js_pow`
//! (`.cargo/config.toml`), so those calls land in [`dweet_js_pow`] instead, which applies the
//! profile of the engine that is running on this thread ([`Scope`], entered by every call into
//! the engine). Without a profile in scope it is the C library's `pow`, as before.
//!
//! QuickJS has already applied ECMAScript's rule for `(±1) ** ±Infinity` (NaN) before it calls
//! `pow`; the profiles' [`MathProfile::pow`] applies it again, which changes nothing.

use crate::jsmath::MathProfile;
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

thread_local! {
    /// The profile of the engine running on this thread, if any.
    static PROFILE: Cell<Option<MathProfile>> = const { Cell::new(None) };
}

/// Set once QuickJS has called [`dweet_js_pow`]: the build routes its `pow` here.
static CALLED: AtomicBool = AtomicBool::new(false);

/// QuickJS's `pow`, under the profile in scope on this thread.
#[no_mangle]
pub extern "C" fn dweet_js_pow(x: f64, y: f64) -> f64 {
    CALLED.store(true, Ordering::Relaxed);
    match PROFILE.with(Cell::get) {
        Some(p) => p.pow(x, y),
        None => x.powf(y),
    }
}

/// The profile that `**` follows on this thread while the scope lives; the previous one
/// (an engine called from inside another's native call) comes back when it drops.
pub(super) struct Scope(Option<MathProfile>);

impl Scope {
    pub(super) fn enter(p: MathProfile) -> Scope {
        Scope(PROFILE.with(|c| c.replace(Some(p))))
    }
}

impl Drop for Scope {
    fn drop(&mut self) {
        PROFILE.with(|c| c.set(self.0));
    }
}

/// Whether this build's QuickJS computes `**` through the Math profile. It does when built
/// inside this repository (`.cargo/config.toml` passes `-Dpow=dweet_js_pow` to its C build);
/// as a dependency of another crate, `**` is the C library's `pow` (Chromium's, and the
/// `chromium` profile's, on Linux) under every profile.
pub fn exponent_follows_profile() -> bool {
    static ANSWER: OnceLock<bool> = OnceLock::new();
    *ANSWER.get_or_init(|| {
        if CALLED.load(Ordering::Relaxed) {
            return true;
        }
        let Ok(rt) = rquickjs::Runtime::new() else {
            return false;
        };
        let Ok(ctx) = rquickjs::Context::full(&rt) else {
            return false;
        };
        // A variable exponent, so the operator runs rather than only the folding.
        let _ = ctx.with(|ctx| ctx.eval::<f64, _>("var e = 0.5; 2 ** e"));
        CALLED.load(Ordering::Relaxed)
    })
}
