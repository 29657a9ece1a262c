//! `drawImage` of the canvas under a scale and a translation, as Chrome's software canvas
//! draws it: Skia's legacy bitmap shader (`SkBitmapProcState`), not its raster pipeline.
//!
//! For an image drawn `source-over`, bilinearly, with a matrix that only scales and translates,
//! Skia's `SkBlitter::UseLegacyBlitter` picks the old 32-bit shader blitter, and the image
//! shader's context samples with `filter_scale` and `S32_alpha_D32_filter_DX`:
//!
//! - the device rectangle is the destination mapped by the transform in `f32`, each edge
//!   rounded with `floor(x + 0.5)` (`SkScan::FillRect`);
//! - each span of at most 127 pixels (`maxCountForBufferSize`) maps its first pixel's centre
//!   through the inverse matrix (`f32`) into 32.32 fixed point, less half a pixel, and steps by
//!   the inverse scale in 32.32 (`SkBitmapProcStateAutoMapper`, `SkFractionalInt`);
//! - a sample takes the pixels at `floor` and `floor + 1` of its 16.16 position (clamped to the
//!   image) and the top four bits of the fraction as the weight of the second: the 2x2
//!   neighbours weighted in sixteenths, summed and shifted down by 8 (truncated);
//! - `globalAlpha` scales the sample by `alpha + 1`, shifted down by 8, and the result is
//!   blended with `d' = s + (d * (256 - s_a)) >> 8` ([`super::legacy_blend::blend_px`]).
//!
//! The four-bit weights and the truncations are what set these pixels apart from an exact
//! bilinear sample: a feedback dweet (`x.drawImage(c, -5, 5, 1930, 1085)` every frame) drifts
//! from Chromium's picture a little more each frame with an exact one. Measured against
//! Chromium 156 on a 64x64 probe (docs/browsers.md).

use super::legacy_blend::blend_px;
use tiny_skia::Pixmap;

/// Pixels a span maps from a fresh start (`maxCountForBufferSize` of Skia's 128-word buffer
/// for a scaled, filtered image).
const SPAN: i32 = 127;

/// The image-to-device matrix of a scale and translation, in `f32` as Skia holds it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ScaleTranslate {
    pub sx: f32,
    pub sy: f32,
    pub tx: f32,
    pub ty: f32,
}

/// `f32 * 2^32` truncated to 32.32 fixed point (`SkFloatToFixed3232`, saturating).
fn to_3232(v: f32) -> i64 {
    let v = v * 4_294_967_296.0;
    if v.is_nan() {
        0
    } else {
        v as i64
    }
}

/// A sample position in 16.16 fixed point → its two pixels (clamped to `0..=max`) and the
/// weight of the second, in sixteenths.
#[inline]
fn taps(f: i32, max: i32) -> (usize, usize, u16) {
    let i0 = (f >> 16).clamp(0, max);
    let i1 = (f.wrapping_add(1 << 16) >> 16).clamp(0, max);
    (i0 as usize, i1 as usize, ((f >> 12) & 0xF) as u16)
}

/// Draws `image` (premultiplied RGBA, the canvas as it was before the call) into `dst` under
/// `m`, covering the device rectangle `rect` (left, top, right, bottom in device pixels,
/// already rounded and clipped to `dst`), with the paint alpha `alpha` (0..=255).
pub(crate) fn draw(
    dst: &mut Pixmap,
    image: &Pixmap,
    m: ScaleTranslate,
    rect: (i32, i32, i32, i32),
    alpha: u8,
) {
    // The inverse matrix, as SkMatrix inverts a scale and translation.
    let (ix, iy) = (1.0f32 / m.sx, 1.0f32 / m.sy);
    let (itx, ity) = (-m.tx * ix, -m.ty * iy);
    let dx = to_3232(ix);
    let (max_x, max_y) = (image.width() as i32 - 1, image.height() as i32 - 1);
    let iw = image.width() as usize;
    let src = image.data();
    let alpha_scale = alpha as u16 + 1;
    let dw = dst.width() as usize;
    let out = dst.data_mut();
    let (l, t, r, b) = rect;
    for y in t..b {
        let py = (y as f32 + 0.5) * iy + ity;
        let fy = (to_3232(py).wrapping_sub(1 << 31) >> 16) as i32;
        let (y0, y1, wy) = taps(fy, max_y);
        let (row0, row1) = (&src[y0 * iw * 4..][..iw * 4], &src[y1 * iw * 4..][..iw * 4]);
        let mut x = l;
        while x < r {
            let n = SPAN.min(r - x);
            let px = (x as f32 + 0.5) * ix + itx;
            let mut fx = to_3232(px).wrapping_sub(1 << 31);
            for k in x..x + n {
                let (x0, x1, wx) = taps((fx >> 16) as i32, max_x);
                fx = fx.wrapping_add(dx);
                let mut s = [0u8; 4];
                for (c, sc) in s.iter_mut().enumerate() {
                    let lerp = |row: &[u8]| {
                        row[x0 * 4 + c] as u16 * (16 - wx) + row[x1 * 4 + c] as u16 * wx
                    };
                    let v = (lerp(row0) * (16 - wy) + lerp(row1) * wy) >> 8;
                    *sc = if alpha_scale < 256 {
                        ((v * alpha_scale) >> 8) as u8
                    } else {
                        v as u8
                    };
                }
                let o = (y as usize * dw + k as usize) * 4;
                blend_px(&mut out[o..o + 4], s, 255);
            }
            x += n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_weighs_its_neighbours_in_sixteenths_and_truncates() {
        // Chromium 156 read back 19 where an exact bilinear sample gives 19.886 (and rounds to
        // 20): `drawImage(c, -5, 5, 1930, 1085)` over columns of red 0, 4, 8, ... at dest 0.
        let mut image = Pixmap::new(64, 4).unwrap();
        for (i, px) in image.data_mut().chunks_exact_mut(4).enumerate() {
            px.copy_from_slice(&[((i % 64) * 4) as u8, 0, 0, 255]);
        }
        let mut dst = Pixmap::new(64, 4).unwrap();
        let (sx, sy) = (1930.0f32 / 1920.0, 1085.0f32 / 1080.0);
        let m = ScaleTranslate {
            sx,
            sy,
            tx: -5.0,
            ty: 5.0,
        };
        draw(&mut dst, &image, m, (0, 0, 4, 1), 255);
        let reds: Vec<u8> = dst.data().chunks_exact(4).take(4).map(|p| p[0]).collect();
        assert_eq!(reds, [19, 23, 27, 31]);
    }

    #[test]
    fn global_alpha_scales_by_alpha_plus_one_and_blends_with_truncation() {
        let mut image = Pixmap::new(2, 2).unwrap();
        image.fill(tiny_skia::Color::from_rgba8(200, 100, 50, 255));
        let mut dst = Pixmap::new(2, 2).unwrap();
        dst.fill(tiny_skia::Color::from_rgba8(10, 20, 30, 255));
        let m = ScaleTranslate {
            sx: 2.0,
            sy: 2.0,
            tx: 0.0,
            ty: 0.0,
        };
        draw(&mut dst, &image, m, (0, 0, 2, 2), 178); // globalAlpha .7
                                                      // s = c * 179 >> 8; d' = s + d * (256 - s_a) >> 8.
        let s = |c: u16| (c * 179) >> 8;
        let want = |c: u16, d: u16| (s(c) + ((d * (256 - s(255))) >> 8)) as u8;
        assert_eq!(
            &dst.data()[..4],
            &[want(200, 10), want(100, 20), want(50, 30), want(255, 255)]
        );
    }
}
