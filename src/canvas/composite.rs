//! Painting a shape onto the canvas with the current paint, `globalAlpha` and
//! `globalCompositeOperation`.
//!
//! Canvas composites the shape as a whole image over the whole canvas: the source is the shape
//! drawn alone on a transparent layer. For most operations a transparent source leaves the
//! destination as it is, so tiny-skia can blend the shape directly. For `source-in`,
//! `source-out`, `destination-in`, `destination-atop` and `copy` it does not: those clear the
//! canvas outside the shape, which tiny-skia's direct blending would leave alone. For them the
//! shape is drawn onto a transparent layer, and the layer is composited over the whole canvas.

use super::Context;
use crate::color::Color;
use tiny_skia::{BlendMode, FillRule as SkFillRule, Path, Pixmap, PixmapPaint, Stroke, Transform};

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
        let op = self.state.composite;
        let alpha = self.state.global_alpha;
        let Some(pixmap) = self.pixmap.as_mut() else {
            return;
        };
        let mut c = color.to_skia();
        c.apply_opacity(alpha as f32);
        let mut paint = tiny_skia::Paint::default();
        paint.set_color(c);
        paint.anti_alias = true;
        if op.clears_outside() {
            let Some(mut layer) = Pixmap::new(pixmap.width(), pixmap.height()) else {
                return;
            };
            draw(&mut layer, path, &shape, &paint, transform);
            let pp = PixmapPaint {
                blend_mode: op.blend_mode(),
                ..PixmapPaint::default()
            };
            pixmap.draw_pixmap(0, 0, layer.as_ref(), &pp, Transform::identity(), None);
        } else {
            paint.blend_mode = op.blend_mode();
            draw(pixmap, path, &shape, &paint, transform);
        }
    }
}

fn draw(p: &mut Pixmap, path: &Path, shape: &Shape<'_>, paint: &tiny_skia::Paint, ts: Transform) {
    match shape {
        Shape::Fill(rule) => p.fill_path(path, paint, *rule, ts, None),
        Shape::Stroke(stroke) => p.stroke_path(path, paint, stroke, ts, None),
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
