//! Shadows: `shadowColor`, `shadowBlur`, `shadowOffsetX`, `shadowOffsetY`, and compositing the
//! blurred shadow of a shape before the shape itself.
//!
//! As the HTML spec says, a shadow is drawn when `shadowColor`'s alpha is not zero and the blur
//! or an offset is not zero. The shape's alpha (its paint's colour alpha times `globalAlpha`,
//! as drawn) is offset, blurred with a Gaussian of sigma `shadowBlur / 2` ([`super::blur`]),
//! tinted with `shadowColor`, and composited with the current composite operation; then the
//! shape is composited on its own. The offset and blur are in device pixels: the current
//! transform does not touch them.
//!
//! Compositing the two as two passes is the spec's model and `@napi-rs/canvas`'s (measured:
//! with `lighter`, a red rect over its own blue shadow gives magenta). Chrome merges shadow and
//! shape into one image before compositing for the modes that do not clear outside the shape,
//! so with `lighter` and friends it differs where a shape overlaps its own shadow (a named
//! difference; `source-over`, the corpus's mode, gives the same pixels either way).
//!
//! Skia blurs a shadow two ways (`SkBlurMaskFilterImpl`), and so does this: a single
//! axis-aligned rect at least `6 sigma + 3` px wide and tall goes through its nine-patch, whose
//! analytic `BlurRect` rounds the rect's edges to whole pixels and integrates three boxes
//! `shadowBlur` wide (`shadow_rect.rs`, [`Shadow::rect_kernel`]); everything else (paths,
//! strokes, text, images, smaller rects) has its anti-aliased coverage mask blurred by
//! `SkMaskBlurFilter`, three boxes of the SVG window for sigma ([`Shadow::kernel`]). Sigma is
//! capped at 128, as Skia caps it. A named difference: for an odd `ceil(6 sigma)` Skia's
//! nine-patch sometimes moves both edges of a fractional rect half a pixel inwards (measured,
//! cause not found); this rounds them only.
//!
//! The blur touches only the shape's box plus the blur's reach, clipped to what can land on the
//! canvas, so a small shadowed rect costs a small blur whatever the canvas size.

use super::blur::Kernel;
use super::state::IntoPaint;
use super::{Context, Paint};
use crate::color::Color;
use tiny_skia::{Pixmap, PremultipliedColorU8};

/// Skia caps a blur mask filter's sigma at 128 (`shadowBlur` 256).
const MAX_SHADOW_SIGMA: f64 = 128.0;

/// The shadow state, saved and restored with the rest of the drawing state.
#[derive(Debug, Clone, PartialEq)]
pub struct Shadow {
    /// `shadowColor`. Default: transparent black.
    pub color: Color,
    /// `shadowBlur`, finite and non-negative. Default: 0.
    pub blur: f64,
    /// `shadowOffsetX`, finite. Default: 0.
    pub offset_x: f64,
    /// `shadowOffsetY`, finite. Default: 0.
    pub offset_y: f64,
}

impl Default for Shadow {
    fn default() -> Self {
        Shadow {
            color: Color::TRANSPARENT,
            blur: 0.0,
            offset_x: 0.0,
            offset_y: 0.0,
        }
    }
}

impl Shadow {
    /// True when drawing casts a shadow: a visible colour and a blur or an offset.
    pub fn is_visible(&self) -> bool {
        self.color.a != 0 && (self.blur != 0.0 || self.offset_x != 0.0 || self.offset_y != 0.0)
    }

    /// The sigma Skia blurs a shadow with: `shadowBlur / 2`, at most 128 (Skia's
    /// `computeXformedSigma` cap for a blur mask filter).
    pub fn sigma(&self) -> f64 {
        (self.blur / 2.0).min(MAX_SHADOW_SIGMA)
    }

    /// The blur kernel of a shadow cast by a path (or a rect too small for Skia's nine-patch),
    /// or `None` for a sharp shadow: Skia rasterises the shape's coverage mask and blurs it with
    /// `SkMaskBlurFilter`, three boxes of the SVG window for sigma from sigma 2 on, a sampled
    /// Gaussian below (`Kernel::new`). Measured through `@napi-rs/canvas` on arcs and small
    /// rects: within a level or two of Skia's pixels.
    pub fn kernel(&self) -> Option<Kernel> {
        Kernel::new(self.sigma())
    }

    /// The kernel of the shadow of a rect drawn through Skia's nine-patch (see
    /// `shadow_rect.rs`): Skia's analytic `BlurRect` integrates three boxes `2 * sigma` =
    /// `shadowBlur` wide, which three boxes of that window, rounded, give within one level
    /// (measured: the edge of a 1000 px rect's shadow at `shadowBlur` 1..40, at most 2 levels
    /// from 4 on).
    pub fn rect_kernel(&self) -> Option<Kernel> {
        let sigma = self.sigma();
        if sigma < 2.0 {
            return Kernel::new(sigma);
        }
        Some(Kernel::boxes((2.0 * sigma + 0.5).floor() as usize))
    }

    /// How far, in pixels, the blur spreads the shadow past the shape.
    pub fn reach(&self) -> i64 {
        let r = |k: Option<Kernel>| k.map_or(0, |k| k.reach() as i64);
        r(self.kernel()).max(r(self.rect_kernel()))
    }
}

impl Context {
    /// The shadow state.
    pub fn shadow(&self) -> &Shadow {
        &self.state.shadow
    }

    /// `x.shadowColor = v`: a CSS colour (or an `R()` colour); an invalid one is ignored.
    pub fn set_shadow_color(&mut self, v: impl IntoPaint) {
        if let Some(Paint::Solid(c)) = v.into_paint() {
            self.state.shadow.color = c;
        }
    }

    /// `x.shadowBlur = b`. Negative, NaN and infinite values are ignored, as the spec says.
    pub fn set_shadow_blur(&mut self, b: f64) {
        if b >= 0.0 && b.is_finite() {
            self.state.shadow.blur = b;
        }
    }

    /// `x.shadowOffsetX = v`. NaN and infinite values are ignored.
    pub fn set_shadow_offset_x(&mut self, v: f64) {
        if v.is_finite() {
            self.state.shadow.offset_x = v;
        }
    }

    /// `x.shadowOffsetY = v`. NaN and infinite values are ignored.
    pub fn set_shadow_offset_y(&mut self, v: f64) {
        if v.is_finite() {
            self.state.shadow.offset_y = v;
        }
    }

    /// Blurs the alpha `mask` (device box `region`, already offset) and composites it, tinted
    /// with the shadow colour, with the current composite operation, inside `clip` (see
    /// [`composite_layer`](Self::composite_layer)).
    pub(super) fn composite_shadow(
        &mut self,
        mut mask: Vec<u8>,
        region: super::effects::Box,
        clip: Option<&tiny_skia::Mask>,
    ) {
        let (w, h) = (region.width(), region.height());
        let shadow = &self.state.shadow;
        if let Some(k) = shadow.kernel() {
            super::blur::blur(&mut mask, w, h, 1, &k);
        }
        let Some(canvas) = self.canvas_box() else {
            return;
        };
        let Some(out) = region.intersect(&canvas) else {
            if self.state.composite.clears_outside() {
                self.clear_all();
            }
            return;
        };
        let Some(mut layer) = Pixmap::new(out.width() as u32, out.height() as u32) else {
            return;
        };
        let c = shadow.color.premultiply();
        let tint = |v: u8, m: u8| ((v as u32 * m as u32 + 127) / 255) as u8;
        let lw = out.width();
        for (j, row) in layer.pixels_mut().chunks_exact_mut(lw).enumerate() {
            let my = (out.y0 - region.y0) as usize + j;
            let from = my * w + (out.x0 - region.x0) as usize;
            for (px, &m) in row.iter_mut().zip(&mask[from..from + lw]) {
                if m != 0 {
                    *px = PremultipliedColorU8::from_rgba(
                        tint(c.red(), m),
                        tint(c.green(), m),
                        tint(c.blue(), m),
                        tint(c.alpha(), m),
                    )
                    .unwrap_or(PremultipliedColorU8::TRANSPARENT);
                }
            }
        }
        self.composite_layer(&layer, out.x0 as u32, out.y0 as u32, clip);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alpha(x: &Context, i: u32, j: u32) -> u8 {
        x.pixmap().unwrap().pixel(i, j).unwrap().alpha()
    }

    fn rgba(x: &Context, i: u32, j: u32) -> [u8; 4] {
        let p = x.pixmap().unwrap().pixel(i, j).unwrap();
        [p.red(), p.green(), p.blue(), p.alpha()]
    }

    #[test]
    fn offset_is_in_device_space_under_a_rotation() {
        let mut x = Context::with_size(200, 200);
        x.set_shadow_color("#00f");
        x.set_shadow_offset_x(60.0);
        x.set_shadow_offset_y(-30.0);
        x.set_fill_style("#f00");
        // A 20x20 square centred on (50, 100), rotated 90 degrees about its centre: the same
        // square in device space, so its shadow is the square moved by (60, -30).
        x.translate(50.0, 100.0);
        x.rotate(std::f64::consts::FRAC_PI_2);
        x.fill_rect(-10.0, -10.0, 20.0, 20.0);
        assert_eq!(rgba(&x, 50, 100), [255, 0, 0, 255]);
        assert_eq!(rgba(&x, 110, 70), [0, 0, 255, 255]);
        assert_eq!(rgba(&x, 101, 61), [0, 0, 255, 255]);
        assert_eq!(rgba(&x, 118, 78), [0, 0, 255, 255]);
        assert_eq!(alpha(&x, 121, 70), 0);
        assert_eq!(alpha(&x, 110, 81), 0);
        // Not where a transformed offset would put it.
        assert_eq!(alpha(&x, 80, 160), 0);
    }

    #[test]
    fn transparent_colour_or_no_offset_and_blur_casts_nothing() {
        let mut a = Context::with_size(60, 60);
        a.set_shadow_offset_x(20.0);
        a.set_shadow_blur(6.0);
        a.fill_rect(10.0, 10.0, 10.0, 10.0); // default shadowColor: transparent black
        a.set_shadow_color("rgba(255,0,0,0)");
        a.begin_path();
        a.rect(10.0, 30.0, 10.0, 10.0);
        a.fill();
        let mut b = Context::with_size(60, 60);
        b.fill_rect(10.0, 10.0, 10.0, 10.0);
        b.begin_path();
        b.rect(10.0, 30.0, 10.0, 10.0);
        b.fill();
        assert_eq!(a.pixmap().unwrap().data(), b.pixmap().unwrap().data());
        let mut c = Context::with_size(60, 60);
        c.set_shadow_color("#f00");
        c.fill_rect(10.0, 10.0, 10.0, 10.0); // no blur, no offset
        assert_eq!(alpha(&c, 25, 15), 0);
        assert!(!c.shadow().is_visible());
    }

    #[test]
    fn blurred_shadow_spreads_and_keeps_its_ink() {
        let mut x = Context::with_size(200, 100);
        x.set_shadow_color("#000");
        x.set_shadow_blur(20.0); // sigma 10
        x.set_shadow_offset_x(100.0);
        x.fill_rect(20.0, 20.0, 60.0, 60.0);
        let ink: u64 = (100..200)
            .flat_map(|i| (0..100).map(move |j| (i, j)))
            .map(|(i, j)| alpha(&x, i, j) as u64)
            .sum();
        let square = 60.0 * 60.0 * 255.0;
        // Past 3 sigma from the square nothing is left, inside it the blur is partial.
        assert!((ink as f64 - square).abs() / square < 0.01, "ink {ink}");
        assert!(alpha(&x, 180, 50) > 0 && alpha(&x, 180, 50) < 128);
        let centre = alpha(&x, 150, 50);
        assert!(centre > 240, "centre {centre}");
        // The edge sits at half the alpha, as a Gaussian's does.
        let edge = alpha(&x, 120, 50) as i32;
        assert!((edge - 128).abs() < 12, "edge {edge}");
    }

    #[test]
    fn shadow_edge_matches_skia() {
        // Alpha across the left edge of the shadow of fillRect(100, 0, 200, 400), offset 500,
        // row 200 of a 1000x400 canvas, x = 595..=605, as @napi-rs/canvas (Skia) draws it.
        let skia: [(f64, [u8; 11]); 2] = [
            (
                40.0,
                [107, 111, 116, 121, 126, 130, 135, 140, 145, 149, 154],
            ),
            (10.0, [50, 65, 82, 100, 118, 138, 156, 174, 191, 206, 219]),
        ];
        for (blur, want) in skia {
            let mut x = Context::with_size(1000, 400);
            x.set_shadow_color("#000");
            x.set_shadow_blur(blur);
            x.set_shadow_offset_x(500.0);
            x.fill_rect(100.0, 0.0, 200.0, 400.0);
            for (i, w) in want.iter().enumerate() {
                let got = alpha(&x, 595 + i as u32, 200);
                assert!(
                    (got as i32 - *w as i32).abs() <= 2,
                    "blur {blur} x {}: {got} vs {w}",
                    595 + i
                );
            }
        }
    }

    #[test]
    fn setters_ignore_invalid_values() {
        let mut x = Context::with_size(10, 10);
        x.set_shadow_blur(4.0);
        x.set_shadow_blur(-1.0);
        x.set_shadow_blur(f64::INFINITY);
        x.set_shadow_offset_x(3.0);
        x.set_shadow_offset_x(f64::NAN);
        x.set_shadow_offset_y(f64::NEG_INFINITY);
        x.set_shadow_color("#0af");
        x.set_shadow_color("bogus");
        x.save();
        x.set_shadow_blur(9.0);
        x.restore();
        let s = x.shadow();
        assert_eq!(
            (s.blur, s.offset_x, s.offset_y, s.color),
            (4.0, 3.0, 0.0, Color::rgba8(0, 0xaa, 0xff, 255))
        );
        x.set_canvas_width(10.0);
        assert_eq!(x.shadow(), &Shadow::default());
    }
}
