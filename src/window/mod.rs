//! The live window host: `dweet run NAME` shows a dweet in a winit window at the site's 60 Hz.
//!
//! The canvas is shown as the site shows it ([`crate::display`]): the 16:9 frame, scaled to
//! the window with its aspect kept and letterboxed over white. The parts:
//!
//! - [`session`]: the rules of a live run (keys, pause, step, speed, errors, screenshots),
//!   with no window in it, so they are unit-tested;
//! - [`pacing`]: the site's 60 Hz cap without catch-up, and the fps / time-in-`u` meters;
//! - [`keys`]: the key table; [`title`]: the title line;
//! - [`app`]: the winit handler that joins them to a window and a softbuffer surface.
//!
//! With no display (no `DISPLAY` or `WAYLAND_DISPLAY`, or an X server that cannot be reached),
//! [`run`] returns a one-line error that names the headless command instead. It never panics:
//! a panic inside the windowing libraries is turned into that error too.

pub mod app;
pub mod keys;
pub mod pacing;
pub mod present;
pub mod session;
pub mod title;

use crate::settings::Settings;
use anyhow::{anyhow, Context as _, Result};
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
}

/// Runs a registered dweet in a window until it is closed (Esc, Q, the close button, or
/// `frames`); what the run measured, its real frame rate among it.
pub fn run(opts: WindowOptions) -> Result<session::RunRate> {
    let dweet = crate::registry::build(&opts.name, &opts.settings)?;
    run_dweet(dweet, &opts)
}

/// Runs any dweet (a closure, say) in a window; `opts.name` is only its title and screenshot
/// name, and `opts.settings` is not used.
pub fn run_dweet(dweet: Box<dyn crate::Dweet>, opts: &WindowOptions) -> Result<session::RunRate> {
    let event_loop = open_event_loop(&opts.name)?;
    let out_dir = std::env::current_dir().context("finding the directory for screenshots")?;
    let session = session::Session::new(
        &opts.name,
        crate::Runner::new(dweet),
        out_dir,
        opts.paused,
        opts.frames,
        std::time::Instant::now(),
    );
    let mut app = app::App::new(session);
    match crate::runner::call_guarded(|| event_loop.run_app(&mut app)) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(anyhow!("the window's event loop failed: {e}")),
        Err(panic) => return Err(anyhow!("the window system failed: {panic}")),
    }
    app.finish()
}

/// Connects to the display, or says there is none and what to run instead.
fn open_event_loop(name: &str) -> Result<EventLoop<()>> {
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
    Err(anyhow!("{}", no_display_message(name, &why)))
}

/// The one-line error for a machine without a display, naming the headless command.
pub fn no_display_message(name: &str, why: &str) -> String {
    format!(
        "no display: cannot open a window ({why}). Capture frames headless instead: \
         dweet capture {name} --frames 0,60 --out out"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_no_display_message_is_one_line_naming_capture() {
        let m = no_display_message("default", "DISPLAY is not set");
        assert!(!m.contains('\n'));
        assert!(m.contains("dweet capture default --frames"), "{m}");
    }
}
