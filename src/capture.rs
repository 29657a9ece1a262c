//! Headless capture: run a dweet to the asked frames and write each as a PNG.
//!
//! A captured frame is the site's 1920x1080 view ([`crate::display`]): scaled, cropped, over
//! white, with `c.style` applied. `raw` writes the canvas bitmap itself at its own size, as
//! straight RGBA. PNG encoding is tiny-skia's (the `png` crate), which is deterministic: the
//! same dweet and frames give byte-identical files on every run.

use crate::canvas::Context;
use crate::progress::Progress;
use crate::runner::Runner;
use anyhow::{bail, Context as _, Result};
use std::path::{Path, PathBuf};

/// The largest frame number `capture` accepts (about 19 days of frames at 60 Hz).
pub const MAX_FRAME: u64 = 100_000_000;

/// Parses a frame list such as `0,90,600` or `0..=120` or `0..10` (ranges may be mixed with
/// numbers). Returns the frames sorted and deduplicated, with a message that says what to type
/// when the list is bad.
pub fn parse_frames(s: &str) -> Result<Vec<u64>> {
    let mut out = Vec::new();
    for part in s.split(',').map(str::trim) {
        if part.is_empty() {
            bail!("empty item in frame list {s:?}: use numbers separated by commas, like 0,90,600");
        }
        let num = |v: &str| -> Result<u64> {
            let n: u64 = v.trim().parse().map_err(|_| {
                anyhow::anyhow!("bad frame {v:?} in {s:?}: frames are whole numbers from 0, like 0,90,600 or 0..=120")
            })?;
            if n > MAX_FRAME {
                bail!("frame {n} is past the limit of {MAX_FRAME}");
            }
            Ok(n)
        };
        if let Some((a, b)) = part.split_once("..=") {
            let (a, b) = (num(a)?, num(b)?);
            if a > b {
                bail!("empty range {part:?}");
            }
            if b - a > 100_000 {
                bail!("range {part:?} asks for more than 100000 frames");
            }
            out.extend(a..=b);
        } else if let Some((a, b)) = part.split_once("..") {
            let (a, b) = (num(a)?, num(b)?);
            if a >= b {
                bail!("empty range {part:?}");
            }
            if b - a > 100_000 {
                bail!("range {part:?} asks for more than 100000 frames");
            }
            out.extend(a..b);
        } else {
            out.push(num(part)?);
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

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
    pixmap.encode_png().context("encoding PNG")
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

/// Runs `runner` from where it is through the largest of `frames`, writing each asked frame to
/// `out_dir`. The positional form of [`capture_with`], kept for callers that use it.
pub fn capture(
    runner: &mut Runner,
    name: &str,
    frames: &[u64],
    out_dir: &Path,
    raw: bool,
    on_written: impl FnMut(&Path),
) -> Result<Vec<PathBuf>> {
    capture_with(
        runner,
        &CaptureOptions::new(name, frames, out_dir).raw(raw),
        on_written,
    )
}

/// Runs `runner` from where it is through the largest of `opts.frames`, writing each asked
/// frame to [`CaptureOptions::path_of`]. Returns the paths written, in order. `on_written` is
/// told each path as soon as it is written. Frames already passed are an error.
pub fn capture_with(
    runner: &mut Runner,
    opts: &CaptureOptions,
    mut on_written: impl FnMut(&Path),
) -> Result<Vec<PathBuf>> {
    let (name, frames, out_dir, raw) = (&opts.name, &opts.frames, &opts.out_dir, opts.raw);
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
    let mut progress = Progress::new(last + 1, &format!("capturing {name}"));
    let mut written = Vec::new();
    let mut errors = Vec::new();
    for &n in &wanted {
        runner.run_to(n + 1, |r| {
            progress.set(r.n + 1);
            if let Some(e) = &r.error {
                errors.push((r.n, e.clone()));
            }
            if r.over_limit {
                let secs = r.elapsed.as_secs_f64();
                errors.push((r.n, format!("the call took {secs:.1} s, over dwitter's 4.1 s frame limit (the site would pause the dweet)")));
            }
        });
        for (fe, e) in errors.drain(..) {
            if let Some(line) = runner.errors.record(e.as_str()) {
                eprintln!("dweet: {name} frame {fe}: {line}");
            }
        }
        let png = frame_png(runner.context(), raw).with_context(|| format!("frame {n}"))?;
        let path = opts.path_of(n);
        write_atomic(&path, &png)
            .with_context(|| format!("writing frame {n} to {}", path.display()))?;
        on_written(&path);
        written.push(path);
    }
    progress.finish();
    Ok(written)
}

/// Writes a file through a temporary name and a rename, so a failed write (a full disk) never
/// leaves a truncated PNG under the real name.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("png.partial");
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    Ok(r?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_lists() {
        assert_eq!(parse_frames("0,90,600").unwrap(), vec![0, 90, 600]);
        assert_eq!(parse_frames("5, 1,5").unwrap(), vec![1, 5]);
        assert_eq!(parse_frames("0..3,10..=11").unwrap(), vec![0, 1, 2, 10, 11]);
        for bad in [
            "5,-1",
            "abc",
            "",
            "1,,2",
            "3..1",
            "0..=1000000",
            "999999999999",
        ] {
            let e = parse_frames(bad).unwrap_err().to_string();
            assert!(!e.is_empty(), "{bad}");
        }
        assert!(parse_frames("5,-1")
            .unwrap_err()
            .to_string()
            .contains("\"-1\""));
    }

    #[test]
    fn names() {
        assert_eq!(frame_file_name("default", 90), "default-000090.png");
        let o = CaptureOptions::new("d", &[3], "out");
        assert_eq!(o.path_of(3), Path::new("out/d-000003.png"));
        assert_eq!(o.raw(true).path_of(3), Path::new("out/d-000003-raw.png"));
    }
}
