//! The march kernel: one photon's flight, step by step, from its first step to its absorption.
//!
//! This is the whole surface model of the write-up. A photon moves by its step vector; when a
//! step lands inside a surface, its cell gets a count and the photon gets a new step from its
//! model ([`Stepper::redirect`]). If the new step takes it out, it has reflected; if it lands
//! inside again, it rattles. After more than `rattles` consecutive landings inside, it is
//! absorbed (thrown away). In the dweet's JavaScript:
//!
//! ```js
//! for(X=88,Y=12,Z=64,r=0;r<2;)X+=a,Y+=b,Z+=z,H()?(u[k=[~X,~Y,~Z]]|=z,u[k]++,r++,a=b,b=z,z=...):r=0
//! ```
//!
//! The kernel is generic over the solid test and the step model, so the room, the BRDF
//! instrument's flat surface and every model share it. Every loop is capped: a photon with a
//! step near zero would march forever in the JavaScript, here it stops after
//! [`Limits::max_steps`] and is reported as [`End::StepCap`]. Steps are counted.

use super::scene::Vec3;

/// JavaScript's ToInt32 (what `~`, `|` and `>>` do to an operand), as the dweet uses it.
pub use crate::jsnum::to_int32;

/// A map key as the dweet makes it: `[~X,~Y,~Z]`.
pub type Cell = [i32; 3];

/// The cell of a position: `[~X,~Y,~Z]`.
#[inline]
pub fn cell_of(p: Vec3) -> Cell {
    [!to_int32(p[0]), !to_int32(p[1]), !to_int32(p[2])]
}

/// How a model picks a photon's next step.
pub trait Stepper {
    /// The step after one that landed inside a surface at `pos` (`step` is that step).
    fn redirect(&mut self, pos: Vec3, step: Vec3) -> Vec3;
}

/// What ends a photon's flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// More than `rattles` consecutive landings inside a surface.
    Absorbed,
    /// The step cap was reached (a step near zero, or a photon lost in the air).
    StepCap,
    /// The caller's `on_hit` asked to stop (the BRDF instrument stops at the first escape).
    Stopped,
}

/// The caps of one flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Consecutive landings allowed before absorption. Default: 1, the dweet's `r<2`.
    pub rattles: u32,
    /// The most steps one photon may take. Default: [`MAX_STEPS`].
    pub max_steps: u64,
}

/// The default step cap of one photon: far more than a photon bouncing around the largest room
/// needs (a flight across it is about 2000 steps), small enough to stop a stuck one quickly.
pub const MAX_STEPS: u64 = 1 << 24;

impl Default for Limits {
    fn default() -> Self {
        Limits {
            rattles: 1,
            max_steps: MAX_STEPS,
        }
    }
}

/// A finished flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Steps taken.
    pub steps: u64,
    /// Landings inside a surface (each one counted in the map).
    pub hits: u64,
    /// Why it ended.
    pub end: End,
    /// The photon's step when it ended (the dweet carries it to the next photon).
    pub step: Vec3,
    /// Where it ended.
    pub pos: Vec3,
}

/// What the kernel tells the caller after each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The step landed inside a surface at this position (before the redirect).
    Hit(Vec3),
    /// The step landed in the air right after a landing inside: the photon reflected with this step.
    Escape(Vec3),
}

/// Marches one photon from `pos` with `step` until it is absorbed, capped, or `on_event`
/// returns false. `solid` says whether a point is inside a surface.
#[inline]
pub fn fly(
    solid: impl Fn(Vec3) -> bool,
    stepper: &mut impl Stepper,
    mut pos: Vec3,
    mut step: Vec3,
    limits: Limits,
    mut on_event: impl FnMut(Event) -> bool,
) -> Flight {
    let mut r = 0u32; // consecutive landings inside
    let mut hits = 0u64;
    let mut steps = 0u64;
    let end = loop {
        if steps >= limits.max_steps {
            break End::StepCap;
        }
        pos = [pos[0] + step[0], pos[1] + step[1], pos[2] + step[2]];
        steps += 1;
        if solid(pos) {
            hits += 1;
            r += 1;
            let go_on = on_event(Event::Hit(pos));
            step = stepper.redirect(pos, step);
            if r > limits.rattles {
                break End::Absorbed;
            }
            if !go_on {
                break End::Stopped;
            }
        } else {
            if r > 0 && !on_event(Event::Escape(step)) {
                break End::Stopped;
            }
            r = 0;
        }
    };
    Flight {
        steps,
        hits,
        end,
        step,
        pos,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Fixed(Vec3);
    impl Stepper for Fixed {
        fn redirect(&mut self, _: Vec3, _: Vec3) -> Vec3 {
            self.0
        }
    }

    #[test]
    fn cells_are_the_dweets_tilde_keys() {
        assert_eq!(cell_of([0.1, 1.2, 2.3]), [-1, -2, -3]); // the write-up's example
        assert_eq!(cell_of([-0.5, 0.5, -1.5]), [-1, -1, 0]); // 0 merges its neighbours
    }

    #[test]
    fn rattle_limit_counts_consecutive_landings() {
        let floor = |p: Vec3| p[1] > 0.0;
        // Straight down into the floor and redirected further down: hits 1 + rattles, then absorbed.
        for rattles in 0..4 {
            let lim = Limits {
                rattles,
                max_steps: 100,
            };
            let f = fly(
                floor,
                &mut Fixed([0.0, 0.5, 0.0]),
                [0.0, -0.25, 0.0],
                [0.0, 0.5, 0.0],
                lim,
                |_| true,
            );
            assert_eq!(f.end, End::Absorbed);
            assert_eq!(f.hits, rattles as u64 + 1);
            assert_eq!(f.steps, rattles as u64 + 1);
        }
        // Redirected back up: it escapes, and flies away until the cap.
        let mut escapes = 0;
        let f = fly(
            floor,
            &mut Fixed([0.0, -0.5, 0.0]),
            [0.0, -0.25, 0.0],
            [0.0, 0.5, 0.0],
            Limits {
                rattles: 1,
                max_steps: 50,
            },
            |e| {
                escapes += matches!(e, Event::Escape(_)) as u32;
                true
            },
        );
        assert_eq!((f.end, f.hits, f.steps, escapes), (End::StepCap, 1, 50, 1));
        // A zero step never ends without the cap.
        let f = fly(
            floor,
            &mut Fixed([0.0; 3]),
            [0.0, -1.0, 0.0],
            [0.0; 3],
            Limits::default(),
            |_| true,
        );
        assert_eq!((f.end, f.steps), (End::StepCap, MAX_STEPS));
    }
}
