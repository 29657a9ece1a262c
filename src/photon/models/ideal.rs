//! The ideal model: what the write-up's analysis assumes. Every step is a unit vector in a
//! uniformly random direction, and a photon leaves the light at a uniformly random fraction of
//! its first step, so its depth at a landing is uniform (in [0, cos ωi] at incidence ωi).
//! With one rattle this gives Lambert's cosine law at normal incidence, and the escape
//! probability min(1, cos ωr / cos ωi) in general (tested in `tests/photon/brdf.rs`).

use super::{Model, PhotonRng, Stepper};
use crate::photon::scene::Vec3;

/// Photon `index`'s ideal model.
#[derive(Debug, Clone)]
pub struct IdealModel(PhotonRng);

impl IdealModel {
    /// The model of photon `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        IdealModel(PhotonRng::new(seed, index))
    }
}

impl Stepper for IdealModel {
    #[inline]
    fn redirect(&mut self, _pos: Vec3, _step: Vec3) -> Vec3 {
        self.0.sphere()
    }
}

impl Model for IdealModel {
    fn emit(&mut self) -> (Vec3, Vec3) {
        let d = self.0.sphere();
        let u = self.0.unit();
        (d.map(|v| v * u), d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_steps_and_a_random_phase() {
        let mut m = IdealModel::new(0, 1);
        let (off, d) = m.emit();
        let l = |v: Vec3| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        assert!((l(d) - 1.0).abs() < 1e-12);
        assert!(l(off) < 1.0);
        assert!((l(m.redirect([0.0; 3], d)) - 1.0).abs() < 1e-12);
    }
}
