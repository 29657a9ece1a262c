//! Headless capture: run a dweet to the asked frames and write each as a PNG.
//!
//! A captured frame is the site's 1920x1080 view ([`crate::display`]): scaled, cropped, over
//! white, with `c.style` applied. `raw` writes the canvas bitmap itself at its own size, as
//! straight RGBA. PNG encoding is tiny-skia's (the `png` crate), which is deterministic: the
//! same dweet and frames give byte-identical files on every run. Files are written whole or
//! not at all ([`crate::atomic_write`]). Progress, written paths and the dweet's error lines
//! go to the caller as [`Event`]s; nothing here prints.

use crate::atomic_write::write_atomic;
use crate::canvas::Context;
use crate::event::Event;
use crate::runner::Runner;
use anyhow::{bail, Context as _, Result};
use std::path::{Path, PathBuf};

/// The PNG bytes of the current frame: the site's 1920x1080 view, or with `raw` the bitmap.
pub fn frame_png(x: &Context, raw: bool) -> Result<Vec<u8>> {
    let pixmap = if raw {
        match x.pixmap() {
            Some(p) => p.clone(),
            None => bail!(
                "the canvas is empty ({}x{}): there is no bitmap to write",
                x.canvas_width(),
                x.canvas_height()
            ),
        }
    } else {
        crate::display::render_site_frame(x)
    };
    encode_png(&pixmap).context("encoding PNG")
}

/// `pixmap` as PNG bytes: tiny-skia's [`tiny_skia::Pixmap::encode_png`], byte for byte. That
/// demultiplies a copy of the pixels first; an opaque pixmap (every site-view frame: the page
/// is white under the canvas) is its own demultiplied copy, so it is written as it is, without
/// the 8 MB copy a 1080p frame would take.
pub fn encode_png(pixmap: &tiny_skia::Pixmap) -> Result<Vec<u8>, png::EncodingError> {
    if !pixmap.pixels().iter().all(|p| p.alpha() == 255) {
        return pixmap.encode_png();
    }
    // The encoder settings of tiny-skia 0.12's `encode_png`.
    let mut data = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut data, pixmap.width(), pixmap.height());
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(pixmap.data())?;
    }
    Ok(data)
}

/// The file name of frame `n` of dweet `name`: `NAME-000090.png`.
pub fn frame_file_name(name: &str, n: u64) -> String {
    format!("{name}-{n:06}.png")
}

/// The file name of a raw (canvas bitmap) frame: `NAME-000090-raw.png`, so a raw capture into
/// the same directory never overwrites the site-view PNGs.
pub fn raw_frame_file_name(name: &str, n: u64) -> String {
    format!("{name}-{n:06}-raw.png")
}

/// What [`capture_with`] writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaptureOptions {
    /// The name files are saved under ([`frame_file_name`]).
    pub name: String,
    /// The frames to write (any order; duplicates are written once).
    pub frames: Vec<u64>,
    /// The directory, created if missing.
    pub out_dir: PathBuf,
    /// Write the canvas bitmap at its own size ([`raw_frame_file_name`]) instead of the site's
    /// 1920x1080 view.
    pub raw: bool,
}

impl CaptureOptions {
    /// Site-view frames of `name` into `out_dir`.
    pub fn new(name: &str, frames: &[u64], out_dir: impl Into<PathBuf>) -> Self {
        CaptureOptions {
            name: name.to_string(),
            frames: frames.to_vec(),
            out_dir: out_dir.into(),
            raw: false,
        }
    }

    /// The same, writing raw canvas bitmaps.
    pub fn raw(mut self, raw: bool) -> Self {
        self.raw = raw;
        self
    }

    /// The path frame `n` is written to.
    pub fn path_of(&self, n: u64) -> PathBuf {
        self.out_dir.join(if self.raw {
            raw_frame_file_name(&self.name, n)
        } else {
            frame_file_name(&self.name, n)
        })
    }
}

/// The positional form of [`capture_with`], kept for callers that use it.
pub fn capture(
    runner: &mut Runner,
    name: &str,
    frames: &[u64],
    out_dir: &Path,
    raw: bool,
    on_event: impl FnMut(Event),
) -> Result<Vec<PathBuf>> {
    capture_with(
        runner,
        &CaptureOptions::new(name, frames, out_dir).raw(raw),
        on_event,
    )
}

/// Runs `runner` from where it is through the largest of `opts.frames`, writing each asked
/// frame to [`CaptureOptions::path_of`]. Returns the paths written, in order. `on_event` is
/// told the progress (frames called of the last frame + 1), each dweet error line as the run's
/// error log keeps it, and each path as soon as it is written. Frames already passed are an
/// error.
pub fn capture_with(
    runner: &mut Runner,
    opts: &CaptureOptions,
    mut on_event: impl FnMut(Event),
) -> Result<Vec<PathBuf>> {
    let (name, frames, out_dir, raw) = (&opts.name, &opts.frames[..], &opts.out_dir, opts.raw);
    let Some(&last) = frames.iter().max() else {
        return Ok(Vec::new());
    };
    if let Some(&first) = frames.iter().min() {
        if first < runner.next_frame() {
            bail!("frame {first} has already been run");
        }
    }
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("creating output directory {}", out_dir.display()))?;
    let mut wanted: Vec<u64> = frames.to_vec();
    wanted.sort_unstable();
    wanted.dedup();
    // What a killed run (SIGKILL, a power cut) left half-written of these frames.
    for &n in &wanted {
        let p = out_dir.join(frame_file_name(name, n));
        let _ = std::fs::remove_file(p.with_extension("png.partial"));
    }
    let mut written = Vec::new();
    let mut errors = Vec::new();
    let frame_limit = runner.frame_limit();
    for &n in &wanted {
        runner.run_to(n + 1, |r| {
            on_event(Event::Progress {
                done: r.n + 1,
                total: last + 1,
            });
            if let Some(e) = &r.error {
                errors.push((r.n, e.clone()));
            }
            if let Some(f) = &r.refused {
                let more = if f.count > 1 {
                    format!(" ({} requests refused in this frame)", f.count)
                } else {
                    String::new()
                };
                errors.push((r.n, format!("{}{more}", f.first)));
            }
            if r.over_limit {
                let secs = r.elapsed.as_secs_f64();
                let limit = if frame_limit == crate::runner::FRAME_LIMIT {
                    "dwitter's 4.1 s frame limit".to_string()
                } else {
                    format!("the {} s frame limit", frame_limit.as_secs_f64())
                };
                errors.push((r.n, format!("the call took {secs:.1} s, over {limit}: the dweet is paused, as the site pauses it (u is no longer called)")));
            }
        });
        for (fe, e) in errors.drain(..) {
            if let Some(line) = runner.errors.record(e.as_str()) {
                on_event(Event::DweetError {
                    name: name.to_string(),
                    frame: fe,
                    line,
                });
            }
        }
        let png = frame_png(runner.context(), raw).with_context(|| format!("frame {n}"))?;
        let path = opts.path_of(n);
        write_atomic(&path, &png)
            .with_context(|| format!("writing frame {n} to {}", path.display()))?;
        on_event(Event::Written(path.clone()));
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(frame_file_name("default", 90), "default-000090.png");
    }

    #[test]
    fn png_bytes_are_tiny_skias() {
        // An opaque pixmap takes the copy-free path, a translucent one tiny-skia's own; both
        // must give tiny-skia's bytes.
        let mut p = tiny_skia::Pixmap::new(37, 11).unwrap();
        for (i, px) in p.data_mut().chunks_mut(4).enumerate() {
            px.copy_from_slice(&[(i * 7) as u8, (i * 13) as u8, (i * 29) as u8, 255]);
        }
        assert_eq!(encode_png(&p).unwrap(), p.encode_png().unwrap());
        p.data_mut()[3 + 4 * 5] = 128;
        p.data_mut()[4 * 5] = 100;
        assert_eq!(encode_png(&p).unwrap(), p.encode_png().unwrap());
    }
}
