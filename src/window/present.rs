//! Puts the site's view of the canvas into the window's pixels, fast where it matters.
//!
//! The faithful path is [`crate::display::render_frame`] at the letterboxed size, then
//! [`crate::display::blit_letterboxed`]: two tiny-skia compositing passes into a frame-sized
//! pixmap, then a copy. When the canvas is shown at its own size (a 1920-wide canvas in a
//! 1920x1080 frame: a fullscreen window on a 1080p screen) and no CSS filter mixes channels, that is just
//! "the pixels over the background over white", through the filter when it acts on each channel
//! alone (`invert`, `brightness`, `contrast`: the photon dweet at scale 15 in a 1080p window),
//! which [`draw`] does in one pass straight into the `0RGB` buffer: measured in a release build on this project's loaded 2-core machine,
//! 5.5 ms instead of 40 ms a frame at 1920x1080, the difference between 60 Hz and 25 Hz. It is a named
//! choice for speed that gives the same pixels (tested: identical on a white background, at
//! most 1 level apart on a coloured one, from rounding). Scaled frames go through the display's
//! own bilinear scaler ([`crate::display`]'s `scale` pass), which computes tiny-skia's
//! `draw_pixmap` bit for bit but several times faster. They render
//! into a frame pixmap the [`Presenter`] keeps between frames
//! ([`crate::display::render_frame_into`]), instead of allocating (and page-faulting in) a new
//! one each frame: 8 MB a frame at 1920x1080.
//!
//! The window's buffer is sized by [`buffer_size`]: the window's size, or nothing when a side
//! is 0 (minimised), and at most [`MAX_BUFFER_PIXELS`] (an 8K screen's), so a window of
//! 30000x30000 (X11 allows up to 32767 a side) does not ask for a 3.6 GB buffer and as much
//! again for the frame. A window past that gets a buffer of the window's aspect scaled down to
//! the cap; softbuffer shows a buffer smaller than the window in its top-left corner, so the
//! letterboxed view is drawn there and the rest of the window is left undrawn.

use crate::canvas::Context;
use crate::display::{blit_letterboxed, letterbox, render_frame_into};
use std::num::NonZeroU32;
use tiny_skia::Pixmap;

const WHITE: u32 = 0x00FF_FFFF;

/// The most pixels in the window's buffer: an 8K screen's, 7680x4320 (133 MB of `u32`).
pub const MAX_BUFFER_PIXELS: u64 = 7680 * 4320;

/// The buffer size for a window of `w` x `h` physical pixels: `None` when a side is 0 (winit
/// reports 0x0 for a minimised window on some platforms; softbuffer cannot have a 0 side).
/// Past [`MAX_BUFFER_PIXELS`], both sides are scaled down by the same factor (rounded down,
/// at least 1), so the buffer keeps the window's aspect and holds at most that many pixels.
pub fn buffer_size(w: u32, h: u32) -> Option<(NonZeroU32, NonZeroU32)> {
    let (nw, nh) = (NonZeroU32::new(w)?, NonZeroU32::new(h)?);
    let area = w as u64 * h as u64;
    if area <= MAX_BUFFER_PIXELS {
        return Some((nw, nh));
    }
    let k = (MAX_BUFFER_PIXELS as f64 / area as f64).sqrt();
    let side = |v: u32| ((v as f64 * k).floor() as u32).clamp(1, v);
    let (mut bw, mut bh) = (side(w), side(h));
    // A side rounded up to 1 (a window thousands of times wider than high) leaves the other
    // side to hold the cap alone.
    if bw as u64 * bh as u64 > MAX_BUFFER_PIXELS {
        if bh == 1 {
            bw = MAX_BUFFER_PIXELS as u32;
        } else {
            bh = MAX_BUFFER_PIXELS as u32;
        }
    }
    Some((NonZeroU32::new(bw)?, NonZeroU32::new(bh)?))
}

/// Draws frames into the window's buffer, keeping the frame pixmap of the scaled path from
/// one frame to the next (reallocated only when the letterboxed frame's size changes).
#[derive(Debug, Default)]
pub struct Presenter {
    frame: Option<Pixmap>,
}

impl Presenter {
    /// A presenter with no frame buffer yet.
    pub fn new() -> Self {
        Presenter::default()
    }

    /// Draws the 16:9 view of `x` letterboxed over white into a `w` x `h` buffer of
    /// `0x00RRGGBB` pixels (`buf.len()` must be `w*h`; nothing is drawn otherwise, or when `w`
    /// or `h` is 0). The same pixels as [`draw`], which allocates a frame each call.
    pub fn draw(&mut self, x: &Context, buf: &mut [u32], w: u32, h: u32) {
        if buf.len() != w as usize * h as usize {
            return;
        }
        let Some((ox, oy, fw, fh)) = letterbox(w, h) else {
            return;
        };
        let lut = crate::display::channel_table(x.style());
        match (x.pixmap(), lut) {
            (Some(src), Some(lut)) if src.width() == fw => {
                buf.fill(WHITE);
                draw_unscaled(
                    x,
                    src,
                    &lut,
                    buf,
                    w as usize,
                    (ox as usize, oy as usize),
                    fh,
                );
            }
            _ => {
                let fits = |p: &Pixmap| (p.width(), p.height()) == (fw, fh);
                if !self.frame.as_ref().is_some_and(fits) {
                    self.frame = Pixmap::new(fw, fh);
                }
                if let Some(frame) = &mut self.frame {
                    render_frame_into(x, frame);
                    blit_letterboxed(frame, buf, w, h, (ox, oy));
                }
            }
        }
    }

    #[cfg(test)]
    /// The size of the kept frame pixmap, if there is one.
    pub fn frame_size(&self) -> Option<(u32, u32)> {
        self.frame.as_ref().map(|p| (p.width(), p.height()))
    }
}

#[cfg(test)]
/// [`Presenter::draw`] with a fresh presenter: one frame, its pixmap allocated and dropped.
pub fn draw(x: &Context, buf: &mut [u32], w: u32, h: u32) {
    Presenter::new().draw(x, buf, w, h);
}

/// `v / 255`, rounded, for `v` up to 255 * 255.
#[inline]
fn div255(v: u32) -> u32 {
    let v = v + 128;
    (v + (v >> 8)) >> 8
}

/// The canvas at scale 1, top-aligned and cropped to the frame's height `fh`, over its CSS
/// background over the page's white, through its filters' per-channel table `lut` (identity
/// for no filter; `invert` for the photon dweet).
fn draw_unscaled(
    x: &Context,
    src: &tiny_skia::Pixmap,
    lut: &[u8; 256],
    buf: &mut [u32],
    stride: usize,
    (ox, oy): (usize, usize),
    fh: u32,
) {
    let cw = src.width() as usize;
    let rows = (src.height() as usize).min(fh as usize);
    let bg = x.style().background.unwrap_or(crate::color::Color::WHITE);
    let over_white = |c: u8| div255(c as u32 * bg.a as u32) + 255 - bg.a as u32;
    let back = [over_white(bg.r), over_white(bg.g), over_white(bg.b)];
    // A black pixel of alpha `a` shows as `black[a]`: the same sums with the colour at 0.
    let black: [u32; 256] = std::array::from_fn(|a| {
        let k = 255 - a as u32;
        let c = |i: usize| lut[div255(back[i] * k).min(255) as usize] as u32;
        (c(0) << 16) | (c(1) << 8) | c(2)
    });
    // Rows in parallel on the global pool: each shown pixel depends on its canvas pixel alone.
    use rayon::prelude::*;
    buf[oy * stride..]
        .par_chunks_mut(stride)
        .zip(src.data().par_chunks_exact(cw * 4))
        .take(rows)
        .for_each(|(line, row)| {
            let out = &mut line[ox..][..cw];
            for (d, p) in out.iter_mut().zip(row.chunks_exact(4)) {
                if p[0] | p[1] | p[2] == 0 {
                    *d = black[p[3] as usize]; // the photon dweet's black ink
                    continue;
                }
                // Premultiplied over the opaque background: c + back * (255 - alpha) / 255.
                let k = 255 - p[3] as u32;
                let c =
                    |i: usize| lut[(p[i] as u32 + div255(back[i] * k)).min(255) as usize] as u32;
                *d = (c(0) << 16) | (c(1) << 8) | c(2);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::display::render_frame;

    /// The faithful path, for comparison.
    fn faithful(x: &Context, w: u32, h: u32) -> Vec<u32> {
        let (ox, oy, fw, fh) = letterbox(w, h).unwrap();
        let mut buf = vec![0; (w * h) as usize];
        blit_letterboxed(&render_frame(x, fw, fh).unwrap(), &mut buf, w, h, (ox, oy));
        buf
    }

    fn max_diff(a: &[u32], b: &[u32]) -> u32 {
        a.iter()
            .zip(b)
            .map(|(p, q)| {
                [0, 8, 16]
                    .iter()
                    .map(|s| ((p >> s) & 0xff).abs_diff((q >> s) & 0xff))
                    .max()
                    .unwrap()
            })
            .max()
            .unwrap()
    }

    fn canvases() -> Vec<(&'static str, Context)> {
        let mut out = Vec::new();
        let mut d = Context::new();
        crate::dweets::default::frame(0.7, &mut d);
        out.push(("default dweet", d));
        let mut g = Context::new();
        for i in 0..40 {
            let i = i as f64;
            g.set_fill_style(format!(
                "rgba({},{},{},{})",
                i * 6.0,
                255.0 - i * 5.0,
                i * 3.0,
                0.2 + i / 60.0
            ));
            g.fill_rect(i * 47.0, i * 23.0, 300.0 - i, 200.0 + i * 3.0);
        }
        out.push(("translucent rects", g));
        let mut small = Context::new();
        small.set_canvas_width(128.0); // 128x1080: its top 128x72 fill the frame
        for i in 0..16 {
            small.set_fill_style(if i % 2 == 0 { "#000" } else { "#f80" });
            small.fill_rect(i as f64 * 8.0, 0.0, 8.0, 72.0);
        }
        out.push(("128x1080", small));
        let mut wide = Context::new();
        wide.resize(200, 50); // leaves a white band under it
        wide.style_mut().set("background", "#ff0");
        wide.set_fill_style("rgba(0,0,255,0.5)");
        wide.fill_rect(20.0, 10.0, 100.0, 30.0);
        out.push(("200x50 on yellow", wide));
        let mut back = Context::new();
        back.style_mut().set("background", "rgba(0,128,255,0.6)");
        back.set_fill_style("rgba(255,0,0,0.3)");
        back.fill_rect(100.0, 100.0, 800.0, 600.0);
        out.push(("1920x1080 on translucent blue", back));
        out
    }

    #[test]
    fn matches_the_faithful_path_to_one_level() {
        for (name, x) in canvases() {
            for (w, h) in [
                (960, 540),
                (1920, 1080),
                (800, 300),
                (400, 300),
                (2500, 1500),
                (3, 2),
                (1, 1),
            ] {
                let mut fast = vec![0; (w * h) as usize];
                draw(&x, &mut fast, w, h);
                let want = faithful(&x, w, h);
                let d = max_diff(&fast, &want);
                assert!(d <= 1, "{name} at {w}x{h}: differs by {d}");
            }
        }
    }

    #[test]
    fn full_size_is_exact_and_filters_take_the_faithful_path() {
        let (_, x) = canvases().swap_remove(1);
        let mut fast = vec![0; 1920 * 1080];
        draw(&x, &mut fast, 1920, 1080);
        assert_eq!(fast, faithful(&x, 1920, 1080));
        let mut f = Context::new();
        f.fill_rect(0.0, 0.0, 10.0, 10.0);
        f.set_style("filter:invert(1");
        let mut fast = vec![0; 96 * 54];
        draw(&f, &mut fast, 96, 54);
        assert_eq!(fast, faithful(&f, 96, 54));
        assert_eq!(fast[96 * 20 + 50], 0, "inverted white is black");
    }

    #[test]
    fn a_kept_frame_gives_the_pixels_of_a_fresh_one() {
        // One presenter through canvases and sizes, some revisited, some scaled (the kept
        // pixmap) and some not: each frame equals the allocating faithful path's.
        let mut p = Presenter::new();
        let sizes = [
            (960, 540),
            (800, 300),
            (960, 540),
            (1920, 1080),
            (3, 2),
            (960, 540),
        ];
        for (name, x) in canvases() {
            for (w, h) in sizes {
                let mut kept = vec![0; (w * h) as usize];
                p.draw(&x, &mut kept, w, h);
                let mut fresh = vec![0; (w * h) as usize];
                draw(&x, &mut fresh, w, h);
                assert_eq!(kept, fresh, "{name} at {w}x{h}");
                let d = max_diff(&kept, &faithful(&x, w, h));
                assert!(d <= 1, "{name} at {w}x{h}: differs by {d}");
            }
        }
        // The kept frame follows the letterboxed size; a 0 side keeps it as it was.
        let x = Context::new();
        let mut buf = vec![0; 800 * 300];
        p.draw(&x, &mut buf, 800, 300);
        assert_eq!(p.frame_size(), Some((533, 300)));
        p.draw(&x, &mut [], 0, 300);
        assert_eq!(p.frame_size(), Some((533, 300)));
    }

    #[test]
    fn buffer_sizes_are_capped_and_zero_means_hidden() {
        let size = |w, h| buffer_size(w, h).map(|(a, b)| (a.get(), b.get()));
        assert_eq!(size(0, 0), None);
        assert_eq!(size(0, 540), None);
        assert_eq!(size(960, 0), None);
        for (w, h) in [
            (1, 1),
            (960, 540),
            (4000, 3000),
            (7680, 4320),
            (32767, 1000),
        ] {
            assert_eq!(size(w, h), Some((w, h)), "under the cap: as the window");
        }
        let cap = MAX_BUFFER_PIXELS;
        for (w, h) in [
            (30000, 30000),
            (32767, 32767),
            (7681, 4320),
            (32767, 2000),
            (u32::MAX, 1),
            (1, u32::MAX),
            (u32::MAX, 3),
            (u32::MAX, u32::MAX),
        ] {
            let (bw, bh) = size(w, h).unwrap();
            let area = bw as u64 * bh as u64;
            assert!(area <= cap && bw <= w && bh <= h, "{w}x{h} -> {bw}x{bh}");
            assert!(
                area as f64 >= 0.99 * cap as f64,
                "{w}x{h} -> {bw}x{bh}: uses the cap"
            );
            if bw > 1 && bh > 1 {
                let (a, b) = (w as f64 / h as f64, bw as f64 / bh as f64);
                assert!(
                    (a / b - 1.0).abs() < 0.01,
                    "{w}x{h} -> {bw}x{bh}: aspect kept"
                );
            }
        }
        assert_eq!(size(30000, 30000), Some((5760, 5760)));
    }

    #[test]
    fn a_wrong_buffer_size_draws_nothing() {
        let x = Context::new();
        let mut buf = vec![7; 10];
        draw(&x, &mut buf, 4, 4);
        draw(&x, &mut buf, 0, 10);
        assert!(buf.iter().all(|&p| p == 7));
    }
}
