//! Frame pacing for the live window: the site's 60 Hz cap with no catch-up, and the meters the
//! title shows.
//!
//! dwitter.net runs `u` from `requestAnimationFrame` with a 60 Hz cap: a callback that arrives
//! more than 1.5 ms before the next frame is due is skipped, and after a frame the next due time
//! becomes `max(due + 1000/60, now)`. Each callback calls `u` at most once, so a slow dweet is
//! never caught up: it runs in slow motion. [`Pacer`] is that rule with the clock passed in, so
//! it is tested without sleeping; the window wakes at [`Pacer::due`] instead of at each vsync.

use std::time::{Duration, Instant};

/// The site's frame period, 1000/60 ms.
pub const FRAME_PERIOD: Duration = Duration::from_nanos(16_666_667);

/// How early a callback may arrive and still run a frame (the site's 1.5 ms).
pub const EARLY_SLACK: Duration = Duration::from_micros(1500);

/// How often the shown-fps and time-in-`u` meters are refreshed.
pub const METER_PERIOD: Duration = Duration::from_millis(500);

/// The 60 Hz scheduler: says when a frame is due, never owes frames.
#[derive(Debug, Clone, Default)]
pub struct Pacer {
    due: Option<Instant>,
}

impl Pacer {
    /// A pacer whose first frame is due at once.
    pub fn new() -> Self {
        Pacer { due: None }
    }

    /// True when a frame should run at `now` (it is due, or due within [`EARLY_SLACK`]).
    pub fn ready(&self, now: Instant) -> bool {
        self.due.is_none_or(|due| now + EARLY_SLACK >= due)
    }

    /// Records a frame run at `now`: the next is due one period after this one was due, or at
    /// `now` if that is already past. Missed frames are dropped, not owed.
    pub fn advance(&mut self, now: Instant) {
        let next = match self.due {
            Some(due) => (due + FRAME_PERIOD).max(now),
            None => now + FRAME_PERIOD,
        };
        self.due = Some(next);
    }

    /// When the next frame is due (`None`: at once).
    pub fn due(&self) -> Option<Instant> {
        self.due
    }

    /// Forgets the schedule, so the next frame is due at once (after a pause or a minimise,
    /// time spent away is not owed).
    pub fn reset(&mut self) {
        self.due = None;
    }
}

/// Measures the shown frame rate and the time spent in `u` per shown frame, refreshed every
/// [`METER_PERIOD`] so the title stays readable.
#[derive(Debug, Clone)]
pub struct Meter {
    since: Instant,
    frames: u32,
    in_u: Duration,
    fps: Option<f64>,
    u_ms: Option<f64>,
}

impl Meter {
    /// A meter starting at `now`, with nothing measured yet.
    pub fn new(now: Instant) -> Self {
        Meter {
            since: now,
            frames: 0,
            in_u: Duration::ZERO,
            fps: None,
            u_ms: None,
        }
    }

    /// Records one shown frame at `now` that spent `in_u` in `u` (zero when `u` was not called).
    pub fn shown(&mut self, now: Instant, in_u: Duration) {
        self.frames += 1;
        self.in_u += in_u;
        let span = now.saturating_duration_since(self.since);
        if span >= METER_PERIOD {
            self.fps = Some(self.frames as f64 / span.as_secs_f64());
            self.u_ms = Some(self.in_u.as_secs_f64() * 1e3 / self.frames as f64);
            self.since = now;
            self.frames = 0;
            self.in_u = Duration::ZERO;
        }
    }

    /// Shown frames per second over the last period, once one has passed.
    pub fn fps(&self) -> Option<f64> {
        self.fps
    }

    /// Mean milliseconds spent in `u` per shown frame over the last period.
    pub fn u_ms(&self) -> Option<f64> {
        self.u_ms
    }

    /// Restarts the current period at `now` (after a pause, so idle time is not averaged in).
    pub fn restart(&mut self, now: Instant) {
        self.since = now;
        self.frames = 0;
        self.in_u = Duration::ZERO;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: f64) -> Duration {
        Duration::from_secs_f64(v / 1e3)
    }

    #[test]
    fn runs_at_60_hz_when_on_time() {
        let t0 = Instant::now();
        let mut p = Pacer::new();
        assert!(p.ready(t0));
        p.advance(t0);
        assert!(!p.ready(t0 + ms(10.0)));
        assert!(!p.ready(t0 + ms(15.0)), "more than 1.5 ms early is skipped");
        assert!(p.ready(t0 + ms(15.3)), "within 1.5 ms of due runs");
        p.advance(t0 + ms(15.3));
        // The schedule keeps to multiples of the period, not to when frames ran.
        assert_eq!(p.due(), Some(t0 + FRAME_PERIOD * 2));
        // 60 wake-ups at the due times give 60 frames in a second.
        let mut frames = 2;
        let mut now = t0;
        while now < t0 + Duration::from_secs(1) {
            now = p.due().unwrap();
            if now >= t0 + Duration::from_secs(1) {
                break;
            }
            assert!(p.ready(now));
            p.advance(now);
            frames += 1;
        }
        assert_eq!(frames, 60);
    }

    #[test]
    fn a_slow_frame_is_not_caught_up() {
        let t0 = Instant::now();
        let mut p = Pacer::new();
        p.advance(t0);
        // The next frame starts 100 ms late (the last u call took that long).
        let late = t0 + ms(100.0);
        assert!(p.ready(late));
        p.advance(late);
        // The missed five frames are not owed: the next is due now, then one period on.
        assert_eq!(p.due(), Some(late));
        p.advance(late + ms(1.0));
        assert_eq!(p.due(), Some(late + FRAME_PERIOD));
        assert!(!p.ready(late + ms(5.0)));
    }

    #[test]
    fn a_slightly_late_frame_keeps_the_cadence() {
        let t0 = Instant::now();
        let mut p = Pacer::new();
        p.advance(t0);
        p.advance(t0 + ms(20.0)); // 3.3 ms late: the next is still due at 2 periods
        assert_eq!(p.due(), Some(t0 + FRAME_PERIOD * 2));
        p.reset();
        assert!(p.ready(t0));
    }

    #[test]
    fn meter_reports_fps_and_time_in_u() {
        let t0 = Instant::now();
        let mut m = Meter::new(t0);
        for i in 1..30 {
            m.shown(t0 + FRAME_PERIOD * i, ms(2.0));
        }
        assert_eq!(m.fps(), None, "not before half a second");
        m.shown(t0 + FRAME_PERIOD * 30, ms(2.0));
        let fps = m.fps().expect("half a second has passed");
        assert!((fps - 60.0).abs() < 0.01, "{fps}");
        assert!((m.u_ms().unwrap() - 2.0).abs() < 1e-9);
        // Idle time after a restart is not averaged in.
        m.restart(t0 + Duration::from_secs(10));
        for i in 1..=15 {
            m.shown(t0 + Duration::from_secs(10) + ms(33.4) * i, ms(0.0));
        }
        let fps = m.fps().unwrap();
        assert!((fps - 29.94).abs() < 0.05, "{fps}");
        assert_eq!(m.u_ms(), Some(0.0));
    }
}
