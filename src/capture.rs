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

/// Runs `runner` from where it is through the largest of `frames`, writing each asked frame to
/// `out_dir` as [`frame_file_name`]. Returns the paths written, in order. `on_written` is told
/// each path as soon as it is written. Frames already passed are an error.
pub fn capture(
    runner: &mut Runner,
    name: &str,
    frames: &[u64],
    out_dir: &Path,
    raw: bool,
    mut on_written: impl FnMut(&Path),
) -> Result<Vec<PathBuf>> {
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
        let _ = std::fs::remove_file(partial_of(&out_dir.join(frame_file_name(name, n))));
    }
    let mut progress = Progress::new(last + 1, &format!("capturing {name}"));
    let mut written = Vec::new();
    let mut errors = Vec::new();
    for &n in &wanted {
        runner.run_to(n + 1, |r| {
            progress.set(r.n + 1);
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
                errors.push((r.n, format!("the call took {secs:.1} s, over dwitter's 4.1 s frame limit: the dweet is paused, as the site pauses it (u is no longer called)")));
            }
        });
        for (fe, e) in errors.drain(..) {
            if let Some(line) = runner.errors.record(e.as_str()) {
                crate::output::err_line(&format!("dweet: {name} frame {fe}: {line}"));
            }
        }
        let png = frame_png(runner.context(), raw).with_context(|| format!("frame {n}"))?;
        let path = out_dir.join(frame_file_name(name, n));
        write_atomic(&path, &png)
            .with_context(|| format!("writing frame {n} to {}", path.display()))?;
        on_written(&path);
        written.push(path);
    }
    progress.finish();
    Ok(written)
}

static PARTIALS: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// The temporary files being written right now, for a signal handler to remove before the
/// process exits.
pub fn partial_files() -> Vec<PathBuf> {
    PARTIALS.lock().map(|v| v.clone()).unwrap_or_default()
}

/// The temporary name [`write_atomic`] writes `path` through: `NAME.png.partial`.
pub fn partial_of(path: &Path) -> PathBuf {
    path.with_extension("png.partial")
}

/// Writes a file through a temporary name and a rename, so a failed write (a full disk) never
/// leaves a truncated PNG under the real name. The temporary file is listed in
/// [`partial_files`] while it exists.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = partial_of(path);
    if let Ok(mut v) = PARTIALS.lock() {
        v.push(tmp.clone());
    }
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    if let Ok(mut v) = PARTIALS.lock() {
        v.retain(|p| p != &tmp);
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
    }
}
