//! The live window host: `dweet run NAME` shows a dweet in a winit window at the site's 60 Hz.
//!
//! The canvas is shown as the site shows it ([`crate::display`]): the 16:9 frame, scaled to
//! the window with its aspect kept and letterboxed over white. The parts:
//!
//! - `session`: the rules of a live run (keys, pause, step, speed, errors, screenshots),
//!   with no window in it, so they are unit-tested;
//! - `pacing`: the site's 60 Hz cap without catch-up, and the fps / time-in-`u` meters;
//! - `keys`: the key table; `title`: the title line;
//! - `app`: the winit handler that joins them to a window and a softbuffer surface.
//!
//! With no display (no `DISPLAY` or `WAYLAND_DISPLAY`, or an X server that cannot be reached),
//! [`run`] returns a one-line error that names the headless command instead. It never panics:
//! a panic inside the windowing libraries is turned into that error too.

pub(crate) mod app;
pub(crate) mod keys;
pub mod live;
pub(crate) mod pacing;
pub(crate) mod present;
pub(crate) mod session;
pub(crate) mod title;

use crate::event::Event;
use crate::settings::Settings;
use anyhow::{anyhow, Result};
use winit::event_loop::EventLoop;

/// How to run a dweet in a window.
#[derive(Debug, Clone)]
pub struct WindowOptions {
    /// The dweet's registry name.
    pub name: String,
    /// Settings for the dweet.
    pub settings: Settings,
    /// Quit once `u` has been called this many times (frames 0 to N-1 shown). Default: never.
    pub frames: Option<u64>,
    /// Start paused, on frame 0 (Right steps, Space resumes). Default: false.
    pub paused: bool,
    /// Where the S key saves screenshots. The `dweet` binary passes the working directory.
    pub screenshot_dir: std::path::PathBuf,
}

/// Runs a registered dweet in a window until it is closed (Esc, Q, the close button, or
/// `frames`). Screenshots, the dweet's error lines and notes go to `on_event`.
pub fn run(opts: WindowOptions, on_event: impl FnMut(Event) + 'static) -> Result<()> {
    let dweet = crate::registry::build(&opts.name, &opts.settings)?;
    run_dweet(dweet, &opts, on_event)
}

/// Runs any dweet (a closure, say) in a window; `opts.name` is only its title and screenshot
/// name, and `opts.settings` is not used. Events go to `on_event`.
pub fn run_dweet(
    dweet: Box<dyn crate::Dweet>,
    opts: &WindowOptions,
    on_event: impl FnMut(Event) + 'static,
) -> Result<()> {
    let event_loop = open_event_loop()?;
    let session = session::Session::new(
        &opts.name,
        crate::Runner::new(dweet),
        opts.screenshot_dir.clone(),
        opts.paused,
        opts.frames,
        std::time::Instant::now(),
    );
    let mut app = app::App::new(session, app::EventSink(Box::new(on_event)));
    match crate::runner::call_guarded(|| event_loop.run_app(&mut app)) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(anyhow!("the window's event loop failed: {e}")),
        Err(panic) => return Err(anyhow!("the window system failed: {panic}")),
    }
    app.finish()
}

/// Connects to the display, or says there is none and what to run instead.
pub(crate) fn open_event_loop() -> Result<EventLoop<()>> {
    let why = match crate::runner::call_guarded(EventLoop::new) {
        Ok(Ok(event_loop)) => return Ok(event_loop),
        Ok(Err(e)) => e.to_string(),
        Err(panic) => panic,
    };
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    let why = if !set("DISPLAY") && !set("WAYLAND_DISPLAY") && !set("WAYLAND_SOCKET") {
        "DISPLAY is not set".to_string()
    } else {
        // winit says "os error at src/file.rs:788: what"; the source location is noise here.
        let what = match why.split_once(": ") {
            Some((at, rest)) if at.starts_with("os error at ") => rest,
            _ => &why,
        };
        let display = std::env::var("DISPLAY").unwrap_or_default();
        title::one_line(&format!("DISPLAY={display}: {what}"))
    };
    Err(NoDisplay { why }.into())
}

/// The error [`run`] and [`run_dweet`] return when there is no display to open a window on.
///
/// Its message is one line saying why; the host adds what to do instead (the `dweet` binary
/// names its headless `capture` command).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoDisplay {
    /// Why no window could be opened (`DISPLAY is not set`, or the display's own error).
    pub why: String,
}

impl std::fmt::Display for NoDisplay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "no display: cannot open a window ({})", self.why)
    }
}

impl std::error::Error for NoDisplay {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_no_display_error_is_one_line_and_says_why() {
        let e = NoDisplay {
            why: title::one_line("DISPLAY=:9: connection\nrefused"),
        };
        let m = e.to_string();
        assert!(!m.contains('\n'), "{m}");
        assert!(
            m.starts_with("no display: cannot open a window (DISPLAY=:9"),
            "{m}"
        );
    }
}
