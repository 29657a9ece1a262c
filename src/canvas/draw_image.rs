//! `drawImage` with the canvas itself as the image: the feedback effects of dweets
//! (`x.drawImage(c, -9, -9, 1938, 1098)` zooms the last frame in a little, every frame).
//!
//! The image is a snapshot of the canvas taken at the call, as in the browser, so drawing the
//! canvas onto itself reads the pixels as they were before the call. The image is drawn as a
//! rectangle filled with an image shader: under the current transform, with `globalAlpha` as
//! the shader's opacity and the current composite operation (the modes that clear outside
//! included), sampled bilinearly unless `imageSmoothingEnabled` is false.
//!
//! As in Chrome (`BaseRenderingContext2D::drawImage`):
//! - both rectangles are normalised (a negative width moves the origin; it does not mirror);
//! - a source rectangle reaching outside the canvas is clipped to it, and the destination
//!   rectangle shrunk in the same proportion;
//! - sampling never reads outside the source rectangle (Skia's strict constraint): the
//!   snapshot is the source rectangle's pixels, rounded out to whole pixels, clamped at its
//!   edges. For a source rectangle with fractional edges this reads the partly covered edge
//!   pixels, where Skia stops half a pixel inside: a named departure on an edge case;
//! - edges are anti-aliased only when the transform rotates or skews, or the destination is
//!   less than a pixel wide or high; an axis-aligned image covers the pixels whose centres it
//!   covers.
//!
//! The common feedback case, the whole canvas scaled `source-over` with no clip or effect, is
//! Skia's legacy bitmap shader instead, sample for sample ([`super::legacy_image`]).

use super::composite::Shape;
use super::legacy_image;
use super::{finite, CompositeOp, Context};
use tiny_skia::{FillRule, FilterQuality, IntRect, PathBuilder, Pattern, Rect, SpreadMode};

/// A rectangle as `(left, top, width, height)` with non-negative sizes.
type XYWH = (f64, f64, f64, f64);

impl Context {
    /// `x.drawImage(c, dx, dy)`: draws the canvas at its own size with its top left at
    /// `(dx, dy)`. Non-finite arguments: ignored.
    pub fn draw_image(&mut self, dx: f64, dy: f64) {
        let (w, h) = (self.canvas_width() as f64, self.canvas_height() as f64);
        self.draw_image_sub(0.0, 0.0, w, h, dx, dy, w, h);
    }

    /// `x.drawImage(c, dx, dy, dw, dh)`: draws the whole canvas scaled into the rectangle.
    /// Non-finite arguments: ignored; a zero size draws nothing.
    pub fn draw_image_scaled(&mut self, dx: f64, dy: f64, dw: f64, dh: f64) {
        let (w, h) = (self.canvas_width() as f64, self.canvas_height() as f64);
        self.draw_image_sub(0.0, 0.0, w, h, dx, dy, dw, dh);
    }

    /// `x.drawImage(c, sx, sy, sw, sh, dx, dy, dw, dh)`: draws the source rectangle of the
    /// canvas into the destination rectangle.
    ///
    /// Non-finite arguments, a zero `sw` or `sh` (the spec's early return), a source rectangle
    /// entirely outside the canvas, an empty canvas or a transform that cannot be inverted:
    /// nothing is drawn.
    #[allow(clippy::too_many_arguments)]
    pub fn draw_image_sub(
        &mut self,
        sx: f64,
        sy: f64,
        sw: f64,
        sh: f64,
        dx: f64,
        dy: f64,
        dw: f64,
        dh: f64,
    ) {
        if !finite(&[sx, sy, sw, sh, dx, dy, dw, dh]) || sw == 0.0 || sh == 0.0 {
            return;
        }
        let ts = self.state.transform;
        let Some(p) = self.pixmap() else { return };
        if !ts.is_invertible() {
            return;
        }
        let (w, h) = (p.width() as f64, p.height() as f64);
        let src = normalize(sx, sy, sw, sh);
        let dst = normalize(dx, dy, dw, dh);
        let Some((src, dst)) = clip_to_image(src, dst, w, h) else {
            return;
        };
        if dst.2 == 0.0 || dst.3 == 0.0 {
            return;
        }
        if self.draw_image_legacy(src, dst, w, h) {
            return;
        }
        let Some(p) = self.pixmap() else { return };
        // The snapshot: the source pixels, rounded out to whole pixels.
        let (cx0, cy0) = (src.0.floor(), src.1.floor());
        let (cx1, cy1) = ((src.0 + src.2).ceil().min(w), (src.1 + src.3).ceil().min(h));
        let Some(crop) = IntRect::from_ltrb(cx0 as i32, cy0 as i32, cx1 as i32, cy1 as i32) else {
            return;
        };
        let Some(snapshot) = p.clone_rect(crop) else {
            return;
        };
        // Maps snapshot pixels to the destination rectangle, in the dweet's coordinates.
        let (kx, ky) = (dst.2 / src.2, dst.3 / src.3);
        let image_ts = tiny_skia::Transform::from_row(
            kx as f32,
            0.0,
            0.0,
            ky as f32,
            (dst.0 + (cx0 - src.0) * kx) as f32,
            (dst.1 + (cy0 - src.1) * ky) as f32,
        );
        let quality = if self.state.image_smoothing {
            FilterQuality::Bilinear
        } else {
            FilterQuality::Nearest
        };
        let Some(rect) = Rect::from_xywh(dst.0 as f32, dst.1 as f32, dst.2 as f32, dst.3 as f32)
        else {
            return;
        };
        let path = PathBuilder::from_rect(rect);
        let mut paint = tiny_skia::Paint::default();
        paint.shader = Pattern::new(
            snapshot.as_ref(),
            SpreadMode::Pad,
            quality,
            self.state.global_alpha as f32,
            image_ts,
        );
        paint.anti_alias = image_antialiased(&ts, dst);
        self.composite_paint(&path, Shape::Fill(FillRule::Winding), paint, ts.to_skia());
    }

    /// The whole canvas drawn `source-over`, bilinearly, under a scale (and a translation), with
    /// no clip, shadow or filter: Skia's legacy bitmap shader, as Chrome draws it
    /// ([`super::legacy_image`]). False when the case is another one (nothing drawn then).
    fn draw_image_legacy(&mut self, src: XYWH, dst: XYWH, w: f64, h: f64) -> bool {
        let st = &self.state;
        let m = st.transform;
        if st.composite != CompositeOp::SourceOver
            || st.clip.is_some()
            || self.effects_active()
            || !st.image_smoothing
            || m.b != 0.0
            || m.c != 0.0
            || src != (0.0, 0.0, w, h)
            || image_antialiased(&m, dst)
        {
            return false;
        }
        // Blink's rectangles in f32 (x, y, x + w, y + h), Skia's RectToRect and the CTM.
        let (l, t) = (dst.0 as f32, dst.1 as f32);
        let (r, b) = (l + dst.2 as f32, t + dst.3 as f32);
        let (kx, ky) = ((r - l) / w as f32, (b - t) / h as f32);
        let (a, d, e, f) = (m.a as f32, m.d as f32, m.e as f32, m.f as f32);
        let total = legacy_image::ScaleTranslate {
            sx: a * kx,
            sy: d * ky,
            tx: a * l + e,
            ty: d * t + f,
        };
        if total.sx == 1.0 && total.sy == 1.0 {
            return false; // a translation only: Skia may sample it otherwise
        }
        let (x0, x1) = (l * a + e, r * a + e);
        let (y0, y1) = (t * d + f, b * d + f);
        let all = [x0, x1, y0, y1, total.sx, total.sy, total.tx, total.ty];
        if !all.iter().all(|v| v.is_finite()) || total.sx == 0.0 || total.sy == 0.0 {
            return false;
        }
        let alpha = (255.0 * st.global_alpha).round().clamp(0.0, 255.0) as u8;
        let Some(p) = self.pixmap.as_mut() else {
            return true;
        };
        let round = |v: f32| (v + 0.5).floor();
        let (cw, ch) = (p.width() as f32, p.height() as f32);
        let (rl, rr) = (round(x0.min(x1)).max(0.0), round(x0.max(x1)).min(cw));
        let (rt, rb) = (round(y0.min(y1)).max(0.0), round(y0.max(y1)).min(ch));
        if !(rl < rr && rt < rb) || alpha == 0 {
            return true;
        }
        let image = p.clone();
        let rect = (rl as i32, rt as i32, rr as i32, rb as i32);
        legacy_image::draw(p, &image, total, rect, alpha);
        true
    }

    /// `x.imageSmoothingEnabled = on`: bilinear (true, the default) or nearest-neighbour
    /// sampling in `drawImage`. Saved and restored with the state.
    pub fn set_image_smoothing_enabled(&mut self, on: bool) {
        self.state.image_smoothing = on;
    }

    /// `x.imageSmoothingEnabled`.
    pub fn image_smoothing_enabled(&self) -> bool {
        self.state.image_smoothing
    }
}

/// A rectangle with its sizes made non-negative by moving its origin.
fn normalize(x: f64, y: f64, w: f64, h: f64) -> XYWH {
    (x.min(x + w), y.min(y + h), w.abs(), h.abs())
}

/// Clips the source rectangle to the image `0..w x 0..h` and maps the clipped rectangle into
/// the destination with the same scale and offset; `None` when nothing of the source is left.
fn clip_to_image(src: XYWH, dst: XYWH, w: f64, h: f64) -> Option<(XYWH, XYWH)> {
    let inside = src.0 >= 0.0 && src.1 >= 0.0 && src.0 + src.2 <= w && src.1 + src.3 <= h;
    if inside {
        return Some((src, dst));
    }
    let (kx, ky) = (dst.2 / src.2, dst.3 / src.3);
    let (ox, oy) = (dst.0 - src.0 * kx, dst.1 - src.1 * ky);
    let (l, t) = (src.0.max(0.0), src.1.max(0.0));
    let (r, b) = ((src.0 + src.2).min(w), (src.1 + src.3).min(h));
    if l >= r || t >= b {
        return None;
    }
    let src = (l, t, r - l, b - t);
    Some((src, (l * kx + ox, t * ky + oy, src.2 * kx, src.3 * ky)))
}

/// Chrome's rule for anti-aliasing an image's edges: on when the transform rotates or skews,
/// or when the destination is thinner than a device pixel.
fn image_antialiased(m: &super::state::Matrix, dst: XYWH) -> bool {
    let (ex, ey) = if m.b == 0.0 && m.c == 0.0 {
        (m.a, m.d)
    } else if m.a == 0.0 && m.d == 0.0 {
        (m.b, m.c)
    } else {
        return true;
    };
    dst.2 * ex.abs() < 1.0 || dst.3 * ey.abs() < 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn source_clipping_shrinks_the_destination_in_proportion() {
        // Half of the source lies left of the canvas: the left half of the destination goes.
        let (s, d) = clip_to_image(
            (-10.0, 0.0, 20.0, 10.0),
            (0.0, 0.0, 40.0, 20.0),
            100.0,
            100.0,
        )
        .unwrap();
        assert_eq!(s, (0.0, 0.0, 10.0, 10.0));
        assert_eq!(d, (20.0, 0.0, 20.0, 20.0));
        assert!(
            clip_to_image((200.0, 0.0, 5.0, 5.0), (0.0, 0.0, 5.0, 5.0), 100.0, 100.0).is_none()
        );
        assert_eq!(normalize(10.0, 10.0, -4.0, -2.0), (6.0, 8.0, 4.0, 2.0));
    }

    #[test]
    fn antialiasing_rule() {
        let mut m = super::super::state::Matrix::IDENTITY;
        assert!(!image_antialiased(&m, (0.5, 0.5, 10.0, 10.0)));
        assert!(image_antialiased(&m, (0.0, 0.0, 0.5, 10.0)));
        m.b = 0.1;
        assert!(image_antialiased(&m, (0.0, 0.0, 10.0, 10.0)));
    }
}
