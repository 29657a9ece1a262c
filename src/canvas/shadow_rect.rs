//! The fast path for the shadow of an axis-aligned rectangle (`fillRect`, or `rect()` then
//! `fill()`, under a transform that only scales and translates), in a solid colour.
//!
//! A rectangle's coverage is separable, `cov(x, y) = cx(x) * cy(y)` (each the overlap of the
//! pixel with the rectangle's extent on that axis, as Skia's analytic rect coverage is), and so
//! is the blur: the shadow is `blur(cx)(x) * blur(cy)(y)`. Two 1-D blurs replace a 2-D one, and
//! the shadow is composited as one tinted row scaled over each run of rows of equal weight, by
//! tiny-skia. Dweet 18044 draws 40 canvas-sized rects a frame with `shadowBlur` up to 149:
//! the 2-D path took 11 s a frame in a debug build. The result differs from the general path
//! by the 8-bit rounding of the row and column factors and tiny-skia's quarter-pixel edge
//! coverage against exact coverage: at most 2 levels, tested in `fast_rect_shadow_matches_the_general_path`.
//! Used for the modes that neither clear outside the source nor blend non-separably (the
//! others go through the general path).
//!
//! When Skia would draw the shadow through its nine-patch ([`nine_patch`]: the rect large
//! enough for the blur), the rect's edges are rounded to whole pixels first and the blur is
//! [`Shadow::rect_kernel`](super::Shadow::rect_kernel), as Skia's `BlurRect` does; otherwise
//! the exact coverage is blurred with the mask-blur kernel, as Skia blurs a small rect's mask.

use super::blend;
use super::composite::Shape;
use super::effects::Box;
use super::{CompositeOp, Context};
use tiny_skia::{
    FilterQuality, Mask, Path, PathSegment, Pixmap, PixmapPaint, PremultipliedColorU8, Transform,
};

impl Context {
    /// Composites the shadow of `path` when it is an axis-aligned rectangle under `ts` filled
    /// with a solid colour of alpha `alpha` (globalAlpha included), inside `clip`; false when
    /// the fast path does not apply (nothing drawn then).
    pub(super) fn rect_shadow_fast(
        &mut self,
        path: &Path,
        shape: &Shape<'_>,
        alpha: Option<f32>,
        ts: Transform,
        clip: Option<&Mask>,
    ) -> bool {
        let op = self.state.composite;
        let (Some(alpha), Shape::Fill(_)) = (alpha, shape) else {
            return false;
        };
        if op.clears_outside() || blend::is_non_separable(op) || ts.kx != 0.0 || ts.ky != 0.0 {
            return false;
        }
        let Some([l, t, r, b]) = axis_rect(path) else {
            return false;
        };
        let s = self.state.shadow.clone();
        let map = |x: f32, y: f32| {
            (
                ts.sx as f64 * x as f64 + ts.tx as f64 + s.offset_x,
                ts.sy as f64 * y as f64 + ts.ty as f64 + s.offset_y,
            )
        };
        let (p, q) = (map(l, t), map(r, b));
        let (l, r) = (p.0.min(q.0), p.0.max(q.0));
        let (t, b) = (p.1.min(q.1), p.1.max(q.1));
        if ![l, t, r, b].iter().all(|v| v.is_finite()) {
            return false;
        }
        // Skia's nine-patch rounds the rect's edges and blurs it analytically; otherwise its
        // coverage mask (exact, as Skia's rect coverage is) goes through the mask blur.
        let (kernel, [l, t, r, b]) = if nine_patch([l, t, r, b], s.sigma()) {
            let round = |v: f64| (v + 0.5).floor();
            (s.rect_kernel(), [round(l), round(t), round(r), round(b)])
        } else {
            (s.kernel(), [l, t, r, b])
        };
        let Some(canvas) = self.canvas_box() else {
            return true;
        };
        let reach = s.reach();
        let far = 1e9;
        let moved = Box {
            x0: l.floor().clamp(-far, far) as i64,
            y0: t.floor().clamp(-far, far) as i64,
            x1: r.ceil().clamp(-far, far) as i64,
            y1: b.ceil().clamp(-far, far) as i64,
        };
        if moved.x0 >= moved.x1 || moved.y0 >= moved.y1 {
            return true; // an empty rect casts nothing
        }
        let Some(out) = moved.grow(reach).intersect(&canvas) else {
            return true;
        };
        let buf = out.grow(reach);
        let bx = profile(buf.x0, buf.width(), l, r, kernel.as_ref());
        let by = profile(buf.y0, buf.height(), t, b, kernel.as_ref());
        let (ox, oy) = ((out.x0 - buf.x0) as usize, (out.y0 - buf.y0) as usize);
        let Some(mut row) = Pixmap::new(out.width() as u32, 1) else {
            return true;
        };
        let c = s.color.premultiply();
        let tint = |v: u8, m: u8| ((v as u32 * m as u32 + 127) / 255) as u8;
        for (px, &m) in row.pixels_mut().iter_mut().zip(&bx[ox..ox + out.width()]) {
            *px = PremultipliedColorU8::from_rgba(
                tint(c.red(), m),
                tint(c.green(), m),
                tint(c.blue(), m),
                tint(c.alpha(), m),
            )
            .unwrap_or(PremultipliedColorU8::TRANSPARENT);
        }
        let Some(pixmap) = self.pixmap.as_mut() else {
            return true;
        };
        let rows = &by[oy..oy + out.height()];
        if op == CompositeOp::SourceOver {
            source_over_rows(pixmap, &row, rows, &out, alpha, clip);
            return true;
        }
        let mut y = 0;
        while y < rows.len() {
            let v = rows[y];
            let run = rows[y..].iter().take_while(|&&w| w == v).count();
            if v != 0 {
                let pp = PixmapPaint {
                    opacity: v as f32 / 255.0 * alpha,
                    blend_mode: op.blend_mode(),
                    quality: FilterQuality::Nearest,
                };
                let at = Transform::from_row(
                    1.0,
                    0.0,
                    0.0,
                    run as f32,
                    out.x0 as f32,
                    (out.y0 + y as i64) as f32,
                );
                pixmap.draw_pixmap(0, 0, row.as_ref(), &pp, at, clip);
            }
            y += run;
        }
        true
    }
}

/// Blends the tinted `row` (the shadow's columns over `out`), scaled by each row's weight in
/// `rows` and by `alpha`, source-over into `out` of the canvas, inside `clip`: the per-pixel
/// sums of tiny-skia's `draw_pixmap` with an opacity, in integers (within a level of it), a
/// few times faster than a pattern-shaded `draw_pixmap` per row. Dweet 18044 (40 rects of
/// `shadowBlur` 49..149 a frame) spends its frame here.
fn source_over_rows(
    pixmap: &mut Pixmap,
    row: &Pixmap,
    rows: &[u8],
    out: &Box,
    alpha: f32,
    clip: Option<&Mask>,
) {
    let stride = pixmap.width() as usize;
    let (x0, w) = (out.x0 as usize, out.width());
    let a = (alpha.clamp(0.0, 1.0) * 255.0).round() as u32;
    let src = row.data();
    let mask = clip.map(|m| m.data());
    let dst = pixmap.data_mut();
    for (j, &v) in rows.iter().enumerate() {
        let weight = div255(v as u32 * a);
        if weight == 0 {
            continue;
        }
        let at = (out.y0 as usize + j) * stride + x0;
        let line = &mut dst[at * 4..(at + w) * 4];
        let cover = mask.map(|m| &m[at..at + w]);
        for (i, (d, s)) in line
            .chunks_exact_mut(4)
            .zip(src.chunks_exact(4))
            .enumerate()
        {
            let k = match cover {
                Some(m) => div255(weight * m[i] as u32),
                None => weight,
            };
            let sa = div255(s[3] as u32 * k);
            if sa == 0 {
                continue;
            }
            let inv = 255 - sa;
            let na = (sa + div255(d[3] as u32 * inv)).min(255);
            for c in 0..3 {
                let v = div255(s[c] as u32 * k) + div255(d[c] as u32 * inv);
                d[c] = v.min(na) as u8; // premultiplied: a channel never exceeds alpha
            }
            d[3] = na as u8;
        }
    }
}

/// `round(v / 255)` for `v <= 255 * 255`, without a division.
#[inline]
fn div255(v: u32) -> u32 {
    let v = v + 128;
    (v + (v >> 8)) >> 8
}

/// True when Skia draws the blurred shadow of the device rect `[l, t, r, b]` through its
/// nine-patch (`SkBlurMaskFilterImpl::filterRectsToNine` with `BlurRect`): a blur at all, the
/// rect within 32767 of the origin, and at least `2 * pad + 3` pixels (`pad = ceil(6 sigma) / 2`)
/// wide and tall once rounded out, so that a stretchable middle remains. Skia's own sums, in f32.
fn nine_patch([l, t, r, b]: [f64; 4], sigma: f64) -> bool {
    let sigma = sigma as f32;
    let profile = (6.0 * sigma).ceil() as i64;
    if profile <= 0 || super::blur::Kernel::new(sigma as f64).is_none() {
        return false;
    }
    let pad = (profile / 2) as f32;
    let [l, t, r, b] = [l as f32, t as f32, r as f32, b as f32];
    let far = 32767.0;
    if l < -far || t < -far || r > far || b > far || r - l > far || b - t > far {
        return false;
    }
    let round = |v: f32| (v + 0.5).floor() as i64;
    let fits = |lo: f32, hi: f32| {
        let dst = round(hi + pad) - round(lo - pad);
        let src = hi.ceil() as i64 - lo.floor() as i64;
        src - (dst - src + 3) >= 0
    };
    fits(l, r) && fits(t, b)
}

/// The blurred coverage of the extent `lo..hi` over the pixels `x0 .. x0 + n`.
fn profile(x0: i64, n: usize, lo: f64, hi: f64, k: Option<&super::blur::Kernel>) -> Vec<u8> {
    let mut line: Vec<u8> = (0..n)
        .map(|i| {
            let p = (x0 + i as i64) as f64;
            let cover = (hi.min(p + 1.0) - lo.max(p)).clamp(0.0, 1.0);
            (cover * 255.0).round() as u8
        })
        .collect();
    if let Some(k) = k {
        super::blur::blur_rows(&mut line, n, 1, 1, k);
    }
    line
}

/// The rectangle `[l, t, r, b]` when `path` is exactly one axis-aligned rectangle (closed or
/// not, its first corner repeated or not, a trailing `moveTo` allowed).
fn axis_rect(path: &Path) -> Option<[f32; 4]> {
    let mut pts = Vec::with_capacity(5);
    let mut moves = 0;
    for seg in path.segments() {
        match seg {
            PathSegment::MoveTo(p) => {
                moves += 1;
                if moves == 1 {
                    pts.push(p);
                }
            }
            PathSegment::LineTo(p) if moves == 1 => pts.push(p),
            PathSegment::Close => {}
            _ => return None,
        }
    }
    if pts.len() == 5 && pts[4] == pts[0] {
        pts.pop();
    }
    if pts.len() != 4 || moves > 2 {
        return None;
    }
    let b = path.bounds();
    let on_x = |x: f32| x == b.left() || x == b.right();
    let on_y = |y: f32| y == b.top() || y == b.bottom();
    // Every point is a corner and consecutive corners share exactly one of x and y.
    let corners = pts.iter().all(|p| on_x(p.x) && on_y(p.y))
        && (0..4).all(|i| {
            let (p, q) = (pts[i], pts[(i + 1) % 4]);
            (p.x == q.x) != (p.y == q.y)
        });
    corners.then(|| [b.left(), b.top(), b.right(), b.bottom()])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_rect_shadow_matches_the_general_path() {
        for (rect, blur, ox, oy, scale) in [
            ((20.3, 30.0, 60.0, 40.7), 20.0, 5.0, 70.0, 1.0),
            ((-50.0, -20.0, 400.0, 90.0), 99.0, 0.0, 0.0, 1.0),
            ((10.0, 10.0, 4.0, 3.0), 12.0, -4.5, 7.25, 2.5),
            ((100.0, 50.0, -40.0, -30.0), 160.0, 30.0, 0.0, 1.0),
        ] {
            let draw = |fast: bool| {
                let mut x = Context::with_size(300, 200);
                x.set_fill_style("rgba(255,0,0,0.5)");
                x.fill_rect(0.0, 0.0, 300.0, 20.0);
                x.set_shadow_color("#0af");
                x.set_shadow_blur(blur);
                x.set_shadow_offset_x(ox);
                x.set_shadow_offset_y(oy);
                x.scale(scale, scale);
                x.set_global_alpha(0.8);
                if fast {
                    x.fill_rect(rect.0, rect.1, rect.2, rect.3);
                } else {
                    // A path the fast path does not recognise: the rect as two triangles.
                    let (l, t, w, h) = rect;
                    x.begin_path();
                    x.move_to(l, t);
                    x.line_to(l + w, t);
                    x.line_to(l + w, t + h);
                    x.close_path();
                    x.move_to(l, t);
                    x.line_to(l + w, t + h);
                    x.line_to(l, t + h);
                    x.close_path();
                    x.fill();
                }
                x
            };
            let (a, b) = (draw(true), draw(false));
            let worst = a
                .pixmap()
                .unwrap()
                .data()
                .iter()
                .zip(b.pixmap().unwrap().data())
                .map(|(p, q)| (*p as i32 - *q as i32).abs())
                .max()
                .unwrap();
            assert!(worst <= 2, "{rect:?} blur {blur}: {worst} levels apart");
            assert!(a.pixmap().unwrap().pixels().iter().any(|p| p.blue() > 0));
        }
    }

    #[test]
    fn nine_patch_rects_round_their_edges_as_skia() {
        // Skia (measured through @napi-rs/canvas): the shadow of a rect wide enough for its
        // nine-patch has its edges at whole pixels, rounded (shadowBlur 10: left edge 100.3
        // casts the shadow of 100, 100.7 that of 101); a path keeps the fraction.
        let shadow = |l: f64, rect: bool| {
            let mut x = Context::with_size(1000, 100);
            x.set_shadow_color("#000");
            x.set_shadow_blur(10.0);
            x.set_shadow_offset_x(500.0);
            if rect {
                x.fill_rect(l, -100.0, 200.0, 300.0);
            } else {
                x.move_to(l, -100.0);
                x.line_to(l + 200.0, -100.0);
                x.line_to(l + 200.0, 200.0);
                x.line_to(l, 200.0);
                x.line_to(l, -100.0);
                x.line_to(l + 1.0, 0.0); // not a rect any more, the same coverage
                x.fill();
            }
            let p = x.pixmap().unwrap();
            (560..840)
                .map(|i| p.pixel(i, 50).unwrap().alpha())
                .collect::<Vec<u8>>()
        };
        assert_eq!(shadow(100.3, true), shadow(100.0, true));
        assert_eq!(shadow(100.7, true), shadow(101.0, true));
        assert_ne!(shadow(100.3, true), shadow(100.3, false));
        // Too small for the nine-patch (sigma 5 needs 2 * 15 + 3 px): no rounding.
        assert!(!nine_patch([100.3, 0.0, 130.0, 300.0], 5.0));
        assert!(nine_patch([100.3, 0.0, 133.5, 300.0], 5.0));
    }

    #[test]
    fn recognises_rects_only() {
        let mut pb = tiny_skia::PathBuilder::new();
        pb.push_rect(tiny_skia::Rect::from_xywh(1.0, 2.0, 3.0, 4.0).unwrap());
        assert_eq!(axis_rect(&pb.finish().unwrap()), Some([1.0, 2.0, 4.0, 6.0]));
        let mut pb = tiny_skia::PathBuilder::new();
        pb.move_to(0.0, 0.0);
        pb.line_to(4.0, 0.0);
        pb.line_to(0.0, 4.0);
        pb.line_to(4.0, 4.0);
        pb.close();
        assert_eq!(axis_rect(&pb.finish().unwrap()), None); // a bow tie
    }
}
