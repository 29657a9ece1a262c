//! A live run of one dweet, without the window: what the keys do, when `u` is called, and
//! what the title says.
//!
//! The window host ([`super::app`]) only turns winit events into [`Action`]s and presents the
//! canvas; everything with a rule in it lives here, where it is tested without a display.
//!
//! - Keys are queued as they arrive and applied in order at the start of the next shown frame,
//!   so `Right Right S` saves the frame after both steps. A burst of steps (a held key, a script
//!   pressing keys) runs at most [`MAX_STEPS_PER_FRAME`] calls per shown frame and carries the
//!   rest over, so the window keeps answering.
//! - While running, each due frame (see [`Pacer`]) makes `speed` calls of `u` (1, or up to 64
//!   with `]`); `t` stays frame-based, so fast-forward shows later frames, not a faster clock.
//!   Before each call the dweet is told the time left in the 1/60 s frame.
//! - A panic in `u` is shown in the title and counted in [`crate::runner::ErrorLog`], then `u`
//!   is called again next frame; the message clears after a call that succeeds, as on the site.
//!   A call over dwitter's 4.1 s limit pauses the dweet with the site's message.
//! - The window always shows a frame that has been drawn: a paused start and a restart while
//!   paused run frame 0 at once, so what S saves is `dweet capture NAME --frames N`'s frame N.

use super::keys::Action;
use super::pacing::{Meter, Pacer, FRAME_PERIOD};
use super::title::{format_title, TitleInfo};
use crate::event::Event;
use crate::runner::{one_or_power_of_ten, FrameReport, Runner, TIMED_OUT};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The most `u` calls per shown frame (`]` doubles up to this).
pub const MAX_SPEED: u32 = 64;

/// The most queued single steps run in one shown frame; the rest wait for the next frame.
pub const MAX_STEPS_PER_FRAME: usize = 64;

/// The most key actions kept waiting; presses past this are dropped (and said so on stderr).
pub const MAX_QUEUED: usize = 4096;

/// Time kept back from each frame's budget for scaling and presenting the canvas, at least:
/// the session measures how long presenting takes ([`Session::shown`]) and keeps back that
/// (its slowest recent value) plus [`FRAME_SLACK`].
pub const PRESENT_RESERVE: Duration = Duration::from_millis(1);

/// Time kept back from each frame's budget besides presenting, for waking up late and for
/// the last piece of a dweet's work running over: so that `u` and presenting end inside the
/// 1/60 s frame and the site's pace of 60 calls a second holds.
pub const FRAME_SLACK: Duration = Duration::from_micros(2500);

/// One dweet running live: its runner, pause state, speed and pending keys.
#[derive(Debug)]
pub struct Session {
    name: String,
    runner: Runner,
    out_dir: PathBuf,
    paused: bool,
    speed: u32,
    pacer: Pacer,
    meter: Meter,
    queue: VecDeque<Action>,
    dropped_keys: u64,
    error: Option<String>,
    timed_out: bool,
    quit: bool,
    frames: Option<u64>,
    in_u: Duration,
    error_lines: u64,
    events: Vec<Event>,
    /// A message that stays in the title until the next reload (a failed reload's error).
    notice: Option<String>,
    recorder: Option<crate::record::LiveRecorder>,
    record_width: u32,
    /// When the last frame's calls ended (presenting starts then).
    calls_ended: Option<Instant>,
    /// How long presenting took, recently (the slowest, decaying).
    present: Duration,
    /// The whole run's rate: see [`Session::rate`].
    rate: RunRate,
}

/// What a live run measured over its whole length, for `dweet run --report`: shown frames
/// while running, the time they span, and the time spent in `u`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunRate {
    /// Frames shown while running (not paused).
    pub frames: u64,
    /// Seconds from the first such frame to the last.
    pub seconds: f64,
    /// Seconds spent in `u` over those frames.
    pub u_seconds: f64,
    first: Option<Instant>,
}

impl RunRate {
    /// Shown frames per second (the first frame starts the clock).
    pub fn fps(&self) -> f64 {
        if self.seconds > 0.0 {
            (self.frames.saturating_sub(1)) as f64 / self.seconds
        } else {
            0.0
        }
    }

    /// Mean milliseconds in `u` per shown frame.
    pub fn u_ms(&self) -> f64 {
        self.u_seconds * 1e3 / self.frames.max(1) as f64
    }
}

/// What [`Session::frame`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameDone {
    /// Calls of `u` made (steps and paced calls).
    pub calls: u32,
    /// Whether more queued actions wait for the next frame.
    pub more_queued: bool,
}

impl Session {
    /// A session for dweet `name`, saving screenshots in `out_dir`; runs frame 0 at once when
    /// `paused`, so the window starts on a drawn frame. `frames` quits after that many calls.
    pub fn new(
        name: &str,
        runner: Runner,
        out_dir: PathBuf,
        paused: bool,
        frames: Option<u64>,
        now: Instant,
    ) -> Self {
        let mut s = Session {
            name: name.to_string(),
            runner,
            out_dir,
            paused,
            speed: 1,
            pacer: Pacer::new(),
            meter: Meter::new(now),
            queue: VecDeque::new(),
            dropped_keys: 0,
            error: None,
            timed_out: false,
            quit: false,
            frames,
            in_u: Duration::ZERO,
            error_lines: 0,
            events: Vec::new(),
            notice: None,
            recorder: None,
            record_width: 640,
            calls_ended: None,
            present: Duration::ZERO,
            rate: RunRate::default(),
        };
        if paused {
            s.call(now + FRAME_PERIOD);
        }
        s
    }

    /// Queues a key's action for the next frame. Fullscreen is the window's own business and
    /// is not queued here.
    pub fn push(&mut self, action: Action) {
        if action == Action::Quit {
            self.quit = true; // at once, even behind a long queue
            return;
        }
        if self.queue.len() >= MAX_QUEUED {
            self.dropped_keys += 1;
            if one_or_power_of_ten(self.dropped_keys) {
                self.events.push(Event::Note(format!(
                    "too many keys queued; {} dropped",
                    self.dropped_keys
                )));
            }
            return;
        }
        self.queue.push_back(action);
    }

    /// Passes a mouse event to the dweet (a JavaScript dweet's `c.onmousemove` and friends),
    /// paused or not: on the site, pausing stops `u` but not the page's event handlers.
    /// Handlers may draw on the canvas.
    pub fn pointer(&mut self, event: &crate::program::PointerEvent) {
        self.runner.pointer(event);
    }

    /// True when actions wait to be applied.
    pub fn has_queued(&self) -> bool {
        !self.queue.is_empty()
    }

    /// Runs one shown frame at `now`: applies queued keys in order, then, if running, `visible`
    /// and due, calls `u` `speed` times. The caller presents the canvas afterwards.
    pub fn frame(&mut self, now: Instant, visible: bool) -> FrameDone {
        let deadline = now + FRAME_PERIOD;
        let mut done = FrameDone::default();
        let mut steps = 0;
        while let Some(&action) = self.queue.front() {
            if action == Action::Step && self.paused {
                if steps == MAX_STEPS_PER_FRAME {
                    break;
                }
                steps += 1;
            }
            self.queue.pop_front();
            done.calls += self.apply(action, deadline, now);
        }
        done.more_queued = !self.queue.is_empty();
        if !self.paused && visible && self.pacer.ready(now) {
            self.pacer.advance(now);
            for i in 0..self.speed {
                let calls_left = self.speed - i;
                let r = self.call_with_share(deadline, calls_left);
                done.calls += 1;
                if r.over_limit || self.reached_frame_limit() {
                    break;
                }
            }
        }
        self.calls_ended = Some(Instant::now());
        done
    }

    /// The whole run's frame rate and time in `u` so far.
    pub fn rate(&self) -> RunRate {
        self.rate
    }

    /// Tells the dweet the width its canvas is shown at (the letterboxed frame's).
    pub fn set_view_width(&mut self, width: u32) {
        self.runner.set_view_width(width);
    }

    /// The time kept back from the frame for presenting it: the measured present time (see
    /// [`shown`](Self::shown)), at least [`PRESENT_RESERVE`], plus [`FRAME_SLACK`].
    pub fn present_reserve(&self) -> Duration {
        self.present.max(PRESENT_RESERVE) + FRAME_SLACK
    }

    fn apply(&mut self, action: Action, deadline: Instant, now: Instant) -> u32 {
        match action {
            Action::TogglePause => {
                self.paused = !self.paused;
                if !self.paused {
                    self.timed_out = false;
                    self.pacer.reset();
                    self.meter.restart(now);
                }
                0
            }
            Action::Step if self.paused => {
                self.call(deadline);
                1
            }
            Action::Step => 0, // Right only steps while paused
            Action::Restart => {
                self.runner.restart();
                self.error = None;
                self.timed_out = false;
                self.pacer.reset();
                if self.paused {
                    self.call(deadline);
                    1
                } else {
                    0
                }
            }
            Action::Screenshot => {
                match self.screenshot() {
                    Ok(path) => self.events.push(Event::Screenshot(path)),
                    Err(e) => {
                        let msg = format!("screenshot failed: {e:#}");
                        self.events.push(Event::HostError(msg.clone()));
                        self.error = Some(msg);
                    }
                }
                0
            }
            Action::Record => {
                self.toggle_recording();
                0
            }
            Action::Faster => {
                self.speed = (self.speed * 2).min(MAX_SPEED);
                0
            }
            Action::Slower => {
                self.speed = (self.speed / 2).max(1);
                0
            }
            Action::Quit => {
                self.quit = true;
                0
            }
            Action::ToggleFullscreen => 0, // handled by the window
        }
    }

    /// One call with the whole time left before `deadline` as its budget.
    fn call(&mut self, deadline: Instant) -> FrameReport {
        self.call_with_share(deadline, 1)
    }

    /// One call of `u`, told its share of the time left before `deadline` among `calls_left`.
    fn call_with_share(&mut self, deadline: Instant, calls_left: u32) -> FrameReport {
        let left = deadline
            .saturating_duration_since(Instant::now())
            .saturating_sub(self.present_reserve());
        self.runner.set_live_budget(Some(left / calls_left.max(1)));
        let r = self.runner.step();
        for note in self.runner.take_notes() {
            self.events
                .push(Event::Note(format!("{}: {note}", self.name)));
        }
        self.in_u += r.elapsed;
        self.report(&r);
        if let Some(rec) = &mut self.recorder {
            if let Err(e) = rec.offer(r.n, self.runner.context()) {
                self.recorder = None;
                self.events
                    .push(Event::HostError(format!("recording failed: {e:#}")));
            }
        }
        r
    }

    fn report(&mut self, r: &FrameReport) {
        match &r.error {
            Some(e) => {
                if let Some(line) = self.runner.errors.record(e) {
                    self.events.push(Event::DweetError {
                        name: self.name.clone(),
                        frame: r.n,
                        line,
                    });
                    self.error_lines += 1;
                }
                self.error = Some(e.clone());
            }
            None => self.error = None,
        }
        if let Some(f) = &r.refused {
            if let Some(line) = self.runner.errors.record(&f.first) {
                self.events.push(Event::DweetError {
                    name: self.name.clone(),
                    frame: r.n,
                    line,
                });
                self.error_lines += 1;
            }
        }
        if r.over_limit {
            self.events.push(Event::DweetError {
                name: self.name.clone(),
                frame: r.n,
                line: format!(
                    "took {:.1} s, over dwitter's 4.1 s frame limit: {TIMED_OUT}",
                    r.elapsed.as_secs_f64()
                ),
            });
            self.paused = true;
            self.timed_out = true;
        }
    }

    /// Saves the site's 1920x1080 view of the canvas as `NAME-NNNNNN.png` (N the last call's
    /// frame number, as `dweet capture` names it) and returns the path.
    pub fn screenshot(&self) -> anyhow::Result<PathBuf> {
        let n = self.last_frame();
        let png = crate::capture::frame_png(self.runner.context(), false)?;
        let path = self
            .out_dir
            .join(crate::capture::frame_file_name(&self.name, n));
        crate::atomic_write::write_atomic(&path, &png)
            .map_err(|e| e.context(format!("writing {}", path.display())))?;
        Ok(path)
    }

    /// The number of the last call of `u`, as `capture` numbers frames (0 before any call).
    pub fn last_frame(&self) -> u64 {
        self.runner.next_frame().saturating_sub(1)
    }

    /// Records that a frame was shown at `now` (for the fps and time-in-`u` meters).
    /// The time from the end of the frame's calls to `now` is the present time the next
    /// frames' budgets keep back: a slower present is followed at once, a faster one slowly.
    pub fn shown(&mut self, now: Instant) {
        if let Some(end) = self.calls_ended.take() {
            let p = now.saturating_duration_since(end);
            self.present = if p > self.present {
                p
            } else {
                (self.present * 15 + p) / 16
            };
        }
        let in_u = std::mem::take(&mut self.in_u);
        if !self.paused {
            self.meter.shown(now, in_u);
            let r = &mut self.rate;
            let first = *r.first.get_or_insert(now);
            r.frames += 1;
            r.seconds = now.saturating_duration_since(first).as_secs_f64();
            r.u_seconds += in_u.as_secs_f64();
        }
    }

    /// What the run measured, as the event the window sends when it closes.
    pub fn finished(&self) -> Event {
        Event::Finished {
            name: self.name.clone(),
            frames: self.rate.frames,
            seconds: self.rate.seconds,
            u_ms: self.rate.u_ms(),
            status: self.runner.status(),
        }
    }

    /// True once Esc/Q was pressed or the `--frames` limit was reached.
    pub fn should_quit(&self) -> bool {
        self.quit || self.reached_frame_limit()
    }

    /// Asks the session to end (the window was closed).
    pub fn quit(&mut self) {
        self.quit = true;
    }

    fn reached_frame_limit(&self) -> bool {
        self.frames.is_some_and(|n| self.runner.next_frame() >= n)
    }

    /// When the next paced frame is due, or `None` when nothing is scheduled (paused).
    pub fn next_due(&self) -> Option<Instant> {
        if self.paused {
            None
        } else {
            Some(self.pacer.due().unwrap_or_else(Instant::now))
        }
    }

    /// Forgets the schedule (after a minimise), so time away is not owed.
    pub fn reset_pacing(&mut self) {
        self.pacer.reset();
    }

    /// Whether `u` is paused.
    pub fn paused(&self) -> bool {
        self.paused
    }

    #[cfg(test)]
    /// Calls of `u` per shown frame.
    pub fn speed(&self) -> u32 {
        self.speed
    }

    /// The runner (canvas, clock, errors).
    pub fn runner(&self) -> &Runner {
        &self.runner
    }

    /// The title text for the current state.
    pub fn title(&self) -> String {
        let status = self.runner.status();
        let message = if self.timed_out {
            Some(TIMED_OUT)
        } else {
            self.error.as_deref().or(self.notice.as_deref())
        };
        format_title(&TitleInfo {
            name: &self.name,
            t: self.runner.last_t(),
            frame: self.last_frame(),
            fps: self.meter.fps(),
            u_ms: self.meter.u_ms(),
            speed: self.speed,
            paused: self.paused,
            status: status.as_deref(),
            message,
        })
    }

    /// Swaps in a new dweet (a reload): frame 0 again with a fresh canvas, as the site
    /// restarts a dweet on an edit. A recording goes on with the new dweet.
    pub fn replace_dweet(&mut self, dweet: Box<dyn crate::Dweet>) {
        self.runner = Runner::new(dweet);
        self.error = None;
        self.notice = None;
        self.timed_out = false;
        self.pacer.reset();
        if let Some(rec) = &mut self.recorder {
            rec.rebase(0);
        }
        if self.paused {
            self.call(Instant::now() + FRAME_PERIOD);
        }
    }

    /// Sets or clears the message kept in the title until the next reload.
    pub fn set_notice(&mut self, notice: Option<String>) {
        self.notice = notice;
    }

    /// The width of recorded GIFs.
    pub fn set_record_width(&mut self, width: u32) {
        self.record_width = width;
    }

    /// Queues an event for the window's host.
    pub fn push_event(&mut self, e: Event) {
        self.events.push(e);
    }

    /// True while G's recording runs.
    pub fn recording(&self) -> bool {
        self.recorder.is_some()
    }

    /// G: starts a GIF of the calls from the next one on (`NAME-NNNNNN.gif` in the screenshot
    /// directory, N the first recorded frame), or ends the one running and writes it
    /// ([`Event::Recorded`]).
    pub fn toggle_recording(&mut self) {
        match self.recorder.take() {
            Some(rec) => {
                let frames = rec.frames();
                match rec.finish() {
                    Ok(path) => {
                        self.events.push(Event::Note(format!(
                            "wrote {frames} frames to {}",
                            path.display()
                        )));
                        self.events.push(Event::Recorded(path));
                    }
                    Err(e) => self
                        .events
                        .push(Event::HostError(format!("recording failed: {e:#}"))),
                }
            }
            None => {
                let n = self.runner.next_frame();
                let path = self.out_dir.join(format!("{}-{n:06}.gif", self.name));
                match crate::record::LiveRecorder::start(&path, self.record_width, n) {
                    Ok(rec) => {
                        self.recorder = Some(rec);
                        self.events.push(Event::Note(format!(
                            "recording {} (G again to stop)",
                            path.display()
                        )));
                    }
                    Err(e) => self
                        .events
                        .push(Event::HostError(format!("recording failed: {e:#}"))),
                }
            }
        }
    }

    /// The events since the last call (screenshots, error lines, notes), for the host to show.
    pub fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    #[cfg(test)]
    /// How many error lines the dweet has reported (repeats counted once per report).
    pub fn error_lines(&self) -> u64 {
        self.error_lines
    }

    #[cfg(test)]
    /// The directory screenshots go to.
    pub fn out_dir(&self) -> &std::path::Path {
        &self.out_dir
    }
}

#[cfg(test)]
#[path = "session_panics.rs"]
mod panic_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Context;
    use std::cell::Cell;
    use std::rc::Rc;

    /// A directory for screenshots (created only by the test that saves one).
    fn tmp(tag: &str) -> PathBuf {
        std::env::temp_dir().join(format!("dweet-session-{tag}-{}", std::process::id()))
    }

    fn default_session(paused: bool, dir: PathBuf) -> Session {
        let d = crate::registry::build("default", &Default::default()).unwrap();
        Session::new("default", Runner::new(d), dir, paused, None, Instant::now())
    }

    #[test]
    fn paused_start_shows_frame_0_and_steps_in_order_before_a_screenshot() {
        let dir = tmp("steps");
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = default_session(true, dir.clone());
        assert_eq!(s.runner().next_frame(), 1, "frame 0 is drawn at start");
        for a in [Action::Step, Action::Step, Action::Screenshot, Action::Step] {
            s.push(a);
        }
        let done = s.frame(Instant::now(), true);
        assert_eq!(done.calls, 2 + 1);
        assert_eq!(s.runner().next_frame(), 4);
        // The screenshot was taken after two steps: frame 2, as `capture --frames 2` has it.
        let saved = std::fs::read(dir.join("default-000002.png")).unwrap();
        let mut r = Runner::new(crate::registry::build("default", &Default::default()).unwrap());
        r.run_to(3, |_| {});
        assert_eq!(
            saved,
            crate::capture::frame_png(r.context(), false).unwrap()
        );
        // Paused: a frame with nothing queued calls nothing.
        assert_eq!(s.frame(Instant::now(), true).calls, 0);
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_full_queue_drops_keys_but_still_quits() {
        let mut s = default_session(true, tmp("full"));
        for _ in 0..MAX_QUEUED + 5 {
            s.push(Action::Step);
        }
        assert_eq!((s.queue.len(), s.dropped_keys), (MAX_QUEUED, 5));
        s.push(Action::Quit);
        assert!(s.should_quit());
        assert!([1, 10, 1000].into_iter().all(one_or_power_of_ten));
        assert!(![2, 11, 0].into_iter().any(one_or_power_of_ten));
    }

    #[test]
    fn a_burst_of_steps_is_spread_over_frames() {
        let mut s = default_session(true, tmp("burst"));
        for _ in 0..150 {
            s.push(Action::Step);
        }
        let now = Instant::now();
        let a = s.frame(now, true);
        assert_eq!((a.calls, a.more_queued), (64, true));
        let b = s.frame(now, true);
        assert_eq!((b.calls, b.more_queued), (64, true));
        let c = s.frame(now, true);
        assert_eq!((c.calls, c.more_queued), (22, false));
        assert_eq!(s.runner().next_frame(), 151);
    }

    #[test]
    fn running_calls_speed_times_per_due_frame() {
        let mut s = default_session(false, tmp("speed"));
        let t0 = Instant::now();
        assert_eq!(s.frame(t0, true).calls, 1);
        assert_eq!(s.frame(t0, true).calls, 0, "not due yet");
        for _ in 0..3 {
            s.push(Action::Faster);
        }
        let t1 = t0 + FRAME_PERIOD;
        assert_eq!(s.frame(t1, true).calls, 8);
        assert_eq!(s.runner().next_frame(), 9);
        // t stays frame-based at any speed.
        assert_eq!(s.runner().last_t(), crate::clock::t_of(8));
        for _ in 0..10 {
            s.push(Action::Faster);
        }
        s.frame(t1, true);
        assert_eq!(s.speed(), MAX_SPEED);
        for _ in 0..10 {
            s.push(Action::Slower);
        }
        s.frame(t1, true);
        assert_eq!(s.speed(), 1);
        // Minimised (not visible): no calls even when due.
        assert_eq!(s.frame(t1 + FRAME_PERIOD * 5, false).calls, 0);
        // Right does not step while running.
        s.push(Action::Step);
        assert_eq!(s.frame(t1 + FRAME_PERIOD * 5, false).calls, 0);
    }

    #[test]
    fn pause_resume_and_restart() {
        let mut s = default_session(false, tmp("pause"));
        let t0 = Instant::now();
        s.frame(t0, true);
        s.push(Action::TogglePause);
        assert_eq!(s.frame(t0 + FRAME_PERIOD, true).calls, 0);
        assert!(s.paused());
        assert_eq!(s.next_due(), None);
        assert!(s.title().contains("| paused"), "{}", s.title());
        s.push(Action::TogglePause);
        assert_eq!(s.frame(t0 + FRAME_PERIOD * 100, true).calls, 1);
        assert_eq!(s.runner().next_frame(), 2, "resume goes on, no jump");
        s.push(Action::Restart);
        assert_eq!(s.frame(t0 + FRAME_PERIOD * 101, true).calls, 1);
        assert_eq!(s.runner().next_frame(), 1, "restart ran frame 0 again");
    }

    #[test]
    fn panics_show_in_the_title_and_clear_on_success() {
        let d = |_t: f64, x: &mut Context| {
            if x.frame() == 2 {
                panic!("bad frame");
            }
        };
        let mut s = Session::new(
            "p",
            Runner::new(Box::new(d)),
            tmp("p"),
            true,
            None,
            Instant::now(),
        );
        s.push(Action::Step);
        assert_eq!(s.frame(Instant::now(), true).calls, 1);
        assert!(s.title().contains("bad frame"), "{}", s.title());
        s.push(Action::Step);
        s.frame(Instant::now(), true);
        assert!(!s.title().contains("bad frame"));
        assert_eq!(s.runner().errors.total(), 1);
    }

    #[test]
    fn the_dweet_gets_the_frame_budget() {
        struct Budget(Rc<Cell<Option<Duration>>>);
        impl crate::Dweet for Budget {
            fn frame(&mut self, _t: f64, _x: &mut Context) {}
            fn set_live_budget(&mut self, b: Option<Duration>) {
                self.0.set(b);
            }
        }
        let seen = Rc::new(Cell::new(None));
        let r = Runner::new(Box::new(Budget(seen.clone())));
        let mut s = Session::new("b", r, tmp("b"), false, None, Instant::now());
        s.frame(Instant::now(), true);
        let b = seen.get().expect("a budget was passed");
        assert!(
            b <= FRAME_PERIOD - PRESENT_RESERVE - FRAME_SLACK && b > Duration::from_millis(1),
            "{b:?}"
        );
        // A slow present (8 ms here) is kept back from the next frames' budgets.
        let t = Instant::now();
        s.calls_ended = Some(t);
        s.shown(t + Duration::from_millis(8));
        assert_eq!(s.present_reserve(), Duration::from_millis(8) + FRAME_SLACK);
        s.reset_pacing();
        s.frame(Instant::now(), true);
        let b = seen.get().unwrap();
        assert!(
            b <= FRAME_PERIOD - Duration::from_millis(8) - FRAME_SLACK,
            "{b:?}"
        );
    }

    #[test]
    fn a_call_over_the_limit_pauses_with_the_sites_message() {
        let mut s = default_session(false, tmp("limit"));
        s.frame(Instant::now(), true);
        // What the runner reports for a call over 4.1 s (not slept here).
        s.report(&FrameReport {
            n: 1,
            t: crate::clock::t_of(1),
            elapsed: Duration::from_millis(4200),
            error: None,
            over_limit: true,
            refused: None,
            skipped: false,
        });
        assert!(s.paused());
        assert!(
            s.title().ends_with("| Frame timed out, paused dweet."),
            "{}",
            s.title()
        );
        s.push(Action::TogglePause);
        s.frame(Instant::now(), true);
        assert!(!s.paused());
        assert!(!s.title().contains("timed out"));
    }

    #[test]
    fn frame_limit_and_quit() {
        let d = crate::registry::build("default", &Default::default()).unwrap();
        let mut s = Session::new(
            "default",
            Runner::new(d),
            tmp("q"),
            false,
            Some(3),
            Instant::now(),
        );
        s.push(Action::Faster);
        s.push(Action::Faster);
        s.frame(Instant::now(), true);
        assert_eq!(
            s.runner().next_frame(),
            3,
            "stops at the limit even mid-frame"
        );
        assert!(s.should_quit());
        let mut s = default_session(true, tmp("q2"));
        assert!(!s.should_quit());
        for _ in 0..10 {
            s.push(Action::Step);
        }
        s.push(Action::Quit);
        assert!(s.should_quit(), "quit does not wait behind the queue");
    }
}
