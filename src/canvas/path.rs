//! The current path: `beginPath`, `moveTo`, `lineTo`, `closePath`, `rect`, `arc`, `ellipse`,
//! then `fill` and `stroke`.
//!
//! Points are mapped by the transform current when they are added, as the canvas spec says, so
//! the path is kept in canvas (device) coordinates. `fill` draws it as it is. `stroke` maps it
//! back through the inverse of the current transform and strokes it under that transform, so
//! the line width scales with it.
//!
//! The building methods live on [`PathState`] with the matrix to map points by, so that a
//! [`Path2D`](super::path2d::Path2D) (kept in user space, built under the identity) and the
//! context's path (built under the current transform) share one implementation.

use super::composite::Shape;
use super::state::{DrawState, LineCap, LineJoin, Matrix};
use super::{finite, Context};
use tiny_skia::{PathBuilder, Stroke, Transform};

/// The fill rule of `fill()`: `"nonzero"` (default) or `"evenodd"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FillRule {
    /// `nonzero`. Default.
    #[default]
    NonZero,
    /// `evenodd`.
    EvenOdd,
}

impl FillRule {
    /// The rule for a `CanvasFillRule` name: `"evenodd"`, else non-zero.
    pub fn from_name(name: &str) -> FillRule {
        if name == "evenodd" {
            FillRule::EvenOdd
        } else {
            FillRule::NonZero
        }
    }

    pub(crate) fn to_skia(self) -> tiny_skia::FillRule {
        match self {
            FillRule::NonZero => tiny_skia::FillRule::Winding,
            FillRule::EvenOdd => tiny_skia::FillRule::EvenOdd,
        }
    }
}

/// The current path, in canvas coordinates.
#[derive(Debug, Clone, Default)]
pub struct PathState {
    pub(crate) builder: PathBuilder,
    /// The last point, for `lineTo`-from-current semantics; `None` on an empty subpath list.
    pub(crate) current: Option<(f64, f64)>,
    /// Where the current subpath started (for `closePath`).
    pub(crate) start: Option<(f64, f64)>,
    /// The path's storage charged to the canvas's memory budget, in steps of
    /// [`PATH_CHARGE_STEP`] points.
    pub(crate) charge: crate::budget::Charge,
}

/// Bytes a path segment costs in storage (its verb and up to three points, with slack).
pub const PATH_POINT_BYTES: usize = 24;
/// The path's charge grows every this many segments.
pub const PATH_CHARGE_STEP: usize = 4096;

impl PathState {
    /// The bytes the path's storage is charged for.
    pub(crate) fn bytes(&self) -> usize {
        self.builder.len().div_ceil(PATH_CHARGE_STEP) * PATH_CHARGE_STEP * PATH_POINT_BYTES
    }

    /// After a point was added: grows the charge at each step; when the budget refuses it, the
    /// path is emptied (so its memory comes back and nothing of it is drawn), and the refusal
    /// recorded.
    fn grew(&mut self) {
        let n = self.builder.len();
        if n % PATH_CHARGE_STEP != 1 {
            return;
        }
        let bytes = self.bytes();
        if !self.charge.resize(bytes) {
            if let Some(b) = self.charge.budget() {
                b.refuse(|| {
                    format!(
                        "the current path of {n} points needs {}, over the memory budget of {}; \
                         the path was emptied",
                        crate::budget::bytes_text(bytes as u64),
                        crate::budget::bytes_text(b.limit() as u64)
                    )
                });
            }
            self.builder = PathBuilder::new();
            self.current = None;
            self.start = None;
            self.charge.resize(0);
        }
    }

    /// An empty path charged to the same budget as this one.
    pub(crate) fn emptied(&self) -> PathState {
        PathState {
            charge: self.charge.empty_twin(),
            ..Default::default()
        }
    }

    /// Starts a subpath at a canvas-space point.
    pub(crate) fn device_move_to(&mut self, (x, y): (f64, f64)) {
        self.builder.move_to(x as f32, y as f32);
        self.current = Some((x, y));
        self.start = Some((x, y));
        self.grew();
    }

    /// A line to a canvas-space point; a `moveTo` when there is no current point.
    pub(crate) fn device_line_to(&mut self, (x, y): (f64, f64)) {
        if self.current.is_none() {
            return self.device_move_to((x, y));
        }
        self.builder.line_to(x as f32, y as f32);
        self.current = Some((x, y));
        self.grew();
    }

    /// A cubic Bézier from the current point (which must exist) to `p3`, in canvas space.
    pub(crate) fn device_cubic_to(&mut self, p1: (f64, f64), p2: (f64, f64), p3: (f64, f64)) {
        self.builder.cubic_to(
            p1.0 as f32,
            p1.1 as f32,
            p2.0 as f32,
            p2.1 as f32,
            p3.0 as f32,
            p3.1 as f32,
        );
        self.current = Some(p3);
        self.grew();
    }

    /// A quadratic Bézier from the current point (which must exist) to `p2`, in canvas space.
    pub(crate) fn device_quad_to(&mut self, p1: (f64, f64), p2: (f64, f64)) {
        self.builder
            .quad_to(p1.0 as f32, p1.1 as f32, p2.0 as f32, p2.1 as f32);
        self.current = Some(p2);
        self.grew();
    }

    /// `moveTo(x, y)` with the point mapped by `m`. Non-finite arguments: ignored.
    pub(crate) fn move_to(&mut self, m: &Matrix, x: f64, y: f64) {
        if finite(&[x, y]) {
            self.device_move_to(m.apply(x, y));
        }
    }

    /// `lineTo(x, y)` with the point mapped by `m`. Non-finite arguments: ignored.
    pub(crate) fn line_to(&mut self, m: &Matrix, x: f64, y: f64) {
        if finite(&[x, y]) {
            self.device_line_to(m.apply(x, y));
        }
    }

    /// `closePath()`: closes the current subpath; nothing on an empty path.
    pub(crate) fn close_path(&mut self) {
        if self.current.is_some() {
            self.builder.close();
            self.current = self.start;
        }
    }

    /// `rect(x, y, w, h)` mapped by `m`: a closed rectangle, then a new subpath at `(x, y)`.
    /// Non-finite arguments, or a matrix that cannot be inverted: ignored (as Chrome).
    pub(crate) fn rect(&mut self, m: &Matrix, x: f64, y: f64, w: f64, h: f64) {
        if !finite(&[x, y, w, h]) || !m.is_invertible() {
            return;
        }
        self.move_to(m, x, y);
        self.line_to(m, x + w, y);
        self.line_to(m, x + w, y + h);
        self.line_to(m, x, y + h);
        self.close_path();
        self.move_to(m, x, y);
    }

    /// The path as tiny-skia's, or `None` when it has no segment.
    pub(crate) fn finish(&self) -> Option<tiny_skia::Path> {
        self.builder.clone().finish()
    }
}

impl DrawState {
    /// The line style as a tiny-skia stroke.
    pub fn to_stroke(&self) -> Stroke {
        Stroke {
            width: self.line_width as f32,
            miter_limit: self.miter_limit as f32,
            line_cap: match self.line_cap {
                LineCap::Butt => tiny_skia::LineCap::Butt,
                LineCap::Round => tiny_skia::LineCap::Round,
                LineCap::Square => tiny_skia::LineCap::Square,
            },
            line_join: match self.line_join {
                LineJoin::Miter => tiny_skia::LineJoin::Miter,
                LineJoin::Round => tiny_skia::LineJoin::Round,
                LineJoin::Bevel => tiny_skia::LineJoin::Bevel,
            },
            dash: None,
        }
    }
}

impl Context {
    /// `x.beginPath()`: empties the current path.
    pub fn begin_path(&mut self) {
        self.path = self.path.emptied();
    }

    /// `x.moveTo(x, y)`: starts a new subpath. Non-finite arguments: ignored.
    pub fn move_to(&mut self, x: f64, y: f64) {
        self.path.move_to(&self.state.transform, x, y);
    }

    /// `x.lineTo(x, y)`: a line from the current point; on an empty path, a `moveTo`.
    /// Non-finite arguments: ignored.
    pub fn line_to(&mut self, x: f64, y: f64) {
        self.path.line_to(&self.state.transform, x, y);
    }

    /// `x.closePath()`: closes the current subpath; the next point starts from its start.
    /// Does nothing on an empty path.
    pub fn close_path(&mut self) {
        self.path.close_path();
    }

    /// `x.rect(x, y, w, h)`: adds a closed rectangle subpath, then a new subpath at `(x, y)`.
    /// Non-finite arguments, or a transform that cannot be inverted: ignored (as Chrome).
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        self.path.rect(&self.state.transform, x, y, w, h);
    }

    /// `x.fill()` with the non-zero rule.
    pub fn fill(&mut self) {
        self.fill_with(FillRule::NonZero);
    }

    /// `x.fill(rule)`.
    pub fn fill_with(&mut self, rule: FillRule) {
        let Some(path) = self.path.builder.clone().finish() else {
            return;
        };
        let color = self.state.fill.color();
        self.paint_shape_solid(
            &path,
            Shape::Fill(rule.to_skia()),
            color,
            Transform::identity(),
        );
    }

    /// `x.stroke()` with the current line style, under the current transform.
    pub fn stroke(&mut self) {
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return;
        }
        let Some(path) = self.path.builder.clone().finish() else {
            return;
        };
        let ts = ts.to_skia();
        let Some(inv) = ts.invert() else { return };
        let Some(local) = path.transform(inv) else {
            return;
        };
        self.stroke_local(&local, ts);
    }
}
