//! `Path2D`: a path object built apart from the context and drawn with `fill(path)`,
//! `stroke(path)`, `clip(path)` and tested with `isPointInPath(path, x, y)`.
//!
//! A [`Path2D`] keeps its points in user space (its [`PathState`] is built under the
//! identity), and is mapped by the context's transform current when it is drawn, as the canvas
//! spec says; the context's own path is mapped as it is built instead (see [`super::path`]).
//! Both share the building code of `path.rs`, `arc.rs` and `curves.rs`.
//!
//! The JavaScript bindings keep a `Path2D` as a flat list of numbers ([`op`] codes followed by
//! their arguments) and hand it over whole when it is drawn; [`Path2D::from_ops`] replays the
//! list, so a path reused across frames draws the same every time. `new Path2D(svg)` parses SVG
//! path data with `svgtypes` (see [`super::svg_path`]).

use super::curves::Radius;
use super::path::{FillRule, PathState};
use super::state::Matrix;
use super::Context;
use tiny_skia::{Path, PathSegment, Point};

/// The operation codes of the flat path encoding the bindings use. Each is followed by its
/// arguments in the order of the JavaScript method.
pub mod op {
    /// `moveTo(x, y)`.
    pub const MOVE_TO: f64 = 0.0;
    /// `lineTo(x, y)`.
    pub const LINE_TO: f64 = 1.0;
    /// `closePath()`.
    pub const CLOSE: f64 = 2.0;
    /// `quadraticCurveTo(cpx, cpy, x, y)`.
    pub const QUAD: f64 = 3.0;
    /// `bezierCurveTo(c1x, c1y, c2x, c2y, x, y)`.
    pub const CUBIC: f64 = 4.0;
    /// `arcTo(x1, y1, x2, y2, r)`.
    pub const ARC_TO: f64 = 5.0;
    /// `rect(x, y, w, h)`.
    pub const RECT: f64 = 6.0;
    /// `arc(x, y, r, a0, a1, ccw)`, `ccw` as 0 or 1.
    pub const ARC: f64 = 7.0;
    /// `ellipse(x, y, rx, ry, rotation, a0, a1, ccw)`.
    pub const ELLIPSE: f64 = 8.0;
    /// `roundRect(x, y, w, h, ...)`: then `n` and `n` pairs `rx, ry`.
    pub const ROUND_RECT: f64 = 9.0;
    /// `addPath(path, matrix)`: `a b c d e f`, then `n` and the `n` numbers of `path`.
    pub const ADD_PATH: f64 = 10.0;
}

/// A `Path2D`, in user space.
#[derive(Debug, Clone, Default)]
pub struct Path2D {
    pub(crate) path: PathState,
}

impl Path2D {
    /// `new Path2D()`: an empty path.
    pub fn new() -> Path2D {
        Path2D::default()
    }

    /// `new Path2D(svg)`: the path of SVG path data; on an error, the path up to it, as
    /// browsers do.
    pub fn from_svg(data: &str) -> Path2D {
        Path2D::from_ops(&super::svg_path::ops(data))
    }

    /// The path of a flat `op` list. An unknown code or a truncated list ends the path there.
    pub fn from_ops(ops: &[f64]) -> Path2D {
        let mut p = Path2D::new();
        replay(ops, &mut p.path, &Matrix::IDENTITY);
        p
    }

    /// The path as tiny-skia's, in user space; `None` when it has no segment.
    pub fn to_path(&self) -> Option<Path> {
        self.path.finish()
    }

    /// `p.moveTo(x, y)`.
    pub fn move_to(&mut self, x: f64, y: f64) {
        self.path.move_to(&Matrix::IDENTITY, x, y);
    }

    /// `p.lineTo(x, y)`.
    pub fn line_to(&mut self, x: f64, y: f64) {
        self.path.line_to(&Matrix::IDENTITY, x, y);
    }

    /// `p.closePath()`.
    pub fn close_path(&mut self) {
        self.path.close_path();
    }

    /// `p.rect(x, y, w, h)`.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        self.path.rect(&Matrix::IDENTITY, x, y, w, h);
    }

    /// `p.arc(x, y, r, a0, a1, ccw)`, as [`Context::arc`].
    pub fn arc(&mut self, x: f64, y: f64, r: f64, a0: f64, a1: f64, ccw: bool) {
        self.path.arc(&Matrix::IDENTITY, x, y, r, a0, a1, ccw);
    }

    /// `p.ellipse(...)`, as [`Context::ellipse`].
    #[allow(clippy::too_many_arguments)]
    pub fn ellipse(
        &mut self,
        x: f64,
        y: f64,
        rx: f64,
        ry: f64,
        rot: f64,
        a0: f64,
        a1: f64,
        ccw: bool,
    ) {
        self.path
            .ellipse(&Matrix::IDENTITY, x, y, rx, ry, rot, a0, a1, ccw);
    }

    /// `p.quadraticCurveTo(cpx, cpy, x, y)`.
    pub fn quadratic_curve_to(&mut self, cx: f64, cy: f64, x: f64, y: f64) {
        self.path
            .quadratic_curve_to(&Matrix::IDENTITY, cx, cy, x, y);
    }

    /// `p.bezierCurveTo(c1x, c1y, c2x, c2y, x, y)`.
    pub fn bezier_curve_to(&mut self, c1x: f64, c1y: f64, c2x: f64, c2y: f64, x: f64, y: f64) {
        self.path
            .bezier_curve_to(&Matrix::IDENTITY, c1x, c1y, c2x, c2y, x, y);
    }

    /// `p.arcTo(x1, y1, x2, y2, r)`, as [`Context::arc_to`].
    pub fn arc_to(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, r: f64) {
        self.path.arc_to(&Matrix::IDENTITY, x1, y1, x2, y2, r);
    }

    /// `p.roundRect(x, y, w, h, radii)`, as [`Context::round_rect`].
    pub fn round_rect(&mut self, x: f64, y: f64, w: f64, h: f64, radii: &[Radius]) {
        self.path.round_rect(&Matrix::IDENTITY, x, y, w, h, radii);
    }

    /// `p.addPath(other, m)`: appends `other`'s subpaths mapped by `m` (the identity when
    /// `None`). A matrix with a non-finite entry: ignored.
    pub fn add_path(&mut self, other: &Path2D, m: Option<Matrix>) {
        append(&mut self.path, &other.path, &m.unwrap_or(Matrix::IDENTITY));
    }
}

/// Appends `other`'s segments to `path`, mapped by `m`.
fn append(path: &mut PathState, other: &PathState, m: &Matrix) {
    if !super::finite(&[m.a, m.b, m.c, m.d, m.e, m.f]) {
        return;
    }
    let Some(p) = other.finish() else { return };
    let at = |q: Point| m.apply(q.x as f64, q.y as f64);
    for s in p.segments() {
        match s {
            PathSegment::MoveTo(a) => path.device_move_to(at(a)),
            PathSegment::LineTo(a) => path.device_line_to(at(a)),
            PathSegment::QuadTo(a, b) => path.device_quad_to(at(a), at(b)),
            PathSegment::CubicTo(a, b, c) => path.device_cubic_to(at(a), at(b), at(c)),
            PathSegment::Close => path.close_path(),
        }
    }
}

/// Replays a flat [`op`] list onto `path` under `m`; stops at an unknown code or a truncated
/// list.
pub(crate) fn replay(ops: &[f64], path: &mut PathState, m: &Matrix) {
    let mut i = 0;
    let take = |n: usize, i: &mut usize| -> Option<&[f64]> {
        let s = ops.get(*i..*i + n)?;
        *i += n;
        Some(s)
    };
    while i < ops.len() {
        let code = ops[i];
        i += 1;
        let argc = match code {
            op::MOVE_TO | op::LINE_TO => 2,
            op::CLOSE => 0,
            op::QUAD | op::RECT => 4,
            op::CUBIC | op::ARC => 6,
            op::ARC_TO => 5,
            op::ELLIPSE => 8,
            op::ROUND_RECT => 5,
            op::ADD_PATH => 7,
            _ => return,
        };
        let Some(a) = take(argc, &mut i) else { return };
        match code {
            op::MOVE_TO => path.move_to(m, a[0], a[1]),
            op::LINE_TO => path.line_to(m, a[0], a[1]),
            op::CLOSE => path.close_path(),
            op::QUAD => path.quadratic_curve_to(m, a[0], a[1], a[2], a[3]),
            op::RECT => path.rect(m, a[0], a[1], a[2], a[3]),
            op::CUBIC => path.bezier_curve_to(m, a[0], a[1], a[2], a[3], a[4], a[5]),
            op::ARC => path.arc(m, a[0], a[1], a[2], a[3], a[4], a[5] != 0.0),
            op::ARC_TO => path.arc_to(m, a[0], a[1], a[2], a[3], a[4]),
            op::ELLIPSE => path.ellipse(m, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7] != 0.0),
            op::ROUND_RECT => {
                let (x, y, w, h) = (a[0], a[1], a[2], a[3]);
                let n = count(a[4]);
                let Some(r) = take(2 * n, &mut i) else { return };
                let radii: Vec<Radius> = r.chunks(2).map(|c| (c[0], c[1])).collect();
                path.round_rect(m, x, y, w, h, &radii);
            }
            _ => {
                let k = Matrix {
                    a: a[0],
                    b: a[1],
                    c: a[2],
                    d: a[3],
                    e: a[4],
                    f: a[5],
                };
                let n = count(a[6]);
                let Some(sub) = take(n, &mut i) else { return };
                let mut other = PathState::default();
                replay(sub, &mut other, &Matrix::IDENTITY);
                append(path, &other, &m.then_local(&k));
            }
        }
    }
}

/// A count in the list, as a length (anything odd reads as 0).
fn count(v: f64) -> usize {
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 {
        v as usize
    } else {
        0
    }
}

impl Context {
    /// Replays a flat `op` list onto the current path under the current transform (the
    /// bindings' way to call the path methods).
    pub fn apply_path_ops(&mut self, ops: &[f64]) {
        replay(ops, &mut self.path, &self.state.transform);
    }

    /// `x.fill(path, rule)`: fills a [`Path2D`] under the current transform. A transform that
    /// cannot be inverted draws nothing, as in Chrome.
    pub fn fill_path2d(&mut self, path: &Path2D, rule: FillRule) {
        let ts = self.state.transform;
        let Some(p) = path.to_path() else { return };
        if !ts.is_invertible() {
            return;
        }
        let color = self.state.fill.color();
        self.paint_shape_solid(
            &p,
            super::composite::Shape::Fill(rule.to_skia()),
            color,
            ts.to_skia(),
        );
    }

    /// `x.stroke(path)`: strokes a [`Path2D`] with the current line style (dashes included)
    /// under the current transform.
    pub fn stroke_path2d(&mut self, path: &Path2D) {
        let ts = self.state.transform;
        let Some(p) = path.to_path() else { return };
        if !ts.is_invertible() {
            return;
        }
        self.stroke_local(&p, ts.to_skia());
    }

    /// `x.isPointInPath(x, y, rule)`: whether the canvas point `(x, y)` (not mapped by the
    /// transform) is inside the current path. Points on an edge count as inside, as in Skia.
    /// Non-finite coordinates: false.
    pub fn is_point_in_path(&self, x: f64, y: f64, rule: FillRule) -> bool {
        match self.path.finish() {
            Some(p) => contains(&p, rule, x, y),
            None => false,
        }
    }

    /// `x.isPointInPath(path, x, y, rule)`: the same for a [`Path2D`] mapped by the current
    /// transform. A transform that cannot be inverted: false.
    pub fn is_point_in_path2d(&self, path: &Path2D, x: f64, y: f64, rule: FillRule) -> bool {
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return false;
        }
        match path.to_path().and_then(|p| p.transform(ts.to_skia())) {
            Some(p) => contains(&p, rule, x, y),
            None => false,
        }
    }
}

/// How many lines a curve is cut into for the point test.
const FLATTEN: usize = 16;

/// Whether `(x, y)` is inside the filled `path` under `rule`, each subpath closed.
pub(crate) fn contains(path: &Path, rule: FillRule, x: f64, y: f64) -> bool {
    if !(x.is_finite() && y.is_finite()) {
        return false;
    }
    let mut winding = 0i32;
    let mut on_edge = false;
    let mut edge = |a: (f64, f64), b: (f64, f64)| {
        let cross = (b.0 - a.0) * (y - a.1) - (x - a.0) * (b.1 - a.1);
        let within =
            x >= a.0.min(b.0) && x <= a.0.max(b.0) && y >= a.1.min(b.1) && y <= a.1.max(b.1);
        if cross == 0.0 && within {
            on_edge = true;
        }
        if a.1 <= y {
            if b.1 > y && cross > 0.0 {
                winding += 1;
            }
        } else if b.1 <= y && cross < 0.0 {
            winding -= 1;
        }
    };
    let pt = |p: Point| (p.x as f64, p.y as f64);
    let (mut start, mut last) = ((0.0, 0.0), (0.0, 0.0));
    let mut open = false;
    for s in path.segments() {
        match s {
            PathSegment::MoveTo(p) => {
                if open {
                    edge(last, start);
                }
                open = true;
                start = pt(p);
                last = start;
            }
            PathSegment::LineTo(p) => {
                edge(last, pt(p));
                last = pt(p);
            }
            PathSegment::QuadTo(c, p) => {
                let (p0, c, p1) = (last, pt(c), pt(p));
                for k in 1..=FLATTEN {
                    let t = k as f64 / FLATTEN as f64;
                    let u = 1.0 - t;
                    let q = (
                        u * u * p0.0 + 2.0 * u * t * c.0 + t * t * p1.0,
                        u * u * p0.1 + 2.0 * u * t * c.1 + t * t * p1.1,
                    );
                    edge(last, q);
                    last = q;
                }
            }
            PathSegment::CubicTo(c1, c2, p) => {
                let (p0, c1, c2, p1) = (last, pt(c1), pt(c2), pt(p));
                for k in 1..=FLATTEN {
                    let t = k as f64 / FLATTEN as f64;
                    let u = 1.0 - t;
                    let (b0, b1, b2, b3) = (u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t);
                    let q = (
                        b0 * p0.0 + b1 * c1.0 + b2 * c2.0 + b3 * p1.0,
                        b0 * p0.1 + b1 * c1.1 + b2 * c2.1 + b3 * p1.1,
                    );
                    edge(last, q);
                    last = q;
                }
            }
            PathSegment::Close => {
                edge(last, start);
                last = start;
            }
        }
    }
    if open {
        edge(last, start);
    }
    on_edge
        || match rule {
            FillRule::NonZero => winding != 0,
            FillRule::EvenOdd => winding % 2 != 0,
        }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alpha(x: &Context, i: u32, j: u32) -> u8 {
        x.pixmap().unwrap().pixel(i, j).unwrap().alpha()
    }

    #[test]
    fn a_path2d_is_mapped_by_the_transform_at_fill_time() {
        let mut p = Path2D::new();
        p.rect(0.0, 0.0, 4.0, 4.0);
        let mut x = Context::with_size(20, 20);
        x.translate(10.0, 10.0);
        x.fill_path2d(&p, FillRule::NonZero);
        assert_eq!(alpha(&x, 12, 12), 255);
        assert_eq!(alpha(&x, 2, 2), 0);
        // The same object again, under another transform: drawn there too.
        x.reset_transform();
        x.fill_path2d(&p, FillRule::NonZero);
        assert_eq!(alpha(&x, 2, 2), 255);
        // The context's own path is untouched.
        assert!(x.path.finish().is_none());
    }

    #[test]
    fn ops_replay_like_the_methods() {
        let ops = [
            op::MOVE_TO,
            1.0,
            2.0,
            op::LINE_TO,
            3.0,
            4.0,
            op::ARC,
            5.0,
            5.0,
            2.0,
            0.0,
            3.0,
            0.0,
            op::CLOSE,
            op::ROUND_RECT,
            0.0,
            0.0,
            9.0,
            9.0,
            2.0,
            1.0,
            1.0,
            2.0,
            2.0,
        ];
        let mut q = Path2D::new();
        q.move_to(1.0, 2.0);
        q.line_to(3.0, 4.0);
        q.arc(5.0, 5.0, 2.0, 0.0, 3.0, false);
        q.close_path();
        q.round_rect(0.0, 0.0, 9.0, 9.0, &[(1.0, 1.0), (2.0, 2.0)]);
        assert_eq!(Path2D::from_ops(&ops).to_path(), q.to_path());
        // A truncated list keeps what came before.
        let cut = Path2D::from_ops(&ops[..5]);
        assert_eq!(cut.path.current, Some((1.0, 2.0)));
    }

    #[test]
    fn add_path_appends_mapped_subpaths() {
        let mut a = Path2D::new();
        a.rect(0.0, 0.0, 2.0, 2.0);
        let mut b = Path2D::new();
        b.move_to(10.0, 10.0);
        b.line_to(11.0, 10.0);
        let shift = Matrix {
            e: 5.0,
            ..Matrix::IDENTITY
        };
        b.add_path(&a, Some(shift));
        let mut x = Context::with_size(20, 20);
        x.fill_path2d(&b, FillRule::NonZero);
        assert_eq!(alpha(&x, 6, 1), 255);
        assert_eq!(alpha(&x, 1, 1), 0);
    }

    #[test]
    fn point_in_path_follows_the_fill_rule() {
        let mut p = Path2D::new();
        p.rect(0.0, 0.0, 10.0, 10.0);
        p.rect(2.0, 2.0, 6.0, 6.0);
        let mut x = Context::with_size(20, 20);
        assert!(x.is_point_in_path2d(&p, 5.0, 5.0, FillRule::NonZero));
        assert!(!x.is_point_in_path2d(&p, 5.0, 5.0, FillRule::EvenOdd));
        assert!(x.is_point_in_path2d(&p, 1.0, 5.0, FillRule::EvenOdd));
        assert!(!x.is_point_in_path2d(&p, 11.0, 5.0, FillRule::NonZero));
        x.translate(100.0, 0.0);
        assert!(!x.is_point_in_path2d(&p, 1.0, 5.0, FillRule::NonZero));
        assert!(x.is_point_in_path2d(&p, 101.0, 5.0, FillRule::NonZero));
        // The context path is in canvas space: the transform at test time does not move it.
        x.arc(0.0, 0.0, 5.0, 0.0, 7.0, false);
        assert!(x.is_point_in_path(100.0, 0.0, FillRule::NonZero));
        assert!(!x.is_point_in_path(0.0, 0.0, FillRule::NonZero));
        assert!(x.is_point_in_path(104.0, 0.0, FillRule::NonZero));
        assert!(!x.is_point_in_path(f64::NAN, 0.0, FillRule::NonZero));
    }
}
