//! The fast model: the [`ideal`](super::ideal) model with each flight solved in closed form
//! instead of marched.
//!
//! **Why `ideal`.** It is the model whose physics is known (Lambert at one rattle, tested in
//! `tests/photon/brdf.rs`), so a fast image of it converges to something worth converging to.
//! Its step-by-step implementation stays the reference.
//!
//! **What is the same.** Photon `i` draws exactly the ideal model's random numbers: the same
//! per-photon xoshiro256++ stream, the same unit-sphere directions and the same emission
//! phase, in f64.
//!
//! **What is solved.** Between two landings a photon moves by the same step `s` from a point
//! `p` in the air, so the march's landing is the first whole `k ≥ 1` with `p + k·s` solid. The
//! air is the open room box minus the open block box, so on each axis the `k` that keep
//! `p + k·s` inside a box form an open interval with ends `(lo - p)/s` and `(hi - p)/s`:
//! the room is left at the smallest of its axes' far ends (rounded up: on the wall is
//! solid), and the block is entered at the first whole number past the largest near end, if
//! that is before the smallest far end. [`first_landing`] takes the earlier of the two. That is
//! the march's answer in exact arithmetic, found with three multiplies per axis, instead of
//! `k` steps (82 steps a photon on average in the dweet's room, 500 in the scale-15 room).
//!
//! **Where it differs from `ideal`.** `ideal` sums the step `k` times, `fast` computes
//! `p + k·s` once: the positions differ by the f64 rounding of that sum (about `k·2⁻⁵³` of the
//! coordinate), which moves a landing to the neighbouring step only when the march passes
//! within about 1e-13 of a face. So the two maps agree cell for cell for nearly every photon
//! (tested: [`tests`]), and where they differ, `fast` is the one nearer exact arithmetic. The
//! quotients are rounded too, so every landing is checked with the scene's own test: if `p +
//! k·s` is not solid the flight goes on from there, and if `p + (k-1)·s` is, it lands there.
//!
//! **Caps.** Steps are counted as the march would take them (`k` a flight, one a rattle), and
//! a flight that would pass [`Limits::max_steps`] is stopped there and counted as capped.

use super::{Model, PhotonRng, Stepper};
use crate::photon::march::{cell_of, Cell, Limits};
use crate::photon::scene::{Scene, Vec3};

/// Photon `index`'s fast model: the ideal model's random numbers (and, for the `lanes` model,
/// the same rounded to f32).
#[derive(Debug, Clone)]
pub struct FastModel(PhotonRng);

impl FastModel {
    /// The model of photon `index` under `seed` (the ideal model's stream).
    pub fn new(seed: u64, index: u64) -> Self {
        FastModel(PhotonRng::new(seed, index))
    }

    /// The ideal model's unit vector ([`PhotonRng::sphere`]).
    #[inline]
    pub fn sphere(&mut self) -> Vec3 {
        self.0.sphere()
    }

    /// The next step: the ideal model's unit vector, rounded to f32.
    #[inline]
    pub fn step32(&mut self) -> [f32; 3] {
        self.sphere().map(|v| v as f32)
    }

    /// Where photon starts and its first step, from the light `light`: the ideal model's
    /// `light + u·d` and `d`, each rounded to f32.
    #[inline]
    pub fn emit32(&mut self, light: Vec3) -> ([f32; 3], [f32; 3]) {
        let d = self.sphere();
        let u = self.0.unit();
        let start = [0, 1, 2].map(|a| (light[a] + d[a] * u) as f32);
        (start, d.map(|v| v as f32))
    }
}

impl Stepper for FastModel {
    /// The ideal model's next step ([`FastModel::sphere`]).
    #[inline]
    fn redirect(&mut self, _pos: Vec3, _step: Vec3) -> Vec3 {
        self.sphere()
    }
}

impl Model for FastModel {
    fn emit(&mut self) -> (Vec3, Vec3) {
        let d = self.sphere();
        let u = self.0.unit();
        (d.map(|v| v * u), d)
    }
}

/// What a range of photons did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// March steps taken.
    pub steps: u64,
    /// Photons stopped by the step cap.
    pub capped: u64,
}

/// `p + k·s`, the march's position after `k` steps, computed once.
#[inline(always)]
fn advance(p: Vec3, s: Vec3, k: f64) -> Vec3 {
    [p[0] + k * s[0], p[1] + k * s[1], p[2] + k * s[2]]
}

/// `v.floor()` without a libm call (x86-64's baseline has no `roundsd`): exact for |v| < 2^52,
/// where the integer conversion truncates exactly; other values, infinities and NaN pass to
/// libm.
#[inline(always)]
fn floor(v: f64) -> f64 {
    if v.abs() < 4503599627370496.0 {
        let t = v as i64 as f64;
        t - (t > v) as u8 as f64
    } else {
        v.floor()
    }
}

/// `v.ceil()` the same way.
#[inline(always)]
fn ceil(v: f64) -> f64 {
    -floor(-v)
}

/// The first whole number of steps `k ≥ 1` after which `p + k·s` is outside the room's air or
/// inside the block, for `p` in the air, from the box faces (see the module comment); `inv` is
/// `1/s` per axis. Infinite for a zero step. In exact arithmetic this is the march's landing;
/// in f64 the caller checks it.
#[inline(always)]
pub fn first_landing(scene: &Scene, p: Vec3, inv: Vec3) -> f64 {
    let (room, block) = (&scene.room, &scene.block);
    let mut exit = f64::INFINITY;
    let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
    for a in 0..3 {
        // A zero step gives ±inf here (and NaN for a point on a face, which min/max skip:
        // the block's interval is then empty, as it is for a point on its open face).
        let (r0, r1) = ((room.lo[a] - p[a]) * inv[a], (room.hi[a] - p[a]) * inv[a]);
        exit = exit.min(r0.max(r1));
        let (b0, b1) = ((block.lo[a] - p[a]) * inv[a], (block.hi[a] - p[a]) * inv[a]);
        near = near.max(b0.min(b1));
        far = far.min(b0.max(b1));
    }
    let leave = ceil(exit).max(1.0);
    let enter = (floor(near) + 1.0).max(1.0);
    if enter < far && enter < leave {
        enter
    } else {
        leave
    }
}

/// Traces photons `from..to` of the fast model the fastest exact way this CPU has:
/// [`fast_x4`](super::fast_x4), four photons at a time, when it has AVX2 and the environment
/// variable `DWEET_FAST_SCALAR` is not set; else [`trace_range`], photon by photon. The same
/// landings, steps and caps either way; only the order of `hits` differs.
pub fn trace(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> Tally {
    #[cfg(target_arch = "x86_64")]
    if !scalar_forced() {
        if let Some(t) = super::fast_x4::trace_range(scene, seed, from, to, limits, hits) {
            return t;
        }
    }
    trace_range(scene, seed, from, to, limits, hits)
}

/// Which loop [`trace`] runs on this machine: `"fast_x4 (AVX2 lanes)"` or
/// `"fast (photon by photon)"` (no AVX2, or `DWEET_FAST_SCALAR` set). Printed by `dweet bench`.
pub fn kernel() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    if !scalar_forced() && super::fast_x4::available() {
        return "fast_x4 (AVX2 lanes)";
    }
    "fast (photon by photon)"
}

/// Whether `DWEET_FAST_SCALAR` asks for the photon-by-photon loop (read once).
pub fn scalar_forced() -> bool {
    static FORCED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FORCED.get_or_init(|| std::env::var_os("DWEET_FAST_SCALAR").is_some_and(|v| !v.is_empty()))
}

/// Traces photons `from..to` of the fast model in the scene's room, pushing the cell of every
/// landing onto `hits`, photon by photon.
pub fn trace_range(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> Tally {
    let mut tally = Tally::default();
    for i in from..to {
        let mut m = FastModel::new(seed, i);
        let (off, step) = m.emit();
        let start = advance(scene.light, off, 1.0);
        let (steps, capped) = fly(scene, &mut m, start, step, limits, hits);
        tally.steps += steps;
        tally.capped += capped as u64;
    }
    tally
}

/// One photon's flights and landings from `p` with step `s`, until it is absorbed or capped:
/// the march kernel's semantics ([`crate::photon::march::fly`]) with each flight solved.
/// Returns the steps taken and whether the cap stopped it.
#[inline]
pub fn fly(
    scene: &Scene,
    m: &mut FastModel,
    mut p: Vec3,
    mut s: Vec3,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> (u64, bool) {
    let max = limits.max_steps as f64;
    let mut steps = 0u64;
    // Every flight after the first starts in the air (both ways back to the top of the loop
    // leave `p` at a point tested not solid), so only the start needs the test.
    let mut in_air = !scene.solid(p);
    loop {
        // The flight: from the air to the first landing.
        let inv = s.map(|v| 1.0 / v);
        let mut k = if in_air {
            first_landing(scene, p, inv)
        } else {
            1.0 // a start inside a surface: the march's first step, whatever it reaches
        };
        in_air = true;
        if !(k <= max - steps as f64) {
            return (limits.max_steps, true);
        }
        let mut q = advance(p, s, k);
        if !scene.solid(q) {
            // The quotients rounded short of the face: go on from here.
            steps += k as u64;
            p = q;
            continue;
        }
        if k > 1.0 {
            let before = advance(p, s, k - 1.0);
            if scene.solid(before) {
                (k, q) = (k - 1.0, before); // rounded past it by one step
            }
        }
        steps += k as u64;
        // The landing and its rattles, step by step, as the march does them.
        let mut r = 1u32;
        loop {
            hits.push(cell_of(q));
            if r > limits.rattles {
                // Absorbed. (The march draws one more step here, which nothing uses.)
                return (steps, false);
            }
            if steps >= limits.max_steps {
                return (steps, true);
            }
            s = m.sphere();
            q = advance(q, s, 1.0);
            steps += 1;
            if !scene.solid(q) {
                break; // escaped: a new flight from the air
            }
            r += 1;
        }
        p = q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::march::fly as march_fly;
    use crate::photon::models::ideal::IdealModel;

    #[test]
    fn same_random_numbers_as_ideal() {
        // The same numbers, so to f32 the same steps but for a rare rounding tie.
        let light = Scene::dweet().light;
        let (mut same, mut n) = (0, 0);
        for i in 0..20_000 {
            let (mut f, mut id) = (FastModel::new(5, i), IdealModel::new(5, i));
            let (start, step) = f.emit32(light);
            let (off, d) = id.emit();
            let s = f.step32();
            let t = id.redirect([0.0; 3], d);
            for a in 0..3 {
                assert!((start[a] as f64 - (light[a] + off[a])).abs() < 1e-5);
                assert!((step[a] as f64 - d[a]).abs() < 1e-7);
                same += (start[a] == (light[a] + off[a]) as f32) as u32;
                same += (step[a] == d[a] as f32) as u32;
                same += (s[a] == t[a] as f32) as u32;
                n += 3;
            }
        }
        assert!(same as f64 > 0.9999 * n as f64, "{same} of {n}");
    }

    /// The lanes against the f64 kernel on the f32-rounded start: over a short flight the
    /// cells of every landing agree almost always (f32 drift moves a rare landing by a cell).
    /// Photon for photon, the closed-form flights against `ideal`'s march (same numbers, f64):
    /// the same steps and the same landing cells, but for the rare photon whose march passes
    /// within rounding of a face.
    #[test]
    fn closed_form_is_the_march() {
        for scale in [1, 4] {
            let s = Scene::scaled(scale).unwrap();
            let n = 20_000;
            let (mut differ, mut total_steps) = (0, 0);
            for i in 0..n {
                let mut hits = Vec::new();
                let t = trace_range(&s, 3, i, i + 1, Limits::default(), &mut hits);
                let mut m = IdealModel::new(3, i);
                let (off, step) = m.emit();
                let start = [0, 1, 2].map(|a| s.light[a] + off[a]);
                let mut marched = Vec::new();
                let f = march_fly(
                    |p| s.solid(p),
                    &mut m,
                    start,
                    step,
                    Limits::default(),
                    |e| {
                        if let crate::photon::march::Event::Hit(p) = e {
                            marched.push(cell_of(p));
                        }
                        true
                    },
                );
                assert_eq!(t.capped, 0);
                total_steps += f.steps;
                differ += (hits != marched || t.steps != f.steps) as u32;
            }
            assert!(total_steps > 60 * n * scale as u64, "{total_steps}");
            assert!(differ <= 2, "scale {scale}: {differ} of {n} photons differ");
        }
    }

    #[test]
    fn floor_and_ceil_are_libms() {
        let mut r = PhotonRng::new(0, 4);
        let special = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.5,
            -3.0,
            4503599627370495.5,
            1e300,
        ];
        for k in 0..100_000 {
            let v = special
                .get(k)
                .copied()
                .unwrap_or_else(|| r.signed() * 10f64.powi(k as i32 % 20));
            assert_eq!(floor(v), v.floor(), "{v}");
            assert_eq!(ceil(v), v.ceil(), "{v}");
        }
        assert!(floor(f64::NAN).is_nan() && ceil(f64::INFINITY) == f64::INFINITY);
    }

    #[test]
    fn first_landing_on_faces_and_axes() {
        let s = Scene::dweet();
        let inv = |v: Vec3| v.map(|c| 1.0 / c);
        // Straight down from y = 10.5 with steps of 1: y = 65 is the floor, reached at k = 55
        // (10.5 + 55 = 65.5 > 65); at x = 10 the block is not in the way.
        assert_eq!(
            first_landing(&s, [10.0, 10.5, 10.0], inv([0.0, 1.0, 0.0])),
            55.0
        );
        // Exactly onto the floor: y = 65 is not strictly inside, so solid at k = 55.
        assert_eq!(
            first_landing(&s, [10.0, 10.0, 10.0], inv([0.0, 1.0, 0.0])),
            55.0
        );
        // Along +Z at the block's height: it starts at z = 55, entered past it at k = 45.5 -> 46.
        assert_eq!(
            first_landing(&s, [50.0, 50.0, 9.5], inv([0.0, 0.0, 1.0])),
            46.0
        );
        // Along the block's face plane x = 39 (open box: not inside): on to the far wall.
        assert_eq!(
            first_landing(&s, [39.0, 50.0, 9.5], inv([0.0, 0.0, 1.0])),
            120.0
        );
        // A zero step never lands.
        assert_eq!(first_landing(&s, [10.0; 3], inv([0.0; 3])), f64::INFINITY);
    }

    #[test]
    fn stiff_flights_are_capped_and_counted() {
        let s = Scene::dweet();
        let lim = Limits {
            rattles: 1,
            max_steps: 1000,
        };
        let mut hits = Vec::new();
        let mut m = FastModel::new(0, 0);
        // A zero step: capped at once, at the cap's steps.
        assert_eq!(
            fly(&s, &mut m, [10.0; 3], [0.0; 3], lim, &mut hits),
            (1000, true)
        );
        // A tiny step toward a wall 10 units away would take 10^7 steps: capped.
        let r = fly(&s, &mut m, [10.0; 3], [-1e-6, 0.0, 0.0], lim, &mut hits);
        assert_eq!(r, (1000, true));
        assert!(hits.is_empty());
        // A start inside the block: the first step lands there and counts a cell.
        let r = fly(
            &s,
            &mut m,
            [50.0, 50.0, 60.0],
            [0.0, 0.0, 0.5],
            lim,
            &mut hits,
        );
        assert!(
            !r.1 && hits.first() == Some(&cell_of([50.0, 50.0, 60.5])),
            "{r:?} {hits:?}"
        );
    }
}
