//! Lines the binary writes itself (its error line, the signal handler's note): a failed write
//! (a closed or full stream) is ignored, as there is nowhere left to report it.

use std::io::Write;

/// Writes one line to stderr, ignoring a failed write.
pub fn err_line(line: &str) {
    let mut e = std::io::stderr().lock();
    let _ = e.write_all(line.as_bytes());
    let _ = e.write_all(b"\n");
    let _ = e.flush();
}
