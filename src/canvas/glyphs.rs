//! Laying text out and turning it into outlines: one glyph per character with its face, pen
//! positions with kerning (`layout`), the primary face's vertical metrics as Chrome computes
//! them (`VMetrics`), where Skia's glyph cache puts each glyph (`GlyphSnap`), and the
//! glyph outline mapped into a path (`Outline`).

use super::faces::{face_for, primary_face, FaceId, FaceRef};
use super::font::FontSpec;
use super::state::Matrix;
use super::text::TextBaseline;
use tiny_skia::PathBuilder;
use ttf_parser::GlyphId;

/// One positioned glyph.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed {
    pub(crate) face: FaceRef,
    pub(crate) glyph: GlyphId,
    /// Pen position in px from the start of the text.
    pub(crate) x: f64,
    /// px per font unit.
    pub(crate) scale: f64,
}

/// A laid-out line of text.
#[derive(Debug, Clone)]
pub(crate) struct Line {
    pub(crate) glyphs: Vec<Placed>,
    pub(crate) width: f64,
    /// Every glyph's pen position is at or after the one before (no kerning pulled a glyph
    /// back past its neighbour's origin): the positions increase along the text.
    pub(crate) monotonic: bool,
}

/// The vertical metrics of the primary face at a size, in px (Chrome's `FontMetrics`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct VMetrics {
    /// Rounded ascent (font box top), positive.
    pub(crate) ascent: f64,
    /// Rounded descent (font box bottom), positive.
    pub(crate) descent: f64,
    /// The em box's ascent, typographic metrics normalised to the size.
    pub(crate) em_ascent: f64,
    /// The em box's descent: size minus `em_ascent`.
    pub(crate) em_descent: f64,
}

/// Rounds to the nearest 1/64 (Chrome's `LayoutUnit`).
fn layout_unit(v: f64) -> f64 {
    (v * 64.0).round() / 64.0
}

/// Skia's `SkScalarRoundToScalar`: floor(v + 0.5).
fn skia_round(v: f64) -> f64 {
    (v + 0.5).floor()
}

impl VMetrics {
    pub(crate) fn of(spec: &FontSpec) -> VMetrics {
        let f = primary_face(spec).id.face();
        let s = spec.size / f.upem();
        let ascent = skia_round(f.face.ascender() as f64 * s);
        let descent = skia_round(-(f.face.descender() as f64) * s);
        let (ta, td) = match (
            f.face.typographic_ascender(),
            f.face.typographic_descender(),
        ) {
            (Some(a), Some(d)) if a as i32 - (d as i32) > 0 => (a as f64, -(d as f64)),
            _ => (ascent, descent),
        };
        let em_ascent = layout_unit(spec.size * ta / (ta + td));
        VMetrics {
            ascent,
            descent,
            em_ascent,
            em_descent: layout_unit(spec.size) - em_ascent,
        }
    }

    /// How far below `y` the alphabetic baseline is drawn for a `textBaseline`.
    pub(crate) fn baseline_dy(&self, b: TextBaseline) -> f64 {
        match b {
            TextBaseline::Alphabetic => 0.0,
            TextBaseline::Top => self.em_ascent,
            TextBaseline::Hanging => self.hanging(),
            TextBaseline::Middle => (self.em_ascent - self.em_descent) / 2.0,
            TextBaseline::Ideographic => -self.descent,
            TextBaseline::Bottom => -self.em_descent,
        }
    }

    /// The hanging baseline above the alphabetic one: 80% of the ascent (Chrome, after FOP),
    /// computed in f32 as Chrome does.
    pub(crate) fn hanging(&self) -> f64 {
        (self.ascent as f32 * 0.8) as f64
    }
}

/// Lays `text` out in `spec`'s font: ASCII whitespace becomes spaces (the spec's text
/// preparation), each character gets its face and glyph, kerning applies within one face and
/// not across a space (Skia shapes " A" in Liberation Sans as 569 + 1366 units, leaving out the
/// font's space-A pair, as a word-by-word shaper does).
pub(crate) fn layout(text: &str, spec: &FontSpec) -> Line {
    let primary = primary_face(spec);
    let mut glyphs: Vec<Placed> = Vec::with_capacity(text.len());
    let mut pen = 0.0;
    let mut prev_char = ' ';
    let mut memo = Memo::new();
    let mut monotonic = true;
    for c in text.chars() {
        let c = if matches!(c, '\t' | '\n' | '\x0C' | '\r') {
            ' '
        } else {
            c
        };
        let (face, glyph, advance, scale) = memo.glyph(primary, c, spec.size);
        if let Some(prev) = glyphs.last() {
            if prev.face.id == face.id && c != ' ' && prev_char != ' ' {
                pen += memo.kerning(face.id, prev.glyph, glyph) * scale;
            }
            monotonic &= pen >= prev.x;
        }
        glyphs.push(Placed {
            face,
            glyph,
            x: pen,
            scale,
        });
        pen += advance * scale;
        prev_char = c;
    }
    Line {
        glyphs,
        width: pen,
        monotonic,
    }
}

/// A direct-mapped memo of `N` slots: a key's hash picks its one slot, which holds the last
/// key seen there and its value. Long text repeats its characters, pairs and glyphs, and a
/// compare costs far less than the font look-up it saves (a text of ten million characters
/// took 4 s of cmap and GPOS look-ups). A value is the look-up's own, so what is drawn is the
/// same.
struct DirectMemo<K, V, const N: usize> {
    slots: [Option<(K, V)>; N],
}

impl<K: Copy + PartialEq, V: Copy, const N: usize> DirectMemo<K, V, N> {
    fn new() -> Self {
        DirectMemo { slots: [None; N] }
    }

    /// The value of `key` (whose hash is `hash`), from `look_up` the first time it is seen.
    fn get(&mut self, key: K, hash: usize, look_up: impl FnOnce() -> V) -> V {
        let slot = &mut self.slots[hash % N];
        match *slot {
            Some((k, v)) if k == key => v,
            _ => {
                let v = look_up();
                *slot = Some((key, v));
                v
            }
        }
    }
}

/// The memos of one [`layout`]: a character's face, glyph, advance (font units) and px per
/// unit, and a glyph pair's kerning.
struct Memo {
    chars: DirectMemo<char, (FaceRef, GlyphId, f64, f64), 128>,
    pairs: DirectMemo<(FaceId, GlyphId, GlyphId), f64, 256>,
}

impl Memo {
    fn new() -> Memo {
        Memo {
            chars: DirectMemo::new(),
            pairs: DirectMemo::new(),
        }
    }

    fn glyph(&mut self, primary: FaceRef, c: char, size: f64) -> (FaceRef, GlyphId, f64, f64) {
        self.chars.get(c, c as usize, || {
            let (face, glyph) = face_for(primary, c);
            let loaded = face.id.face();
            (face, glyph, loaded.advance(glyph), size / loaded.upem())
        })
    }

    fn kerning(&mut self, id: FaceId, left: GlyphId, right: GlyphId) -> f64 {
        let hash = (left.0 as usize * 31 + right.0 as usize) ^ ((id as usize) << 5);
        self.pairs
            .get((id, left, right), hash, || id.face().kerning(left, right))
    }
}

/// Glyph bounds, memoised by face and glyph ([`DirectMemo`]): a bound can cost an outline
/// walk (ttf-parser finds a `glyf` bound by outlining the glyph).
pub(crate) struct GlyphBoxes(DirectMemo<(FaceId, GlyphId), Option<ttf_parser::Rect>, 256>);

impl GlyphBoxes {
    pub(crate) fn new() -> GlyphBoxes {
        GlyphBoxes(DirectMemo::new())
    }

    /// `face.glyph_bounding_box(glyph)`, remembered.
    pub(crate) fn get(&mut self, id: FaceId, glyph: GlyphId) -> Option<ttf_parser::Rect> {
        let hash = glyph.0 as usize ^ ((id as usize) << 5);
        self.0.get((id, glyph), hash, || {
            id.face().face.glyph_bounding_box(glyph)
        })
    }
}

/// How far left of its origin any glyph of any shipped face can reach, in ems: the widest
/// left overhang of the faces' global boxes (`head`), plus synthetic italic's slant of their
/// lowest point, plus one em to spare.
pub(crate) fn max_left_reach_em() -> f64 {
    static REACH: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *REACH.get_or_init(|| {
        FaceId::ALL
            .iter()
            .map(|id| {
                let f = id.face();
                let b = f.face.global_bounding_box();
                let low = (b.y_min.min(0) as f64).abs();
                ((-(b.x_min as f64)).max(0.0) + super::faces::FAKE_ITALIC_SKEW * low) / f.upem()
            })
            .fold(0.0, f64::max)
            + 1.0
    })
}

/// The largest glyph, in device px, that Skia draws from its glyph cache (`kSkSideTooBigForAtlas`);
/// larger text is drawn as paths.
pub const GLYPH_CACHE_MAX_PX: f64 = 256.0;

/// Where Skia puts a cached glyph: its origin snapped in device space, to a quarter pixel
/// across and a whole pixel down for axis-aligned text, to a quarter pixel both ways otherwise.
/// Text past [`GLYPH_CACHE_MAX_PX`] is drawn as paths, at exact positions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GlyphSnap {
    m: Matrix,
    inv: Option<Matrix>,
    axis_aligned: bool,
}

impl GlyphSnap {
    pub(crate) fn new(m: &Matrix, size: f64) -> GlyphSnap {
        let scale = m.a.hypot(m.b).max(m.c.hypot(m.d));
        let det = m.a * m.d - m.b * m.c;
        let inv = (size * scale <= GLYPH_CACHE_MAX_PX && det != 0.0).then(|| Matrix {
            a: m.d / det,
            b: -m.b / det,
            c: -m.c / det,
            d: m.a / det,
            e: (m.c * m.f - m.d * m.e) / det,
            f: (m.b * m.e - m.a * m.f) / det,
        });
        GlyphSnap {
            m: *m,
            inv,
            axis_aligned: m.b == 0.0 && m.c == 0.0,
        }
    }

    /// The user-space origin a glyph at `(x, y)` is drawn at.
    pub(crate) fn origin(&self, x: f64, y: f64) -> (f64, f64) {
        let Some(inv) = self.inv else {
            return (x, y);
        };
        let quarter = |v: f64| (v * 4.0 + 0.5).floor() / 4.0;
        let (dx, dy) = self.m.apply(x, y);
        let dy = if self.axis_aligned {
            (dy + 0.5).floor()
        } else {
            quarter(dy)
        };
        inv.apply(quarter(dx), dy)
    }
}

/// Collects a glyph outline into a path builder, mapped from font units to user space.
pub(crate) struct Outline<'a> {
    pub(crate) pb: &'a mut PathBuilder,
    /// font units -> user space: x = ox + sx * (gx + skew * gy), y = oy - sy * gy.
    pub(crate) ox: f64,
    pub(crate) oy: f64,
    pub(crate) sx: f64,
    pub(crate) sy: f64,
    pub(crate) skew: f64,
}

impl Outline<'_> {
    fn map(&self, x: f32, y: f32) -> (f32, f32) {
        let (x, y) = (x as f64, y as f64);
        (
            (self.ox + self.sx * (x + self.skew * y)) as f32,
            (self.oy - self.sy * y) as f32,
        )
    }
}

impl ttf_parser::OutlineBuilder for Outline<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.map(x, y);
        self.pb.move_to(x, y);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.map(x, y);
        self.pb.line_to(x, y);
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (x1, y1) = self.map(x1, y1);
        let (x, y) = self.map(x, y);
        self.pb.quad_to(x1, y1, x, y);
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (x1, y1) = self.map(x1, y1);
        let (x2, y2) = self.map(x2, y2);
        let (x, y) = self.map(x, y);
        self.pb.cubic_to(x1, y1, x2, y2, x, y);
    }
    fn close(&mut self) {
        self.pb.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kerning_and_whitespace_in_layout() {
        let spec = FontSpec::parse("40px Arial").unwrap();
        // Skia: "AVAVA" 121.5234375, "\t\n" two spaces 22.2265625.
        assert_eq!(layout("AVAVA", &spec).width, 121.5234375);
        assert_eq!(layout("\t\n", &spec).width, 22.2265625);
        assert_eq!(layout("", &spec).width, 0.0);
        // No kerning across a space: Skia's " A" is 569 + 1366 units; "11" is kerned by -152.
        let at_2048 = FontSpec::parse("2048px Arial").unwrap();
        assert_eq!(layout(" A", &at_2048).width, 1935.0);
        assert_eq!(layout("11", &at_2048).width, 2126.0);
        assert_eq!(layout("ff", &at_2048).width, 1101.0);
        // A character no face has: the missing-glyph box, 1536 units wide in Liberation Sans.
        assert_eq!(layout("中", &spec).width, 30.0);
    }
}
