//! The BRDF instrument: what one flat surface does with photons under each model, measured.
//!
//! The write-up says the dweet's reflectance "can probably only be obtained empirically". This
//! is the experiment. The surface is the half-space beyond 0 on one axis (default Y, as the
//! room's floor); photons arrive at incidence ωi from the normal, at a uniformly random azimuth,
//! and at a uniformly random phase, so that the first landing's depth is uniform in
//! [0, L·cos ωi] for an incident step of length L. L is 1 for `ideal`; for `cube` and `dweet` it
//! is the length of a uniform cube point in that direction (what their steps are). Each photon
//! then runs through the same [`fly`] kernel as in the room, until it escapes (its step lands
//! back in the air) or is absorbed after more than `rattles` consecutive landings.
//!
//! For `dweet` the incident step is the first `(a, b, z)`; its first new step is therefore
//! `(b, z, PRNG)`: the incident's normal and tangential parts move to other axes, which is
//! how adjacent ωi and ωr share random variables. The PRNG's `t` advances as the dweet's clock
//! would at 8320 photons per frame, and its X is the photon's, starting anywhere in 0..128.
//!
//! [`direct_light`] is the second experiment: a point light over an infinite floor, no bounces,
//! the landings compared with the inverse-square cosine law (equivalently, with the solid angle
//! each ring of the floor subtends).

use super::march::{fly, End, Event, Limits, Stepper};
use super::models::PhotonRng;
use super::models::{
    cube::CubeModel, fast::FastModel, ideal::IdealModel, replay::ReplayModel, Model, ModelKind,
};
use super::scene::Vec3;
use serde::Serialize;

/// The instrument's PRNG stream, apart from the room's.
const STREAM: u64 = 0xB0D;

/// What to measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrdfConfig {
    /// The model.
    pub model: ModelKind,
    /// Incidence ωi in degrees from the normal, 0 to 89.9.
    pub incidence_deg: f64,
    /// Consecutive landings before absorption.
    pub rattles: u32,
    /// Photons fired.
    pub photons: u64,
    /// The surface's normal axis: 0 = X, 1 = Y (floor), 2 = Z. Default: 1.
    pub normal: usize,
    /// Seed of the instrument's PRNG.
    pub seed: u64,
}

impl Default for BrdfConfig {
    fn default() -> Self {
        BrdfConfig {
            model: ModelKind::Ideal,
            incidence_deg: 0.0,
            rattles: 1,
            photons: 1_000_000,
            normal: 1,
            seed: 0,
        }
    }
}

/// Bins of the escape-probability table, over ωr from 0 to 90°.
pub const ESCAPE_BINS: usize = 18;

/// One row of the escape table: at the first landing, of the new steps pointing out at ωr in
/// this bin, the fraction that escaped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EscapeBin {
    /// Bin centre, degrees.
    pub omega_r_deg: f64,
    /// New steps pointing out in this bin.
    pub attempts: u64,
    /// Of those, the ones whose step landed in the air.
    pub escapes: u64,
    /// escapes / attempts (0 for an empty bin).
    pub probability: f64,
    /// The write-up's prediction, min(1, cos ωr / cos ωi), at the bin centre.
    pub predicted: f64,
}

/// What the instrument measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BrdfResult {
    /// The model's name.
    pub model: String,
    /// ωi, degrees.
    pub incidence_deg: f64,
    /// The rattle limit.
    pub rattles: u32,
    /// The normal axis, "x", "y" or "z".
    pub normal: String,
    /// Photons fired.
    pub photons: u64,
    /// Photons that escaped.
    pub reflected: u64,
    /// Photons absorbed.
    pub absorbed: u64,
    /// Photons stopped by the step cap (neither).
    pub capped: u64,
    /// absorbed / photons.
    pub absorbed_fraction: f64,
    /// reflected / photons: the total reflectance.
    pub reflectance: f64,
    /// Mean landings inside the surface per photon (the first landing and every rattle).
    pub mean_rattles: f64,
    /// Of the reflected photons, the fraction with ωr below 30° (Lambert: 0.25).
    pub p_below_30: f64,
    /// Of the reflected photons, the fraction with ωr below 60° (Lambert: 0.75).
    pub p_below_60: f64,
    /// Largest distance between the CDF of ωr and Lambert's sin²ωr (Kolmogorov-Smirnov).
    pub ks_lambert: f64,
    /// Of the reflected photons, the fraction within 30° of a cube diagonal (a direction into a
    /// corner). Lambert: [`LAMBERT_CORNER_FRACTION`].
    pub corner_fraction: f64,
    /// Reflected photons by ωr, in 1° bins from 0 to 90°.
    pub omega_r_hist: Vec<u64>,
    /// Reflected photons by cos ωr, in 20 bins from 0 to 1 (Lambert: proportional to cos ωr).
    pub cos_hist: Vec<u64>,
    /// The first landing's escape probability by ωr.
    pub escape: Vec<EscapeBin>,
}

/// The fraction of a Lambertian (cosine-weighted) hemisphere within 30° of the four diagonals,
/// by numerical integration (see the test).
pub const LAMBERT_CORNER_FRACTION: f64 = 0.5775;

/// True when the unit vector `u` is within 30° of a cube diagonal (the nearest diagonal has
/// the same signs as `u`, so this is |u|₁/√3 ≥ cos 30°).
#[inline]
pub fn near_diagonal(u: Vec3) -> bool {
    (u[0].abs() + u[1].abs() + u[2].abs()) / 3f64.sqrt() >= (30f64).to_radians().cos()
}

/// The length of a uniform cube point of [-1,1)³ in direction `d` (unit): r = ℓ·U^(1/3) with
/// ℓ = 1/max|dᵢ|, as the volume element r² dr makes it.
fn cube_length(d: Vec3, u: f64) -> f64 {
    let l = 1.0 / d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    l * u.cbrt()
}

/// A stepper that remembers the first step it gave.
struct First<'a, S: Stepper> {
    inner: &'a mut S,
    first: Option<Vec3>,
}

impl<S: Stepper> Stepper for First<'_, S> {
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        let n = self.inner.redirect(pos, step);
        self.first.get_or_insert(n);
        n
    }
}

/// One photon at the surface.
struct Shot {
    first_step: Option<Vec3>,
    landings: u64,
    escaped: Option<Vec3>,
    end: End,
}

/// Fires one photon: flies it until it escapes (stopping there) or is absorbed.
fn shoot<S: Stepper>(
    s: &mut S,
    solid: impl Fn(Vec3) -> bool,
    start: Vec3,
    step: Vec3,
    limits: Limits,
) -> Shot {
    let mut rec = First {
        inner: s,
        first: None,
    };
    let (mut landings, mut escaped) = (0, None);
    let f = fly(solid, &mut rec, start, step, limits, |e| match e {
        Event::Hit(_) => {
            landings += 1;
            true
        }
        Event::Escape(s) => {
            escaped = Some(s);
            false
        }
    });
    Shot {
        first_step: rec.first,
        landings,
        escaped,
        end: f.end,
    }
}

/// Runs the instrument.
pub fn measure(cfg: &BrdfConfig) -> anyhow::Result<BrdfResult> {
    if !(0.0..=89.9).contains(&cfg.incidence_deg) {
        anyhow::bail!(
            "--incidence must be 0 to 89.9 degrees, not {}",
            cfg.incidence_deg
        );
    }
    if cfg.normal > 2 {
        anyhow::bail!("the normal axis must be x, y or z");
    }
    if cfg.photons == 0 {
        anyhow::bail!("--photons must be at least 1");
    }
    let a = cfg.normal;
    let (t1, t2) = ((a + 1) % 3, (a + 2) % 3);
    let wi = cfg.incidence_deg.to_radians();
    let limits = Limits {
        rattles: cfg.rattles,
        max_steps: 1 << 20,
    };
    let solid = move |p: Vec3| p[a] > 0.0;
    let mut r = BrdfResult {
        model: cfg.model.name().into(),
        incidence_deg: cfg.incidence_deg,
        rattles: cfg.rattles,
        normal: ["x", "y", "z"][a].into(),
        photons: cfg.photons,
        reflected: 0,
        absorbed: 0,
        capped: 0,
        absorbed_fraction: 0.0,
        reflectance: 0.0,
        mean_rattles: 0.0,
        p_below_30: 0.0,
        p_below_60: 0.0,
        ks_lambert: 0.0,
        corner_fraction: 0.0,
        omega_r_hist: vec![0; 90],
        cos_hist: vec![0; 20],
        escape: Vec::new(),
    };
    let mut attempts = [0u64; ESCAPE_BINS];
    let mut escapes = [0u64; ESCAPE_BINS];
    let (mut hits, mut corners) = (0u64, 0u64);
    let mut dweet = ReplayModel::new();
    for i in 0..cfg.photons {
        let mut rng = PhotonRng::new(cfg.seed ^ STREAM, i);
        let phi = std::f64::consts::TAU * rng.unit();
        let mut d = [0.0; 3];
        d[a] = wi.cos();
        d[t1] = wi.sin() * phi.cos();
        d[t2] = wi.sin() * phi.sin();
        let len = match cfg.model {
            ModelKind::Ideal | ModelKind::Fast | ModelKind::Lanes => 1.0,
            _ => cube_length(d, rng.unit()),
        };
        let step = d.map(|v| v * len);
        let mut start = [0.0; 3];
        start[a] = -rng.unit() * step[a];
        start[t1] = 128.0 * rng.unit();
        start[t2] = 128.0 * rng.unit();
        let shot = match cfg.model {
            ModelKind::Replay | ModelKind::Chains => {
                dweet.t = crate::clock::t_of(i / 8320);
                shoot(&mut dweet, solid, start, step, limits)
            }
            ModelKind::Cube => shoot(&mut CubeModel::new(cfg.seed, i), solid, start, step, limits),
            ModelKind::Ideal => shoot(
                &mut IdealModel::new(cfg.seed, i),
                solid,
                start,
                step,
                limits,
            ),
            // f32 steps in the f64 kernel: the fast model's directions, not its f32 positions.
            ModelKind::Fast | ModelKind::Lanes => {
                shoot(&mut FastModel::new(cfg.seed, i), solid, start, step, limits)
            }
        };
        let landings = shot.landings;
        let mut first: Option<usize> = None; // escape bin of the first new step, if it points out
        hits += landings;
        if let Some(s) = shot.first_step {
            if s[a] < 0.0 {
                let b = bin_of(cos_from_normal(s, a), ESCAPE_BINS);
                attempts[b] += 1;
                first = Some(b);
            }
        }
        match (shot.escaped, shot.end) {
            (Some(s), _) => {
                r.reflected += 1;
                let c = cos_from_normal(s, a);
                r.omega_r_hist[bin_of(c, 90)] += 1;
                r.cos_hist[((c * 20.0) as usize).min(19)] += 1;
                let l = norm(s);
                corners += near_diagonal(s.map(|v| v / l)) as u64;
                if landings == 1 {
                    if let Some(b) = first {
                        escapes[b] += 1;
                    }
                }
            }
            (None, End::Absorbed) => r.absorbed += 1,
            (None, _) => r.capped += 1,
        }
    }
    let n = cfg.photons as f64;
    r.absorbed_fraction = r.absorbed as f64 / n;
    r.reflectance = r.reflected as f64 / n;
    r.mean_rattles = hits as f64 / n;
    let refl = r.reflected.max(1) as f64;
    r.p_below_30 = r.omega_r_hist[..30].iter().sum::<u64>() as f64 / refl;
    r.p_below_60 = r.omega_r_hist[..60].iter().sum::<u64>() as f64 / refl;
    r.corner_fraction = corners as f64 / refl;
    let mut cum = 0u64;
    for (k, h) in r.omega_r_hist.iter().enumerate() {
        cum += h;
        let lambert = ((k + 1) as f64).to_radians().sin().powi(2);
        r.ks_lambert = r.ks_lambert.max((cum as f64 / refl - lambert).abs());
    }
    let width = 90.0 / ESCAPE_BINS as f64;
    r.escape = (0..ESCAPE_BINS)
        .map(|b| {
            let centre = (b as f64 + 0.5) * width;
            EscapeBin {
                omega_r_deg: centre,
                attempts: attempts[b],
                escapes: escapes[b],
                probability: escapes[b] as f64 / attempts[b].max(1) as f64,
                predicted: (centre.to_radians().cos() / wi.cos()).min(1.0),
            }
        })
        .collect();
    Ok(r)
}

fn norm(v: Vec3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// cos ωr of an outgoing step: its part against the normal over its length.
fn cos_from_normal(s: Vec3, a: usize) -> f64 {
    (-s[a] / norm(s)).clamp(0.0, 1.0)
}

/// The ωr bin (of `bins` over 0..90°) of an outgoing direction with this cosine.
fn bin_of(c: f64, bins: usize) -> usize {
    let deg = c.acos().to_degrees();
    ((deg / 90.0 * bins as f64) as usize).min(bins - 1)
}

/// One ring of the floor in [`direct_light`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ring {
    /// Polar angle from straight down, low edge, degrees.
    pub from_deg: f64,
    /// High edge, degrees.
    pub to_deg: f64,
    /// Photons that landed in the ring.
    pub landed: u64,
    /// landed / (photons · solid angle / 4π): 1 where the inverse-square cosine law holds.
    pub ratio: f64,
}

/// Direct light on an infinite floor `height` below a point light, no bounces (rattles 0), in
/// rings of 10° from straight down to 70°.
pub fn direct_light(model: ModelKind, photons: u64, height: f64, seed: u64) -> Vec<Ring> {
    let solid = move |p: Vec3| p[1] > height;
    let limits = Limits {
        rattles: 0,
        max_steps: 1 << 20,
    };
    let mut landed = [0u64; 7];
    let mut dweet = ReplayModel::new();
    let mut ring_of = |p: Vec3| {
        let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
        let theta = r.atan2(p[1]).to_degrees();
        if theta < 70.0 {
            landed[(theta / 10.0) as usize] += 1;
        }
    };
    for i in 0..photons {
        let f = |m: &mut dyn ModelStepper| {
            let (off, step) = m.emit_();
            if step[1] <= 0.0 {
                return None; // away from the floor: it never lands
            }
            let mut at = None;
            let f = fly(solid, &mut DynStepper(m), off, step, limits, |e| {
                if let Event::Hit(p) = e {
                    at = Some(p);
                }
                true
            });
            Some((f, at))
        };
        let out = match model {
            ModelKind::Replay | ModelKind::Chains => {
                dweet.t = crate::clock::t_of(i / 8320);
                let o = f(&mut dweet);
                if let Some((fl, _)) = o {
                    dweet.carry = fl.step;
                }
                o
            }
            ModelKind::Cube => f(&mut CubeModel::new(seed ^ STREAM, i)),
            ModelKind::Ideal => f(&mut IdealModel::new(seed ^ STREAM, i)),
            ModelKind::Fast | ModelKind::Lanes => f(&mut FastModel::new(seed ^ STREAM, i)),
        };
        if let Some((_, Some(p))) = out {
            ring_of([p[0], p[1], p[2]]);
        }
    }
    (0..7)
        .map(|k| {
            let (a, b) = ((k * 10) as f64, (k * 10 + 10) as f64);
            let expected = photons as f64 * (a.to_radians().cos() - b.to_radians().cos()) / 2.0;
            Ring {
                from_deg: a,
                to_deg: b,
                landed: landed[k],
                ratio: landed[k] as f64 / expected,
            }
        })
        .collect()
}

/// [`Model`] as a trait object (emit and redirect), for [`direct_light`].
trait ModelStepper {
    fn emit_(&mut self) -> (Vec3, Vec3);
    fn redirect_(&mut self, pos: Vec3, step: Vec3) -> Vec3;
}

impl<M: Model> ModelStepper for M {
    fn emit_(&mut self) -> (Vec3, Vec3) {
        self.emit()
    }
    fn redirect_(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        self.redirect(pos, step)
    }
}

struct DynStepper<'a>(&'a mut dyn ModelStepper);

impl Stepper for DynStepper<'_> {
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        self.0.redirect_(pos, step)
    }
}
