//! Pixels in and out: `getImageData` and `putImageData` (`drawImage` is in [`super::draw_image`];
//! [`Context::pixels_mut`] is the direct pixel buffer).
//!
//! `ImageData` holds straight (non-premultiplied) RGBA bytes, as in the browser; the canvas
//! stores premultiplied pixels, so `putImageData` then `getImageData` loses precision at low
//! alpha exactly as it does in the browser, while `getImageData` then `putImageData` gives back
//! the same premultiplied pixels.
//!
//! Unlike the drawing calls, these take WebIDL `long` arguments, not `unrestricted double`:
//! each number is truncated toward zero and wrapped to 32 bits (JavaScript's ToInt32), and NaN
//! and the infinities become 0. So `putImageData(d, NaN, 0)` writes at `(0, 0)`, as in the
//! browser, rather than being ignored.

use super::Context;
use crate::jsnum::to_int32;

/// `ImageData`: a width, a height and straight RGBA bytes, row-major.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImageData {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width*height*4` bytes of straight RGBA.
    pub data: Vec<u8>,
}

impl Context {
    /// `x.getImageData(sx, sy, sw, sh)`: straight RGBA of a canvas area; pixels outside the
    /// canvas are transparent black. A negative size extends left/up, as in Chrome.
    ///
    /// The arguments are `long`s (see the module doc). `None` where the browser throws: a size
    /// that converts to 0 (`IndexSizeError`), or an area past [`super::MAX_AREA`] (a range error).
    pub fn get_image_data(&self, sx: f64, sy: f64, sw: f64, sh: f64) -> Option<ImageData> {
        let (sx, sy, sw, sh) = (
            to_int32(sx) as i64,
            to_int32(sy) as i64,
            to_int32(sw) as i64,
            to_int32(sh) as i64,
        );
        if sw == 0 || sh == 0 {
            return None;
        }
        let (x0, w) = if sw < 0 { (sx + sw, -sw) } else { (sx, sw) };
        let (y0, h) = if sh < 0 { (sy + sh, -sh) } else { (sy, sh) };
        let (w, h) = (w as u64, h as u64);
        if w * h > super::MAX_AREA {
            return None;
        }
        let mut data = vec![0u8; (w * h * 4) as usize];
        if let Some(p) = self.pixmap() {
            for j in 0..h as i64 {
                for i in 0..w as i64 {
                    let (px, py) = (x0 + i, y0 + j);
                    if px < 0 || py < 0 || px >= p.width() as i64 || py >= p.height() as i64 {
                        continue;
                    }
                    let c = p
                        .pixel(px as u32, py as u32)
                        .expect("in bounds")
                        .demultiply();
                    let o = ((j as u64 * w + i as u64) * 4) as usize;
                    data[o..o + 4].copy_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
                }
            }
        }
        Some(ImageData {
            width: w as u32,
            height: h as u32,
            data,
        })
    }

    /// `x.putImageData(img, dx, dy)`: writes the pixels as they are, premultiplied (no
    /// blending, no transform, no `globalAlpha`); pixels falling outside the canvas are
    /// dropped. `dx`, `dy` are `long`s (see the module doc). An `ImageData` whose buffer does
    /// not hold `width*height*4` bytes is ignored.
    pub fn put_image_data(&mut self, img: &ImageData, dx: f64, dy: f64) {
        if img.data.len() != (img.width as usize * img.height as usize * 4) {
            return;
        }
        let Some(p) = self.pixmap_mut() else { return };
        let (pw, ph) = (p.width() as i64, p.height() as i64);
        let (dx, dy) = (to_int32(dx) as i64, to_int32(dy) as i64);
        let stride = pw as usize;
        let pixels = p.pixels_mut();
        for j in 0..img.height as i64 {
            for i in 0..img.width as i64 {
                let (px, py) = (dx + i, dy + j);
                if px < 0 || py < 0 || px >= pw || py >= ph {
                    continue;
                }
                let o = ((j * img.width as i64 + i) * 4) as usize;
                let d = &img.data[o..o + 4];
                let c = tiny_skia::ColorU8::from_rgba(d[0], d[1], d[2], d[3]).premultiply();
                pixels[py as usize * stride + px as usize] = c;
            }
        }
    }
}
