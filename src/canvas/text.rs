//! Text on the canvas: `font`, `textAlign`, `textBaseline`, `fillText`, `strokeText` and
//! `measureText`.
//!
//! Text is laid out left to right from the shipped faces ([`faces`](super::faces)): one glyph
//! per character, the primary face's glyph or the fallback's, advances and kerning in font units
//! scaled to the size, with no hinting, ligatures or bidi. The glyph outlines become one path in
//! user space, which is filled (nonzero) or stroked through the current transform with the fill
//! or stroke style, `globalAlpha`, composite operation and line style, as any path is; the
//! current path is left alone, as the spec says.
//!
//! The vertical offsets of `textBaseline` and the metrics of `measureText` follow Chrome's
//! `TextMetrics` (which `@napi-rs/canvas` copies): the font box is the face's rounded ascent and
//! descent, the em box its OS/2 typographic ascent and descent normalised to the size (in
//! 1/64 px), `hanging` is 80% of the ascent, and the ink box is each glyph's bounds rounded
//! to whole pixels around its own origin, as Skia's glyph bounds are (out across, to nearest
//! up and down: Skia's are hinted vertically, ours are not, so the ink ascent and descent
//! can differ from Skia's by a pixel). Glyph origins are snapped as Skia's glyph cache snaps
//! them (see [`GLYPH_CACHE_MAX_PX`](super::glyphs::GLYPH_CACHE_MAX_PX)), so text at fractional positions lands on the same pixels.

use super::composite::Shape;
use super::faces::{FaceRef, FAKE_ITALIC_SKEW};
use super::font::FontSpec;
use super::glyphs::{layout, max_left_reach_em, GlyphBoxes, GlyphSnap, Outline, VMetrics};
use super::Context;
use tiny_skia::{FillRule, Path, PathBuilder, Transform};

/// `textAlign`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TextAlign {
    /// `start`. Default. (Text is always left to right, so `start` is `left`.)
    #[default]
    Start,
    /// `end` (= `right`).
    End,
    /// `left`.
    Left,
    /// `right`.
    Right,
    /// `center`.
    Center,
}

impl TextAlign {
    const ALL: [(TextAlign, &'static str); 5] = [
        (TextAlign::Start, "start"),
        (TextAlign::End, "end"),
        (TextAlign::Left, "left"),
        (TextAlign::Right, "right"),
        (TextAlign::Center, "center"),
    ];

    /// The keyword.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(a, _)| *a == self)
            .map_or("start", |(_, n)| n)
    }

    /// The value for a keyword (case-sensitive, as the browser's enum), or `None`.
    pub fn from_name(s: &str) -> Option<TextAlign> {
        Self::ALL.iter().find(|(_, n)| *n == s).map(|(a, _)| *a)
    }

    /// How far the text starts from the anchor, for text `width` wide.
    fn dx(self, width: f64) -> f64 {
        match self {
            TextAlign::Start | TextAlign::Left => 0.0,
            TextAlign::End | TextAlign::Right => -width,
            TextAlign::Center => -width / 2.0,
        }
    }
}

/// `textBaseline`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TextBaseline {
    /// `alphabetic`. Default.
    #[default]
    Alphabetic,
    /// `top`: the top of the em box.
    Top,
    /// `hanging`.
    Hanging,
    /// `middle`: the middle of the em box.
    Middle,
    /// `ideographic`: the bottom of the font box.
    Ideographic,
    /// `bottom`: the bottom of the em box.
    Bottom,
}

impl TextBaseline {
    const ALL: [(TextBaseline, &'static str); 6] = [
        (TextBaseline::Alphabetic, "alphabetic"),
        (TextBaseline::Top, "top"),
        (TextBaseline::Hanging, "hanging"),
        (TextBaseline::Middle, "middle"),
        (TextBaseline::Ideographic, "ideographic"),
        (TextBaseline::Bottom, "bottom"),
    ];

    /// The keyword.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(b, _)| *b == self)
            .map_or("alphabetic", |(_, n)| n)
    }

    /// The value for a keyword (case-sensitive), or `None`.
    pub fn from_name(s: &str) -> Option<TextBaseline> {
        Self::ALL.iter().find(|(_, n)| *n == s).map(|(b, _)| *b)
    }
}

/// What `measureText` returns. Distances are in CSS px from the anchor point and the baseline
/// given by `textAlign` and `textBaseline`; positive ascents are above it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TextMetrics {
    /// The advance width of the text.
    pub width: f64,
    /// Distance from the anchor to the left of the ink (positive to the left).
    pub actual_bounding_box_left: f64,
    /// Distance from the anchor to the right of the ink.
    pub actual_bounding_box_right: f64,
    /// Distance from the baseline to the top of the ink.
    pub actual_bounding_box_ascent: f64,
    /// Distance from the baseline to the bottom of the ink (positive below).
    pub actual_bounding_box_descent: f64,
    /// Distance from the baseline to the top of the font box.
    pub font_bounding_box_ascent: f64,
    /// Distance from the baseline to the bottom of the font box.
    pub font_bounding_box_descent: f64,
    /// Distance from the baseline to the top of the em box.
    pub em_height_ascent: f64,
    /// Distance from the baseline to the bottom of the em box.
    pub em_height_descent: f64,
    /// Distance from the baseline to the hanging baseline.
    pub hanging_baseline: f64,
    /// Distance from the baseline to the alphabetic baseline.
    pub alphabetic_baseline: f64,
    /// Distance from the baseline to the ideographic baseline.
    pub ideographic_baseline: f64,
}

/// The glyph outlines of a text to draw, in user space, split by synthetic bold.
struct TextPaths {
    /// Every glyph.
    all: Option<Path>,
    /// The glyphs to embolden, and the extra stroke width.
    bold: Option<(Path, f64)>,
}

impl Context {
    /// `x.font`: the current font, serialised as Chrome does (`"10px sans-serif"` by default).
    pub fn font(&self) -> String {
        self.state.font.to_css()
    }

    /// The current font, parsed.
    pub fn font_spec(&self) -> &FontSpec {
        &self.state.font
    }

    /// `x.font = css`: a CSS `font` shorthand (`"bold 40px Arial"`, `"italic 2em serif"`).
    /// A string the browser would reject is ignored and the old font kept.
    pub fn set_font(&mut self, css: &str) {
        if let Some(f) = FontSpec::parse(css) {
            self.state.font = f;
        }
    }

    /// `x.textAlign`.
    pub fn text_align(&self) -> &'static str {
        self.state.text_align.name()
    }

    /// `x.textAlign = v`: `start`, `end`, `left`, `right` or `center`; other values are ignored.
    pub fn set_text_align(&mut self, v: &str) {
        if let Some(a) = TextAlign::from_name(v) {
            self.state.text_align = a;
        }
    }

    /// `x.textBaseline`.
    pub fn text_baseline(&self) -> &'static str {
        self.state.text_baseline.name()
    }

    /// `x.textBaseline = v`: `alphabetic`, `top`, `hanging`, `middle`, `ideographic` or
    /// `bottom`; other values are ignored.
    pub fn set_text_baseline(&mut self, v: &str) {
        if let Some(b) = TextBaseline::from_name(v) {
            self.state.text_baseline = b;
        }
    }

    /// `x.measureText(text)` in the current font, align and baseline.
    pub fn measure_text(&self, text: &str) -> TextMetrics {
        let spec = &self.state.font;
        let line = layout(text, spec);
        let vm = VMetrics::of(spec);
        let dx = self.state.text_align.dx(line.width);
        let dy = vm.baseline_dy(self.state.text_baseline);
        // Ink: each glyph's bounds rounded out around its own origin (y down).
        let mut ink: Option<(f64, f64, f64, f64)> = None;
        let mut boxes = GlyphBoxes::new();
        for g in &line.glyphs {
            let Some(b) = boxes.get(g.face.id, g.glyph) else {
                continue;
            };
            let s = g.scale;
            let (mut l, mut r) = (b.x_min as f64 * s, b.x_max as f64 * s);
            let (top, bottom) = (-(b.y_max as f64) * s, -(b.y_min as f64) * s);
            if g.face.fake_italic {
                l += FAKE_ITALIC_SKEW * b.y_min.min(0) as f64 * s;
                r += FAKE_ITALIC_SKEW * b.y_max.max(0) as f64 * s;
            }
            let o = if g.face.fake_bold {
                FaceRef::fake_bold_width(spec.size) / 2.0
            } else {
                0.0
            };
            // Across: rounded out, as Skia's glyph bounds. Up and down: rounded to nearest,
            // which comes closer to Skia's hinted bounds (overshoots of 0.4 px snap to the
            // baseline) than rounding out does.
            let gb = (
                g.x + (l - o).floor(),
                (top - o).round(),
                g.x + (r + o).ceil(),
                (bottom + o).round(),
            );
            ink = Some(match ink {
                None => gb,
                Some(i) => (i.0.min(gb.0), i.1.min(gb.1), i.2.max(gb.2), i.3.max(gb.3)),
            });
        }
        let (l, t, r, b) = ink.unwrap_or((0.0, 0.0, 0.0, 0.0));
        TextMetrics {
            width: line.width,
            actual_bounding_box_left: -(l + dx),
            actual_bounding_box_right: r + dx,
            actual_bounding_box_ascent: -(t + dy),
            actual_bounding_box_descent: b + dy,
            font_bounding_box_ascent: vm.ascent - dy,
            font_bounding_box_descent: vm.descent + dy,
            em_height_ascent: vm.em_ascent - dy,
            em_height_descent: vm.em_descent + dy,
            hanging_baseline: vm.hanging() - dy,
            alphabetic_baseline: -dy,
            ideographic_baseline: -vm.descent - dy,
        }
    }

    /// `x.fillText(text, x, y, maxWidth)`: fills the text with the fill style.
    ///
    /// Ignored, as the spec says, when `x`, `y` or `maxWidth` is NaN or infinite, or `maxWidth`
    /// is zero or negative. A `maxWidth` below the text's width condenses it horizontally to fit.
    pub fn fill_text(&mut self, text: &str, x: f64, y: f64, max_width: Option<f64>) {
        let Some((paths, ts)) = self.text_paths(text, x, y, max_width) else {
            return;
        };
        let color = self.state.fill.color();
        if let Some(p) = &paths.all {
            self.paint_shape(p, Shape::Fill(FillRule::Winding), color, ts);
        }
        if let Some((p, w)) = &paths.bold {
            let mut stroke = self.state.to_stroke();
            stroke.width = *w as f32;
            stroke.line_join = tiny_skia::LineJoin::Miter;
            stroke.miter_limit = 4.0;
            self.paint_shape(p, Shape::Stroke(&stroke), color, ts);
        }
    }

    /// `x.strokeText(text, x, y, maxWidth)`: strokes the glyph outlines with the stroke style
    /// and line style, under the current transform. Ignored as [`fill_text`](Self::fill_text) is.
    /// Synthetic bold widens the stroke by its extra width.
    pub fn stroke_text(&mut self, text: &str, x: f64, y: f64, max_width: Option<f64>) {
        let Some((paths, ts)) = self.text_paths(text, x, y, max_width) else {
            return;
        };
        let mut stroke = self.state.to_stroke();
        if let Some((_, w)) = &paths.bold {
            stroke.width += *w as f32;
        }
        if let Some(p) = &paths.all {
            self.stroke_local_with(p, ts, &stroke);
        }
    }

    /// The device box a glyph must touch to change a pixel: the canvas grown by what a text
    /// draw can spread (stroke and bold widths under the transform, shadow, filter), or `None`
    /// when that cannot be bounded (then every glyph is drawn).
    fn text_view(&self) -> Option<(f64, f64, f64, f64)> {
        if self.state.composite.clears_outside() {
            return None; // an empty shape still clears the canvas: keep every glyph
        }
        let m = &self.state.transform;
        let stretch = (m.a.abs() + m.b.abs()).max(m.c.abs() + m.d.abs());
        let s = &self.state.shadow;
        let spread = (self.state.line_width * self.state.miter_limit.max(2.0)
            + self.state.font.size)
            * stretch
            + self.state.filter.reach() as f64
            + s.reach() as f64
            + s.offset_x.abs().max(s.offset_y.abs())
            + 4.0;
        if !spread.is_finite() || spread > 1e7 {
            return None;
        }
        let (w, h) = (self.canvas_width() as f64, self.canvas_height() as f64);
        Some((-spread, -spread, w + spread, h + spread))
    }

    /// The outlines of `text` at `(x, y)` in user space and the transform to draw them with,
    /// or `None` when nothing is to be drawn.
    fn text_paths(
        &self,
        text: &str,
        x: f64,
        y: f64,
        max_width: Option<f64>,
    ) -> Option<(TextPaths, Transform)> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        if let Some(m) = max_width {
            if !m.is_finite() || m <= 0.0 {
                return None;
            }
        }
        if !self.state.transform.is_invertible() || self.state.font.size <= 0.0 {
            return None;
        }
        let spec = &self.state.font;
        let chars = text.chars().count() as u64;
        let _layout = self.admit(
            chars * std::mem::size_of::<super::glyphs::Placed>() as u64,
            || format!("the layout of a text {chars} characters long"),
        )?;
        let line = layout(text, spec);
        let condense = match max_width {
            Some(m) if m < line.width => m / line.width,
            _ => 1.0,
        };
        let x0 = x + self.state.text_align.dx(line.width * condense);
        let y0 = y + VMetrics::of(spec).baseline_dy(self.state.text_baseline);
        let (mut all, mut bold) = (PathBuilder::new(), PathBuilder::new());
        let mut bold_width = 0.0;
        let snap = GlyphSnap::new(&self.state.transform, spec.size);
        let seen = self.text_view();
        let m = self.state.transform;
        let mut outlines = self.admit(0, String::new)?;
        let mut boxes = GlyphBoxes::new();
        // Past the view's right edge, nothing after can show when the glyphs' device x only
        // grows along the text (an axis-aligned transform that does not mirror, and pen
        // positions that only increase): the first glyph whose origin is farther right than
        // any glyph reaches back ends the loop.
        let stop_right = match (
            seen,
            line.monotonic && m.b == 0.0 && m.c == 0.0 && m.a > 0.0,
        ) {
            (Some(view), true) => {
                // `condense` (at most 1) only narrows the glyphs, so the full size bounds it.
                view.2 + max_left_reach_em() * spec.size * m.a + 1.0
            }
            _ => f64::INFINITY,
        };
        for (i, g) in line.glyphs.iter().enumerate() {
            if i % 1024 == 1023 {
                if self.past_deadline() {
                    self.stopped_at_deadline(&format!("a text of {chars} characters"));
                    return None;
                }
                let bytes = (all.len() + bold.len()) * super::path::PATH_POINT_BYTES;
                if !outlines.resize(bytes) {
                    let _ = self.admit(bytes as u64, || {
                        format!("the outlines of a text {chars} characters long")
                    });
                    return None;
                }
            }
            let (ox, oy) = snap.origin(x0 + g.x * condense, y0);
            // A glyph whose box lies outside every pixel it could reach (with stroke, shadow
            // and filter) is left out: the pixels are the same, and long text costs what
            // shows of it.
            if m.apply(ox, oy).0 > stop_right {
                break;
            }
            let b = boxes.get(g.face.id, g.glyph);
            if let (Some(view), Some(b)) = (seen, b) {
                let (sx, sy) = (g.scale * condense, g.scale);
                let skew = if g.face.fake_italic {
                    FAKE_ITALIC_SKEW
                } else {
                    0.0
                };
                let mut bx = (
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                );
                for fx in [b.x_min as f64, b.x_max as f64] {
                    for fy in [b.y_min as f64, b.y_max as f64] {
                        let (ux, uy) = (ox + sx * (fx + skew * fy), oy - sy * fy);
                        let (dx, dy) = m.apply(ux, uy);
                        bx = (bx.0.min(dx), bx.1.min(dy), bx.2.max(dx), bx.3.max(dy));
                    }
                }
                if bx.2 < view.0 || bx.0 > view.2 || bx.3 < view.1 || bx.1 > view.3 {
                    continue;
                }
            }
            for pb in [Some(&mut all), g.face.fake_bold.then_some(&mut bold)]
                .into_iter()
                .flatten()
            {
                let mut o = Outline {
                    pb,
                    ox,
                    oy,
                    sx: g.scale * condense,
                    sy: g.scale,
                    skew: if g.face.fake_italic {
                        FAKE_ITALIC_SKEW
                    } else {
                        0.0
                    },
                };
                g.face.id.face().face.outline_glyph(g.glyph, &mut o);
            }
            if g.face.fake_bold {
                bold_width = FaceRef::fake_bold_width(spec.size);
            }
        }
        let paths = TextPaths {
            all: all.finish(),
            bold: bold.finish().map(|p| (p, bold_width)),
        };
        Some((paths, self.state.transform.to_skia()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn align_and_baseline_keywords() {
        let mut x = Context::new();
        assert_eq!((x.text_align(), x.text_baseline()), ("start", "alphabetic"));
        x.set_text_align("center");
        x.set_text_align("CENTER"); // the IDL enum is case-sensitive: ignored
        x.set_text_align("bogus");
        x.set_text_baseline("middle");
        x.set_text_baseline("");
        assert_eq!((x.text_align(), x.text_baseline()), ("center", "middle"));
        for (a, n) in TextAlign::ALL {
            assert_eq!(TextAlign::from_name(n), Some(a));
            assert_eq!(a.name(), n);
        }
        for (b, n) in TextBaseline::ALL {
            assert_eq!(TextBaseline::from_name(n), Some(b));
            assert_eq!(b.name(), n);
        }
    }

    #[test]
    fn metrics_of_40px_arial_match_skias() {
        // Measured with @napi-rs/canvas (Skia, Liberation Sans via fontconfig) for "Hello".
        let mut x = Context::new();
        x.set_font("40px Arial");
        let m = x.measure_text("Hello");
        assert_eq!(m.width, 91.15234375);
        assert_eq!(
            (m.font_bounding_box_ascent, m.font_bounding_box_descent),
            (36.0, 8.0)
        );
        assert_eq!(
            (m.em_height_ascent, m.em_height_descent),
            (31.03125, 8.96875)
        );
        assert_eq!(m.actual_bounding_box_left, -3.0);
        assert_eq!(m.actual_bounding_box_right, 89.90625);
        assert_eq!(m.actual_bounding_box_descent, 0.0);
        // Skia's hinted 'l' reaches 30 px; its outline 28.98 px.
        assert_eq!(m.actual_bounding_box_ascent, 29.0);
        assert!((m.hanging_baseline - 28.8).abs() < 1e-5);
        assert_eq!(m.ideographic_baseline, -8.0);
        // Each baseline moves the boxes by Chrome's offset.
        for (b, dy) in [
            ("top", 31.03125),
            ("middle", 11.03125),
            ("bottom", -8.96875),
            ("ideographic", -8.0),
        ] {
            x.set_text_baseline(b);
            let mb = x.measure_text("Hello");
            assert_eq!(mb.font_bounding_box_ascent, 36.0 - dy, "{b}");
            assert_eq!(mb.alphabetic_baseline, -dy, "{b}");
        }
        x.set_text_baseline("alphabetic");
        x.set_text_align("center");
        let mc = x.measure_text("Hello");
        assert_eq!(mc.actual_bounding_box_left, 91.15234375 / 2.0 - 3.0);
        x.set_text_align("end");
        assert_eq!(
            x.measure_text("Hello").actual_bounding_box_right,
            89.90625 - 91.15234375
        );
    }
}
