//! What a live window adds for creative work: recording a GIF from the window (G starts and
//! stops it, [`crate::Event::Recorded`] says where it went) and swapping in a new dweet while
//! it runs (`dweet run --js FILE --watch`).
//!
//! The library never prints: the window reports what happened as [`crate::Event`]s to the
//! host's callback, and takes new dweets from a channel the host feeds ([`Rebuild`]s, run on
//! the window's thread because a JavaScript engine stays on the thread that made it).

use super::session::Session;
use super::WindowOptions;
use crate::event::Event;
use anyhow::{anyhow, Result};
use std::sync::mpsc::Receiver;

/// How often a window with a watcher looks for a new dweet while nothing else wakes it.
pub const POLL: std::time::Duration = std::time::Duration::from_millis(100);

/// Builds the next dweet on the window's thread (sent from a file watcher's thread).
pub type Rebuild = Box<dyn FnOnce() -> Result<Box<dyn crate::Dweet>> + Send>;

/// What the host plugs into a live window.
pub struct LiveHooks {
    /// New dweets to swap in, if the host watches for them.
    pub reload: Option<Receiver<Rebuild>>,
    /// The width of GIFs recorded with G (default 640).
    pub record_width: u32,
}

impl std::fmt::Debug for LiveHooks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveHooks")
            .field("reload", &self.reload.is_some())
            .field("record_width", &self.record_width)
            .finish()
    }
}

impl Default for LiveHooks {
    fn default() -> Self {
        LiveHooks {
            reload: None,
            record_width: 640,
        }
    }
}

impl LiveHooks {
    /// Applies waiting rebuilds to `session`: a dweet that builds replaces the old one (from
    /// frame 0); one that does not (a syntax error) leaves the old one running, with the error
    /// in the title and as an event. Returns true when a dweet was swapped in.
    pub fn poll(&mut self, session: &mut Session, name: &str) -> bool {
        let mut swapped = false;
        let Some(rx) = &self.reload else {
            return false;
        };
        while let Ok(rebuild) = rx.try_recv() {
            match crate::runner::call_guarded(rebuild) {
                Ok(Ok(d)) => {
                    session.replace_dweet(d);
                    session.push_event(Event::Note(format!("{name}: reloaded, from frame 0")));
                    swapped = true;
                }
                Ok(Err(e)) => {
                    let msg = format!("{e:#}");
                    session.set_notice(Some(format!("reload failed: {msg}")));
                    session.push_event(Event::HostError(format!(
                        "{name}: not reloaded, the last good version keeps running: {msg}"
                    )));
                }
                Err(panic) => {
                    session.push_event(Event::HostError(format!("{name}: not reloaded: {panic}")))
                }
            }
        }
        swapped
    }
}

/// Runs any dweet in a window with `hooks` (G records; `hooks.reload` swaps dweets in). Events
/// go to `on_event`.
pub fn run_dweet_live(
    dweet: Box<dyn crate::Dweet>,
    opts: &WindowOptions,
    hooks: LiveHooks,
    on_event: impl FnMut(Event) + 'static,
) -> Result<()> {
    let event_loop = super::open_event_loop()?;
    let mut session = Session::new(
        &opts.name,
        crate::Runner::new(dweet),
        opts.screenshot_dir.clone(),
        opts.paused,
        opts.frames,
        std::time::Instant::now(),
    );
    session.set_record_width(hooks.record_width);
    let mut app = super::app::App::new(session, super::app::EventSink(Box::new(on_event)));
    app.set_hooks(hooks, &opts.name);
    match crate::runner::call_guarded(|| event_loop.run_app(&mut app)) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(anyhow!("the window's event loop failed: {e}")),
        Err(panic) => return Err(anyhow!("the window system failed: {panic}")),
    }
    app.finish()
}
