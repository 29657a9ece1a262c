//! The canvas `c` and its 2D context `x`, as one value: [`Context`].
//!
//! In the browser the bitmap, the element's CSS and the context state all belong to one canvas, and
//! setting `c.width` or `c.height` resets all of them at once. A Rust port therefore gets one
//! `&mut Context` and reaches the canvas through it: `c.width=128` is
//! `x.set_canvas_width(128.0)`, `c.style.filter='invert(1)'` is `x.style_mut().set("filter", "invert(1)")`.
//!
//! The context is split by concern:
//! - [`state`]: the drawing state that `save`/`restore` keep (styles, alpha, composite, lines, transform);
//! - [`rect`]: `fillRect`, `clearRect`, `strokeRect`, with the fast path for aligned opaque rects;
//! - [`path`]: the current path (`beginPath` … `fill`/`stroke`);
//! - [`arc`]: `arc` and `ellipse`, added to the current path;
//! - [`curves`]: `quadraticCurveTo`, `bezierCurveTo`, `arcTo`, `roundRect`;
//! - [`path2d`]: `Path2D` objects (with [`svg_path`] for SVG path data), `isPointInPath`;
//! - [`clip`]: the clipping region, respected by every painting operation;
//! - [`dash`]: `setLineDash`, `lineDashOffset`, and stroking with dashes;
//! - [`composite`]: painting a shape with the current paint and composite operation;
//! - `legacy_blend`: Skia's legacy blend of a solid colour `source-over` (Chrome's arithmetic,
//!   which tiny-skia's pipeline does not share) and `fillRect`'s edge coverage;
//! - [`draw_image`]: `drawImage` of the canvas onto itself;
//! - [`shadow`], [`filter`], [`effects`], [`blur`]: `shadow*` and `filter`, drawing a shape
//!   through a layer that is blurred, filtered and composited;
//! - `guard`: makes any finite geometry safe for tiny-skia before it draws (huge or
//!   overflowing coordinates);
//! - [`image`]: `getImageData`/`putImageData`;
//! - [`text`]: `fillText`, `strokeText`, `measureText`, with [`font`] (the `font` shorthand),
//!   [`faces`] (the shipped fonts) and [`glyphs`] (layout and outlines);
//! - [`style`]: the canvas element's CSS (`background`, `filter`), applied only at display time.
//!
//! Every method that takes numbers ignores the call when one of them is NaN or infinite, as the
//! HTML canvas specification says; none of them panics.

pub(crate) mod arc;
mod blend;
pub(crate) mod blur;
pub(crate) mod clip;
pub(crate) mod composite;
pub(crate) mod curves;
pub(crate) mod dash;
pub(crate) mod draw_image;
pub(crate) mod effects;
pub(crate) mod faces;
pub(crate) mod filter;
pub(crate) mod font;
pub(crate) mod glyphs;
mod guard;
pub(crate) mod image;
pub(crate) mod legacy_blend;
mod legacy_image;
pub(crate) mod path;
pub(crate) mod path2d;
pub(crate) mod rect;
pub(crate) mod shadow;
mod shadow_rect;
pub(crate) mod state;
pub(crate) mod style;
pub(crate) mod svg_path;
pub(crate) mod text;

use crate::budget::{bytes_text, Budget, Charge};
use std::sync::Arc;
use tiny_skia::{Pixmap, PremultipliedColorU8};

pub use composite::CompositeOp;
pub use filter::CanvasFilter;
pub use image::ImageData;
pub use path::FillRule;
pub use path2d::Path2D;
pub use shadow::Shadow;
pub use state::{DrawState, LineCap, LineJoin, Paint};
pub use style::{CanvasStyle, Filter};
pub use text::{TextAlign, TextBaseline, TextMetrics};

/// The canvas size the site starts with, and restores on restart.
pub const DEFAULT_WIDTH: u32 = 1920;
/// See [`DEFAULT_WIDTH`].
pub const DEFAULT_HEIGHT: u32 = 1080;

/// The largest canvas area, in pixels, that gets a bitmap (Chrome's limit is 2^28).
///
/// A larger canvas keeps its size but has no bitmap: drawing on it does nothing, as in a browser
/// that failed to allocate it.
pub const MAX_AREA: u64 = 1 << 28;

/// The largest width or height that gets a bitmap (Chrome's limit). A larger `c.width` reads
/// back as assigned (up to 2^31-1, the IDL reflection's range), with no bitmap.
pub const MAX_SIDE: u32 = 32767;

/// The canvas `c` and its 2D context `x`.
///
/// # Guarantees
/// - `pixmap()` is `Some` exactly when the canvas is non-empty, within [`MAX_AREA`] and
///   [`MAX_SIDE`], and its bitmap fits the memory budget ([`Context::set_budget`]); then its
///   size is `canvas_width() x canvas_height()`.
/// - Every pixel is valid premultiplied RGBA, whatever calls were made.
#[derive(Debug, Clone)]
pub struct Context {
    width: u32,
    height: u32,
    pixmap: Option<Pixmap>,
    pub(crate) state: DrawState,
    pub(crate) stack: Vec<DrawState>,
    pub(crate) path: path::PathState,
    style: CanvasStyle,
    frame: u64,
    budget: Option<Arc<Budget>>,
    pixmap_charge: Charge,
}

impl Default for Context {
    fn default() -> Self {
        Self::new()
    }
}

impl Context {
    /// A 1920x1080 transparent canvas with a fresh context, as a dweet first sees it.
    pub fn new() -> Self {
        Self::with_size(DEFAULT_WIDTH, DEFAULT_HEIGHT)
    }

    /// A transparent canvas of the given size with a fresh context.
    pub fn with_size(width: u32, height: u32) -> Self {
        let mut x = Context {
            width: 0,
            height: 0,
            pixmap: None,
            state: DrawState::default(),
            stack: Vec::new(),
            path: path::PathState::default(),
            style: CanvasStyle::default(),
            frame: 0,
            budget: None,
            pixmap_charge: Charge::default(),
        };
        x.resize(width, height);
        x
    }

    /// The canvas width, `c.width`.
    pub fn canvas_width(&self) -> u32 {
        self.width
    }

    /// The canvas height, `c.height`.
    pub fn canvas_height(&self) -> u32 {
        self.height
    }

    /// `c.width = v`: resizes, clears to transparent and resets the context state, even when
    /// `v` is the current width.
    ///
    /// `v` goes through the IDL `unsigned long` conversion: ToUint32, and a value past 2^31-1
    /// (a negative number, say) sets the HTML default of 300. A width past [`MAX_SIDE`] reads
    /// back as set, as in Chrome, and leaves the canvas without a bitmap.
    pub fn set_canvas_width(&mut self, v: f64) {
        let w = idl_dimension(v, 300);
        self.resize(w, self.height);
    }

    /// `c.height = v`: as [`set_canvas_width`](Self::set_canvas_width), with the default 150.
    pub fn set_canvas_height(&mut self, v: f64) {
        let h = idl_dimension(v, 150);
        self.resize(self.width, h);
    }

    /// `c.width = v` for a host pass that then writes every pixel of the bitmap itself (the
    /// photon dweet's pixel pass): the same reset of the state and, at a new size, the same
    /// fresh bitmap, but at the same size the old pixels are left for the caller to overwrite,
    /// sparing the clear (an 8 MB write at 1920x1080). A dweet's own `c.width = v` always
    /// clears ([`set_canvas_width`](Self::set_canvas_width)).
    pub fn set_canvas_width_to_overwrite(&mut self, v: f64) {
        let w = idl_dimension(v, 300);
        self.resize_with(w, self.height, false);
    }

    /// Sets both sizes at once with one reset (the site's restart runs both assignments).
    pub fn resize(&mut self, width: u32, height: u32) {
        self.resize_with(width, height, true);
    }

    fn resize_with(&mut self, width: u32, height: u32, clear: bool) {
        self.width = width.min(i32::MAX as u32);
        self.height = height.min(i32::MAX as u32);
        let area = self.width as u64 * self.height as u64;
        let same = |p: &Pixmap| (p.width(), p.height()) == (self.width, self.height);
        if let Some(p) = self.pixmap.as_mut().filter(|p| same(p)) {
            // The same size again (`c.width=c.width`, each frame of most dweets): the bitmap
            // is cleared in place, as a new one would be, without a fresh allocation whose
            // pages fault in on first touch (8 MB at 1920x1080).
            if clear {
                clear_bitmap(p);
            }
            self.state = DrawState::default();
            self.stack.clear();
            self.path = self.path.emptied();
            return;
        }
        self.pixmap = None;
        self.pixmap_charge = Charge::default();
        if area != 0 && area <= MAX_AREA && self.width <= MAX_SIDE && self.height <= MAX_SIDE {
            let (w, h) = (self.width, self.height);
            if let Some(c) = self.admit(area * 4, || format!("a {w}x{h} canvas")) {
                self.pixmap = Pixmap::new(w, h);
                self.pixmap_charge = c;
            }
        }
        self.state = DrawState::default();
        self.stack.clear();
        self.path = self.path.emptied();
    }

    /// The canvas's CSS (`c.style`).
    pub fn style(&self) -> &CanvasStyle {
        &self.style
    }

    /// The canvas's CSS, to change (`c.style.filter = ...`).
    pub fn style_mut(&mut self) -> &mut CanvasStyle {
        &mut self.style
    }

    /// `c.style = 'filter:invert(1'`: replaces the whole inline style with a CSS declaration list.
    pub fn set_style(&mut self, css: &str) {
        self.style = CanvasStyle::parse(css);
    }

    /// The global `frame` as the dweet sees it: n+1 during call n. Set by the runner.
    pub fn frame(&self) -> u64 {
        self.frame
    }

    /// Sets the global `frame` (the runner does this before each call).
    pub fn set_frame(&mut self, frame: u64) {
        self.frame = frame;
    }

    /// Charges everything this canvas allocates from now on (its bitmap, layers, outlines,
    /// the path) to `budget`, the bitmap it has included; `None` stops charging. If the bitmap
    /// does not fit, the canvas loses it (drawing does nothing) and the refusal is recorded.
    pub fn set_budget(&mut self, budget: Option<Arc<Budget>>) {
        let same = match (&self.budget, &budget) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if same {
            return;
        }
        self.pixmap_charge = Charge::default();
        self.path.charge = Charge::default();
        self.budget = budget;
        if let Some(p) = &self.pixmap {
            let (w, h) = (p.width(), p.height());
            match self.admit(w as u64 * h as u64 * 4, || format!("a {w}x{h} canvas")) {
                Some(c) => self.pixmap_charge = c,
                None => self.pixmap = None,
            }
        }
        self.path.charge = match &self.budget {
            Some(b) => Charge::new(b, 0).unwrap_or_default(),
            None => Charge::default(),
        };
        let bytes = self.path.bytes();
        if !self.path.charge.resize(bytes) {
            self.path = self.path.emptied();
        }
    }

    /// The budget this canvas charges, if any.
    pub fn budget(&self) -> Option<&Arc<Budget>> {
        self.budget.as_ref()
    }

    /// Charges `bytes` for a buffer (`what` names it for the report): `Some` to go ahead,
    /// `None` when it does not fit, the refusal recorded. Without a budget it always fits.
    pub(crate) fn admit(&self, bytes: u64, what: impl FnOnce() -> String) -> Option<Charge> {
        let Some(b) = &self.budget else {
            return Some(Charge::default());
        };
        let fits = usize::try_from(bytes).ok().and_then(|n| Charge::new(b, n));
        if fits.is_none() {
            b.refuse(|| {
                format!(
                    "{} needs {}, over the memory budget of {} ({} in use); nothing drawn",
                    what(),
                    bytes_text(bytes),
                    bytes_text(b.limit() as u64),
                    bytes_text(b.used() as u64)
                )
            });
        }
        fits
    }

    /// True once the current call's deadline has passed (a long native call then stops
    /// drawing; the engine pauses the dweet).
    pub(crate) fn past_deadline(&self) -> bool {
        self.budget.as_ref().is_some_and(|b| b.past_deadline())
    }

    /// Records a call stopped at its deadline, for the report.
    pub(crate) fn stopped_at_deadline(&self, what: &str) {
        if let Some(b) = &self.budget {
            b.refuse(|| format!("{what} ran past the frame's time limit and was stopped"));
        }
    }

    /// The bitmap, or `None` for an empty or unallocatable canvas.
    pub fn pixmap(&self) -> Option<&Pixmap> {
        self.pixmap.as_ref()
    }

    /// The bitmap, to draw into directly. Keep pixels premultiplied (each channel at most alpha).
    pub fn pixmap_mut(&mut self) -> Option<&mut Pixmap> {
        self.pixmap.as_mut()
    }

    /// The pixels, row-major and premultiplied; empty for an empty canvas.
    pub fn pixels_mut(&mut self) -> &mut [PremultipliedColorU8] {
        match self.pixmap.as_mut() {
            Some(p) => p.pixels_mut(),
            None => &mut [],
        }
    }

    /// The current drawing state (what `save` would push).
    pub fn state(&self) -> &DrawState {
        &self.state
    }

    /// `x.save()`: pushes the drawing state. The stack is capped at 1024 entries, as in Chrome;
    /// further saves are ignored (and their restores then pop nothing).
    pub fn save(&mut self) {
        if self.stack.len() < 1024 {
            self.stack.push(self.state.clone());
        }
    }

    /// `x.restore()`: pops the drawing state; does nothing on an empty stack.
    pub fn restore(&mut self) {
        if let Some(s) = self.stack.pop() {
            self.state = s;
        }
    }
}

/// The HTML `unsigned long` reflection of a canvas dimension.
fn idl_dimension(v: f64, default: u32) -> u32 {
    let u = crate::jsnum::to_uint32(v);
    if u > i32::MAX as u32 {
        default
    } else {
        u
    }
}

/// True when every argument is finite: the canvas's rule for number arguments.
pub(crate) fn finite(vs: &[f64]) -> bool {
    vs.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn width_assignment_resets() {
        let mut x = Context::new();
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 10.0, 10.0);
        x.translate(5.0, 5.0);
        x.save();
        x.set_canvas_width(1920.0);
        assert_eq!(x.canvas_width(), 1920);
        assert_eq!(x.state().fill, DrawState::default().fill);
        assert!(x.stack.is_empty());
        assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    }

    #[test]
    fn a_width_to_overwrite_resets_all_but_the_pixels() {
        let mut x = Context::new();
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 10.0, 10.0);
        x.translate(5.0, 5.0);
        x.save();
        // The same size: the state is reset, the pixels are left for the caller.
        x.set_canvas_width_to_overwrite(1920.0);
        assert_eq!(x.state().fill, DrawState::default().fill);
        assert!(x.stack.is_empty());
        assert_eq!(x.pixmap().unwrap().pixel(3, 3).unwrap().alpha(), 255);
        // A new size: a fresh, clear bitmap, as `c.width` gives.
        x.set_canvas_width_to_overwrite(640.0);
        assert_eq!(x.canvas_width(), 640);
        assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    }

    #[test]
    fn idioms_of_small_canvases() {
        let mut x = Context::new();
        // c.width&=i=8320
        x.set_canvas_width((1920 & 8320) as f64);
        assert_eq!((x.canvas_width(), x.canvas_height()), (128, 1080));
        x.set_canvas_width(-1.0);
        assert_eq!(x.canvas_width(), 300);
        x.set_canvas_width(0.0);
        assert!(x.pixmap().is_none());
        x.fill_rect(0.0, 0.0, 5.0, 5.0); // no-op, no panic
        x.set_canvas_height(7.9);
        assert_eq!(x.canvas_height(), 7);
        x.resize(40000, 40000);
        assert_eq!(x.canvas_width(), 40000);
        assert!(x.pixmap().is_none());
        x.set_canvas_width(1e9);
        assert_eq!(x.canvas_width(), 1_000_000_000);
        x.set_canvas_width(3e9);
        assert_eq!(x.canvas_width(), 300);
    }
}

/// Clears a bitmap to transparent, a large one in parallel stripes: at 1920x1080 the clear is
/// an 8 MB write that one core's memory bandwidth makes the largest cost of `c.width=c.width`.
fn clear_bitmap(p: &mut Pixmap) {
    use rayon::prelude::*;
    let data = p.data_mut();
    if data.len() < 1 << 22 {
        data.fill(0);
    } else {
        data.par_chunks_mut(1 << 20).for_each(|c| c.fill(0));
    }
}
