//! What the library tells its host while it runs: frames written, a dweet's error lines,
//! progress, screenshots and notes.
//!
//! The library never prints. Long-running calls ([`crate::capture::capture`], the window host)
//! hand each [`Event`] to a callback, and the host (the `dweet` binary, or any other program)
//! decides what to show: the binary prints paths on stdout, error lines on stderr as
//! `dweet: NAME frame N: ...`, and progress as a bar.

use std::path::PathBuf;

/// One thing that happened during a run, for the host to show or ignore.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Event {
    /// `done` of `total` steps of a long run are finished (frames called, calls traced).
    Progress {
        /// Steps finished.
        done: u64,
        /// Steps in the whole run.
        total: u64,
    },
    /// A frame was written to this file (capture), whole: it was renamed into place.
    Written(PathBuf),
    /// A screenshot was saved to this file (the window's S key).
    Screenshot(PathBuf),
    /// A recording was written to this file, whole (the window's G key).
    Recorded(PathBuf),
    /// A dweet reported an error (or a call over dwitter's time limit) on frame `frame`.
    /// `line` is what the run's error log keeps: repeats are counted, not sent again.
    DweetError {
        /// The dweet's name.
        name: String,
        /// The frame (`u` call, from 0) it happened on.
        frame: u64,
        /// The message, shortened as the error log keeps it.
        line: String,
    },
    /// Something the host failed to do but carried on from (a screenshot, a resize).
    HostError(String),
    /// A note worth telling the user (a setting that fell back, keys dropped).
    Note(String),
    /// A live window closed: the rate it kept over the whole run (the frames shown while
    /// running, the seconds they span, the time spent in `u`) and the dweet's last status
    /// line. `dweet run --report` prints it; it is the real rate, as the window showed it.
    Finished {
        /// The dweet's name.
        name: String,
        /// Frames shown while running (not paused).
        frames: u64,
        /// Seconds from the first of those frames to the last.
        seconds: f64,
        /// Mean milliseconds in `u` per shown frame.
        u_ms: f64,
        /// The dweet's own status at the end (the photon dweet: photons, photons/s, error).
        status: Option<String>,
    },
}

impl Event {
    /// For [`Event::Finished`]: shown frames per second over the run (the first frame starts
    /// the clock); `None` for other events.
    pub fn fps(&self) -> Option<f64> {
        match self {
            Event::Finished {
                frames, seconds, ..
            } => Some(if *seconds > 0.0 {
                frames.saturating_sub(1) as f64 / seconds
            } else {
                0.0
            }),
            _ => None,
        }
    }

    /// The line the `dweet` binary prints for this event on stderr, or `None` for the
    /// events it shows some other way (paths on stdout, progress as a bar).
    pub fn stderr_line(&self) -> Option<String> {
        match self {
            Event::DweetError { name, frame, line } => {
                Some(format!("dweet: {name} frame {frame}: {line}"))
            }
            Event::HostError(msg) | Event::Note(msg) => Some(format!("dweet: {msg}")),
            Event::Progress { .. }
            | Event::Finished { .. }
            | Event::Written(_)
            | Event::Screenshot(_)
            | Event::Recorded(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_and_notes_go_to_stderr_paths_do_not() {
        let e = Event::DweetError {
            name: "d".into(),
            frame: 3,
            line: "boom".into(),
        };
        assert_eq!(e.stderr_line().as_deref(), Some("dweet: d frame 3: boom"));
        assert_eq!(
            Event::Note("hash map".into()).stderr_line().as_deref(),
            Some("dweet: hash map")
        );
        assert_eq!(Event::Written("a.png".into()).stderr_line(), None);
        assert_eq!(Event::Progress { done: 1, total: 2 }.stderr_line(), None);
    }
}
