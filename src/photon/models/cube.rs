//! The cube model: the dweet's step shape, a point in the cube [-1,1)³, but all three
//! components new at every landing, from a good PRNG seeded per photon.

use super::{Model, PhotonRng, Stepper};
use crate::photon::scene::Vec3;

/// Photon `index`'s cube model.
#[derive(Debug, Clone)]
pub struct CubeModel(PhotonRng);

impl CubeModel {
    /// The model of photon `index` under `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        CubeModel(PhotonRng::new(seed, index))
    }

    #[inline]
    fn point(&mut self) -> Vec3 {
        [self.0.signed(), self.0.signed(), self.0.signed()]
    }
}

impl Stepper for CubeModel {
    #[inline]
    fn redirect(&mut self, _pos: Vec3, _step: Vec3) -> Vec3 {
        self.point()
    }
}

impl Model for CubeModel {
    fn emit(&mut self) -> (Vec3, Vec3) {
        ([0.0; 3], self.point())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_fill_the_cube() {
        let mut m = CubeModel::new(3, 9);
        let mut corners = 0;
        for _ in 0..20_000 {
            let p = m.redirect([0.0; 3], [0.0; 3]);
            assert!(p.iter().all(|v| (-1.0..1.0).contains(v)));
            corners += p.iter().all(|v| v.abs() > 0.5) as u32;
        }
        // An eighth of the cube's volume has every |component| > 0.5.
        assert!((2200..2800).contains(&corners), "{corners}");
    }
}
