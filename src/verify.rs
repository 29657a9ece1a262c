//! Port verification: a dweet's JavaScript, run in the engine, against its Rust port, frame
//! by frame (`dweet verify NAME`, or [`verify_dweet`] for any closure and its JavaScript).
//!
//! Both run from frame 0 with the site's clock, in step. Both draw through the same
//! [`crate::Context`], so anything short of identical is a port bug: by default a frame passes
//! only when the two canvases are identical byte for byte, both as raw bitmaps and as the
//! site shows them (the 1920x1080 view with `c.style` applied, [`crate::display`]). A PSNR
//! threshold ([`VerifyOptions::min_psnr`]) is an explicit opt-out for ports that knowingly
//! round differently (the photon dweet's ink). Each frame reports PSNR, the largest channel
//! difference and the count of differing pixels, for both views. A canvas size that differs
//! fails the frame outright. The JavaScript's `Math.random` is the engine's seeded one
//! (mulberry32, seed [`VerifyOptions::seed`]); a port that uses randomness matches it only
//! through [`crate::JsRandom`] with the same seed.

use crate::frames::parse_frames;
use crate::js::{JsDweet, JsOptions};
use crate::metrics::{diff_bytes, differing_pixels};
use crate::program::Dweet;
use crate::registry;
use crate::runner::Runner;
use crate::settings::Settings;
use anyhow::{Context as _, Result};
use serde::Serialize;

/// How long one JavaScript frame may take under `dweet verify` (the site's own limit is 4.1 s;
/// verification checks frames rather than pacing them, so it allows far more).
pub const VERIFY_FRAME_LIMIT: std::time::Duration = std::time::Duration::from_secs(300);

/// What to verify: a registered dweet.
#[derive(Debug, Clone)]
pub struct VerifyConfig {
    /// The registry name.
    pub name: String,
    /// The frames to compare, ascending.
    pub frames: Vec<u64>,
    /// `None` (the default): every compared frame must be identical. `Some(db)`: a frame passes
    /// at this PSNR or more (an explicit opt-out).
    pub min_psnr: Option<f64>,
    /// The port's settings.
    pub settings: Settings,
}

/// How to verify any dweet against JavaScript ([`verify_dweet`]).
#[derive(Debug, Clone)]
pub struct VerifyOptions {
    /// The frames to compare, ascending.
    pub frames: Vec<u64>,
    /// `None` (the default): identical or fail. `Some(db)`: pass at this PSNR or more.
    pub min_psnr: Option<f64>,
    /// The JavaScript's `Math.random` seed (the engine's default is 0).
    pub seed: u32,
    /// How long one JavaScript frame may take ([`VERIFY_FRAME_LIMIT`] by default).
    pub frame_limit: std::time::Duration,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            frames: frames(None).unwrap_or_default(),
            min_psnr: None,
            seed: 0,
            frame_limit: VERIFY_FRAME_LIMIT,
        }
    }
}

/// The default frames: the first, a second in, and a few later.
pub const DEFAULT_FRAMES: &str = "0,1,30,60,120";

/// How one view of a frame differs between port and JavaScript.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ViewCheck {
    /// PSNR of the port against the JavaScript (infinite when identical; `null` in JSON).
    pub psnr: Option<f64>,
    /// The largest channel difference.
    pub max_diff: u8,
    /// Pixels with any channel different.
    pub differing_pixels: u64,
}

impl ViewCheck {
    fn of(a: &[u8], b: &[u8]) -> ViewCheck {
        let d = diff_bytes(a, b);
        let (psnr, max_diff) = d.map_or((f64::INFINITY, 0), |d| (d.psnr, d.max_diff));
        ViewCheck {
            psnr: psnr.is_finite().then_some(psnr),
            max_diff,
            differing_pixels: differing_pixels(a, b),
        }
    }

    /// True when the two are byte-identical.
    pub fn identical(&self) -> bool {
        self.differing_pixels == 0
    }

    fn passes(&self, min_psnr: Option<f64>) -> bool {
        match min_psnr {
            None => self.identical(),
            Some(db) => self.psnr.is_none_or(|p| p >= db),
        }
    }
}

/// One compared frame.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FrameCheck {
    /// The frame number.
    pub frame: u64,
    /// PSNR of the port's raw canvas against the JavaScript's (infinite when identical; `null`
    /// in JSON).
    pub psnr: Option<f64>,
    /// The largest channel difference of the raw canvases.
    pub max_diff: u8,
    /// Raw canvas pixels with any channel different.
    pub differing_pixels: u64,
    /// The site's view (1920x1080, `c.style` applied) of both, compared the same way.
    pub site: Option<ViewCheck>,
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
    /// The threshold used: `None` for "identical".
    pub min_psnr: Option<f64>,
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
    Any(Box<Runner>),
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

/// Runs a registered dweet's port and its JavaScript (its `JS` const) side by side up to the
/// last frame asked for. For the photon dweet (its faithful model, the default) the maps are
/// compared too, and must agree cell for cell.
pub fn verify(cfg: &VerifyConfig) -> Result<VerifyReport> {
    let entry = registry::find(&cfg.name)?;
    let port = if cfg.name == "photon" {
        let c = crate::photon::Config::from_settings(&cfg.settings)?;
        Port::Photon(
            Box::new(crate::photon::PhotonDweet::new(c)?),
            crate::Context::new(),
        )
    } else {
        let d = (entry.build)(&cfg.settings).with_context(|| format!("building {}", cfg.name))?;
        Port::Any(Box::new(Runner::new(d)))
    };
    let opts = VerifyOptions {
        frames: cfg.frames.clone(),
        min_psnr: cfg.min_psnr,
        ..VerifyOptions::default()
    };
    run(&cfg.name, port, entry.js, &opts)
}

/// Verifies any dweet (a closure in an outside crate, say) against the JavaScript it ports:
/// `name` only labels the report. The same rules as `dweet verify`: identical unless
/// `opts.min_psnr` is set.
///
/// ```
/// use dweet::{verify::{verify_dweet, VerifyOptions}, Context};
/// let js = "x.fillRect(0,0,t*60+1,9)";
/// let port = |t: f64, x: &mut Context| x.fill_rect(0.0, 0.0, t * 60.0 + 1.0, 9.0);
/// let opts = VerifyOptions { frames: vec![0, 5], ..Default::default() };
/// let report = verify_dweet("mine", Box::new(port), js, &opts).unwrap();
/// assert!(report.passed());
/// // Off by one pixel: fails, and says how many pixels differ.
/// let wrong = |t: f64, x: &mut Context| x.fill_rect(0.0, 0.0, t * 60.0 + 2.0, 9.0);
/// let report = verify_dweet("mine", Box::new(wrong), js, &opts).unwrap();
/// assert!(!report.passed());
/// assert_eq!(report.frames[1].differing_pixels, 9);
/// ```
pub fn verify_dweet(
    name: &str,
    port: Box<dyn Dweet>,
    js: &str,
    opts: &VerifyOptions,
) -> Result<VerifyReport> {
    run(name, Port::Any(Box::new(Runner::new(port))), js, opts)
}

fn run(name: &str, mut port: Port, js_code: &str, opts: &VerifyOptions) -> Result<VerifyReport> {
    if let Some(db) = opts.min_psnr {
        if !(db.is_finite() && db > 0.0) {
            anyhow::bail!("the PSNR threshold must be a positive number of dB, not {db}");
        }
    }
    // No site frame limit here: verification compares frames, it does not pace them, and an
    // interpreted photon frame on a busy machine may take longer than the site's 4.1 s.
    let jopts = JsOptions {
        frame_limit: opts.frame_limit,
        seed: opts.seed,
        ..JsOptions::default()
    };
    let mut js =
        JsDweet::new(js_code, jopts).with_context(|| format!("starting the engine for {name}"))?;
    let mut x = crate::Context::new();
    let mut checks = Vec::new();
    let Some(&last) = opts.frames.iter().max() else {
        anyhow::bail!("no frame to compare");
    };
    for n in 0..=last {
        port.step(n);
        x.set_frame(crate::clock::frame_of(n));
        let res =
            crate::runner::call_guarded(|| Dweet::frame(&mut js, crate::clock::t_of(n), &mut x));
        if !opts.frames.contains(&n) {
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
        let pc = port.context();
        let (a, b) = (
            (pc.canvas_width(), pc.canvas_height()),
            (x.canvas_width(), x.canvas_height()),
        );
        let site = {
            let (sa, sb) = (
                crate::display::render_site_frame(pc),
                crate::display::render_site_frame(&x),
            );
            ViewCheck::of(sa.data(), sb.data())
        };
        let check = if a != b {
            FrameCheck {
                frame: n,
                psnr: None,
                max_diff: 255,
                differing_pixels: u64::from(a.0.max(b.0)) * u64::from(a.1.max(b.1)),
                site: Some(site),
                size_mismatch: Some((a, b)),
                js_error,
                map,
                pass: false,
            }
        } else {
            let px = |c: &crate::Context| c.pixmap().map_or(Vec::new(), |p| p.data().to_vec());
            let raw = ViewCheck::of(&px(pc), &px(&x));
            FrameCheck {
                frame: n,
                psnr: raw.psnr,
                max_diff: raw.max_diff,
                differing_pixels: raw.differing_pixels,
                pass: raw.passes(opts.min_psnr)
                    && site.passes(opts.min_psnr)
                    && js_error.is_none()
                    && map_ok,
                site: Some(site),
                size_mismatch: None,
                js_error,
                map,
            }
        };
        checks.push(check);
    }
    Ok(VerifyReport {
        name: name.to_string(),
        min_psnr: opts.min_psnr,
        frames: checks,
    })
}
