//! What a dweet is to the runtime: the [`Dweet`] trait, closures as dweets, and `S`, `C`, `T`.
//!
//! `S`, `C` and `T` are `Math.sin`, `Math.cos` and `Math.tan` of this thread's math profile
//! ([`MathProfile::current`], default Chromium), bit for bit as that engine computes them.
//!
//! A dweet is the body of `u(t)`. Ported to Rust it is a closure `|t, x| { ... }`, or a type with
//! a `frame` method, that draws into the [`Context`]. It keeps its own state between calls, as a
//! dweet keeps state on `u` and in globals: a closure captures it, a type holds it in fields.

use crate::canvas::Context;
use crate::jsmath::MathProfile;
use std::time::Duration;

/// A dweet: called once per frame with the site's `t` and the canvas/context `x`.
pub trait Dweet {
    /// One call of `u(t)`. `x.frame()` is the global `frame` (n+1 on call n).
    fn frame(&mut self, t: f64, x: &mut Context);

    /// A status line the host shows beside the clock (the photon dweet shows its photon count
    /// and error estimate). Default: none.
    fn status(&self) -> Option<String> {
        None
    }

    /// Live mode only: the time left in this 1/60 s frame, which an adaptive dweet may spend on
    /// extra work before its next `frame` call. Headless runs never call it, so their output
    /// depends only on the frame number. Default: ignored.
    fn set_live_budget(&mut self, _budget: Option<Duration>) {}

    /// Live mode only: the width in pixels the canvas is shown at (the window's 16:9 frame),
    /// told before each frame; a dweet that draws at a chosen resolution may follow it.
    /// Default: ignored.
    fn set_view_width(&mut self, _width: u32) {}

    /// Messages for the host to show once, taken (the photon dweet says why its map is a
    /// hash map). The library never prints them itself. Default: none.
    fn take_notes(&mut self) -> Vec<String> {
        Vec::new()
    }

    /// Live mode only: a mouse event over the shown canvas, for dweets that assign handlers
    /// (`c.onmousemove`, `onclick`); a handler may draw on `x`. Default: ignored.
    fn pointer(&mut self, _event: &PointerEvent, _x: &mut Context) {}
}

/// What the mouse did, as [`Dweet::pointer`] receives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointerKind {
    /// The pointer moved.
    Move,
    /// A button was pressed.
    Down,
    /// A button was released.
    Up,
}

/// A mouse event: where it is within the shown 16:9 frame, in window pixels (the site's
/// `clientX`/`clientY` are CSS pixels within its frame), and the buttons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointerEvent {
    /// Move, press or release.
    pub kind: PointerKind,
    /// Pixels from the frame's left edge.
    pub x: f64,
    /// Pixels from the frame's top edge.
    pub y: f64,
    /// The button pressed or released: 0 main, 1 middle, 2 secondary (as `MouseEvent.button`).
    pub button: u8,
    /// The buttons held, as `MouseEvent.buttons` (1 main, 2 secondary, 4 middle).
    pub buttons: u8,
}

impl<F: FnMut(f64, &mut Context)> Dweet for F {
    fn frame(&mut self, t: f64, x: &mut Context) {
        self(t, x)
    }
}

/// `S`: `Math.sin` of this thread's profile ([`MathProfile::current`]), bit for bit; a
/// feedback dweet amplifies one last-bit difference into another picture.
#[allow(non_snake_case)]
#[inline]
pub fn S(v: f64) -> f64 {
    MathProfile::current().sin(v)
}

/// `C`: `Math.cos` of this thread's profile ([`MathProfile::current`]).
#[allow(non_snake_case)]
#[inline]
pub fn C(v: f64) -> f64 {
    MathProfile::current().cos(v)
}

/// `T`: `Math.tan` of this thread's profile ([`MathProfile::current`]).
#[allow(non_snake_case)]
#[inline]
pub fn T(v: f64) -> f64 {
    MathProfile::current().tan(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closures_are_dweets_and_keep_state() {
        let mut calls = 0;
        let mut d = |t: f64, x: &mut Context| {
            calls += 1;
            x.fill_rect(t, 0.0, 1.0, 1.0);
        };
        let mut x = Context::with_size(4, 4);
        Dweet::frame(&mut d, 0.0, &mut x);
        Dweet::frame(&mut d, 1.0, &mut x);
        assert_eq!(calls, 2);
        assert_eq!(x.pixmap().unwrap().pixel(1, 0).unwrap().alpha(), 255);
    }
}
