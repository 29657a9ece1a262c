//! The `lanes` model: the [`ideal`](super::ideal) model's flights marched step by step in f32,
//! eight photons at a time in structure-of-arrays SSE lanes. It was the first fast path; the
//! [`fast`](super::fast) model's closed-form flights replaced it (they do not march at all). It
//! is kept as the measured case of f32 positions against the f64 model (issue 5) and as the
//! march kernel whose steps per second `dweet bench --model lanes` reports.
//!
//! **What is the same.** Photon `i` draws exactly the ideal model's random numbers
//! ([`FastModel`]: the same per-photon xoshiro256++ stream, computed in f64 and only then
//! rounded to f32). So every difference between this map and `ideal`'s comes from f32
//! positions: an f32 sum of steps drifts from the f64 sum by about 2⁻²⁴ of the coordinate per
//! step, which near the scale-15 room's far walls (coordinate ~1900) is 1e-4 of a unit per step.
//!
//! **How it is fast.** [`trace_range`] keeps [`LANES`] photons in flight. Each iteration adds
//! every lane's step to its position and tests all lanes against the room and the block with
//! comparisons only (no branches), giving a bit mask; the loop exits only when some lane landed
//! inside a surface (about one iteration in ten), and that lane is handled alone: its cell is
//! recorded, it is redirected or absorbed, and an absorbed lane takes the next photon. The solid
//! test is the scene's float box test ([`Scene::solid`]), in f32.
//!
//! **Caps.** A step is a unit vector, so a photon lands within the room's diagonal; the step
//! cap ([`Limits::max_steps`]) is still checked for every lane, every [`CAP_CHECK`] iterations
//! and at every landing, so a capped flight may run up to that many steps past it.

// Lane code indexes several arrays by the same lane or axis: index loops read clearer there.
#![allow(clippy::needless_range_loop)]

use super::fast::{FastModel, Tally};
use crate::photon::march::{cell_of, Cell, Limits};
use crate::photon::scene::{Scene, Vec3};

/// Photons in flight at once in [`trace_range`].
pub const LANES: usize = 8;

/// How often (in iterations) every lane's step count is checked against the cap.
pub const CAP_CHECK: u64 = 1024;

/// The room's air and the block as f32 bounds.
#[derive(Debug, Clone, Copy)]
struct Boxes {
    room_lo: [f32; 3],
    room_hi: [f32; 3],
    block_lo: [f32; 3],
    block_hi: [f32; 3],
}

impl Boxes {
    fn of(s: &Scene) -> Boxes {
        let f = |v: Vec3| v.map(|c| c as f32);
        Boxes {
            room_lo: f(s.room.lo),
            room_hi: f(s.room.hi),
            block_lo: f(s.block.lo),
            block_hi: f(s.block.hi),
        }
    }
}

/// The lanes: positions, steps and per-photon state, structure of arrays.
struct Lanes {
    p: [[f32; LANES]; 3],
    s: [[f32; LANES]; 3],
    born: [u64; LANES],
    live: [bool; LANES],
    rng: [FastModel; LANES],
}

/// Solid mask of all lanes: bit `l` set when lane `l` is outside the room's air or inside the
/// block (the portable form of [`march`]'s test).
#[cfg(any(not(target_arch = "x86_64"), test))]
#[inline(always)]
fn solid_mask(b: &Boxes, p: &[[f32; LANES]; 3]) -> u32 {
    let mut m = 0u32;
    for l in 0..LANES {
        let (x, y, z) = (p[0][l], p[1][l], p[2][l]);
        let room = (x > b.room_lo[0])
            & (x < b.room_hi[0])
            & (y > b.room_lo[1])
            & (y < b.room_hi[1])
            & (z > b.room_lo[2])
            & (z < b.room_hi[2]);
        let block = (x > b.block_lo[0])
            & (x < b.block_hi[0])
            & (y > b.block_lo[1])
            & (y < b.block_hi[1])
            & (z > b.block_lo[2])
            & (z < b.block_hi[2]);
        m |= ((!room | block) as u32) << l;
    }
    m
}

/// One point's solid test, in f32: the lanes' test for one lane.
#[inline(always)]
fn solid1(b: &Boxes, p: [f32; 3]) -> bool {
    let inside = |lo: [f32; 3], hi: [f32; 3]| (0..3).all(|a| p[a] > lo[a] && p[a] < hi[a]);
    !inside(b.room_lo, b.room_hi) || inside(b.block_lo, b.block_hi)
}

/// Steps every lane until one lands inside a surface or `max` steps are taken; returns the
/// landing mask (see [`solid_mask`]) and the steps taken. Portable form.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn march(p: &mut [[f32; LANES]; 3], s: &[[f32; LANES]; 3], b: &Boxes, max: u64) -> (u32, u64) {
    let mut n = 0;
    loop {
        for a in 0..3 {
            for l in 0..LANES {
                p[a][l] += s[a][l];
            }
        }
        n += 1;
        let m = solid_mask(b, p);
        if m != 0 || n >= max {
            return (m, n);
        }
    }
}

/// Steps every lane until one lands inside a surface or `max` steps are taken; returns the
/// landing mask (see [`solid_mask`]) and the steps taken. SSE2 (every x86-64 has it): the
/// positions stay in registers, four lanes to a register, and the test is vector compares.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn march(p: &mut [[f32; LANES]; 3], s: &[[f32; LANES]; 3], b: &Boxes, max: u64) -> (u32, u64) {
    use std::arch::x86_64::*;
    // SAFETY: SSE and SSE2 are part of x86-64, so the intrinsics are available; each load and
    // store reads or writes 4 floats at 4*h with h < LANES/4, inside the arrays.
    unsafe {
        const H: usize = LANES / 4;
        let ld = |v: &[f32; LANES], h: usize| _mm_loadu_ps(v.as_ptr().add(4 * h));
        let mut pp: [[__m128; H]; 3] =
            std::array::from_fn(|a| std::array::from_fn(|h| ld(&p[a], h)));
        let ss: [[__m128; H]; 3] = std::array::from_fn(|a| std::array::from_fn(|h| ld(&s[a], h)));
        let splat = |v: [f32; 3]| v.map(|c| _mm_set1_ps(c));
        let (rlo, rhi, blo, bhi) = (
            splat(b.room_lo),
            splat(b.room_hi),
            splat(b.block_lo),
            splat(b.block_hi),
        );
        let mut n = 0;
        let m = loop {
            let mut m = 0u32;
            for h in 0..H {
                for a in 0..3 {
                    pp[a][h] = _mm_add_ps(pp[a][h], ss[a][h]);
                }
                let inside = |lo: &[__m128; 3], hi: &[__m128; 3]| {
                    let mut v =
                        _mm_and_ps(_mm_cmpgt_ps(pp[0][h], lo[0]), _mm_cmplt_ps(pp[0][h], hi[0]));
                    for a in 1..3 {
                        v = _mm_and_ps(v, _mm_cmpgt_ps(pp[a][h], lo[a]));
                        v = _mm_and_ps(v, _mm_cmplt_ps(pp[a][h], hi[a]));
                    }
                    _mm_movemask_ps(v) as u32
                };
                let (room, block) = (inside(&rlo, &rhi), inside(&blo, &bhi));
                m |= ((!room & 0xF) | block) << (4 * h);
            }
            n += 1;
            if m != 0 || n >= max {
                break m;
            }
        };
        for a in 0..3 {
            for h in 0..H {
                _mm_storeu_ps(p[a].as_mut_ptr().add(4 * h), pp[a][h]);
            }
        }
        (m, n)
    }
}

/// Traces photons `from..to` of the lanes model in the scene's room, pushing the cell of every
/// landing onto `hits` (in an order that depends on the lanes; the counts do not).
pub fn trace_range(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> Tally {
    let b = Boxes::of(scene);
    let park = scene.light.map(|v| v as f32);
    let mut tally = Tally::default();
    let mut next = from;
    let mut it: u64 = 0;
    let mut ln = Lanes {
        p: [[0.0; LANES]; 3],
        s: [[0.0; LANES]; 3],
        born: [0; LANES],
        live: [false; LANES],
        rng: std::array::from_fn(|_| FastModel::new(seed, 0)),
    };
    // Puts the next photon in lane l, or parks the lane (zero step at the light: in the air).
    let mut spawn = |ln: &mut Lanes, l: usize, it: u64| {
        ln.born[l] = it;
        if next < to {
            let mut m = FastModel::new(seed, next);
            let (start, step) = m.emit32(scene.light);
            for a in 0..3 {
                ln.p[a][l] = start[a];
                ln.s[a][l] = step[a];
            }
            ln.rng[l] = m;
            ln.live[l] = true;
            next += 1;
        } else {
            for a in 0..3 {
                ln.p[a][l] = park[a];
                ln.s[a][l] = 0.0;
            }
            ln.live[l] = false;
        }
    };
    for l in 0..LANES {
        spawn(&mut ln, l, 0);
    }
    while ln.live.iter().any(|&v| v) {
        let (landed, n) = march(&mut ln.p, &ln.s, &b, CAP_CHECK - it % CAP_CHECK);
        it += n;
        let mut bits = landed;
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            if !ln.live[l] {
                continue;
            }
            // The landing and the rattles after it, in scalar f32 here: the same adds and the
            // same test as the lanes, so the same flight, without a trip through the lanes for
            // each rattle step. It ends in the air (escaped: back to the lanes) or absorbed.
            let mut p = [ln.p[0][l], ln.p[1][l], ln.p[2][l]];
            let (mut r, mut extra) = (1u32, 0u64);
            let absorbed = loop {
                hits.push(cell_of(p.map(f64::from)));
                if r > limits.rattles {
                    break true;
                }
                let s = ln.rng[l].step32();
                for a in 0..3 {
                    p[a] += s[a];
                    ln.s[a][l] = s[a];
                }
                extra += 1;
                if !solid1(&b, p) {
                    break false;
                }
                r += 1;
            };
            // Steps are counted as `it - born`: the scalar steps move `born` back.
            ln.born[l] = ln.born[l].wrapping_sub(extra);
            if absorbed {
                tally.steps += it.wrapping_sub(ln.born[l]);
                spawn(&mut ln, l, it);
            } else {
                for a in 0..3 {
                    ln.p[a][l] = p[a];
                }
            }
        }
        if it % CAP_CHECK == 0 {
            for l in 0..LANES {
                if ln.live[l] && it.wrapping_sub(ln.born[l]) >= limits.max_steps {
                    tally.steps += it.wrapping_sub(ln.born[l]);
                    tally.capped += 1;
                    spawn(&mut ln, l, it);
                }
            }
        }
    }
    tally
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::march::fly;
    use crate::photon::models::PhotonRng;

    #[test]
    fn lanes_agree_with_the_scalar_kernel() {
        let s = Scene::dweet();
        let n = 2000;
        let mut lanes = Vec::new();
        let t = trace_range(&s, 3, 0, n, Limits::default(), &mut lanes);
        let mut scalar = Vec::new();
        let mut steps = 0;
        for i in 0..n {
            let mut m = FastModel::new(3, i);
            let (start, step) = m.emit32(s.light);
            let f = fly(
                |p| s.solid(p),
                &mut m,
                start.map(f64::from),
                step.map(f64::from),
                Limits::default(),
                |e| {
                    if let crate::photon::march::Event::Hit(p) = e {
                        scalar.push(cell_of(p));
                    }
                    true
                },
            );
            steps += f.steps;
        }
        assert_eq!(t.capped, 0);
        let rel = (t.steps as f64 - steps as f64).abs() / steps as f64;
        assert!(rel < 0.01, "steps {} against {steps}", t.steps);
        lanes.sort_unstable();
        scalar.sort_unstable();
        let common = {
            let (mut i, mut j, mut c) = (0, 0, 0);
            while i < lanes.len() && j < scalar.len() {
                match lanes[i].cmp(&scalar[j]) {
                    std::cmp::Ordering::Equal => (c, i, j) = (c + 1, i + 1, j + 1),
                    std::cmp::Ordering::Less => i += 1,
                    std::cmp::Ordering::Greater => j += 1,
                }
            }
            c
        };
        assert!(
            common as f64 > 0.97 * scalar.len() as f64,
            "{common} of {} landings in the same cells",
            scalar.len()
        );
    }

    #[test]
    fn lanes_do_not_change_a_photons_flight() {
        // Photon 10 traced alone and among others gives the same landings.
        let s = Scene::dweet();
        let mut alone = Vec::new();
        let a = trace_range(&s, 0, 10, 11, Limits::default(), &mut alone);
        let mut all = Vec::new();
        trace_range(&s, 0, 0, 10, Limits::default(), &mut all);
        let before = all.len();
        let mut with = Vec::new();
        let b = trace_range(&s, 0, 0, 11, Limits::default(), &mut with);
        with.sort_unstable();
        let mut expect = all.clone();
        expect.extend(&alone);
        expect.sort_unstable();
        assert_eq!(with, expect);
        assert!(b.steps > a.steps && before > 0);
    }

    #[test]
    fn vector_test_is_the_scalar_test() {
        let s = Scene::dweet();
        let b = Boxes::of(&s);
        let mut r = PhotonRng::new(1, 2);
        for _ in 0..20_000 {
            // Points around the room and the block, some exactly on their faces.
            let mut p = [[0f32; LANES]; 3];
            for a in 0..3 {
                for l in 0..LANES {
                    let v = r.unit() * 140.0 - 5.0;
                    p[a][l] = if l == 3 { v.round() as f32 } else { v as f32 };
                }
            }
            let before = p;
            let (m, n) = march(&mut p, &[[0.0; LANES]; 3], &b, 1);
            assert_eq!((m, n, p), (solid_mask(&b, &before), 1, before));
            for l in 0..LANES {
                let q = [0, 1, 2].map(|a| p[a][l] as f64);
                assert_eq!(m >> l & 1 == 1, s.solid(q), "{q:?}");
            }
        }
    }

    #[test]
    fn the_cap_stops_flights() {
        let s = Scene::dweet();
        let lim = Limits {
            rattles: 1000,
            max_steps: 5000,
        };
        let mut hits = Vec::new();
        let t = trace_range(&s, 0, 0, 50, lim, &mut hits);
        assert!(t.capped > 0, "{t:?}");
        assert!(t.steps <= 50 * (5000 + CAP_CHECK), "{t:?}");
    }
}
