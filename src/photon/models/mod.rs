//! The photon models: how a photon leaves the light and how it picks a new step when it lands
//! inside a surface. One file per model, all behind [`Model`]:
//!
//! - [`dweet`]: the dweet's own, operation by operation: a cube step whose Z alone is new at each
//!   landing (the old Z and Y move to Y and X), from a feedback PRNG of `t` and the photon's X;
//!   the step a photon ends with is the next photon's first step.
//! - [`cube`]: a fresh point in the cube [-1,1)³ at each landing, from a good PRNG seeded per
//!   photon: the dweet's step shape without its shortcuts.
//! - [`ideal`]: a unit step in a uniformly random direction, with a uniformly random depth at
//!   the first landing: the write-up's analysis, which should give Lambert's law.
//! - [`fast`]: `ideal`'s random numbers with f32 positions, marched eight photons at a time;
//!   `ideal` is its f64 reference.
//!
//! Comparing them measures what each shortcut costs (`dweet brdf`).

pub mod cube;
pub mod dweet;
pub mod fast;
pub mod ideal;

pub use super::march::Stepper;
use super::scene::Vec3;
use rand_xoshiro::rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// A photon model: where a photon's flight starts, and (as a [`Stepper`]) how it rattles.
pub trait Model: Stepper {
    /// The first step of a photon leaving the light, and an offset from the light to start at.
    fn emit(&mut self) -> (Vec3, Vec3);
}

/// Which model, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ModelKind {
    /// The faithful model.
    #[default]
    Dweet,
    /// Cube steps, good PRNG.
    Cube,
    /// Unit-sphere steps, uniform depth, good PRNG.
    Ideal,
    /// `ideal` in f32 lanes: the fast path.
    Fast,
}

impl ModelKind {
    /// Every model, in `--model` help order.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Dweet,
        ModelKind::Cube,
        ModelKind::Ideal,
        ModelKind::Fast,
    ];

    /// The model's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Dweet => "dweet",
            ModelKind::Cube => "cube",
            ModelKind::Ideal => "ideal",
            ModelKind::Fast => "fast",
        }
    }

    /// Parses a model name, with an error that lists the names.
    pub fn parse(s: &str) -> anyhow::Result<ModelKind> {
        ModelKind::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                anyhow::anyhow!("unknown model {s:?}: the models are dweet, cube, ideal, fast")
            })
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The good PRNG of the clean models: xoshiro256++ seeded per photon, so photon `index` gets
/// the same numbers whichever thread traces it.
#[derive(Debug, Clone)]
pub struct PhotonRng(Xoshiro256PlusPlus);

impl PhotonRng {
    /// The stream of photon `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        let s = index ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17);
        PhotonRng(Xoshiro256PlusPlus::seed_from_u64(s))
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [-1, 1).
    #[inline]
    pub fn signed(&mut self) -> f64 {
        self.unit() * 2.0 - 1.0
    }

    /// A uniformly random unit vector.
    #[inline]
    pub fn sphere(&mut self) -> Vec3 {
        let z = self.signed();
        let phi = std::f64::consts::TAU * self.unit();
        let r = (1.0 - z * z).max(0.0).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in ModelKind::ALL {
            assert_eq!(ModelKind::parse(m.name()).unwrap(), m);
        }
        assert!(ModelKind::parse("quick")
            .unwrap_err()
            .to_string()
            .contains("ideal"));
    }

    #[test]
    fn rng_is_per_photon_and_uniform() {
        let a: Vec<f64> = (0..4).map(|_| PhotonRng::new(1, 7).unit()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(PhotonRng::new(1, 7).unit(), PhotonRng::new(1, 8).unit());
        let mut r = PhotonRng::new(0, 0);
        let n = 200_000;
        let (mut s, mut zs) = (0.0, 0.0);
        for _ in 0..n {
            let v = r.sphere();
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-12);
            s += r.unit();
            zs += v[2];
        }
        assert!((s / n as f64 - 0.5).abs() < 0.005);
        assert!((zs / n as f64).abs() < 0.005);
    }
}
