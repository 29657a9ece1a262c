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
}

impl Event {
    /// The line the `dweet` binary prints for this event on stderr, or `None` for the
    /// events it shows some other way (paths on stdout, progress as a bar).
    pub fn stderr_line(&self) -> Option<String> {
        match self {
            Event::DweetError { name, frame, line } => {
                Some(format!("dweet: {name} frame {frame}: {line}"))
            }
            Event::HostError(msg) | Event::Note(msg) => Some(format!("dweet: {msg}")),
            Event::Progress { .. } | Event::Written(_) | Event::Screenshot(_) => None,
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
