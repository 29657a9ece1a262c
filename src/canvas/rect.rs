//! `fillRect`, `clearRect` and `strokeRect`.
//!
//! `fillRect` takes one of three paths:
//!
//! - the fast path: when the rectangle lands on whole pixels (integer coordinates under an
//!   integer translation), the colour is opaque, `globalAlpha` is 1 and the operation is
//!   `source-over` or `copy`, every covered pixel simply becomes the colour (and, for `copy`,
//!   every other pixel becomes transparent), written straight into the pixel buffer;
//! - Skia's own path: a `source-over` fill under a scale/translate transform without a clip,
//!   shadow or filter gets `SkScan::AntiFillRect`'s edge coverage and Skia's legacy blend
//!   (`legacy_blend.rs`), byte for byte what Chrome draws
//!   (tests/canvas/legacy_blend_node.rs); any other transform fills the rect as a path with the same
//!   blend, as Skia does;
//! - the general path (tiny-skia's rasteriser and blend, [`Context::fill_rect_general`]) for
//!   everything else: other composite operations, a clip.
//!
//! On whole opaque rects (and with `copy`) the fast path is bit-identical to the general path;
//! translucent or fractional `source-over` rects differ from it by a few levels, where
//! tiny-skia rounds and Skia truncates (tests/canvas/rects.rs). The paths are measured
//! against each other in `benches/fill_rect.rs`. `clearRect` clears only inside the clip, as
//! the spec says.

use super::composite::Shape;
use super::{finite, guard, legacy_blend, CompositeOp, Context};
use tiny_skia::{FillRule, PathBuilder, Rect};

impl Context {
    /// `x.fillRect(x, y, w, h)`. Negative sizes extend left/up; a zero size or a non-finite
    /// argument draws nothing (the spec's early return). A rect whose corners overflow f32
    /// (`fillRect(0,0,1e300,9)`) draws nothing either, as in Chrome, where Skia rejects the
    /// non-finite `SkRect`; a huge finite one (1e30) fills the part on the canvas.
    pub fn fill_rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        if !finite(&[x, y, w, h]) || w == 0.0 || h == 0.0 {
            return;
        }
        if ![x, y, x + w, y + h].into_iter().all(guard::fits_f32) {
            return;
        }
        if self.fill_rect_fast(x, y, w, h) || self.fill_rect_legacy(x, y, w, h) {
            return;
        }
        // Any other transform: Skia fills the rect as a path.
        let Some(path) = rect_path(x, y, w, h) else {
            return;
        };
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return;
        }
        let color = self.state.fill.color();
        let shape = Shape::Fill(FillRule::Winding);
        self.paint_shape_solid(&path, shape, color, ts.to_skia());
    }

    /// `fillRect` through the general path only (tiny-skia's rasteriser and blend), for tests
    /// and benches.
    pub fn fill_rect_general(&mut self, x: f64, y: f64, w: f64, h: f64) {
        if !finite(&[x, y, w, h]) || w == 0.0 || h == 0.0 {
            return;
        }
        let Some(path) = rect_path(x, y, w, h) else {
            return;
        };
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return;
        }
        let color = self.state.fill.color();
        self.paint_shape(&path, Shape::Fill(FillRule::Winding), color, ts.to_skia());
    }

    /// Skia's own rect fill for a solid colour `source-over` under a scale/translate transform
    /// without a clip: `SkScan::AntiFillRect` coverage and the legacy blend
    /// ([`legacy_blend`](super::legacy_blend)). Returns false when it does not apply.
    fn fill_rect_legacy(&mut self, x: f64, y: f64, w: f64, h: f64) -> bool {
        let st = &self.state;
        let m = st.transform;
        if st.composite != CompositeOp::SourceOver || st.clip.is_some() || self.effects_active() {
            return false; // a shadow or filter goes through effects.rs
        }
        if m.b != 0.0 || m.c != 0.0 || !m.is_invertible() {
            return false;
        }
        let src = legacy_blend::paint_color(st.fill.color(), st.global_alpha);
        // Skia maps the f32 rect with the f32 matrix.
        let (sx, sy, tx, ty) = (m.a as f32, m.d as f32, m.e as f32, m.f as f32);
        let (l, t) = (x as f32, y as f32);
        let (r, b) = (l + w as f32, t + h as f32);
        let (x0, x1) = (l * sx + tx, r * sx + tx);
        let (y0, y1) = (t * sy + ty, b * sy + ty);
        if ![x0, x1, y0, y1].iter().all(|v| v.is_finite()) {
            return false; // the general path rejects it in device space
        }
        let Some(p) = self.pixmap.as_mut() else {
            return true;
        };
        let (cw, ch) = (p.width() as f32, p.height() as f32);
        let (l, r) = (x0.min(x1).max(0.0), x0.max(x1).min(cw));
        let (t, b) = (y0.min(y1).max(0.0), y0.max(y1).min(ch));
        if !(l < r && t < b) {
            return true;
        }
        let width = p.width() as usize;
        let mut target = legacy_blend::Target {
            data: p.data_mut(),
            width,
        };
        let d8 = legacy_blend::to_dot8;
        legacy_blend::fill_rect_dot8(&mut target, d8(l), d8(t), d8(r), d8(b), src);
        true
    }

    /// The fast path; returns false when it does not apply.
    fn fill_rect_fast(&mut self, x: f64, y: f64, w: f64, h: f64) -> bool {
        let st = &self.state;
        let color = st.fill.color();
        let op = st.composite;
        let op_ok = matches!(op, CompositeOp::SourceOver | CompositeOp::Copy)
            && color.a == 255
            && st.global_alpha == 1.0
            && !self.effects_active(); // a shadow or filter goes through effects.rs
        if !op_ok || !st.transform.is_integer_translate() || st.clip.is_some() {
            return false;
        }
        let (x0, y0) = (x.min(x + w) + st.transform.e, y.min(y + h) + st.transform.f);
        let (x1, y1) = (x0 + w.abs(), y0 + h.abs());
        if ![x0, y0, x1, y1].into_iter().all(guard::fits_f32) {
            return false; // the general path rejects it in device space
        }
        if x0.fract() != 0.0 || y0.fract() != 0.0 || x1.fract() != 0.0 || y1.fract() != 0.0 {
            return false;
        }
        let (cw, ch) = (self.canvas_width() as f64, self.canvas_height() as f64);
        let (x0, y0, x1, y1) = (x0.max(0.0), y0.max(0.0), x1.min(cw), y1.min(ch));
        let Some(p) = self.pixmap.as_mut() else {
            return true;
        };
        if op == CompositeOp::Copy {
            p.fill(tiny_skia::Color::TRANSPARENT);
        }
        if x0 >= x1 || y0 >= y1 {
            return true;
        }
        let px = color.premultiply();
        let stride = p.width() as usize;
        let pixels = p.pixels_mut();
        for row in y0 as usize..y1 as usize {
            pixels[row * stride + x0 as usize..row * stride + x1 as usize].fill(px);
        }
        true
    }

    /// `x.clearRect(x, y, w, h)`: makes the pixels transparent, under the current transform,
    /// ignoring `globalAlpha` and the composite operation. Not antialiased, as in Chromium (its
    /// clear paint is a default `PaintFlags` with the clear blend mode): a pixel whose centre
    /// is inside is cleared whole, any other is kept whole; only the clip's edge is soft.
    pub fn clear_rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        if !finite(&[x, y, w, h]) || w == 0.0 || h == 0.0 {
            return;
        }
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return;
        }
        let Some(path) = rect_path(x, y, w, h) else {
            return;
        };
        let Some(p) = self.pixmap.as_mut() else {
            return;
        };
        let mask = self.state.clip.as_ref().map(|c| c.mask());
        let mut paint = tiny_skia::Paint::default();
        paint.set_color(tiny_skia::Color::BLACK);
        paint.blend_mode = tiny_skia::BlendMode::DestinationOut;
        paint.anti_alias = false; // Chromium's clear paint: see above
        let shape = Shape::Fill(FillRule::Winding);
        let (w, h) = (p.width(), p.height());
        let Some(safe) = guard::make_safe(&path, &shape, ts.to_skia(), &mut paint, w, h) else {
            return;
        };
        p.fill_path(
            safe.path(),
            &paint,
            FillRule::Winding,
            safe.transform(),
            mask,
        );
    }

    /// `x.strokeRect(x, y, w, h)` with the current line style, under the current transform.
    /// As the spec says, a rect with one zero side strokes as a single open line from `(x, y)`
    /// to `(x+w, y+h)` (so it gets the line caps); with both zero, nothing. Non-finite
    /// arguments: ignored.
    pub fn stroke_rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        if !finite(&[x, y, w, h]) || (w == 0.0 && h == 0.0) {
            return;
        }
        let ts = self.state.transform;
        if !ts.is_invertible() {
            return;
        }
        let mut pb = PathBuilder::new();
        pb.move_to(x as f32, y as f32);
        if w == 0.0 || h == 0.0 {
            pb.line_to((x + w) as f32, (y + h) as f32);
        } else {
            pb.line_to((x + w) as f32, y as f32);
            pb.line_to((x + w) as f32, (y + h) as f32);
            pb.line_to(x as f32, (y + h) as f32);
            pb.close();
        }
        let Some(path) = pb.finish() else { return };
        self.stroke_local(&path, ts.to_skia());
    }
}

/// A rectangle path with its corners normalised (negative sizes allowed).
fn rect_path(x: f64, y: f64, w: f64, h: f64) -> Option<tiny_skia::Path> {
    let (l, r) = (x.min(x + w), x.max(x + w));
    let (t, b) = (y.min(y + h), y.max(y + h));
    let rect = Rect::from_ltrb(l as f32, t as f32, r as f32, b as f32)?;
    Some(PathBuilder::from_rect(rect))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn px(x: &Context, i: u32, j: u32) -> [u8; 4] {
        let p = x.pixmap().unwrap().pixel(i, j).unwrap();
        [p.red(), p.green(), p.blue(), p.alpha()]
    }

    #[test]
    fn fast_path_matches_general_path() {
        for (x0, y0, w, h) in [
            (10.0, 20.0, 30.0, 40.0),
            (50.0, 50.0, -20.0, -10.0),
            (-5.0, -5.0, 20.0, 20.0),
            (1900.0, 1070.0, 100.0, 100.0),
        ] {
            let mut a = Context::new();
            let mut b = Context::new();
            for c in [&mut a, &mut b] {
                c.set_fill_style("#3a7");
                c.translate(3.0, 4.0);
            }
            a.fill_rect(x0, y0, w, h);
            b.fill_rect_general(x0, y0, w, h);
            assert_eq!(
                a.pixmap().unwrap().data(),
                b.pixmap().unwrap().data(),
                "{x0},{y0},{w},{h}"
            );
        }
    }

    #[test]
    fn fill_rect_exact_pixels() {
        let mut x = Context::with_size(8, 8);
        x.set_fill_style("red");
        x.fill_rect(2.0, 2.0, 3.0, 1.0);
        assert_eq!(px(&x, 2, 2), [255, 0, 0, 255]);
        assert_eq!(px(&x, 4, 2), [255, 0, 0, 255]);
        assert_eq!(px(&x, 5, 2), [0, 0, 0, 0]);
        assert_eq!(px(&x, 2, 3), [0, 0, 0, 0]);
        x.clear_rect(3.0, 0.0, 1.0, 8.0);
        assert_eq!(px(&x, 3, 2), [0, 0, 0, 0]);
        assert_eq!(px(&x, 2, 2), [255, 0, 0, 255]);
    }

    #[test]
    fn fractional_height_gives_partial_coverage() {
        // The photon dweet's idiom: a 1-pixel rect of height v is a grey level v.
        let mut x = Context::with_size(4, 4);
        x.fill_rect(1.0, 1.0, 1.0, 0.5);
        let a = px(&x, 1, 1)[3];
        assert!((a as i32 - 128).abs() <= 2, "alpha {a}");
    }

    #[test]
    fn non_finite_is_a_no_op() {
        let mut x = Context::with_size(4, 4);
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            x.fill_rect(v, 0.0, 2.0, 2.0);
            x.fill_rect(0.0, 0.0, v, 2.0);
            x.stroke_rect(0.0, v, 2.0, 2.0);
            x.clear_rect(0.0, 0.0, 2.0, v);
        }
        assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    }
}
