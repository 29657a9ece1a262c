//! Port verification: a dweet's JavaScript, run in the engine, against its Rust port, frame
//! by frame (`dweet verify NAME`).
//!
//! Both run from frame 0 with the site's clock, in step. At each requested frame the two
//! canvases are compared as they are (the raw bitmaps, at their own sizes): PSNR and the
//! largest channel difference, and a frame passes at [`VerifyConfig::min_psnr`] or more. A
//! canvas size that differs fails the frame outright. The JavaScript's `Math.random` is the
//! engine's seeded one; a port that uses randomness cannot match it pixel for pixel, and says
//! so in its file.

use crate::capture::parse_frames;
use crate::js::{JsDweet, JsOptions};
use crate::metrics::diff_bytes;
use crate::registry;
use crate::runner::Runner;
use crate::settings::Settings;
use anyhow::{Context as _, Result};
use serde::Serialize;

/// What to verify.
#[derive(Debug, Clone)]
pub struct VerifyConfig {
    /// The registry name.
    pub name: String,
    /// The frames to compare, ascending.
    pub frames: Vec<u64>,
    /// The PSNR a frame needs to pass, in dB.
    pub min_psnr: f64,
    /// The port's settings.
    pub settings: Settings,
}

/// The default frames: the first, a second in, and a few later.
pub const DEFAULT_FRAMES: &str = "0,1,30,60,120";

/// The default threshold: where the Skia comparison puts "the same image" (tests/skia).
pub const DEFAULT_MIN_PSNR: f64 = 40.0;

/// One compared frame.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrameCheck {
    /// The frame number.
    pub frame: u64,
    /// PSNR of the port's canvas against the JavaScript's (infinite when identical; `null` in
    /// JSON).
    pub psnr: Option<f64>,
    /// The largest channel difference.
    pub max_diff: u8,
    /// The two canvas sizes, when they differ.
    pub size_mismatch: Option<((u32, u32), (u32, u32))>,
    /// The JavaScript's error at this frame, if it threw.
    pub js_error: Option<String>,
    /// Whether the frame passes.
    pub pass: bool,
}

/// The whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyReport {
    /// The dweet.
    pub name: String,
    /// The threshold used.
    pub min_psnr: f64,
    /// Each compared frame.
    pub frames: Vec<FrameCheck>,
}

impl VerifyReport {
    /// True when every frame passed.
    pub fn passed(&self) -> bool {
        self.frames.iter().all(|f| f.pass)
    }
}

/// Parses `--frames` for verify (the capture syntax) or the default list.
pub fn frames(spec: Option<&str>) -> Result<Vec<u64>> {
    let mut v = parse_frames(spec.unwrap_or(DEFAULT_FRAMES))?;
    v.sort_unstable();
    v.dedup();
    Ok(v)
}

fn size(r: &Runner) -> (u32, u32) {
    let x = r.context();
    (x.canvas_width(), x.canvas_height())
}

fn pixels(r: &Runner) -> &[u8] {
    r.context().pixmap().map_or(&[], |p| p.data())
}

/// Runs the port and the JavaScript side by side up to the last frame asked for.
pub fn verify(cfg: &VerifyConfig) -> Result<VerifyReport> {
    let entry = registry::find(&cfg.name)?;
    let port = (entry.build)(&cfg.settings).with_context(|| format!("building {}", cfg.name))?;
    let js = JsDweet::new(entry.js, JsOptions::default())
        .with_context(|| format!("starting the engine for {}", cfg.name))?;
    let (mut ours, mut theirs) = (Runner::new(port), Runner::new(Box::new(js)));
    let mut checks = Vec::new();
    let Some(&last) = cfg.frames.last() else {
        anyhow::bail!("--frames names no frame");
    };
    for n in 0..=last {
        ours.step();
        let report = theirs.step();
        if cfg.frames.binary_search(&n).is_err() {
            continue;
        }
        // A panic in the host, or the JavaScript's own error (the JS dweet's status).
        let js_error = report.error.clone().or_else(|| theirs.status());
        let (a, b) = (size(&ours), size(&theirs));
        let check = if a != b {
            FrameCheck {
                frame: n,
                psnr: None,
                max_diff: 255,
                size_mismatch: Some((a, b)),
                js_error,
                pass: false,
            }
        } else {
            let d = diff_bytes(pixels(&ours), pixels(&theirs));
            let (psnr, max_diff) = d.map_or((f64::INFINITY, 0), |d| (d.psnr, d.max_diff));
            FrameCheck {
                frame: n,
                psnr: psnr.is_finite().then_some(psnr),
                max_diff,
                size_mismatch: None,
                pass: psnr >= cfg.min_psnr && js_error.is_none(),
                js_error,
            }
        };
        checks.push(check);
    }
    Ok(VerifyReport {
        name: cfg.name.clone(),
        min_psnr: cfg.min_psnr,
        frames: checks,
    })
}

/// The report as the table `dweet verify` prints.
pub fn format_report(r: &VerifyReport) -> String {
    let mut s = format!(
        "{}: the Rust port against its JavaScript (threshold {} dB)\n{:>7}  {:>9}  {:>8}  result\n",
        r.name, r.min_psnr, "frame", "PSNR dB", "max diff"
    );
    for f in &r.frames {
        let psnr = match (f.psnr, f.size_mismatch) {
            (_, Some(_)) => "size".to_string(),
            (Some(p), _) => format!("{p:.2}"),
            (None, _) => "identical".to_string(),
        };
        let mut line = format!(
            "{:>7}  {:>9}  {:>8}  {}",
            f.frame,
            psnr,
            f.max_diff,
            if f.pass { "ok" } else { "FAIL" }
        );
        if let Some(((aw, ah), (bw, bh))) = f.size_mismatch {
            line += &format!(" (port {aw}x{ah}, JavaScript {bw}x{bh})");
        }
        if let Some(e) = &f.js_error {
            line += &format!(" (JavaScript threw: {e})");
        }
        s += &line;
        s.push('\n');
    }
    s += if r.passed() {
        "every frame passes\n"
    } else {
        "some frames fail\n"
    };
    s
}
