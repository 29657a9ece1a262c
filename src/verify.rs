//! Port verification: a dweet's JavaScript, run in the engine, against its Rust port, frame
//! by frame (`dweet verify NAME`).
//!
//! Both run from frame 0 with the site's clock, in step. At each requested frame the two
//! canvases are compared as they are (the raw bitmaps, at their own sizes): PSNR and the
//! largest channel difference, and a frame passes at [`VerifyConfig::min_psnr`] or more. A
//! canvas size that differs fails the frame outright. The JavaScript's `Math.random` is the
//! engine's seeded one; a port that uses randomness cannot match it pixel for pixel, and says
//! so in its file.

use crate::frames::parse_frames;
use crate::js::{JsDweet, JsOptions};
use crate::metrics::diff_bytes;
use crate::registry;
use crate::runner::Runner;
use crate::settings::Settings;
use anyhow::{Context as _, Result};
use serde::Serialize;

/// How long one JavaScript frame may take under `dweet verify` (the site's own limit is 4.1 s;
/// verification checks frames rather than pacing them, so it allows far more).
pub const VERIFY_FRAME_LIMIT: std::time::Duration = std::time::Duration::from_secs(300);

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

/// The default threshold: where the Skia comparison puts "the same image" (tests/harness/skia).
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
    /// For the photon dweet: its map (`u`'s counts) against the port's, cell for cell.
    pub map: Option<MapCheck>,
    /// Whether the frame passes.
    pub pass: bool,
}

/// The photon dweet's map on both sides.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MapCheck {
    /// Cells with a count in the JavaScript's `u`.
    pub js_cells: usize,
    /// Cells with a count in the port's map.
    pub port_cells: usize,
    /// The sum of the JavaScript's counts.
    pub js_total: u64,
    /// Cells whose counts differ (or are on one side only).
    pub differing: usize,
}

/// The JavaScript's photon map: `u`'s own properties whose names are cell keys (`"-89,-13,-65"`).
const JS_MAP: &str = "JSON.stringify(Object.keys(u).filter(function(k){return k.indexOf(',')>0}).map(function(k){return [k,u[k]]}))";

fn map_check(js: &JsDweet, port: &crate::photon::PhotonDweet) -> Result<MapCheck> {
    let text = js
        .eval_string(JS_MAP)
        .map_err(|e| anyhow::anyhow!("reading u: {e}"))?;
    let pairs: Vec<(String, f64)> = serde_json::from_str(&text)?;
    let mut js_map = std::collections::BTreeMap::new();
    for (k, v) in pairs {
        js_map.insert(k, v);
    }
    let port_map: std::collections::BTreeMap<String, f64> = port
        .map()
        .cells()
        .into_iter()
        .map(|(c, n)| (format!("{},{},{}", c[0], c[1], c[2]), n as f64))
        .collect();
    let differing = js_map
        .iter()
        .filter(|(k, v)| port_map.get(*k) != Some(v))
        .count()
        + port_map.keys().filter(|k| !js_map.contains_key(*k)).count();
    Ok(MapCheck {
        js_cells: js_map.len(),
        port_cells: port_map.len(),
        js_total: js_map.values().map(|v| *v as u64).sum(),
        differing,
    })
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

/// The port: any dweet through a [`Runner`], or the photon dweet held directly so its map can
/// be read.
enum Port {
    Any(Runner),
    Photon(Box<crate::photon::PhotonDweet>, crate::Context),
}

impl Port {
    fn step(&mut self, n: u64) {
        match self {
            Port::Any(r) => {
                r.step();
            }
            Port::Photon(d, x) => {
                x.set_frame(crate::clock::frame_of(n));
                crate::program::Dweet::frame(d.as_mut(), crate::clock::t_of(n), x);
            }
        }
    }

    fn context(&self) -> &crate::Context {
        match self {
            Port::Any(r) => r.context(),
            Port::Photon(_, x) => x,
        }
    }
}

/// Runs the port and the JavaScript side by side up to the last frame asked for. For the
/// photon dweet (its faithful model, the default) the maps are compared too, and must agree
/// cell for cell.
pub fn verify(cfg: &VerifyConfig) -> Result<VerifyReport> {
    let entry = registry::find(&cfg.name)?;
    let mut port = if cfg.name == "photon" {
        let c = crate::photon::Config::from_settings(&cfg.settings)?;
        Port::Photon(
            Box::new(crate::photon::PhotonDweet::new(c)?),
            crate::Context::new(),
        )
    } else {
        let d = (entry.build)(&cfg.settings).with_context(|| format!("building {}", cfg.name))?;
        Port::Any(Runner::new(d))
    };
    // No site frame limit here: verification compares frames, it does not pace them, and an
    // interpreted photon frame on a busy machine may take longer than the site's 4.1 s.
    let opts = JsOptions {
        frame_limit: VERIFY_FRAME_LIMIT,
        ..JsOptions::default()
    };
    let mut js = JsDweet::new(entry.js, opts)
        .with_context(|| format!("starting the engine for {}", cfg.name))?;
    let mut x = crate::Context::new();
    let mut checks = Vec::new();
    let Some(&last) = cfg.frames.last() else {
        anyhow::bail!("--frames names no frame");
    };
    for n in 0..=last {
        port.step(n);
        x.set_frame(crate::clock::frame_of(n));
        let res = crate::runner::call_guarded(|| {
            crate::program::Dweet::frame(&mut js, crate::clock::t_of(n), &mut x)
        });
        if cfg.frames.binary_search(&n).is_err() {
            continue;
        }
        let js_error = res
            .err()
            .or_else(|| js.last_error().map(|e| e.message.clone()));
        let map = match &port {
            Port::Photon(d, _) => Some(map_check(&js, d)?),
            Port::Any(_) => None,
        };
        let map_ok = map.as_ref().is_none_or(|m| m.differing == 0);
        let (a, b) = (
            (
                port.context().canvas_width(),
                port.context().canvas_height(),
            ),
            (x.canvas_width(), x.canvas_height()),
        );
        let check = if a != b {
            FrameCheck {
                frame: n,
                psnr: None,
                max_diff: 255,
                size_mismatch: Some((a, b)),
                js_error,
                map,
                pass: false,
            }
        } else {
            let px = |c: &crate::Context| c.pixmap().map_or(Vec::new(), |p| p.data().to_vec());
            let d = diff_bytes(&px(port.context()), &px(&x));
            let (psnr, max_diff) = d.map_or((f64::INFINITY, 0), |d| (d.psnr, d.max_diff));
            FrameCheck {
                frame: n,
                psnr: psnr.is_finite().then_some(psnr),
                max_diff,
                size_mismatch: None,
                pass: psnr >= cfg.min_psnr && js_error.is_none() && map_ok,
                js_error,
                map,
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
        if let Some(m) = &f.map {
            line += &format!(
                " (map: {} cells in JavaScript, {} in the port, {} differ; {} landings)",
                m.js_cells, m.port_cells, m.differing, m.js_total
            );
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
