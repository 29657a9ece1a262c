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
//!
//! **Speed.** Chains go in groups of four to a task. With AVX2, a group runs in the four
//! lanes of [`super::chains_x4`]; without, [`trace_interleaved`] takes one leg of each chain
//! in turn. Both give each chain exactly the landings, carry and tally of tracing it alone
//! (tested), so the pixels do not depend on the CPU or the thread count.

use super::replay::{prng, FIRST_STEP};
use super::Stepper;
use crate::photon::map::Landings;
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
    let mut job = Job::new(*carry, t, photons, std::mem::take(hits));
    trace_interleaved(scene, std::slice::from_mut(&mut job), limits);
    *carry = job.carry;
    *hits = job.hits;
    job.tally
}

/// Which loop traces the chains on this machine: `"chains_x4 (AVX2 lanes)"` or `"chains
/// (four legs in turn)"` (no AVX2, or `scalar` asked for). Printed by `dweet bench`.
pub fn kernel(scalar: bool) -> &'static str {
    #[cfg(target_arch = "x86_64")]
    if !scalar && super::chains_x4::available() {
        return "chains_x4 (AVX2 lanes)";
    }
    let _ = scalar;
    "chains (four legs in turn)"
}

/// Chains traced side by side in one task ([`trace_interleaved`], or four AVX2 lanes).
pub const INTERLEAVE: usize = 4;

/// One chain's share of a call: its photons still to trace, from its carried step, and what
/// they did; its landings go to `L`.
#[derive(Debug, Clone)]
pub struct Job<L> {
    /// The step the chain's next photon starts with.
    pub carry: Vec3,
    /// The chain's clock.
    pub t: f64,
    /// Photons left to trace.
    pub left: u64,
    /// The landings so far, in the chain's order.
    pub hits: L,
    /// The steps and caps so far.
    pub tally: Tally,
    photon: Photon,
}

impl<L: Landings> Job<L> {
    /// A chain with `photons` photons to trace from `carry` at clock `t`, its landings
    /// going to `hits`.
    pub fn new(carry: Vec3, t: f64, photons: u64, hits: L) -> Job<L> {
        Job {
            carry,
            t,
            left: photons,
            hits,
            tally: Tally::default(),
            photon: Photon::default(),
        }
    }
}

/// Traces every job's photons, each job in its own photon order, taking one leg (a flight and
/// the landings at its end) of each unfinished job in turn. A chain's photons depend on each
/// other through its carried step and its landings' feedback, so one chain alone keeps a core
/// waiting on one long dependency; the legs of different chains are independent, and the
/// core overlaps them. Each job's hits, carry and tally are exactly what tracing it alone
/// gives (tested), whatever the jobs beside it.
pub fn trace_interleaved<L: Landings>(scene: &Scene, jobs: &mut [Job<L>], limits: Limits) {
    for j in jobs.iter_mut().filter(|j| j.left > 0) {
        j.photon = Photon::start(scene, j.carry);
    }
    loop {
        let mut busy = false;
        for j in jobs.iter_mut().filter(|j| j.left > 0) {
            busy = true;
            let mut m = ChainStep { t: j.t };
            if let Some((capped, end)) = leg(scene, &mut m, &mut j.photon, limits, &mut j.hits) {
                j.tally.steps += j.photon.steps;
                j.tally.capped += capped as u64;
                j.carry = if capped { FIRST_STEP } else { end };
                j.left -= 1;
                if j.left > 0 {
                    j.photon = Photon::start(scene, j.carry);
                }
            }
        }
        if !busy {
            return;
        }
    }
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

/// A photon on its way: where it is, its step, the steps it has taken, and whether it is in
/// the air (it leaves the light inside a wall if the light is in one).
#[derive(Debug, Clone, Copy, Default)]
struct Photon {
    p: Vec3,
    s: Vec3,
    steps: u64,
    in_air: bool,
}

impl Photon {
    fn start(scene: &Scene, s: Vec3) -> Photon {
        Photon {
            p: scene.light,
            s,
            steps: 0,
            in_air: !scene.solid(scene.light),
        }
    }
}

/// One photon of a chain from `p` with step `s`: flights solved as [`super::fast::fly`]
/// solves them, and at every landing (the last one too, as the march does) the step
/// redirected. Returns the steps, whether the cap stopped it, and the step it ends with.
#[cfg(test)]
fn fly(
    scene: &Scene,
    m: &mut impl Stepper,
    p: Vec3,
    s: Vec3,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> (u64, bool, Vec3) {
    let mut ph = Photon {
        p,
        s,
        steps: 0,
        in_air: !scene.solid(p),
    };
    loop {
        if let Some((capped, end)) = leg(scene, m, &mut ph, limits, hits) {
            return (ph.steps, capped, end);
        }
    }
}

/// One leg of a photon: its flight to the next landing, solved as [`super::fast::fly`]
/// solves it, and the landings there (the last one too, as the march does), each
/// redirecting the step. `Some((capped, end step))` when the photon is done: absorbed after
/// [`Limits::rattles`] landings in a row, or stopped by the step cap.
#[inline(always)]
fn leg(
    scene: &Scene,
    m: &mut impl Stepper,
    ph: &mut Photon,
    limits: Limits,
    hits: &mut impl Landings,
) -> Option<(bool, Vec3)> {
    let max = limits.max_steps as f64;
    let inv = ph.s.map(|v| 1.0 / v);
    let mut k = if ph.in_air {
        super::fast::first_landing(scene, ph.p, inv)
    } else {
        1.0
    };
    ph.in_air = true;
    if !(k <= max - ph.steps as f64) {
        ph.steps = limits.max_steps;
        return Some((true, ph.s));
    }
    let mut q = advance(ph.p, ph.s, k);
    if !scene.solid(q) {
        ph.steps += k as u64;
        ph.p = q;
        return None;
    }
    if k > 1.0 {
        let before = advance(ph.p, ph.s, k - 1.0);
        if scene.solid(before) {
            (k, q) = (k - 1.0, before);
        }
    }
    ph.steps += k as u64;
    let mut r = 1u32;
    loop {
        hits.land(cell_of(q));
        ph.s = m.redirect(q, ph.s);
        if r > limits.rattles {
            return Some((false, ph.s));
        }
        if ph.steps >= limits.max_steps {
            return Some((true, ph.s));
        }
        q = advance(q, ph.s, 1.0);
        ph.steps += 1;
        if !scene.solid(q) {
            break;
        }
        r += 1;
    }
    ph.p = q;
    None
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
    fn interleaved_chains_are_each_chain_alone() {
        // Four chains side by side, with different photon counts (one with none) and clocks:
        // each gets the hits, carry and tally of tracing it alone.
        let scene = Scene::scaled(2).unwrap();
        let limits = Limits::default();
        let starts = [FIRST_STEP, [0.3, -0.7, 0.11], [-0.9, 0.05, 0.4], FIRST_STEP];
        let photons = [200, 0, 173, 5];
        let mut jobs: Vec<Job<Vec<Cell>>> = (0..4)
            .map(|c| Job::new(starts[c], 7.5 + 1000.0 * c as f64, photons[c], Vec::new()))
            .collect();
        trace_interleaved(&scene, &mut jobs, limits);
        for c in 0..4 {
            let (mut carry, mut hits) = (starts[c], Vec::new());
            let t = 7.5 + 1000.0 * c as f64;
            let tally = trace_chain(&scene, &mut carry, t, photons[c], limits, &mut hits);
            assert_eq!((jobs[c].carry, jobs[c].tally), (carry, tally), "chain {c}");
            assert_eq!(jobs[c].hits, hits, "chain {c}");
            assert_eq!(jobs[c].left, 0);
            assert_eq!(hits.is_empty(), photons[c] == 0);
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
