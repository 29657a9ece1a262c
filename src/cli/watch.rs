//! `dweet run --js FILE --watch`: reloads the dweet when FILE is saved (the `notify` crate),
//! restarting at frame 0 as the site does on an edit. A syntax error goes to stderr and the
//! title, and the last good dweet keeps running.

#[cfg(feature = "js")]
use anyhow::{Context as _, Result};
#[cfg(feature = "js")]
use dweet::window::live::Rebuild;
#[cfg(feature = "js")]
use notify::{RecursiveMode, Watcher};
#[cfg(feature = "js")]
use std::path::{Path, PathBuf};
#[cfg(feature = "js")]
use std::sync::mpsc;

#[cfg(feature = "js")]
/// The rebuild for the code now in `path`: a JavaScript dweet, refused on a syntax error.
fn rebuild(path: &Path, seed: u32, name: String) -> Rebuild {
    let path = path.to_path_buf();
    Box::new(move || -> Result<Box<dyn dweet::Dweet>> {
        let code = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        super::js::build_source(&name, &code, seed)
    })
}

#[cfg(feature = "js")]
/// A channel of rebuilds, one each time `file` is saved; the watcher lives as long as the
/// returned guard.
pub fn watch(
    file: &Path,
    seed: u32,
    name: &str,
) -> Result<(mpsc::Receiver<Rebuild>, notify::RecommendedWatcher)> {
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
    Ok((rx, watcher))
}

#[cfg(not(feature = "js"))]
/// Without the `js` feature there is no JavaScript to watch.
pub fn watch(
    _file: &std::path::Path,
    _seed: u32,
    _name: &str,
) -> anyhow::Result<(std::sync::mpsc::Receiver<dweet::window::live::Rebuild>, ())> {
    anyhow::bail!("--watch needs the `js` feature")
}
