//! `arc` and `ellipse`: elliptical arcs added to the current path.
//!
//! The sweep follows the canvas spec as Chrome implements it (`CanvasPath::arc` in Blink), in
//! 32-bit floats as Chrome computes it: the start angle is reduced to `0..2π` and the end angle
//! moved by the same amount; a sweep of at least 2π in the drawing direction is clamped to
//! exactly 2π (the whole ellipse); any other sweep is reduced to less than 2π in the drawing
//! direction. `arc(x, y, r, 0, 2π, true)` draws the whole circle, as in Chrome.
//!
//! The arc is built as Skia builds it (`SkPath::arcTo`, from Blink's `Path::AddEllipse`): a
//! whole turn as two half turns, each arc as conics of at most a quarter turn
//! (`SkConic::BuildUnitArc`, in f32). tiny-skia has no conics, so each conic's points are
//! mapped by the current transform when they are added, like every point of the path (see
//! [`super::path`]; an affine map of a conic is the conic of the mapped points), and turned into
//! quadratics there as Skia's scan converters turn them at draw time, in device space at a
//! quarter pixel's tolerance. So a hairline or a fill flattens the same quadratics Skia's do:
//! before, cubics of 45° (each within 5e-6 of the radius) put a 1 px arc stroke a fraction of
//! a pixel off Chromium's along most of its length (746 pixels differed on one 200 px arc,
//! 23 after).
//!
//! Before the arc, a straight line joins the path's last point to the arc's start; on an empty
//! path the arc starts a new subpath instead.

use super::path::PathState;
use super::state::Matrix;
use super::{finite, Context};
use std::f32::consts::{FRAC_PI_2 as HALF_PI_F32, PI as PI_F32, TAU as TWO_PI_F32};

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
        // Blink's `Path::AddEllipse`, in f32: the angles in degrees, and a whole turn as two
        // half turns (`SkPath::arcTo` cannot sweep 360°).
        let (start, end) = (start as f32, end as f32);
        let start_deg = start * 180.0 / PI_F32;
        let sweep_deg = (end - start) * 180.0 / PI_F32;
        if nearly_equal(sweep_deg, 360.0) {
            self.unit_arc(&m, start_deg, 180.0);
            self.unit_arc(&m, start_deg + 180.0, 180.0);
        } else if nearly_equal(sweep_deg, -360.0) {
            self.unit_arc(&m, start_deg, -180.0);
            self.unit_arc(&m, start_deg - 180.0, -180.0);
        } else {
            self.unit_arc(&m, start_deg, sweep_deg);
        }
    }

    /// `SkPath::arcTo(oval, start, sweep, false)` on the unit circle mapped by `m`: a line to
    /// the arc's start, then a conic a quarter turn at most (`SkConic::BuildUnitArc`), each
    /// turned into quadratics in canvas space as Skia does when it draws (`conic_quads`).
    fn unit_arc(&mut self, m: &Matrix, start_deg: f32, sweep_deg: f32) {
        let start_deg = start_deg % 360.0;
        let rad = |d: f32| d * (PI_F32 / 180.0);
        let unit = |r: f32| (snap_to_zero(r.cos()), snap_to_zero(r.sin()));
        let (start_rad, mut stop_rad) = (rad(start_deg), rad(start_deg + sweep_deg));
        let u0 = unit(start_rad);
        let mut u1 = unit(stop_rad);
        if u0 == u1 {
            // A sweep just short of a whole turn whose end rounds onto its start: nudge the end.
            let sw = sweep_deg.abs();
            if sw < 360.0 && sw > 359.0 {
                let delta = (1.0f32 / 512.0).copysign(sweep_deg);
                while u0 == u1 {
                    stop_rad -= delta;
                    u1 = unit(stop_rad);
                }
            }
        }
        let to_device = |(ux, uy): (f32, f32)| m.apply(ux as f64, uy as f64);
        let ccw = sweep_deg <= 0.0;
        let Some((conics, count)) = build_unit_arc(u0, u1, ccw) else {
            // Too small a sweep for conics: a line to the end point.
            let e = rad(start_deg + sweep_deg);
            self.device_line_to(to_device((e.cos(), e.sin())));
            return;
        };
        self.device_line_to(to_device(conics[0].0[0]));
        let mut quads = [(0.0, 0.0); MAX_QUAD_POINTS];
        for &(pts, w) in &conics[..count] {
            let p = pts.map(|q| {
                let (x, y) = to_device(q);
                (x as f32, y as f32)
            });
            let n = conic_quads(p, w, &mut quads);
            for q in quads[..n].chunks_exact(2) {
                let f = |(x, y): (f32, f32)| (x as f64, y as f64);
                self.device_quad_to(f(q[0]), f(q[1]));
            }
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

/// Skia's `SK_ScalarNearlyZero` (also `arcTo`'s collinearity test in [`super::curves`]).
pub(super) const NEARLY_ZERO: f32 = 1.0 / 4096.0;

/// `SkScalarNearlyEqual`.
fn nearly_equal(a: f32, b: f32) -> bool {
    (a - b).abs() <= NEARLY_ZERO
}

/// `SkScalarSinSnapToZero` / `CosSnapToZero`: values within `NEARLY_ZERO` of 0 become 0.
fn snap_to_zero(v: f32) -> f32 {
    if v.abs() <= NEARLY_ZERO {
        0.0
    } else {
        v
    }
}

/// A rational quadratic (conic): its three points and weight.
type Conic = ([(f32, f32); 3], f32);

/// The most conics of one arc: four quarter turns and what is left (`kMaxConicsForArc`).
const MAX_CONICS: usize = 5;

/// `SkConic::BuildUnitArc`: the conics of the unit-circle arc from the unit vector `u0` to
/// `u1`, clockwise on screen unless `ccw`: one per whole quarter turn (weight √2/2), then one
/// for what is left, with how many there are. `None` when the vectors (nearly) coincide in
/// the drawing direction, or no conic is left.
fn build_unit_arc(
    u0: (f32, f32),
    u1: (f32, f32),
    ccw: bool,
) -> Option<([Conic; MAX_CONICS], usize)> {
    let x = u0.0 * u1.0 + u0.1 * u1.1;
    let mut y = u0.0 * u1.1 - u0.1 * u1.0;
    if y.abs() <= NEARLY_ZERO && x > 0.0 && ((y >= 0.0 && !ccw) || (y <= 0.0 && ccw)) {
        return None;
    }
    if ccw {
        y = -y;
    }
    let quadrant = if y == 0.0 {
        2
    } else if x == 0.0 {
        if y > 0.0 {
            1
        } else {
            3
        }
    } else {
        let mut q = 0;
        if y < 0.0 {
            q += 2;
        }
        if (x < 0.0) != (y < 0.0) {
            q += 1;
        }
        q
    };
    const QUADRANT: [(f32, f32); 9] = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (1.0, 0.0),
    ];
    let mut conics = [([(0.0, 0.0); 3], 0.0); MAX_CONICS];
    for (i, c) in conics.iter_mut().enumerate().take(quadrant) {
        *c = (
            [QUADRANT[2 * i], QUADRANT[2 * i + 1], QUADRANT[2 * i + 2]],
            std::f32::consts::FRAC_1_SQRT_2,
        );
    }
    let mut count = quadrant;
    let last = QUADRANT[2 * quadrant];
    let dot = last.0 * x + last.1 * y;
    if dot < 1.0 {
        let (ox, oy) = (last.0 + x, last.1 + y);
        let cos_half = ((1.0 + dot) / 2.0).sqrt();
        let len = (ox * ox + oy * oy).sqrt();
        let k = 1.0 / cos_half / len;
        let off = (ox * k, oy * k);
        let tol = NEARLY_ZERO;
        if (last.0 - off.0).abs() > tol || (last.1 - off.1).abs() > tol {
            conics[count] = ([last, off, (x, y)], cos_half);
            count += 1;
        }
    }
    // Mirror the arc for an anticlockwise sweep, then turn it to start at u0: Skia's
    // `matrix.setSinCos(u0)` then `preScale(1, -1)`, so the mirror comes first.
    let (sin, cos) = (u0.1, u0.0);
    let flip = if ccw { -1.0 } else { 1.0 };
    for c in &mut conics[..count] {
        for p in &mut c.0 {
            let (px, py) = (p.0, flip * p.1);
            *p = (cos * px - sin * py, sin * px + cos * py);
        }
    }
    // No conic at all (a sweep too small to leave the start): Skia draws a line to the end.
    (count > 0).then_some((conics, count))
}

/// The most points [`conic_quads`] gives: 2^5 quadratics, a control and an end point each.
const MAX_QUAD_POINTS: usize = 2 << 5;

/// Skia's conic to quadratics at a quarter pixel's tolerance (`SkAutoConicToQuads` with the
/// tolerance its scan converters use, in device space): `2^n` quadratics, `n` from the
/// Floater error bound, at most 5, by repeated halving (`SkConic::chopIntoQuadsPOW2`). Writes
/// each quadratic's control and end points into `out`, in order, and returns how many.
fn conic_quads(p: [(f32, f32); 3], w: f32, out: &mut [(f32, f32); MAX_QUAD_POINTS]) -> usize {
    const MAX_POW2: u32 = 5;
    const TOL: f32 = 0.25;
    let finite = p.iter().all(|q| q.0.is_finite() && q.1.is_finite());
    let pow2 = if !finite {
        0
    } else {
        let a = w - 1.0;
        let k = a / (4.0 * (2.0 + a));
        let ex = k * (p[0].0 - 2.0 * p[1].0 + p[2].0);
        let ey = k * (p[0].1 - 2.0 * p[1].1 + p[2].1);
        let mut error = (ex * ex + ey * ey).sqrt();
        let mut n = 0;
        while n < MAX_POW2 && error > TOL {
            error *= 0.25;
            n += 1;
        }
        n
    };
    let n = subdivide_conic((p, w), pow2, out, 0);
    if !out[..n].iter().all(|q| q.0.is_finite() && q.1.is_finite()) {
        // Skia pins the inner points to the control point.
        for q in &mut out[..n - 1] {
            *q = p[1];
        }
    }
    n
}

/// `subdivide` of SkGeometry.cpp: halves the conic `level` times, keeping the halves' y in
/// order (the scan converter needs it), and writes each piece's control and end points into
/// `out` from `at`; returns where it stopped.
fn subdivide_conic(c: Conic, level: u32, out: &mut [(f32, f32)], at: usize) -> usize {
    if level == 0 {
        out[at] = c.0[1];
        out[at + 1] = c.0[2];
        return at + 2;
    }
    let (mut a, mut b) = chop_conic(c);
    let (start_y, end_y) = (c.0[0].1, c.0[2].1);
    let between = |a: f32, b: f32, c: f32| (a - b) * (c - b) <= 0.0;
    if between(start_y, c.0[1].1, end_y) {
        let mid_y = a.0[2].1;
        if !between(start_y, mid_y, end_y) {
            let closer = if (mid_y - start_y).abs() < (mid_y - end_y).abs() {
                start_y
            } else {
                end_y
            };
            a.0[2].1 = closer;
            b.0[0].1 = closer;
        }
        if !between(start_y, a.0[1].1, a.0[2].1) {
            a.0[1].1 = start_y;
        }
        if !between(b.0[0].1, b.0[1].1, end_y) {
            b.0[1].1 = end_y;
        }
    }
    let at = subdivide_conic(a, level - 1, out, at);
    subdivide_conic(b, level - 1, out, at)
}

/// `SkConic::chop`: the conic's two halves at t = 1/2, each of weight √((1 + w)/2).
fn chop_conic((p, w): Conic) -> (Conic, Conic) {
    let scale = 1.0 / (1.0 + w);
    let t0 = (p[0].0 * scale, p[0].1 * scale);
    let t1 = (p[1].0 * (w * scale), p[1].1 * (w * scale));
    let t2 = (p[2].0 * scale, p[2].1 * scale);
    let p1 = (t0.0 + t1.0, t0.1 + t1.1);
    let p3 = (t1.0 + t2.0, t1.1 + t2.1);
    let p2 = (
        0.5 * t0.0 + t1.0 + 0.5 * t2.0,
        0.5 * t0.1 + t1.1 + 0.5 * t2.1,
    );
    let nw = (0.5 + w * 0.5).sqrt();
    (([p[0], p1, p2], nw), ([p2, p3, p[2]], nw))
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
    fn an_anticlockwise_arc_runs_between_its_own_angles() {
        // arc(0, 0, 100, 1.2, 0.8, true): a short anticlockwise sweep from 1.2 rad to 0.8 rad.
        // Every point of the path lies on the circle between those angles (it was mirrored
        // about the x axis, to -1.2..-0.8, whenever the start was not 0).
        for (a0, a1) in [(1.2f64, 0.8f64), (2.5, -0.3), (-2.0, -2.9), (4.0, 3.9)] {
            let mut x = Context::with_size(10, 10);
            x.arc(0.0, 0.0, 100.0, a0, a1, true);
            let path = x.path.builder.clone().finish().unwrap();
            let pts = path.points();
            let (first, last) = (pts[0], pts[pts.len() - 1]);
            let at = |a: f64| (100.0 * a.cos(), 100.0 * a.sin());
            let near = |p: tiny_skia::Point, q: (f64, f64)| {
                (p.x as f64 - q.0).abs() < 0.01 && (p.y as f64 - q.1).abs() < 0.01
            };
            assert!(near(first, at(a0)), "{a0} {a1}: starts at {first:?}");
            assert!(near(last, at(a1)), "{a0} {a1}: ends at {last:?}");
            // Each on-curve point is within the sweep, going anticlockwise from a0 to a1.
            let span = (a0 - a1).rem_euclid(std::f64::consts::TAU);
            for p in pts {
                let a = (p.y as f64).atan2(p.x as f64);
                let back = (a0 - a).rem_euclid(std::f64::consts::TAU);
                assert!(
                    back <= span + 0.02 || back >= std::f64::consts::TAU - 0.02,
                    "{a0} {a1}: {p:?} at {a}"
                );
            }
        }
    }

    #[test]
    fn arc_points_lie_on_the_circle() {
        let mut x = Context::with_size(10, 10);
        x.translate(5.0, 5.0);
        x.arc(0.0, 0.0, 1000.0, 0.3, 5.0, false);
        let path = x.path.builder.clone().finish().unwrap();
        // 4.7 rad (269°): two quarter-turn conics and one of 89°, each 16 quadratics at
        // r = 1000 (Skia's bound: 0.0429 · √2 · 1000 = 60.7 px, quartered 4 times to 0.24).
        let pts = path.points();
        assert_eq!(pts.len(), 1 + 2 * 16 * 3);
        let mut ends = 0.0f64;
        let radius = |x: f64, y: f64| ((x - 5.0).powi(2) + (y - 5.0).powi(2)).sqrt() - 1000.0;
        for w in pts.windows(3).step_by(2) {
            ends = ends.max(radius(w[2].x as f64, w[2].y as f64).abs());
            // The quadratic's midpoint: just outside the circle (a quadratic bulges more than
            // the conic of weight below 1 it stands for), within Skia's quarter pixel.
            let mx = (w[0].x + 2.0 * w[1].x + w[2].x) as f64 / 4.0;
            let my = (w[0].y + 2.0 * w[1].y + w[2].y) as f64 / 4.0;
            let r = radius(mx, my);
            assert!(
                (-1e-3..0.25).contains(&r),
                "a midpoint off the circle by {r}"
            );
        }
        assert!(ends < 0.01, "an end point off the circle by {ends}");
    }
}
