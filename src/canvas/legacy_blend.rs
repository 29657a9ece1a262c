//! Skia's legacy 32-bit blending of a solid colour (`SkARGB32_Blitter`), and `fillRect`'s edge
//! coverage (`SkScan::AntiFillRect`), as Chrome's software canvas computes them.
//!
//! For a solid colour drawn `source-over` on a premultiplied N32 canvas, Skia does not use its
//! raster pipeline (which tiny-skia ports): `SkBlitter::UseLegacyBlitter` picks the old
//! integer blitters. Their arithmetic, measured against Node + `@napi-rs/canvas`
//! (tests/canvas/legacy_blend_node.rs, byte for byte):
//!
//! - the paint colour: `a = round(round(alpha * 255) * globalAlpha)` and each channel
//!   premultiplied with [`mul_div_255_round`] ([`paint_color`]);
//! - a pixel under coverage `aa` (0..=255): the colour scaled by `(aa + 1) >> 8`-style
//!   `SkAlphaMulQ`, `sc = (c * (aa + 1)) >> 8` per channel (full coverage keeps `c`), then
//!   `d' = sc + ((d * (256 - sc_a)) >> 8)` per channel ([`blend_px`]).
//!
//! The truncating `>> 8` is what lets a fade trail (`rgba(0,0,0,.1)` every frame) reach 0,
//! where the raster pipeline's rounding stops at 18. [`fill_rect_dot8`] is `antifilldot8` of
//! `SkScan_Antihair.cpp`: the rect's edges in 24.8 fixed point, partial columns and rows with
//! their fractional coverage, the inside blended a row at a time ([`blend_span`], written so
//! that LLVM vectorises it).

use crate::color::Color;

/// `SkMulDiv255Round(a, b)`: `a * b / 255`, rounded (exact for 8-bit inputs).
#[inline]
pub(crate) fn mul_div_255_round(a: u32, b: u32) -> u32 {
    let p = a * b + 128;
    (p + (p >> 8)) >> 8
}

/// The premultiplied paint colour `[r, g, b, a]` Skia blends for `color` under `globalAlpha`
/// (`global_alpha` in 0..=1, as the setter keeps it).
pub(crate) fn paint_color(color: Color, global_alpha: f64) -> [u8; 4] {
    let a = (color.a as f64 * global_alpha).round().clamp(0.0, 255.0) as u32;
    let m = |c: u8| mul_div_255_round(c as u32, a) as u8;
    [m(color.r), m(color.g), m(color.b), a as u8]
}

/// The colour scaled by coverage `aa` (`SkAlphaMulQ(c, SkAlpha255To256(aa))`); 255 keeps it.
#[inline]
fn scale(src: [u8; 4], aa: u8) -> [u8; 4] {
    if aa == 255 {
        return src;
    }
    let s = aa as u16 + 1;
    src.map(|c| ((c as u16 * s) >> 8) as u8)
}

/// Blends `src` (premultiplied) over one pixel `d` with coverage `aa`.
#[inline]
pub(crate) fn blend_px(d: &mut [u8], src: [u8; 4], aa: u8) {
    let sc = scale(src, aa);
    let inv = 256 - sc[3] as u16;
    for k in 0..4 {
        d[k] = sc[k].wrapping_add(((d[k] as u16 * inv) >> 8) as u8);
    }
}

/// Blends `src` at full coverage over a run of pixels (`row` holds whole RGBA pixels).
pub(crate) fn blend_span(row: &mut [u8], src: [u8; 4]) {
    match src[3] {
        0 => return,
        255 => {
            // Two pixels a store: an opaque span is a fill (a full-canvas shape is 8 MB).
            let one = u32::from_le_bytes(src) as u64;
            let two = (one | one << 32).to_le_bytes();
            let mut chunks = row.chunks_exact_mut(8);
            for ch in &mut chunks {
                ch.copy_from_slice(&two);
            }
            for px in chunks.into_remainder().chunks_exact_mut(4) {
                px.copy_from_slice(&src);
            }
            return;
        }
        _ => {}
    }
    const N: usize = 32;
    let inv = 256 - src[3] as u16;
    let pat: [u8; N] = std::array::from_fn(|i| src[i % 4]);
    let mut chunks = row.chunks_exact_mut(N);
    for ch in &mut chunks {
        for k in 0..N {
            ch[k] = pat[k].wrapping_add(((ch[k] as u16 * inv) >> 8) as u8);
        }
    }
    for (k, d) in chunks.into_remainder().iter_mut().enumerate() {
        *d = pat[k].wrapping_add(((*d as u16 * inv) >> 8) as u8);
    }
}

/// How many bytes `cov` starts with that equal `v`: eight at a time, since a mask's rows are
/// mostly long runs of 0 and 255.
#[inline]
pub(crate) fn run_of(cov: &[u8], v: u8) -> usize {
    let pat = u64::from_le_bytes([v; 8]);
    let word = |w: &[u8]| u64::from_le_bytes(w.try_into().unwrap_or([0; 8])) ^ pat;
    let mut k = 0;
    // 32 bytes at a time while they all match (a full-canvas shape's rows are 1920 bytes of
    // 255), then word by word to the first that does not.
    for w in cov.chunks_exact(32) {
        if word(&w[..8]) | word(&w[8..16]) | word(&w[16..24]) | word(&w[24..]) != 0 {
            break;
        }
        k += 32;
    }
    let cov = &cov[k..];
    let mut words = cov.chunks_exact(8);
    for w in &mut words {
        let diff = u64::from_le_bytes(w.try_into().unwrap_or([0; 8])) ^ pat;
        if diff != 0 {
            return k + (diff.trailing_zeros() / 8) as usize;
        }
        k += 8;
    }
    k + words.remainder().iter().take_while(|&&a| a == v).count()
}

/// Blends `src` over a run of pixels, pixel `i` with coverage `cov[i]` (a scanline of a mask).
/// Runs of full coverage go through [`blend_span`].
pub(crate) fn blend_coverage(row: &mut [u8], src: [u8; 4], cov: &[u8]) {
    let n = cov.len().min(row.len() / 4);
    let cov = &cov[..n];
    let mut i = 0;
    while i < n {
        match cov[i] {
            0 => i += run_of(&cov[i..], 0),
            255 => {
                let end = i + run_of(&cov[i..], 255);
                blend_span(&mut row[i * 4..end * 4], src);
                i = end;
            }
            aa => {
                blend_px(&mut row[i * 4..i * 4 + 4], src, aa);
                i += 1;
            }
        }
    }
}

/// A premultiplied RGBA8 canvas to blend into: `data` is `width * height * 4` bytes.
pub(crate) struct Target<'a> {
    /// The pixels, row after row.
    pub data: &'a mut [u8],
    /// Pixels a row.
    pub width: usize,
}

impl Target<'_> {
    fn px(&mut self, x: i32, y: i32) -> &mut [u8] {
        let i = (y as usize * self.width + x as usize) * 4;
        &mut self.data[i..i + 4]
    }

    /// Pixels `x0..x1` of row `y` at coverage `aa`.
    fn run(&mut self, x0: i32, x1: i32, y: i32, src: [u8; 4], aa: u8) {
        if x0 >= x1 || aa == 0 {
            return;
        }
        let base = y as usize * self.width * 4;
        let row = &mut self.data[base + x0 as usize * 4..base + x1 as usize * 4];
        if aa == 255 {
            blend_span(row, src);
        } else {
            blend_span(row, scale(src, aa));
        }
    }

    fn one(&mut self, x: i32, y: i32, src: [u8; 4], aa: u32) {
        if aa != 0 {
            blend_px(self.px(x, y), src, aa.min(255) as u8);
        }
    }
}

/// `SkAlphaMul(value, alpha256)`.
#[inline]
fn alpha_mul(v: i32, a: i32) -> u32 {
    ((v * a) >> 8) as u32
}

/// One row of a rect whose top or bottom edge is fractional: `do_scanline` (coverage `alpha`).
fn scanline(t: &mut Target, l: i32, y: i32, r: i32, alpha: i32, src: [u8; 4]) {
    if (l >> 8) == ((r - 1) >> 8) {
        t.one(l >> 8, y, src, alpha_mul(alpha, r - l));
        return;
    }
    let mut left = l >> 8;
    if l & 0xFF != 0 {
        t.one(left, y, src, alpha_mul(alpha, 256 - (l & 0xFF)));
        left += 1;
    }
    let rite = r >> 8;
    t.run(left, rite, y, src, alpha.min(255) as u8);
    if r & 0xFF != 0 {
        t.one(rite, y, src, alpha_mul(alpha, r & 0xFF));
    }
}

/// Fills the rect `l, t, r, b` (24.8 fixed point, already inside the canvas) with `src`, as
/// Skia's `antifilldot8` does.
pub(crate) fn fill_rect_dot8(tg: &mut Target, l: i32, t: i32, r: i32, b: i32, src: [u8; 4]) {
    if l >= r || t >= b || src[3] == 0 {
        return;
    }
    let mut top = t >> 8;
    if top == ((b - 1) >> 8) {
        scanline(tg, l, top, r, b - t - 1, src);
        return;
    }
    if t & 0xFF != 0 {
        scanline(tg, l, top, r, 256 - (t & 0xFF), src);
        top += 1;
    }
    let bot = b >> 8;
    for y in top..bot {
        let mut left = l >> 8;
        if left == ((r - 1) >> 8) {
            tg.one(left, y, src, (r - l - 1) as u32);
            continue;
        }
        if l & 0xFF != 0 {
            tg.one(left, y, src, (256 - (l & 0xFF)) as u32);
            left += 1;
        }
        let rite = r >> 8;
        tg.run(left, rite, y, src, 255);
        if r & 0xFF != 0 {
            tg.one(rite, y, src, (r & 0xFF) as u32);
        }
    }
    if b & 0xFF != 0 {
        scanline(tg, l, bot, r, b & 0xFF, src);
    }
}

/// A device-space coordinate (already clamped to the canvas) in 24.8 fixed point, as Skia gets
/// there: to 16.16 by truncation (`SkScalarToFixed`), then rounded to 24.8 (`SkFixedToFDot8`).
pub(crate) fn to_dot8(v: f32) -> i32 {
    let fixed = (v * 65536.0) as i32;
    (fixed + 0x80) >> 8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mul_div_255_round_is_exact_rounding() {
        for a in 0..=255u32 {
            for b in 0..=255u32 {
                let want = ((a * b) as f64 / 255.0).round() as u32;
                assert_eq!(mul_div_255_round(a, b), want, "{a}*{b}");
            }
        }
    }

    #[test]
    fn paint_colour_folds_global_alpha_in_8_bits() {
        let c = Color {
            r: 200,
            g: 100,
            b: 50,
            a: 77,
        };
        assert_eq!(paint_color(c, 1.0), [60, 30, 15, 77]);
        // round(77 * 0.5) = 39 (38.5 rounds up)
        assert_eq!(paint_color(c, 0.5), [31, 15, 8, 39]);
        assert_eq!(paint_color(c, 0.0)[3], 0);
    }

    /// One fill of `rgba(0,0,0,.1)` over the whole span, `n` times, from white.
    fn fade(n: usize) -> u8 {
        let black = paint_color(
            Color {
                r: 0,
                g: 0,
                b: 0,
                a: 26,
            },
            1.0,
        );
        let mut row = [255u8; 4 * 40];
        for _ in 0..n {
            blend_span(&mut row, black);
        }
        assert!(row.chunks(4).all(|p| p == &row[..4]), "every pixel alike");
        row[0]
    }

    #[test]
    fn a_fade_trail_reaches_black() {
        assert_eq!(fade(1), 229, "255 * 230 >> 8");
        assert_eq!(fade(200), 0);
        // tiny-skia's pipeline rounds instead, and the fade stops at 9.
        let mut p = tiny_skia::Pixmap::new(4, 1).unwrap();
        p.fill(tiny_skia::Color::WHITE);
        let mut paint = tiny_skia::Paint::default();
        paint.set_color_rgba8(0, 0, 0, 26);
        let r = tiny_skia::Rect::from_xywh(0.0, 0.0, 4.0, 1.0).unwrap();
        for _ in 0..200 {
            p.fill_rect(r, &paint, tiny_skia::Transform::identity(), None);
        }
        assert_eq!(p.data()[0], 9, "tiny-skia's own fade");
    }

    #[test]
    fn partial_coverage_scales_the_colour_first() {
        // rgba(200,100,50,.3) at coverage 128 over mid grey.
        let src = paint_color(
            Color {
                r: 200,
                g: 100,
                b: 50,
                a: 77,
            },
            1.0,
        );
        let mut d = [127u8, 127, 127, 255];
        blend_px(&mut d, src, 128);
        // sc = src * 129 >> 8 = [30, 15, 7, 38]; d' = sc + 127 * 218 >> 8 = sc + 108
        assert_eq!(d, [138, 123, 115, 255]);
        let mut e = [127u8, 127, 127, 255];
        blend_px(&mut e, src, 0);
        assert_eq!(e, [127, 127, 127, 255], "no coverage, no change");
        let mut f = [1u8, 2, 3, 4];
        blend_px(&mut f, [9, 8, 7, 255], 255);
        assert_eq!(f, [9, 8, 7, 255], "opaque at full coverage replaces");
    }

    #[test]
    fn run_of_counts_the_leading_run() {
        let mut seed = 11u32;
        for len in 0..40 {
            for _ in 0..50 {
                let cov: Vec<u8> = (0..len)
                    .map(|_| {
                        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                        [0u8, 255, 255, 255, 7][(seed >> 24) as usize % 5]
                    })
                    .collect();
                for v in [0u8, 255] {
                    let want = cov.iter().take_while(|&&a| a == v).count();
                    assert_eq!(run_of(&cov, v), want, "{cov:?} {v}");
                }
            }
        }
        // Long runs (read 32 bytes at a time) broken at every place, or not at all.
        for len in [31, 32, 33, 64, 100, 1920] {
            for at in (0..len).step_by(7).chain([len]) {
                let mut cov = vec![255u8; len];
                if at < len {
                    cov[at] = 254;
                }
                assert_eq!(run_of(&cov, 255), at, "{len} {at}");
                assert_eq!(run_of(&cov, 0), 0);
            }
        }
    }

    #[test]
    fn blend_span_equals_blend_px_everywhere() {
        let mut seed = 7u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 24) as u8
        };
        for (a, n) in [
            (1u8, 37),
            (26, 37),
            (127, 37),
            (128, 37),
            (200, 37),
            (254, 37),
            (255, 37),
            (255, 2),
            (255, 8),
            (255, 9),
        ] {
            let src = [a / 3, a / 2, a, a];
            let mut row: Vec<u8> = (0..4 * n).map(|_| next()).collect();
            let mut want = row.clone();
            blend_span(&mut row, src);
            for px in want.chunks_exact_mut(4) {
                blend_px(px, src, 255);
            }
            assert_eq!(row, want, "alpha {a}");
        }
    }

    #[test]
    fn blend_coverage_equals_blend_px_per_pixel() {
        let cov: Vec<u8> = (0..40)
            .map(|i| [0, 255, 255, 7, 128, 255, 0, 254][i % 8])
            .collect();
        let src = [10, 20, 30, 60];
        let mut row: Vec<u8> = (0..160).map(|i| (i * 37 % 256) as u8).collect();
        let mut want = row.clone();
        blend_coverage(&mut row, src, &cov);
        for (px, &aa) in want.chunks_exact_mut(4).zip(&cov) {
            blend_px(px, src, aa);
        }
        assert_eq!(row, want);
    }

    #[test]
    fn rect_edges_get_their_fractional_coverage() {
        // x 1.25..3.5, y 0.5..2: left column 3/4, right 1/2, top row 1/2.
        let mut data = vec![0u8; 5 * 3 * 4];
        let mut t = Target {
            data: &mut data,
            width: 5,
        };
        let (l, tp, r, b) = (to_dot8(1.25), to_dot8(0.5), to_dot8(3.5), to_dot8(2.0));
        assert_eq!((l, tp, r, b), (320, 128, 896, 512));
        fill_rect_dot8(&mut t, l, tp, r, b, [0, 0, 0, 255]);
        let a = |x: usize, y: usize| data[(y * 5 + x) * 4 + 3];
        assert_eq!(
            [a(0, 1), a(1, 1), a(2, 1), a(3, 1), a(4, 1)],
            [0, 192, 255, 128, 0]
        );
        // top row: coverage 128 times the columns' (SkAlphaMul, truncating)
        assert_eq!([a(1, 0), a(2, 0), a(3, 0)], [96, 128, 64]);
        assert_eq!(a(2, 2), 0, "nothing below the bottom edge");
    }
}
