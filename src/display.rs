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

mod scale;
use scale::scale_over;

/// The frame's aspect ratio on the site.
pub const FRAME_ASPECT: f64 = 16.0 / 9.0;

/// Renders what the site shows in a `w` x `h` frame (normally 16:9, 1920x1080 for captures).
///
/// The result is opaque. Returns `None` only when `w` or `h` is 0.
pub fn render_frame(x: &Context, w: u32, h: u32) -> Option<Pixmap> {
    let mut out = Pixmap::new(w, h)?;
    render_frame_into(x, &mut out);
    Some(out)
}

/// [`render_frame`] into an existing pixmap, whose size is the frame's: a live view can keep
/// one frame buffer instead of allocating (and page-faulting in) 8 MB a frame.
///
/// The common case, an opaque background under a canvas that is scaled, takes a fast path
/// ([`scale::scale_over`](self)) that computes what tiny-skia's pipeline does, bit for bit (tested against
/// [`render_frame_skia`] on random canvases), with the work per column and per row done once,
/// and the filters through a table per channel where they allow one.
pub fn render_frame_into(x: &Context, out: &mut Pixmap) {
    let (w, h) = (out.width(), out.height());
    let style = x.style();
    if let Some(src) = x.pixmap().filter(|s| s.width() == w && h > 0) {
        let bg = style.background.unwrap_or(crate::color::Color::WHITE);
        if (bg.r, bg.g, bg.b, bg.a) == (255, 255, 255, 255) {
            if let Some(lut) = channel_table(style) {
                straight_over(src, [bg.r, bg.g, bg.b], &lut, out);
                return;
            }
        }
    }
    match (x.pixmap(), fast_path(x, w, h)) {
        (Some(src), Some((scale, box_h))) => {
            let bg = style.background.unwrap_or(crate::color::Color::WHITE);
            let bg = tiny_skia::ColorU8::from_rgba(bg.r, bg.g, bg.b, 255);
            let lut = channel_table(style);
            let (top, rest) = out.data_mut().split_at_mut(4 * (w * box_h) as usize);
            scale_over(src, scale as f32, bg, lut.as_ref(), top, w);
            rest.fill(255);
            if lut.is_none() {
                // Filters that mix channels: the general pass on the rows the canvas covers.
                let mut layer = Pixmap::new(w, box_h).expect("w and box_h are non-zero");
                layer
                    .data_mut()
                    .copy_from_slice(&out.data()[..4 * (w * box_h) as usize]);
                apply_filters(&mut layer, style);
                out.data_mut()[..4 * (w * box_h) as usize].copy_from_slice(layer.data());
            }
        }
        _ => {
            if let Some(f) = render_frame_skia(x, w, h) {
                *out = f;
            }
        }
    }
}

/// The straight path of [`render_frame_into`]: a canvas as wide as the frame (a 1920-wide
/// canvas in a 1920x1080 frame) on the default white background needs no scaling, so each
/// shown pixel is the canvas pixel over the background `bg`, through the filters'
/// per-channel table `lut`, in one pass; the rows below the canvas are the page's white. On
/// white, tiny-skia's low-precision source-over, `s + (d·(255 − a) + 255) >> 8`, is exact, so
/// these are [`render_frame_skia`]'s pixels (tested); other backgrounds take the general path,
/// whose rounding differs.
fn straight_over(src: &Pixmap, bg: [u8; 3], lut: &[u8; 256], out: &mut Pixmap) {
    let w = out.width() as usize;
    let rows = (src.height() as usize).min(out.height() as usize);
    let (top, rest) = out.data_mut().split_at_mut(4 * w * rows);
    let over = |s: u8, d: u8, a: u8| {
        let v = s as u32 + ((d as u32 * (255 - a as u32) + 255) >> 8);
        lut[v.min(255) as usize]
    };
    // Rows in parallel, eight at a time, on the global pool: each pixel depends only on its
    // own canvas pixel, so the split cannot change a pixel.
    // A black pixel of alpha `a` (the photon dweet's ink) shows as `black[a]`: the same sums
    // with the colour at 0, worked out once.
    let black: [[u8; 4]; 256] = std::array::from_fn(|a| {
        let a = a as u8;
        [over(0, bg[0], a), over(0, bg[1], a), over(0, bg[2], a), 255]
    });
    let band = 8 * 4 * w;
    use rayon::prelude::*;
    top.par_chunks_mut(band)
        .zip(src.data()[..4 * w * rows].par_chunks(band))
        .for_each(|(top, src)| {
            for (o, p) in top.chunks_exact_mut(4).zip(src.chunks_exact(4)) {
                let a = p[3];
                if p[0] | p[1] | p[2] == 0 {
                    o.copy_from_slice(&black[a as usize]);
                } else {
                    o[0] = over(p[0], bg[0], a);
                    o[1] = over(p[1], bg[1], a);
                    o[2] = over(p[2], bg[2], a);
                    o[3] = 255;
                }
            }
        });
    rest.fill(255);
}

/// The scale and the box height when [`render_frame_into`] takes its fast path: a canvas with
/// pixels, an opaque background, a scale other than 1, and a box whose every pixel centre is
/// well inside the scaled canvas (so tiny-skia's rect fill covers each one fully).
pub fn fast_path(x: &Context, w: u32, h: u32) -> Option<(f64, u32)> {
    let (cw, ch) = (x.canvas_width(), x.canvas_height());
    x.pixmap()?;
    if cw == 0 || ch == 0 || w == 0 || h == 0 {
        return None;
    }
    let scale = w as f64 / cw as f64;
    let box_h = ((ch as f64 * scale).round() as u32).min(h);
    let opaque = x.style().background.is_none_or(|c| c.a == 255);
    let fits = cw as f64 * scale > w as f64 - 0.49 && ch as f64 * scale > box_h as f64 - 0.49;
    (scale != 1.0 && box_h > 0 && opaque && fits).then_some((scale, box_h))
}

/// [`render_frame`] through tiny-skia's own pipeline (the general path, and the reference the
/// fast path is tested against).
pub fn render_frame_skia(x: &Context, w: u32, h: u32) -> Option<Pixmap> {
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

/// The filters as one table per channel, when every filter acts on each channel alone and in
/// the same way (invert, brightness, contrast) and so commutes with nothing mixing them: the
/// value [`apply_filters`] gives an opaque pixel's channel. `None` for filters that mix
/// channels (grayscale, sepia, saturate, hue-rotate); identity for no filter.
pub fn channel_table(style: &CanvasStyle) -> Option<[u8; 256]> {
    use crate::canvas::style::Filter;
    let separable = style.filters.iter().all(|f| {
        matches!(
            f,
            Filter::Invert(_) | Filter::Brightness(_) | Filter::Contrast(_)
        )
    });
    if !separable {
        return None;
    }
    Some(std::array::from_fn(|v| {
        let c = v as f32 / 255.0;
        quantize(style.filter_rgb([c, c, c])[0])
    }))
}

fn quantize(v: f32) -> u8 {
    (v * 255.0).round().clamp(0.0, 255.0) as u8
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
    if let Some(lut) = channel_table(style) {
        for px in p.pixels_mut() {
            if px.alpha() == 255 {
                let c = |v: u8| lut[v as usize];
                *px = tiny_skia::PremultipliedColorU8::from_rgba(
                    c(px.red()),
                    c(px.green()),
                    c(px.blue()),
                    255,
                )
                .unwrap_or(*px);
            } else {
                *px = filter_pixel(style, *px);
            }
        }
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
        let out = filter_pixel(style, *px);
        last = Some((*px, out));
        *px = out;
    }
}

/// One pixel through the filters, on its straight colour.
fn filter_pixel(
    style: &CanvasStyle,
    px: tiny_skia::PremultipliedColorU8,
) -> tiny_skia::PremultipliedColorU8 {
    let c = px.demultiply();
    let rgb = style.filter_rgb([c.red(), c.green(), c.blue()].map(|v| v as f32 / 255.0));
    let q = quantize;
    tiny_skia::ColorU8::from_rgba(q(rgb[0]), q(rgb[1]), q(rgb[2]), c.alpha()).premultiply()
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

    /// A canvas of random premultiplied pixels (some opaque, some clear, some in between).
    fn noise(w: u32, h: u32, seed: u64) -> Context {
        let mut x = Context::new();
        x.resize(w, h);
        let mut s = seed;
        for p in x.pixels_mut() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = (s >> 24) as u32;
            let a = match v % 4 {
                0 => 0,
                1 => 255,
                _ => (v >> 8) as u8,
            };
            let c = |k: u32| ((v >> k) as u8).min(a);
            *p = tiny_skia::PremultipliedColorU8::from_rgba(c(3), c(11), c(19), a).unwrap();
        }
        x
    }

    #[test]
    fn fast_path_is_tiny_skia_bit_for_bit() {
        let sizes = [
            (128, 1080),
            (200, 50),
            (300, 169),
            (3840, 100),
            (7, 3),
            (1024, 576), // the photon dweet at scale 8: runs of one or two pixels
            (1152, 648), // scale 9
        ];
        let styles = [
            "filter:invert(1",
            "",
            "filter:invert(0.3)",
            "filter:brightness(1.4) contrast(0.7)",
            "filter:grayscale(1)",
            "background:#123456;filter:invert(1)",
            "background:transparent",
        ];
        let mut fast = 0;
        for (k, &(w, h)) in sizes.iter().enumerate() {
            for (j, css) in styles.iter().enumerate() {
                let mut x = noise(w, h, (k * 10 + j) as u64);
                x.set_style(css);
                let a = render_frame(&x, 1920, 1080).unwrap();
                let b = render_frame_skia(&x, 1920, 1080).unwrap();
                let bad = a.pixels().iter().zip(b.pixels()).position(|(p, q)| p != q);
                assert!(
                    bad.is_none(),
                    "{w}x{h} {css:?}: first difference at {bad:?}"
                );
                fast += fast_path(&x, 1920, 1080).is_some() as u32;
            }
        }
        assert_eq!(fast, 7 * 6); // all but the transparent background
                                 // Black ink only, as the photon dweet draws: the grey-background shortcut.
        for css in [
            "filter:invert(1",
            "background:#808080",
            "background:#102030",
        ] {
            let mut x = noise(128, 1080, 7);
            for p in x.pixels_mut() {
                *p = tiny_skia::PremultipliedColorU8::from_rgba(0, 0, 0, p.alpha() / 3).unwrap();
            }
            x.set_style(css);
            assert!(fast_path(&x, 1920, 1080).is_some());
            let a = render_frame(&x, 1920, 1080).unwrap();
            let b = render_frame_skia(&x, 1920, 1080).unwrap();
            assert!(a.data() == b.data(), "black ink, {css:?}");
        }
        // Smaller frames, as a window shows them: upscaled, and shown smaller than the canvas
        // (the photon dweet at scales 8 and 15 in a 960-wide window).
        for (w, h, fw, fh) in [
            (128, 1080, 640, 360),
            (1024, 576, 960, 540),
            (1920, 1080, 960, 540),
            (1920, 1080, 1283, 722),
        ] {
            for css in ["filter:invert(1", "", "background:#102030"] {
                let mut x = noise(w, h, 99 + w as u64);
                x.set_style(css);
                assert_eq!(
                    render_frame(&x, fw, fh).unwrap().data(),
                    render_frame_skia(&x, fw, fh).unwrap().data(),
                    "{w}x{h} in {fw}x{fh}, {css:?}"
                );
            }
        }
    }

    #[test]
    fn straight_path_is_tiny_skia_bit_for_bit() {
        // A canvas as wide as the frame, as the photon dweet draws at scale 15.
        for (k, (w, h)) in [(1920, 975), (1920, 1200), (640, 300)]
            .into_iter()
            .enumerate()
        {
            for (j, css) in [
                "filter:invert(1",
                "",
                "background:#123456;filter:invert(0.3)",
                "filter:brightness(1.4) contrast(0.7)",
            ]
            .into_iter()
            .enumerate()
            {
                let mut x = noise(w, h, (k * 7 + j) as u64);
                if j == 0 {
                    for p in x.pixels_mut() {
                        let a = p.alpha();
                        *p = tiny_skia::PremultipliedColorU8::from_rgba(0, 0, 0, a).unwrap();
                    }
                }
                x.set_style(css);
                let fh = w * 9 / 16;
                let a = render_frame(&x, w, fh).unwrap();
                let b = render_frame_skia(&x, w, fh).unwrap();
                let bad = a.pixels().iter().zip(b.pixels()).position(|(p, q)| p != q);
                assert!(
                    bad.is_none(),
                    "{w}x{h} {css:?}: first difference at {bad:?}"
                );
            }
        }
    }

    #[test]
    fn round_even_is_ties_to_even() {
        for k in 0..=2550 * 4 {
            let v = k as f32 / 40.0;
            assert_eq!(scale::round_even(v), v.round_ties_even(), "{v}");
        }
        let r = scale::round_even;
        assert_eq!((r(0.5), r(1.5), r(2.5)), (0.0, 2.0, 2.0));
    }

    #[test]
    fn filter_table_is_the_filter() {
        let mut x = Context::new();
        for css in [
            "filter:invert(1",
            "filter:invert(0.4) brightness(2)",
            "filter:contrast(3)",
        ] {
            x.set_style(css);
            let lut = channel_table(x.style()).unwrap();
            for v in 0..=255u8 {
                let p = tiny_skia::PremultipliedColorU8::from_rgba(v, 255 - v, v / 2, 255).unwrap();
                let q = filter_pixel(x.style(), p);
                assert_eq!(
                    [q.red(), q.green(), q.blue(), q.alpha()],
                    [
                        lut[v as usize],
                        lut[255 - v as usize],
                        lut[v as usize / 2],
                        255
                    ]
                );
            }
        }
        x.set_style("filter:sepia(1)");
        assert!(channel_table(x.style()).is_none());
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
