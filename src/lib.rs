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
//!
//! The public API is the list of `pub use` items below, plus a few namespaces for the larger
//! parts: [`display`] (how the page shows a canvas), [`clock`] (the site's `t`), [`metrics`]
//! (image differences), [`jsmath`] (the browsers' `Math`), [`registry`] and [`dweets`] (the
//! dweets this crate carries), [`photon`] (the photon renderer), and behind features [`js`]
//! (dweets' JavaScript), [`verify`] (JavaScript against a port) and [`window`] (the live host).
//! The library never prints: long runs report [`Event`]s to a callback.
#![warn(missing_docs, missing_debug_implementations)]

mod atomic_write;
pub mod budget;
mod canvas;
mod capture;
pub mod clock;
mod color;
pub mod display;
mod event;
mod frames;
#[cfg(feature = "js")]
pub mod js;
pub mod jsmath;
pub mod jsnum;
pub mod metrics;
pub mod output;
pub mod photon;
pub mod port;
mod program;
pub mod record;
pub mod registry;
mod runner;
mod settings;
#[cfg(feature = "js")]
pub mod verify;
#[cfg(feature = "window")]
pub mod window;

/// The porting guide, `docs/porting.md`: its `rust` blocks run as doc tests.
#[cfg(all(doctest, feature = "js"))]
#[doc = include_str!("../docs/porting.md")]
pub struct PortingGuide;

/// The dweets this crate carries, one file each under `dweets/` beside the JavaScript it ports
/// (mounted from there: the folder sits at the top of the package, as the project's layout has
/// it, so this is the crate's one `#[path]`).
#[path = "../dweets/mod.rs"]
pub mod dweets;

pub use atomic_write::{partial_files, write_atomic};
pub use canvas::state::Matrix;
pub use canvas::{
    CanvasFilter, CanvasStyle, CompositeOp, Context, DrawState, FillRule, Filter, ImageData,
    LineCap, LineJoin, Paint, Path2D, Shadow, TextAlign, TextBaseline, TextMetrics, DEFAULT_HEIGHT,
    DEFAULT_WIDTH, MAX_AREA, MAX_SIDE,
};
pub use capture::{
    capture, capture_with, frame_file_name, frame_png, raw_frame_file_name, CaptureOptions,
};
pub use color::{hsl_to_rgb, parse_css_color, Alpha, Color, RColor, R};
pub use event::Event;
pub use frames::{parse_frames, MAX_FRAME};
pub use jsmath::{MathProfile, UnknownProfile};
pub use jsnum::{js_number_to_string, to_int32, to_uint32, JsRandom};
pub use program::{Dweet, PointerEvent, PointerKind, C, S, T};
pub use runner::{
    call_guarded, form_of, ErrorLog, FrameReport, Runner, FRAME_LIMIT, MAX_FORMS, TIMED_OUT,
};
pub use settings::Settings;
