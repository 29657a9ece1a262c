//! The dweet's own model, operation by operation.
//!
//! At each landing inside a surface, `a=b,b=z,z=S(X*1e3+t)*1e4%1`: the step's Y moves to X,
//! its Z moves to Y, and only Z is new. The new Z comes from a feedback PRNG: `Math.sin` of the
//! photon's X (scaled by 1000, so that neighbouring landings decorrelate) plus `t`, with the
//! fraction of ten thousand times it kept, sign and all, giving a value in (-1, 1). So the step
//! is a point in the cube, its length anywhere from 0 to √3, and the randomness is derived from
//! the very geometry it traverses.
//!
//! `sin` is the math profile's ([`MathProfile`], taken from the thread that makes the model:
//! Chromium's by default, Node 20's V8 port [`crate::jsmath::sin`] under `node20`), so the
//! values agree with that engine's `Math.sin` bit for bit (checked in `tests/photon/js.rs`
//! and `tests/browser/math.rs`); one engine's sin differs from another's in the last bit on
//! about 1-3% of these arguments, which the feedback amplifies into different photons. There
//! is no per-photon
//! seed: the step a photon ends with is the next photon's first step, so this model is traced
//! in order, one photon after another.

use super::{Model, Stepper};
use crate::jsmath::MathProfile;
use crate::photon::scene::Vec3;

/// The dweet's first step, `a=b=z=.5`, set when `t` is 0.
pub const FIRST_STEP: Vec3 = [0.5, 0.5, 0.5];

/// The feedback PRNG: `S(X*1e3+t)*1e4%1` with Node 20's `S` (V8's fdlibm sin).
#[inline]
pub fn prng(x: f64, t: f64) -> f64 {
    prng_with(MathProfile::Node20, x, t)
}

/// The feedback PRNG with `math`'s `S`.
#[inline]
pub fn prng_with(math: MathProfile, x: f64, t: f64) -> f64 {
    frac(math.sin(x * 1e3 + t) * 1e4)
}

/// `v % 1`, as JavaScript (and fmod) computes it: the fraction with the sign of `v`, -0 for a
/// negative whole number. Below 2^52 the fraction `v - trunc(v)` is exact, and trunc is an
/// integer conversion here rather than fmod's bit loop.
#[inline]
pub fn frac(v: f64) -> f64 {
    if v.abs() < 4503599627370496.0 {
        let f = v - (v as i64 as f64);
        if f == 0.0 {
            0.0f64.copysign(v)
        } else {
            f
        }
    } else {
        v % 1.0
    }
}

/// The dweet model: the clock and the step carried from one photon to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayModel {
    /// The `t` of the current `u(t)` call.
    pub t: f64,
    /// The step the next photon starts with (`a`, `b`, `z`).
    pub carry: Vec3,
    /// Whose `S` the PRNG uses.
    pub math: MathProfile,
}

impl ReplayModel {
    /// The state after `t||(a=b=z=.5)` at t = 0, with this thread's math profile
    /// ([`MathProfile::current`]).
    pub fn new() -> Self {
        Self::with_math(MathProfile::current())
    }

    /// The state after `t||(a=b=z=.5)` at t = 0, with `math`'s `S`.
    pub fn with_math(math: MathProfile) -> Self {
        ReplayModel {
            t: 0.0,
            carry: FIRST_STEP,
            math,
        }
    }
}

impl Default for ReplayModel {
    fn default() -> Self {
        Self::new()
    }
}

impl Stepper for ReplayModel {
    #[inline]
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        // a=b, b=z, z=S(X*1e3+t)*1e4%1
        let next = [step[1], step[2], prng_with(self.math, pos[0], self.t)];
        self.carry = next;
        next
    }
}

impl Model for ReplayModel {
    fn emit(&mut self) -> (Vec3, Vec3) {
        ([0.0; 3], self.carry)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frac_is_fmod() {
        let mut r = crate::photon::models::PhotonRng::new(0, 1);
        let mut vals = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            -3.0,
            0.5,
            -0.5,
            1e4,
            -9999.999,
            4503599627370495.5,
            1e300,
            f64::NAN,
            f64::INFINITY,
            f64::MIN_POSITIVE,
            -5e-324,
        ];
        vals.extend((0..100_000).map(|_| r.signed() * 1e4));
        for v in vals {
            let (a, b) = (frac(v), v % 1.0);
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{v}: {a} {b}"
            );
        }
    }

    #[test]
    fn cycles_y_and_z_into_x_and_y() {
        let mut m = ReplayModel {
            t: 1.5,
            carry: FIRST_STEP,
            math: MathProfile::Node20,
        };
        let s = m.redirect([3.25, 0.0, 0.0], [0.1, 0.2, 0.3]);
        assert_eq!(&s[..2], &[0.2, 0.3]);
        assert_eq!(s[2], prng(3.25, 1.5));
        assert!(s[2].abs() < 1.0);
        assert_eq!(m.emit().1, s);
        // Values in (-1, 1), both signs, spread over the range.
        let (mut neg, mut big) = (0, 0);
        for i in 0..10_000 {
            let v = prng(i as f64 * 0.0137 + 0.5, 2.0);
            assert!(v.abs() < 1.0);
            neg += (v < 0.0) as u32;
            big += (v.abs() > 0.9) as u32;
        }
        assert!((4500..5500).contains(&neg), "{neg}");
        assert!((700..1300).contains(&big), "{big}");
    }
}
