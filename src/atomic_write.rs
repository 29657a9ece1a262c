//! Writing a file so that it is whole or absent: through a `.partial` name and a rename.
//!
//! A failed write (a full disk, a closed device) removes the partial file and returns the
//! error; the real name never holds a truncated file.

use anyhow::Result;
use std::path::{Path, PathBuf};

static PARTIALS: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// The temporary files being written right now, for a signal handler to remove before the
/// process exits (the binary's SIGINT/SIGTERM handler).
pub fn partial_files() -> Vec<PathBuf> {
    PARTIALS.lock().map(|v| v.clone()).unwrap_or_default()
}

/// Writes a file through a temporary name and a rename, so a failed write (a full disk) never
/// leaves a truncated PNG under the real name. The temporary file is listed in
/// [`partial_files`] while it exists.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("png.partial");
    if let Ok(mut v) = PARTIALS.lock() {
        v.push(tmp.clone());
    }
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    if let Ok(mut v) = PARTIALS.lock() {
        v.retain(|p| p != &tmp);
    }
    Ok(r?)
}
