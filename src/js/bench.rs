//! `dweet bench --js`/`--code`: how fast a dweet's JavaScript runs headless, and where its
//! frame time goes.
//!
//! [`run`] makes two passes over the same frames (0, 1, 2, ... on the site's clock, on a fresh
//! 1920x1080 canvas, `Math.random` seeded), each in a fresh engine:
//! 1. **timing**, with profiling off: each `u(t)` call is timed alone, for the ms per frame
//!    (median, p95, mean) and `u` calls per second;
//! 2. **split**, with profiling on ([`super::profile`]): the time inside the Rust canvas
//!    methods is `raster`; the native calls are counted by class, and `bindings` is each class's
//!    count times its per-call cost ([`Calibration`], measured in another fresh engine with
//!    loops of empty calls such as `with(x)fillRect(0,0,0,0)`, less the same loop without the
//!    call, less their own canvas time); `interpreter` is what is left.
//!
//! So `raster` is measured, `bindings` is an estimate from the calibration, and `interpreter`
//! includes everything else QuickJS does (the dweet's own code, the garbage collector). The
//! shares come from pass 2, the milliseconds of the split are scaled to pass 1's mean.
//!
//! A pass stops after `frames` frames or `seconds` seconds, whichever comes first (at least
//! one frame); a frame that runs past the limit pauses the dweet as the site does, and the
//! result says so.

use super::{JsDweet, JsOptions};
use crate::Dweet as _;
use serde::Serialize;
use std::time::{Duration, Instant};

/// What to measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JsBenchConfig {
    /// The most frames a pass runs.
    pub frames: u64,
    /// The most seconds a pass runs (a frame started is finished).
    pub seconds: f64,
    /// The engine's options (seed, frame limit, memory).
    pub opts: JsOptions,
}

impl Default for JsBenchConfig {
    fn default() -> Self {
        JsBenchConfig {
            frames: 600,
            seconds: 3.0,
            opts: JsOptions::default(),
        }
    }
}

/// The per-call cost of crossing into Rust, by class, in nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Calibration {
    /// `with(x) fillRect(0,0,0,0)`: lookup, argument conversion, crossing.
    pub method_ns: f64,
    /// `with(x) globalAlpha = 1`: the setter's lookup, conversion, crossing.
    pub setter_ns: f64,
    /// `S(i)`: a `Math` function run in Rust.
    pub math_ns: f64,
}

/// A frame's time split three ways (milliseconds per frame; shares of the frame, 0..1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Split {
    /// QuickJS running the dweet's own code (and everything not counted below).
    pub interpreter_ms: f64,
    /// Reaching the canvas and `Math` from JavaScript: lookups, argument conversion, crossing.
    pub bindings_ms: f64,
    /// The Rust canvas methods: path building, colour parsing, tiny-skia rasterising.
    pub raster_ms: f64,
    /// `interpreter_ms` over the frame.
    pub interpreter_share: f64,
    /// `bindings_ms` over the frame.
    pub bindings_share: f64,
    /// `raster_ms` over the frame.
    pub raster_share: f64,
    /// Which of the three is largest: `interpreter`, `bindings` or `raster`.
    pub largest: &'static str,
    /// Native calls per frame: context and canvas methods.
    pub method_calls: f64,
    /// Native calls per frame: property setters.
    pub setter_calls: f64,
    /// Native calls per frame: `Math` functions.
    pub math_calls: f64,
}

/// What [`run`] measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JsBenchResult {
    /// Frames timed (pass 1).
    pub frames: u64,
    /// Median ms per `u(t)` call.
    pub ms_median: f64,
    /// 95th percentile ms per call.
    pub ms_p95: f64,
    /// Mean ms per call.
    pub ms_mean: f64,
    /// `u` calls per second over pass 1's wall time.
    pub calls_per_second: f64,
    /// Frames that hold 60 fps (at most 1000/60 ms), as a share of the frames timed.
    pub share_60fps: f64,
    /// Where the time goes (pass 2).
    pub split: Split,
    /// Frames profiled (pass 2).
    pub split_frames: u64,
    /// The per-call costs the bindings estimate uses.
    pub calibration: Calibration,
    /// Frames that threw.
    pub error_frames: u64,
    /// The first error's text.
    pub first_error: Option<String>,
    /// True when a frame ran past the limit and the dweet was paused.
    pub timed_out: bool,
}

struct Pass {
    ms: Vec<f64>,
    wall: Duration,
    profile: super::profile::CallProfile,
    error_frames: u64,
    first_error: Option<String>,
    timed_out: bool,
}

fn pass(code: &str, cfg: &JsBenchConfig, profiling: bool) -> anyhow::Result<Pass> {
    let mut d = JsDweet::new(code, cfg.opts)?;
    d.set_profiling(profiling);
    let mut x = crate::Context::new();
    let mut out = Pass {
        ms: vec![],
        wall: Duration::ZERO,
        profile: Default::default(),
        error_frames: 0,
        first_error: None,
        timed_out: false,
    };
    let started = Instant::now();
    let cap = Duration::from_secs_f64(cfg.seconds.max(0.0));
    for n in 0..cfg.frames.max(1) {
        if n > 0 && started.elapsed() >= cap {
            break;
        }
        x.set_frame(crate::clock::frame_of(n));
        let t = crate::clock::t_of(n);
        let t0 = Instant::now();
        let r = crate::runner::call_guarded(|| d.frame(t, &mut x));
        out.ms.push(t0.elapsed().as_secs_f64() * 1000.0);
        let err = match r {
            Err(panic) => Some(format!("InternalError: panic: {panic}")),
            Ok(()) => d.last_error().map(|e| e.message.clone()),
        };
        if let Some(e) = err {
            out.error_frames += 1;
            out.first_error.get_or_insert(e);
        }
        if d.timed_out() {
            out.timed_out = true;
            break;
        }
    }
    out.wall = started.elapsed();
    out.profile = d.take_profile();
    Ok(out)
}

/// Seconds of one frame running `body` `n` times, less its canvas time, best of 3.
fn loop_cost(body: &str, n: u32, opts: JsOptions) -> anyhow::Result<f64> {
    let code = format!("for(var i=0;i<{n};i++){body}");
    let mut best = f64::INFINITY;
    let mut d = JsDweet::new(&code, opts)?;
    d.set_profiling(true);
    let mut x = crate::Context::new();
    for k in 0..4u64 {
        let t0 = Instant::now();
        d.frame(crate::clock::t_of(k), &mut x);
        let s = t0.elapsed().as_secs_f64() - d.take_profile().raster.as_secs_f64();
        if let Some(e) = d.last_error() {
            anyhow::bail!("calibrating the bindings with {body:?}: {}", e.message);
        }
        if k > 0 {
            best = best.min(s); // frame 0 also compiles
        }
    }
    Ok(best)
}

/// Measures the per-call costs on this machine now.
pub fn calibrate(opts: JsOptions) -> anyhow::Result<Calibration> {
    const N: u32 = 20_000;
    let per = |body: &str, base: &str| -> anyhow::Result<f64> {
        let c = loop_cost(body, N, opts)? - loop_cost(base, N, opts)?;
        Ok((c / N as f64 * 1e9).max(0.0))
    };
    Ok(Calibration {
        method_ns: per("with(x)fillRect(0,0,0,0)", "with(x)0")?,
        setter_ns: per("with(x)globalAlpha=1", "with(x)0")?,
        math_ns: per("S(i)", "i")?,
    })
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Times `code` (the body of `u(t)`) as described in the module docs. Errs only when an engine
/// cannot start; the dweet's own errors are counted in the result.
pub fn run(code: &str, cfg: &JsBenchConfig) -> anyhow::Result<JsBenchResult> {
    let timing = pass(code, cfg, false)?;
    let profiled = pass(code, cfg, true)?;
    let cal = calibrate(cfg.opts)?;
    let mut sorted = timing.ms.clone();
    sorted.sort_by(f64::total_cmp);
    let frames = sorted.len() as u64;
    let mean = sorted.iter().sum::<f64>() / frames.max(1) as f64;

    let pf = profiled.ms.len().max(1) as f64;
    let total: f64 = profiled.ms.iter().sum::<f64>().max(1e-12);
    let p = profiled.profile;
    let raster = (p.raster.as_secs_f64() * 1000.0).min(total);
    let bindings = ((p.method_calls as f64 * cal.method_ns
        + p.setter_calls as f64 * cal.setter_ns
        + p.math_calls as f64 * cal.math_ns)
        / 1e6)
        .min(total - raster);
    let interp = total - raster - bindings;
    let shares = [interp / total, bindings / total, raster / total];
    let names = ["interpreter", "bindings", "raster"];
    let largest = names[(0..3)
        .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
        .unwrap_or(0)];
    let split = Split {
        interpreter_ms: shares[0] * mean,
        bindings_ms: shares[1] * mean,
        raster_ms: shares[2] * mean,
        interpreter_share: shares[0],
        bindings_share: shares[1],
        raster_share: shares[2],
        largest,
        method_calls: p.method_calls as f64 / pf,
        setter_calls: p.setter_calls as f64 / pf,
        math_calls: p.math_calls as f64 / pf,
    };
    Ok(JsBenchResult {
        frames,
        ms_median: quantile(&sorted, 0.5),
        ms_p95: quantile(&sorted, 0.95),
        ms_mean: mean,
        calls_per_second: frames as f64 / timing.wall.as_secs_f64().max(1e-12),
        share_60fps: sorted.iter().filter(|&&m| m <= 1000.0 / 60.0).count() as f64
            / frames.max(1) as f64,
        split,
        split_frames: profiled.ms.len() as u64,
        calibration: cal,
        error_frames: timing.error_frames,
        first_error: timing.first_error,
        timed_out: timing.timed_out,
    })
}
