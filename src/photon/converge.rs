//! Error against run time: the photon dweet run headless as fast as it goes, its image judged
//! against a [`Reference`] at log-spaced moments, and the log-log slope of the error fitted.
//!
//! A run calls [`PhotonDweet`]'s `u(t)` (the dweet as it runs, drawing included) with the
//! site's `t` for call n, and records a [`Row`] after calls 1, 2, 4, 5, 8, 11, 16, 22, 32, …
//! (⌊2^(k/2)⌋: two rows per doubling) and after the last call. Seconds are the wall time spent
//! inside the calls; judging a row is not counted. A row's photons, steps and errors depend
//! only on the calls made, never on the thread count (for models that give the same map for
//! any thread count, which every model here does); only its seconds do.
//!
//! **Which rows the slope is fitted on.** A reference of `R` photons has noise `σ_ref` of its
//! own (measured from its halves), and against it a run's expected squared error is
//! `σ_run² + σ_ref²`, the two being independent. Rows where `σ_ref` is more than a third of the
//! measured error are kept in the table but not fitted: in the fitted rows the reference adds at
//! most 5.4% to the error. Each row also carries the error with `σ_ref²` subtracted
//! ([`Row::rel_rmse_net`]), and the slope is fitted on that.

use super::error;
use super::reference::Reference;
use super::{Config, PhotonDweet};
use crate::canvas::Context;
use crate::photon::models::ModelKind;
use crate::program::Dweet;
use anyhow::{bail, Result};
use serde::Serialize;
use std::time::Instant;

/// A row is fitted only if the reference's noise is at most this share of its error.
pub const MAX_REF_SHARE: f64 = 1.0 / 3.0;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergeConfig {
    /// The model.
    pub model: ModelKind,
    /// The scene's scale.
    pub scale: u32,
    /// Photons per `u(t)` call.
    pub per_call: u64,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Stop after this much wall time in calls (infinite: only `max_photons` stops the run).
    pub seconds: f64,
    /// Also stop once this many photons have been emitted.
    pub max_photons: Option<u64>,
    /// The run's seed (the reference's halves use their own).
    pub seed: u64,
}

impl ConvergeConfig {
    /// The dweet's settings for this run.
    pub fn dweet_config(&self) -> Config {
        Config {
            model: self.model,
            photons: self.per_call,
            scale: self.scale,
            threads: self.threads,
            seed: self.seed,
            ..Config::default()
        }
    }
}

/// One moment of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Row {
    /// Wall seconds spent in `u(t)` calls so far.
    pub seconds: f64,
    /// `u(t)` calls so far.
    pub frames: u64,
    /// Photons emitted so far.
    pub photons: u64,
    /// March steps taken so far.
    pub steps: u64,
    /// Photons stopped by the step cap so far (none in the dweet's closed room, but counted).
    pub capped: u64,
    /// Relative RMSE of the irradiance estimate against the reference.
    pub rel_rmse: f64,
    /// The same with the reference's own noise variance subtracted (0 if it would go negative).
    pub rel_rmse_net: f64,
    /// The estimate's overall brightness relative to the reference ([`error::shape_error`]).
    pub brightness: f64,
    /// The relative RMSE once that brightness is divided out: the error in the image's shape.
    pub rel_rmse_shape: f64,
    /// PSNR in dB of the tone-mapped greys against the reference's.
    pub psnr: f64,
    /// The window title's estimate of the error ([`error::HalfSplit`]); NaN before it has one.
    pub estimate: f64,
    /// True when the row is used for the slope (reference noise ≤ [`MAX_REF_SHARE`] of the error).
    pub fitted: bool,
}

/// When a target error was reached, or is predicted to be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reach {
    /// The target relative RMSE (reference noise removed).
    pub rel_rmse: f64,
    /// Seconds of the first row at or below it, if the run got there.
    pub reached_seconds: Option<f64>,
    /// Photons of that row.
    pub reached_photons: Option<u64>,
    /// Photons the fit predicts for it.
    pub predicted_photons: f64,
    /// Seconds that takes at the run's overall photon rate.
    pub predicted_seconds: f64,
}

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The run's model.
    pub model: String,
    /// The reference's model (the run's own unless judged against another).
    pub reference_model: String,
    /// The scene's scale.
    pub scale: u32,
    /// Photons per call.
    pub per_call: u64,
    /// Photons in the reference.
    pub ref_photons: u64,
    /// The reference's own relative RMSE, measured from its halves.
    pub ref_noise: f64,
    /// The rows, in order.
    pub rows: Vec<Row>,
    /// The fitted slope of ln(rel_rmse_net) against ln(photons) over the fitted rows (NaN
    /// with fewer than 3).
    pub slope: f64,
    /// The fit's intercept (ln rel RMSE at one photon).
    pub intercept: f64,
    /// Photons per second over the whole run.
    pub photons_per_second: f64,
    /// The target, if one was asked for.
    pub target: Option<Reach>,
}

/// Whether call count `frames` (from 1) is a checkpoint: ⌊2^(k/2)⌋ for some k.
pub fn is_checkpoint(frames: u64) -> bool {
    frames > 0 && next_checkpoint(frames - 1) == frames
}

/// The first checkpoint after `frames`.
pub fn next_checkpoint(frames: u64) -> u64 {
    (0..128u32)
        .map(|k| {
            let p = 2f64.powf(k as f64 / 2.0).floor();
            if p >= u64::MAX as f64 {
                u64::MAX
            } else {
                p as u64
            }
        })
        .find(|&c| c > frames)
        .unwrap_or(u64::MAX)
}

/// Least-squares fit of ln y = a + s ln x; `(s, a)`, or `None` with fewer than 3 usable points.
pub fn fit_loglog(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let s = sxy / sxx;
    Some((s, my - s * mx))
}

/// Judges one moment of `d` against the reference.
fn judge(d: &PhotonDweet, cells: &[super::march::Cell], r: &Reference, rc: &[u32]) -> Row {
    let counts = error::counts(cells, d.map());
    let rel = error::rel_rmse(&counts, d.emitted(), rc, r.photons());
    let noise = r.noise();
    let net = (rel * rel - noise * noise).max(0.0).sqrt();
    let (brightness, rel_rmse_shape) = error::shape_error(&counts, d.emitted(), rc, r.photons());
    Row {
        seconds: 0.0,
        frames: 0,
        photons: d.emitted(),
        steps: d.steps(),
        capped: d.capped(),
        rel_rmse: rel,
        rel_rmse_net: net,
        brightness,
        rel_rmse_shape,
        psnr: error::psnr(
            &counts,
            d.emitted(),
            rc,
            r.photons(),
            d.config().tone,
            d.scene().scale,
        ),
        estimate: d.error_estimate().unwrap_or(f64::NAN),
        fitted: noise <= MAX_REF_SHARE * rel,
    }
}

/// Runs `cfg` against `reference`, calling `on_row` as each row is recorded.
pub fn run(
    cfg: &ConvergeConfig,
    reference: &Reference,
    target: Option<f64>,
    mut on_row: impl FnMut(&Row),
) -> Result<Report> {
    if reference.key.scale != cfg.scale {
        bail!(
            "the reference is of scale {}, the run of scale {}",
            reference.key.scale,
            cfg.scale
        );
    }
    if cfg.seconds.is_nan() || cfg.seconds < 0.0 {
        bail!("--seconds must be a number of seconds, not {}", cfg.seconds);
    }
    let mut d = PhotonDweet::new(cfg.dweet_config())?;
    let cells = error::surface_cells(d.table());
    let rc = reference.counts();
    if rc.len() != cells.len() {
        bail!(
            "the reference has {} pixels, the run {}: not the same scene",
            rc.len(),
            cells.len()
        );
    }
    let mut x = Context::new();
    let mut rows = Vec::new();
    let mut secs = 0.0;
    let mut n = 0u64;
    loop {
        x.set_frame(n + 1);
        let t0 = Instant::now();
        d.frame(crate::clock::t_of(n), &mut x);
        secs += t0.elapsed().as_secs_f64();
        n += 1;
        let done = secs >= cfg.seconds || cfg.max_photons.is_some_and(|m| d.emitted() >= m);
        if is_checkpoint(n) || done {
            let mut row = judge(&d, &cells, reference, &rc);
            row.seconds = secs;
            row.frames = n;
            on_row(&row);
            rows.push(row);
        }
        if done {
            break;
        }
    }
    let fitted: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.fitted)
        .map(|r| (r.photons as f64, r.rel_rmse_net))
        .collect();
    let (slope, intercept) = fit_loglog(&fitted).unwrap_or((f64::NAN, f64::NAN));
    let last = rows.last().copied();
    let rate = last.map_or(f64::NAN, |r| r.photons as f64 / r.seconds.max(1e-9));
    let target = target.map(|t| {
        // Any row counts: its net error already has the reference's noise taken out, even
        // where that noise is too large for the row to enter the slope fit.
        let hit = rows.iter().find(|r| r.rel_rmse_net <= t);
        let predicted_photons = ((t.ln() - intercept) / slope).exp();
        Reach {
            rel_rmse: t,
            reached_seconds: hit.map(|r| r.seconds),
            reached_photons: hit.map(|r| r.photons),
            predicted_photons,
            predicted_seconds: predicted_photons / rate,
        }
    });
    Ok(Report {
        model: cfg.model.to_string(),
        reference_model: reference.key.model.to_string(),
        scale: cfg.scale,
        per_call: cfg.per_call,
        ref_photons: reference.photons(),
        ref_noise: reference.noise(),
        rows,
        slope,
        intercept,
        photons_per_second: rate,
        target,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoints_are_two_per_doubling() {
        let c: Vec<u64> = (1..=64).filter(|&n| is_checkpoint(n)).collect();
        assert_eq!(c, vec![1, 2, 4, 5, 8, 11, 16, 22, 32, 45, 64]);
        assert_eq!(next_checkpoint(64), 90);
        assert!(!is_checkpoint(0));
    }

    #[test]
    fn fits_a_power_law() {
        let pts: Vec<(f64, f64)> = (1..10)
            .map(|k| (k as f64 * 100.0, 3.0 * (k as f64 * 100.0).powf(-0.5)))
            .collect();
        let (s, a) = fit_loglog(&pts).unwrap();
        assert!((s + 0.5).abs() < 1e-12 && (a - 3f64.ln()).abs() < 1e-9);
        assert!(fit_loglog(&pts[..2]).is_none());
        assert!(fit_loglog(&[(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]).is_none());
    }
}
