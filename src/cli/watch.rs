//! `dweet run --js FILE --watch`: reloads the dweet when FILE is saved (the `notify` crate),
//! restarting at frame 0 as the site does on an edit. A syntax error goes to stderr and the
//! title, and the last good dweet keeps running. Also prints the window's events (G's GIFs).

use crate::window::live::LiveEvent;
#[cfg(feature = "js")]
use crate::window::live::{LiveHooks, Rebuild};
#[cfg(feature = "js")]
use anyhow::{Context as _, Result};
#[cfg(feature = "js")]
use notify::{RecursiveMode, Watcher};
#[cfg(feature = "js")]
use std::path::{Path, PathBuf};
#[cfg(feature = "js")]
use std::sync::mpsc;

/// Prints a live window's events: recordings to stdout (their paths), the rest to stderr.
pub fn print_event(name: &str, e: LiveEvent) {
    use std::io::Write;
    match e {
        LiveEvent::RecordingStarted(p) => {
            eprintln!("dweet: recording {} (G again to stop)", p.display())
        }
        LiveEvent::Recorded { path, frames } => {
            let _ = writeln!(std::io::stdout(), "{}", path.display());
            eprintln!("dweet: wrote {frames} frames to {}", path.display());
        }
        LiveEvent::RecordingFailed(m) => eprintln!("dweet: recording failed: {m}"),
        LiveEvent::Reloaded => eprintln!("dweet: {name}: reloaded, from frame 0"),
        LiveEvent::ReloadFailed(m) => {
            eprintln!("dweet: {name}: not reloaded, the last good version keeps running: {m}")
        }
    }
}

#[cfg(feature = "js")]
/// The rebuild for the code now in `path`: a JavaScript dweet, refused on a syntax error.
fn rebuild(path: &Path, seed: u32, name: String) -> Rebuild {
    let path = path.to_path_buf();
    Box::new(move || -> Result<Box<dyn crate::Dweet>> {
        let code = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        super::js::build_source(&name, &code, seed)
    })
}

#[cfg(feature = "js")]
/// Hooks that reload `file` on each save; the watcher lives as long as the returned guard.
pub fn hooks(
    file: &Path,
    seed: u32,
    name: &str,
) -> Result<(LiveHooks, notify::RecommendedWatcher)> {
    let file: PathBuf =
        std::fs::canonicalize(file).with_context(|| format!("watching {}", file.display()))?;
    let dir = file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let (tx, rx) = mpsc::channel::<Rebuild>();
    let (target, nm) = (file.clone(), name.to_string());
    // Editors save by writing in place or by renaming a new file over the old one: watch the
    // folder and pick out the file's events.
    let mut watcher = notify::recommended_watcher(move |ev: notify::Result<notify::Event>| {
        let Ok(ev) = ev else { return };
        let touches = ev.paths.iter().any(|p| p == &target);
        let writes = matches!(
            ev.kind,
            notify::EventKind::Modify(_) | notify::EventKind::Create(_)
        );
        if touches && writes && target.exists() {
            let _ = tx.send(rebuild(&target, seed, nm.clone()));
        }
    })
    .context("starting the file watcher")?;
    watcher
        .watch(&dir, RecursiveMode::NonRecursive)
        .with_context(|| format!("watching {}", dir.display()))?;
    let printed = name.to_string();
    let mut h = LiveHooks::new(move |e| print_event(&printed, e));
    h.reload = Some(rx);
    Ok((h, watcher))
}
