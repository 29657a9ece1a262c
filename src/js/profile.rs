//! Where a JavaScript dweet's frame time goes: the probe the native table (native.rs) updates
//! when profiling is on, and [`CallProfile`], what it counted.
//!
//! With profiling off (the default) each native call reads one `Cell<bool>` and nothing else,
//! and nothing a probe does touches the canvas, so the pixels are the same either way.
//!
//! With profiling on, each native call is counted by its class ([`CallClass`]) and the time
//! spent inside the Rust [`Context`](crate::Context) method it calls (path building, colour
//! parsing, tiny-skia rasterising, pixel copies) is added up as `raster`. The cost of getting
//! there (the `with(x)` lookup, the binding's argument conversion in context.js, the crossing
//! into Rust) cannot be timed from inside without costing more than itself, so
//! [`crate::js::bench`] estimates it as each class's calls times that class's per-call cost,
//! calibrated in a fresh engine on the same machine.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// The kinds of native call whose crossing costs are calibrated separately.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CallClass {
    /// A context or canvas method (`fillRect`, `arc`, `beginPath`, getters).
    Method,
    /// A property setter (`fillStyle=`, `lineWidth=`, `c.width=`).
    Setter,
    /// A `Math` function run in Rust (`S`, `C`, `T`, `Math.*`).
    Math,
}

impl CallClass {
    /// The class of the native called `name` in the table.
    pub fn of(name: &str) -> CallClass {
        match name {
            "setLineDash" | "setTransform" => CallClass::Method,
            n if n.starts_with("set") => CallClass::Setter,
            _ => CallClass::Method,
        }
    }
}

/// What the probe counted while profiling was on.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CallProfile {
    /// Time inside the Rust canvas methods (rasterising and the canvas's own work).
    pub raster: Duration,
    /// Calls of context and canvas methods.
    pub method_calls: u64,
    /// Calls of property setters.
    pub setter_calls: u64,
    /// Calls of `Math` functions run in Rust.
    pub math_calls: u64,
}

/// The counters the natives share (one per engine).
#[derive(Debug, Default)]
pub struct Probe {
    on: Cell<bool>,
    raster: Cell<Duration>,
    method: Cell<u64>,
    setter: Cell<u64>,
    math: Cell<u64>,
}

impl Probe {
    /// Turns counting on or off.
    pub fn set_on(&self, on: bool) {
        self.on.set(on);
    }

    /// `Some(now)` when profiling, for [`Probe::end`].
    #[inline]
    pub fn start(&self) -> Option<Instant> {
        if self.on.get() {
            Some(Instant::now())
        } else {
            None
        }
    }

    /// Counts a call of `class` that began at `started` (a canvas call: its time is raster).
    #[inline]
    pub fn end(&self, class: CallClass, started: Option<Instant>) {
        if let Some(t) = started {
            self.raster.set(self.raster.get() + t.elapsed());
            self.count(class);
        }
    }

    /// Counts a call of `class` whose body is not canvas work (the `Math` functions).
    #[inline]
    pub fn count_if_on(&self, class: CallClass) {
        if self.on.get() {
            self.count(class);
        }
    }

    fn count(&self, class: CallClass) {
        let c = match class {
            CallClass::Method => &self.method,
            CallClass::Setter => &self.setter,
            CallClass::Math => &self.math,
        };
        c.set(c.get() + 1);
    }

    /// What was counted since the last take, and resets the counters.
    pub fn take(&self) -> CallProfile {
        CallProfile {
            raster: self.raster.take(),
            method_calls: self.method.take(),
            setter_calls: self.setter.take(),
            math_calls: self.math.take(),
        }
    }
}
