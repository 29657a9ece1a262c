//! The dwitter clock: which `t` and `frame` the n-th call of `u` sees.
//!
//! dwitter.net derives `t` from a frame counter, never from the wall clock (see
//! `shared/dwitter-runtime.md`): call n (from 0) gets `t = n/60 + (n > 0 ? 1e-6 : 0)`,
//! computed in f64 exactly as the site's JavaScript does, and the global `frame`
//! equals n+1 inside that call. The 1e-6 is a precedence bug the site keeps on
//! purpose: with it `t*60|0 == n` holds for every frame a dweet will ever see.

/// Frames per second at which dwitter.net calls `u`.
pub const FPS: f64 = 60.0;

/// The `t` that call number `n` (from 0) of `u` receives, as the site computes it.
///
/// ```
/// assert_eq!(dweet::clock::t_of(0), 0.0);
/// assert_eq!(dweet::clock::t_of(60), 1.000001);
/// ```
pub fn t_of(n: u64) -> f64 {
    // JS: frame/60 + (frame>0 ? 0.000001 : 0), each step an f64 operation.
    let base = n as f64 / FPS;
    if n > 0 {
        base + 0.000001
    } else {
        base
    }
}

/// The value of the global `frame` during call number `n` (from 0).
pub fn frame_of(n: u64) -> u64 {
    n + 1
}

/// JavaScript's `t*60|0`: the frame number a dweet recovers from `t`.
pub fn frame_from_t(t: f64) -> i32 {
    crate::jsnum::to_int32(t * FPS)
}

/// A frame counter that hands out `(n, t)` pairs in order, as the site's runner does.
///
/// # Guarantees
/// `next()` never skips or repeats a frame; `restart()` goes back to frame 0.
#[derive(Debug, Clone, Default)]
pub struct Clock {
    n: u64,
}

impl Clock {
    /// A clock at frame 0.
    pub fn new() -> Self {
        Self { n: 0 }
    }

    /// A clock whose next call will be frame `n`.
    pub fn at(n: u64) -> Self {
        Self { n }
    }

    /// The number (from 0) of the call that comes next.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// The `t` of the call that comes next.
    pub fn t(&self) -> f64 {
        t_of(self.n)
    }

    /// Returns the next call's `(n, t)` and advances.
    pub fn tick(&mut self) -> (u64, f64) {
        let n = self.n;
        self.n += 1;
        (n, t_of(n))
    }

    /// Back to frame 0, as a restart with new code does.
    pub fn restart(&mut self) {
        self.n = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_frames() {
        assert_eq!(t_of(0), 0.0);
        assert_eq!(t_of(1), 1.0 / 60.0 + 0.000001);
        assert_eq!(t_of(59), 59.0 / 60.0 + 0.000001);
        assert_eq!(t_of(60), 1.000001);
        assert_eq!(frame_of(0), 1);
    }

    #[test]
    fn t_times_60_recovers_n() {
        for n in 0..100_000u64 {
            assert_eq!(frame_from_t(t_of(n)) as u64, n, "frame {n}");
        }
        let n = 1_000_000_000u64;
        assert_eq!(frame_from_t(t_of(n)) as u64, n);
    }

    #[test]
    fn without_the_epsilon_about_1_6_percent_disagree() {
        // The reason the site keeps its precedence bug: plain (n/60)*60|0 loses frames.
        let bad = (0..100_000u64)
            .filter(|&n| crate::jsnum::to_int32((n as f64 / 60.0) * 60.0) as u64 != n)
            .count();
        assert_eq!(bad, 1632);
    }

    #[test]
    fn where_t_times_60_or_0_stops_holding() {
        // `|0` is ToInt32: from frame 2^31 (414 days at 60 Hz) `t*60|0` wraps to n - 2^32,
        // while floor(t*60) == n goes on holding up to 2^53/60 (checked at sampled frames).
        let last = (1u64 << 31) - 1;
        assert_eq!(frame_from_t(t_of(last)) as i64, last as i64);
        let first_wrapped = 1u64 << 31;
        assert_eq!(
            frame_from_t(t_of(first_wrapped)) as i64,
            first_wrapped as i64 - (1i64 << 32)
        );
        for n in [1_000_000u64, 1_000_000_000, 1 << 40, (1 << 53) / 60] {
            for k in 0..1000 {
                assert_eq!((t_of(n + k) * 60.0).floor() as u64, n + k);
            }
        }
    }

    #[test]
    fn clock_ticks_in_order() {
        let mut c = Clock::new();
        assert_eq!(c.tick(), (0, 0.0));
        assert_eq!(c.tick().0, 1);
        assert_eq!(Clock::at(60).t(), 1.000001);
        c.restart();
        assert_eq!(c.n(), 0);
    }
}
