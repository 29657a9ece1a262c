//! The photon models: how a photon leaves the light and how it picks a new step when it lands
//! inside a surface. One file per model, all behind [`Model`]:
//!
//! - [`replay`]: the JavaScript replayed operation by operation: a cube step whose Z alone is new
//!   at each landing (the old Z and Y move to Y and X), from a feedback PRNG of `t` and the
//!   photon's X; the step a photon ends with is the next photon's first step.
//! - [`chains`]: the replay's physics (the same cube step, cycling and feedback PRNG) in
//!   independent chains, one per slice of the photons, each with its own `t` offset, traced on
//!   every core with flights solved in closed form: the dweet's own look, fast. [`chains_x4`]
//!   runs four chains at a time in AVX2 lanes when the CPU has them, with the same landings.
//! - [`cube`]: a fresh point in the cube [-1,1)³ at each landing, from a good PRNG seeded per
//!   photon: the dweet's step shape without its shortcuts.
//! - [`ideal`]: a unit step in a uniformly random direction, with a uniformly random depth at
//!   the first landing: the write-up's analysis, which should give Lambert's law.
//! - [`fast`]: `ideal` with each flight between two landings solved in closed form instead of
//!   marched (the same random numbers; `ideal` is its step-by-step reference). [`fast_x4`] runs
//!   it four photons at a time in AVX2 lanes when the CPU has them, with the same landings.
//! - [`lanes`]: `ideal`'s random numbers with f32 positions, marched eight photons at a time in
//!   SSE lanes: the march kernel at full speed, and the measured case of f32 against f64.
//!
//! Comparing them measures what each shortcut costs (`dweet brdf`).

pub mod chains;
#[cfg(target_arch = "x86_64")]
pub mod chains_x4;
pub mod cube;
pub mod fast;
#[cfg(target_arch = "x86_64")]
pub mod fast_x4;
pub mod ideal;
mod kind;
pub mod lanes;
pub mod replay;

pub use super::march::Stepper;
use super::scene::Vec3;

/// A photon model: where a photon's flight starts, and (as a [`Stepper`]) how it rattles.
pub trait Model: Stepper {
    /// The first step of a photon leaving the light, and an offset from the light to start at.
    fn emit(&mut self) -> (Vec3, Vec3);
}

pub use kind::ModelKind;

/// The good PRNG of the clean models: xoshiro256++ seeded per photon, so photon `index` gets
/// the same numbers whichever thread traces it.
///
/// The generator is `rand_xoshiro`'s `Xoshiro256PlusPlus::seed_from_u64`, word for word
/// (tested against the crate), written out here because seeding it through the crate goes
/// through a byte buffer and took 20 ns, a tenth of a fast photon; this takes a few.
#[derive(Debug, Clone)]
pub struct PhotonRng([u64; 4]);

impl PhotonRng {
    /// The stream of photon `index` under `seed`.
    #[inline]
    pub fn new(seed: u64, index: u64) -> Self {
        let mut x = index ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17);
        // SplitMix64, as rand_xoshiro seeds from a u64.
        let mut next = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let s = [next(), next(), next(), next()];
        // rand_xoshiro replaces an all-zero state (which SplitMix64 cannot give four times).
        PhotonRng(s)
    }

    /// The next 64 bits (xoshiro256++).
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.0;
        let out = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [-1, 1).
    #[inline]
    pub fn signed(&mut self) -> f64 {
        self.unit() * 2.0 - 1.0
    }

    /// A uniformly random unit vector, by Marsaglia's method: a point uniform in the unit disc
    /// (two numbers in [-1, 1), tried again when outside it: 21% of the time) lifted onto the
    /// sphere as `(2x√(1-s), 2y√(1-s), 1-2s)` with `s = x² + y²`. No sine or cosine, so it is
    /// about twice as fast as the azimuth-and-height form. The retry is capped at 64 draws
    /// (a chance of 0.21⁶⁴ ≈ 10⁻⁴³), after which the last draw is pulled onto the disc's rim.
    #[inline]
    pub fn sphere(&mut self) -> Vec3 {
        let (mut x, mut y, mut s) = (0.0, 0.0, 1.0);
        for _ in 0..64 {
            (x, y) = (self.signed(), self.signed());
            s = x * x + y * y;
            if s < 1.0 {
                break;
            }
        }
        if s >= 1.0 {
            let r = s.sqrt();
            (x, y, s) = (x / r, y / r, 1.0);
        }
        let k = 2.0 * (1.0 - s).sqrt();
        [x * k, y * k, 1.0 - 2.0 * s]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rng_is_rand_xoshiros() {
        use rand_xoshiro::rand_core::{Rng, SeedableRng};
        for (seed, index) in [(0, 0), (0, 1), (1, 7), (u64::MAX, 12345), (42, u64::MAX)] {
            let s = index ^ u64::wrapping_mul(seed, 0x9E37_79B9_7F4A_7C15).rotate_left(17);
            let mut theirs = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(s);
            let mut ours = PhotonRng::new(seed, index);
            for _ in 0..100 {
                assert_eq!(ours.next_u64(), theirs.next_u64());
            }
        }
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
        // Uniform on the sphere: its height is uniform in [-1, 1] (Archimedes), and so is its
        // azimuth in (-π, π], independently: 10 x 8 bins of 1/80 each, within 5 s.e.
        let mut bins = [0u32; 80];
        for _ in 0..n {
            let v = r.sphere();
            let h = (((v[2] + 1.0) * 5.0) as usize).min(9);
            let a = (((v[1].atan2(v[0]) / std::f64::consts::PI + 1.0) * 4.0) as usize).min(7);
            bins[h * 8 + a] += 1;
        }
        let (e, se) = (n as f64 / 80.0, (n as f64 / 80.0).sqrt());
        for (k, &b) in bins.iter().enumerate() {
            assert!((b as f64 - e).abs() < 5.0 * se, "bin {k}: {b} against {e}");
        }
    }
}
