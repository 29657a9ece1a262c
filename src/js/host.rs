//! The Rust state the native functions reach: the canvas while a frame runs, and the record of
//! missing APIs.
//!
//! The runner owns the [`Context`]; for the length of a call into JavaScript the dweet swaps it
//! into the [`Host`] (a move of a few hundred bytes, the pixels stay where they are) and swaps
//! it back after, so the natives borrow it safely through a `RefCell` and the runner sees every
//! pixel drawn. No native calls back into JavaScript, so a borrow never overlaps another.

use crate::canvas::Context;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

/// What the native functions share.
#[derive(Debug)]
pub struct Host {
    /// The canvas and context during a call; an empty 0x0 placeholder between calls.
    pub x: Context,
    /// Missing APIs touched so far, with how many times.
    pub missing: BTreeMap<String, u64>,
    /// Set by a missing-API record during the current call.
    pub missing_now: bool,
    /// The profiling counters the natives update ([`super::profile`]).
    pub probe: Rc<super::profile::Probe>,
}

/// The shared handle.
pub type HostRef = Rc<RefCell<Host>>;

impl Host {
    /// A host with the empty placeholder canvas.
    pub fn new_ref() -> HostRef {
        Rc::new(RefCell::new(Host {
            x: Context::with_size(0, 0),
            missing: BTreeMap::new(),
            missing_now: false,
            probe: Rc::default(),
        }))
    }

    /// Records a use of a missing API.
    pub fn record_missing(&mut self, name: &str) {
        *self.missing.entry(name.to_string()).or_default() += 1;
        self.missing_now = true;
    }
}

/// Runs `f` with `x` swapped into the host, and swaps it back, even if `f` panics.
pub fn with_canvas<R>(host: &HostRef, x: &mut Context, f: impl FnOnce() -> R) -> R {
    struct Back<'a> {
        host: &'a HostRef,
        x: &'a mut Context,
    }
    impl Drop for Back<'_> {
        fn drop(&mut self) {
            if let Ok(mut h) = self.host.try_borrow_mut() {
                std::mem::swap(self.x, &mut h.x);
            }
        }
    }
    std::mem::swap(x, &mut host.borrow_mut().x);
    let _back = Back { host, x };
    f()
}
