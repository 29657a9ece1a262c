//! The camera: which map cell each pixel shows, computed once.
//!
//! Each frame the dweet casts a ray per pixel from the eye (64, 32, 0.5) and marches it to the
//! first surface: `for(p=(i&127)/64-1,q=(i>>7)/64-.5,X=64,Y=32,Z=.5;!H();Z++)X+=p,Y+=q`. The
//! scene never moves, so the ray of a pixel stops in the same cell every frame: the port marches
//! each ray once and keeps the pixel → cell table. Every step is at most one cell on each axis,
//! so a ray stops in the surface's first layer of cells, where a photon's first landing is.
//!
//! Positions are `eye + n·D`, which for the dweet's dyadic steps is exactly what the
//! JavaScript's repeated `X+=p` gives. The dweet's own scene is marched step by step with its
//! bitwise solid test ([`build`]). A scaled scene, whose rays are up to 15 times longer, has
//! each ray's first solid step found from the two boxes' planes ([`build_from_boxes`]): the
//! same `n` the step-by-step march finds (tested at every pixel of scale 3), in a few tests a
//! ray instead of one a step. [`build`] with `coarse = k` (k steps at a time, then back) is the
//! older shortcut, kept for the tests: it can step over a feature thinner than `k` cells.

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
    let at = |n: u64| along(eye, d, n);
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
    let coarse = scene.scale as u64;
    table(scene, |d| march_ray(&solid, scene.eye, d, coarse))
}

/// The pixel → cell table of a scene's boxes ([`Scene::solid`]: outside the room or inside the
/// block), each ray's first solid step found from the boxes' planes ([`first_solid_step`])
/// instead of marched: exactly what [`build`] with the step-by-step march finds, in a few tests
/// a ray. `steps` counts those tests.
pub fn build_from_boxes(scene: &Scene) -> CameraTable {
    table(scene, |d| {
        let (n, tests) = first_solid_step(scene, scene.eye, d);
        (n.map(|n| along(scene.eye, d, n)), tests)
    })
}

/// The table from `ray(direction)` → (first solid position, tests made), rows in parallel,
/// written in place (one allocation of the table's size, none per row).
fn table(scene: &Scene, ray: impl Fn(Vec3) -> (Option<Vec3>, u64) + Sync) -> CameraTable {
    let (cells, steps) = per_pixel(scene, ray, None, |c| Some(c));
    CameraTable {
        width: scene.width,
        rows: scene.rows,
        cells,
        steps,
    }
}

/// Each pixel's cell from `ray`, as `f(cell)` (or `none` for a ray that hit nothing), row-major,
/// rows in parallel, and the tests made.
fn per_pixel<T: Copy + Send + Sync>(
    scene: &Scene,
    ray: impl Fn(Vec3) -> (Option<Vec3>, u64) + Sync,
    none: T,
    f: impl Fn(Cell) -> T + Sync,
) -> (Vec<T>, u64) {
    let (w, rows) = (scene.width, scene.rows);
    let mut cells = vec![none; w as usize * rows as usize];
    let steps = cells
        .par_chunks_mut(w.max(1) as usize)
        .enumerate()
        .map(|(py, row)| {
            let mut steps = 0;
            for (px, cell) in row.iter_mut().enumerate() {
                let (hit, s) = ray(direction(scene, px as u32, py as u32));
                steps += s;
                *cell = hit.map_or(none, |p| f(cell_of(p)));
            }
            steps
        })
        .sum();
    (cells, steps)
}

/// [`build_from_boxes`]'s cells, each as `f(cell)` as soon as it is found (`none` for a ray
/// that hit nothing), row-major: for a caller that keeps them smaller than the table's 16
/// bytes a pixel, and so never holds the table.
pub fn per_pixel_from_boxes<T: Copy + Send + Sync>(
    scene: &Scene,
    none: T,
    f: impl Fn(Cell) -> T + Sync,
) -> Vec<T> {
    let ray = |d| {
        let (n, tests) = first_solid_step(scene, scene.eye, d);
        (n.map(|n| along(scene.eye, d, n)), tests)
    };
    per_pixel(scene, ray, none, f).0
}

/// `eye + n·d`, as the march computes it.
#[inline]
fn along(eye: Vec3, d: Vec3, n: u64) -> Vec3 {
    let n = n as f64;
    [eye[0] + n * d[0], eye[1] + n * d[1], eye[2] + n * d[2]]
}

/// The first `n` in `0..=MAX_RAY_STEPS` at which `eye + n·d` is solid in `scene`'s boxes, and
/// the tests made; `None` past the cap.
///
/// Along a ray each coordinate `eye[a] + n·d[a]` is monotonic in `n` (also in floating point),
/// so "strictly inside the box on axis `a`" holds on one interval of `n` per box and axis. The
/// room's interval starts at 0 (the eye is inside) and ends at the first `n` where some axis
/// leaves it; the block's is the intersection of its three. Each end is found exactly by
/// testing the predicate itself: first near the plane's real-valued crossing
/// `(bound − eye)/d`, then by bisection of what is left, so float rounding cannot move it.
pub fn first_solid_step(scene: &Scene, eye: Vec3, d: Vec3) -> (Option<u64>, u64) {
    const NEVER: u64 = MAX_RAY_STEPS + 1;
    let mut tests = 0u64;
    let mut first_true = |pred: &dyn Fn(f64) -> bool, guess: f64| -> u64 {
        let mut test = |n: u64| {
            tests += 1;
            pred(n as f64)
        };
        if test(0) {
            return 0;
        }
        // `lo` fails, `hi` holds (or is NEVER); bracket the guess, then bisect.
        let (mut lo, mut hi) = (0u64, NEVER);
        let g = if guess > 0.0 {
            guess.min(NEVER as f64) as u64
        } else {
            0
        };
        for probe in [g.saturating_sub(1), g + 2] {
            if probe > lo && probe < hi {
                if test(probe) {
                    hi = probe;
                } else {
                    lo = probe;
                }
            }
        }
        while hi - lo > 1 {
            let m = lo + (hi - lo) / 2;
            if test(m) {
                hi = m;
            } else {
                lo = m;
            }
        }
        hi
    };
    let f = |a: usize, n: f64| eye[a] + n * d[a];
    let (room, block) = (scene.room, scene.block);
    // The room: the first n at which some axis is no longer strictly inside.
    let mut solid_from = NEVER;
    for a in 0..3 {
        let n = if d[a] > 0.0 {
            first_true(&|n| f(a, n) >= room.hi[a], (room.hi[a] - eye[a]) / d[a])
        } else if d[a] < 0.0 {
            first_true(&|n| f(a, n) <= room.lo[a], (room.lo[a] - eye[a]) / d[a])
        } else if eye[a] > room.lo[a] && eye[a] < room.hi[a] {
            NEVER
        } else {
            0
        };
        solid_from = solid_from.min(n);
    }
    // The block: inside from the last axis to enter to the first to leave.
    let (mut enter, mut leave) = (0u64, NEVER);
    for a in 0..3 {
        let (lo, hi) = (block.lo[a], block.hi[a]);
        if d[a] > 0.0 {
            enter = enter.max(first_true(&|n| f(a, n) > lo, (lo - eye[a]) / d[a]));
            leave = leave.min(first_true(&|n| f(a, n) >= hi, (hi - eye[a]) / d[a]));
        } else if d[a] < 0.0 {
            enter = enter.max(first_true(&|n| f(a, n) < hi, (hi - eye[a]) / d[a]));
            leave = leave.min(first_true(&|n| f(a, n) <= lo, (lo - eye[a]) / d[a]));
        } else if !(eye[a] > lo && eye[a] < hi) {
            enter = NEVER;
        }
    }
    if enter < leave {
        solid_from = solid_from.min(enter);
    }
    ((solid_from <= MAX_RAY_STEPS).then_some(solid_from), tests)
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
    fn the_boxes_give_the_step_by_step_marchs_table() {
        // Every pixel at scales 1 and 3; at scale 15 every 97th pixel (the march is slow).
        for (scale, every) in [(1, 1), (3, 1), (15, 97)] {
            let s = Scene::scaled(scale).unwrap();
            let solid = |p: Vec3| s.solid(p);
            let boxes = build_from_boxes(&s);
            for i in (0..boxes.cells.len()).step_by(every) {
                let (px, py) = (i as u32 % s.width, i as u32 / s.width);
                let want = march_ray(&solid, s.eye, direction(&s, px, py), 1)
                    .0
                    .map(cell_of);
                assert_eq!(boxes.cells[i], want, "scale {scale} pixel {px},{py}");
            }
            // A few tests a ray, where the march takes one a step.
            assert!(
                boxes.steps < 40 * boxes.cells.len() as u64,
                "{}",
                boxes.steps
            );
        }
        // And the dweet's own scene with its bitwise test.
        let d = Scene::dweet();
        assert_eq!(build_from_boxes(&d).cells, build(&d, solid_js).cells);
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
