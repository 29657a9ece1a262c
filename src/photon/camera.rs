//! The camera: which map cell each pixel shows, computed once.
//!
//! Each frame the dweet casts a ray per pixel from the eye (64, 32, 0.5) and marches it to the
//! first surface: `for(p=(i&127)/64-1,q=(i>>7)/64-.5,X=64,Y=32,Z=.5;!H();Z++)X+=p,Y+=q`. The
//! scene never moves, so the ray of a pixel stops in the same cell every frame: the port marches
//! each ray once and keeps the pixel → cell table. Every step is at most one cell on each axis,
//! so a ray stops in the surface's first layer of cells, where a photon's first landing is.
//!
//! Positions are `eye + n·D`, which for the dweet's dyadic steps is exactly what the
//! JavaScript's repeated `X+=p` gives. At scale `k` a ray first moves `k` steps at a time and
//! then steps back to find the first solid step; a feature thinner than `k` cells along a ray
//! could be stepped over, which in this scene (the block is 33·k cells wide) only happens at
//! the block's very edges.

use super::march::{cell_of, Cell};
use super::scene::{Scene, Vec3};
use rayon::prelude::*;

/// The most steps a camera ray takes before it is given up (it shows black).
pub const MAX_RAY_STEPS: u64 = 1 << 20;

/// The pixel → cell table of one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraTable {
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub rows: u32,
    /// The cell each pixel shows, row-major; `None` for a ray that hit nothing within the cap.
    pub cells: Vec<Option<Cell>>,
    /// Solid tests made building the table.
    pub steps: u64,
}

/// The ray direction of pixel (px, py): the dweet's `(p, q, 1)`.
#[inline]
pub fn direction(scene: &Scene, px: u32, py: u32) -> Vec3 {
    let k = 64.0 * scene.scale as f64;
    [px as f64 / k - 1.0, py as f64 / k - 0.5, 1.0]
}

/// Marches one ray; returns the first solid position and the tests made.
pub fn march_ray(
    solid: &impl Fn(Vec3) -> bool,
    eye: Vec3,
    d: Vec3,
    coarse: u64,
) -> (Option<Vec3>, u64) {
    let at = |n: u64| {
        let n = n as f64;
        [eye[0] + n * d[0], eye[1] + n * d[1], eye[2] + n * d[2]]
    };
    let coarse = coarse.max(1);
    let mut tests = 0;
    let mut n = 0;
    while n <= MAX_RAY_STEPS {
        tests += 1;
        if solid(at(n)) {
            let from = n.saturating_sub(coarse - 1).max(1).min(n);
            for m in from..=n {
                tests += 1;
                if solid(at(m)) {
                    return (Some(at(m)), tests);
                }
            }
            return (Some(at(n)), tests);
        }
        n += coarse;
    }
    (None, tests)
}

/// Builds the table for `scene` with the solid test `solid`, rows in parallel.
pub fn build(scene: &Scene, solid: impl Fn(Vec3) -> bool + Sync) -> CameraTable {
    let (w, rows) = (scene.width, scene.rows);
    let coarse = scene.scale as u64;
    let per_row: Vec<(Vec<Option<Cell>>, u64)> = (0..rows)
        .into_par_iter()
        .map(|py| {
            let mut steps = 0;
            let cells = (0..w)
                .map(|px| {
                    let (hit, s) = march_ray(&solid, scene.eye, direction(scene, px, py), coarse);
                    steps += s;
                    hit.map(cell_of)
                })
                .collect();
            (cells, steps)
        })
        .collect();
    let steps = per_row.iter().map(|r| r.1).sum();
    CameraTable {
        width: w,
        rows,
        cells: per_row.into_iter().flat_map(|r| r.0).collect(),
        steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::scene::solid_js;

    #[test]
    fn dweet_table_sees_the_room() {
        let s = Scene::dweet();
        let t = build(&s, solid_js);
        assert_eq!(t.cells.len(), 128 * 65);
        assert!(t.cells.iter().all(Option::is_some));
        // Pixel (50, 50) looks at the block's front face, in its first layer (Z in (55, 56)).
        let c = t.cells[(50 * 128 + 50) as usize].unwrap();
        assert_eq!(c[2], !55);
        // The top-left corner pixel sees the ceiling (Y in (-1, 0): key -1).
        assert_eq!(t.cells[0].unwrap()[1], -1);
    }

    #[test]
    fn coarse_march_finds_the_first_solid_step() {
        let s = Scene::scaled(3).unwrap();
        let solid = |p: Vec3| s.solid(p);
        for (px, py) in [(0, 0), (100, 90), (192, 97), (383, 194), (150, 120)] {
            let d = direction(&s, px, py);
            assert_eq!(
                march_ray(&solid, s.eye, d, 3).0,
                march_ray(&solid, s.eye, d, 1).0,
                "{px},{py}"
            );
        }
    }
}
