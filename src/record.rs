//! Recording: a dweet's frames as an animated GIF (the image-rs `gif` crate) or APNG (the
//! `png` crate), deterministically, from the site's 60 Hz clock.
//!
//! The dweet always runs on the site's clock (`t = n/60`); a recording samples it at `fps`
//! frames a second: output frame `k` is the canvas after call `floor(k·60/fps)`, in the site's
//! 1920x1080 view ([`crate::display`], `c.style` applied) scaled to the chosen width. An APNG
//! keeps every pixel and any whole fps up to 60 (its default). A GIF's delays are whole
//! hundredths of a second and browsers slow a delay under 2/100 s to 1/10 s, so GIF records at
//! 50 fps or less (default 50); its colours are quantised per frame (NeuQuant, deterministic).
//!
//! Files are written under a temporary name beside the target and renamed at the end, so a
//! failure (a missing folder, a full disk) leaves no half-written file. [`LiveRecorder`] is
//! the window's: it streams a GIF while the window runs.

use crate::canvas::Context;
use crate::runner::Runner;
use anyhow::{bail, Context as _, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use tiny_skia::Pixmap;

/// The two animated formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Animated GIF (`.gif`).
    Gif,
    /// Animated PNG (`.png` or `.apng`).
    Apng,
}

impl Format {
    /// The format a file name asks for, by its extension.
    pub fn from_path(p: &Path) -> Result<Format> {
        match p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("gif") => Ok(Format::Gif),
            Some("png" | "apng") => Ok(Format::Apng),
            _ => bail!(
                "{}: name the recording .gif (animated GIF) or .png/.apng (animated PNG)",
                p.display()
            ),
        }
    }

    /// The default frame rate: 60 for APNG, 50 for GIF.
    pub fn default_fps(self) -> u32 {
        match self {
            Format::Gif => 50,
            Format::Apng => 60,
        }
    }

    /// The highest frame rate the format can show faithfully.
    pub fn max_fps(self) -> u32 {
        self.default_fps()
    }
}

/// What to record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// The format.
    pub format: Format,
    /// How long, in seconds of the site's clock.
    pub seconds: f64,
    /// Frames a second in the file (`None`: [`Format::default_fps`]).
    pub fps: Option<u32>,
    /// The width of each frame in pixels (16 to 1920); the height keeps 16:9.
    pub width: u32,
}

impl RecordOptions {
    /// `seconds` of `format` at its default fps and `width`.
    pub fn new(format: Format, seconds: f64, width: u32) -> Self {
        RecordOptions {
            format,
            seconds,
            fps: None,
            width,
        }
    }

    /// The frame rate used.
    pub fn fps(&self) -> u32 {
        self.fps.unwrap_or(self.format.default_fps())
    }

    /// The frame height: `width`·9/16, rounded.
    pub fn height(&self) -> u32 {
        ((self.width as f64) * 9.0 / 16.0).round().max(1.0) as u32
    }

    /// Checks the options, with a message that says what to pass.
    pub fn check(&self) -> Result<()> {
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 3600.0) {
            bail!(
                "--seconds must be more than 0 and at most 3600, not {}",
                self.seconds
            );
        }
        let (fps, max) = (self.fps(), self.format.max_fps());
        if fps == 0 || fps > max {
            bail!(
                "--fps {fps}: {} records at 1 to {max} frames a second{}",
                match self.format {
                    Format::Gif => "a GIF",
                    Format::Apng => "an APNG",
                },
                if self.format == Format::Gif {
                    " (GIF delays are in 1/100 s; browsers slow shorter ones); use .png for 60"
                } else {
                    ""
                }
            );
        }
        if !(16..=1920).contains(&self.width) {
            bail!("--width must be from 16 to 1920 pixels, not {}", self.width);
        }
        if self.frames().len() > 100_000 {
            bail!("that is more than 100000 frames");
        }
        Ok(())
    }

    /// The call of `u` (frame number) each output frame shows: `floor(k·60/fps)`.
    pub fn frames(&self) -> Vec<u64> {
        let fps = self.fps().max(1) as f64;
        let count = (self.seconds * fps).round().max(1.0) as u64;
        (0..count)
            .map(|k| (k as f64 * 60.0 / fps).floor() as u64)
            .collect()
    }
}

/// What was recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordSummary {
    /// Frames in the file.
    pub frames: u64,
    /// Frame width.
    pub width: u32,
    /// Frame height.
    pub height: u32,
}

/// The site's view of the canvas, scaled to `width` x `height` (bicubic). At 1920x1080 it is
/// exactly what `dweet capture` writes.
pub fn scaled_frame(x: &Context, width: u32, height: u32) -> Result<Pixmap> {
    let site = crate::display::render_site_frame(x);
    if (width, height) == (site.width(), site.height()) {
        return Ok(site);
    }
    let mut out = Pixmap::new(width, height).context("allocating a frame")?;
    let paint = tiny_skia::PixmapPaint {
        quality: tiny_skia::FilterQuality::Bicubic,
        ..Default::default()
    };
    let ts = tiny_skia::Transform::from_scale(
        width as f32 / site.width() as f32,
        height as f32 / site.height() as f32,
    );
    out.draw_pixmap(0, 0, site.as_ref(), &paint, ts, None);
    Ok(out)
}

/// An open animated encoder.
enum Encoder<W: Write> {
    Gif(gif::Encoder<W>, u32, u64),
    Apng(png::Writer<W>),
}

impl<W: Write> Encoder<W> {
    fn new(w: W, format: Format, width: u32, height: u32, fps: u32, frames: u64) -> Result<Self> {
        Ok(match format {
            Format::Gif => {
                let mut e =
                    gif::Encoder::new(w, width as u16, height as u16, &[]).map_err(gif_err)?;
                e.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
                Encoder::Gif(e, fps, 0)
            }
            Format::Apng => {
                let mut e = png::Encoder::new(w, width, height);
                e.set_color(png::ColorType::Rgba);
                e.set_depth(png::BitDepth::Eight);
                e.set_animated(frames as u32, 0)?;
                e.set_frame_delay(1, fps as u16)?;
                Encoder::Apng(e.write_header()?)
            }
        })
    }

    /// Adds one frame (opaque RGBA: the site's view is drawn over white).
    fn push(&mut self, frame: &Pixmap) -> Result<()> {
        match self {
            Encoder::Gif(e, fps, k) => {
                let mut rgba = frame.data().to_vec();
                let mut f = gif::Frame::from_rgba_speed(
                    frame.width() as u16,
                    frame.height() as u16,
                    &mut rgba,
                    10,
                );
                // Whole hundredths that add up to k/fps seconds.
                let at = |k: u64| ((k as f64) * 100.0 / *fps as f64).round() as u64;
                f.delay = (at(*k + 1) - at(*k)) as u16;
                *k += 1;
                e.write_frame(&f).map_err(gif_err)?;
            }
            Encoder::Apng(w) => w.write_image_data(frame.data())?,
        }
        Ok(())
    }

    /// Ends the file; a GIF gives its writer back (an APNG's writer is consumed by `png`).
    fn finish(self) -> Result<Option<W>> {
        match self {
            Encoder::Gif(e, ..) => e.into_inner().map(Some).map_err(gif_err),
            Encoder::Apng(w) => {
                w.finish()?;
                Ok(None)
            }
        }
    }
}

fn gif_err(e: gif::EncodingError) -> anyhow::Error {
    match e {
        gif::EncodingError::Io(io) => anyhow::Error::new(io),
        other => anyhow::anyhow!("encoding GIF: {other}"),
    }
}

/// Records `runner` (from frame 0) into `w`. `on_frame(done, total)` is told each frame as it
/// is encoded (for a progress bar).
pub fn record<W: Write>(
    runner: &mut Runner,
    opts: &RecordOptions,
    mut w: W,
    mut on_frame: impl FnMut(u64, u64),
) -> Result<RecordSummary> {
    opts.check()?;
    if runner.next_frame() != 0 {
        bail!(
            "a recording starts at frame 0; this runner is at frame {}",
            runner.next_frame()
        );
    }
    let plan = opts.frames();
    let (width, height) = (opts.width, opts.height());
    let total = plan.len() as u64;
    let mut enc = Encoder::new(&mut w, opts.format, width, height, opts.fps(), total)?;
    for (k, &n) in plan.iter().enumerate() {
        runner.run_to(n + 1, |_| {});
        let frame = scaled_frame(runner.context(), width, height)?;
        enc.push(&frame)?;
        on_frame(k as u64 + 1, total);
    }
    enc.finish()?;
    w.flush()?;
    Ok(RecordSummary {
        frames: total,
        width,
        height,
    })
}

/// The temporary name a recording is written under before it is renamed into place.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}

/// Fails unless `path`'s folder exists (a recording never creates folders).
fn check_folder(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!(
            "cannot write {}: the folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}

/// Writes through [`partial_path`] and a rename; on failure removes the partial file.
fn write_via_partial<T>(
    path: &Path,
    f: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<T>,
) -> Result<T> {
    check_folder(path)?;
    let tmp = partial_path(path);
    let run = || -> Result<T> {
        let file =
            std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut w = std::io::BufWriter::new(file);
        let v = f(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)?;
        Ok(v)
    };
    let r = run();
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.with_context(|| format!("writing {}", path.display()))
}

/// Records `runner` into the file `path` ([`record`]); the format comes from `opts`.
pub fn record_file(
    runner: &mut Runner,
    opts: &RecordOptions,
    path: &Path,
    on_frame: impl FnMut(u64, u64),
) -> Result<RecordSummary> {
    opts.check()?;
    write_via_partial(path, |w| record(runner, opts, w, on_frame))
}

/// The window's recorder: a GIF streamed to a partial file while the window runs, at 50 fps
/// of the dweet's clock, renamed into place by [`LiveRecorder::finish`].
pub struct LiveRecorder {
    path: PathBuf,
    enc: Option<Encoder<std::io::BufWriter<std::fs::File>>>,
    width: u32,
    height: u32,
    start: u64,
    /// Frames kept since `start`.
    k: u64,
    frames: u64,
}

impl std::fmt::Debug for LiveRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveRecorder")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .finish()
    }
}

impl LiveRecorder {
    /// The frame rate of a window recording.
    pub const FPS: u32 = 50;

    /// Starts a GIF at `path`, `width` wide, whose first frame is call `start` of `u`.
    pub fn start(path: &Path, width: u32, start: u64) -> Result<Self> {
        check_folder(path)?;
        let height = RecordOptions::new(Format::Gif, 1.0, width).height();
        let tmp = partial_path(path);
        let file =
            std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let enc = Encoder::new(
            std::io::BufWriter::new(file),
            Format::Gif,
            width,
            height,
            Self::FPS,
            0,
        );
        let enc = match enc {
            Ok(e) => e,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                return Err(e);
            }
        };
        Ok(LiveRecorder {
            path: path.to_path_buf(),
            enc: Some(enc),
            width,
            height,
            start,
            k: 0,
            frames: 0,
        })
    }

    /// Offers the canvas after call `n`; it is kept when the 50 fps plan reaches `n`.
    pub fn offer(&mut self, n: u64, x: &Context) -> Result<()> {
        let Some(rel) = n.checked_sub(self.start) else {
            return Ok(());
        };
        let due = (self.k as f64 * 60.0 / Self::FPS as f64).floor() as u64;
        if rel < due {
            return Ok(());
        }
        let frame = scaled_frame(x, self.width, self.height)?;
        let r = self.enc.as_mut().map_or(Ok(()), |e| e.push(&frame));
        if r.is_err() {
            self.abandon();
        }
        self.k += 1;
        self.frames += 1;
        r
    }

    /// Counts calls from `start` again (the dweet was swapped and restarted at frame 0),
    /// keeping the frames so far.
    pub fn rebase(&mut self, start: u64) {
        self.start = start;
        self.k = 0;
    }

    /// Frames kept so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Where the file goes.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn abandon(&mut self) {
        self.enc = None;
        let _ = std::fs::remove_file(partial_path(&self.path));
    }

    /// Ends the GIF and renames it into place; returns its path.
    pub fn finish(mut self) -> Result<PathBuf> {
        let Some(enc) = self.enc.take() else {
            bail!("the recording to {} failed earlier", self.path.display());
        };
        let tmp = partial_path(&self.path);
        let r = (|| -> Result<()> {
            let Some(w) = enc.finish()? else {
                bail!("a live recording is a GIF");
            };
            let file = w.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            std::fs::rename(&tmp, &self.path)?;
            Ok(())
        })();
        if r.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        r.with_context(|| format!("writing {}", self.path.display()))?;
        Ok(self.path.clone())
    }
}

impl Drop for LiveRecorder {
    fn drop(&mut self) {
        if self.enc.is_some() {
            self.abandon();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_samples_the_60_hz_clock() {
        let o = RecordOptions::new(Format::Gif, 0.1, 320);
        assert_eq!(o.frames(), vec![0, 1, 2, 3, 4]); // 50 fps: 60/50 per frame
        let mut o = RecordOptions::new(Format::Apng, 0.05, 320);
        assert_eq!(o.frames(), vec![0, 1, 2]);
        o.fps = Some(30);
        o.seconds = 0.1;
        assert_eq!(o.frames(), vec![0, 2, 4]);
        assert_eq!(o.height(), 180);
        let mut g = RecordOptions::new(Format::Gif, 1.0, 320);
        g.fps = Some(60);
        assert!(g.check().unwrap_err().to_string().contains(".png"));
        assert!(RecordOptions::new(Format::Gif, 0.0, 320).check().is_err());
        assert!(RecordOptions::new(Format::Gif, 1.0, 8).check().is_err());
        assert!(Format::from_path(Path::new("a.mp4")).is_err());
        assert_eq!(Format::from_path(Path::new("a.GIF")).unwrap(), Format::Gif);
    }

    struct Failing(usize);
    impl Write for Failing {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            if self.0 < b.len() {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "no space left on device",
                ));
            }
            self.0 -= b.len();
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_writer_that_fails_is_an_error() {
        for format in [Format::Gif, Format::Apng] {
            let mut r =
                Runner::new(crate::registry::build("default", &Default::default()).unwrap());
            let o = RecordOptions::new(format, 0.1, 64);
            let e = record(&mut r, &o, Failing(200), |_, _| {}).unwrap_err();
            assert!(format!("{e:#}").contains("no space"), "{e:#}");
        }
    }
}
