//! `dweet bench photon`: how fast the photon dweet traces and displays, measured here.
//!
//! Three figures, each the median over [`BenchConfig::repeats`] repeats:
//! - **steps per second**: march steps (one add of the step to the position and one solid
//!   test) taken by photons, over the wall time of [`PhotonDweet::trace`] calls;
//! - **photons per second**: photons traced (emitted to absorbed) over the same time;
//! - **display ms**: one frame's pixels without its photons, that is the dweet's own pixel pass
//!   ([`PhotonDweet::draw_pixels`]: count → tone → ink for every pixel of its canvas) plus the
//!   display pass ([`crate::display::render_frame_into`] into a kept 1920x1080 frame: the scale
//!   to the frame's width, the background and the `invert` filter). In live mode this is the
//!   part of a frame not spent on photons.
//!
//! Tracing repeats share one dweet, so the map grows as it would in a run; the first batch is
//! a warm-up and is not timed. The map is the model's at the default settings.

use super::{Config, PhotonDweet, BATCH};
use crate::canvas::Context;
use crate::photon::models::ModelKind;
use anyhow::{bail, Result};
use serde::Serialize;
use std::time::{Duration, Instant};

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// The model.
    pub model: ModelKind,
    /// Tracing time in seconds, over all repeats.
    pub seconds: f64,
    /// Threads; 0 = all cores.
    pub threads: usize,
    /// Scene scale (1 is the dweet's 128-wide canvas; 15 is 1920 wide).
    pub scale: u32,
    /// Repeats of each measurement; the figures are their medians.
    pub repeats: u32,
    /// Headless frames timed for [`BenchResult::frame_ms`] (from frame 0, as a capture runs).
    pub frames: u32,
    /// The fast model photon by photon, not in AVX2 lanes ([`Config::scalar`]).
    pub scalar: bool,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            model: ModelKind::Fast,
            seconds: 3.0,
            threads: 0,
            scale: 1,
            repeats: 5,
            frames: 30,
            scalar: false,
        }
    }
}

/// One timed stretch of tracing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Wall time in seconds.
    pub seconds: f64,
    /// March steps taken.
    pub steps: u64,
    /// Photons traced.
    pub photons: u64,
    /// CPU time of all the process's threads over the same stretch, where the system reports it
    /// (Linux: `/proc/self/task/*/schedstat`).
    pub cpu_seconds: Option<f64>,
}

/// The figures `dweet bench photon` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchResult {
    /// The model's name.
    pub model: String,
    /// Threads in the pool.
    pub threads: usize,
    /// Scene scale.
    pub scale: u32,
    /// Repeats.
    pub repeats: u32,
    /// Median march steps per second.
    pub steps_per_second: f64,
    /// Median photons per second.
    pub photons_per_second: f64,
    /// Median march steps per second of CPU time (all threads): what the figure would be on an
    /// idle machine with one core per thread; `null` where CPU time is not available.
    pub steps_per_cpu_second: Option<f64>,
    /// The load average over the last minute when the run ended (Linux), for the record.
    pub load_average: Option<f64>,
    /// Mean march steps per photon, over all samples.
    pub steps_per_photon: f64,
    /// Photons stopped by the step cap over the whole run, warm-up included (0 in the
    /// dweet's closed room; a capped photon costs [`super::march::MAX_STEPS`] steps).
    pub capped: u64,
    /// Median ms of one headless `u(t)` call (default photons per call), over frames
    /// `0..frames` of a fresh dweet: for the `dweet` model, the JavaScript's own frame, the
    /// figure to compare with the JavaScript in Node (`benches/photon_js.mjs`).
    pub frame_ms: f64,
    /// Frames behind [`frame_ms`](Self::frame_ms).
    pub frames: u32,
    /// Median ms of the dweet's own pixel pass.
    pub pixels_ms: f64,
    /// Median ms of the pixel pass plus the display pass at 1920x1080.
    pub display_ms: f64,
    /// Median CPU ms (all threads) of the same: on an idle machine the wall time is about this
    /// over the threads the display pass runs on; `null` where CPU time is not available.
    pub display_cpu_ms: Option<f64>,
    /// Every tracing sample.
    pub samples: Vec<Sample>,
    /// The CPU features this build was compiled for (from `-C target-cpu`), among those that
    /// matter here.
    pub target_features: Vec<&'static str>,
    /// The tracing loop that ran, chosen at run time: for `fast`, [`fast::kernel`]
    /// (`"fast_x4 (AVX2 lanes)"` or `"fast (photon by photon)"`), for `chains`,
    /// [`chains::kernel`]; else the model's name.
    ///
    /// [`fast::kernel`]: crate::photon::models::fast::kernel
    /// [`chains::kernel`]: crate::photon::models::chains::kernel
    pub kernel: &'static str,
}

/// The median of some values (the mean of the middle two for an even count); 0 for none.
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if s.is_empty() {
        return 0.0;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    }
}

/// The SIMD features enabled at compile time.
pub fn target_features() -> Vec<&'static str> {
    let mut f = vec!["sse2"];
    if cfg!(target_feature = "sse4.1") {
        f.push("sse4.1");
    }
    if cfg!(target_feature = "avx") {
        f.push("avx");
    }
    if cfg!(target_feature = "avx2") {
        f.push("avx2");
    }
    if cfg!(target_feature = "fma") {
        f.push("fma");
    }
    if cfg!(target_feature = "avx512f") {
        f.push("avx512f");
    }
    f
}

/// CPU time so far of every thread of this process, in seconds, from
/// `/proc/self/task/*/schedstat` (Linux); `None` where that is not available.
pub fn process_cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for t in std::fs::read_dir("/proc/self/task").ok()? {
        let p = t.ok()?.path().join("schedstat");
        let s = std::fs::read_to_string(p).ok()?;
        ns += s.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// The one-minute load average (Linux `/proc/loadavg`).
pub fn load_average() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Runs the measurements.
pub fn run(cfg: &BenchConfig) -> Result<BenchResult> {
    if !(cfg.seconds.is_finite() && cfg.seconds > 0.0 && cfg.seconds <= 3600.0) {
        bail!(
            "--seconds must be more than 0 and at most 3600, not {}",
            cfg.seconds
        );
    }
    if !(1..=1000).contains(&cfg.repeats) {
        bail!("--repeats must be 1 to 1000, not {}", cfg.repeats);
    }
    if cfg.frames > 100_000 {
        bail!("--frames must be at most 100000, not {}", cfg.frames);
    }
    let mut d = PhotonDweet::new(Config {
        model: cfg.model,
        scale: cfg.scale,
        threads: cfg.threads,
        scalar: cfg.scalar,
        ..Config::default()
    })?;
    // A chunk: a frame's photons for the sequential model, a few batches per thread otherwise.
    let chunk = match cfg.model {
        ModelKind::Replay => super::DEFAULT_PHOTONS,
        _ => BATCH * 4 * d.threads() as u64,
    };
    d.trace(chunk); // warm-up: pool threads up, map pages touched
    let each = Duration::from_secs_f64(cfg.seconds / cfg.repeats as f64);
    let mut samples = Vec::new();
    for _ in 0..cfg.repeats {
        let (s0, p0) = (d.steps(), d.emitted());
        let cpu0 = process_cpu_seconds();
        let start = Instant::now();
        loop {
            d.trace(chunk);
            if start.elapsed() >= each {
                break;
            }
        }
        samples.push(Sample {
            seconds: start.elapsed().as_secs_f64(),
            steps: d.steps() - s0,
            photons: d.emitted() - p0,
            cpu_seconds: process_cpu_seconds().zip(cpu0).map(|(b, a)| b - a),
        });
    }
    let rate = |f: fn(&Sample) -> u64| {
        median(
            &samples
                .iter()
                .map(|s| f(s) as f64 / s.seconds)
                .collect::<Vec<_>>(),
        )
    };
    let (steps, photons) = samples
        .iter()
        .fold((0u64, 0u64), |(a, b), s| (a + s.steps, b + s.photons));

    // Headless frames of a fresh dweet, as `dweet capture` runs them.
    let mut fresh = PhotonDweet::new(Config {
        model: cfg.model,
        scale: cfg.scale,
        threads: cfg.threads,
        scalar: cfg.scalar,
        ..Config::default()
    })?;
    let mut cx = Context::new();
    let mut frame_times = Vec::new();
    for n in 0..cfg.frames as u64 {
        cx.set_frame(n + 1);
        let t0 = Instant::now();
        crate::program::Dweet::frame(&mut fresh, crate::clock::t_of(n), &mut cx);
        frame_times.push(t0.elapsed().as_secs_f64() * 1e3);
    }

    // The display: at least 5 and up to about a second of repeats.
    let mut x = Context::new();
    let mut frame = tiny_skia::Pixmap::new(1920, 1080).expect("non-zero");
    let (mut pix, mut total, mut cpu) = (Vec::new(), Vec::new(), Vec::new());
    let started = Instant::now();
    while pix.len() < 5 || (pix.len() < 200 && started.elapsed() < Duration::from_secs(1)) {
        let c0 = process_cpu_seconds();
        let t0 = Instant::now();
        d.draw_pixels(&mut x);
        let t1 = Instant::now();
        crate::display::render_frame_into(&x, &mut frame);
        let t2 = Instant::now();
        std::hint::black_box(frame.data()[0]);
        if let (Some(a), Some(b)) = (c0, process_cpu_seconds()) {
            cpu.push((b - a) * 1e3);
        }
        pix.push((t1 - t0).as_secs_f64() * 1e3);
        total.push((t2 - t0).as_secs_f64() * 1e3);
    }
    Ok(BenchResult {
        model: cfg.model.name().into(),
        threads: d.threads(),
        scale: cfg.scale,
        repeats: cfg.repeats,
        steps_per_second: rate(|s| s.steps),
        photons_per_second: rate(|s| s.photons),
        steps_per_cpu_second: samples
            .iter()
            .map(|s| s.cpu_seconds.map(|c| s.steps as f64 / c))
            .collect::<Option<Vec<f64>>>()
            .map(|v| median(&v)),
        load_average: load_average(),
        steps_per_photon: steps as f64 / photons.max(1) as f64,
        capped: d.capped(),
        frame_ms: median(&frame_times),
        frames: cfg.frames,
        pixels_ms: median(&pix),
        display_ms: median(&total),
        display_cpu_ms: (cpu.len() == total.len()).then(|| median(&cpu)),
        samples,
        target_features: target_features(),
        kernel: match cfg.model {
            ModelKind::Fast => crate::photon::models::fast::kernel(cfg.scalar),
            ModelKind::Chains => crate::photon::models::chains::kernel(cfg.scalar),
            m => m.name(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&[]), 0.0);
    }

    #[test]
    fn bad_configs_are_errors() {
        for (s, r) in [(0.0, 5), (f64::NAN, 5), (1.0, 0), (1e9, 5)] {
            let c = BenchConfig {
                seconds: s,
                repeats: r,
                ..BenchConfig::default()
            };
            assert!(run(&c).is_err(), "{s} {r}");
        }
    }
}
