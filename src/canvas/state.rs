//! The drawing state that `save()` pushes and `restore()` pops, and its setters (the text
//! state's are in `text.rs`).
//!
//! Styles are stored as the 8-bit colours the browser keeps. A setter given a value the browser
//! would reject (an unparsable colour, a NaN alpha, a negative line width, an unknown composite
//! name) leaves the state as it was, as the browser does.

use super::font::FontSpec;
use super::text::{TextAlign, TextBaseline};
use super::{finite, CompositeOp, Context};
use crate::color::{parse_css_color, Color, RColor};

/// A fill or stroke style. Only solid colours: gradients and patterns are not needed by the
/// dweets carried here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Paint {
    /// A solid colour.
    Solid(Color),
}

impl Paint {
    /// The solid colour of this paint.
    pub fn color(&self) -> Color {
        match self {
            Paint::Solid(c) => *c,
        }
    }
}

/// Anything that can be assigned to `fillStyle`/`strokeStyle`: a CSS string, an `R()` colour or
/// a [`Color`]. `None` from [`into_paint`](IntoPaint::into_paint) means the browser ignores it.
pub trait IntoPaint {
    /// The paint, or `None` when the browser would ignore the assignment.
    fn into_paint(self) -> Option<Paint>;
}
impl IntoPaint for &str {
    fn into_paint(self) -> Option<Paint> {
        parse_css_color(self).map(Paint::Solid)
    }
}
impl IntoPaint for String {
    fn into_paint(self) -> Option<Paint> {
        self.as_str().into_paint()
    }
}
impl IntoPaint for &String {
    fn into_paint(self) -> Option<Paint> {
        self.as_str().into_paint()
    }
}
impl IntoPaint for RColor {
    fn into_paint(self) -> Option<Paint> {
        self.to_color().map(Paint::Solid)
    }
}
impl IntoPaint for Color {
    fn into_paint(self) -> Option<Paint> {
        Some(Paint::Solid(self))
    }
}

/// `lineCap`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineCap {
    /// `butt`. Default.
    #[default]
    Butt,
    /// `round`.
    Round,
    /// `square`.
    Square,
}

/// `lineJoin`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineJoin {
    /// `miter`. Default.
    #[default]
    Miter,
    /// `round`.
    Round,
    /// `bevel`.
    Bevel,
}

/// A 2D affine transform `[a b c d e f]`, as canvas's `setTransform(a,b,c,d,e,f)`, kept in f64
/// like the browser's and converted to f32 only when drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Matrix {
    /// x scale.
    pub a: f64,
    /// y skew.
    pub b: f64,
    /// x skew.
    pub c: f64,
    /// y scale.
    pub d: f64,
    /// x translation.
    pub e: f64,
    /// y translation.
    pub f: f64,
}

impl Default for Matrix {
    fn default() -> Self {
        Matrix::IDENTITY
    }
}

impl Matrix {
    /// The identity.
    pub const IDENTITY: Matrix = Matrix {
        a: 1.0,
        b: 0.0,
        c: 0.0,
        d: 1.0,
        e: 0.0,
        f: 0.0,
    };

    /// `self * m`: `m` applied first, as canvas's `transform()` post-multiplies.
    pub fn then_local(&self, m: &Matrix) -> Matrix {
        Matrix {
            a: self.a * m.a + self.c * m.b,
            b: self.b * m.a + self.d * m.b,
            c: self.a * m.c + self.c * m.d,
            d: self.b * m.c + self.d * m.d,
            e: self.a * m.e + self.c * m.f + self.e,
            f: self.b * m.e + self.d * m.f + self.f,
        }
    }

    /// Maps a point.
    pub fn apply(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.a * x + self.c * y + self.e,
            self.b * x + self.d * y + self.f,
        )
    }

    /// True when all six entries are finite and the matrix can be inverted (Skia draws nothing
    /// with a singular matrix).
    pub fn is_invertible(&self) -> bool {
        let det = self.a * self.d - self.b * self.c;
        det != 0.0 && det.is_finite() && finite(&[self.a, self.b, self.c, self.d, self.e, self.f])
    }

    /// True for a pure translation by whole pixels (the fast-path condition).
    pub fn is_integer_translate(&self) -> bool {
        self.a == 1.0
            && self.b == 0.0
            && self.c == 0.0
            && self.d == 1.0
            && self.e.fract() == 0.0
            && self.f.fract() == 0.0
    }

    /// The transform in tiny-skia's f32 form.
    pub fn to_skia(&self) -> tiny_skia::Transform {
        tiny_skia::Transform::from_row(
            self.a as f32,
            self.b as f32,
            self.c as f32,
            self.d as f32,
            self.e as f32,
            self.f as f32,
        )
    }
}

/// The state `save()` keeps. Every field starts at the canvas default.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawState {
    /// `fillStyle`. Default: black.
    pub fill: Paint,
    /// `strokeStyle`. Default: black.
    pub stroke: Paint,
    /// `globalAlpha`, in 0..=1. Default: 1.
    pub global_alpha: f64,
    /// `globalCompositeOperation`. Default: `source-over`.
    pub composite: CompositeOp,
    /// `lineWidth`, positive and finite. Default: 1.
    pub line_width: f64,
    /// `lineCap`. Default: butt.
    pub line_cap: LineCap,
    /// `lineJoin`. Default: miter.
    pub line_join: LineJoin,
    /// `miterLimit`, positive and finite. Default: 10 (tiny-skia's own default is 4).
    pub miter_limit: f64,
    /// The current transform. Default: identity.
    pub transform: Matrix,
    /// `imageSmoothingEnabled`: bilinear sampling in `drawImage`. Default: true.
    pub image_smoothing: bool,
    /// `font`. Default: `10px sans-serif`.
    pub font: FontSpec,
    /// `textAlign`. Default: start.
    pub text_align: TextAlign,
    /// `textBaseline`. Default: alphabetic.
    pub text_baseline: TextBaseline,
    /// The clipping region (`clip.rs`). Default: none.
    pub clip: Option<super::clip::Clip>,
    /// The dash list of `setLineDash`, even length (`dash.rs`). Default: empty (solid).
    pub line_dash: Vec<f64>,
    /// `lineDashOffset`. Default: 0.
    pub line_dash_offset: f64,
    /// `shadowColor`, `shadowBlur`, `shadowOffsetX/Y` (shadow.rs). Default: no shadow.
    pub shadow: super::Shadow,
    /// `filter` (filter.rs). Default: `none`.
    pub filter: super::CanvasFilter,
}

impl Default for DrawState {
    fn default() -> Self {
        DrawState {
            fill: Paint::Solid(Color::BLACK),
            stroke: Paint::Solid(Color::BLACK),
            global_alpha: 1.0,
            composite: CompositeOp::SourceOver,
            line_width: 1.0,
            line_cap: LineCap::Butt,
            line_join: LineJoin::Miter,
            miter_limit: 10.0,
            transform: Matrix::IDENTITY,
            image_smoothing: true,
            font: FontSpec::default(),
            text_align: TextAlign::Start,
            text_baseline: TextBaseline::Alphabetic,
            clip: None,
            line_dash: Vec::new(),
            line_dash_offset: 0.0,
            shadow: super::Shadow::default(),
            filter: super::CanvasFilter::default(),
        }
    }
}

impl Context {
    /// `x.fillStyle = v`. An invalid colour leaves the old style.
    pub fn set_fill_style(&mut self, v: impl IntoPaint) {
        if let Some(p) = v.into_paint() {
            self.state.fill = p;
        }
    }

    /// `x.strokeStyle = v`. An invalid colour leaves the old style.
    pub fn set_stroke_style(&mut self, v: impl IntoPaint) {
        if let Some(p) = v.into_paint() {
            self.state.stroke = p;
        }
    }

    /// `x.globalAlpha = a`. Values outside 0..=1, and NaN, are ignored, as the spec says.
    pub fn set_global_alpha(&mut self, a: f64) {
        if (0.0..=1.0).contains(&a) {
            self.state.global_alpha = a;
        }
    }

    /// `x.globalCompositeOperation = name`. An unknown name is ignored.
    pub fn set_global_composite_operation(&mut self, name: &str) {
        if let Some(op) = CompositeOp::from_name(name) {
            self.state.composite = op;
        }
    }

    /// `x.lineWidth = w`. Zero, negative, NaN and infinite widths are ignored.
    pub fn set_line_width(&mut self, w: f64) {
        if w > 0.0 && w.is_finite() {
            self.state.line_width = w;
        }
    }

    /// `x.lineCap = name` (`butt`, `round`, `square`); others are ignored.
    pub fn set_line_cap(&mut self, name: &str) {
        self.state.line_cap = match name {
            "butt" => LineCap::Butt,
            "round" => LineCap::Round,
            "square" => LineCap::Square,
            _ => return,
        };
    }

    /// `x.lineJoin = name` (`miter`, `round`, `bevel`); others are ignored.
    pub fn set_line_join(&mut self, name: &str) {
        self.state.line_join = match name {
            "miter" => LineJoin::Miter,
            "round" => LineJoin::Round,
            "bevel" => LineJoin::Bevel,
            _ => return,
        };
    }

    /// `x.miterLimit = m`. Zero, negative and non-finite limits are ignored.
    pub fn set_miter_limit(&mut self, m: f64) {
        if m > 0.0 && m.is_finite() {
            self.state.miter_limit = m;
        }
    }

    /// `x.transform(a,b,c,d,e,f)`: multiplies the current transform.
    pub fn transform(&mut self, a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) {
        if finite(&[a, b, c, d, e, f]) {
            self.state.transform = self
                .state
                .transform
                .then_local(&Matrix { a, b, c, d, e, f });
        }
    }

    /// `x.setTransform(a,b,c,d,e,f)`.
    pub fn set_transform(&mut self, a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) {
        if finite(&[a, b, c, d, e, f]) {
            self.state.transform = Matrix { a, b, c, d, e, f };
        }
    }

    /// `x.resetTransform()`.
    pub fn reset_transform(&mut self) {
        self.state.transform = Matrix::IDENTITY;
    }

    /// `x.translate(tx, ty)`.
    pub fn translate(&mut self, tx: f64, ty: f64) {
        self.transform(1.0, 0.0, 0.0, 1.0, tx, ty);
    }

    /// `x.scale(sx, sy)`.
    pub fn scale(&mut self, sx: f64, sy: f64) {
        self.transform(sx, 0.0, 0.0, sy, 0.0, 0.0);
    }

    /// `x.rotate(angle)`, in radians, clockwise on screen.
    pub fn rotate(&mut self, angle: f64) {
        if angle.is_finite() {
            let (s, c) = angle.sin_cos();
            self.transform(c, s, -s, c, 0.0, 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejected_values_keep_the_old_state() {
        let mut x = Context::new();
        x.set_fill_style("#123456");
        x.set_fill_style("rgba(0,0,0,NaN)");
        x.set_fill_style(crate::R(1.0, 2.0, 3.0, f64::NAN));
        assert_eq!(
            x.state().fill,
            Paint::Solid(Color::rgba8(0x12, 0x34, 0x56, 255))
        );
        x.set_global_alpha(0.5);
        x.set_global_alpha(f64::NAN);
        x.set_global_alpha(2.0);
        assert_eq!(x.state().global_alpha, 0.5);
        x.set_line_width(0.0);
        x.set_line_width(f64::NAN);
        assert_eq!(x.state().line_width, 1.0);
        x.set_global_composite_operation("nonsense");
        assert_eq!(x.state().composite, CompositeOp::SourceOver);
        x.translate(f64::NAN, 1.0);
        x.rotate(f64::INFINITY);
        assert_eq!(x.state().transform, Matrix::IDENTITY);
        assert_eq!(x.state().miter_limit, 10.0);
    }

    #[test]
    fn transforms_compose_like_canvas() {
        let mut x = Context::new();
        x.translate(10.0, 20.0);
        x.scale(2.0, 3.0);
        assert_eq!(x.state().transform.apply(1.0, 1.0), (12.0, 23.0));
        x.save();
        x.rotate(std::f64::consts::FRAC_PI_2);
        let (px, py) = x.state().transform.apply(1.0, 0.0);
        assert!((px - 10.0).abs() < 1e-12 && (py - 23.0).abs() < 1e-12);
        x.restore();
        x.set_transform(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        assert_eq!(x.state().transform, Matrix::IDENTITY);
    }
}
