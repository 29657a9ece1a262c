//! The `dweet` model's feedback PRNG over long runs: how random `S(X*1e3+t)*1e4%1` stays as
//! `t` grows, measured as the model uses it.
//!
//! [`sample`] traces the dweet's photons in its room, in order, as [`super::PhotonDweet`] does
//! (each photon starting with the step the last one ended with, `t` advancing by a frame per
//! call from `t0`), and records every new Z the PRNG hands out. [`Quality`] judges them:
//! - a chi-square over [`BINS`] equal bins of (z + 1)/2 against the uniform distribution (the
//!   sign is sin's, the magnitude a fraction), and one against the distribution the formula
//!   itself gives for a uniformly random angle ([`formula_bins`]), each against its 0.1%
//!   critical value. They differ: `sin` lingers near ±1, so in the last unit of `1e4·|sin|` the
//!   fraction piles up near 1, and |z| > 63/64 comes out 4.4% more often than uniform. That is the
//!   formula's at any `t`; the second chi-square measures what precision adds to it;
//! - the lag-1 serial correlation of consecutive values;
//! - how many distinct values there are, and how many distinct steps photons start with (a
//!   photon's whole flight follows from its first step, so a repeated start is a repeated photon).
//!
//! Why it can degenerate: `X*1e3+t` is rounded to the spacing of f64 at `t`, 2^(⌊log2 t⌋−52).
//! The photon's X adds at most about 1.3·10^5 to `t`, so once that spacing is large, X takes
//! few distinct values in the sum, and past 2^70 (t ≈ 1.2·10^21 s) none: `sin` sees `t` alone,
//! every new Z in a frame is the same number, and the steps collapse onto (z, z, z).

use super::march::{fly, Limits, Stepper};
use super::models::dweet::{DweetModel, FIRST_STEP};
use super::scene::{solid_js_fast, Scene, Vec3};

/// Histogram bins of the chi-square.
pub const BINS: usize = 64;
/// An hour of frames, in seconds of `t` (216 000 frames).
pub const HOUR: f64 = 3600.0;
/// A day, in seconds (5 184 000 frames).
pub const DAY: f64 = 86_400.0;
/// A year of 365 days, in seconds (1 892 160 000 frames).
pub const YEAR: f64 = 365.0 * DAY;

/// The PRNG's output during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// `t` of the first call.
    pub t0: f64,
    /// Every new Z, in order.
    pub z: Vec<f64>,
    /// Photons traced.
    pub photons: u64,
    /// Distinct first steps among them.
    pub distinct_starts: usize,
    /// Photons stopped by the step cap.
    pub capped: u64,
}

struct Recorder<'a> {
    m: DweetModel,
    out: &'a mut Vec<f64>,
}

impl Stepper for Recorder<'_> {
    #[inline]
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        let s = self.m.redirect(pos, step);
        self.out.push(s[2]);
        s
    }
}

/// Traces `frames` calls of `per_frame` photons of the `dweet` model, the call n at
/// `t0 + t_of(n)`, recording the PRNG's output.
pub fn sample(t0: f64, frames: u64, per_frame: u64) -> Sample {
    let light = Scene::dweet().light;
    let mut z = Vec::new();
    let mut m = DweetModel::new();
    let mut starts = Vec::new();
    let mut capped = 0;
    for n in 0..frames {
        m.t = t0 + crate::clock::t_of(n);
        if m.t == 0.0 {
            m.carry = FIRST_STEP;
        }
        for _ in 0..per_frame {
            starts.push(m.carry.map(f64::to_bits));
            let mut r = Recorder { m, out: &mut z };
            let f = fly(
                solid_js_fast,
                &mut r,
                light,
                m.carry,
                Limits::default(),
                |_| true,
            );
            m = r.m;
            m.carry = f.step;
            capped += (f.end == super::march::End::StepCap) as u64;
        }
    }
    starts.sort_unstable();
    starts.dedup();
    Sample {
        t0,
        z,
        photons: frames * per_frame,
        distinct_starts: starts.len(),
        capped,
    }
}

/// The uniform distribution over the [`BINS`] bins.
pub const UNIFORM: [f64; BINS] = [1.0 / BINS as f64; BINS];

/// The probability of each of the [`BINS`] bins of (z + 1)/2 for `z = sin(θ)·1e4 % 1` with θ
/// uniformly random: |z| < a has probability Σ_k (2/π)(asin((k+a)/1e4) − asin(k/1e4)) over the
/// 10⁴ units k of `1e4·|sin θ|`, and the sign is sin's, either with probability 1/2.
pub fn formula_bins() -> [f64; BINS] {
    let half = BINS / 2;
    let below = |a: f64| -> f64 {
        (0..10_000)
            .map(|k| ((k as f64 + a) / 1e4).min(1.0).asin() - (k as f64 / 1e4).asin())
            .sum::<f64>()
            * std::f64::consts::FRAC_2_PI
    };
    let cdf: Vec<f64> = (0..=half).map(|j| below(j as f64 / half as f64)).collect();
    let mut p = [0.0; BINS];
    for j in 0..half {
        let m = 0.5 * (cdf[j + 1] - cdf[j]); // |z| in [j/32, (j+1)/32)
        p[half + j] = m;
        p[half - 1 - j] = m;
    }
    p
}

/// The chi-square of (v + 1)/2 over [`BINS`] equal bins of [0, 1), against the bin
/// probabilities `p` (NaN with no values).
pub fn chi_square(v: &[f64], p: &[f64; BINS]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut h = [0u64; BINS];
    for &z in v {
        let b = (((z + 1.0) / 2.0) * BINS as f64) as usize;
        h[b.min(BINS - 1)] += 1;
    }
    let n = v.len() as f64;
    h.iter()
        .zip(p)
        .map(|(&o, &p)| (o as f64 - n * p) * (o as f64 - n * p) / (n * p))
        .sum()
}

/// The chi-square a uniform sample exceeds with probability 0.001, for `dof` degrees of
/// freedom (Wilson–Hilferty: 103.4 for 63).
pub fn chi_square_limit(dof: usize) -> f64 {
    let k = dof as f64;
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + 3.0902 * a.sqrt()).powi(3)
}

/// The lag-1 serial correlation of `v` (NaN with fewer than 3 values or no variance).
pub fn serial_correlation(v: &[f64]) -> f64 {
    if v.len() < 3 {
        return f64::NAN;
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var: f64 = v.iter().map(|x| (x - mean) * (x - mean)).sum();
    let cov: f64 = v.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum();
    if var > 0.0 {
        cov / var
    } else {
        f64::NAN
    }
}

/// How random a [`Sample`] is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Quality {
    /// `t` of the first call.
    pub t0: f64,
    /// Values judged.
    pub values: usize,
    /// Distinct values among them.
    pub distinct: usize,
    /// Photons traced.
    pub photons: u64,
    /// Distinct first steps of those photons.
    pub distinct_starts: usize,
    /// Chi-square over [`BINS`] bins against the uniform distribution.
    pub chi2_uniform: f64,
    /// Chi-square against the formula's own distribution ([`formula_bins`]).
    pub chi2: f64,
    /// Its 0.1% critical value.
    pub chi2_limit: f64,
    /// Lag-1 serial correlation.
    pub serial: f64,
    /// Photons capped.
    pub capped: u64,
}

impl Quality {
    /// Judges a sample.
    pub fn of(s: &Sample) -> Quality {
        let mut bits: Vec<u64> = s.z.iter().map(|v| v.to_bits()).collect();
        bits.sort_unstable();
        bits.dedup();
        Quality {
            t0: s.t0,
            values: s.z.len(),
            distinct: bits.len(),
            photons: s.photons,
            distinct_starts: s.distinct_starts,
            chi2_uniform: chi_square(&s.z, &UNIFORM),
            chi2: chi_square(&s.z, &formula_bins()),
            chi2_limit: chi_square_limit(BINS - 1),
            serial: serial_correlation(&s.z),
            capped: s.capped,
        }
    }

    /// True when the histogram passes (chi-square against the formula's distribution under its
    /// 0.1% value) and the serial
    /// correlation is within four standard errors (4/√values) of 0.
    pub fn passes(&self) -> bool {
        self.chi2 < self.chi2_limit && self.serial.abs() < 4.0 / (self.values as f64).sqrt()
    }
}

/// What a run started at `t0` draws: its error against a reference.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImageRow {
    /// `t` of the first call.
    pub t0: f64,
    /// Photons traced.
    pub photons: u64,
    /// Cells with a count.
    pub cells_lit: usize,
    /// Relative RMSE against the reference ([`super::error::rel_rmse`]).
    pub rel_rmse: f64,
    /// The same with the reference's own noise taken out.
    pub rel_rmse_net: f64,
    /// The run's own estimate of its error (noise only, as the window title shows it).
    pub estimate: f64,
}

/// Runs the photon dweet (the `dweet` model, its defaults) for `frames` calls from `t0`, the
/// call n at `t0 + t_of(n)`, and judges its image against `r` (a `dweet` reference of 8320
/// photons per call).
pub fn image_error(t0: f64, frames: u64, r: &super::reference::Reference) -> ImageRow {
    use crate::program::Dweet;
    let mut d = super::PhotonDweet::new(super::Config::default())
        .expect("the default photon dweet always builds");
    let mut x = crate::canvas::Context::new();
    for n in 0..frames {
        x.set_frame(n + 1);
        d.frame(t0 + crate::clock::t_of(n), &mut x);
    }
    let cells = super::error::surface_cells(d.table());
    let counts = super::error::counts(&cells, d.map());
    let rel = super::error::rel_rmse(&counts, d.emitted(), &r.counts(), r.photons());
    let noise = r.noise();
    ImageRow {
        t0,
        photons: d.emitted(),
        cells_lit: d.map().cells().len(),
        rel_rmse: rel,
        rel_rmse_net: (rel * rel - noise * noise).max(0.0).sqrt(),
        estimate: d.error_estimate().unwrap_or(f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn good_for_a_year_of_frames_degenerate_past_1e16_seconds() {
        for t0 in [0.0, HOUR, YEAR] {
            let q = Quality::of(&sample(t0, 20, 8320));
            assert!(q.passes(), "{q:?}");
            assert_eq!((q.distinct, q.distinct_starts), (q.values, 166_400));
        }
        // Past 1e16 s the sum X*1e3+t keeps too few of X's bits: repeated values and photons.
        let q = Quality::of(&sample(1e16, 20, 8320));
        assert!(!q.passes() && q.chi2 > 10.0 * q.chi2_limit, "{q:?}");
        assert!(q.distinct < q.values / 5, "{q:?}");
        // Past 1e17 s photons repeat: `t` no longer moves from frame to frame (a frame's
        // 1/60 s is under half its spacing), the state is finite, and the chain falls into a cycle.
        let q = Quality::of(&sample(1e17, 3, 8320));
        assert!(q.distinct_starts < 12_000, "{q:?}");
        // Past 2^70 s sin sees t alone: one value, and three photon starts (z,z,z) after two.
        let q = Quality::of(&sample(2f64.powi(70), 3, 8320));
        assert_eq!((q.distinct, q.distinct_starts), (1, 3), "{q:?}");
        assert!(q.serial.is_nan() || q.serial > 0.99);
    }

    #[test]
    fn the_formula_is_not_quite_uniform() {
        let p = formula_bins();
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(p[0], p[63]);
        // The end bins (|z| near 1) get 4.4% more than 1/64; the middle ones 0.5% less.
        assert!((1.04..1.05).contains(&(p[63] * 64.0)), "{}", p[63] * 64.0);
        assert!((p[40] * 64.0 - 1.0).abs() < 0.01, "{}", p[40] * 64.0);
        // And the formula on uniformly random angles follows it, not the uniform bins.
        let mut r = crate::photon::models::PhotonRng::new(0, 4);
        let z: Vec<f64> = (0..2_000_000)
            .map(|_| crate::photon::models::dweet::frac((r.unit() * 1e3).sin() * 1e4))
            .collect();
        assert!(chi_square(&z, &p) < chi_square_limit(63));
        assert!(chi_square(&z, &UNIFORM) > chi_square_limit(63));
    }

    #[test]
    fn the_statistics_see_what_they_should() {
        let mut r = crate::photon::models::PhotonRng::new(0, 3);
        let good: Vec<f64> = (0..100_000).map(|_| r.signed()).collect();
        assert!(chi_square(&good, &UNIFORM) < chi_square_limit(63));
        assert!(serial_correlation(&good).abs() < 0.0126);
        // A sample from 20 values, or a ramp, fails.
        let few: Vec<f64> = good.iter().map(|v| (v * 10.0).round() / 10.5).collect();
        assert!(chi_square(&few, &UNIFORM) > chi_square_limit(63));
        let ramp: Vec<f64> = (0..1000).map(|i| i as f64 / 500.0 - 1.0).collect();
        assert!(serial_correlation(&ramp) > 0.99);
        assert!((chi_square_limit(63) - 103.4).abs() < 0.5);
        assert!(
            chi_square(&[], &UNIFORM).is_nan() && serial_correlation(&[1.0, 1.0, 1.0]).is_nan()
        );
    }
}
