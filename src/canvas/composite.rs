//! Painting a shape onto the canvas with the current paint, `globalAlpha` and
//! `globalCompositeOperation`.
//!
//! Canvas composites the shape as a whole image over the whole canvas: the source is the shape
//! drawn alone on a transparent layer. For most operations a transparent source leaves the
//! destination as it is, so tiny-skia can blend the shape directly. For `source-in`,
//! `source-out`, `destination-in`, `destination-atop` and `copy` it does not: those clear the
//! canvas outside the shape, which tiny-skia's direct blending would leave alone. For them the
//! shape is drawn onto a transparent layer the size of its bounds, the layer is composited
//! there, and the rest of the canvas is cleared. The four non-separable modes (`hue`,
//! `saturation`, `color`, `luminosity`) also go through a layer, blended by `blend.rs`
//! because tiny-skia gets their clipping wrong.
//!
//! A solid-colour `source-over` path fill or stroke without a clip
//! (`Context::paint_shape_solid`) takes tiny-skia's coverage but Skia's legacy blend
//! (`legacy_blend.rs`), as Chrome's software canvas blends solid colours.

use super::{blend, guard, legacy_blend, Context};
use crate::color::Color;
use tiny_skia::{BlendMode, FillRule as SkFillRule, Mask, Path, Pixmap, Stroke, Transform};

/// `globalCompositeOperation`: the 26 operations of the Compositing and Blending spec.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[allow(missing_docs)]
pub enum CompositeOp {
    #[default]
    SourceOver,
    SourceIn,
    SourceOut,
    SourceAtop,
    DestinationOver,
    DestinationIn,
    DestinationOut,
    DestinationAtop,
    Lighter,
    Copy,
    Xor,
    Multiply,
    Screen,
    Overlay,
    Darken,
    Lighten,
    ColorDodge,
    ColorBurn,
    HardLight,
    SoftLight,
    Difference,
    Exclusion,
    Hue,
    Saturation,
    Color,
    Luminosity,
}

impl CompositeOp {
    /// Every operation with its CSS name.
    pub const ALL: [(CompositeOp, &'static str); 26] = [
        (CompositeOp::SourceOver, "source-over"),
        (CompositeOp::SourceIn, "source-in"),
        (CompositeOp::SourceOut, "source-out"),
        (CompositeOp::SourceAtop, "source-atop"),
        (CompositeOp::DestinationOver, "destination-over"),
        (CompositeOp::DestinationIn, "destination-in"),
        (CompositeOp::DestinationOut, "destination-out"),
        (CompositeOp::DestinationAtop, "destination-atop"),
        (CompositeOp::Lighter, "lighter"),
        (CompositeOp::Copy, "copy"),
        (CompositeOp::Xor, "xor"),
        (CompositeOp::Multiply, "multiply"),
        (CompositeOp::Screen, "screen"),
        (CompositeOp::Overlay, "overlay"),
        (CompositeOp::Darken, "darken"),
        (CompositeOp::Lighten, "lighten"),
        (CompositeOp::ColorDodge, "color-dodge"),
        (CompositeOp::ColorBurn, "color-burn"),
        (CompositeOp::HardLight, "hard-light"),
        (CompositeOp::SoftLight, "soft-light"),
        (CompositeOp::Difference, "difference"),
        (CompositeOp::Exclusion, "exclusion"),
        (CompositeOp::Hue, "hue"),
        (CompositeOp::Saturation, "saturation"),
        (CompositeOp::Color, "color"),
        (CompositeOp::Luminosity, "luminosity"),
    ];

    /// The operation for a CSS name (case-sensitive, as in the browser), or `None`.
    pub fn from_name(name: &str) -> Option<CompositeOp> {
        Self::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(op, _)| *op)
    }

    /// The CSS name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(op, _)| *op == self)
            .map(|(_, n)| *n)
            .unwrap_or("source-over")
    }

    /// tiny-skia's equivalent blend mode.
    pub fn blend_mode(self) -> BlendMode {
        use CompositeOp::*;
        match self {
            SourceOver => BlendMode::SourceOver,
            SourceIn => BlendMode::SourceIn,
            SourceOut => BlendMode::SourceOut,
            SourceAtop => BlendMode::SourceAtop,
            DestinationOver => BlendMode::DestinationOver,
            DestinationIn => BlendMode::DestinationIn,
            DestinationOut => BlendMode::DestinationOut,
            DestinationAtop => BlendMode::DestinationAtop,
            Lighter => BlendMode::Plus,
            Copy => BlendMode::Source,
            Xor => BlendMode::Xor,
            Multiply => BlendMode::Multiply,
            Screen => BlendMode::Screen,
            Overlay => BlendMode::Overlay,
            Darken => BlendMode::Darken,
            Lighten => BlendMode::Lighten,
            ColorDodge => BlendMode::ColorDodge,
            ColorBurn => BlendMode::ColorBurn,
            HardLight => BlendMode::HardLight,
            SoftLight => BlendMode::SoftLight,
            Difference => BlendMode::Difference,
            Exclusion => BlendMode::Exclusion,
            Hue => BlendMode::Hue,
            Saturation => BlendMode::Saturation,
            Color => BlendMode::Color,
            Luminosity => BlendMode::Luminosity,
        }
    }

    /// True for `overlay` and `hard-light`, which must not run in tiny-skia's low-precision
    /// pipeline: its u16 lanes compute both sides of a select and underflow in the one they
    /// discard (`sa*da - 2*(sa-s)*(da-d)`), which wraps harmlessly in a release build but
    /// panics in any debug build with overflow checks, including a dependent crate's, where
    /// this crate's profile settings do not apply. The high-precision (f32) pipeline has no
    /// such lane; images and layers already go through it (tiny-skia's pattern stages are
    /// high-precision only). Tested from an outside crate's debug build in
    /// `tests/cli/outside_crate.rs`.
    pub fn needs_hq_pipeline(self) -> bool {
        matches!(self, CompositeOp::Overlay | CompositeOp::HardLight)
    }

    /// True for the operations that also clear the canvas outside the shape.
    pub fn clears_outside(self) -> bool {
        use CompositeOp::*;
        matches!(
            self,
            SourceIn | SourceOut | DestinationIn | DestinationAtop | Copy
        )
    }
}

/// How a shape is painted: filled with a rule, or stroked.
#[derive(Debug, Clone)]
pub(crate) enum Shape<'a> {
    Fill(SkFillRule),
    Stroke(&'a Stroke),
}

impl Context {
    /// Paints `path` (in the coordinates `transform` maps to the canvas) with `color`, the
    /// current `globalAlpha` and composite operation. Does nothing on an empty canvas.
    pub(crate) fn paint_shape(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        color: Color,
        transform: Transform,
    ) {
        let mut c = color.to_skia();
        c.apply_opacity(self.state.global_alpha as f32);
        let mut paint = tiny_skia::Paint::default();
        paint.set_color(c);
        paint.anti_alias = true;
        self.composite_paint(path, shape, paint, transform);
    }

    /// [`paint_shape`](Self::paint_shape) for path fills and strokes: a `source-over` draw
    /// without a clip, a shadow or a filter takes Skia's legacy blend ([`legacy_blend`]) over tiny-skia's coverage
    /// (a mask of the fill, or of the stroke's outline filled non-zero, as tiny-skia and Skia
    /// fill a wide stroke), as Chrome blends solid colours. Anything else goes to
    /// `paint_shape`, and so do hairlines (strokes at most a pixel wide on the device): they
    /// are blended a segment at a time, so where a path's segments cross they add up, which
    /// one coverage mask cannot express. Text keeps `paint_shape`: Skia blends glyph masks
    /// with other arithmetic.
    pub(crate) fn paint_shape_solid(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        color: Color,
        transform: Transform,
    ) {
        let hairline = matches!(shape, Shape::Stroke(s) if is_hairline(s, transform));
        if self.state.composite != CompositeOp::SourceOver
            || self.state.clip.is_some()
            || hairline
            || self.effects_active()
        {
            return self.paint_shape(path, shape, color, transform);
        }
        let src = legacy_blend::paint_color(color, self.state.global_alpha);
        let Some(pixmap) = self.pixmap.as_mut() else {
            return;
        };
        let (w, h) = (pixmap.width(), pixmap.height());
        let mut paint = tiny_skia::Paint::default();
        paint.anti_alias = true;
        let Some(safe) = guard::make_safe(path, &shape, transform, &mut paint, w, h) else {
            return;
        };
        if src[3] == 0 {
            return;
        }
        let (path, shape, transform) = (safe.path(), safe.shape(&shape), safe.transform());
        let Some((x0, y0, x1, y1)) = device_bounds(path, &shape, transform, w, h) else {
            return;
        };
        let (lw, lh) = (x1 - x0, y1 - y0);
        let ts = transform.post_translate(-(x0 as f32), -(y0 as f32));
        let stride = w as usize * 4;
        let (x0, y0, lw_us) = (x0 as usize, y0 as usize, lw as usize);
        let blend_rows = |data: &mut [u8], cov: &mut dyn Iterator<Item = &[u8]>| {
            for (j, row_cov) in cov.enumerate() {
                let base = (y0 + j) * stride + x0 * 4;
                legacy_blend::blend_coverage(&mut data[base..base + lw_us * 4], src, row_cov);
            }
        };
        let Some(mut mask) = Mask::new(lw, lh) else {
            return;
        };
        match shape {
            Shape::Fill(rule) => mask.fill_path(path, rule, true, ts),
            Shape::Stroke(stroke) => {
                // As tiny-skia's `stroke_path` does for a stroke wider than a hairline.
                let res = tiny_skia::PathStroker::compute_resolution_scale(&transform);
                let Some(outline) = path.stroke(stroke, res) else {
                    return;
                };
                mask.fill_path(&outline, SkFillRule::Winding, true, ts);
            }
        }
        blend_rows(pixmap.data_mut(), &mut mask.data().chunks(lw_us));
    }

    /// [`composite_paint`](Self::composite_paint) (in `clip.rs`) without the clipping region:
    /// paints `path` with a ready-made tiny-skia paint under the current composite operation;
    /// `mask` (the clip, for the operations blended directly) limits the coverage. A visible
    /// shadow or a filter sends the shape through `effects.rs`, which passes `mask` on to the
    /// shadow and the shape alike.
    pub(crate) fn composite_unclipped(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        paint: tiny_skia::Paint<'_>,
        transform: Transform,
        mask: Option<&Mask>,
    ) {
        if self.effects_active() {
            return self.composite_effects(path, shape, paint, transform, mask); // effects.rs
        }
        self.composite_plain(path, shape, paint, transform, mask);
    }

    /// [`composite_unclipped`](Self::composite_unclipped) without shadow or filter.
    ///
    /// For the operations that clear outside the shape, the shape is drawn on a transparent
    /// layer the size of its device bounds (plus a margin for anti-aliasing), the layer is
    /// composited there, and every pixel outside the layer is cleared: the same pixels as
    /// compositing a canvas-sized layer, since all five of those operations give transparent
    /// black where the source is transparent.
    pub(crate) fn composite_plain(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        mut paint: tiny_skia::Paint<'_>,
        transform: Transform,
        mask: Option<&Mask>,
    ) {
        let op = self.state.composite;
        let Some(pixmap) = self.pixmap.as_mut() else {
            return;
        };
        let (w, h) = (pixmap.width(), pixmap.height());
        let Some(safe) = guard::make_safe(path, &shape, transform, &mut paint, w, h) else {
            if op.clears_outside() {
                pixmap.fill(tiny_skia::Color::TRANSPARENT); // drawn as an empty shape
            }
            return;
        };
        let (path, shape, transform) = (safe.path(), safe.shape(&shape), safe.transform());
        let non_separable = blend::is_non_separable(op);
        if !op.clears_outside() && !non_separable {
            paint.blend_mode = op.blend_mode();
            paint.force_hq_pipeline |= op.needs_hq_pipeline();
            draw(pixmap, path, &shape, &paint, transform, mask);
            return;
        }
        let bounds = device_bounds(path, &shape, transform, w, h);
        let Some((x0, y0, x1, y1)) = bounds else {
            if op.clears_outside() {
                pixmap.fill(tiny_skia::Color::TRANSPARENT);
            }
            return;
        };
        let Some(mut layer) = Pixmap::new(x1 - x0, y1 - y0) else {
            return;
        };
        let ts = transform.post_translate(-(x0 as f32), -(y0 as f32));
        draw(&mut layer, path, &shape, &paint, ts, None);
        self.composite_layer(&layer, x0, y0, None); // effects.rs: blend, clear outside
    }
}

/// True when tiny-skia draws `stroke` under `ts` as a hairline (its `treat_as_hairline` for an
/// anti-aliased paint): a zero width, or a width that maps to at most a pixel both ways.
fn is_hairline(stroke: &Stroke, ts: Transform) -> bool {
    if stroke.width == 0.0 {
        return true;
    }
    // tiny-skia's `fast_len`: the longer side plus half the shorter.
    let fast_len = |x: f32, y: f32| {
        let (a, b) = (x.abs(), y.abs());
        a.max(b) + a.min(b) * 0.5
    };
    let w = stroke.width;
    let len0 = fast_len(ts.sx * w, ts.ky * w);
    let len1 = fast_len(ts.kx * w, ts.sy * w);
    len0 <= 1.0 && len1 <= 1.0
}

/// Extra pixels around a shape's bounds: anti-aliasing reaches one pixel past the geometry.
const LAYER_MARGIN: f32 = 2.0;

/// The device-pixel box `(x0, y0, x1, y1)` that holds every pixel the shape can touch, clipped
/// to the canvas; `None` when it misses the canvas.
fn device_bounds(
    path: &Path,
    shape: &Shape<'_>,
    ts: Transform,
    w: u32,
    h: u32,
) -> Option<(u32, u32, u32, u32)> {
    let [l, t, r, btm] = shape_extent(path, shape, ts);
    if !(l.is_finite() && t.is_finite() && r.is_finite() && btm.is_finite()) {
        return Some((0, 0, w, h));
    }
    let x0 = l.floor().clamp(0.0, w as f32) as u32;
    let y0 = t.floor().clamp(0.0, h as f32) as u32;
    let x1 = r.ceil().clamp(0.0, w as f32) as u32;
    let y1 = btm.ceil().clamp(0.0, h as f32) as u32;
    (x0 < x1 && y0 < y1).then_some((x0, y0, x1, y1))
}

/// The device box `[left, top, right, bottom]`, unclipped, that holds every pixel the shape
/// can touch (anti-aliasing and stroke reach included); may be infinite or NaN.
pub(super) fn shape_extent(path: &Path, shape: &Shape<'_>, ts: Transform) -> [f32; 4] {
    let b = path.bounds();
    let mut pts = [
        tiny_skia::Point::from_xy(b.left(), b.top()),
        tiny_skia::Point::from_xy(b.right(), b.top()),
        tiny_skia::Point::from_xy(b.right(), b.bottom()),
        tiny_skia::Point::from_xy(b.left(), b.bottom()),
    ];
    ts.map_points(&mut pts);
    let mut pad = LAYER_MARGIN;
    if let Shape::Stroke(s) = shape {
        // Joins reach miter_limit * width / 2 past the line, square caps width * sqrt(2) / 2;
        // the Frobenius norm bounds how far the transform stretches that.
        let stretch = (ts.sx * ts.sx + ts.kx * ts.kx + ts.ky * ts.ky + ts.sy * ts.sy).sqrt();
        pad += s.width * 0.5 * s.miter_limit.max(std::f32::consts::SQRT_2) * stretch;
    }
    let l = pts.iter().map(|p| p.x).fold(f32::INFINITY, f32::min) - pad;
    let t = pts.iter().map(|p| p.y).fold(f32::INFINITY, f32::min) - pad;
    let r = pts.iter().map(|p| p.x).fold(f32::NEG_INFINITY, f32::max) + pad;
    let btm = pts.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max) + pad;
    [l, t, r, btm]
}

/// Makes every pixel outside the box transparent.
pub(super) fn clear_outside(p: &mut Pixmap, (x0, y0, x1, y1): (u32, u32, u32, u32)) {
    let stride = p.width() as usize;
    let h = p.height() as usize;
    let (x0, y0, x1, y1) = (x0 as usize, y0 as usize, x1 as usize, y1 as usize);
    let px = p.pixels_mut();
    let clear = tiny_skia::PremultipliedColorU8::TRANSPARENT;
    px[..y0 * stride].fill(clear);
    px[y1 * stride..h * stride].fill(clear);
    for row in y0..y1 {
        px[row * stride..row * stride + x0].fill(clear);
        px[row * stride + x1..(row + 1) * stride].fill(clear);
    }
}

pub(super) fn draw(
    p: &mut Pixmap,
    path: &Path,
    shape: &Shape<'_>,
    paint: &tiny_skia::Paint,
    ts: Transform,
    mask: Option<&Mask>,
) {
    match shape {
        Shape::Fill(rule) => p.fill_path(path, paint, *rule, ts, mask),
        Shape::Stroke(stroke) => p.stroke_path(path, paint, stroke, ts, mask),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for (op, name) in CompositeOp::ALL {
            assert_eq!(CompositeOp::from_name(name), Some(op));
            assert_eq!(op.name(), name);
        }
        assert_eq!(CompositeOp::from_name("Source-Over"), None);
    }
}
