//! Writing a file so that it is whole or absent: through a `.partial` name and a rename.
//!
//! A failed write (a full disk, a closed device) removes the partial file and returns the
//! error; the real name never holds a truncated file.

use anyhow::Result;
use std::path::Path;

/// Writes a file through a temporary name and a rename, so a failed write (a full disk) never
/// leaves a truncated PNG under the real name.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("png.partial");
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    Ok(r?)
}
