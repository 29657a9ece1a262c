//! The `chains` model: the replay's physics, in independent chains on every core, with its
//! flights solved in closed form.
//!
//! **The physics is the replay's** ([`super::replay`]): a photon leaves the light with the
//! step the last one ended with; at each landing inside a surface the step's Y moves to X, its
//! Z to Y, and the new Z is the feedback PRNG `S(X*1e3+t)*1e4%1` of the landing's X; two
//! landings in a row absorb it (`r<2`, [`Limits::rattles`]). So the image converges to the
//! replay's own look, penumbrae and all, not to `ideal`'s.
//!
//! **What is different.** The replay is one chain: its PRNG carries from photon to photon, so
//! it runs on one core. Here the photons are dealt round-robin to [`CHAINS`] chains (photon
//! `i` to chain `i % CHAINS`), each carrying its own step from one of its photons to the next,
//! and each with its own clock, `t + c·`[`CHAIN_T_STEP`] for chain `c`: the same device as the
//! reference's halves ([`crate::photon::reference::HALF_T0`]), whose difference is measured to
//! be the noise of independent samples. Chains are traced in parallel, one task each; within a
//! chain the order is the photon order, so the counts depend only on the photons traced, not
//! on the thread count. Between two landings a photon flies straight, so its landing is found
//! as [`super::fast`] finds it ([`super::fast::first_landing`]) instead of marched: the
//! positions are `p + k·s` computed once rather than summed `k` times, which moves the landing
//! X by rounding and, through the feedback, changes which photons follow (the replay is
//! chaotic), but not their statistics (tested against the replay in `tests/photon/visible.rs`).
//!
//! A chain whose photon is capped (a step of nearly zero) restarts from the first step, as the
//! replay does.

use super::replay::{prng, FIRST_STEP};
use super::Stepper;
use crate::photon::march::{cell_of, Cell, Limits};
use crate::photon::scene::{Scene, Vec3};

/// The number of independent chains (fixed, so the counts do not depend on the machine).
pub const CHAINS: usize = 64;

/// Seconds between the clocks of neighbouring chains: chain `c` runs at `t + c·1000`. The
/// chains' clocks span 64000 s, clear of the reference halves' offsets of 10⁶ and 2·10⁶ s.
pub const CHAIN_T_STEP: f64 = 1000.0;

/// The chains' state: each chain's carried step.
#[derive(Debug, Clone, PartialEq)]
pub struct Chains {
    /// The step the next photon of each chain starts with.
    pub carry: Vec<Vec3>,
}

impl Default for Chains {
    fn default() -> Self {
        Self::new()
    }
}

impl Chains {
    /// Every chain at the dweet's first step.
    pub fn new() -> Self {
        Chains {
            carry: vec![FIRST_STEP; CHAINS],
        }
    }

    /// Restarts every chain at the first step (`t||(a=b=z=.5)` at t = 0).
    pub fn reset(&mut self) {
        self.carry.fill(FIRST_STEP);
    }
}

/// What a chain's photons did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// March steps taken (counted as the march would take them).
    pub steps: u64,
    /// Photons stopped by the step cap.
    pub capped: u64,
}

/// The photons of chain `c` among `from..to`, that is those with `i % CHAINS == c`.
pub fn photons_of(c: usize, from: u64, to: u64) -> u64 {
    let n = CHAINS as u64;
    let count_below = |v: u64| v / n + (v % n > c as u64) as u64;
    count_below(to) - count_below(from)
}

/// Traces `photons` photons of one chain, starting from its carried step `carry` (updated),
/// with the clock `t` (the chain's own), pushing the cell of every landing onto `hits`.
pub fn trace_chain(
    scene: &Scene,
    carry: &mut Vec3,
    t: f64,
    photons: u64,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> Tally {
    let mut tally = Tally::default();
    let mut m = ChainStep { t };
    for _ in 0..photons {
        let (steps, capped, end) = fly(scene, &mut m, scene.light, *carry, limits, hits);
        tally.steps += steps;
        tally.capped += capped as u64;
        *carry = if capped { FIRST_STEP } else { end };
    }
    tally
}

/// The replay's redirect with a chain's clock.
#[derive(Debug, Clone, Copy)]
struct ChainStep {
    t: f64,
}

impl Stepper for ChainStep {
    #[inline]
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3 {
        [step[1], step[2], prng(pos[0], self.t)] // a=b, b=z, z=S(X*1e3+t)*1e4%1
    }
}

#[inline(always)]
fn advance(p: Vec3, s: Vec3, k: f64) -> Vec3 {
    [p[0] + k * s[0], p[1] + k * s[1], p[2] + k * s[2]]
}

/// One photon of a chain from `p` with step `s`: flights solved as [`super::fast::fly`]
/// solves them, and at every landing (the last one too, as the march does) the step
/// redirected. Returns the steps, whether the cap stopped it, and the step it ends with.
#[inline]
fn fly(
    scene: &Scene,
    m: &mut impl Stepper,
    mut p: Vec3,
    mut s: Vec3,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> (u64, bool, Vec3) {
    let max = limits.max_steps as f64;
    let mut steps = 0u64;
    let mut in_air = !scene.solid(p);
    loop {
        let inv = s.map(|v| 1.0 / v);
        let mut k = if in_air {
            super::fast::first_landing(scene, p, inv)
        } else {
            1.0
        };
        in_air = true;
        if !(k <= max - steps as f64) {
            return (limits.max_steps, true, s);
        }
        let mut q = advance(p, s, k);
        if !scene.solid(q) {
            steps += k as u64;
            p = q;
            continue;
        }
        if k > 1.0 {
            let before = advance(p, s, k - 1.0);
            if scene.solid(before) {
                (k, q) = (k - 1.0, before);
            }
        }
        steps += k as u64;
        let mut r = 1u32;
        loop {
            hits.push(cell_of(q));
            s = m.redirect(q, s);
            if r > limits.rattles {
                return (steps, false, s);
            }
            if steps >= limits.max_steps {
                return (steps, true, s);
            }
            q = advance(q, s, 1.0);
            steps += 1;
            if !scene.solid(q) {
                break;
            }
            r += 1;
        }
        p = q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::march::{fly as march_fly, Event};
    use crate::photon::models::replay::ReplayModel;

    #[test]
    fn photons_are_dealt_round_robin() {
        for (from, to) in [(0, 0), (0, 1), (0, 64), (5, 200), (63, 65), (1000, 8320)] {
            let total: u64 = (0..CHAINS).map(|c| photons_of(c, from, to)).sum();
            assert_eq!(total, to - from);
            for c in 0..CHAINS {
                let want = (from..to).filter(|i| i % CHAINS as u64 == c as u64).count();
                assert_eq!(
                    photons_of(c, from, to),
                    want as u64,
                    "{from}..{to} chain {c}"
                );
            }
        }
    }

    #[test]
    fn one_photon_lands_where_the_replay_march_lands() {
        // The first flight from the light with the first step is the same straight line in
        // both; its first landing cell and the redirected step must agree.
        let scene = Scene::dweet();
        let limits = Limits::default();
        for (k, step) in [FIRST_STEP, [0.3, -0.7, 0.11], [-0.9, 0.05, 0.4]]
            .into_iter()
            .enumerate()
        {
            let t = 0.25 * k as f64;
            let mut hits = Vec::new();
            let (_, capped, _) = fly(
                &scene,
                &mut ChainStep { t },
                scene.light,
                step,
                limits,
                &mut hits,
            );
            assert!(!capped);
            let mut rm = ReplayModel {
                t,
                carry: step,
                math: crate::jsmath::MathProfile::Node20,
            };
            let mut first = None;
            march_fly(
                crate::photon::scene::solid_js_fast,
                &mut rm,
                scene.light,
                step,
                limits,
                |e| {
                    if let Event::Hit(p) = e {
                        first.get_or_insert(cell_of(p));
                    }
                    true
                },
            );
            assert_eq!(Some(hits[0]), first, "step {step:?}");
        }
    }
}
