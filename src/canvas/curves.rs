//! The curves of the canvas path: `quadraticCurveTo`, `bezierCurveTo`, `arcTo` and `roundRect`,
//! on the context's path and on a [`Path2D`](super::path2d::Path2D) alike (both are a
//! [`PathState`] built under a matrix: the current transform, or the identity).
//!
//! `arcTo` follows the canvas spec and Skia's `SkPath::arcTo`: the arc is worked out in user
//! space (the path's last point is mapped back through the inverse of the matrix), a radius of
//! 0, a repeated point or three (nearly) collinear points add only a line to `(x1, y1)`, and
//! otherwise a line runs to the first tangent point and a circular arc to the second.
//! `roundRect` follows the spec's corner rules (one to four radii, each a number or an
//! `{x, y}` pair, scaled down together when adjacent corners overlap).
//!
//! Negative radii make the browser throw (`IndexSizeError` for `arcTo`, `RangeError` for
//! `roundRect`); the bindings throw those, and here the call is ignored. Non-finite arguments
//! are ignored, as the spec says.

use super::path::PathState;
use super::state::Matrix;
use super::{finite, Context};

/// Skia's `SK_ScalarNearlyZero`: below this sine the three points of `arcTo` are collinear.
const NEARLY_ZERO: f64 = super::arc::NEARLY_ZERO as f64;

/// A corner radius of `roundRect`: horizontal and vertical.
pub type Radius = (f64, f64);

impl PathState {
    /// Starts a subpath at the user-space point when the path has none (the spec's "ensure
    /// there is a subpath").
    fn ensure_subpath(&mut self, m: &Matrix, x: f64, y: f64) {
        if self.current.is_none() {
            self.move_to(m, x, y);
        }
    }

    /// `quadraticCurveTo(cpx, cpy, x, y)` mapped by `m`. Non-finite arguments: ignored.
    pub(crate) fn quadratic_curve_to(&mut self, m: &Matrix, cx: f64, cy: f64, x: f64, y: f64) {
        if !finite(&[cx, cy, x, y]) {
            return;
        }
        self.ensure_subpath(m, cx, cy);
        self.device_quad_to(m.apply(cx, cy), m.apply(x, y));
    }

    /// `bezierCurveTo(c1x, c1y, c2x, c2y, x, y)` mapped by `m`. Non-finite arguments: ignored.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn bezier_curve_to(
        &mut self,
        m: &Matrix,
        c1x: f64,
        c1y: f64,
        c2x: f64,
        c2y: f64,
        x: f64,
        y: f64,
    ) {
        if !finite(&[c1x, c1y, c2x, c2y, x, y]) {
            return;
        }
        self.ensure_subpath(m, c1x, c1y);
        self.device_cubic_to(m.apply(c1x, c1y), m.apply(c2x, c2y), m.apply(x, y));
    }

    /// `arcTo(x1, y1, x2, y2, r)` mapped by `m` (see the module comment). Non-finite arguments,
    /// a negative radius or a matrix that cannot be inverted: ignored.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn arc_to(&mut self, m: &Matrix, x1: f64, y1: f64, x2: f64, y2: f64, r: f64) {
        if !finite(&[x1, y1, x2, y2, r]) || r < 0.0 {
            return;
        }
        let Some(inv) = invert(m) else { return };
        self.ensure_subpath(m, x1, y1);
        let Some(dev) = self.current else { return };
        let (x0, y0) = inv.apply(dev.0, dev.1);
        if (x0 == x1 && y0 == y1) || (x1 == x2 && y1 == y2) || r == 0.0 {
            return self.line_to(m, x1, y1);
        }
        let Some(before) = unit(x1 - x0, y1 - y0) else {
            return self.line_to(m, x1, y1);
        };
        let Some(after) = unit(x2 - x1, y2 - y1) else {
            return self.line_to(m, x1, y1);
        };
        let cos = before.0 * after.0 + before.1 * after.1;
        let sin = before.0 * after.1 - before.1 * after.0;
        if sin.abs() <= NEARLY_ZERO {
            return self.line_to(m, x1, y1);
        }
        // Distance from the corner to either tangent point.
        let d = (r * (1.0 - cos) / sin).abs();
        let t1 = (x1 - d * before.0, y1 - d * before.1);
        // The centre is r from the first tangent point, on the side the path turns to.
        let side = sin.signum();
        let (cx, cy) = (t1.0 - side * r * before.1, t1.1 + side * r * before.0);
        let a0 = (t1.1 - cy).atan2(t1.0 - cx);
        let turn = sin.atan2(cos);
        self.add_ellipse(m, cx, cy, r, r, 0.0, a0, a0 + turn);
    }

    /// `roundRect(x, y, w, h, radii)` mapped by `m`, with one to four radii (already checked
    /// non-negative by the bindings). Non-finite arguments, a wrong number of radii or a
    /// negative one, or a matrix that cannot be inverted: ignored.
    pub(crate) fn round_rect(
        &mut self,
        m: &Matrix,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        radii: &[Radius],
    ) {
        let radii_ok = radii
            .iter()
            .all(|&(a, b)| a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0);
        if !finite(&[x, y, w, h]) || !radii_ok || !m.is_invertible() {
            return;
        }
        let [mut tl, mut tr, mut br, mut bl] = match *radii {
            [a] => [a, a, a, a],
            [a, b] => [a, b, a, b],
            [a, b, c] => [a, b, c, b],
            [a, b, c, d] => [a, b, c, d],
            _ => return,
        };
        let (x0, y0) = (x, y);
        let (mut x, mut y, mut w, mut h) = (x, y, w, h);
        if w < 0.0 {
            std::mem::swap(&mut tl, &mut tr);
            std::mem::swap(&mut bl, &mut br);
            x += w;
            w = -w;
        }
        if h < 0.0 {
            std::mem::swap(&mut tl, &mut bl);
            std::mem::swap(&mut tr, &mut br);
            y += h;
            h = -h;
        }
        let mut scale: f64 = 1.0;
        for (side, sum) in [
            (w, tl.0 + tr.0),
            (h, tr.1 + br.1),
            (w, br.0 + bl.0),
            (h, tl.1 + bl.1),
        ] {
            if sum > side {
                scale = scale.min(side / sum);
            }
        }
        let s = |r: Radius| (r.0 * scale, r.1 * scale);
        let (tl, tr, br, bl) = (s(tl), s(tr), s(br), s(bl));
        use std::f64::consts::{FRAC_PI_2, PI};
        self.move_to(m, x + tl.0, y);
        self.corner(m, (x + w - tr.0, y + tr.1), tr, -FRAC_PI_2);
        self.corner(m, (x + w - br.0, y + h - br.1), br, 0.0);
        self.corner(m, (x + bl.0, y + h - bl.1), bl, FRAC_PI_2);
        self.corner(m, (x + tl.0, y + tl.1), tl, PI);
        self.close_path();
        self.move_to(m, x0, y0);
    }

    /// A line to a rounded corner and its quarter ellipse, clockwise from angle `a0`; a square
    /// corner when either radius is 0.
    fn corner(&mut self, m: &Matrix, (cx, cy): (f64, f64), r: Radius, a0: f64) {
        if r.0 == 0.0 || r.1 == 0.0 {
            let a1 = a0 + std::f64::consts::FRAC_PI_2;
            // The corner point: the start of the next side's line, at the bounding box corner.
            let (ux, uy) = (a0.cos() + a1.cos(), a0.sin() + a1.sin());
            return self.line_to(m, cx + r.0 * ux.round(), cy + r.1 * uy.round());
        }
        self.add_ellipse(
            m,
            cx,
            cy,
            r.0,
            r.1,
            0.0,
            a0,
            a0 + std::f64::consts::FRAC_PI_2,
        );
    }
}

/// The inverse of an invertible matrix.
pub(crate) fn invert(m: &Matrix) -> Option<Matrix> {
    if !m.is_invertible() {
        return None;
    }
    let det = m.a * m.d - m.b * m.c;
    let (a, b, c, d) = (m.d / det, -m.b / det, -m.c / det, m.a / det);
    Some(Matrix {
        a,
        b,
        c,
        d,
        e: -(a * m.e + c * m.f),
        f: -(b * m.e + d * m.f),
    })
}

/// The vector scaled to length 1, or `None` for a zero (or non-finite) vector.
fn unit(x: f64, y: f64) -> Option<(f64, f64)> {
    let len = x.hypot(y);
    (len > 0.0 && len.is_finite()).then(|| (x / len, y / len))
}

impl Context {
    /// `x.quadraticCurveTo(cpx, cpy, x, y)`. Non-finite arguments: ignored. On an empty path
    /// the curve starts at the control point, as the spec says.
    pub fn quadratic_curve_to(&mut self, cx: f64, cy: f64, x: f64, y: f64) {
        self.path
            .quadratic_curve_to(&self.state.transform, cx, cy, x, y);
    }

    /// `x.bezierCurveTo(c1x, c1y, c2x, c2y, x, y)`. Non-finite arguments: ignored. On an empty
    /// path the curve starts at the first control point.
    pub fn bezier_curve_to(&mut self, c1x: f64, c1y: f64, c2x: f64, c2y: f64, x: f64, y: f64) {
        self.path
            .bezier_curve_to(&self.state.transform, c1x, c1y, c2x, c2y, x, y);
    }

    /// `x.arcTo(x1, y1, x2, y2, r)`: a line to the tangent point and an arc of radius `r`
    /// tangent to the lines from the last point to `(x1, y1)` and from there to `(x2, y2)`.
    /// A zero radius, a repeated point or collinear points: a line to `(x1, y1)`. Non-finite
    /// arguments: ignored. A negative radius (the browser throws `IndexSizeError`): ignored.
    pub fn arc_to(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, r: f64) {
        self.path.arc_to(&self.state.transform, x1, y1, x2, y2, r);
    }

    /// `x.roundRect(x, y, w, h, radii)`: a closed rounded rectangle, then a new subpath at
    /// `(x, y)`. `radii` holds one to four `(rx, ry)` corner radii, spread over the corners
    /// as the spec says. Non-finite arguments or radii: ignored. A negative radius or a wrong
    /// count (the browser throws `RangeError`): ignored.
    pub fn round_rect(&mut self, x: f64, y: f64, w: f64, h: f64, radii: &[Radius]) {
        self.path
            .round_rect(&self.state.transform, x, y, w, h, radii);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::PathSegment;

    fn segments(x: &Context) -> Vec<PathSegment> {
        x.path
            .finish()
            .map(|p| p.segments().collect())
            .unwrap_or_default()
    }

    fn near(a: (f32, f32), b: (f64, f64)) -> bool {
        (a.0 as f64 - b.0).abs() < 1e-3 && (a.1 as f64 - b.1).abs() < 1e-3
    }

    #[test]
    fn arc_to_meets_both_tangent_points() {
        let mut x = Context::with_size(100, 100);
        x.move_to(0.0, 0.0);
        x.arc_to(50.0, 0.0, 50.0, 50.0, 10.0);
        let segs = segments(&x);
        // Line to the first tangent point (40, 0), then the quarter circle to (50, 10).
        let PathSegment::LineTo(p) = segs[1] else {
            panic!("{segs:?}")
        };
        assert!(near((p.x, p.y), (40.0, 0.0)), "{p:?}");
        let last = x.path.current.unwrap();
        assert!(
            (last.0 - 50.0).abs() < 1e-6 && (last.1 - 10.0).abs() < 1e-6,
            "{last:?}"
        );
        // Each quadratic ends on the circle around (40, 10).
        for s in &segs[2..] {
            let PathSegment::QuadTo(_, c) = s else {
                panic!("{s:?}")
            };
            let r = ((c.x as f64 - 40.0).powi(2) + (c.y as f64 - 10.0).powi(2)).sqrt();
            assert!((r - 10.0).abs() < 1e-3, "{r}");
        }
    }

    #[test]
    fn arc_to_under_a_transform_works_in_user_space() {
        let mut x = Context::with_size(100, 100);
        x.translate(10.0, 20.0);
        x.scale(2.0, 2.0);
        x.move_to(0.0, 0.0);
        x.arc_to(10.0, 0.0, 10.0, 10.0, 5.0);
        // The arc ends at the user point (10, 5): device (30, 30).
        let last = x.path.current.unwrap();
        assert!(
            (last.0 - 30.0).abs() < 1e-6 && (last.1 - 30.0).abs() < 1e-6,
            "{last:?}"
        );
    }

    #[test]
    fn degenerate_arc_to_is_a_line() {
        for (x2, y2, r) in [(100.0, 0.0, 10.0), (50.0, 0.0, 10.0), (50.0, 50.0, 0.0)] {
            let mut x = Context::with_size(100, 100);
            x.move_to(0.0, 0.0);
            x.arc_to(50.0, 0.0, x2, y2, r);
            let segs = segments(&x);
            assert_eq!(segs.len(), 2, "{segs:?}");
            assert!(matches!(segs[1], PathSegment::LineTo(p) if p.x == 50.0 && p.y == 0.0));
        }
        // On an empty path, arcTo starts the subpath at (x1, y1) and adds nothing else.
        let mut x = Context::with_size(100, 100);
        x.arc_to(5.0, 6.0, 50.0, 50.0, 10.0);
        assert_eq!(x.path.current, Some((5.0, 6.0)));
        // Negative and non-finite radii are ignored.
        x.arc_to(50.0, 6.0, 50.0, 50.0, -1.0);
        x.arc_to(50.0, 6.0, 50.0, 50.0, f64::NAN);
        assert_eq!(x.path.current, Some((5.0, 6.0)));
    }

    #[test]
    fn curves_start_a_subpath_at_their_control_point() {
        let mut x = Context::with_size(10, 10);
        x.quadratic_curve_to(1.0, 2.0, 3.0, 4.0);
        let segs = segments(&x);
        assert!(matches!(segs[0], PathSegment::MoveTo(p) if (p.x, p.y) == (1.0, 2.0)));
        assert!(matches!(segs[1], PathSegment::QuadTo(..)));
        x.bezier_curve_to(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(x.path.current, Some((3.0, 4.0)));
        x.bezier_curve_to(5.0, 5.0, 6.0, 6.0, 7.0, 8.0);
        assert_eq!(x.path.current, Some((7.0, 8.0)));
    }

    fn coverage(x: &Context, i: u32, j: u32) -> u8 {
        x.pixmap().unwrap().pixel(i, j).unwrap().alpha()
    }

    #[test]
    fn round_rect_rounds_its_corners() {
        let mut x = Context::with_size(100, 100);
        x.round_rect(10.0, 10.0, 80.0, 60.0, &[(20.0, 20.0)]);
        x.fill();
        assert_eq!(coverage(&x, 50, 40), 255);
        assert_eq!(coverage(&x, 11, 11), 0, "the corner is cut");
        assert_eq!(coverage(&x, 50, 11), 255, "the edge is straight");
        assert_eq!(coverage(&x, 11, 40), 255);
        // Radii too large for the box are scaled down together: a 60x60 circle.
        let mut x = Context::with_size(100, 100);
        x.round_rect(70.0, 70.0, -60.0, -60.0, &[(100.0, 100.0)]);
        x.fill();
        assert_eq!(coverage(&x, 40, 40), 255);
        assert_eq!(coverage(&x, 12, 12), 0);
        assert_eq!(coverage(&x, 40, 11), 255);
        // The path ends with a new subpath at (x, y).
        assert_eq!(x.path.current, Some((70.0, 70.0)));
        // Four radii, the second square: only the top-right corner stays square.
        let mut x = Context::with_size(100, 100);
        x.round_rect(
            0.0,
            0.0,
            100.0,
            100.0,
            &[(30.0, 30.0), (0.0, 0.0), (30.0, 30.0), (30.0, 30.0)],
        );
        x.fill();
        assert_eq!(coverage(&x, 99, 0), 255);
        assert_eq!(coverage(&x, 0, 0), 0);
        assert_eq!(coverage(&x, 0, 99), 0);
        assert_eq!(coverage(&x, 99, 99), 0);
    }

    #[test]
    fn bad_round_rects_are_ignored() {
        let mut x = Context::with_size(10, 10);
        x.round_rect(0.0, 0.0, 5.0, 5.0, &[(-1.0, 1.0)]);
        x.round_rect(0.0, 0.0, 5.0, 5.0, &[]);
        x.round_rect(0.0, 0.0, 5.0, f64::INFINITY, &[(1.0, 1.0)]);
        x.round_rect(0.0, 0.0, 5.0, 5.0, &[(1.0, f64::NAN)]);
        assert!(x.path.current.is_none());
    }

    #[test]
    fn inverse_undoes_the_matrix() {
        let m = Matrix {
            a: 2.0,
            b: 1.0,
            c: -1.0,
            d: 3.0,
            e: 5.0,
            f: -7.0,
        };
        let inv = invert(&m).unwrap();
        let (px, py) = m.apply(1.5, -2.5);
        let (qx, qy) = inv.apply(px, py);
        assert!((qx - 1.5).abs() < 1e-12 && (qy + 2.5).abs() < 1e-12);
    }
}
