//! `dweet`: a Dwitter runtime in Rust.
//!
//! A dweet is the body of `u(t)`, called 60 times a second to draw on a 1920x1080 canvas with
//! the helpers `S`, `C`, `T` and `R`. Here a dweet is a Rust closure (or a [`Dweet`] type) that
//! draws into a [`Context`], the canvas `c` and its 2D context `x` in one, backed by a tiny-skia
//! pixmap. Frames go one way: dweet → context → pixmap → the window's presenter or a PNG.
//!
//! ```
//! use dweet::{Context, Runner, S};
//! let mut r = Runner::new(Box::new(|t: f64, x: &mut Context| {
//!     x.set_canvas_width(1920.0);
//!     for i in 0..9 {
//!         x.fill_rect(400.0 + i as f64 * 100.0 + S(t) * 300.0, 400.0, 50.0, 200.0);
//!     }
//! }));
//! r.step();
//! let frame = dweet::display::render_site_frame(r.context());
//! assert_eq!(frame.width(), 1920);
//! ```
#![warn(missing_docs, missing_debug_implementations)]

pub mod canvas;
pub mod capture;
pub mod cli;
pub mod clock;
pub mod color;
pub mod display;
pub mod dweet;
#[cfg(feature = "js")]
pub mod js;
pub mod jsmath;
pub mod metrics;
pub mod photon;
pub mod plot;
pub mod progress;
pub mod registry;
pub mod runner;
pub mod settings;
#[cfg(feature = "js")]
pub mod verify;
#[cfg(feature = "window")]
pub mod window;

#[path = "../dweets/mod.rs"]
pub mod dweets;

pub use canvas::Context;
pub use color::{Color, RColor, R};
pub use dweet::{Dweet, PointerEvent, PointerKind, C, S, T};
pub use jsmath::MathProfile;
pub use runner::Runner;
pub use settings::Settings;
