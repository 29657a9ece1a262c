//! How the binary shows the library's [`Event`]s: written paths on stdout, a dweet's error
//! lines and notes on stderr, progress as a bar (after a second, on a terminal only).
//!
//! A failed write to stdout (a closed pipe) is kept and returned at the end, so the command
//! exits as `main` decides (quietly for a broken pipe); a failed write to stderr is ignored,
//! since there is nowhere left to say it.

use crate::cli::progress::Progress;
use dweet::Event;
use std::io::Write;

/// Shows events as they come; [`Shower::finish`] removes the bar and returns a stdout error.
#[derive(Debug)]
pub struct Shower {
    what: String,
    bar: Option<Progress>,
    stdout_error: Option<std::io::Error>,
    report: bool,
}

impl Shower {
    /// A shower whose progress bar (if any) is labelled `what`.
    pub fn new(what: impl Into<String>) -> Self {
        Shower {
            what: what.into(),
            bar: None,
            stdout_error: None,
            report: false,
        }
    }

    /// Also prints [`Event::Finished`] on stdout (`dweet run --report`).
    pub fn with_report(mut self, report: bool) -> Self {
        self.report = report;
        self
    }

    fn say(&mut self, line: &str) {
        if self.stdout_error.is_none() {
            if let Err(err) = writeln!(std::io::stdout().lock(), "{line}") {
                self.stdout_error = Some(err);
            }
        }
    }

    /// Shows one event.
    pub fn show(&mut self, e: Event) {
        match &e {
            Event::Progress { done, total } => {
                let what = &self.what;
                self.bar
                    .get_or_insert_with(|| Progress::new(*total, what))
                    .set(*done);
            }
            Event::Written(p) | Event::Screenshot(p) | Event::Recorded(p) => {
                self.say(&p.display().to_string());
            }
            Event::Finished {
                name,
                frames,
                seconds,
                u_ms,
                status,
            } => {
                if self.report {
                    let fps = e.fps().unwrap_or(0.0);
                    let status = status
                        .as_deref()
                        .map(|s| format!("; {s}"))
                        .unwrap_or_default();
                    self.say(&format!(
                        "{name}: {frames} frames shown in {seconds:.2} s: {fps:.1} fps, \
                         {u_ms:.2} ms in u a frame{status}"
                    ));
                }
            }
            _ => {
                if let Some(line) = e.stderr_line() {
                    let _ = writeln!(std::io::stderr().lock(), "{line}");
                }
            }
        }
    }

    /// Removes the bar; the first failed stdout write, if any.
    pub fn finish(self) -> std::io::Result<()> {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
        match self.stdout_error {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}
