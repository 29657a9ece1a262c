//! What a live window adds for creative work: recording a GIF from the window (G starts and
//! stops it) and swapping in a new dweet while it runs (`dweet run --js FILE --watch`).
//!
//! The library never prints: the window reports what happened as [`LiveEvent`]s to the
//! caller's handler, and takes new dweets from a channel the caller feeds ([`Rebuild`]s, made
//! on the window's thread because a JavaScript engine stays on the thread that made it).

use super::session::Session;
use super::WindowOptions;
use anyhow::{anyhow, Context as _, Result};
use std::path::PathBuf;
use std::sync::mpsc::Receiver;

/// How often a window with a watcher looks for a new dweet while nothing else wakes it.
pub const POLL: std::time::Duration = std::time::Duration::from_millis(100);

/// Something the live window did that its caller may want to tell the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LiveEvent {
    /// A recording started; it will be written to this path.
    RecordingStarted(PathBuf),
    /// A recording was written.
    Recorded {
        /// The file.
        path: PathBuf,
        /// Frames in it.
        frames: u64,
    },
    /// A recording failed (the message says why); nothing was left behind.
    RecordingFailed(String),
    /// A new dweet replaced the old one and restarted at frame 0.
    Reloaded,
    /// A new dweet could not be built (a syntax error, say); the old one keeps running.
    ReloadFailed(String),
}

/// Builds the next dweet on the window's thread (sent from a file watcher's thread).
pub type Rebuild = Box<dyn FnOnce() -> Result<Box<dyn crate::Dweet>> + Send>;

/// What the caller plugs into a live window.
pub struct LiveHooks {
    /// New dweets to swap in, if the caller watches for them.
    pub reload: Option<Receiver<Rebuild>>,
    /// Told each [`LiveEvent`] as it happens.
    pub on_event: Box<dyn FnMut(LiveEvent)>,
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

impl LiveHooks {
    /// Hooks that report events to `on_event` and reload nothing.
    pub fn new(on_event: impl FnMut(LiveEvent) + 'static) -> Self {
        LiveHooks {
            reload: None,
            on_event: Box::new(on_event),
            record_width: 640,
        }
    }

    /// Applies waiting rebuilds to `session` and hands on its events. Returns true when a
    /// dweet was swapped in.
    pub fn poll(&mut self, session: &mut Session) -> bool {
        let mut swapped = false;
        if let Some(rx) = &self.reload {
            while let Ok(rebuild) = rx.try_recv() {
                match crate::runner::call_guarded(rebuild) {
                    Ok(Ok(d)) => {
                        session.replace_dweet(d);
                        session.push_event(LiveEvent::Reloaded);
                        swapped = true;
                    }
                    Ok(Err(e)) => {
                        let msg = format!("{e:#}");
                        session.set_notice(Some(format!("reload failed: {msg}")));
                        session.push_event(LiveEvent::ReloadFailed(msg));
                    }
                    Err(panic) => session.push_event(LiveEvent::ReloadFailed(panic)),
                }
            }
        }
        for e in session.take_events() {
            (self.on_event)(e);
        }
        swapped
    }
}

/// Runs any dweet in a window with `hooks`: G records, and `hooks.reload` swaps dweets in.
pub fn run_dweet_live(
    dweet: Box<dyn crate::Dweet>,
    opts: &WindowOptions,
    hooks: LiveHooks,
) -> Result<()> {
    let event_loop = super::open_event_loop(&opts.name)?;
    let out_dir = std::env::current_dir().context("finding the directory for screenshots")?;
    let mut session = Session::new(
        &opts.name,
        crate::Runner::new(dweet),
        out_dir,
        opts.paused,
        opts.frames,
        std::time::Instant::now(),
    );
    session.set_record_width(hooks.record_width);
    let mut app = super::app::App::new(session);
    app.set_hooks(hooks);
    match crate::runner::call_guarded(|| event_loop.run_app(&mut app)) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(anyhow!("the window's event loop failed: {e}")),
        Err(panic) => return Err(anyhow!("the window system failed: {panic}")),
    }
    app.finish()
}
