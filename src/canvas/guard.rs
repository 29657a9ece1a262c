//! Makes a shape safe for tiny-skia before it is drawn: any finite geometry, however large.
//!
//! tiny-skia, like Skia, works in f32 and in 16.16 fixed point. Geometry far outside the canvas
//! (a `fillRect` a 1e30 high, an arc of radius 1e15, a transform that scales by 1e20) makes its
//! edge builder and hairline stroker fail their debug assertions and, with assertions off,
//! draw garbage or nothing. [`make_safe`] runs before every draw and gives tiny-skia only
//! geometry near the canvas:
//!
//! - A shape whose device-space points do not fit in f32 draws nothing: Skia rejects a path
//!   with a non-finite point (`SkPath::isFinite`), so the browser draws nothing either.
//! - A shape whose device bounds lie within [`PASS`] pixels of the canvas (with the stroke's
//!   reach) is drawn as it is: the common case costs one bounds check, and its pixels are
//!   tiny-skia's own.
//! - A larger fill is mapped to device space in f64 and clipped to a box [`CLIP_MARGIN`]
//!   pixels around the canvas (Sutherland–Hodgman, one subpath at a time). Clipping a closed
//!   polygon to a convex box keeps the winding number of every point inside the box, so the
//!   coverage of every pixel is unchanged: exact for straight edges. A cubic (or quad) is
//!   kept as it is when its control hull lies inside the box, replaced by its chord when its
//!   hull misses the visible canvas (the region between curve and chord lies in the hull,
//!   outside every pixel: still exact), and split in two otherwise, to [`MAX_DEPTH`] levels;
//!   a piece still straddling after that becomes its chord (the one approximation, on
//!   curves more than 2^160 times the canvas size, which f32 cannot reach).
//! - A larger stroke is clipped the same way with the box grown by the stroke's reach (half
//!   the width, times the miter limit or √2, times the transform's largest stretch): the
//!   parts cut away lie farther than the reach from every pixel, so their stroke, caps and
//!   joins cannot touch the canvas, and the cut ends' caps cannot either. A thin stroke
//!   (tiny-skia's hairline) is drawn from the clipped device path; a wide one is outlined by
//!   tiny-skia's stroker in the dweet's coordinates (as `stroke_path` does, but with its
//!   resolution scale capped at the f32 spacing of the coordinates: [`stroke_resolution`]),
//!   and the outline is clipped as a fill. The reach is capped at [`MAX_REACH`] pixels: a miter longer than
//!   that is cut (a named approximation on absurd miter limits).
//!
//! The clip computes where an edge crosses the box from the line's equation with a fused
//! difference of products, so an edge whose two ends are both 1e30 px away still lands
//! within f64 rounding of where its f32 ends put it (tested against the same lines drawn
//! with near ends).

use super::composite::Shape;
use std::borrow::Cow;
use tiny_skia::{FillRule, Path, PathBuilder, PathSegment, PathStroker, Stroke, Transform};

/// Shapes whose device bounds lie within this many pixels of the canvas go to tiny-skia as
/// they are.
pub const PASS: f64 = 2048.0;
/// The margin of the clip box around the canvas, in pixels (more than anti-aliasing reaches).
pub const CLIP_MARGIN: f64 = 64.0;
/// The margin of the box whose pixels a shape can touch: anti-aliasing reaches one pixel.
const SEE_MARGIN: f64 = 1.0;
/// How many times a curve straddling the clip box is split in two.
pub const MAX_DEPTH: u32 = 160;
/// The largest stroke reach, in device pixels, the clip allows for.
pub const MAX_REACH: f64 = 1e15;
/// Terms of the f32 point mapping above this could overflow or cancel in tiny-skia's math.
const TERM_LIMIT: f64 = 1e18;

type P = (f64, f64);

/// An axis-aligned box in device pixels.
#[derive(Debug, Clone, Copy)]
struct Area {
    l: f64,
    t: f64,
    r: f64,
    b: f64,
}

impl Area {
    /// The canvas `0..w x 0..h` grown by `m` on every side.
    fn around(w: u32, h: u32, m: f64) -> Area {
        Area {
            l: -m,
            t: -m,
            r: w as f64 + m,
            b: h as f64 + m,
        }
    }

    /// The bounding box of points.
    fn of(pts: &[P]) -> Area {
        let mut a = Area {
            l: f64::INFINITY,
            t: f64::INFINITY,
            r: f64::NEG_INFINITY,
            b: f64::NEG_INFINITY,
        };
        for &(x, y) in pts {
            a.l = a.l.min(x);
            a.t = a.t.min(y);
            a.r = a.r.max(x);
            a.b = a.b.max(y);
        }
        a
    }

    fn grow(self, m: f64) -> Area {
        Area {
            l: self.l - m,
            t: self.t - m,
            r: self.r + m,
            b: self.b + m,
        }
    }

    fn holds(&self, o: &Area) -> bool {
        o.l >= self.l && o.t >= self.t && o.r <= self.r && o.b <= self.b
    }

    fn meets(&self, o: &Area) -> bool {
        o.l <= self.r && o.r >= self.l && o.t <= self.b && o.b >= self.t
    }

    /// The four half-planes, as (axis is y, bound, keep values at most the bound).
    fn planes(&self) -> [(bool, f64, bool); 4] {
        [
            (false, self.l, false),
            (false, self.r, true),
            (true, self.t, false),
            (true, self.b, true),
        ]
    }
}

/// A path point with the controls of the cubic that ends there (`None`: a line ends there).
#[derive(Debug, Clone, Copy)]
struct V {
    p: P,
    c: Option<(P, P)>,
}

/// A subpath in device space, in f64.
#[derive(Debug)]
struct Sub {
    pts: Vec<V>,
    closed: bool,
}

/// What the shape turned into.
#[derive(Debug)]
enum Kind {
    Same,
    Fill(FillRule),
    Stroke(Stroke),
}

/// A shape tiny-skia can draw safely: a path, how to paint it, and its transform.
#[derive(Debug)]
pub(crate) struct Safe<'a> {
    path: Cow<'a, Path>,
    kind: Kind,
    transform: Transform,
}

impl<'a> Safe<'a> {
    /// The path to draw.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// How to paint it, given the shape asked for.
    pub(crate) fn shape<'s>(&'s self, asked: &Shape<'s>) -> Shape<'s> {
        match &self.kind {
            Kind::Same => asked.clone(),
            Kind::Fill(rule) => Shape::Fill(*rule),
            Kind::Stroke(s) => Shape::Stroke(s),
        }
    }

    /// The transform to draw it under.
    pub(crate) fn transform(&self) -> Transform {
        self.transform
    }
}

/// Makes `path` under `ts`, painted as `shape` on a `w x h` canvas, safe to draw; `None` when
/// it draws nothing (a point outside f32 range in device space, or nothing left near the
/// canvas). When the path is replaced by one in device space, the paint's shader is mapped
/// with it (as tiny-skia itself does before drawing).
pub(crate) fn make_safe<'a>(
    path: &'a Path,
    shape: &Shape<'_>,
    ts: Transform,
    paint: &mut tiny_skia::Paint<'_>,
    w: u32,
    h: u32,
) -> Option<Safe<'a>> {
    let pass = Area::around(w, h, PASS);
    let reach = match shape {
        Shape::Fill(_) => 0.0,
        Shape::Stroke(s) => stroke_reach(s, ts),
    };
    if pass.holds(&quick_bounds(path, ts)?.grow(reach)) {
        return Some(Safe {
            path: Cow::Borrowed(path),
            kind: Kind::Same,
            transform: ts,
        });
    }
    let subs = to_device(path, ts)?;
    match shape {
        Shape::Fill(rule) => {
            let clipped = clip_fill(&subs, w, h)?;
            paint.shader.transform(ts);
            Some(device(clipped, Kind::Fill(*rule)))
        }
        Shape::Stroke(s) => {
            let clipped = clip_stroke(&subs, reach, w, h)?;
            if let Some(coverage) = hairline(s, ts) {
                // The clipped device path, under the identity, with the width that gives the
                // same hairline coverage.
                let width = if s.width == 0.0 { 0.0 } else { coverage };
                paint.shader.transform(ts);
                return Some(device(
                    clipped,
                    Kind::Stroke(Stroke {
                        width,
                        ..(*s).clone()
                    }),
                ));
            }
            let inv = ts.invert()?;
            let local = clipped.transform(inv)?;
            let outline = local.stroke(s, stroke_resolution(&local, s, ts))?;
            let subs = to_device(&outline, ts)?;
            let clipped = clip_fill(&subs, w, h)?;
            paint.shader.transform(ts);
            Some(device(clipped, Kind::Fill(FillRule::Winding)))
        }
    }
}

fn device(path: Path, kind: Kind) -> Safe<'static> {
    Safe {
        path: Cow::Owned(path),
        kind,
        transform: Transform::identity(),
    }
}

/// The device bounds of the path, from its local bounds' corners, or `None` when a point
/// leaves f32 range. Infinite when tiny-skia's own f32 mapping could overflow on the way.
fn quick_bounds(path: &Path, ts: Transform) -> Option<Area> {
    let b = path.bounds();
    let m = [ts.sx, ts.kx, ts.ky, ts.sy].map(|v| (v as f64).abs());
    let big = [b.left(), b.top(), b.right(), b.bottom()]
        .iter()
        .fold(0.0f64, |acc, v| acc.max((*v as f64).abs()));
    let corners = [
        (b.left(), b.top()),
        (b.right(), b.top()),
        (b.right(), b.bottom()),
        (b.left(), b.bottom()),
    ]
    .map(|(x, y)| map(ts, x, y));
    if corners.iter().any(|&(x, y)| !fits_f32(x) || !fits_f32(y)) {
        return None;
    }
    if (m.iter().sum::<f64>()) * big > TERM_LIMIT {
        return Some(Area::of(&[(f64::NEG_INFINITY, f64::NEG_INFINITY)]));
    }
    Some(Area::of(&corners))
}

fn map(ts: Transform, x: f32, y: f32) -> P {
    let (x, y) = (x as f64, y as f64);
    (
        ts.sx as f64 * x + ts.kx as f64 * y + ts.tx as f64,
        ts.ky as f64 * x + ts.sy as f64 * y + ts.ty as f64,
    )
}

/// True when `v` converts to a finite f32.
pub fn fits_f32(v: f64) -> bool {
    (v as f32).is_finite()
}

/// How far, in device pixels, a stroke's paint reaches from its path: half the width times
/// the longest join or cap (the miter limit for miter joins, √2 for square caps), stretched by
/// the transform's Frobenius norm (at least its largest singular value), plus anti-aliasing.
fn stroke_reach(s: &Stroke, ts: Transform) -> f64 {
    let stretch = [ts.sx, ts.kx, ts.ky, ts.sy]
        .iter()
        .map(|v| (*v as f64).powi(2))
        .sum::<f64>()
        .sqrt();
    let joins = (s.miter_limit as f64).max(std::f64::consts::SQRT_2);
    let r = (s.width.max(1.0) as f64) * 0.5 * joins * stretch + 2.0;
    if r.is_nan() {
        MAX_REACH
    } else {
        r.min(MAX_REACH)
    }
}

/// The resolution scale for stroking `local` under `ts`: tiny-skia's own (the transform's
/// largest stretch), capped where the stroker's tolerance, `1 / (4 res)` in the path's
/// coordinates, would fall below the f32 spacing of the outline's coordinates.
///
/// The outline's points are f32 of magnitude up to `m` (the path's largest coordinate plus
/// the stroke's reach), so each one is stored `ulp(m) / 2` off anyway; the cap sets the
/// tolerance to `m * 2^-23`, between one and two `ulp(m)`. A finer tolerance cannot be met,
/// only chased: tiny-skia then splits each curve until its recursion limits, and the fuzzer's
/// arc under a skew of 1e6 gave 6.5 million outline segments (1.7 s, test profile) where the
/// cap gives about 100 (`tests::a_stroke_under_a_huge_stretch_stays_small`). Measured on
/// that path: 4 times finer than the cap gives 20 times the segments, 16 times finer 1600.
fn stroke_resolution(local: &Path, s: &Stroke, ts: Transform) -> f32 {
    let b = local.bounds();
    let joins = s.miter_limit.max(std::f32::consts::SQRT_2);
    let m = [b.left(), b.top(), b.right(), b.bottom()]
        .iter()
        .fold(0.0f32, |acc, v| acc.max(v.abs()))
        + s.width * 0.5 * joins;
    let cap = F32_TOLERANCE_CAP / m.max(f32::MIN_POSITIVE);
    // A reach past f32 (an absurd miter limit) makes the cap 0: any positive tolerance does.
    PathStroker::compute_resolution_scale(&ts)
        .min(cap)
        .max(1e-30)
}

/// `2^21`: the resolution scale whose stroker tolerance `1 / (4 res)` is `2^-23` (f32's
/// relative spacing) on coordinates of magnitude 1.
const F32_TOLERANCE_CAP: f32 = 2_097_152.0;

/// tiny-skia's rule for a hairline stroke (`treat_as_hairline`, private there): the coverage
/// for a stroke thinner than a device pixel, `None` for a wide one.
fn hairline(s: &Stroke, ts: Transform) -> Option<f32> {
    if s.width == 0.0 {
        return Some(1.0);
    }
    let fast_len = |x: f32, y: f32| {
        let (a, b) = (x.abs().max(y.abs()), x.abs().min(y.abs()));
        a + b * 0.5
    };
    let len0 = fast_len(ts.sx * s.width, ts.ky * s.width);
    let len1 = fast_len(ts.kx * s.width, ts.sy * s.width);
    (len0 <= 1.0 && len1 <= 1.0).then_some((len0 + len1) * 0.5)
}

/// The path's subpaths in device space, in f64; `None` when a point leaves f32 range.
fn to_device(path: &Path, ts: Transform) -> Option<Vec<Sub>> {
    let mut subs: Vec<Sub> = Vec::new();
    let mut last = (0.0, 0.0);
    let mut start = (0.0, 0.0);
    let check = |x: f32, y: f32| {
        let p = map(ts, x, y);
        (fits_f32(p.0) && fits_f32(p.1)).then_some(p)
    };
    for seg in path.segments() {
        let v = match seg {
            PathSegment::MoveTo(a) => {
                let p = check(a.x, a.y)?;
                subs.push(Sub {
                    pts: Vec::new(),
                    closed: false,
                });
                start = p;
                V { p, c: None }
            }
            PathSegment::LineTo(a) => V {
                p: check(a.x, a.y)?,
                c: None,
            },
            PathSegment::QuadTo(a, b) => {
                // Elevated to the equal cubic.
                let (q, p) = (check(a.x, a.y)?, check(b.x, b.y)?);
                let c1 = (
                    last.0 + 2.0 / 3.0 * (q.0 - last.0),
                    last.1 + 2.0 / 3.0 * (q.1 - last.1),
                );
                let c2 = (p.0 + 2.0 / 3.0 * (q.0 - p.0), p.1 + 2.0 / 3.0 * (q.1 - p.1));
                V {
                    p,
                    c: Some((c1, c2)),
                }
            }
            PathSegment::CubicTo(a, b, c) => V {
                p: check(c.x, c.y)?,
                c: Some((check(a.x, a.y)?, check(b.x, b.y)?)),
            },
            PathSegment::Close => {
                if let Some(s) = subs.last_mut() {
                    s.closed = true;
                }
                last = start;
                continue;
            }
        };
        last = v.p;
        if let Some(s) = subs.last_mut() {
            s.pts.push(v);
        }
    }
    Some(subs)
}

/// Replaces each cubic of `pts` that is not inside `keep` by pieces that are, or by chords
/// where the hull misses `see` (see the module doc). The first point is kept as it is.
fn tame_curves(pts: &[V], see: &Area, keep: &Area) -> Vec<V> {
    let mut out = Vec::with_capacity(pts.len());
    let mut prev = None;
    for v in pts {
        match (prev, v.c) {
            (Some(p0), Some((c1, c2))) => tame(&[p0, c1, c2, v.p], see, keep, MAX_DEPTH, &mut out),
            _ => out.push(*v),
        }
        prev = Some(v.p);
    }
    out
}

fn tame(c: &[P; 4], see: &Area, keep: &Area, depth: u32, out: &mut Vec<V>) {
    let hull = Area::of(c);
    if keep.holds(&hull) {
        out.push(V {
            p: c[3],
            c: Some((c[1], c[2])),
        });
    } else if !see.meets(&hull) || depth == 0 {
        out.push(V { p: c[3], c: None });
    } else {
        let mid = |a: P, b: P| ((a.0 + b.0) * 0.5, (a.1 + b.1) * 0.5);
        let (ab, bc, cd) = (mid(c[0], c[1]), mid(c[1], c[2]), mid(c[2], c[3]));
        let (abc, bcd) = (mid(ab, bc), mid(bc, cd));
        let m = mid(abc, bcd);
        tame(&[c[0], ab, abc, m], see, keep, depth - 1, out);
        tame(&[m, bcd, cd, c[3]], see, keep, depth - 1, out);
    }
}

/// Which side of a half-plane a point is on.
fn inside(p: P, (is_y, bound, below): (bool, f64, bool)) -> bool {
    let v = if is_y { p.1 } else { p.0 };
    if below {
        v <= bound
    } else {
        v >= bound
    }
}

/// Where the segment `a`-`b` crosses the plane's line. From the line's equation
/// `y (bx-ax) = x (by-ay) + (ay bx - ax by)`, with the constant term computed to an ulp by
/// Kahan's fused difference of products: the crossing stays accurate to well under a pixel
/// even when both ends are 1e30 away on opposite sides (plain interpolation from an end would
/// be off by 1e14 px there).
fn cut(a: P, b: P, (is_y, bound, _): (bool, f64, bool)) -> P {
    let c = diff_of_products(a.1, b.0, a.0, b.1);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if is_y {
        ((bound * dx - c) / dy, bound)
    } else {
        (bound, (bound * dy + c) / dx)
    }
}

/// `p*q - r*s` with one rounding's accuracy (Kahan's algorithm with fused multiply-adds).
fn diff_of_products(p: f64, q: f64, r: f64, s: f64) -> f64 {
    let rs = r * s;
    let err = (-r).mul_add(s, rs); // rs - r*s, exactly
    p.mul_add(q, -rs) + err
}

/// Sutherland–Hodgman: the closed polygon `poly` clipped to one half-plane. Cubic edges are
/// inside the box (see [`tame_curves`]) and pass through.
fn clip_polygon(poly: &[V], plane: (bool, f64, bool)) -> Vec<V> {
    let Some(last) = poly.last() else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(poly.len() + 4);
    let mut prev = last.p;
    for v in poly {
        let (pi, ci) = (inside(prev, plane), inside(v.p, plane));
        if v.c.is_some() || (pi && ci) {
            out.push(*v);
        } else if ci {
            out.push(V {
                p: cut(prev, v.p, plane),
                c: None,
            });
            out.push(*v);
        } else if pi {
            out.push(V {
                p: cut(prev, v.p, plane),
                c: None,
            });
        }
        prev = v.p;
    }
    out
}

/// Every subpath closed (as a fill closes it) and clipped to the box around the canvas.
fn clip_fill(subs: &[Sub], w: u32, h: u32) -> Option<Path> {
    let see = Area::around(w, h, SEE_MARGIN);
    let keep = Area::around(w, h, CLIP_MARGIN);
    let mut pb = PathBuilder::new();
    for sub in subs {
        if sub.pts.len() < 2 {
            continue;
        }
        let mut poly = tame_curves(&sub.pts, &see, &keep);
        for plane in keep.planes() {
            poly = clip_polygon(&poly, plane);
        }
        if poly.len() < 2 {
            continue;
        }
        pb.move_to(poly[0].p.0 as f32, poly[0].p.1 as f32);
        for v in &poly[1..] {
            push(&mut pb, v);
        }
        if poly[0].c.is_some() {
            push(&mut pb, &poly[0]);
        }
        pb.close();
    }
    pb.finish()
}

fn push(pb: &mut PathBuilder, v: &V) {
    let f = |p: P| (p.0 as f32, p.1 as f32);
    let (x, y) = f(v.p);
    match v.c {
        None => pb.line_to(x, y),
        Some((a, b)) => {
            let ((ax, ay), (bx, by)) = (f(a), f(b));
            pb.cubic_to(ax, ay, bx, by, x, y)
        }
    }
}

/// The segment `a`-`b` clipped to the box: its ends, and whether each is an original end.
fn clip_segment(mut a: P, mut b: P, keep: &Area) -> Option<(P, P, bool, bool)> {
    let (mut a_kept, mut b_kept) = (true, true);
    for plane in keep.planes() {
        match (inside(a, plane), inside(b, plane)) {
            (true, true) => {}
            (false, false) => return None,
            (false, true) => {
                a = cut(a, b, plane);
                a_kept = false;
            }
            (true, false) => {
                b = cut(a, b, plane);
                b_kept = false;
            }
        }
    }
    Some((a, b, a_kept, b_kept))
}

/// The path with everything farther than `reach` (plus a margin) from the canvas cut away;
/// a subpath cut in pieces becomes open pieces (see the module doc).
fn clip_stroke(subs: &[Sub], reach: f64, w: u32, h: u32) -> Option<Path> {
    let see = Area::around(w, h, SEE_MARGIN + reach);
    let keep = Area::around(w, h, SEE_MARGIN + reach + CLIP_MARGIN);
    let mut pb = PathBuilder::new();
    for sub in subs {
        let Some(first) = sub.pts.first() else {
            continue;
        };
        let mut pts = tame_curves(&sub.pts, &see, &keep);
        if sub.closed {
            pts.push(V {
                p: first.p,
                c: None,
            });
        }
        let mut pieces: Vec<Vec<V>> = Vec::new();
        let mut cur: Vec<V> = Vec::new();
        let mut broke = false;
        if keep.holds(&Area::of(&[first.p])) {
            cur.push(pts[0]);
        }
        for pair in pts.windows(2) {
            let (a, v) = (pair[0].p, pair[1]);
            if v.c.is_some() {
                cur.push(v); // a cubic inside the box; its start was kept
                continue;
            }
            match clip_segment(a, v.p, &keep) {
                None => {
                    broke = true;
                    pieces.push(std::mem::take(&mut cur));
                }
                Some((p, q, a_kept, b_kept)) => {
                    if !a_kept || cur.is_empty() {
                        if !a_kept {
                            broke = true;
                        }
                        pieces.push(std::mem::take(&mut cur));
                        cur.push(V { p, c: None });
                    }
                    cur.push(V { p: q, c: None });
                    if !b_kept {
                        broke = true;
                        pieces.push(std::mem::take(&mut cur));
                    }
                }
            }
        }
        pieces.push(cur);
        pieces.retain(|p| p.len() >= 2);
        if sub.closed && !broke {
            if let Some(p) = pieces.first_mut() {
                p.pop(); // the closing line is the close
                emit(&mut pb, p, true);
            }
            continue;
        }
        if sub.closed && pieces.len() > 1 {
            // The last piece runs into the first through the start point: join them there.
            let starts = pieces[0][0].p == first.p;
            let ends = pieces.last().and_then(|p| p.last()).map(|v| v.p) == Some(first.p);
            if starts && ends {
                let head = pieces.remove(0);
                if let Some(tail) = pieces.last_mut() {
                    tail.extend_from_slice(&head[1..]);
                }
            }
        }
        for p in &pieces {
            emit(&mut pb, p, false);
        }
    }
    pb.finish()
}

fn emit(pb: &mut PathBuilder, piece: &[V], close: bool) {
    let Some(first) = piece.first() else { return };
    pb.move_to(first.p.0 as f32, first.p.1 as f32);
    for v in &piece[1..] {
        push(pb, v);
    }
    if close {
        pb.close();
    }
}

#[cfg(test)]
mod tests {
    use crate::Context;

    fn data(x: &Context) -> Vec<u8> {
        x.pixmap().unwrap().data().to_vec()
    }

    fn both(f: impl Fn(&mut Context, f64)) -> (Vec<u8>, Vec<u8>) {
        // `f(x, k)` draws with the far geometry at distance k: a modest k (tiny-skia alone) and
        // a huge one (through the clip) must give the same pixels.
        let mut a = Context::with_size(64, 48);
        let mut b = Context::with_size(64, 48);
        f(&mut a, 500.0);
        f(&mut b, 1e30);
        (data(&a), data(&b))
    }

    #[test]
    fn a_huge_rect_fills_exactly_the_visible_part() {
        let (a, b) = both(|x, k| {
            x.set_fill_style("#3a7");
            x.fill_rect(0.0, 73.5, 30.5, -k); // the property test's first find
            x.rotate(0.3);
            x.fill_rect(10.25, -k, 7.5, 2.0 * k);
        });
        // The rotated rect's long edges get coverage 254 in one and 255 in the other here and
        // there (tiny-skia's supersampling of f32 edges), which Skia's blend, scaling the
        // colour by coverage + 1 >> 8, shows as one level: the coverage is what is compared.
        let worst = a.iter().zip(&b).map(|(p, q)| p.abs_diff(*q)).max().unwrap();
        assert!(worst <= 1, "worst {worst}");
        let alpha = |v: &[u8]| v.chunks(4).map(|p| p[3]).collect::<Vec<_>>();
        assert_eq!(alpha(&a), alpha(&b));
        assert!(a.iter().any(|&v| v != 0), "something was drawn");
    }

    /// `a + k * d`: a point far along a fixed ray, so the lines through it are the same
    /// lines for every k (up to f32 rounding of the far point).
    fn far(a: (f64, f64), d: (f64, f64), k: f64) -> (f64, f64) {
        (a.0 + k * d.0, a.1 + k * d.1)
    }

    /// At most a level of difference (f32 rounding of the far points), on few pixels.
    fn close(a: &[u8], b: &[u8]) {
        let diff: Vec<u8> = a.iter().zip(b).map(|(p, q)| p.abs_diff(*q)).collect();
        let worst = diff.iter().max().copied().unwrap_or(0);
        let n = diff.iter().filter(|&&d| d > 0).count();
        assert!(worst <= 1 && n <= 8, "worst {worst}, {n} channels differ");
        assert!(a.iter().any(|&v| v != 0), "something was drawn");
    }

    #[test]
    fn wedges_with_far_vertices_keep_their_winding() {
        for evenodd in [false, true] {
            let (a, b) = both(|x, k| {
                let p = (30.0, 20.0);
                for (d, e) in [((1.0, 0.2), (0.1, 1.0)), ((-0.3, 1.0), (1.0, 0.6))] {
                    x.move_to(p.0, p.1);
                    let (b, c) = (far(p, d, k), far(p, e, k));
                    x.line_to(b.0, b.1);
                    x.line_to(c.0, c.1);
                    x.close_path();
                }
                x.rect(40.0, 30.0, 10.0, 10.0);
                if evenodd {
                    x.fill_with(crate::canvas::FillRule::EvenOdd)
                } else {
                    x.fill()
                }
            });
            close(&a, &b);
        }
    }

    #[test]
    fn a_long_stroke_is_cut_where_it_cannot_be_seen() {
        for cap in ["butt", "round", "square"] {
            let (a, b) = both(|x, k| {
                x.set_line_width(6.0);
                x.set_line_cap(cap);
                let (p, q) = ((10.0, 10.0), (30.0, 25.0));
                let s = far(p, (-1.0, -0.3), k);
                let e = far(q, (1.0, 0.4), k);
                x.move_to(s.0, s.1);
                x.line_to(p.0, p.1);
                x.line_to(q.0, q.1);
                x.line_to(e.0, e.1);
                x.move_to(20.0, 30.0);
                x.line_to(20.0, 30.0 + k);
                x.stroke();
                x.set_line_width(0.5); // a hairline
                x.begin_path();
                x.move_to(-k, -k);
                x.line_to(k, k);
                x.stroke();
            });
            close(&a, &b);
        }
    }

    #[test]
    fn a_closed_stroke_keeps_its_join_at_the_start() {
        let (a, b) = both(|x, k| {
            x.set_line_width(8.0);
            let p = (30.0, 20.0); // a miter here, on the canvas
            let (q, r) = (far(p, (1.0, 0.05), k), far(p, (0.05, -1.0), k));
            x.move_to(p.0, p.1);
            x.line_to(q.0, q.1);
            x.line_to(r.0, r.1);
            x.close_path();
            x.stroke();
        });
        close(&a, &b);
    }

    #[test]
    fn huge_arcs_draw_their_visible_part() {
        // A circle of radius 1e15 whose edge passes through the canvas: its visible part is a
        // straight edge (to far below a pixel), so the fill is the half-plane x < 32.
        let mut x = Context::with_size(64, 48);
        x.arc(32.0 - 1e15, 24.0, 1e15, 0.0, 7.0, false);
        x.fill();
        let mut y = Context::with_size(64, 48);
        y.fill_rect(0.0, 0.0, 32.0, 48.0);
        assert_eq!(data(&x), data(&y));
    }

    /// What the guard hands tiny-skia for `x`'s current path stroked with its current state,
    /// as `Context::stroke` calls it.
    fn safe_stroke_len(x: &Context) -> usize {
        let ts = x.state.transform.to_skia();
        let device = x.path.builder.clone().finish().unwrap();
        let local = device.transform(ts.invert().unwrap()).unwrap();
        let stroke = x.state.to_stroke();
        let mut paint = tiny_skia::Paint::default();
        let shape = super::Shape::Stroke(&stroke);
        super::make_safe(&local, &shape, ts, &mut paint, 64, 48).map_or(0, |s| s.path().len())
    }

    #[test]
    fn a_stroke_under_a_huge_stretch_stays_small() {
        // The fuzzer's slow input, reduced: arcs stroked under skews of 1e6 to 3.3e16. Before
        // the cap on the stroker's resolution, the outline had millions of segments (6.5M for
        // the first, 1.7 s); the outline here is what the guard passes on to be filled.
        for (skew, (cx, cy, r)) in [
            (1e6, (30.0, 0.0, 10.0)),
            (1e8, (30.0, 0.0, 10.0)),
            (1e13, (30.0, 0.0, 10.0)),
            (3.3e16, (0.0, 0.0, 1.0)),
        ] {
            let mut x = Context::with_size(64, 48);
            x.transform(1.0, 0.0, skew, 1.0, 0.0, 0.0);
            x.arc(cx, cy, r, 0.0, 6.3, false);
            let n = safe_stroke_len(&x);
            assert!(n < 5_000, "skew {skew}: {n} segments");
        }
        // Where the cap applies and something shows, the pixels are exact: under scale(1e6, 1)
        // a circle of radius 20 shows its top and bottom as two bands 2 px high.
        let mut x = Context::with_size(64, 48);
        x.transform(1e6, 0.0, 0.0, 1.0, 0.0, 0.0);
        x.set_line_width(2.0);
        x.arc(30e-6, 24.0, 20.0, 0.0, 6.3, false);
        let ts = x.state.transform.to_skia();
        let local = x.path.builder.clone().finish().unwrap();
        let local = local.transform(ts.invert().unwrap()).unwrap();
        let capped = super::stroke_resolution(&local, &x.state.to_stroke(), ts);
        assert!(capped < 1e5, "the cap applies: {capped}");
        assert!(safe_stroke_len(&x) < 1_000);
        x.stroke();
        let mut y = Context::with_size(64, 48);
        y.fill_rect(0.0, 3.0, 64.0, 2.0);
        y.fill_rect(0.0, 43.0, 64.0, 2.0);
        assert_eq!(data(&x), data(&y));
    }

    #[test]
    fn device_points_past_f32_draw_nothing() {
        let mut x = Context::with_size(16, 16);
        x.scale(1e30, 1e30);
        x.fill_rect(-1e10, -1e10, 2e10, 2e10); // 1e40 in device space
        x.fill_rect(0.0, 0.0, 1e300, 1.0);
        x.begin_path();
        x.move_to(0.0, 0.0);
        x.line_to(1e10, 1e10);
        x.set_line_width(1e-31);
        x.stroke();
        assert!(data(&x).iter().all(|&v| v == 0));
        // In Chrome (Skia) these are rejected too; a finite 1e30 rect fills the canvas.
        x.reset_transform();
        x.fill_rect(-1e30, -1e30, 2e30, 2e30);
        assert!(x
            .pixmap()
            .unwrap()
            .pixels()
            .iter()
            .all(|p| p.alpha() == 255));
    }
}
