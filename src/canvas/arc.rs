//! `arc` and `ellipse`: elliptical arcs added to the current path.
//!
//! The sweep follows the canvas spec as Chrome implements it (`CanvasPath::arc` in Blink), in
//! 32-bit floats as Chrome computes it: the start angle is reduced to `0..2π` and the end angle
//! moved by the same amount; a sweep of at least 2π in the drawing direction is clamped to
//! exactly 2π (the whole ellipse); any other sweep is reduced to less than 2π in the drawing
//! direction. `arc(x, y, r, 0, 2π, true)` draws the whole circle, as in Chrome.
//!
//! The arc is approximated by cubic Béziers of at most 45° each, whose radial error is below
//! 5e-6 of the radius (0.005 px on a 1000 px circle). The control points are mapped by the
//! current transform when they are added, like every point of the path (see [`super::path`]):
//! an affine map of a Bézier is the Bézier of the mapped control points.
//!
//! Before the arc, a straight line joins the path's last point to the arc's start; on an empty
//! path the arc starts a new subpath instead.

use super::path::PathState;
use super::state::Matrix;
use super::{finite, Context};
use std::f32::consts::{FRAC_PI_2 as HALF_PI_F32, TAU as TWO_PI_F32};
use std::f64::consts::FRAC_PI_4;

/// The largest angle one cubic Bézier covers.
const MAX_SEGMENT: f64 = FRAC_PI_4;

impl Context {
    /// `x.arc(x, y, r, a0, a1, ccw)`: a circular arc from angle `a0` to `a1` (radians,
    /// clockwise on screen), anticlockwise when `ccw`.
    ///
    /// Non-finite arguments, or a transform that cannot be inverted: the call is ignored, as
    /// the spec and Chrome say. A negative radius makes the browser throw `IndexSizeError`;
    /// the port ignores the call instead (the path is left as it was). A zero radius or equal
    /// angles add only the line to the start point, as in Chrome.
    pub fn arc(&mut self, x: f64, y: f64, r: f64, a0: f64, a1: f64, ccw: bool) {
        self.path.arc(&self.state.transform, x, y, r, a0, a1, ccw);
    }

    /// `x.ellipse(x, y, rx, ry, rotation, a0, a1, ccw)`: an elliptical arc with radii `rx`,
    /// `ry`, its axes rotated by `rotation`, from angle `a0` to `a1`, anticlockwise when `ccw`.
    ///
    /// Non-finite arguments or a transform that cannot be inverted: ignored. A negative radius
    /// (the browser throws `IndexSizeError`): ignored. A zero radius flattens the ellipse to
    /// lines through its extreme points, as in Chrome.
    #[allow(clippy::too_many_arguments)]
    pub fn ellipse(
        &mut self,
        x: f64,
        y: f64,
        rx: f64,
        ry: f64,
        rotation: f64,
        a0: f64,
        a1: f64,
        ccw: bool,
    ) {
        self.path
            .ellipse(&self.state.transform, x, y, rx, ry, rotation, a0, a1, ccw);
    }
}

impl PathState {
    /// [`Context::arc`] with the points mapped by `m`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn arc(&mut self, m: &Matrix, x: f64, y: f64, r: f64, a0: f64, a1: f64, ccw: bool) {
        if !finite(&[x, y, r, a0, a1]) || r < 0.0 || !m.is_invertible() {
            return;
        }
        if r == 0.0 || a0 as f32 == a1 as f32 {
            let a = a0 as f32 as f64;
            self.line_to(m, x + r * a.cos(), y + r * a.sin());
            return;
        }
        let (start, end) = sweep(a0 as f32, a1 as f32, ccw);
        self.add_ellipse(m, x, y, r, r, 0.0, start as f64, end as f64);
    }

    /// [`Context::ellipse`] with the points mapped by `m`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn ellipse(
        &mut self,
        m: &Matrix,
        x: f64,
        y: f64,
        rx: f64,
        ry: f64,
        rotation: f64,
        a0: f64,
        a1: f64,
        ccw: bool,
    ) {
        if !finite(&[x, y, rx, ry, rotation, a0, a1]) || rx < 0.0 || ry < 0.0 || !m.is_invertible()
        {
            return;
        }
        let (start, end) = sweep(a0 as f32, a1 as f32, ccw);
        if rx == 0.0 || ry == 0.0 || start == end {
            self.degenerate_ellipse(m, x, y, rx, ry, rotation, start, end, ccw);
            return;
        }
        self.add_ellipse(m, x, y, rx, ry, rotation, start as f64, end as f64);
    }

    /// Adds the arc from `start` to `end` (already normalised) of the unit circle mapped by
    /// `ctm` * translate(x, y) * rotate(rotation) * scale(rx, ry). A line joins the current
    /// point to its start (or the arc starts a subpath).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add_ellipse(
        &mut self,
        ctm: &Matrix,
        x: f64,
        y: f64,
        rx: f64,
        ry: f64,
        rotation: f64,
        start: f64,
        end: f64,
    ) {
        let m = ellipse_matrix(ctm, x, y, rx, ry, rotation);
        let n = ((end - start).abs() / MAX_SEGMENT).ceil().max(1.0) as usize;
        let step = (end - start) / n as f64;
        let k = 4.0 / 3.0 * (step / 4.0).tan();
        let on = |a: f64| m.apply(a.cos(), a.sin());
        self.device_line_to(on(start));
        for i in 0..n {
            let a = start + step * i as f64;
            let b = if i + 1 == n { end } else { a + step };
            let (ca, sa, cb, sb) = (a.cos(), a.sin(), b.cos(), b.sin());
            let p1 = m.apply(ca - k * sa, sa + k * ca);
            let p2 = m.apply(cb + k * sb, sb - k * cb);
            self.device_cubic_to(p1, p2, m.apply(cb, sb));
        }
    }

    /// Chrome's flattened ellipse for a zero radius or an empty sweep: lines to the start
    /// point, to each extreme point (every quarter turn) the sweep passes, and to the end.
    #[allow(clippy::too_many_arguments)]
    fn degenerate_ellipse(
        &mut self,
        ctm: &Matrix,
        x: f64,
        y: f64,
        rx: f64,
        ry: f64,
        rotation: f64,
        start: f32,
        end: f32,
        ccw: bool,
    ) {
        let m = ellipse_matrix(ctm, x, y, rx, ry, rotation);
        let on = |a: f32| m.apply((a as f64).cos(), (a as f64).sin());
        self.device_line_to(on(start));
        if (rx == 0.0 && ry == 0.0) || start == end {
            return;
        }
        if !ccw {
            let mut a = start - start % HALF_PI_F32 + HALF_PI_F32;
            while a < end {
                self.device_line_to(on(a));
                a += HALF_PI_F32;
            }
        } else {
            let mut a = start - start % HALF_PI_F32;
            while a > end {
                self.device_line_to(on(a));
                a -= HALF_PI_F32;
            }
        }
        self.device_line_to(on(end));
    }
}

/// The matrix that maps the unit circle onto the ellipse in canvas space.
fn ellipse_matrix(ctm: &Matrix, x: f64, y: f64, rx: f64, ry: f64, rotation: f64) -> Matrix {
    let (s, c) = rotation.sin_cos();
    ctm.then_local(&Matrix {
        a: c * rx,
        b: s * rx,
        c: -s * ry,
        d: c * ry,
        e: x,
        f: y,
    })
}

/// The start and end angles of the sweep the canvas draws for `arc(.., a0, a1, ccw)`: the
/// start reduced to `0..2π`, the end moved with it, then clamped or reduced so that the sweep
/// is at most 2π in the drawing direction. In f32, as Chrome computes it.
pub fn sweep(a0: f32, a1: f32, ccw: bool) -> (f32, f32) {
    let mut start = a0 % TWO_PI_F32;
    if start < 0.0 {
        start += TWO_PI_F32;
        if start >= TWO_PI_F32 {
            start -= TWO_PI_F32; // a tiny negative angle rounds up to 2π
        }
    }
    let end = a1 + (start - a0);
    let end = if !ccw && end - start >= TWO_PI_F32 {
        start + TWO_PI_F32
    } else if ccw && start - end >= TWO_PI_F32 {
        start - TWO_PI_F32
    } else if !ccw && start > end {
        start + (TWO_PI_F32 - (start - end) % TWO_PI_F32)
    } else if ccw && start < end {
        start - (TWO_PI_F32 - (end - start) % TWO_PI_F32)
    } else {
        end
    };
    (start, end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    #[test]
    fn sweeps_follow_the_spec() {
        // A sweep past 2π is clamped to the whole circle.
        assert_eq!(sweep(0.0, 7.0, false), (0.0, TWO_PI_F32));
        assert_eq!(sweep(0.0, -7.0, true), (0.0, -TWO_PI_F32));
        // Chrome: arc(0, 2π, ccw) is the whole circle too.
        assert_eq!(sweep(0.0, TWO_PI_F32, true), (0.0, -TWO_PI_F32));
        // A backwards sweep in the drawing direction goes the long way round.
        let (s, e) = sweep(PI, 0.0, false);
        assert_eq!(s, PI);
        assert!((e - 2.0 * PI).abs() < 1e-6);
        let (s, e) = sweep(0.0, PI / 2.0, true);
        assert!(
            (s - 0.0).abs() < 1e-6 && (e + 1.5 * PI).abs() < 1e-5,
            "{s} {e}"
        );
        // The start angle is reduced to 0..2π and the end moves with it.
        let (s, e) = sweep(-PI / 2.0, 0.0, false);
        assert!((s - 1.5 * PI).abs() < 1e-6 && (e - 2.0 * PI).abs() < 1e-6);
        // A plain sweep is kept.
        assert_eq!(sweep(1.0, 2.0, false), (1.0, 2.0));
    }

    #[test]
    fn arc_points_lie_on_the_circle() {
        let mut x = Context::with_size(10, 10);
        x.translate(5.0, 5.0);
        x.arc(0.0, 0.0, 1000.0, 0.3, 5.0, false);
        let path = x.path.builder.clone().finish().unwrap();
        // Each cubic's midpoint (de Casteljau) must be on the circle too.
        let pts = path.points();
        assert_eq!(pts.len(), 1 + 3 * 6, "4.7 rad in six 45° cubics");
        let mut worst = 0.0f64;
        for w in pts.windows(4).step_by(3) {
            let mid_x = (w[0].x + 3.0 * w[1].x + 3.0 * w[2].x + w[3].x) as f64 / 8.0;
            let mid_y = (w[0].y + 3.0 * w[1].y + 3.0 * w[2].y + w[3].y) as f64 / 8.0;
            let r = ((mid_x - 5.0).powi(2) + (mid_y - 5.0).powi(2)).sqrt();
            worst = worst.max((r - 1000.0).abs());
        }
        assert!(worst < 0.01, "radial error {worst}");
    }
}
