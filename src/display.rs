//! How the page shows a canvas: the frame a viewer sees, for the window and for captures.
//!
//! dwitter.net shows the canvas with `canvas { width: 100%; background: white }` inside a 16:9
//! frame with `overflow: hidden`. So the canvas, whatever its size, is scaled to the frame's
//! width keeping its own aspect ratio, with smooth (bilinear) filtering, top-aligned; what falls
//! below the frame is cropped, and a band the canvas does not reach shows the page's white. The
//! canvas's own CSS ([`CanvasStyle`]) applies here: its `background` (default white) sits under
//! the pixels, and its `filter` applies to both, but not to the uncovered band.
//!
//! A 128x1080 canvas therefore shows its top 128x72 pixels, filling the frame.

use crate::canvas::{CanvasStyle, Context};
use tiny_skia::{FilterQuality, Pixmap, PixmapPaint, Transform};

/// The frame's aspect ratio on the site.
pub const FRAME_ASPECT: f64 = 16.0 / 9.0;

/// Renders what the site shows in a `w` x `h` frame (normally 16:9, 1920x1080 for captures).
///
/// The result is opaque. Returns `None` only when `w` or `h` is 0.
pub fn render_frame(x: &Context, w: u32, h: u32) -> Option<Pixmap> {
    let mut out = Pixmap::new(w, h)?;
    out.fill(tiny_skia::Color::WHITE);
    let (cw, ch) = (x.canvas_width(), x.canvas_height());
    if cw == 0 || ch == 0 {
        return Some(out); // an empty canvas has no box: all page white
    }
    let scale = w as f64 / cw as f64;
    // The element's box: the full frame width, and its height at the canvas's aspect, cropped.
    let box_h = ((ch as f64 * scale).round() as u32).min(h);
    if box_h == 0 {
        return Some(out);
    }
    let style = x.style();
    let mut layer = Pixmap::new(w, box_h)?;
    let bg = style.background.unwrap_or(crate::color::Color::WHITE);
    layer.fill(bg.to_skia());
    if let Some(src) = x.pixmap() {
        if scale == 1.0 {
            let pp = PixmapPaint::default();
            layer.draw_pixmap(0, 0, src.as_ref(), &pp, Transform::identity(), None);
        } else {
            let pp = PixmapPaint {
                quality: FilterQuality::Bilinear,
                ..PixmapPaint::default()
            };
            let ts = Transform::from_scale(scale as f32, scale as f32);
            layer.draw_pixmap(0, 0, src.as_ref(), &pp, ts, None);
        }
    }
    apply_filters(&mut layer, style);
    out.draw_pixmap(
        0,
        0,
        layer.as_ref(),
        &PixmapPaint::default(),
        Transform::identity(),
        None,
    );
    Some(out)
}

/// The site's 1920x1080 view of the canvas: what `capture` writes and `S` saves.
pub fn render_site_frame(x: &Context) -> Pixmap {
    render_frame(x, 1920, 1080).expect("1920x1080 is non-zero")
}

/// Applies the element's CSS filters to a layer, in place, on straight colours.
pub fn apply_filters(p: &mut Pixmap, style: &CanvasStyle) {
    if style.filters.is_empty() {
        return;
    }
    // Most frames have few distinct colours per run of pixels: cache the last one.
    let mut last: Option<(
        tiny_skia::PremultipliedColorU8,
        tiny_skia::PremultipliedColorU8,
    )> = None;
    for px in p.pixels_mut() {
        if let Some((from, to)) = last {
            if from == *px {
                *px = to;
                continue;
            }
        }
        let c = px.demultiply();
        let rgb = style.filter_rgb([c.red(), c.green(), c.blue()].map(|v| v as f32 / 255.0));
        let q = |v: f32| (v * 255.0).round().clamp(0.0, 255.0) as u8;
        let out =
            tiny_skia::ColorU8::from_rgba(q(rgb[0]), q(rgb[1]), q(rgb[2]), c.alpha()).premultiply();
        last = Some((*px, out));
        *px = out;
    }
}

/// Where a frame of the site's 16:9 aspect sits, letterboxed, inside a `w` x `h` window:
/// `(x, y, width, height)`. `None` when the window has no area.
pub fn letterbox(w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    if w == 0 || h == 0 {
        return None;
    }
    let (fw, fh) = if (w as f64) / (h as f64) > FRAME_ASPECT {
        (((h as f64) * FRAME_ASPECT).round() as u32, h)
    } else {
        (w, ((w as f64) / FRAME_ASPECT).round() as u32)
    };
    let (fw, fh) = (fw.clamp(1, w), fh.clamp(1, h));
    Some(((w - fw) / 2, (h - fh) / 2, fw, fh))
}

/// Packs an opaque frame into softbuffer's `0x00RRGGBB` pixels, letterboxed over white into a
/// `w` x `h` buffer. `buf.len()` must be `w*h`.
pub fn blit_letterboxed(frame: &Pixmap, buf: &mut [u32], w: u32, h: u32, at: (u32, u32)) {
    buf.fill(0x00FF_FFFF);
    let (ox, oy) = at;
    for (j, row) in frame.pixels().chunks(frame.width() as usize).enumerate() {
        let y = oy as usize + j;
        if y >= h as usize {
            break;
        }
        let start = y * w as usize + ox as usize;
        let n = row.len().min(w as usize - ox as usize);
        for (d, s) in buf[start..start + n].iter_mut().zip(row) {
            // Opaque over white: c + (255 - alpha) per channel.
            let k = 255 - s.alpha() as u32;
            *d = ((s.red() as u32 + k) << 16)
                | ((s.green() as u32 + k) << 8)
                | (s.blue() as u32 + k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgb(p: &Pixmap, x: u32, y: u32) -> [u8; 3] {
        let c = p.pixel(x, y).unwrap();
        [c.red(), c.green(), c.blue()]
    }

    #[test]
    fn transparent_shows_white_and_full_size_is_exact() {
        let mut x = Context::new();
        x.set_fill_style("#102030");
        x.fill_rect(10.0, 10.0, 5.0, 5.0);
        let f = render_site_frame(&x);
        assert_eq!(rgb(&f, 0, 0), [255, 255, 255]);
        assert_eq!(rgb(&f, 12, 12), [0x10, 0x20, 0x30]);
    }

    #[test]
    fn small_canvas_shows_its_top_16_9_part() {
        let mut x = Context::new();
        x.set_canvas_width(128.0); // 128x1080: the top 128x72 fill the frame
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 128.0, 72.0);
        x.set_fill_style("blue");
        x.fill_rect(0.0, 72.0, 128.0, 1008.0);
        let f = render_site_frame(&x);
        assert_eq!(rgb(&f, 960, 540), [255, 0, 0]);
        assert_eq!(rgb(&f, 5, 1070), [255, 0, 0]); // 1070/15 = 71.3: still row 71
        assert_eq!(rgb(&f, 1919, 0), [255, 0, 0]);
    }

    #[test]
    fn wide_canvas_leaves_a_white_band() {
        let mut x = Context::new();
        x.resize(200, 50); // box height 1920*50/200 = 480
        x.set_fill_style("black");
        x.fill_rect(0.0, 0.0, 200.0, 50.0);
        let f = render_site_frame(&x);
        assert_eq!(rgb(&f, 100, 100), [0, 0, 0]);
        assert_eq!(rgb(&f, 100, 500), [255, 255, 255]);
    }

    #[test]
    fn invert_applies_to_the_background_not_the_band() {
        let mut x = Context::new();
        x.resize(200, 50);
        x.set_style("filter:invert(1");
        let f = render_site_frame(&x);
        assert_eq!(rgb(&f, 100, 100), [0, 0, 0]); // white background, inverted
        assert_eq!(rgb(&f, 100, 600), [255, 255, 255]); // page band, untouched
        x.style_mut().set("background", "#ff0");
        x.style_mut().set("filter", "none");
        let f = render_site_frame(&x);
        assert_eq!(rgb(&f, 100, 100), [255, 255, 0]);
        // The bitmap itself is never changed by style.
        assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    }

    #[test]
    fn letterbox_keeps_16_9() {
        assert_eq!(letterbox(1920, 1080), Some((0, 0, 1920, 1080)));
        assert_eq!(letterbox(1920, 1200), Some((0, 60, 1920, 1080)));
        assert_eq!(letterbox(400, 100), Some((111, 0, 178, 100)));
        assert_eq!(letterbox(0, 100), None);
        assert_eq!(letterbox(1, 1), Some((0, 0, 1, 1)));
    }
}
