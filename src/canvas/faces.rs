//! The fonts text is drawn with, compiled in, and how a `font` family list picks one.
//!
//! Every font ships in `src/fonts/` with its licence, so text looks the same on any machine with
//! no system fonts or fontconfig:
//! - Liberation Sans Regular, Bold and Italic (metric-compatible with Arial): `Arial`,
//!   `Helvetica`, `sans-serif`, `system-ui`, `cursive`, `fantasy` and any family we do not have
//!   (Chrome's default font on the site's platforms is Arial);
//! - Liberation Serif (Times New Roman's metrics): `serif`, `Times`, `Times New Roman`;
//! - Liberation Mono (Courier New's metrics): `monospace`, `Courier`, `Courier New`, and the
//!   programmers' monospace fonts dweets name (`Consolas`, `Menlo`, `Monaco`);
//! - DejaVu Sans, the fallback for any character the chosen face lacks (symbols, arrows, Greek
//!   and Cyrillic beyond Liberation, some emoji as outlines). There is no colour emoji font: an
//!   emoji DejaVu lacks too (most of them) is drawn as the chosen face's missing-glyph box, as
//!   Skia does on a machine without an emoji font.
//!
//! A bold or italic request for a face with no such file (serif, mono, the fallback, and bold
//! italic sans) is synthesised as Skia does: italic by skewing x by -1/4 of y, bold by also
//! stroking the outline ([`FaceRef::fake_bold_width`]).
//!
//! Kerning: the OpenType `kern` feature's pair adjustments (GPOS lookup type 2), or the old
//! `kern` table for a font without GPOS kerning; HarfBuzz, which Chrome shapes with, does the same
//! for Latin text. No other shaping (ligatures, marks, complex scripts, bidi).

use super::font::{Family, FontSpec, Generic};
use std::sync::OnceLock;
use ttf_parser::gpos::{PairAdjustment, PositioningSubtable};
use ttf_parser::{Face, GlyphId, Tag};

/// Liberation Sans Regular.
pub const SANS: &[u8] = include_bytes!("../fonts/LiberationSans-Regular.ttf");
/// Liberation Sans Bold.
pub const SANS_BOLD: &[u8] = include_bytes!("../fonts/LiberationSans-Bold.ttf");
/// Liberation Sans Italic.
pub const SANS_ITALIC: &[u8] = include_bytes!("../fonts/LiberationSans-Italic.ttf");
/// Liberation Serif Regular.
pub const SERIF: &[u8] = include_bytes!("../fonts/LiberationSerif-Regular.ttf");
/// Liberation Mono Regular.
pub const MONO: &[u8] = include_bytes!("../fonts/LiberationMono-Regular.ttf");
/// DejaVu Sans, the fallback.
pub const FALLBACK: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// One of the shipped font files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaceId {
    /// Liberation Sans Regular.
    Sans,
    /// Liberation Sans Bold.
    SansBold,
    /// Liberation Sans Italic.
    SansItalic,
    /// Liberation Serif Regular.
    Serif,
    /// Liberation Mono Regular.
    Mono,
    /// DejaVu Sans.
    Fallback,
}

impl FaceId {
    pub(crate) const ALL: [FaceId; 6] = [
        FaceId::Sans,
        FaceId::SansBold,
        FaceId::SansItalic,
        FaceId::Serif,
        FaceId::Mono,
        FaceId::Fallback,
    ];

    fn data(self) -> &'static [u8] {
        match self {
            FaceId::Sans => SANS,
            FaceId::SansBold => SANS_BOLD,
            FaceId::SansItalic => SANS_ITALIC,
            FaceId::Serif => SERIF,
            FaceId::Mono => MONO,
            FaceId::Fallback => FALLBACK,
        }
    }

    /// The parsed face.
    pub(crate) fn face(self) -> &'static Loaded {
        static FACES: OnceLock<Vec<Loaded>> = OnceLock::new();
        let all = FACES.get_or_init(|| FaceId::ALL.iter().map(|id| Loaded::new(*id)).collect());
        &all[FaceId::ALL.iter().position(|f| *f == self).unwrap_or(0)]
    }
}

/// A parsed face and the lookups its kerning uses.
pub(crate) struct Loaded {
    pub(crate) face: Face<'static>,
    /// Pair-adjustment subtables of the GPOS `kern` feature, by lookup, in lookup order.
    kern_pairs: Vec<Vec<PairAdjustment<'static>>>,
}

impl std::fmt::Debug for Loaded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Loaded")
            .field("units_per_em", &self.face.units_per_em())
            .field("kern_pairs", &self.kern_pairs.len())
            .finish()
    }
}

impl Loaded {
    fn new(id: FaceId) -> Loaded {
        // The files are compiled in and parse (a test checks each); an empty face is never used.
        let face = Face::parse(id.data(), 0).expect("a shipped font parses");
        let mut kern_pairs = Vec::new();
        if let Some(gpos) = face.tables().gpos {
            let mut lookups: Vec<u16> = Vec::new();
            for feature in gpos.features {
                if feature.tag == Tag::from_bytes(b"kern") {
                    lookups.extend(feature.lookup_indices);
                }
            }
            lookups.sort_unstable();
            lookups.dedup();
            for li in lookups {
                let Some(lookup) = gpos.lookups.get(li) else {
                    continue;
                };
                let pairs: Vec<_> = lookup
                    .subtables
                    .into_iter::<PositioningSubtable>()
                    .filter_map(|sub| match sub {
                        PositioningSubtable::Pair(p) => Some(p),
                        _ => None,
                    })
                    .collect();
                if !pairs.is_empty() {
                    kern_pairs.push(pairs);
                }
            }
        }
        Loaded { face, kern_pairs }
    }

    /// The font units per em.
    pub(crate) fn upem(&self) -> f64 {
        self.face.units_per_em() as f64
    }

    /// The glyph for a character, if the face has one (glyph 0, `.notdef`, counts as none).
    pub(crate) fn glyph(&self, c: char) -> Option<GlyphId> {
        self.face.glyph_index(c).filter(|g| g.0 != 0)
    }

    /// The advance of a glyph, in font units.
    pub(crate) fn advance(&self, g: GlyphId) -> f64 {
        self.face.glyph_hor_advance(g).unwrap_or(0) as f64
    }

    /// The kerning between two glyphs, in font units (negative brings them closer).
    ///
    /// Each GPOS lookup adds its first subtable that applies (as HarfBuzz does): a format 1
    /// subtable applies when it lists the pair, a format 2 one when its coverage has `left`.
    pub(crate) fn kerning(&self, left: GlyphId, right: GlyphId) -> f64 {
        if !self.kern_pairs.is_empty() {
            let mut total = 0.0;
            for lookup in &self.kern_pairs {
                total += Self::lookup_kerning(lookup, left, right);
            }
            return total;
        }
        let Some(kern) = self.face.tables().kern else {
            return 0.0;
        };
        kern.subtables
            .into_iter()
            .filter(|s| s.horizontal && !s.variable && !s.has_cross_stream)
            .filter_map(|s| s.glyphs_kerning(left, right))
            .map(|v| v as f64)
            .sum()
    }

    fn lookup_kerning(lookup: &[PairAdjustment<'static>], left: GlyphId, right: GlyphId) -> f64 {
        for p in lookup {
            match p {
                PairAdjustment::Format1 { coverage, sets } => {
                    let Some(i) = coverage.get(left) else {
                        continue;
                    };
                    if let Some((v, _)) = sets.get(i).and_then(|s| s.get(right)) {
                        return v.x_advance as f64;
                    }
                }
                PairAdjustment::Format2 {
                    coverage,
                    classes,
                    matrix,
                } => {
                    if !coverage.contains(left) {
                        continue;
                    }
                    let k = (classes.0.get(left), classes.1.get(right));
                    return matrix.get(k).map_or(0.0, |(v, _)| v.x_advance as f64);
                }
            }
        }
        0.0
    }
}

/// A face as drawn: the file, and what must be synthesised on top of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaceRef {
    /// The font file.
    pub id: FaceId,
    /// Skew the outlines (italic asked, no italic file).
    pub fake_italic: bool,
    /// Embolden the outlines (bold asked, no bold file).
    pub fake_bold: bool,
}

/// Skia's synthetic italic: x += `FAKE_ITALIC_SKEW` * (height above the baseline).
pub const FAKE_ITALIC_SKEW: f64 = 0.25;

impl FaceRef {
    /// The width of the extra stroke of synthetic bold at `size` px: Skia's
    /// `kStdFakeBoldInterp`, 1/24 of the size at 9 px down to 1/32 at 36 px and above.
    pub fn fake_bold_width(size: f64) -> f64 {
        let (k0, k1, v0, v1) = (9.0, 36.0, 1.0 / 24.0, 1.0 / 32.0);
        let r = if size <= k0 {
            v0
        } else if size >= k1 {
            v1
        } else {
            v0 + (v1 - v0) * (size - k0) / (k1 - k0)
        };
        size * r
    }
}

/// Which of our families a CSS family names, if any.
fn family_class(f: &Family) -> Option<Generic> {
    match f {
        Family::Generic(Generic::Serif) => Some(Generic::Serif),
        Family::Generic(Generic::Monospace) => Some(Generic::Monospace),
        Family::Generic(_) => Some(Generic::SansSerif),
        Family::Named(n) => {
            let n = n.to_ascii_lowercase();
            match n.as_str() {
                "arial" | "helvetica" | "helvetica neue" | "liberation sans" | "arimo" => {
                    Some(Generic::SansSerif)
                }
                "times" | "times new roman" | "liberation serif" | "tinos" => Some(Generic::Serif),
                "courier" | "courier new" | "liberation mono" | "cousine" | "consolas"
                | "menlo" | "monaco" | "lucida console" => Some(Generic::Monospace),
                _ => None,
            }
        }
    }
}

/// The face for a font: the first family we have, else Chromium's standard font, Times New
/// Roman (Liberation Serif): `x.font='99px a'` is serif in Chromium 156 (its advances measured
/// 2026-12-23; `@napi-rs/canvas`, whose fontconfig default is a sans face, differs).
pub fn primary_face(spec: &FontSpec) -> FaceRef {
    let class = spec
        .families
        .iter()
        .find_map(family_class)
        .unwrap_or(Generic::Serif);
    let bold = spec.weight >= 600;
    let italic = spec.italic;
    let (id, fake_bold, fake_italic) = match class {
        Generic::Serif => (FaceId::Serif, bold, italic),
        Generic::Monospace => (FaceId::Mono, bold, italic),
        _ if bold => (FaceId::SansBold, false, italic),
        _ if italic => (FaceId::SansItalic, false, false),
        _ => (FaceId::Sans, false, false),
    };
    FaceRef {
        id,
        fake_italic,
        fake_bold,
    }
}

/// The face that draws `c`: `primary` when it has the glyph, else the fallback (with the same
/// synthesis asked of it), else `primary`'s missing-glyph box.
pub fn face_for(primary: FaceRef, c: char) -> (FaceRef, GlyphId) {
    if let Some(g) = primary.id.face().glyph(c) {
        return (primary, g);
    }
    let want_bold = primary.fake_bold || primary.id == FaceId::SansBold;
    let want_italic = primary.fake_italic || primary.id == FaceId::SansItalic;
    if let Some(g) = FaceId::Fallback.face().glyph(c) {
        let f = FaceRef {
            id: FaceId::Fallback,
            fake_bold: want_bold,
            fake_italic: want_italic,
        };
        return (f, g);
    }
    (primary, GlyphId(0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_face_parses_and_has_latin() {
        for id in FaceId::ALL {
            let f = id.face();
            assert!(f.glyph('A').is_some(), "{id:?}");
            assert!(f.upem() >= 1000.0, "{id:?}");
        }
    }

    #[test]
    fn families_resolve() {
        let face = |css: &str| primary_face(&FontSpec::parse(css).unwrap());
        assert_eq!(face("40px Arial").id, FaceId::Sans);
        assert_eq!(face("40px a").id, FaceId::Serif); // unknown: Chromium's standard font
        assert_eq!(face("bold 40px Helvetica").id, FaceId::SansBold);
        assert_eq!(face("italic 40px sans-serif").id, FaceId::SansItalic);
        let bi = face("italic bold 40px Arial");
        assert_eq!(
            (bi.id, bi.fake_italic, bi.fake_bold),
            (FaceId::SansBold, true, false)
        );
        assert_eq!(
            face("40px nothing, Times New Roman, monospace").id,
            FaceId::Serif
        );
        let m = face("bold 40px monospace");
        assert_eq!((m.id, m.fake_bold), (FaceId::Mono, true));
        assert_eq!(face("38px Menlo,Consolas").id, FaceId::Mono);
    }

    #[test]
    fn kerning_of_av_is_liberations() {
        // Liberation Sans kerns A-V by -152 units (GPOS), as Skia's 50.39 px for "AV" at 40 px
        // (against 53.36 px of advances) shows: (53.359375 - 50.390625) * 2048 / 40 = 152.
        let f = FaceId::Sans.face();
        let (a, v) = (f.glyph('A').unwrap(), f.glyph('V').unwrap());
        assert_eq!(f.kerning(a, v), -152.0);
        assert_eq!(f.kerning(a, f.glyph('x').unwrap()), 0.0);
    }

    #[test]
    fn fallback_draws_what_liberation_lacks() {
        let sans = primary_face(&FontSpec::default());
        assert!(FaceId::Sans.face().glyph('☃').is_none());
        let (f, g) = face_for(sans, '☃');
        assert_eq!(f.id, FaceId::Fallback);
        assert_ne!(g.0, 0);
        let (f, g) = face_for(sans, 'A');
        assert_eq!(
            (f.id, g),
            (FaceId::Sans, FaceId::Sans.face().glyph('A').unwrap())
        );
        // Nobody has it: the missing-glyph box of the chosen face.
        assert_eq!(face_for(sans, '中'), (sans, GlyphId(0)));
    }

    #[test]
    fn fake_bold_width_is_skias() {
        assert!((FaceRef::fake_bold_width(9.0) - 9.0 / 24.0).abs() < 1e-12);
        assert!((FaceRef::fake_bold_width(72.0) - 72.0 / 32.0).abs() < 1e-12);
        let mid = FaceRef::fake_bold_width(22.5) / 22.5;
        assert!(mid < 1.0 / 24.0 && mid > 1.0 / 32.0);
    }
}
